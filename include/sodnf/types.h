#ifndef SODNF_TYPES_H
#define SODNF_TYPES_H
/*
 * Movement types (docs/model.md §6d): the field's places joined by what
 * the field learnt at them, so that one movement the ring holds in two
 * places is read as one type.
 *
 * A place's movement is the weight column at its centre (unit length).
 * Every place of the table, active or dormant, starts as a group of its
 * own; a group's movement is the sum of its places' columns, each times
 * the presentations the place was given (at least 1). The two groups
 * whose movements have the highest cosine join, then the next, while that
 * cosine is at least `join` (average linkage: a group joins what is like
 * the whole of it, never a chain of neighbours). A type is named by its
 * oldest place: the smallest id of its group, a place id the table holds.
 *
 * Nothing is kept between updates: the types are a function of the
 * table and the weights at the time, so a checkpoint needs nothing new and
 * a resumed run reads the same types. Ties go to the pair earliest in the
 * table's (id) order, so every replay joins the same way.
 *
 * Everything is allocated by create; update and of allocate nothing.
 * Cost of an update: O(k^2 n_obs + k^3) for k places (k <= capacity).
 */
#include <stddef.h>
#include <stdint.h>

#include "sodnf/places.h"
#include "sodnf/sol.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sodnf_types sodnf_types_t;

/* Room for `capacity` places (<= SODNF_PLACES_CAPACITY_MAX) of n_obs
 * weights. NULL with the reason in err (bad sizes, no memory). */
sodnf_types_t *sodnf_types_create(int capacity, int n_obs, char *err, size_t errlen);
void sodnf_types_destroy(sodnf_types_t *t);

/* Join the places of pl by the columns of sol (n_obs as at create) at
 * cosine `join`; join <= 0 or no sol: every place its own type. Places
 * beyond the capacity are their own types. */
void sodnf_types_update(sodnf_types_t *t, const sodnf_places_t *pl, const sodnf_sol_t *sol, double join);
/* The type of a place id of the last update: its group's smallest id;
 * -1 for -1; an id the last update did not see is its own type. */
int32_t sodnf_types_of(const sodnf_types_t *t, int32_t place);
/* Types of the last update (groups of its places). */
int sodnf_types_count(const sodnf_types_t *t);

#ifdef __cplusplus
}
#endif

#endif
