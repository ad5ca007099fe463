/*
 * The field: its kernel and FFTW plans (made once), the explicit Euler
 * step of docs/model.md §5, and its noise.
 */
#include "sodnf/dnf.h"

#include <fftw3.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct sodnf_dnf {
    int n;
    double A_w, w_inhib, tau_u, dt, r, q, sigma;
    double *u, *f, *conv, *kernel; /* n each, fftw_malloc'd */
    unsigned char *fprev;          /* f of the last convolution in sodnf_dnf_step */
    int conv_valid;                /* conv == w (*) fprev */
    fftw_complex *what, *fhat;     /* n/2 + 1 each */
    fftw_plan plan_kernel, plan_f, plan_back;
};

int sodnf_dnf_size(const sodnf_dnf_t *d) { return d->n; }
double sodnf_dnf_sigma(const sodnf_dnf_t *d) { return d->sigma; }
const double *sodnf_dnf_kernel(const sodnf_dnf_t *d) { return d->kernel; }
const double *sodnf_dnf_u(const sodnf_dnf_t *d) { return d->u; }

void sodnf_dnf_set_u(sodnf_dnf_t *d, const double *u) { memcpy(d->u, u, sizeof(double) * (size_t)d->n); }

void sodnf_dnf_reset(sodnf_dnf_t *d)
{
    for (int i = 0; i < d->n; i++)
        d->u[i] = d->r;
}

int sodnf_dnf_set_sigma(sodnf_dnf_t *d, double sigma)
{
    if (!(sigma > 0) || !isfinite(sigma))
        return -1;
    d->sigma = sigma;
    for (int i = 0; i < d->n; i++) {
        double dist = i < d->n - i ? i : d->n - i;
        d->kernel[i] = d->A_w * exp(-dist * dist / (2 * sigma * sigma)) - d->w_inhib;
    }
    /* the r2c plan reads kernel and writes what; kernel is left intact */
    fftw_execute(d->plan_kernel);
    d->conv_valid = 0;
    return 0;
}

void sodnf_dnf_destroy(sodnf_dnf_t *d)
{
    if (!d)
        return;
    if (d->plan_kernel)
        fftw_destroy_plan(d->plan_kernel);
    if (d->plan_f)
        fftw_destroy_plan(d->plan_f);
    if (d->plan_back)
        fftw_destroy_plan(d->plan_back);
    fftw_free(d->u);
    fftw_free(d->f);
    fftw_free(d->conv);
    fftw_free(d->kernel);
    fftw_free(d->what);
    fftw_free(d->fhat);
    free(d->fprev);
    free(d);
}

sodnf_dnf_t *sodnf_dnf_create(const sodnf_params_t *p)
{
    if (!p || p->n_som < 2 || !(p->k_sigma_w > 0) || !(p->tau_u > 0) || !(p->dt > 0))
        return NULL;
    sodnf_dnf_t *d = calloc(1, sizeof *d);
    if (!d)
        return NULL;
    int n = p->n_som, nc = n / 2 + 1;
    d->n = n;
    d->A_w = p->A_w;
    d->w_inhib = p->w_inhib;
    d->tau_u = p->tau_u;
    d->dt = p->dt;
    d->r = p->r;
    d->q = p->q;
    d->u = fftw_malloc(sizeof(double) * (size_t)n);
    d->f = fftw_malloc(sizeof(double) * (size_t)n);
    d->conv = fftw_malloc(sizeof(double) * (size_t)n);
    d->kernel = fftw_malloc(sizeof(double) * (size_t)n);
    d->what = fftw_malloc(sizeof(fftw_complex) * (size_t)nc);
    d->fhat = fftw_malloc(sizeof(fftw_complex) * (size_t)nc);
    d->fprev = malloc((size_t)n);
    if (!d->u || !d->f || !d->conv || !d->kernel || !d->what || !d->fhat || !d->fprev)
        goto fail;
    /* FFTW_ESTIMATE: no timing-based plan choice, so runs are reproducible;
     * at these sizes the FFT is a few percent of a step anyway. */
    d->plan_kernel = fftw_plan_dft_r2c_1d(n, d->kernel, d->what, FFTW_ESTIMATE);
    d->plan_f = fftw_plan_dft_r2c_1d(n, d->f, d->fhat, FFTW_ESTIMATE);
    d->plan_back = fftw_plan_dft_c2r_1d(n, d->fhat, d->conv, FFTW_ESTIMATE);
    if (!d->plan_kernel || !d->plan_f || !d->plan_back)
        goto fail;
    if (sodnf_dnf_set_sigma(d, n / p->k_sigma_w) < 0)
        goto fail;
    sodnf_dnf_reset(d);
    return d;
fail:
    sodnf_dnf_destroy(d);
    return NULL;
}

/* Shared by sodnf_dnf_convolve and sodnf_dnf_step: d->f holds the signal, d->conv gets
 * the result. */
static void convolve_f(sodnf_dnf_t *d)
{
    int nc = d->n / 2 + 1;
    fftw_execute(d->plan_f);
    double scale = 1.0 / d->n; /* FFTW's transforms are unnormalised */
    for (int k = 0; k < nc; k++) {
        double ar = d->fhat[k][0], ai = d->fhat[k][1];
        double br = d->what[k][0], bi = d->what[k][1];
        d->fhat[k][0] = (ar * br - ai * bi) * scale;
        d->fhat[k][1] = (ar * bi + ai * br) * scale;
    }
    fftw_execute(d->plan_back);
}

void sodnf_dnf_convolve(sodnf_dnf_t *d, const double *f, double *out)
{
    memcpy(d->f, f, sizeof(double) * (size_t)d->n);
    convolve_f(d);
    d->conv_valid = 0; /* conv no longer matches fprev */
    memcpy(out, d->conv, sizeof(double) * (size_t)d->n);
}

void sodnf_dnf_step(sodnf_dnf_t *d, const double *s, sodnf_rng_t *rng)
{
    int n = d->n, same = d->conv_valid;
    for (int i = 0; i < n; i++) {
        unsigned char on = d->u[i] > 0;
        same &= on == d->fprev[i];
        d->fprev[i] = on;
    }
    /* Once a peak has formed its active set rarely changes from one step to
     * the next, and then neither does w (*) f: reuse it (same bits). */
    if (!same) {
        for (int i = 0; i < n; i++)
            d->f[i] = d->fprev[i];
        convolve_f(d);
        d->conv_valid = 1;
    }
    double k = d->dt / d->tau_u;
    for (int i = 0; i < n; i++)
        d->u[i] += k * (-d->u[i] + d->conv[i] + d->r + s[i]);
    if (d->q > 0 && rng) {
        double amp = d->q * sqrt(d->dt);
        for (int i = 0; i < n; i++)
            d->u[i] += amp * sodnf_rng_normal(rng);
    }
}
