#ifndef SODNF_PLACES_H
#define SODNF_PLACES_H
/*
 * The field's places, kept online (docs/model.md §6a): which movement type
 * a presentation was, and whether it is new.
 *
 * A place is a mode of the circular density of the recent valid centroids
 * (the last `window` of them; a Gaussian kernel of sd `width` x the peak
 * width, the peak width being the median active-region length over the
 * same window), supported by at least `min_support` of them. After every
 * valid centroid the modes are found again and matched to the places of
 * the previous table, so that ids are stable:
 *   - a mode within `match` peak widths of a place continues it (the place
 *     with most presentations first, then the nearest): the place drifts
 *     with its mode and keeps its id;
 *   - a mode that no place continues is a new place (a new id, never
 *     reused); when a place continued this time by another mode was within
 *     reach of it too, the new place is reported as split from that one;
 *   - a place that no mode continues but lies within reach of a mode that
 *     continues another place is merged into that place (its count added);
 *   - any other place that no mode continues stays in the table, dormant:
 *     not seen lately, still known (a movement that comes back after a
 *     while finds its old id);
 *   - the table has fixed room (`capacity`): a new place in a full table
 *     takes the room of the dormant place seen longest ago (forgotten); with
 *     no dormant place it is not made (counted as `full`).
 * Every change is an event (new, merge, split, forget) of the update that
 * made it; nothing is renumbered silently.
 *
 * Distance of a centroid: its ring distance to the nearest place of the
 * table before it (active or dormant), in peak widths. NaN when the
 * centroid is invalid or there is no place yet.
 *
 * Everything is allocated by create; update, classify and the accessors
 * allocate nothing. Units: positions and widths in neurons on a ring of
 * field_size; presentation indices as the pipeline counts them.
 */
#include <stddef.h>
#include <stdint.h>

#include "sodnf/config.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_PLACES_CAPACITY_MAX 256

typedef struct {
    int window;        /* valid centroids looked back on */
    double width;      /* kernel sd, x the peak width */
    double floor;      /* modes under floor x the highest are noise */
    int min_support;   /* window centroids nearest a mode for it to be a place */
    double match;      /* reach: a mode within match peak widths continues a place */
    int capacity;      /* places kept at most (<= SODNF_PLACES_CAPACITY_MAX) */
} sodnf_places_params_t;

typedef struct {
    int32_t id;      /* stable, from 0, never reused */
    double centre;   /* neurons, [0, field_size) */
    double width;    /* sd of its window centroids round the centre, neurons (0: none now) */
    int64_t count;   /* presentations given this place */
    int64_t last;    /* index of the last of them, -1 before the first */
    int active;      /* a mode of the current window; 0: dormant */
} sodnf_place_t;

enum {
    SODNF_PLACE_NEW = 1,    /* place: the new id; other: -1 */
    SODNF_PLACE_MERGE = 2,  /* place: the id that went; other: the id it joined */
    SODNF_PLACE_SPLIT = 3,  /* place: the new id; other: the id it split from */
    SODNF_PLACE_FORGET = 4, /* place: the dormant id dropped for room; other: -1 */
    SODNF_PLACE_EVENT_KINDS = 5
};

typedef struct {
    int kind;
    int32_t place, other;
} sodnf_place_event_t;

/* What one centroid gave. */
typedef struct {
    int32_t place;   /* id, -1: none (invalid centroid, or not part of a place yet) */
    double distance; /* peak widths to the nearest place before it; NaN: undefined */
    int changed;     /* the table changed (any place's centre, count or state) */
} sodnf_places_out_t;

typedef struct sodnf_places sodnf_places_t;

void sodnf_places_params_default(sodnf_places_params_t *p);
const sodnf_config_key_t *sodnf_places_params_keys(size_t *n);
int sodnf_places_params_validate(const sodnf_places_params_t *p, char *err, size_t errlen);

/* NULL with the reason in err (bad parameters, field_size < 2, no memory). */
sodnf_places_t *sodnf_places_create(const sodnf_places_params_t *p, int field_size, char *err, size_t errlen);
void sodnf_places_destroy(sodnf_places_t *pl);

/* Learn from one presentation's centroid (index: its presentation index;
 * region_length: its active neurons). An invalid centroid changes nothing
 * (out->place -1, distance NaN). */
void sodnf_places_update(sodnf_places_t *pl, int64_t index, int valid, double centre, int region_length,
                         sodnf_places_out_t *out);
/* Read without learning: place = the nearest place within one peak width
 * (else -1), distance as in update; nothing changes. */
void sodnf_places_classify(const sodnf_places_t *pl, int valid, double centre, sodnf_places_out_t *out);

/* The table (valid until the next update or state_set), in id order. */
int sodnf_places_count(const sodnf_places_t *pl);
const sodnf_place_t *sodnf_places_table(const sodnf_places_t *pl);
/* The events of the last update. */
int sodnf_places_events(const sodnf_places_t *pl, const sodnf_place_event_t **events);
/* Events of each kind since create (restored with the state); kind 0:
 * new places refused by a full table (or, ids never being reused, by
 * the last id having been given: INT32_MAX - 1). */
uint64_t sodnf_places_total(const sodnf_places_t *pl, int kind);
/* The median active-region length over the window, neurons (0: empty). */
double sodnf_places_peak_width(const sodnf_places_t *pl);
int sodnf_places_field_size(const sodnf_places_t *pl);
const sodnf_places_params_t *sodnf_places_params(const sodnf_places_t *pl);

/* The state as bytes (native order) for checkpoints: the window, the
 * table, the next id and the totals. state_size is fixed by the params.
 * state_set checks everything (sizes, ids, positions in range, finite
 * values) before it changes anything: 0, or -1 with the reason in err.
 * A state saved with a larger window keeps its newest entries. */
size_t sodnf_places_state_size(const sodnf_places_t *pl);
size_t sodnf_places_state_size_max(const sodnf_places_t *pl); /* a full window and table */
void sodnf_places_state_get(const sodnf_places_t *pl, unsigned char *out);
int sodnf_places_state_set(sodnf_places_t *pl, const unsigned char *in, size_t len, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
