#include "testutil.h"

#include "sodnf/rng.h"

/* xoshiro256** reference: the first outputs for the state {1, 2, 3, 4},
 * computed by hand from the published algorithm (result = rotl(s1*5,7)*9). */
static void test_reference_sequence(void **state)
{
    (void)state;
    sodnf_rng_t r = {{1, 2, 3, 4}, 0, 0};
    /* first: rotl(2*5, 7) * 9 = (10 << 7) * 9 = 11520 */
    assert_int_equal(sodnf_rng_u64(&r), 11520);
    /* after one step the state is {7, 0, 262146, 211106232532992}: s1 = 0 */
    assert_int_equal(sodnf_rng_u64(&r), 0);
    assert_int_equal(r.s[0], 7 ^ 211106232532992ULL);
}

static void test_seed_determinism(void **state)
{
    (void)state;
    sodnf_rng_t a, b;
    sodnf_rng_seed(&a, 123);
    sodnf_rng_seed(&b, 123);
    for (int i = 0; i < 1000; i++)
        assert_true(sodnf_rng_u64(&a) == sodnf_rng_u64(&b));
    sodnf_rng_seed(&b, 124);
    assert_true(sodnf_rng_u64(&a) != sodnf_rng_u64(&b));
}

static void test_uniform_and_normal_moments(void **state)
{
    (void)state;
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 9);
    int n = 200000;
    double su = 0, sn = 0, sn2 = 0;
    for (int i = 0; i < n; i++) {
        double u = sodnf_rng_uniform(&r);
        assert_true(u >= 0 && u < 1);
        su += u;
        double z = sodnf_rng_normal(&r);
        sn += z;
        sn2 += z * z;
    }
    /* 5 standard errors */
    assert_close(su / n, 0.5, 5 * sqrt(1.0 / 12 / n));
    assert_close(sn / n, 0, 5 / sqrt(n));
    assert_close(sn2 / n, 1, 5 * sqrt(2.0 / n));
}

static void test_below(void **state)
{
    (void)state;
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 5);
    int hist[7] = {0};
    for (int i = 0; i < 70000; i++) {
        uint64_t v = sodnf_rng_below(&r, 7);
        assert_true(v < 7);
        hist[v]++;
    }
    for (int k = 0; k < 7; k++)
        assert_close(hist[k], 10000, 5 * sqrt(10000 * 6.0 / 7));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reference_sequence),
        cmocka_unit_test(test_seed_determinism),
        cmocka_unit_test(test_uniform_and_normal_moments),
        cmocka_unit_test(test_below),
    };
    return cmocka_run_group_tests_name("rng", tests, NULL, NULL);
}
