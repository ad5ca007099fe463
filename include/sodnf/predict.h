#ifndef SODNF_PREDICT_H
#define SODNF_PREDICT_H
/*
 * The place of a movement read while it is under way (docs/model.md §6c).
 *
 * A partial read takes the open demonstration's frames so far, resampled
 * over M samples as a whole one would be (sodnf_vector_resample), and
 * compares it with what each place has learnt: the weight vector of the
 * neuron at the place's centre, of which only the first share s is
 * matched (sample m against the weights at m x s of the way, and the
 * prefix centred on the running mean's first share). The remaining
 * duration is unknown, so s is searched over a grid (0.2, 0.3, ... 1);
 * the place whose best share matches best (cosine) is the prediction,
 * the next best place the runner-up. Nothing is learnt: weights, vector
 * statistics and places are only read (adapt 0 semantics, whatever
 * adapt is), and nothing is allocated.
 */
#include <stdint.h>

#include "sodnf/places.h"
#include "sodnf/segment.h"
#include "sodnf/sol.h"
#include "sodnf/types.h"
#include "sodnf/vector.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_PREDICT_SHARES 9 /* the grid of shares searched: 0.2 .. 1.0 */
/* A read costs places x SODNF_PREDICT_SHARES x n_obs multiply-adds; past
 * this many (about 2 ms here: a large M, many places) it is not made but
 * skipped, so that no frame is ever late for it. The defaults cost about
 * 0.2 % of it. */
#define SODNF_PREDICT_WORK_MAX 2000000.0

typedef struct {
    int32_t place;          /* predicted type (a place id, sodnf/types.h; the
                             * place itself when types is NULL); -1: none */
    double confidence;      /* its match, the cosine: [-1, 1] */
    int32_t runner_up;      /* the best place of another type, -1: none */
    double runner_up_confidence;
    double share;           /* the share of the place's learnt movement the
                             * frames so far matched best: (0, 1] */
} sodnf_predict_out_t;

/* One partial read of d (the open demonstration's frames so far). scratch:
 * n_obs doubles, q: n_obs floats (the caller's, reused). Returns 1 with
 * out filled, 0 when nothing can be said (no place yet, a vector the
 * layout cannot hold, fewer than two frames: out->place -1), -1 when the
 * read would cost more than SODNF_PREDICT_WORK_MAX (skipped). types: the
 * ids published (the pipeline's, read at the last presentation); NULL:
 * every place its own. */
int sodnf_predict_read(const sodnf_vector_t *v, const sodnf_segment_demo_t *d, const sodnf_sol_t *sol,
                       const sodnf_places_t *places, const sodnf_types_t *types, double *scratch, float *q,
                       sodnf_predict_out_t *out);

#ifdef __cplusplus
}
#endif

#endif
