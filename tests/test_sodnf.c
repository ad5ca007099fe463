#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/sodnf.h"
#include "sodnf/offline/synth.h"

static sodnf_t *make(sodnf_params_t *p)
{
    char err[256];
    sodnf_t *s = sodnf_create(p, err, sizeof err);
    if (!s)
        fail_msg("sodnf_create: %s", err);
    return s;
}

/* ---- an independent double-precision reference of one presentation ---- */

typedef struct {
    int n, m;
    double *a; /* a[i + j*m] */
    double *u;
    double *rate; /* per-neuron learning-rate factors, or NULL (all 1) */
    double *bias; /* added to every step's drive, or NULL */
} ref_t;

static void ref_present(ref_t *R, const sodnf_params_t *p, const float *q)
{
    int n = R->n, m = R->m;
    double qn = 0, *qh = calloc(m, sizeof(double));
    for (int i = 0; i < m; i++)
        qn += (double)q[i] * q[i];
    for (int i = 0; i < m; i++)
        qh[i] = q[i] / sqrt(qn);
    double sigma = n / p->k_sigma_w;
    double *up = calloc(n, sizeof(double)), *s = calloc(n, sizeof(double));
    double *c = calloc(m, sizeof(double)), *z = calloc(m, sizeof(double));
    double *unew = calloc(n, sizeof(double));
    for (int i = 0; i < n; i++)
        R->u[i] = p->r;
    for (int step = 0; step < p->c_T; step++) {
        for (int j = 0; j < n; j++)
            up[j] = R->u[j] > 0 ? R->u[j] : 0;
        double cn = 0;
        for (int i = 0; i < m; i++) {
            c[i] = 0;
            for (int j = 0; j < n; j++)
                c[i] += R->a[i + j * m] * up[j];
            cn += c[i] * c[i];
        }
        cn = sqrt(cn);
        for (int i = 0; i < m; i++)
            z[i] = qh[i] - (cn > 0 ? p->k_bp * c[i] / cn : 0);
        double mean = 0;
        for (int j = 0; j < n; j++) {
            s[j] = 0;
            for (int i = 0; i < m; i++)
                s[j] += p->C_som * R->a[i + j * m] * z[i];
            mean += s[j];
        }
        mean /= n;
        for (int x = 0; x < n; x++) {
            double conv = 0;
            for (int y = 0; y < n; y++) {
                int d = abs(x - y);
                if (n - d < d)
                    d = n - d;
                double w = p->A_w * exp(-(double)d * d / (2 * sigma * sigma)) - p->w_inhib;
                conv += w * (R->u[y] > 0 ? 1 : 0);
            }
            unew[x] = R->u[x] + p->dt / p->tau_u * (-R->u[x] + conv + p->r + s[x] - mean + (R->bias ? R->bias[x] : 0));
        }
        for (int j = 0; j < n; j++) {
            if (up[j] <= 0)
                continue;
            double nn = 0;
            for (int i = 0; i < m; i++) {
                R->a[i + j * m] += p->dt / p->tau_a * up[j] * (R->rate ? R->rate[j] : 1) * qh[i];
                nn += R->a[i + j * m] * R->a[i + j * m];
            }
            for (int i = 0; i < m; i++)
                R->a[i + j * m] /= sqrt(nn);
        }
        memcpy(R->u, unew, sizeof(double) * n);
    }
    free(qh);
    free(up);
    free(s);
    free(c);
    free(z);
    free(unew);
}

static void matches_reference(int engine)
{
    sodnf_params_t p;
    sodnf_params_faithful(&p); /* the reference has no schedules */
    p.engine = engine;
    p.n_som = 48;
    p.n_obs = 5;
    p.c_T = 25;
    p.tau_a = 5; /* fast learning so the weights visibly move */
    p.k_sigma_w = 8;
    sodnf_t *s = make(&p);
    ref_t R = {p.n_som, p.n_obs, malloc(sizeof(double) * 48 * 5), malloc(sizeof(double) * 48), NULL, NULL};
    float *w = malloc(sizeof(float) * 48 * 5);
    sodnf_sol_get_weights(sodnf_sol(s), w);
    for (int i = 0; i < 48 * 5; i++)
        R.a[i] = w[i];
    float inputs[3][5] = {{1, -2, 0.5f, 3, -1}, {0.2f, 0.1f, -0.4f, 2, 1}, {-1, -1, 1, 1, 0}};
    int ignited = 0;
    for (int k = 0; k < 3; k++) {
        sodnf_peak_t c;
        assert_int_equal(sodnf_present(s, inputs[k], &c), 0);
        ref_present(&R, &p, inputs[k]);
        const double *u = sodnf_dnf_u(sodnf_dnf(s));
        for (int j = 0; j < 48; j++) {
            assert_close(u[j], R.u[j], 1e-4); /* float32 weights vs double */
            ignited += u[j] > 0;
        }
        sodnf_sol_get_weights(sodnf_sol(s), w);
        for (int i = 0; i < 48 * 5; i++)
            assert_close(w[i], R.a[i], 1e-5);
    }
    assert_true(ignited > 0); /* the comparison covered the active path */
    free(w);
    free(R.a);
    free(R.u);
    sodnf_destroy(s);
}

/* Both engines against the same reference: the Gram-space step is the
 * model, not an approximation of it. */
static void test_matches_reference(void **state)
{
    (void)state;
    matches_reference(SODNF_ENGINE_DIRECT);
    matches_reference(SODNF_ENGINE_GRAM);
}

/* The two engines side by side on the same seed and inputs, with the
 * defaults (annealing, Gaussian weights): the same valid flag and a centre
 * within one neuron on nearly every presentation, the weights close. */
static void test_engines_agree(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_som = 200;
    p.n_obs = 96;
    p.T_anneal = 60;
    p.gram_refresh = 37; /* several exact refreshes inside the run */
    p.engine = SODNF_ENGINE_DIRECT;
    sodnf_t *d = make(&p);
    p.engine = SODNF_ENGINE_GRAM;
    sodnf_t *g = make(&p);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 17);
    float protos[5 * 96], x[96];
    sodnf_synth_prototypes(protos, 5, 96, &r);
    int agree = 0, n = 300, valid = 0;
    static float wd[200 * 96], wg[200 * 96];
    for (int t = 0; t < n; t++) {
        sodnf_synth_sample(protos + (t % 5) * 96, 96, 0.5, &r, x);
        sodnf_peak_t cd, cg;
        assert_int_equal(sodnf_present(d, x, &cd), 0);
        assert_int_equal(sodnf_present(g, x, &cg), 0);
        double dc = fabs(cd.centre - cg.centre);
        if (dc > 100)
            dc = 200 - dc;
        agree += cd.valid == cg.valid && (!cd.valid || dc <= 1);
        valid += cd.valid;
        if (t == 99) {
            sodnf_sol_get_weights(sodnf_sol(d), wd);
            sodnf_sol_get_weights(sodnf_sol(g), wg);
            for (int i = 0; i < 200 * 96; i++)
                assert_close(wg[i], wd[i], 1e-5);
        }
    }
    assert_true(valid > n / 2);
    if (agree < n * 995 / 1000)
        fail_msg("engines agree on %d of %d presentations", agree, n);
    double last, max;
    int64_t refreshes;
    sodnf_sol_gram_stats(sodnf_sol(g), &last, &max, &refreshes);
    assert_true(refreshes >= 300 / 37);
    assert_true(max <= 1e-6);
    sodnf_destroy(d);
    sodnf_destroy(g);
}

/* ---- determinism ---- */

static void run_seeded(uint64_t seed, double q, float *w_out, double *centres)
{
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_som = 128;
    p.n_obs = 64;
    p.seed = seed;
    p.q = q;
    sodnf_t *s = make(&p);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 99);
    float protos[3 * 64], x[64];
    sodnf_synth_prototypes(protos, 3, 64, &r);
    for (int t = 0; t < 30; t++) {
        sodnf_synth_sample(protos + (t % 3) * 64, 64, 0.3, &r, x);
        sodnf_peak_t c;
        sodnf_present(s, x, &c);
        centres[t] = c.weighted;
    }
    sodnf_sol_get_weights(sodnf_sol(s), w_out);
    sodnf_destroy(s);
}

/* An engine of auto is resolved at create, and get_params says which. */
static void test_auto_engine_resolved(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_obs = 150;
    sodnf_t *s = make(&p); /* 2048 neurons: direct */
    assert_int_equal(sodnf_get_params(s)->engine, SODNF_ENGINE_DIRECT);
    sodnf_destroy(s);
    p.n_som = 600;
    p.k_sigma_w = 26;
    s = make(&p);
    assert_int_equal(sodnf_get_params(s)->engine, SODNF_ENGINE_GRAM);
    sodnf_destroy(s);
}

static void test_bit_identical(void **state)
{
    (void)state;
    static float w1[128 * 64], w2[128 * 64];
    double c1[30], c2[30];
    double qs[] = {0.0, 0.05};
    for (int k = 0; k < 2; k++) {
        run_seeded(42, qs[k], w1, c1);
        run_seeded(42, qs[k], w2, c2);
        assert_memory_equal(w1, w2, sizeof w1);
        assert_memory_equal(c1, c2, sizeof c1);
    }
    run_seeded(43, 0.05, w2, c2);
    assert_memory_not_equal(w1, w2, sizeof w1);
}

static void test_bad_input_changes_nothing(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_som = 64;
    p.n_obs = 16;
    sodnf_t *s = make(&p);
    static float before[64 * 16], after[64 * 16];
    float x[16];
    for (int i = 0; i < 16; i++)
        x[i] = (float)i - 7;
    sodnf_sol_get_weights(sodnf_sol(s), before);
    sodnf_rng_t r0 = *sodnf_rng(s);
    x[3] = NAN;
    sodnf_peak_t c;
    assert_int_equal(sodnf_present(s, x, &c), -1);
    x[3] = INFINITY;
    assert_int_equal(sodnf_present(s, x, &c), -1);
    sodnf_sol_get_weights(sodnf_sol(s), after);
    assert_memory_equal(before, after, sizeof before);
    assert_memory_equal(&r0, sodnf_rng(s), sizeof r0);
    assert_int_equal(sodnf_presentations(s), 0);
    /* a zero vector: no input drive, nothing ignites, nothing learnt */
    memset(x, 0, sizeof x);
    assert_int_equal(sodnf_present(s, x, &c), 0);
    assert_false(c.valid);
    assert_int_equal(c.region_length, 0);
    sodnf_sol_get_weights(sodnf_sol(s), after);
    assert_memory_equal(before, after, sizeof before);
    assert_int_equal(sodnf_presentations(s), 1);
    sodnf_destroy(s);
}

static void test_create_rejects_bad_params(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.tau_u = -1;
    char err[256] = "";
    assert_null(sodnf_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "tau_u"));
}

/* use_anneal against the reference, both engines: each neuron learns at
 * anneal_lr_start^(1 - use/use_anneal) times dt/tau_a (1 once its use
 * reaches use_anneal), its use growing by u_j / max u after each
 * presentation it ends active in; the global clock no longer matters. */
static void use_anneal_matches_reference(int engine, double recruit)
{
    sodnf_params_t p;
    sodnf_params_faithful(&p);
    p.engine = engine;
    p.n_som = 48;
    p.n_obs = 5;
    p.c_T = 25;
    p.tau_a = 20;
    p.k_sigma_w = 8;
    p.anneal_lr = 1;
    p.anneal_lr_start = 4;
    p.T_anneal = 2; /* the global schedule would differ from the first on */
    p.use_anneal = 1.5;
    p.recruit = recruit;
    sodnf_t *s = make(&p);
    assert_close(sodnf_eta_for(s, 0), p.dt / p.tau_a, 1e-15);
    double use[48] = {0}, rate[48], bias[48];
    ref_t R = {48, 5, malloc(sizeof(double) * 48 * 5), malloc(sizeof(double) * 48), rate, recruit > 0 ? bias : NULL};
    float w[48 * 5];
    sodnf_sol_get_weights(sodnf_sol(s), w);
    for (int i = 0; i < 48 * 5; i++)
        R.a[i] = w[i];
    float inputs[4][5] = {{1, -2, 0.5f, 3, -1}, {0.2f, 0.1f, -0.4f, 2, 1}, {1, -2, 0.4f, 3, -1}, {-1, -1, 1, 1, 0}};
    int partial = 0, worn = 0;
    for (int k = 0; k < 4; k++) {
        double fm = 0;
        for (int j = 0; j < 48; j++) {
            rate[j] = use[j] >= 1.5 ? 1 : pow(4, 1 - use[j] / 1.5);
            bias[j] = use[j] >= 1.5 ? 0 : 1 - use[j] / 1.5; /* freshness */
            fm += bias[j] / 48;
        }
        for (int j = 0; j < 48; j++)
            bias[j] = p.C_som * recruit * (bias[j] - fm);
        sodnf_peak_t c;
        assert_int_equal(sodnf_present(s, inputs[k], &c), 0);
        ref_present(&R, &p, inputs[k]);
        double top = 0;
        for (int j = 0; j < 48; j++)
            top = R.u[j] > top ? R.u[j] : top;
        for (int j = 0; j < 48; j++)
            if (R.u[j] > 0)
                use[j] += R.u[j] / top;
        const double *u = sodnf_dnf_u(sodnf_dnf(s)), *got = sodnf_use(s);
        for (int j = 0; j < 48; j++) {
            assert_close(u[j], R.u[j], 1e-4);
            assert_close(got[j], use[j], 1e-3);
            partial += rate[j] > 1 && rate[j] < 4;
            worn += rate[j] == 1;
        }
        sodnf_sol_get_weights(sodnf_sol(s), w);
        for (int i = 0; i < 48 * 5; i++)
            assert_close(w[i], R.a[i], 1e-5);
    }
    /* the comparison covered fresh, part-used and (without recruit, which
     * sends each input to fresh neurons) worn neurons */
    assert_true(partial > 0 && (worn > 0 || recruit > 0));
    free(R.a);
    free(R.u);
    sodnf_destroy(s);
}

static void test_use_anneal_matches_reference(void **state)
{
    (void)state;
    use_anneal_matches_reference(SODNF_ENGINE_DIRECT, 0);
    use_anneal_matches_reference(SODNF_ENGINE_GRAM, 0);
    /* recruit: the drive tilted towards the fresh neurons, every step */
    use_anneal_matches_reference(SODNF_ENGINE_DIRECT, 0.3);
    use_anneal_matches_reference(SODNF_ENGINE_GRAM, 0.3);
}

/* Its state: off gives none; set checks every value first and changes
 * nothing on a bad one; recognition leaves the use alone. The key needs
 * anneal_lr and is off in the faithful and thesis presets. */
static void test_use_anneal_state_and_keys(void **state)
{
    (void)state;
    sodnf_params_t p;
    const char *presets[] = {"faithful", "thesis"};
    for (int k = 0; k < 2; k++) {
        assert_int_equal(sodnf_params_preset(&p, presets[k]), 0);
        assert_true(p.use_anneal == 0);
    }
    sodnf_params_faithful(&p);
    p.n_obs = 5;
    p.n_som = 48; /* a field that ignites on these inputs (as above) */
    p.c_T = 25;
    p.k_sigma_w = 8;
    sodnf_t *s = make(&p);
    assert_null(sodnf_use(s));
    double z[48] = {0};
    assert_int_equal(sodnf_use_set(s, z, 48), -1);
    sodnf_destroy(s);
    p.use_anneal = 3;
    char err[256];
    assert_null(sodnf_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "use_anneal"));
    p.use_anneal = 0;
    p.recruit = 0.1;
    p.anneal_lr = 1;
    p.T_anneal = 10;
    assert_null(sodnf_create(&p, err, sizeof err));
    assert_non_null(strstr(err, "recruit: needs use_anneal"));
    p.recruit = 0;
    p.use_anneal = 3;
    p.anneal_lr = 1;
    p.T_anneal = 10;
    uint64_t h_on = sodnf_params_hash(&p);
    s = make(&p);
    double use[48];
    for (int j = 0; j < 48; j++)
        use[j] = j % 7;
    assert_int_equal(sodnf_use_set(s, use, 48), 0);
    assert_memory_equal(sodnf_use(s), use, sizeof use);
    double bad[3] = {-1e-9, NAN, 2e15};
    for (int k = 0; k < 3; k++) {
        double b[48];
        memcpy(b, use, sizeof b);
        b[30] = bad[k];
        assert_int_equal(sodnf_use_set(s, b, 48), -1);
        assert_memory_equal(sodnf_use(s), use, sizeof use);
    }
    assert_int_equal(sodnf_use_set(s, use, 47), -1);
    float x[5] = {1, -2, 0.5f, 3, -1};
    sodnf_peak_t c;
    assert_int_equal(sodnf_recognise(s, x, &c), 0);
    assert_memory_equal(sodnf_use(s), use, sizeof use);
    /* learning adds to the use of the neurons active at the end */
    assert_int_equal(sodnf_present(s, x, &c), 0);
    const double *u = sodnf_dnf_u(sodnf_dnf(s));
    int active = 0;
    for (int j = 0; j < 48; j++) {
        active += u[j] > 0;
        assert_true(u[j] > 0 ? sodnf_use(s)[j] > use[j] : sodnf_use(s)[j] == use[j]);
    }
    assert_true(active > 0);
    sodnf_destroy(s);
    /* hashed when on (a state learnt with it means something else), not
     * when off (states saved before the key existed resume) */
    p.use_anneal = 0;
    assert_true(sodnf_params_hash(&p) != h_on);
    p.use_anneal = 4;
    assert_true(sodnf_params_hash(&p) != h_on);
}

static void test_anneal_schedules(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_obs = 8;
    p.n_som = 600;
    p.k_sigma_w = 26;
    p.anneal_sigma = p.anneal_lr = 1;
    p.T_anneal = 100;
    sodnf_t *s = make(&p);
    double fin = 600 / 26.0, eta = 0.5 / 3600;
    assert_close(sodnf_sigma_for(s, 0), 3 * fin, 1e-12);
    assert_close(sodnf_sigma_for(s, 50), sqrt(3) * fin, 1e-12);
    assert_close(sodnf_sigma_for(s, 100), fin, 1e-12);
    assert_close(sodnf_sigma_for(s, 5000), fin, 1e-12);
    assert_close(sodnf_eta_for(s, 0), 4 * eta, 1e-15);
    assert_close(sodnf_eta_for(s, 50), 2 * eta, 1e-15);
    assert_close(sodnf_eta_for(s, 100), eta, 1e-15);
    float x[8] = {1, 2, 3, 4, -1, -2, -3, -4};
    sodnf_peak_t c;
    sodnf_present(s, x, &c);
    assert_close(sodnf_dnf_sigma(sodnf_dnf(s)), 3 * fin, 1e-12);
    sodnf_set_presentations(s, 100);
    sodnf_present(s, x, &c);
    assert_close(sodnf_dnf_sigma(sodnf_dnf(s)), fin, 1e-12);
    /* the kernel really was recomputed for the new sigma */
    const double *w = sodnf_dnf_kernel(sodnf_dnf(s));
    assert_close(w[10], p.A_w * exp(-100 / (2 * fin * fin)) - p.w_inhib, 1e-12);
    sodnf_destroy(s);
    sodnf_params_faithful(&p);
    p.n_obs = 8;
    s = make(&p);
    assert_close(sodnf_sigma_for(s, 0), fin, 1e-12); /* off: faithful model */
    assert_close(sodnf_eta_for(s, 0), eta, 1e-15);
    sodnf_destroy(s);
}

/* ---- learning: classes settle at separate places ---- */

typedef struct {
    int K, per, passes;
    double noise;
    double min_single; /* fraction of presentations that must end in one peak */
    sodnf_params_t p;
} learn_cfg_t;

static void check_learning(learn_cfg_t *L)
{
    int nobs = L->p.n_obs, n = L->K * L->per, nsom = L->p.n_som;
    sodnf_t *s = make(&L->p);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 2024);
    float *protos = malloc(sizeof(float) * L->K * nobs), *x = malloc(sizeof(float) * nobs);
    sodnf_synth_prototypes(protos, L->K, nobs, &r);
    int *order = malloc(sizeof(int) * n);
    double *pos = malloc(sizeof(double) * n);
    int *cls = malloc(sizeof(int) * n);
    int single = 0, total = 0, valid_last = 0;
    for (int i = 0; i < n; i++)
        order[i] = i % L->K;
    for (int pass = 0; pass < L->passes; pass++) {
        sodnf_synth_shuffle(order, n, &r);
        for (int t = 0; t < n; t++) {
            sodnf_synth_sample(protos + order[t] * nobs, nobs, L->noise, &r, x);
            sodnf_peak_t c;
            assert_int_equal(sodnf_present(s, x, &c), 0);
            total++;
            int one = c.num_regions == 1 && c.region_length < nsom;
            if (!one)
                print_message("presentation %d: %d regions, %d active\n", total - 1,
                              c.num_regions, c.region_length);
            single += one;
            if (pass == L->passes - 1) {
                pos[t] = c.valid ? c.centre : -1;
                cls[t] = order[t];
                valid_last += c.valid;
            }
        }
    }
    assert_true(single >= L->min_single * total);
    assert_true(valid_last >= L->min_single * n);
    /* Per class: circular mean and the largest deviation from it. */
    double mean[16], spread[16];
    for (int k = 0; k < L->K; k++) {
        double sx = 0, sy = 0;
        for (int t = 0; t < n; t++)
            if (cls[t] == k && pos[t] >= 0) {
                sx += cos(2 * M_PI * pos[t] / nsom);
                sy += sin(2 * M_PI * pos[t] / nsom);
            }
        mean[k] = atan2(sy, sx) * nsom / (2 * M_PI);
        spread[k] = 0;
        for (int t = 0; t < n; t++)
            if (cls[t] == k && pos[t] >= 0) {
                double d = fabs(sodnf_centroid_ring_diff(mean[k], pos[t], nsom));
                if (d > spread[k])
                    spread[k] = d;
            }
        print_message("class %d: mean %.1f, max deviation %.1f neurons\n", k, mean[k],
                      spread[k]);
    }
    /* "A small neighbourhood": every presentation of a class within 10 % of
     * the ring of its class mean; different classes: their means further
     * apart than both neighbourhoods together. */
    for (int a = 0; a < L->K; a++) {
        assert_true(spread[a] <= 0.1 * nsom);
        for (int b = a + 1; b < L->K; b++) {
            double d = fabs(sodnf_centroid_ring_diff(mean[a], mean[b], nsom));
            if (!(d > spread[a] + spread[b]))
                fail_msg("classes %d and %d overlap: means %.1f apart, spreads %.1f %.1f", a, b,
                         d, spread[a], spread[b]);
        }
    }
    free(protos);
    free(x);
    free(order);
    free(pos);
    free(cls);
    sodnf_destroy(s);
}

/* The fit is read from the weights as they were before the presentation
 * learnt (docs/model.md: novelty = 1 - fit): cos(q^, W0 [u]+) over the
 * final field u, worked here from the weights taken before presenting and
 * the last step's u, for both engines; a recognition (no learning) reads
 * the same weights and gives the same fit for the same field. */
typedef struct {
    double u[2048];
    int n;
} last_u_t;

static void keep_u(int step, const double *u, int n, void *user)
{
    (void)step;
    last_u_t *L = user;
    L->n = n;
    memcpy(L->u, u, sizeof(double) * (size_t)n);
}

static void test_fit_before_learning(void **state)
{
    (void)state;
    for (int engine = SODNF_ENGINE_DIRECT; engine <= SODNF_ENGINE_GRAM; engine++) {
        sodnf_params_t p;
        sodnf_params_default(&p);
        p.n_som = 256;
        p.n_obs = 40;
        p.engine = engine;
        p.tau_a = 20; /* learning large enough to move the fit */
        sodnf_t *s = make(&p);
        sodnf_rng_t r;
        sodnf_rng_seed(&r, 11);
        float protos[3 * 40], q[40];
        sodnf_synth_prototypes(protos, 3, 40, &r);
        static float w0[256 * 40];
        static last_u_t L;
        sodnf_set_step_hook(s, keep_u, &L);
        int checked = 0;
        for (int t = 0; t < 30; t++) {
            sodnf_synth_sample(protos + (t % 3) * 40, 40, 0.3, &r, q);
            sodnf_sol_get_weights(sodnf_sol(s), w0);
            sodnf_peak_t pk;
            assert_int_equal(sodnf_present(s, q, &pk), 0);
            double qn = 0, c[40] = {0}, cq = 0, cc = 0;
            for (int i = 0; i < 40; i++)
                qn += (double)q[i] * q[i];
            for (int j = 0; j < 256; j++)
                if (L.u[j] > 0)
                    for (int i = 0; i < 40; i++)
                        c[i] += L.u[j] * w0[i + j * 40];
            for (int i = 0; i < 40; i++) {
                cq += c[i] * q[i] / sqrt(qn);
                cc += c[i] * c[i];
            }
            double want = cc > 0 ? cq / sqrt(cc) : 0;
            assert_close(pk.fit, want, 2e-5);
            /* the weights the fit came from are not the ones after
             * learning: read from those, the fit would differ */
            static float w1[256 * 40];
            sodnf_sol_get_weights(sodnf_sol(s), w1);
            double c1[40] = {0}, cq1 = 0, cc1 = 0;
            for (int j = 0; j < 256; j++)
                if (L.u[j] > 0)
                    for (int i = 0; i < 40; i++)
                        c1[i] += L.u[j] * w1[i + j * 40];
            for (int i = 0; i < 40; i++) {
                cq1 += c1[i] * q[i] / sqrt(qn);
                cc1 += c1[i] * c1[i];
            }
            checked += cc > 0 && fabs((cc1 > 0 ? cq1 / sqrt(cc1) : 0) - want) > 1e-3;
        }
        assert_true(checked > 20);
        sodnf_destroy(s);
    }
}

/* Novelty is high for the first presentations of a cluster the field has
 * not seen and low for a learnt one (hand-built clusters): read before
 * learning, a new type's first presentation is never already familiar. */
static void test_new_cluster_is_novel(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_som = 512;
    p.n_obs = 60;
    sodnf_t *s = make(&p);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 5);
    float protos[3 * 60], q[60];
    sodnf_synth_prototypes(protos, 3, 60, &r);
    sodnf_peak_t pk;
    /* two clusters learnt, 40 presentations each */
    for (int t = 0; t < 80; t++) {
        sodnf_synth_sample(protos + (t % 2) * 60, 60, 0.2, &r, q);
        assert_int_equal(sodnf_present(s, q, &pk), 0);
    }
    double known = 0, fresh;
    for (int t = 0; t < 10; t++) {
        sodnf_synth_sample(protos + (t % 2) * 60, 60, 0.2, &r, q);
        assert_int_equal(sodnf_present(s, q, &pk), 0);
        known += (1 - pk.fit) / 10;
    }
    sodnf_synth_sample(protos + 2 * 60, 60, 0.2, &r, q);
    assert_int_equal(sodnf_present(s, q, &pk), 0);
    fresh = 1 - pk.fit;
    print_message("novelty: known %.3f, the new cluster's first %.3f\n", known, fresh);
    assert_true(known < 0.25);
    assert_true(fresh > 0.5);
    assert_true(fresh > 3 * known);
    sodnf_destroy(s);
}

/* sodnf_restart, hand-worked: the neurons active at the end of the last
 * presentation (the hook's final u) lose the share of their use asked,
 * the others keep theirs; the next presentation adds u_j / max u to the
 * use again (the clock runs on from where it was turned back); without
 * use_anneal, or for a share outside 0..1, nothing changes and -1. */
static void test_restart_turns_back_the_clock(void **state)
{
    (void)state;
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_som = 256;
    p.n_obs = 40;
    p.use_anneal = 50;
    sodnf_t *s = make(&p);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 9);
    float protos[2 * 40], q[40];
    sodnf_synth_prototypes(protos, 2, 40, &r);
    static last_u_t L;
    sodnf_set_step_hook(s, keep_u, &L);
    sodnf_peak_t pk;
    for (int t = 0; t < 12; t++) {
        sodnf_synth_sample(protos + (t % 2) * 40, 40, 0.2, &r, q);
        assert_int_equal(sodnf_present(s, q, &pk), 0);
    }
    static double before[256], after[256];
    memcpy(before, sodnf_use(s), sizeof before);
    int active = 0;
    for (int j = 0; j < 256; j++)
        active += L.u[j] > 0;
    assert_true(active > 0);
    assert_int_equal(sodnf_restart(s, 0.75), active);
    memcpy(after, sodnf_use(s), sizeof after);
    for (int j = 0; j < 256; j++)
        assert_close(after[j], L.u[j] > 0 ? 0.25 * before[j] : before[j], 1e-12);
    assert_int_equal(sodnf_restart(s, -0.1), -1);
    assert_int_equal(sodnf_restart(s, 1.1), -1);
    assert_memory_equal(sodnf_use(s), after, sizeof after);
    /* the clock runs on: the next presentation adds its share of the peak */
    sodnf_synth_sample(protos, 40, 0.2, &r, q);
    assert_int_equal(sodnf_present(s, q, &pk), 0);
    double top = 0;
    for (int j = 0; j < 256; j++)
        top = L.u[j] > top ? L.u[j] : top;
    for (int j = 0; j < 256; j++)
        assert_close(sodnf_use(s)[j], after[j] + (L.u[j] > 0 ? L.u[j] / top : 0), 1e-9);
    sodnf_destroy(s);
    sodnf_params_default(&p);
    p.n_som = 64;
    p.n_obs = 10;
    s = make(&p);
    assert_int_equal(sodnf_restart(s, 0.5), -1);
    sodnf_destroy(s);
}

static void test_learning_separates_classes(void **state)
{
    (void)state;
    /* The faithful model's field: every presentation ends in exactly one peak. */
    learn_cfg_t L = {.K = 5, .per = 20, .passes = 3, .noise = 0.6, .min_single = 1.0};
    sodnf_params_faithful(&L.p);
    L.p.n_obs = 200;
    check_learning(&L);
}

static void test_learning_with_extensions(void **state)
{
    (void)state;
    /* While the kernel is still wide a presentation may split (measured: 1 of
     * 240 here, during the first pass), so allow 1 %. */
    learn_cfg_t L = {.K = 4, .per = 20, .passes = 3, .noise = 0.6, .min_single = 0.99};
    sodnf_params_default(&L.p); /* the defaults carry the extensions */
    L.p.n_obs = 150;
    L.p.T_anneal = 80;
    check_learning(&L);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_matches_reference),
        cmocka_unit_test(test_engines_agree),
        cmocka_unit_test(test_bit_identical),
        cmocka_unit_test(test_auto_engine_resolved),
        cmocka_unit_test(test_bad_input_changes_nothing),
        cmocka_unit_test(test_create_rejects_bad_params),
        cmocka_unit_test(test_anneal_schedules),
        cmocka_unit_test(test_use_anneal_matches_reference),
        cmocka_unit_test(test_use_anneal_state_and_keys),
        cmocka_unit_test(test_fit_before_learning),
        cmocka_unit_test(test_new_cluster_is_novel),
        cmocka_unit_test(test_restart_turns_back_the_clock),
        cmocka_unit_test(test_learning_separates_classes),
        cmocka_unit_test(test_learning_with_extensions),
    };
    return cmocka_run_group_tests_name("sodnf", tests, NULL, NULL);
}
