/*
 * The readers of every recording format (include/sodnf/offline/import.h).
 * Each reads one file into demonstrations of Kinect-layout frames in the
 * file's own unit and axes; finish_file then decides the unit (from the
 * upper arm's length where the format does not say), applies it and
 * --flip-x, and notes what a user needs to trust the import.
 */
#include "sodnf/offline/import.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "sodnf/arm.h"
#include "sodnf/offline/bodyjson.h"
#include "sodnf/offline/bvh.h"
#include "sodnf/offline/csv.h"
#include "sodnf/offline/remap.h"
#include "sodnf/outfile.h"

typedef sodnf_import_demo_t demo_t;
typedef sodnf_import_truth_t truth_t;
typedef sodnf_import_opts_t opts_t;

typedef struct {
    char seq[16], action[32];
    long first, last; /* -1: missing */
} seg_t;

struct sodnf_import {
    int format;
    opts_t o;
    sodnf_import_note_fn note;
    void *user;
    demo_t *d;
    int n, cap;
    sodnf_import_counts_t c;
    seg_t *segs; /* UTKinect's label file */
    int nseg;
    char *err; /* the current file's refusal goes here */
    size_t errlen;
    int oom;
};
typedef struct sodnf_import set_t;

static void REFUSE(set_t *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void REFUSE(set_t *s, const char *fmt, ...)
{
    if (!s->err || !s->errlen || s->err[0])
        return; /* the first refusal is the cause */
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->err, s->errlen, fmt, ap);
    va_end(ap);
}

static void NOTE(set_t *s, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void NOTE(set_t *s, const char *fmt, ...)
{
    if (!s->note)
        return;
    char line[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    s->note(s->user, line);
}

/* realloc that counts its failure: the reader refuses the file then */
static void *grow(set_t *s, void *p, size_t n, size_t size)
{
    void *q = n && size <= SIZE_MAX / n ? realloc(p, n * size) : NULL;
    if (!q && n) {
        s->oom = 1;
        REFUSE(s, "out of memory");
    }
    return q;
}

static demo_t *add_demo(set_t *s)
{
    if (s->n == s->cap) {
        int nc = s->cap ? 2 * s->cap : 64;
        demo_t *nd = grow(s, s->d, (size_t)nc, sizeof(demo_t));
        if (!nd)
            return NULL;
        s->d = nd;
        s->cap = nc;
    }
    demo_t *d = &s->d[s->n++];
    memset(d, 0, sizeof *d);
    d->marker_body = -1; /* the first frame's body */
    return d;
}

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

static int check_frames(set_t *s, int first_demo);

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
        s->c.nan_joints++;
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
    s->c.zero_frames++;
    for (int j = 0; j < f->num_joints; j++)
        f->state[j] = SODNF_JOINT_NOT_TRACKED;
}

/* ---- MSR Action3D ---- */

static int msr_file(const char *path, const opts_t *o, set_t *s)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    int a, sj, e, end = 0;
    if (sscanf(base, "a%d_s%d_e%d_skeleton3D.txt%n", &a, &sj, &e, &end) != 3 || !end || base[end]) {
        REFUSE(s, "%s: not an MSR Action3D skeleton file name (aAA_sSS_eEE_skeleton3D.txt)", path);
        return -1;
    }
    if (!in_list(o->actions, a, NULL) || !in_list(o->subjects, sj, NULL))
        return 0;
    FILE *f = fopen(path, "r");
    if (!f) {
        REFUSE(s, "%s: %s", path, strerror(errno));
        return -1;
    }
    double v[4];
    int rows = 0, cap = 0, lineno = 0;
    demo_t *d = add_demo(s);
    if (!d) {
        fclose(f);
        return -1;
    }
    if (o->full_label) /* action, subject and repetition: map them with sodnf-group --criterion */
        snprintf(d->label, sizeof d->label, "a%02d_s%02d_e%02d", a, sj, e);
    else
        snprintf(d->label, sizeof d->label, "a%02d", a);
    snprintf(d->source, sizeof d->source, "%s", base);
    char line[256];
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (!line[0] || line[0] == '\n')
            continue;
        /* every line of the real files is four numbers: anything else is
         * not this format, and is refused rather than sent as lost joints */
        int used = 0;
        if (sscanf(line, "%lf %lf %lf %lf %n", &v[0], &v[1], &v[2], &v[3], &used) != 4 || line[used]) {
            REFUSE(s, "%s:%d: not four numbers 'x y z c' (an MSR Action3D joint line)", path, lineno);
            fclose(f);
            return -1;
        }
        int fi = rows / 20, ji = rows % 20;
        if (fi >= cap) {
            cap = cap ? 2 * cap : 64;
            sodnf_joints_frame_t *nf = grow(s, d->f, (size_t)cap, sizeof(sodnf_joints_frame_t));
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
        NOTE(s, "%s: %d lines is not a whole number of 20-joint frames; the last %d dropped",
                path, rows, rows % 20);
    }
    d->nf = rows / 20;
    for (int i = 0; i < d->nf; i++)
        mark_zero(&d->f[i], s);
    if (check_frames(s, s->n - 1) < 0)
        return -1;
    s->c.files++;
    return 0;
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
            char **no = n < INT32_MAX / 2 ? realloc(*out, sizeof(char *) * (size_t)cap) : NULL;
            if (!no)
                goto oom;
            *out = no;
        }
        char *p = malloc(strlen(dir) + l + 2);
        if (!p)
            goto oom;
        sprintf(p, "%s/%s", dir, e->d_name);
        (*out)[n++] = p;
    }
    closedir(dp);
    if (n)
        qsort(*out, (size_t)n, sizeof(char *), cmp_str);
    return n;
oom:
    closedir(dp);
    for (int i = 0; i < n; i++)
        free((*out)[i]);
    free(*out);
    *out = NULL;
    errno = ENOMEM;
    return -1;
}

/* ---- UTKinect-Action3D ---- */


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
            seg_t *ns = realloc(*out, sizeof(seg_t) * (size_t)cap);
            if (!ns) {
                fclose(f);
                free(*out);
                *out = NULL;
                errno = ENOMEM;
                return -1;
            }
            *out = ns;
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

static int utk_read(const char *path, const opts_t *o, const seg_t *segs, int nseg, set_t *s);

static int utk_file(const char *path, const opts_t *o, const seg_t *segs, int nseg, set_t *s)
{
    int first = s->n;
    return utk_read(path, o, segs, nseg, s) < 0 || check_frames(s, first) < 0 ? -1 : 0;
}

static int utk_read(const char *path, const opts_t *o, const seg_t *segs, int nseg, set_t *s)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    int sj, e;
    if (sscanf(base, "joints_s%d_e%d.txt", &sj, &e) != 2) {
        REFUSE(s, "%s: not a UTKinect joints file name (joints_sSS_eEE.txt)", path);
        return -1;
    }
    if (!in_list(o->subjects, sj, NULL))
        return 0;
    FILE *f = fopen(path, "r");
    if (!f) {
        REFUSE(s, "%s: %s", path, strerror(errno));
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
            s->c.dup_ids++;
            continue;
        }
        if (n == cap) {
            cap = cap ? 2 * cap : 1024;
            utk_row_t *nr = grow(s, rows, (size_t)cap, sizeof(utk_row_t));
            if (!nr) {
                fclose(f);
                free(rows);
                return -1;
            }
            rows = nr;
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
        NOTE(s, "%s: %d lines without 61 numbers skipped", path, bad);
    char seq[16];
    snprintf(seq, sizeof seq, "s%02d_e%02d", sj, e);
    s->c.files++;
    double dt = 1e6 / o->fps;
    if (!o->markers || !segs) { /* the whole recording, segmentation left to the daemon */
        demo_t *d = add_demo(s);
        if (!d || !(d->f = grow(s, NULL, (size_t)(n ? n : 1), sizeof(sodnf_joints_frame_t)))) {
            free(rows);
            return -1;
        }
        snprintf(d->source, sizeof d->source, "%s", base);
        d->nf = n;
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
            NOTE(s, "%s %s: no frames in the label file (NaN): skipped", seq, g->action);
            s->c.skipped_segments++;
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
            NOTE(s, "%s %s: frames %ld..%ld not in the recording: skipped", seq, g->action,
                    g->first, g->last);
            s->c.skipped_segments++;
            continue;
        }
        demo_t *d = add_demo(s);
        if (!d || !(d->f = grow(s, NULL, (size_t)(i1 - i0 + 1), sizeof(sodnf_joints_frame_t)))) {
            free(rows);
            return -1;
        }
        if (o->full_label) /* the subject too, for a leave-one-subject-out ceiling */
            snprintf(d->label, sizeof d->label, "%s_%s", g->action, seq);
        else
            snprintf(d->label, sizeof d->label, "%s", g->action);
        snprintf(d->source, sizeof d->source, "%s %ld-%ld", seq, g->first, g->last);
        d->nf = i1 - i0 + 1;
        for (int i = i0; i <= i1; i++) {
            d->f[i - i0] = rows[i].f;
            d->f[i - i0].utime = (int64_t)llround((rows[i].id - rows[i0].id) * dt);
        }
    }
    free(rows);
    return 0;
}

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

/* --units: auto, the named ones, or M metres per unit (SODNF_UNIT_SCALE). "cmu" is
 * the unit of the CMU motion capture database and of its widely used BVH
 * conversions: ASF "length 0.45", i.e. 1/0.45 inch. */
static const char *const unit_names[] = {"auto", "m", "cm", "mm", "in", "cmu", "units"};
static const double unit_metres[] = {1, 1, 0.01, 0.001, 0.0254, 0.0254 / 0.45, 1};

static double unit_scale(const opts_t *o, int u) { return u == SODNF_UNIT_SCALE ? o->unit_scale : unit_metres[u]; }

static int arm_fits(double med, int u) { return med * unit_metres[u] >= 0.15 && med * unit_metres[u] <= 0.5; }

/* The first unit (m, cm, mm, in, cmu) in which this upper arm is 0.15..0.5
 * m; cmu before in (their ranges overlap) for a file named the CMU way. */
static int unit_looks(double med, int cmu_named)
{
    if (cmu_named && arm_fits(med, SODNF_UNIT_CMU))
        return SODNF_UNIT_CMU;
    for (int u = SODNF_UNIT_M; u <= SODNF_UNIT_CMU; u++)
        if (arm_fits(med, u))
            return u;
    return 0;
}

/* What every reader's frames must mean, once they are in metres: a
 * tracked or inferred joint at a finite position within
 * SODNF_IMPORT_MAX_METRES of the sensor (1e308 would be sent as a tracked
 * infinity), and each body's times increasing within a demonstration
 * (constant or backward times have no speed, no order). Refused naming
 * the demonstration (its source) and the frame. */
static int check_frames(set_t *s, int first_demo)
{
    for (int k = first_demo; k < s->n; k++) {
        const demo_t *d = &s->d[k];
        int64_t body[16], last[16];
        int nb = 0;
        for (int i = 0; i < d->nf; i++) {
            const sodnf_joints_frame_t *f = &d->f[i];
            for (int j = 0; j < f->num_joints && j < SODNF_JOINTS_MAX; j++) {
                if (f->state[j] == SODNF_JOINT_NOT_TRACKED)
                    continue;
                for (int a = 0; a < 3; a++)
                    if (!(fabsf(f->position[j][a]) <= (float)SODNF_IMPORT_MAX_METRES)) {
                        REFUSE(s, "%s: frame %d: a joint at %g m on axis %c is not a position (more than %g m "
                                  "from the sensor: a corrupt number, or the wrong --units)",
                               d->source, i + 1, (double)f->position[j][a], 'x' + a, SODNF_IMPORT_MAX_METRES);
                        return -1;
                    }
            }
            int b = 0;
            while (b < nb && body[b] != f->body_id)
                b++;
            if (b == nb) {
                if (nb == 16)
                    continue; /* more people than anyone films: their order unchecked */
                body[nb] = f->body_id;
                last[nb++] = f->utime;
                continue;
            }
            if (f->utime <= last[b]) {
                REFUSE(s, "%s: frame %d (body %lld): time %.6f s %s the previous frame's %.6f s: frames need "
                          "increasing times",
                       d->source, i + 1, (long long)f->body_id, f->utime * 1e-6,
                       f->utime == last[b] ? "repeats" : "goes back from", last[b] * 1e-6);
                return -1;
            }
            last[b] = f->utime;
        }
    }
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
    const sodnf_joints_arm_t *J = &set->arm[o->arm == SODNF_ARM_BOTH ? SODNF_ARM_RIGHT : o->arm];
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
                    REFUSE(s, "out of memory");
                    return -1;
                }
                len = nl;
            }
            len[n++] = sqrt(q);
        }
    if (!n) {
        REFUSE(s, "%s: no frame with both the shoulder and the elbow tracked: nothing to import",
                path);
        free(len);
        return -1;
    }
    /* one unit for the whole file: the upper arm's median over every run
     * of UNIT_RUN consecutive measured frames must stay within a factor 3
     * of the file's (a tracker's glitch moves a few frames, a unit change
     * all that follow: cm to mm is 10x, m to mm 1000x) */
    enum { UNIT_RUN = 15 };
    double *sorted = malloc(sizeof(double) * (size_t)n);
    if (!sorted) {
        free(len);
        REFUSE(s, "out of memory");
        return -1;
    }
    memcpy(sorted, len, sizeof(double) * (size_t)n);
    qsort(sorted, (size_t)n, sizeof *sorted, cmp_d);
    double whole = sorted[n / 2];
    for (int r0 = 0; r0 + UNIT_RUN <= n && whole > 0; r0 += UNIT_RUN) {
        double run[UNIT_RUN];
        memcpy(run, len + r0, sizeof run);
        qsort(run, UNIT_RUN, sizeof *run, cmp_d);
        double m = run[UNIT_RUN / 2];
        if (!(m <= 3 * whole && m >= whole / 3)) {
            REFUSE(s, "%s: the upper arm is %.4g units long in measured frames %d..%d but %.4g over the whole "
                      "file: its unit changes inside it (give one unit per file)",
                   path, m, r0 + 1, r0 + UNIT_RUN, whole);
            free(sorted);
            free(len);
            return -1;
        }
    }
    free(len);
    len = sorted;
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
        REFUSE(s, "%s: the upper arm is %.4g %s long (median of %d frames), not 0.15..0.5 m%s%s%s",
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
    if (check_frames(s, first_demo) < 0)
        return -1;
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
    NOTE(s, "%s: %s%s, unit %s (upper arm %.3g %s), %d body frames, %d demonstration%s", path, from,
            set->name, uname, med, uname, frames, s->n - first_demo, s->n - first_demo == 1 ? "" : "s");
    NOTE(s, "  joint            tracked inferred  missing");
    for (int j = 0; j < set->num_joints; j++)
        if (have[j])
            NOTE(s, "  %-16s %7d %8d %8d", set->names[j], tr[j], inf[j], mis[j]);
    int absent = 0;
    for (int j = 0; j < set->num_joints; j++)
        absent += !have[j];
    if (source && absent) {
        char line[1024] = "  (not in the file, sent as not tracked:";
        for (int j = 0; j < set->num_joints; j++)
            if (!have[j]) {
                size_t l = strlen(line);
                snprintf(line + l, sizeof line - l, " %s", set->names[j]);
            }
        NOTE(s, "%s)", line);
    }
    return 0;
}

/* The arm or arms --arm asks for, in a refusal's words. */
static const char *arms_phrase(int arm)
{
    return arm == SODNF_ARM_BOTH ? "both arms" : arm == SODNF_ARM_LEFT ? "the left arm" : "the right arm";
}

/* What the file lacks of the joints the arm and the trunk need, in the
 * file's own names (rm's when its set is carried as Kinect v2, else the
 * Kinect set's), each once: columns "<name>_x" when with_axes, else joint
 * names. have[j]: which axes (bits 0-2) the file holds of its joint j.
 * Returns how many are missing. */
static int list_missing(const sodnf_joint_set_t *set, const sodnf_remap_t *rm, int arm, const int *have,
                        int with_axes, char *out, size_t len)
{
    int need[SODNF_JOINTS_REQUIRED_MAX], n = 0;
    int nn = sodnf_joints_required(set, arm, need);
    out[0] = 0;
    for (int k = 0; k < nn; k++) {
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
        REFUSE(s, "%s: %s", path, strerror(errno));
        return -1;
    }
    enum { LINE_MAX_BYTES = 1 << 16 };
    char *line = grow(s, NULL, LINE_MAX_BYTES, 1);
    if (!line) {
        fclose(f);
        return -1;
    }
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
    double t0 = NAN, tprev = NAN;
    char cur[1024] = "", cur_demo[64] = "";
    int have_col[SODNF_JOINTS_MAX] = {0}, ti = -1, li = -1, di = -1;
    while (fgets(line, LINE_MAX_BYTES, f)) {
        lineno++;
        size_t l = strlen(line);
        if (l == LINE_MAX_BYTES - 1 && line[l - 1] != '\n') {
            REFUSE(s, "%s:%d: line longer than %d bytes", path, lineno, LINE_MAX_BYTES - 1);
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
            REFUSE(s, "%s:%d: a quote is not closed", path, lineno);
            goto done;
        }
        if (!ncol) {
            /* the header: time, label, optional demo, <Joint>_x/_y/_z and
             * optional <Joint>_state or _conf, in any order; other columns
             * are ignored */
            if (nf >= MAXC) {
                REFUSE(s, "%s:%d: more than %d columns", path, lineno, MAXC - 1);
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
                REFUSE(s, "%s:%d: the <Joint>_x/_y/_z columns are not all joints of one set "
                                "(Kinect v2, Kinect v1, OpenNI or MediaPipe names, see --help), or there are "
                                "none; give --joint-set",
                        path, lineno);
                goto done;
            }
            /* a column named twice: which of the two is meant cannot be
             * known, so the file is refused (names compared as they are
             * matched: case and the joint names' spellings aside) */
            for (int c = 0; c < nf; c++)
                for (int c2 = 0; c2 < c; c2++)
                    if (!strcasecmp(fl[c], fl[c2]) && fl[c][0]) {
                        char safe[64];
                        REFUSE(s, "%s:%d: column '%s' given twice (columns %d and %d)", path, lineno,
                               sodnf_text_safe(fl[c], safe, sizeof safe), c2 + 1, c + 1);
                        goto done;
                    }
            int seen_axis[SODNF_REMAP_MAX > SODNF_JOINTS_MAX ? SODNF_REMAP_MAX : SODNF_JOINTS_MAX][6] = {{0}};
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
                /* two spellings of one joint (JOINT_LEFT_HAND_x and LeftHand_x) */
                int slot = !strcmp(us + 1, "x") ? 0 : !strcmp(us + 1, "y") ? 1 : !strcmp(us + 1, "z") ? 2
                         : !strcmp(us + 1, "state") ? 3 : !strcmp(us + 1, "conf") || !strcmp(us + 1, "confidence") ? 4
                         : !strcmp(us + 1, "visibility") ? 5 : -1;
                if (slot >= 0 && seen_axis[j][slot]++) {
                    char safe[64];
                    REFUSE(s, "%s:%d: column '%s' is a second column for the same joint and axis", path, lineno,
                           sodnf_text_safe(fl[c], safe, sizeof safe));
                    goto done;
                }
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
                REFUSE(s, "%s:%d: the header needs a 'time' and a 'label' column", path, lineno);
                goto done;
            }
            /* every joint the arm's angles and the trunk frame need */
            char missing[1024];
            list_missing(set, rm, o->arm, rm ? have_src : have_col, 1, missing, sizeof missing);
            if (missing[0]) {
                REFUSE(s, "%s:%d: missing column%s for %s: %s", path, lineno,
                        strchr(missing, ',') ? "s" : "", arms_phrase(o->arm), missing);
                goto done;
            }
            ncol = nf;
            continue;
        }
        if (nf != ncol) {
            REFUSE(s, "%s:%d: %d fields, the header has %d", path, lineno, nf, ncol);
            goto done;
        }
        char *e;
        double t = strtod(fl[ti], &e);
        if (e == fl[ti] || *e || !isfinite(t)) {
            char safe[64];
            REFUSE(s, "%s:%d: time '%s' is not a number of seconds", path, lineno,
                   sodnf_text_safe(fl[ti], safe, sizeof safe));
            goto done;
        }
        /* the log's clock is int64 microseconds: 1e9 s (31 years) is far
         * beyond any recording, and t * 1e6 stays exact there */
        if (fabs(t) > SODNF_IMPORT_MAX_SECONDS) {
            REFUSE(s, "%s:%d: time %g s is beyond the clock's range (|t| <= %g s)", path, lineno, t,
                   SODNF_IMPORT_MAX_SECONDS);
            goto done;
        }
        /* a new demonstration at each change of label (or of demo) and at
         * each file */
        const char *dv = di >= 0 ? fl[di] : "";
        if (!d || strcmp(fl[li], cur) != 0 || strcmp(dv, cur_demo) != 0) {
            if (!(d = add_demo(s)))
                goto done;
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
            REFUSE(s, "%s:%d: time %g goes back before its demonstration's start %g", path,
                    lineno, t, t0);
            goto done;
        }
        if (d->nf && t <= tprev) {
            REFUSE(s, "%s:%d: time %.9g s %s the previous frame's (%.9g s): frames need increasing times", path,
                   lineno, t, t == tprev ? "repeats" : "goes back from", tprev);
            goto done;
        }
        tprev = t;
        if (d->nf == cap) {
            cap = cap ? 2 * cap : 64;
            sodnf_joints_frame_t *nfp = grow(s, d->f, (size_t)cap, sizeof(sodnf_joints_frame_t));
            if (!nfp)
                goto done;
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
                    REFUSE(s, "%s:%d: '%s' is not a number", path, lineno, fl[c]);
                    goto done;
                }
                if (!isfinite(v)) {
                    s->c.nan_joints++;
                    continue;
                }
                raw[cj[c]][ca[c]] = v;
                axes[cj[c]] |= 1 << ca[c];
            } else if (kind[c] == C_STATE) {
                int v;
                if (state_value(fl[c], &v) < 0) {
                    REFUSE(s, "%s:%d: state '%s' is not 0/1/2 or not_tracked/inferred/tracked",
                            path, lineno, fl[c]);
                    goto done;
                }
                if (v < st[cj[c]])
                    st[cj[c]] = v;
            } else if (kind[c] == C_CONF) {
                double v = strtod(fl[c], &e);
                if (fl[c][0] && (e == fl[c] || *e || !(v >= 0 && v <= 1))) {
                    REFUSE(s, "%s:%d: confidence '%s' is not in [0, 1]", path, lineno, fl[c]);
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
                    REFUSE(s, "%s:%d: visibility '%s' is not a number", path, lineno, fl[c]);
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
        REFUSE(s, "%s: %s", path, strerror(errno));
        goto done;
    }
    if (!ncol) {
        REFUSE(s, "%s: empty (no header row)", path);
        goto done;
    }
    if (finish_file(path, o, s, first_demo, set, have_col, rm ? rm->name : NULL,
                    rm && rm->id == SODNF_REMAP_MEDIAPIPE ? 1.0 : 0, 0) < 0)
        goto done;
    s->c.files++;
    rc = 0;
done:
    free(line);
    fclose(f);
    return rc;
}

/* ---- BVH, Azure Kinect / Orbbec JSON, MediaPipe JSON: whole files ---- */

#define MAX_FILE_BYTES (2LL << 30)

static char *read_whole(set_t *s, const char *path, size_t *len)
{
    char err[SODNF_PATH_MAX + 128];
    if (sodnf_input_check(path, err, sizeof err) < 0) {
        REFUSE(s, "%s", err);
        return NULL;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        REFUSE(s, "%s: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    while (b) {
        if (n + 1 >= cap) {
            if ((long long)cap >= MAX_FILE_BYTES) {
                REFUSE(s, "%s: larger than %lld bytes", path, MAX_FILE_BYTES);
                free(b);
                b = NULL;
                break;
            }
            char *nb = realloc(b, cap * 2);
            if (!nb) {
                free(b);
                b = NULL;
                REFUSE(s, "%s: out of memory", path);
                break;
            }
            b = nb;
            cap *= 2;
        }
        size_t got = fread(b + n, 1, cap - 1 - n, f);
        n += got;
        if (got == 0) {
            if (ferror(f)) {
                REFUSE(s, "%s: %s", path, strerror(errno));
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
    if (!d)
        return -1;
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
    char *text = read_whole(s, path, &len), err[1024];
    if (!text)
        return -1;
    sodnf_bvh_t *b = sodnf_bvh_parse(text, len, err, sizeof err);
    free(text);
    if (!b) {
        REFUSE(s, "%s: %s", path, err);
        return -1;
    }
    int rc = -1;
    sodnf_bvh_map_t m;
    double (*pos)[3] = NULL;
    sodnf_joints_frame_t *fr = NULL;
    if (o->map) {
        size_t ml;
        char *mt = read_whole(s, o->map, &ml);
        if (!mt)
            goto done;
        int r = sodnf_bvh_map_parse(b, mt, &m, err, sizeof err);
        free(mt);
        if (r < 0) {
            REFUSE(s, "--map %s: %s", o->map, err);
            goto done;
        }
        char miss[256];
        if (sodnf_bvh_map_missing(&m, o->arm, miss, sizeof miss)) {
            REFUSE(s, "--map %s: no BVH joint for %s (%s and the trunk need them)",
                    o->map, miss, arms_phrase(o->arm));
            goto done;
        }
    } else if (sodnf_bvh_map_builtin(b, o->arm, &m, err, sizeof err) < 0) {
        REFUSE(s, "%s: no built-in joint naming fits this skeleton for %s (%s); "
                        "give --map FILE",
                path, arms_phrase(o->arm), err);
        goto done;
    }
    int nf = sodnf_bvh_num_frames(b);
    if (nf != sodnf_bvh_declared_frames(b))
        NOTE(s, "%s: note: its header says %d frames, it holds %d whole frame lines: "
                        "all %d read", path, sodnf_bvh_declared_frames(b), nf, nf);
    pos = grow(s, NULL, (size_t)sodnf_bvh_num_joints(b), sizeof(double[3]));
    fr = pos ? grow(s, NULL, (size_t)(nf ? nf : 1), sizeof(sodnf_joints_frame_t)) : NULL;
    if (!fr)
        goto done;
    for (int i = 0; i < nf; i++)
        sodnf_bvh_frame(b, &m, i, 1.0, pos, &fr[i]);
    int first = s->n, have[SODNF_JOINTS_MAX];
    for (int k = 0; k < SODNF_JOINTS_MAX; k++)
        have[k] = m.joint[k] >= 0;
    if (add_file_demo(path, o, s, fr, nf, 1) < 0)
        goto done;
    fr = NULL;
    char src[64];
    snprintf(src, sizeof src, "BVH (%s naming)", m.name);
    if (finish_file(path, o, s, first, sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2), have, src, 0,
                    !strcmp(m.name, "cmu")) < 0) {
        free(s->d[--s->n].f);
        goto done;
    }
    s->c.files++;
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
    char *text = read_whole(s, path, &len), err[1024];
    if (!text)
        return -1;
    const sodnf_remap_t *rm = sodnf_remap_get(kind ? SODNF_REMAP_MEDIAPIPE : SODNF_REMAP_AZURE);
    sodnf_bodies_t B;
    /* read in the file's unit; finish_file checks and applies it */
    int r = kind ? sodnf_mediapipe_read(text, len, 1.0, o->min_visibility, &B, err, sizeof err)
                 : sodnf_azure_read(text, len, 1.0, &B, err, sizeof err);
    free(text);
    if (r < 0) {
        REFUSE(s, "%s: %s", path, err);
        return -1;
    }
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    int have_src[SODNF_REMAP_MAX];
    for (int j = 0; j < rm->num_joints; j++)
        have_src[j] = B.present[j] ? 7 : 0;
    char missing[512];
    list_missing(v2, rm, o->arm, have_src, 0, missing, sizeof missing);
    if (missing[0]) {
        REFUSE(s, "%s: no %s in joint_names: %s and the trunk need them", path,
                missing, arms_phrase(o->arm));
        sodnf_bodies_free(&B);
        return -1;
    }
    if (!B.n) {
        REFUSE(s, "%s: %d frames, nobody in any of them", path, B.frames);
        sodnf_bodies_free(&B);
        return -1;
    }
    int first = s->n;
    /* several people: the markers are for whichever body the daemon follows */
    if (add_file_demo(path, o, s, B.f, B.n, B.max_bodies > 1 ? 0 : B.f[0].body_id) < 0) {
        sodnf_bodies_free(&B);
        return -1;
    }
    int frames = B.frames, empty = B.empty_frames, maxb = B.max_bodies;
    B.f = NULL;
    if (finish_file(path, o, s, first, v2, B.have, rm->name, rm->unit, 0) < 0) {
        free(s->d[--s->n].f);
        return -1;
    }
    NOTE(s, "  %d camera frames, %d with nobody, at most %d bod%s in one (each kept with its id)", frames,
            empty, maxb, maxb == 1 ? "y" : "ies");
    s->c.files++;
    return 0;
}

/* ---- KARD / OpenNI plain text ---- */

/* KARD's line order -> OpenNI's (remap.h): head, neck, right shoulder,
 * elbow, hand, left shoulder, elbow, hand, torso, right hip, knee, foot,
 * left hip, knee, foot */
static const int kard_to_openni[15] = {0, 1, 6, 7, 8, 3, 4, 5, 2, 12, 13, 14, 9, 10, 11};

/* Which way the body faces along z in Kinect axes, over a file's frames:
 * the median of z of (left shoulder - right shoulder) x (up the trunk),
 * negative when the person faces the sensor. A mirrored file (left and
 * right swapped by the axes) faces away. */
static double facing_z(const set_t *s, int first_demo)
{
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    const sodnf_joints_arm_t *R = &v2->arm[SODNF_ARM_RIGHT], *L = &v2->arm[SODNF_ARM_LEFT];
    int up = sodnf_joints_find(v2, "SpineShoulder"), mid = sodnf_joints_find(v2, "SpineMid");
    int pos = 0, neg = 0;
    for (int k = first_demo; k < s->n; k++)
        for (int i = 0; i < s->d[k].nf; i++) {
            const sodnf_joints_frame_t *f = &s->d[k].f[i];
            if (f->state[R->shoulder] == SODNF_JOINT_NOT_TRACKED || f->state[L->shoulder] == SODNF_JOINT_NOT_TRACKED ||
                f->state[up] == SODNF_JOINT_NOT_TRACKED || f->state[mid] == SODNF_JOINT_NOT_TRACKED)
                continue;
            double a[3], u[3];
            for (int q = 0; q < 3; q++) {
                a[q] = (double)f->position[L->shoulder][q] - f->position[R->shoulder][q];
                u[q] = (double)f->position[up][q] - f->position[mid][q];
            }
            double z = a[0] * u[1] - a[1] * u[0];
            pos += z > 0;
            neg += z < 0;
        }
    return pos > neg ? 1 : neg > pos ? -1 : 0;
}

static int kard_file(const char *path, const opts_t *o, set_t *s)
{
    const char *base = strrchr(path, '/');
    base = base ? base + 1 : path;
    int a, sj, e;
    int named = sscanf(base, "a%d_s%d_e%d", &a, &sj, &e) == 3;
    if (named && (!in_list(o->actions, a, NULL) || !in_list(o->subjects, sj, NULL)))
        return 0;
    FILE *f = fopen(path, "r");
    if (!f) {
        REFUSE(s, "%s: %s", path, strerror(errno));
        return -1;
    }
    const sodnf_remap_t *rm = sodnf_remap_get(SODNF_REMAP_OPENNI);
    int first = s->n, rc = -1, cap = 0, lineno = 0, rows = 0;
    demo_t *d = add_demo(s);
    if (!d)
        goto done;
    if (o->tag)
        snprintf(d->label, sizeof d->label, "%s", o->tag);
    else if (named && o->full_label)
        snprintf(d->label, sizeof d->label, "a%02d_s%02d_e%02d", a, sj, e);
    else if (named)
        snprintf(d->label, sizeof d->label, "a%02d", a);
    else
        file_label(o, path, d);
    snprintf(d->source, sizeof d->source, "%.120s", base);
    double raw[15][3];
    int st[15];
    char line[512];
    while (fgets(line, sizeof line, f)) {
        lineno++;
        if (!strchr(line, '\n') && !feof(f)) {
            REFUSE(s, "%s:%d: line longer than %zu bytes", path, lineno, sizeof line - 2);
            goto done;
        }
        char *p = line, *q;
        while (isspace((unsigned char)*p))
            p++;
        if (!*p)
            continue;
        double v[3];
        int k = 0;
        for (; k < 3; k++, p = q) {
            v[k] = strtod(p, &q);
            if (q == p)
                break;
        }
        while (isspace((unsigned char)*p))
            p++;
        if (k != 3 || *p) {
            REFUSE(s, "%s:%d: not three numbers 'x y z' (a KARD / OpenNI joint line)", path, lineno);
            goto done;
        }
        int j = kard_to_openni[rows % 15];
        int ok = isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]);
        s->c.nan_joints += !ok;
        /* OpenNI writes a joint it lost as 0 0 0 */
        st[j] = ok && (v[0] != 0 || v[1] != 0 || v[2] != 0) ? SODNF_JOINT_TRACKED : SODNF_JOINT_NOT_TRACKED;
        /* OpenNI's x points to the sensor's right: negated into Kinect axes */
        raw[j][0] = ok ? -v[0] : 0;
        raw[j][1] = ok ? v[1] : 0;
        raw[j][2] = ok ? v[2] : 0;
        rows++;
        if (rows % 15)
            continue;
        if (d->nf == cap) {
            cap = cap ? 2 * cap : 128;
            sodnf_joints_frame_t *nf = grow(s, d->f, (size_t)cap, sizeof(sodnf_joints_frame_t));
            if (!nf)
                goto done;
            d->f = nf;
        }
        sodnf_joints_frame_t *fr = &d->f[d->nf];
        memset(fr, 0, sizeof *fr);
        sodnf_remap_to_v2(rm, (const double(*)[3])raw, st, fr);
        fr->utime = (int64_t)llround(d->nf * 1e6 / o->fps);
        fr->body_id = 1;
        mark_zero(fr, s);
        d->nf++;
    }
    if (ferror(f)) {
        REFUSE(s, "%s: %s", path, strerror(errno));
        goto done;
    }
    if (rows % 15)
        NOTE(s, "%s: %d joint lines is not a whole number of 15-joint frames; the last %d dropped", path, rows,
             rows % 15);
    if (!d->nf) {
        REFUSE(s, "%s: no whole 15-joint frame", path);
        goto done;
    }
    int have[SODNF_JOINTS_MAX] = {0};
    for (int k = 0; k < 25; k++) {
        int src[4];
        sodnf_remap_sources(rm, k, src);
        have[k] = src[0] >= 0;
    }
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    if (finish_file(path, o, s, first, v2, have, "OpenNI (KARD layout)", rm->unit, 0) < 0)
        goto done;
    if (facing_z(s, first) > 0) {
        REFUSE(s, "%s: the body faces away from the sensor in these axes, so its left and right would be "
                  "swapped%s",
               path, o->flip_x ? " (--flip-x given: the file's x already points to the sensor's left?)"
                               : ": is the file's x already the sensor's left? then give --flip-x");
        goto done;
    }
    s->c.files++;
    rc = 0;
done:
    fclose(f);
    return rc;
}

/* ---- the interface ---- */

static const char *const format_names[SODNF_IMPORT_FORMATS] = {"msr", "utkinect", "csv", "bvh",
                                                              "azure", "mediapipe", "kard"};
/* a directory's files of each format; KARD's directories also hold the
 * same recordings in screen coordinates (_screen.txt): only _realworld */
static const char *const format_suffix[SODNF_IMPORT_FORMATS] = {"_skeleton3D.txt", ".txt", ".csv", ".bvh",
                                                               ".json", ".json", "_realworld.txt"};

void sodnf_import_opts_default(sodnf_import_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->fps = -1;
    o->markers = 1;
    o->min_visibility = 0.5;
    o->arm = SODNF_ARM_RIGHT;
}

const char *sodnf_import_format_name(int format)
{
    return format >= 0 && format < SODNF_IMPORT_FORMATS ? format_names[format] : NULL;
}

int sodnf_import_format_by_name(const char *name)
{
    for (int k = 0; name && k < SODNF_IMPORT_FORMATS; k++)
        if (!strcmp(name, format_names[k]))
            return k;
    return -1;
}

const char *sodnf_import_format_suffix(int format)
{
    return format >= 0 && format < SODNF_IMPORT_FORMATS ? format_suffix[format] : NULL;
}

const char *sodnf_import_msr_action(int a) { return a >= 1 && a <= 20 ? msr_names[a - 1] : NULL; }

static int fail(char *err, size_t errlen, const char *msg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s", msg);
    return -1;
}

sodnf_import_t *sodnf_import_create(int format, const sodnf_import_opts_t *o, sodnf_import_note_fn note,
                                    void *user_data, char *err, size_t errlen)
{
    if (format < 0 || format >= SODNF_IMPORT_FORMATS) {
        fail(err, errlen, "no such import format");
        return NULL;
    }
    set_t *s = calloc(1, sizeof *s);
    if (!s) {
        fail(err, errlen, "out of memory");
        return NULL;
    }
    s->format = format;
    s->o = *o;
    s->note = note;
    s->user = user_data;
    if (s->o.fps <= 0)
        s->o.fps = format == SODNF_IMPORT_MSR ? 15 : 30;
    if (s->o.units == SODNF_UNIT_SCALE && !(s->o.unit_scale > 0 && s->o.unit_scale <= 10)) {
        fail(err, errlen, "units: metres per unit must be in (0, 10]");
        free(s);
        return NULL;
    }
    if (format == SODNF_IMPORT_UTKINECT && (s->o.markers || s->o.want_truth)) {
        s->nseg = s->o.labels[0] ? read_labels(s->o.labels, &s->segs) : -1;
        if (s->nseg <= 0) {
            if (err && errlen)
                snprintf(err, errlen, "%s: %s (give the label file, or no markers)",
                         s->o.labels[0] ? s->o.labels : "the UTKinect label file",
                         s->nseg < 0 && s->o.labels[0] ? strerror(errno) : "no label segments");
            free(s->segs);
            free(s);
            return NULL;
        }
    }
    return s;
}

void sodnf_import_destroy(sodnf_import_t *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->n; i++)
        free(s->d[i].f);
    free(s->d);
    free(s->segs);
    free(s);
}

int sodnf_import_file(sodnf_import_t *s, const char *path, char *err, size_t errlen)
{
    char own[16];
    if (!err || !errlen) {
        err = own;
        errlen = sizeof own;
    }
    err[0] = 0;
    s->err = err;
    s->errlen = errlen;
    char why[SODNF_PATH_MAX + 128];
    if (sodnf_input_check(path, why, sizeof why) < 0) { /* missing, a directory, a FIFO: before its name */
        REFUSE(s, "%s", why);
        return -1;
    }
    int first = s->n, files = s->c.files, r;
    sodnf_import_counts_t before = s->c;
    const opts_t *o = &s->o;
    size_t pl = strlen(path);
    switch (s->format) {
    case SODNF_IMPORT_MSR: r = msr_file(path, o, s); break;
    case SODNF_IMPORT_UTKINECT: r = utk_file(path, o, s->segs, s->nseg, s); break;
    case SODNF_IMPORT_CSV: r = csv_file(path, o, s); break;
    case SODNF_IMPORT_BVH: r = bvh_file(path, o, s); break;
    case SODNF_IMPORT_AZURE: r = body_json_file(path, o, s, 0); break;
    case SODNF_IMPORT_MEDIAPIPE:
        if (pl > 4 && !strcasecmp(path + pl - 4, ".csv")) {
            /* MediaPipe as CSV: the generic reader with its names */
            opts_t mo = *o;
            snprintf(mo.joint_set, sizeof mo.joint_set, "mediapipe");
            r = csv_file(path, &mo, s);
        } else
            r = body_json_file(path, o, s, 1);
        break;
    default: r = kard_file(path, o, s); break;
    }
    if (r < 0) {
        /* nothing of a refused file is kept, not even its counts */
        while (s->n > first)
            free(s->d[--s->n].f);
        s->c = before;
        s->c.files = files;
        if (!err[0])
            REFUSE(s, "%s: refused", path);
    }
    s->err = NULL;
    s->errlen = 0;
    return r < 0 ? -1 : 0;
}

int sodnf_import_list(int format, const char *dir, char ***out)
{
    const char *suffix = sodnf_import_format_suffix(format);
    if (!suffix)
        return -1;
    int n = list_dir(dir, suffix, out);
    if (n > 0 && format == SODNF_IMPORT_UTKINECT) {
        int m = 0; /* the label file sits among the joints files */
        for (int i = 0; i < n; i++) {
            if (strstr((*out)[i], "actionLabel"))
                free((*out)[i]);
            else
                (*out)[m++] = (*out)[i];
        }
        n = m;
    }
    return n;
}

int sodnf_import_num_demos(const sodnf_import_t *s) { return s->n; }

const sodnf_import_demo_t *sodnf_import_demo(const sodnf_import_t *s, int i)
{
    return i >= 0 && i < s->n ? &s->d[i] : NULL;
}

void sodnf_import_counts(const sodnf_import_t *s, sodnf_import_counts_t *c) { *c = s->c; }
