/*
 * The field's places (docs/model.md §6a): modes of the recent centres,
 * kept with their ids as they drift, split, merge and are forgotten.
 */
#include "sodnf/places.h"
#include "sodnf/centroid.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

struct sodnf_places {
    sodnf_places_params_t p;
    int n;            /* field size */
    /* the window: a ring of the last p.window valid centroids */
    double *win_c;
    int32_t *win_rl;
    int *win_mode;    /* the mode each window centroid is nearest to, this update */
    int win_n, win_head; /* entries, next slot */
    int *rl_hist;     /* region lengths of the window, clamped to n: the median without sorting */
    double *dens;     /* n */
    int max_modes;
    double *mode_x, *mode_ss;
    int *mode_sup, *mode_place, *order;
    sodnf_place_t *places;
    double *prev;     /* each place's centre before this update */
    int *matched, *gone; /* per place, this update */
    int nplaces;
    int32_t next_id;
    sodnf_place_event_t *events;
    int nevents, max_events;
    uint64_t totals[SODNF_PLACE_EVENT_KINDS];
    double peak_width;
};

#define K(key, field, type, lo, hi, unit, doc) \
    {key, type, offsetof(sodnf_places_params_t, field), lo, hi, unit, doc, NULL}
static const sodnf_config_key_t keys[] = {
    K("places_window", window, SODNF_CONFIG_INT, 3, 1 << 16, "presentations",
      "valid centroids the online places are read from"),
    K("places_width", width, SODNF_CONFIG_DOUBLE, 0.01, 10, "peak widths",
      "kernel sd of the places' density"),
    K("places_floor", floor, SODNF_CONFIG_DOUBLE, 0, 0.99, "",
      "modes under this fraction of the highest are noise"),
    K("places_min_support", min_support, SODNF_CONFIG_INT, 1, 1 << 16, "centroids",
      "window centroids a mode needs to be a place"),
    K("places_match", match, SODNF_CONFIG_DOUBLE, 0.05, 10, "peak widths",
      "a mode this near a place continues it"),
    K("places_capacity", capacity, SODNF_CONFIG_INT, 1, SODNF_PLACES_CAPACITY_MAX, "places",
      "places kept; a full table forgets the dormant one seen longest ago"),
};
#undef K

const sodnf_config_key_t *sodnf_places_params_keys(size_t *n)
{
    *n = sizeof keys / sizeof keys[0];
    return keys;
}

void sodnf_places_params_default(sodnf_places_params_t *p)
{
    /* chosen on MSR Action3D and UTKinect (docs/results.md, make eval-places) */
    p->window = 400;
    p->width = 0.1;
    p->floor = 0.05;
    p->min_support = 3;
    p->match = 0.3;
    p->capacity = 64;
}

int sodnf_places_params_validate(const sodnf_places_params_t *p, char *err, size_t errlen)
{
    return sodnf_config_check_ranges(keys, sizeof keys / sizeof keys[0], p, err, errlen);
}

void sodnf_places_destroy(sodnf_places_t *pl)
{
    if (!pl)
        return;
    free(pl->win_c);
    free(pl->win_rl);
    free(pl->win_mode);
    free(pl->rl_hist);
    free(pl->dens);
    free(pl->mode_x);
    free(pl->mode_ss);
    free(pl->mode_sup);
    free(pl->mode_place);
    free(pl->order);
    free(pl->places);
    free(pl->prev);
    free(pl->matched);
    free(pl->gone);
    free(pl->events);
    free(pl);
}

sodnf_places_t *sodnf_places_create(const sodnf_places_params_t *p, int field_size, char *err, size_t errlen)
{
    if (sodnf_places_params_validate(p, err, errlen) < 0)
        return NULL;
    if (field_size < 2) {
        snprintf(err, errlen, "places: field size %d (at least 2)", field_size);
        return NULL;
    }
    sodnf_places_t *pl = calloc(1, sizeof *pl);
    if (!pl)
        goto oom;
    pl->p = *p;
    pl->n = field_size;
    size_t W = (size_t)p->window, C = (size_t)p->capacity;
    /* strict local maxima are never neighbours: at most half the ring */
    pl->max_modes = field_size / 2 + 1;
    /* a mode makes at most two events (forget, new), a place one (merge) */
    pl->max_events = 2 * pl->max_modes + (int)C;
    pl->win_c = malloc(sizeof(double) * W);
    pl->win_rl = malloc(sizeof(int32_t) * W);
    pl->win_mode = malloc(sizeof(int) * W);
    pl->rl_hist = calloc((size_t)field_size + 1, sizeof(int));
    pl->dens = malloc(sizeof(double) * (size_t)field_size);
    pl->mode_x = malloc(sizeof(double) * (size_t)pl->max_modes);
    pl->mode_ss = malloc(sizeof(double) * (size_t)pl->max_modes);
    pl->mode_sup = malloc(sizeof(int) * (size_t)pl->max_modes);
    pl->mode_place = malloc(sizeof(int) * (size_t)pl->max_modes);
    pl->order = malloc(sizeof(int) * (size_t)pl->max_modes);
    pl->places = calloc(C, sizeof(sodnf_place_t));
    pl->prev = malloc(sizeof(double) * C);
    pl->matched = malloc(sizeof(int) * C);
    pl->gone = malloc(sizeof(int) * C);
    pl->events = malloc(sizeof(sodnf_place_event_t) * (size_t)pl->max_events);
    if (!pl->win_c || !pl->win_rl || !pl->win_mode || !pl->rl_hist || !pl->dens || !pl->mode_x ||
        !pl->mode_ss || !pl->mode_sup || !pl->mode_place || !pl->order || !pl->places || !pl->prev ||
        !pl->matched || !pl->gone || !pl->events)
        goto oom;
    return pl;
oom:
    snprintf(err, errlen, "places: out of memory (window %d, field %d)", p->window, field_size);
    sodnf_places_destroy(pl);
    return NULL;
}

int sodnf_places_count(const sodnf_places_t *pl) { return pl->nplaces; }
const sodnf_place_t *sodnf_places_table(const sodnf_places_t *pl) { return pl->places; }
double sodnf_places_peak_width(const sodnf_places_t *pl) { return pl->peak_width; }
int sodnf_places_field_size(const sodnf_places_t *pl) { return pl->n; }
const sodnf_places_params_t *sodnf_places_params(const sodnf_places_t *pl) { return &pl->p; }
uint64_t sodnf_places_total(const sodnf_places_t *pl, int kind)
{
    return kind >= 0 && kind < SODNF_PLACE_EVENT_KINDS ? pl->totals[kind] : 0;
}
int sodnf_places_events(const sodnf_places_t *pl, const sodnf_place_event_t **events)
{
    *events = pl->events;
    return pl->nevents;
}

static double ring_dist(double a, double b, int n) { return fabs(sodnf_centroid_ring_diff(a, b, n)); }

/* The window's entry k, oldest first. */
static int slot(const sodnf_places_t *pl, int k)
{
    return (pl->win_head - pl->win_n + k + 2 * pl->p.window) % pl->p.window;
}

static int clamp_rl(const sodnf_places_t *pl, int32_t rl) { return rl < 0 ? 0 : rl > pl->n ? pl->n : rl; }

/* The element at rank win_n / 2 of the sorted lengths (as the offline
 * readout takes its median). */
static double median_rl(const sodnf_places_t *pl)
{
    if (pl->win_n == 0)
        return 0;
    int want = pl->win_n / 2, cum = 0;
    for (int r = 0; r <= pl->n; r++) {
        cum += pl->rl_hist[r];
        if (cum > want)
            return r;
    }
    return pl->n;
}

/* Add exp(-t^2 / (2 h^2)) for t = t0, t0 + 1, ... (count terms) to dens
 * from bin b on, stepping by dir, by the recurrence
 * g(t + 1) = g(t) exp(-(2t + 1) / (2 h^2)): three exp per centroid
 * instead of one per bin. */
static void sweep(double *dens, int n, int b, int dir, double t0, int count, double h)
{
    double a = 1 / (2 * h * h);
    double g = exp(-t0 * t0 * a), r = exp(-(2 * t0 + 1) * a), q = exp(-2 * a);
    for (int k = 0; k < count; k++) {
        dens[b] += g;
        g *= r;
        r *= q;
        b += dir;
        if (b == n)
            b = 0;
        else if (b < 0)
            b = n - 1;
    }
}

/* The density of the window, its modes, and each centroid's nearest. */
static int find_modes(sodnf_places_t *pl, double h)
{
    int n = pl->n;
    memset(pl->dens, 0, sizeof(double) * (size_t)n);
    int reach = (int)ceil(4 * h);
    /* a kernel wider than the ring reaches every bin once (no step, so no
     * false mode where two halves would meet) */
    int whole = 2 * reach + 1 >= n;
    for (int k = 0; k < pl->win_n; k++) {
        double x = pl->win_c[slot(pl, k)];
        int c = (int)floor(x);
        double f = x - c;
        if (whole) {
            /* bins c, c+1, ... up to half the ring, the rest downwards */
            int up = n / 2 + 1, down = n - up;
            sweep(pl->dens, n, c % n, 1, -f, up, h);
            sweep(pl->dens, n, ((c - 1) % n + n) % n, -1, 1 + f, down, h);
        } else {
            sweep(pl->dens, n, c % n, 1, -f, reach + 1, h);
            sweep(pl->dens, n, ((c - 1) % n + n) % n, -1, 1 + f, reach, h);
        }
    }
    double top = 0;
    for (int b = 0; b < n; b++)
        if (pl->dens[b] > top)
            top = pl->dens[b];
    int m = 0, best = 0;
    for (int b = 0; b < n && m < pl->max_modes; b++) {
        double l = pl->dens[(b + n - 1) % n], r = pl->dens[(b + 1) % n];
        if (pl->dens[b] > l && pl->dens[b] >= r && pl->dens[b] >= pl->p.floor * top)
            pl->mode_x[m++] = b;
        if (pl->dens[b] > pl->dens[best])
            best = b;
    }
    if (m == 0) /* a flat density: one place, at its first highest bin */
        pl->mode_x[m++] = best;
    for (int j = 0; j < m; j++) {
        pl->mode_sup[j] = 0;
        pl->mode_ss[j] = 0;
        pl->mode_place[j] = -1;
    }
    /* the modes are in ascending order: the nearest of a centroid is the
     * first at or above it or the one before (round the ring) */
    for (int k = 0; k < pl->win_n; k++) {
        int s = slot(pl, k);
        double x = pl->win_c[s];
        int lo = 0, hi = m;
        while (lo < hi) {
            int mid = (lo + hi) / 2;
            if (pl->mode_x[mid] < x)
                lo = mid + 1;
            else
                hi = mid;
        }
        int a = lo % m, b = (lo + m - 1) % m;
        double da = ring_dist(pl->mode_x[a], x, n), db = ring_dist(pl->mode_x[b], x, n);
        int j = db < da || (db == da && b < a) ? b : a;
        pl->win_mode[s] = j;
        pl->mode_sup[j]++;
        double e = sodnf_centroid_ring_diff(pl->mode_x[j], x, n);
        pl->mode_ss[j] += e * e;
    }
    return m;
}

/* The peak width a window gives: its median length, at least a neuron. */
static double width_now(const sodnf_places_t *pl)
{
    double w = median_rl(pl);
    return pl->win_n == 0 ? 0 : w < 1 ? 1 : w;
}

static void event(sodnf_places_t *pl, int kind, int32_t place, int32_t other)
{
    if (pl->nevents < pl->max_events)
        pl->events[pl->nevents++] = (sodnf_place_event_t){kind, place, other};
    pl->totals[kind]++;
}

static double distance_of(const sodnf_places_t *pl, double centre, int region_length, int *nearest)
{
    *nearest = -1;
    if (pl->nplaces == 0)
        return NAN;
    double w = pl->peak_width > 0 ? pl->peak_width : region_length > 0 ? region_length : 1;
    double bd = INFINITY;
    for (int i = 0; i < pl->nplaces; i++) {
        double d = ring_dist(pl->places[i].centre, centre, pl->n);
        if (d < bd) {
            bd = d;
            *nearest = i;
        }
    }
    return bd / w;
}

void sodnf_places_classify(const sodnf_places_t *pl, int valid, double centre, sodnf_places_out_t *out)
{
    out->place = -1;
    out->distance = NAN;
    out->changed = 0;
    if (!valid || !isfinite(centre))
        return;
    int near;
    out->distance = distance_of(pl, centre, 0, &near);
    if (near >= 0 && out->distance <= 1.0)
        out->place = pl->places[near].id;
}

/* Strong modes by support, then position: the best supported choose first. */
static void order_modes(sodnf_places_t *pl, int m, int *strong)
{
    int k = 0;
    for (int j = 0; j < m; j++)
        if (pl->mode_sup[j] >= pl->p.min_support)
            pl->order[k++] = j;
    for (int i = 1; i < k; i++) /* insertion sort: a few dozen modes */
        for (int j = i; j > 0; j--) {
            int a = pl->order[j - 1], b = pl->order[j];
            if (pl->mode_sup[a] > pl->mode_sup[b] || (pl->mode_sup[a] == pl->mode_sup[b] && a < b))
                break;
            pl->order[j - 1] = b;
            pl->order[j] = a;
        }
    *strong = k;
}

/* A room for a new place: a free one, or the dormant place seen longest
 * ago (not one this update kept). -1: the table is full of live places. */
static int room(sodnf_places_t *pl)
{
    if (pl->nplaces < pl->p.capacity)
        return pl->nplaces++;
    int best = -1;
    for (int i = 0; i < pl->nplaces; i++) {
        const sodnf_place_t *q = &pl->places[i];
        if (pl->gone[i] || pl->matched[i] >= 0 || q->active)
            continue;
        if (best < 0 || q->last < pl->places[best].last ||
            (q->last == pl->places[best].last && q->id < pl->places[best].id))
            best = i;
    }
    if (best < 0)
        return -1;
    event(pl, SODNF_PLACE_FORGET, pl->places[best].id, -1);
    return best;
}

void sodnf_places_update(sodnf_places_t *pl, int64_t index, int valid, double centre, int region_length,
                         sodnf_places_out_t *out)
{
    pl->nevents = 0;
    out->place = -1;
    out->distance = NAN;
    out->changed = 0;
    if (!valid || !isfinite(centre))
        return;
    int n = pl->n, near;
    centre = fmod(fmod(centre, n) + n, n);
    out->distance = distance_of(pl, centre, region_length, &near);

    /* the window */
    int s = pl->win_head;
    if (pl->win_n == pl->p.window)
        pl->rl_hist[clamp_rl(pl, pl->win_rl[s])]--;
    else
        pl->win_n++;
    pl->win_c[s] = centre;
    pl->win_rl[s] = region_length;
    pl->rl_hist[clamp_rl(pl, region_length)]++;
    pl->win_head = (s + 1) % pl->p.window;

    double w = width_now(pl);
    pl->peak_width = w;
    double h = pl->p.width * w, R = pl->p.match * w;
    if (h < 0.5)
        h = 0.5;
    int m = find_modes(pl, h), strong;
    order_modes(pl, m, &strong);

    for (int i = 0; i < pl->nplaces; i++) {
        pl->prev[i] = pl->places[i].centre;
        pl->matched[i] = -1;
        pl->gone[i] = 0;
    }
    /* each strong mode continues the place within reach that has had most
     * presentations (then the nearest, then the oldest id), or is new */
    for (int k = 0; k < strong; k++) {
        int j = pl->order[k], best = -1;
        double bd = 0;
        for (int i = 0; i < pl->nplaces; i++) {
            if (pl->matched[i] >= 0)
                continue;
            double d = ring_dist(pl->prev[i], pl->mode_x[j], n);
            if (d > R)
                continue;
            const sodnf_place_t *q = &pl->places[i], *b = best >= 0 ? &pl->places[best] : NULL;
            if (!b || q->count > b->count || (q->count == b->count && (d < bd || (d == bd && q->id < b->id)))) {
                best = i;
                bd = d;
            }
        }
        if (best < 0) {
            /* within reach of a place another mode continued: the same
             * place with two bumps of density, not a new one */
            int host = -1;
            double hd = INFINITY;
            for (int i = 0; i < pl->nplaces; i++) {
                double d = ring_dist(pl->places[i].centre, pl->mode_x[j], n);
                if (pl->matched[i] >= 0 && d <= R && d < hd) {
                    hd = d;
                    host = i;
                }
            }
            if (host >= 0) {
                pl->mode_place[j] = host;
                continue;
            }
            /* a new place; split from the nearest continued place within
             * twice the reach (it left that place's mode) */
            int parent = -1;
            double pd = INFINITY;
            for (int i = 0; i < pl->nplaces; i++) {
                double d = ring_dist(pl->places[i].centre, pl->mode_x[j], n);
                if (pl->matched[i] >= 0 && d <= 2 * R && d < pd) {
                    pd = d;
                    parent = i;
                }
            }
            int32_t parent_id = parent >= 0 ? pl->places[parent].id : -1;
            /* ids are never reused: the last one given, no place is made
             * (counted as a table without room) rather than overflow */
            int i = pl->next_id < INT32_MAX ? room(pl) : -1;
            if (i < 0) {
                pl->totals[0]++;
                continue;
            }
            pl->places[i] = (sodnf_place_t){pl->next_id++, 0, 0, 0, -1, 0};
            pl->prev[i] = pl->mode_x[j];
            pl->gone[i] = 0;
            if (parent_id >= 0)
                event(pl, SODNF_PLACE_SPLIT, pl->places[i].id, parent_id);
            else
                event(pl, SODNF_PLACE_NEW, pl->places[i].id, -1);
            best = i;
        }
        pl->matched[best] = j;
        pl->mode_place[j] = best;
        sodnf_place_t *q = &pl->places[best];
        q->centre = pl->mode_x[j];
        q->width = sqrt(pl->mode_ss[j] / pl->mode_sup[j]);
        q->active = 1;
    }
    /* places no mode continued: merged into the place of a mode within
     * reach, else dormant */
    for (int i = 0; i < pl->nplaces; i++) {
        if (pl->matched[i] >= 0)
            continue;
        int into = -1;
        double bd = INFINITY;
        for (int k = 0; k < strong; k++) {
            int j = pl->order[k];
            double d = ring_dist(pl->prev[i], pl->mode_x[j], n);
            if (pl->mode_place[j] >= 0 && d <= R && d < bd) {
                bd = d;
                into = pl->mode_place[j];
            }
        }
        sodnf_place_t *q = &pl->places[i];
        if (into >= 0) {
            sodnf_place_t *t = &pl->places[into];
            t->count += q->count;
            if (q->last > t->last)
                t->last = q->last;
            event(pl, SODNF_PLACE_MERGE, q->id, t->id);
            pl->gone[i] = 1;
        } else {
            q->active = 0;
            q->width = 0;
        }
    }
    /* this centroid's place */
    int j = pl->win_mode[s], pi = pl->mode_place[j];
    if (pl->mode_sup[j] >= pl->p.min_support && pi >= 0 && !pl->gone[pi]) {
        pl->places[pi].count++;
        pl->places[pi].last = index;
        out->place = pl->places[pi].id;
    }
    /* close the gaps, keeping id order (rooms reused by new places may
     * hold a higher id before a lower one: sort, few places) */
    int kept = 0;
    for (int i = 0; i < pl->nplaces; i++)
        if (!pl->gone[i])
            pl->places[kept++] = pl->places[i];
    pl->nplaces = kept;
    for (int i = 1; i < kept; i++)
        for (int k = i; k > 0 && pl->places[k - 1].id > pl->places[k].id; k--) {
            sodnf_place_t t = pl->places[k];
            pl->places[k] = pl->places[k - 1];
            pl->places[k - 1] = t;
        }
    out->changed = 1;
}

/* ---- state ---- */

#define STATE_MAGIC 0x53504c31u /* "SPL1" */

typedef struct {
    uint32_t magic, field_size, win_n, nplaces;
    int32_t next_id, pad;
    uint64_t totals[SODNF_PLACE_EVENT_KINDS];
} state_head_t;

typedef struct {
    double centre;
    int32_t rl, pad;
} state_win_t;

typedef struct {
    double centre, width;
    int64_t count, last;
    int32_t id, active;
} state_place_t;

size_t sodnf_places_state_size(const sodnf_places_t *pl)
{
    return sizeof(state_head_t) + sizeof(state_win_t) * (size_t)pl->win_n +
           sizeof(state_place_t) * (size_t)pl->nplaces;
}

size_t sodnf_places_state_size_max(const sodnf_places_t *pl)
{
    return sizeof(state_head_t) + sizeof(state_win_t) * (size_t)pl->p.window +
           sizeof(state_place_t) * (size_t)pl->p.capacity;
}

void sodnf_places_state_get(const sodnf_places_t *pl, unsigned char *out)
{
    state_head_t h;
    memset(&h, 0, sizeof h);
    h.magic = STATE_MAGIC;
    h.field_size = (uint32_t)pl->n;
    h.win_n = (uint32_t)pl->win_n;
    h.nplaces = (uint32_t)pl->nplaces;
    h.next_id = pl->next_id;
    memcpy(h.totals, pl->totals, sizeof h.totals);
    memcpy(out, &h, sizeof h);
    out += sizeof h;
    for (int k = 0; k < pl->win_n; k++) {
        state_win_t e;
        memset(&e, 0, sizeof e);
        e.centre = pl->win_c[slot(pl, k)];
        e.rl = pl->win_rl[slot(pl, k)];
        memcpy(out, &e, sizeof e);
        out += sizeof e;
    }
    for (int i = 0; i < pl->nplaces; i++) {
        const sodnf_place_t *q = &pl->places[i];
        state_place_t e;
        memset(&e, 0, sizeof e);
        e.centre = q->centre;
        e.width = q->width;
        e.count = q->count;
        e.last = q->last;
        e.id = q->id;
        e.active = q->active;
        memcpy(out, &e, sizeof e);
        out += sizeof e;
    }
}

int sodnf_places_state_set(sodnf_places_t *pl, const unsigned char *in, size_t len, char *err, size_t errlen)
{
    state_head_t h;
    if (len < sizeof h) {
        snprintf(err, errlen, "places: state of %zu bytes (truncated)", len);
        return -1;
    }
    memcpy(&h, in, sizeof h);
    if (h.magic != STATE_MAGIC) {
        snprintf(err, errlen, "places: not a places state (bad magic)");
        return -1;
    }
    if ((int)h.field_size != pl->n) {
        snprintf(err, errlen, "places: state for a field of %u neurons, this one has %d", h.field_size, pl->n);
        return -1;
    }
    if (h.win_n > (1u << 16) || h.nplaces > SODNF_PLACES_CAPACITY_MAX ||
        len != sizeof h + sizeof(state_win_t) * h.win_n + sizeof(state_place_t) * h.nplaces) {
        snprintf(err, errlen, "places: inconsistent state (%u window entries, %u places, %zu bytes)", h.win_n,
                 h.nplaces, len);
        return -1;
    }
    if ((int)h.nplaces > pl->p.capacity) {
        snprintf(err, errlen, "places: the state holds %u places, places_capacity is %d: raise it to resume",
                 h.nplaces, pl->p.capacity);
        return -1;
    }
    if (h.next_id < 0) {
        snprintf(err, errlen, "places: next id %d out of range", h.next_id);
        return -1;
    }
    const unsigned char *wp = in + sizeof h, *pp = wp + sizeof(state_win_t) * h.win_n;
    /* check everything before changing anything */
    for (uint32_t k = 0; k < h.win_n; k++) {
        state_win_t e;
        memcpy(&e, wp + sizeof e * k, sizeof e);
        if (!(e.centre >= 0 && e.centre < pl->n) || e.rl < 0 || e.rl > pl->n) {
            snprintf(err, errlen, "places: window entry %u out of range (centre %g, length %d)", k, e.centre, e.rl);
            return -1;
        }
    }
    int32_t last_id = -1;
    for (uint32_t i = 0; i < h.nplaces; i++) {
        state_place_t e;
        memcpy(&e, pp + sizeof e * i, sizeof e);
        if (!(e.centre >= 0 && e.centre < pl->n) || !(e.width >= 0 && e.width <= pl->n) || e.count < 0 ||
            e.last < -1 || e.id <= last_id || e.id >= h.next_id || (e.active != 0 && e.active != 1)) {
            snprintf(err, errlen, "places: place %u out of range or out of order", i);
            return -1;
        }
        last_id = e.id;
    }
    uint32_t skip = h.win_n > (uint32_t)pl->p.window ? h.win_n - (uint32_t)pl->p.window : 0;
    memset(pl->rl_hist, 0, sizeof(int) * (size_t)(pl->n + 1));
    pl->win_n = 0;
    pl->win_head = 0;
    for (uint32_t k = skip; k < h.win_n; k++) {
        state_win_t e;
        memcpy(&e, wp + sizeof e * k, sizeof e);
        pl->win_c[pl->win_head] = e.centre;
        pl->win_rl[pl->win_head] = e.rl;
        pl->rl_hist[clamp_rl(pl, e.rl)]++;
        pl->win_head = (pl->win_head + 1) % pl->p.window;
        pl->win_n++;
    }
    for (uint32_t i = 0; i < h.nplaces; i++) {
        state_place_t e;
        memcpy(&e, pp + sizeof e * i, sizeof e);
        pl->places[i] = (sodnf_place_t){e.id, e.centre, e.width, e.count, e.last, e.active};
    }
    pl->nplaces = (int)h.nplaces;
    pl->next_id = h.next_id;
    memcpy(pl->totals, h.totals, sizeof pl->totals);
    pl->peak_width = width_now(pl);
    pl->nevents = 0;
    return 0;
}
