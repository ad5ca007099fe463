#include "testutil.h"

#include "sodnf/rng.h"
#include "sodnf/offline/scores.h"

/* Worked by hand (and equal to scikit-learn's adjusted_rand_score and
 * normalized_mutual_info_score on the same lists). */
static void test_hand_worked(void **state)
{
    (void)state;
    int a[] = {0, 0, 0, 1, 1, 1}, b[] = {0, 0, 1, 1, 2, 2};
    /* sum C(n_ij,2) = 2, rows 6, cols 3, expected 6*3/15 = 1.2, max 4.5 */
    assert_close(sodnf_scores_ari(a, b, 6, 2, 3), (2 - 1.2) / (4.5 - 1.2), 1e-12);
    /* MI = 2/3 ln 2, H(a) = ln 2, H(b) = ln 3 */
    assert_close(sodnf_scores_nmi(a, b, 6, 2, 3), (2.0 / 3 * log(2)) / ((log(2) + log(3)) / 2), 1e-12);
    assert_close(sodnf_scores_purity(a, b, 6, 2, 3), 4.0 / 6, 1e-12);
    assert_close(sodnf_scores_purity(b, a, 6, 3, 2), 5.0 / 6, 1e-12); /* 2 + 1 + 2 */
    /* a second table: 3 x 3 with 9 items */
    int c[] = {0, 0, 0, 1, 1, 1, 2, 2, 2}, d[] = {0, 0, 1, 1, 1, 2, 2, 2, 0};
    /* n_ij: [2 1 0; 0 2 1; 1 0 2]: sum C = 1+1+1 = 3; rows 3*3 = 9; cols 9;
     * expected 81/36 = 2.25; max 9 */
    assert_close(sodnf_scores_ari(c, d, 9, 3, 3), (3 - 2.25) / (9 - 2.25), 1e-12);
}

static void test_identities(void **state)
{
    (void)state;
    int a[] = {0, 0, 1, 1, 2, 2, 2}, b[] = {2, 2, 0, 0, 1, 1, 1};
    assert_close(sodnf_scores_ari(a, b, 7, 3, 3), 1.0, 1e-12); /* renamed: the same */
    assert_close(sodnf_scores_nmi(a, b, 7, 3, 3), 1.0, 1e-12);
    int one[] = {0, 0, 0, 0}, other[] = {0, 1, 2, 3};
    assert_close(sodnf_scores_ari(one, one, 4, 1, 1), 1.0, 0);
    assert_close(sodnf_scores_ari(one, other, 4, 1, 4), 0.0, 1e-12);
    assert_close(sodnf_scores_nmi(one, other, 4, 1, 4), 0.0, 1e-12);
    /* independent labellings: ARI near 0 (mean over many) */
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 3);
    double s = 0;
    static int x[400], y[400];
    for (int k = 0; k < 50; k++) {
        for (int i = 0; i < 400; i++) {
            x[i] = (int)sodnf_rng_below(&r, 4);
            y[i] = (int)sodnf_rng_below(&r, 4);
        }
        s += sodnf_scores_ari(x, y, 400, 4, 4);
    }
    assert_close(s / 50, 0, 0.01);
}

static void test_ring_kmeans(void **state)
{
    (void)state;
    /* three arcs, one straddling the wrap point */
    double x[30];
    int truth[30], as[30];
    for (int i = 0; i < 30; i++) {
        int c = i % 3;
        double centre[3] = {598, 200, 400};
        x[i] = fmod(centre[c] + (i / 3 - 5) * 1.5 + 600, 600);
        truth[i] = c;
    }
    assert_int_equal(sodnf_scores_ring_kmeans(x, 30, 600, 3, 5, 1, as), 0);
    assert_close(sodnf_scores_ari(as, truth, 30, 3, 3), 1.0, 1e-12);
    int as2[30];
    sodnf_scores_ring_kmeans(x, 30, 600, 3, 5, 1, as2);
    assert_memory_equal(as, as2, sizeof as); /* deterministic */
}

#include "sodnf/rng.h"

/* The k-free readout on a hand-made ring: three tight places, one of them
 * across the wrap (595..5), and a lone stray point below the noise floor. */
static void test_ring_modes(void **state)
{
    (void)state;
    double x[61], modes[16];
    int a[61];
    for (int i = 0; i < 20; i++) {
        x[i] = 100 + (i % 5) - 2;
        x[20 + i] = 300 + (i % 7) - 3;
        x[40 + i] = fmod(598 + (i % 9) + 600, 600); /* 598 .. 606 = 598 .. 6 */
    }
    x[60] = 450; /* one stray: 1/20 of a place */
    int k = sodnf_scores_ring_modes(x, 61, 600, 8, 0.1, a, modes, 16);
    assert_int_equal(k, 3);
    for (int i = 1; i < 20; i++) {
        assert_int_equal(a[i], a[0]);
        assert_int_equal(a[20 + i], a[20]);
        assert_int_equal(a[40 + i], a[40]);
    }
    assert_true(a[0] != a[20] && a[20] != a[40] && a[0] != a[40]);
    /* the wrapped place sits at the wrap */
    double m = modes[a[40]];
    assert_true(m >= 596 || m <= 4);
    /* nothing: no place; one point: one place */
    assert_int_equal(sodnf_scores_ring_modes(x, 0, 600, 8, 0.1, a, modes, 16), 0);
    assert_int_equal(sodnf_scores_ring_modes(x, 1, 600, 8, 0.1, a, modes, 16), 1);
    /* a kernel wider than the ring (sd 220 of 600 neurons): two hills (the
     * places at 0 and 100 merge, 300 stays), not the comb of false modes
     * a kernel cut at half the ring left at its steps (6 here, worked out
     * beside the fix); at sd 90 one hill */
    assert_int_equal(sodnf_scores_ring_modes(x, 60, 600, 220, 0.05, a, modes, 16), 2);
    assert_int_equal(sodnf_scores_ring_modes(x, 60, 600, 90, 0.05, a, modes, 16), 1);
}

/* AUROC worked by hand: positives 0.9, 0.5; negatives 0.1, 0.5, 0.3.
 * Pairs (pos > neg): 0.9 beats all three (3), 0.5 beats 0.1 and 0.3 and ties
 * 0.5 (2.5): 5.5 of 6. NaN scores are left out; one-sided input is NaN. */
static void test_auroc_hand_worked(void **state)
{
    (void)state;
    double s[6] = {0.9, 0.1, 0.5, 0.5, 0.3, NAN};
    int pos[6] = {1, 0, 1, 0, 0, 1};
    assert_close(sodnf_scores_auroc(s, pos, 6), 5.5 / 6, 1e-12);
    int flip[6] = {0, 1, 0, 1, 1, 0};
    assert_close(sodnf_scores_auroc(s, flip, 6), 0.5 / 6, 1e-12);
    int none[6] = {0};
    assert_true(isnan(sodnf_scores_auroc(s, none, 6)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_auroc_hand_worked),
        cmocka_unit_test(test_ring_modes),
        cmocka_unit_test(test_hand_worked),
        cmocka_unit_test(test_identities),
        cmocka_unit_test(test_ring_kmeans),
    };
    return cmocka_run_group_tests_name("scores", tests, NULL, NULL);
}
