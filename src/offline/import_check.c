/*
 * What every reader's frames must mean: the unit decided from the upper
 * arm's length where the format does not say, applied with --flip-x
 * (finish_file), positions and times checked (check_frames), and the
 * joints an arm needs named when a file lacks them (list_missing).
 */
#include "import_internal.h"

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
int check_frames(set_t *s, int first_demo)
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

/* Which way the body faces along z in the sensor's axes, over a file's
 * frames: the share of the frames in which z of (left shoulder - right
 * shoulder) x (up the trunk) is positive, i.e. the body faces away (-1:
 * too few frames measured to say). A mirrored file (x negated, or left
 * and right swapped) faces away in nearly every frame, and its arms would
 * be read the wrong way round. */
static double facing_away(const set_t *s, int first_demo, const sodnf_joint_set_t *set)
{
    const sodnf_joints_arm_t *R = &set->arm[SODNF_ARM_RIGHT], *L = &set->arm[SODNF_ARM_LEFT];
    int up = R->spine_shoulder, mid = R->spine_mid;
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
    return pos + neg >= 5 ? (double)pos / (pos + neg) : -1;
}

/* Real recordings face away in at most 0.57 of their frames (MSR Action3D's
 * noisiest skeletons; 490 of its 567 files in under 0.1, UTKinect's all in
 * under 0.1): a file at 0.8 or more is mirrored, not a person turning. */
#define FACING_AWAY_MIRRORED 0.8

int check_facing(const char *path, const opts_t *o, set_t *s, int first_demo, const sodnf_joint_set_t *set)
{
    double away = facing_away(s, first_demo, set);
    if (away < FACING_AWAY_MIRRORED)
        return 0;
    REFUSE(s, "%s: the body faces away from the sensor in %.0f %% of the frames in these axes, so its left and "
              "right would be swapped%s",
           path, 100 * away,
           o->flip_x ? " (--flip-x given: the file's x already points to the sensor's left?)"
                     : ": is the file's x already the sensor's left? then give --flip-x");
    return -1;
}

/* After a file's demonstrations [first_demo, s->n) are read in its own
 * unit and axes: the unit (--units, else the format's own, else from the
 * upper arm's median length: an implausible one is an error naming the
 * unit it looks like), then --flip-x, then what a user needs to trust the
 * import. have[k]: the file holds Kinect joint k. source: the tracker's
 * joint set when it is carried as Kinect v2. */
int finish_file(const char *path, const opts_t *o, set_t *s, int first_demo, const sodnf_joint_set_t *set,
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
const char *arms_phrase(int arm)
{
    return arm == SODNF_ARM_BOTH ? "both arms" : arm == SODNF_ARM_LEFT ? "the left arm" : "the right arm";
}

/* What the file lacks of the joints the arm and the trunk need, in the
 * file's own names (rm's when its set is carried as Kinect v2, else the
 * Kinect set's), each once: columns "<name>_x" when with_axes, else joint
 * names. have[j]: which axes (bits 0-2) the file holds of its joint j.
 * Returns how many are missing. */
int list_missing(const sodnf_joint_set_t *set, const sodnf_remap_t *rm, int arm, const int *have,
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
