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

/* x *= alpha */
void sodnf_kern_scale(float *x, float alpha, size_t n);

/* The variant the dispatcher picked on this machine, for the benchmark. */
const char *sodnf_kern_variant(void);

#pragma GCC visibility pop

#endif
