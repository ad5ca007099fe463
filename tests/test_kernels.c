/* The private kernels against plain double loops. */
#include "testutil.h"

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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_dots),
        cmocka_unit_test(test_sums),
        cmocka_unit_test(test_gather_update),
        cmocka_unit_test(test_gather4),
    };
    return cmocka_run_group_tests_name("kernels", tests, NULL, NULL);
}
