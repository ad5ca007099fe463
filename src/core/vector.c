/*
 * From a demonstration to the engine's input vector (docs/model.md §4):
 * resampling, the statistics, scaling and centring.
 */
#include "sodnf/vector.h"
#include "sodnf/outfile.h"

#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sodnf_vector {
    sodnf_vector_params_t p;
    /* used[a]: the frame slot (arm slot x 7 + angle) of the vector's a-th block */
    int n_used, used[SODNF_ARM_FRAME_ANGLES], n_obs;
    int frozen;
    int64_t count;                 /* vectors seen */
    /* two arms: vectors in which arm s was seen (an arm seen in no frame
     * of a demonstration has a NaN block: no information, left out of the
     * statistics); one arm: arm_count[0] is count */
    int64_t arm_count[SODNF_ARM_MAX_ARMS];
    double *mean;                  /* n_obs: running mean of raw vectors */
    int64_t acount[SODNF_ARM_FRAME_ANGLES]; /* pooled per used angle (Welford) */
    double amean[SODNF_ARM_FRAME_ANGLES], am2[SODNF_ARM_FRAME_ANGLES];
    double fstd[SODNF_ARM_FRAME_ANGLES];   /* frozen std */
    double *raw;                   /* n_obs scratch */
};

#define K(name, type, lo, hi, unit, doc) {#name, type, offsetof(sodnf_vector_params_t, name), lo, hi, unit, doc, NULL}
static const sodnf_config_key_t keys[] = {
    K(M, SODNF_CONFIG_INT, 2, 10000, "samples", "samples per angle over normalised time (see path_share)"),
    K(mask, SODNF_CONFIG_INT, 1, 127, "bits", "angles used: bit k = alpha beta gamma eps rho phi psi (11 = alpha beta eps)"),
    K(min_std, SODNF_CONFIG_DOUBLE, 1e-12, 10, "rad", "floor of the per-angle standard deviation"),
    K(centre, SODNF_CONFIG_BOOL, 0, 1, "", "subtract the running mean of the vectors (docs/model.md)"),
    K(scale, SODNF_CONFIG_BOOL, 0, 1, "", "divide each angle by its standard deviation (docs/model.md)"),
    K(path_share, SODNF_CONFIG_DOUBLE, 0, 1, "",
      "where the samples lie: (1 - share) x normalised time + share x normalised distance travelled in angle space"),
    K(path_floor, SODNF_CONFIG_DOUBLE, 0, 10, "rad",
      "of each frame-to-frame step in angle space, this much is jitter, not path"),
    {"arm_scale", SODNF_CONFIG_ENUM, offsetof(sodnf_vector_params_t, arm_scale), 0, 1, "",
     "side both: each arm's angle by its own spread, or by the angle's spread shared by both arms "
     "(an arm that moves less weighs less)",
     "own|shared"},
    K(arm_activity, SODNF_CONFIG_DOUBLE, 0, 4, "",
      "side both: each arm's block times (its path / the busier arm's path)^this, in this demonstration "
      "(0: off; a resting arm's noise and posture weigh less)"),
};
#undef K

static const char *reject_names[SODNF_VECTOR_REJECT_COUNT] = {"ok", "frames", "unobserved"};
const char *sodnf_vector_reject_name(int r)
{
    return r >= 0 && r < SODNF_VECTOR_REJECT_COUNT ? reject_names[r] : "unknown";
}

const sodnf_config_key_t *sodnf_vector_params_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}

void sodnf_vector_params_default(sodnf_vector_params_t *p)
{
    /* two arms at 25 samples group as well as at 50 (the trajectories are
     * smooth) and cost what one arm at 50 did (docs/results.md) */
    p->M = 25;
    /* upper-arm roll is the noisiest arm angle and the Kinect v1 wrist
     * mostly noise: alpha, beta and eps group best (docs/results.md) */
    p->mask = (1 << SODNF_ARM_ALPHA) | (1 << SODNF_ARM_BETA) | (1 << SODNF_ARM_EPS);
    p->min_std = 1e-3;
    p->centre = 1;
    p->scale = 1;
    p->path_share = 0.75;
    p->path_floor = 0.02;
    p->arms = 1;
    p->arm_scale = SODNF_VECTOR_ARM_SHARED;
    p->arm_activity = 0; /* measured: no gain (docs/results.md) */
}

int sodnf_vector_params_validate(const sodnf_vector_params_t *p, char *err, size_t errlen)
{
    if (p->arms != 1 && p->arms != SODNF_ARM_MAX_ARMS) {
        snprintf(err, errlen, "arms: %d, not 1 or %d", p->arms, SODNF_ARM_MAX_ARMS);
        return -1;
    }
    return sodnf_config_check_ranges(keys, sizeof keys / sizeof keys[0], p, err, errlen);
}

int sodnf_vector_n_obs(const sodnf_vector_t *v) { return v->n_obs; }
int sodnf_vector_m(const sodnf_vector_t *v) { return v->p.M; }
int64_t sodnf_vector_count(const sodnf_vector_t *v) { return v->count; }
const double *sodnf_vector_mean(const sodnf_vector_t *v) { return v->mean; }
int sodnf_vector_frozen(const sodnf_vector_t *v) { return v->frozen; }

void sodnf_vector_destroy(sodnf_vector_t *v)
{
    if (!v)
        return;
    free(v->mean);
    free(v->raw);
    free(v);
}

sodnf_vector_t *sodnf_vector_create(const sodnf_vector_params_t *p, char *err, size_t errlen)
{
    if (sodnf_vector_params_validate(p, err, errlen) < 0)
        return NULL;
    sodnf_vector_t *v = calloc(1, sizeof *v);
    if (!v)
        goto fail;
    v->p = *p;
    for (int arm = 0; arm < p->arms; arm++)
        for (int k = 0; k < SODNF_ARM_NUM_ANGLES; k++)
            if (p->mask >> k & 1)
                v->used[v->n_used++] = arm * SODNF_ARM_NUM_ANGLES + k;
    v->n_obs = v->n_used * p->M;
    v->mean = calloc((size_t)v->n_obs, sizeof(double));
    v->raw = calloc((size_t)v->n_obs, sizeof(double));
    if (!v->mean || !v->raw)
        goto fail;
    return v;
fail:
    snprintf(err, errlen, "out of memory");
    sodnf_vector_destroy(v);
    return NULL;
}

/* Where frame i lies on [0, 1]: its normalised clock time, mixed
 * (path_share) with the normalised distance the used angles have
 * travelled up to it. Each angle's walk visits frames in increasing
 * order, so the cumulative path is kept as a cursor and nothing is stored
 * per frame (no allocation per demonstration). */
typedef struct {
    const sodnf_vector_t *v;
    const sodnf_segment_demo_t *d;
    double t0, span; /* clock */
    double total;    /* path; 0: clock alone is used */
    int at;          /* the cursor's frame */
    double path;     /* the path up to it */
} where_t;

static double step_length(const sodnf_vector_t *v, const sodnf_segment_demo_t *d, int i)
{
    double q = 0;
    for (int a = 0; a < v->n_used; a++) {
        int k = v->used[a];
        unsigned bit = 1u << k;
        if ((d->valid[i] & bit) && (d->valid[i - 1] & bit)) {
            double dd = d->theta[i * SODNF_ARM_FRAME_ANGLES + k] - d->theta[(i - 1) * SODNF_ARM_FRAME_ANGLES + k];
            q += dd * dd;
        }
    }
    /* tracker jitter adds path where the arm is still: a step shorter
     * than the floor counts as none, a longer one less the floor */
    q = sqrt(q) - v->p.path_floor;
    return q > 0 ? q : 0;
}

static void where_begin(where_t *w, const sodnf_vector_t *v, const sodnf_segment_demo_t *d)
{
    w->v = v;
    w->d = d;
    w->t0 = (double)d->utime[0];
    w->span = (double)(d->utime[d->n - 1] - d->utime[0]);
    w->total = 0;
    if (v->p.path_share > 0) {
        for (int i = 1; i < d->n; i++)
            w->total += step_length(v, d, i);
        if (!(w->total >= 1e-6))
            w->total = 0; /* it does not move: clock time */
    }
    w->at = 0;
    w->path = 0;
}

static void where_rewind(where_t *w)
{
    w->at = 0;
    w->path = 0;
}

static double where_at(where_t *w, int i)
{
    double t = ((double)w->d->utime[i] - w->t0) / w->span;
    if (w->total <= 0)
        return t;
    if (i < w->at)
        where_rewind(w); /* not how the walk calls it; correct all the same */
    while (w->at < i) {
        w->at++;
        w->path += step_length(w->v, w->d, w->at);
    }
    double c = w->v->p.path_share;
    return i == w->d->n - 1 ? 1.0 : (1 - c) * t + c * (w->path / w->total);
}

int sodnf_vector_resample(const sodnf_vector_t *v, const sodnf_segment_demo_t *d, double *raw)
{
    if (d->n < 2)
        return SODNF_VECTOR_REJECT_FRAMES;
    for (int i = 1; i < d->n; i++)
        if (d->utime[i] <= d->utime[i - 1])
            return SODNF_VECTOR_REJECT_FRAMES;
    int M = v->p.M, per_arm = v->n_used / v->p.arms;
    /* which used angles were seen at all: an arm none of whose angles was
     * (a person in profile hides one arm) leaves a NaN block, if the other
     * arm was seen whole; any other gap is a vector that cannot be made */
    unsigned seen = 0;
    for (int i = 0; i < d->n; i++)
        seen |= d->valid[i];
    int missing = -1;
    for (int arm = 0; arm < v->p.arms; arm++) {
        int n_seen = 0;
        for (int a = arm * per_arm; a < (arm + 1) * per_arm; a++)
            n_seen += (int)(seen >> v->used[a] & 1);
        if (n_seen == per_arm)
            continue;
        if (n_seen > 0 || v->p.arms < 2 || missing >= 0)
            return SODNF_VECTOR_REJECT_UNOBSERVED;
        missing = arm;
    }
    where_t w;
    where_begin(&w, v, d);
    for (int a = 0; a < v->n_used; a++) {
        int k = v->used[a];
        unsigned bit = 1u << k;
        if (a / per_arm == missing) {
            for (int m = 0; m < M; m++)
                raw[a * M + m] = NAN;
            continue;
        }
        int first = -1;
        for (int i = 0; i < d->n && first < 0; i++)
            if (d->valid[i] & bit)
                first = i;
        /* the arm module unwraps across demonstrations: put this one's
         * first value in (-pi, pi] and shift the whole trajectory with it,
         * so the same movement always gives the same numbers */
        double shift = 2 * 3.14159265358979323846 *
                       floor(d->theta[first * SODNF_ARM_FRAME_ANGLES + k] / (2 * 3.14159265358979323846) + 0.5);
        /* walk the valid frames once: lo is the last valid frame at or
         * before the sample position, hi the next valid one after it; a
         * still stretch of the path puts several frames at one position:
         * lo moves to the last of them */
        where_rewind(&w);
        int lo = first;
        double tl = where_at(&w, lo);
        for (int m = 0; m < M; m++) {
            double s = (double)m / (M - 1);
            int hi;
            double th = 0;
            for (;;) {
                hi = lo + 1;
                while (hi < d->n && !(d->valid[hi] & bit))
                    hi++;
                if (hi >= d->n)
                    break;
                th = where_at(&w, hi);
                if (th > s)
                    break;
                lo = hi;
                tl = th;
            }
            double yl = d->theta[lo * SODNF_ARM_FRAME_ANGLES + k];
            double y = yl;
            if (s > tl && hi < d->n && th > tl) {
                double yh = d->theta[hi * SODNF_ARM_FRAME_ANGLES + k];
                y = yl + (yh - yl) * (s - tl) / (th - tl);
            }
            raw[a * M + m] = y - shift;
        }
    }
    return SODNF_VECTOR_OK;
}

double sodnf_vector_std(const sodnf_vector_t *v, int a)
{
    double s;
    int per_arm = v->n_used / v->p.arms;
    if (v->frozen)
        s = v->fstd[a];
    else if (v->p.arms > 1 && v->p.arm_scale == SODNF_VECTOR_ARM_SHARED) {
        /* the two arms' spreads of this angle pooled, each around its own
         * arm's mean: a hanging arm and a reaching one differ in where
         * they are, which is no spread of either */
        int b = a < per_arm ? a + per_arm : a - per_arm;
        double n = (double)v->acount[a] + (double)v->acount[b];
        if (n < 2)
            return 1.0;
        s = sqrt((v->am2[a] + v->am2[b]) / n);
    } else if (v->acount[a] < 2)
        return 1.0;
    else
        s = sqrt(v->am2[a] / v->acount[a]);
    return s > v->p.min_std ? s : v->p.min_std;
}

int sodnf_vector_raw_valid(const sodnf_vector_t *v, const double *raw)
{
    int M = v->p.M, per_arm = v->n_used / v->p.arms, missing = 0;
    for (int arm = 0; arm < v->p.arms; arm++) {
        const double *b = raw + (size_t)arm * per_arm * M;
        int nan = 0, bad = 0;
        for (int i = 0; i < per_arm * M; i++) {
            nan += isnan(b[i]) != 0;
            bad += !isfinite(b[i]);
        }
        if (v->p.arms > 1 && nan == per_arm * M)
            missing++;
        else if (bad)
            return 0;
    }
    return missing < v->p.arms;
}

void sodnf_vector_observe(sodnf_vector_t *v, const double *raw)
{
    if (v->frozen)
        return;
    v->count++;
    int M = v->p.M, per_arm = v->n_used / v->p.arms;
    for (int arm = 0; arm < v->p.arms; arm++) {
        size_t lo = (size_t)arm * per_arm * M, hi = lo + (size_t)per_arm * M;
        if (isnan(raw[lo]))
            continue;
        v->arm_count[arm]++;
        for (size_t i = lo; i < hi; i++)
            v->mean[i] += (raw[i] - v->mean[i]) / (double)v->arm_count[arm];
    }
    for (int a = 0; a < v->n_used; a++)
        for (int m = 0; m < M && !isnan(raw[a * M]); m++) {
            double x = raw[a * M + m];
            v->acount[a]++;
            double delta = x - v->amean[a];
            v->amean[a] += delta / (double)v->acount[a];
            v->am2[a] += delta * (x - v->amean[a]);
        }
}

void sodnf_vector_arm_weights(const sodnf_vector_t *v, const double *raw, double w[SODNF_ARM_MAX_ARMS])
{
    int M = v->p.M, per_arm = v->n_used / v->p.arms;
    double path[SODNF_ARM_MAX_ARMS] = {0}, most = 0;
    for (int arm = 0; arm < SODNF_ARM_MAX_ARMS; arm++)
        w[arm] = 1;
    if (v->p.arms < 2 || v->p.arm_activity <= 0)
        return;
    for (int arm = 0; arm < v->p.arms; arm++) {
        for (int m = 1; m < M; m++) {
            double q = 0;
            for (int a = arm * per_arm; a < (arm + 1) * per_arm; a++) {
                double d = raw[a * M + m] - raw[a * M + m - 1];
                q += d * d;
            }
            path[arm] += isnan(q) ? 0 : sqrt(q); /* an arm not seen: no path */
        }
        if (path[arm] > most)
            most = path[arm];
    }
    if (!(most > 1e-9)) /* neither arm moves: no arm is the resting one */
        return;
    for (int arm = 0; arm < v->p.arms; arm++)
        w[arm] = pow(path[arm] / most, v->p.arm_activity);
}

void sodnf_vector_apply(const sodnf_vector_t *v, const double *raw, float *out)
{
    int M = v->p.M, per_arm = v->n_used / v->p.arms;
    double w[SODNF_ARM_MAX_ARMS];
    sodnf_vector_arm_weights(v, raw, w);
    for (int a = 0; a < v->n_used; a++) {
        double inv = (v->p.scale ? 1.0 / sodnf_vector_std(v, a) : 1.0) * w[a / per_arm];
        for (int m = 0; m < M; m++) {
            int i = a * M + m;
            double x = raw[i] - (v->p.centre ? v->mean[i] : 0.0);
            out[i] = isnan(raw[i]) ? 0.0f : (float)(x * inv); /* an arm not seen says nothing */
        }
    }
}

void sodnf_vector_apply_prefix(const sodnf_vector_t *v, const double *raw, double share, float *out)
{
    int M = v->p.M, per_arm = v->n_used / v->p.arms;
    double w[SODNF_ARM_MAX_ARMS];
    sodnf_vector_arm_weights(v, raw, w);
    for (int a = 0; a < v->n_used; a++) {
        double inv = (v->p.scale ? 1.0 / sodnf_vector_std(v, a) : 1.0) * w[a / per_arm];
        const double *mean = v->mean + (size_t)a * (size_t)M;
        for (int m = 0; m < M; m++) {
            int i = a * M + m;
            double pos = m * share, c = 0;
            if (v->p.centre) {
                int k = (int)pos;
                double t = pos - k;
                c = k + 1 < M ? mean[k] * (1 - t) + mean[k + 1] * t : mean[M - 1];
            }
            out[i] = isnan(raw[i]) ? 0.0f : (float)((raw[i] - c) * inv);
        }
    }
}

int sodnf_vector_build(sodnf_vector_t *v, const sodnf_segment_demo_t *d, float *out)
{
    int r = sodnf_vector_resample(v, d, v->raw);
    if (r != SODNF_VECTOR_OK)
        return r;
    sodnf_vector_observe(v, v->raw);
    sodnf_vector_apply(v, v->raw, out);
    return SODNF_VECTOR_OK;
}

/* ---- statistics files ---- */

int sodnf_vector_save_stats(const sodnf_vector_t *v, const char *path, const char *source, char *err,
                      size_t errlen)
{
    sodnf_outfile_t of;
    const char *in[] = {source};
    FILE *f = sodnf_outfile_open(&of, path, in, 1, err, errlen);
    if (!f)
        return -1;
    fprintf(f, "# sodnf vector statistics: per-angle std (rad) and the mean vector (rad)\n");
    fprintf(f, "# source: %s\n", source ? source : "");
    fprintf(f, "sodnf_vector_stats 1\nM %d\nmask %d\n", v->p.M, v->p.mask);
    if (v->p.arms != 1) /* one arm's files read as they always did */
        fprintf(f, "arms %d\n", v->p.arms);
    fprintf(f, "path %.17g %.17g\ncount %" PRId64 "\nstd", v->p.path_share, v->p.path_floor, v->count);
    for (int a = 0; a < v->n_used; a++)
        fprintf(f, " %.17g", sodnf_vector_std(v, a));
    fprintf(f, "\nmean");
    for (int i = 0; i < v->n_obs; i++)
        fprintf(f, " %.17g", v->mean[i]);
    fprintf(f, "\nend\n");
    return sodnf_outfile_commit(&of, err, errlen);
}

static int expect_word(FILE *f, const char *w)
{
    char buf[64];
    return fscanf(f, "%63s", buf) == 1 && strcmp(buf, w) == 0;
}

int sodnf_vector_load_stats(sodnf_vector_t *v, const char *path, char *err, size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    int c;
    while ((c = fgetc(f)) == '#') /* comment lines */
        while ((c = fgetc(f)) != EOF && c != '\n')
            ;
    if (c != EOF)
        ungetc(c, f);
    int version = 0, M = 0, mask = 0;
    long long count = 0;
    double std[SODNF_ARM_FRAME_ANGLES];
    const char *what = "header";
    if (!expect_word(f, "sodnf_vector_stats") || fscanf(f, "%d", &version) != 1 || version != 1)
        goto bad;
    what = "M";
    if (!expect_word(f, "M") || fscanf(f, "%d", &M) != 1)
        goto bad;
    what = "mask";
    if (!expect_word(f, "mask") || fscanf(f, "%d", &mask) != 1)
        goto bad;
    if (M != v->p.M || mask != v->p.mask) {
        fclose(f);
        snprintf(err, errlen, "%s: made for M %d mask %d, this run uses M %d mask %d", path, M,
                 mask, v->p.M, v->p.mask);
        return -1;
    }
    /* "arms N": both arms (a file without it holds one arm's) */
    double share = 0, pfloor = 0;
    char word[32];
    int arms = 1;
    what = "count";
    if (fscanf(f, "%31s", word) != 1)
        goto bad;
    if (!strcmp(word, "arms")) {
        what = "arms";
        if (fscanf(f, "%d", &arms) != 1 || (arms != 1 && arms != SODNF_ARM_MAX_ARMS) || fscanf(f, "%31s", word) != 1)
            goto bad;
    }
    if (arms != v->p.arms) {
        fclose(f);
        snprintf(err, errlen, "%s: made for %s, this run uses %s", path, arms == 1 ? "one arm" : "both arms",
                 v->p.arms == 1 ? "one arm" : "both arms");
        return -1;
    }
    /* "path SHARE FLOOR": where the samples lay (a file without it was
     * made by time alone, before there was a choice) */
    if (!strcmp(word, "path")) {
        what = "path";
        if (fscanf(f, "%lf %lf", &share, &pfloor) != 2 || !(share >= 0 && share <= 1) || !(pfloor >= 0))
            goto bad;
        what = "count";
        if (fscanf(f, "%31s", word) != 1)
            goto bad;
    }
    if (share != v->p.path_share || (share > 0 && pfloor != v->p.path_floor)) {
        fclose(f);
        snprintf(err, errlen, "%s: made with path_share %g path_floor %g, this run uses path_share %g path_floor %g",
                 path, share, pfloor, v->p.path_share, v->p.path_floor);
        return -1;
    }
    if (strcmp(word, "count") != 0 || fscanf(f, "%lld", &count) != 1 || count < 1)
        goto bad;
    what = "std";
    if (!expect_word(f, "std"))
        goto bad;
    for (int a = 0; a < v->n_used; a++)
        if (fscanf(f, "%lf", &std[a]) != 1 || !isfinite(std[a]) || !(std[a] > 0))
            goto bad;
    what = "mean";
    if (!expect_word(f, "mean"))
        goto bad;
    for (int i = 0; i < v->n_obs; i++)
        if (fscanf(f, "%lf", &v->raw[i]) != 1 || !isfinite(v->raw[i]))
            goto bad;
    what = "end";
    if (!expect_word(f, "end"))
        goto bad;
    fclose(f);
    v->frozen = 1;
    v->count = count;
    memcpy(v->mean, v->raw, sizeof(double) * (size_t)v->n_obs);
    for (int a = 0; a < v->n_used; a++)
        v->fstd[a] = std[a];
    return 0;
bad:
    fclose(f);
    snprintf(err, errlen, "%s: malformed statistics file (at '%s')", path, what);
    return -1;
}

/* ---- checkpoint state ---- */

/* one arm: as it always was; two arms: the arms' counts after the mean */
size_t sodnf_vector_state_len(const sodnf_vector_t *v)
{
    return 2 + 4 * (size_t)v->n_used + (size_t)v->n_obs + (v->p.arms > 1 ? (size_t)v->p.arms : 0);
}

void sodnf_vector_state_get(const sodnf_vector_t *v, double *o)
{
    *o++ = v->frozen;
    *o++ = (double)v->count;
    for (int a = 0; a < v->n_used; a++) {
        *o++ = (double)v->acount[a];
        *o++ = v->amean[a];
        *o++ = v->am2[a];
        *o++ = v->fstd[a];
    }
    memcpy(o, v->mean, sizeof(double) * (size_t)v->n_obs);
    o += v->n_obs;
    for (int arm = 0; v->p.arms > 1 && arm < v->p.arms; arm++)
        *o++ = (double)v->arm_count[arm];
}

int sodnf_vector_state_set(sodnf_vector_t *v, const double *in)
{
    size_t n = sodnf_vector_state_len(v);
    for (size_t i = 0; i < n; i++)
        if (!isfinite(in[i]))
            return -1;
    if ((in[0] != 0 && in[0] != 1) || in[1] < 0)
        return -1;
    v->frozen = (int)in[0];
    v->count = (int64_t)in[1];
    const double *p = in + 2;
    for (int a = 0; a < v->n_used; a++) {
        v->acount[a] = (int64_t)*p++;
        v->amean[a] = *p++;
        v->am2[a] = *p++;
        v->fstd[a] = *p++;
    }
    int64_t arm_count[SODNF_ARM_MAX_ARMS] = {v->count, 0};
    for (int arm = 0; v->p.arms > 1 && arm < v->p.arms; arm++) {
        double c = p[v->n_obs + arm];
        if (!(c >= 0 && c <= in[1]) || c != floor(c))
            return -1;
        arm_count[arm] = (int64_t)c;
    }
    memcpy(v->mean, p, sizeof(double) * (size_t)v->n_obs);
    memcpy(v->arm_count, arm_count, sizeof arm_count);
    return 0;
}
