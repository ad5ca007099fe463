// sodnf-view, headless: the pictures it writes for a recorded session have
// the size asked for, and the peak it draws is where the centroid message
// says (the white mark on the ring, the brightest neuron of the last field
// column); a damaged log fails clearly.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "cxxtestutil.h"

#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"

// cmocka's macros clash with the C++ library: include it last
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/wait.h>
#include <unistd.h>
extern "C" {
#include <cmocka.h>
}


static void test_replay_snapshots(void **)
{
    std::string sim = dir + "/sim.lcmlog", out = dir + "/out.lcmlog", snap = dir + "/snap";
    assert_int_equal(run(bin("sodnf-sim") + " --out " + sim + " --count 4 2>/dev/null"), 0);
    assert_int_equal(run(bin("sodnfd") + " --replay " + sim + " --out " + out + " --field_every 5 2>/dev/null"), 0);
    assert_int_equal(run(bin("sodnf-view") + " --replay " + out + " --snapshot " + snap +
                         " --every 10 --width 1000 --height 700 2>/dev/null"),
                     0);
    // 40 presentations: pictures after the 10th, 20th, 30th, 40th
    for (int k = 10; k <= 40; k += 10) {
        char p[256];
        std::snprintf(p, sizeof p, "%s/view_%06d.png", snap.c_str(), k);
        cv::Mat img = cv::imread(p);
        assert_false(img.empty());
        assert_int_equal(img.cols, 1000);
        assert_int_equal(img.rows, 700);
    }
    // the centroids, decoded here from the log: the picture checked is the
    // last snapshot whose presentation formed a valid peak (the white mark
    // is drawn for that one only)
    char err[512];
    sodnf_log_reader_t *r = sodnf_log_open(out.c_str(), 0, err, sizeof err);
    assert_non_null(r);
    sodnf_log_event_t ev;
    double cen[64] = {0};
    int ok[64] = {0}, n = 0;
    while (sodnf_log_next(r, &ev, err, sizeof err) > 0)
        if (!std::strcmp(ev.channel, SODNF_MSG_CH_CENTROID)) {
            sodnf_centroid_t m;
            if (sodnf_msg_decode_centroid(ev.data, ev.datalen, &m) == SODNF_MSG_OK) {
                if (m.demo_index >= 0 && m.demo_index < 64) {
                    cen[m.demo_index] = m.centre;
                    ok[m.demo_index] = m.valid;
                }
                n = m.field_size;
                sodnf_centroid_t_decode_cleanup(&m);
            }
        }
    sodnf_log_close(r);
    assert_int_equal(n, 2048); /* the default field */
    int shot = 0;
    for (int k = 10; k <= 40; k += 10)
        if (ok[k - 1])
            shot = k;
    assert_true(shot > 0);
    double centre = cen[shot - 1];
    char sp[256];
    std::snprintf(sp, sizeof sp, "%s/view_%06d.png", snap.c_str(), shot);
    cv::Mat img = cv::imread(sp);
    // the ring panel: right half of the top half
    int W = 1000, H = 700, w2 = W / 2, h2 = H / 2;
    // (its legend takes 76 px at the panel's foot, the label list 120 px
    // at its right; 40 px round the ring for the place labels and indices)
    double cx = w2 + (W - w2 - 120) / 2, cy = 30 + (h2 - 40 - 76) / 2;
    double R = std::min(W - w2 - 120, h2 - 40 - 76) / 2.0 - 40, a = 2 * M_PI * centre / n - M_PI / 2;
    int x = (int)lround(cx + R * cos(a)), y = (int)lround(cy + R * sin(a));
    cv::Vec3b px = img.at<cv::Vec3b>(y, x);
    if (!(px[0] > 240 && px[1] > 240 && px[2] > 240))
        fail_msg("no white peak mark at (%d, %d) for centre %.1f: (%d %d %d)", x, y, centre, px[0], px[1], px[2]);
    // the opposite side of the ring has no mark
    int xo = (int)lround(cx - R * cos(a)), yo = (int)lround(cy - R * sin(a));
    cv::Vec3b po = img.at<cv::Vec3b>(yo, xo);
    assert_false(po[0] > 240 && po[1] > 240 && po[2] > 240);
    // the field's last column: its brightest rows are around the centre
    cv::Rect area(44, 28, w2 - 44 - 46, h2 - 36 - 14); // neuron ticks left, the colour bar right
    int col = area.x + area.width - 2, best = -1, besty = 0;
    for (int yy = area.y; yy < area.y + area.height; yy++) {
        cv::Vec3b q = img.at<cv::Vec3b>(yy, col);
        int s = q[0] + q[1] + q[2];
        if (s > best) {
            best = s;
            besty = yy;
        }
    }
    double neuron = (besty - area.y + 0.5) * n / area.height;
    double d = std::fabs(neuron - centre);
    if (d > n / 2.0)
        d = n - d;
    if (d > 30)
        fail_msg("the field's brightest neuron %.0f is far from the centroid %.1f", neuron, centre);
    // a damaged log is an error
    std::string bad = dir + "/bad.lcmlog";
    assert_int_equal(run("head -c 50000 " + out + " > " + bad + " && printf garbage >> " + bad), 0);
    assert_int_equal(run(bin("sodnf-view") + " --replay " + bad + " --snapshot " + snap + " 2>/dev/null"), 1);
    // no display and no --snapshot: a clear refusal, not a crash
    assert_int_equal(run("DISPLAY= WAYLAND_DISPLAY= " + bin("sodnf-view") + " -u memq:// 2>/dev/null"), 2);
}

// Live and headless, over UDP multicast in a private network namespace:
// it says where it listens, each picture as it writes it, and at the stop
// how many it saw and wrote.
static void test_live_headless_says_what_it_does(void **)
{
    if (run("unshare -n true 2>/dev/null") != 0)
        fail_msg("cannot create a network namespace (unshare -n): run the tests as root");
    std::string sim = dir + "/lsim.lcmlog", out = dir + "/lout.lcmlog", snap = dir + "/live", err = dir + "/v.err";
    assert_int_equal(run(bin("sodnf-sim") + " --out " + sim + " --count 2 2>/dev/null"), 0);
    assert_int_equal(run(bin("sodnfd") + " --replay " + sim + " --out " + out + " 2>/dev/null"), 0);
    const char *slow = std::getenv("SODNF_TEST_SLOW");
    double k = slow ? std::atof(slow) : 1;
    if (!(k >= 1))
        k = 1;
    char cmd[4096];
    std::snprintf(cmd, sizeof cmd,
                  "unshare -n sh -c '{ ip link set lo up && ip route add 224.0.0.0/4 dev lo; } || exit 3; "
                  "%s -u udpm://239.255.76.67:7667?ttl=0 --snapshot %s --every 5 2>%s & V=$!; sleep %.1f; "
                  "lcm-logplayer -s %.1f -l udpm://239.255.76.67:7667?ttl=0 %s >/dev/null 2>&1; sleep %.1f; "
                  "kill -INT $V; wait $V'",
                  bin("sodnf-view").c_str(), snap.c_str(), err.c_str(), k, 40 / k, out.c_str(), 0.5 * k);
    assert_int_equal(run(cmd), 0);
    FILE *f = std::fopen(err.c_str(), "r");
    assert_non_null(f);
    char text[8192];
    size_t n = std::fread(text, 1, sizeof text - 1, f);
    text[n] = 0;
    std::fclose(f);
    std::string want_pic = "sodnf-view: presentation 5: " + snap + "/view_000005.png";
    if (!std::strstr(text, "sodnf-view: listening on udpm://239.255.76.67:7667?ttl=0, a picture every 5") ||
        !std::strstr(text, want_pic.c_str()) ||
        !std::strstr(text, "sodnf-view: stopped on SIGINT: 20 presentations seen, 4 pictures in"))
        fail_msg("sodnf-view live said '%s'", text);
    assert_int_equal(access((snap + "/view_000020.png").c_str(), F_OK), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_replay_snapshots),
        cmocka_unit_test(test_live_headless_says_what_it_does),
    };
    return cmocka_run_group_tests_name("sodnf-view", tests, setup, teardown);
}
