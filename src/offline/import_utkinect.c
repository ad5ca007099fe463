/*
 * UTKinect-Action3D's joints files (Kinect v1, frame id then 20 joints)
 * and its label file: the labelled segments of each recording become its
 * demonstrations (or, without markers, the recording is one stream).
 */
#include "import_internal.h"

int read_labels(const char *path, seg_t **out)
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
    return utk_read(path, o, segs, nseg, s) < 0 || check_frames(s, first) < 0 ||
                   check_facing(path, o, s, first, sodnf_joints_get(SODNF_JOINT_SET_KINECT_V1)) < 0
               ? -1
               : 0;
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
            put_joint(&r->f, j, o->flip_x ? -v[3 * j] : v[3 * j], v[3 * j + 1], v[3 * j + 2], SODNF_JOINT_TRACKED, s);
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

int sodnf_imp_read_utkinect(const char *path, set_t *s) { return utk_file(path, &s->o, s->segs, s->nseg, s); }
