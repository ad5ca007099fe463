#include "testutil.h"

#include <stdio.h>
#include <string.h>

#include "sodnf/params.h"

static void expect_bad(sodnf_params_t *p, const char *name)
{
    char err[256] = "";
    assert_int_equal(sodnf_params_validate(p, err, sizeof err), -1);
    if (!strstr(err, name))
        fail_msg("error '%s' does not name %s", err, name);
}

static void test_defaults_valid(void **state)
{
    (void)state;
    sodnf_params_t p;
    char err[256];
    sodnf_params_default(&p);
    assert_int_equal(sodnf_params_validate(&p, err, sizeof err), 0);
    assert_int_equal(p.n_som, 2048);
    assert_close(p.k_sigma_w, 65, 0);
    assert_close(p.tau_a, 3600, 0);
    assert_int_equal(p.c_T, 60);
    /* the defaults carry the extensions; the faithful model is one call away */
    assert_true(p.anneal_sigma && p.anneal_lr && p.init == SODNF_INIT_GAUSSIAN);
    assert_int_equal(p.T_anneal, 300);
    assert_close(p.k_bp, 0.5, 0);
    sodnf_params_faithful(&p);
    assert_int_equal(sodnf_params_validate(&p, err, sizeof err), 0);
    assert_false(p.anneal_sigma || p.anneal_lr || p.init);
    assert_close(p.k_bp, 0.7, 0);
    assert_int_equal(p.n_som, 600);
    assert_close(p.k_sigma_w, 26, 0);
    assert_int_equal(sodnf_params_preset(&p, "faithful"), 0);
    assert_false(p.anneal_sigma);
    sodnf_params_thesis(&p);
    assert_int_equal(sodnf_params_validate(&p, err, sizeof err), 0);
    assert_close(p.n_som / p.k_sigma_w, 50, 0); /* Table 4.1: sigma_w 50 */
    assert_close(p.tau_a, 600, 0);
    assert_int_equal(p.c_T, 30);
    assert_int_equal(sodnf_params_preset(&p, "default"), 0);
    assert_int_equal(p.c_T, 60);
    assert_int_equal(sodnf_params_preset(&p, "nonsense"), -1);
}

static void test_every_bad_value_named(void **state)
{
    (void)state;
    sodnf_params_t p;
#define BAD(field, value)                                                                  \
    do {                                                                                   \
        sodnf_params_default(&p);                                                          \
        p.field = value;                                                                   \
        expect_bad(&p, #field);                                                            \
    } while (0)
    BAD(n_som, 1);
    BAD(n_obs, 0);
    BAD(k_sigma_w, 0);
    BAD(k_sigma_w, NAN);
    BAD(A_w, -1);
    BAD(w_inhib, -0.1);
    BAD(tau_u, 0);
    BAD(dt, 0);
    BAD(dt, 3.0); /* > tau_u 2.2 */
    BAD(r, INFINITY);
    BAD(C_som, -1);
    BAD(k_bp, -0.5);
    BAD(tau_a, 0);
    BAD(c_T, 0);
    BAD(q, -1);
    BAD(l_min, 0);
    BAD(l_min, 2049); /* longer than the default field */
    BAD(init, 7);
    BAD(anneal_sigma_start, 0.5);
    sodnf_params_default(&p);
    p.anneal_sigma = 1;
    p.T_anneal = 0;
    expect_bad(&p, "T_anneal");
}

/* auto: gram where the weights are the larger read (4 n_obs >= n_som) */
static void test_engine_auto(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    assert_int_equal(p.engine, SODNF_ENGINE_AUTO);
    assert_int_equal(sodnf_engine_resolve(SODNF_ENGINE_AUTO, 150, 600), SODNF_ENGINE_GRAM);
    assert_int_equal(sodnf_engine_resolve(SODNF_ENGINE_AUTO, 700, 600), SODNF_ENGINE_GRAM);
    assert_int_equal(sodnf_engine_resolve(SODNF_ENGINE_AUTO, 150, 2048), SODNF_ENGINE_DIRECT);
    assert_int_equal(sodnf_engine_resolve(SODNF_ENGINE_AUTO, 512, 2048), SODNF_ENGINE_GRAM);
    assert_int_equal(sodnf_engine_resolve(SODNF_ENGINE_AUTO, 511, 2048), SODNF_ENGINE_DIRECT);
    assert_int_equal(sodnf_engine_resolve(SODNF_ENGINE_GRAM, 150, 2048), SODNF_ENGINE_GRAM);
    assert_int_equal(sodnf_engine_resolve(SODNF_ENGINE_DIRECT, 700, 600), SODNF_ENGINE_DIRECT);
}

static void test_hash(void **state)
{
    (void)state;
    sodnf_params_t a, b;
    sodnf_params_default(&a);
    sodnf_params_default(&b);
    assert_true(sodnf_params_hash(&a) == sodnf_params_hash(&b));
    b.k_bp = 0.71;
    assert_true(sodnf_params_hash(&a) != sodnf_params_hash(&b));
}

static void test_keys_cover_struct(void **state)
{
    (void)state;
    size_t n;
    const sodnf_config_key_t *k = sodnf_params_keys(&n);
    assert_true(n >= 20);
    sodnf_params_t p;
    sodnf_params_default(&p);
    sodnf_config_group_t g = {k, n, &p};
    char err[256];
    assert_int_equal(sodnf_config_set(&g, 1, "k_bp", "0.25", err, sizeof err), 0);
    assert_close(p.k_bp, 0.25, 0);
    assert_int_equal(sodnf_config_set(&g, 1, "init", "gaussian", err, sizeof err), 0);
    assert_int_equal(p.init, SODNF_INIT_GAUSSIAN);
    assert_int_equal(sodnf_config_set(&g, 1, "n_som", "1", err, sizeof err), -1);
    assert_non_null(strstr(err, "n_som"));
}

/* docs/parameters.md is the user's reference: its table and its reasons
 * name every key (run from the repository root, as make test does). */
static void test_docs_list_every_key(void **state)
{
    (void)state;
    const char *docs[] = {"docs/parameters.md"};
    for (int d = 0; d < 1; d++) {
        FILE *f = fopen(docs[d], "r");
        if (!f)
            fail_msg("cannot open %s (run from the repository root)", docs[d]);
        static char text[1 << 17];
        size_t n = fread(text, 1, sizeof text - 1, f);
        text[n] = 0;
        fclose(f);
        size_t nk;
        const sodnf_config_key_t *k = sodnf_params_keys(&nk);
        for (size_t i = 0; i < nk; i++) {
            char needle[64];
            snprintf(needle, sizeof needle, "`%s`", k[i].name);
            if (!strstr(text, needle))
                fail_msg("%s does not document %s", docs[d], k[i].name);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults_valid),
        cmocka_unit_test(test_every_bad_value_named),
        cmocka_unit_test(test_hash),
        cmocka_unit_test(test_engine_auto),
        cmocka_unit_test(test_keys_cover_struct),
        cmocka_unit_test(test_docs_list_every_key),
    };
    return cmocka_run_group_tests_name("params", tests, NULL, NULL);
}
