/* sodnf-trial: the batch path gives what the daemon gives, and its plain
 * files (vectors, weights) work both ways. */
#include "testutil.h"

#include <sys/wait.h>

#include "fk.h"
#include "sodnf/sodnf.h"
#include "toolutil.h"

TMPDIR_FIXTURE

#define run run_status

static void test_trial_equals_replay(void **state)
{
    (void)state;
    char b1[256], b2[256], b3[256], cmd[4096];
    tool("sodnfd", b1, sizeof b1);
    tool("sodnf-log", b2, sizeof b2);
    tool("sodnf-trial", b3, sizeof b3);
    char logp[160];
    snprintf(logp, sizeof logp, "%s/in.lcmlog", dir);
    write_class_log(logp, 3, 8, 5, 0.3);
    snprintf(cmd, sizeof cmd,
             "D=%s; %s --replay $D/in.lcmlog --out $D/o.lcmlog --q 0.03 --seed 7 2>/dev/null && "
             "%s --replay $D/o.lcmlog --centroids $D/replay.csv 2>/dev/null && "
             "%s --make $D/in.lcmlog -o $D/v.svec 2>/dev/null && "
             "%s $D/v.svec --centroids $D/trial.csv --q 0.03 --seed 7 2>/dev/null && "
             "grep -v '^#' $D/replay.csv > $D/a && grep -v '^#' $D/trial.csv > $D/b && cmp -s $D/a $D/b && "
             "test $(wc -l < $D/a) -eq 25",
             dir, b1, b2, b3, b3);
    assert_int_equal(run(cmd), 0);
    /* a corrupt vectors file is refused */
    snprintf(cmd, sizeof cmd, "D=%s; printf 'X' | dd of=$D/v.svec bs=1 seek=100 conv=notrunc 2>/dev/null && "
                              "%s $D/v.svec --centroids $D/x.csv 2>$D/err.txt; test $? -eq 1 && grep -q corrupt $D/err.txt",
             dir, b3);
    assert_int_equal(run(cmd), 0);
}

/* Vectors and weights as plain text: the engine in-process on the same
 * numbers gives the same centroids. */
static void test_plain_files(void **state)
{
    (void)state;
    char b3[256], cmd[2048], vp[160], wp[160], cp[160];
    tool("sodnf-trial", b3, sizeof b3);
    snprintf(vp, sizeof vp, "%s/v.csv", dir);
    snprintf(wp, sizeof wp, "%s/w.txt", dir);
    snprintf(cp, sizeof cp, "%s/c.csv", dir);
    int n_obs = 20, n_som = 64;
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 2);
    static float x[30][20];
    FILE *f = fopen(vp, "w");
    fprintf(f, "label,x0\n");
    for (int t = 0; t < 30; t++) {
        fprintf(f, "k%d", t % 3);
        for (int i = 0; i < n_obs; i++) {
            x[t][i] = (float)(((t % 3) == i % 3 ? 1.0 : -0.5) + 0.2 * sodnf_rng_normal(&r));
            fprintf(f, ",%.9g", x[t][i]);
        }
        fprintf(f, "\n");
    }
    fclose(f);
    /* weights: a known start, written as n_obs rows of n_som values */
    sodnf_params_t p;
    sodnf_params_faithful(&p);
    p.n_obs = n_obs;
    p.n_som = n_som;
    p.seed = 99;
    char err[256];
    sodnf_t *s = sodnf_create(&p, err, sizeof err);
    f = fopen(wp, "w");
    for (int i = 0; i < n_obs; i++)
        for (int j = 0; j < n_som; j++)
            fprintf(f, "%.9g%c", sodnf_sol_column(sodnf_sol(s), j)[i], j + 1 < n_som ? ' ' : '\n');
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s --vectors %s --weights-in %s --weights-out %s.out --centroids %s --preset faithful "
                              "--n_som %d 2>/dev/null",
             b3, vp, wp, wp, cp, n_som);
    assert_int_equal(run(cmd), 0);
    /* the same in-process: the weights read back exactly (%.9g of floats) */
    f = fopen(cp, "r");
    char line[512];
    int t = 0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '#' || line[0] == 'd')
            continue;
        sodnf_peak_t c;
        sodnf_present(s, x[t], &c);
        int idx, valid, len;
        double centre, w;
        assert_int_equal(sscanf(line, "%d,%*[^,],%*[^,],%d,%lf,%lf,%d", &idx, &valid, &centre, &w, &len), 5);
        assert_int_equal(idx, t);
        assert_int_equal(valid, c.valid);
        assert_close(centre, c.centre, 1e-6);
        assert_int_equal(len, c.region_length);
        t++;
    }
    fclose(f);
    assert_int_equal(t, 30);
    char wo[200];
    snprintf(wo, sizeof wo, "%s.out", wp);
    f = fopen(wo, "r");
    for (int i = 0; i < n_obs; i++)
        for (int j = 0; j < n_som; j++) {
            double v;
            assert_int_equal(fscanf(f, "%lf", &v), 1);
            assert_close(v, sodnf_sol_column(sodnf_sol(s), j)[i], 1e-7);
        }
    fclose(f);
    sodnf_destroy(s);
    /* a short weights file is refused, naming what is missing */
    f = fopen(wp, "w");
    fprintf(f, "0.1 0.2\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s --vectors %s --weights-in %s --centroids %s --n_som %d 2>&1 | grep -q '2 values, need 64 (n_obs 20 rows of n_som 64'",
             b3, vp, wp, cp, n_som);
    assert_int_equal(run(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s --print-config | grep -q '^k_bp = 0.5$'", b3);
    assert_int_equal(run(cmd), 0);
    /* a value a float cannot hold (it would be infinite): refused with its
     * line, nothing written (today's trial dropped that vector silently) */
    snprintf(cmd, sizeof cmd, "rm -f %s; sed -i '5s/,[^,]*/,1e300/' %s && %s --vectors %s --centroids %s --n_som %d "
                              "2>&1 | grep -q ':5: value 1 (1e+300) is beyond a float' && test ! -e %s",
             cp, vp, b3, vp, cp, n_som, cp);
    assert_int_equal(run(cmd), 0);
}

/* Movement types (places_join) rename places and change nothing else:
 * every column but the place is the same with and without them, every
 * published id is a place id of the run without them, and on the
 * simulator's ten scenarios fewer ids are used (9 places, 6 types). */
static void test_types_only_rename_places(void **state)
{
    (void)state;
    char sim[256], b3[256], cmd[4096];
    tool("sodnf-sim", sim, sizeof sim);
    tool("sodnf-trial", b3, sizeof b3);
    snprintf(cmd, sizeof cmd,
             "D=%s; %s --out $D/s.lcmlog --count 10 --seed 2 2>/dev/null && %s --make $D/s.lcmlog -o $D/s.svec "
             "2>/dev/null && %s $D/s.svec --centroids $D/j0.csv --places_join 0 2>/dev/null && "
             "%s $D/s.svec --centroids $D/j.csv 2>/dev/null && "
             "grep -v '^#' $D/j0.csv > $D/a && grep -v '^#' $D/j.csv > $D/b && test $(wc -l < $D/a) -eq 101 && "
             "cmp -s $D/a $D/b; test $? -eq 1 && "
             "cut -d, -f1-9,11- $D/a > $D/a2 && cut -d, -f1-9,11- $D/b > $D/b2 && cmp -s $D/a2 $D/b2 && "
             "awk -F, 'NR == FNR { if (FNR > 1) seen[$10] = 1; next } FNR > 1 && !($10 in seen) { bad++ } "
             "END { exit bad > 0 }' $D/a $D/b && "
             "n0=$(awk -F, 'NR > 1 && $10 >= 0 { c[$10] = 1 } END { print length(c) }' $D/a) && "
             "n=$(awk -F, 'NR > 1 && $10 >= 0 { c[$10] = 1 } END { print length(c) }' $D/b) && "
             "test \"$n0\" -eq 9 && test \"$n\" -eq 6",
             dir, sim, b3, b3, b3);
    assert_int_equal(run(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_trial_equals_replay),
        cmocka_unit_test(test_plain_files),
        cmocka_unit_test(test_types_only_rename_places),
    };
    return cmocka_run_group_tests_name("sodnf-trial", tests, setup, teardown);
}
