/* The tables' writers against their readers (src/offline/csv.c): what one
 * writes, the other reads back, labels with commas and quotes included. */
#include "testutil.h"

#include <stdio.h>
#include <string.h>

#include "sodnf/offline/csv.h"
#include "toolutil.h"

TMPDIR_FIXTURE

static void test_centroids_round_trip(void **state)
{
    (void)state;
    char path[128], err[512];
    snprintf(path, sizeof path, "%s/c.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "# made by a test\n%s\n", SODNF_CENTROIDS_HEADER);
    static const char *labels[] = {"a", "with, comma", "say \"hi\"", ""};
    for (int i = 0; i < 4; i++)
        assert_int_equal(sodnf_centroids_write_row(f, i, 1000 + i, labels[i], i != 2, 10.5 + i,
                                                   10.25 + i, 40 + i, 1.125 * i, 600, i == 2 ? -1 : i, i == 2 ? NAN : 0.25 * i, i == 2 ? NAN : 0.5 * i,
                                                   i == 1 ? NAN : 1.5 * i - 2, i == 3 ? -1 : i % 2),
                         0);
    assert_int_equal(fclose(f), 0);
    sodnf_centroids_t c;
    assert_int_equal(sodnf_centroids_read(path, &c, err, sizeof err), 0);
    assert_int_equal(c.n, 4);
    for (int i = 0; i < 4; i++) {
        assert_int_equal(c.demo_index[i], i);
        assert_int_equal(c.utime[i], 1000 + i);
        assert_string_equal(c.label[i], labels[i]);
        assert_int_equal(c.valid[i], i != 2);
        /* six decimals are written */
        assert_close(c.centre[i], 10.5 + i, 1e-6);
        assert_close(c.weighted[i], 10.25 + i, 1e-6);
        assert_int_equal(c.region_length[i], 40 + i);
        assert_close(c.peak[i], 1.125 * i, 1e-6);
        assert_int_equal(c.field_size[i], 600);
        /* the score (empty: young) and the flag (empty: not said) */
        if (i == 1)
            assert_true(isnan(c.novelty_score[i]));
        else
            assert_close(c.novelty_score[i], 1.5 * i - 2, 1e-6);
        assert_int_equal(c.novel[i], i == 3 ? -1 : i % 2);
    }
    assert_int_equal(c.unscored, 0);
    assert_non_null(strstr(c.comments, "made by a test"));
    sodnf_centroids_free(&c);
    /* a label with control characters is cleaned as it is written: one
     * row, no CR, LF or ESC in it */
    f = fopen(path, "w");
    fprintf(f, "%s\n", SODNF_CENTROIDS_HEADER);
    assert_int_equal(sodnf_centroids_write_row(f, 0, 1, "a\r\nb\x1b[0m", 1, 1, 1, 1, 1, 600, -1, 0.5, NAN, NAN, 0), 0);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(sodnf_centroids_read(path, &c, err, sizeof err), 0);
    assert_int_equal(c.n, 1);
    assert_string_equal(c.label[0], "a??b?[0m");
    sodnf_centroids_free(&c);
    /* indices that repeat or go back: two runs in one table, refused */
    f = fopen(path, "w");
    fprintf(f, "%s\n", SODNF_CENTROIDS_HEADER);
    for (int i = 0; i < 4; i++)
        assert_int_equal(sodnf_centroids_write_row(f, i % 3, 1 + i, "a", 1, 1, 1, 1, 1, 600, -1, 0.5, NAN, NAN, 0), 0);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(sodnf_centroids_read(path, &c, err, sizeof err), -1);
    assert_non_null(strstr(err, "c.csv:5: demonstration index 0 after 2: indices must increase"));
}

/* Tables of the two layouts before still read: V2 (place, novelty,
 * place_distance; no score) and V1 (none of them); a V3 row with a flag
 * that is not 0/1 or a score that is not a number is refused. */
static void test_centroids_older_layouts(void **state)
{
    (void)state;
    char path[128], err[512];
    snprintf(path, sizeof path, "%s/old.csv", dir);
    sodnf_centroids_t c;
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "%s\n0,1,a,1,10.5,10.25,40,1.5,600,3,0.25,0.5\n", SODNF_CENTROIDS_HEADER_V2);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(sodnf_centroids_read(path, &c, err, sizeof err), 0);
    assert_int_equal(c.n, 1);
    assert_int_equal(c.unscored, 1);
    assert_int_equal(c.old, 0);
    assert_int_equal(c.place[0], 3);
    assert_close(c.novelty[0], 0.25, 1e-9);
    assert_true(isnan(c.novelty_score[0]));
    assert_int_equal(c.novel[0], -1);
    sodnf_centroids_free(&c);
    f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "%s\n0,1,a,1,10.5,10.25,40,1.5,600\n", SODNF_CENTROIDS_HEADER_V1);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(sodnf_centroids_read(path, &c, err, sizeof err), 0);
    assert_int_equal(c.old, 1);
    assert_int_equal(c.unscored, 1);
    assert_int_equal(c.place[0], -1);
    assert_true(isnan(c.novelty[0]) && isnan(c.novelty_score[0]));
    sodnf_centroids_free(&c);
    static const char *bad[] = {"0,1,a,1,10.5,10.25,40,1.5,600,3,0.25,0.5,1.0,2",
                                "0,1,a,1,10.5,10.25,40,1.5,600,3,0.25,0.5,x,1",
                                "0,1,a,1,10.5,10.25,40,1.5,600,3,0.25,0.5,inf,1"};
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
        f = fopen(path, "w");
        assert_non_null(f);
        fprintf(f, "%s\n%s\n", SODNF_CENTROIDS_HEADER, bad[k]);
        assert_int_equal(fclose(f), 0);
        assert_int_equal(sodnf_centroids_read(path, &c, err, sizeof err), -1);
        assert_non_null(strstr(err, "novelty_score or novel"));
    }
}

static void test_vectors_round_trip(void **state)
{
    (void)state;
    char path[128], err[512];
    snprintf(path, sizeof path, "%s/v.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    float x[2][5] = {{0.1f, -2.5f, 3e-7f, 1e6f, 0}, {1.0f / 3, -1.0f / 7, 0.5f, 2, -0.0f}};
    assert_int_equal(sodnf_vectors_write_header(f, 5), 0);
    assert_int_equal(sodnf_vectors_write_row(f, "x,y", x[0], 5), 0);
    assert_int_equal(sodnf_vectors_write_row(f, "b", x[1], 5), 0);
    assert_int_equal(fclose(f), 0);
    sodnf_vectors_t v;
    assert_int_equal(sodnf_vectors_read(path, &v, err, sizeof err), 0);
    assert_int_equal(v.n, 2);
    assert_int_equal(v.dim, 5);
    assert_string_equal(v.label[0], "x,y");
    /* %.9g reads back to the same float exactly */
    for (int i = 0; i < 2; i++)
        for (int k = 0; k < 5; k++)
            assert_true(v.x[i * 5 + k] == x[i][k]);
    sodnf_vectors_free(&v);
}

static void test_angles_row(void **state)
{
    (void)state;
    char path[128];
    snprintf(path, sizeof path, "%s/a.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    double th[7] = {0.5, -0.25, 1, 2, 3, 4, 5};
    /* bits 0, 1 and 3: alpha beta eps */
    assert_int_equal(sodnf_angles_write_row(f, 7, 3, 0, th, 11, "ok"), 0);
    /* a rejected frame: no angles, mask 0, the reason */
    assert_int_equal(sodnf_angles_write_row(f, 8, 3, 1, th, 11, "not_tracked"), 0);
    assert_int_equal(fclose(f), 0);
    assert_string_equal(slurp(path), "7,3,right,0.5,-0.25,,2,,,,11,ok\n"
                                     "8,3,left,,,,,,,,0,not_tracked\n");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_centroids_round_trip),
        cmocka_unit_test(test_centroids_older_layouts),
        cmocka_unit_test(test_vectors_round_trip),
        cmocka_unit_test(test_angles_row),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
