// sodnf-plot: the PNG it writes has the size asked for and shows the points
// where they belong (decoded here with OpenCV), and bad input fails clearly.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cxxtestutil.h"

// cmocka's macros (fail, ...) clash with the C++ library: include it last
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/wait.h>
#include <unistd.h>
extern "C" {
#include <cmocka.h>
}


// the first three colours of the tool's palette (BGR), for the labels in
// sorted order: high, low, mid
static const int kCol[3][3] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}};

static void test_centroid_picture(void **)
{
    std::string csv = dir + "/c.csv", png = dir + "/c.png";
    FILE *f = std::fopen(csv.c_str(), "w");
    std::fprintf(f, "# test\ndemo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n");
    const double centre[3] = {100, 300, 500};
    for (int t = 0; t < 60; t++)
        std::fprintf(f, "%d,%d,%s,1,%.1f,%.1f,44,1.2,600\n", t, t * 1000, t % 3 == 0 ? "low" : t % 3 == 1 ? "mid" : "high",
                     centre[t % 3] + (t % 5) - 2, centre[t % 3]);
    std::fclose(f);
    assert_int_equal(run(bin("sodnf-plot") + " centroids " + csv + " -o " + png + " --width 640 --height 360 2>/dev/null"), 0);
    cv::Mat img = cv::imread(png);
    assert_false(img.empty());
    assert_int_equal(img.cols, 640);
    assert_int_equal(img.rows, 360);
    // mean row of each label's colour inside the plotting area (the legend
    // is to the right of x = 640 - 146): higher positions are higher up
    double rows[3] = {0, 0, 0};
    int counts[3] = {0, 0, 0};
    for (int y = 0; y < img.rows; y++)
        for (int x = 0; x < img.cols - 146; x++) {
            cv::Vec3b p = img.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 3; k++)
                if (std::abs(p[0] - kCol[k][0]) < 8 && std::abs(p[1] - kCol[k][1]) < 8 && std::abs(p[2] - kCol[k][2]) < 8) {
                    rows[k] += y;
                    counts[k]++;
                }
        }
    for (int k = 0; k < 3; k++) {
        assert_true(counts[k] >= 20); // 20 points each, a few pixels per point
        rows[k] /= counts[k];
    }
    // low (100) lowest, then mid (300), then high (500)
    assert_true(rows[1] > rows[2] && rows[2] > rows[0]);
    // and in proportion: the plotting area is rows 34..313 for the ring
    // and a margin of 8 % past both ends (-48..648: the seam shown)
    const double sorted_centre[3] = {centre[2], centre[0], centre[1]};
    for (int k = 0; k < 3; k++) {
        double expect = 34 + (1 - (sorted_centre[k] + 48) / 696.0) * (360 - 34 - 46 - 1);
        assert_true(std::fabs(rows[k] - expect) < 4);
    }
    // a label at 595, next to the seam, is drawn there and again past 0
    // (at -5): its colour in the top and in the bottom margin
    f = std::fopen(csv.c_str(), "w");
    std::fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n");
    for (int t = 0; t < 30; t++)
        std::fprintf(f, "%d,%d,seam,1,595,595,44,1.2,600\n", t, t * 1000);
    std::fclose(f);
    assert_int_equal(run(bin("sodnf-plot") + " centroids " + csv + " -o " + png + " --width 640 --height 360 2>/dev/null"), 0);
    img = cv::imread(png);
    int top = 0, bottom = 0;
    for (int y = 0; y < img.rows; y++)
        for (int x = 0; x < img.cols - 146; x++) {
            cv::Vec3b p = img.at<cv::Vec3b>(y, x);
            if (std::abs(p[0] - kCol[0][0]) < 8 && std::abs(p[1] - kCol[0][1]) < 8 && std::abs(p[2] - kCol[0][2]) < 8)
                (y < 180 ? top : bottom)++;
        }
    assert_true(top >= 20 && bottom >= 20);
    // --names: the legend shows the names (the picture differs there, the
    // plot does not); a names file that cannot be read is refused
    std::string names = dir + "/names.csv", named = dir + "/named.png";
    f = std::fopen(names.c_str(), "w");
    std::fprintf(f, "seam,the one next to the seam\n");
    std::fclose(f);
    assert_int_equal(run(bin("sodnf-plot") + " centroids " + csv + " -o " + named + " --names " + names +
                         " --width 640 --height 360 2>/dev/null"),
                     0);
    cv::Mat img2 = cv::imread(named);
    assert_false(img2.empty());
    int legend_diff = 0;
    for (int y = 0; y < img.rows; y++)
        for (int x = img.cols - 120; x < img.cols; x++)
            legend_diff += img.at<cv::Vec3b>(y, x) != img2.at<cv::Vec3b>(y, x);
    assert_true(legend_diff > 20);
    assert_int_not_equal(run(bin("sodnf-plot") + " centroids " + csv + " -o " + named + " --names " + dir +
                             "/no-such.csv 2>/dev/null"),
                         0);
    // OUT.svg: the same picture as vectors: one disc per presentation at
    // the seam (30) and again past it (30), the named legend, the seam said
    std::string svg = dir + "/c.svg";
    assert_int_equal(run(bin("sodnf-plot") + " centroids " + csv + " -o " + svg + " --names " + names + " 2>/dev/null"), 0);
    f = std::fopen(svg.c_str(), "r");
    assert_non_null(f);
    std::string t;
    char chunk[4096];
    size_t got;
    while ((got = std::fread(chunk, 1, sizeof chunk, f)) > 0)
        t.append(chunk, got);
    std::fclose(f);
    assert_int_equal(t.compare(0, 5, "<?xml"), 0);
    assert_true(t.find("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"1000\" height=\"500\"") != std::string::npos);
    assert_true(t.find(">the one next to the seam</text>") != std::string::npos);
    assert_true(t.find("ring seam: 0 = 600") != std::string::npos);
    assert_true(t.size() > 8 && t.compare(t.size() - 7, 7, "</svg>\n") == 0);
    size_t discs = 0;
    for (size_t at = t.find("<circle"); at != std::string::npos; at = t.find("<circle", at + 1))
        discs++;
    assert_true(discs >= 60); // 30 presentations, each twice, and the legend's
    // the field's heat map stays a raster
    assert_int_not_equal(run(bin("sodnf-plot") + " field x.lcmlog -o " + svg + " 2>/dev/null"), 0);
}

// An unlabelled table is drawn by the daemon's places: place 0 (the
// palette's first colour) low, place 1 (the second) high; the groups
// picture draws them too, where before it refused.
static void test_unlabelled_drawn_by_place(void **)
{
    std::string csv = dir + "/u.csv", png = dir + "/u.png", gpng = dir + "/g.png";
    FILE *f = std::fopen(csv.c_str(), "w");
    std::fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size,"
                    "place,novelty,place_distance\n");
    for (int t = 0; t < 60; t++)
        std::fprintf(f, "%d,%d,,1,%.1f,%.1f,44,1.2,600,%d,0.1,0.2\n", t, t * 1000, t % 2 ? 450.0 + t % 3 : 120.0 - t % 3,
                     t % 2 ? 450.0 : 120.0, t % 2);
    std::fclose(f);
    assert_int_equal(run(bin("sodnf-plot") + " centroids " + csv + " -o " + png + " --width 640 --height 360 2>/dev/null"), 0);
    cv::Mat img = cv::imread(png);
    assert_false(img.empty());
    double rows[2] = {0, 0};
    int counts[2] = {0, 0};
    for (int y = 0; y < img.rows; y++)
        for (int x = 0; x < img.cols - 146; x++) {
            cv::Vec3b p = img.at<cv::Vec3b>(y, x);
            for (int k = 0; k < 2; k++)
                if (std::abs(p[0] - kCol[k][0]) < 8 && std::abs(p[1] - kCol[k][1]) < 8 && std::abs(p[2] - kCol[k][2]) < 8) {
                    rows[k] += y;
                    counts[k]++;
                }
        }
    assert_true(counts[0] >= 20 && counts[1] >= 20);
    assert_true(rows[0] / counts[0] > rows[1] / counts[1]); // place 0 at 120 lies lower
    assert_int_equal(run(bin("sodnf-plot") + " groups " + csv + " -o " + gpng + " 2>/dev/null"), 0);
    assert_false(cv::imread(gpng).empty());
}

static void test_bad_input_fails_clearly(void **)
{
    std::string empty = dir + "/empty.csv", bad = dir + "/bad.csv", err = dir + "/err.txt";
    std::fclose(std::fopen(empty.c_str(), "w"));
    FILE *f = std::fopen(bad.c_str(), "w");
    std::fprintf(f, "demo_index,utime,label,valid,centre,weighted_centroid,region_length,peak,field_size\n1,2,x,1,abc,1,1,1,600\n");
    std::fclose(f);
    assert_int_equal(run(bin("sodnf-plot") + " centroids " + empty + " -o " + dir + "/x.png 2>" + err), 1);
    assert_int_equal(run("grep -q 'empty' " + err), 0);
    assert_int_equal(run(bin("sodnf-plot") + " centroids " + bad + " -o " + dir + "/x.png 2>" + err), 1);
    assert_int_equal(run("grep -q 'bad.csv:2' " + err), 0);
    assert_int_equal(run(bin("sodnf-plot") + " centroids /nonexistent.csv -o " + dir + "/x.png 2>/dev/null"), 1);
    assert_int_equal(run(bin("sodnf-plot") + " pie " + empty + " -o " + dir + "/x.png 2>/dev/null"), 2);
    assert_int_equal(run(bin("sodnf-plot") + " centroids " + empty + " 2>/dev/null"), 2); // no -o
}

int main()
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_centroid_picture),
        cmocka_unit_test(test_unlabelled_drawn_by_place),
        cmocka_unit_test(test_bad_input_fails_clearly),
    };
    return cmocka_run_group_tests_name("sodnf-plot", tests, setup, teardown);
}
