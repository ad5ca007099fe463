#ifndef SODNF_LCM_NODE_H
#define SODNF_LCM_NODE_H
/*
 * The daemon's message handling, apart from its event loop (tools/sodnfd.c)
 * so that tests drive it in-process over memq://.
 *
 * In: skeleton_t and marker_t, decoded without allocation (markers free
 * their label at once). Every message that cannot be used is counted by
 * why (msg.* counters) and otherwise ignored; the daemon keeps running.
 * Out: arm_angles_t per frame of the followed body, centroid_t per
 * presentation (with its place and novelty), places_t after every
 * presentation that changed the place table and with every status,
 * field_t snapshots every field_every steps, status_t every status_every
 * seconds (of wall time live, of log time in replay, so that replays are
 * reproducible) and at exit. With adapt = 0 (recognition) nothing is
 * learnt, so no checkpoint is written: the loaded one stays as it was. Everything is encoded into
 * buffers allocated at create and published with lcm_publish, or written
 * to an event log in replay.
 */
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <stdio.h>

#include "sodnf/config.h"
#include "sodnf/pipeline.h"
#include "sodnf/lcm/msg.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    char skeleton_channel[SODNF_CONFIG_STRING_MAX];
    char marker_channel[SODNF_CONFIG_STRING_MAX];
    char angles_channel[SODNF_CONFIG_STRING_MAX];
    char centroid_channel[SODNF_CONFIG_STRING_MAX];
    char field_channel[SODNF_CONFIG_STRING_MAX];
    char status_channel[SODNF_CONFIG_STRING_MAX];
    char places_channel[SODNF_CONFIG_STRING_MAX];
    char prediction_channel[SODNF_CONFIG_STRING_MAX];
    int publish_angles;   /* one arm_angles_t per frame of the followed body */
    int field_every;      /* steps between field snapshots; 0: none */
    double field_max_rate; /* live: snapshots per second at most (0: any) */
    double status_every;  /* s between status messages */
    int log_demos;        /* 0 auto (live only), 1 on, 2 off: a stderr line per demonstration */
    double log_every;     /* s between status lines on stderr while frames arrive; 0: none */
    char checkpoint[SODNF_CONFIG_STRING_MAX]; /* "" = none */
    int checkpoint_every; /* presentations between checkpoints */
    int checkpoint_background; /* written by a forked child, off the frame path */
    int queue;            /* LCM receive queue per subscription, messages */
    /* real-time: applied by the program (tools/sodnfd.c) after everything
     * is allocated; the node itself never reads them */
    int rt_priority;      /* SCHED_FIFO priority 1..99, 0: the normal scheduler */
    char cpu_affinity[SODNF_CONFIG_STRING_MAX]; /* CPUs "0,2-3", "": any */
    int lock_memory;      /* mlockall(current and future): no page faults to disk */
} sodnf_node_opts_t;

enum {
    SODNF_NODE_PUBLISHED = 0,
    SODNF_NODE_PUBLISH_FAILED,
    SODNF_NODE_CHECKPOINTS,
    SODNF_NODE_CHECKPOINT_FAILED,
    SODNF_NODE_MSG_BASE /* + sodnf_msg_status_t: bad messages by kind */
};
#define SODNF_NODE_COUNT (SODNF_NODE_MSG_BASE + SODNF_MSG_BAD_COUNT)

/* What a node learns from, recorded in its checkpoints: live input, or
 * the first `events` events of a replayed log whose bytes hash to `hash`
 * (sodnf_log_hash). UNKNOWN: a checkpoint from before this was recorded. */
enum { SODNF_SOURCE_UNKNOWN = 0, SODNF_SOURCE_LIVE = 1, SODNF_SOURCE_LOG = 2 };
typedef struct {
    int kind;
    int64_t events;
    uint64_t hash;
    /* the centroid outputs the run had written when it saved: their count
     * (-1: not recorded, an older checkpoint) and FNV-1a digest of the
     * encoded messages in order (sodnf_node_outputs_digest) */
    int64_t out_count;
    uint64_t out_hash;
} sodnf_node_source_t;

typedef struct sodnf_node sodnf_node_t;

void sodnf_node_opts_default(sodnf_node_opts_t *o);
const sodnf_config_key_t *sodnf_node_opts_keys(size_t *n);

/* Config groups: the daemon's own keys, then the pipeline's. */
#define SODNF_NODE_GROUPS (1 + SODNF_PIPELINE_GROUPS)
void sodnf_node_config_groups(sodnf_node_opts_t *o, sodnf_pipeline_params_t *p, sodnf_config_group_t g[SODNF_NODE_GROUPS]);

/* lcm: where it subscribes (and publishes, if out is NULL). out: an event
 * log to write every output to instead (replay). replay: status and
 * checkpoint timing by log time; a checkpoint on resume means "skip what
 * it holds". */
sodnf_node_t *sodnf_node_create(const sodnf_node_opts_t *o, const sodnf_pipeline_params_t *p, lcm_t *lcm,
                        lcm_eventlog_t *out, int replay, char *err, size_t errlen);
void sodnf_node_destroy(sodnf_node_t *d);

/* Load the checkpoint if there is one (unless fresh). 0: resumed or
 * nothing to resume (*resumed says which), -1: refused, err says why. */
/* Loads the checkpoint (none, or --fresh: nothing). -1 with the reason in
 * err and errno the kind (sodnf_checkpoint_load). */
int sodnf_node_resume(sodnf_node_t *d, int fresh, int *resumed, char *err, size_t errlen);

/* Replay: the events consumed so far (count and sodnf_log_hash), called
 * after each event so that a checkpoint records what it was learnt from. */
void sodnf_node_set_source(sodnf_node_t *d, int64_t events, uint64_t hash);
/* After sodnf_node_resume: what the loaded checkpoint says it learnt from. */
void sodnf_node_resumed_source(const sodnf_node_t *d, sodnf_node_source_t *s);
/* Resume learning from a log other than the checkpoint's: skip nothing;
 * what the checkpoint holds so far is this recording's base (saved, so a
 * resumed run of the same recording skips only what it learnt of it). */
void sodnf_node_resume_other(sodnf_node_t *d);
/* The presentations learnt before the current recording (0 unless it was
 * begun with sodnf_node_resume_other). */
int64_t sodnf_node_recording_base(const sodnf_node_t *d);

/* A resumed replay writes its outputs anew from the checkpoint on; the
 * centroids (and field snapshots) of the presentations before it come
 * from the OUT of the run it resumes (src/lcm/node_resume.c). */
/* The output an interrupted run left: OUT itself (a stop by signal
 * commits it), or the newest temporary file of a run that was killed (its
 * process gone). 0 with its path in path, or -1. */
int sodnf_node_earlier_output(const char *out, char *path, size_t cap);
/* Does the log at path hold, first, the very centroids (on o's centroid
 * channel) the checkpoint was saved after: src's count and digest, or,
 * for a checkpoint without a digest, learnt centroids before it? 1 or 0. */
int sodnf_node_earlier_matches(const char *path, const sodnf_node_source_t *src, int64_t learnt,
                               const sodnf_node_opts_t *o);
/* out (never over in) := old_out's centroids and field snapshots of the
 * presentations before learnt, merged by time with every event of
 * new_log. 0, or -1 with err and nothing written at out. */
int sodnf_node_merge_earlier(const char *old_out, const char *new_log, const char *out, const char *in,
                             int64_t learnt, const sodnf_node_opts_t *o, char *err, size_t errlen);

/* Live over udpm: find this process's UDP sockets (LCM's, once it has
 * subscribed) and report the datagrams the kernel drops on them from now
 * on, in every status (reason "lcm.udp_dropped") and in the counters. */
void sodnf_node_watch_udp(sodnf_node_t *d);

/* Hand one raw message to the daemon as LCM would (for tests and replay). */
void sodnf_node_handle(sodnf_node_t *d, const char *channel, const void *data, int len);

/* Live: publish status when due (now: wall seconds). */
void sodnf_node_tick(sodnf_node_t *d, double now);
/* End of input or shutdown: drop an open demonstration, wait for a
 * checkpoint being written, checkpoint (if save: not after a damaged log,
 * whose checkpoint would claim what was not read; not after a failed
 * output write), final status. -1 if a final checkpoint was asked for and
 * not written, else 0. */
int sodnf_node_finish(sodnf_node_t *d, int save);

/* The digest a checkpoint records of the centroid outputs written: FNV-1a
 * over each encoded centroid_t message in order, from SODNF_FNV_INIT. A
 * resumed replay recomputes it over the earlier output's first out_count
 * centroids to know that output is the one the checkpoint was saved with. */
uint64_t sodnf_node_outputs_digest(uint64_t h, const void *data, int len);
/* A resumed replay whose OUT will hold the earlier run's centroids first
 * (the merge): the digest goes on from theirs (the checkpoint's count and
 * hash), so that the next checkpoint describes the whole merged OUT and
 * the same command again recognises it. count < 0: nothing known. */
void sodnf_node_outputs_continue(sodnf_node_t *d, int64_t count, uint64_t hash);

void sodnf_node_print_counters(sodnf_node_t *d, FILE *f);
uint64_t sodnf_node_count(const sodnf_node_t *d, int which);
/* prediction_t messages published by this node (not in checkpoints) */
uint64_t sodnf_node_predictions(const sodnf_node_t *d);
sodnf_pipeline_t *sodnf_node_pipeline(sodnf_node_t *d);
const char *sodnf_node_config_text(const sodnf_node_t *d);

#ifdef __cplusplus
}
#endif

#endif
