/*
 * A 1-D self-organising map on a ring, of the field's size: the SOM
 * baseline trained on the same presentations.
 */
#include "sodnf/offline/som.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sodnf/rng.h"

void sodnf_som_params_default(sodnf_som_params_t *p, int units)
{
    /* chosen on MSR Action3D and UTKinect together (docs/results.md): the
     * neighbourhood must end narrow, a few units, for the ring to hold
     * 16 places; units / 26 (the field's own width) was a third worse */
    p->units = units;
    p->sigma_start = units / 4.0;
    p->sigma_end = units / 100.0;
    p->lr_start = 0.5;
    p->lr_end = 0.02;
    p->seed = 1;
}

int sodnf_som_ring(const sodnf_som_params_t *p, const float *x, int n, int dim, int *winner, char *err,
                   size_t errlen)
{
    int u = p->units;
    if (u < 2 || dim < 1 || n < 0 || !(p->sigma_start > 0) || !(p->sigma_end > 0) || !(p->lr_start > 0) ||
        !(p->lr_end > 0) || p->lr_start > 1 || p->lr_end > 1) {
        snprintf(err, errlen, "som: units %d, dim %d, sigma %g..%g, lr %g..%g: not a ring SOM", u, dim,
                 p->sigma_start, p->sigma_end, p->lr_start, p->lr_end);
        return -1;
    }
    double *w = malloc(sizeof(double) * (size_t)u * (size_t)dim), *q = malloc(sizeof(double) * (size_t)dim);
    if (!w || !q) {
        free(w);
        free(q);
        snprintf(err, errlen, "som: out of memory (%d units x %d)", u, dim);
        return -1;
    }
    /* random unit weights, as the field's uniform initialisation */
    sodnf_rng_t r;
    sodnf_rng_seed(&r, p->seed);
    for (int j = 0; j < u; j++) {
        double s = 0, *wj = w + (size_t)j * dim;
        for (int i = 0; i < dim; i++) {
            wj[i] = sodnf_rng_uniform(&r);
            s += wj[i] * wj[i];
        }
        for (int i = 0; i < dim; i++)
            wj[i] /= sqrt(s);
    }
    for (int t = 0; t < n; t++) {
        const float *xt = x + (size_t)t * dim;
        double s = 0;
        for (int i = 0; i < dim; i++) {
            q[i] = xt[i];
            s += q[i] * q[i];
        }
        if (!(s > 0) || !isfinite(s)) {
            winner[t] = -1;
            continue;
        }
        for (int i = 0; i < dim; i++)
            q[i] /= sqrt(s);
        int best = 0;
        double bd = -INFINITY;
        for (int j = 0; j < u; j++) {
            const double *wj = w + (size_t)j * dim;
            double d = 0;
            for (int i = 0; i < dim; i++)
                d += wj[i] * q[i];
            if (d > bd) {
                bd = d;
                best = j;
            }
        }
        winner[t] = best;
        double f = n > 1 ? (double)t / (n - 1) : 1;
        double sg = p->sigma_start * pow(p->sigma_end / p->sigma_start, f);
        double lr = p->lr_start * pow(p->lr_end / p->lr_start, f);
        int reach = (int)ceil(3 * sg);
        if (reach > u / 2)
            reach = u / 2;
        for (int o = -reach; o <= reach; o++) {
            if (u % 2 == 0 && o == reach && reach == u / 2)
                continue; /* the opposite unit once, not twice */
            int j = ((best + o) % u + u) % u;
            double h = lr * exp(-0.5 * o * o / (sg * sg)), *wj = w + (size_t)j * dim, nn = 0;
            for (int i = 0; i < dim; i++) {
                wj[i] += h * (q[i] - wj[i]);
                nn += wj[i] * wj[i];
            }
            if (nn > 0) /* the weights stay on the sphere the inputs are on */
                for (int i = 0; i < dim; i++)
                    wj[i] /= sqrt(nn);
        }
    }
    free(w);
    free(q);
    return 0;
}
