/*
 * sodnf-import: public skeleton recordings -> LCM logs that sodnfd replays.
 *
 *   sodnf-import msr FILE|DIR ... --out LOG [--fps 15] [--actions 1-12,17-20]
 *   sodnf-import utkinect JOINTS_DIR --out LOG [--labels actionLabel.txt]
 *                [--no-markers] [--actions pickUp,throw,...]
 *   sodnf-import csv FILE ... --out LOG [--joint-set kinect_v2|kinect_v1]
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
 * too long) are listed.
 */
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "cli.h"
#include "sodnf/offline/bodyjson.h"
#include "sodnf/offline/bvh.h"
#include "sodnf/offline/csv.h"
#include "sodnf/offline/remap.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/outfile.h"
#include "sodnf/rng.h"
#include "sodnf/segment.h"

/* an allocation that cannot fail quietly: a message and exit 1 (tools/cli) */
#define NEW(T, n) ((T *)cli_xrealloc("sodnf-import", NULL, (size_t)(n), sizeof(T)))

/* MSR Action3D rows (1-based, our reading of the data, see its README) ->
 * Kinect v1 SDK indices (0-based) */
static const int msr_to_v1[20] = {
    /* row 1 L shoulder */ 4, /* 2 R shoulder */ 8, /* 3 neck */ 2, /* 4 spine */ 1,
    /* 5 L hip */ 12, /* 6 R hip */ 16, /* 7 hip centre */ 0, /* 8 L elbow */ 5,
    /* 9 R elbow */ 9, /* 10 L wrist */ 6, /* 11 R wrist */ 10, /* 12 L hand */ 7,
    /* 13 R hand */ 11, /* 14 L knee */ 13, /* 15 R knee */ 17, /* 16 L ankle */ 14,
    /* 17 R ankle */ 18, /* 18 L foot */ 15, /* 19 R foot */ 19, /* 20 head */ 3};

static const char *msr_names[20] = {"high arm wave", "horizontal arm wave", "hammer", "hand catch",
                                    "forward punch", "high throw", "draw x", "draw tick", "draw circle",
                                    "hand clap", "two hand wave", "side-boxing", "bend", "forward kick",
                                    "side kick", "jogging", "tennis swing", "tennis serve", "golf swing",
                                    "pick up & throw"};

typedef struct {
    char label[32];
    int64_t t0, t1; /* relative to the demonstration's start */
} truth_t;

typedef struct {
    int nf;
    sodnf_joints_frame_t *f; /* utime relative to the demonstration's start */
    char label[1024], source[128];
    int64_t marker_body; /* the body_id markers carry (0: the followed body; -1: the first frame's) */
    int ntruth;
    truth_t truth[16]; /* labelled segments inside an unmarked recording */
} demo_t;

typedef struct {
    demo_t *d;
    int n, cap;
    int zero_frames, nan_joints, dup_ids, skipped_segments, files;
} set_t;

typedef struct {
    const char *out, *truth;
    double fps;
    double rest; /* s: each demonstration's first and last pose held this long, no gaps */
    int shuffle, repeat, markers, full_label;
    uint64_t seed;
    char actions[512], subjects[256], labels[4096], joint_set[32];
    int units; /* 0 auto (the format's own where it has one), 1 m, 2 cm, 3 mm, 4 in, 5 unit_scale */
    double unit_scale; /* metres per unit, with units 5 */
    int arm;   /* the arm whose joints must be there (SODNF_ARM_*) */
    int flip_x; /* negate x (a tracker whose x points to the sensor's right) */
    double min_visibility; /* MediaPipe: below it a landmark is not tracked */
    const char *map, *tag; /* BVH: --map FILE; the label of the new formats' demonstrations */
} opts_t;

static demo_t *add_demo(set_t *s)
{
    if (s->n == s->cap) {
        int nc = s->cap ? 2 * s->cap : 64;
        demo_t *nd = realloc(s->d, sizeof(demo_t) * (size_t)nc);
        if (!nd) {
            fprintf(stderr, "sodnf-import: out of memory\n");
            exit(1);
        }
        s->d = nd;
        s->cap = nc;
    }
    demo_t *d = &s->d[s->n++];
    memset(d, 0, sizeof *d);
    d->marker_body = -1; /* the first frame's body */
    return d;
}

static int in_list(const char *list, int v, const char *name)
{
    if (!list[0])
        return 1;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", list);
    for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
        if (name && strcmp(t, name) == 0)
            return 1;
        int a, b;
        if (sscanf(t, "%d-%d", &a, &b) == 2 && v >= a && v <= b)
            return 1;
        if (sscanf(t, "%d", &a) == 1 && !strchr(t, '-') && a == v)
            return 1;
    }
    return 0;
}

/* A joint's position from the file: zero or NaN -> not tracked. */
static void put_joint(sodnf_joints_frame_t *f, int j, double x, double y, double z, int8_t state, set_t *s)
{
    if (!isfinite(x) || !isfinite(y) || !isfinite(z)) {
        s->nan_joints++;
        state = SODNF_JOINT_NOT_TRACKED;
        x = y = z = 0;
    }
    f->position[j][0] = (float)x;
    f->position[j][1] = (float)y;
    f->position[j][2] = (float)z;
    f->state[j] = state;
}

static int all_zero(const sodnf_joints_frame_t *f)
{
    for (int j = 0; j < f->num_joints; j++)
        if (f->position[j][0] != 0 || f->position[j][1] != 0 || f->position[j][2] != 0)
            return 0;
    return 1;
}

static void mark_zero(sodnf_joints_frame_t *f, set_t *s)
{
    if (!all_zero(f))
        return;
    s->zero_frames++;
    for (int j = 0; j < f->num_joints; j++)
        f->state[j] = SODNF_JOINT_NOT_TRACKED;
}

/* ---- MSR Action3D ---- */

static int msr_file(const char *path, const opts_t *o, set_t *s)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    int a, sj, e;
    if (sscanf(base, "a%d_s%d_e%d_skeleton3D.txt", &a, &sj, &e) != 3) {
        fprintf(stderr, "sodnf-import: %s: not an MSR Action3D skeleton file name (aAA_sSS_eEE_skeleton3D.txt)\n", path);
        return -1;
    }
    if (!in_list(o->actions, a, NULL) || !in_list(o->subjects, sj, NULL))
        return 0;
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "sodnf-import: %s: %s\n", path, strerror(errno));
        return -1;
    }
    double v[4];
    int rows = 0, bad = 0, cap = 0;
    demo_t *d = add_demo(s);
    if (o->full_label) /* action, subject and repetition: map them with sodnf-group --criterion */
        snprintf(d->label, sizeof d->label, "a%02d_s%02d_e%02d", a, sj, e);
    else
        snprintf(d->label, sizeof d->label, "a%02d", a);
    snprintf(d->source, sizeof d->source, "%s", base);
    char line[256];
    while (fgets(line, sizeof line, f)) {
        if (!line[0] || line[0] == '\n')
            continue;
        int k = sscanf(line, "%lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]);
        if (k != 4) {
            bad++;
            v[0] = v[1] = v[2] = NAN;
            v[3] = 0;
        }
        int fi = rows / 20, ji = rows % 20;
        if (fi >= cap) {
            cap = cap ? 2 * cap : 64;
            sodnf_joints_frame_t *nf = realloc(d->f, sizeof(sodnf_joints_frame_t) * (size_t)cap);
            if (!nf) {
                fclose(f);
                return -1;
            }
            d->f = nf;
        }
        sodnf_joints_frame_t *fr = &d->f[fi];
        if (ji == 0) {
            memset(fr, 0, sizeof *fr);
            fr->utime = (int64_t)llround(fi * 1e6 / o->fps);
            fr->body_id = 1; /* one person in front of the camera: a log is one session */
            fr->joint_set = SODNF_JOINT_SET_KINECT_V1;
            fr->num_joints = 20;
        }
        /* c is a confidence-like value: 0 means the position was inferred */
        put_joint(fr, msr_to_v1[ji], v[0], v[1], v[2], v[3] > 0 ? SODNF_JOINT_TRACKED : SODNF_JOINT_INFERRED, s);
        rows++;
    }
    fclose(f);
    if (rows % 20) {
        fprintf(stderr, "sodnf-import: %s: %d lines is not a whole number of 20-joint frames; the last %d dropped\n",
                path, rows, rows % 20);
    }
    if (bad)
        fprintf(stderr, "sodnf-import: %s: %d unreadable lines (their joints not tracked)\n", path, bad);
    d->nf = rows / 20;
    for (int i = 0; i < d->nf; i++)
        mark_zero(&d->f[i], s);
    s->files++;
    return 0;
}

static int is_dir(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0 && S_ISDIR(st.st_mode);
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The files of dir ending in suffix, sorted. */
static int list_dir(const char *dir, const char *suffix, char ***out)
{
    DIR *dp = opendir(dir);
    if (!dp)
        return -1;
    struct dirent *e;
    int n = 0, cap = 0;
    *out = NULL;
    while ((e = readdir(dp))) {
        size_t l = strlen(e->d_name), sl = strlen(suffix);
        if (l < sl || strcmp(e->d_name + l - sl, suffix) != 0)
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            *out = cli_xrealloc("sodnf-import", *out, (size_t)cap, sizeof(char *));
        }
        char *p = NEW(char, strlen(dir) + l + 2);
        sprintf(p, "%s/%s", dir, e->d_name);
        (*out)[n++] = p;
    }
    closedir(dp);
    if (n)
        qsort(*out, (size_t)n, sizeof(char *), cmp_str);
    return n;
}

/* ---- UTKinect-Action3D ---- */

typedef struct {
    char seq[16], action[32];
    long first, last; /* -1: missing */
} seg_t;

static int read_labels(const char *path, seg_t **out)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    char line[256], seq[16] = "";
    int n = 0, cap = 0;
    *out = NULL;
    while (fgets(line, sizeof line, f)) {
        char a[32], x[32], y[32];
        if (sscanf(line, "s%*d_e%*d%c", a) == 1 && line[0] == 's' && !strchr(line, ':')) {
            sscanf(line, "%15s", seq);
            continue;
        }
        if (sscanf(line, " %31[^:]: %31s %31s", a, x, y) != 3)
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 256;
            *out = cli_xrealloc("sodnf-import", *out, (size_t)cap, sizeof(seg_t));
        }
        seg_t *s = &(*out)[n++];
        snprintf(s->seq, sizeof s->seq, "%s", seq);
        snprintf(s->action, sizeof s->action, "%s", a);
        char *e1, *e2;
        s->first = strtol(x, &e1, 10);
        s->last = strtol(y, &e2, 10);
        if (*e1 || *e2)
            s->first = s->last = -1; /* "NaN NaN": missing */
    }
    fclose(f);
    return n;
}

typedef struct {
    long id;
    sodnf_joints_frame_t f;
} utk_row_t;

static int utk_file(const char *path, const opts_t *o, const seg_t *segs, int nseg, set_t *s)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    int sj, e;
    if (sscanf(base, "joints_s%d_e%d.txt", &sj, &e) != 2) {
        fprintf(stderr, "sodnf-import: %s: not a UTKinect joints file name (joints_sSS_eEE.txt)\n", path);
        return -1;
    }
    if (!in_list(o->subjects, sj, NULL))
        return 0;
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "sodnf-import: %s: %s\n", path, strerror(errno));
        return -1;
    }
    utk_row_t *rows = NULL;
    int n = 0, cap = 0, bad = 0;
    char line[4096];
    while (fgets(line, sizeof line, f)) {
        char *p = line, *q;
        long id = strtol(p, &q, 10);
        if (q == p)
            continue;
        double v[60];
        int k = 0;
        for (p = q; k < 60; k++, p = q) {
            v[k] = strtod(p, &q);
            if (q == p)
                break;
        }
        if (k != 60) {
            bad++;
            continue;
        }
        if (n && id <= rows[n - 1].id) { /* repeated (or backwards) frame ids */
            s->dup_ids++;
            continue;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 1024;
            rows = cli_xrealloc("sodnf-import", rows, (size_t)cap, sizeof(utk_row_t));
        }
        utk_row_t *r = &rows[n++];
        memset(r, 0, sizeof *r);
        r->id = id;
        r->f.body_id = 1;
        r->f.joint_set = SODNF_JOINT_SET_KINECT_V1;
        r->f.num_joints = 20;
        for (int j = 0; j < 20; j++)
            put_joint(&r->f, j, v[3 * j], v[3 * j + 1], v[3 * j + 2], SODNF_JOINT_TRACKED, s);
        mark_zero(&r->f, s);
    }
    fclose(f);
    if (bad)
        fprintf(stderr, "sodnf-import: %s: %d lines without 61 numbers skipped\n", path, bad);
    char seq[16];
    snprintf(seq, sizeof seq, "s%02d_e%02d", sj, e);
    s->files++;
    double dt = 1e6 / o->fps;
    if (!o->markers || !segs) { /* the whole recording, segmentation left to the daemon */
        demo_t *d = add_demo(s);
        snprintf(d->source, sizeof d->source, "%s", base);
        d->nf = n;
        d->f = NEW(sodnf_joints_frame_t, n ? n : 1);
        for (int i = 0; i < n; i++) {
            d->f[i] = rows[i].f;
            d->f[i].utime = (int64_t)llround((rows[i].id - rows[0].id) * dt);
        }
        d->label[0] = 0;
        /* the label file's segments, for judging automatic segmentation */
        for (int k = 0; k < nseg && segs && n; k++) {
            const seg_t *g = &segs[k];
            if (strcmp(g->seq, seq) != 0 || g->first < 0 || d->ntruth == 16 || !in_list(o->actions, -1, g->action))
                continue;
            truth_t *t = &d->truth[d->ntruth++];
            snprintf(t->label, sizeof t->label, "%s", g->action);
            t->t0 = (int64_t)llround((g->first - rows[0].id) * dt);
            t->t1 = (int64_t)llround((g->last - rows[0].id) * dt);
        }
        free(rows);
        return 0;
    }
    for (int k = 0; k < nseg; k++) {
        const seg_t *g = &segs[k];
        if (strcmp(g->seq, seq) != 0 || !in_list(o->actions, -1, g->action))
            continue;
        if (g->first < 0) {
            fprintf(stderr, "sodnf-import: %s %s: no frames in the label file (NaN): skipped\n", seq, g->action);
            s->skipped_segments++;
            continue;
        }
        int i0 = -1, i1 = -1;
        for (int i = 0; i < n; i++)
            if (rows[i].id >= g->first && rows[i].id <= g->last) {
                if (i0 < 0)
                    i0 = i;
                i1 = i;
            }
        if (i0 < 0 || g->last < g->first) {
            fprintf(stderr, "sodnf-import: %s %s: frames %ld..%ld not in the recording: skipped\n", seq, g->action,
                    g->first, g->last);
            s->skipped_segments++;
            continue;
        }
        demo_t *d = add_demo(s);
        if (o->full_label) /* the subject too, for a leave-one-subject-out ceiling */
            snprintf(d->label, sizeof d->label, "%s_%s", g->action, seq);
        else
            snprintf(d->label, sizeof d->label, "%s", g->action);
        snprintf(d->source, sizeof d->source, "%s %ld-%ld", seq, g->first, g->last);
        d->nf = i1 - i0 + 1;
        d->f = NEW(sodnf_joints_frame_t, d->nf);
        for (int i = i0; i <= i1; i++) {
            d->f[i - i0] = rows[i].f;
            d->f[i - i0].utime = (int64_t)llround((rows[i].id - rows[i0].id) * dt);
        }
    }
    free(rows);
    return 0;
}

/* ---- generic CSV ---- */

/* ---- generic CSV ---- */

/* Tracking state of one joint in one frame, from its optional columns. */
static int state_value(const char *v, int *out)
{
    if (!strcmp(v, "2") || !strcasecmp(v, "tracked"))
        *out = SODNF_JOINT_TRACKED;
    else if (!strcmp(v, "1") || !strcasecmp(v, "inferred"))
        *out = SODNF_JOINT_INFERRED;
    else if (!strcmp(v, "0") || !strcasecmp(v, "not_tracked") || !v[0])
        *out = SODNF_JOINT_NOT_TRACKED;
    else
        return -1;
    return 0;
}

/* Median of the upper-arm lengths over a file's frames: the unit's tell. */
static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* --units: auto, the named ones, or M metres per unit (U_SCALE). "cmu" is
 * the unit of the CMU motion capture database and of its widely used BVH
 * conversions: ASF "length 0.45", i.e. 1/0.45 inch. */
enum { U_AUTO, U_M, U_CM, U_MM, U_IN, U_CMU, U_SCALE };
static const char *const unit_names[] = {"auto", "m", "cm", "mm", "in", "cmu", "units"};
static const double unit_metres[] = {1, 1, 0.01, 0.001, 0.0254, 0.0254 / 0.45, 1};

static double unit_scale(const opts_t *o, int u) { return u == U_SCALE ? o->unit_scale : unit_metres[u]; }

static int arm_fits(double med, int u) { return med * unit_metres[u] >= 0.15 && med * unit_metres[u] <= 0.5; }

/* The first unit (m, cm, mm, in, cmu) in which this upper arm is 0.15..0.5
 * m; cmu before in (their ranges overlap) for a file named the CMU way. */
static int unit_looks(double med, int cmu_named)
{
    if (cmu_named && arm_fits(med, U_CMU))
        return U_CMU;
    for (int u = U_M; u <= U_CMU; u++)
        if (arm_fits(med, u))
            return u;
    return 0;
}

/* After a file's demonstrations [first_demo, s->n) are read in its own
 * unit and axes: the unit (--units, else the format's own, else from the
 * upper arm's median length: an implausible one is an error naming the
 * unit it looks like), then --flip-x, then what a user needs to trust the
 * import. have[k]: the file holds Kinect joint k. source: the tracker's
 * joint set when it is carried as Kinect v2. */
static int finish_file(const char *path, const opts_t *o, set_t *s, int first_demo, const sodnf_joint_set_t *set,
                       const int *have, const char *source, double format_unit, int cmu_named)
{
    const sodnf_joints_arm_t *J = &set->arm[o->arm];
    int n = 0, capl = 0;
    double *len = NULL;
    for (int k = first_demo; k < s->n; k++)
        for (int i = 0; i < s->d[k].nf; i++) {
            const sodnf_joints_frame_t *fr = &s->d[k].f[i];
            if (fr->state[J->shoulder] == SODNF_JOINT_NOT_TRACKED || fr->state[J->elbow] == SODNF_JOINT_NOT_TRACKED)
                continue;
            double q = 0;
            for (int a = 0; a < 3; a++) {
                double dd = (double)fr->position[J->shoulder][a] - fr->position[J->elbow][a];
                q += dd * dd;
            }
            if (n == capl) {
                capl = capl ? 2 * capl : 256;
                double *nl = realloc(len, sizeof(double) * (size_t)capl);
                if (!nl) {
                    free(len);
                    fprintf(stderr, "sodnf-import: out of memory\n");
                    return -1;
                }
                len = nl;
            }
            len[n++] = sqrt(q);
        }
    if (!n) {
        fprintf(stderr, "sodnf-import: %s: no frame with both the shoulder and the elbow tracked: nothing to import\n",
                path);
        free(len);
        return -1;
    }
    qsort(len, (size_t)n, sizeof *len, cmp_d);
    double med = len[n / 2];
    free(len);
    int looks = unit_looks(med, cmu_named), u = o->units;
    double scale;
    char uname[32];
    if (u) {
        scale = unit_scale(o, u);
        snprintf(uname, sizeof uname, "%s", unit_names[u]);
    } else if (format_unit > 0) {
        scale = format_unit;
        snprintf(uname, sizeof uname, "%s", format_unit == 1 ? "m" : format_unit == 0.001 ? "mm" : "units");
    } else {
        u = looks;
        scale = u ? unit_scale(o, u) : 1;
        snprintf(uname, sizeof uname, "%s", u ? unit_names[u] : "units");
    }
    if (!(med * scale >= 0.15 && med * scale <= 0.5)) {
        fprintf(stderr, "sodnf-import: %s: the upper arm is %.4g %s long (median of %d frames), not 0.15..0.5 m%s%s%s\n",
                path, med, uname, n, format_unit > 0 && !o->units ? " (the unit this format is written in)" : "",
                looks ? ": it looks like " : ": no unit fits (--units M for M metres per unit)",
                looks ? unit_names[looks] : "");
        return -1;
    }
    double sx = o->flip_x ? -scale : scale;
    for (int k = first_demo; k < s->n; k++)
        for (int i = 0; i < s->d[k].nf; i++)
            for (int j = 0; j < SODNF_JOINTS_MAX; j++) {
                float *p = s->d[k].f[i].position[j];
                p[0] = (float)(p[0] * sx);
                p[1] = (float)(p[1] * scale);
                p[2] = (float)(p[2] * scale);
            }
    int frames = 0, tr[SODNF_JOINTS_MAX] = {0}, inf[SODNF_JOINTS_MAX] = {0}, mis[SODNF_JOINTS_MAX] = {0};
    for (int k = first_demo; k < s->n; k++)
        for (int i = 0; i < s->d[k].nf; i++, frames++)
            for (int j = 0; j < set->num_joints; j++) {
                int v = s->d[k].f[i].state[j];
                tr[j] += v == SODNF_JOINT_TRACKED;
                inf[j] += v == SODNF_JOINT_INFERRED;
                mis[j] += v == SODNF_JOINT_NOT_TRACKED;
            }
    char from[64] = "";
    if (source)
        snprintf(from, sizeof from, "%s joints carried as ", source);
    fprintf(stderr, "sodnf-import: %s: %s%s, unit %s (upper arm %.3g %s), %d body frames, %d demonstration%s\n", path, from,
            set->name, uname, med, uname, frames, s->n - first_demo, s->n - first_demo == 1 ? "" : "s");
    fprintf(stderr, "  joint            tracked inferred  missing\n");
    for (int j = 0; j < set->num_joints; j++)
        if (have[j])
            fprintf(stderr, "  %-16s %7d %8d %8d\n", set->names[j], tr[j], inf[j], mis[j]);
    int absent = 0;
    for (int j = 0; j < set->num_joints; j++)
        absent += !have[j];
    if (source && absent) {
        fprintf(stderr, "  (not in the file, sent as not tracked:");
        for (int j = 0; j < set->num_joints; j++)
            if (!have[j])
                fprintf(stderr, " %s", set->names[j]);
        fprintf(stderr, ")\n");
    }
    return 0;
}

/* What the file lacks of the joints the arm and the trunk need, in the
 * file's own names (rm's when its set is carried as Kinect v2, else the
 * Kinect set's), each once: columns "<name>_x" when with_axes, else joint
 * names. have[j]: which axes (bits 0-2) the file holds of its joint j.
 * Returns how many are missing. */
static int list_missing(const sodnf_joint_set_t *set, const sodnf_remap_t *rm, int arm, const int *have,
                        int with_axes, char *out, size_t len)
{
    int need[SODNF_JOINTS_REQUIRED], n = 0;
    sodnf_joints_required(set, arm, need);
    out[0] = 0;
    for (int k = 0; k < SODNF_JOINTS_REQUIRED; k++) {
        int src[4] = {need[k], -1, -1, -1};
        if (rm)
            sodnf_remap_sources(rm, need[k], src);
        for (int i = 0; i < 4 && src[i] >= 0; i++)
            for (int a = 0; a < (with_axes ? 3 : 1); a++) {
                if (with_axes ? have[src[i]] >> a & 1 : have[src[i]] == 7)
                    continue;
                char tok[80];
                const char *nm = rm ? rm->names[src[i]] : set->names[src[i]];
                if (with_axes)
                    snprintf(tok, sizeof tok, "%s_%c", nm, 'x' + a);
                else
                    snprintf(tok, sizeof tok, "%s", nm);
                /* SpineMid and SpineShoulder may share sources: list once */
                size_t tl = strlen(tok);
                int listed = 0;
                for (const char *q = strstr(out, tok); q && !listed; q = strstr(q + 1, tok))
                    listed = (q == out || q[-1] == ' ') && (!q[tl] || q[tl] == ',');
                if (listed)
                    continue;
                size_t l = strlen(out);
                snprintf(out + l, len - l, "%s%s", n ? ", " : "", tok);
                n++;
            }
    }
    return n;
}

static int csv_file(const char *path, const opts_t *o, set_t *s)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "sodnf-import: %s: %s\n", path, strerror(errno));
        return -1;
    }
    static char line[1 << 16];
    enum { MAXC = 4 + 5 * SODNF_REMAP_MAX + 8 };
    char *fl[MAXC + 1];
    /* per column: what it holds */
    enum { C_TIME, C_LABEL, C_DEMO, C_POS, C_STATE, C_CONF, C_VIS, C_OTHER };
    int kind[MAXC], cj[MAXC], ca[MAXC];
    int lineno = 0, ncol = 0, first_demo = s->n;
    const sodnf_joint_set_t *set = o->joint_set[0] ? sodnf_joints_by_name(o->joint_set) : NULL;
    /* another tracker's joint set, carried as Kinect v2 (remap.h) */
    const sodnf_remap_t *rm = o->joint_set[0] && !set ? sodnf_remap_by_name(o->joint_set) : NULL;
    if (rm)
        set = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    int have_src[SODNF_REMAP_MAX] = {0};
    demo_t *d = NULL;
    int cap = 0, rc = -1;
    double t0 = NAN;
    char cur[1024] = "", cur_demo[64] = "";
    int have_col[SODNF_JOINTS_MAX] = {0}, ti = -1, li = -1, di = -1;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        size_t l = strlen(line);
        if (l == sizeof line - 1 && line[l - 1] != '\n') {
            fprintf(stderr, "sodnf-import: %s:%d: line longer than %zu bytes\n", path, lineno, sizeof line - 1);
            goto done;
        }
        while (l && (line[l - 1] == '\n' || line[l - 1] == '\r'))
            line[--l] = 0;
        char *ln = line;
        if (lineno == 1 && (unsigned char)ln[0] == 0xEF && (unsigned char)ln[1] == 0xBB &&
            (unsigned char)ln[2] == 0xBF)
            ln += 3; /* a spreadsheet's UTF-8 byte order mark */
        if (!ln[0] || ln[0] == '#')
            continue;
        int nf = sodnf_csv_split(ln, fl, MAXC);
        if (nf < 0) {
            fprintf(stderr, "sodnf-import: %s:%d: a quote is not closed\n", path, lineno);
            goto done;
        }
        if (!ncol) {
            /* the header: time, label, optional demo, <Joint>_x/_y/_z and
             * optional <Joint>_state or _conf, in any order; other columns
             * are ignored */
            if (nf >= MAXC) {
                fprintf(stderr, "sodnf-import: %s:%d: more than %d columns\n", path, lineno, MAXC - 1);
                goto done;
            }
            /* the set whose names are every <Joint>_x/_y/_z column's:
             * Kinect v2, v1, then OpenNI and MediaPipe (remap.h) */
            for (int pass = 0; pass < 4 && !set; pass++) {
                const sodnf_joint_set_t *cand =
                    pass < 2 ? sodnf_joints_get(pass ? SODNF_JOINT_SET_KINECT_V1 : SODNF_JOINT_SET_KINECT_V2) : NULL;
                const sodnf_remap_t *rc = pass >= 2 ? sodnf_remap_get(pass == 2 ? SODNF_REMAP_OPENNI : SODNF_REMAP_MEDIAPIPE) : NULL;
                int hits = 0, miss = 0;
                for (int c = 0; c < nf; c++) {
                    char nm[128];
                    snprintf(nm, sizeof nm, "%s", fl[c]);
                    char *us = strrchr(nm, '_');
                    if (!us || (strcmp(us, "_x") && strcmp(us, "_y") && strcmp(us, "_z")))
                        continue;
                    *us = 0;
                    if (cand ? sodnf_joints_find(cand, nm) >= 0 : sodnf_remap_find(rc, nm) >= 0)
                        hits++;
                    else
                        miss++;
                }
                if (hits && !miss) {
                    set = cand ? cand : sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
                    rm = rc;
                }
            }
            if (!set) {
                fprintf(stderr, "sodnf-import: %s:%d: the <Joint>_x/_y/_z columns are not all joints of one set "
                                "(Kinect v2, Kinect v1, OpenNI or MediaPipe names, see --help), or there are "
                                "none; give --joint-set\n",
                        path, lineno);
                goto done;
            }
            for (int c = 0; c < nf; c++) {
                kind[c] = C_OTHER;
                char nm[128];
                snprintf(nm, sizeof nm, "%s", fl[c]);
                if (!strcmp(nm, "time")) {
                    kind[c] = C_TIME;
                    ti = c;
                    continue;
                }
                if (!strcmp(nm, "label")) {
                    kind[c] = C_LABEL;
                    li = c;
                    continue;
                }
                if (!strcmp(nm, "demo")) {
                    kind[c] = C_DEMO;
                    di = c;
                    continue;
                }
                char *us = strrchr(nm, '_');
                if (!us)
                    continue;
                *us = 0;
                int j = rm ? sodnf_remap_find(rm, nm) : sodnf_joints_find(set, nm);
                if (j < 0)
                    continue;
                cj[c] = j;
                if (!strcmp(us + 1, "x") || !strcmp(us + 1, "y") || !strcmp(us + 1, "z")) {
                    kind[c] = C_POS;
                    ca[c] = us[1] - 'x';
                    if (rm)
                        have_src[j] |= 1 << ca[c];
                    else
                        have_col[j] |= 1 << ca[c];
                } else if (!strcmp(us + 1, "state"))
                    kind[c] = C_STATE;
                else if (!strcmp(us + 1, "conf") || !strcmp(us + 1, "confidence"))
                    kind[c] = C_CONF;
                else if (!strcmp(us + 1, "visibility"))
                    kind[c] = C_VIS;
            }
            if (rm) {
                /* a Kinect joint has its columns when all its sources do */
                for (int k = 0; k < 25; k++) {
                    int src[4], ok = 1;
                    sodnf_remap_sources(rm, k, src);
                    for (int i = 0; i < 4 && src[i] >= 0; i++)
                        ok &= have_src[src[i]] == 7;
                    have_col[k] = src[0] >= 0 && ok ? 7 : 0;
                }
            }
            if (ti < 0 || li < 0) {
                fprintf(stderr, "sodnf-import: %s:%d: the header needs a 'time' and a 'label' column\n", path, lineno);
                goto done;
            }
            /* every joint the arm's angles and the trunk frame need */
            char missing[1024];
            list_missing(set, rm, o->arm, rm ? have_src : have_col, 1, missing, sizeof missing);
            if (missing[0]) {
                fprintf(stderr, "sodnf-import: %s:%d: missing column%s for the %s arm: %s\n", path, lineno,
                        strchr(missing, ',') ? "s" : "", o->arm == SODNF_ARM_LEFT ? "left" : "right", missing);
                goto done;
            }
            ncol = nf;
            continue;
        }
        if (nf != ncol) {
            fprintf(stderr, "sodnf-import: %s:%d: %d fields, the header has %d\n", path, lineno, nf, ncol);
            goto done;
        }
        char *e;
        double t = strtod(fl[ti], &e);
        if (e == fl[ti] || *e || !isfinite(t)) {
            fprintf(stderr, "sodnf-import: %s:%d: time '%s' is not a number of seconds\n", path, lineno, fl[ti]);
            goto done;
        }
        /* a new demonstration at each change of label (or of demo) and at
         * each file */
        const char *dv = di >= 0 ? fl[di] : "";
        if (!d || strcmp(fl[li], cur) != 0 || strcmp(dv, cur_demo) != 0) {
            d = add_demo(s);
            size_t ll = strlen(fl[li]);
            if (ll >= sizeof d->label)
                ll = sizeof d->label - 1;
            memcpy(d->label, fl[li], ll);
            d->label[ll] = 0;
            snprintf(d->source, sizeof d->source, "%s:%d", path, lineno);
            snprintf(cur, sizeof cur, "%s", fl[li]);
            snprintf(cur_demo, sizeof cur_demo, "%s", dv);
            cap = 0;
            t0 = t;
        }
        if (t < t0) {
            fprintf(stderr, "sodnf-import: %s:%d: time %g goes back before its demonstration's start %g\n", path,
                    lineno, t, t0);
            goto done;
        }
        if (d->nf == cap) {
            cap = cap ? 2 * cap : 64;
            sodnf_joints_frame_t *nfp = realloc(d->f, sizeof(sodnf_joints_frame_t) * (size_t)cap);
            if (!nfp) {
                fprintf(stderr, "sodnf-import: out of memory\n");
                goto done;
            }
            d->f = nfp;
        }
        sodnf_joints_frame_t *fr = &d->f[d->nf++];
        memset(fr, 0, sizeof *fr);
        fr->utime = (int64_t)llround((t - t0) * 1e6);
        fr->body_id = 1;
        fr->joint_set = set->id;
        fr->num_joints = set->num_joints;
        /* a joint is tracked when all three coordinates are numbers, unless
         * its state or confidence column says less */
        int axes[SODNF_REMAP_MAX] = {0}, st[SODNF_REMAP_MAX];
        double raw[SODNF_REMAP_MAX][3] = {{0}};
        for (int j = 0; j < SODNF_REMAP_MAX; j++)
            st[j] = SODNF_JOINT_TRACKED;
        for (int c = 0; c < nf; c++) {
            if (kind[c] == C_POS) {
                if (!fl[c][0])
                    continue; /* missing */
                double v = strtod(fl[c], &e);
                if (e == fl[c] || *e) {
                    fprintf(stderr, "sodnf-import: %s:%d: '%s' is not a number\n", path, lineno, fl[c]);
                    goto done;
                }
                if (!isfinite(v)) {
                    s->nan_joints++;
                    continue;
                }
                raw[cj[c]][ca[c]] = v;
                axes[cj[c]] |= 1 << ca[c];
            } else if (kind[c] == C_STATE) {
                int v;
                if (state_value(fl[c], &v) < 0) {
                    fprintf(stderr, "sodnf-import: %s:%d: state '%s' is not 0/1/2 or not_tracked/inferred/tracked\n",
                            path, lineno, fl[c]);
                    goto done;
                }
                if (v < st[cj[c]])
                    st[cj[c]] = v;
            } else if (kind[c] == C_CONF) {
                double v = strtod(fl[c], &e);
                if (fl[c][0] && (e == fl[c] || *e || !(v >= 0 && v <= 1))) {
                    fprintf(stderr, "sodnf-import: %s:%d: confidence '%s' is not in [0, 1]\n", path, lineno, fl[c]);
                    goto done;
                }
                int sv = !fl[c][0] ? SODNF_JOINT_TRACKED : v >= 0.5 ? SODNF_JOINT_TRACKED
                                                          : v >= 0.2 ? SODNF_JOINT_INFERRED
                                                                     : SODNF_JOINT_NOT_TRACKED;
                if (sv < st[cj[c]])
                    st[cj[c]] = sv;
            } else if (kind[c] == C_VIS) {
                double v = strtod(fl[c], &e);
                if (fl[c][0] && (e == fl[c] || *e || !isfinite(v))) {
                    fprintf(stderr, "sodnf-import: %s:%d: visibility '%s' is not a number\n", path, lineno, fl[c]);
                    goto done;
                }
                if (fl[c][0] && v < o->min_visibility)
                    st[cj[c]] = SODNF_JOINT_NOT_TRACKED;
            }
        }
        int nj = rm ? rm->num_joints : set->num_joints;
        for (int j = 0; j < nj; j++)
            if (axes[j] != 7)
                st[j] = SODNF_JOINT_NOT_TRACKED;
        if (rm) {
            int64_t ut = fr->utime;
            sodnf_remap_to_v2(rm, (const double(*)[3])raw, st, fr);
            fr->utime = ut;
            fr->body_id = 1;
        } else
            for (int j = 0; j < nj && j < SODNF_JOINTS_MAX; j++) {
                for (int a = 0; a < 3; a++)
                    fr->position[j][a] = (float)raw[j][a];
                fr->state[j] = (int8_t)st[j];
            }
    }
    if (ferror(f)) {
        fprintf(stderr, "sodnf-import: %s: %s\n", path, strerror(errno));
        goto done;
    }
    if (!ncol) {
        fprintf(stderr, "sodnf-import: %s: empty (no header row)\n", path);
        goto done;
    }
    if (finish_file(path, o, s, first_demo, set, have_col, rm ? rm->name : NULL,
                    rm && rm->id == SODNF_REMAP_MEDIAPIPE ? 1.0 : 0, 0) < 0)
        goto done;
    s->files++;
    rc = 0;
done:
    fclose(f);
    return rc;
}

/* ---- BVH, Azure Kinect / Orbbec JSON, MediaPipe JSON: whole files ---- */

#define MAX_FILE_BYTES (2LL << 30)

static char *read_whole(const char *path, size_t *len)
{
    char err[SODNF_PATH_MAX + 128];
    if (sodnf_input_check(path, err, sizeof err) < 0) {
        fprintf(stderr, "sodnf-import: %s\n", err);
        return NULL;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "sodnf-import: %s: %s\n", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    while (b) {
        if (n + 1 >= cap) {
            if ((long long)cap >= MAX_FILE_BYTES) {
                fprintf(stderr, "sodnf-import: %s: larger than %lld bytes\n", path, MAX_FILE_BYTES);
                free(b);
                b = NULL;
                break;
            }
            char *nb = realloc(b, cap * 2);
            if (!nb) {
                free(b);
                b = NULL;
                fprintf(stderr, "sodnf-import: %s: out of memory\n", path);
                break;
            }
            b = nb;
            cap *= 2;
        }
        size_t got = fread(b + n, 1, cap - 1 - n, f);
        n += got;
        if (got == 0) {
            if (ferror(f)) {
                fprintf(stderr, "sodnf-import: %s: %s\n", path, strerror(errno));
                free(b);
                b = NULL;
            }
            break;
        }
    }
    fclose(f);
    if (b) {
        b[n] = 0;
        *len = n;
    }
    return b;
}

/* the demonstration's label: --tag, else the file's name without its
 * directory and extension */
static void file_label(const opts_t *o, const char *path, demo_t *d)
{
    if (o->tag) {
        snprintf(d->label, sizeof d->label, "%s", o->tag);
        return;
    }
    const char *b = strrchr(path, '/');
    snprintf(d->label, sizeof d->label, "%s", b ? b + 1 : path);
    char *dot = strrchr(d->label, '.');
    if (dot && dot != d->label)
        *dot = 0;
}

/* frames (utime in the file's clock) -> one demonstration starting at 0 */
static int add_file_demo(const char *path, const opts_t *o, set_t *s, sodnf_joints_frame_t *fr, int n,
                         int64_t marker_body)
{
    demo_t *d = add_demo(s);
    file_label(o, path, d);
    snprintf(d->source, sizeof d->source, "%.120s", path);
    d->f = fr;
    d->nf = n;
    d->marker_body = marker_body;
    int64_t t0 = n ? fr[0].utime : 0;
    for (int i = 0; i < n; i++)
        fr[i].utime -= t0;
    return 0;
}

static int bvh_file(const char *path, const opts_t *o, set_t *s)
{
    size_t len;
    char *text = read_whole(path, &len), err[1024];
    if (!text)
        return -1;
    sodnf_bvh_t *b = sodnf_bvh_parse(text, len, err, sizeof err);
    free(text);
    if (!b) {
        fprintf(stderr, "sodnf-import: %s: %s\n", path, err);
        return -1;
    }
    int rc = -1;
    sodnf_bvh_map_t m;
    double (*pos)[3] = NULL;
    sodnf_joints_frame_t *fr = NULL;
    if (o->map) {
        size_t ml;
        char *mt = read_whole(o->map, &ml);
        if (!mt)
            goto done;
        int r = sodnf_bvh_map_parse(b, mt, &m, err, sizeof err);
        free(mt);
        if (r < 0) {
            fprintf(stderr, "sodnf-import: --map %s: %s\n", o->map, err);
            goto done;
        }
        char miss[256];
        if (sodnf_bvh_map_missing(&m, o->arm, miss, sizeof miss)) {
            fprintf(stderr, "sodnf-import: --map %s: no BVH joint for %s (the %s arm and the trunk need them)\n",
                    o->map, miss, o->arm == SODNF_ARM_LEFT ? "left" : "right");
            goto done;
        }
    } else if (sodnf_bvh_map_builtin(b, o->arm, &m, err, sizeof err) < 0) {
        fprintf(stderr, "sodnf-import: %s: no built-in joint naming fits this skeleton for the %s arm (%s); "
                        "give --map FILE\n",
                path, o->arm == SODNF_ARM_LEFT ? "left" : "right", err);
        goto done;
    }
    int nf = sodnf_bvh_num_frames(b);
    if (nf != sodnf_bvh_declared_frames(b))
        fprintf(stderr, "sodnf-import: %s: note: its header says %d frames, it holds %d whole frame lines: "
                        "all %d read\n", path, sodnf_bvh_declared_frames(b), nf, nf);
    pos = cli_xrealloc("sodnf-import", NULL, (size_t)sodnf_bvh_num_joints(b), sizeof(double[3]));
    fr = NEW(sodnf_joints_frame_t, (size_t)nf);
    for (int i = 0; i < nf; i++)
        sodnf_bvh_frame(b, &m, i, 1.0, pos, &fr[i]);
    int first = s->n, have[SODNF_JOINTS_MAX];
    for (int k = 0; k < SODNF_JOINTS_MAX; k++)
        have[k] = m.joint[k] >= 0;
    add_file_demo(path, o, s, fr, nf, 1);
    fr = NULL;
    char src[64];
    snprintf(src, sizeof src, "BVH (%s naming)", m.name);
    if (finish_file(path, o, s, first, sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2), have, src, 0,
                    !strcmp(m.name, "cmu")) < 0) {
        free(s->d[--s->n].f);
        goto done;
    }
    s->files++;
    rc = 0;
done:
    free(pos);
    free(fr);
    sodnf_bvh_destroy(b);
    return rc;
}

/* kind 0 Azure Kinect / Orbbec, 1 MediaPipe */
static int body_json_file(const char *path, const opts_t *o, set_t *s, int kind)
{
    size_t len;
    char *text = read_whole(path, &len), err[1024];
    if (!text)
        return -1;
    const sodnf_remap_t *rm = sodnf_remap_get(kind ? SODNF_REMAP_MEDIAPIPE : SODNF_REMAP_AZURE);
    sodnf_bodies_t B;
    /* read in the file's unit; finish_file checks and applies it */
    int r = kind ? sodnf_mediapipe_read(text, len, 1.0, o->min_visibility, &B, err, sizeof err)
                 : sodnf_azure_read(text, len, 1.0, &B, err, sizeof err);
    free(text);
    if (r < 0) {
        fprintf(stderr, "sodnf-import: %s: %s\n", path, err);
        return -1;
    }
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    int have_src[SODNF_REMAP_MAX];
    for (int j = 0; j < rm->num_joints; j++)
        have_src[j] = B.present[j] ? 7 : 0;
    char missing[512];
    list_missing(v2, rm, o->arm, have_src, 0, missing, sizeof missing);
    if (missing[0]) {
        fprintf(stderr, "sodnf-import: %s: no %s in joint_names: the %s arm and the trunk need them\n", path,
                missing, o->arm == SODNF_ARM_LEFT ? "left" : "right");
        sodnf_bodies_free(&B);
        return -1;
    }
    if (!B.n) {
        fprintf(stderr, "sodnf-import: %s: %d frames, nobody in any of them\n", path, B.frames);
        sodnf_bodies_free(&B);
        return -1;
    }
    int first = s->n;
    /* several people: the markers are for whichever body the daemon follows */
    add_file_demo(path, o, s, B.f, B.n, B.max_bodies > 1 ? 0 : B.f[0].body_id);
    int frames = B.frames, empty = B.empty_frames, maxb = B.max_bodies;
    B.f = NULL;
    if (finish_file(path, o, s, first, v2, B.have, rm->name, rm->unit, 0) < 0) {
        free(s->d[--s->n].f);
        return -1;
    }
    fprintf(stderr, "  %d camera frames, %d with nobody, at most %d bod%s in one (each kept with its id)\n", frames,
            empty, maxb, maxb == 1 ? "y" : "ies");
    s->files++;
    return 0;
}

/* ---- output ---- */

static int write_log(const opts_t *o, set_t *s)
{
    char err[SODNF_PATH_MAX + 256];
    sodnf_outfile_t lo, to;
    memset(&to, 0, sizeof to);
    lcm_eventlog_t *log = NULL;
    if (sodnf_outfile_begin(&lo, o->out, NULL, 0, err, sizeof err) < 0 ||
        !(log = lcm_eventlog_create(lo.tmp, "w"))) {
        fprintf(stderr, "sodnf-import: %s\n", lo.active ? strerror(errno) : err);
        sodnf_outfile_abort(&lo);
        return -1;
    }
    int wbad = 0;
    sodnf_rng_t r;
    sodnf_rng_seed(&r, o->seed);
    int *order = NEW(int, s->n ? s->n : 1);
    int64_t t = 1000000;
    unsigned char buf[4096];
    FILE *tf = o->truth ? sodnf_outfile_open(&to, o->truth, NULL, 0, err, sizeof err) : NULL;
    if (o->truth && !tf) {
        fprintf(stderr, "sodnf-import: %s\n", err);
        lcm_eventlog_destroy(log);
        sodnf_outfile_abort(&lo);
        free(order);
        return -1;
    }
    if (tf)
        fprintf(tf, "label,start_utime,end_utime\n");
    uint64_t frames = 0;
    int short_ = 0, long_ = 0;
    sodnf_segment_params_t sp;
    sodnf_segment_params_default(&sp);
    for (int i = 0; i < s->n; i++) {
        demo_t *d = &s->d[i];
        double dur = d->nf ? d->f[d->nf - 1].utime * 1e-6 : 0;
        /* without markers the daemon cuts the stream by hand speed itself:
         * a file is not a demonstration then, whatever its length */
        if (!o->markers)
            continue;
        if (d->label[0] && d->nf < sp.min_frames) {
            fprintf(stderr, "sodnf-import: %s: %d frames, fewer than the daemon's default min_frames %d: it will be dropped\n",
                    d->source, d->nf, sp.min_frames);
            short_++;
        }
        if (d->label[0] && (d->nf > sp.max_frames || dur > sp.max_duration)) {
            fprintf(stderr, "sodnf-import: %s: %d frames (%.1f s), more than the daemon's defaults allow "
                            "(max_frames %d, max_duration %g s): it will be dropped unless they are raised\n",
                    d->source, d->nf, dur, sp.max_frames, sp.max_duration);
            long_++;
        }
    }
    for (int pass = 0; pass < o->repeat; pass++) {
        for (int i = 0; i < s->n; i++)
            order[i] = i;
        if (o->shuffle)
            for (int i = s->n - 1; i > 0; i--) {
                int j = (int)sodnf_rng_below(&r, (uint64_t)i + 1), x = order[i];
                order[i] = order[j];
                order[j] = x;
            }
        for (int k = 0; k < s->n; k++) {
            demo_t *d = &s->d[order[k]];
            if (d->nf == 0)
                continue;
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
            for (int q = 0; tf && q < d->ntruth; q++)
                fprintf(tf, "%s,%" PRId64 ",%" PRId64 "\n", d->truth[q].label, base + d->truth[q].t0, base + d->truth[q].t1);
            if (tf && !d->ntruth && d->label[0])
                fprintf(tf, "%s,%" PRId64 ",%" PRId64 "\n", d->label, base + d->f[0].utime,
                        base + d->f[d->nf - 1].utime);
            for (int i = -nrest; i < d->nf + nrest; i++) {
                int k = i < 0 ? 0 : i < d->nf ? i : d->nf - 1; /* the frame shown (held outside) */
                sodnf_joints_frame_t fr = d->f[k];
                fr.utime = base + d->f[k].utime + (int64_t)(i - k) * dt;
                t = fr.utime;
                int len = sodnf_msg_encode_frame(&fr, buf, sizeof buf);
                if (wbad || len < 0 || sodnf_msg_log_write(log, SODNF_MSG_CH_SKELETON, fr.utime, buf, len) < 0) {
                    fprintf(stderr, "sodnf-import: writing %s failed: %s (nothing written there)\n", o->out,
                            strerror(errno ? errno : EIO));
                    lcm_eventlog_destroy(log);
                    sodnf_outfile_abort(&lo);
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
    if (sodnf_msg_log_finish(log) < 0 || wbad) {
        fprintf(stderr, "sodnf-import: writing %s failed: %s (nothing written there)\n", o->out,
                strerror(errno ? errno : EIO));
        sodnf_outfile_abort(&lo);
        sodnf_outfile_abort(&to);
        return -1;
    }
    if (sodnf_outfile_commit(&lo, err, sizeof err) < 0 || (tf && sodnf_outfile_commit(&to, err, sizeof err) < 0)) {
        fprintf(stderr, "sodnf-import: %s\n", err);
        sodnf_outfile_abort(&to);
        return -1;
    }
    fprintf(stderr, "sodnf-import: %d files, %d demonstrations x %d pass%s, %" PRIu64 " frames to %s (%s order, seed %" PRIu64 ")\n",
            s->files, s->n, o->repeat, o->repeat > 1 ? "es" : "", frames, o->out, o->shuffle ? "shuffled" : "file",
            o->seed);
    fprintf(stderr, "sodnf-import: defects: %d all-zero frames, %d NaN joints (both sent as not tracked), "
                    "%d repeated frame ids dropped, %d label segments skipped, %d too short, %d too long\n",
            s->zero_frames, s->nan_joints, s->dup_ids, s->skipped_segments, short_, long_);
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
               "                    [--units auto|m|cm|mm|in|cmu|M] [--arm right|left] [--flip-x]\n"
               "       sodnf-import bvh FILE.bvh ... --out LOG [--map FILE] [--units auto|m|cm|mm|in|cmu|M]\n"
               "       sodnf-import azure FILE.json ... --out LOG    (Azure Kinect / Orbbec body tracking)\n"
               "       sodnf-import mediapipe FILE.json|FILE.csv ... --out LOG [--min-visibility 0.5]\n"
               "  bvh, azure, mediapipe: each file is one demonstration, labelled --tag TEXT or the\n"
               "            file's name without its extension; --arm names the arm whose joints must be\n"
               "            there (default right); every body a file holds is kept with its id\n"
               "  --units: cmu is the CMU mocap database's unit (1/0.45 in, its BVH conversions'); M a\n"
               "            number of metres per unit; auto takes the first of m, cm, mm, in, cmu that\n"
               "            gives an upper arm of 0.15..0.5 m (cmu before in for CMU-named BVH files)\n"
               "  common: --order file|shuffle  --seed S  --repeat N (passes)  --subjects 1,3,5-7\n"
               "  --no-markers: no START/END markers: the daemon finds the movements by hand speed (any\n"
               "            format; a file is then not one demonstration, so its length does not matter)\n"
               "  --rest S: hold each demonstration's first and last pose S seconds (at --fps), back to\n"
               "            back with no gaps; with --no-markers --truth T.csv, T.csv gets each\n"
               "            demonstration as label,start_utime,end_utime (a marker-less test stream)\n"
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

int main(int argc, char **argv)
{
    opts_t o;
    memset(&o, 0, sizeof o);
    o.fps = -1; /* the format's own rate unless given */
    o.repeat = 1;
    o.markers = 1;
    o.seed = 1;
    o.min_visibility = 0.5;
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
            cli_opt_double(&cl, "rest", 0, 60, &o.rest) || cli_opt(&cl, "out", &o.out) ||
            cli_opt(&cl, "maps", &maps) || cli_opt(&cl, "truth", &o.truth) ||
            cli_flag(&cl, "no_markers", &no_markers) || cli_opt_u64(&cl, "seed", &o.seed) ||
            cli_opt_int(&cl, "repeat", 1, 1000, &o.repeat)) {
        } else if (cli_opt(&cl, "actions", &v)) {
            snprintf(o.actions, sizeof o.actions, "%s", v ? v : "");
        } else if (cli_opt(&cl, "subjects", &v)) {
            snprintf(o.subjects, sizeof o.subjects, "%s", v ? v : "");
        } else if (cli_opt(&cl, "labels", &v)) {
            snprintf(o.labels, sizeof o.labels, "%s", v ? v : "");
        } else if (cli_opt(&cl, "joint_set", &v)) {
            snprintf(o.joint_set, sizeof o.joint_set, "%s", v ? v : "");
            if (v && !sodnf_joints_by_name(o.joint_set) &&
                (!sodnf_remap_by_name(o.joint_set) || !strcmp(o.joint_set, "azure")))
                cli_fail(&cl, "--joint-set: '%s' is not kinect_v2, kinect_v1, openni or mediapipe", o.joint_set);
        } else if (cli_opt(&cl, "units", &v)) {
            o.units = -1;
            for (int u = U_AUTO; u < U_SCALE && v; u++)
                if (!strcmp(v, unit_names[u]))
                    o.units = u;
            if (o.units < 0 && v) {
                char *e;
                double m = strtod(v, &e);
                if (e != v && !*e && m > 0 && m <= 10) {
                    o.units = U_SCALE;
                    o.unit_scale = m;
                }
            }
            if (o.units < 0)
                cli_fail(&cl, "--units: '%s' is not m, cm, mm, in, cmu, auto or metres per unit (0 < M <= 10)", v ? v : "");
        } else if (cli_opt(&cl, "map", &o.map) || cli_opt(&cl, "tag", &o.tag) ||
                   cli_flag(&cl, "flip_x", &o.flip_x) ||
                   cli_opt_double(&cl, "min_visibility", 0, 1, &o.min_visibility)) {
        } else if (cli_opt(&cl, "arm", &v)) {
            o.arm = v && !strcmp(v, "left") ? SODNF_ARM_LEFT : SODNF_ARM_RIGHT;
            if (v && strcmp(v, "left") && strcmp(v, "right"))
                cli_fail(&cl, "--arm: '%s' is not left or right", v);
        } else if (cli_opt(&cl, "order", &v)) {
            if (v && strcmp(v, "file") && strcmp(v, "shuffle"))
                cli_fail(&cl, "--order: '%s' is not file or shuffle", v);
            o.shuffle = v && !strcmp(v, "shuffle");
        } else if (cli_opt(&cl, "label", &v)) {
            if (v && strcmp(v, "action") && strcmp(v, "full"))
                cli_fail(&cl, "--label: '%s' is not action or full", v);
            o.full_label = v && !strcmp(v, "full");
        } else if (cli_positional(&cl, &v)) {
            if (!kind) {
                kind = v;
                static const char *kinds[] = {"msr", "utkinect", "csv", "bvh", "azure", "mediapipe"};
                k = -1;
                for (int q = 0; q < 6; q++)
                    if (!strcmp(kind, kinds[q]))
                        k = q;
                if (k < 0)
                    cli_fail(&cl, "'%s' is not msr, utkinect, csv, bvh, azure or mediapipe", kind);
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
        fprintf(stderr, "sodnf-import: give the format (msr, utkinect, csv, bvh, azure or mediapipe) first (see --help)\n");
        return 2;
    }
    if (no_markers)
        o.markers = 0;
    if (o.fps < 0)
        o.fps = k == 0 ? 15 : 30;
    if (!o.out || !ninputs) {
        fprintf(stderr, "sodnf-import: give the input files and --out LOG (see --help)\n");
        return 2;
    }
    {
        char err[SODNF_PATH_MAX + 256];
        const char *outs[] = {o.out, o.truth};
        for (int q = 0; q < 2; q++)
            if (outs[q] && sodnf_outfile_check(outs[q], inputs, ninputs, err, sizeof err) < 0) {
                fprintf(stderr, "sodnf-import: %s\n", err);
                return 2;
            }
        if (o.truth && !strcmp(o.truth, o.out)) {
            fprintf(stderr, "sodnf-import: --out and --truth are both %s\n", o.out);
            return 2;
        }
    }
    set_t s;
    memset(&s, 0, sizeof s);
    int fails = 0;
    seg_t *segs = NULL;
    int nseg = 0;
    if (k == 1 && (o.markers || o.truth)) {
        char lp[4200];
        if (!o.labels[0])
            snprintf(lp, sizeof lp, "%s/actionLabel.txt", inputs[0]);
        else
            snprintf(lp, sizeof lp, "%s", o.labels);
        nseg = read_labels(lp, &segs);
        if (nseg <= 0) {
            fprintf(stderr, "sodnf-import: %s: no label segments (give --labels, or --no-markers)\n", lp);
            return 1;
        }
    }
    for (int i = 0; i < ninputs; i++) {
        char **files = NULL;
        int nfiles = 1;
        const char *one[1] = {inputs[i]};
        if (is_dir(inputs[i])) {
            static const char *suffix[] = {"_skeleton3D.txt", ".txt", ".csv", ".bvh", ".json", ".json"};
            nfiles = list_dir(inputs[i], suffix[k], &files);
            if (nfiles <= 0) {
                fprintf(stderr, "sodnf-import: %s: no input files\n", inputs[i]);
                fails++;
                continue;
            }
        }
        for (int j = 0; j < nfiles; j++) {
            const char *p = files ? files[j] : one[0];
            if (k == 1 && strstr(p, "actionLabel"))
                continue;
            int r;
            if (k == 5 && strlen(p) > 4 && !strcasecmp(p + strlen(p) - 4, ".csv")) {
                /* MediaPipe as CSV: the generic reader with its names */
                snprintf(o.joint_set, sizeof o.joint_set, "mediapipe");
                r = csv_file(p, &o, &s);
            } else
                r = k == 0 ? msr_file(p, &o, &s) : k == 1 ? utk_file(p, &o, segs, nseg, &s) : k == 2 ? csv_file(p, &o, &s)
                    : k == 3 ? bvh_file(p, &o, &s) : body_json_file(p, &o, &s, k == 5);
            fails += r < 0;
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
                fprintf(f, "a%02d,%s\n", a + 1, msr_names[a]);
        }
        if (!f || sodnf_outfile_commit(&mo, err, sizeof err) < 0) {
            fprintf(stderr, "sodnf-import: --maps %s\n", err);
            fails++;
        }
    }
    /* one refused file refuses the import: a log missing a file's
     * demonstrations must not look complete */
    if (fails) {
        fprintf(stderr, "sodnf-import: %d input file%s refused (above): nothing written\n", fails, fails > 1 ? "s" : "");
        for (int i = 0; i < s.n; i++)
            free(s.d[i].f);
        free(s.d);
        free(segs);
        return 1;
    }
    int rc = s.n ? write_log(&o, &s) : -1;
    if (!s.n)
        fprintf(stderr, "sodnf-import: nothing to write (no demonstrations selected)\n");
    for (int i = 0; i < s.n; i++)
        free(s.d[i].f);
    free(s.d);
    free(segs);
    return rc < 0 ? 1 : fails ? 1 : 0;
}
