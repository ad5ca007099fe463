#ifndef SODNF_OFFLINE_SOM_H
#define SODNF_OFFLINE_SOM_H
/*
 * A 1-D self-organizing map on a ring: the baseline the dynamic field is
 * measured against (sodnf-group --baseline som). Kohonen's online rule on
 * unit-length inputs, the winner by the largest dot product (the field's
 * own matching), a Gaussian neighbourhood on the ring and a learning rate
 * both annealed geometrically over the presentations.
 */
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int units;                  /* ring size (the field's n_som) */
    double sigma_start, sigma_end; /* neighbourhood sd, units: start and end */
    double lr_start, lr_end;    /* learning rate: start and end */
    uint64_t seed;              /* the initial weights */
} sodnf_som_params_t;

/* sigma from units/4 down to units/100, learning rate 0.5 down to 0.02 */
void sodnf_som_params_default(sodnf_som_params_t *p, int units);

/* Presents the n rows of x (dim values each) once each in order, each
 * normalised to unit length (a zero row is skipped: winner -1), and
 * writes each row's winning unit at its presentation, before the update
 * (what the field's centroid is: the response as it happened). 0, or -1
 * with a message for bad sizes or no memory. */
int sodnf_som_ring(const sodnf_som_params_t *p, const float *x, int n, int dim, int *winner, char *err,
                   size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
