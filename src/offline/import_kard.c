/*
 * KARD / OpenNI plain text (15 'x y z' lines a frame, mm, OpenNI axes):
 * the joints carried as Kinect v2, x negated into Kinect axes, and the
 * body checked to face the sensor (a mirrored file would swap the arms).
 */
#include "import_internal.h"

/* KARD's line order -> OpenNI's (remap.h): head, neck, right shoulder,
 * elbow, hand, left shoulder, elbow, hand, torso, right hip, knee, foot,
 * left hip, knee, foot */
static const int kard_to_openni[15] = {0, 1, 6, 7, 8, 3, 4, 5, 2, 12, 13, 14, 9, 10, 11};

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
    if (check_facing(path, o, s, first, v2) < 0)
        goto done;
    s->c.files++;
    rc = 0;
done:
    fclose(f);
    return rc;
}

int sodnf_imp_read_kard(const char *path, set_t *s) { return kard_file(path, &s->o, s); }
