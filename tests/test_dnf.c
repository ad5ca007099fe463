#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/dnf.h"

static double direct_kernel(double A, double inh, double sigma, int n, int i, int j)
{
    int d = abs(i - j);
    if (n - d < d)
        d = n - d;
    return A * exp(-(double)d * d / (2 * sigma * sigma)) - inh;
}

static int setup(void **state)
{
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_som = 97; /* odd: exercises the unpaired Nyquist-free r2c layout */
    *state = sodnf_dnf_create(&p);
    return *state ? 0 : -1;
}

static int teardown(void **state)
{
    sodnf_dnf_destroy(*state);
    return 0;
}

static void test_kernel_values(void **state)
{
    sodnf_dnf_t *d = *state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    int n = sodnf_dnf_size(d);
    assert_close(sodnf_dnf_sigma(d), n / p.k_sigma_w, 1e-12);
    const double *w = sodnf_dnf_kernel(d);
    for (int i = 0; i < n; i++)
        assert_close(w[i], direct_kernel(p.A_w, p.w_inhib, n / p.k_sigma_w, n, 0, i), 1e-12);
    /* symmetric on the ring */
    for (int i = 1; i < n; i++)
        assert_close(w[i], w[n - i], 1e-15);
}

static void check_conv(sodnf_dnf_t *d, double A, double inh, unsigned seed, int binary)
{
    int n = sodnf_dnf_size(d);
    double *f = malloc(sizeof(double) * n), *out = malloc(sizeof(double) * n);
    srand(seed);
    for (int i = 0; i < n; i++)
        f[i] = binary ? (rand() % 3 == 0) : (double)rand() / RAND_MAX - 0.5;
    sodnf_dnf_convolve(d, f, out);
    double sigma = sodnf_dnf_sigma(d);
    for (int i = 0; i < n; i++) {
        double acc = 0;
        for (int j = 0; j < n; j++)
            acc += direct_kernel(A, inh, sigma, n, i, j) * f[j];
        /* FFT round-off: a few ulps times n times the largest term */
        assert_close(out[i], acc, 1e-11 * n);
    }
    free(f);
    free(out);
}

static void test_fft_equals_direct(void **state)
{
    sodnf_params_t p;
    sodnf_params_default(&p);
    check_conv(*state, p.A_w, p.w_inhib, 1, 0);
    check_conv(*state, p.A_w, p.w_inhib, 2, 1);
}

static void test_fft_equals_direct_sizes(void **state)
{
    (void)state;
    int sizes[] = {8, 64, 600, 601, 1024};
    for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; k++) {
        sodnf_params_t p;
        sodnf_params_default(&p);
        p.n_som = sizes[k];
        sodnf_dnf_t *d = sodnf_dnf_create(&p);
        assert_non_null(d);
        check_conv(d, p.A_w, p.w_inhib, 3 + k, 1);
        /* annealing path: kernel transform recomputed in place */
        assert_int_equal(sodnf_dnf_set_sigma(d, 3 * p.n_som / p.k_sigma_w), 0);
        check_conv(d, p.A_w, p.w_inhib, 4 + k, 0);
        sodnf_dnf_destroy(d);
    }
}

static void test_bad_sigma(void **state)
{
    assert_int_equal(sodnf_dnf_set_sigma(*state, 0), -1);
    assert_int_equal(sodnf_dnf_set_sigma(*state, NAN), -1);
    assert_int_equal(sodnf_dnf_set_sigma(*state, -1), -1);
}

/* One step against the equation written out by hand. */
static void test_step_matches_equation(void **state)
{
    sodnf_dnf_t *d = *state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    int n = sodnf_dnf_size(d);
    sodnf_dnf_set_sigma(d, n / p.k_sigma_w);
    double *u = malloc(sizeof(double) * n), *s = malloc(sizeof(double) * n);
    for (int i = 0; i < n; i++) {
        u[i] = (i >= 10 && i < 20) ? 0.3 : -0.5;
        s[i] = 0.01 * (i % 7) - 0.02;
    }
    sodnf_dnf_set_u(d, u);
    sodnf_dnf_step(d, s, NULL);
    const double *un = sodnf_dnf_u(d);
    for (int i = 0; i < n; i++) {
        double conv = 0;
        for (int j = 10; j < 20; j++)
            conv += direct_kernel(p.A_w, p.w_inhib, n / p.k_sigma_w, n, i, j);
        double expect = u[i] + p.dt / p.tau_u * (-u[i] + conv + p.r + s[i]);
        assert_close(un[i], expect, 1e-12);
    }
    free(u);
    free(s);
}

static void test_reset(void **state)
{
    sodnf_dnf_t *d = *state;
    sodnf_dnf_reset(d);
    sodnf_params_t p;
    sodnf_params_default(&p);
    for (int i = 0; i < sodnf_dnf_size(d); i++)
        assert_true(sodnf_dnf_u(d)[i] == p.r);
}

/* Euler-Maruyama noise: q sqrt(dt) N(0,1) per neuron, from the seeded RNG. */
static void test_noise_statistics(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_som = 4096;
    p.q = 0.2;
    p.A_w = 0;
    p.w_inhib = 0;
    sodnf_dnf_t *d = sodnf_dnf_create(&p);
    double *s = calloc(p.n_som, sizeof(double));
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 7);
    sodnf_dnf_reset(d);
    sodnf_dnf_step(d, s, &r);
    /* u = r + dt/tau_u (-r + r) + q sqrt(dt) N  =  r + noise */
    double m = 0, v = 0;
    for (int i = 0; i < p.n_som; i++)
        m += sodnf_dnf_u(d)[i] - p.r;
    m /= p.n_som;
    for (int i = 0; i < p.n_som; i++)
        v += pow(sodnf_dnf_u(d)[i] - p.r - m, 2);
    v /= p.n_som - 1;
    double sd = p.q * sqrt(p.dt);
    /* 4096 samples: mean within 4 standard errors, variance within 10 % */
    assert_close(m, 0, 4 * sd / 64);
    assert_close(sqrt(v), sd, 0.1 * sd);
    /* same seed, same field */
    double first = sodnf_dnf_u(d)[17];
    sodnf_rng_seed(&r, 7);
    sodnf_dnf_reset(d);
    sodnf_dnf_step(d, s, &r);
    assert_true(sodnf_dnf_u(d)[17] == first);
    free(s);
    sodnf_dnf_destroy(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_kernel_values, setup, teardown),
        cmocka_unit_test_setup_teardown(test_fft_equals_direct, setup, teardown),
        cmocka_unit_test(test_fft_equals_direct_sizes),
        cmocka_unit_test_setup_teardown(test_bad_sigma, setup, teardown),
        cmocka_unit_test_setup_teardown(test_step_matches_equation, setup, teardown),
        cmocka_unit_test_setup_teardown(test_reset, setup, teardown),
        cmocka_unit_test(test_noise_statistics),
    };
    return cmocka_run_group_tests_name("dnf", tests, NULL, NULL);
}
