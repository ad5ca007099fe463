/*
 * The one path of a skeleton frame: body selection, arm angles,
 * segmentation, the input vector, the engine, the place.
 */
#include "sodnf/pipeline.h"
#include "sodnf/predict.h"
#include "sodnf/types.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sodnf_pipeline {
    sodnf_pipeline_params_t p;
    sodnf_arm_t *arm;
    sodnf_segment_t *seg;
    sodnf_vector_t *vec;
    sodnf_t *eng;
    sodnf_places_t *places;
    sodnf_types_t *types;
    sodnf_novelty_t *novelty;
    float *q;    /* n_obs */
    double *raw; /* n_obs */
    float *pq;    /* n_obs: a partial read's, apart from the presentation's */
    double *praw; /* n_obs */
    int have_body;
    int64_t body, body_seen; /* followed body, utime of its last accepted frame */
    int64_t person;          /* the followed person's first id: the segmenter's body */
    double body_dist;
    /* the other bodies seen lately, for follow = nearest (fixed: the
     * oldest entry is reused) */
    struct {
        int64_t body, seen;
        double dist;
    } cand[16];
    int64_t demo_index, skip;
    int64_t types_at; /* demo_index when the types were read (-1: never) */
    int64_t pred_start, pred_last; /* the open demonstration read: its start, the last read's frame */
    char label[SODNF_SEGMENT_LABEL_MAX];
    uint64_t count[SODNF_PIPE_COUNT];
};

static const sodnf_config_key_t keys[] = {
    {"follow", SODNF_CONFIG_ENUM, offsetof(sodnf_pipeline_opts_t, follow), 0, 2, "",
     "which body to follow", "first|nearest|id"},
    {"follow_id", SODNF_CONFIG_U64, offsetof(sodnf_pipeline_opts_t, follow_id), 0, 0, "",
     "body id to follow with follow = id", NULL},
    {"body_timeout", SODNF_CONFIG_DOUBLE, offsetof(sodnf_pipeline_opts_t, body_timeout), 0, 3600, "s",
     "switch bodies after the followed one is gone this long", NULL},
    {"learn", SODNF_CONFIG_BOOL, offsetof(sodnf_pipeline_opts_t, learn), 0, 1, "",
     "present demonstrations to the engine", NULL},
    {"adapt", SODNF_CONFIG_BOOL, offsetof(sodnf_pipeline_opts_t, adapt), 0, 1, "",
     "learn from what is presented (0: recognise only: weights, schedules, statistics and places stay)",
     NULL},
    {"predict_every", SODNF_CONFIG_DOUBLE, offsetof(sodnf_pipeline_opts_t, predict_every), 0, 3600, "s",
     "while a demonstration is open, read its place from the movement so far this often (a prediction "
     "message each time; nothing is learnt from it; 0: never)",
     NULL},
    {"vector_share", SODNF_CONFIG_DOUBLE, offsetof(sodnf_pipeline_opts_t, vector_share), 0.01, 1, "",
     "the first share of each demonstration's duration its vector is made of (for analysis: the vectors a "
     "prediction at that share sees, e.g. sodnf-angles --vector_share 0.5; 1: all of it)",
     NULL},
    {"places_join", SODNF_CONFIG_DOUBLE, offsetof(sodnf_pipeline_opts_t, places_join), 0, 1, "cosine",
     "places whose learnt movements (the weights at their centres) are at least this alike are one movement "
     "type, published under its oldest place's id (0: every place its own type)",
     NULL},
    {"reid_gap", SODNF_CONFIG_DOUBLE, offsetof(sodnf_pipeline_opts_t, reid_gap), 0, 3600, "s",
     "a new body id after the followed one has been silent this long, nobody else in view, is the same person (0: never)",
     NULL},
};

static const char *names[SODNF_PIPE_COUNT] = {"frames",         "accepted",        "rejected",
                                              "other_body",     "markers",         "bad_markers",
                                              "demonstrations", "vector_rejected", "presentations",
                                              "markers_other_body", "reidentified"};

const char *sodnf_pipeline_counter_name(int c) { return c >= 0 && c < SODNF_PIPE_COUNT ? names[c] : "?"; }
uint64_t sodnf_pipeline_count(const sodnf_pipeline_t *pl, int c)
{
    return c >= 0 && c < SODNF_PIPE_COUNT ? pl->count[c] : 0;
}
const sodnf_config_key_t *sodnf_pipeline_opts_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}
const sodnf_pipeline_params_t *sodnf_pipeline_params(const sodnf_pipeline_t *pl) { return &pl->p; }
sodnf_arm_t *sodnf_pipeline_arm(sodnf_pipeline_t *pl) { return pl->arm; }
sodnf_segment_t *sodnf_pipeline_segment(sodnf_pipeline_t *pl) { return pl->seg; }
sodnf_vector_t *sodnf_pipeline_vector(sodnf_pipeline_t *pl) { return pl->vec; }
sodnf_t *sodnf_pipeline_engine(sodnf_pipeline_t *pl) { return pl->eng; }
sodnf_places_t *sodnf_pipeline_places(sodnf_pipeline_t *pl) { return pl->places; }
sodnf_novelty_t *sodnf_pipeline_novelty(sodnf_pipeline_t *pl) { return pl->novelty; }
int64_t sodnf_pipeline_demo_index(const sodnf_pipeline_t *pl) { return pl->demo_index; }
void sodnf_pipeline_set_demo_index(sodnf_pipeline_t *pl, int64_t n) { pl->demo_index = n; }
void sodnf_pipeline_skip(sodnf_pipeline_t *pl, int64_t n) { pl->skip = n; }
int64_t sodnf_pipeline_skipping(const sodnf_pipeline_t *pl) { return pl->skip; }
void sodnf_pipeline_counts_get(const sodnf_pipeline_t *pl, uint64_t out[SODNF_PIPE_COUNT])
{
    memcpy(out, pl->count, sizeof pl->count);
}
void sodnf_pipeline_counts_set(sodnf_pipeline_t *pl, const uint64_t in[SODNF_PIPE_COUNT])
{
    memcpy(pl->count, in, sizeof pl->count);
}

void sodnf_pipeline_params_default(sodnf_pipeline_params_t *p)
{
    p->opts.follow = SODNF_FOLLOW_FIRST;
    p->opts.follow_id = 0;
    p->opts.body_timeout = 2.0;
    p->opts.learn = 1;
    p->opts.adapt = 1;
    /* a tracker's re-detection loses a person for a few frames at least
     * (MediaPipe: measured 3-30 frames at 30 Hz); two people tracked at
     * once send frames of both within one frame time */
    p->opts.reid_gap = 0.1;
    /* ten reads a second: about 3 frames apart at 30 Hz, within a frame's
     * budget (sodnf-bench --latency) */
    p->opts.predict_every = 0.1;
    p->opts.vector_share = 1;
    /* chosen on MSR Action3D and UTKinect (docs/results.md, "Fewer place
     * ids"): the ids a pass uses fall from 34 to 25 for MSR's 16 actions
     * and from 9 to 8 for UTKinect's 7, the online ARI as before */
    p->opts.places_join = 0.78;
    sodnf_places_params_default(&p->places);
    sodnf_novelty_params_default(&p->novelty);
    sodnf_arm_params_default(&p->arm);
    sodnf_segment_params_default(&p->seg);
    sodnf_vector_params_default(&p->vec);
    sodnf_params_default(&p->eng);
}

int sodnf_pipeline_preset(sodnf_pipeline_params_t *p, const char *name)
{
    if (sodnf_params_preset(&p->eng, name) < 0)
        return -1;
    sodnf_arm_params_t arm;
    sodnf_vector_params_t vec;
    sodnf_arm_params_default(&arm);
    sodnf_vector_params_default(&vec);
    p->arm.side = arm.side;
    p->vec.M = vec.M;
    p->vec.arm_scale = vec.arm_scale;
    if (strcmp(name, "default") != 0) {
        /* the thesis's model read one arm: 7 angles x M 50 */
        p->arm.side = SODNF_ARM_RIGHT;
        p->vec.M = 50;
        p->vec.arm_scale = SODNF_VECTOR_ARM_OWN;
    }
    return 0;
}

void sodnf_pipeline_config_groups(sodnf_pipeline_params_t *p, sodnf_config_group_t g[SODNF_PIPELINE_GROUPS])
{
    size_t n;
    const sodnf_config_key_t *k;
    k = sodnf_pipeline_opts_keys(&n);
    g[0] = (sodnf_config_group_t){k, n, &p->opts};
    k = sodnf_arm_params_keys(&n);
    g[1] = (sodnf_config_group_t){k, n, &p->arm};
    k = sodnf_segment_params_keys(&n);
    g[2] = (sodnf_config_group_t){k, n, &p->seg};
    k = sodnf_vector_params_keys(&n);
    g[3] = (sodnf_config_group_t){k, n, &p->vec};
    k = sodnf_params_keys(&n);
    g[4] = (sodnf_config_group_t){k, n, &p->eng};
    k = sodnf_places_params_keys(&n);
    g[5] = (sodnf_config_group_t){k, n, &p->places};
    k = sodnf_novelty_params_keys(&n);
    g[6] = (sodnf_config_group_t){k, n, &p->novelty};
}

void sodnf_pipeline_destroy(sodnf_pipeline_t *pl)
{
    if (!pl)
        return;
    sodnf_arm_destroy(pl->arm);
    sodnf_segment_destroy(pl->seg);
    sodnf_vector_destroy(pl->vec);
    sodnf_destroy(pl->eng);
    sodnf_places_destroy(pl->places);
    sodnf_types_destroy(pl->types);
    sodnf_novelty_destroy(pl->novelty);
    free(pl->q);
    free(pl->raw);
    free(pl->pq);
    free(pl->praw);
    free(pl);
}

sodnf_pipeline_t *sodnf_pipeline_create(const sodnf_pipeline_params_t *p, char *err, size_t errlen)
{
    if (sodnf_config_check_ranges(keys, sizeof keys / sizeof keys[0], &p->opts, err, errlen) < 0)
        return NULL;
    sodnf_pipeline_t *pl = calloc(1, sizeof *pl);
    if (!pl) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    pl->p = *p;
    pl->types_at = -1;
    /* the vector's layout follows the arms read, as n_obs follows it */
    pl->p.vec.arms = sodnf_arm_slots(p->arm.side);
    if (!(pl->arm = sodnf_arm_create(&p->arm, err, errlen)) ||
        !(pl->seg = sodnf_segment_create(&p->seg, err, errlen)) ||
        !(pl->vec = sodnf_vector_create(&pl->p.vec, err, errlen)))
        goto fail;
    /* n_obs follows from the vector layout; a different value given by
     * hand would be silently replaced: say so instead */
    sodnf_params_t dflt;
    sodnf_params_default(&dflt);
    if (p->eng.n_obs != dflt.n_obs && p->eng.n_obs != sodnf_vector_n_obs(pl->vec)) {
        snprintf(err, errlen,
                 "n_obs: %d, but the vector layout gives %d (M %d x the angles of mask %d x %d arm%s); n_obs "
                 "is set from the layout: leave it out",
                 p->eng.n_obs, sodnf_vector_n_obs(pl->vec), p->vec.M, p->vec.mask, pl->p.vec.arms,
                 pl->p.vec.arms > 1 ? "s" : "");
        goto fail;
    }
    pl->p.eng.n_obs = sodnf_vector_n_obs(pl->vec);
    if (sodnf_novelty_params_validate(&p->novelty, err, errlen) < 0)
        goto fail;
    if (p->novelty.restart > 0 && p->eng.use_anneal <= 0) {
        snprintf(err, errlen, "novelty_restart %g turns back the neurons' use_anneal clocks: it needs use_anneal > 0",
                 p->novelty.restart);
        goto fail;
    }
    if (p->opts.learn && (!(pl->eng = sodnf_create(&pl->p.eng, err, errlen)) ||
                          !(pl->places = sodnf_places_create(&p->places, pl->p.eng.n_som, err, errlen)) ||
                          !(pl->types = sodnf_types_create(p->places.capacity, pl->p.eng.n_obs, err, errlen)) ||
                          !(pl->novelty = sodnf_novelty_create(&p->novelty, err, errlen))))
        goto fail;
    pl->q = malloc(sizeof(float) * (size_t)pl->p.eng.n_obs);
    pl->raw = malloc(sizeof(double) * (size_t)pl->p.eng.n_obs);
    pl->pq = malloc(sizeof(float) * (size_t)pl->p.eng.n_obs);
    pl->praw = malloc(sizeof(double) * (size_t)pl->p.eng.n_obs);
    if (!pl->q || !pl->raw || !pl->pq || !pl->praw) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    return pl;
fail:
    sodnf_pipeline_destroy(pl);
    return NULL;
}

static double spine_distance(const sodnf_joints_frame_t *f)
{
    const sodnf_joint_set_t *set = sodnf_joints_get(f->joint_set);
    if (!set)
        return INFINITY;
    const float *p = f->position[set->arm[0].spine_mid];
    double d = sqrt((double)p[0] * p[0] + (double)p[1] * p[1] + (double)p[2] * p[2]);
    return isfinite(d) ? d : INFINITY;
}

static void take_over(sodnf_pipeline_t *pl, const sodnf_joints_frame_t *f)
{
    pl->have_body = 1;
    pl->body = pl->person = f->body_id;
    pl->body_seen = f->utime;
    pl->body_dist = spine_distance(f);
    sodnf_arm_reset(pl->arm);
}

/* Is f of the body we follow? May switch bodies (resetting the arm), but
 * only once the followed one is gone. */
/* Remember body f among the bodies seen lately (fixed: the oldest entry is
 * reused); returns its entry, and in *before when it was last seen (0:
 * not within the table). */
static int remember(sodnf_pipeline_t *pl, const sodnf_joints_frame_t *f, int64_t *before)
{
    int k, oldest = 0;
    for (k = 0; k < 16; k++) {
        if (pl->cand[k].seen && pl->cand[k].body == f->body_id)
            break;
        if (pl->cand[k].seen < pl->cand[oldest].seen)
            oldest = k;
    }
    *before = k < 16 ? pl->cand[k].seen : 0;
    if (k == 16)
        k = oldest;
    pl->cand[k].body = f->body_id;
    pl->cand[k].seen = f->utime;
    pl->cand[k].dist = spine_distance(f);
    return k;
}

/* Is f the followed person under a new id (sodnf/pipeline.h)? */
static int reidentified(const sodnf_pipeline_t *pl, const sodnf_joints_frame_t *f, int64_t before, int64_t timeout)
{
    const sodnf_pipeline_opts_t *o = &pl->p.opts;
    if (o->reid_gap <= 0 || !pl->have_body || f->utime - pl->body_seen < (int64_t)(o->reid_gap * 1e6) ||
        f->utime - pl->body_seen > timeout || (before && f->utime - before <= timeout))
        return 0;
    for (int j = 0; j < 16; j++) /* nobody else in view */
        if (pl->cand[j].seen && pl->cand[j].body != f->body_id && pl->cand[j].body != pl->body &&
            f->utime - pl->cand[j].seen <= timeout && pl->cand[j].seen <= f->utime)
            return 0;
    return 1;
}

/* Is f of the body we follow? May switch bodies (resetting the arm), but
 * only once the followed one is gone, or at once when it is the followed
 * person under a new id. */
static int follows(sodnf_pipeline_t *pl, const sodnf_joints_frame_t *f)
{
    const sodnf_pipeline_opts_t *o = &pl->p.opts;
    if (o->follow == SODNF_FOLLOW_ID)
        return (uint64_t)f->body_id == o->follow_id;
    if (pl->have_body && f->body_id == pl->body)
        return 1;
    int64_t timeout = (int64_t)(o->body_timeout * 1e6), before;
    int k = remember(pl, f, &before);
    if (reidentified(pl, f, before, timeout)) {
        pl->body = f->body_id; /* the same person: arm and demonstration go on */
        pl->body_seen = f->utime;
        pl->body_dist = spine_distance(f);
        pl->count[SODNF_PIPE_REIDENTIFIED]++;
        return 1;
    }
    int gone = !pl->have_body || f->utime - pl->body_seen > timeout || f->utime < pl->body_seen - timeout;
    if (o->follow == SODNF_FOLLOW_NEAREST) {
        if (!gone)
            return 0;
        /* the nearest of the bodies seen within the timeout takes over */
        for (int j = 0; j < 16; j++)
            if (j != k && pl->cand[j].seen && f->utime - pl->cand[j].seen <= timeout &&
                pl->cand[j].seen <= f->utime && pl->cand[j].dist < pl->cand[k].dist)
                return 0;
        take_over(pl, f);
        return 1;
    }
    if (!gone)
        return 0;
    take_over(pl, f);
    return 1;
}

static void clear(sodnf_pipeline_out_t *out)
{
    memset(out, 0, sizeof *out);
    out->label = "";
    out->place = -1;
    out->novelty = out->place_distance = out->novelty_score = NAN;
}

/* The types change only at a presentation: read there, and again only
 * when a checkpoint was loaded since (never on every frame). */
static void types_fresh(sodnf_pipeline_t *pl)
{
    if (pl->types && pl->types_at != pl->demo_index) {
        sodnf_types_update(pl->types, pl->places, sodnf_sol(pl->eng), pl->p.opts.places_join);
        pl->types_at = pl->demo_index;
    }
}

/* pl->raw holds a resampled vector: statistics, scaling and centring,
 * then the engine. */
static void present(sodnf_pipeline_t *pl, sodnf_pipeline_out_t *out)
{
    /* sodnf_vector_build, in its two halves, so the raw vector is kept
     * too; recognising, the statistics stay as they were learnt */
    int adapt = pl->p.opts.adapt;
    if (adapt || !pl->eng)
        sodnf_vector_observe(pl->vec, pl->raw);
    sodnf_vector_apply(pl->vec, pl->raw, pl->q);
    out->vector = pl->q;
    out->raw = pl->raw;
    if (!pl->eng)
        return;
    int r = adapt ? sodnf_present(pl->eng, pl->q, &out->centroid) : sodnf_recognise(pl->eng, pl->q, &out->centroid);
    if (r < 0) {
        pl->count[SODNF_PIPE_VECTOR_REJECTED]++;
        return;
    }
    out->presented = 1;
    out->demo_index = pl->demo_index++;
    pl->count[SODNF_PIPE_PRESENTATIONS]++;
    const sodnf_peak_t *c = &out->centroid;
    sodnf_places_out_t po;
    if (adapt)
        sodnf_places_update(pl->places, out->demo_index, c->valid, c->centre, c->region_length, &po);
    else
        sodnf_places_classify(pl->places, c->valid, c->centre, &po);
    /* the type of the place, by the weights as they are now (learnt from
     * this presentation too): stateless, so a resumed run reads the same */
    types_fresh(pl);
    out->place = sodnf_types_of(pl->types, po.place);
    out->novelty = 1 - c->fit;
    /* scored against the reference before this read joins it */
    out->novelty_score = sodnf_novelty_score(pl->novelty, out->novelty, &out->novel);
    if (adapt) {
        sodnf_novelty_add(pl->novelty, out->novelty);
        if (out->novel && pl->p.novelty.restart > 0)
            out->restarted = sodnf_restart(pl->eng, pl->p.novelty.restart) > 0;
    }
    out->place_distance = po.distance;
    out->places_changed = po.changed;
}

/* A demonstration finished: vector, then (unless skipped) the engine. */
static void finished(sodnf_pipeline_t *pl, const sodnf_segment_demo_t *whole, sodnf_pipeline_out_t *out)
{
    /* vector_share < 1: the vector of its first share only (analysis) */
    sodnf_segment_demo_t cut = *whole;
    const sodnf_segment_demo_t *d = whole;
    if (pl->p.opts.vector_share < 1 && whole->n > 2) {
        int64_t upto = whole->utime[0] +
                       (int64_t)(pl->p.opts.vector_share * (double)(whole->utime[whole->n - 1] - whole->utime[0]));
        while (cut.n > 2 && cut.utime[cut.n - 1] > upto)
            cut.n--;
        d = &cut;
    }
    pl->count[SODNF_PIPE_DEMOS]++;
    out->demo = 1;
    out->demo_utime = d->utime[d->n - 1];
    out->demo_start = d->utime[0];
    out->demo_frames = d->n;
    out->demo_body = d->body_id;
    snprintf(pl->label, sizeof pl->label, "%s", d->label);
    out->label = pl->label;
    if (pl->skip > 0) {
        /* A checkpoint already holds this vector: both its statistics and
         * what the engine learnt from it. Only find out whether it was one. */
        out->vector_reject = sodnf_vector_resample(pl->vec, d, pl->raw);
        if (out->vector_reject != SODNF_VECTOR_OK)
            pl->count[SODNF_PIPE_VECTOR_REJECTED]++;
        else {
            pl->skip--;
            out->skipped = 1;
        }
        return;
    }
    out->vector_reject = sodnf_vector_resample(pl->vec, d, pl->raw);
    if (out->vector_reject != SODNF_VECTOR_OK) {
        pl->count[SODNF_PIPE_VECTOR_REJECTED]++;
        return;
    }
    present(pl, out);
}

int sodnf_pipeline_raw(sodnf_pipeline_t *pl, const double *raw, const char *label, int64_t utime,
                       sodnf_pipeline_out_t *out)
{
    clear(out);
    if (!sodnf_vector_raw_valid(pl->vec, raw)) {
        pl->count[SODNF_PIPE_VECTOR_REJECTED]++;
        return -1;
    }
    pl->count[SODNF_PIPE_DEMOS]++;
    out->demo = 1;
    out->demo_utime = out->demo_start = utime;
    snprintf(pl->label, sizeof pl->label, "%s", label ? label : "");
    out->label = pl->label;
    memcpy(pl->raw, raw, sizeof(double) * (size_t)pl->p.eng.n_obs);
    present(pl, out);
    return 0;
}

int32_t sodnf_pipeline_type_of(sodnf_pipeline_t *pl, int32_t place)
{
    if (!pl->types)
        return place;
    types_fresh(pl);
    return sodnf_types_of(pl->types, place);
}

/* A partial read when predict_every of the open demonstration has passed
 * since the last one (its first after predict_every from its start), and
 * not while a resumed replay skips what the checkpoint holds. */
static void predict_due(sodnf_pipeline_t *pl, sodnf_pipeline_out_t *out)
{
    if (!(pl->p.opts.predict_every > 0) || !pl->eng || pl->skip > 0)
        return;
    sodnf_segment_demo_t d;
    if (!sodnf_segment_open_view(pl->seg, &d))
        return;
    int64_t every = (int64_t)(pl->p.opts.predict_every * 1e6), now = d.utime[d.n - 1];
    if (d.utime[0] != pl->pred_start) { /* another demonstration */
        pl->pred_start = d.utime[0];
        pl->pred_last = d.utime[0];
    }
    if (now - pl->pred_last < every)
        return;
    pl->pred_last = now;
    types_fresh(pl);
    int r = sodnf_predict_read(pl->vec, &d, sodnf_sol(pl->eng), pl->places, pl->types, pl->praw, pl->pq,
                               &out->prediction);
    out->predict_skipped = r < 0;
    if (r == 1) {
        out->predicted = 1;
        out->predict_start = d.utime[0];
        out->predict_index = pl->demo_index;
    }
}

void sodnf_pipeline_frame(sodnf_pipeline_t *pl, const sodnf_joints_frame_t *f, sodnf_pipeline_out_t *out)
{
    clear(out);
    pl->count[SODNF_PIPE_FRAMES]++;
    if (!follows(pl, f)) {
        pl->count[SODNF_PIPE_OTHER_BODY]++;
        return;
    }
    out->followed = 1;
    if (sodnf_arm_compute(pl->arm, f, &out->angles) < 0) {
        pl->count[SODNF_PIPE_REJECTED]++;
        return;
    }
    out->accepted = 1;
    pl->count[SODNF_PIPE_ACCEPTED]++;
    if (f->utime >= pl->body_seen)
        pl->body_seen = f->utime;
    sodnf_segment_demo_t d;
    if (sodnf_segment_frame(pl->seg, f->utime, pl->person, &out->angles, &d) == 1)
        finished(pl, &d, out);
    else
        predict_due(pl, out);
}

int sodnf_pipeline_marker(sodnf_pipeline_t *pl, int64_t utime, int64_t body_id, int event, const char *label,
                          sodnf_pipeline_out_t *out)
{
    clear(out);
    pl->count[SODNF_PIPE_MARKERS]++;
    int64_t followed = pl->p.opts.follow == SODNF_FOLLOW_ID ? (int64_t)pl->p.opts.follow_id : pl->body;
    int known = pl->p.opts.follow == SODNF_FOLLOW_ID || pl->have_body;
    if (body_id != 0 && known && body_id != followed) {
        pl->count[SODNF_PIPE_MARKERS_OTHER_BODY]++;
        return 0;
    }
    sodnf_segment_demo_t d;
    int r = sodnf_segment_marker(pl->seg, utime, event, label, &d);
    if (r < 0) {
        pl->count[SODNF_PIPE_BAD_MARKERS]++;
        return -1;
    }
    if (r == 1)
        finished(pl, &d, out);
    return 0;
}

void sodnf_pipeline_finish(sodnf_pipeline_t *pl) { sodnf_segment_finish(pl->seg); }
