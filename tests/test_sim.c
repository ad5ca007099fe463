#include "testutil.h"

#include <sys/wait.h>

#include "sodnf/offline/sim.h"
#include "toolutil.h"

static sodnf_sim_arm_t A;

static int setup(void **state)
{
    (void)state;
    sodnf_sim_arm_default(&A);
    return 0;
}

static double hand_err(const double th[7], const double *target)
{
    sodnf_kin_arm_t k;
    sodnf_kin_arm(&A.body, th, &k);
    return sqrt(pow(k.hand[0] - target[0], 2) + pow(k.hand[1] - target[1], 2) + pow(k.hand[2] - target[2], 2));
}

static void test_final_postures_grasp_within_limits(void **state)
{
    (void)state;
    sodnf_sim_move_t m[10];
    int planned = 0;
    for (int s = 0; s < sodnf_sim_scenario_count(); s++) {
        const sodnf_sim_scenario_t *sc = sodnf_sim_scenario(s);
        for (int i = 0; i < SODNF_SIM_LAMBDA_COMBOS; i += 53) {
            double lam[7];
            sodnf_sim_lambda(i, lam);
            int n = sodnf_sim_plan(&A, sc, lam, 10, m);
            for (int j = 0; j < n; j++) {
                planned++;
                assert_true(hand_err(m[j].final_, sc->target) < 0.01); /* 1 cm */
                /* a side grasp: the hand horizontal */
                sodnf_kin_arm_t k;
                sodnf_kin_arm(&A.body, m[j].final_, &k);
                double d[3] = {k.tip[0] - k.wr[0], k.tip[1] - k.wr[1], k.tip[2] - k.wr[2]};
                assert_true(fabs(d[1]) / sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) < 0.05);
                for (int q = 0; q <= 20; q++) { /* the whole movement within the limits */
                    double th[7];
                    sodnf_sim_theta_at(&A, &m[j], q / 20.0, th);
                    for (int a = 0; a < 7; a++)
                        assert_true(th[a] >= A.lo[a] - 1e-9 && th[a] <= A.hi[a] + 1e-9);
                }
            }
        }
    }
    assert_true(planned > 200);
}

/* An independent collision check: points every few mm along each arm
 * segment, against the obstacle's vertical cylinder. */
static int hits(const sodnf_sim_scenario_t *sc, const double th[7])
{
    sodnf_kin_arm_t k;
    sodnf_kin_arm(&A.body, th, &k);
    const double *seg[3][2] = {{k.sh, k.el}, {k.el, k.wr}, {k.wr, k.tip}};
    double rad[3] = {A.r_upper, A.r_fore, A.r_hand};
    for (int s = 0; s < 3; s++)
        for (int q = 0; q <= 100; q++) {
            double p[3];
            for (int i = 0; i < 3; i++)
                p[i] = seg[s][0][i] + (seg[s][1][i] - seg[s][0][i]) * q / 100.0;
            double dx = p[0] - sc->obs[0], dz = p[2] - sc->obs[1];
            double below = SODNF_SIM_TABLE_Y - p[1], above = p[1] - (SODNF_SIM_TABLE_Y + sc->obs[3]);
            double h = sqrt(dx * dx + dz * dz) - sc->obs[2], v = below > above ? below : above;
            double dist = v <= 0 ? h : (h <= 0 ? v : sqrt(h * h + v * v));
            if (dist < rad[s] - 1e-3)
                return 1;
        }
    return 0;
}

static void test_no_movement_collides(void **state)
{
    (void)state;
    sodnf_sim_move_t m[10];
    int checked = 0, bounced = 0;
    for (int s = 0; s < sodnf_sim_scenario_count(); s++) {
        const sodnf_sim_scenario_t *sc = sodnf_sim_scenario(s);
        if (!sc->has_obstacle)
            continue;
        for (int i = 0; i < SODNF_SIM_LAMBDA_COMBOS; i += 97) {
            double lam[7];
            sodnf_sim_lambda(i, lam);
            int n = sodnf_sim_plan(&A, sc, lam, 10, m);
            for (int j = 0; j < n; j++) {
                bounced += m[j].bounced;
                for (int q = 0; q <= 200; q++) {
                    double th[7];
                    sodnf_sim_theta_at(&A, &m[j], q / 200.0, th);
                    if (hits(sc, th))
                        fail_msg("scenario %s lambda %d movement %d collides at s = %.3f", sc->label, i, j, q / 200.0);
                }
                checked++;
            }
        }
    }
    assert_true(checked > 100);
    assert_true(bounced > 0);
}

static void test_obstacle_changes_the_movement(void **state)
{
    (void)state;
    /* b = TC at CP1, c/d/i/j = the same target with an obstacle */
    const sodnf_sim_scenario_t *b = sodnf_sim_scenario(sodnf_sim_scenario_find("b"));
    const char *obs[4] = {"c", "d", "i", "j"};
    sodnf_sim_move_t mb[10], mo[10];
    for (int k = 0; k < 4; k++) {
        const sodnf_sim_scenario_t *o = sodnf_sim_scenario(sodnf_sim_scenario_find(obs[k]));
        int differ = 0, total = 0;
        for (int i = 0; i < SODNF_SIM_LAMBDA_COMBOS; i += 211) {
            double lam[7];
            sodnf_sim_lambda(i, lam);
            int nb = sodnf_sim_plan(&A, b, lam, 10, mb), no = sodnf_sim_plan(&A, o, lam, 10, mo);
            if (!nb || !no)
                continue;
            total++;
            /* the same final posture, but not the same way there */
            for (int a = 0; a < 7; a++)
                assert_close(mb[0].final_[a], mo[0].final_[a], 1e-9);
            double tb[7], to[7], dmax = 0;
            sodnf_sim_theta_at(&A, &mb[0], 0.5, tb);
            sodnf_sim_theta_at(&A, &mo[0], 0.5, to);
            for (int a = 0; a < 7; a++)
                dmax = fmax(dmax, fabs(tb[a] - to[a]));
            differ += dmax > 0.05;
        }
        assert_true(total > 5);
        if (differ < total * 0.9)
            fail_msg("scenario %s: only %d of %d movements differ from b's", obs[k], differ, total);
    }
}

static void test_larger_lambda_moves_less(void **state)
{
    (void)state;
    const sodnf_sim_scenario_t *sc = sodnf_sim_scenario(sodnf_sim_scenario_find("e"));
    double move[7][3] = {{0}};
    int cnt[7][3] = {{0}};
    sodnf_sim_move_t m[10];
    for (int i = 0; i < SODNF_SIM_LAMBDA_COMBOS; i += 5) {
        double lam[7];
        sodnf_sim_lambda(i, lam);
        if (!sodnf_sim_plan(&A, sc, lam, 10, m))
            continue;
        for (int k = 0; k < 7; k++) {
            int li = lam[k] == 1 ? 0 : lam[k] == 10 ? 1 : 2;
            move[k][li] += fabs(m[0].final_[k] - A.theta0[k]);
            cnt[k][li]++;
        }
    }
    for (int k = 0; k < 7; k++) {
        double m1 = move[k][0] / cnt[k][0], m100 = move[k][2] / cnt[k][2];
        print_message("%s: mean |theta_f - theta_0| %.3f at lambda 1, %.3f at lambda 100\n",
                      sodnf_arm_angle_name(k), m1, m100);
        assert_true(m100 < m1);
    }
}

static void test_skeletons_give_back_the_trajectories(void **state)
{
    (void)state;
    char dir[64], logp[128], traj[128], ang[128], bin[256], abin[256], cmd[2048];
    tmpdir(dir, sizeof dir);
    snprintf(logp, sizeof logp, "%s/s.lcmlog", dir);
    snprintf(traj, sizeof traj, "%s/t.csv", dir);
    snprintf(ang, sizeof ang, "%s/a.csv", dir);
    snprintf(cmd, sizeof cmd, "%s --out %s --trajectories %s --count 2 --noise 0 --drop 0 --inferred 0 --seed 3 2>/dev/null && "
                              "%s %s > %s 2>/dev/null",
             tool("sodnf-sim", bin, sizeof bin), logp, traj, tool("sodnf-angles", abin, sizeof abin), logp, ang);
    int rc = system(cmd);
    assert_true(WIFEXITED(rc) && WEXITSTATUS(rc) == 0);
    FILE *ft = fopen(traj, "r"), *fa = fopen(ang, "r");
    char lt[512], la[512];
    int matched = 0;
    while (fgets(lt, sizeof lt, ft)) {
        long long ut;
        double th[7];
        if (sscanf(lt, "%*d,%*[^,],%*d,%lld,%lf,%lf,%lf,%lf,%lf,%lf,%lf", &ut, &th[0], &th[1], &th[2], &th[3],
                   &th[4], &th[5], &th[6]) != 8)
            continue;
        /* the angles file has every frame, rest frames too: find this one */
        long long ua = -1;
        double an[7];
        while (ua < ut && fgets(la, sizeof la, fa))
            if (sscanf(la, "%lld,%*d,%*[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf", &ua, &an[0], &an[1], &an[2], &an[3],
                       &an[4], &an[5], &an[6]) != 8)
                ua = -1;
        assert_true(ua == ut);
        /* float32 positions 2.5 m from the camera over bones of 8-31 cm:
         * a few 1e-6 rad, up to ~2e-4 near (not at) a singular pose */
        for (int k = 0; k < 7; k++)
            assert_close(atan2(sin(an[k] - th[k]), cos(an[k] - th[k])), 0, 5e-4);
        matched++;
    }
    fclose(ft);
    fclose(fa);
    assert_true(matched > 20 * 40 / 2);
    rmtree(dir);
}

/* --stages: classes are the scenarios used, in label order (a b c here);
 * 1-2:2,1-3:1 shows a and b's movements twice, then all three's once,
 * each pass in an order of its own: read back from the trajectories, one
 * movement per stream position. A plan past the scenarios is refused. */
static void test_stages(void **state)
{
    (void)state;
    char dir[64], logp[128], traj[128], err[128], bin[256], cmd[2048];
    tmpdir(dir, sizeof dir);
    snprintf(logp, sizeof logp, "%s/s.lcmlog", dir);
    snprintf(traj, sizeof traj, "%s/t.csv", dir);
    snprintf(err, sizeof err, "%s/err.txt", dir);
    tool("sodnf-sim", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "%s --out %s --trajectories %s --count 2 --scenarios a,b,c --stages 1-2:2,1-3:1 --seed 4 2> %s",
             bin, logp, traj, err);
    int rc = system(cmd);
    assert_true(WIFEXITED(rc) && WEXITSTATUS(rc) == 0);
    FILE *f = fopen(traj, "r");
    char line[512], seq[64] = {0};
    int last = -1, n = 0;
    while (fgets(line, sizeof line, f)) {
        int mv;
        char sc[8];
        if (sscanf(line, "%d,%7[^,],", &mv, sc) != 2 || mv == last)
            continue;
        assert_int_equal(mv, last + 1);
        assert_true(n < 63);
        seq[n++] = sc[0];
        last = mv;
    }
    fclose(f);
    assert_int_equal(n, 2 * 4 + 6);
    int a = 0, b = 0, c = 0;
    for (int i = 0; i < 8; i++) {
        a += seq[i] == 'a';
        b += seq[i] == 'b';
    }
    assert_int_equal(a, 4);
    assert_int_equal(b, 4);
    for (int i = 8; i < 14; i++)
        c += seq[i] == 'c';
    assert_int_equal(c, 2); /* the late class, in the last stage only */
    assert_non_null(strstr(slurp(err), "stage 2: classes 1-3, 1 pass"));
    snprintf(cmd, sizeof cmd, "%s --out %s --count 2 --scenarios a,b,c --stages 1-4:1 2> %s", bin, logp, err);
    rc = system(cmd);
    assert_true(WIFEXITED(rc) && WEXITSTATUS(rc) == 2);
    assert_non_null(strstr(slurp(err), "stage 1 names class 4, but 3 scenarios are used"));
    snprintf(cmd, sizeof cmd, "%s --out %s --stages 1-2 2> %s", bin, logp, err);
    rc = system(cmd);
    assert_true(WIFEXITED(rc) && WEXITSTATUS(rc) == 2);
    assert_non_null(strstr(slurp(err), "a stage is FIRST-LAST:PASSES"));
    rmtree(dir);
}

static void test_geometry_helpers(void **state)
{
    (void)state;
    double a0[3] = {0, 0, 0}, a1[3] = {1, 0, 0}, b0[3] = {0.5, 1, -1}, b1[3] = {0.5, 1, 1};
    assert_close(sodnf_sim_segment_distance(a0, a1, b0, b1), 1.0, 1e-12);
    double c0[3] = {2, 0, 0}, c1[3] = {3, 0, 0};
    assert_close(sodnf_sim_segment_distance(a0, a1, c0, c1), 1.0, 1e-12);
    double lam[7];
    sodnf_sim_lambda(0, lam);
    for (int k = 0; k < 7; k++)
        assert_close(lam[k], 1, 0);
    sodnf_sim_lambda(SODNF_SIM_LAMBDA_COMBOS - 1, lam);
    for (int k = 0; k < 7; k++)
        assert_close(lam[k], 100, 0);
    assert_int_equal(sodnf_sim_scenario_find("j"), 9);
    assert_int_equal(sodnf_sim_scenario_find("k"), -1);
    assert_string_equal(sodnf_sim_scenario(2)->name, "TC at CP1 w/SO at OP1");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_stages),
        cmocka_unit_test(test_geometry_helpers),
        cmocka_unit_test(test_final_postures_grasp_within_limits),
        cmocka_unit_test(test_no_movement_collides),
        cmocka_unit_test(test_obstacle_changes_the_movement),
        cmocka_unit_test(test_larger_lambda_moves_less),
        cmocka_unit_test(test_skeletons_give_back_the_trajectories),
    };
    return cmocka_run_group_tests_name("sim", tests, setup, NULL);
}
