/*
 * MSR Action3D's skeleton files (aNN_sSS_eEE_skeleton3D.txt): 20 joints a
 * frame as 'x y z c' lines, our reading of the rows as Kinect v1 joints,
 * one demonstration a file.
 */
#include "import_internal.h"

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
        /* --flip-x: a mirrored file read the right way round */
        put_joint(fr, msr_to_v1[ji], o->flip_x ? -v[0] : v[0], v[1], v[2],
                  v[3] > 0 ? SODNF_JOINT_TRACKED : SODNF_JOINT_INFERRED, s);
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
    if (check_frames(s, s->n - 1) < 0 || check_facing(path, o, s, s->n - 1, sodnf_joints_get(SODNF_JOINT_SET_KINECT_V1)) < 0)
        return -1;
    s->c.files++;
    return 0;
}

const char *sodnf_import_msr_action(int a) { return a >= 1 && a <= 20 ? msr_names[a - 1] : NULL; }

int sodnf_imp_read_msr(const char *path, set_t *s) { return msr_file(path, &s->o, s); }
