#ifndef SODNF_NOVELTY_H
#define SODNF_NOVELTY_H
/*
 * How new a presentation is, on a scale that means the same whatever the
 * data (docs/model.md §6b).
 *
 * The field's raw novelty (1 - the readout fit, sodnf/pipeline.h) has a
 * typical level that depends on the data: how many angles, how noisy the
 * tracker, how alike the movements. The reference here is the field's own
 * recent reads: the raw novelty of the last `window` presentations it
 * learnt from, each read before it learnt. A read's score is its robust z
 * against them,
 *     score = (novelty - median) / max(1.4826 MAD, mad_floor),
 * (MAD the median absolute deviation, 1.4826 MAD the sd of a normal
 * distribution with that MAD), so a score of 3 is "three spreads above
 * the field's typical fit" on every data set, and a few new movements in
 * the window move neither the median nor the MAD much. `novel` is a score
 * above `threshold` (chosen on the selection sets for the false-alarm rate
 * docs/results.md states). With fewer than `min_reads` reads the field is
 * young: the score is NaN and everything is novel.
 *
 * The pipeline acts on the flag when `restart` is on: a novel presentation
 * turns back the use_anneal clock of the neurons its peak recruited
 * (sodnf_restart), so they learn the new type at the early rate, which
 * decays again as they are used: a schedule with no fixed end.
 *
 * Recognising (adapt 0) scores without adding: the reference is part of
 * the learnt state, saved in the checkpoint (state_*).
 *
 * Everything is allocated by create; score, add and the state calls
 * allocate nothing. Novelty values are 1 - a cosine: 0..2.
 */
#include <stddef.h>

#include "sodnf/config.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_NOVELTY_WINDOW_MAX 4096

typedef struct {
    int window;        /* reads kept for the reference (<= SODNF_NOVELTY_WINDOW_MAX) */
    int min_reads;     /* reads before a score is given (<= window) */
    double threshold;  /* novel: a score above it */
    double mad_floor;  /* the spread's floor, raw novelty units (a field that fits
                        * everything alike would make any difference look huge) */
    double restart;    /* learning that follows novelty: the share of their use
                        * the neurons of a novel presentation's peak lose (their
                        * use_anneal clock turned back; 0: off, 1: as new);
                        * needs use_anneal (sodnf_restart) */
} sodnf_novelty_params_t;

typedef struct sodnf_novelty sodnf_novelty_t;

void sodnf_novelty_params_default(sodnf_novelty_params_t *p);
const sodnf_config_key_t *sodnf_novelty_params_keys(size_t *n);
/* 0, or -1 with the key and its range in err (min_reads above window too). */
int sodnf_novelty_params_validate(const sodnf_novelty_params_t *p, char *err, size_t errlen);

/* p copied. NULL with the reason in err (bad params, out of memory). */
sodnf_novelty_t *sodnf_novelty_create(const sodnf_novelty_params_t *p, char *err, size_t errlen);
void sodnf_novelty_destroy(sodnf_novelty_t *nv);

/* The score of a raw novelty against the reference as it stands (NaN
 * while the field is young or for a non-finite novelty), and whether it
 * is novel (1: above the threshold, or young; 0 for a non-finite novelty). */
double sodnf_novelty_score(sodnf_novelty_t *nv, double novelty, int *novel);
/* A read learnt from joins the reference (the oldest leaves a full
 * window). Non-finite values are ignored. */
void sodnf_novelty_add(sodnf_novelty_t *nv, double novelty);
int sodnf_novelty_reads(const sodnf_novelty_t *nv); /* in the reference now */

/* The words every program says a presentation's novelty in (the
 * daemon's line, sodnf-log, sodnf-view), into buf (always terminated):
 *   "NEW: novelty score 4.2 (raw 0.706), 0.04 peak widths from a known place"
 *   "known: novelty score 0.3 (raw 0.120), ..."
 *   "new: a young field, too few reads to score (raw 0.950), no place known yet"
 * place_distance NaN: no place yet; raw NaN: nothing was read. */
void sodnf_novelty_say(char *buf, size_t len, int novel, double score, double raw, double place_distance);

/* The reference as bytes: u64 n, then n f64 reads, oldest first.
 * state_check checks every value (the length, n at most
 * SODNF_NOVELTY_WINDOW_MAX, reads finite in 0..2); state_set checks, then
 * takes the reference (a saved window longer than this one keeps its
 * newest reads). Both 0, or -1 with the reason in err, nothing changed. */
size_t sodnf_novelty_state_size(const sodnf_novelty_t *nv);
size_t sodnf_novelty_state_size_max(const sodnf_novelty_t *nv);
void sodnf_novelty_state_get(const sodnf_novelty_t *nv, unsigned char *out);
int sodnf_novelty_state_check(const sodnf_novelty_t *nv, const unsigned char *in, size_t len, char *err,
                              size_t errlen);
int sodnf_novelty_state_set(sodnf_novelty_t *nv, const unsigned char *in, size_t len, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
