/*
 * The active region of a ring and its centroid (docs/model.md §6).
 */
#include "sodnf/centroid.h"

#include <math.h>

double sodnf_centroid_ring_diff(double a, double b, double n)
{
    double d = fmod(b - a, n);
    if (d <= -n / 2)
        d += n;
    else if (d > n / 2)
        d -= n;
    return d;
}

void sodnf_centroid_find(const double *u, int n, int l_min, sodnf_peak_t *out)
{
    out->valid = 0;
    out->num_regions = 0;
    out->region_length = 0;
    out->start = -1;
    out->length = 0;
    out->centre = -1;
    out->weighted = -1;
    out->peak = u[0];
    out->fit = 0;

    double sx = 0, sy = 0, w = 2 * 3.14159265358979323846 / n;
    int first_inactive = -1;
    for (int i = 0; i < n; i++) {
        if (u[i] > out->peak)
            out->peak = u[i];
        if (u[i] > 0) {
            out->region_length++;
            sx += u[i] * cos(w * i);
            sy += u[i] * sin(w * i);
        } else if (first_inactive < 0)
            first_inactive = i;
    }
    if (out->region_length == 0)
        return;
    if (sx != 0 || sy != 0) {
        double a = atan2(sy, sx) / w;
        out->weighted = a < 0 ? a + n : a;
        if (out->weighted >= n)
            out->weighted -= n;
    }
    if (first_inactive < 0) {
        /* whole ring active: one region with no edges, so no position */
        out->num_regions = 1;
        out->start = 0;
        out->length = n;
        return;
    }
    /* Walk once round the ring starting just after an inactive neuron, so
     * every interval (also one that wraps n-1 -> 0) is seen whole. */
    int run = 0, run_start = 0;
    for (int k = 1; k <= n; k++) {
        int i = (first_inactive + k) % n;
        if (u[i] > 0) {
            if (run == 0)
                run_start = i;
            run++;
        } else if (run > 0) {
            out->num_regions++;
            if (run > out->length) {
                out->length = run;
                out->start = run_start;
            }
            run = 0;
        }
    }
    out->centre = fmod(out->start + (out->length - 1) / 2.0, n);
    out->valid = out->num_regions == 1 && out->length >= l_min;
}
