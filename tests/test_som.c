/* The ring SOM baseline: it separates clusters, keeps a circle's order on
 * its ring, and refuses what is not a SOM. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/offline/som.h"
#include "sodnf/rng.h"

static int ring_dist(int a, int b, int n)
{
    int d = abs(a - b) % n;
    return d < n - d ? d : n - d;
}

static void test_clusters_apart(void **state)
{
    (void)state;
    enum { K = 4, DIM = 8, N = 800, U = 60 };
    static float x[N * DIM];
    int lab[N], win[N];
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 3);
    for (int t = 0; t < N; t++) {
        lab[t] = (int)sodnf_rng_below(&r, K);
        for (int i = 0; i < DIM; i++) /* cluster k: around the unit vector e_k */
            x[t * DIM + i] = (float)((i == lab[t] ? 1.0 : 0.0) + 0.05 * sodnf_rng_normal(&r));
    }
    sodnf_som_params_t p;
    sodnf_som_params_default(&p, U);
    char err[128];
    assert_int_equal(sodnf_som_ring(&p, x, N, DIM, win, err, sizeof err), 0);
    /* over the last quarter: each cluster's winners within its share of
     * the ring (60 / 4 units, so within 7 of its centre; random winners
     * would spread over all 60), the clusters' centres apart */
    double cx[K] = {0}, cy[K] = {0};
    for (int t = 3 * N / 4; t < N; t++) {
        cx[lab[t]] += cos(2 * M_PI * win[t] / U);
        cy[lab[t]] += sin(2 * M_PI * win[t] / U);
    }
    int centre[K];
    for (int k = 0; k < K; k++)
        centre[k] = ((int)lround(atan2(cy[k], cx[k]) / (2 * M_PI) * U) + U) % U;
    for (int t = 3 * N / 4; t < N; t++)
        assert_true(ring_dist(win[t], centre[lab[t]], U) <= 7);
    for (int a = 0; a < K; a++)
        for (int b = a + 1; b < K; b++)
            assert_true(ring_dist(centre[a], centre[b], U) >= 10);
}

static void test_circle_keeps_its_order(void **state)
{
    (void)state;
    enum { N = 3000, U = 40 };
    static float x[N * 2];
    double phi[N];
    int win[N];
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 5);
    for (int t = 0; t < N; t++) {
        phi[t] = 2 * M_PI * sodnf_rng_uniform(&r);
        x[2 * t] = (float)cos(phi[t]);
        x[2 * t + 1] = (float)sin(phi[t]);
    }
    sodnf_som_params_t p;
    sodnf_som_params_default(&p, U);
    char err[128];
    assert_int_equal(sodnf_som_ring(&p, x, N, 2, win, err, sizeof err), 0);
    /* going once round the circle, the winner goes once round the ring
     * (either way): its steps all have one sign, up to a few ties */
    int steps_pos = 0, steps_neg = 0;
    for (int k = 0; k < 72; k++) {
        double a = 2 * M_PI * k / 72, b = 2 * M_PI * (k + 1) / 72;
        /* the last presentation nearest each angle stands for it */
        int ia = -1, ib = -1;
        double da = 1, db = 1;
        for (int t = N - 600; t < N; t++) {
            double ea = fabs(atan2(sin(phi[t] - a), cos(phi[t] - a)));
            double eb = fabs(atan2(sin(phi[t] - b), cos(phi[t] - b)));
            if (ea < da)
                da = ea, ia = t;
            if (eb < db)
                db = eb, ib = t;
        }
        int d = (win[ib] - win[ia] + U) % U;
        if (d > U / 2)
            d -= U;
        steps_pos += d > 0;
        steps_neg += d < 0;
    }
    int against = steps_pos < steps_neg ? steps_pos : steps_neg;
    if (against > 3)
        fail_msg("the map folds: %d steps one way, %d the other", steps_pos, steps_neg);
    assert_true(steps_pos + steps_neg >= 30);
}

static void test_refusals_and_zero_rows(void **state)
{
    (void)state;
    float x[6] = {0, 0, 1, 0, 0, 1};
    int win[3];
    char err[128];
    sodnf_som_params_t p;
    sodnf_som_params_default(&p, 10);
    assert_int_equal(sodnf_som_ring(&p, x, 3, 2, win, err, sizeof err), 0);
    assert_int_equal(win[0], -1); /* a zero row has no direction */
    assert_true(win[1] >= 0 && win[1] < 10);
    p.units = 1;
    assert_int_equal(sodnf_som_ring(&p, x, 3, 2, win, err, sizeof err), -1);
    assert_non_null(strstr(err, "not a ring SOM"));
    sodnf_som_params_default(&p, 10);
    p.lr_start = 1.5;
    assert_int_equal(sodnf_som_ring(&p, x, 3, 2, win, err, sizeof err), -1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clusters_apart),
        cmocka_unit_test(test_circle_keeps_its_order),
        cmocka_unit_test(test_refusals_and_zero_rows),
    };
    return cmocka_run_group_tests_name("som", tests, NULL, NULL);
}
