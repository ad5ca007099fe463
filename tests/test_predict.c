/* Partial reads (sodnf/predict.h) on a hand-built two-place field: the
 * weights at two places hold two movements' vectors, and halves of each
 * movement are read against them. */
#include "testutil.h"

#include <stdlib.h>

#include "sodnf/predict.h"
#include "sodnf/rng.h"

#define NF 60
#define N_SOM 200

/* Two movements of one arm (alpha, beta, eps over 2 s at 30 Hz): A lifts
 * the upper arm and bends the elbow; B lowers it and swings it out. */
static void movement(int cls, int64_t *ut, double *th, unsigned *valid)
{
    for (int i = 0; i < NF; i++) {
        double t = i / (NF - 1.0);
        double *a = th + i * SODNF_ARM_FRAME_ANGLES;
        for (int k = 0; k < SODNF_ARM_FRAME_ANGLES; k++)
            a[k] = 0;
        if (cls == 0) {
            a[SODNF_ARM_ALPHA] = 0.2 + 1.0 * t;
            a[SODNF_ARM_BETA] = 0.3;
            a[SODNF_ARM_EPS] = 1.0 + 0.5 * sin(M_PI * t);
        } else {
            a[SODNF_ARM_ALPHA] = 1.2 - 1.0 * t;
            a[SODNF_ARM_BETA] = 0.3 + 0.6 * t;
            a[SODNF_ARM_EPS] = 1.2 - 0.4 * t;
        }
        ut[i] = 1000000 + (int64_t)i * 33333;
        valid[i] = 0x7f;
    }
}

static sodnf_segment_demo_t view(int n, const int64_t *ut, const double *th, const unsigned *valid)
{
    sodnf_segment_demo_t d = {n, ut, th, valid, "", 1, 1};
    return d;
}

static void test_half_a_movement_names_its_place(void **state)
{
    (void)state;
    sodnf_vector_params_t vp;
    sodnf_vector_params_default(&vp);
    vp.arms = 1;
    char err[256];
    sodnf_vector_t *v = sodnf_vector_create(&vp, err, sizeof err);
    assert_non_null(v);
    int n_obs = sodnf_vector_n_obs(v);
    static int64_t ut[2][NF];
    static double th[2][NF * SODNF_ARM_FRAME_ANGLES];
    static unsigned valid[2][NF];
    double *raw[2];
    for (int c = 0; c < 2; c++) {
        movement(c, ut[c], th[c], valid[c]);
        raw[c] = malloc(sizeof(double) * (size_t)n_obs);
        sodnf_segment_demo_t d = view(NF, ut[c], th[c], valid[c]);
        assert_int_equal(sodnf_vector_resample(v, &d, raw[c]), SODNF_VECTOR_OK);
    }
    for (int k = 0; k < 4; k++) /* statistics of both, as learning gives them */
        sodnf_vector_observe(v, raw[k % 2]);
    /* the field: random weights, and each movement's vector at its place */
    sodnf_sol_t *sol = sodnf_sol_create(n_obs, N_SOM);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 3);
    sodnf_sol_init_uniform(sol, &r);
    float *w = malloc(sizeof(float) * (size_t)n_obs * N_SOM), *q = malloc(sizeof(float) * (size_t)n_obs);
    sodnf_sol_get_weights(sol, w);
    const int at[2] = {40, 140};
    for (int c = 0; c < 2; c++) {
        sodnf_vector_apply(v, raw[c], q);
        double nn = 0;
        for (int i = 0; i < n_obs; i++)
            nn += (double)q[i] * q[i];
        for (int i = 0; i < n_obs; i++)
            w[(size_t)at[c] * (size_t)n_obs + (size_t)i] = (float)(q[i] / sqrt(nn));
    }
    sodnf_sol_set_weights(sol, w);
    sodnf_places_params_t pp;
    sodnf_places_params_default(&pp);
    sodnf_places_t *places = sodnf_places_create(&pp, N_SOM, err, sizeof err);
    assert_non_null(places);
    for (int k = 0; k < 40; k++) {
        sodnf_places_out_t o;
        sodnf_places_update(places, k, 1, at[k % 2], 12, &o);
    }
    assert_int_equal(sodnf_places_count(places), 2);
    const sodnf_place_t *pt = sodnf_places_table(places);
    int id_of[2];
    for (int c = 0; c < 2; c++)
        id_of[c] = fabs(pt[0].centre - at[c]) < fabs(pt[1].centre - at[c]) ? pt[0].id : pt[1].id;
    assert_int_not_equal(id_of[0], id_of[1]);
    double *scratch = malloc(sizeof(double) * (size_t)n_obs);
    for (int c = 0; c < 2; c++) {
        /* half of it: its own place, the other the runner-up, about half
         * of the learnt movement matched (share within 0.15) */
        sodnf_predict_out_t pr;
        sodnf_segment_demo_t half = view(NF / 2, ut[c], th[c], valid[c]);
        assert_int_equal(sodnf_predict_read(v, &half, sol, places, NULL, scratch, q, &pr), 1);
        assert_int_equal(pr.place, id_of[c]);
        assert_int_equal(pr.runner_up, id_of[1 - c]);
        assert_true(pr.confidence > pr.runner_up_confidence);
        assert_float_equal(pr.share, 0.5, 0.15);
        /* the whole of it: matched at share 1, nearly exactly */
        sodnf_segment_demo_t whole = view(NF, ut[c], th[c], valid[c]);
        assert_int_equal(sodnf_predict_read(v, &whole, sol, places, NULL, scratch, q, &pr), 1);
        assert_int_equal(pr.place, id_of[c]);
        assert_float_equal(pr.share, 1.0, 1e-9);
        assert_true(pr.confidence > 0.999);
    }
    /* nothing learnt by reading: the statistics are as they were */
    assert_int_equal(sodnf_vector_count(v), 4);
    /* no place yet: nothing said */
    sodnf_places_t *empty = sodnf_places_create(&pp, N_SOM, err, sizeof err);
    sodnf_predict_out_t pr;
    sodnf_segment_demo_t half = view(NF / 2, ut[0], th[0], valid[0]);
    assert_int_equal(sodnf_predict_read(v, &half, sol, empty, NULL, scratch, q, &pr), 0);
    assert_int_equal(pr.place, -1);
    sodnf_places_destroy(empty);
    sodnf_places_destroy(places);
    sodnf_sol_destroy(sol);
    sodnf_vector_destroy(v);
    free(scratch);
    free(w);
    free(q);
    free(raw[0]);
    free(raw[1]);
}

/* apply_prefix at share 1 is apply; at a smaller share, sample m is
 * centred on the mean at m x share of the way (checked against a direct
 * interpolation of the mean). */
static void test_prefix_scaling(void **state)
{
    (void)state;
    sodnf_vector_params_t vp;
    sodnf_vector_params_default(&vp);
    vp.arms = 1;
    vp.M = 11;
    char err[256];
    sodnf_vector_t *v = sodnf_vector_create(&vp, err, sizeof err);
    int n = sodnf_vector_n_obs(v);
    double raw[64], raw2[64];
    float a[64], b[64];
    for (int i = 0; i < n; i++) {
        raw[i] = 0.1 * i;
        raw2[i] = 0.3 * sin(0.2 * i);
    }
    sodnf_vector_observe(v, raw);
    sodnf_vector_observe(v, raw2);
    sodnf_vector_apply(v, raw2, a);
    sodnf_vector_apply_prefix(v, raw2, 1.0, b);
    for (int i = 0; i < n; i++)
        assert_float_equal(a[i], b[i], 1e-6);
    sodnf_vector_apply_prefix(v, raw2, 0.5, b);
    const double *mean = sodnf_vector_mean(v);
    for (int blk = 0; blk < n / 11; blk++) {
        double sd = sodnf_vector_std(v, blk);
        for (int m = 0; m < 11; m++) {
            double pos = 0.5 * m, c = mean[blk * 11 + (int)pos];
            if ((int)pos + 1 < 11)
                c += (pos - (int)pos) * (mean[blk * 11 + (int)pos + 1] - mean[blk * 11 + (int)pos]);
            assert_float_equal(b[blk * 11 + m], (raw2[blk * 11 + m] - c) / sd, 1e-5);
        }
    }
    sodnf_vector_destroy(v);
}

/* A read that would cost more than SODNF_PREDICT_WORK_MAX (a large M and
 * many places) is skipped (-1), never made late; with fewer places the
 * same read is made. */
static void test_too_costly_reads_skipped(void **state)
{
    (void)state;
    sodnf_vector_params_t vp;
    sodnf_vector_params_default(&vp);
    vp.arms = 1;
    vp.M = 10000;
    char err[256];
    sodnf_vector_t *v = sodnf_vector_create(&vp, err, sizeof err);
    assert_non_null(v);
    int n_obs = sodnf_vector_n_obs(v);
    sodnf_sol_t *sol = sodnf_sol_create(n_obs, N_SOM);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 5);
    sodnf_sol_init_uniform(sol, &r);
    sodnf_places_params_t pp;
    sodnf_places_params_default(&pp);
    sodnf_places_t *few = sodnf_places_create(&pp, N_SOM, err, sizeof err),
                   *many = sodnf_places_create(&pp, N_SOM, err, sizeof err);
    for (int k = 0; k < 48; k++) {
        sodnf_places_out_t o;
        sodnf_places_update(few, k, 1, 20 + 100 * (k % 2), 12, &o);
        sodnf_places_update(many, k, 1, 10 + 25 * (k % 8), 8, &o);
    }
    int nf = sodnf_places_count(few), nm = sodnf_places_count(many);
    assert_true((double)nf * SODNF_PREDICT_SHARES * n_obs <= SODNF_PREDICT_WORK_MAX);
    assert_true((double)nm * SODNF_PREDICT_SHARES * n_obs > SODNF_PREDICT_WORK_MAX);
    static int64_t ut[NF];
    static double th[NF * SODNF_ARM_FRAME_ANGLES];
    static unsigned valid[NF];
    movement(0, ut, th, valid);
    sodnf_segment_demo_t half = view(NF / 2, ut, th, valid);
    double *scratch = malloc(sizeof(double) * (size_t)n_obs);
    float *q = malloc(sizeof(float) * (size_t)n_obs);
    sodnf_predict_out_t pr;
    assert_int_equal(sodnf_predict_read(v, &half, sol, many, NULL, scratch, q, &pr), -1);
    assert_int_equal(pr.place, -1);
    assert_int_equal(sodnf_predict_read(v, &half, sol, few, NULL, scratch, q, &pr), 1);
    assert_true(pr.place >= 0);
    free(scratch);
    free(q);
    sodnf_places_destroy(few);
    sodnf_places_destroy(many);
    sodnf_sol_destroy(sol);
    sodnf_vector_destroy(v);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_half_a_movement_names_its_place),
        cmocka_unit_test(test_prefix_scaling),
        cmocka_unit_test(test_too_costly_reads_skipped),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
