#include "testutil.h"

#include "sodnf/centroid.h"

#define N 100

static void fill(double *u, double v)
{
    for (int i = 0; i < N; i++)
        u[i] = v;
}

static void test_single_interval(void **state)
{
    (void)state;
    double u[N];
    sodnf_peak_t c;
    fill(u, -0.4);
    for (int i = 40; i < 51; i++) /* 11 neurons, midpoint 45 */
        u[i] = 1.0 - 0.1 * fabs(i - 45.0);
    sodnf_centroid_find(u, N, 3, &c);
    assert_true(c.valid);
    assert_int_equal(c.num_regions, 1);
    assert_int_equal(c.region_length, 11);
    assert_int_equal(c.start, 40);
    assert_close(c.centre, 45.0, 1e-12);
    assert_close(c.weighted, 45.0, 1e-9); /* symmetric bump */
    assert_close(c.peak, 1.0, 1e-12);
}

static void test_even_length_midpoint(void **state)
{
    (void)state;
    double u[N];
    sodnf_peak_t c;
    fill(u, -1);
    for (int i = 10; i < 14; i++)
        u[i] = 0.5;
    sodnf_centroid_find(u, N, 3, &c);
    assert_true(c.valid);
    assert_close(c.centre, 11.5, 1e-12);
    assert_close(c.weighted, 11.5, 1e-9);
}

static void test_wraps_ring(void **state)
{
    (void)state;
    double u[N];
    sodnf_peak_t c;
    fill(u, -0.4);
    /* 96..99 and 0..4: 9 neurons, midpoint at 0 */
    for (int i = 96; i < N; i++)
        u[i] = 0.2;
    for (int i = 0; i <= 4; i++)
        u[i] = 0.2;
    sodnf_centroid_find(u, N, 3, &c);
    assert_true(c.valid);
    assert_int_equal(c.num_regions, 1);
    assert_int_equal(c.region_length, 9);
    assert_int_equal(c.start, 96);
    assert_close(c.centre, 0.0, 1e-12);
    /* equal weights at 96..4: circular mean is 0 (or N, the same place) */
    assert_close(sodnf_centroid_ring_diff(c.weighted, 0, N), 0, 1e-9);
    /* asymmetric wrap: 98..99 and 0..6 -> 9 neurons, midpoint 2 */
    fill(u, -0.4);
    u[98] = u[99] = 0.1;
    for (int i = 0; i <= 6; i++)
        u[i] = 0.1;
    sodnf_centroid_find(u, N, 3, &c);
    assert_close(c.centre, 2.0, 1e-12);
}

static void test_shorter_than_lmin(void **state)
{
    (void)state;
    double u[N];
    sodnf_peak_t c;
    fill(u, -0.4);
    u[50] = u[51] = 0.3;
    sodnf_centroid_find(u, N, 3, &c);
    assert_false(c.valid);
    assert_int_equal(c.num_regions, 1);
    assert_int_equal(c.region_length, 2);
    assert_close(c.centre, 50.5, 1e-12); /* still reported, just not valid */
    sodnf_centroid_find(u, N, 2, &c);
    assert_true(c.valid);
}

static void test_two_regions(void **state)
{
    (void)state;
    double u[N];
    sodnf_peak_t c;
    fill(u, -0.4);
    for (int i = 10; i < 15; i++)
        u[i] = 0.5;
    for (int i = 60; i < 70; i++)
        u[i] = 0.5;
    sodnf_centroid_find(u, N, 3, &c);
    assert_false(c.valid);
    assert_int_equal(c.num_regions, 2);
    assert_int_equal(c.region_length, 15);
    assert_int_equal(c.length, 10);
    assert_close(c.centre, 64.5, 1e-12); /* the longest interval */
}

static void test_whole_field(void **state)
{
    (void)state;
    double u[N];
    sodnf_peak_t c;
    fill(u, 0.1);
    u[30] = 0.7;
    sodnf_centroid_find(u, N, 3, &c);
    assert_false(c.valid);
    assert_int_equal(c.num_regions, 1);
    assert_int_equal(c.region_length, N);
    assert_close(c.centre, -1, 0);
    assert_close(c.peak, 0.7, 0);
}

static void test_nothing_active(void **state)
{
    (void)state;
    double u[N];
    sodnf_peak_t c;
    fill(u, -0.4);
    u[3] = -0.1;
    sodnf_centroid_find(u, N, 3, &c);
    assert_false(c.valid);
    assert_int_equal(c.num_regions, 0);
    assert_int_equal(c.region_length, 0);
    assert_close(c.centre, -1, 0);
    assert_close(c.weighted, -1, 0);
    assert_close(c.peak, -0.1, 0);
}

static void test_ring_diff(void **state)
{
    (void)state;
    assert_close(sodnf_centroid_ring_diff(98, 2, 100), 4, 1e-12);
    assert_close(sodnf_centroid_ring_diff(2, 98, 100), -4, 1e-12);
    assert_close(sodnf_centroid_ring_diff(10, 60, 100), 50, 1e-12);
    assert_close(sodnf_centroid_ring_diff(60, 10, 100), 50, 1e-12);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_single_interval), cmocka_unit_test(test_even_length_midpoint),
        cmocka_unit_test(test_wraps_ring),      cmocka_unit_test(test_shorter_than_lmin),
        cmocka_unit_test(test_two_regions),     cmocka_unit_test(test_whole_field),
        cmocka_unit_test(test_nothing_active),  cmocka_unit_test(test_ring_diff),
    };
    return cmocka_run_group_tests_name("centroid", tests, NULL, NULL);
}
