/*
 * The novelty baselines against hand-worked values (2-D) and against a
 * direct computation in 3-D: the covariance, Ledoit and Wolf's share from
 * its definition (explicit matrices, not the expansion the library uses)
 * and the inverse by the adjugate.
 */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/offline/novelty_baselines.h"
#include "sodnf/rng.h"

static void test_hand_worked_2d(void **state)
{
    (void)state;
    /* unit already, but given at other lengths: the baselines normalise */
    const float train[] = {2, 0, 0.8f, 0.6f, 0, 3, -0.6f, 0.8f};
    const int cls[] = {0, 0, 1, 1};
    const float test[] = {0.6f, 0.8f, 1.2f, 1.6f};
    double s[4][2];
    double *const out[4] = {s[0], s[1], s[2], s[3]};
    char err[256];
    assert_int_equal(sodnf_novelty_baselines(train, cls, 4, 2, test, 2, 2, out, err, sizeof err), 0);
    for (int q = 0; q < 2; q++) {
        /* cosines 0.6, 0.96, 0.8, 0.28 */
        assert_close(s[SODNF_NOVB_NN1][q], 0.04, 1e-6);
        assert_close(s[SODNF_NOVB_NN5][q], 1 - 2.64 / 4, 1e-6); /* fewer than five: all four */
        /* class 0's mean (0.9, 0.3), direction / sqrt(0.9) */
        assert_close(s[SODNF_NOVB_CLASS_MEAN][q], 1 - (0.6 * 0.9 + 0.8 * 0.3) / sqrt(0.9), 1e-6);
        /* within-class scatter 0.05 I (no shrinkage to do): |(-0.3, 0.5)|^2 / 0.05 */
        assert_close(s[SODNF_NOVB_MAHALANOBIS][q], 0.34 / 0.05, 1e-5);
    }
    assert_string_equal(sodnf_novb_name(SODNF_NOVB_MAHALANOBIS), "mahalanobis");
    assert_null(sodnf_novb_name(SODNF_NOVB_METHODS));
}

static double det3(const double m[9])
{
    return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

static void test_against_direct_3d(void **state)
{
    (void)state;
    enum { N = 30, Q = 12, D = 3, C = 3 };
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 21);
    float train[N * D], test[Q * D];
    int cls[N];
    for (int i = 0; i < N; i++) {
        cls[i] = i % C;
        for (int k = 0; k < D; k++) /* anisotropic clusters: real shrinkage */
            train[i * D + k] = (float)((k == cls[i] ? 2.0 : 0.3) + (0.2 + 0.3 * k) * sodnf_rng_normal(&r));
    }
    for (int i = 0; i < Q * D; i++)
        test[i] = (float)sodnf_rng_normal(&r);
    double s[4][Q];
    double *const out[4] = {s[0], s[1], s[2], s[3]};
    char err[256];
    assert_int_equal(sodnf_novelty_baselines(train, cls, N, C, test, Q, D, out, err, sizeof err), 0);
    /* the direct computation */
    double u[N][D], t[Q][D], mean[C][D] = {{0}}, cnt[C] = {0};
    for (int i = 0; i < N; i++) {
        double n = sqrt(train[i * D] * train[i * D] + train[i * D + 1] * train[i * D + 1] +
                        train[i * D + 2] * (double)train[i * D + 2]);
        for (int k = 0; k < D; k++) {
            u[i][k] = train[i * D + k] / n;
            mean[cls[i]][k] += u[i][k];
        }
        cnt[cls[i]]++;
    }
    for (int c = 0; c < C; c++)
        for (int k = 0; k < D; k++)
            mean[c][k] /= cnt[c];
    for (int q = 0; q < Q; q++) {
        double n = 0;
        for (int k = 0; k < D; k++)
            n += test[q * D + k] * (double)test[q * D + k];
        for (int k = 0; k < D; k++)
            t[q][k] = test[q * D + k] / sqrt(n);
    }
    double S[9] = {0};
    for (int i = 0; i < N; i++)
        for (int a = 0; a < D; a++)
            for (int b = 0; b < D; b++)
                S[a * D + b] += (u[i][a] - mean[cls[i]][a]) * (u[i][b] - mean[cls[i]][b]) / N;
    double mu = (S[0] + S[4] + S[8]) / D, delta2 = 0, beta2 = 0;
    for (int a = 0; a < D; a++)
        for (int b = 0; b < D; b++)
            delta2 += pow(S[a * D + b] - (a == b ? mu : 0), 2) / D;
    for (int i = 0; i < N; i++)
        for (int a = 0; a < D; a++)
            for (int b = 0; b < D; b++) {
                double za = u[i][a] - mean[cls[i]][a], zb = u[i][b] - mean[cls[i]][b];
                beta2 += pow(za * zb - S[a * D + b], 2) / ((double)N * N * D);
            }
    double sh = beta2 < delta2 ? beta2 / delta2 : 1, Sg[9], inv[9];
    assert_true(sh > 0.01 && sh < 0.99); /* a case that shrinks, not one of the ends */
    for (int k = 0; k < 9; k++)
        Sg[k] = (1 - sh) * S[k] + (k % 4 == 0 ? sh * mu : 0);
    double det = det3(Sg);
    for (int a = 0; a < D; a++)
        for (int b = 0; b < D; b++) {
            /* the adjugate: cofactor (b, a) */
            int r0 = (b + 1) % 3, r1 = (b + 2) % 3, c0 = (a + 1) % 3, c1 = (a + 2) % 3;
            inv[a * D + b] = (Sg[r0 * D + c0] * Sg[r1 * D + c1] - Sg[r0 * D + c1] * Sg[r1 * D + c0]) / det;
        }
    for (int q = 0; q < Q; q++) {
        double best = -2, md = INFINITY, cos[N];
        for (int i = 0; i < N; i++)
            cos[i] = t[q][0] * u[i][0] + t[q][1] * u[i][1] + t[q][2] * u[i][2];
        /* the five largest by a full sort */
        for (int i = 0; i < N; i++)
            for (int j = i + 1; j < N; j++)
                if (cos[j] > cos[i]) {
                    double x = cos[i];
                    cos[i] = cos[j];
                    cos[j] = x;
                }
        for (int c = 0; c < C; c++) {
            double mn = sqrt(mean[c][0] * mean[c][0] + mean[c][1] * mean[c][1] + mean[c][2] * mean[c][2]);
            double cs = (t[q][0] * mean[c][0] + t[q][1] * mean[c][1] + t[q][2] * mean[c][2]) / mn;
            best = cs > best ? cs : best;
            double z[3] = {t[q][0] - mean[c][0], t[q][1] - mean[c][1], t[q][2] - mean[c][2]}, m2 = 0;
            for (int a = 0; a < D; a++)
                for (int b = 0; b < D; b++)
                    m2 += z[a] * inv[a * D + b] * z[b];
            md = m2 < md ? m2 : md;
        }
        assert_close(s[SODNF_NOVB_NN1][q], 1 - cos[0], 1e-6);
        assert_close(s[SODNF_NOVB_NN5][q], 1 - (cos[0] + cos[1] + cos[2] + cos[3] + cos[4]) / 5, 1e-6);
        assert_close(s[SODNF_NOVB_CLASS_MEAN][q], 1 - best, 1e-6);
        assert_close(s[SODNF_NOVB_MAHALANOBIS][q], md, 1e-6 * md);
    }
}

static void test_refusals(void **state)
{
    (void)state;
    const float same[] = {1, 0, 1, 0};
    const int cls[] = {0, 0}, bad[] = {0, 2};
    double s[4][1];
    double *const out[4] = {s[0], s[1], s[2], s[3]};
    char err[256];
    assert_int_equal(sodnf_novelty_baselines(same, cls, 2, 1, same, 1, 2, out, err, sizeof err), -1);
    assert_non_null(strstr(err, "no spread"));
    assert_int_equal(sodnf_novelty_baselines(same, bad, 2, 2, same, 1, 2, out, err, sizeof err), -1);
    assert_non_null(strstr(err, "class 2"));
    assert_int_equal(sodnf_novelty_baselines(same, cls, 0, 1, same, 1, 2, out, err, sizeof err), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_worked_2d),
        cmocka_unit_test(test_against_direct_3d),
        cmocka_unit_test(test_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
