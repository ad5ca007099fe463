/*
 * The online places, worked by hand: a field of 600 neurons, every region
 * 20 neurons long (so the peak width is 20, the kernel sd 0.2 x 20 = 4 and
 * the reach 0.5 x 20 = 10), and centroids at exact positions, so that the
 * modes fall on the points themselves.
 */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/places.h"
#include "sodnf/offline/scores.h"
#include "sodnf/rng.h"

#define N 600
#define RL 20

static sodnf_places_t *make(int window, int capacity)
{
    sodnf_places_params_t p;
    sodnf_places_params_default(&p);
    /* the numbers worked by hand below need these, whatever the defaults */
    p.width = 0.2;
    p.match = 0.5;
    p.floor = 0.05;
    p.min_support = 3;
    p.window = window;
    p.capacity = capacity;
    char err[256];
    sodnf_places_t *pl = sodnf_places_create(&p, N, err, sizeof err);
    if (!pl)
        fail_msg("%s", err);
    return pl;
}

static int64_t idx;

static sodnf_places_out_t put(sodnf_places_t *pl, double x)
{
    sodnf_places_out_t o;
    sodnf_places_update(pl, idx++, 1, x, RL, &o);
    return o;
}

/* Two movements alternating three times: places 0 (at 100) and 1 (at 300). */
static void two_places(sodnf_places_t *pl)
{
    for (int k = 0; k < 3; k++) {
        put(pl, 100);
        put(pl, 300);
    }
}

static const sodnf_place_t *find_id(const sodnf_places_t *pl, int id)
{
    for (int i = 0; i < sodnf_places_count(pl); i++)
        if (sodnf_places_table(pl)[i].id == id)
            return &sodnf_places_table(pl)[i];
    return NULL;
}

/* the kinds of the last update's events, as a string: "N" new, "M"... */
static const char *kinds(const sodnf_places_t *pl)
{
    static char s[64];
    const sodnf_place_event_t *ev;
    int n = sodnf_places_events(pl, &ev), k = 0;
    for (int i = 0; i < n && k < 63; i++)
        s[k++] = "?NMSF"[ev[i].kind];
    s[k] = 0;
    return s;
}

/* Three centroids at a point make a place; the first two are not one yet. */
static void test_support_makes_a_place(void **state)
{
    (void)state;
    idx = 0;
    sodnf_places_t *pl = make(6, 8);
    sodnf_places_out_t o = put(pl, 100);
    assert_int_equal(o.place, -1);
    assert_true(isnan(o.distance)); /* nothing known yet */
    assert_int_equal(put(pl, 100).place, -1);
    o = put(pl, 100);
    assert_int_equal(o.place, 0);
    assert_string_equal(kinds(pl), "N");
    assert_int_equal(sodnf_places_count(pl), 1);
    const sodnf_place_t *a = find_id(pl, 0);
    assert_close(a->centre, 100, 0);
    assert_int_equal(a->count, 1);
    assert_int_equal(a->last, 2);
    assert_close(sodnf_places_peak_width(pl), RL, 0);
    /* on the place: novelty 0; invalid centroids change nothing */
    o = put(pl, 100);
    assert_close(o.distance, 0, 1e-12);
    assert_int_equal(o.place, 0);
    sodnf_places_update(pl, idx++, 0, -1, 0, &o);
    assert_int_equal(o.place, -1);
    assert_true(isnan(o.distance));
    assert_int_equal(o.changed, 0);
    assert_int_equal(find_id(pl, 0)->count, 2);
    sodnf_places_destroy(pl);
}

/* Two movements alternate; one drifts 60 neurons a neuron at a time and
 * keeps its id; a third gets a new id, first seen 7.5 peak widths from the
 * nearest place. */
static void test_drift_keeps_id_new_gets_new(void **state)
{
    (void)state;
    idx = 0;
    sodnf_places_t *pl = make(6, 8);
    two_places(pl);
    assert_int_equal(sodnf_places_count(pl), 2);
    assert_non_null(find_id(pl, 0));
    assert_close(find_id(pl, 0)->centre, 100, 0);
    assert_close(find_id(pl, 1)->centre, 300, 0);
    for (int x = 101; x <= 160; x++) {
        sodnf_places_out_t a = put(pl, x), b = put(pl, 300);
        assert_int_equal(a.place, 0);
        assert_int_equal(b.place, 1);
        assert_string_equal(kinds(pl), "");
    }
    /* the window holds 158, 159, 160: the mode is the middle one */
    assert_close(find_id(pl, 0)->centre, 159, 0);
    assert_int_equal(sodnf_places_total(pl, SODNF_PLACE_NEW), 2);
    assert_int_equal(sodnf_places_total(pl, SODNF_PLACE_SPLIT), 0);
    assert_int_equal(sodnf_places_total(pl, SODNF_PLACE_MERGE), 0);
    /* a third movement: 150 neurons from place 1, the peak 20 wide */
    sodnf_places_out_t c = put(pl, 450);
    assert_close(c.distance, 150.0 / RL, 1e-12);
    assert_int_equal(c.place, -1);
    put(pl, 450);
    c = put(pl, 450);
    assert_int_equal(c.place, 2);
    assert_string_equal(kinds(pl), "N");
    /* the window (6) now holds 159 160 300 450 450 450: places 0 and 2
     * keep support 2 and 3; place 1's single centroid is not a mode */
    assert_close(find_id(pl, 2)->centre, 450, 0);
    sodnf_places_destroy(pl);
}

/* Two places 18 neurons apart come together: the density's two modes fuse
 * (Gaussians of sd 4 fuse below 8 apart) and the place with fewer
 * presentations is merged into the other, reported, its count added. */
static void test_merge_is_reported(void **state)
{
    (void)state;
    idx = 0;
    sodnf_places_t *pl = make(6, 8);
    for (int k = 0; k < 4; k++)
        put(pl, 100);
    for (int k = 0; k < 3; k++) {
        put(pl, 118);
        put(pl, 100);
    }
    assert_int_equal(sodnf_places_count(pl), 2);
    int64_t ca = find_id(pl, 0)->count, cb = find_id(pl, 1)->count;
    assert_true(ca > cb);
    int merged = 0;
    for (int x = 117; x >= 100 && !merged; x--) {
        put(pl, x);
        merged = strchr(kinds(pl), 'M') != NULL;
        if (!merged) {
            put(pl, 100);
            merged = strchr(kinds(pl), 'M') != NULL;
        }
    }
    assert_true(merged);
    const sodnf_place_event_t *ev;
    sodnf_places_events(pl, &ev);
    assert_int_equal(ev[0].kind, SODNF_PLACE_MERGE);
    assert_int_equal(ev[0].place, 1);
    assert_int_equal(ev[0].other, 0);
    assert_int_equal(sodnf_places_count(pl), 1);
    assert_null(find_id(pl, 1));
    /* every presentation given either place is now place 0's: all but the
     * first two at 100 and the first two at 118 (not a place yet) */
    assert_int_equal(find_id(pl, 0)->count, (int64_t)idx - 4);
    assert_int_equal(sodnf_places_total(pl, SODNF_PLACE_MERGE), 1);
    sodnf_places_destroy(pl);
}

/* A movement not seen for a while is dormant, not gone: when it comes back
 * it has its old id and a low novelty. A full table forgets the dormant
 * place seen longest ago. */
static void test_dormant_returns_and_full_forgets(void **state)
{
    (void)state;
    idx = 0;
    sodnf_places_t *pl = make(6, 2);
    two_places(pl);
    for (int k = 0; k < 6; k++)
        put(pl, 300);
    assert_int_equal(find_id(pl, 0)->active, 0);
    assert_int_equal(find_id(pl, 1)->active, 1);
    sodnf_places_out_t o = put(pl, 102);
    assert_close(o.distance, 2.0 / RL, 1e-12);
    put(pl, 102);
    o = put(pl, 102);
    assert_int_equal(o.place, 0); /* its old id, 2 neurons on */
    assert_string_equal(kinds(pl), "");
    assert_int_equal(find_id(pl, 0)->active, 1);
    /* now only 500: place 0 goes dormant, then room is needed */
    for (int k = 0; k < 6; k++)
        put(pl, 300);
    o = put(pl, 500);
    o = put(pl, 500);
    o = put(pl, 500);
    assert_int_equal(o.place, 2);
    /* place 0 was dormant and seen longest ago (place 1 is still in the window) */
    assert_string_equal(kinds(pl), "FN");
    const sodnf_place_event_t *ev;
    sodnf_places_events(pl, &ev);
    assert_int_equal(ev[0].place, 0);
    assert_null(find_id(pl, 0));
    assert_int_equal(sodnf_places_count(pl), 2);
    assert_int_equal(sodnf_places_table(pl)[0].id, 1); /* id order */
    sodnf_places_destroy(pl);
}

/* Recognition reads the table and changes nothing. */
static void test_classify_changes_nothing(void **state)
{
    (void)state;
    idx = 0;
    sodnf_places_t *pl = make(6, 8);
    two_places(pl);
    size_t n = sodnf_places_state_size(pl);
    unsigned char *before = malloc(n), *after = malloc(n);
    sodnf_places_state_get(pl, before);
    sodnf_places_out_t o;
    sodnf_places_classify(pl, 1, 105, &o);
    assert_int_equal(o.place, 0);
    assert_close(o.distance, 5.0 / RL, 1e-12);
    assert_int_equal(o.changed, 0);
    sodnf_places_classify(pl, 1, 200, &o); /* 5 peak widths from both */
    assert_int_equal(o.place, -1);
    assert_close(o.distance, 5.0, 1e-12);
    sodnf_places_classify(pl, 1, 599.5, &o); /* round the ring: 100.5 to place 0 */
    assert_close(o.distance, 100.5 / RL, 1e-12);
    sodnf_places_classify(pl, 0, 100, &o);
    assert_int_equal(o.place, -1);
    assert_true(isnan(o.distance));
    assert_int_equal(sodnf_places_state_size(pl), n);
    sodnf_places_state_get(pl, after);
    assert_memory_equal(before, after, n);
    free(before);
    free(after);
    sodnf_places_destroy(pl);
}

/* The modes are those of the offline readout's density, which evaluates
 * every kernel term with exp (an independent computation of the same
 * density), on random centroids. */
static void test_modes_match_offline_readout(void **state)
{
    (void)state;
    idx = 0;
    sodnf_places_params_t p;
    sodnf_places_params_default(&p);
    p.width = 0.2;
    p.window = 64;
    p.min_support = 1;
    p.capacity = 64;
    char err[128];
    sodnf_places_t *pl = sodnf_places_create(&p, N, err, sizeof err);
    assert_non_null(pl);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 7);
    double x[40];
    for (int i = 0; i < 40; i++) {
        /* five clusters round the ring, one across the wrap */
        x[i] = fmod((i % 5) * 120.0 + 590 + sodnf_rng_normal(&r) * 3 + N, N);
        sodnf_places_out_t o;
        sodnf_places_update(pl, i, 1, x[i], RL, &o);
    }
    int assign[40];
    double modes[64];
    int k = sodnf_scores_ring_modes(x, 40, N, 0.2 * RL, p.floor, assign, modes, 64);
    assert_int_equal(k, 5);
    int active = 0;
    for (int i = 0; i < sodnf_places_count(pl); i++) {
        const sodnf_place_t *q = &sodnf_places_table(pl)[i];
        if (!q->active)
            continue;
        active++;
        int found = 0;
        for (int j = 0; j < k; j++)
            found |= q->centre == modes[j];
        if (!found)
            fail_msg("place %d at %g is no mode of the offline readout", q->id, q->centre);
    }
    assert_int_equal(active, k);
    sodnf_places_destroy(pl);
}

/* Any state the table can save, it loads: at the last id (a forged or a
 * very long-lived one, next id INT32_MAX) it loads, makes no place
 * rather than overflow (counted), and what it then saves loads again. */
static void test_state_at_the_last_id(void **state)
{
    (void)state;
    idx = 0;
    sodnf_places_t *a = make(10, 8);
    size_t n = sodnf_places_state_size_max(a);
    unsigned char *s = malloc(n);
    sodnf_places_state_get(a, s);
    size_t len = sodnf_places_state_size(a);
    int32_t last = INT32_MAX;
    memcpy(s + 16, &last, sizeof last); /* after magic, field size, window and place counts */
    char err[256];
    assert_int_equal(sodnf_places_state_set(a, s, len, err, sizeof err), 0);
    for (int i = 0; i < 30; i++)
        put(a, (i % 3) * 200 + 50);
    assert_int_equal(sodnf_places_count(a), 0);
    assert_true(sodnf_places_total(a, 0) > 0);
    len = sodnf_places_state_size(a);
    sodnf_places_state_get(a, s);
    assert_int_equal(sodnf_places_state_set(a, s, len, err, sizeof err), 0);
    free(s);
    sodnf_places_destroy(a);
}

/* The state moves between tables: both continue identically; a damaged
 * state is refused and changes nothing. */
static void test_state_round_trip_and_refusals(void **state)
{
    (void)state;
    idx = 0;
    sodnf_places_t *a = make(10, 8), *b = make(10, 8);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 3);
    for (int i = 0; i < 30; i++)
        put(a, (i % 3) * 200 + 50 + sodnf_rng_normal(&r) * 3);
    size_t n = sodnf_places_state_size(a);
    unsigned char *s = malloc(n + 8);
    sodnf_places_state_get(a, s);
    char err[256];
    assert_int_equal(sodnf_places_state_set(b, s, n, err, sizeof err), 0);
    for (int i = 0; i < 20; i++) {
        double x = (i % 3) * 200 + 52 + sodnf_rng_normal(&r) * 3;
        sodnf_places_out_t oa, ob;
        sodnf_places_update(a, 30 + i, 1, x, RL, &oa);
        sodnf_places_update(b, 30 + i, 1, x, RL, &ob);
        assert_int_equal(oa.place, ob.place);
        assert_memory_equal(&oa.distance, &ob.distance, sizeof(double));
    }
    size_t na = sodnf_places_state_size(a);
    unsigned char *sa = malloc(na), *sb = malloc(na);
    sodnf_places_state_get(a, sa);
    assert_int_equal(sodnf_places_state_size(b), na);
    sodnf_places_state_get(b, sb);
    assert_memory_equal(sa, sb, na);
    /* refusals: truncated, bad magic, out-of-range centre, another field */
    assert_int_equal(sodnf_places_state_set(b, sa, na - 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "inconsistent"));
    unsigned char *bad = malloc(na);
    memcpy(bad, sa, na);
    bad[0] ^= 0xff;
    assert_int_equal(sodnf_places_state_set(b, bad, na, err, sizeof err), -1);
    assert_non_null(strstr(err, "magic"));
    memcpy(bad, sa, na);
    double far = 1e9; /* the first window entry's centre */
    memcpy(bad + 64, &far, sizeof far);
    assert_int_equal(sodnf_places_state_set(b, bad, na, err, sizeof err), -1);
    assert_non_null(strstr(err, "out of range"));
    sodnf_places_params_t p;
    sodnf_places_params_default(&p);
    sodnf_places_t *other = sodnf_places_create(&p, N + 1, err, sizeof err);
    assert_int_equal(sodnf_places_state_set(other, sa, na, err, sizeof err), -1);
    assert_non_null(strstr(err, "neurons"));
    /* b is as it was */
    sodnf_places_state_get(b, sb);
    assert_memory_equal(sa, sb, na);
    free(s), free(sa), free(sb), free(bad);
    sodnf_places_destroy(a);
    sodnf_places_destroy(b);
    sodnf_places_destroy(other);
}

static void test_params_refused(void **state)
{
    (void)state;
    sodnf_places_params_t p;
    sodnf_places_params_default(&p);
    char err[256];
    p.capacity = SODNF_PLACES_CAPACITY_MAX + 1;
    assert_null(sodnf_places_create(&p, N, err, sizeof err));
    assert_non_null(strstr(err, "places_capacity"));
    sodnf_places_params_default(&p);
    p.window = 2;
    assert_null(sodnf_places_create(&p, N, err, sizeof err));
    assert_non_null(strstr(err, "places_window"));
    sodnf_places_params_default(&p);
    assert_null(sodnf_places_create(&p, 1, err, sizeof err));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_support_makes_a_place),
        cmocka_unit_test(test_drift_keeps_id_new_gets_new),
        cmocka_unit_test(test_merge_is_reported),
        cmocka_unit_test(test_dormant_returns_and_full_forgets),
        cmocka_unit_test(test_classify_changes_nothing),
        cmocka_unit_test(test_modes_match_offline_readout),
        cmocka_unit_test(test_state_round_trip_and_refusals),
        cmocka_unit_test(test_state_at_the_last_id),
        cmocka_unit_test(test_params_refused),
    };
    return cmocka_run_group_tests_name("places", tests, NULL, NULL);
}
