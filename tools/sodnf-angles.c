/*
 * sodnf-angles: what the tracker gives, before anything is learnt.
 *
 * Reads an LCM log of skeleton (and marker) messages and writes the angles
 * CSV of SPEC 9 to stdout: one row per skeleton frame, rejected frames
 * included with their reason. Frames go through the same path as in the
 * daemon (body selection, arm angles, corrections). With --stats FILE it
 * also segments the log into demonstrations and writes their vector
 * statistics (per-angle std and mean vector), for frozen-statistics runs.
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "csv.h"
#include "msg.h"
#include "sodnf/pipeline.h"

static void usage(FILE *f, config_group_t *g)
{
    fprintf(f,
            "usage: sodnf-angles [options] LOG > angles.csv\n"
            "  --arm left|right        the arm (same as --side)\n"
            "  --stats FILE            also write the vector statistics of the log's\n"
            "                          demonstrations to FILE\n"
            "  --vectors FILE          also write each demonstration's input vector (label,\n"
            "                          then n_obs values), as the daemon would present it\n"
            "  --segments FILE         also write each demonstration found (start_utime,\n"
            "                          end_utime, frames, label)\n"
            "  --skeleton-channel CH   (default %s)\n"
            "  --marker-channel CH     (default %s)\n"
            "  --config FILE           key = value file (command-line keys override it)\n"
            "  --help\n"
            "every parameter of the pipeline, as --key=value:\n",
            MSG_CH_SKELETON, MSG_CH_MARKER);
    config_help(f, g, PIPELINE_GROUPS);
}

static void put_row(const joints_frame_t *fr, int side, const pipeline_out_t *o, const char *why)
{
    printf("%" PRId64 ",%" PRId64 ",%s", fr->utime, fr->body_id, side == ARM_LEFT ? "left" : "right");
    for (int k = 0; k < ARM_NUM_ANGLES; k++) {
        if (o->accepted && (o->angles.valid >> k & 1))
            printf(",%.9g", o->angles.theta[k]);
        else
            printf(",");
    }
    printf(",%u,%s\n", o->accepted ? o->angles.valid : 0, why);
}

int main(int argc, char **argv)
{
    pipeline_params_t pp;
    pipeline_params_default(&pp);
    pp.opts.learn = 0;
    config_group_t g[PIPELINE_GROUPS];
    pipeline_config_groups(&pp, g);
    const char *log_path = NULL, *stats_path = NULL, *vectors_path = NULL, *segments_path = NULL;
    FILE *vf = NULL, *sf = NULL;
    const char *ch_skel = MSG_CH_SKELETON, *ch_mark = MSG_CH_MARKER;
    char err[512];
    /* a config file first, so that command-line keys override it */
    for (int i = 1; i + 1 < argc; i++)
        if (strcmp(argv[i], "--config") == 0 && config_load_file(g, PIPELINE_GROUPS, argv[i + 1], err, sizeof err) < 0) {
            fprintf(stderr, "sodnf-angles: %s\n", err);
            return 2;
        }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
            usage(stdout, g);
            return 0;
        } else if (strcmp(a, "--config") == 0) {
            i++;
        } else if (strcmp(a, "--preset") == 0 && i + 1 < argc) {
            /* engine presets do not change the angles or the vectors */
            if (sodnf_params_preset(&pp.eng, argv[++i]) < 0) {
                fprintf(stderr, "sodnf-angles: --preset: '%s' is not default, faithful or thesis\n", argv[i]);
                return 2;
            }
        } else if (strcmp(a, "--arm") == 0 && i + 1 < argc) {
            if (config_set(g, PIPELINE_GROUPS, "side", argv[++i], err, sizeof err) < 0) {
                fprintf(stderr, "sodnf-angles: --arm: %s\n", err);
                return 2;
            }
        } else if (strcmp(a, "--stats") == 0 && i + 1 < argc) {
            stats_path = argv[++i];
        } else if (strcmp(a, "--vectors") == 0 && i + 1 < argc) {
            vectors_path = argv[++i];
        } else if (strcmp(a, "--segments") == 0 && i + 1 < argc) {
            segments_path = argv[++i];
        } else if (strcmp(a, "--skeleton-channel") == 0 && i + 1 < argc) {
            ch_skel = argv[++i];
        } else if (strcmp(a, "--marker-channel") == 0 && i + 1 < argc) {
            ch_mark = argv[++i];
        } else if (a[0] == '-' && a[1] == '-') {
            int r = config_parse_arg(g, PIPELINE_GROUPS, argc, argv, &i, err, sizeof err);
            if (r <= 0) {
                fprintf(stderr, "sodnf-angles: %s\n", r < 0 ? err : "unknown option (see --help)");
                if (r == 0)
                    fprintf(stderr, "sodnf-angles: '%s'\n", a);
                return 2;
            }
        } else if (!log_path) {
            log_path = a;
        } else {
            fprintf(stderr, "sodnf-angles: one log only ('%s')\n", a);
            return 2;
        }
    }
    if (!log_path) {
        usage(stderr, g);
        return 2;
    }
    pipeline_t *pl = pipeline_create(&pp, err, sizeof err);
    if (!pl) {
        fprintf(stderr, "sodnf-angles: %s\n", err);
        return 2;
    }
    lcm_eventlog_t *log = lcm_eventlog_create(log_path, "r");
    if (!log) {
        fprintf(stderr, "sodnf-angles: cannot open log %s\n", log_path);
        pipeline_destroy(pl);
        return 1;
    }
    if (vectors_path && !(vf = fopen(vectors_path, "w"))) {
        fprintf(stderr, "sodnf-angles: cannot write %s\n", vectors_path);
        lcm_eventlog_destroy(log);
        pipeline_destroy(pl);
        return 1;
    }
    if (segments_path && !(sf = fopen(segments_path, "w"))) {
        fprintf(stderr, "sodnf-angles: cannot write %s\n", segments_path);
        return 1;
    }
    if (sf)
        fprintf(sf, "start_utime,end_utime,frames,label\n");
    int n_obs = pipeline_params(pl)->eng.n_obs;
    if (vf) {
        fprintf(vf, "label");
        for (int k = 0; k < n_obs; k++)
            fprintf(vf, ",v%d", k);
        fprintf(vf, "\n");
    }
    struct stat st;
    double total = stat(log_path, &st) == 0 ? (double)st.st_size : 0;

    printf("# sodnf-angles %s\n# log: %s\n", "1", log_path);
    config_print(stdout, g, PIPELINE_GROUPS, "# ");
    printf("utime,body_id,side,alpha,beta,gamma,eps,rho,phi,psi,valid_mask,reject\n");

    uint64_t bad[MSG_BAD_COUNT] = {0}, events = 0, other_channels = 0;
    progress_t prog;
    progress_init(&prog, "sodnf-angles");
    lcm_eventlog_event_t *ev;
    while ((ev = lcm_eventlog_read_next_event(log))) {
        events++;
        pipeline_out_t o;
        memset(&o, 0, sizeof o);
        if (strcmp(ev->channel, ch_skel) == 0) {
            joints_frame_t fr;
            int s = msg_decode_frame(ev->data, ev->datalen, &fr);
            if (s != MSG_OK)
                bad[s]++;
            else {
                pipeline_frame(pl, &fr, &o);
                const char *why = !o.followed ? "other_body"
                                  : o.accepted ? "ok"
                                               : arm_reject_name(o.angles.reject);
                put_row(&fr, pp.arm.side, &o, why);
            }
        } else if (strcmp(ev->channel, ch_mark) == 0) {
            int64_t ut, body;
            int event;
            char label[SEGMENT_LABEL_MAX];
            int s = msg_decode_marker(ev->data, ev->datalen, &ut, &body, &event, label, sizeof label);
            if (s != MSG_OK)
                bad[s]++;
            else
                pipeline_marker(pl, ut, event, label, &o);
        } else
            other_channels++;
        if (sf && o.demo) {
            fprintf(sf, "%" PRId64 ",%" PRId64 ",%d,", o.demo_start, o.demo_utime, o.demo_frames);
            csv_put_string(sf, o.label);
            fprintf(sf, "\n");
        }
        if (vf && o.vector) {
            csv_put_string(vf, o.label);
            for (int k = 0; k < n_obs; k++)
                fprintf(vf, ",%.9g", o.vector[k]);
            fprintf(vf, "\n");
        }
        lcm_eventlog_free_event(ev);
        progress_update(&prog, (double)ftell(log->f), total, "bytes");
    }
    progress_end(&prog);
    lcm_eventlog_destroy(log);
    pipeline_finish(pl);
    fflush(stdout);
    if (vf)
        fclose(vf);
    if (sf)
        fclose(sf);

    fprintf(stderr, "sodnf-angles: %" PRIu64 " events, %" PRIu64 " frames: %" PRIu64
                    " accepted, %" PRIu64 " rejected, %" PRIu64 " of other bodies; %" PRIu64
                    " markers, %" PRIu64 " on other channels\n",
            events, pipeline_count(pl, PIPE_FRAMES), pipeline_count(pl, PIPE_ACCEPTED),
            pipeline_count(pl, PIPE_REJECTED), pipeline_count(pl, PIPE_OTHER_BODY),
            pipeline_count(pl, PIPE_MARKERS), other_channels);
    for (int r = 1; r < ARM_REJECT_COUNT; r++)
        if (arm_rejected(pipeline_arm(pl), r))
            fprintf(stderr, "  rejected %-12s %" PRIu64 "\n", arm_reject_name(r),
                    arm_rejected(pipeline_arm(pl), r));
    for (int s = 1; s < MSG_BAD_COUNT; s++)
        if (bad[s])
            fprintf(stderr, "  bad message %-12s %" PRIu64 "\n", msg_status_name(s), bad[s]);
    int rc = 0;
    if (stats_path) {
        segment_t *sg = pipeline_segment(pl);
        fprintf(stderr, "sodnf-angles: %" PRIu64 " demonstrations", pipeline_count(pl, PIPE_DEMOS));
        for (int r = 1; r < SEGMENT_REASON_COUNT; r++)
            if (segment_count(sg, r))
                fprintf(stderr, ", %s %" PRIu64, segment_reason_name(r), segment_count(sg, r));
        fprintf(stderr, "; %" PRIu64 " without a vector\n", pipeline_count(pl, PIPE_VECTOR_REJECTED));
        vector_t *v = pipeline_vector(pl);
        if (vector_count(v) == 0) {
            fprintf(stderr, "sodnf-angles: no demonstrations in %s: no statistics written\n", log_path);
            rc = 1;
        } else if (vector_save_stats(v, stats_path, log_path, err, sizeof err) < 0) {
            fprintf(stderr, "sodnf-angles: %s\n", err);
            rc = 1;
        } else
            fprintf(stderr, "sodnf-angles: statistics of %" PRId64 " vectors written to %s\n",
                    vector_count(v), stats_path);
    }
    pipeline_destroy(pl);
    return rc;
}
