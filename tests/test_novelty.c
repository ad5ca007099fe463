/*
 * The novelty score (sodnf/novelty.h): hand-worked medians and spreads,
 * the same against a direct sort-based computation over a ring that has
 * wrapped, the young field, the floor, the state's round trip and its
 * refusals.
 */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/novelty.h"
#include "sodnf/rng.h"

static sodnf_novelty_t *make(int window, int min_reads, double threshold)
{
    sodnf_novelty_params_t p;
    sodnf_novelty_params_default(&p);
    p.window = window;
    p.min_reads = min_reads;
    p.threshold = threshold;
    char err[256];
    sodnf_novelty_t *nv = sodnf_novelty_create(&p, err, sizeof err);
    if (!nv)
        fail_msg("%s", err);
    return nv;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* the textbook median: sort, the middle or the mean of the two middles */
static double direct_median(const double *v, int n)
{
    double *s = malloc(sizeof(double) * (size_t)n);
    assert_non_null(s);
    memcpy(s, v, sizeof(double) * (size_t)n);
    qsort(s, (size_t)n, sizeof *s, cmp);
    double m = n % 2 ? s[n / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
    free(s);
    return m;
}

static void test_hand_worked(void **state)
{
    (void)state;
    sodnf_novelty_t *nv = make(10, 5, 1.5);
    int novel = -1;
    /* 0.1 .. 0.5: median 0.3, deviations 0.2 0.1 0 0.1 0.2, MAD 0.1 */
    for (int i = 1; i <= 4; i++) {
        sodnf_novelty_add(nv, 0.1 * i);
        /* young until five reads: no score, everything new */
        assert_true(isnan(sodnf_novelty_score(nv, 0.9, &novel)));
        assert_int_equal(novel, 1);
    }
    sodnf_novelty_add(nv, 0.5);
    assert_int_equal(sodnf_novelty_reads(nv), 5);
    double z = sodnf_novelty_score(nv, 0.6, &novel);
    assert_close(z, 0.3 / (1.4826 * 0.1), 1e-12);
    assert_int_equal(novel, 1); /* 2.02 > 1.5 */
    z = sodnf_novelty_score(nv, 0.5, &novel);
    assert_close(z, 0.2 / 0.14826, 1e-12);
    assert_int_equal(novel, 0); /* 1.35 */
    assert_close(sodnf_novelty_score(nv, 0.3, &novel), 0, 1e-12);
    /* a sixth: 0.1 .. 0.6, median 0.35, deviations .25 .15 .05 .05 .15 .25: MAD 0.15 */
    sodnf_novelty_add(nv, 0.6);
    assert_close(sodnf_novelty_score(nv, 0.65, &novel), 0.3 / (1.4826 * 0.15), 1e-12);
    /* scoring adds nothing; a non-finite read is neither scored nor kept */
    assert_int_equal(sodnf_novelty_reads(nv), 6);
    assert_true(isnan(sodnf_novelty_score(nv, NAN, &novel)));
    assert_int_equal(novel, 0);
    sodnf_novelty_add(nv, INFINITY);
    assert_int_equal(sodnf_novelty_reads(nv), 6);
    sodnf_novelty_destroy(nv);
    /* every read alike: the spread is the floor, not zero */
    nv = make(8, 2, 3);
    for (int i = 0; i < 8; i++)
        sodnf_novelty_add(nv, 0.25);
    sodnf_novelty_params_t d;
    sodnf_novelty_params_default(&d);
    assert_close(sodnf_novelty_score(nv, 0.25 + d.mad_floor, &novel), 1, 1e-9);
    sodnf_novelty_destroy(nv);
}

/* Random reads through a window of 7 that wraps many times, and one of
 * 100: every score as the direct computation over the last window reads. */
static void test_against_direct(void **state)
{
    (void)state;
    int windows[] = {7, 100};
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 11);
    for (int w = 0; w < 2; w++) {
        int W = windows[w];
        sodnf_novelty_t *nv = make(W, 2, 3);
        double hist[400];
        for (int i = 0; i < 400; i++) {
            /* a skewed distribution with ties: squares of a coarse grid */
            double u = (double)sodnf_rng_below(&r, 50) / 50;
            hist[i] = u * u * 1.5;
            sodnf_novelty_add(nv, hist[i]);
            int n = i + 1 < W ? i + 1 : W;
            if (n < 2)
                continue;
            const double *win = hist + i + 1 - n;
            double med = direct_median(win, n), dev[400];
            for (int k = 0; k < n; k++)
                dev[k] = fabs(win[k] - med);
            double sp = 1.4826 * direct_median(dev, n);
            if (sp < 0.001)
                sp = 0.001;
            double x = (double)sodnf_rng_below(&r, 100) / 50, want = (x - med) / sp;
            int novel;
            assert_close(sodnf_novelty_score(nv, x, &novel), want, 1e-9);
            assert_int_equal(novel, want > 3);
        }
        sodnf_novelty_destroy(nv);
    }
}

static void test_state_round_trip_and_refusals(void **state)
{
    (void)state;
    sodnf_novelty_t *a = make(10, 2, 3), *b = make(10, 2, 3), *small = make(4, 2, 3);
    for (int i = 0; i < 13; i++) /* wrapped: the last ten are kept */
        sodnf_novelty_add(a, 0.05 * i);
    unsigned char buf[8 + 8 * 10], back[sizeof buf];
    char err[256];
    size_t len = sodnf_novelty_state_size(a);
    assert_int_equal(len, 8 + 8 * 10);
    assert_true(len <= sodnf_novelty_state_size_max(a));
    sodnf_novelty_state_get(a, buf);
    uint64_t n;
    double first;
    memcpy(&n, buf, 8);
    memcpy(&first, buf + 8, 8);
    assert_int_equal(n, 10);
    assert_close(first, 0.15, 1e-12); /* oldest first: read 3 of 0..12 */
    assert_int_equal(sodnf_novelty_state_set(b, buf, len, err, sizeof err), 0);
    sodnf_novelty_state_get(b, back);
    assert_memory_equal(buf, back, len);
    int na, nb;
    assert_close(sodnf_novelty_score(a, 0.7, &na), sodnf_novelty_score(b, 0.7, &nb), 0);
    /* a smaller window takes the newest reads */
    assert_int_equal(sodnf_novelty_state_set(small, buf, len, err, sizeof err), 0);
    assert_int_equal(sodnf_novelty_reads(small), 4);
    sodnf_novelty_state_get(small, back);
    memcpy(&first, back + 8, 8);
    assert_close(first, 0.45, 1e-12);
    /* refused, nothing changed: a read out of 0..2, a NaN, a length that
     * does not match its count, a count beyond any window */
    double bad[] = {2.5, -0.1, NAN};
    for (int k = 0; k < 3; k++) {
        unsigned char f[sizeof buf];
        memcpy(f, buf, len);
        memcpy(f + 8 + 8 * 4, &bad[k], 8);
        assert_int_equal(sodnf_novelty_state_set(b, f, len, err, sizeof err), -1);
        assert_non_null(strstr(err, "novelty reference"));
    }
    assert_int_equal(sodnf_novelty_state_set(b, buf, len - 8, err, sizeof err), -1);
    assert_int_equal(sodnf_novelty_state_set(b, buf, 4, err, sizeof err), -1);
    unsigned char huge[8];
    uint64_t many = SODNF_NOVELTY_WINDOW_MAX + 1;
    memcpy(huge, &many, 8);
    assert_int_equal(sodnf_novelty_state_set(b, huge, 8, err, sizeof err), -1);
    sodnf_novelty_state_get(b, back);
    assert_memory_equal(buf, back, len);
    sodnf_novelty_destroy(a);
    sodnf_novelty_destroy(b);
    sodnf_novelty_destroy(small);
}

static void test_params_and_words(void **state)
{
    (void)state;
    sodnf_novelty_params_t p;
    sodnf_novelty_params_default(&p);
    char err[256];
    p.min_reads = p.window + 1;
    assert_null(sodnf_novelty_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "novelty_min_reads"));
    sodnf_novelty_params_default(&p);
    p.restart = 1.5;
    assert_int_equal(sodnf_novelty_params_validate(&p, err, sizeof err), -1);
    assert_non_null(strstr(err, "novelty_restart"));
    char buf[160];
    sodnf_novelty_say(buf, sizeof buf, 1, 4.24, 0.7065, 0.041);
    assert_string_equal(buf, "NEW: novelty score 4.2 (raw 0.707), 0.04 peak widths from a known place");
    sodnf_novelty_say(buf, sizeof buf, 0, 0.3, 0.12, NAN);
    assert_string_equal(buf, "known: novelty score 0.3 (raw 0.120), no place known yet");
    sodnf_novelty_say(buf, sizeof buf, 0, -0.04, 0.2, 1.5);
    assert_string_equal(buf, "known: novelty score 0.0 (raw 0.200), 1.50 peak widths from a known place");
    sodnf_novelty_say(buf, sizeof buf, 1, NAN, 0.95, NAN);
    assert_string_equal(buf, "new: a young field, too few reads to score (raw 0.950), no place known yet");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_hand_worked),
        cmocka_unit_test(test_against_direct),
        cmocka_unit_test(test_state_round_trip_and_refusals),
        cmocka_unit_test(test_params_and_words),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
