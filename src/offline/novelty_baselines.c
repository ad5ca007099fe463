/*
 * The novelty baselines (include/sodnf/offline/novelty_baselines.h):
 * nearest neighbours, class means and class-conditional Gaussians with a
 * shrunk shared covariance, on unit vectors.
 */
#include "sodnf/offline/novelty_baselines.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const names[SODNF_NOVB_METHODS] = {"nn1", "nn5", "class_mean", "mahalanobis"};

const char *sodnf_novb_name(int m) { return m >= 0 && m < SODNF_NOVB_METHODS ? names[m] : NULL; }

/* x (n x dim) as unit rows into u; a zero row stays zero */
static void unit_rows(const float *x, int n, int dim, double *u)
{
    for (int i = 0; i < n; i++) {
        double s = 0;
        for (int k = 0; k < dim; k++)
            s += (double)x[(size_t)i * dim + k] * x[(size_t)i * dim + k];
        s = s > 0 ? 1 / sqrt(s) : 0;
        for (int k = 0; k < dim; k++)
            u[(size_t)i * dim + k] = x[(size_t)i * dim + k] * s;
    }
}

static double dot(const double *a, const double *b, int dim)
{
    double s = 0;
    for (int k = 0; k < dim; k++)
        s += a[k] * b[k];
    return s;
}

/* In place: a (d x d, symmetric positive definite) into its lower
 * Cholesky factor. 0, or -1 if it is not positive definite. */
static int cholesky(double *a, int d)
{
    for (int j = 0; j < d; j++) {
        double s = a[(size_t)j * d + j];
        for (int k = 0; k < j; k++)
            s -= a[(size_t)j * d + k] * a[(size_t)j * d + k];
        if (!(s > 0))
            return -1;
        double l = sqrt(s);
        a[(size_t)j * d + j] = l;
        for (int i = j + 1; i < d; i++) {
            double t = a[(size_t)i * d + j];
            for (int k = 0; k < j; k++)
                t -= a[(size_t)i * d + k] * a[(size_t)j * d + k];
            a[(size_t)i * d + j] = t / l;
        }
    }
    return 0;
}

/* |L^-1 v|^2: v' Sigma^-1 v for Sigma = L L' (y scratch, d) */
static double solve_norm2(const double *L, const double *v, double *y, int d)
{
    double s = 0;
    for (int i = 0; i < d; i++) {
        double t = v[i];
        for (int k = 0; k < i; k++)
            t -= L[(size_t)i * d + k] * y[k];
        y[i] = t / L[(size_t)i * d + i];
        s += y[i] * y[i];
    }
    return s;
}

/* The shared within-class covariance of the unit training rows, shrunk
 * towards mu I (mu = its mean eigenvalue) by Ledoit and Wolf's estimate
 * of the best share, into sigma (d x d). 0, or -1 if it has no spread. */
static int shrunk_covariance(const double *u, const int *cls, int n, const double *mean, int d, double *sigma,
                             double *z)
{
    memset(sigma, 0, sizeof(double) * (size_t)d * (size_t)d);
    for (int i = 0; i < n; i++) {
        const double *m = mean + (size_t)cls[i] * d;
        for (int k = 0; k < d; k++)
            z[k] = u[(size_t)i * d + k] - m[k];
        for (int a = 0; a < d; a++)
            for (int b = 0; b <= a; b++)
                sigma[(size_t)a * d + b] += z[a] * z[b] / n;
    }
    for (int a = 0; a < d; a++)
        for (int b = 0; b < a; b++)
            sigma[(size_t)b * d + a] = sigma[(size_t)a * d + b];
    double mu = 0, s2 = 0;
    for (int a = 0; a < d; a++)
        mu += sigma[(size_t)a * d + a] / d;
    if (!(mu > 0))
        return -1;
    for (int a = 0; a < d; a++)
        for (int b = 0; b < d; b++) {
            double x = sigma[(size_t)a * d + b] - (a == b ? mu : 0);
            s2 += x * x;
        }
    double delta2 = s2 / d, beta2 = 0, snorm2 = 0;
    for (size_t k = 0; k < (size_t)d * d; k++)
        snorm2 += sigma[k] * sigma[k];
    /* mean over the rows of |z z' - S|_F^2 = |z|^4 - 2 z'Sz + |S|_F^2 */
    for (int i = 0; i < n; i++) {
        const double *m = mean + (size_t)cls[i] * d;
        double zz = 0, zsz = 0;
        for (int k = 0; k < d; k++) {
            z[k] = u[(size_t)i * d + k] - m[k];
            zz += z[k] * z[k];
        }
        for (int a = 0; a < d; a++)
            zsz += z[a] * dot(sigma + (size_t)a * d, z, d);
        beta2 += (zz * zz - 2 * zsz + snorm2) / ((double)n * n * d);
    }
    double shrink = delta2 > 0 ? (beta2 < delta2 ? beta2 / delta2 : 1) : 1;
    for (int a = 0; a < d; a++)
        for (int b = 0; b < d; b++)
            sigma[(size_t)a * d + b] = (1 - shrink) * sigma[(size_t)a * d + b] + (a == b ? shrink * mu : 0);
    return 0;
}

int sodnf_novelty_baselines(const float *train, const int *cls, int n_train, int n_class, const float *test,
                            int n_test, int dim, double *const score[SODNF_NOVB_METHODS], char *err, size_t errlen)
{
    if (n_train < 1 || n_class < 1 || dim < 1 || n_test < 0) {
        snprintf(err, errlen, "novelty baselines: %d training vectors of %d classes, dimension %d", n_train, n_class,
                 dim);
        return -1;
    }
    for (int i = 0; i < n_train; i++)
        if (cls[i] < 0 || cls[i] >= n_class) {
            snprintf(err, errlen, "novelty baselines: training vector %d has class %d (of %d)", i, cls[i], n_class);
            return -1;
        }
    int rc = -1;
    size_t d = (size_t)dim;
    double *u = malloc(sizeof(double) * (size_t)n_train * d), *t = malloc(sizeof(double) * ((size_t)n_test + 1) * d);
    double *mean = calloc((size_t)n_class * d, sizeof(double)), *dir = malloc(sizeof(double) * (size_t)n_class * d);
    double *sigma = malloc(sizeof(double) * d * d), *z = malloc(sizeof(double) * d), *y = malloc(sizeof(double) * d);
    int *count = calloc((size_t)n_class, sizeof(int));
    if (!u || !t || !mean || !dir || !sigma || !z || !y || !count) {
        snprintf(err, errlen, "novelty baselines: out of memory (%d x %d)", n_train, dim);
        goto done;
    }
    unit_rows(train, n_train, dim, u);
    unit_rows(test, n_test, dim, t);
    for (int i = 0; i < n_train; i++) {
        count[cls[i]]++;
        for (size_t k = 0; k < d; k++)
            mean[(size_t)cls[i] * d + k] += u[(size_t)i * d + k];
    }
    for (int c = 0; c < n_class; c++) {
        double s = 0;
        for (size_t k = 0; k < d; k++) {
            if (count[c])
                mean[(size_t)c * d + k] /= count[c];
            s += mean[(size_t)c * d + k] * mean[(size_t)c * d + k];
        }
        s = s > 0 ? 1 / sqrt(s) : 0;
        for (size_t k = 0; k < d; k++)
            dir[(size_t)c * d + k] = mean[(size_t)c * d + k] * s;
    }
    if (shrunk_covariance(u, cls, n_train, mean, dim, sigma, z) < 0 || cholesky(sigma, dim) < 0) {
        snprintf(err, errlen, "novelty baselines: the training vectors have no spread within their classes");
        goto done;
    }
    for (int q = 0; q < n_test; q++) {
        const double *x = t + (size_t)q * d;
        /* the five largest cosines, kept sorted (largest first) */
        double top[5];
        int nt = 0;
        for (int i = 0; i < n_train; i++) {
            double c = dot(x, u + (size_t)i * d, dim);
            int j = nt < 5 ? nt++ : 5;
            if (j == 5 && c <= top[4])
                continue;
            if (j == 5)
                j = 4;
            while (j > 0 && top[j - 1] < c) {
                top[j] = top[j - 1];
                j--;
            }
            top[j] = c;
        }
        double s5 = 0;
        for (int j = 0; j < nt; j++)
            s5 += top[j];
        score[SODNF_NOVB_NN1][q] = 1 - top[0];
        score[SODNF_NOVB_NN5][q] = 1 - s5 / nt;
        double best = -2, md = INFINITY;
        for (int c = 0; c < n_class; c++) {
            if (!count[c])
                continue;
            double cs = dot(x, dir + (size_t)c * d, dim);
            best = cs > best ? cs : best;
            for (size_t k = 0; k < d; k++)
                z[k] = x[k] - mean[(size_t)c * d + k];
            double m2 = solve_norm2(sigma, z, y, dim);
            md = m2 < md ? m2 : md;
        }
        score[SODNF_NOVB_CLASS_MEAN][q] = 1 - best;
        score[SODNF_NOVB_MAHALANOBIS][q] = md;
    }
    rc = 0;
done:
    free(u);
    free(t);
    free(mean);
    free(dir);
    free(sigma);
    free(z);
    free(y);
    free(count);
    return rc;
}
