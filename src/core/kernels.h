#ifndef SODNF_KERNELS_H
#define SODNF_KERNELS_H
/*
 * The memory-bound loops of the engine, private to the library.
 *
 * Vectors are float32, 64-byte aligned, and their length n is a multiple of
 * KERN_LANES (callers pad with zeros). Every function fixes its order of
 * summation in the source (KERN_LANES independent lanes, then a fixed tree),
 * so results are the same on every run. The AVX2 variant contracts a*b+c
 * into FMA (about 20 % faster on the step), so it differs in the last bits
 * from the portable one: build with -DSODNF_NO_CLONES where bit-identical
 * results across different CPUs matter more than speed.
 */
#include <stddef.h>

/* not part of the shared library's interface */
#pragma GCC visibility push(hidden)

#define KERN_LANES 16
#define KERN_ALIGN 64

/* out[j] = sum_i a[j*stride + i] * z[i] for j < ncols. */
void sodnf_kern_dots(const float *a, size_t stride, int ncols, const float *z, double *out);

/* sum of x[0..n): the benchmark's floor, one streaming read. */
double sodnf_kern_sum(const float *x, size_t n);

/* sum of x[i]^2. */
double sodnf_kern_sumsq(const float *x, size_t n);

/* One read of an active column a: c += alpha a, and returns a.q in *dq and
 * a.a in *aa (what the Hebbian renormalisation needs, without a second read). */
void sodnf_kern_gather(float *c, float alpha, const float *a, const float *q, size_t n, double *dq,
                 double *aa);

/* sodnf_kern_gather for the four columns a, a + stride, a + 2 stride, a + 3
 * stride at once (c is read and written once for the four). */
void sodnf_kern_gather4(float *c, const float *alpha, const float *a, size_t stride, const float *q,
                  size_t n, double *dq, double *aa);

/* *out = a.z on a's old values, then a = (a + g q) * inv: the drive and the
 * Hebbian update of an active column in one pass over it. The dot is the
 * same bits as sodnf_kern_dots gives. */
void sodnf_kern_dot_update(float *a, const float *z, float g, const float *q, float inv, size_t n,
                     double *out);

/* out[j] = sum_i a[j*stride + i] * z[i] for j < ncols, products and sums
 * in double (slower than sodnf_kern_dots; for exact Gram refreshes). */
void sodnf_kern_dots_exact(const float *a, size_t stride, int ncols, const float *z, double *out);
/* The same for the four vectors z, z + stride, z + 2 stride, z + 3 stride
 * in one pass over a; out holds 4 rows of ncols. */
void sodnf_kern_dots_exact4(const float *a, size_t stride, int ncols, const float *z, double *out);

/* y[i] = sum_k w[k] G[rows[k] n + i] for i < n (the step's G w), G in
 * single precision: rows summed in float in groups of eight (k in
 * order), each group's sum added in double; nrows 0 gives y = 0. */
void sodnf_kern_gram_rows(double *y, const float *G, size_t n, const int *rows, const double *w,
                          int nrows);
/* The Gram matrix's updates of one row strip, y in double, its float copy
 * yf, and the float mirror yt[i * tstride] (the symmetric entry: the
 * double is kept as its upper triangle only):
 * y[i] = a[i] y[i] + b[i] c, and y[i] = a y[i] + b x[i]; yf[i] = yt[i tstride] = y[i]. */
void sodnf_kern_scale_add_t(double *y, float *yf, float *yt, size_t tstride, const double *a,
                            const double *b, double c, size_t n);
void sodnf_kern_axpby_t(double *y, float *yf, float *yt, size_t tstride, double a, double b,
                        const double *x, size_t n);
/* The Gram-space drive of every neuron (docs/performance.md):
 * s[i] = gam_i p0_i + del_i qq - g (gam_i (gw_i + p0_i D) + del_i EqD);
 * returns sum s[i]. */
double sodnf_kern_gram_drive(double *s, const double *gam, const double *del, const double *p0,
                             const double *gw, double D, double EqD, double qq, double g,
                             size_t n);
/* a = g a + d q, computed in double, stored as float */
void sodnf_kern_combine(float *a, double g, double d, const float *q, size_t n);

/* x *= alpha */
void sodnf_kern_scale(float *x, float alpha, size_t n);

/* The variant the dispatcher picked on this machine, for the benchmark. */
const char *sodnf_kern_variant(void);

#pragma GCC visibility pop

#endif
