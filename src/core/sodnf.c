/*
 * One presentation (docs/model.md §5): the field reset, c_T coupled steps
 * of field and weights, the centroid and the fit.
 */
#include "sodnf/sodnf.h"
#include "sodnf/version.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sodnf {
    sodnf_params_t p;
    sodnf_dnf_t *dnf;
    sodnf_sol_t *sol;
    sodnf_rng_t rng;
    int64_t presentations;
    float *qhat;   /* sodnf_sol_stride floats, zero padded, aligned */
    double *up;    /* n_som */
    double *drive; /* n_som */
    int *active;   /* n_som */
    /* use_anneal: each neuron's use and the learning-rate factor it gives
     * (n_som each; NULL when off) */
    double *use, *rate;
    double *bias; /* recruit: the drive each step adds (n_som; NULL when off) */
    int last_active; /* active[0..last_active-1]: the last presentation's final region */
    /* direct engine: each column as it was before this presentation first
     * updated it (n_som x n_obs; saved[j]: column j is in it), so the fit
     * is read from the state before learning; the gram engine keeps the
     * old columns until the presentation's end anyway */
    float *before;
    unsigned char *saved;
    sodnf_step_fn hook;
    void *hook_user;
};

const sodnf_params_t *sodnf_get_params(const sodnf_t *s) { return &s->p; }

const char *sodnf_version(void) { return SODNF_VERSION; }
int64_t sodnf_presentations(const sodnf_t *s) { return s->presentations; }
void sodnf_set_presentations(sodnf_t *s, int64_t n) { s->presentations = n; }
sodnf_sol_t *sodnf_sol(sodnf_t *s) { return s->sol; }
sodnf_dnf_t *sodnf_dnf(sodnf_t *s) { return s->dnf; }
sodnf_rng_t *sodnf_rng(sodnf_t *s) { return &s->rng; }

void sodnf_resync(sodnf_t *s)
{
    if (s->p.engine == SODNF_ENGINE_GRAM)
        sodnf_sol_gram_resync(s->sol);
}

void sodnf_set_step_hook(sodnf_t *s, sodnf_step_fn fn, void *user)
{
    s->hook = fn;
    s->hook_user = user;
}

void sodnf_destroy(sodnf_t *s)
{
    if (!s)
        return;
    sodnf_dnf_destroy(s->dnf);
    sodnf_sol_destroy(s->sol);
    free(s->qhat);
    free(s->up);
    free(s->drive);
    free(s->active);
    free(s->before);
    free(s->saved);
    free(s->use);
    free(s->rate);
    free(s->bias);
    free(s);
}

/* Geometric schedule from factor x start down to 1 over T presentations. */
static double schedule(double start, int T, int64_t t)
{
    if (t >= T)
        return 1.0;
    return pow(start, 1.0 - (double)t / T);
}

/* use_anneal: the anneal_lr schedule with a neuron's use as its clock */
static double rate_for(const sodnf_t *s, double use)
{
    if (use >= s->p.use_anneal)
        return 1.0;
    return pow(s->p.anneal_lr_start, 1.0 - use / s->p.use_anneal);
}

const double *sodnf_use(const sodnf_t *s) { return s->use; }

int sodnf_restart(sodnf_t *s, double share)
{
    if (!s->use || !(share >= 0 && share <= 1))
        return -1;
    for (int k = 0; k < s->last_active; k++) {
        int j = s->active[k];
        s->use[j] *= 1 - share;
        s->rate[j] = rate_for(s, s->use[j]);
    }
    return s->last_active; /* the layer reads rate[] in place */
}

int sodnf_use_check(const sodnf_t *s, const double *use, int n)
{
    if (!s->use || n != s->p.n_som)
        return -1;
    for (int j = 0; j < n; j++)
        if (!(use[j] >= 0 && use[j] <= 1e15))
            return -1;
    return 0;
}

int sodnf_use_set(sodnf_t *s, const double *use, int n)
{
    if (sodnf_use_check(s, use, n) < 0)
        return -1;
    for (int j = 0; j < n; j++) {
        s->use[j] = use[j];
        s->rate[j] = rate_for(s, use[j]);
    }
    return 0;
}

sodnf_t *sodnf_create(const sodnf_params_t *p, char *err, size_t errlen)
{
    if (sodnf_params_validate(p, err, errlen) < 0)
        return NULL;
    sodnf_t *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    s->p = *p;
    s->p.engine = sodnf_engine_resolve(p->engine, p->n_obs, p->n_som); /* get_params tells which */
    s->dnf = sodnf_dnf_create(p);
    s->sol = sodnf_sol_create(p->n_obs, p->n_som);
    if (!s->dnf || !s->sol)
        goto fail;
    if (s->p.engine == SODNF_ENGINE_GRAM && sodnf_sol_gram_enable(s->sol, p->gram_refresh) < 0)
        goto fail;
    size_t m = sodnf_sol_stride(s->sol);
    s->qhat = aligned_alloc(64, (sizeof(float) * m + 63) / 64 * 64);
    s->up = malloc(sizeof(double) * (size_t)p->n_som);
    s->drive = malloc(sizeof(double) * (size_t)p->n_som);
    s->active = malloc(sizeof(int) * (size_t)p->n_som);
    if (s->p.engine != SODNF_ENGINE_GRAM &&
        (!(s->before = malloc(sizeof(float) * (size_t)p->n_som * (size_t)p->n_obs)) ||
         !(s->saved = calloc((size_t)p->n_som, 1))))
        goto fail;
    if (!s->qhat || !s->up || !s->drive || !s->active)
        goto fail;
    memset(s->qhat, 0, sizeof(float) * m);
    if (p->use_anneal > 0) {
        s->use = calloc((size_t)p->n_som, sizeof(double));
        s->rate = malloc(sizeof(double) * (size_t)p->n_som);
        if (!s->use || !s->rate)
            goto fail;
        for (int j = 0; j < p->n_som; j++)
            s->rate[j] = rate_for(s, 0);
        sodnf_sol_set_rates(s->sol, s->rate);
    }
    if (p->recruit > 0 && !(s->bias = calloc((size_t)p->n_som, sizeof(double))))
        goto fail;
    sodnf_rng_seed(&s->rng, p->seed);
    if (p->init == SODNF_INIT_GAUSSIAN)
        sodnf_sol_init_gaussian(s->sol, &s->rng);
    else
        sodnf_sol_init_uniform(s->sol, &s->rng);
    /* the gram engine's G now, not in the first presentation */
    if (s->p.engine == SODNF_ENGINE_GRAM)
        sodnf_sol_gram_build(s->sol);
    return s;
fail:
    snprintf(err, errlen, "out of memory (n_som %d, n_obs %d)", p->n_som, p->n_obs);
    sodnf_destroy(s);
    return NULL;
}

double sodnf_sigma_for(const sodnf_t *s, int64_t t)
{
    double final = s->p.n_som / s->p.k_sigma_w;
    if (!s->p.anneal_sigma)
        return final;
    return final * schedule(s->p.anneal_sigma_start, s->p.T_anneal, t);
}

double sodnf_eta_for(const sodnf_t *s, int64_t t)
{
    double eta = s->p.dt / s->p.tau_a;
    /* with use_anneal the schedule is per neuron (sodnf_sol_set_rates) */
    if (!s->p.anneal_lr || s->use)
        return eta;
    return eta * schedule(s->p.anneal_lr_start, s->p.T_anneal, t);
}

/* Column j as it was before this presentation's learning. */
static const float *column_before(const sodnf_t *s, int j)
{
    return s->saved && s->saved[j] ? s->before + (size_t)j * (size_t)s->p.n_obs : sodnf_sol_column(s->sol, j);
}

/* cos(q^, a [u]+) with the weights as they were before the presentation
 * learnt from q: how well what the field had learnt gives the input back
 * (one read of the final region's columns) */
static double readout_fit(sodnf_t *s, int n_active)
{
    const double *u = sodnf_dnf_u(s->dnf);
    int nobs = s->p.n_obs;
    double cq = 0, cc = 0;
    /* c one component at a time: no buffer, and the active columns (a few
     * dozen) stay in cache */
    for (int i = 0; i < nobs; i++) {
        double ci = 0;
        for (int k = 0; k < n_active; k++) {
            int j = s->active[k];
            ci += u[j] * column_before(s, j)[i];
        }
        cq += ci * s->qhat[i];
        cc += ci * ci;
    }
    return cc > 0 ? cq / sqrt(cc) : 0.0;
}

static int present(sodnf_t *s, const float *q, int learn, sodnf_peak_t *out);

int sodnf_present(sodnf_t *s, const float *q, sodnf_peak_t *out) { return present(s, q, 1, out); }
int sodnf_recognise(sodnf_t *s, const float *q, sodnf_peak_t *out) { return present(s, q, 0, out); }

static int present(sodnf_t *s, const float *q, int learn, sodnf_peak_t *out)
{
    int n = s->p.n_som, nobs = s->p.n_obs;
    double norm2 = 0;
    for (int i = 0; i < nobs; i++) {
        if (!isfinite(q[i]))
            return -1;
        norm2 += (double)q[i] * q[i];
    }
    double inv = norm2 > 0 ? 1.0 / sqrt(norm2) : 0.0;
    for (int i = 0; i < nobs; i++)
        s->qhat[i] = (float)(q[i] * inv);

    double sigma = sodnf_sigma_for(s, s->presentations);
    if (sigma != sodnf_dnf_sigma(s->dnf))
        sodnf_dnf_set_sigma(s->dnf, sigma);
    double eta = learn ? sodnf_eta_for(s, s->presentations) : 0.0;

    if (s->bias) {
        /* fresh neurons above the mean, worn ones below: a field of equal
         * use gets nothing */
        double mean = 0;
        for (int j = 0; j < n; j++) {
            double f = 1 - s->use[j] / s->p.use_anneal;
            s->bias[j] = f > 0 ? f : 0;
            mean += s->bias[j];
        }
        mean /= n;
        for (int j = 0; j < n; j++)
            s->bias[j] = s->p.C_som * s->p.recruit * (s->bias[j] - mean);
    }
    int gram = s->p.engine == SODNF_ENGINE_GRAM;
    if (gram)
        sodnf_sol_gram_begin(s->sol, s->qhat);
    int keep = learn && s->saved; /* the direct engine writes columns in place */
    if (keep)
        memset(s->saved, 0, (size_t)n);
    sodnf_dnf_reset(s->dnf);
    for (int step = 1; step <= s->p.c_T; step++) {
        const double *u = sodnf_dnf_u(s->dnf);
        int na = 0, j;
        for (j = 0; j < n; j++)
            s->up[j] = u[j] > 0 ? u[j] : 0.0;
        /* in blocks of eight: most are all off or all on (one peak), and
         * only the few at its edges take the branch-free path */
        for (j = 0; j + 8 <= n; j += 8) {
            const double *b = s->up + j;
            int m = (b[0] > 0) | (b[1] > 0) << 1 | (b[2] > 0) << 2 | (b[3] > 0) << 3 | (b[4] > 0) << 4 |
                    (b[5] > 0) << 5 | (b[6] > 0) << 6 | (b[7] > 0) << 7;
            if (m == 0)
                continue;
            if (m == 0xff) {
                for (int l = 0; l < 8; l++)
                    s->active[na + l] = j + l;
                na += 8;
                continue;
            }
            for (int l = 0; l < 8; l++) {
                s->active[na] = j + l;
                na += m >> l & 1;
            }
        }
        for (; j < n; j++) {
            s->active[na] = j;
            na += s->up[j] > 0;
        }
        /* the columns this step's Hebbian term changes, as they were */
        for (int k = 0; keep && k < na; k++) {
            int a = s->active[k];
            if (!s->saved[a]) {
                memcpy(s->before + (size_t)a * (size_t)nobs, sodnf_sol_column(s->sol, a), sizeof(float) * (size_t)nobs);
                s->saved[a] = 1;
            }
        }
        /* Both updates read the state at the start of the step: sodnf_sol_step
         * computes the drive and the Hebbian term from the old u and old
         * weights; the field update does not read the weights. */
        if (gram)
            sodnf_sol_gram_step(s->sol, s->up, s->active, na, s->p.k_bp, s->p.C_som, eta, s->drive);
        else
            sodnf_sol_step(s->sol, s->qhat, s->up, s->active, na, s->p.k_bp, s->p.C_som, eta,
                           s->drive);
        if (s->bias)
            for (j = 0; j < n; j++)
                s->drive[j] += s->bias[j];
        sodnf_dnf_step(s->dnf, s->drive, &s->rng);
        if (s->hook)
            s->hook(step, sodnf_dnf_u(s->dnf), n, s->hook_user);
    }
    const double *u = sodnf_dnf_u(s->dnf);
    sodnf_centroid_find(u, n, s->p.l_min, out);
    int na = 0;
    for (int j = 0; j < n; j++)
        if (u[j] > 0)
            s->active[na++] = j;
    s->last_active = na;
    /* before the gram engine writes this presentation's columns back */
    out->fit = readout_fit(s, na);
    /* without learning nothing was touched: G and the weights stand */
    if (gram && learn)
        sodnf_sol_gram_end(s->sol, s->qhat);
    if (learn && s->use && na > 0) {
        /* each active neuron's share of the peak's height: a neuron at
         * the top has been used once, one at its edge a little */
        double top = 0;
        for (int k = 0; k < na; k++)
            if (u[s->active[k]] > top)
                top = u[s->active[k]];
        for (int k = 0; k < na; k++) {
            int j = s->active[k];
            s->use[j] += u[j] / top;
            s->rate[j] = rate_for(s, s->use[j]);
        }
    }
    if (learn)
        s->presentations++;
    return 0;
}
