/* The online baselines, worked by hand: online k-means's running means,
 * and the Grow When Required network's adaptation, habituation and
 * insertion, with every number derived here from the rules in
 * docs/results.md's description (Marsland et al. 2002). */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/offline/online.h"
#include "sodnf/rng.h"

/* k 2 on the plane: the first two rows start the centres; the third is
 * nearer centre 0, the fourth centre 1; a zero row is skipped; the fifth
 * row, (0.8, 0.6), is nearer centre 0's running mean of e1 and
 * unit(1, 0.1) (cos 0.829) than centre 1's (cos 0.639), the last nearer 1 */
static void test_okmeans_hand_worked(void **state)
{
    (void)state;
    float x[7 * 2] = {1, 0, 0, 1, 1, 0.1f, 0.1f, 1, 0, 0, 0.8f, 0.6f, 0.6f, 0.8f};
    int win[7];
    char err[128];
    assert_int_equal(sodnf_okmeans_run(x, 7, 2, 2, win, err, sizeof err), 0);
    int want[7] = {0, 1, 0, 1, -1, 0, 1};
    assert_memory_equal(win, want, sizeof want);
    /* ... and one row too many for k: k 3 makes the third row a centre */
    assert_int_equal(sodnf_okmeans_run(x, 7, 2, 3, win, err, sizeof err), 0);
    assert_int_equal(win[2], 2);
    assert_int_equal(sodnf_okmeans_run(x, 7, 2, 0, win, err, sizeof err), -1);
    assert_non_null(strstr(err, "k 0"));
}

static double hab(double h, double tau) { return h + tau * 1.05 * (1 - h) - tau; }

/* Rows e1, e2 make nodes 0 and 1 (joined). Then e1 20 times: node 0 wins
 * at distance 0 (activity 1: no insertion), stays e1 and habituates by
 * tau_b, node 1 moves eps_n h1 of the way to e1 each time and habituates
 * by tau_n. Then e3: node 1 is nearer (|w1| < 1), its activity is low but
 * its counter (about 0.15) is above h_T 0.1, so it adapts; e3 again until
 * its counter falls below h_T, when a node is added half way between it
 * and e3. */
static void test_gwr_hand_worked(void **state)
{
    (void)state;
    enum { DIM = 3, N = 40 };
    float x[N * DIM] = {0};
    int rows = 0;
    x[rows++ * DIM + 0] = 1;
    x[rows++ * DIM + 1] = 1;
    for (int k = 0; k < 20; k++)
        x[rows++ * DIM + 0] = 1;
    int e3_from = rows;
    while (rows < N)
        x[rows++ * DIM + 2] = 1;
    sodnf_gwr_params_t p;
    sodnf_gwr_params_default(&p, 8);
    int win[N], nodes = 0;
    float w[8 * DIM];
    char err[128];
    assert_int_equal(sodnf_gwr_run(&p, x, N, DIM, win, w, &nodes, err, sizeof err), 0);
    /* the same by hand */
    double w1[DIM] = {0, 1, 0}, w0[DIM] = {1, 0, 0}, h0 = 1, h1 = 1;
    for (int k = 0; k < 20; k++) {
        for (int i = 0; i < DIM; i++)
            w1[i] += p.eps_n * h1 * ((i == 0) - w1[i]);
        h0 = hab(h0, p.tau_b);
        h1 = hab(h1, p.tau_n);
    }
    assert_true(h1 > p.firing); /* what makes the first e3 adapt, not add */
    int added_at = -1;
    double w2[DIM];
    for (int t = e3_from; t < N && added_at < 0; t++) {
        double d1 = 0;
        for (int i = 0; i < DIM; i++)
            d1 += (w1[i] - (i == 2)) * (w1[i] - (i == 2));
        assert_true(d1 < 2); /* node 1 nearer e3 than node 0 (distance^2 2) */
        assert_true(exp(-sqrt(d1)) < p.activity);
        assert_int_equal(win[t], 1);
        if (h1 < p.firing) {
            for (int i = 0; i < DIM; i++)
                w2[i] = 0.5 * (w1[i] + (i == 2));
            added_at = t;
            break;
        }
        for (int i = 0; i < DIM; i++) {
            w1[i] += p.eps_b * h1 * ((i == 2) - w1[i]);
            w0[i] += p.eps_n * h0 * ((i == 2) - w0[i]);
        }
        h1 = hab(h1, p.tau_b);
        h0 = hab(h0, p.tau_n);
    }
    assert_true(added_at > e3_from); /* adapted first, then grew */
    for (int t = 2; t < e3_from; t++)
        assert_int_equal(win[t], 0);
    assert_int_equal(win[0], 0);
    assert_int_equal(win[1], 1);
    assert_true(nodes >= 3);
    /* node 2's weights as made (the rows after it move it on: recompute
     * nothing, compare the network run only up to the insertion) */
    int upto = added_at + 1;
    assert_int_equal(sodnf_gwr_run(&p, x, upto, DIM, win, w, &nodes, err, sizeof err), 0);
    assert_int_equal(nodes, 3);
    for (int i = 0; i < DIM; i++) {
        assert_close(w[2 * DIM + i], w2[i], 1e-6);
        assert_close(w[1 * DIM + i], w1[i], 1e-6);
        assert_close(w[0 * DIM + i], w0[i], 1e-6);
    }
    /* at most max_nodes: with 2 nothing is ever added */
    sodnf_gwr_params_default(&p, 2);
    assert_int_equal(sodnf_gwr_run(&p, x, N, DIM, win, NULL, &nodes, err, sizeof err), 0);
    assert_int_equal(nodes, 2);
}

/* Clusters far apart in 8 dimensions: the network grows a node or more per
 * cluster, and every cluster's rows in the last quarter are won by nodes
 * no other cluster's rows are won by. A zero row is skipped. */
static void test_gwr_separates_clusters(void **state)
{
    (void)state;
    enum { K = 4, DIM = 8, N = 600 };
    static float x[N * DIM];
    int lab[N], win[N], nodes = 0;
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 5);
    for (int t = 0; t < N; t++) {
        lab[t] = (int)sodnf_rng_below(&r, K);
        for (int i = 0; i < DIM; i++)
            x[t * DIM + i] = (float)((i == lab[t]) + 0.03 * sodnf_rng_normal(&r));
    }
    memset(x + 10 * DIM, 0, sizeof(float) * DIM);
    sodnf_gwr_params_t p;
    sodnf_gwr_params_default(&p, 64);
    char err[128];
    assert_int_equal(sodnf_gwr_run(&p, x, N, DIM, win, NULL, &nodes, err, sizeof err), 0);
    assert_int_equal(win[10], -1);
    assert_true(nodes >= K && nodes <= 64);
    int owner[64];
    for (int j = 0; j < 64; j++)
        owner[j] = -1;
    for (int t = 3 * N / 4; t < N; t++) {
        assert_true(win[t] >= 0 && win[t] < nodes);
        if (owner[win[t]] < 0)
            owner[win[t]] = lab[t];
        assert_int_equal(owner[win[t]], lab[t]);
    }
    p.activity = 1.5;
    assert_int_equal(sodnf_gwr_run(&p, x, N, DIM, win, NULL, &nodes, err, sizeof err), -1);
    assert_non_null(strstr(err, "a_T 1.5"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_okmeans_hand_worked),
        cmocka_unit_test(test_gwr_hand_worked),
        cmocka_unit_test(test_gwr_separates_clusters),
    };
    return cmocka_run_group_tests_name("online", tests, NULL, NULL);
}
