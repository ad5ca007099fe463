#ifndef SODNF_TOOLS_DAEMON_H
#define SODNF_TOOLS_DAEMON_H
/*
 * The daemon's message handling, apart from its event loop (src/sodnfd.c)
 * so that tests drive it in-process over memq://.
 *
 * In: skeleton_t and marker_t, decoded without allocation (markers free
 * their label at once). Every message that cannot be used is counted by
 * why (msg.* counters) and otherwise ignored; the daemon keeps running.
 * Out: arm_angles_t per frame of the followed body, centroid_t per
 * presentation, field_t snapshots every field_every steps, status_t every
 * status_every seconds (of wall time live, of log time in replay, so that
 * replays are reproducible) and at exit. Everything is encoded into
 * buffers allocated at create and published with lcm_publish, or written
 * to an event log in replay.
 */
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <stdio.h>

#include "sodnf/config.h"
#include "sodnf/pipeline.h"

typedef struct {
    char skeleton_channel[CONFIG_STRING_MAX];
    char marker_channel[CONFIG_STRING_MAX];
    char angles_channel[CONFIG_STRING_MAX];
    char centroid_channel[CONFIG_STRING_MAX];
    char field_channel[CONFIG_STRING_MAX];
    char status_channel[CONFIG_STRING_MAX];
    int publish_angles;   /* one arm_angles_t per frame of the followed body */
    int field_every;      /* steps between field snapshots; 0: none */
    double status_every;  /* s between status messages */
    char checkpoint[CONFIG_STRING_MAX]; /* "" = none */
    int checkpoint_every; /* presentations between checkpoints */
    int queue;            /* LCM receive queue per subscription, messages */
} daemon_opts_t;

enum {
    DCOUNT_PUBLISHED = 0,
    DCOUNT_PUBLISH_FAILED,
    DCOUNT_CHECKPOINTS,
    DCOUNT_CHECKPOINT_FAILED,
    DCOUNT_MSG_BASE /* + msg_status_t: bad messages by kind */
};
#define DCOUNT_N (DCOUNT_MSG_BASE + 6)

typedef struct daemon daemon_t;

void daemon_opts_default(daemon_opts_t *o);
const config_key_t *daemon_opts_keys(size_t *n);

/* Config groups: the daemon's own keys, then the pipeline's. */
#define DAEMON_GROUPS (1 + PIPELINE_GROUPS)
void daemon_config_groups(daemon_opts_t *o, pipeline_params_t *p, config_group_t g[DAEMON_GROUPS]);

/* lcm: where it subscribes (and publishes, if out is NULL). out: an event
 * log to write every output to instead (replay). replay: status and
 * checkpoint timing by log time; a checkpoint on resume means "skip what
 * it holds". */
daemon_t *daemon_create(const daemon_opts_t *o, const pipeline_params_t *p, lcm_t *lcm,
                        lcm_eventlog_t *out, int replay, char *err, size_t errlen);
void daemon_destroy(daemon_t *d);

/* Load the checkpoint if there is one (unless fresh). 0: resumed or
 * nothing to resume (*resumed says which), -1: refused, err says why. */
int daemon_resume(daemon_t *d, int fresh, int *resumed, char *err, size_t errlen);

/* Hand one raw message to the daemon as LCM would (for tests and replay). */
void daemon_handle(daemon_t *d, const char *channel, const void *data, int len);

/* Live: publish status when due (now: wall seconds). */
void daemon_tick(daemon_t *d, double now);
/* End of input or shutdown: drop an open demonstration, checkpoint, final
 * status. */
void daemon_finish(daemon_t *d);

void daemon_print_counters(daemon_t *d, FILE *f);
uint64_t daemon_count(const daemon_t *d, int which);
pipeline_t *daemon_pipeline(daemon_t *d);
const char *daemon_config_text(const daemon_t *d);

#endif
