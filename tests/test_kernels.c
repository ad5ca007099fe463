/* The private kernels against plain double loops. */
#include "testutil.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kernels.h"

#define N 112 /* 7 x 16 lanes */
#define COLS 11 /* 2 blocks of 4 and a tail of 3 */

static float *vec(int n, unsigned seed)
{
    float *v = aligned_alloc(KERN_ALIGN, sizeof(float) * n);
    srand(seed);
    for (int i = 0; i < n; i++)
        v[i] = (float)rand() / RAND_MAX - 0.5f;
    return v;
}

static void test_dots(void **state)
{
    (void)state;
    float *a = vec(N * COLS, 1), *z = vec(N, 2);
    double out[COLS];
    sodnf_kern_dots(a, N, COLS, z, out);
    for (int j = 0; j < COLS; j++) {
        double ref = 0;
        for (int i = 0; i < N; i++)
            ref += (double)a[j * N + i] * z[i];
        /* float products and lane sums: N * eps_float relative to |a||z| */
        assert_close(out[j], ref, 1e-5);
    }
    /* a column's result does not depend on whether it was in a block of 4 */
    double one;
    sodnf_kern_dots(a + 8 * N, N, 1, z, &one);
    assert_true(one == out[8]);
    sodnf_kern_dots(a + 1 * N, N, 1, z, &one);
    assert_true(one == out[1]);
    free(a);
    free(z);
}

static void test_sums(void **state)
{
    (void)state;
    int n = 64 * 5 + 32; /* the 64-wide loop and its 16-wide tail */
    float *x = vec(n, 3);
    double s = 0, s2 = 0;
    for (int i = 0; i < n; i++) {
        s += x[i];
        s2 += (double)x[i] * x[i];
    }
    assert_close(sodnf_kern_sum(x, n), s, 1e-5);
    assert_close(sodnf_kern_sumsq(x, n), s2, 1e-5);
    free(x);
}

static void test_gather_update(void **state)
{
    (void)state;
    float *c = vec(N, 4), *a = vec(N, 5), *q = vec(N, 6);
    float c0[N], a0[N];
    memcpy(c0, c, sizeof c0);
    memcpy(a0, a, sizeof a0);
    double dq, aa, rdq = 0, raa = 0;
    sodnf_kern_gather(c, 0.25f, a, q, N, &dq, &aa);
    for (int i = 0; i < N; i++) {
        assert_close(c[i], c0[i] + 0.25 * a0[i], 1e-6);
        rdq += (double)a0[i] * q[i];
        raa += (double)a0[i] * a0[i];
    }
    assert_close(dq, rdq, 1e-5);
    assert_close(aa, raa, 1e-5);
    /* the fused drive + update: the dot on the old values (the same bits
     * as sodnf_kern_dots), then the update */
    float *z = vec(N, 10);
    double dz, dref;
    sodnf_kern_dots(a, N, 1, z, &dref);
    sodnf_kern_dot_update(a, z, 0.5f, q, 2.0f, N, &dz);
    assert_true(dz == dref);
    free(z);
    for (int i = 0; i < N; i++)
        assert_close(a[i], (a0[i] + 0.5 * q[i]) * 2, 1e-6);
    sodnf_kern_scale(a, 0.5f, N);
    for (int i = 0; i < N; i++)
        assert_close(a[i], a0[i] + 0.5 * q[i], 1e-6);
    assert_non_null(sodnf_kern_variant());
    free(c);
    free(a);
    free(q);
}

/* four columns at once give what four single gathers give */
static void test_gather4(void **state)
{
    (void)state;
    float *a = vec(4 * N, 7), *q = vec(N, 8), *c1 = vec(N, 9), *c2 = aligned_alloc(KERN_ALIGN, sizeof(float) * N);
    memcpy(c2, c1, sizeof(float) * N);
    float al[4] = {0.5f, -0.25f, 1.5f, 0.125f};
    double dq4[4], aa4[4], dq1, aa1;
    sodnf_kern_gather4(c1, al, a, N, q, N, dq4, aa4);
    for (int k = 0; k < 4; k++) {
        sodnf_kern_gather(c2, al[k], a + k * N, q, N, &dq1, &aa1);
        assert_close(dq4[k], dq1, 1e-6);
        assert_close(aa4[k], aa1, 1e-6);
    }
    for (int i = 0; i < N; i++)
        assert_close(c1[i], c2[i], 1e-6);
    free(a);
    free(q);
    free(c1);
    free(c2);
}

static void test_gram_rows(void **state)
{
    (void)state;
    /* n not a multiple of 8 (the scalar tail); 0, 5, 8 and 19 rows (groups
     * of eight and a partial one), rows out of order and repeated */
    enum { NN = 45 };
    float *G = malloc(sizeof(float) * NN * NN); /* rows at any alignment */
    srand(7);
    for (int i = 0; i < NN * NN; i++)
        G[i] = (float)rand() / RAND_MAX - 0.5f;
    int rows[19];
    double w[19], y[NN];
    for (int k = 0; k < 19; k++) {
        rows[k] = (k * 17 + 3) % NN;
        w[k] = 0.3 + 0.1 * (k % 7) - (k == 4 ? 1.5 : 0);
    }
    int counts[] = {0, 5, 8, 19};
    for (int c = 0; c < 4; c++) {
        int m = counts[c];
        for (int i = 0; i < NN; i++)
            y[i] = 99; /* must be overwritten, not added to */
        sodnf_kern_gram_rows(y, G, NN, rows, w, m);
        for (int i = 0; i < NN; i++) {
            double ref = 0, mag = 0;
            for (int k = 0; k < m; k++) {
                ref += w[k] * (double)G[rows[k] * NN + i];
                mag += fabs(w[k] * G[rows[k] * NN + i]);
            }
            /* w rounded to float, then up to 8 float roundings per group */
            assert_close(y[i], ref, 10 * FLT_EPSILON * mag + 1e-300);
        }
    }
    free(G);
}

static void test_strip_mirror(void **state)
{
    (void)state;
    enum { NN = 13, LO = 2, LEN = 7 };
    double y[NN], y0[NN], a[NN], b[NN], x[NN];
    float yf[NN], yt[NN * NN];
    for (int i = 0; i < NN; i++) {
        y0[i] = y[i] = 0.1 * i - 0.4;
        a[i] = 0.9 + 0.01 * i;
        b[i] = 0.05 * i;
        x[i] = 1.0 - 0.07 * i;
    }
    memset(yt, 0, sizeof yt);
    sodnf_kern_scale_add_t(y + LO, yf + LO, yt + LO * NN, NN, a + LO, b + LO, 0.7, LEN);
    for (int i = LO; i < LO + LEN; i++) {
        double v = a[i] * y0[i] + b[i] * 0.7;
        assert_close(y[i], v, 1e-15);
        assert_true(yf[i] == (float)y[i]);
        assert_true(yt[i * NN] == (float)y[i]);
    }
    for (int i = 0; i < NN * NN; i++)
        if (i % NN != 0 || i / NN < LO || i / NN >= LO + LEN)
            assert_true(yt[i] == 0); /* nothing else is touched */
    memcpy(y, y0, sizeof y);
    sodnf_kern_axpby_t(y, yf, yt, NN, 0.8, -0.3, x, NN);
    for (int i = 0; i < NN; i++) {
        assert_close(y[i], 0.8 * y0[i] - 0.3 * x[i], 1e-15);
        assert_true(yf[i] == (float)y[i] && yt[i * NN] == (float)y[i]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dots),
        cmocka_unit_test(test_sums),
        cmocka_unit_test(test_gather_update),
        cmocka_unit_test(test_gather4),
        cmocka_unit_test(test_gram_rows),
        cmocka_unit_test(test_strip_mirror),
    };
    return cmocka_run_group_tests_name("kernels", tests, NULL, NULL);
}
