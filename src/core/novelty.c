/*
 * The field's novelty on a common scale (docs/model.md §6b): a read's
 * robust z against the field's recent reads, and the novel flag.
 */
#include "sodnf/novelty.h"
#include "select.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sodnf_novelty {
    sodnf_novelty_params_t p;
    double *ring;    /* the reference: the last p.window reads */
    int n, head;     /* reads kept, next slot */
    double *scratch; /* the median's working copy (p.window) */
};

#define K(key, field, type, lo, hi, unit, doc) \
    {key, type, offsetof(sodnf_novelty_params_t, field), lo, hi, unit, doc, NULL}
static const sodnf_config_key_t keys[] = {
    K("novelty_window", window, SODNF_CONFIG_INT, 2, SODNF_NOVELTY_WINDOW_MAX, "presentations",
      "recent reads the novelty score is measured against"),
    K("novelty_min_reads", min_reads, SODNF_CONFIG_INT, 2, SODNF_NOVELTY_WINDOW_MAX, "presentations",
      "reads before a score is given (before: young, everything novel)"),
    K("novelty_threshold", threshold, SODNF_CONFIG_DOUBLE, -100, 100, "spreads",
      "novel: a score above this"),
    K("novelty_mad_floor", mad_floor, SODNF_CONFIG_DOUBLE, 1e-6, 1, "",
      "least spread of the reference (raw novelty units)"),
    K("novelty_restart", restart, SODNF_CONFIG_DOUBLE, 0, 1, "",
      "share of their use a novel presentation's neurons lose (0: off; needs use_anneal)"),
};
#undef K

const sodnf_config_key_t *sodnf_novelty_params_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}

void sodnf_novelty_params_default(sodnf_novelty_params_t *p)
{
    /* chosen on MSR Action3D and UTKinect (docs/results.md, make eval-novelty) */
    p->window = 200;
    p->min_reads = 20;
    p->threshold = 2.0;
    p->mad_floor = 0.001;
    p->restart = 0;
}

int sodnf_novelty_params_validate(const sodnf_novelty_params_t *p, char *err, size_t errlen)
{
    if (sodnf_config_check_ranges(keys, sizeof keys / sizeof keys[0], p, err, errlen) < 0)
        return -1;
    if (p->min_reads > p->window) {
        snprintf(err, errlen, "novelty_min_reads %d is more than novelty_window %d", p->min_reads, p->window);
        return -1;
    }
    return 0;
}

sodnf_novelty_t *sodnf_novelty_create(const sodnf_novelty_params_t *p, char *err, size_t errlen)
{
    if (sodnf_novelty_params_validate(p, err, errlen) < 0)
        return NULL;
    sodnf_novelty_t *nv = calloc(1, sizeof *nv);
    if (!nv || !(nv->ring = calloc((size_t)p->window, sizeof(double))) ||
        !(nv->scratch = calloc((size_t)p->window, sizeof(double)))) {
        snprintf(err, errlen, "out of memory (novelty_window %d)", p->window);
        sodnf_novelty_destroy(nv);
        return NULL;
    }
    nv->p = *p;
    return nv;
}

void sodnf_novelty_destroy(sodnf_novelty_t *nv)
{
    if (!nv)
        return;
    free(nv->ring);
    free(nv->scratch);
    free(nv);
}

/* The median of a[0..n-1] (n >= 1; a reordered): the middle one, or the
 * mean of the two middle ones. */
static double median(double *a, int n)
{
    double hi = sodnf_select_kth(a, n, n / 2);
    if (n % 2)
        return hi;
    double lo = a[0];
    for (int i = 1; i < n / 2; i++) /* the largest of the lower half */
        if (a[i] > lo)
            lo = a[i];
    return (lo + hi) / 2;
}

double sodnf_novelty_score(sodnf_novelty_t *nv, double novelty, int *novel)
{
    if (!isfinite(novelty)) {
        *novel = 0;
        return NAN;
    }
    if (nv->n < nv->p.min_reads) {
        *novel = 1;
        return NAN;
    }
    memcpy(nv->scratch, nv->ring, sizeof(double) * (size_t)nv->n);
    double med = median(nv->scratch, nv->n);
    for (int i = 0; i < nv->n; i++)
        nv->scratch[i] = fabs(nv->ring[i] - med);
    double spread = 1.4826 * median(nv->scratch, nv->n);
    if (spread < nv->p.mad_floor)
        spread = nv->p.mad_floor;
    double z = (novelty - med) / spread;
    *novel = z > nv->p.threshold;
    return z;
}

void sodnf_novelty_add(sodnf_novelty_t *nv, double novelty)
{
    if (!isfinite(novelty))
        return;
    nv->ring[nv->head] = novelty;
    nv->head = (nv->head + 1) % nv->p.window;
    if (nv->n < nv->p.window)
        nv->n++;
}

int sodnf_novelty_reads(const sodnf_novelty_t *nv) { return nv->n; }

size_t sodnf_novelty_state_size(const sodnf_novelty_t *nv) { return 8 + sizeof(double) * (size_t)nv->n; }
size_t sodnf_novelty_state_size_max(const sodnf_novelty_t *nv) { return 8 + sizeof(double) * (size_t)nv->p.window; }

void sodnf_novelty_state_get(const sodnf_novelty_t *nv, unsigned char *out)
{
    uint64_t n = (uint64_t)nv->n;
    memcpy(out, &n, 8);
    /* oldest first: the ring from the slot after the newest */
    int start = (nv->head - nv->n + nv->p.window) % nv->p.window;
    for (int i = 0; i < nv->n; i++)
        memcpy(out + 8 + sizeof(double) * (size_t)i, &nv->ring[(start + i) % nv->p.window], sizeof(double));
}

int sodnf_novelty_state_check(const sodnf_novelty_t *nv, const unsigned char *in, size_t len, char *err,
                              size_t errlen)
{
    (void)nv; /* any window takes any saved reference: the newest reads */
    uint64_t n;
    if (len < 8) {
        snprintf(err, errlen, "novelty reference: %zu bytes, too short", len);
        return -1;
    }
    memcpy(&n, in, 8);
    if (n > SODNF_NOVELTY_WINDOW_MAX || len != 8 + sizeof(double) * n) {
        snprintf(err, errlen, "novelty reference: %llu reads in %zu bytes", (unsigned long long)n, len);
        return -1;
    }
    for (uint64_t i = 0; i < n; i++) {
        double x;
        memcpy(&x, in + 8 + sizeof(double) * i, sizeof x);
        if (!(x >= 0 && x <= 2)) {
            snprintf(err, errlen, "novelty reference: read %llu is %g (not in 0..2)", (unsigned long long)i, x);
            return -1;
        }
    }
    return 0;
}

int sodnf_novelty_state_set(sodnf_novelty_t *nv, const unsigned char *in, size_t len, char *err, size_t errlen)
{
    if (sodnf_novelty_state_check(nv, in, len, err, errlen) < 0)
        return -1;
    uint64_t n;
    memcpy(&n, in, 8);
    /* the newest reads that fit this window */
    uint64_t skip = n > (uint64_t)nv->p.window ? n - (uint64_t)nv->p.window : 0;
    nv->n = 0;
    nv->head = 0;
    for (uint64_t i = skip; i < n; i++) {
        double x;
        memcpy(&x, in + 8 + sizeof(double) * i, sizeof x);
        sodnf_novelty_add(nv, x);
    }
    return 0;
}

void sodnf_novelty_say(char *buf, size_t len, int novel, double score, double raw, double place_distance)
{
    char where[64];
    if (isnan(place_distance))
        snprintf(where, sizeof where, "no place known yet");
    else
        snprintf(where, sizeof where, "%.2f peak widths from a known place", place_distance);
    if (isnan(raw))
        snprintf(buf, len, "novelty -, %s", where);
    else if (isnan(score))
        snprintf(buf, len, "new: a young field, too few reads to score (raw %.3f), %s", raw, where);
    else /* no "-0.0" */
        snprintf(buf, len, "%s: novelty score %.1f (raw %.3f), %s", novel ? "NEW" : "known",
                 fabs(score) < 0.05 ? 0.0 : score, raw, where);
}
