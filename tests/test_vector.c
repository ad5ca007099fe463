#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sodnf/vector.h"

#define MAXF 1000

typedef struct {
    int64_t utime[MAXF];
    double theta[MAXF * SODNF_ARM_FRAME_ANGLES];
    unsigned valid[MAXF];
    sodnf_segment_demo_t d;
} demo_buf_t;

/* n frames over [0, 1] s of angle k = f_k(t); frame times jittered if asked */
static void make_demo(demo_buf_t *b, int n, double (*f)(int k, double t), int jitter)
{
    for (int i = 0; i < n; i++) {
        double t = (double)i / (n - 1);
        if (jitter && i > 0 && i < n - 1)
            t += 0.3 / (n - 1) * sin(17.0 * i);
        b->utime[i] = (int64_t)(t * 1e6);
        for (int k = 0; k < SODNF_ARM_FRAME_ANGLES; k++)
            b->theta[i * SODNF_ARM_FRAME_ANGLES + k] = f(k, b->utime[i] * 1e-6);
        b->valid[i] = 0x3fff;
    }
    b->d = (sodnf_segment_demo_t){n, b->utime, b->theta, b->valid, "", 0, 0};
}

static double sine(int k, double t) { return sin(2 * M_PI * t + k) * (1 + 0.1 * k); }

static sodnf_vector_t *make_path(int M, int mask, double share, double floor_)
{
    sodnf_vector_params_t p;
    sodnf_vector_params_default(&p);
    p.M = M;
    p.mask = mask;
    p.path_share = share;
    p.path_floor = floor_;
    char err[128];
    sodnf_vector_t *v = sodnf_vector_create(&p, err, sizeof err);
    if (!v)
        fail_msg("%s", err);
    return v;
}

/* the clock-time tests: samples equally spaced in time alone */
static sodnf_vector_t *make(int M, int mask) { return make_path(M, mask, 0, 0); }

static demo_buf_t B, C;

/* Both arms, worked by hand: M 3, alpha and eps, time alone. Three
 * frames at 0, 0.25 and 1 s; the samples at 0, 0.5, 1 interpolate
 * between the 0.25 and 1 s frames at 1/3 of the way. The layout is the
 * right arm's alpha, eps, then the left arm's alpha, eps; each block
 * scaled by its own spread. */
static void test_two_arms_by_hand(void **state)
{
    (void)state;
    sodnf_vector_params_t p;
    sodnf_vector_params_default(&p);
    p.M = 3;
    p.mask = 1 << SODNF_ARM_ALPHA | 1 << SODNF_ARM_EPS;
    p.path_share = 0;
    p.arms = 2;
    p.arm_scale = SODNF_VECTOR_ARM_OWN;
    char err[128];
    sodnf_vector_t *v = sodnf_vector_create(&p, err, sizeof err);
    assert_non_null(v);
    assert_int_equal(sodnf_vector_n_obs(v), 12);
    static int64_t ut[3] = {0, 250000, 1000000};
    static double th[3 * SODNF_ARM_FRAME_ANGLES];
    static unsigned val[3] = {0x3fff, 0x3fff, 0x3fff};
    /* alpha_R 0, 1, 4; eps_R 1, 1, 1; alpha_L 0, 0, 3; eps_L 2, 5, 2 */
    double aR[3] = {0, 1, 4}, eR[3] = {1, 1, 1}, aL[3] = {0, 0, 3}, eL[3] = {2, 5, 2};
    for (int i = 0; i < 3; i++) {
        th[i * SODNF_ARM_FRAME_ANGLES + SODNF_ARM_ALPHA] = aR[i];
        th[i * SODNF_ARM_FRAME_ANGLES + SODNF_ARM_EPS] = eR[i];
        th[i * SODNF_ARM_FRAME_ANGLES + 7 + SODNF_ARM_ALPHA] = aL[i];
        th[i * SODNF_ARM_FRAME_ANGLES + 7 + SODNF_ARM_EPS] = eL[i];
        th[i * SODNF_ARM_FRAME_ANGLES + SODNF_ARM_BETA] = 99; /* not in the mask */
    }
    sodnf_segment_demo_t d = {3, ut, th, val, "", 1, 1};
    double raw[12];
    assert_int_equal(sodnf_vector_resample(v, &d, raw), SODNF_VECTOR_OK);
    /* at 0.5 s: 1/3 of the way from the 0.25 s frame to the 1 s one */
    double want[12] = {0, 2, 4, 1, 1, 1, 0, 1, 3, 2, 4, 2};
    for (int i = 0; i < 12; i++)
        assert_close(raw[i], want[i], 1e-12);
    /* statistics: one vector, mean = raw, so the applied vector is 0; the
     * std of each block over its 3 samples */
    sodnf_vector_observe(v, raw);
    double sd[4] = {sqrt(8.0 / 3), 1e-3 /* min_std */, sqrt(14.0 / 9), sqrt(8.0 / 9)};
    for (int a = 0; a < 4; a++)
        assert_close(sodnf_vector_std(v, a), sd[a], 1e-12);
    float out[12];
    sodnf_vector_apply(v, raw, out);
    for (int i = 0; i < 12; i++)
        assert_close(out[i], 0, 0);
    /* a second, all-zero vector: out = (0 - mean) / std per block */
    double zero[12] = {0};
    sodnf_vector_observe(v, zero);
    sodnf_vector_apply(v, zero, out);
    for (int i = 0; i < 12; i++) {
        /* pooled over 6 values: the block's 3 samples and three zeros */
        int a = i / 3;
        double s1 = 0, s2 = 0;
        for (int m = 0; m < 3; m++) {
            s1 += want[a * 3 + m];
            s2 += want[a * 3 + m] * want[a * 3 + m];
        }
        double mu = s1 / 6, var = s2 / 6 - mu * mu, sdv = sqrt(var) > 1e-3 ? sqrt(var) : 1e-3;
        assert_close(out[i], (0 - want[i] / 2) / sdv, 1e-5);
    }
    /* shared: an angle's spread pooled over both arms, each around its own
     * arm's mean. One vector: alpha over {0,2,4} (8/3 x 3) and {0,1,3}
     * (14/9 x 3): sqrt((8 + 14/3) / 6); eps over {1,1,1} and {2,4,2}:
     * sqrt((0 + 8/3) / 6) */
    sodnf_vector_params_t ps = p;
    ps.arm_scale = SODNF_VECTOR_ARM_SHARED;
    sodnf_vector_t *vs = sodnf_vector_create(&ps, err, sizeof err);
    sodnf_vector_observe(vs, want);
    double sds[4] = {sqrt((8 + 14.0 / 3) / 6), sqrt(8.0 / 3 / 6), sqrt((8 + 14.0 / 3) / 6), sqrt(8.0 / 3 / 6)};
    for (int a = 0; a < 4; a++)
        assert_close(sodnf_vector_std(vs, a), sds[a], 1e-12);
    /* activity: the right arm's path over its samples is 2 + 2 (alpha 0,
     * 2, 4; eps still), the left's sqrt(1 + 4) + sqrt(4 + 4); with
     * exponent 1 the busier (left) keeps 1, the right 4 / that */
    sodnf_vector_destroy(vs);
    ps.arm_activity = 1;
    vs = sodnf_vector_create(&ps, err, sizeof err);
    double aw[2];
    sodnf_vector_arm_weights(vs, want, aw);
    assert_close(aw[1], 1, 1e-15);
    assert_close(aw[0], 4 / (sqrt(5.0) + sqrt(8.0)), 1e-12);
    sodnf_vector_destroy(vs);
    /* a left arm seen in no frame: its block is NaN, the right arm's as
     * before; the statistics of the left arm do not move, its block
     * applies as 0; the state (with the arms' counts) round-trips */
    for (int i = 0; i < 3; i++)
        val[i] = 0x7f;
    assert_int_equal(sodnf_vector_resample(v, &d, raw), SODNF_VECTOR_OK);
    for (int i = 0; i < 6; i++)
        assert_close(raw[i], want[i], 1e-12);
    for (int i = 6; i < 12; i++)
        assert_true(isnan(raw[i]));
    assert_int_equal(sodnf_vector_raw_valid(v, raw), 1);
    double mean_before[12], sd_before[4];
    memcpy(mean_before, sodnf_vector_mean(v), sizeof mean_before);
    for (int a = 0; a < 4; a++)
        sd_before[a] = sodnf_vector_std(v, a);
    sodnf_vector_observe(v, raw);
    assert_int_equal(sodnf_vector_count(v), 3);
    for (int i = 6; i < 12; i++)
        assert_close(sodnf_vector_mean(v)[i], mean_before[i], 0);
    for (int a = 2; a < 4; a++)
        assert_close(sodnf_vector_std(v, a), sd_before[a], 0);
    /* the right arm's mean is over its three vectors */
    for (int i = 0; i < 6; i++)
        assert_close(sodnf_vector_mean(v)[i], 2 * want[i] / 3, 1e-12);
    sodnf_vector_apply(v, raw, out);
    for (int i = 6; i < 12; i++)
        assert_close(out[i], 0, 0);
    size_t sl = sodnf_vector_state_len(v);
    assert_int_equal(sl, 2 + 4 * 4 + 12 + 2);
    double st[64];
    sodnf_vector_state_get(v, st);
    assert_close(st[sl - 2], 3, 0); /* the right arm seen 3 times, the left twice */
    assert_close(st[sl - 1], 2, 0);
    sodnf_vector_t *v2 = sodnf_vector_create(&p, err, sizeof err);
    assert_int_equal(sodnf_vector_state_set(v2, st), 0);
    sodnf_vector_observe(v, zero);
    sodnf_vector_observe(v2, zero);
    assert_memory_equal(sodnf_vector_mean(v), sodnf_vector_mean(v2), sizeof(double) * 12);
    st[sl - 1] = 4; /* an arm seen more often than there were vectors: forged */
    assert_int_equal(sodnf_vector_state_set(v2, st), -1);
    sodnf_vector_destroy(v2);
    /* an arm seen in part (its alpha, never its eps) cannot be made whole */
    for (int i = 0; i < 3; i++)
        val[i] = 0x7f | 1u << (7 + SODNF_ARM_ALPHA);
    assert_int_equal(sodnf_vector_resample(v, &d, raw), SODNF_VECTOR_REJECT_UNOBSERVED);
    /* neither arm: nothing */
    for (int i = 0; i < 3; i++)
        val[i] = 0;
    assert_int_equal(sodnf_vector_resample(v, &d, raw), SODNF_VECTOR_REJECT_UNOBSERVED);
    /* raw entries: a NaN outside a whole arm's block, both arms NaN, an infinity: refused */
    double bad[12];
    memcpy(bad, want, sizeof bad);
    bad[7] = NAN;
    assert_int_equal(sodnf_vector_raw_valid(v, bad), 0);
    for (int i = 0; i < 12; i++)
        bad[i] = NAN;
    assert_int_equal(sodnf_vector_raw_valid(v, bad), 0);
    memcpy(bad, want, sizeof bad);
    for (int i = 6; i < 12; i++)
        bad[i] = INFINITY;
    assert_int_equal(sodnf_vector_raw_valid(v, bad), 0);
    for (int i = 0; i < 3; i++)
        val[i] = 0x3fff;
    sodnf_vector_destroy(v);
    /* a one-arm statistics file is not both arms' */
    p.arms = 1;
    sodnf_vector_t *one = sodnf_vector_create(&p, err, sizeof err);
    sodnf_vector_observe(one, raw);
    char path[] = "/tmp/sodnf-test-vec-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    assert_int_equal(sodnf_vector_save_stats(one, path, "test", err, sizeof err), 0);
    p.arms = 2;
    v = sodnf_vector_create(&p, err, sizeof err);
    assert_int_equal(sodnf_vector_load_stats(v, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "made for one arm, this run uses both arms"));
    /* and both arms' file round-trips */
    sodnf_vector_observe(v, raw);
    assert_int_equal(sodnf_vector_save_stats(v, path, "test", err, sizeof err), 0);
    sodnf_vector_t *w = sodnf_vector_create(&p, err, sizeof err);
    assert_int_equal(sodnf_vector_load_stats(w, path, err, sizeof err), 0);
    for (int a = 0; a < 4; a++)
        assert_close(sodnf_vector_std(w, a), sodnf_vector_std(v, a), 1e-15);
    assert_int_equal(sodnf_vector_load_stats(one, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "made for both arms, this run uses one arm"));
    unlink(path);
    sodnf_vector_destroy(v);
    sodnf_vector_destroy(w);
    sodnf_vector_destroy(one);
}

static void test_resample_sine_bound(void **state)
{
    (void)state;
    sodnf_vector_t *v = make(50, 0x0f);
    assert_int_equal(sodnf_vector_n_obs(v), 200);
    double raw[200];
    int n = 200;
    make_demo(&B, n, sine, 0);
    assert_int_equal(sodnf_vector_resample(v, &B.d, raw), SODNF_VECTOR_OK);
    /* linear interpolation: |error| <= h^2/8 max|f''|, h the frame spacing
     * (plus the microsecond rounding of utime) */
    for (int a = 0; a < 4; a++) {
        double amp = 1 + 0.1 * a, bound = pow(1.0 / (n - 1), 2) / 8 * amp * 4 * M_PI * M_PI;
        for (int m = 0; m < 50; m++) {
            double s = m / 49.0;
            assert_close(raw[a * 50 + m], sine(a, s), bound + 1e-5);
        }
    }
    sodnf_vector_destroy(v);
}

static void test_short_and_long_demos_agree(void **state)
{
    (void)state;
    sodnf_vector_t *v = make(50, 0x0f);
    double r10[200], r1000[200];
    make_demo(&B, 10, sine, 0);
    make_demo(&C, 1000, sine, 1);
    assert_int_equal(sodnf_vector_resample(v, &B.d, r10), SODNF_VECTOR_OK);
    assert_int_equal(sodnf_vector_resample(v, &C.d, r1000), SODNF_VECTOR_OK);
    double dot = 0, n1 = 0, n2 = 0;
    for (int i = 0; i < 200; i++) {
        int a = i / 50;
        double amp = 1 + 0.1 * a;
        /* the 10-frame one is within its interpolation bound of the other */
        assert_close(r10[i], r1000[i], pow(1.0 / 9, 2) / 8 * amp * 4 * M_PI * M_PI + 1e-3);
        dot += r10[i] * r1000[i];
        n1 += r10[i] * r10[i];
        n2 += r1000[i] * r1000[i];
    }
    assert_true(dot / sqrt(n1 * n2) > 0.99);
    sodnf_vector_destroy(v);
}

static void test_invalid_frames_skipped(void **state)
{
    (void)state;
    sodnf_vector_t *v = make(20, 0x01);
    double with[20];
    make_demo(&B, 100, sine, 0);
    /* frame 0 and every third frame: invalid for alpha, filled with garbage */
    for (int i = 0; i < 100; i++)
        if (i % 3 == 1 || i == 0) {
            B.valid[i] = 0x3ffe;
            B.theta[i * SODNF_ARM_FRAME_ANGLES] = 1e3;
        }
    assert_int_equal(sodnf_vector_resample(v, &B.d, with), SODNF_VECTOR_OK);
    /* held flat before the first valid frame (2), then the sine through
     * the valid frames: the interpolation bound for spacing 2/99 */
    assert_close(with[0], B.theta[2 * SODNF_ARM_FRAME_ANGLES], 1e-12);
    double bound = pow(2.0 / 99, 2) / 8 * 4 * M_PI * M_PI + 1e-5;
    for (int m = 1; m < 20; m++)
        assert_close(with[m], sine(0, m / 19.0), bound);
    sodnf_vector_destroy(v);
}

static void test_rejects(void **state)
{
    (void)state;
    sodnf_vector_t *v = make(10, 0x03);
    double raw[20];
    float out[20];
    make_demo(&B, 30, sine, 0);
    B.d.n = 1;
    assert_int_equal(sodnf_vector_resample(v, &B.d, raw), SODNF_VECTOR_REJECT_FRAMES);
    B.d.n = 30;
    B.utime[5] = B.utime[4];
    assert_int_equal(sodnf_vector_build(v, &B.d, out), SODNF_VECTOR_REJECT_FRAMES);
    make_demo(&B, 30, sine, 0);
    for (int i = 0; i < 30; i++)
        B.valid[i] &= ~(1u << SODNF_ARM_BETA);
    assert_int_equal(sodnf_vector_build(v, &B.d, out), SODNF_VECTOR_REJECT_UNOBSERVED);
    assert_int_equal(sodnf_vector_count(v), 0); /* nothing learnt from rejects */
    assert_string_equal(sodnf_vector_reject_name(SODNF_VECTOR_REJECT_UNOBSERVED), "unobserved");
    sodnf_vector_destroy(v);
}

static double rnd_f(int k, double t)
{
    static double c[SODNF_ARM_FRAME_ANGLES];
    if (t == 0)
        for (int j = 0; j < SODNF_ARM_FRAME_ANGLES; j++)
            c[j] = (double)rand() / RAND_MAX * 2 - 1;
    return c[k] * 2 + sin(3 * t + k * c[k]);
}

static void test_online_equals_two_pass(void **state)
{
    (void)state;
    srand(3);
    sodnf_vector_t *v = make(16, 0x0f | (1 << SODNF_ARM_PSI));
    int n_obs = sodnf_vector_n_obs(v), N = 25;
    double *all = malloc(sizeof(double) * N * n_obs);
    float out[80];
    for (int t = 0; t < N; t++) {
        make_demo(&B, 20 + t, rnd_f, 1);
        assert_int_equal(sodnf_vector_resample(v, &B.d, all + t * n_obs), SODNF_VECTOR_OK);
        assert_int_equal(sodnf_vector_build(v, &B.d, out), SODNF_VECTOR_OK);
        if (t == 0) /* the very first vector is its own mean: zero */
            for (int i = 0; i < n_obs; i++)
                assert_true(out[i] == 0);
        /* two passes over what was seen so far */
        int c = t + 1;
        for (int i = 0; i < n_obs; i++) {
            double m = 0;
            for (int s = 0; s < c; s++)
                m += all[s * n_obs + i];
            m /= c;
            assert_close(sodnf_vector_mean(v)[i], m, 1e-12 * (1 + fabs(m)));
        }
        for (int a = 0; a < 5 && c > 1; a++) {
            double m = 0, ss = 0;
            for (int s = 0; s < c; s++)
                for (int j = 0; j < 16; j++)
                    m += all[s * n_obs + a * 16 + j];
            m /= c * 16;
            for (int s = 0; s < c; s++)
                for (int j = 0; j < 16; j++)
                    ss += pow(all[s * n_obs + a * 16 + j] - m, 2);
            double sd = sqrt(ss / (c * 16));
            assert_close(sodnf_vector_std(v, a), sd, 1e-12 * (1 + sd));
            /* and the output is (raw - mean) / std */
            for (int j = 0; j < 16; j++) {
                int i = a * 16 + j;
                assert_close(out[i], (all[t * n_obs + i] - sodnf_vector_mean(v)[i]) / sd, 1e-5);
            }
        }
    }
    free(all);
    sodnf_vector_destroy(v);
}

static void test_frozen_stats_file(void **state)
{
    (void)state;
    srand(4);
    sodnf_vector_t *v = make(10, 0x0f);
    float out[40], o1[40], o2[40];
    for (int t = 0; t < 12; t++) {
        make_demo(&B, 30, rnd_f, 0);
        sodnf_vector_build(v, &B.d, out);
    }
    char path[] = "/tmp/sodnf_stats_XXXXXX", err[256];
    int fd = mkstemp(path);
    close(fd);
    assert_int_equal(sodnf_vector_save_stats(v, path, "test", err, sizeof err), 0);
    sodnf_vector_t *w = make(10, 0x0f);
    assert_int_equal(sodnf_vector_load_stats(w, path, err, sizeof err), 0);
    assert_true(sodnf_vector_frozen(w));
    assert_int_equal(sodnf_vector_count(w), 12);
    for (int a = 0; a < 4; a++)
        assert_true(sodnf_vector_std(w, a) == sodnf_vector_std(v, a)); /* %.17g round-trips */
    make_demo(&B, 33, rnd_f, 1);
    assert_int_equal(sodnf_vector_build(w, &B.d, o1), SODNF_VECTOR_OK);
    assert_int_equal(sodnf_vector_build(w, &B.d, o2), SODNF_VECTOR_OK);
    assert_memory_equal(o1, o2, sizeof o1); /* frozen: nothing updated */
    assert_int_equal(sodnf_vector_count(w), 12);
    double raw[40];
    sodnf_vector_resample(w, &B.d, raw);
    for (int i = 0; i < 40; i++)
        assert_close(o1[i], (raw[i] - sodnf_vector_mean(v)[i]) / sodnf_vector_std(v, i / 10), 1e-5);
    /* wrong layout and malformed files are refused */
    sodnf_vector_t *x = make(11, 0x0f);
    assert_int_equal(sodnf_vector_load_stats(x, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "M 10"));
    FILE *f = fopen(path, "w");
    fprintf(f, "sodnf_vector_stats 1\nM 10\nmask 15\ncount 3\nstd 1 2 nan 4\n");
    fclose(f);
    assert_int_equal(sodnf_vector_load_stats(x = (sodnf_vector_destroy(x), make(10, 0x0f)), path, err,
                                       sizeof err),
                     -1);
    assert_non_null(strstr(err, "malformed"));
    assert_false(sodnf_vector_frozen(x));
    /* where the samples lay is part of the statistics: a file of the
     * older layout (no path line) was made by time alone */
    f = fopen(path, "w");
    fprintf(f, "sodnf_vector_stats 1\nM 10\nmask 15\ncount 3\nstd 1 2 3 4\nmean");
    for (int i = 0; i < 40; i++)
        fprintf(f, " 0.5");
    fprintf(f, "\nend\n");
    fclose(f);
    assert_int_equal(sodnf_vector_load_stats(x, path, err, sizeof err), 0);
    sodnf_vector_destroy(x);
    x = make_path(10, 0x0f, 0.75, 0.02);
    assert_int_equal(sodnf_vector_load_stats(x, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "made with path_share 0 path_floor 0, this run uses path_share 0.75"));
    assert_int_equal(sodnf_vector_save_stats(x, path, NULL, err, sizeof err), 0);
    sodnf_vector_destroy(x);
    x = make(10, 0x0f);
    assert_int_equal(sodnf_vector_load_stats(x, path, err, sizeof err), -1);
    assert_non_null(strstr(err, "made with path_share 0.75 path_floor 0.02"));
    unlink(path);
    assert_int_equal(sodnf_vector_load_stats(x, path, err, sizeof err), -1);
    sodnf_vector_destroy(x);
    sodnf_vector_destroy(w);
    sodnf_vector_destroy(v);
}

static void test_state_round_trip(void **state)
{
    (void)state;
    srand(5);
    sodnf_vector_t *v = make(8, 0x0f), *w = make(8, 0x0f);
    float a[32], b[32];
    for (int t = 0; t < 5; t++) {
        make_demo(&B, 25, rnd_f, 0);
        sodnf_vector_build(v, &B.d, a);
    }
    double st[256];
    assert_true(sodnf_vector_state_len(v) < 256);
    sodnf_vector_state_get(v, st);
    assert_int_equal(sodnf_vector_state_set(w, st), 0);
    make_demo(&B, 25, rnd_f, 0);
    sodnf_vector_build(v, &B.d, a);
    sodnf_vector_build(w, &B.d, b);
    assert_memory_equal(a, b, sizeof a);
    st[1] = NAN;
    assert_int_equal(sodnf_vector_state_set(w, st), -1);
    sodnf_vector_destroy(v);
    sodnf_vector_destroy(w);
}

/* 9 frames 0.1 s apart; alpha rises 0.25 a frame over frames 0..4, then
 * holds at 1 (plus wobble, if given, from frame 5 on). */
static void ramp_then_hold(demo_buf_t *b, double wobble)
{
    for (int i = 0; i < 9; i++) {
        b->utime[i] = (int64_t)i * 100000;
        for (int k = 0; k < SODNF_ARM_FRAME_ANGLES; k++)
            b->theta[i * SODNF_ARM_FRAME_ANGLES + k] = 0;
        b->theta[i * SODNF_ARM_FRAME_ANGLES] = (i < 4 ? i : 4) * 0.25 + (i > 4 && i % 2 ? wobble : 0);
        b->valid[i] = 0x7f;
    }
    b->d = (sodnf_segment_demo_t){9, b->utime, b->theta, b->valid, "", 0, 0};
}

/* Worked by hand on ramp_then_hold. Frame i's position is (1 - c) i/8 +
 * c min(i, 4)/4 (the last frame at 1), alpha = min(i, 4)/4, so sample s
 * (m / 20) has alpha = s for c = 1, min(2s, 1) for c = 0 and
 * min(4s/3, 1) for c = 0.5 (positions 3i/16 up to frame 4). */
static void test_path_hand_worked(void **state)
{
    (void)state;
    static const double share[] = {1, 0, 0.5};
    double raw[21];
    ramp_then_hold(&B, 0);
    for (int c = 0; c < 3; c++) {
        sodnf_vector_t *v = make_path(21, 0x01, share[c], 0);
        assert_int_equal(sodnf_vector_resample(v, &B.d, raw), SODNF_VECTOR_OK);
        for (int m = 0; m < 21; m++) {
            double sm = m / 20.0, want = c == 0 ? sm : c == 1 ? fmin(2 * sm, 1) : fmin(4 * sm / 3, 1);
            assert_close(raw[m], want, 1e-12);
        }
        sodnf_vector_destroy(v);
    }
    /* a wobble of 0.005 rad at the hold: with the floor (0.02) it is no
     * path, and the samples are where they were; without it, the hold
     * takes a share of the path and the ramp is sampled more coarsely */
    ramp_then_hold(&B, 0.005);
    sodnf_vector_t *v = make_path(21, 0x01, 1, 0.02);
    assert_int_equal(sodnf_vector_resample(v, &B.d, raw), SODNF_VECTOR_OK);
    for (int m = 0; m < 20; m++) /* the last sample is the last frame's value */
        assert_close(raw[m], m / 20.0, 1e-12);
    sodnf_vector_destroy(v);
    v = make_path(21, 0x01, 1, 0);
    assert_int_equal(sodnf_vector_resample(v, &B.d, raw), SODNF_VECTOR_OK);
    /* the total path is 1 + 4 x 0.005: sample 10 lies at 0.51 of it */
    assert_close(raw[10], 0.51, 1e-12);
    sodnf_vector_destroy(v);
}

static double warp_fast(int k, double t) { return sine(k, t * t); }

/* With share 1 the vector does not depend on how fast the movement went:
 * the same curve traversed at two speed profiles gives the same samples
 * (within the interpolation error of 1000 frames); with time it does not. */
static void test_path_ignores_speed(void **state)
{
    (void)state;
    double r1[100], r2[100];
    make_demo(&B, 1000, sine, 0);
    make_demo(&C, 1000, warp_fast, 0);
    sodnf_vector_t *v = make_path(50, 0x03, 1, 0);
    assert_int_equal(sodnf_vector_resample(v, &B.d, r1), SODNF_VECTOR_OK);
    assert_int_equal(sodnf_vector_resample(v, &C.d, r2), SODNF_VECTOR_OK);
    double worst = 0;
    for (int i = 0; i < 100; i++)
        worst = fmax(worst, fabs(r1[i] - r2[i]));
    if (worst > 5e-3)
        fail_msg("path-spaced samples differ by %.3g between the two speeds", worst);
    sodnf_vector_destroy(v);
    v = make(50, 0x03);
    assert_int_equal(sodnf_vector_resample(v, &B.d, r1), SODNF_VECTOR_OK);
    assert_int_equal(sodnf_vector_resample(v, &C.d, r2), SODNF_VECTOR_OK);
    worst = 0;
    for (int i = 0; i < 100; i++)
        worst = fmax(worst, fabs(r1[i] - r2[i]));
    assert_true(worst > 0.3);
    sodnf_vector_destroy(v);
}

static double still(int k, double t) { return 0.3 * k + 0 * t; }

/* A demonstration that does not move is placed by time (the same numbers
 * as share 0), not divided by a zero path. */
static void test_path_still_falls_back(void **state)
{
    (void)state;
    double a[100], b[100];
    make_demo(&B, 30, still, 1);
    sodnf_vector_t *v = make_path(50, 0x03, 0.75, 0.02), *w = make(50, 0x03);
    assert_int_equal(sodnf_vector_resample(v, &B.d, a), SODNF_VECTOR_OK);
    assert_int_equal(sodnf_vector_resample(w, &B.d, b), SODNF_VECTOR_OK);
    for (int i = 0; i < 100; i++)
        assert_true(a[i] == b[i] && isfinite(a[i]));
    sodnf_vector_destroy(v);
    sodnf_vector_destroy(w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_resample_sine_bound), cmocka_unit_test(test_short_and_long_demos_agree),
        cmocka_unit_test(test_two_arms_by_hand),
        cmocka_unit_test(test_invalid_frames_skipped), cmocka_unit_test(test_rejects),
        cmocka_unit_test(test_online_equals_two_pass), cmocka_unit_test(test_frozen_stats_file),
        cmocka_unit_test(test_state_round_trip), cmocka_unit_test(test_path_hand_worked),
        cmocka_unit_test(test_path_ignores_speed), cmocka_unit_test(test_path_still_falls_back),
    };
    return cmocka_run_group_tests_name("vector", tests, NULL, NULL);
}
