/*
 * sodnf-import: public skeleton recordings -> LCM logs that sodnfd replays.
 *
 *   sodnf-import msr FILE|DIR ... --out LOG [--fps 15] [--actions 1-12,17-20]
 *   sodnf-import utkinect JOINTS_DIR --out LOG [--labels actionLabel.txt]
 *                [--no-markers] [--actions pickUp,throw,...]
 *   sodnf-import csv FILE ... --out LOG [--joint-set kinect_v2|kinect_v1]
 *   sodnf-import bvh|azure|mediapipe|kard FILE ... --out LOG
 * common: [--order file|shuffle] [--seed S] [--repeat N] [--subjects 1,3,5]
 *
 * Every demonstration becomes START/END markers round its skeleton frames
 * (labelled with the action), one second of silence apart. With --order
 * shuffle the demonstrations of each of the --repeat passes come in a new
 * seeded order (the evaluation protocol). Defects of the files are handled
 * and reported, never passed on silently: all-zero frames and NaN joints
 * become NOT_TRACKED joints (the daemon rejects and counts them), duplicate
 * frame ids are dropped, missing or out-of-range label segments are
 * skipped, and demonstrations the daemon's defaults would drop (too short,
 * too long) are listed. The readers are the library's
 * (sodnf/offline/import.h); this is options, dispatch and the log writer.
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#define CLI_PROG "sodnf-import"
#include "cli.h"
#include "sodnf/error.h"
#include "sodnf/offline/csv.h"
#include "sodnf/offline/import.h"
#include "sodnf/offline/remap.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/outfile.h"
#include "sodnf/rng.h"
#include "sodnf/segment.h"

/* an allocation that cannot fail quietly: a message and exit 1 (tools/cli) */

typedef struct {
    sodnf_import_opts_t r; /* the readers' options */
    const char *out, *truth;
    double fps;
    double rest; /* s: each demonstration's first and last pose held this long, no gaps */
    double jitter; /* m: sd of the noise added to every joint coordinate of every frame written */
    int shuffle, repeat, markers;
    const char *stages; /* --stages PLAN: class-incremental streams */
    uint64_t seed;
} opts_t;

static const char *const unit_names[] = {"auto", "m", "cm", "mm", "in", "cmu", "units"};

/* the readers' notes: lines of a table (two spaces) as they are */
static void note(void *user, const char *line)
{
    (void)user;
    cli_eprintf("%s%s\n", line[0] == ' ' ? "" : "sodnf-import: ", line);
}

static int cmp_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The demonstrations' distinct labels, sorted: the classes of a plan. */
static char **sorted_classes(const sodnf_import_t *im, int *n)
{
    int nd = sodnf_import_num_demos(im);
    char **c = NEW(char *, nd ? nd : 1);
    *n = 0;
    for (int i = 0; i < nd; i++)
        c[(*n)++] = (char *)sodnf_import_demo(im, i)->label;
    qsort(c, (size_t)*n, sizeof *c, cmp_name);
    int u = 0;
    for (int i = 0; i < *n; i++)
        if (!u || strcmp(c[i], c[u - 1]))
            c[u++] = c[i];
    *n = u;
    return c;
}

static int in_stage(char **classes, int n, const char *label, const cli_stage_t *s)
{
    char *key = (char *)label;
    char **hit = bsearch(&key, classes, (size_t)n, sizeof *classes, cmp_name);
    int k = hit ? (int)(hit - classes) + 1 : 0;
    return k >= s->lo && k <= s->hi;
}

/* The demonstrations the daemon's defaults would drop, said and counted:
 * shorter than min_frames, longer than max_frames or max_duration. */
static void warn_lengths(const opts_t *o, const sodnf_import_t *im, int *short_, int *long_)
{
    sodnf_segment_params_t sp;
    sodnf_segment_params_default(&sp);
    for (int i = 0; i < sodnf_import_num_demos(im); i++) {
        const sodnf_import_demo_t *d = sodnf_import_demo(im, i);
        double dur = d->nf ? d->f[d->nf - 1].utime * 1e-6 : 0;
        /* without markers the daemon cuts the stream by hand speed itself:
         * a file is not a demonstration then, whatever its length */
        if (!o->markers)
            continue;
        if (d->label[0] && d->nf < sp.min_frames) {
            cli_eprintf("sodnf-import: %s: %d frames, fewer than the daemon's default min_frames %d: it will be dropped\n",
                    d->source, d->nf, sp.min_frames);
            (*short_)++;
        }
        if (d->label[0] && (d->nf > sp.max_frames || dur > sp.max_duration)) {
            cli_eprintf("sodnf-import: %s: %d frames (%.1f s), more than the daemon's defaults allow "
                            "(max_frames %d, max_duration %g s): it will be dropped unless they are raised\n",
                    d->source, d->nf, dur, sp.max_frames, sp.max_duration);
            (*long_)++;
        }
    }
}

/* The stages of the stream (--stages, else one of every demonstration and
 * --repeat passes) and, with stages, the sorted classes they name: how
 * many stages, or -1 said (nothing to free then). */
static int plan_stages(const opts_t *o, const sodnf_import_t *im, cli_stage_t *stage, char ***classes, int *nclass)
{
    stage[0] = (cli_stage_t){1, INT32_MAX, o->repeat};
    *classes = NULL;
    *nclass = 0;
    if (!o->stages)
        return 1;
    char perr[256];
    int nstage = cli_stages_parse(o->stages, stage, perr, sizeof perr);
    if (nstage < 0) {
        cli_eprintf("sodnf-import: --stages: %s\n", perr);
        return -1;
    }
    *classes = sorted_classes(im, nclass);
    for (int q = 0; q < nstage; q++)
        if (stage[q].hi > *nclass) {
            cli_eprintf("sodnf-import: --stages: stage %d names class %d, but the demonstrations have %d "
                        "classes (labels, sorted)\n", q + 1, stage[q].hi, *nclass);
            free(*classes); /* the names are the reader's */
            *classes = NULL;
            return -1;
        }
    return nstage;
}

static int write_log(const opts_t *o, const sodnf_import_t *im)
{
    int nd = sodnf_import_num_demos(im);
    sodnf_import_counts_t c;
    sodnf_import_counts(im, &c);
    char err[SODNF_PATH_MAX + 256];
    sodnf_outfile_t to;
    memset(&to, 0, sizeof to);
    sodnf_log_writer_t lw;
    if (sodnf_log_writer_begin(&lw, o->out, NULL, 0, err, sizeof err) < 0) {
        cli_eprintf("sodnf-import: %s\n", err);
        return -1;
    }
    lcm_eventlog_t *log = lw.log;
    int wbad = 0;
    sodnf_rng_t r, noise;
    sodnf_rng_seed(&r, o->seed);
    /* its own stream: the order of a seed stays what it was without jitter */
    sodnf_rng_seed(&noise, o->seed ^ 0x6a09e667f3bcc908ULL);
    int *order = NEW(int, nd ? nd : 1);
    int64_t t = 1000000;
    unsigned char buf[4096];
    FILE *tf = o->truth ? sodnf_outfile_open(&to, o->truth, NULL, 0, err, sizeof err) : NULL;
    if (o->truth && !tf) {
        cli_eprintf("sodnf-import: %s\n", err);
        sodnf_log_writer_abort(&lw);
        free(order);
        return -1;
    }
    if (tf)
        fprintf(tf, "label,start_utime,end_utime\n");
    uint64_t frames = 0;
    int short_ = 0, long_ = 0;
    warn_lengths(o, im, &short_, &long_);
    /* the stream: stages of classes, each a number of passes (without
     * --stages one stage, every demonstration, --repeat passes) */
    cli_stage_t stage[CLI_MAX_STAGES];
    char **classes = NULL;
    int nclass = 0, shown = 0, nstage = plan_stages(o, im, stage, &classes, &nclass);
    if (nstage < 0) {
        sodnf_log_writer_abort(&lw);
        sodnf_outfile_abort(&to);
        free(order);
        return -1;
    }
    for (int q = 0; o->stages && q < nstage; q++)
        cli_eprintf("sodnf-import: stage %d: classes %d-%d (%s .. %s), %d pass%s\n", q + 1, stage[q].lo, stage[q].hi,
                    classes[stage[q].lo - 1], classes[stage[q].hi - 1], stage[q].passes,
                    stage[q].passes > 1 ? "es" : "");
    for (int q = 0; q < nstage; q++)
    for (int pass = 0; pass < stage[q].passes; pass++) {
        int m = 0;
        for (int i = 0; i < nd; i++)
            if (!classes || in_stage(classes, nclass, sodnf_import_demo(im, i)->label, &stage[q]))
                order[m++] = i;
        if (o->shuffle)
            for (int i = m - 1; i > 0; i--) {
                int j = (int)sodnf_rng_below(&r, (uint64_t)i + 1), x = order[i];
                order[i] = order[j];
                order[j] = x;
            }
        for (int k = 0; k < m; k++) {
            const sodnf_import_demo_t *d = sodnf_import_demo(im, order[k]);
            if (d->nf == 0)
                continue;
            shown++;
            int marked = o->markers && d->label[0];
            int64_t mbody = d->marker_body >= 0 ? d->marker_body : d->f[0].body_id;
            if (marked) {
                int len = sodnf_msg_encode_marker(t, mbody, SODNF_SEGMENT_MARK_START, d->label, buf, sizeof buf);
                wbad |= len < 0 || sodnf_msg_log_write(log, SODNF_MSG_CH_MARKER, t, buf, len) < 0;
            }
            /* with --rest: the first pose held, frame by frame, before the
             * movement and the last after it, so a marker-less stream has
             * true rests whose ends are the demonstrations' boundaries */
            int nrest = (int)llround(o->rest * o->fps);
            int64_t dt = (int64_t)llround(1e6 / o->fps);
            int64_t base = t + (int64_t)nrest * dt;
            for (int q = 0; tf && q < d->ntruth; q++) {
                sodnf_csv_put_string(tf, d->truth[q].label);
                fprintf(tf, ",%" PRId64 ",%" PRId64 "\n", base + d->truth[q].t0, base + d->truth[q].t1);
            }
            if (tf && !d->ntruth && d->label[0]) {
                sodnf_csv_put_string(tf, d->label);
                fprintf(tf, ",%" PRId64 ",%" PRId64 "\n", base + d->f[0].utime, base + d->f[d->nf - 1].utime);
            }
            for (int i = -nrest; i < d->nf + nrest; i++) {
                int k = i < 0 ? 0 : i < d->nf ? i : d->nf - 1; /* the frame shown (held outside) */
                sodnf_joints_frame_t fr = d->f[k];
                fr.utime = base + d->f[k].utime + (int64_t)(i - k) * dt;
                t = fr.utime;
                /* a camera-grade tracker: each coordinate of each frame its own draw */
                for (int j = 0; o->jitter > 0 && j < fr.num_joints; j++)
                    for (int c = 0; c < 3; c++)
                        fr.position[j][c] += (float)(o->jitter * sodnf_rng_normal(&noise));
                int len = sodnf_msg_encode_frame(&fr, buf, sizeof buf);
                if (wbad || len < 0 || sodnf_msg_log_write(log, SODNF_MSG_CH_SKELETON, fr.utime, buf, len) < 0) {
                    cli_eprintf("sodnf-import: writing %s failed: %s (nothing written there)\n", o->out,
                            strerror(errno ? errno : EIO));
                    sodnf_log_writer_abort(&lw);
                    sodnf_outfile_abort(&to);
                    free(order);
                    return -1;
                }
                frames++;
            }
            if (marked) {
                int len = sodnf_msg_encode_marker(t, mbody, SODNF_SEGMENT_MARK_END, "", buf, sizeof buf);
                wbad |= len < 0 || sodnf_msg_log_write(log, SODNF_MSG_CH_MARKER, t, buf, len) < 0;
            }
            t += nrest ? dt : 1000000; /* back to back with rests, else a 1 s gap */
        }
    }
    free(order);
    free(classes); /* the names are the reader's */
    if (wbad) {
        cli_eprintf("sodnf-import: writing %s failed: %s (nothing written there)\n", o->out,
                strerror(errno ? errno : EIO));
        sodnf_log_writer_abort(&lw);
        sodnf_outfile_abort(&to);
        return -1;
    }
    if (sodnf_log_writer_commit(&lw, err, sizeof err) < 0 || (tf && sodnf_outfile_commit(&to, err, sizeof err) < 0)) {
        cli_eprintf("sodnf-import: %s\n", err);
        sodnf_outfile_abort(&to);
        return -1;
    }
    if (o->stages)
        cli_eprintf("sodnf-import: %d files, %d demonstrations, %d presented in %d stages (%s), %" PRIu64
                    " frames to %s (%s order, seed %" PRIu64 ")\n",
                    c.files, nd, shown, nstage, o->stages, frames, o->out, o->shuffle ? "shuffled" : "file", o->seed);
    else
        cli_eprintf("sodnf-import: %d files, %d demonstrations x %d pass%s, %" PRIu64 " frames to %s (%s order, seed %" PRIu64
                    ")\n",
                    c.files, nd, o->repeat, o->repeat > 1 ? "es" : "", frames, o->out, o->shuffle ? "shuffled" : "file",
                    o->seed);
    cli_eprintf("sodnf-import: defects: %d all-zero frames, %d NaN joints (both sent as not tracked), "
                    "%d repeated frame ids dropped, %d label segments skipped, %d too short, %d too long\n",
            c.zero_frames, c.nan_joints, c.dup_ids, c.skipped_segments, short_, long_);
    return 0;
}

static const char usage[] =
    "usage: sodnf-import msr FILE|DIR ... --out LOG [--fps 15] [--actions 1-12,17-20]\n"
               "                    [--label action|full: aNN, or aNN_sSS_eEE with subject and repetition]\n"
               "       sodnf-import utkinect JOINTS_DIR --out LOG [--labels FILE] [--no-markers]\n"
               "                    [--actions pickUp,throw,...] [--fps 30]\n"
               "                    [--label action|full: the action, or ACTION_sSS_eEE with subject]\n"
               "                    [--truth T.csv: with --no-markers, the label file's segments\n"
               "                    as label,start_utime,end_utime in the log's time]\n"
               "       sodnf-import csv FILE ... --out LOG [--joint-set kinect_v2|kinect_v1|openni|mediapipe]\n"
               "                    [--units auto|m|cm|mm|in|cmu|M] [--arm right|left|both] [--flip-x]\n"
               "       sodnf-import bvh FILE.bvh ... --out LOG [--map FILE] [--units auto|m|cm|mm|in|cmu|M]\n"
               "       sodnf-import azure FILE.json ... --out LOG    (Azure Kinect / Orbbec body tracking)\n"
               "       sodnf-import mediapipe FILE.json|FILE.csv ... --out LOG [--min-visibility 0.5]\n"
               "       sodnf-import kard FILE.txt|DIR ... --out LOG [--fps 30] [--actions 15] [--label full]\n"
               "                    (KARD / OpenNI text: 15 'x y z' lines a frame, mm, OpenNI axes)\n"
               "  bvh, azure, mediapipe, kard: each file is one demonstration, labelled --tag TEXT or\n"
               "            the file's name without its extension (kard: aNN, as msr); --arm names the\n"
               "            arm whose joints must be there (default right; both: both arms'; the daemon\n"
               "            reads an arm a file lacks as not seen); every body a file holds is\n"
               "            kept with its id\n"
               "  --units: cmu is the CMU mocap database's unit (1/0.45 in, its BVH conversions'); M a\n"
               "            number of metres per unit; auto takes the first of m, cm, mm, in, cmu that\n"
               "            gives an upper arm of 0.15..0.5 m (cmu before in for CMU-named BVH files)\n"
               "  common: --order file|shuffle  --seed S  --repeat N (passes)  --subjects 1,3,5-7\n"
               "  --stages PLAN: class-incremental streams instead of --repeat: 'FIRST-LAST:PASSES,...'\n"
               "            (classes 1-based in the sorted order of the labels), e.g. 1-5:2,1-10:2 shows\n"
               "            the first half of the classes for two passes, then all for two\n"
               "  --no-markers: no START/END markers: the daemon finds the movements by hand speed (any\n"
               "            format; a file is then not one demonstration, so its length does not matter)\n"
               "  --rest S: hold each demonstration's first and last pose S seconds (at --fps), back to\n"
               "            back with no gaps; with --no-markers --truth T.csv, T.csv gets each\n"
               "            demonstration as label,start_utime,end_utime (a marker-less test stream)\n"
               "  --jitter M: add noise of sd M metres to every joint coordinate of every frame (each\n"
               "            its own draw, seeded from --seed; the order does not change): camera-grade\n"
               "            tracking from clean recordings\n"
               "  --maps DIR (msr): write DIR/msr_action_names.csv (label -> action name)\n";
/* (two literals: C11 compilers need not take one over 4095 characters) */
static const char usage_formats[] =
               "generic CSV (UTF-8, with or without a byte order mark; CRLF or LF; fields quoted as\n"
               "spreadsheets write them; columns in any order, unknown ones ignored):\n"
               "  time                 seconds\n"
               "  label                the demonstration's label (any length; empty: none)\n"
               "  demo                 optional: numbers demonstrations explicitly\n"
               "  <Joint>_x, _y, _z    the joint's position in the camera's frame as the Kinect\n"
               "                       SDK gives it (x to the sensor's left, y up, z along its\n"
               "                       view), in --units:\n"
               "                       auto decides from the upper arm's length (0.15..0.5 m), and\n"
               "                       an implausible length is an error saying which unit it looks like\n"
               "  <Joint>_state        optional: 0/1/2 or not_tracked/inferred/tracked\n"
               "  <Joint>_conf         optional: confidence 0..1 (>= 0.5 tracked, >= 0.2 inferred)\n"
               "  A new demonstration starts at each change of label (or of demo) and at each\n"
               "  file. An empty or non-finite coordinate makes the joint not tracked in that\n"
               "  frame. The chosen arm's shoulder, elbow and wrist, SpineMid and SpineShoulder\n"
               "  (v1: Spine, ShoulderCenter) must have columns; Hand (and v2's HandTip and Thumb)\n"
               "  give the wrist angles. Joint names:\n"
               "  Kinect v2: SpineBase SpineMid Neck Head ShoulderLeft ElbowLeft WristLeft HandLeft\n"
               "    ShoulderRight ElbowRight WristRight HandRight HipLeft KneeLeft AnkleLeft FootLeft\n"
               "    HipRight KneeRight AnkleRight FootRight SpineShoulder HandTipLeft ThumbLeft\n"
               "    HandTipRight ThumbRight\n"
               "  Kinect v1: HipCenter Spine ShoulderCenter Head ShoulderLeft ElbowLeft WristLeft\n"
               "    HandLeft ShoulderRight ElbowRight WristRight HandRight HipLeft KneeLeft AnkleLeft\n"
               "    FootLeft HipRight KneeRight AnkleRight FootRight\n"
               "  OpenNI / NiTE (15; JOINT_LEFT_HAND and left_hand alike): Head Neck Torso LeftShoulder\n"
               "    LeftElbow LeftHand RightShoulder RightElbow RightHand LeftHip LeftKnee LeftFoot\n"
               "    RightHip RightKnee RightFoot. It has no wrist: its Hand ends the forearm and is\n"
               "    sent as the Kinect wrist, so the four arm angles are measured and the three\n"
               "    wrist angles are not (they stay 0). Torso is SpineMid, Neck SpineShoulder.\n"
               "  MediaPipe Pose (33, world landmarks in metres, x right and y down, turned into\n"
               "    Kinect axes): nose left_eye_inner left_eye left_eye_outer right_eye_inner\n"
               "    right_eye right_eye_outer left_ear right_ear mouth_left mouth_right left_shoulder\n"
               "    right_shoulder left_elbow right_elbow left_wrist right_wrist left_pinky right_pinky\n"
               "    left_index right_index left_thumb right_thumb left_hip right_hip left_knee\n"
               "    right_knee left_ankle right_ankle left_heel right_heel left_foot_index\n"
               "    right_foot_index, each with _x _y _z and optional _visibility (below\n"
               "    --min-visibility: not tracked). It has no spine: SpineShoulder is the shoulders'\n"
               "    midpoint, SpineMid the mean of shoulders and hips, the hand tip the index, the\n"
               "    hand between index and pinky.\n"
               "--units: auto decides from the upper arm's median length (0.15..0.5 m; cm before in);\n"
               "  azure is mm and mediapipe m unless given; M is metres per unit of the file\n"
               "--flip-x: negate x (a tracker whose x points to the sensor's right)\n"
               "bvh: joints by name: the CMU (LeftArm LeftForeArm LeftHand LeftFingerBase LThumb),\n"
               "  Mixamo (mixamorig:LeftArm ... LeftHandMiddle1 LeftHandThumb4) and humanoid (LeftUpperArm\n"
               "  LeftLowerArm LeftHand, Chest, Neck) namings are built in, the one that fits best\n"
               "  wins; --map FILE gives 'BVH_NAME KINECT_V2_NAME' per line instead. End Sites are\n"
               "  '<joint>_end'. SpineShoulder is the neck's base, SpineMid the spine's middle.\n"
               "More in docs/importing.md.\n";

/* --actions / --subjects: checked whole here (a usage error, exit 2),
 * never cut to fit. */
static void selection(cli_t *cl, const char *name, const char *v, char *to, size_t cap, int names)
{
    char lerr[200];
    if (v && strlen(v) >= cap)
        cli_fail(cl, "--%s: over %zu characters", name, cap - 1);
    else if (v && sodnf_import_list_check(v, names, lerr, sizeof lerr) < 0)
        cli_fail(cl, "--%s: %s", name, lerr);
    else
        snprintf(to, cap, "%s", v ? v : "");
}

int main(int argc, char **argv)
{
    opts_t o;
    memset(&o, 0, sizeof o);
    sodnf_import_opts_default(&o.r);
    o.fps = -1; /* the format's own rate unless given */
    o.repeat = 1;
    o.markers = 1;
    o.seed = 1;
    const char *inputs[2048], *maps = NULL, *kind = NULL;
    int ninputs = 0, k = -1, no_markers = 0;
    static char help[sizeof usage + sizeof usage_formats];
    snprintf(help, sizeof help, "%s%s", usage, usage_formats);
    cli_spec_t spec = {"sodnf-import", help, NULL, NULL, 0, NULL};
    cli_t cl;
    if (cli_begin(&cl, &spec, argc, argv) != 0)
        return cli_exit(&cl);
    while (cli_more(&cl)) {
        const char *v = NULL;
        if (cli_opt_double(&cl, "fps", 1e-6, 10000, &o.fps) ||
            cli_opt_double(&cl, "rest", 0, 60, &o.rest) || cli_opt_double(&cl, "jitter", 0, 1, &o.jitter) ||
            cli_opt(&cl, "out", &o.out) ||
            cli_opt(&cl, "maps", &maps) || cli_opt(&cl, "truth", &o.truth) ||
            cli_flag(&cl, "no_markers", &no_markers) || cli_opt_u64(&cl, "seed", &o.seed) ||
            cli_opt_int(&cl, "repeat", 1, 1000, &o.repeat)) {
        } else if (cli_opt(&cl, "stages", &o.stages)) {
            cli_stage_t st[CLI_MAX_STAGES];
            char perr[256];
            if (o.stages && cli_stages_parse(o.stages, st, perr, sizeof perr) < 0)
                cli_fail(&cl, "--stages: %s", perr);
        } else if (cli_opt(&cl, "actions", &v)) {
            selection(&cl, "actions", v, o.r.actions, sizeof o.r.actions, 1);
        } else if (cli_opt(&cl, "subjects", &v)) {
            selection(&cl, "subjects", v, o.r.subjects, sizeof o.r.subjects, 0);
        } else if (cli_opt(&cl, "labels", &v)) {
            snprintf(o.r.labels, sizeof o.r.labels, "%s", v ? v : "");
        } else if (cli_opt(&cl, "joint_set", &v)) {
            snprintf(o.r.joint_set, sizeof o.r.joint_set, "%s", v ? v : "");
            if (v && !sodnf_joints_by_name(o.r.joint_set) &&
                (!sodnf_remap_by_name(o.r.joint_set) || !strcmp(o.r.joint_set, "azure")))
                cli_fail(&cl, "--joint-set: '%s' is not kinect_v2, kinect_v1, openni or mediapipe", o.r.joint_set);
        } else if (cli_opt(&cl, "units", &v)) {
            o.r.units = -1;
            for (int u = SODNF_UNIT_AUTO; u < SODNF_UNIT_SCALE && v; u++)
                if (!strcmp(v, unit_names[u]))
                    o.r.units = u;
            if (o.r.units < 0 && v) {
                char *e;
                double m = strtod(v, &e);
                if (e != v && !*e && m > 0 && m <= 10) {
                    o.r.units = SODNF_UNIT_SCALE;
                    o.r.unit_scale = m;
                }
            }
            if (o.r.units < 0)
                cli_fail(&cl, "--units: '%s' is not m, cm, mm, in, cmu, auto or metres per unit (0 < M <= 10)", v ? v : "");
        } else if (cli_opt(&cl, "map", &o.r.map) || cli_opt(&cl, "tag", &o.r.tag) ||
                   cli_flag(&cl, "flip_x", &o.r.flip_x) ||
                   cli_opt_double(&cl, "min_visibility", 0, 1, &o.r.min_visibility)) {
        } else if (cli_opt(&cl, "arm", &v)) {
            o.r.arm = v && !strcmp(v, "left") ? SODNF_ARM_LEFT : v && !strcmp(v, "both") ? SODNF_ARM_BOTH : SODNF_ARM_RIGHT;
            if (!v || (strcmp(v, "left") && strcmp(v, "right") && strcmp(v, "both")))
                cli_fail(&cl, "--arm: '%s' is not right, left or both", v ? v : "");
        } else if (cli_opt(&cl, "order", &v)) {
            if (v && strcmp(v, "file") && strcmp(v, "shuffle"))
                cli_fail(&cl, "--order: '%s' is not file or shuffle", v);
            o.shuffle = v && !strcmp(v, "shuffle");
        } else if (cli_opt(&cl, "label", &v)) {
            if (v && strcmp(v, "action") && strcmp(v, "full"))
                cli_fail(&cl, "--label: '%s' is not action or full", v);
            o.r.full_label = v && !strcmp(v, "full");
        } else if (cli_positional(&cl, &v)) {
            if (!kind) {
                kind = v;
                if ((k = sodnf_import_format_by_name(kind)) < 0)
                    cli_fail(&cl, "'%s' is not msr, utkinect, csv, bvh, azure, mediapipe or kard", kind);
            } else if (ninputs < 2048)
                inputs[ninputs++] = v;
            else
                cli_fail(&cl, "more than 2048 inputs");
        } else
            cli_param(&cl);
    }
    if (cli_end(&cl) != 0)
        return cli_exit(&cl);
    cli_free(&cl);
    if (!kind) {
        cli_eprintf("sodnf-import: give the format (msr, utkinect, csv, bvh, azure, mediapipe or kard) first (see --help)\n");
        return 2;
    }
    if (no_markers)
        o.markers = 0;
    if (o.fps < 0)
        o.fps = k == 0 ? 15 : 30;
    if (!o.out || !ninputs) {
        cli_eprintf("sodnf-import: give the input files and --out LOG (see --help)\n");
        return 2;
    }
    {
        char err[2 * SODNF_PATH_MAX + 256];
        /* every input, --out, --truth, --map, the label file: one helper */
        static sodnf_path_use_t use[2048 + 4 + CLI_MAX_READ];
        int nu = 0;
        for (int i = 0; i < ninputs; i++)
            use[nu++] = (sodnf_path_use_t){"the input", inputs[i], 0};
        use[nu++] = (sodnf_path_use_t){"--out", o.out, 1};
        use[nu++] = (sodnf_path_use_t){"--truth", o.truth, 1};
        use[nu++] = (sodnf_path_use_t){"--map", o.r.map, 0};
        use[nu++] = (sodnf_path_use_t){"--labels", o.r.labels, 0};
        nu = cli_inputs_add(&cl, use, nu, (int)(sizeof use / sizeof use[0]));
        if (sodnf_paths_distinct(use, nu, err, sizeof err) < 0) {
            cli_eprintf("sodnf-import: %s\n", err);
            return 2;
        }
        const char *outs[] = {o.out, o.truth};
        for (int q = 0; q < 2; q++)
            if (outs[q] && sodnf_outfile_check(outs[q], inputs, ninputs, err, sizeof err) < 0) {
                cli_eprintf("sodnf-import: %s\n", err);
                return 2;
            }
        /* both creatable before either is written (and before reading) */
        for (int q = 0; q < 2; q++)
            if (outs[q] && sodnf_outfile_probe(outs[q], inputs, ninputs, err, sizeof err) < 0) {
                cli_eprintf("sodnf-import: %s: nothing written\n", err);
                return 1;
            }
        if (o.truth && !strcmp(o.truth, o.out)) {
            cli_eprintf("sodnf-import: --out and --truth are both %s\n", o.out);
            return 2;
        }
    }
    o.r.fps = o.fps;
    o.r.markers = o.markers;
    o.r.want_truth = o.truth != NULL;
    if (k == SODNF_IMPORT_UTKINECT && !o.r.labels[0])
        snprintf(o.r.labels, sizeof o.r.labels, "%s/actionLabel.txt", inputs[0]);
    char err[SODNF_PATH_MAX + 1024];
    errno = 0;
    sodnf_import_t *im = sodnf_import_create(k, &o.r, note, NULL, err, sizeof err);
    if (!im) {
        cli_eprintf("sodnf-import: %s\n", err);
        return errno == SODNF_ECONFIG ? 2 : 1; /* the options (exit rule: 2), or a file */
    }
    int fails = 0;
    for (int i = 0; i < ninputs; i++) {
        char **files = NULL;
        int nfiles = 1;
        struct stat st;
        if (stat(inputs[i], &st) == 0 && S_ISDIR(st.st_mode)) {
            nfiles = sodnf_import_list(k, inputs[i], &files);
            if (nfiles <= 0) {
                cli_eprintf("sodnf-import: %s: %s\n", inputs[i], nfiles < 0 ? strerror(errno) : "no input files");
                fails++;
                continue;
            }
        }
        for (int j = 0; j < nfiles; j++)
            if (sodnf_import_file(im, files ? files[j] : inputs[i], err, sizeof err) < 0) {
                cli_eprintf("sodnf-import: %s\n", err);
                fails++;
            }
        if (files) {
            for (int j = 0; j < nfiles; j++)
                free(files[j]);
            free(files);
        }
    }
    if (maps && k == 0) {
        char p[4200];
        mkdir(maps, 0755);
        snprintf(p, sizeof p, "%s/msr_action_names.csv", maps);
        char err[SODNF_PATH_MAX + 256];
        sodnf_outfile_t mo;
        FILE *f = sodnf_outfile_open(&mo, p, NULL, 0, err, sizeof err);
        if (f) {
            for (int a = 0; a < 20; a++)
                fprintf(f, "a%02d,%s\n", a + 1, sodnf_import_msr_action(a + 1));
        }
        if (!f || sodnf_outfile_commit(&mo, err, sizeof err) < 0) {
            cli_eprintf("sodnf-import: --maps %s\n", err);
            fails++;
        }
    }
    /* one refused file refuses the import: a log missing a file's
     * demonstrations must not look complete */
    if (fails) {
        cli_eprintf("sodnf-import: %d input file%s refused (above): nothing written\n", fails, fails > 1 ? "s" : "");
        sodnf_import_destroy(im);
        return 1;
    }
    int nd = sodnf_import_num_demos(im);
    int rc = nd ? write_log(&o, im) : -1;
    if (!nd)
        cli_eprintf("sodnf-import: nothing to write (no demonstrations selected)\n");
    sodnf_import_destroy(im);
    return rc < 0 ? 1 : fails ? 1 : 0;
}
