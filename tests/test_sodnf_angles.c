/* sodnf-angles end to end: an LCM log in, the angles CSV and statistics out. */
#include "testutil.h"

#include "fk.h"
#include "sodnf/offline/kin.h"
#include "sodnf/vector.h"
#include "toolutil.h"

#define NDEMO 3
#define NF 40
#define DT 33333

/* arm 0 the right arm, 1 the left (a posture of its own) */
static double demo_angle(int d, int i, int k, int arm)
{
    double t = (double)i / (NF - 1);
    double base[7] = {0.3, 0.2, 0.5, 0.9, 0.1, 0.2, 0.1};
    return base[k] + (0.4 + 0.2 * d) * sin(M_PI * t + 0.3 * k + arm) * (k == 1 ? 0.5 : 1) * (arm ? 0.7 : 1);
}

typedef struct {
    int64_t utime;
    int kind; /* 0 good, 1 other body, 2 nonfinite, 3 bad set */
    int demo, i;
} planned_t;

static planned_t plan[1000];
static int nplan;

static void write_log(const char *path)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "w");
    assert_non_null(log);
    m3 RT;
    double o[3] = {0.1, -0.2, 2.4};
    srand(1);
    random_rotation(RT);
    int64_t t = 1000000;
    nplan = 0;
    for (int d = 0; d < NDEMO; d++) {
        log_marker(log, SODNF_MSG_CH_MARKER, t, SODNF_SEGMENT_MARK_START, d == 1 ? "second" : "other");
        for (int i = 0; i < NF; i++, t += DT) {
            double th[7], thL[7];
            for (int k = 0; k < 7; k++) {
                th[k] = demo_angle(d, i, k, 0);
                thL[k] = demo_angle(d, i, k, 1);
            }
            sodnf_arm_points_t pts;
            pose_both(th, thL, SODNF_JOINT_SET_KINECT_V2, RT, o, &pts);
            sodnf_joints_frame_t f;
            sodnf_kin_to_frame(&pts, t, 1, &f);
            log_frame(log, SODNF_MSG_CH_SKELETON, &f);
            plan[nplan++] = (planned_t){t, 0, d, i};
            if (i == 10) { /* another person walks by */
                sodnf_kin_to_frame(&pts, t + 10, 7, &f);
                log_frame(log, SODNF_MSG_CH_SKELETON, &f);
                plan[nplan++] = (planned_t){t + 10, 1, d, i};
            }
            if (i == 20) { /* a NaN in the elbow */
                sodnf_kin_to_frame(&pts, t + 20, 1, &f);
                f.position[9][0] = NAN;
                log_frame(log, SODNF_MSG_CH_SKELETON, &f);
                plan[nplan++] = (planned_t){t + 20, 2, d, i};
            }
            if (i == 30) { /* garbage on the skeleton channel, and a wrong set */
                unsigned char junk[37] = {1, 2, 3};
                sodnf_msg_log_write(log, SODNF_MSG_CH_SKELETON, t + 25, junk, sizeof junk);
                sodnf_kin_to_frame(&pts, t + 30, 1, &f);
                f.joint_set = 9;
                log_frame(log, SODNF_MSG_CH_SKELETON, &f);
                plan[nplan++] = (planned_t){t + 30, 3, d, i};
            }
        }
        log_marker(log, SODNF_MSG_CH_MARKER, t, SODNF_SEGMENT_MARK_END, "");
        t += 2000000;
    }
    lcm_eventlog_destroy(log);
}

/* side: "right" (a row per frame) or "both" (the right arm's row, then
 * the left's: the NaN in the right elbow leaves the left arm read) */
static void angles_csv_and_stats(const char *side)
{
    int arms = strcmp(side, "both") ? 1 : 2;
    char dir[64], logp[128], csv[128], stats[128], bin[256], cmd[1024];
    tmpdir(dir, sizeof dir);
    snprintf(logp, sizeof logp, "%s/in.lcmlog", dir);
    snprintf(csv, sizeof csv, "%s/angles.csv", dir);
    snprintf(stats, sizeof stats, "%s/stats.txt", dir);
    write_log(logp);
    snprintf(cmd, sizeof cmd, "%s --side %s --stats %s %s > %s 2> %s/err.txt", tool("sodnf-angles", bin, sizeof bin),
             side, stats, logp, csv, dir);
    assert_int_equal(system(cmd), 0);

    FILE *f = fopen(csv, "r");
    assert_non_null(f);
    char line[4096];
    int row = 0, comments = 0, header = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#') {
            comments++;
            assert_int_equal(header, 0); /* comments come first */
            continue;
        }
        if (!header) {
            assert_string_equal(line, "utime,body_id,side,alpha,beta,gamma,eps,rho,phi,psi,valid_mask,reject\n");
            header = 1;
            continue;
        }
        assert_true(row < nplan * arms);
        int arm = row % arms;
        planned_t *p = &plan[row++ / arms];
        long long ut, body;
        char side[8];
        int used = 0;
        assert_int_equal(sscanf(line, "%lld,%lld,%7[^,],%n", &ut, &body, side, &used), 3);
        assert_true(ut == p->utime);
        assert_string_equal(side, arm ? "left" : "right");
        char *c = line + used;
        double th[7];
        int have[7];
        for (int k = 0; k < 7; k++) {
            char *e;
            have[k] = *c != ',';
            th[k] = have[k] ? strtod(c, &e) : 0;
            c = have[k] ? e : c;
            assert_true(*c == ',');
            c++;
        }
        unsigned mask;
        char why[32];
        assert_int_equal(sscanf(c, "%u,%31s", &mask, why), 2);
        const char *want[] = {"ok", "other_body", arm ? "ok" : "nonfinite", "joint_set"};
        assert_string_equal(why, want[p->kind]);
        if (p->kind == 0 || (p->kind == 2 && arm)) {
            assert_int_equal(mask, 0x7f);
            for (int k = 0; k < 7; k++) {
                assert_true(have[k]);
                assert_close(th[k], demo_angle(p->demo, p->i, k, arm), 2e-4);
            }
        } else {
            assert_int_equal(mask, 0);
            for (int k = 0; k < 7; k++)
                assert_false(have[k]);
        }
    }
    fclose(f);
    assert_true(comments > 10); /* the config is recorded */
    assert_int_equal(row, nplan * arms); /* a row per arm and decodable frame, the garbage counted not written */

    /* the statistics equal a direct computation over the three demonstrations */
    sodnf_vector_params_t vp;
    sodnf_vector_params_default(&vp);
    vp.arms = arms;
    char err[256];
    sodnf_vector_t *v = sodnf_vector_create(&vp, err, sizeof err), *ref = sodnf_vector_create(&vp, err, sizeof err);
    assert_int_equal(sodnf_vector_load_stats(v, stats, err, sizeof err), 0);
    assert_int_equal(sodnf_vector_count(v), NDEMO);
    static int64_t ut[NF + 1];
    static double th[(NF + 1) * SODNF_ARM_FRAME_ANGLES];
    static unsigned val[NF + 1];
    double raw[2 * 7 * 50];
    for (int d = 0; d < NDEMO; d++) {
        int n = 0;
        for (int i = 0; i < NF; i++) {
            /* both arms: the frame with the NaN in the right elbow, 20 us
             * after frame 20, is there with the left arm alone */
            for (int copy = 0; copy < (arms == 2 && i == 20 ? 2 : 1); copy++, n++) {
                ut[n] = (int64_t)i * DT + 20 * copy;
                val[n] = copy ? 0x3f80 : arms == 2 ? 0x3fff : 0x7f;
                for (int arm = 0; arm < arms; arm++)
                    for (int k = 0; k < 7; k++)
                        th[n * SODNF_ARM_FRAME_ANGLES + 7 * arm + k] = demo_angle(d, i, k, arm);
            }
        }
        sodnf_segment_demo_t dm = {n, ut, th, val, "", 1, 1};
        assert_int_equal(sodnf_vector_resample(ref, &dm, raw), SODNF_VECTOR_OK);
        sodnf_vector_observe(ref, raw);
    }
    int used = sodnf_vector_n_obs(v) / vp.M;
    assert_true(used >= 3);
    for (int a = 0; a < used; a++)
        assert_close(sodnf_vector_std(v, a), sodnf_vector_std(ref, a), 1e-4);
    for (int i = 0; i < sodnf_vector_n_obs(v); i++)
        assert_close(sodnf_vector_mean(v)[i], sodnf_vector_mean(ref)[i], 2e-4);
    sodnf_vector_destroy(v);
    sodnf_vector_destroy(ref);

    /* the summary names what was rejected */
    char ep[160];
    snprintf(ep, sizeof ep, "%s/err.txt", dir);
    f = fopen(ep, "r");
    size_t n = fread(line, 1, sizeof line - 1, f);
    line[n] = 0;
    fclose(f);
    assert_non_null(strstr(line, "nonfinite"));
    assert_non_null(strstr(line, "bad_decode"));
    assert_non_null(strstr(line, "3 demonstrations"));
    if (!getenv("SODNF_KEEP"))
        rmtree(dir);
    else
        printf("kept %s\n", dir);
}

static void test_angles_csv_and_stats(void **state)
{
    (void)state;
    angles_csv_and_stats("right");
    angles_csv_and_stats("both");
}

static void test_bad_invocations(void **state)
{
    (void)state;
    char bin[256], cmd[600];
    tool("sodnf-angles", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "%s /nonexistent.lcmlog > /dev/null 2>&1", bin);
    assert_int_not_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s --arm middle x.lcmlog > /dev/null 2>&1", bin);
    assert_int_not_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s --k_bp -3 x.lcmlog > /dev/null 2>&1", bin);
    assert_int_not_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s --no-such-key 1 x.lcmlog > /dev/null 2>&1", bin);
    assert_int_not_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s --help > /dev/null 2>&1", bin);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_angles_csv_and_stats),
        cmocka_unit_test(test_bad_invocations),
    };
    return cmocka_run_group_tests_name("sodnf-angles", tests, NULL, NULL);
}
