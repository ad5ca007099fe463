/*
 * BVH motion capture files: the hierarchy and motion parsed, forward
 * kinematics of the channels, and the namings that map joints to Kinect v2.
 */
#include "sodnf/offline/bvh.h"

#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#define MAX_VALUES 200000000.0 /* motion values held in memory, 1.6 GB */

typedef struct {
    char name[128];
    int parent;
    double offset[3];
    int nch, ch[6]; /* 0..2 x/y/z position, 3..5 x/y/z rotation */
    int first;      /* index of its first channel in a frame's values */
} joint_t;

struct sodnf_bvh {
    joint_t *j;
    int nj, nchan, nframes, declared; /* frames read, and as the header says */
    double dt;
    double *v; /* nframes x nchan */
};

typedef struct {
    const char *s, *end;
    int line;
    char tok[256];
    char *err;
    size_t errlen;
    int failed; /* the first message stands */
} lex_t;

static int fail(lex_t *x, const char *fmt, ...)
{
    if (x->failed)
        return -1;
    x->failed = 1;
    int n = snprintf(x->err, x->errlen, "line %d: ", x->line);
    if (n < 0 || (size_t)n >= x->errlen)
        return -1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(x->err + n, x->errlen - (size_t)n, fmt, ap);
    va_end(ap);
    return -1;
}

/* The next whitespace-separated token into x->tok; 0, or -1 at the end. */
static int next(lex_t *x)
{
    while (x->s < x->end && isspace((unsigned char)*x->s)) {
        if (*x->s == '\n')
            x->line++;
        x->s++;
    }
    if (x->s >= x->end)
        return -1;
    size_t n = 0;
    while (x->s < x->end && !isspace((unsigned char)*x->s)) {
        if (n + 1 >= sizeof x->tok)
            return fail(x, "a word of more than %zu characters", sizeof x->tok - 1);
        x->tok[n++] = *x->s++;
    }
    x->tok[n] = 0;
    return 0;
}

static int expect(lex_t *x, const char *word)
{
    if (next(x) != 0 || strcmp(x->tok, word) != 0)
        return fail(x, "'%s' expected", word);
    return 0;
}

static int number(lex_t *x, double *out, const char *what)
{
    if (next(x) != 0)
        return fail(x, "the file ends where %s should be", what);
    char *e;
    double v = strtod(x->tok, &e);
    if (e == x->tok || *e || !isfinite(v))
        return fail(x, "%s '%s' is not a finite number", what, x->tok);
    *out = v;
    return 0;
}

static int add_joint(sodnf_bvh_t *b, lex_t *x, const char *name, int parent)
{
    if (b->nj >= SODNF_BVH_MAX_JOINTS)
        return fail(x, "more than %d joints", SODNF_BVH_MAX_JOINTS);
    if (strlen(name) >= sizeof b->j[0].name)
        return fail(x, "a joint name of more than %zu characters", sizeof b->j[0].name - 1);
    for (int k = 0; k < b->nj; k++)
        if (strcmp(b->j[k].name, name) == 0)
            return fail(x, "joint '%s' appears twice", name);
    joint_t *j = &b->j[b->nj];
    memset(j, 0, sizeof *j);
    snprintf(j->name, sizeof j->name, "%s", name);
    j->parent = parent;
    j->first = b->nchan;
    return b->nj++;
}

static int offset(lex_t *x, double o[3])
{
    if (expect(x, "OFFSET") < 0)
        return -1;
    for (int a = 0; a < 3; a++)
        if (number(x, &o[a], "an OFFSET value") < 0)
            return -1;
    return 0;
}

/* "{ OFFSET ... CHANNELS ... (JOINT | End Site)* }" of joint me; the
 * opening brace is next. */
static int body(sodnf_bvh_t *b, lex_t *x, int me, int depth)
{
    if (depth > 256)
        return fail(x, "the hierarchy is nested deeper than 256");
    if (expect(x, "{") < 0 || offset(x, b->j[me].offset) < 0 || expect(x, "CHANNELS") < 0)
        return -1;
    double n = 0;
    if (number(x, &n, "the channel count") < 0)
        return -1;
    if (n != floor(n) || n < 0 || n > 6)
        return fail(x, "CHANNELS %g: a joint has 0 to 6 channels", n);
    b->j[me].nch = (int)n;
    unsigned seen = 0;
    for (int c = 0; c < (int)n; c++) {
        if (next(x) != 0)
            return fail(x, "the file ends inside CHANNELS");
        static const char *names[6] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation",
                                       "Zrotation"};
        int k = -1;
        for (int i = 0; i < 6; i++)
            if (strcasecmp(x->tok, names[i]) == 0)
                k = i;
        if (k < 0)
            return fail(x, "unknown channel '%s'", x->tok);
        if (seen >> k & 1)
            return fail(x, "channel %s given twice", names[k]);
        seen |= 1u << k;
        b->j[me].ch[c] = k;
    }
    b->nchan += (int)n;
    for (;;) {
        if (next(x) != 0)
            return fail(x, "the file ends inside joint '%s'", b->j[me].name);
        if (strcmp(x->tok, "}") == 0)
            return 0;
        if (strcmp(x->tok, "JOINT") == 0) {
            if (next(x) != 0)
                return fail(x, "a JOINT needs a name");
            int c = add_joint(b, x, x->tok, me);
            if (c < 0 || body(b, x, c, depth + 1) < 0)
                return -1;
        } else if (strcmp(x->tok, "End") == 0) {
            if (expect(x, "Site") < 0)
                return -1;
            char nm[160];
            snprintf(nm, sizeof nm, "%s_end", b->j[me].name);
            int c = add_joint(b, x, nm, me);
            if (c < 0 || expect(x, "{") < 0 || offset(x, b->j[c].offset) < 0 || expect(x, "}") < 0)
                return -1;
        } else
            return fail(x, "'JOINT', 'End Site' or '}' expected, not '%s'", x->tok);
    }
}

sodnf_bvh_t *sodnf_bvh_parse(const char *text, size_t len, char *err, size_t errlen)
{
    lex_t x = {text, text + len, 1, "", err, errlen, 0};
    if (len >= 3 && (unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB &&
        (unsigned char)text[2] == 0xBF)
        x.s += 3;
    sodnf_bvh_t *b = calloc(1, sizeof *b);
    if (!b || !(b->j = malloc(sizeof(joint_t) * SODNF_BVH_MAX_JOINTS))) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    if (expect(&x, "HIERARCHY") < 0 || expect(&x, "ROOT") < 0)
        goto fail;
    if (next(&x) != 0) {
        fail(&x, "ROOT needs a name");
        goto fail;
    }
    int root = add_joint(b, &x, x.tok, -1);
    if (root < 0 || body(b, &x, root, 0) < 0)
        goto fail;
    if (next(&x) == 0 && strcmp(x.tok, "ROOT") == 0) {
        fail(&x, "a second ROOT: one skeleton per file");
        goto fail;
    }
    if (strcmp(x.tok, "MOTION") != 0) {
        fail(&x, "'MOTION' expected");
        goto fail;
    }
    double nf = 0, dt = 0;
    if (expect(&x, "Frames:") < 0 || number(&x, &nf, "the frame count") < 0)
        goto fail;
    if (nf != floor(nf) || nf < 1 || nf > SODNF_BVH_MAX_FRAMES) {
        fail(&x, "Frames: %g, not 1..%d", nf, SODNF_BVH_MAX_FRAMES);
        goto fail;
    }
    if (expect(&x, "Frame") < 0 || expect(&x, "Time:") < 0 || number(&x, &dt, "the frame time") < 0)
        goto fail;
    if (!(dt > 0 && dt <= 10)) {
        fail(&x, "Frame Time: %g s, not in (0, 10]", dt);
        goto fail;
    }
    if (nf * b->nchan > MAX_VALUES) {
        fail(&x, "%g frames of %d channels: more than %.0f values", nf, b->nchan, MAX_VALUES);
        goto fail;
    }
    /* every value takes two characters at least ("0 "): a count far
     * beyond what the text can hold is refused before anything is
     * allocated for it (a near miss gets the frame-by-frame message) */
    if (nf * b->nchan > (double)(x.end - x.s) / 2 + 4096) {
        fail(&x, "Frames: %g of %d channels, but the rest of the file holds at most %.0f values", nf, b->nchan,
             (double)(x.end - x.s) / 2 + 1);
        goto fail;
    }
    b->declared = (int)nf;
    b->dt = dt;
    size_t cap = (size_t)b->declared;
    b->v = malloc(sizeof(double) * (cap * (size_t)b->nchan + 1));
    if (!b->v) {
        snprintf(err, errlen, "out of memory for %d frames", b->declared);
        goto fail;
    }
    /* Frames are lines. Exporters that write one line more than their
     * Frames count are common (assimp's CMU-derived test files, among
     * others), and other readers take every line: whole extra frames are
     * read too (sodnf_bvh_declared_frames tells), while a file that ends
     * before its count, or in the middle of a frame, is refused. */
    int last = x.line, f = 0;
    for (;; f++) {
        int line0 = x.line;
        for (int c = 0; c < b->nchan; c++) {
            if (next(&x) != 0) {
                if (x.failed)
                    goto fail;
                if (c == 0 && f >= b->declared)
                    goto done;
                if (c == 0)
                    fail(&x, "the file ends after %d of its %d frames", f, b->declared);
                else if (f < b->declared)
                    fail(&x, "frame %d of %d has %d of its %d values (the file ends)", f + 1, b->declared, c,
                         b->nchan);
                else
                    fail(&x, "frame %d (past the header's %d) has %d of its %d values (the file ends)", f + 1,
                         b->declared, c, b->nchan);
                goto fail;
            }
            if (x.line != line0 && c > 0) {
                fail(&x, "frame %d has %d values, the hierarchy has %d channels", f + 1, c, b->nchan);
                goto fail;
            }
            if (c == 0 && x.line == last) {
                fail(&x, "frame %d has more than the hierarchy's %d channels", f, b->nchan);
                goto fail;
            }
            if (c == 0 && (size_t)f == cap) {
                /* past the count: grow, bounded like the count itself */
                size_t limit = (size_t)(MAX_VALUES / b->nchan), ncap = cap + cap / 2 + 16;
                if (limit > SODNF_BVH_MAX_FRAMES)
                    limit = SODNF_BVH_MAX_FRAMES;
                if (ncap > limit)
                    ncap = limit;
                if (ncap <= cap) {
                    fail(&x, "more than %zu frames of %d channels (Frames says %d)", cap, b->nchan, b->declared);
                    goto fail;
                }
                double *nv = realloc(b->v, sizeof(double) * (ncap * (size_t)b->nchan + 1));
                if (!nv) {
                    snprintf(err, errlen, "out of memory for %zu frames", ncap);
                    goto fail;
                }
                b->v = nv;
                cap = ncap;
            }
            line0 = last = x.line;
            char *e;
            double v = strtod(x.tok, &e);
            if (e == x.tok || *e || !isfinite(v)) {
                fail(&x, "frame %d: '%s' is not a finite number", f + 1, x.tok);
                goto fail;
            }
            b->v[(size_t)f * b->nchan + c] = v;
        }
    }
done:
    b->nframes = f;
    return b;
fail:
    sodnf_bvh_destroy(b);
    return NULL;
}

void sodnf_bvh_destroy(sodnf_bvh_t *b)
{
    if (!b)
        return;
    free(b->j);
    free(b->v);
    free(b);
}

int sodnf_bvh_num_joints(const sodnf_bvh_t *b) { return b->nj; }
const char *sodnf_bvh_joint_name(const sodnf_bvh_t *b, int j) { return j >= 0 && j < b->nj ? b->j[j].name : NULL; }
int sodnf_bvh_parent(const sodnf_bvh_t *b, int j) { return j >= 0 && j < b->nj ? b->j[j].parent : -1; }
int sodnf_bvh_num_frames(const sodnf_bvh_t *b) { return b->nframes; }
int sodnf_bvh_declared_frames(const sodnf_bvh_t *b) { return b->declared; }
double sodnf_bvh_frame_time(const sodnf_bvh_t *b) { return b->dt; }

static const char *bare(const char *s)
{
    const char *p = s;
    for (const char *q = s; *q; q++)
        if (*q == ':' || *q == '|')
            p = q + 1;
    return p;
}

int sodnf_bvh_find(const sodnf_bvh_t *b, const char *name)
{
    for (int k = 0; k < b->nj; k++)
        if (strcmp(b->j[k].name, name) == 0)
            return k;
    for (int k = 0; k < b->nj; k++)
        if (strcasecmp(bare(b->j[k].name), bare(name)) == 0)
            return k;
    return -1;
}

/* ---- forward kinematics ---- */

typedef struct {
    double R[3][3], t[3];
} xf_t;

static void xf_mul_rot(xf_t *g, int axis, double deg)
{
    double a = deg * (3.14159265358979323846 / 180), c = cos(a), s = sin(a), M[3][3] = {{0}};
    M[axis][axis] = 1;
    int i = (axis + 1) % 3, k = (axis + 2) % 3;
    M[i][i] = c;
    M[i][k] = -s;
    M[k][i] = s;
    M[k][k] = c;
    double T[3][3];
    for (int r = 0; r < 3; r++)
        for (int q = 0; q < 3; q++)
            T[r][q] = g->R[r][0] * M[0][q] + g->R[r][1] * M[1][q] + g->R[r][2] * M[2][q];
    memcpy(g->R, T, sizeof T);
}

static void xf_mul_trans(xf_t *g, const double v[3])
{
    for (int r = 0; r < 3; r++)
        g->t[r] += g->R[r][0] * v[0] + g->R[r][1] * v[1] + g->R[r][2] * v[2];
}

void sodnf_bvh_positions(const sodnf_bvh_t *b, int frame, double (*pos)[3])
{
    /* joints come parent first, so one pass; the transforms live on the
     * stack of ancestors: a joint's parent always has a smaller index */
    xf_t g[SODNF_BVH_MAX_JOINTS];
    const double *v = b->v + (size_t)frame * b->nchan;
    for (int k = 0; k < b->nj; k++) {
        const joint_t *j = &b->j[k];
        if (j->parent < 0) {
            memset(&g[k], 0, sizeof g[k]);
            g[k].R[0][0] = g[k].R[1][1] = g[k].R[2][2] = 1;
        } else
            g[k] = g[j->parent];
        xf_mul_trans(&g[k], j->offset);
        for (int c = 0; c < j->nch; c++) {
            double x = v[j->first + c];
            if (j->ch[c] < 3) {
                double d[3] = {0, 0, 0};
                d[j->ch[c]] = x;
                xf_mul_trans(&g[k], d);
            } else
                xf_mul_rot(&g[k], j->ch[c] - 3, x);
        }
        memcpy(pos[k], g[k].t, sizeof g[k].t);
    }
}

/* ---- names onto Kinect v2 ---- */

/* Kinect v2 index, then BVH names tried in order ('|'-separated). The
 * right arm's names are the left's with Left -> Right (and CMU's LThumb
 * -> RThumb). SpineShoulder is the base of the neck in every naming. */
typedef struct {
    int k;
    const char *names;
} entry_t;

static const entry_t cmu[] = {
    {0, "Hips"}, {1, "Spine"}, {20, "Neck"}, {2, "Neck1"}, {3, "Head"},
    {4, "LeftArm"}, {5, "LeftForeArm"}, {6, "LeftHand"}, {7, "LeftFingerBase"},
    {21, "LeftHandIndex1_end|LeftHandIndex1"}, {22, "LThumb_end|LThumb"},
    {12, "LeftUpLeg"}, {13, "LeftLeg"}, {14, "LeftFoot"}, {15, "LeftToeBase"},
    {8, "RightArm"}, {9, "RightForeArm"}, {10, "RightHand"}, {11, "RightFingerBase"},
    {23, "RightHandIndex1_end|RightHandIndex1"}, {24, "RThumb_end|RThumb"},
    {16, "RightUpLeg"}, {17, "RightLeg"}, {18, "RightFoot"}, {19, "RightToeBase"}, {-1, NULL}};

static const entry_t mixamo[] = {
    {0, "Hips"}, {1, "Spine1"}, {20, "Neck"}, {3, "Head"},
    {4, "LeftArm"}, {5, "LeftForeArm"}, {6, "LeftHand"}, {7, "LeftHandMiddle1"},
    {21, "LeftHandMiddle4|LeftHandMiddle3_end|LeftHandMiddle3"},
    {22, "LeftHandThumb4|LeftHandThumb3_end|LeftHandThumb3"},
    {12, "LeftUpLeg"}, {13, "LeftLeg"}, {14, "LeftFoot"}, {15, "LeftToeBase"},
    {8, "RightArm"}, {9, "RightForeArm"}, {10, "RightHand"}, {11, "RightHandMiddle1"},
    {23, "RightHandMiddle4|RightHandMiddle3_end|RightHandMiddle3"},
    {24, "RightHandThumb4|RightHandThumb3_end|RightHandThumb3"},
    {16, "RightUpLeg"}, {17, "RightLeg"}, {18, "RightFoot"}, {19, "RightToeBase"}, {-1, NULL}};

static const entry_t humanoid[] = {
    {0, "Hips"}, {1, "Chest|Spine"}, {20, "Neck|UpperChest"}, {3, "Head"},
    {4, "LeftUpperArm"}, {5, "LeftLowerArm"}, {6, "LeftHand"}, {7, "LeftMiddleProximal"},
    {21, "LeftMiddleDistal_end|LeftMiddleDistal"}, {22, "LeftThumbDistal_end|LeftThumbDistal"},
    {12, "LeftUpperLeg"}, {13, "LeftLowerLeg"}, {14, "LeftFoot"}, {15, "LeftToes|LeftToeBase"},
    {8, "RightUpperArm"}, {9, "RightLowerArm"}, {10, "RightHand"}, {11, "RightMiddleProximal"},
    {23, "RightMiddleDistal_end|RightMiddleDistal"}, {24, "RightThumbDistal_end|RightThumbDistal"},
    {16, "RightUpperLeg"}, {17, "RightLowerLeg"}, {18, "RightFoot"}, {19, "RightToes|RightToeBase"},
    {-1, NULL}};

/* Biovision's own example files and the exporters that follow them
 * (Motion Analysis, Poser-era tools): LeftCollar is the clavicle,
 * LeftShoulder (or LeftUpArm) the shoulder joint, the hand an End Site. */
static const entry_t collar[] = {
    {0, "Hips"}, {1, "Chest|Ab"}, {20, "Neck"}, {3, "Head"},
    {4, "LeftShoulder|LeftUpArm"}, {5, "LeftElbow|LeftLowArm"}, {6, "LeftWrist|LeftHand"},
    {7, "LeftWrist_end|LeftHand_end"},
    {12, "LeftHip|LeftUpLeg"}, {13, "LeftKnee|LeftLowLeg"}, {14, "LeftAnkle|LeftFoot"}, {15, "LeftToes|LeftFoot_end"},
    {8, "RightShoulder|RightUpArm"}, {9, "RightElbow|RightLowArm"}, {10, "RightWrist|RightHand"},
    {11, "RightWrist_end|RightHand_end"},
    {16, "RightHip|RightUpLeg"}, {17, "RightKnee|RightLowLeg"}, {18, "RightAnkle|RightFoot"},
    {19, "RightToes|RightFoot_end"}, {-1, NULL}};

/* Namings share most names (Hips, LeftArm, ...); a tell is a joint only
 * that naming has, and decides between namings that map as many joints. */
static const struct {
    const char *name;
    const entry_t *e;
    const char *tells;
} namings[] = {{"cmu", cmu, "LowerBack|LHipJoint|LeftFingerBase|LThumb"},
               {"mixamo", mixamo, "Spine2|LeftHandMiddle1|LeftHandThumb1|RightHandMiddle1"},
               {"humanoid", humanoid, "UpperChest|LeftUpperArm|RightUpperArm"},
               {"collar", collar, "LeftCollar|RightCollar|LeftUpArm|LeftLowArm|LeftElbow|LeftWrist|Ab"}};

static int tells(const sodnf_bvh_t *b, int naming)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", namings[naming].tells);
    for (char *t = strtok(buf, "|"); t; t = strtok(NULL, "|"))
        if (sodnf_bvh_find(b, t) >= 0)
            return 1;
    /* Mixamo's exporter puts its namespace on every joint */
    if (!strcmp(namings[naming].name, "mixamo"))
        for (int k = 0; k < b->nj; k++)
            if (!strncasecmp(b->j[k].name, "mixamorig", 9))
                return 1;
    return 0;
}

int sodnf_bvh_map_missing(const sodnf_bvh_map_t *m, int arm, char *out, size_t outlen)
{
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    int need[SODNF_JOINTS_REQUIRED_MAX], n = 0;
    int nn = sodnf_joints_required(v2, arm, need);
    if (outlen)
        out[0] = 0;
    for (int i = 0; i < nn; i++)
        if (m->joint[need[i]] < 0) {
            size_t l = strlen(out);
            snprintf(out + l, outlen - l, "%s%s", n ? ", " : "", v2->names[need[i]]);
            n++;
        }
    return n;
}

static void apply(const sodnf_bvh_t *b, const entry_t *e, sodnf_bvh_map_t *m)
{
    for (int k = 0; k < SODNF_JOINTS_MAX; k++)
        m->joint[k] = -1;
    for (; e->names; e++) {
        char buf[256];
        snprintf(buf, sizeof buf, "%s", e->names);
        for (char *t = strtok(buf, "|"); t; t = strtok(NULL, "|")) {
            int j = sodnf_bvh_find(b, t);
            if (j >= 0) {
                m->joint[e->k] = j;
                break;
            }
        }
    }
}

int sodnf_bvh_map_builtin(const sodnf_bvh_t *b, int arm, sodnf_bvh_map_t *m, char *err, size_t errlen)
{
    int best = -1, best_n = -1;
    size_t l = 0;
    if (errlen)
        err[0] = 0;
    for (int i = 0; i < (int)(sizeof namings / sizeof namings[0]); i++) {
        sodnf_bvh_map_t t;
        snprintf(t.name, sizeof t.name, "%s", namings[i].name);
        apply(b, namings[i].e, &t);
        char miss[256];
        if (sodnf_bvh_map_missing(&t, arm, miss, sizeof miss) > 0) {
            if (l < errlen) {
                snprintf(err + l, errlen - l, "%s%s naming: no joint for %s", l ? "; " : "", t.name, miss);
                l = strlen(err);
            }
            continue;
        }
        int n = 0;
        for (int k = 0; k < SODNF_JOINTS_MAX; k++)
            n += 2 * (t.joint[k] >= 0);
        n += tells(b, i);
        if (n > best_n) {
            best_n = n;
            best = i;
            *m = t;
        }
    }
    return best >= 0 ? 0 : -1;
}

int sodnf_bvh_map_parse(const sodnf_bvh_t *b, const char *text, sodnf_bvh_map_t *m, char *err,
                        size_t errlen)
{
    const sodnf_joint_set_t *v2 = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    snprintf(m->name, sizeof m->name, "file");
    for (int k = 0; k < SODNF_JOINTS_MAX; k++)
        m->joint[k] = -1;
    int line = 0;
    for (const char *p = text; *p;) {
        const char *e = strchr(p, '\n');
        size_t n = e ? (size_t)(e - p) : strlen(p);
        line++;
        char buf[512];
        if (n >= sizeof buf) {
            snprintf(err, errlen, "line %d: longer than %zu characters", line, sizeof buf - 1);
            return -1;
        }
        memcpy(buf, p, n);
        buf[n] = 0;
        p += n + (e ? 1 : 0);
        char *hash = strchr(buf, '#');
        if (hash)
            *hash = 0;
        char a[256], k[256], extra[2];
        int got = sscanf(buf, "%255s %255s %1s", a, k, extra);
        if (got <= 0)
            continue;
        if (got != 2) {
            snprintf(err, errlen, "line %d: want 'BVH_NAME KINECT_V2_NAME'", line);
            return -1;
        }
        int j = sodnf_bvh_find(b, a), kk = sodnf_joints_find(v2, k);
        if (j < 0) {
            snprintf(err, errlen, "line %d: the BVH file has no joint '%s'", line, a);
            return -1;
        }
        if (kk < 0) {
            snprintf(err, errlen, "line %d: '%s' is not a Kinect v2 joint name (see sodnf-import --help)", line, k);
            return -1;
        }
        if (m->joint[kk] >= 0) {
            snprintf(err, errlen, "line %d: %s is mapped twice", line, k);
            return -1;
        }
        m->joint[kk] = j;
    }
    return 0;
}

void sodnf_bvh_frame(const sodnf_bvh_t *b, const sodnf_bvh_map_t *m, int frame, double scale,
                     double (*pos)[3], sodnf_joints_frame_t *out)
{
    sodnf_bvh_positions(b, frame, pos);
    memset(out, 0, sizeof *out);
    out->utime = (int64_t)llround(frame * b->dt * 1e6);
    out->body_id = 1;
    out->joint_set = SODNF_JOINT_SET_KINECT_V2;
    out->num_joints = 25;
    for (int k = 0; k < 25; k++) {
        int j = m->joint[k];
        if (j < 0)
            continue;
        for (int a = 0; a < 3; a++)
            out->position[k][a] = (float)(pos[j][a] * scale);
        out->state[k] = SODNF_JOINT_TRACKED;
    }
}
