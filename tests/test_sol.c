#include "testutil.h"

#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "sodnf/sol.h"

#define NOBS 37 /* not a multiple of 16: padding must stay zero */
#define NSOM 23

typedef struct {
    sodnf_sol_t *s;
    float *q; /* padded, aligned */
    sodnf_rng_t r;
} fx_t;

static int setup(void **state)
{
    fx_t *f = calloc(1, sizeof *f);
    f->s = sodnf_sol_create(NOBS, NSOM);
    sodnf_rng_seed(&f->r, 11);
    sodnf_sol_init_uniform(f->s, &f->r);
    f->q = aligned_alloc(64, 64 * 4);
    memset(f->q, 0, 64 * 4);
    double n = 0;
    for (int i = 0; i < NOBS; i++) {
        f->q[i] = (float)sin(0.3 * i + 1);
        n += f->q[i] * f->q[i];
    }
    for (int i = 0; i < NOBS; i++)
        f->q[i] /= (float)sqrt(n);
    *state = f;
    return f->s ? 0 : -1;
}

static int teardown(void **state)
{
    fx_t *f = *state;
    sodnf_sol_destroy(f->s);
    free(f->q);
    free(f);
    return 0;
}

static double col_norm(const sodnf_sol_t *s, int j)
{
    double n = 0;
    for (int i = 0; i < sodnf_sol_n_obs(s); i++)
        n += (double)sodnf_sol_column(s, j)[i] * sodnf_sol_column(s, j)[i];
    return sqrt(n);
}

static void test_init_unit_norm(void **state)
{
    fx_t *f = *state;
    assert_true(sodnf_sol_stride(f->s) % 16 == 0 && sodnf_sol_stride(f->s) >= NOBS);
    for (int j = 0; j < NSOM; j++) {
        assert_close(col_norm(f->s, j), 1.0, 1e-6);
        for (int i = 0; i < NOBS; i++)
            assert_true(sodnf_sol_column(f->s, j)[i] >= 0);
        for (size_t i = NOBS; i < sodnf_sol_stride(f->s); i++)
            assert_true(sodnf_sol_column(f->s, j)[i] == 0);
    }
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 3);
    sodnf_sol_init_gaussian(f->s, &r);
    double mean = 0;
    for (int j = 0; j < NSOM; j++) {
        assert_close(col_norm(f->s, j), 1.0, 1e-6);
        for (int i = 0; i < NOBS; i++)
            mean += sodnf_sol_column(f->s, j)[i];
    }
    /* zero-mean: each entry ~ N(0, 1/NOBS); the mean of 851 is ~0 +- 0.006 */
    assert_close(mean / (NOBS * NSOM), 0, 0.03);
}

/* The drive against a double-precision computation written from 2.20, 3.1,
 * 3.7 and 3.8. */
static void check_drive(fx_t *f, const int *active, int na, double k_bp)
{
    double up[NSOM] = {0}, s[NSOM], c[NOBS] = {0}, z[NOBS], ref[NSOM];
    for (int k = 0; k < na; k++)
        up[active[k]] = 0.1 + 0.05 * k;
    double C = 15;
    sodnf_sol_step(f->s, f->q, up, active, na, k_bp, C, 0.0, s);
    for (int j = 0; j < NSOM; j++)
        for (int i = 0; i < NOBS; i++)
            c[i] += sodnf_sol_column(f->s, j)[i] * up[j];
    double cn = 0;
    for (int i = 0; i < NOBS; i++)
        cn += c[i] * c[i];
    cn = sqrt(cn);
    for (int i = 0; i < NOBS; i++)
        z[i] = f->q[i] - (cn > 0 ? k_bp * c[i] / cn : 0);
    double mean = 0;
    for (int j = 0; j < NSOM; j++) {
        ref[j] = 0;
        for (int i = 0; i < NOBS; i++)
            ref[j] += C * sodnf_sol_column(f->s, j)[i] * z[i];
        mean += ref[j];
    }
    mean /= NSOM;
    double smean = 0;
    for (int j = 0; j < NSOM; j++) {
        assert_close(s[j], ref[j] - mean, 1e-4); /* float32 weights, C 15 */
        smean += s[j];
    }
    assert_close(smean / NSOM, 0, 1e-9);
    for (int i = 0; i < NOBS; i++) {
        assert_false(isnan(sodnf_sol_last_z(f->s)[i]));
        assert_close(sodnf_sol_last_z(f->s)[i], z[i], 1e-6);
    }
}

static void test_drive_reference(void **state)
{
    int active[] = {2, 3, 4, 5, 17};
    check_drive(*state, active, 5, 0.7);
    check_drive(*state, active, 5, 1.0);
}

static void test_kbp_zero_gives_qhat(void **state)
{
    fx_t *f = *state;
    int active[] = {0, 1, 2};
    double up[NSOM] = {0.5, 0.5, 0.5}, s[NSOM];
    sodnf_sol_step(f->s, f->q, up, active, 3, 0.0, 15, 0.0, s);
    for (int i = 0; i < NOBS; i++)
        assert_true(sodnf_sol_last_z(f->s)[i] == f->q[i]);
}

static void test_nothing_active_no_nan(void **state)
{
    fx_t *f = *state;
    double up[NSOM] = {0}, s[NSOM];
    sodnf_sol_step(f->s, f->q, up, NULL, 0, 1.0, 15, 0.01, s);
    for (int j = 0; j < NSOM; j++)
        assert_false(isnan(s[j]));
    for (int i = 0; i < NOBS; i++)
        assert_true(sodnf_sol_last_z(f->s)[i] == f->q[i]);
    /* nothing active: nothing learnt either */
    /* a zero input with nothing active: no drive at all */
    float *zero = aligned_alloc(64, 256);
    memset(zero, 0, 256);
    sodnf_sol_step(f->s, zero, up, NULL, 0, 1.0, 15, 0.01, s);
    for (int j = 0; j < NSOM; j++)
        assert_true(s[j] == 0);
    free(zero);
}

static void test_learn_moves_towards_input(void **state)
{
    fx_t *f = *state;
    int active[] = {4, 9};
    double up[NSOM] = {0};
    up[4] = 0.8;
    up[9] = 0.2;
    float before[NSOM][NOBS];
    for (int j = 0; j < NSOM; j++)
        memcpy(before[j], sodnf_sol_column(f->s, j), sizeof before[j]);
    double eta = 0.05, drive[NSOM];
    sodnf_sol_step(f->s, f->q, up, active, 2, 0.7, 15, eta, drive);
    for (int j = 0; j < NSOM; j++) {
        assert_close(col_norm(f->s, j), 1.0, 1e-6);
        int changed = memcmp(before[j], sodnf_sol_column(f->s, j), sizeof before[j]) != 0;
        assert_int_equal(changed, j == 4 || j == 9);
    }
    /* 2.13 + 2.14 by hand for column 4 */
    double a[NOBS], n = 0, dot_before = 0, dot_after = 0;
    for (int i = 0; i < NOBS; i++) {
        a[i] = before[4][i] + eta * up[4] * f->q[i];
        n += a[i] * a[i];
    }
    for (int i = 0; i < NOBS; i++) {
        assert_close(sodnf_sol_column(f->s, 4)[i], a[i] / sqrt(n), 1e-6);
        dot_before += before[4][i] * f->q[i];
        dot_after += sodnf_sol_column(f->s, 4)[i] * f->q[i];
    }
    assert_true(dot_after > dot_before);
}

static void test_weights_roundtrip(void **state)
{
    fx_t *f = *state;
    float *w = malloc(sizeof(float) * NOBS * NSOM);
    sodnf_sol_get_weights(f->s, w);
    for (int j = 0; j < NSOM; j++)
        for (int i = 0; i < NOBS; i++)
            assert_true(w[i + j * NOBS] == sodnf_sol_column(f->s, j)[i]);
    w[5] = 0.25f;
    sodnf_sol_set_weights(f->s, w);
    assert_true(sodnf_sol_column(f->s, 0)[5] == 0.25f);
    free(w);
}

/* The Gram-space step against a double-precision computation on the
 * columns themselves: the drive of every step, the weights and G = a^T a
 * after the presentation, with active sets that change from step to step
 * (two runs, a lone neuron). */
static void test_gram_matches_columns(void **state)
{
    fx_t *f = *state;
    sodnf_sol_t *g = sodnf_sol_create(NOBS, NSOM);
    float *w = malloc(sizeof(float) * NOBS * NSOM);
    sodnf_sol_get_weights(f->s, w);
    sodnf_sol_set_weights(g, w);
    assert_int_equal(sodnf_sol_gram_enable(g, 1000), 0);
    static double a[NSOM][NOBS], qd[NOBS];
    for (int j = 0; j < NSOM; j++)
        for (int i = 0; i < NOBS; i++)
            a[j][i] = sodnf_sol_column(g, j)[i];
    for (int i = 0; i < NOBS; i++)
        qd[i] = f->q[i];
    double k_bp = 0.7, C = 15, eta = 0.08;
    for (int pres = 0; pres < 3; pres++) {
        sodnf_sol_gram_begin(g, f->q);
        for (int step = 0; step < 12; step++) {
            int active[NSOM], na = 0;
            double up[NSOM] = {0}, s[NSOM], ref[NSOM], c[NOBS] = {0};
            for (int j = 0; j < NSOM; j++)
                if ((j >= 3 + pres && j < 9 + step % 3) || j == 15 || (step > 6 && j >= 19)) {
                    up[j] = 0.05 + 0.02 * ((j * 7 + step) % 5);
                    active[na++] = j;
                }
            sodnf_sol_gram_step(g, up, active, na, k_bp, C, eta, s);
            for (int k = 0; k < na; k++)
                for (int i = 0; i < NOBS; i++)
                    c[i] += up[active[k]] * a[active[k]][i];
            double cn = 0;
            for (int i = 0; i < NOBS; i++)
                cn += c[i] * c[i];
            cn = sqrt(cn);
            double mean = 0;
            for (int j = 0; j < NSOM; j++) {
                ref[j] = 0;
                for (int i = 0; i < NOBS; i++)
                    ref[j] += C * a[j][i] * (qd[i] - (cn > 0 ? k_bp * c[i] / cn : 0));
                mean += ref[j];
            }
            mean /= NSOM;
            /* p0 = a^T q comes from the same float-accumulated dots as the
             * direct step (~1e-8 relative), times C 15; G [u]+ is summed in
             * float in groups of eight rows, each |G_ij| <= 1 (unit
             * columns): at most 8 float roundings of sum_k up_k, times
             * C k_bp / |c| */
            double sup = 0;
            for (int k = 0; k < na; k++)
                sup += up[active[k]];
            double tol = 1e-6 + (cn > 0 ? C * k_bp / cn * sup * 8 * FLT_EPSILON : 0);
            for (int j = 0; j < NSOM; j++)
                assert_close(s[j], ref[j] - mean, tol);
            /* the Hebbian step, on the state at the start of the step */
            for (int k = 0; k < na; k++) {
                int j = active[k];
                double nn = 0;
                for (int i = 0; i < NOBS; i++) {
                    a[j][i] += eta * up[j] * qd[i];
                    nn += a[j][i] * a[j][i];
                }
                for (int i = 0; i < NOBS; i++)
                    a[j][i] /= sqrt(nn);
            }
        }
        sodnf_sol_gram_end(g, f->q);
        for (int j = 0; j < NSOM; j++) {
            for (int i = 0; i < NOBS; i++)
                assert_close(sodnf_sol_column(g, j)[i], a[j][i], 2e-7);
            /* the weights are materialised as floats: a stays what they are */
            for (int i = 0; i < NOBS; i++)
                a[j][i] = sodnf_sol_column(g, j)[i];
        }
        /* G is exact up to the floats' rounding */
        double drift = sodnf_sol_gram_refresh(g);
        assert_true(drift > 0 && drift < 1e-6);
    }
    /* set_weights makes G stale: the next refresh measures no drift */
    sodnf_sol_set_weights(g, w);
    assert_true(sodnf_sol_gram_refresh(g) == 0);
    assert_int_equal(sodnf_sol_gram_enable(g, 0), -1);
    free(w);
    sodnf_sol_destroy(g);
}

/* one step of both columns at eta 0.5, no back-propagation, C_som 1 */
static void one_step(sodnf_sol_t *s, const float *q, const double *up, const int *act, int gram)
{
    double out[2];
    if (gram) {
        sodnf_sol_gram_begin(s, q);
        sodnf_sol_gram_step(s, up, act, 2, 0, 1, 0.5, out);
        sodnf_sol_gram_end(s, q);
    } else
        sodnf_sol_step(s, q, up, act, 2, 0, 1, 0.5, out);
}

/* Per-neuron rates, worked by hand: columns e1 and e2 of the plane, both
 * active at up 1 with q = (3, 4)/5, eta 0.5 and rates 1 and 3:
 *   a0 = e1 + 0.5 q = (1.3, 0.4) / |.| = (0.9558, 0.2941)
 *   a1 = e2 + 1.5 q = (0.9, 2.2) / |.| = (0.3786, 0.9255)
 * The same in Gram space; a NULL table is 1 for all again. */
static void test_rates_hand_worked(void **state)
{
    (void)state;
    for (int gram = 0; gram < 2; gram++) {
        sodnf_sol_t *s = sodnf_sol_create(2, 2);
        assert_non_null(s);
        float w[4] = {1, 0, 0, 1};
        sodnf_sol_set_weights(s, w);
        if (gram)
            assert_int_equal(sodnf_sol_gram_enable(s, 100), 0);
        float *q = aligned_alloc(64, 64);
        memset(q, 0, 64);
        q[0] = 0.6f;
        q[1] = 0.8f;
        double up[2] = {1, 1}, rate[2] = {1, 3};
        int act[2] = {0, 1};
        sodnf_sol_set_rates(s, rate);
        one_step(s, q, up, act, gram);
        double n0 = sqrt(1.3 * 1.3 + 0.4 * 0.4), n1 = sqrt(0.9 * 0.9 + 2.2 * 2.2);
        assert_close(sodnf_sol_column(s, 0)[0], 1.3 / n0, 1e-6);
        assert_close(sodnf_sol_column(s, 0)[1], 0.4 / n0, 1e-6);
        assert_close(sodnf_sol_column(s, 1)[0], 0.9 / n1, 1e-6);
        assert_close(sodnf_sol_column(s, 1)[1], 2.2 / n1, 1e-6);
        sodnf_sol_set_weights(s, w);
        sodnf_sol_set_rates(s, NULL);
        one_step(s, q, up, act, gram);
        assert_close(sodnf_sol_column(s, 1)[0], 0.3 / sqrt(0.09 + 1.4 * 1.4), 1e-6);
        free(q);
        sodnf_sol_destroy(s);
    }
}

static void test_bad_sizes(void **state)
{
    (void)state;
    assert_null(sodnf_sol_create(0, 10));
    assert_null(sodnf_sol_create(10, 0));
}

int main(void)
{
#define T(name) cmocka_unit_test_setup_teardown(name, setup, teardown)
    const struct CMUnitTest tests[] = {
        T(test_init_unit_norm),      T(test_drive_reference),
        T(test_kbp_zero_gives_qhat), T(test_nothing_active_no_nan),
        T(test_learn_moves_towards_input), T(test_weights_roundtrip),
        T(test_gram_matches_columns),
        cmocka_unit_test(test_bad_sizes),
        cmocka_unit_test(test_rates_hand_worked),
    };
    return cmocka_run_group_tests_name("sol", tests, NULL, NULL);
}
