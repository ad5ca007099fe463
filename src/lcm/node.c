/*
 * The daemon's node: the messages in (decoded into the pipeline) and
 * out (angles, centroids, places, field snapshots, status), the start
 * (resuming a checkpoint) and the end. Its checkpoint writer is
 * node_saver.c, its loss estimates node_losses.c.
 */
#include "node_internal.h"

#include "sodnf/error.h"

#include <errno.h>
#include <math.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sodnf/lcm/msg.h"
#include "sodnf/checkpoint.h"
#include "sodnf/hash.h"
#include "sodnf/platform.h"
#include "sodnf_arm_angles_t.h"
#include "sodnf_centroid_t.h"
#include "sodnf_field_t.h"
#include "sodnf_place_table_t.h"
#include "sodnf_prediction_t.h"
#include "sodnf_status_t.h"

void sodnf_node_set_source(sodnf_node_t *d, int64_t events, uint64_t hash)
{
    d->src.kind = SODNF_SOURCE_LOG;
    d->src.events = events;
    d->src.hash = hash;
}

void sodnf_node_resumed_source(const sodnf_node_t *d, sodnf_node_source_t *s) { *s = d->resumed_src; }

void sodnf_node_resume_other(sodnf_node_t *d)
{
    sodnf_pipeline_skip(d->pl, 0);
    d->rec_base = sodnf_pipeline_demo_index(d->pl); /* this recording starts here */
}

int64_t sodnf_node_recording_base(const sodnf_node_t *d) { return d->rec_base; }
uint64_t sodnf_node_predictions(const sodnf_node_t *d) { return d->predictions; }

/* A learner's id, until a checkpoint gives the one it was saved with: a
 * replay's from its config and seed (a replay is determined by them, its
 * outputs byte for byte), a live daemon's drawn (two daemons on one group
 * differ). Never 0, which says "unknown" (an older daemon). */
static int64_t new_learner_id(const sodnf_node_t *d)
{
    uint64_t h = SODNF_FNV_INIT;
    if (d->replay) {
        h = sodnf_fnv1a(h, d->config, strlen(d->config));
        h = sodnf_fnv1a(h, &d->pp.eng.seed, sizeof d->pp.eng.seed);
    } else {
        uint64_t r[2] = {0, 0};
        FILE *f = fopen("/dev/urandom", "rb");
        if (!f || fread(r, sizeof r[0], 1, f) != 1) { /* no entropy source: the time and the process */
            struct timespec ts;
            clock_gettime(CLOCK_REALTIME, &ts);
            r[0] = (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
            r[1] = (uint64_t)getpid();
        }
        if (f)
            fclose(f);
        h = sodnf_fnv1a(h, r, sizeof r);
    }
    int64_t id = (int64_t)(h & 0x7fffffffffffffffu); /* positive: a CSV reader reads it as it is */
    return id ? id : 1;
}

void sodnf_node_outputs_continue(sodnf_node_t *d, int64_t count, uint64_t hash)
{
    if (count < 0) /* an older checkpoint: no digest to go on from */
        return;
    d->out_count = count;
    d->out_hash = hash;
}

#define S(name, doc) \
    {#name, SODNF_CONFIG_STRING, offsetof(sodnf_node_opts_t, name), 0, 0, "", doc, NULL}
#define K(name, type, lo, hi, unit, doc) \
    {#name, type, offsetof(sodnf_node_opts_t, name), lo, hi, unit, doc, NULL}
static const sodnf_config_key_t keys[] = {
    S(skeleton_channel, "channel of skeleton_t input"),
    S(marker_channel, "channel of marker_t input"),
    S(angles_channel, "channel of arm_angles_t output"),
    S(centroid_channel, "channel of centroid_t output"),
    S(field_channel, "channel of field_t snapshots"),
    S(status_channel, "channel of status_t output"),
    S(places_channel, "channel of place_table_t output (the field's place table)"),
    S(prediction_channel, "channel of prediction_t output (the place of a movement under way)"),
    K(publish_angles, SODNF_CONFIG_BOOL, 0, 1, "", "publish the arm angles of every frame"),
    K(field_every, SODNF_CONFIG_INT, 0, 1 << 20, "steps",
      "field snapshot every this many steps, and always the last (0: none)"),
    K(field_max_rate, SODNF_CONFIG_DOUBLE, 0, 1e6, "Hz",
      "live: at most this many field snapshots per second, a presentation's last always sent (0: no limit; replays write all)"),
    K(status_every, SODNF_CONFIG_DOUBLE, 0.01, 86400, "s", "status message period"),
    {"log_demos", SODNF_CONFIG_ENUM, offsetof(sodnf_node_opts_t, log_demos), 0, 2, "",
     "a line on stderr per demonstration and a status line every log_every s: live only (auto), on, off",
     "auto|on|off"},
    K(log_every, SODNF_CONFIG_DOUBLE, 0, 86400, "s", "status line period on stderr while frames arrive (0: none)"),
    S(checkpoint, "learning state file (empty: none)"),
    K(checkpoint_every, SODNF_CONFIG_INT, 1, 1 << 30, "presentations", "checkpoint period"),
    K(checkpoint_background, SODNF_CONFIG_BOOL, 0, 1, "",
      "write checkpoints from a forked child, off the frame path (0: in place, the frame path waits)"),
    K(queue, SODNF_CONFIG_INT, 1, 1 << 20, "messages", "LCM receive queue per input channel"),
    K(rt_priority, SODNF_CONFIG_INT, 0, 99, "",
      "real-time: SCHED_FIFO at this priority (1-99; needs CAP_SYS_NICE or RLIMIT_RTPRIO); 0: normal scheduling"),
    S(cpu_affinity, "real-time: run on these CPUs only, e.g. 2 or 0,2-3 (empty: any)"),
    K(lock_memory, SODNF_CONFIG_BOOL, 0, 1, "",
      "real-time: mlockall, so no page of the daemon is paged out (needs CAP_IPC_LOCK or RLIMIT_MEMLOCK)"),
};
#undef S
#undef K

const sodnf_config_key_t *sodnf_node_opts_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}

void sodnf_node_opts_default(sodnf_node_opts_t *o)
{
    memset(o, 0, sizeof *o);
    snprintf(o->skeleton_channel, sizeof o->skeleton_channel, "%s", SODNF_MSG_CH_SKELETON);
    snprintf(o->marker_channel, sizeof o->marker_channel, "%s", SODNF_MSG_CH_MARKER);
    snprintf(o->angles_channel, sizeof o->angles_channel, "%s", SODNF_MSG_CH_ANGLES);
    snprintf(o->centroid_channel, sizeof o->centroid_channel, "%s", SODNF_MSG_CH_CENTROID);
    snprintf(o->field_channel, sizeof o->field_channel, "%s", SODNF_MSG_CH_FIELD);
    snprintf(o->status_channel, sizeof o->status_channel, "%s", SODNF_MSG_CH_STATUS);
    snprintf(o->places_channel, sizeof o->places_channel, "%s", SODNF_MSG_CH_PLACES);
    snprintf(o->prediction_channel, sizeof o->prediction_channel, "%s", SODNF_MSG_CH_PREDICTION);
    o->publish_angles = 1;
    o->field_every = 0;
    o->field_max_rate = 30;
    o->status_every = 1.0;
    o->log_demos = 0;
    o->log_every = 10;
    o->checkpoint_every = 10;
    o->checkpoint_background = 1;
    o->queue = 1000; /* 30 s of a 30 Hz tracker */
}

void sodnf_node_config_groups(sodnf_node_opts_t *o, sodnf_pipeline_params_t *p, sodnf_config_group_t g[SODNF_NODE_GROUPS])
{
    size_t n;
    const sodnf_config_key_t *k = sodnf_node_opts_keys(&n);
    g[0] = (sodnf_config_group_t){k, n, o};
    sodnf_pipeline_config_groups(p, g + 1);
}

uint64_t sodnf_node_count(const sodnf_node_t *d, int w) { return w >= 0 && w < SODNF_NODE_COUNT ? d->count[w] : 0; }
sodnf_pipeline_t *sodnf_node_pipeline(sodnf_node_t *d) { return d->pl; }
const char *sodnf_node_config_text(const sodnf_node_t *d) { return d->config; }

void publish(sodnf_node_t *d, const char *ch, int len)
{
    int r;
    if (len < 0)
        r = -1;
    else if (d->out)
        r = sodnf_msg_log_write(d->out, ch, d->now_utime, d->buf, len);
    else
        r = lcm_publish(d->lcm, ch, d->buf, len);
    d->count[r == 0 ? SODNF_NODE_PUBLISHED : SODNF_NODE_PUBLISH_FAILED]++;
    if (d->out && r != 0 && !d->outputs_failed) {
        d->outputs_failed = 1;
        fprintf(stderr, "sodnfd: writing an output to the log failed: no checkpoint from now on (it would "
                        "claim presentations whose centroids are not in the log)\n");
    }
    /* the digest a resumed replay checks its earlier outputs against */
    if (d->out && r == 0 && ch == d->o.centroid_channel) {
        d->out_count++;
        d->out_hash = sodnf_node_outputs_digest(d->out_hash, d->buf, len);
    }
}

double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void on_step(int step, const double *u, int n, void *user)
{
    sodnf_node_t *d = user;
    /* the settled field (the presentation's last step) always goes out:
     * it is the one that shows the peak */
    int last = step == d->pp.eng.c_T;
    if (d->o.field_every <= 0 || (step % d->o.field_every != 0 && !last))
        return;
    /* live, the snapshots a viewer gets are limited in rate (wall clock):
     * learning never waits for them; a replay writes them all to its log */
    if (!d->replay && d->o.field_max_rate > 0) {
        double t = wall_now();
        if (t - d->last_field_wall < 1.0 / d->o.field_max_rate && !last)
            return;
        d->last_field_wall = t;
    }
    for (int i = 0; i < n; i++)
        d->field[i] = (float)u[i];
    sodnf_field_t m = {d->now_utime, sodnf_pipeline_demo_index(d->pl), step, n, d->field};
    publish(d, d->o.field_channel, sodnf_field_t_encode(d->buf, 0, d->bufcap, &m));
}

void publish_places(sodnf_node_t *d)
{
    sodnf_places_t *pl = sodnf_pipeline_places(d->pl);
    int n = sodnf_places_count(pl);
    const sodnf_place_t *t = sodnf_places_table(pl);
    for (int i = 0; i < n; i++) {
        d->pl_id[i] = t[i].id;
        d->pl_centre[i] = t[i].centre;
        d->pl_width[i] = t[i].width;
        d->pl_count[i] = t[i].count;
        d->pl_last[i] = t[i].last;
        d->pl_active[i] = (int8_t)t[i].active;
        d->pl_type[i] = sodnf_pipeline_type_of(d->pl, t[i].id);
    }
    const sodnf_place_event_t *ev;
    int ne = sodnf_places_events(pl, &ev);
    for (int i = 0; i < ne; i++) {
        d->ev_kind[i] = (int8_t)ev[i].kind;
        d->ev_place[i] = ev[i].place;
        d->ev_other[i] = ev[i].other;
    }
    sodnf_place_table_t m = {d->places_utime, d->places_demo, sodnf_places_field_size(pl), sodnf_places_peak_width(pl),
                        n, d->pl_id, d->pl_centre, d->pl_width, d->pl_count, d->pl_last, d->pl_active, d->pl_type,
                        ne, d->ev_kind, d->ev_place, d->ev_other,
                        (int64_t)sodnf_places_total(pl, SODNF_PLACE_NEW) + (int64_t)sodnf_places_total(pl, SODNF_PLACE_SPLIT),
                        (int64_t)sodnf_places_total(pl, SODNF_PLACE_MERGE),
                        (int64_t)sodnf_places_total(pl, SODNF_PLACE_SPLIT),
                        (int64_t)sodnf_places_total(pl, SODNF_PLACE_FORGET)};
    publish(d, d->o.places_channel, sodnf_place_table_t_encode(d->buf, 0, d->bufcap, &m));
}

static void publish_outputs(sodnf_node_t *d, const sodnf_pipeline_out_t *o, int64_t body)
{
    /* one message per arm (the message is one arm's, its side says which:
     * the interface of every reader stays as it was) */
    for (int slot = 0; o->followed && d->o.publish_angles && slot < o->angles.arms; slot++) {
        const sodnf_arm_result_t *a = &o->angles;
        int base = slot * SODNF_ARM_NUM_ANGLES, r = a->arm_reject[slot];
        sodnf_arm_angles_t m;
        memset(&m, 0, sizeof m);
        m.utime = d->now_utime;
        m.body_id = body;
        m.side = (int8_t)a->side[slot];
        memcpy(m.theta, a->theta + base, sizeof m.theta);
        m.valid_mask = (int8_t)(a->valid >> base & 0x7f);
        m.held_mask = (int8_t)(a->held >> base & 0x7f);
        m.reject = (int8_t)r;
        m.reject_name = (char *)(r == SODNF_ARM_OK ? "" : sodnf_arm_reject_name(r));
        publish(d, d->o.angles_channel, sodnf_arm_angles_t_encode(d->buf, 0, d->bufcap, &m));
    }
    d->predictions_skipped += (uint64_t)o->predict_skipped;
    if (o->predicted) {
        const sodnf_predict_out_t *p = &o->prediction;
        sodnf_prediction_t m = {d->now_utime,   o->predict_index, o->predict_start,
                                (double)(d->now_utime - o->predict_start) * 1e-6,
                                p->place,       p->confidence,    p->runner_up,
                                p->runner_up_confidence,          p->share,
                                d->learner_id};
        publish(d, d->o.prediction_channel, sodnf_prediction_t_encode(d->buf, 0, d->bufcap, &m));
        d->predictions++;
        /* since when the prediction has been what it is now: at the end,
         * the lead a robot had, if it was right */
        if (p->place != d->pred_place || o->predict_start != d->pred_demo_start) {
            d->pred_place = p->place;
            d->pred_since = d->now_utime;
            d->pred_demo_start = o->predict_start;
        }
    }
    if (o->presented) {
        const sodnf_peak_t *c = &o->centroid;
        sodnf_centroid_t m = {o->demo_utime, o->demo_index, (char *)o->label,
                              d->pp.eng.n_som, c->valid, c->centre, c->weighted,
                              c->region_length, c->num_regions, c->peak,
                              o->place, o->novelty, o->place_distance, o->novelty_score, o->novel,
                              d->learner_id};
        publish(d, d->o.centroid_channel, sodnf_centroid_t_encode(d->buf, 0, d->bufcap, &m));
        if (o->places_changed) {
            d->places_utime = o->demo_utime;
            d->places_demo = o->demo_index;
            publish_places(d);
        }
        /* recognising learns nothing: the checkpoint stays as loaded */
        if (d->o.checkpoint[0] && d->pp.opts.adapt &&
            (++d->since_checkpoint >= d->o.checkpoint_every || d->save_due)) {
            checkpoint_now(d, d->o.checkpoint_background, "; learning goes on");
            if (!d->save_due)
                d->since_checkpoint = 0;
        }
    }
}

void sodnf_node_destroy(sodnf_node_t *d)
{
    if (!d)
        return;
    reap(d, 1);
    sodnf_checkpoint_unlock(d->lock_fd);
    sodnf_pipeline_destroy(d->pl);
    free(d->config);
    free(d->buf);
    free(d->field);
    free(d->pl_id);
    free(d->pl_centre);
    free(d->pl_width);
    free(d->pl_count);
    free(d->pl_last);
    free(d->pl_active);
    free(d->pl_type);
    free(d->ev_kind);
    free(d->ev_place);
    free(d->ev_other);
    free(d->snap);
    free(d);
}

static void on_raw(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    sodnf_node_handle(user, channel, rbuf->data, (int)rbuf->data_size);
}

sodnf_node_t *sodnf_node_create(const sodnf_node_opts_t *o, const sodnf_pipeline_params_t *p, lcm_t *lcm,
                        lcm_eventlog_t *out, int replay, char *err, size_t errlen)
{
    /* errno says the kind on NULL (sodnf/error.h): SODNF_ECONFIG for a
     * refused configuration, EBUSY for a checkpoint another process holds */
    if (sodnf_config_check_ranges(keys, sizeof keys / sizeof keys[0], o, err, errlen) < 0) {
        errno = SODNF_ECONFIG;
        return NULL;
    }
    if (!o->skeleton_channel[0] || !o->marker_channel[0]) {
        snprintf(err, errlen, "skeleton_channel, marker_channel: must not be empty");
        errno = SODNF_ECONFIG;
        return NULL;
    }
    /* one channel for two kinds of message would feed markers to the
     * skeleton decoder and back: every message would be refused */
    const char *chans[] = {o->skeleton_channel, o->marker_channel, o->angles_channel,   o->centroid_channel,
                           o->field_channel,    o->status_channel, o->places_channel, o->prediction_channel};
    static const char *names[] = {"skeleton_channel", "marker_channel", "angles_channel",   "centroid_channel",
                                  "field_channel",    "status_channel", "places_channel", "prediction_channel"};
    for (int a = 0; a < 8; a++)
        for (int b = a + 1; b < 8; b++)
            if (!strcmp(chans[a], chans[b])) {
                snprintf(err, errlen, "%s and %s are both '%s': every channel needs its own name",
                         names[a], names[b], chans[a]);
                errno = SODNF_ECONFIG;
                return NULL;
            }
    sodnf_node_t *d = calloc(1, sizeof *d);
    int fail_errno = ENOMEM;
    if (!d) {
        snprintf(err, errlen, "out of memory");
        errno = ENOMEM;
        return NULL;
    }
    d->o = *o;
    d->lock_fd = -1;
    d->src.kind = replay ? SODNF_SOURCE_LOG : SODNF_SOURCE_LIVE;
    d->pp = *p;
    if (!p->opts.learn) {
        snprintf(err, errlen, "learn = 0: the daemon always learns (sodnf-angles gives the angles, "
                              "demonstrations and vectors without learning)");
        free(d);
        errno = SODNF_ECONFIG;
        return NULL;
    }
    d->lcm = lcm;
    d->out = out;
    d->replay = replay;
    d->last_status_utime = INT64_MIN;
    errno = 0;
    if (!(d->pl = sodnf_pipeline_create(&d->pp, err, errlen))) {
        /* its refusals are of parameter values; only allocation is not */
        fail_errno = errno == ENOMEM ? ENOMEM : SODNF_ECONFIG;
        goto fail;
    }
    /* one owner per checkpoint, for the node's lifetime */
    if (o->checkpoint[0] && (d->lock_fd = sodnf_checkpoint_lock(o->checkpoint, err, errlen)) < 0) {
        fail_errno = errno;
        goto fail;
    }
    d->pp = *sodnf_pipeline_params(d->pl); /* with n_obs filled in */
    sodnf_node_opts_t oc = d->o;
    sodnf_pipeline_params_t pc = d->pp;
    sodnf_config_group_t g[SODNF_NODE_GROUPS];
    sodnf_node_config_groups(&oc, &pc, g);
    size_t need = sodnf_config_snprint(NULL, 0, g, SODNF_NODE_GROUPS) + 1;
    d->config = malloc(need);
    int n_som = d->pp.eng.n_som, cap = d->pp.places.capacity;
    /* the place table's events: two a mode (forget, new), one a place */
    int ncap_ev = 2 * (n_som / 2 + 1) + cap;
    d->bufcap = 4096 + (int)need + 4 * n_som + 8 * SODNF_SEGMENT_LABEL_MAX + 41 * cap + 9 * ncap_ev;
    d->buf = malloc((size_t)d->bufcap);
    d->field = malloc(sizeof(float) * (size_t)n_som);
    d->pl_id = malloc(sizeof(int32_t) * (size_t)cap);
    d->pl_centre = malloc(sizeof(double) * (size_t)cap);
    d->pl_width = malloc(sizeof(double) * (size_t)cap);
    d->pl_count = malloc(sizeof(int64_t) * (size_t)cap);
    d->pl_last = malloc(sizeof(int64_t) * (size_t)cap);
    d->pl_active = malloc((size_t)cap);
    d->pl_type = malloc(sizeof(int32_t) * (size_t)cap);
    d->ev_kind = malloc((size_t)ncap_ev);
    d->ev_place = malloc(sizeof(int32_t) * (size_t)ncap_ev);
    d->ev_other = malloc(sizeof(int32_t) * (size_t)ncap_ev);
    d->places_demo = -1;
    d->out_hash = SODNF_FNV_INIT;
    if (!d->config || !d->buf || !d->field || !d->pl_id || !d->pl_centre || !d->pl_width || !d->pl_count ||
        !d->pl_last || !d->pl_active || !d->pl_type || !d->ev_kind || !d->ev_place || !d->ev_other) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    sodnf_config_snprint(d->config, need, g, SODNF_NODE_GROUPS);
    d->learner_id = new_learner_id(d);
    if (o->checkpoint[0]) {
        d->snap_cap = sodnf_checkpoint_size_max(d->pl, EXTRA_N);
        if (!(d->snap = malloc(d->snap_cap))) {
            snprintf(err, errlen, "out of memory (a checkpoint snapshot of %zu bytes)", d->snap_cap);
            goto fail;
        }
        /* a writer child does not share what learning writes: no
         * copy-on-write for the daemon while it runs */
        if (o->checkpoint_background)
            sodnf_sol_keep_from_children(sodnf_sol(sodnf_pipeline_engine(d->pl)), 1);
    }
    sodnf_set_step_hook(sodnf_pipeline_engine(d->pl), on_step, d);
    if (lcm) {
        lcm_subscription_t *s1 = lcm_subscribe(lcm, o->skeleton_channel, on_raw, d);
        lcm_subscription_t *s2 = lcm_subscribe(lcm, o->marker_channel, on_raw, d);
        if (!s1 || !s2) {
            snprintf(err, errlen, "cannot subscribe to %s / %s", o->skeleton_channel,
                     o->marker_channel);
            goto fail;
        }
        /* refuse rather than grow: LCM drops what does not fit */
        lcm_subscription_set_queue_capacity(s1, o->queue);
        lcm_subscription_set_queue_capacity(s2, o->queue);
    }
    return d;
fail:
    sodnf_node_destroy(d);
    errno = fail_errno;
    return NULL;
}

int sodnf_node_resume(sodnf_node_t *d, int fresh, int *resumed, char *err, size_t errlen)
{
    *resumed = 0;
    if (!d->o.checkpoint[0] || fresh)
        return 0;
    uint64_t extra[EXTRA_N];
    int nx = EXTRA_N;
    int r = sodnf_checkpoint_load(d->o.checkpoint, d->pl, !d->replay, extra, &nx, err, errlen);
    if (r == SODNF_CHECKPOINT_MISSING)
        return 0; /* first run */
    if (r < 0)
        return -1;
    *resumed = 1;
    memset(&d->resumed_src, 0, sizeof d->resumed_src);
    d->resumed_src.out_count = -1;
    if (nx >= SODNF_NODE_COUNT + 3) {
        d->resumed_src.kind = (int)extra[SODNF_NODE_COUNT];
        d->resumed_src.events = (int64_t)extra[SODNF_NODE_COUNT + 1];
        d->resumed_src.hash = extra[SODNF_NODE_COUNT + 2];
    }
    if (nx >= SODNF_NODE_COUNT + 5) {
        d->resumed_src.out_count = (int64_t)extra[SODNF_NODE_COUNT + 3];
        d->resumed_src.out_hash = extra[SODNF_NODE_COUNT + 4];
    }
    int64_t learnt = sodnf_pipeline_demo_index(d->pl);
    d->rec_base = nx >= SODNF_NODE_COUNT + 6 ? (int64_t)extra[SODNF_NODE_COUNT + 5] : 0;
    /* the learner goes on as itself (an older checkpoint: the id made at create) */
    if (nx >= SODNF_NODE_COUNT + 7 && extra[SODNF_NODE_COUNT + 6] != 0)
        d->learner_id = (int64_t)(extra[SODNF_NODE_COUNT + 6] & 0x7fffffffffffffffu);
    if (d->rec_base < 0 || d->rec_base > learnt) { /* an invariant of every checkpoint this node writes */
        snprintf(err, errlen, "checkpoint %s: damaged: its recording began at presentation %" PRId64
                 ", after the %" PRId64 " it holds", d->o.checkpoint, d->rec_base, learnt);
        errno = SODNF_EDAMAGED;
        *resumed = 0;
        return -1;
    }
    /* the log is read again from its start, and what was learnt from it
     * (not what came before it, from another recording) is skipped;
     * recognising, every demonstration is presented (nothing of it is in
     * the checkpoint) */
    if (d->replay && d->pp.opts.adapt)
        sodnf_pipeline_skip(d->pl, learnt - d->rec_base);
    /* a live daemon goes on counting where it stopped (its pipeline
     * counters too: restore_counters above); a replay counts its own run
     * (a recognition replay writes its own outputs: the learning run's
     * publications and checkpoints are not its own) */
    if (!d->replay)
        memcpy(d->count, extra, sizeof(uint64_t) * (size_t)(nx < SODNF_NODE_COUNT ? nx : SODNF_NODE_COUNT));
    memcpy(d->base_count, d->count, sizeof d->base_count);
    sodnf_pipeline_counts_get(d->pl, d->base_pipe);
    return 0;
}

static void replay_status(sodnf_node_t *d, int64_t utime);

static int saying(const sodnf_node_t *d)
{
    return d->o.log_demos == 1 || (d->o.log_demos == 0 && !d->replay);
}

/* One line per demonstration on stderr: what a person at the robot reads. */
static void say_demo(sodnf_node_t *d, const sodnf_pipeline_out_t *o, double took)
{
    if (!o->demo || !saying(d))
        return;
    char safe[96];
    const char *label = o->label && o->label[0] ? o->label : "auto";
    snprintf(safe, sizeof safe, "%s", label);
    for (char *c = safe; *c; c++)
        if ((unsigned char)*c < 0x20 || *c == 0x7f)
            *c = '?';
    double dur = (o->demo_utime - o->demo_start) * 1e-6;
    if (o->presented) {
        /* which movement type, and whether it is new: what the robot saw */
        char what[192], nov[128], evs[160] = "";
        sodnf_novelty_say(nov, sizeof nov, o->novel, o->novelty_score, o->novelty, o->place_distance);
        if (o->place >= 0)
            snprintf(what, sizeof what, "place %d (%s)", (int)o->place, nov);
        else
            snprintf(what, sizeof what, "no place (%s)", nov);
        if (o->places_changed) {
            const sodnf_place_event_t *ev;
            int ne = sodnf_places_events(sodnf_pipeline_places(d->pl), &ev);
            size_t len = 0;
            for (int i = 0; i < ne && len + 40 < sizeof evs; i++) {
                int w = 0;
                switch (ev[i].kind) {
                case SODNF_PLACE_NEW: w = snprintf(evs + len, sizeof evs - len, "; new place %d", (int)ev[i].place); break;
                case SODNF_PLACE_SPLIT:
                    w = snprintf(evs + len, sizeof evs - len, "; place %d split from %d", (int)ev[i].place, (int)ev[i].other);
                    break;
                case SODNF_PLACE_MERGE:
                    w = snprintf(evs + len, sizeof evs - len, "; place %d merged into %d", (int)ev[i].place, (int)ev[i].other);
                    break;
                default: w = snprintf(evs + len, sizeof evs - len, "; place %d forgotten", (int)ev[i].place); break;
                }
                len += w > 0 ? (size_t)w : 0;
            }
        }
        /* what the partial reads said before the end: the lead a robot had */
        char lead[96] = "";
        if (d->pred_demo_start == o->demo_start && d->predictions > 0) {
            if (d->pred_place == o->place && o->place >= 0)
                snprintf(lead, sizeof lead, "; predicted %.2f s before the end",
                         (double)(o->demo_utime - d->pred_since) * 1e-6);
            else
                snprintf(lead, sizeof lead, "; predicted place %d at the end", (int)d->pred_place);
        }
        fprintf(stderr, "sodnfd: demo %" PRId64 " %s body %" PRId64 ": %d frames, %.2f s -> centroid %s%.1f, "
                        "region %d, peak %.2f, %s%s%s%s, presented in %.1f ms\n",
                o->demo_index, safe, o->demo_body, o->demo_frames, dur, o->centroid.valid ? "" : "(no valid peak) ",
                o->centroid.centre, o->centroid.region_length, o->centroid.peak, what, evs, lead,
                o->restarted ? "; its neurons learn anew (novelty_restart)" : "", took * 1e3);
    }
    else if (o->skipped)
        fprintf(stderr, "sodnfd: demo %s body %" PRId64 ": %d frames, %.2f s: already in the checkpoint\n", safe,
                o->demo_body, o->demo_frames, dur);
    else
        fprintf(stderr, "sodnfd: demo %s body %" PRId64 ": %d frames, %.2f s: no vector (%s)\n", safe, o->demo_body,
                o->demo_frames, dur, sodnf_vector_reject_name(o->vector_reject));
}

/* A demonstration the segmenter dropped while markers cut them, and the
 * moment the first marker takes over from the hand speed (auto): said on
 * the demonstration line's stream, so a person at the robot sees why a
 * marked movement gave no answer. */
static void say_segments(sodnf_node_t *d)
{
    static const struct {
        int reason;
        const char *why;
    } drops[] = {
        {SODNF_SEGMENT_TOO_SHORT, "too short (fewer than min_frames frames, or under min_duration)"},
        {SODNF_SEGMENT_TOO_LONG, "too long (more than max_frames frames, or over max_duration)"},
        {SODNF_SEGMENT_START_WHILE_OPEN, "a START came while it was open"},
        {SODNF_SEGMENT_BODY_LOST, "the followed person was lost"},
        {SODNF_SEGMENT_GAP, "its frames stopped for more than max_gap"},
        {SODNF_SEGMENT_SUPERSEDED, "the first marker took over from the hand speed"},
        {SODNF_SEGMENT_CANCELLED, "a CANCEL marker took it back"},
    };
    const sodnf_segment_t *sg = sodnf_pipeline_segment(d->pl);
    int markers = sodnf_segment_by_markers(sg), say = saying(d);
    if (markers && !d->markers_said && d->pp.seg.mode == SODNF_SEGMENT_AUTO && say)
        fprintf(stderr, "sodnfd: the first marker: demonstrations are cut by START and END markers from now on "
                        "(segment_mode auto; the hand speed no longer cuts them)\n");
    d->markers_said = markers;
    for (size_t i = 0; i < sizeof drops / sizeof drops[0]; i++) {
        int r = drops[i].reason;
        uint64_t c = sodnf_segment_count(sg, r);
        if (c > d->seg_said[r] && say && (markers || r == SODNF_SEGMENT_SUPERSEDED))
            fprintf(stderr, "sodnfd: a demonstration dropped, nothing presented: %s\n", drops[i].why);
        d->seg_said[r] = c;
    }
}

void sodnf_node_handle(sodnf_node_t *d, const char *channel, const void *data, int len)
{
    sodnf_pipeline_out_t o;
    if (d->saver > 0)
        reap(d, 0);
    if (strcmp(channel, d->o.skeleton_channel) == 0) {
        sodnf_joints_frame_t f;
        int s = sodnf_msg_decode_frame(data, len, &f);
        if (s != SODNF_MSG_OK) {
            d->count[SODNF_NODE_MSG_BASE + s]++;
            return;
        }
        replay_status(d, f.utime);
        d->now_utime = f.utime;
        double t0 = wall_now();
        sodnf_pipeline_frame(d->pl, &f, &o);
        if (o.followed)
            count_gaps(d, f.utime, f.body_id);
        say_demo(d, &o, wall_now() - t0);
        say_segments(d);
        publish_outputs(d, &o, f.body_id);
    } else if (strcmp(channel, d->o.marker_channel) == 0) {
        int64_t utime, body;
        int event;
        char label[SODNF_SEGMENT_LABEL_MAX + 1];
        int s = sodnf_msg_decode_marker(data, len, &utime, &body, &event, label, sizeof label);
        if (s != SODNF_MSG_OK) {
            d->count[SODNF_NODE_MSG_BASE + s]++;
            return;
        }
        replay_status(d, utime);
        d->now_utime = utime;
        double t0 = wall_now();
        sodnf_pipeline_marker(d->pl, utime, body, event, label, &o);
        say_demo(d, &o, wall_now() - t0);
        say_segments(d);
        publish_outputs(d, &o, body);
    } else
        return;
}

/* Replay: status by log time, before the message it is due at, so the
 * config is the first thing in the output log. */
static void replay_status(sodnf_node_t *d, int64_t utime)
{
    if (!d->replay)
        return;
    if (d->last_status_utime == INT64_MIN ||
        utime - d->last_status_utime >= (int64_t)(d->o.status_every * 1e6)) {
        d->now_utime = utime;
        d->last_status_utime = utime;
        publish_status(d);
    }
}

void sodnf_node_tick(sodnf_node_t *d, double now)
{
    reap(d, 0);
    if (d->last_status_wall == 0 || now - d->last_status_wall >= d->o.status_every) {
        d->last_status_wall = now;
        publish_status(d);
    }
    /* a status line on stderr while traffic flows: the status message's figures */
    uint64_t fr = sodnf_pipeline_count(d->pl, SODNF_PIPE_FRAMES);
    if (saying(d) && d->o.log_every > 0 && fr != d->last_line_frames &&
        (d->last_line_wall == 0 || now - d->last_line_wall >= d->o.log_every)) {
        d->last_line_wall = now;
        d->last_line_frames = fr;
        sodnf_node_print_counters(d, stderr);
    }
}

int sodnf_node_finish(sodnf_node_t *d, int save)
{
    sodnf_pipeline_finish(d->pl);
    reap(d, 1);
    int rc = 0;
    /* what a stop keeps: said every time, so that nobody has to guess
     * after a Ctrl-C */
    char last[160] = "";
    if (d->ck_wall > 0)
        snprintf(last, sizeof last, "; the one before was written %.0f s ago, at %" PRId64 " presentations",
                 wall_now() - d->ck_wall, d->ck_demo);
    if (save && d->o.checkpoint[0] && d->pp.opts.adapt && !sodnf_pipeline_skipping(d->pl)) {
        uint64_t before = d->count[SODNF_NODE_CHECKPOINTS];
        checkpoint_now(d, 0, "");
        if (d->count[SODNF_NODE_CHECKPOINTS] == before) {
            rc = -1;
            if (d->outputs_failed)
                fprintf(stderr, "sodnfd: no final checkpoint: an output could not be written (%s is as the last "
                                "checkpoint before that left it%s)\n", d->o.checkpoint, last);
            else if (last[0])
                fprintf(stderr, "sodnfd: the final checkpoint was not written; %s holds the last one%s\n",
                        d->o.checkpoint, last);
        } else
            fprintf(stderr, "sodnfd: checkpoint written to %s (%" PRId64 " presentations%s)\n", d->o.checkpoint,
                    sodnf_pipeline_demo_index(d->pl), last);
    } else if (!d->o.checkpoint[0] && d->pp.opts.adapt && sodnf_pipeline_demo_index(d->pl) > 0)
        fprintf(stderr, "sodnfd: no checkpoint: what was learnt (%" PRId64 " presentations) is not kept "
                        "(--checkpoint FILE keeps it)\n", sodnf_pipeline_demo_index(d->pl));
    else if (d->o.checkpoint[0] && !save)
        fprintf(stderr, "sodnfd: no final checkpoint (the input was damaged); %s holds %s\n", d->o.checkpoint,
                last[0] ? last + 2 : "what it held before this run");
    publish_status(d);
    return rc;
}

uint64_t sodnf_node_outputs_digest(uint64_t h, const void *data, int len)
{
    return sodnf_fnv1a(h, data, (size_t)(len > 0 ? len : 0));
}
