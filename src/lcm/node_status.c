/*
 * The node's status: every counter that says something was refused, by
 * reason (arms not read, messages, segments, the pipeline, checkpoints,
 * what was lost), as the status message says it and as the stop's
 * summary prints it.
 */
#include "node_internal.h"

#include <inttypes.h>
#include <string.h>

#include "sodnf/lcm/msg.h"
#include "sodnf/platform.h"
#include "sodnf_status_t.h"

/* Every counter that says something was refused, in a fixed order
 * (names in d->reason_names); with per_arm, then each arm's not-read
 * reasons as arm.right.<reason> and arm.left.<reason> (both arms only).
 * At most SODNF_NODE_REASONS_MAX. */
static int fill_reasons(sodnf_node_t *d, char **names, int64_t *counts, int per_arm)
{
    char (*name_store)[40] = d->reason_names;
    int n = 0;
    enum { CAP = SODNF_NODE_REASONS_MAX };
    sodnf_arm_t *arm = sodnf_pipeline_arm(d->pl);
    sodnf_segment_t *sg = sodnf_pipeline_segment(d->pl);
    for (int r = 1; r < SODNF_ARM_REJECT_COUNT && n < CAP; r++, n++) {
        snprintf(name_store[n], sizeof name_store[n], "arm.%s", sodnf_arm_reject_name(r));
        counts[n] = (int64_t)sodnf_arm_rejected(arm, r);
    }
    for (int s = 1; s < SODNF_MSG_BAD_COUNT && n < CAP; s++, n++) {
        snprintf(name_store[n], sizeof name_store[n], "msg.%s", sodnf_msg_status_name(s));
        counts[n] = (int64_t)d->count[SODNF_NODE_MSG_BASE + s];
    }
    for (int r = 1; r < SODNF_SEGMENT_REASON_COUNT && n < CAP; r++, n++) {
        snprintf(name_store[n], sizeof name_store[n], "segment.%s", sodnf_segment_reason_name(r));
        counts[n] = (int64_t)sodnf_segment_count(sg, r);
    }
    int pc[] = {SODNF_PIPE_OTHER_BODY, SODNF_PIPE_BAD_MARKERS, SODNF_PIPE_VECTOR_REJECTED, SODNF_PIPE_REIDENTIFIED};
    for (int i = 0; i < 4 && n < CAP; i++, n++) {
        snprintf(name_store[n], sizeof name_store[n], "pipeline.%s", sodnf_pipeline_counter_name(pc[i]));
        counts[n] = (int64_t)sodnf_pipeline_count(d->pl, pc[i]);
    }
    if (n < CAP) {
        snprintf(name_store[n], sizeof name_store[n], "checkpoint.failed");
        counts[n++] = (int64_t)d->count[SODNF_NODE_CHECKPOINT_FAILED];
    }
    if (n < CAP) {
        snprintf(name_store[n], sizeof name_store[n], "checkpoint.withheld");
        counts[n++] = (int64_t)d->withheld;
    }
    if (n < CAP) {
        snprintf(name_store[n], sizeof name_store[n], "input.frames_missing");
        counts[n++] = d->frames_missing;
    }
    if (n < CAP && d->udp_watch) {
        int64_t now = sodnf_platform_udp_drops(d->sock_ino, d->n_sock);
        if (now >= d->udp_base)
            d->udp_dropped = now - d->udp_base;
        snprintf(name_store[n], sizeof name_store[n], "lcm.udp_dropped");
        counts[n++] = d->udp_dropped;
    }
    const sodnf_arm_t *arm_c = arm;
    for (int slot = 0; per_arm && d->pp.arm.side == SODNF_ARM_BOTH && slot < SODNF_ARM_MAX_ARMS; slot++)
        for (int r = 1; r < SODNF_ARM_REJECT_COUNT && n < CAP; r++, n++) {
            snprintf(name_store[n], sizeof name_store[n], "arm.%s.%s",
                     sodnf_arm_side_name(sodnf_arm_slot_side(d->pp.arm.side, slot)), sodnf_arm_reject_name(r));
            counts[n] = (int64_t)sodnf_arm_rejected_slot(arm_c, slot, r);
        }
    for (int i = 0; i < n; i++)
        names[i] = name_store[i];
    return n;
}

/* status_t's reasons: the nonzero counters of fill_reasons (the per-arm
 * ones too), at most SODNF_STATUS_T_MAX_REASONS; when more are nonzero
 * the last slot says how many were left out ("status.reasons_not_sent"),
 * never silently cut. The rest of the arrays is empty. */
static int status_reasons(sodnf_node_t *d, char **names, int64_t *counts)
{
    char *all[SODNF_NODE_REASONS_MAX];
    int64_t c[SODNF_NODE_REASONS_MAX];
    int n = fill_reasons(d, all, c, 1), k = 0, cut = 0;
    for (int i = 0; i < n; i++) {
        if (!c[i])
            continue;
        if (k < SODNF_STATUS_T_MAX_REASONS - 1) {
            names[k] = all[i];
            counts[k++] = c[i];
        } else
            cut++;
    }
    if (cut == 1) { /* room for the one */
        for (int i = n - 1; i >= 0; i--)
            if (c[i]) {
                names[k] = all[i];
                counts[k++] = c[i];
                break;
            }
    } else if (cut > 1) {
        names[k] = (char *)"status.reasons_not_sent";
        counts[k++] = cut;
    }
    for (int i = k; i < SODNF_STATUS_T_MAX_REASONS; i++) {
        names[i] = (char *)"";
        counts[i] = 0;
    }
    return k;
}

void publish_status(sodnf_node_t *d)
{
    sodnf_status_t m;
    memset(&m, 0, sizeof m);
    m.utime = d->now_utime;
    m.frames_received = (int64_t)sodnf_pipeline_count(d->pl, SODNF_PIPE_FRAMES);
    m.frames_accepted = (int64_t)sodnf_pipeline_count(d->pl, SODNF_PIPE_ACCEPTED);
    m.frames_rejected = (int64_t)sodnf_pipeline_count(d->pl, SODNF_PIPE_REJECTED);
    m.num_reasons = status_reasons(d, m.reason_name, m.reason_count);
    m.demonstrations = (int64_t)sodnf_pipeline_count(d->pl, SODNF_PIPE_DEMOS);
    m.presentations = (int64_t)sodnf_pipeline_count(d->pl, SODNF_PIPE_PRESENTATIONS);
    m.published = (int64_t)d->count[SODNF_NODE_PUBLISHED];
    uint64_t bad = 0;
    for (int s = 1; s < SODNF_MSG_BAD_COUNT; s++)
        bad += d->count[SODNF_NODE_MSG_BASE + s];
    m.bad_messages = (int64_t)bad;
    m.seed = (int64_t)d->pp.eng.seed;
    m.config = d->config;
    m.checkpoints = (int64_t)d->count[SODNF_NODE_CHECKPOINTS];
    m.checkpoint_utime = d->checkpoint_utime;
    const uint64_t *bp = d->base_pipe;
    m.run_frames_received = m.frames_received - (int64_t)bp[SODNF_PIPE_FRAMES];
    m.run_demonstrations = m.demonstrations - (int64_t)bp[SODNF_PIPE_DEMOS];
    m.run_presentations = m.presentations - (int64_t)bp[SODNF_PIPE_PRESENTATIONS];
    m.run_published = m.published - (int64_t)d->base_count[SODNF_NODE_PUBLISHED];
    m.run_checkpoints = m.checkpoints - (int64_t)d->base_count[SODNF_NODE_CHECKPOINTS];
    publish(d, d->o.status_channel, sodnf_status_t_encode(d->buf, 0, d->bufcap, &m));
    publish_places(d);
}

/* The counts line: less base (NULL: none), so a resumed run's own */
static void counts_line(sodnf_node_t *d, FILE *f, const char *what, const uint64_t *bp, const uint64_t *bc)
{
    uint64_t p[SODNF_PIPE_COUNT];
    sodnf_pipeline_counts_get(d->pl, p);
    for (int i = 0; bp && i < SODNF_PIPE_COUNT; i++)
        p[i] -= p[i] >= bp[i] ? bp[i] : p[i];
    uint64_t pub = d->count[SODNF_NODE_PUBLISHED], ck = d->count[SODNF_NODE_CHECKPOINTS];
    if (bc) {
        pub -= pub >= bc[SODNF_NODE_PUBLISHED] ? bc[SODNF_NODE_PUBLISHED] : pub;
        ck -= ck >= bc[SODNF_NODE_CHECKPOINTS] ? bc[SODNF_NODE_CHECKPOINTS] : ck;
    }
    fprintf(f, "sodnfd: %sframes %" PRIu64 " (accepted %" PRIu64 ", rejected %" PRIu64
               ", other bodies %" PRIu64 "), markers %" PRIu64 ", demonstrations %" PRIu64
               ", presentations %" PRIu64 ", published %" PRIu64 ", checkpoints %" PRIu64 "\n",
            what, p[SODNF_PIPE_FRAMES], p[SODNF_PIPE_ACCEPTED], p[SODNF_PIPE_REJECTED], p[SODNF_PIPE_OTHER_BODY],
            p[SODNF_PIPE_MARKERS], p[SODNF_PIPE_DEMOS], p[SODNF_PIPE_PRESENTATIONS], pub, ck);
}

void sodnf_node_print_counters(sodnf_node_t *d, FILE *f)
{
    sodnf_pipeline_t *pl = d->pl;
    /* counts a checkpoint carried in: this run's apart from all of them */
    int earlier = 0;
    for (int i = 0; i < SODNF_PIPE_COUNT; i++)
        earlier |= d->base_pipe[i] != 0;
    earlier |= d->base_count[SODNF_NODE_PUBLISHED] != 0 || d->base_count[SODNF_NODE_CHECKPOINTS] != 0;
    if (earlier) {
        counts_line(d, f, "this run: ", d->base_pipe, d->base_count);
        counts_line(d, f, "with the checkpoint's earlier runs: ", NULL, NULL);
    } else
        counts_line(d, f, "", NULL, NULL);
    char *names[SODNF_NODE_REASONS_MAX];
    int64_t counts[SODNF_NODE_REASONS_MAX];
    int n = fill_reasons(d, names, counts, 0);
    int any = 0;
    for (int i = 0; i < n; i++)
        if (counts[i]) {
            fprintf(f, "%s%s %" PRId64, any ? ", " : "sodnfd: refused: ", names[i], counts[i]);
            any = 1;
        }
    if (any)
        fprintf(f, "\n");
    uint64_t arms_lost = 0;
    for (int r = 1; r < SODNF_ARM_REJECT_COUNT; r++)
        arms_lost += sodnf_arm_rejected(sodnf_pipeline_arm(pl), r);
    if (d->pp.arm.side == SODNF_ARM_BOTH && arms_lost > sodnf_pipeline_count(pl, SODNF_PIPE_REJECTED))
        fprintf(f, "sodnfd: arm.* counts arms not read: a frame with one arm read is kept (%" PRIu64
                   " frames rejected, neither arm read)\n",
                sodnf_pipeline_count(pl, SODNF_PIPE_REJECTED));
    /* how well the tracker gave each arm: the share of the followed
     * person's frames in which it could not be read, by reason */
    const sodnf_arm_t *arm = sodnf_pipeline_arm(pl);
    uint64_t followed = sodnf_pipeline_count(pl, SODNF_PIPE_ACCEPTED) + sodnf_pipeline_count(pl, SODNF_PIPE_REJECTED);
    int arms = sodnf_arm_slots(d->pp.arm.side);
    for (int slot = 0; slot < arms && followed > 0; slot++) {
        uint64_t lost = 0;
        for (int r = 1; r < SODNF_ARM_REJECT_COUNT; r++)
            lost += sodnf_arm_rejected_slot(arm, slot, r);
        if (!lost)
            continue;
        fprintf(f, "sodnfd: the %s arm not read in %.1f %% of the followed frames (",
                sodnf_arm_side_name(sodnf_arm_slot_side(d->pp.arm.side, slot)), 100.0 * (double)lost / (double)followed);
        const char *sep = "";
        for (int r = 1; r < SODNF_ARM_REJECT_COUNT; r++) {
            uint64_t c = sodnf_arm_rejected_slot(arm, slot, r);
            if (c) {
                fprintf(f, "%s%s %.1f %%", sep, sodnf_arm_reject_name(r), 100.0 * (double)c / (double)followed);
                sep = ", ";
            }
        }
        fprintf(f, ")\n");
    }
    if (d->predictions || d->predictions_skipped)
        fprintf(f, "sodnfd: %" PRIu64 " predictions of movements under way published%s", d->predictions,
                d->predictions_skipped ? "" : "\n");
    if (d->predictions_skipped)
        fprintf(f, ", %" PRIu64 " skipped (a read would cost more than %.0f multiply-adds: fewer places or a "
                   "smaller M make them fit)\n",
                d->predictions_skipped, SODNF_PREDICT_WORK_MAX);
    if (d->count[SODNF_NODE_PUBLISH_FAILED])
        fprintf(f, "sodnfd: %" PRIu64 " publications failed\n", d->count[SODNF_NODE_PUBLISH_FAILED]);
    if (d->frames_missing)
        fprintf(f, "sodnfd: about %" PRId64 " frames of the followed body never arrived (gaps in its frame times: "
                   "lost by the tracker, the network or LCM)\n",
                d->frames_missing);
    if (d->udp_dropped) /* read by fill_reasons above */
            fprintf(f, "sodnfd: %" PRId64 " datagrams dropped by the kernel before LCM read them: input lost under "
                       "load (a larger net.core.rmem_max and LCM's recv_buf_size, or a slower sender)\n",
                    d->udp_dropped);
}

