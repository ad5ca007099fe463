/* sodnf-group on centroid tracks with known answers. */
#include "testutil.h"

#include <sys/wait.h>

#include "sodnf/rng.h"
#include "toolutil.h"

TMPDIR_FIXTURE

#define run run_status

/* A far from B, C overlapping D; a vectors file with 4 clear clusters */
static void write_inputs_at(const char *csv, const char *vec, const char *map, const double mu[4])
{
    FILE *f = fopen(csv, "w"), *v = fopen(vec, "w"), *m = fopen(map, "w");
    assert_true(f && v && m);
    fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n");
    fprintf(v, "label,x0,x1,x2\n");
    const char *lab[4] = {"A", "B", "C", "D"};
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 8);
    for (int t = 0; t < 200; t++) {
        int k = t % 4;
        double c = mu[k] + 2 * sodnf_rng_normal(&r);
        fprintf(f, "%d,%d,%s,1,%.3f,%.3f,44,1.1,600\n", t, t * 1000, lab[k], c, c);
        fprintf(v, "%s,%.4f,%.4f,%.4f\n", lab[k], 10.0 * (k == 0) + 0.1 * sodnf_rng_normal(&r),
                10.0 * (k == 1) + 0.1 * sodnf_rng_normal(&r), 10.0 * k + 0.1 * sodnf_rng_normal(&r));
    }
    fprintf(m, "# label -> side\nA,left\nB,right\nC,middle\nD,middle\n");
    fclose(f);
    fclose(v);
    fclose(m);
}

static void write_inputs(const char *csv, const char *vec, const char *map)
{
    const double mu[4] = {100, 400, 250, 251};
    write_inputs_at(csv, vec, map, mu);
}

static void test_groups_and_scores(void **state)
{
    (void)state;
    char csv[128], vec[128], map[128], out[128], bin[256], cmd[2048];
    snprintf(csv, sizeof csv, "%s/t.csv", dir);
    snprintf(vec, sizeof vec, "%s/v.csv", dir);
    snprintf(map, sizeof map, "%s/m.csv", dir);
    snprintf(out, sizeof out, "%s/out.txt", dir);
    write_inputs(csv, vec, map);
    tool("sodnf-group", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "%s %s --criterion label --criterion side=%s --baseline kmeans --vectors %s > %s",
             bin, csv, map, vec, out);
    assert_int_equal(run(cmd), 0);
    char *s = slurp(out);
    assert_non_null(strstr(s, "groups (3): {A} {B} {C D}"));
    assert_non_null(strstr(s, "criterion side (3 values): groups agree on 100% of population pairs (exact)"));
    /* by label, C and D are not told apart: 5 of 6 pairs agree */
    assert_non_null(strstr(s, "criterion label (4 values): groups agree on 83% of population pairs"));
    /* CSV for scripts: k-means on the 4 clear vector clusters is perfect by label */
    snprintf(cmd, sizeof cmd, "%s %s --criterion label --baseline kmeans --vectors %s --format csv > %s", bin,
             csv, vec, out);
    assert_int_equal(run(cmd), 0);
    s = slurp(out);
    char *row = strchr(s, '\n') + 1;
    char file[256], crit[32];
    int n, ok, npop, kept, groups, exact;
    double succ, agree, ag, ng, pg, ar, nr, pr, ak, nk, pk;
    assert_int_equal(sscanf(row, "%255[^,],%31[^,],%d,%lf,%d,%d,%d,%d,%lf,%d,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf",
                            file, crit, &n, &succ, &ok, &npop, &kept, &groups, &agree, &exact, &ag, &ng, &pg,
                            &ar, &nr, &pr, &ak, &nk, &pk),
                     19);
    assert_int_equal(n, 200);
    assert_int_equal(groups, 3);
    assert_close(ak, 1.0, 1e-9);
    /* the ring: C and D share a place, so 4 arcs cannot split them: ARI < 1 */
    assert_true(ar < 0.95 && ar > 0.4);
    /* the k-free readout: A, B and C+D (one unit apart) are three places
     * for a kernel a fifth of the 44-neuron peak; a kernel five peaks wide
     * sees one */
    snprintf(cmd, sizeof cmd, "%s %s > %s", bin, csv, out);
    assert_int_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(out), "field's places (k-free:  3/ 4)"));
    snprintf(cmd, sizeof cmd, "%s %s --places_width 5 > %s", bin, csv, out);
    assert_int_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(out), "field's places (k-free:  1/ 4)"));
    snprintf(cmd, sizeof cmd, "%s %s --places_width 0 2> %s", bin, csv, out);
    assert_int_not_equal(run(cmd), 0);
    /* JSON */
    snprintf(cmd, sizeof cmd, "%s %s --format json > %s", bin, csv, out);
    assert_int_equal(run(cmd), 0);
    s = slurp(out);
    assert_true(s[0] == '[');
    assert_non_null(strstr(s, "\"groups\": 3"));
}

/* The ARI in the CSV of the ring readout of trial i. */
static double ring_ari(const char *row)
{
    char file[256], crit[32];
    int n, ok, npop, kept, groups, exact;
    double succ, agree, ag, ng, pg, ar;
    assert_int_equal(sscanf(row, "%255[^,],%31[^,],%d,%lf,%d,%d,%d,%d,%lf,%d,%lf,%lf,%lf,%lf", file, crit, &n, &succ,
                            &ok, &npop, &kept, &groups, &agree, &exact, &ag, &ng, &pg, &ar),
                     14);
    return ar;
}

/* Two trials that differ in where C and D formed: the text ranking's
 * spread is the mean and sd (n - 1) of the two ARIs the CSV gives. */
static void test_spread_over_trials(void **state)
{
    (void)state;
    char csv1[128], csv2[128], vec[128], map[128], out[128], bin[256], cmd[2048];
    snprintf(csv1, sizeof csv1, "%s/t1.csv", dir);
    snprintf(csv2, sizeof csv2, "%s/t2.csv", dir);
    snprintf(vec, sizeof vec, "%s/v.csv", dir);
    snprintf(map, sizeof map, "%s/m.csv", dir);
    snprintf(out, sizeof out, "%s/out.txt", dir);
    const double near[4] = {100, 400, 250, 251}, apart[4] = {100, 400, 250, 550};
    write_inputs_at(csv2, vec, map, apart);
    write_inputs_at(csv1, vec, map, near);
    tool("sodnf-group", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "%s %s %s --criterion label --baseline kmeans --vectors %s --format csv > %s", bin, csv1,
             csv2, vec, out);
    assert_int_equal(run(cmd), 0);
    char *s = slurp(out);
    char *r1 = strchr(s, '\n') + 1, *r2 = strchr(r1, '\n') + 1;
    double a = ring_ari(r1), b = ring_ari(r2);
    /* the trials must differ for the sd to mean anything */
    assert_true(fabs(a - b) > 0.05);
    snprintf(cmd, sizeof cmd, "%s %s %s --criterion label --baseline kmeans --vectors %s > %s", bin, csv1, csv2, vec,
             out);
    assert_int_equal(run(cmd), 0);
    s = slurp(out);
    double mean, sd, km, kmsd;
    int n, nk;
    /* the spread block (each trial's verdict names the readouts too) */
    const char *p = strstr(s, "ARI over the trials");
    assert_non_null(p);
    p = strstr(p, "ring cut into k arcs");
    assert_non_null(p);
    assert_int_equal(sscanf(p + strlen("ring cut into k arcs"), " %lf +- %lf (%d)", &mean, &sd, &n), 3);
    assert_int_equal(n, 2);
    /* printed to 3 decimals */
    assert_close(mean, (a + b) / 2, 6e-4);
    assert_close(sd, fabs(a - b) / sqrt(2.0), 6e-4);
    /* each trial says its references and a verdict against k-means */
    assert_non_null(strstr(s, "    reference (ARI): chance 0.000, k-means on the same vectors "));
    assert_non_null(strstr(s, "    verdict: "));
    /* the same vectors twice: k-means agrees with itself, sd 0 */
    p = strstr(s, "k-means (given k)");
    assert_non_null(p);
    assert_int_equal(sscanf(p + strlen("k-means (given k)"), " %lf +- %lf (%d)", &km, &kmsd, &nk), 3);
    assert_close(km, 1.0, 6e-4);
    assert_close(kmsd, 0.0, 6e-4);
    assert_int_equal(nk, 2);
}

/* The ring SOM baseline on four clear clusters, and the 1-NN ceiling on a
 * hand-worked pair of subjects. */
static void test_som_and_ceiling(void **state)
{
    (void)state;
    char csv[128], vec[128], map[128], out[128], bin[256], cmd[2048];
    snprintf(csv, sizeof csv, "%s/t2.csv", dir);
    snprintf(vec, sizeof vec, "%s/v2.csv", dir);
    snprintf(map, sizeof map, "%s/m2.csv", dir);
    snprintf(out, sizeof out, "%s/out2.txt", dir);
    write_inputs(csv, vec, map);
    tool("sodnf-group", bin, sizeof bin);
    /* the SOM matches directions as the field does: C (0,0,20) and D
     * (0,0,30) are one direction, so judge it by side (C, D: middle) */
    snprintf(cmd, sizeof cmd, "%s %s --criterion side=%s --baseline kmeans,som --vectors %s --format csv > %s", bin, csv,
             map, vec, out);
    assert_int_equal(run(cmd), 0);
    char *s = slurp(out);
    assert_non_null(strstr(s, ",ari_som,nmi_som,purity_som,ari_nn,accuracy_nn,online_places,ari_online,nmi_online,"
                              "purity_online,auroc_novelty,auroc_place_distance,gwr_nodes,ari_gwr,nmi_gwr,purity_gwr,"
                              "ari_okmeans,nmi_okmeans,purity_okmeans,auroc_novelty_score,novel_false_alarms,"
                              "novel_hits,auroc_nn1,auroc_nn5,auroc_class_mean,auroc_mahalanobis\n"));
    /* field 24 of the row: the SOM ring's ARI; the directions are clear */
    char *row = strchr(s, '\n') + 1, *p = row;
    for (int k = 0; k < 23; k++)
        p = strchr(p, ',') + 1;
    double ari_som = atof(p);
    if (!(ari_som > 0.9))
        fail_msg("the SOM ring on three clear directions: ARI %.3f", ari_som);

    /* two subjects, two classes: s1 and s2 alike, then s2 the other way
     * round (its A where s1's B is): 1-NN from the other subject is right
     * every time, then wrong every time, and the ARI, blind to names, is 1
     * both times */
    char sub[128], act[128];
    snprintf(sub, sizeof sub, "%s/sub.csv", dir);
    snprintf(act, sizeof act, "%s/act.csv", dir);
    FILE *f = fopen(sub, "w");
    fprintf(f, "A_s1,s1\nB_s1,s1\nA_s2,s2\nB_s2,s2\n");
    fclose(f);
    f = fopen(act, "w");
    fprintf(f, "A_s1,A\nB_s1,B\nA_s2,A\nB_s2,B\n");
    fclose(f);
    for (int swap = 0; swap < 2; swap++) {
        FILE *c = fopen(csv, "w"), *v = fopen(vec, "w");
        fprintf(c, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n");
        fprintf(v, "label,x0,x1\n");
        static const char *lab[4] = {"A_s1", "B_s1", "A_s2", "B_s2"};
        for (int t = 0; t < 40; t++) {
            int k = t % 4, e0 = (k % 2 == 0) != (swap && k >= 2);
            fprintf(c, "%d,%d,%s,1,%d,%d,40,1,600\n", t, t * 1000, lab[k], 100 + 100 * k, 100 + 100 * k);
            fprintf(v, "%s,%.3f,%.3f\n", lab[k], e0 ? 1.0 : 0.02 * (t % 3), e0 ? 0.02 * (t % 3) : 1.0);
        }
        fclose(c);
        fclose(v);
        snprintf(cmd, sizeof cmd, "%s %s --criterion action=%s --ceiling %s --vectors %s > %s", bin, csv, act, sub, vec,
                 out);
        assert_int_equal(run(cmd), 0);
        s = slurp(out);
        const char *want = swap ? "leave one subject out: ARI 1.000, accuracy 0.000"
                                : "leave one subject out: ARI 1.000, accuracy 1.000";
        if (!strstr(s, want))
            fail_msg("swap %d: want '%s' in:\n%s", swap, want, s);
    }
    snprintf(cmd, sizeof cmd, "%s %s --ceiling %s 2> %s", bin, csv, sub, out);
    assert_int_not_equal(run(cmd), 0); /* the ceiling needs the vectors */
    snprintf(cmd, sizeof cmd, "%s %s --baseline tree --vectors %s 2> %s", bin, csv, vec, out);
    assert_int_not_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(out), "is not a list of kmeans, som, gwr, okmeans"));
}

/* The CSV field N (1-based) of the first row of a sodnf-group table. */
static double csv_field(const char *path, int n)
{
    char *p = strchr(slurp(path), '\n') + 1;
    for (int k = 1; k < n; k++)
        p = strchr(p, ',') + 1;
    return atof(p);
}

/* The online baselines on the four clear clusters (three directions:
 * judged by side), and --only: the scores over some labels' presentations,
 * k their number, while the online learners saw every row. */
static void test_online_baselines_and_only(void **state)
{
    (void)state;
    char csv[128], vec[128], map[128], out[128], only[128], bin[256], cmd[2048];
    snprintf(csv, sizeof csv, "%s/t5.csv", dir);
    snprintf(vec, sizeof vec, "%s/v5.csv", dir);
    snprintf(map, sizeof map, "%s/m5.csv", dir);
    snprintf(out, sizeof out, "%s/out5.txt", dir);
    snprintf(only, sizeof only, "%s/only5.csv", dir);
    write_inputs(csv, vec, map);
    tool("sodnf-group", bin, sizeof bin);
    /* scored from presentation 100 on: the network has grown by then */
    snprintf(cmd, sizeof cmd, "%s %s --criterion side=%s --baseline gwr,okmeans --vectors %s --from 100 --format csv > %s",
             bin, csv, map, vec, out);
    assert_int_equal(run(cmd), 0);
    /* fields 35-39: GWR nodes and ARI, online k-means ARI (its first
     * three rows are A, B and C: one centre per direction) */
    double nodes = csv_field(out, 35), ari_gwr = csv_field(out, 36), ari_ok = csv_field(out, 39);
    assert_true(nodes >= 3 && nodes <= 600);
    if (!(ari_gwr > 0.95) || !(fabs(ari_ok - 1) < 1e-9))
        fail_msg("three clear directions: GWR ARI %.3f (%g nodes), online k-means ARI %.3f", ari_gwr, nodes, ari_ok);
    /* the text names them */
    snprintf(cmd, sizeof cmd, "%s %s --criterion side=%s --baseline gwr,okmeans --vectors %s > %s", bin, csv, map, vec,
             out);
    assert_int_equal(run(cmd), 0);
    char *s = slurp(out);
    assert_non_null(strstr(s, "GWR ("));
    assert_non_null(strstr(s, "online k-means (k  3)"));
    /* --only A and B from presentation 100 on: two values, 50 scored
     * presentations; A and B far apart on the ring and in the vectors */
    FILE *f = fopen(only, "w");
    fprintf(f, "A,1\nB,1\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s %s --only %s --from 100 --baseline kmeans,okmeans --vectors %s > %s", bin, csv, only,
             vec, out);
    assert_int_equal(run(cmd), 0);
    s = slurp(out);
    if (!strstr(s, "criterion label (2 values)") || !strstr(s, "ring cut into  2 arcs           1.000") ||
        !strstr(s, "k-means on the vectors (k  2)   1.000") || !strstr(s, "online k-means (k  2)          1.000"))
        fail_msg("--only A,B:\n%s", s);
    /* without it the same range has four labels */
    snprintf(cmd, sizeof cmd, "%s %s --from 100 > %s", bin, csv, out);
    assert_int_equal(run(cmd), 0);
    assert_non_null(strstr(slurp(out), "criterion label (4 values)"));
    /* labels the table does not have: refused, not a table of NaN */
    f = fopen(only, "w");
    fprintf(f, "Z,1\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s %s --only %s > /dev/null 2> %s", bin, csv, only, out);
    assert_int_equal(run(cmd), 1);
    assert_non_null(strstr(slurp(out), "none of --only's labels is in the table"));
    snprintf(cmd, sizeof cmd, "%s %s --only %s/none.csv 2> %s", bin, csv, dir, out);
    assert_int_equal(run(cmd), 1); /* a file missing: the exit rule's 1 */
    assert_non_null(strstr(slurp(out), "none.csv"));
}

static void test_bad_inputs(void **state)
{
    (void)state;
    char csv[128], bad[128], map[128], bin[256], cmd[2048], err[128];
    snprintf(csv, sizeof csv, "%s/t.csv", dir);
    snprintf(bad, sizeof bad, "%s/bad.csv", dir);
    snprintf(map, sizeof map, "%s/partial.csv", dir);
    snprintf(err, sizeof err, "%s/err.txt", dir);
    tool("sodnf-group", bin, sizeof bin);
    FILE *f = fopen(bad, "w");
    fprintf(f, "this is not, a centroid file\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s %s 2> %s > /dev/null", bin, bad, err);
    assert_int_equal(run(cmd), 1);
    assert_non_null(strstr(slurp(err), "not a centroid CSV"));
    f = fopen(map, "w");
    fprintf(f, "A,x\nB,y\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s %s --criterion part=%s 2> %s > /dev/null", bin, csv, map, err);
    assert_int_equal(run(cmd), 1);
    assert_non_null(strstr(slurp(err), "no value for label 'C'"));
    snprintf(cmd, sizeof cmd, "%s %s --p 2 2> %s", bin, csv, err);
    assert_int_equal(run(cmd), 2);
    assert_non_null(strstr(slurp(err), "p:"));
    snprintf(cmd, sizeof cmd, "%s %s --baseline kmeans 2> %s", bin, csv, err);
    assert_int_equal(run(cmd), 2);
}

/* An unlabelled table (what a robot records): grouped by the daemon's
 * online places, a table of them, their groups, one row per presentation,
 * exit 0. Three places, one of them (2) far from 0 and 1, which touch. */
/* strstr, saying what was there when it is not */
#define want(text, needle)                                                   \
    do {                                                                     \
        const char *t_ = (text);                                             \
        if (!strstr(t_, needle))                                             \
            fail_msg("want '%s' in:\n%s", needle, t_);                       \
    } while (0)

static void write_unlabelled(const char *csv, int labelled)
{
    FILE *f = fopen(csv, "w");
    fprintf(f, "# made by a test\n"
               "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size,"
               "place,novelty,place_distance\n");
    double mu[3] = {100, 100.3, 400};
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 5);
    for (int t = 0; t < 120; t++) {
        int k = t % 3;
        double c = mu[k] + 1.0 * sodnf_rng_normal(&r);
        /* the last presentation's centroid is invalid: no place */
        int valid = t != 119;
        fprintf(f, "%d,%d,%s,%d,%.3f,%.3f,40,1.1,600,%d,%.3f,%s\n", t, t * 1000,
                labelled ? (k == 2 ? "far" : "near") : "", valid, valid ? c : -1.0, valid ? c : -1.0,
                valid ? k : -1, k == 2 ? 0.4 : 0.1, t < 3 ? "" : "0.2");
    }
    fclose(f);
}

static void test_unlabelled_table_groups_by_place(void **state)
{
    (void)state;
    char csv[128], out[128], as[128], bin[256], cmd[2048];
    snprintf(csv, sizeof csv, "%s/u.csv", dir);
    snprintf(out, sizeof out, "%s/u.txt", dir);
    snprintf(as, sizeof as, "%s/assign.csv", dir);
    write_unlabelled(csv, 0);
    tool("sodnf-group", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "%s %s --assign %s > %s", bin, csv, as, out);
    assert_int_equal(run(cmd), 0);
    char *s = slurp(out);
    want(s, "no labels: populations are the daemon's online places (3)");
    want(s, "the field's own groups (2): {place 0, place 1} {place 2}");
    char *a = slurp(as);
    want(a, "demo_index,utime,label,valid,centre,place,novelty,place_distance,population,group\n");
    want(a, "\n2,2000,,1,");
    want(a, ",2,0.400000,,place 2,2\n");  /* t = 2: no place known yet */
    want(a, "\n119,119000,,0,-1.000000,-1,0.400000,0.200000,,\n");
    int rows = 0;
    for (char *p = a; (p = strchr(p, '\n')); p++)
        rows++;
    assert_int_equal(rows, 121);
    /* an older unlabelled table (no place column): the k-free readout's places */
    FILE *f = fopen(csv, "w");
    fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n");
    for (int t = 0; t < 60; t++)
        fprintf(f, "%d,%d,,1,%d,%d,40,1,600\n", t, t, t % 2 ? 100 : 400, t % 2 ? 100 : 400);
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s %s > %s", bin, csv, out);
    assert_int_equal(run(cmd), 0);
    s = slurp(out);
    want(s, "populations are the places of the k-free readout");
    want(s, "the field's own groups: one per place (2): the grouping step joins none of them here");
    /* nothing valid, nothing labelled: nothing to group, exit 1 */
    f = fopen(csv, "w");
    fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n"
               "0,0,,0,-1,-1,0,0,600\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s %s > %s 2>&1", bin, csv, out);
    assert_int_equal(run(cmd), 1);
    want(slurp(out), "nothing to group");
}

/* With labels, the online places are scored beside the rest, and --seen
 * measures novelty: here the unseen label's novelty is always higher. */
static void test_online_places_scored_and_novelty_auroc(void **state)
{
    (void)state;
    char csv[128], out[128], seen[128], bin[256], cmd[2048];
    snprintf(csv, sizeof csv, "%s/l.csv", dir);
    snprintf(out, sizeof out, "%s/l.txt", dir);
    snprintf(seen, sizeof seen, "%s/seen.csv", dir);
    write_unlabelled(csv, 1);
    FILE *f = fopen(seen, "w");
    fprintf(f, "near,seen\n");
    fclose(f);
    tool("sodnf-group", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "%s %s --seen %s > %s", bin, csv, seen, out);
    assert_int_equal(run(cmd), 0);
    char *s = slurp(out);
    /* places 0 and 1 are both "near": 3 places for 2 labels */
    want(s, "daemon's online places ( 3/ 2)");
    want(s, "novelty of labels not in --seen: AUROC 1.000 (place_distance: 0.500)");
    /* --names: the population table shows the names */
    char nm[160];
    snprintf(nm, sizeof nm, "%s/names.csv", dir);
    f = fopen(nm, "w");
    fprintf(f, "far,the far one\nnear,the near ones\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s %s --names %s > %s.names", bin, csv, nm, out);
    assert_int_equal(run(cmd), 0);
    snprintf(nm, sizeof nm, "%s.names", out);
    want(slurp(nm), "\n  the far one ");
    want(slurp(nm), "{the far one");
    /* without k-means the verdict can only say chance, and where to get more */
    want(s, "    reference (ARI): chance 0.000\n");
    want(s, "is above chance (--vectors and --baseline kmeans give the reference to judge it by)");
    snprintf(cmd, sizeof cmd, "%s %s --seen %s --format json > %s", bin, csv, seen, out);
    assert_int_equal(run(cmd), 0);
    s = slurp(out);
    want(s, "\"online_places\": {\"found\": 3,");
    want(s, "\"novelty_auroc\": 1.000000");
}

/* The calibrated score, the flag's rates and the baselines: a table
 * whose unseen label ("far") scores above every seen one, 1 of 10 seen
 * and 6 of 10 unseen presentations flagged, and vectors where the unseen
 * direction is far from every learnt one: every AUROC 1, false alarms
 * 0.1, hits 0.6; --train-vectors alone is refused. */
static void test_novelty_score_flag_and_baselines(void **state)
{
    (void)state;
    char csv[128], out[128], seen[128], tv[128], qv[128], bin[256], cmd[2048];
    snprintf(csv, sizeof csv, "%s/n.csv", dir);
    snprintf(out, sizeof out, "%s/n.txt", dir);
    snprintf(seen, sizeof seen, "%s/nseen.csv", dir);
    snprintf(tv, sizeof tv, "%s/ntrain.vec", dir);
    snprintf(qv, sizeof qv, "%s/ntest.vec", dir);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 8);
    FILE *f = fopen(csv, "w"), *g = fopen(qv, "w");
    fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size,"
               "place,novelty,place_distance,novelty_score,novel\n");
    fprintf(g, "label,v0,v1,v2\n");
    for (int t = 0; t < 20; t++) {
        int far = t % 2;
        fprintf(f, "%d,%d,%s,1,%d,%d,40,1,600,%d,0.2,0.1,%.2f,%d\n", t, t, far ? "far" : "near", far ? 400 : 100,
                far ? 400 : 100, far, far ? 1 + 0.1 * t : 0.1 * t / 2, far ? t < 12 : t == 4);
        fprintf(g, "%s,%.4f,%.4f,%.4f\n", far ? "far" : "near", far ? 0.1 * sodnf_rng_normal(&r) : 1 + 0.1 * sodnf_rng_normal(&r),
                0.1 * sodnf_rng_normal(&r), far ? 1 + 0.1 * sodnf_rng_normal(&r) : 0.1 * sodnf_rng_normal(&r));
    }
    fclose(f);
    fclose(g);
    g = fopen(tv, "w");
    fprintf(g, "label,v0,v1,v2\n");
    for (int t = 0; t < 12; t++)
        fprintf(g, "%s,%.4f,%.4f,%.4f\n", t % 2 ? "near" : "other", 1 + 0.1 * sodnf_rng_normal(&r),
                t % 2 ? 0.1 * sodnf_rng_normal(&r) : 0.5 + 0.1 * sodnf_rng_normal(&r), 0.1 * sodnf_rng_normal(&r));
    fclose(g);
    f = fopen(seen, "w");
    fprintf(f, "near,seen\nother,seen\n");
    fclose(f);
    tool("sodnf-group", bin, sizeof bin);
    snprintf(cmd, sizeof cmd, "%s %s --seen %s --vectors %s --train-vectors %s > %s", bin, csv, seen, qv, tv, out);
    assert_int_equal(run(cmd), 0);
    char *s = slurp(out);
    want(s, "the calibrated novelty_score: AUROC 1.000");
    want(s, "flagged novel: 10.0 % of the seen labels' presentations (false alarms), 60.0 % of the others' (hits)");
    want(s, "AUROC: nn1 1.000 nn5 1.000 class_mean 1.000 mahalanobis 1.000");
    snprintf(cmd, sizeof cmd, "%s %s --seen %s --vectors %s --train-vectors %s --format csv > %s", bin, csv, seen, qv, tv,
             out);
    assert_int_equal(run(cmd), 0);
    want(slurp(out), ",1.000000,0.100000,0.600000,1.000000,1.000000,1.000000,1.000000\n");
    snprintf(cmd, sizeof cmd, "%s %s --train-vectors %s > %s 2>&1", bin, csv, tv, out);
    assert_int_equal(run(cmd), 2);
    want(slurp(out), "give --seen and --vectors too");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_unlabelled_table_groups_by_place),
        cmocka_unit_test(test_online_places_scored_and_novelty_auroc),
        cmocka_unit_test(test_novelty_score_flag_and_baselines),
        cmocka_unit_test(test_groups_and_scores),
        cmocka_unit_test(test_spread_over_trials),
        cmocka_unit_test(test_som_and_ceiling),
        cmocka_unit_test(test_online_baselines_and_only),
        cmocka_unit_test(test_bad_inputs),
    };
    return cmocka_run_group_tests_name("sodnf-group", tests, setup, teardown);
}
