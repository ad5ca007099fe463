#ifndef SODNF_NODE_INTERNAL_H
#define SODNF_NODE_INTERNAL_H
/*
 * The node's state, shared by the files that make it up (src/lcm/node.c:
 * messages in and out; node_saver.c: the checkpoint written off the frame
 * path; node_losses.c: what was lost before it reached us; node_status.c:
 * the counters said). Not
 * installed; the names are macros for sodnf_node_* symbols.
 */
#include <stdint.h>
#include <stdio.h>
#include <sys/types.h>

#include "sodnf/lcm/node.h"

/* the node's refusal counters and per-arm reasons, at most */
#define SODNF_NODE_REASONS_MAX 64

struct sodnf_node {
    sodnf_node_opts_t o;
    sodnf_pipeline_params_t pp;
    sodnf_pipeline_t *pl;
    lcm_t *lcm;
    lcm_eventlog_t *out;
    int replay;
    uint64_t count[SODNF_NODE_COUNT];
    /* the counters as the checkpoint gave them at start (a resumed live
     * run, or a recognition replay, goes on counting from there): the
     * stop's summary says this run's apart from the earlier runs' */
    uint64_t base_count[SODNF_NODE_COUNT], base_pipe[SODNF_PIPE_COUNT];
    char *config;           /* effective config, "key = value" lines */
    unsigned char *buf;     /* one encode buffer, big enough for any output */
    int bufcap;
    float *field;           /* n_som */
    int64_t now_utime;      /* utime of the message being handled */
    int64_t last_status_utime;
    double last_status_wall;
    int64_t since_checkpoint;
    /* every counter that says something was refused (the stop's list),
     * then each arm's not-read reasons (both arms): the status message
     * carries the nonzero ones (sodnf_node_status.c) */
    char reason_names[SODNF_NODE_REASONS_MAX][40];
    int lock_fd;            /* the checkpoint's lock, -1 without one */
    int64_t checkpoint_utime; /* of the last checkpoint written */
    double last_field_wall;   /* when the last field snapshot went out, live */
    double last_line_wall;    /* the last status line on stderr */
    uint64_t last_line_frames;
    sodnf_node_source_t src, resumed_src; /* what is learnt from; what a checkpoint said */
    /* the presentations learnt before this source (a checkpoint of
     * another recording that --resume_other went on from): a resumed
     * replay of this source skips only what came after it */
    int64_t rec_base;
    int64_t learner_id; /* in every centroid: which learner published it */
    /* partial reads: how many published; the latest's place, since when it
     * has said so, and the demonstration it was of (its first frame) */
    uint64_t predictions, predictions_skipped;
    int32_t pred_place;
    int64_t pred_since, pred_demo_start;
    /* the place table's message, in arrays made at create */
    int32_t *pl_id, *pl_type, *ev_place, *ev_other;
    double *pl_centre, *pl_width;
    int64_t *pl_count, *pl_last;
    int8_t *pl_active, *ev_kind;
    int64_t places_utime, places_demo;
    /* saving off the frame path: a forked child writes the checkpoint */
    pid_t saver;             /* the child writing one, 0 if none */
    int64_t saver_utime;     /* the message time its snapshot was taken at */
    int64_t saver_demo;      /* ... and the presentations it holds */
    unsigned long sock_ino[16]; /* this process's sockets (sodnf_node_watch_udp) */
#define GAP_RING 32
    int64_t gap_ring[GAP_RING], gap_last, gap_body; /* the followed body's recent frame intervals */
    int gap_n;
    int64_t frames_missing; /* estimated from them (count_gaps) */
    int n_sock, udp_watch;
    int64_t udp_base, udp_dropped; /* the kernel's drops at the start, and since */
    double ck_wall;          /* monotonic s of the last checkpoint written (0: none yet) */
    int64_t ck_demo;         /* presentations it holds */
    int save_due;            /* a save came due while one ran: at the next presentation */
    int outputs_failed;      /* an output write failed: no checkpoint may claim more */
    uint64_t withheld;       /* checkpoints not written because of that */
    uint64_t out_count, out_hash; /* centroid outputs written to the log so far, their digest */
    unsigned char *snap;     /* the checkpoint's bytes, encoded between two messages */
    uint64_t seg_said[SODNF_SEGMENT_REASON_COUNT]; /* the segmenter's drops said so far */
    int markers_said;        /* the switch to markers said */
    size_t snap_cap, snap_len;
};

/* A checkpoint's extra counters: the node's counters, then the source,
 * then the centroid outputs written so far (count and digest), then the
 * presentation index at which learning from this source began, then the
 * learner's id (centroid_t's learner_id). New entries go at the end, so
 * older checkpoints still read. */
#define EXTRA_N (SODNF_NODE_COUNT + 7)

#define wall_now sodnf_node_wall_now
#define checkpoint_now sodnf_node_checkpoint_now
#define reap sodnf_node_reap
#define snapshot_extra sodnf_node_snapshot_extra
#define count_gaps sodnf_node_count_gaps
#define publish sodnf_node_publish
#define publish_places sodnf_node_publish_places
#define publish_status sodnf_node_publish_status
/* monotonic seconds */
double wall_now(void);
/* Save, count and say (node_saver.c): in the background (a forked writer)
 * or in place; a failed save is reported, then: says what follows. */
void checkpoint_now(sodnf_node_t *d, int background, const char *then);
/* The background writer's end, if it has ended (block: wait for it). */
void reap(sodnf_node_t *d, int block);
/* A checkpoint's extra counters (EXTRA_N of them) from d. */
void snapshot_extra(const sodnf_node_t *d, uint64_t *extra);
/* One encoded message of len bytes in d->buf, on channel ch, live or to
 * the replay's log (node.c); the place table and the status (node_status.c). */
void publish(sodnf_node_t *d, const char *ch, int len);
void publish_places(sodnf_node_t *d);
void publish_status(sodnf_node_t *d);
/* A frame of body at utime: the followed body's lost frames (node_losses.c). */
void count_gaps(sodnf_node_t *d, int64_t utime, int64_t body);

#endif
