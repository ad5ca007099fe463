/* Movement types (sodnf/types.h) on hand-built fields: places made at
 * chosen centres, the weight columns there set by hand, and the joins
 * worked out by hand (cosines of sums of unit vectors). */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "sodnf/types.h"

#define N_OBS 4
#define N_SOM 400

/* A field whose columns at centres[i] are cols[i] (normalised), the rest
 * zero, and a places table with one place at each centre, place i given
 * counts[i] presentations. */
typedef struct {
    sodnf_sol_t *sol;
    sodnf_places_t *places;
    int32_t id[8]; /* the place at centres[i] */
} field_t;

static void field_make(field_t *f, int n, const int *centres, const double (*cols)[N_OBS], const int *counts)
{
    f->sol = sodnf_sol_create(N_OBS, N_SOM);
    assert_non_null(f->sol);
    static float w[N_OBS * N_SOM];
    memset(w, 0, sizeof w);
    for (int i = 0; i < n; i++) {
        double nn = 0;
        for (int k = 0; k < N_OBS; k++)
            nn += cols[i][k] * cols[i][k];
        for (int k = 0; k < N_OBS; k++)
            w[centres[i] * N_OBS + k] = (float)(cols[i][k] / sqrt(nn));
    }
    sodnf_sol_set_weights(f->sol, w);
    sodnf_places_params_t pp;
    sodnf_places_params_default(&pp);
    char err[256];
    f->places = sodnf_places_create(&pp, N_SOM, err, sizeof err);
    assert_non_null(f->places);
    /* the presentations in turn, so every place is a mode from the start */
    int64_t index = 0;
    int left[8];
    memcpy(left, counts, sizeof(int) * (size_t)n);
    for (int more = 1; more;) {
        more = 0;
        for (int i = 0; i < n; i++)
            if (left[i] > 0) {
                sodnf_places_out_t o;
                sodnf_places_update(f->places, index++, 1, centres[i], 10, &o);
                left[i]--;
                more = 1;
            }
    }
    assert_int_equal(sodnf_places_count(f->places), n);
    const sodnf_place_t *pt = sodnf_places_table(f->places);
    for (int i = 0; i < n; i++) {
        f->id[i] = -1;
        for (int p = 0; p < n; p++)
            if (fabs(pt[p].centre - centres[i]) < 1)
                f->id[i] = pt[p].id;
        assert_true(f->id[i] >= 0);
    }
}

static void field_free(field_t *f)
{
    sodnf_sol_destroy(f->sol);
    sodnf_places_destroy(f->places);
}

/* Two places that hold one movement (cosine 0.9 > 0.78) join under the
 * older id; a third, orthogonal to both, stays its own. */
static void test_alike_places_are_one_type(void **state)
{
    (void)state;
    const int centres[3] = {50, 200, 330};
    const double cols[3][N_OBS] = {{1, 0, 0, 0}, {0, 0, 1, 0}, {0.9, sqrt(1 - 0.81), 0, 0}};
    const int counts[3] = {5, 5, 5};
    field_t f;
    field_make(&f, 3, centres, cols, counts);
    char err[256];
    sodnf_types_t *t = sodnf_types_create(64, N_OBS, err, sizeof err);
    assert_non_null(t);
    sodnf_types_update(t, f.places, f.sol, 0.78);
    int32_t older = f.id[0] < f.id[2] ? f.id[0] : f.id[2];
    assert_int_equal(sodnf_types_of(t, f.id[0]), older);
    assert_int_equal(sodnf_types_of(t, f.id[2]), older);
    assert_int_equal(sodnf_types_of(t, f.id[1]), f.id[1]);
    assert_int_equal(sodnf_types_count(t), 2);
    /* 0.9 is under a join of 0.95, and 0 joins nothing */
    sodnf_types_update(t, f.places, f.sol, 0.95);
    assert_int_equal(sodnf_types_count(t), 3);
    assert_int_equal(sodnf_types_of(t, f.id[2]), f.id[2]);
    sodnf_types_update(t, f.places, f.sol, 0);
    assert_int_equal(sodnf_types_count(t), 3);
    /* no place, and an id never seen */
    assert_int_equal(sodnf_types_of(t, -1), -1);
    assert_int_equal(sodnf_types_of(t, 12345), 12345);
    sodnf_types_destroy(t);
    field_free(&f);
}

/* Average linkage, not a chain: e1, (e1 + e2)/sqrt 2 and e2, equal counts.
 * Each neighbouring pair has cosine 1/sqrt 2 = 0.7071 >= 0.7, e1 and e2
 * have 0. The first pair in table order joins; its sum e1 + (e1 + e2)/sqrt 2
 * has length sqrt(2 + sqrt 2) = 1.8478 and cosine with e2 of
 * (1/sqrt 2) / 1.8478 = 0.3827 < 0.7: e2 stays its own type (a single
 * linkage would have made one type of all three). */
static void test_average_linkage_does_not_chain(void **state)
{
    (void)state;
    const double r = 1 / sqrt(2.0);
    const int centres[3] = {60, 180, 300};
    const double cols[3][N_OBS] = {{1, 0, 0, 0}, {r, r, 0, 0}, {0, 1, 0, 0}};
    const int counts[3] = {4, 4, 4};
    field_t f;
    field_make(&f, 3, centres, cols, counts);
    char err[256];
    sodnf_types_t *t = sodnf_types_create(64, N_OBS, err, sizeof err);
    sodnf_types_update(t, f.places, f.sol, 0.70);
    assert_int_equal(sodnf_types_count(t), 2);
    /* the table's first pair: the one of the smaller ids' */
    int32_t a = sodnf_types_of(t, f.id[0]), b = sodnf_types_of(t, f.id[1]), c = sodnf_types_of(t, f.id[2]);
    assert_true((a == b && c != a) || (b == c && a != b));
    /* at 0.3827 - 0.001 the rest joins too; at + 0.001 it does not */
    sodnf_types_update(t, f.places, f.sol, 0.3827 - 0.001);
    assert_int_equal(sodnf_types_count(t), 1);
    sodnf_types_update(t, f.places, f.sol, 0.3827 + 0.001);
    assert_int_equal(sodnf_types_count(t), 2);
    sodnf_types_destroy(t);
    field_free(&f);
}

/* Counts weigh a group's movement. A = e1, B = 0.9 e1 + 0.4359 e2 (cosine
 * 0.9: they join first), C = e2. Joined, A and B have the sum
 * nA e1 + nB (0.9 e1 + 0.4359 e2), whose cosine with C is
 * 0.4359 nB / |sum|: with B the heavy one (nA 3, nB 30) 0.40, with A the
 * heavy one 0.05. At a join of 0.3, C is one type with them only in the
 * first case. The cosines are worked from the table's own counts. */
static double cos_with_c(double na, double nb)
{
    double s = sqrt(1 - 0.81), x = na + 0.9 * nb, y = s * nb;
    return y / sqrt(x * x + y * y);
}

static void test_counts_weigh_the_group(void **state)
{
    (void)state;
    const double s = sqrt(1 - 0.81);
    const int centres[3] = {40, 160, 280};
    const double cols[3][N_OBS] = {{1, 0, 0, 0}, {0.9, s, 0, 0}, {0, 1, 0, 0}};
    char err[256];
    sodnf_types_t *t = sodnf_types_create(64, N_OBS, err, sizeof err);
    for (int heavy_b = 0; heavy_b < 2; heavy_b++) {
        const int counts[3] = {heavy_b ? 3 : 30, heavy_b ? 30 : 3, 3};
        field_t f;
        field_make(&f, 3, centres, cols, counts);
        const sodnf_place_t *pt = sodnf_places_table(f.places);
        double n[2] = {0, 0};
        for (int p = 0; p < 3; p++)
            for (int i = 0; i < 2; i++)
                if (pt[p].id == f.id[i])
                    n[i] = pt[p].count > 1 ? (double)pt[p].count : 1;
        double c = cos_with_c(n[0], n[1]);
        /* the hand values: 0.40 (B heavy) and 0.05 (A heavy), within 0.06
         * of them for the presentations before a place was made */
        assert_close(c, heavy_b ? 0.40 : 0.05, 0.06);
        sodnf_types_update(t, f.places, f.sol, 0.3);
        assert_int_equal(sodnf_types_of(t, f.id[0]), sodnf_types_of(t, f.id[1]));
        assert_int_equal(sodnf_types_of(t, f.id[2]) == sodnf_types_of(t, f.id[0]), heavy_b);
        assert_int_equal(sodnf_types_count(t), heavy_b ? 1 : 2);
        field_free(&f);
    }
    sodnf_types_destroy(t);
}

static void test_create_refuses_bad_sizes(void **state)
{
    (void)state;
    char err[256];
    assert_null(sodnf_types_create(0, 4, err, sizeof err));
    assert_non_null(strstr(err, "capacity"));
    assert_null(sodnf_types_create(SODNF_PLACES_CAPACITY_MAX + 1, 4, err, sizeof err));
    assert_null(sodnf_types_create(8, 0, err, sizeof err));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_alike_places_are_one_type),
        cmocka_unit_test(test_average_linkage_does_not_chain),
        cmocka_unit_test(test_counts_weigh_the_group),
        cmocka_unit_test(test_create_refuses_bad_sizes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
