/*
 * sodnf-angles: what the tracker gives, before anything is learnt.
 *
 * Reads an LCM log of skeleton (and marker) messages and writes the angles
 * table (docs/model.md §9) to stdout: one row per skeleton frame, rejected frames
 * included with their reason. Frames go through the same path as in the
 * daemon (body selection, arm angles, corrections). With --stats FILE it
 * also segments the log into demonstrations and writes their vector
 * statistics (per-angle std and mean vector), for frozen-statistics runs.
 */
#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "sodnf/offline/csv.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/outfile.h"
#include "sodnf/pipeline.h"

static const char usage[] =
    "usage: sodnf-angles [options] LOG > angles.csv\n"
    "  --arm right|left|both   the arm or arms (same as --side; both: a row per arm)\n"
    "  --stats FILE            also write the vector statistics of the log's\n"
    "                          demonstrations to FILE\n"
    "  --vectors FILE          also write each demonstration's input vector (label,\n"
    "                          then n_obs values), as the daemon would present it\n"
    "  --segments FILE         also write each demonstration found (start_utime,\n"
    "                          end_utime, frames, label)\n"
    "  --skeleton_channel CH   (default " SODNF_MSG_CH_SKELETON ")\n"
    "  --marker_channel CH     (default " SODNF_MSG_CH_MARKER ")\n"
    "  --preset NAME           engine presets (they change no angle and no vector)\n";

/* One row per arm read (side both: the right arm's, then the left's). */
static void put_rows(const sodnf_joints_frame_t *fr, int side, const sodnf_pipeline_out_t *o)
{
    for (int slot = 0; slot < sodnf_arm_slots(side); slot++) {
        int base = slot * SODNF_ARM_NUM_ANGLES, r = o->angles.arm_reject[slot];
        int ok = o->accepted && r == SODNF_ARM_OK;
        const char *why = !o->followed ? "other_body" : ok ? "ok"
                          : sodnf_arm_reject_name(o->accepted ? r : o->angles.reject);
        sodnf_angles_write_row(stdout, fr->utime, fr->body_id, sodnf_arm_slot_side(side, slot) == SODNF_ARM_LEFT,
                               o->angles.theta + base, ok ? o->angles.valid >> base & 0x7fu : 0, why);
    }
}

int main(int argc, char **argv)
{
    sodnf_pipeline_params_t pp;
    sodnf_pipeline_params_default(&pp);
    pp.opts.learn = 0;
    sodnf_config_group_t g[SODNF_PIPELINE_GROUPS];
    sodnf_pipeline_config_groups(&pp, g);
    const char *log_path = NULL, *stats_path = NULL, *vectors_path = NULL, *segments_path = NULL;
    FILE *vf = NULL, *sf = NULL;
    const char *ch_skel = SODNF_MSG_CH_SKELETON, *ch_mark = SODNF_MSG_CH_MARKER;
    char err[512];
    const char *arm = NULL;
    cli_spec_t spec = {"sodnf-angles", usage, "every parameter of the pipeline", g,
                       SODNF_PIPELINE_GROUPS, &pp};
    cli_t c;
    if (cli_begin(&c, &spec, argc, argv) != 0)
        return cli_exit(&c);
    while (cli_more(&c)) {
        if (cli_opt(&c, "arm", &arm)) {
            if (arm && sodnf_config_set(g, SODNF_PIPELINE_GROUPS, "side", arm, err, sizeof err) < 0)
                cli_fail(&c, "--arm: %s", err);
        } else if (!(cli_opt(&c, "stats", &stats_path) || cli_opt(&c, "vectors", &vectors_path) ||
                     cli_opt(&c, "segments", &segments_path) ||
                     cli_opt(&c, "skeleton_channel", &ch_skel) ||
                     cli_opt(&c, "marker_channel", &ch_mark))) {
            const char *p;
            if (cli_positional(&c, &p)) {
                if (log_path)
                    cli_fail(&c, "one log only ('%s')", p);
                log_path = p;
            } else
                cli_param(&c);
        }
    }
    if (cli_end(&c) != 0)
        return cli_exit(&c);
    if (!log_path) {
        cli_eprintf("sodnf-angles: give a LOG (see --help)\n");
        return 2;
    }
    sodnf_pipeline_t *pl = sodnf_pipeline_create(&pp, err, sizeof err);
    if (!pl) {
        cli_eprintf("sodnf-angles: %s\n", err);
        return 2;
    }
    char ferr[SODNF_PATH_MAX + 256];
    const char *in[] = {log_path};
    const char *outs[] = {vectors_path, segments_path, stats_path};
    for (int i = 0; i < 3; i++)
        for (int k = i + 1; k < 3; k++)
            if (outs[i] && outs[k] && !strcmp(outs[i], outs[k])) {
                cli_eprintf("sodnf-angles: two outputs are both %s\n", outs[i]);
                return 2;
            }
    {
        sodnf_path_use_t use[4 + CLI_MAX_READ] = {{"the log", log_path, 0}, {"--vectors", vectors_path, 1},
                                                  {"--segments", segments_path, 1}, {"--stats", stats_path, 1}};
        int nu = cli_inputs_add(&c, use, 4, 4 + CLI_MAX_READ);
        char aerr[2 * SODNF_PATH_MAX + 256];
        if (sodnf_paths_distinct(use, nu, aerr, sizeof aerr) < 0) {
            cli_eprintf("sodnf-angles: %s\n", aerr);
            sodnf_pipeline_destroy(pl);
            return 2;
        }
    }
    for (int i = 0; i < 3; i++)
        if (outs[i] && sodnf_outfile_check(outs[i], in, 1, ferr, sizeof ferr) < 0) {
            cli_eprintf("sodnf-angles: %s\n", ferr);
            sodnf_pipeline_destroy(pl);
            return 2;
        }
    /* every output creatable before any is written: all or none */
    for (int i = 0; i < 3; i++)
        if (outs[i] && sodnf_outfile_probe(outs[i], in, 1, ferr, sizeof ferr) < 0) {
            cli_eprintf("sodnf-angles: %s: nothing written\n", ferr);
            sodnf_pipeline_destroy(pl);
            return 1;
        }
    sodnf_log_reader_t *log = sodnf_log_open(log_path, 0, ferr, sizeof ferr);
    if (!log) {
        cli_eprintf("sodnf-angles: %s\n", ferr);
        sodnf_pipeline_destroy(pl);
        return 1;
    }
    sodnf_outfile_t vo, so;
    memset(&vo, 0, sizeof vo);
    memset(&so, 0, sizeof so);
    if ((vectors_path && !(vf = sodnf_outfile_open(&vo, vectors_path, in, 1, ferr, sizeof ferr))) ||
        (segments_path && !(sf = sodnf_outfile_open(&so, segments_path, in, 1, ferr, sizeof ferr)))) {
        cli_eprintf("sodnf-angles: %s\n", ferr);
        sodnf_outfile_abort(&vo);
        sodnf_log_close(log);
        sodnf_pipeline_destroy(pl);
        return 1;
    }
    if (sf)
        fprintf(sf, "start_utime,end_utime,frames,label\n");
    int n_obs = sodnf_pipeline_params(pl)->eng.n_obs;
    if (vf)
        sodnf_vectors_write_header(vf, n_obs);
    double total = (double)sodnf_log_size(log);

    cli_printf("# sodnf-angles %s\n# log: %s\n", "1", log_path);
    sodnf_config_print(stdout, g, SODNF_PIPELINE_GROUPS, "# ");
    cli_printf("%s\n", SODNF_ANGLES_HEADER);

    uint64_t bad[SODNF_MSG_BAD_COUNT] = {0}, events = 0, other_channels = 0;
    cli_progress_t prog;
    cli_progress_init(&prog, "sodnf-angles");
    sodnf_log_event_t e_;
    const sodnf_log_event_t *ev = &e_;
    int lr;
    while ((lr = sodnf_log_next(log, &e_, ferr, sizeof ferr)) > 0) {
        events++;
        sodnf_pipeline_out_t o;
        memset(&o, 0, sizeof o);
        if (strcmp(ev->channel, ch_skel) == 0) {
            sodnf_joints_frame_t fr;
            int s = sodnf_msg_decode_frame(ev->data, ev->datalen, &fr);
            if (s != SODNF_MSG_OK)
                bad[s]++;
            else {
                sodnf_pipeline_frame(pl, &fr, &o);
                put_rows(&fr, pp.arm.side, &o);
            }
        } else if (strcmp(ev->channel, ch_mark) == 0) {
            int64_t ut, body;
            int event;
            char label[SODNF_SEGMENT_LABEL_MAX];
            int s = sodnf_msg_decode_marker(ev->data, ev->datalen, &ut, &body, &event, label, sizeof label);
            if (s != SODNF_MSG_OK)
                bad[s]++;
            else
                sodnf_pipeline_marker(pl, ut, body, event, label, &o);
        } else
            other_channels++;
        if (sf && o.demo) {
            fprintf(sf, "%" PRId64 ",%" PRId64 ",%d,", o.demo_start, o.demo_utime, o.demo_frames);
            sodnf_csv_put_string(sf, o.label);
            fprintf(sf, "\n");
        }
        if (vf && o.vector)
            sodnf_vectors_write_row(vf, o.label, o.vector, n_obs);
        cli_progress_update(&prog, (double)sodnf_log_position(log), total, "bytes");
    }
    cli_progress_end(&prog);
    sodnf_log_close(log);
    sodnf_pipeline_finish(pl);
    int failed = 0;
    if (lr < 0) {
        cli_eprintf("sodnf-angles: %s\n", ferr);
        failed = 1;
    }
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_eprintf("sodnf-angles: writing the angles to stdout failed: %s\n",
                strerror(errno ? errno : EIO));
        failed = 1;
    }
    if (failed) {
        sodnf_outfile_abort(&vo);
        sodnf_outfile_abort(&so);
        sodnf_pipeline_destroy(pl);
        return 1;
    }
    if ((vf && sodnf_outfile_commit(&vo, ferr, sizeof ferr) < 0) ||
        (sf && sodnf_outfile_commit(&so, ferr, sizeof ferr) < 0)) {
        cli_eprintf("sodnf-angles: %s\n", ferr);
        sodnf_outfile_abort(&so);
        sodnf_pipeline_destroy(pl);
        return 1;
    }

    cli_eprintf("sodnf-angles: %" PRIu64 " events, %" PRIu64 " frames: %" PRIu64
                    " accepted, %" PRIu64 " rejected, %" PRIu64 " of other bodies; %" PRIu64
                    " markers, %" PRIu64 " on other channels\n",
            events, sodnf_pipeline_count(pl, SODNF_PIPE_FRAMES), sodnf_pipeline_count(pl, SODNF_PIPE_ACCEPTED),
            sodnf_pipeline_count(pl, SODNF_PIPE_REJECTED), sodnf_pipeline_count(pl, SODNF_PIPE_OTHER_BODY),
            sodnf_pipeline_count(pl, SODNF_PIPE_MARKERS), other_channels);
    for (int r = 1; r < SODNF_ARM_REJECT_COUNT; r++)
        if (sodnf_arm_rejected(sodnf_pipeline_arm(pl), r))
            cli_eprintf("  rejected %-12s %" PRIu64 "\n", sodnf_arm_reject_name(r),
                    sodnf_arm_rejected(sodnf_pipeline_arm(pl), r));
    for (int s = 1; s < SODNF_MSG_BAD_COUNT; s++)
        if (bad[s])
            cli_eprintf("  bad message %-12s %" PRIu64 "\n", sodnf_msg_status_name(s), bad[s]);
    int rc = 0;
    if (stats_path) {
        sodnf_segment_t *sg = sodnf_pipeline_segment(pl);
        cli_eprintf("sodnf-angles: %" PRIu64 " demonstrations", sodnf_pipeline_count(pl, SODNF_PIPE_DEMOS));
        for (int r = 1; r < SODNF_SEGMENT_REASON_COUNT; r++)
            if (sodnf_segment_count(sg, r))
                cli_eprintf(", %s %" PRIu64, sodnf_segment_reason_name(r), sodnf_segment_count(sg, r));
        cli_eprintf("; %" PRIu64 " without a vector\n", sodnf_pipeline_count(pl, SODNF_PIPE_VECTOR_REJECTED));
        sodnf_vector_t *v = sodnf_pipeline_vector(pl);
        if (sodnf_vector_count(v) == 0) {
            cli_eprintf("sodnf-angles: no demonstrations in %s: no statistics written\n", log_path);
            rc = 1;
        } else if (sodnf_vector_save_stats(v, stats_path, log_path, err, sizeof err) < 0) {
            cli_eprintf("sodnf-angles: %s\n", err);
            rc = 1;
        } else
            cli_eprintf("sodnf-angles: statistics of %" PRId64 " vectors written to %s\n",
                    sodnf_vector_count(v), stats_path);
    }
    sodnf_pipeline_destroy(pl);
    cli_free(&c);
    return rc;
}
