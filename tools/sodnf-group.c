/*
 * sodnf-group: did the field build meaningful representations?
 *
 *   sodnf-group [options] TRIAL.csv [TRIAL2.csv ...]
 *
 * For each centroid CSV (one trial): the docs/model.md §7 analysis (thesis 4.2) with
 * the populations being the labels, the groups it forms, and for each label
 * criterion how well those groups match the criterion's partition; then
 * chance-corrected scores of two clusterings of the demonstrations against
 * the criterion (the field's own groups, and the ring cut into k arcs),
 * beside k-means on the same input vectors (--baseline kmeans). Across
 * trials, a ranking table per criterion.
 */
#include <inttypes.h>
#include <math.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CLI_PROG "sodnf-group"
#include "cli.h"
#include "sodnf/outfile.h"
#include "sodnf/offline/csv.h"
#include "kmeans_cv.h"
#include "sodnf/centroid.h"
#include "sodnf/error.h"
#include "sodnf/offline/group.h"
#include "sodnf/offline/scores.h"
#include "sodnf/offline/online.h"
#include "sodnf/offline/som.h"
#include "sodnf/places.h"

/* an allocation that cannot fail quietly: a message and exit 1 (tools/cli) */

#define MAX_CRIT 16
#define MAX_TRIALS 4096
#define PI 3.14159265358979323846

typedef struct {
    char name[64];
    sodnf_labelmap_t map; /* n == 0: the label itself */
} criterion_t;

typedef struct {
    const char *file;
    int crit;
    int n, npop, kept, ngroups, exact, success_ok, disp_ok;
    double success, agreement;
    sodnf_group_scores_t sc; /* every readout and baseline: methods x metrics */
} row_t;

/* The scores' columns, in the order every format writes them: a method's
 * block (its count first where it has one), the 1-NN ceiling, the AUROC.
 * csv/json: the names in the CSV header and the JSON keys; always: written
 * even when the method did not run. */
enum { COL_METHOD, COL_NN, COL_AUROC, COL_NOVELTY };
typedef struct {
    int kind, m;
    const char *csv_count, *json, *json_count;
    int always;
} col_t;
static const col_t csv_cols[] = {
    {COL_METHOD, SODNF_SCORE_GROUPS, NULL, "field_groups", NULL, 1},
    {COL_METHOD, SODNF_SCORE_RING, NULL, "ring_arcs", NULL, 1},
    {COL_METHOD, SODNF_SCORE_KMEANS, NULL, "kmeans", NULL, 0},
    {COL_METHOD, SODNF_SCORE_PLACES, "places", "places", "found", 1},
    {COL_METHOD, SODNF_SCORE_SOM, NULL, "som_ring", NULL, 0},
    {COL_NN, 0, NULL, "nn_loso", NULL, 0},
    {COL_METHOD, SODNF_SCORE_ONLINE, "online_places", "online_places", "found", 0},
    {COL_AUROC, 0, NULL, NULL, NULL, 0},
    {COL_METHOD, SODNF_SCORE_GWR, "gwr_nodes", "gwr", "nodes", 0},
    {COL_METHOD, SODNF_SCORE_OKMEANS, NULL, "online_kmeans", NULL, 0},
    {COL_NOVELTY, 0, NULL, "novelty", NULL, 0},
};
/* JSON's order (as it has always been written): the indices into csv_cols */
static const int json_order[] = {0, 1, 2, 3, 4, 8, 9, 5, 6, 7, 10};

/* The calibrated score, its flag and the baselines: CSV cells (empty
 * where they were not scored) */
static void csv_novelty_header(void)
{
    cli_printf(",auroc_novelty_score,novel_false_alarms,novel_hits");
    for (int k = 0; k < SODNF_NOVB_METHODS; k++)
        cli_printf(",auroc_%s", sodnf_novb_name(k));
}

static void csv_novelty(const sodnf_group_scores_t *sc)
{
    sc->have_auroc && !isnan(sc->auroc_score) ? cli_printf(",%.6f", sc->auroc_score) : cli_printf(",");
    sc->have_flag ? cli_printf(",%.6f,%.6f", sc->novel_fa, sc->novel_hit) : cli_printf(",,");
    for (int k = 0; k < SODNF_NOVB_METHODS; k++)
        sc->have_base ? cli_printf(",%.6f", sc->auroc_base[k]) : cli_printf(",");
}
/* the text table's rows: a label (the first number the method's count or
 * k, the second k) */
static const struct {
    int m, count_first;
    const char *label;
} text_rows[] = {
    {SODNF_SCORE_GROUPS, 1, "      field's own groups (%2d)        "},
    {SODNF_SCORE_RING, 0, "      ring cut into %2d arcs          "},
    {SODNF_SCORE_PLACES, 1, "      field's places (k-free: %2d/%2d) "},
    {SODNF_SCORE_ONLINE, 1, "      daemon's online places (%2d/%2d) "},
    {SODNF_SCORE_KMEANS, 0, "      k-means on the vectors (k %2d)  "},
    {SODNF_SCORE_SOM, 0, "      SOM ring cut into %2d arcs      "},
    {SODNF_SCORE_GWR, 1, "      GWR (%4d nodes) in %2d groups  "},
    {SODNF_SCORE_OKMEANS, 0, "      online k-means (k %2d)         "},
};

typedef struct {
    criterion_t crit[MAX_CRIT];
    int ncrit;
    long from, to;
    int format; /* 0 text, 1 csv, 2 json */
    int baseline; /* bits: 1 k-means, 2 the ring SOM, 4 GWR, 8 online k-means */
    sodnf_labelmap_t only;     /* --only: score these labels' presentations (n 0: all) */
    double gwr_activity;       /* --gwr_activity: the GWR's a_T (0: its default) */
    const char *vectors[MAX_TRIALS];
    int nvectors;
    sodnf_labelmap_t subjects; /* --ceiling: label -> subject (n 0: none) */
    unsigned long seed;
    double places_width, places_floor; /* the k-free readout's kernel (x median peak width) and noise floor */
    const char *assign;        /* --assign: per-demonstration CSV */
    int recompute;             /* --recompute_places: the online places again, with pp */
    sodnf_places_params_t pp;
    sodnf_labelmap_t seen;     /* --seen: labels learnt from (novelty AUROC) */
    sodnf_labelmap_t names;    /* --names: label -> the name the population tables show */
    const char *train_path;    /* --train-vectors: the vectors learnt from (novelty baselines) */
    sodnf_vectors_t train;
    int *train_cls, n_train_cls; /* their labels as classes */
    char **train_names;
    sodnf_group_params_t gp;
} opts_t;

static const char usage[] =
    "usage: sodnf-group [options] TRIAL.csv [TRIAL2.csv ...]\n"
    "  --criterion NAME[=MAP]  judge the grouping by NAME; MAP is a file of\n"
    "                          'label,value' lines (default: the label itself);\n"
    "                          repeat for several criteria\n"
    "  --from N --to M         scores over presentations N..M-1 only (e.g. the last pass)\n"
    "  --baseline LIST         also, on the input vectors (needs --vectors; LIST of kmeans,\n"
    "                          som, gwr, okmeans, comma separated): k-means given k, fitted\n"
    "                          on the scored vectors; a 1-D SOM ring of the field's size\n"
    "                          (neighbourhood and learning rate annealed), its winners cut\n"
    "                          into k arcs; a Grow When Required network, its winners'\n"
    "                          weights in k groups (k-means); online k-means with fixed k\n"
    "                          (the first k vectors its start). The last three learn online\n"
    "                          from every vector in presentation order, as the field did,\n"
    "                          and are judged on their responses over the scored range\n"
    "  --gwr_activity F        the GWR's insertion threshold a_T (default 0.6)\n"
    "  --only LABELS.csv       scores over the presentations of these labels only ('label,x'\n"
    "                          lines; e.g. the classes that came early): k is their number\n"
    "  --places_width F        the k-free readout's kernel sd, F x the median peak width\n"
    "                          (default 0.2)\n"
    "  --places_floor F        its modes under F x the highest are noise (default 0.05)\n"
    "  --ceiling SUBJECTS.csv  also the supervised ceiling: each scored vector takes the\n"
    "                          criterion value of its nearest vector (cosine) among the\n"
    "                          other subjects' (leave one subject out); SUBJECTS.csv maps\n"
    "                          label -> subject (needs --vectors)\n"
    "  --vectors V.csv         the trial's input vectors (label, then values, one row\n"
    "                          per presentation; once for all trials or once per trial)\n"
    "  --seed S                seed of the ring k-means and the baseline (default 1)\n"
    "  --recompute_places      the daemon's online places again from the table's centroids\n"
    "                          (what the daemon would have said with other places_* keys):\n"
    "                          --places_window N, --places_min_support N, --places_match F,\n"
    "                          --places_capacity N, --online_width F, --online_floor F (the\n"
    "                          daemon's places_width, places_floor); the daemon's defaults else\n"
    "  --assign A.csv          also one row per presentation: its population (label, or\n"
    "                          place), the daemon's place and novelty, and the group\n"
    "  --names FILE            'label,name' lines: the population tables show names\n"
    "                          (sodnf-sim --maps writes scenario_name.csv)\n"
    "  --train-vectors T.csv   with --seen and --vectors: the vectors the field learnt from\n"
    "                          (their labels the classes), for the novelty baselines on the\n"
    "                          same vectors: 1-NN and 5-NN cosine, class-mean cosine, and the\n"
    "                          class-conditional Gaussians' Mahalanobis distance\n"
    "  --seen SEEN.csv         the labels the field learnt from ('label,x' lines, x any\n"
    "                          lines): how well novelty (and place_distance) tell the other\n"
    "                          labels' presentations from these (AUROC)\n"
    "  --format text|csv|json\n"
    "A table without labels (an unlabelled recording) is grouped by the field's own\n"
    "places: the daemon's online places, or in an older table the k-free readout's.\n";

/* "kmeans,som,gwr,okmeans" (any order, any subset) as bits; -1 for a word
 * not among them */
static int baselines_parse(const char *v)
{
    static const char *names[] = {"kmeans", "som", "gwr", "okmeans"};
    int bits = 0;
    while (*v) {
        size_t n = strcspn(v, ",");
        int hit = -1;
        for (int i = 0; i < 4; i++)
            if (strlen(names[i]) == n && !strncmp(v, names[i], n))
                hit = i;
        if (hit < 0)
            return -1;
        bits |= 1 << hit;
        v += n;
        if (*v == ',')
            v++;
    }
    return bits;
}

/* field groups as a clustering: each valid centre to the nearest group
 * (circular mean of its populations' centres); invalid ones a cluster of
 * their own */
static void field_clusters(const sodnf_centroids_t *c, const int *pop, const sodnf_group_result_t *r,
                           int *out, int *k_out)
{
    int G = r->ngroups, N = c->field_size[0];
    double gx[4096] = {0}, gy[4096] = {0}, gc[4096];
    for (int i = 0; i < r->npop && G > 0; i++) {
        int g = r->pops[i].group;
        if (g < 0 || g >= 4096 || !isfinite(r->pops[i].centre))
            continue;
        gx[g] += cos(2 * PI * r->pops[i].centre / N);
        gy[g] += sin(2 * PI * r->pops[i].centre / N);
    }
    for (int g = 0; g < G && g < 4096; g++)
        gc[g] = atan2(gy[g], gx[g]) * N / (2 * PI);
    (void)pop;
    for (int t = 0; t < c->n; t++) {
        if (!c->valid[t] || G == 0) {
            out[t] = G > 0 ? G : 0;
            continue;
        }
        int best = 0;
        double bd = INFINITY;
        for (int g = 0; g < G && g < 4096; g++) {
            double d = fabs(sodnf_centroid_ring_diff(gc[g], c->centre[t], N));
            if (d < bd) {
                bd = d;
                best = g;
            }
        }
        out[t] = best;
    }
    *k_out = G + 1;
}

static const char *json_num(double x, char *buf)
{
    if (isfinite(x))
        snprintf(buf, 32, "%.6f", x);
    else
        snprintf(buf, 32, "null");
    return buf;
}

/* One row per presentation: what it was (population), what the daemon
 * said (place, novelty) and which group its population ended in. */
static int write_assign(const char *path, const char *input, const sodnf_centroids_t *c, char **pops, const int *pop,
                        const sodnf_group_result_t *r)
{
    char err[SODNF_PATH_MAX + 256];
    sodnf_outfile_t of;
    const char *ins[] = {input};
    FILE *f = sodnf_outfile_open(&of, path, ins, 1, err, sizeof err);
    if (!f) {
        cli_eprintf("sodnf-group: %s\n", err);
        return -1;
    }
    fprintf(f, "demo_index,utime,label,valid,centre,place,novelty,place_distance,population,group\n");
    for (int t = 0; t < c->n; t++) {
        fprintf(f, "%" PRId64 ",%" PRId64 ",", c->demo_index[t], c->utime[t]);
        sodnf_csv_put_string(f, c->label[t]);
        fprintf(f, ",%d,%.6f,%d,", c->valid[t], c->centre[t], c->place[t]);
        if (isfinite(c->novelty[t]))
            fprintf(f, "%.6f", c->novelty[t]);
        fputc(',', f);
        if (isfinite(c->place_distance[t]))
            fprintf(f, "%.6f", c->place_distance[t]);
        fputc(',', f);
        if (pop[t] >= 0) {
            sodnf_csv_put_string(f, pops[pop[t]]);
            if (r->pops[pop[t]].group >= 0)
                fprintf(f, ",%d", r->pops[pop[t]].group + 1);
            else
                fputc(',', f);
        } else
            fputc(',', f);
        fputc('\n', f);
    }
    if (ferror(f)) {
        sodnf_outfile_abort(&of);
        cli_eprintf("sodnf-group: writing %s failed\n", path);
        return -1;
    }
    if (sodnf_outfile_commit(&of, err, sizeof err) < 0) {
        cli_eprintf("sodnf-group: %s\n", err);
        return -1;
    }
    return 0;
}

/* An unlabelled table: its places (the populations), their groups. */
static void report_places(const opts_t *o, const char *file, const sodnf_centroids_t *c, int by, char **pops,
                          int npop, const sodnf_group_result_t *r)
{
    const char *what = by == SODNF_POP_ONLINE ? "the daemon's online places"
                                              : "the places of the k-free readout (an older table: no place column)";
    int nov = 0, said = 0, novel = 0;
    double nsum = 0;
    for (int t = 0; t < c->n; t++) {
        if (isfinite(c->novelty[t])) {
            nov++;
            nsum += c->novelty[t];
        }
        if (c->novel[t] >= 0) {
            said++;
            novel += c->novel[t];
        }
    }
    if (o->format == 1) {
        cli_printf("file,place,presentations,valid,median,iqr,qdist,centre,stable,group\n");
        for (int i = 0; i < npop; i++) {
            const sodnf_group_pop_t *g = &r->pops[i];
            sodnf_csv_put_string(stdout, file);
            cli_printf(",");
            sodnf_csv_put_string(stdout, pops[i]);
            cli_printf(",%d,%d,%.3f,%.3f,%.3f,%.3f,%.3f,", g->inputs, g->count, g->median, g->iqr, g->qdist,
                   g->centre, g->stable_frac);
            if (g->group >= 0)
                cli_printf("%d", g->group + 1);
            cli_printf("\n");
        }
        return;
    }
    if (o->format == 2) {
        char b1[32], b2[32], b3[32];
        cli_printf("{\"file\": ");
        sodnf_json_put_string(stdout, file);
        cli_printf(", \"labels\": false, \"populations\": \"%s\", \"presentations\": %d, \"success\": %.6f, "
               "\"groups\": %d, \"places\": [",
               by == SODNF_POP_ONLINE ? "online_places" : "readout_places", c->n, r->success, r->ngroups);
        for (int i = 0; i < npop; i++) {
            const sodnf_group_pop_t *g = &r->pops[i];
            cli_printf("%s{\"place\": ", i ? ", " : "");
            sodnf_json_put_string(stdout, pops[i]);
            cli_printf(", \"presentations\": %d, \"valid\": %d, \"median\": %s, \"iqr\": %s, \"stable\": %s, \"group\": ",
                   g->inputs, g->count, json_num(g->median, b1), json_num(g->iqr, b2), json_num(g->stable_frac, b3));
            if (g->group >= 0)
                cli_printf("%d}", g->group + 1);
            else
                cli_printf("null}");
        }
        cli_printf("]}\n");
        return;
    }
    cli_printf("trial %s: %d presentations, %d valid (success %.3f), no labels: populations are %s (%d)\n", file, c->n,
           (int)lround(r->success * c->n), r->success, what, npop);
    if (nov && said)
        cli_printf("  novelty: mean %.3f over %d presentations; %d said to be new (novel)\n", nsum / nov, nov, novel);
    else if (nov)
        cli_printf("  novelty: mean %.3f over %d presentations\n", nsum / nov, nov);
    cli_printf("  %-16s %6s %6s %8s %7s %7s %7s %7s\n", "place", "inputs", "valid", "median", "IQR", "centre", "stable",
           "group");
    for (int i = 0; i < npop; i++) {
        const sodnf_group_pop_t *g = &r->pops[i];
        char grp[16];
        snprintf(grp, sizeof grp, g->ignored ? "ignored" : "%d", g->group + 1);
        cli_printf("  %-16s %6d %6d %8.1f %7.1f %7.1f %7.2f %7s\n", pops[i], g->inputs, g->count, g->median, g->iqr,
               g->centre, g->stable_frac, grp);
    }
    int kept = 0;
    for (int i = 0; i < npop; i++)
        kept += !r->pops[i].ignored;
    /* a group per place joins nothing: said so, not listed as news */
    if (r->ngroups > 1 && r->ngroups == kept) {
        cli_printf("  the field's own groups: one per place (%d): the grouping step joins none of them here\n\n",
                   r->ngroups);
        return;
    }
    cli_printf("  the field's own groups (%d):", r->ngroups);
    for (int gi = 0; gi < r->ngroups; gi++) {
        cli_printf(" {");
        int first = 1;
        for (int i = 0; i < npop; i++)
            if (r->pops[i].group == gi) {
                cli_printf(first ? "%s" : ", %s", pops[i]);
                first = 0;
            }
        cli_printf("}");
    }
    cli_printf("\n\n");
}

static void say(void *user, const char *msg)
{
    (void)user;
    cli_eprintf("sodnf-group: %s\n", msg);
}

/* One trial's scores against one criterion, as a table of readouts. */
/* What the numbers above mean: the references (chance, k-means on the
 * same vectors, the supervised ceiling, where they ran) and one plain
 * line on the field's best readout against them. Within 0.02 ARI of
 * k-means counts as "as good as" (one trial: no spread to judge by). */
static void print_verdict(const sodnf_group_scores_t *sc)
{
    static const struct {
        int m;
        const char *what, *is;
    } readouts[] = {{SODNF_SCORE_RING, "the ring cut into k arcs", "is"},
                    {SODNF_SCORE_PLACES, "the field's places", "are"},
                    {SODNF_SCORE_ONLINE, "the daemon's online places", "are"},
                    {SODNF_SCORE_GROUPS, "the field's own groups", "are"}};
    int best = -1;
    for (int i = 0; i < (int)(sizeof readouts / sizeof readouts[0]); i++) {
        int m = readouts[i].m;
        if (sc->have[m] && isfinite(sc->v[m][SODNF_SCORE_ARI]) &&
            (best < 0 || sc->v[m][SODNF_SCORE_ARI] > sc->v[readouts[best].m][SODNF_SCORE_ARI]))
            best = i;
    }
    if (best < 0)
        return;
    double f = sc->v[readouts[best].m][SODNF_SCORE_ARI];
    int km = sc->have[SODNF_SCORE_KMEANS] && isfinite(sc->v[SODNF_SCORE_KMEANS][SODNF_SCORE_ARI]);
    double k = km ? sc->v[SODNF_SCORE_KMEANS][SODNF_SCORE_ARI] : NAN;
    cli_printf("    reference (ARI): chance 0.000");
    if (km)
        cli_printf(", k-means on the same vectors %.3f", k);
    if (sc->have_nn)
        cli_printf(", the supervised ceiling %.3f", sc->nn_ari);
    cli_printf("\n    verdict: %s (ARI %.3f) %s ", readouts[best].what, f, readouts[best].is);
    if (f < 0.05)
        cli_printf("no better than chance");
    else if (!km)
        cli_printf("above chance (--vectors and --baseline kmeans give the reference to judge it by)");
    else if (f > k + 0.02)
        cli_printf("better than k-means on the same vectors, by %.3f", f - k);
    else if (f >= k - 0.02)
        cli_printf("as good as k-means on the same vectors (within 0.02)");
    else
        cli_printf("below k-means on the same vectors, by %.3f", k - f);
    if (sc->have_nn && sc->nn_ari > 0.05 && f >= 0.05)
        cli_printf("; %.0f %% of the way from chance to the supervised ceiling", 100 * f / sc->nn_ari);
    cli_printf("\n");
}

static void print_trial_scores(const criterion_t *cr, int nval, long from, long to, const row_t *w)
{
    const sodnf_group_scores_t *sc = &w->sc;
    cli_printf("  criterion %s (%d values): groups agree on %.0f%% of population pairs%s\n", cr->name, nval,
               100 * w->agreement, w->exact ? " (exact)" : "");
    cli_printf("    scores over presentations %ld..%ld:     ARI    NMI  purity\n", from, to - 1);
    for (size_t i = 0; i < sizeof text_rows / sizeof text_rows[0]; i++) {
        int m = text_rows[i].m;
        if (!sc->have[m])
            continue;
        char label[96];
        snprintf(label, sizeof label, text_rows[i].label, text_rows[i].count_first ? sc->count[m] : nval, nval);
        cli_printf("%s%6.3f %6.3f %6.3f\n", label, sc->v[m][SODNF_SCORE_ARI], sc->v[m][SODNF_SCORE_NMI],
                   sc->v[m][SODNF_SCORE_PURITY]);
    }
    if (sc->have_nn)
        cli_printf("      supervised 1-NN, leave one subject out: ARI %.3f, accuracy %.3f\n", sc->nn_ari,
                   sc->nn_accuracy);
    print_verdict(sc);
    if (sc->have_auroc)
        cli_printf("    novelty of labels not in --seen: AUROC %.3f (place_distance: %.3f)\n", sc->auroc_novelty,
                   sc->auroc_distance);
    if (sc->have_auroc && !isnan(sc->auroc_score))
        cli_printf("      the calibrated novelty_score: AUROC %.3f\n", sc->auroc_score);
    if (sc->have_flag)
        cli_printf("      flagged novel: %.1f %% of the seen labels' presentations (false alarms), %.1f %% of the "
                   "others' (hits)\n", 100 * sc->novel_fa, 100 * sc->novel_hit);
    if (sc->have_base) {
        cli_printf("      baselines on the same vectors (--train-vectors), AUROC:");
        for (int k = 0; k < SODNF_NOVB_METHODS; k++)
            cli_printf(" %s %.3f", sodnf_novb_name(k), sc->auroc_base[k]);
        cli_printf("\n");
    }
}

/* A trial's centroid table (its online places made again with
 * --recompute_places) and, where a baseline or the ceiling needs them, its
 * vectors, checked to be the same presentations. 0, or -1 said (nothing
 * left to free). */
static int load_trial(const opts_t *o, const char *file, const char *vec_path, sodnf_centroids_t *cp,
                      sodnf_vectors_t *vp)
{
    char err[1024];
    sodnf_centroids_t c;
    memset(vp, 0, sizeof *vp);
    if (sodnf_centroids_read(file, &c, err, sizeof err) < 0) {
        cli_eprintf("sodnf-group: %s\n", err);
        return -1;
    }
    if (c.n == 0) {
        cli_eprintf("sodnf-group: %s: no centroids\n", file);
        sodnf_centroids_free(&c);
        return -1;
    }
    if (o->from >= c.n || (o->to >= 0 && o->to <= (o->from > 0 ? o->from : 0))) {
        cli_eprintf("sodnf-group: %s: presentations %ld..%ld: past its %d presentations, or empty\n", file,
                o->from > 0 ? o->from : 0, o->to >= 0 ? o->to - 1 : (long)c.n - 1, c.n);
        sodnf_centroids_free(&c);
        return -1;
    }
    if (o->recompute) {
        /* as the daemon does it: every presentation in order */
        sodnf_places_t *pl = sodnf_places_create(&o->pp, c.field_size[0], err, sizeof err);
        if (!pl) {
            cli_eprintf("sodnf-group: %s\n", err);
            sodnf_centroids_free(&c);
            return -1;
        }
        for (int t = 0; t < c.n; t++) {
            sodnf_places_out_t po;
            sodnf_places_update(pl, c.demo_index[t], c.valid[t], c.centre[t], c.region_length[t], &po);
            c.place[t] = po.place;
            c.place_distance[t] = po.distance; /* novelty needs the weights: as the daemon said */
        }
        c.old = 0;
        sodnf_places_destroy(pl);
    }
    sodnf_vectors_t v = {0};
    if (o->baseline || o->subjects.n || o->train.n) {
        if (sodnf_vectors_read(vec_path, &v, err, sizeof err) < 0) {
            cli_eprintf("sodnf-group: %s\n", err);
            sodnf_centroids_free(&c);
            return -1;
        }
        int bad = v.n != c.n;
        for (int i = 0; i < c.n && !bad; i++)
            bad = strcmp(v.label[i], c.label[i]) != 0;
        if (!bad && o->train.n && o->train.dim != v.dim) {
            cli_eprintf("sodnf-group: %s has vectors of %d values, --train-vectors %s of %d: not the same layout\n",
                        vec_path, v.dim, o->train_path, o->train.dim);
            bad = 2;
        }
        if (bad == 1)
            cli_eprintf("sodnf-group: %s has %d vectors, %s %d centroids, or their labels differ: "
                            "they are not the same presentations\n", vec_path, v.n, file, c.n);
        if (bad) {
            sodnf_centroids_free(&c);
            sodnf_vectors_free(&v);
            return -1;
        }
    }
    *cp = c;
    *vp = v;
    return 0;
}

/* The text report's table of populations, and the groups they formed. */
/* A population's name in the text tables: its --names name, else itself */
static const char *pop_name(const opts_t *o, const char *label)
{
    const char *n = o->names.n ? sodnf_labelmap_get(&o->names, label) : NULL;
    return n ? n : label;
}

static void print_populations(const opts_t *o, const char *file, const sodnf_centroids_t *cc, char **pops, int npop,
                              const sodnf_group_result_t *rr)
{
    cli_printf("trial %s: %d presentations, %d valid (success %.3f, needs %.2f: %s), %d populations\n",
           file, cc->n, (int)lround(rr->success * cc->n), rr->success, o->gp.success_rate,
           rr->success_ok ? "ok" : "FAILED", npop);
    int nw = 16; /* the name column as wide as its widest name */
    for (int i = 0; i < npop; i++)
        if ((int)strlen(pop_name(o, pops[i])) > nw)
            nw = (int)strlen(pop_name(o, pops[i]));
    cli_printf("  %-*s %6s %6s %8s %7s %7s %7s %7s %7s\n", nw, "population", "inputs", "valid", "median",
           "IQR", "qdist", "centre", "stable", "group");
    for (int i = 0; i < npop; i++) {
        sodnf_group_pop_t *g = &rr->pops[i];
        char grp[16];
        snprintf(grp, sizeof grp, g->ignored ? "ignored" : "%d", g->group + 1);
        cli_printf("  %-*s %6d %6d %8.1f %7.1f %7.1f %7.1f %7.2f %7s\n", nw, pop_name(o, pops[i]), g->inputs,
               g->count, g->median, g->iqr, g->qdist, g->centre, g->stable_frac, grp);
    }
    cli_printf("  groups (%d):", rr->ngroups);
    for (int gi = 0; gi < rr->ngroups; gi++) {
        cli_printf(" {");
        int first = 1;
        for (int i = 0; i < npop; i++)
            if (rr->pops[i].group == gi) {
                cli_printf(first ? "%s" : o->names.n ? ", %s" : " %s", pop_name(o, pops[i]));
                first = 0;
            }
        cli_printf("}");
    }
    int ign = 0;
    for (int i = 0; i < npop; i++)
        ign += rr->pops[i].ignored;
    cli_printf("%s%d ignored (needs at most %.0f%%: %s)\n", rr->ngroups ? "; " : " ", ign,
           100 * (1 - o->gp.th_disp), rr->disp_ok ? "ok" : "FAILED");
}

/* What a trial's analysis holds, released on every way out of it. */
static void trial_free(char **pops, int npop, int *pop, sodnf_centroids_t *c, sodnf_vectors_t *v)
{
    for (int i = 0; i < npop; i++)
        free(pops[i]);
    free(pops);
    free(pop);
    sodnf_centroids_free(c);
    sodnf_vectors_free(v);
}

static int analyse_trial(const opts_t *o, const char *file, const char *vec_path, row_t *rows,
                         int *nrows)
{
    sodnf_centroids_t c;
    sodnf_vectors_t v;
    if (load_trial(o, file, vec_path, &c, &v) < 0)
        return -1;
    char **pops = NULL;
    int by, *pop = NULL, npop = sodnf_centroids_populations(&c, o->places_width, o->places_floor, &pops, &pop, &by);
    if (npop <= 0) {
        cli_eprintf("sodnf-group: %s: %s\n", file,
                npop < 0 ? "out of memory"
                         : "no labels, and no valid centroid to find places in: nothing to group");
        sodnf_centroids_free(&c);
        sodnf_vectors_free(&v);
        free(pop);
        return -1;
    }
    if (o->only.n && by == SODNF_POP_LABELS) {
        int hit = 0;
        for (int i = 0; i < npop && !hit; i++)
            hit = sodnf_labelmap_get(&o->only, pops[i]) != NULL;
        if (!hit) {
            cli_eprintf("sodnf-group: %s: none of --only's labels is in the table: nothing to score\n", file);
            trial_free(pops, npop, pop, &c, &v);
            return -1;
        }
    }
    sodnf_group_result_t r;
    if (sodnf_group_alloc(&r, npop) < 0) {
        if (errno == SODNF_ECONFIG)
            cli_eprintf("sodnf-group: %s: %d populations (%s); the analysis compares every pair and takes at most "
                        "%d\n", file, npop, by == SODNF_POP_LABELS ? "labels" : "places", SODNF_GROUP_MAX_POPULATIONS);
        else
            cli_eprintf("sodnf-group: %s: out of memory\n", file);
        trial_free(pops, npop, pop, &c, &v);
        return -1;
    }
    sodnf_group_input_t in = {c.n, pop, c.valid, c.centre, npop, c.field_size[0]};
    sodnf_group_analyse(&o->gp, &in, &r, NULL, NULL);

    int *fc = NEW(int, (size_t)c.n), kf, failed_assign = 0;
    field_clusters(&c, pop, &r, fc, &kf);
    long from = o->from > 0 ? o->from : 0, to = o->to > 0 && o->to < c.n ? o->to : c.n;

    if (o->assign && write_assign(o->assign, file, &c, pops, pop, &r) < 0) {
        failed_assign = 1;
    }
    if (by != SODNF_POP_LABELS) {
        /* no labels: the field's own places and groups are the answer */
        report_places(o, file, &c, by, pops, npop, &r);
        goto done;
    }
    if (o->format == 0)
        print_populations(o, file, &c, pops, npop, &r);
    for (int ci = 0; ci < o->ncrit; ci++) {
        const criterion_t *cr = &o->crit[ci];
        char **vals = NULL;
        int nval = 0, *crit = NEW(int, (size_t)npop), bad = 0;
        for (int i = 0; i < npop; i++) {
            const char *val = cr->map.n ? sodnf_labelmap_get(&cr->map, pops[i]) : pops[i];
            if (o->only.n && !sodnf_labelmap_get(&o->only, pops[i])) {
                crit[i] = -1; /* not scored (--only): not one of the k */
                continue;
            }
            if (!val) {
                cli_eprintf("sodnf-group: criterion %s has no value for label '%s'\n", cr->name, pops[i]);
                bad = 1;
                break;
            }
            crit[i] = sodnf_csv_intern(&vals, &nval, val);
        }
        if (bad) {
            free(crit);
            sodnf_centroids_free(&c);
            sodnf_vectors_free(&v);
            sodnf_group_free(&r);
            free(fc);
            free(pop);
            return -1;
        }
        row_t *w = &rows[(*nrows)++];
        memset(w, 0, sizeof *w);
        w->file = file;
        w->crit = ci;
        w->n = c.n;
        w->npop = npop;
        w->ngroups = r.ngroups;
        w->success = r.success;
        w->success_ok = r.success_ok;
        w->disp_ok = r.disp_ok;
        for (int i = 0; i < npop; i++)
            w->kept += !r.pops[i].ignored;
        w->agreement = sodnf_group_agreement(&r, crit, &w->exact);
        sodnf_group_score_input_t si = {&c, v.n ? v.x : NULL, v.dim, (const char *const *)c.label, pop, crit, nval,
                                        fc, kf, from, to, o->places_width, o->places_floor, o->seed, o->baseline,
                                        o->gwr_activity, o->subjects.n ? &o->subjects : NULL,
                                        o->seen.n ? &o->seen : NULL, baseline_kmeans, vec_path, say, NULL,
                                        o->train.n ? o->train.x : NULL, o->train_cls, o->train.n, o->n_train_cls};
        sodnf_group_score(&si, &w->sc);
        w->sc.count[SODNF_SCORE_GROUPS] = r.ngroups;
        if (o->format == 0)
            print_trial_scores(cr, nval, from, to, w);
        for (int i = 0; i < nval; i++)
            free(vals[i]);
        free(vals);
        free(crit);
    }
    if (o->format == 0)
        cli_printf("\n");
done:
    free(fc);
    sodnf_group_free(&r);
    trial_free(pops, npop, pop, &c, &v);
    return failed_assign ? -1 : 0;
}

static int by_rank(const void *a, const void *b)
{
    const row_t *x = a, *y = b;
    if (x->exact != y->exact)
        return y->exact - x->exact;
    if (x->agreement != y->agreement)
        return y->agreement > x->agreement ? 1 : -1;
    double rx = x->sc.v[SODNF_SCORE_RING][SODNF_SCORE_ARI], ry = y->sc.v[SODNF_SCORE_RING][SODNF_SCORE_ARI];
    if (rx != ry)
        return ry > rx ? 1 : -1;
    return strcmp(x->file, y->file);
}

/* One method's block of cells, or the empty cells of one that did not run. */
static void csv_method(const col_t *col, const sodnf_group_scores_t *sc)
{
    int m = col->m, on = col->always || sc->have[m];
    if (col->csv_count)
        on ? cli_printf(",%d", sc->count[m]) : cli_printf(",");
    for (int k = 0; k < SODNF_SCORE_METRICS; k++)
        on ? cli_printf(",%.6f", sc->v[m][k]) : cli_printf(",");
}

static void print_csv(const opts_t *o, const row_t *rows, int n)
{
    cli_printf("file,criterion,presentations,success,success_ok,populations,kept,groups,agreement,exact");
    for (size_t i = 0; i < sizeof csv_cols / sizeof csv_cols[0]; i++) {
        const col_t *col = &csv_cols[i];
        if (col->kind == COL_NN)
            cli_printf(",ari_nn,accuracy_nn");
        else if (col->kind == COL_AUROC)
            cli_printf(",auroc_novelty,auroc_place_distance");
        else if (col->kind == COL_NOVELTY)
            csv_novelty_header();
        else {
            const char *name = sodnf_group_method_name(col->m);
            if (col->csv_count)
                cli_printf(",%s", col->csv_count);
            for (int k = 0; k < SODNF_SCORE_METRICS; k++)
                cli_printf(",%s_%s", sodnf_group_metric_name(k), name);
        }
    }
    cli_printf("\n");
    for (int r = 0; r < n; r++) {
        const row_t *w = &rows[r];
        const sodnf_group_scores_t *sc = &w->sc;
        sodnf_csv_put_string(stdout, w->file);
        putchar(',');
        sodnf_csv_put_string(stdout, o->crit[w->crit].name);
        cli_printf(",%d,%.6f,%d,%d,%d,%d,%.6f,%d", w->n, w->success, w->success_ok, w->npop, w->kept, w->ngroups,
                   w->agreement, w->exact);
        for (size_t i = 0; i < sizeof csv_cols / sizeof csv_cols[0]; i++) {
            const col_t *col = &csv_cols[i];
            if (col->kind == COL_NN)
                sc->have_nn ? cli_printf(",%.6f,%.6f", sc->nn_ari, sc->nn_accuracy) : cli_printf(",,");
            else if (col->kind == COL_AUROC)
                sc->have_auroc ? cli_printf(",%.6f,%.6f", sc->auroc_novelty, sc->auroc_distance) : cli_printf(",,");
            else if (col->kind == COL_NOVELTY)
                csv_novelty(sc);
            else
                csv_method(col, sc);
        }
        cli_printf("\n");
    }
}

static void print_json(const opts_t *o, const row_t *rows, int n)
{
    cli_printf("[\n");
    for (int r = 0; r < n; r++) {
        const row_t *w = &rows[r];
        const sodnf_group_scores_t *sc = &w->sc;
        char nb1[32], nb2[32];
        cli_printf("  {\"file\": ");
        sodnf_json_put_string(stdout, w->file);
        cli_printf(", \"criterion\": ");
        sodnf_json_put_string(stdout, o->crit[w->crit].name);
        cli_printf(", \"presentations\": %d, \"success\": %.6f, \"success_ok\": %s, \"populations\": %d, "
                   "\"kept\": %d, \"groups\": %d, \"agreement\": %.6f, \"exact\": %s",
                   w->n, w->success, w->success_ok ? "true" : "false", w->npop, w->kept, w->ngroups, w->agreement,
                   w->exact ? "true" : "false");
        for (size_t i = 0; i < sizeof json_order / sizeof json_order[0]; i++) {
            const col_t *col = &csv_cols[json_order[i]];
            if (col->kind == COL_NN) {
                if (sc->have_nn)
                    cli_printf(", \"nn_loso\": {\"ari\": %.6f, \"accuracy\": %.6f}", sc->nn_ari, sc->nn_accuracy);
            } else if (col->kind == COL_AUROC) {
                if (sc->have_auroc)
                    cli_printf(", \"novelty_auroc\": %s, \"place_distance_auroc\": %s", json_num(sc->auroc_novelty, nb1),
                               json_num(sc->auroc_distance, nb2));
            } else if (col->kind == COL_NOVELTY) {
                if (sc->have_auroc && !isnan(sc->auroc_score))
                    cli_printf(", \"novelty_score_auroc\": %s", json_num(sc->auroc_score, nb1));
                if (sc->have_flag)
                    cli_printf(", \"novel\": {\"false_alarms\": %s, \"hits\": %s}", json_num(sc->novel_fa, nb1),
                               json_num(sc->novel_hit, nb2));
                if (sc->have_base) {
                    cli_printf(", \"novelty_baselines_auroc\": {");
                    for (int k = 0; k < SODNF_NOVB_METHODS; k++)
                        cli_printf("%s\"%s\": %s", k ? ", " : "", sodnf_novb_name(k), json_num(sc->auroc_base[k], nb1));
                    cli_printf("}");
                }
            } else if (col->always || sc->have[col->m]) {
                cli_printf(", \"%s\": {", col->json);
                if (col->json_count)
                    cli_printf("\"%s\": %d, ", col->json_count, sc->count[col->m]);
                for (int k = 0; k < SODNF_SCORE_METRICS; k++)
                    cli_printf("%s\"%s\": %.6f", k ? ", " : "", sodnf_group_metric_name(k), sc->v[col->m][k]);
                cli_printf("}");
            }
        }
        cli_printf("}%s\n", r + 1 < n ? "," : "");
    }
    cli_printf("]\n");
}

/* Every readout over the trials of one criterion: the mean and the sd
 * (n - 1) of its ARI, over the trials in which it ran. */
static void print_spread(const row_t *sel, int m)
{
    static const char *const what[SODNF_SCORE_METHODS] = {
        "field's own groups", "ring cut into k arcs", "k-means (given k)", "field's places (k-free)",
        "SOM ring", "daemon's online places", "GWR", "online k-means"};
    double *x = NEW(double, (size_t)m);
    cli_printf("  ARI over the trials, mean +- sd (trials):\n");
    for (int k = 0; k < SODNF_SCORE_METHODS + 1; k++) {
        int n = 0;
        for (int i = 0; i < m; i++) {
            const sodnf_group_scores_t *sc = &sel[i].sc;
            int on = k < SODNF_SCORE_METHODS ? sc->have[k] : sc->have_nn;
            double v = k < SODNF_SCORE_METHODS ? sc->v[k][SODNF_SCORE_ARI] : sc->nn_ari;
            if (on && isfinite(v))
                x[n++] = v;
        }
        if (!n)
            continue;
        double mean = 0, ss = 0;
        for (int i = 0; i < n; i++)
            mean += x[i] / n;
        for (int i = 0; i < n; i++)
            ss += (x[i] - mean) * (x[i] - mean);
        cli_printf("    %-30s %6.3f +- %.3f (%d)\n", k < SODNF_SCORE_METHODS ? what[k] : "supervised 1-NN (ceiling)",
                   mean, n > 1 ? sqrt(ss / (n - 1)) : 0.0, n);
    }
    free(x);
}

static void print_rows(const opts_t *o, row_t *rows, int n)
{
    if (o->format == 1) {
        print_csv(o, rows, n);
        return;
    }
    if (o->format == 2) {
        print_json(o, rows, n);
        return;
    }
    for (int ci = 0; ci < o->ncrit; ci++) {
        row_t *sel = NEW(row_t, (size_t)n);
        int m = 0;
        double sum[4] = {0}, sumk = 0;
        int nk = 0;
        for (int i = 0; i < n; i++)
            if (rows[i].crit == ci)
                sel[m++] = rows[i];
        qsort(sel, (size_t)m, sizeof(row_t), by_rank);
        cli_printf("ranking by %s (%d trials):\n", o->crit[ci].name, m);
        cli_printf("  %4s %-36s %9s %5s %7s %6s %8s %8s %8s\n", "rank", "trial", "agreement", "exact",
               "success", "groups", "ARI_grp", "ARI_ring", "ARI_km");
        for (int i = 0; i < m && i < 20; i++) {
            row_t *w = &sel[i];
            char km[16] = "-";
            if (w->sc.have[SODNF_SCORE_KMEANS])
                snprintf(km, sizeof km, "%.3f", w->sc.v[SODNF_SCORE_KMEANS][SODNF_SCORE_ARI]);
            cli_printf("  %4d %-36.36s %8.0f%% %5s %7.3f %6d %8.3f %8.3f %8s\n", i + 1, w->file,
                   100 * w->agreement, w->exact ? "yes" : "no", w->success, w->ngroups,
                   w->sc.v[SODNF_SCORE_GROUPS][SODNF_SCORE_ARI], w->sc.v[SODNF_SCORE_RING][SODNF_SCORE_ARI], km);
        }
        for (int i = 0; i < m; i++) {
            sum[0] += sel[i].agreement;
            sum[1] += sel[i].success;
            sum[2] += sel[i].sc.v[SODNF_SCORE_GROUPS][SODNF_SCORE_ARI];
            sum[3] += sel[i].sc.v[SODNF_SCORE_RING][SODNF_SCORE_ARI];
            if (sel[i].sc.have[SODNF_SCORE_KMEANS]) {
                sumk += sel[i].sc.v[SODNF_SCORE_KMEANS][SODNF_SCORE_ARI];
                nk++;
            }
        }
        if (m > 1) {
            char km[16] = "-";
            if (nk)
                snprintf(km, sizeof km, "%.3f", sumk / nk);
            cli_printf("  %4s %-36s %8.0f%% %5s %7.3f %6s %8.3f %8.3f %8s\n", "", "mean", 100 * sum[0] / m,
                   "", sum[1] / m, "", sum[2] / m, sum[3] / m, km);
            print_spread(sel, m);
        }
        cli_printf("\n");
        free(sel);
    }
}

int main(int argc, char **argv)
{
    static opts_t o;
    sodnf_group_params_default(&o.gp);
    o.seed = 1;
    o.places_width = 0.2; /* chosen on MSR Action3D and UTKinect (docs/results.md) */
    o.places_floor = 0.05;
    sodnf_places_params_default(&o.pp);
    o.from = o.to = -1;
    size_t nk;
    const sodnf_config_key_t *gk = sodnf_group_params_keys(&nk);
    sodnf_config_group_t g = {gk, nk, &o.gp};
    const char *files[MAX_TRIALS];
    int nfiles = 0;
    char err[1024];
    cli_spec_t spec = {"sodnf-group", usage, "analysis parameters (thesis Table 4.3 names)", &g, 1,
                       NULL};
    cli_t cl;
    if (cli_begin(&cl, &spec, argc, argv) != 0)
        return cli_exit(&cl);
    while (cli_more(&cl)) {
        const char *v = NULL;
        uint64_t u;
        if (cli_opt(&cl, "criterion", &v)) {
            if (!v)
                continue;
            if (o.ncrit == MAX_CRIT) {
                cli_fail(&cl, "at most %d criteria", MAX_CRIT);
                continue;
            }
            criterion_t *c = &o.crit[o.ncrit++];
            const char *eq = strchr(v, '=');
            snprintf(c->name, sizeof c->name, "%.*s", eq ? (int)(eq - v) : (int)strlen(v), v);
            if (eq && cli_readable(&cl, "--criterion", eq + 1) == 0 &&
                sodnf_labelmap_read(eq + 1, &c->map, err, sizeof err) < 0)
                cli_fail(&cl, "--criterion %s: %s", c->name, err);
        } else if (cli_opt_u64(&cl, "from", &u)) {
            o.from = u < (uint64_t)1 << 40 ? (long)u : 1L << 40;
        } else if (cli_opt_u64(&cl, "to", &u)) {
            o.to = u < (uint64_t)1 << 40 ? (long)u : 1L << 40;
        } else if (cli_opt(&cl, "format", &v)) {
            o.format = !v ? 0 : !strcmp(v, "text") ? 0 : !strcmp(v, "csv") ? 1 : !strcmp(v, "json") ? 2 : -1;
            if (o.format < 0)
                cli_fail(&cl, "--format: '%s' is not text, csv or json", v);
        } else if (cli_opt(&cl, "baseline", &v)) {
            int b = v ? baselines_parse(v) : 0;
            if (b <= 0)
                cli_fail(&cl, "--baseline: '%s' is not a list of kmeans, som, gwr, okmeans", v ? v : "");
            else
                o.baseline |= b;
        } else if (cli_opt(&cl, "only", &v)) {
            sodnf_labelmap_free(&o.only);
            if (v && cli_readable(&cl, "--only", v) == 0 && sodnf_labelmap_read(v, &o.only, err, sizeof err) < 0)
                cli_fail(&cl, "--only %s: %s", v, err);
        } else if (cli_opt_double(&cl, "places_width", 0.01, 10, &o.places_width) ||
                   cli_opt_double(&cl, "places_floor", 0, 0.99, &o.places_floor) ||
                   cli_opt_double(&cl, "gwr_activity", 0.001, 0.999, &o.gwr_activity)) {
        } else if (cli_opt(&cl, "ceiling", &v)) {
            sodnf_labelmap_free(&o.subjects);
            if (v && cli_readable(&cl, "--subjects", v) == 0 && sodnf_labelmap_read(v, &o.subjects, err, sizeof err) < 0)
                cli_fail(&cl, "--ceiling %s: %s", v, err);
        } else if (cli_opt(&cl, "vectors", &v)) {
            if (v && o.nvectors < MAX_TRIALS)
                o.vectors[o.nvectors++] = v;
        } else if (cli_opt_u64(&cl, "seed", &u)) {
            o.seed = (unsigned long)u;
        } else if (cli_flag(&cl, "recompute_places", &o.recompute)) {
        } else if (cli_opt_u64(&cl, "places_window", &u)) {
            o.pp.window = u > 1 << 16 ? 1 << 17 : (int)u;
        } else if (cli_opt_u64(&cl, "places_min_support", &u)) {
            o.pp.min_support = u > 1 << 16 ? 1 << 17 : (int)u;
        } else if (cli_opt_u64(&cl, "places_capacity", &u)) {
            o.pp.capacity = u > 1 << 16 ? 1 << 17 : (int)u;
        } else if (cli_opt_double(&cl, "places_match", 0.05, 10, &o.pp.match) ||
                   cli_opt_double(&cl, "online_width", 0.01, 10, &o.pp.width) ||
                   cli_opt_double(&cl, "online_floor", 0, 0.99, &o.pp.floor)) {
        } else if (cli_opt(&cl, "assign", &v)) {
            o.assign = v;
        } else if (cli_opt(&cl, "names", &v)) {
            sodnf_labelmap_free(&o.names);
            if (v && cli_readable(&cl, "--names", v) == 0 && sodnf_labelmap_read(v, &o.names, err, sizeof err) < 0)
                cli_fail(&cl, "--names %s: %s", v, err);
        } else if (cli_opt(&cl, "train_vectors", &v)) {
            if (v && cli_readable(&cl, "--train-vectors", v) == 0)
                o.train_path = v;
        } else if (cli_opt(&cl, "seen", &v)) {
            sodnf_labelmap_free(&o.seen);
            if (v && cli_readable(&cl, "--seen", v) == 0 && sodnf_labelmap_read(v, &o.seen, err, sizeof err) < 0)
                cli_fail(&cl, "--seen %s: %s", v, err);
        } else if (cli_positional(&cl, &v)) {
            if (nfiles < MAX_TRIALS)
                files[nfiles++] = v;
        } else
            cli_param(&cl);
    }
    if (cli_end(&cl) != 0)
        return cli_exit(&cl);
    /* the arguments (a config file's among them) are used to the end: cli_free there */
    if (!nfiles) {
        cli_eprintf("sodnf-group: give TRIAL.csv (see --help)\n");
        return 2;
    }
    if (sodnf_group_params_validate(&o.gp, err, sizeof err) < 0) {
        cli_eprintf("sodnf-group: %s\n", err);
        return 2;
    }
    if (o.train_path) {
        char terr[1024];
        if (!o.seen.n || !o.nvectors) {
            cli_eprintf("sodnf-group: --train-vectors scores the novelty baselines: give --seen and --vectors too\n");
            return 2;
        }
        if (sodnf_vectors_read(o.train_path, &o.train, terr, sizeof terr) < 0) {
            cli_eprintf("sodnf-group: --train-vectors %s\n", terr);
            return 2;
        }
        o.train_cls = NEW(int, (size_t)o.train.n + 1);
        for (int i = 0; i < o.train.n; i++)
            if ((o.train_cls[i] = sodnf_csv_intern(&o.train_names, &o.n_train_cls, o.train.label[i])) < 0) {
                cli_eprintf("sodnf-group: out of memory\n");
                return 1;
            }
    }
    if ((o.baseline || o.subjects.n) && o.nvectors != 1 && o.nvectors != nfiles) {
        cli_eprintf("sodnf-group: --baseline needs --vectors once, or once per trial (%d)\n", nfiles);
        return 2;
    }
    if (o.recompute && sodnf_places_params_validate(&o.pp, err, sizeof err) < 0) {
        cli_eprintf("sodnf-group: %s\n", err);
        return 2;
    }
    if (o.assign && nfiles != 1) {
        cli_eprintf("sodnf-group: --assign writes one trial's presentations: give one TRIAL.csv (%d given)\n",
                nfiles);
        return 2;
    }
    if (o.assign) {
        /* the one file it writes must be none of those it reads, nor its
         * own standard output's */
        static sodnf_path_use_t use[2 * MAX_TRIALS + CLI_MAX_READ + 1];
        int nu = 0;
        for (int i = 0; i < nfiles; i++)
            use[nu++] = (sodnf_path_use_t){"the trial", files[i], 0};
        for (int i = 0; i < o.nvectors; i++)
            use[nu++] = (sodnf_path_use_t){"--vectors", o.vectors[i], 0};
        /* and every file an option named (--seen, --names, maps, ...) */
        nu = cli_inputs_add(&cl, use, nu, (int)(sizeof use / sizeof use[0]) - 1);
        use[nu++] = (sodnf_path_use_t){"--assign", o.assign, 1};
        char perr[2 * SODNF_PATH_MAX + 256];
        if (sodnf_paths_distinct(use, nu, perr, sizeof perr) < 0) {
            cli_eprintf("sodnf-group: %s\n", perr);
            return 2;
        }
    }
    if (o.ncrit == 0)
        snprintf(o.crit[o.ncrit++].name, sizeof o.crit[0].name, "label");
    if (o.format == 0) {
        cli_printf("# sodnf-group: p %g, k_eta %g, k_disp %g, Q_window %d, eval_window %d, "
               "th_eval_window %g, success_rate %g, th_disp %g, th_ignored %g, seed %lu\n\n",
               o.gp.p, o.gp.k_eta, o.gp.k_disp, o.gp.Q_window, o.gp.eval_window, o.gp.th_eval_window,
               o.gp.success_rate, o.gp.th_disp, o.gp.th_ignored, o.seed);
    }
    row_t *rows = NEW(row_t, (size_t)nfiles * (size_t)o.ncrit);
    int nrows = 0, failed = 0;
    for (int i = 0; i < nfiles; i++)
        if (analyse_trial(&o, files[i],
                          o.baseline || o.subjects.n || o.train.n ? o.vectors[o.nvectors == 1 ? 0 : i] : NULL, rows,
                          &nrows) < 0)
            failed++;
    if (nrows)
        print_rows(&o, rows, nrows);
    free(rows);
    for (int c = 0; c < o.ncrit; c++)
        sodnf_labelmap_free(&o.crit[c].map);
    sodnf_labelmap_free(&o.subjects);
    sodnf_labelmap_free(&o.seen);
    sodnf_labelmap_free(&o.names);
    sodnf_labelmap_free(&o.only);
    sodnf_vectors_free(&o.train);
    free(o.train_cls);
    sodnf_csv_free_names(o.train_names, o.n_train_cls);
    if (fflush(stdout) != 0 || ferror(stdout)) {
        cli_eprintf("sodnf-group: writing the results failed: %s\n", strerror(errno ? errno : EIO));
        return 1;
    }
    cli_free(&cl);
    return failed ? 1 : 0;
}
