/*
 * Movement types: places joined by their learnt movements
 * (include/sodnf/types.h).
 */
#include "sodnf/types.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

struct sodnf_types {
    int cap, n_obs;
    int k;          /* places seen by the last update */
    int32_t *id;    /* their ids, in order (the table is kept in id order) */
    int32_t *type;  /* their types */
    int *group;     /* the group each belongs to: the index of its first place */
    double *sum;    /* cap x n_obs: each group's count-weighted column sum */
    double *norm;   /* |sum| per group */
    double *cos;    /* cap x cap: cosine between live groups */
    int ntypes;
};

void sodnf_types_destroy(sodnf_types_t *t)
{
    if (!t)
        return;
    free(t->id);
    free(t->type);
    free(t->group);
    free(t->sum);
    free(t->norm);
    free(t->cos);
    free(t);
}

sodnf_types_t *sodnf_types_create(int capacity, int n_obs, char *err, size_t errlen)
{
    if (capacity < 1 || capacity > SODNF_PLACES_CAPACITY_MAX || n_obs < 1) {
        snprintf(err, errlen, "types: capacity %d (1..%d) or n_obs %d", capacity, SODNF_PLACES_CAPACITY_MAX, n_obs);
        return NULL;
    }
    sodnf_types_t *t = calloc(1, sizeof *t);
    if (!t)
        goto fail;
    t->cap = capacity;
    t->n_obs = n_obs;
    size_t c = (size_t)capacity;
    t->id = malloc(c * sizeof *t->id);
    t->type = malloc(c * sizeof *t->type);
    t->group = malloc(c * sizeof *t->group);
    t->sum = malloc(c * (size_t)n_obs * sizeof *t->sum);
    t->norm = malloc(c * sizeof *t->norm);
    t->cos = malloc(c * c * sizeof *t->cos);
    if (!t->id || !t->type || !t->group || !t->sum || !t->norm || !t->cos)
        goto fail;
    return t;
fail:
    sodnf_types_destroy(t);
    snprintf(err, errlen, "types: out of memory");
    return NULL;
}

static double cosine(const sodnf_types_t *t, int a, int b)
{
    if (!(t->norm[a] > 0) || !(t->norm[b] > 0))
        return -INFINITY;
    const double *x = t->sum + (size_t)a * (size_t)t->n_obs, *y = t->sum + (size_t)b * (size_t)t->n_obs;
    double s = 0;
    for (int i = 0; i < t->n_obs; i++)
        s += x[i] * y[i];
    return s / (t->norm[a] * t->norm[b]);
}

static void set_norm(sodnf_types_t *t, int g)
{
    const double *x = t->sum + (size_t)g * (size_t)t->n_obs;
    double s = 0;
    for (int i = 0; i < t->n_obs; i++)
        s += x[i] * x[i];
    t->norm[g] = sqrt(s);
}

void sodnf_types_update(sodnf_types_t *t, const sodnf_places_t *pl, const sodnf_sol_t *sol, double join)
{
    int k = sodnf_places_count(pl);
    const sodnf_place_t *pt = sodnf_places_table(pl);
    if (k > t->cap)
        k = t->cap;
    t->k = k;
    for (int p = 0; p < k; p++) {
        t->id[p] = pt[p].id;
        t->group[p] = p;
    }
    int live = k;
    if (join > 0 && sol && sodnf_sol_n_obs(sol) == t->n_obs) {
        int n_som = sodnf_sol_n_som(sol);
        for (int p = 0; p < k; p++) {
            long c = lround(pt[p].centre) % n_som;
            const float *w = sodnf_sol_column(sol, (int)(c < 0 ? c + n_som : c));
            double m = pt[p].count > 1 ? (double)pt[p].count : 1;
            double *s = t->sum + (size_t)p * (size_t)t->n_obs;
            for (int i = 0; i < t->n_obs; i++)
                s[i] = m * (double)w[i];
            set_norm(t, p);
        }
        for (int a = 0; a < k; a++)
            for (int b = a + 1; b < k; b++)
                t->cos[(size_t)a * (size_t)t->cap + (size_t)b] = cosine(t, a, b);
        /* a group lives at the index of its first place (a < b below) */
        for (;;) {
            int ba = -1, bb = -1;
            double best = join;
            for (int a = 0; a < k; a++) {
                if (t->group[a] != a)
                    continue;
                for (int b = a + 1; b < k; b++) {
                    double c = t->group[b] == b ? t->cos[(size_t)a * (size_t)t->cap + (size_t)b] : -INFINITY;
                    if (c >= best && (ba < 0 || c > best)) {
                        best = c;
                        ba = a;
                        bb = b;
                    }
                }
            }
            if (ba < 0)
                break;
            double *x = t->sum + (size_t)ba * (size_t)t->n_obs;
            const double *y = t->sum + (size_t)bb * (size_t)t->n_obs;
            for (int i = 0; i < t->n_obs; i++)
                x[i] += y[i];
            set_norm(t, ba);
            for (int p = 0; p < k; p++)
                if (t->group[p] == bb)
                    t->group[p] = ba;
            live--;
            for (int g = 0; g < k; g++) {
                if (t->group[g] != g || g == ba)
                    continue;
                size_t lo = (size_t)(g < ba ? g : ba), hi = (size_t)(g < ba ? ba : g);
                t->cos[lo * (size_t)t->cap + hi] = cosine(t, ba, g);
            }
        }
    }
    /* a group lives at its first place, which holds its smallest id */
    for (int p = 0; p < k; p++)
        t->type[p] = t->id[t->group[p]];
    t->ntypes = live;
}

int32_t sodnf_types_of(const sodnf_types_t *t, int32_t place)
{
    if (place < 0)
        return -1;
    int lo = 0, hi = t->k; /* ids in order: the first not below place */
    while (lo < hi) {
        int mid = lo + (hi - lo) / 2;
        if (t->id[mid] < place)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < t->k && t->id[lo] == place ? t->type[lo] : place;
}

int sodnf_types_count(const sodnf_types_t *t) { return t->ntypes; }
