#ifndef SODNF_CENTROID_H
#define SODNF_CENTROID_H

#ifdef __cplusplus
extern "C" {
#endif
/*
 * The active region of a ring field and its position (docs/model.md §6).
 *
 * Active means u > 0. Positions are in neurons, in [0, n), on a ring where
 * n - 1 and 0 are neighbours.
 */

typedef struct {
    int valid;             /* exactly one active interval, l_min long or more,
                            * and not the whole ring */
    int num_regions;       /* active intervals; the whole ring counts as 1 */
    int region_length;     /* active neurons in all intervals */
    int start;             /* first neuron of the longest interval, -1 if none */
    int length;            /* length of the longest interval */
    double centre;         /* midpoint of the longest interval, wrap-aware;
                            * -1 if nothing or everything is active */
    double weighted;       /* circular mean of positions weighted by u > 0;
                            * -1 if nothing is active or the weights cancel */
    double peak;           /* max u over the ring (also when nothing is active) */
    double fit;            /* set by sodnf_present: cosine of the input and what the
                            * final active region's weights, as they were before
                            * this presentation learnt from it, give back, a [u]+
                            * (1: the region held the input exactly); 0 if nothing
                            * is active */
} sodnf_peak_t;

/* Locate the active region(s) of u (length n >= 1). */
void sodnf_centroid_find(const double *u, int n, int l_min, sodnf_peak_t *out);

/* Shortest signed distance b - a on a ring of n neurons, in (-n/2, n/2]. */
double sodnf_centroid_ring_diff(double a, double b, double n);

#ifdef __cplusplus
}
#endif

#endif
