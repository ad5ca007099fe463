/*
 * The node's checkpoint, saved off the frame path (as Redis's BGSAVE): a
 * snapshot encoded between two messages into memory made at start-up,
 * written, synced and renamed by a forked child while the daemon goes on,
 * its end reaped without blocking; in place where fork fails or is not
 * asked for.
 */
#include "node_internal.h"

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sodnf/checkpoint.h"
#include "sodnf/platform.h"

/* The snapshot's bytes to disk, outputs first: a checkpoint must never
 * claim presentations whose centroids a kill -9 or a power cut could still
 * take from the log. In the child when saving in the background: it
 * touches the snapshot and the output's descriptor, nothing of the model
 * (whose large buffers it does not even have: sodnf_sol_keep_from_children). */
static int write_snapshot(sodnf_node_t *d, char *err, size_t errlen)
{
    if (d->out && fsync(fileno(d->out->f)) != 0) {
        snprintf(err, errlen, "checkpoint not written: syncing the outputs failed: %s", strerror(errno));
        return -1;
    }
    return sodnf_checkpoint_write(d->o.checkpoint, d->snap, d->snap_len, err, errlen);
}

void snapshot_extra(const sodnf_node_t *d, uint64_t *extra)
{
    memcpy(extra, d->count, sizeof d->count);
    /* this snapshot, once on disk, is one more: a resumed run counts it */
    extra[SODNF_NODE_CHECKPOINTS]++;
    extra[SODNF_NODE_COUNT] = (uint64_t)d->src.kind;
    extra[SODNF_NODE_COUNT + 1] = (uint64_t)d->src.events;
    extra[SODNF_NODE_COUNT + 2] = d->src.hash;
    extra[SODNF_NODE_COUNT + 3] = d->out_count;
    extra[SODNF_NODE_COUNT + 4] = d->out_hash;
    extra[SODNF_NODE_COUNT + 5] = (uint64_t)d->rec_base;
    extra[SODNF_NODE_COUNT + 6] = (uint64_t)d->learner_id;
}

static void saved(sodnf_node_t *d, int ok, int64_t utime, int64_t demo)
{
    if (ok) {
        d->count[SODNF_NODE_CHECKPOINTS]++;
        d->checkpoint_utime = utime;
        d->ck_wall = wall_now();
        d->ck_demo = demo;
    } else
        d->count[SODNF_NODE_CHECKPOINT_FAILED]++;
}

void reap(sodnf_node_t *d, int block)
{
    if (d->saver <= 0)
        return;
    int st = 0;
    pid_t r;
    do
        r = waitpid(d->saver, &st, block ? 0 : WNOHANG);
    while (r < 0 && errno == EINTR);
    if (r == 0)
        return; /* still writing */
    int ok = r == d->saver && WIFEXITED(st) && WEXITSTATUS(st) == 0;
    if (r == d->saver && WIFSIGNALED(st))
        fprintf(stderr, "sodnfd: the checkpoint writer was killed by signal %d (the previous checkpoint is "
                        "kept); learning goes on\n", WTERMSIG(st));
    saved(d, ok, d->saver_utime, d->saver_demo);
    d->saver = 0;
}

/* Save, count and say: a failed save is reported and learning goes on.
 * background: a snapshot taken now, between two messages, by fork (the
 * child has this instant's memory, copy on write), written, synced and
 * renamed by the child while the daemon goes on: the frame path pays for
 * the fork only. At most one writer at a time: a save that comes due
 * while one runs is made at the next presentation after it ended. */
void checkpoint_now(sodnf_node_t *d, int background, const char *then)
{
    char err[512];
    if (d->outputs_failed) {
        /* its presentations' centroids are not all in the log */
        d->withheld++;
        return;
    }
    reap(d, 0);
    if (d->saver > 0) {
        d->save_due = 1;
        return;
    }
    d->save_due = 0;
    uint64_t extra[EXTRA_N];
    snapshot_extra(d, extra);
    /* the snapshot: this instant's state into memory made at start-up (a
     * copy of the weights and the rest: no allocation, a fraction of a
     * presentation) */
    if (sodnf_checkpoint_encode(d->pl, extra, EXTRA_N, d->snap, d->snap_cap, &d->snap_len, err, sizeof err) < 0) {
        saved(d, 0, 0, 0);
        fprintf(stderr, "sodnfd: %s%s\n", err, then);
        return;
    }
    /* the child syncs what is in the kernel: the buffered outputs go there first */
    if (d->out && fflush(d->out->f) != 0) {
        saved(d, 0, 0, 0);
        fprintf(stderr, "sodnfd: checkpoint not written: flushing the outputs failed: %s%s\n", strerror(errno), then);
        return;
    }
    if (background) {
        pid_t parent = getpid(), pid = fork();
        if (pid == 0) {
            /* the writer dies with the daemon: a late rename by an orphan
             * would put an older state over a newer run's */
            sodnf_platform_die_with_parent();
            if (getppid() != parent)
                _exit(3);
            signal(SIGINT, SIG_DFL);
            signal(SIGTERM, SIG_DFL);
            signal(SIGHUP, SIG_DFL);
            signal(SIGUSR1, SIG_DFL);
            int rc = write_snapshot(d, err, sizeof err);
            if (rc != 0)
                fprintf(stderr, "sodnfd: %s%s\n", err, then);
            _exit(rc == 0 ? 0 : 1);
        }
        if (pid > 0) {
            d->saver = pid;
            d->saver_utime = d->now_utime;
            d->saver_demo = sodnf_pipeline_demo_index(d->pl);
            return;
        }
        fprintf(stderr, "sodnfd: cannot start the checkpoint writer (fork: %s): saving in place\n", strerror(errno));
    }
    int ok = write_snapshot(d, err, sizeof err) == 0;
    saved(d, ok, d->now_utime, sodnf_pipeline_demo_index(d->pl));
    if (!ok)
        fprintf(stderr, "sodnfd: %s%s\n", err, then);
}

