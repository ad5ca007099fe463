#include "testutil.h"

#include <math.h>
#include <stdlib.h>

#include "sodnf/offline/group.h"
#include "sodnf/rng.h"

#define N 600

typedef struct {
    int n, pop[4000], valid[4000];
    double centre[4000];
} track_t;

/* populations presented in turn; population i's centre mu[i] + sd[i] N(0,1),
 * or with seed 0 mu[i] + sd[i] times a fixed symmetric pattern (exact
 * quantiles: over 20 positions the IQR is 1.2 sd and the centre mu) */
static void make(track_t *t, int npop, int rounds, const double *mu, const double *sd, unsigned seed)
{
    sodnf_rng_t r;
    sodnf_rng_seed(&r, seed);
    t->n = 0;
    for (int k = 0; k < rounds; k++)
        for (int i = 0; i < npop; i++) {
            t->pop[t->n] = i;
            t->valid[t->n] = 1;
            static const double pat[10] = {-1.5, -1, -0.6, -0.3, -0.1, 0.1, 0.3, 0.6, 1, 1.5};
            double z = seed ? sodnf_rng_normal(&r) : pat[(k * 3 + i) % 10];
            t->centre[t->n] = fmod(mu[i] + sd[i] * z + 10 * N, N);
            t->n++;
        }
}

static void analyse(track_t *t, int npop, sodnf_group_result_t *r)
{
    sodnf_group_params_t p;
    sodnf_group_params_default(&p);
    assert_int_equal(sodnf_group_alloc(r, npop), 0);
    sodnf_group_input_t in = {t->n, t->pop, t->valid, t->centre, npop, N};
    assert_int_equal(sodnf_group_analyse(&p, &in, r, NULL, NULL), 0);
}

static track_t T;

static void test_far_apart_are_separate(void **state)
{
    (void)state;
    double mu[] = {100, 400}, sd[] = {3, 3};
    make(&T, 2, 50, mu, sd, 1);
    sodnf_group_result_t r;
    analyse(&T, 2, &r);
    assert_int_equal(r.ngroups, 2);
    assert_false(r.pops[0].ignored || r.pops[1].ignored);
    assert_close(r.pops[0].median, 100, 2);
    assert_close(r.pops[1].median, 400, 2);
    /* IQR of a normal: 1.349 sd */
    assert_close(r.pops[0].iqr, 1.349 * 3, 2);
    assert_close(r.success, 1, 0);
    assert_true(r.success_ok && r.disp_ok);
    int crit_sep[] = {0, 1}, crit_same[] = {0, 0}, exact;
    assert_close(sodnf_group_agreement(&r, crit_sep, &exact), 1, 0);
    assert_true(exact);
    assert_close(sodnf_group_agreement(&r, crit_same, &exact), 0, 0);
    assert_false(exact);
    sodnf_group_free(&r);
}

static void test_overlapping_are_grouped(void **state)
{
    (void)state;
    double mu[] = {200, 202}, sd[] = {4, 4};
    make(&T, 2, 50, mu, sd, 2);
    sodnf_group_result_t r;
    analyse(&T, 2, &r);
    assert_int_equal(r.ngroups, 1);
    assert_int_equal(r.pops[0].group, r.pops[1].group);
    sodnf_group_free(&r);
}

static void test_chain_is_one_group(void **state)
{
    (void)state;
    /* widths 4.8 = eta: a~b and b~c (3 apart) overlap, a and c (6 apart)
     * do not: one group by transitivity */
    double mu[] = {100, 103, 106}, sd[] = {4, 4, 4};
    make(&T, 3, 60, mu, sd, 0);
    sodnf_group_result_t r;
    analyse(&T, 3, &r);
    assert_true(r.separated[0 * 3 + 2]);  /* a and c are apart */
    assert_false(r.separated[0 * 3 + 1]); /* a~b */
    assert_false(r.separated[1 * 3 + 2]); /* b~c */
    assert_int_equal(r.ngroups, 1);
    sodnf_group_free(&r);
}

static void test_dispersed_population_ignored(void **state)
{
    (void)state;
    double mu[] = {50, 200, 350, 500}, sd[] = {2, 2, 2, 150};
    make(&T, 4, 60, mu, sd, 4);
    sodnf_group_result_t r;
    analyse(&T, 4, &r);
    assert_true(r.pops[3].ignored);
    assert_int_equal(r.pops[3].group, -1);
    for (int i = 0; i < 3; i++)
        assert_false(r.pops[i].ignored);
    assert_int_equal(r.ngroups, 3);
    int crit[] = {0, 1, 2, 3}, exact;
    assert_close(sodnf_group_agreement(&r, crit, &exact), 1, 0);
    assert_false(exact); /* one population was ignored */
    sodnf_group_free(&r);
}

static void test_wrap_point(void **state)
{
    (void)state;
    double mu[] = {0, 300}, sd[] = {3, 3};
    make(&T, 2, 50, mu, sd, 5);
    sodnf_group_result_t r;
    analyse(&T, 2, &r);
    /* centred on 0 (or 600): not on the far side of the ring */
    double c = r.pops[0].centre;
    assert_true(c < 5 || c > 595);
    assert_true(r.pops[0].median < 5 || r.pops[0].median > 595);
    assert_close(r.pops[0].iqr, 1.349 * 3, 2); /* not ~600 */
    assert_true(r.pops[0].qdist < 10);
    assert_int_equal(r.ngroups, 2);
    sodnf_group_free(&r);
}

static void test_quantiles_and_success(void **state)
{
    (void)state;
    double x[] = {598, 599, 0, 1, 2}, s[5], q[] = {0, 0.5, 1}, out[3];
    sodnf_group_circular_quantiles(x, 5, 600, q, 3, out, s);
    assert_close(fmod(out[1] + 600, 600), 0, 1e-9);
    assert_close(out[2] - out[0], 4, 1e-9);
    /* invalid centroids count against success and add no positions */
    double mu[] = {100, 400}, sd[] = {3, 3};
    make(&T, 2, 50, mu, sd, 6);
    for (int t = 0; t < T.n; t += 2)
        T.valid[t] = 0;
    sodnf_group_result_t r;
    analyse(&T, 2, &r);
    assert_close(r.success, 0.5, 1e-12);
    assert_false(r.success_ok); /* default success_rate 0.7 */
    assert_int_equal(r.pops[0].count, 0);
    assert_true(r.pops[0].ignored);
    sodnf_group_free(&r);
    /* bad input refused */
    sodnf_group_params_t p;
    sodnf_group_params_default(&p);
    sodnf_group_alloc(&r, 2);
    T.pop[3] = 7;
    sodnf_group_input_t in = {T.n, T.pop, T.valid, T.centre, 2, N};
    assert_int_equal(sodnf_group_analyse(&p, &in, &r, NULL, NULL), -1);
    sodnf_group_free(&r);
}

/* The analysis as the thesis states it, every pair at every evaluation
 * (O(n P^2)), written here independently: the library's lazy version
 * must make the same decisions on random tables. */
static double rdiff(double a, double b, double n)
{
    double d = fmod(b - a, n);
    if (d > n / 2)
        d -= n;
    if (d < -n / 2)
        d += n;
    return d;
}

static void direct(const sodnf_group_params_t *p, const sodnf_group_input_t *in, uint8_t *sep, int *stable_end)
{
    int P = in->npop, Q = p->Q_window, W = p->eval_window;
    double NN = in->field_size, qs[2] = {(1 - p->p) / 2, (1 + p->p) / 2};
    double *ring = calloc((size_t)P * Q, sizeof(double)), scratch[64], qd[64], ce[64];
    int cnt[64] = {0}, def[64] = {0}, st[64] = {0};
    int *hist = calloc((size_t)P * P * W, sizeof(int)), *hn = calloc((size_t)P * P, sizeof(int)),
        *hp = calloc((size_t)P * P, sizeof(int));
    assert_true(P <= 64 && Q <= 64);
    for (int t = 0; t < in->n; t++) {
        int i = in->pop[t];
        if (i < 0 || !in->valid[t])
            continue;
        ring[i * Q + cnt[i] % Q] = in->centre[t];
        cnt[i]++;
        int m = cnt[i] < Q ? cnt[i] : Q;
        if (m >= 2) {
            double out[2];
            sodnf_group_circular_quantiles(ring + i * Q, m, NN, qs, 2, out, scratch);
            qd[i] = out[1] - out[0];
            ce[i] = fmod(fmod((out[0] + out[1]) / 2, NN) + NN, NN);
            def[i] = 1;
        }
        int nd = 0;
        double mean = 0, var = 0;
        for (int k = 0; k < P; k++)
            if (def[k]) {
                nd++;
                mean += qd[k];
            }
        if (!nd)
            continue;
        mean /= nd;
        for (int k = 0; k < P; k++)
            if (def[k])
                var += (qd[k] - mean) * (qd[k] - mean);
        double lim = mean + p->k_disp * (nd > 1 ? sqrt(var / nd) : 0);
        for (int k = 0; k < P; k++)
            if (def[k])
                st[k] = qd[k] <= lim + 1e-12;
        for (int a = 0; a < P; a++)
            for (int b = a + 1; b < P; b++)
                if (def[a] && def[b] && st[a] && st[b]) {
                    int idx = a * P + b;
                    hist[idx * W + hp[idx]] = fabs(rdiff(ce[a], ce[b], NN)) >= p->k_eta * (qd[a] + qd[b]) / 2;
                    hp[idx] = (hp[idx] + 1) % W;
                    hn[idx] += hn[idx] < W;
                }
    }
    for (int a = 0; a < P; a++) {
        stable_end[a] = def[a] && st[a];
        for (int b = a + 1; b < P; b++) {
            int idx = a * P + b, ap = 0;
            for (int k = 0; k < hn[idx]; k++)
                ap += hist[idx * W + k];
            sep[a * P + b] = sep[b * P + a] = hn[idx] == 0 || ap >= p->th_eval_window * hn[idx];
        }
    }
    free(ring);
    free(hist);
    free(hn);
    free(hp);
}

static void test_lazy_equals_direct(void **state)
{
    (void)state;
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 5);
    for (int trial = 0; trial < 40; trial++) {
        int P = 2 + (int)sodnf_rng_below(&r, 30), n = 50 + (int)sodnf_rng_below(&r, 400);
        double NN = 512;
        int *pop = malloc(sizeof(int) * (size_t)n), *valid = malloc(sizeof(int) * (size_t)n);
        double *centre = malloc(sizeof(double) * (size_t)n), *mu = malloc(sizeof(double) * (size_t)P);
        for (int k = 0; k < P; k++)
            mu[k] = sodnf_rng_uniform(&r) * NN;
        for (int t = 0; t < n; t++) {
            pop[t] = (int)sodnf_rng_below(&r, (uint64_t)P + 1) - 1; /* some unlabelled */
            valid[t] = sodnf_rng_uniform(&r) < 0.9;
            double sd = pop[t] >= 0 ? 2 + 40 * (double)(pop[t] % 5) : 10;
            centre[t] = fmod(fmod((pop[t] >= 0 ? mu[pop[t]] : 0) + sd * sodnf_rng_normal(&r), NN) + NN, NN);
        }
        sodnf_group_params_t gp;
        sodnf_group_params_default(&gp);
        gp.Q_window = 4 + (int)sodnf_rng_below(&r, 20);
        gp.eval_window = 1 + (int)sodnf_rng_below(&r, 30);
        sodnf_group_input_t in = {n, pop, valid, centre, P, (int)NN};
        sodnf_group_result_t res;
        assert_int_equal(sodnf_group_alloc(&res, P), 0);
        assert_int_equal(sodnf_group_analyse(&gp, &in, &res, NULL, NULL), 0);
        uint8_t sep[64 * 64];
        int se[64];
        direct(&gp, &in, sep, se);
        for (int a = 0; a < P; a++) {
            assert_int_equal(res.pops[a].stable_end, se[a]);
            for (int b = 0; b < P; b++)
                if (a != b && res.separated[a * P + b] != sep[a * P + b])
                    fail_msg("trial %d (P %d, n %d): pair %d,%d separated %d, direct %d", trial, P, n, a, b,
                             res.separated[a * P + b], sep[a * P + b]);
        }
        sodnf_group_free(&res);
        free(pop), free(valid), free(centre), free(mu);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_far_apart_are_separate), cmocka_unit_test(test_overlapping_are_grouped),
        cmocka_unit_test(test_chain_is_one_group),     cmocka_unit_test(test_dispersed_population_ignored),
        cmocka_unit_test(test_wrap_point),             cmocka_unit_test(test_quantiles_and_success),
        cmocka_unit_test(test_lazy_equals_direct),
    };
    return cmocka_run_group_tests_name("group", tests, NULL, NULL);
}
