/*
 * A trial scored against a criterion (include/sodnf/offline/group.h): the
 * field's readouts (its own groups, the ring cut into k arcs, the k-free
 * places, the daemon's online places) and the baselines on the very
 * vectors it was given (k-means, a SOM ring, GWR, online k-means), the
 * supervised 1-NN ceiling and the novelty AUROC, into one table.
 */
#include "sodnf/offline/group.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sodnf/offline/csv.h"
#include "sodnf/offline/novelty_baselines.h"
#include "sodnf/offline/online.h"
#include "sodnf/offline/scores.h"
#include "sodnf/offline/som.h"

static const char *const method_names[SODNF_SCORE_METHODS] = {"groups", "ring", "kmeans", "places",
                                                               "som",    "online", "gwr", "okmeans"};
static const char *const metric_names[SODNF_SCORE_METRICS] = {"ari", "nmi", "purity"};

const char *sodnf_group_method_name(int m) { return m >= 0 && m < SODNF_SCORE_METHODS ? method_names[m] : NULL; }
const char *sodnf_group_metric_name(int k) { return k >= 0 && k < SODNF_SCORE_METRICS ? metric_names[k] : NULL; }

static void note(const sodnf_group_score_input_t *in, const char *fmt, const char *a, const char *b)
{
    if (!in->note)
        return;
    char msg[512];
    snprintf(msg, sizeof msg, fmt, a, b);
    in->note(in->user, msg);
}

/* ARI, NMI, purity of clustering clu (kc clusters) against truth (kt) over
 * the presentations with use set; NaN for none */
static void scores3(const int *clu, const int *truth, const int *use, int n, int kc, int kt, double *out)
{
    int *a = malloc(sizeof(int) * (size_t)(n ? n : 1)), *b = malloc(sizeof(int) * (size_t)(n ? n : 1)), m = 0;
    for (int i = 0; a && b && i < n; i++)
        if (use[i]) {
            a[m] = clu[i];
            b[m] = truth[i];
            m++;
        }
    out[SODNF_SCORE_ARI] = m ? sodnf_scores_ari(a, b, m, kc, kt) : NAN;
    out[SODNF_SCORE_NMI] = m ? sodnf_scores_nmi(a, b, m, kc, kt) : NAN;
    out[SODNF_SCORE_PURITY] = m ? sodnf_scores_purity(a, b, m, kc, kt) : NAN;
    free(a);
    free(b);
}

/* what every readout shares: which presentations count, their truth, the
 * valid centres among them */
typedef struct {
    int n, nval, nv;
    int *truth, *use;
    double *vc;
} scored_t;

/* the k-free readout: the modes of the centroids' density on the ring,
 * the kernel a fraction of the field's median peak width */
static void score_places(const sodnf_group_score_input_t *in, const scored_t *S, sodnf_group_scores_t *out)
{
    const sodnf_centroids_t *c = in->c;
    int *rl = malloc(sizeof(int) * (size_t)(S->nv ? S->nv : 1)), nr = 0;
    int *pa = malloc(sizeof(int) * (size_t)(S->nv ? S->nv : 1)), *pl = malloc(sizeof(int) * (size_t)c->n);
    double *modes = malloc(sizeof(double) * 4096);
    if (rl && pa && pl && modes) {
        for (int t = 0; t < c->n; t++)
            if (S->use[t] && c->valid[t])
                rl[nr++] = c->region_length[t];
        for (int i = 1; i < nr; i++) /* insertion sort: a median of a few hundred */
            for (int j = i; j > 0 && rl[j - 1] > rl[j]; j--) {
                int tmp = rl[j];
                rl[j] = rl[j - 1];
                rl[j - 1] = tmp;
            }
        double h = nr ? rl[nr / 2] * in->places_width : 1;
        int kp = sodnf_scores_ring_modes(S->vc, S->nv, c->field_size[0], h, in->places_floor, pa, modes, 4096);
        for (int t = 0, j = 0; t < c->n; t++)
            pl[t] = S->use[t] && c->valid[t] ? pa[j++] : (kp > 0 ? kp : 0);
        out->count[SODNF_SCORE_PLACES] = kp > 0 ? kp : 0;
        scores3(pl, S->truth, S->use, c->n, out->count[SODNF_SCORE_PLACES] + 1, S->nval, out->v[SODNF_SCORE_PLACES]);
    } else
        scores3(NULL, NULL, S->use, 0, 1, 1, out->v[SODNF_SCORE_PLACES]);
    out->have[SODNF_SCORE_PLACES] = 1;
    free(rl);
    free(pa);
    free(pl);
    free(modes);
}

/* the daemon's own places, as it gave them online: -1 and invalid ones
 * are one cluster of their own; and novelty's AUROC for the unseen labels */
/* The novelty baselines on the scored vectors against the training
 * vectors, as AUROC with the labels outside `seen` positive (unseen: the
 * scored rows' flags, in order) */
static void score_baselines(const sodnf_group_score_input_t *in, const scored_t *S, const int *unseen,
                            sodnf_group_scores_t *out)
{
    const sodnf_centroids_t *c = in->c;
    int m = 0;
    for (int t = 0; t < c->n; t++)
        m += S->use[t] != 0;
    float *x = malloc(sizeof(float) * ((size_t)m + 1) * (size_t)in->dim);
    double *sc[SODNF_NOVB_METHODS] = {0};
    int ok = x != NULL;
    for (int k = 0; k < SODNF_NOVB_METHODS; k++)
        ok &= (sc[k] = malloc(sizeof(double) * ((size_t)m + 1))) != NULL;
    char err[256] = "out of memory";
    if (ok) {
        int q = 0;
        for (int t = 0; t < c->n; t++)
            if (S->use[t])
                memcpy(x + (size_t)q++ * in->dim, in->x + (size_t)t * in->dim, sizeof(float) * (size_t)in->dim);
        ok = sodnf_novelty_baselines(in->train_x, in->train_cls, in->n_train, in->n_train_class, x, m, in->dim,
                                     sc, err, sizeof err) == 0;
    }
    if (ok) {
        for (int k = 0; k < SODNF_NOVB_METHODS; k++)
            out->auroc_base[k] = sodnf_scores_auroc(sc[k], unseen, m);
        out->have_base = 1;
    } else
        note(in, "the novelty baselines on %s: %s", in->source ? in->source : "the vectors", err);
    free(x);
    for (int k = 0; k < SODNF_NOVB_METHODS; k++)
        free(sc[k]);
}

static void score_online(const sodnf_group_score_input_t *in, const scored_t *S, sodnf_group_scores_t *out)
{
    const sodnf_centroids_t *c = in->c;
    int maxid = -1;
    for (int t = 0; t < c->n; t++)
        if (c->place[t] > maxid)
            maxid = c->place[t];
    int *idx = malloc(sizeof(int) * ((size_t)maxid + 2)), *ol = malloc(sizeof(int) * (size_t)c->n), k = 0;
    if (idx && ol) {
        for (int i = 0; i <= maxid; i++)
            idx[i] = -1;
        for (int t = 0; t < c->n; t++)
            if (S->use[t] && c->place[t] >= 0 && idx[c->place[t]] < 0)
                idx[c->place[t]] = k++;
        for (int t = 0; t < c->n; t++)
            ol[t] = S->use[t] && c->place[t] >= 0 ? idx[c->place[t]] : k;
        out->count[SODNF_SCORE_ONLINE] = k;
        out->have[SODNF_SCORE_ONLINE] = 1;
        scores3(ol, S->truth, S->use, c->n, k + 1, S->nval, out->v[SODNF_SCORE_ONLINE]);
    }
    free(idx);
    free(ol);
    if (!in->seen || !in->seen->n)
        return;
    double *sn = malloc(sizeof(double) * (size_t)c->n), *sf = malloc(sizeof(double) * (size_t)c->n);
    int *unseen = malloc(sizeof(int) * (size_t)c->n), m = 0;
    if (sn && sf && unseen) {
        for (int t = 0; t < c->n; t++)
            if (S->use[t]) {
                sn[m] = c->novelty[t];
                sf[m] = c->place_distance[t];
                unseen[m++] = sodnf_labelmap_get(in->seen, c->label[t]) == NULL;
            }
        out->auroc_novelty = sodnf_scores_auroc(sn, unseen, m);
        out->auroc_distance = sodnf_scores_auroc(sf, unseen, m);
        out->have_auroc = 1;
        /* the calibrated score and its flag, where the table has them */
        m = 0;
        int nf[2] = {0, 0}, flagged[2] = {0, 0};
        for (int t = 0; t < c->n; t++)
            if (S->use[t]) {
                int u = sodnf_labelmap_get(in->seen, c->label[t]) == NULL;
                sn[m] = c->unscored ? NAN : c->novelty_score[t];
                /* a young field's read has no score but is novel: above every score */
                if (!c->unscored && isnan(sn[m]) && c->novel[t] == 1)
                    sn[m] = INFINITY;
                unseen[m++] = u;
                if (!c->unscored && c->novel[t] >= 0) {
                    nf[u]++;
                    flagged[u] += c->novel[t];
                }
            }
        out->auroc_score = c->unscored ? NAN : sodnf_scores_auroc(sn, unseen, m);
        out->have_flag = nf[0] > 0 && nf[1] > 0;
        out->novel_fa = nf[0] ? (double)flagged[0] / nf[0] : NAN;
        out->novel_hit = nf[1] ? (double)flagged[1] / nf[1] : NAN;
        if (in->train_x && in->x)
            score_baselines(in, S, unseen, out);
    }
    free(sn);
    free(sf);
    free(unseen);
}

/* the SOM sees every presentation in order, as the field did, and is
 * judged on its winners over the same range */
static void score_som(const sodnf_group_score_input_t *in, const scored_t *S, sodnf_group_scores_t *out)
{
    const sodnf_centroids_t *c = in->c;
    char err[256] = "out of memory";
    int *win = malloc(sizeof(int) * ((size_t)c->n + 1)), *sa = malloc(sizeof(int) * ((size_t)c->n + 1));
    double *sp = malloc(sizeof(double) * ((size_t)c->n + 1));
    int *sl = malloc(sizeof(int) * ((size_t)c->n + 1));
    sodnf_som_params_t sp_;
    sodnf_som_params_default(&sp_, c->field_size[0] > 1 ? c->field_size[0] : 2);
    sp_.seed = in->seed;
    int ns = 0;
    if (win && sa && sp && sl && sodnf_som_ring(&sp_, in->x, c->n, in->dim, win, err, sizeof err) == 0) {
        for (int t = 0; t < c->n; t++)
            if (S->use[t] && win[t] >= 0)
                sp[ns++] = win[t];
        if (ns >= S->nval && S->nval > 0 &&
            sodnf_scores_ring_kmeans(sp, ns, sp_.units, S->nval, 10, in->seed, sa) == 0) {
            for (int t = 0, j = 0; t < c->n; t++)
                sl[t] = S->use[t] && win[t] >= 0 ? sa[j++] : S->nval;
            scores3(sl, S->truth, S->use, c->n, S->nval + 1, S->nval, out->v[SODNF_SCORE_SOM]);
            out->have[SODNF_SCORE_SOM] = 1;
        }
    } else
        note(in, "the SOM baseline failed on %s: %s", in->source, err);
    free(win);
    free(sa);
    free(sp);
    free(sl);
}

/* GWR: the network learns from every vector in order; each scored
 * presentation is read as the node that won it then, and the nodes that
 * won scored presentations are put in k groups by their final weights */
static void score_gwr(const sodnf_group_score_input_t *in, const scored_t *S, sodnf_group_scores_t *out)
{
    const sodnf_centroids_t *c = in->c;
    char err[256] = "out of memory";
    sodnf_gwr_params_t gp;
    /* as many nodes as the field has neurons, within what its edge
     * table (nodes^2) can hold */
    int cap = c->field_size[0] < 2 ? 2 : c->field_size[0] > 4096 ? 4096 : c->field_size[0];
    sodnf_gwr_params_default(&gp, cap);
    if (in->gwr_activity > 0)
        gp.activity = in->gwr_activity;
    int *win = malloc(sizeof(int) * ((size_t)c->n + 1)), *lab = malloc(sizeof(int) * ((size_t)c->n + 1));
    int *ks = malloc(sizeof(int) * ((size_t)c->n + 1)), made = 0, m = 0;
    float *wt = malloc(sizeof(float) * (size_t)gp.max_nodes * (size_t)in->dim);
    float *xs = malloc(sizeof(float) * ((size_t)c->n * (size_t)in->dim + 1));
    if (!win || !lab || !ks || !wt || !xs || sodnf_gwr_run(&gp, in->x, c->n, in->dim, win, wt, &made, err, sizeof err) < 0) {
        note(in, "the GWR baseline failed on %s: %s", in->source, err);
        goto done;
    }
    for (int t = 0; t < c->n; t++)
        if (S->use[t] && win[t] >= 0)
            memcpy(xs + (size_t)m++ * in->dim, wt + (size_t)win[t] * in->dim, sizeof(float) * (size_t)in->dim);
    if (S->nval > 0 && m >= S->nval && in->kmeans && in->kmeans(xs, m, in->dim, S->nval, 10, in->seed, ks) == 0) {
        for (int t = 0, j = 0; t < c->n; t++)
            lab[t] = S->use[t] && win[t] >= 0 ? ks[j++] : S->nval;
        scores3(lab, S->truth, S->use, c->n, S->nval + 1, S->nval, out->v[SODNF_SCORE_GWR]);
        out->count[SODNF_SCORE_GWR] = made;
        out->have[SODNF_SCORE_GWR] = 1;
    }
done:
    free(win);
    free(lab);
    free(ks);
    free(wt);
    free(xs);
}

static void score_okmeans(const sodnf_group_score_input_t *in, const scored_t *S, sodnf_group_scores_t *out)
{
    const sodnf_centroids_t *c = in->c;
    char err[256] = "out of memory";
    int *win = malloc(sizeof(int) * ((size_t)c->n + 1)), *ol = malloc(sizeof(int) * ((size_t)c->n + 1));
    if (win && ol && S->nval > 0 && sodnf_okmeans_run(in->x, c->n, in->dim, S->nval, win, err, sizeof err) == 0) {
        for (int t = 0; t < c->n; t++)
            ol[t] = S->use[t] && win[t] >= 0 ? win[t] : S->nval;
        scores3(ol, S->truth, S->use, c->n, S->nval + 1, S->nval, out->v[SODNF_SCORE_OKMEANS]);
        out->have[SODNF_SCORE_OKMEANS] = 1;
    } else
        note(in, "online k-means failed on %s: %s", in->source, err);
    free(win);
    free(ol);
}

/* the ceiling: what a supervised nearest neighbour reaches on the same
 * vectors, never matching a subject with itself */
static void score_ceiling(const sodnf_group_score_input_t *in, const scored_t *S, sodnf_group_scores_t *out)
{
    const sodnf_centroids_t *c = in->c;
    int *pred = malloc(sizeof(int) * (size_t)c->n), *uu = malloc(sizeof(int) * (size_t)c->n);
    double *nrm = malloc(sizeof(double) * (size_t)c->n);
    long hit = 0, tot = 0;
    for (int t = 0; pred && uu && nrm && t < c->n; t++) {
        double q = 0;
        const float *xt = in->x + (size_t)t * in->dim;
        for (int i = 0; i < in->dim; i++)
            q += (double)xt[i] * xt[i];
        nrm[t] = sqrt(q);
        uu[t] = 0;
        pred[t] = S->nval;
    }
    for (int t = 0; pred && uu && nrm && t < c->n; t++) {
        const char *st = S->use[t] ? sodnf_labelmap_get(in->subjects, c->label[t]) : NULL;
        if (!st || !(nrm[t] > 0))
            continue;
        int best = -1;
        double bd = -2;
        for (int u2 = 0; u2 < c->n; u2++) {
            const char *su = S->use[u2] ? sodnf_labelmap_get(in->subjects, c->label[u2]) : NULL;
            if (!su || !strcmp(su, st) || !(nrm[u2] > 0))
                continue;
            double d = 0;
            const float *a = in->x + (size_t)t * in->dim, *b = in->x + (size_t)u2 * in->dim;
            for (int i = 0; i < in->dim; i++)
                d += (double)a[i] * b[i];
            d /= nrm[t] * nrm[u2];
            if (d > bd) {
                bd = d;
                best = u2;
            }
        }
        if (best < 0)
            continue;
        pred[t] = S->truth[best];
        uu[t] = 1;
        hit += pred[t] == S->truth[t];
        tot++;
    }
    if (tot) {
        double sc[SODNF_SCORE_METRICS];
        scores3(pred, S->truth, uu, c->n, S->nval + 1, S->nval, sc);
        out->nn_ari = sc[SODNF_SCORE_ARI];
        out->nn_accuracy = (double)hit / tot;
        out->have_nn = 1;
    } else
        note(in, "--ceiling: no scored vector has a subject in the map, or all are one subject's%s%s", "", "");
    free(pred);
    free(uu);
    free(nrm);
}

/* fitted on the scored range only: the vectors the field was judged on */
static void score_kmeans(const sodnf_group_score_input_t *in, const scored_t *S, sodnf_group_scores_t *out)
{
    const sodnf_centroids_t *c = in->c;
    int *kl = calloc((size_t)c->n, sizeof(int)), *ks = calloc((size_t)c->n + 1, sizeof(int)), rn = 0;
    float *xs = malloc(sizeof(float) * ((size_t)c->n * (size_t)in->dim + 1));
    for (int t = 0; xs && t < c->n; t++)
        if (S->use[t])
            memcpy(xs + (size_t)rn++ * in->dim, in->x + (size_t)t * in->dim, sizeof(float) * (size_t)in->dim);
    if (kl && ks && xs && rn >= S->nval && in->kmeans && in->kmeans(xs, rn, in->dim, S->nval, 10, in->seed, ks) == 0) {
        for (int t = 0, j = 0; t < c->n; t++)
            kl[t] = S->use[t] ? ks[j++] : 0;
        out->have[SODNF_SCORE_KMEANS] = 1;
        scores3(kl, S->truth, S->use, c->n, S->nval, S->nval, out->v[SODNF_SCORE_KMEANS]);
    } else {
        char k[64];
        snprintf(k, sizeof k, "k %d, %d vectors", S->nval, rn);
        note(in, "k-means failed on %s (%s)", in->source, k);
    }
    free(kl);
    free(ks);
    free(xs);
}

static void score_all(const sodnf_group_score_input_t *in, scored_t *Sp, int *ring, int *ra, sodnf_group_scores_t *out)
{
    const sodnf_centroids_t *c = in->c;
    scored_t S = *Sp; /* (the scratch of the caller) */
    /* demonstration-level scores over [from, to) */
    for (int t = 0; t < c->n; t++) {
        S.use[t] = in->pop[t] >= 0 && in->crit[in->pop[t]] >= 0 && t >= in->from && t < in->to;
        S.truth[t] = S.use[t] ? in->crit[in->pop[t]] : 0;
        if (S.use[t] && c->valid[t])
            S.vc[S.nv++] = c->centre[t];
    }
    if (S.nv >= in->nval && in->nval > 0)
        sodnf_scores_ring_kmeans(S.vc, S.nv, c->field_size[0], in->nval, 10, in->seed, ra);
    else
        for (int i = 0; i < S.nv; i++)
            ra[i] = 0;
    for (int t = 0, j = 0; t < c->n; t++)
        ring[t] = S.use[t] && c->valid[t] ? ra[j++] : in->nval;
    scores3(in->groups, S.truth, S.use, c->n, in->ngroups, in->nval, out->v[SODNF_SCORE_GROUPS]);
    scores3(ring, S.truth, S.use, c->n, in->nval + 1, in->nval, out->v[SODNF_SCORE_RING]);
    out->have[SODNF_SCORE_GROUPS] = out->have[SODNF_SCORE_RING] = 1;
    score_places(in, &S, out);
    if (!c->old)
        score_online(in, &S, out);
    if (in->x && (in->baseline & SODNF_BASELINE_SOM))
        score_som(in, &S, out);
    if (in->x && (in->baseline & SODNF_BASELINE_GWR))
        score_gwr(in, &S, out);
    if (in->x && (in->baseline & SODNF_BASELINE_OKMEANS))
        score_okmeans(in, &S, out);
    if (in->x && in->subjects && in->subjects->n)
        score_ceiling(in, &S, out);
    if (in->x && (in->baseline & SODNF_BASELINE_KMEANS))
        score_kmeans(in, &S, out);
}

void sodnf_group_score(const sodnf_group_score_input_t *in, sodnf_group_scores_t *out)
{
    memset(out, 0, sizeof *out);
    const sodnf_centroids_t *c = in->c;
    scored_t S = {c->n, in->nval, 0, NULL, NULL, NULL};
    S.truth = calloc((size_t)c->n + 1, sizeof(int));
    S.use = calloc((size_t)c->n + 1, sizeof(int));
    S.vc = calloc((size_t)c->n + 1, sizeof(double));
    int *ring = calloc((size_t)c->n + 1, sizeof(int)), *ra = calloc((size_t)c->n + 1, sizeof(int));
    if (!S.truth || !S.use || !S.vc || !ring || !ra) {
        note(in, "out of memory%s%s", "", "");
        for (int m = 0; m < SODNF_SCORE_METHODS; m++)
            for (int k = 0; k < SODNF_SCORE_METRICS; k++)
                out->v[m][k] = NAN;
    } else
        score_all(in, &S, ring, ra, out);
    free(S.truth);
    free(S.use);
    free(S.vc);
    free(ring);
    free(ra);
}
