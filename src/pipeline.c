#include "sodnf/pipeline.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct pipeline {
    pipeline_params_t p;
    arm_t *arm;
    segment_t *seg;
    vector_t *vec;
    sodnf_t *eng;
    float *q;    /* n_obs */
    double *raw; /* n_obs */
    int have_body;
    int64_t body, body_seen; /* followed body, utime of its last accepted frame */
    double body_dist;
    int64_t demo_index, skip;
    char label[SEGMENT_LABEL_MAX];
    uint64_t count[PIPE_COUNT];
};

static const config_key_t keys[] = {
    {"follow", CONFIG_ENUM, offsetof(pipeline_opts_t, follow), 0, 2, "",
     "which body to follow", "first|nearest|id"},
    {"follow_id", CONFIG_U64, offsetof(pipeline_opts_t, follow_id), 0, 0, "",
     "body id to follow with follow = id", NULL},
    {"body_timeout", CONFIG_DOUBLE, offsetof(pipeline_opts_t, body_timeout), 0, 3600, "s",
     "switch bodies after the followed one is gone this long", NULL},
    {"learn", CONFIG_BOOL, offsetof(pipeline_opts_t, learn), 0, 1, "",
     "present demonstrations to the engine", NULL},
};

static const char *names[PIPE_COUNT] = {"frames",      "accepted",        "rejected",
                                        "other_body",  "markers",         "bad_markers",
                                        "demonstrations", "vector_rejected", "presentations"};

const char *pipeline_counter_name(int c) { return c >= 0 && c < PIPE_COUNT ? names[c] : "?"; }
uint64_t pipeline_count(const pipeline_t *pl, int c)
{
    return c >= 0 && c < PIPE_COUNT ? pl->count[c] : 0;
}
const config_key_t *pipeline_opts_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}
const pipeline_params_t *pipeline_params(const pipeline_t *pl) { return &pl->p; }
arm_t *pipeline_arm(pipeline_t *pl) { return pl->arm; }
segment_t *pipeline_segment(pipeline_t *pl) { return pl->seg; }
vector_t *pipeline_vector(pipeline_t *pl) { return pl->vec; }
sodnf_t *pipeline_engine(pipeline_t *pl) { return pl->eng; }
int64_t pipeline_demo_index(const pipeline_t *pl) { return pl->demo_index; }
void pipeline_set_demo_index(pipeline_t *pl, int64_t n) { pl->demo_index = n; }
void pipeline_skip(pipeline_t *pl, int64_t n) { pl->skip = n; }
int64_t pipeline_skipping(const pipeline_t *pl) { return pl->skip; }
void pipeline_counts_get(const pipeline_t *pl, uint64_t out[PIPE_COUNT])
{
    memcpy(out, pl->count, sizeof pl->count);
}
void pipeline_counts_set(pipeline_t *pl, const uint64_t in[PIPE_COUNT])
{
    memcpy(pl->count, in, sizeof pl->count);
}

void pipeline_params_default(pipeline_params_t *p)
{
    p->opts.follow = FOLLOW_FIRST;
    p->opts.follow_id = 0;
    p->opts.body_timeout = 2.0;
    p->opts.learn = 1;
    arm_params_default(&p->arm);
    segment_params_default(&p->seg);
    vector_params_default(&p->vec);
    sodnf_params_default(&p->eng);
}

void pipeline_config_groups(pipeline_params_t *p, config_group_t g[PIPELINE_GROUPS])
{
    size_t n;
    const config_key_t *k;
    k = pipeline_opts_keys(&n);
    g[0] = (config_group_t){k, n, &p->opts};
    k = arm_params_keys(&n);
    g[1] = (config_group_t){k, n, &p->arm};
    k = segment_params_keys(&n);
    g[2] = (config_group_t){k, n, &p->seg};
    k = vector_params_keys(&n);
    g[3] = (config_group_t){k, n, &p->vec};
    k = sodnf_params_keys(&n);
    g[4] = (config_group_t){k, n, &p->eng};
}

void pipeline_destroy(pipeline_t *pl)
{
    if (!pl)
        return;
    arm_destroy(pl->arm);
    segment_destroy(pl->seg);
    vector_destroy(pl->vec);
    sodnf_destroy(pl->eng);
    free(pl->q);
    free(pl->raw);
    free(pl);
}

pipeline_t *pipeline_create(const pipeline_params_t *p, char *err, size_t errlen)
{
    if (config_check_ranges(keys, sizeof keys / sizeof keys[0], &p->opts, err, errlen) < 0)
        return NULL;
    pipeline_t *pl = calloc(1, sizeof *pl);
    if (!pl) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    pl->p = *p;
    if (!(pl->arm = arm_create(&p->arm, err, errlen)) ||
        !(pl->seg = segment_create(&p->seg, err, errlen)) ||
        !(pl->vec = vector_create(&p->vec, err, errlen)))
        goto fail;
    pl->p.eng.n_obs = vector_n_obs(pl->vec);
    if (p->opts.learn && !(pl->eng = sodnf_create(&pl->p.eng, err, errlen)))
        goto fail;
    pl->q = malloc(sizeof(float) * (size_t)pl->p.eng.n_obs);
    pl->raw = malloc(sizeof(double) * (size_t)pl->p.eng.n_obs);
    if (!pl->q || !pl->raw) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    return pl;
fail:
    pipeline_destroy(pl);
    return NULL;
}

static double spine_distance(const joints_frame_t *f)
{
    const joint_set_t *set = joints_get(f->joint_set);
    if (!set)
        return INFINITY;
    const float *p = f->position[set->arm[0].spine_mid];
    double d = sqrt((double)p[0] * p[0] + (double)p[1] * p[1] + (double)p[2] * p[2]);
    return isfinite(d) ? d : INFINITY;
}

/* Is f of the body we follow? May switch bodies (resetting the arm). */
static int follows(pipeline_t *pl, const joints_frame_t *f)
{
    const pipeline_opts_t *o = &pl->p.opts;
    if (o->follow == FOLLOW_ID)
        return (uint64_t)f->body_id == o->follow_id;
    if (pl->have_body && f->body_id == pl->body)
        return 1;
    int gone = !pl->have_body ||
               (f->utime - pl->body_seen) > (int64_t)(o->body_timeout * 1e6) ||
               f->utime < pl->body_seen;
    int nearer = o->follow == FOLLOW_NEAREST && !segment_is_open(pl->seg) &&
                 spine_distance(f) < pl->body_dist - 0.2;
    if (gone || nearer) {
        pl->have_body = 1;
        pl->body = f->body_id;
        pl->body_seen = f->utime;
        pl->body_dist = spine_distance(f);
        arm_reset(pl->arm);
        return 1;
    }
    return 0;
}

static void clear(pipeline_out_t *out)
{
    memset(out, 0, sizeof *out);
    out->label = "";
}

/* A demonstration finished: vector, then (unless skipped) the engine. */
static void finished(pipeline_t *pl, const segment_demo_t *d, pipeline_out_t *out)
{
    pl->count[PIPE_DEMOS]++;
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
        out->vector_reject = vector_resample(pl->vec, d, pl->raw);
        if (out->vector_reject != VECTOR_OK)
            pl->count[PIPE_VECTOR_REJECTED]++;
        else {
            pl->skip--;
            out->skipped = 1;
        }
        return;
    }
    out->vector_reject = vector_resample(pl->vec, d, pl->raw);
    if (out->vector_reject != VECTOR_OK) {
        pl->count[PIPE_VECTOR_REJECTED]++;
        return;
    }
    /* vector_build, in its two halves, so the raw vector is kept too */
    vector_observe(pl->vec, pl->raw);
    vector_apply(pl->vec, pl->raw, pl->q);
    out->vector = pl->q;
    out->raw = pl->raw;
    if (!pl->eng)
        return;
    if (sodnf_present(pl->eng, pl->q, &out->centroid) < 0) {
        pl->count[PIPE_VECTOR_REJECTED]++;
        return;
    }
    out->presented = 1;
    out->demo_index = pl->demo_index++;
    pl->count[PIPE_PRESENTATIONS]++;
}

int pipeline_frame(pipeline_t *pl, const joints_frame_t *f, pipeline_out_t *out)
{
    clear(out);
    pl->count[PIPE_FRAMES]++;
    if (!follows(pl, f)) {
        pl->count[PIPE_OTHER_BODY]++;
        return 0;
    }
    out->followed = 1;
    if (arm_compute(pl->arm, f, &out->angles) < 0) {
        pl->count[PIPE_REJECTED]++;
        return 0;
    }
    out->accepted = 1;
    pl->count[PIPE_ACCEPTED]++;
    if (f->utime >= pl->body_seen)
        pl->body_seen = f->utime;
    if (pl->p.opts.follow == FOLLOW_NEAREST)
        pl->body_dist = spine_distance(f);
    segment_demo_t d;
    if (segment_frame(pl->seg, f->utime, f->body_id, &out->angles, &d) == 1)
        finished(pl, &d, out);
    return 0;
}

int pipeline_marker(pipeline_t *pl, int64_t utime, int event, const char *label,
                    pipeline_out_t *out)
{
    clear(out);
    pl->count[PIPE_MARKERS]++;
    segment_demo_t d;
    int r = segment_marker(pl->seg, utime, event, label, &d);
    if (r < 0) {
        pl->count[PIPE_BAD_MARKERS]++;
        return -1;
    }
    if (r == 1)
        finished(pl, &d, out);
    return 0;
}

void pipeline_finish(pipeline_t *pl) { segment_finish(pl->seg); }
