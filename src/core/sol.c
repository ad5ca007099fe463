/*
 * The self-organising layer: the weight matrix, its products with the
 * input and the field, and the Hebbian update (direct and Gram engines).
 */
#include "sodnf/sol.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "kernels.h"
#include "sodnf/platform.h"

struct sodnf_sol {
    int n_obs, n_som;
    size_t stride;
    float *a;      /* n_som columns of stride floats */
    float *c, *z;  /* stride floats each */
    double *dq, *aa; /* per active column: a.qhat and a.a, n_som each */
    const double *rate; /* per-neuron learning-rate factors, or NULL (1) */
    /* The Gram-space presentation (sodnf_sol_gram_enable), NULL otherwise.
     * Within a presentation column j is gam[j] a0_j + del[j] qhat, where
     * a0 is the weights at its start: G = a0^T a0 and p0 = a0^T qhat are
     * all a step needs. */
    double *G;          /* n_som x n_som, row-major, symmetric: the authority.
                         * Only the upper triangle (i <= j) is kept: the
                         * presentation's write-back then touches half the
                         * lines, and the lower half's pages are never used */
    float *Gf;          /* the same rounded to single precision: what a step
                         * reads (half the bytes), every sum in double */
    double *p0, *gam, *del, *gw, *w, *row; /* n_som each */
    double *diag;       /* G's diagonal beside it: a step reads |a_j|^2 of
                         * every active column, one line of G each */
    double *scratch;    /* 4 x n_som: rows of an exact refresh */
    int *touched, n_touched; /* the columns the presentation changed */
    int *run_lo, *run_hi;    /* ... as runs of neighbours, at the end */
    unsigned char *is_touched;
    double qq;
    int gram_valid, refresh_every, since_refresh;
    /* the exact refresh, spread: each presentation refreshes rows from
     * refresh_row on, about a refresh_every'th of the pairs, so a sweep of
     * every row takes refresh_every presentations and none pays for all */
    int refresh_row;
    double sweep_drift; /* the largest correction of the sweep so far */
    double drift, drift_max;
    int64_t refreshes;
    int kept_from_children; /* the large buffers are MADV_DONTFORK */
};

static void *alloc_aligned(size_t bytes)
{
    size_t rounded = (bytes + KERN_ALIGN - 1) / KERN_ALIGN * KERN_ALIGN;
    void *p = aligned_alloc(KERN_ALIGN, rounded ? rounded : KERN_ALIGN);
    if (p)
        memset(p, 0, rounded);
    return p;
}

int sodnf_sol_n_obs(const sodnf_sol_t *s) { return s->n_obs; }
int sodnf_sol_n_som(const sodnf_sol_t *s) { return s->n_som; }
size_t sodnf_sol_stride(const sodnf_sol_t *s) { return s->stride; }
const float *sodnf_sol_column(const sodnf_sol_t *s, int j) { return s->a + (size_t)j * s->stride; }
const float *sodnf_sol_last_z(const sodnf_sol_t *s) { return s->z; }
void sodnf_sol_set_rates(sodnf_sol_t *s, const double *rate) { s->rate = rate; }

void sodnf_sol_destroy(sodnf_sol_t *s)
{
    if (!s)
        return;
    /* heap pages go back to the heap: forkable again, as it expects */
    if (s->kept_from_children)
        sodnf_sol_keep_from_children(s, 0);
    free(s->a);
    free(s->c);
    free(s->z);
    free(s->dq);
    free(s->aa);
    free(s->G);
    free(s->Gf);
    free(s->p0);
    free(s->gam);
    free(s->del);
    free(s->gw);
    free(s->w);
    free(s->row);
    free(s->diag);
    free(s->scratch);
    free(s->touched);
    free(s->run_lo);
    free(s->run_hi);
    free(s->is_touched);
    free(s);
}

sodnf_sol_t *sodnf_sol_create(int n_obs, int n_som)
{
    if (n_obs < 1 || n_som < 1)
        return NULL;
    sodnf_sol_t *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->n_obs = n_obs;
    s->n_som = n_som;
    s->stride = ((size_t)n_obs + KERN_LANES - 1) / KERN_LANES * KERN_LANES;
    s->a = alloc_aligned(sizeof(float) * s->stride * (size_t)n_som);
    s->c = alloc_aligned(sizeof(float) * s->stride);
    s->z = alloc_aligned(sizeof(float) * s->stride);
    s->dq = malloc(sizeof(double) * (size_t)n_som);
    s->aa = malloc(sizeof(double) * (size_t)n_som);
    if (!s->a || !s->c || !s->z || !s->dq || !s->aa)
        goto fail;
    return s;
fail:
    sodnf_sol_destroy(s);
    return NULL;
}

static void normalise_column(sodnf_sol_t *s, float *col)
{
    double n = sqrt(sodnf_kern_sumsq(col, s->stride));
    if (n > 0)
        sodnf_kern_scale(col, (float)(1.0 / n), s->stride);
}

static void init_with(sodnf_sol_t *s, sodnf_rng_t *rng, int gaussian)
{
    for (int j = 0; j < s->n_som; j++) {
        float *col = s->a + (size_t)j * s->stride;
        for (int i = 0; i < s->n_obs; i++)
            col[i] = (float)(gaussian ? sodnf_rng_normal(rng) : sodnf_rng_uniform(rng));
        normalise_column(s, col);
    }
}

void sodnf_sol_init_uniform(sodnf_sol_t *s, sodnf_rng_t *rng)
{
    init_with(s, rng, 0);
    s->gram_valid = 0;
}

void sodnf_sol_init_gaussian(sodnf_sol_t *s, sodnf_rng_t *rng)
{
    init_with(s, rng, 1);
    s->gram_valid = 0;
}

void sodnf_sol_get_weights(const sodnf_sol_t *s, float *out)
{
    for (int j = 0; j < s->n_som; j++)
        memcpy(out + (size_t)j * s->n_obs, s->a + (size_t)j * s->stride,
               sizeof(float) * (size_t)s->n_obs);
}

void sodnf_sol_set_weights(sodnf_sol_t *s, const float *in)
{
    for (int j = 0; j < s->n_som; j++)
        memcpy(s->a + (size_t)j * s->stride, in + (size_t)j * s->n_obs,
               sizeof(float) * (size_t)s->n_obs);
    s->gram_valid = 0;
}

void sodnf_sol_step(sodnf_sol_t *s, const float *qhat, const double *up, const int *active, int n_active,
              double k_bp, double C_som, double eta, double *s_out)
{
    size_t m = s->stride;
    /* One read of each active column gives c and what the renormalisation
     * after the Hebbian update needs: |a_j + g q|^2 = a.a + 2g a.q + g^2 q.q */
    memset(s->c, 0, sizeof(float) * m);
    int k = 0;
    /* the active neurons are mostly one run: four adjacent columns at a
     * time read and write c once */
    while (k < n_active) {
        int j = active[k];
        if (k + 4 <= n_active && active[k + 3] == j + 3) {
            float al[4] = {(float)up[j], (float)up[j + 1], (float)up[j + 2], (float)up[j + 3]};
            sodnf_kern_gather4(s->c, al, s->a + (size_t)j * m, m, qhat, m, &s->dq[k], &s->aa[k]);
            k += 4;
        } else {
            sodnf_kern_gather(s->c, (float)up[j], s->a + (size_t)j * m, qhat, m, &s->dq[k], &s->aa[k]);
            k++;
        }
    }
    double cn = sqrt(sodnf_kern_sumsq(s->c, m));
    /* c^ is 0 when nothing is active: z = qhat, no NaN from 0/0 */
    float g = cn > 0 ? (float)(k_bp / cn) : 0.0f;
    for (size_t i = 0; i < m; i++)
        s->z[i] = qhat[i] - g * s->c[i];
    if (eta == 0 || n_active == 0) {
        sodnf_kern_dots(s->a, m, s->n_som, s->z, s_out);
    } else {
        /* Inactive runs through sodnf_kern_dots; each active column's dot and
         * Hebbian update in one pass (its renormalisation factor is known
         * from the gather): the weights are read once per step, not twice
         * for the active ones. */
        double qq = sodnf_kern_sumsq(qhat, m);
        int from = 0;
        for (k = 0; k < n_active; k++) {
            int j = active[k];
            if (j > from)
                sodnf_kern_dots(s->a + (size_t)from * m, m, j - from, s->z, s_out + from);
            float *col = s->a + (size_t)j * m;
            double h = eta * up[j] * (s->rate ? s->rate[j] : 1.0);
            double n2 = s->aa[k] + 2 * h * s->dq[k] + h * h * qq;
            if (n2 > 1e-12 * (s->aa[k] + h * h * qq)) {
                sodnf_kern_dot_update(col, s->z, (float)h, qhat, (float)(1.0 / sqrt(n2)), m, &s_out[j]);
            } else {
                /* a_j was (almost) exactly -h qhat: the update points it
                 * along qhat, so that is the unit column it becomes */
                sodnf_kern_dots(col, m, 1, s->z, &s_out[j]);
                double qn = sqrt(qq);
                for (size_t i = 0; i < m; i++)
                    col[i] = qn > 0 ? (float)(qhat[i] / qn) : col[i];
            }
            from = j + 1;
        }
        if (from < s->n_som)
            sodnf_kern_dots(s->a + (size_t)from * m, m, s->n_som - from, s->z, s_out + from);
    }
    double mean = 0;
    for (int j = 0; j < s->n_som; j++)
        mean += s_out[j];
    mean /= s->n_som;
    for (int j = 0; j < s->n_som; j++)
        s_out[j] = C_som * (s_out[j] - mean);
}

double sodnf_sol_stream_sum(const float *x, size_t n) { return sodnf_kern_sum(x, n); }

const char *sodnf_sol_kernel_variant(void) { return sodnf_kern_variant(); }

/* ---- the presentation in Gram space (docs/performance.md derives it) ---- */

int sodnf_sol_gram_enable(sodnf_sol_t *s, int refresh_every)
{
    if (refresh_every < 1)
        return -1;
    if (s->G) {
        s->refresh_every = refresh_every;
        return 0;
    }
    size_t n = (size_t)s->n_som;
    s->G = malloc(sizeof(double) * n * n);
    s->Gf = malloc(sizeof(float) * n * n);
    s->p0 = malloc(sizeof(double) * n);
    s->gam = malloc(sizeof(double) * n);
    s->del = malloc(sizeof(double) * n);
    s->gw = malloc(sizeof(double) * n);
    s->w = malloc(sizeof(double) * n);
    s->row = malloc(sizeof(double) * n);
    s->diag = malloc(sizeof(double) * n);
    s->scratch = malloc(sizeof(double) * 4 * n);
    s->touched = malloc(sizeof(int) * n);
    s->run_lo = malloc(sizeof(int) * n);
    s->run_hi = malloc(sizeof(int) * n);
    s->is_touched = calloc(n, 1);
    if (!s->G || !s->Gf || !s->p0 || !s->gam || !s->del || !s->gw || !s->w || !s->row || !s->diag || !s->scratch ||
        !s->touched || !s->run_lo || !s->run_hi || !s->is_touched)
        return -1;
    s->refresh_every = refresh_every;
    s->gram_valid = 0;
    return 0;
}

/* Rows lo..hi-1 of G = a^T a in double, from the weights as stored (each
 * row from its diagonal on; the rest by symmetry). Returns the largest
 * change from the values they replace, when G was valid. */
static double refresh_rows(sodnf_sol_t *s, int lo, int hi)
{
    int n = s->n_som;
    size_t m = s->stride;
    double drift = 0;
    /* rows j..j+3 from column j on, four rows per pass over the weights;
     * s->scratch holds the four partial rows */
    for (int j = lo; j < hi; j += 4) {
        int rows = hi - j < 4 ? hi - j : 4, cols = n - j;
        if (rows == 4)
            sodnf_kern_dots_exact4(s->a + (size_t)j * m, m, cols, s->a + (size_t)j * m, s->scratch);
        for (int r = 0; r < rows; r++) {
            /* v(i) = a_{j+r} . a_i for i >= j + r */
            const double *src;
            int off;
            if (rows == 4) {
                src = s->scratch + (size_t)r * cols;
                off = j;
            } else {
                sodnf_kern_dots_exact(s->a + (size_t)(j + r) * m, m, n - j - r,
                                      s->a + (size_t)(j + r) * m, s->row);
                src = s->row;
                off = j + r;
            }
            for (int i = j + r; i < n; i++) {
                double v = src[i - off];
                double *gji = &s->G[(size_t)(j + r) * n + i];
                if (s->gram_valid) {
                    double d = fabs(*gji - v);
                    if (d > drift)
                        drift = d;
                }
                *gji = v;
                if (i == j + r)
                    s->diag[i] = v;
                s->Gf[(size_t)(j + r) * n + i] = s->Gf[(size_t)i * n + j + r] = (float)v;
            }
        }
    }
    return drift;
}

static void sweep_done(sodnf_sol_t *s, double drift)
{
    s->refreshes++;
    s->drift = drift;
    if (drift > s->drift_max)
        s->drift_max = drift;
    s->sweep_drift = 0;
    s->refresh_row = 0;
    s->since_refresh = 0;
}

/* The whole of G at once (a build, or sodnf_sol_gram_refresh). */
static double gram_refresh(sodnf_sol_t *s)
{
    int was = s->gram_valid;
    double drift = refresh_rows(s, 0, s->n_som);
    s->gram_valid = 1;
    if (was)
        sweep_done(s, drift);
    else {
        s->refresh_row = 0;
        s->sweep_drift = 0;
        s->since_refresh = 0;
    }
    return drift;
}

/* This presentation's share of the sweep: rows from refresh_row on until
 * about 1/refresh_every of the n (n + 1) / 2 pairs are done (whole blocks
 * of four rows, at least one row). */
static void refresh_slice(sodnf_sol_t *s)
{
    int n = s->n_som;
    double budget = (double)n * (n + 1) / 2 / s->refresh_every, work = 0;
    int lo = s->refresh_row, hi = lo;
    while (hi < n && (hi == lo || work < budget)) {
        int rows = n - hi < 4 ? n - hi : 4;
        for (int r = 0; r < rows; r++)
            work += n - hi - r;
        hi += rows;
    }
    double d = refresh_rows(s, lo, hi);
    if (d > s->sweep_drift)
        s->sweep_drift = d;
    s->refresh_row = hi;
    if (hi >= n)
        sweep_done(s, s->sweep_drift);
}

double sodnf_sol_gram_refresh(sodnf_sol_t *s) { return s->G ? gram_refresh(s) : 0; }

void sodnf_sol_gram_resync(sodnf_sol_t *s)
{
    /* stale G is rebuilt at the next presentation anyway, exactly like this */
    if (s->G && s->gram_valid && s->since_refresh > 0)
        gram_refresh(s);
}

void sodnf_sol_gram_build(sodnf_sol_t *s)
{
    if (s->G && !s->gram_valid)
        gram_refresh(s);
}

/* The state: n, gram_valid, refresh_row, since_refresh, refreshes, drift,
 * drift_max, sweep_drift, then G's upper triangle row by row. */
#define GRAM_HEAD (4 * 8)
size_t sodnf_sol_gram_state_size_max(const sodnf_sol_t *s)
{
    size_t n = (size_t)s->n_som;
    return s->G ? GRAM_HEAD + 4 * 8 + sizeof(double) * n * (n + 1) / 2 : 0;
}

void sodnf_sol_keep_from_children(sodnf_sol_t *s, int on)
{
    /* the whole pages inside each buffer hold nothing but it */
    size_t n = (size_t)s->n_som;
    (void)sodnf_platform_keep_from_children(s->a, sizeof(float) * s->stride * n, on);
    (void)sodnf_platform_keep_from_children(s->G, sizeof(double) * n * n, on);
    (void)sodnf_platform_keep_from_children(s->Gf, sizeof(float) * n * n, on);
    /* destroy undoes it whatever each call said: freed pages must fork again */
    s->kept_from_children = on;
}

size_t sodnf_sol_gram_state_size(const sodnf_sol_t *s)
{
    size_t n = (size_t)s->n_som;
    return s->G && s->gram_valid ? GRAM_HEAD + 4 * 8 + sizeof(double) * n * (n + 1) / 2 : 0;
}

void sodnf_sol_gram_state_get(const sodnf_sol_t *s, unsigned char *out)
{
    int64_t h[4] = {s->n_som, s->refresh_row, s->since_refresh, s->refreshes};
    double d[4] = {s->drift, s->drift_max, s->sweep_drift, 0};
    memcpy(out, h, sizeof h);
    memcpy(out + sizeof h, d, sizeof d);
    out += sizeof h + sizeof d;
    size_t n = (size_t)s->n_som;
    for (size_t i = 0; i < n; i++) {
        memcpy(out, s->G + i * n + i, sizeof(double) * (n - i));
        out += sizeof(double) * (n - i);
    }
}

int sodnf_sol_gram_state_check(const sodnf_sol_t *s, const unsigned char *in, size_t len)
{
    size_t n = (size_t)s->n_som;
    if (len != GRAM_HEAD + 4 * 8 + sizeof(double) * n * (n + 1) / 2)
        return -1;
    int64_t h[4];
    double d[4];
    memcpy(h, in, sizeof h);
    memcpy(d, in + sizeof h, sizeof d);
    if (h[0] != s->n_som || h[1] < 0 || h[1] > s->n_som || h[2] < 0 || h[3] < 0)
        return -1;
    for (int k = 0; k < 3; k++)
        if (!(d[k] >= 0) || !isfinite(d[k]))
            return -1;
    const unsigned char *g = in + sizeof h + sizeof d;
    for (size_t k = 0; k < n * (n + 1) / 2; k++) {
        double v;
        memcpy(&v, g + k * sizeof v, sizeof v);
        if (!isfinite(v))
            return -1;
    }
    return 0;
}

int sodnf_sol_gram_state_set(sodnf_sol_t *s, const unsigned char *in, size_t len)
{
    if (!s->G || sodnf_sol_gram_state_check(s, in, len) < 0)
        return -1;
    int64_t h[4];
    double d[4];
    memcpy(h, in, sizeof h);
    memcpy(d, in + sizeof h, sizeof d);
    in += sizeof h + sizeof d;
    size_t n = (size_t)s->n_som;
    for (size_t i = 0; i < n; i++) {
        memcpy(s->G + i * n + i, in, sizeof(double) * (n - i));
        in += sizeof(double) * (n - i);
        s->diag[i] = s->G[i * n + i];
        for (size_t j = i; j < n; j++)
            s->Gf[i * n + j] = s->Gf[j * n + i] = (float)s->G[i * n + j];
    }
    s->refresh_row = (int)h[1];
    s->since_refresh = (int)h[2];
    s->refreshes = h[3];
    s->drift = d[0];
    s->drift_max = d[1];
    s->sweep_drift = d[2];
    s->gram_valid = 1;
    return 0;
}

void sodnf_sol_gram_stats(const sodnf_sol_t *s, double *last_drift, double *max_drift,
                          int64_t *refreshes)
{
    if (last_drift)
        *last_drift = s->drift;
    if (max_drift)
        *max_drift = s->drift_max;
    if (refreshes)
        *refreshes = s->refreshes;
}

void sodnf_sol_gram_begin(sodnf_sol_t *s, const float *qhat)
{
    /* G is built when the weights are set (sodnf_sol_gram_build); a build
     * here only if nobody did */
    if (!s->gram_valid)
        gram_refresh(s);
    else
        refresh_slice(s);
    /* the one read of the weights in a presentation; the same float
     * kernel as the direct step's drive */
    sodnf_kern_dots(s->a, s->stride, s->n_som, qhat, s->p0);
    s->qq = sodnf_kern_sumsq(qhat, s->stride);
    for (int j = 0; j < s->n_som; j++) {
        s->gam[j] = 1;
        s->del[j] = 0;
    }
    for (int k = 0; k < s->n_touched; k++)
        s->is_touched[s->touched[k]] = 0;
    s->n_touched = 0;
}

void sodnf_sol_gram_step(sodnf_sol_t *s, const double *up, const int *active, int n_active, double k_bp,
                         double C_som, double eta, double *s_out)
{
    int n = s->n_som;
    const float *G = s->Gf;
    const double *p0 = s->p0;
    double *gam = s->gam, *del = s->del, *gw = s->gw, qq = s->qq;
    /* c = sum_j up_j (gam_j a0_j + del_j q): in G's terms a_i.c needs
     * G0 w (w_j = up_j gam_j), D = sum up_j del_j and E = sum w_j p0_j */
    double D = 0, E = 0;
    for (int k = 0; k < n_active; k++) {
        int j = active[k];
        s->w[k] = up[j] * gam[j];
        D += up[j] * del[j];
        E += s->w[k] * p0[j];
    }
    sodnf_kern_gram_rows(gw, G, (size_t)n, active, s->w, n_active);
    int k;
    double cn2 = 0;
    for (k = 0; k < n_active; k++) {
        int j = active[k];
        cn2 += up[j] * (gam[j] * (gw[j] + p0[j] * D) + del[j] * (E + qq * D));
    }
    double g = cn2 > 0 ? k_bp / sqrt(cn2) : 0.0;
    double mean = sodnf_kern_gram_drive(s_out, gam, del, p0, gw, D, E + qq * D, qq, g, (size_t)n) / n;
    /* the Hebbian step of the active columns, on their values at the start
     * of the step: a_j <- (a_j + h q) / |a_j + h q| */
    if (eta > 0)
        for (k = 0; k < n_active; k++) {
            int j = active[k];
            double h = eta * up[j] * (s->rate ? s->rate[j] : 1.0);
            double aq = gam[j] * p0[j] + del[j] * qq;
            double aa = gam[j] * gam[j] * s->diag[j] + 2 * gam[j] * del[j] * p0[j] +
                        del[j] * del[j] * qq;
            double n2 = aa + 2 * h * aq + h * h * qq;
            if (n2 > 1e-12 * (aa + h * h * qq)) {
                double inv = 1 / sqrt(n2);
                gam[j] *= inv;
                del[j] = (del[j] + h) * inv;
            } else {
                /* a_j was (almost) exactly -h q: it becomes q's direction */
                gam[j] = 0;
                del[j] = qq > 0 ? 1 / sqrt(qq) : del[j];
            }
            if (!s->is_touched[j]) {
                s->is_touched[j] = 1;
                s->touched[s->n_touched++] = j;
            }
        }
    for (int i = 0; i < n; i++)
        s_out[i] = C_som * (s_out[i] - mean);
}

void sodnf_sol_gram_end(sodnf_sol_t *s, const float *qhat)
{
    int n = s->n_som, nt = s->n_touched;
    size_t m = s->stride;
    double *G = s->G;
    float *Gf = s->Gf;
    const double *p0 = s->p0, *gam = s->gam, *del = s->del;
    /* the weights themselves, once per presentation */
    for (int k = 0; k < nt; k++) {
        int j = s->touched[k];
        sodnf_kern_combine(s->a + (size_t)j * m, gam[j], del[j], qhat, (size_t)s->n_obs);
    }
    s->since_refresh++;
    /* G_ij' = gam_i gam_j G_ij + gam_i del_j p0_i + del_i gam_j p0_j + del_i del_j |q|^2,
     * with gam 1 and del 0 for the untouched. Each pair (i <= j) is
     * computed once from the old value in the double upper triangle, stored
     * there and in both halves of the float copy: the pairs of touched
     * neurons, then each untouched row's touched entries to its right, then
     * each touched row's untouched entries to its right. */
    /* the touched neurons as runs [lo, hi) in ascending order (mostly one
     * run: the peak's region), so every loop below is over contiguous rows */
    int nr = 0;
    for (int j = 0; j < n;) {
        if (!s->is_touched[j]) {
            j++;
            continue;
        }
        int lo = j;
        while (j < n && s->is_touched[j])
            j++;
        s->run_lo[nr] = lo;
        s->run_hi[nr++] = j;
    }
    double qq = s->qq;
    for (int ra = 0; ra < nr; ra++)
        for (int i = s->run_lo[ra]; i < s->run_hi[ra]; i++) {
            double *gi = G + (size_t)i * n;
            float *fi = Gf + (size_t)i * n;
            double gi_ = gam[i], di = del[i], pi = p0[i];
            /* pairs (i, j >= i), both touched */
            for (int rb = ra; rb < nr; rb++)
                for (int j = rb == ra ? i : s->run_lo[rb]; j < s->run_hi[rb]; j++) {
                    double v = gi_ * gam[j] * gi[j] + gi_ * del[j] * pi + di * gam[j] * p0[j] +
                               di * del[j] * qq;
                    gi[j] = v;
                    fi[j] = Gf[(size_t)j * n + i] = (float)v;
                    if (j == i)
                        s->diag[i] = v;
                }
        }
    for (int j = 0, ra = 0; j < n; j++) {
        while (ra < nr && j >= s->run_hi[ra])
            ra++;
        if (ra < nr && j >= s->run_lo[ra]) {
            j = s->run_hi[ra] - 1;
            continue;
        }
        /* untouched row j: its touched entries right of j (runs ra on) */
        double *gj = G + (size_t)j * n;
        float *fj = Gf + (size_t)j * n;
        double pj = p0[j];
        for (int rb = ra; rb < nr; rb++) {
            int lo = s->run_lo[rb];
            sodnf_kern_scale_add_t(gj + lo, fj + lo, Gf + (size_t)lo * n + j, (size_t)n, gam + lo,
                                   del + lo, pj, (size_t)(s->run_hi[rb] - lo));
        }
    }
    for (int ra = 0; ra < nr; ra++)
        for (int i = s->run_lo[ra]; i < s->run_hi[ra]; i++) {
            /* touched row i: its untouched entries right of its run */
            double *gi = G + (size_t)i * n;
            float *fi = Gf + (size_t)i * n;
            double gi_ = gam[i], di = del[i];
            for (int rb = ra; rb < nr; rb++) {
                int j0 = s->run_hi[rb], j1 = rb + 1 < nr ? s->run_lo[rb + 1] : n;
                if (j1 > j0)
                    sodnf_kern_axpby_t(gi + j0, fi + j0, Gf + (size_t)j0 * n + i, (size_t)n, gi_, di,
                                       p0 + j0, (size_t)(j1 - j0));
            }
        }
}
