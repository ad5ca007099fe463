// sodnf-view: the field, live.
//
//   sodnf-view [-u URL]                       a window on the daemon's channels
//   sodnf-view [-u URL] --snapshot DIR        headless: PNGs instead of a window
//   sodnf-view --replay OUT.lcmlog --snapshot DIR [--every N]
//
// Four panels: the field activation u over the snapshots the daemon sends
// (a scrolling heat map, neurons down, time to the right); the centroid of
// every presentation on the ring, coloured by label, with each label's
// dispersion arc (its central half, as the grouping analysis reads it) and
// the last centroid marked white; the followed arm as a stick figure (front
// view, forward kinematics of its 7 angles) with the angles; the status
// counters (frames accepted and rejected by reason, presentations, the
// checkpoint's age). The viewer never slows learning: the daemon limits the
// field channel's rate (field_max_rate), and the viewer's subscriptions
// have small queues, so what it cannot draw in time is dropped, not queued.
// Keys in the window: space pauses, s saves a PNG, q or Esc quits.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include <poll.h>
#include <sys/stat.h>

#include <opencv2/core.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli.h"
#include "palette.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/offline/csv.h"
#include "sodnf/offline/kin.h"
#include "sodnf/outfile.h"
#include "sodnf_prediction_t.h"

namespace {

const char usage[] =
    "usage: sodnf-view [-u URL] [--snapshot DIR [--every N]]       live\n"
    "       sodnf-view --replay OUT.lcmlog --snapshot DIR [--every N]\n"
    "  -u URL               LCM URL (else $LCM_DEFAULT_URL, else LCM's default)\n"
    "  --replay LOG         draw a recorded session (the daemon's --out log)\n"
    "  --snapshot DIR       write DIR/view_NNNNNN.png instead of opening a window\n"
    "  --every N            a snapshot after every N presentations (default 1)\n"
    "  --width W --height H picture size (default 1200 x 800)\n"
    "  --history N          presentations kept on the ring (default 600)\n"
    "  --names FILE         'label,name' lines: the label list shows names (sodnf-sim --maps)\n"
    "  --field_channel CH --centroid_channel CH --angles_channel CH --status_channel CH\n"
    "  --places_channel CH  (default SODNF_PLACES: the daemon's place table, drawn on the ring)\n"
    "  --prediction_channel CH  (default SODNF_PREDICTION: the place predicted while a movement\n"
    "                       is under way, lit on the ring)\n"
    "  keys in the window: space pause, s save a PNG, q or Esc quit\n";


struct Centroid {
    long index;
    double centre;
    bool valid;
    int label;
    int place;
    double novelty, place_distance, novelty_score;
    bool novel;
};

struct Place {
    int id;
    double centre, width;
    long count;
    bool active;
    int type; /* the movement type the daemon reads it as (a place id) */
};

struct View {
    int W = 1200, H = 800, history = 600;
    int n_som = 0;
    std::deque<std::vector<float>> field; // the last snapshots
    std::deque<Centroid> cens;
    std::map<std::string, int> labels;
    std::vector<std::string> label_names;
    sodnf_labelmap_t names{}; // --names: label -> the name the list shows (freed by ~View)
    // each arm's latest angles ([0] right, [1] left: one message per arm)
    double theta[2][7] = {{0}};
    unsigned mask[2] = {0, 0};
    bool have_arm[2] = {false, false};
    std::string reject[2];
    // status
    long frames = 0, accepted = 0, rejected = 0, demos = 0, presentations = 0, bad = 0, checkpoints = 0;
    long run_frames = 0, run_presentations = 0; // this run's own: a resumed daemon's totals hold earlier runs
    int64_t status_utime = 0, checkpoint_utime = 0;
    std::vector<std::pair<std::string, long>> reasons;
    long presented = 0;
    int64_t last_centroid_utime = 0; // the utime of the last centroid's demonstration
    std::vector<Place> places; // the daemon's last place table
    // the latest partial read of a movement under way (prediction_t); it
    // stands until the movement's centroid arrives
    int pred_place = -1;
    double pred_conf = 0, pred_elapsed = 0, pred_share = 0;
    int64_t pred_index = -1;
    double peak_width = 0;
    bool have_status = false;
    // what an empty panel says it waits for (the channels, set in main)
    std::string wait_field, wait_ring, wait_arm, wait_status;
    View() = default;
    View(const View &) = delete;
    View &operator=(const View &) = delete;
    ~View() { sodnf_labelmap_free(&names); } // on every way out of main
};

int label_of(View &v, const std::string &l)
{
    auto it = v.labels.find(l);
    if (it != v.labels.end())
        return it->second;
    int k = (int)v.label_names.size();
    v.labels[l] = k;
    v.label_names.push_back(l);
    return k;
}

void text(cv::Mat &img, const std::string &s, cv::Point p, double scale = 0.45,
          cv::Scalar c = {230, 230, 230})
{
    cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
}

// where neuron position x of n sits on the ring panel
cv::Point ring_point(cv::Point centre, double radius, double x, int n)
{
    double a = 2 * M_PI * x / n - M_PI / 2;
    return {(int)lround(centre.x + radius * cos(a)), (int)lround(centre.y + radius * sin(a))};
}

void draw_field(const View &v, cv::Mat &img, cv::Rect r)
{
    text(img, "field u over the snapshots (neurons down, time right)", {r.x + 8, r.y + 18});
    // left: neuron ticks; right: the colour bar of u
    cv::Rect area(r.x + 44, r.y + 28, r.width - 44 - 46, r.height - 36 - 14);
    cv::rectangle(img, area, {80, 80, 80});
    if (v.field.empty() || v.n_som <= 0) {
        text(img, v.wait_field, {area.x + 10, area.y + area.height / 2}, 0.42, {150, 150, 150});
        return;
    }
    float lo = -1, hi = 1;
    for (auto &c : v.field)
        for (float x : c) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
    int ncol = (int)v.field.size();
    cv::Mat heat(v.n_som, ncol, CV_8UC1);
    for (int c = 0; c < ncol; c++)
        for (int i = 0; i < v.n_som; i++) {
            float x = v.field[c][i];
            heat.at<uint8_t>(i, c) = (uint8_t)lround(255 * (x - lo) / (hi - lo > 1e-9 ? hi - lo : 1));
        }
    cv::Mat col, big;
    cv::applyColorMap(heat, col, cv::COLORMAP_INFERNO);
    cv::resize(col, big, area.size(), 0, 0, cv::INTER_NEAREST);
    big.copyTo(img(area));
    char buf[96];
    for (int q = 0; q <= 4; q++) { // neuron index at 0, 1/4, ..., n
        int i = q * v.n_som / 4, y = area.y + (int)lround((double)q / 4 * (area.height - 1));
        cv::line(img, {area.x - 5, y}, {area.x - 1, y}, {200, 200, 200});
        std::snprintf(buf, sizeof buf, "%d", i);
        text(img, buf, {r.x + 4, y + 4}, 0.35);
    }
    // the colour bar: u from lo (bottom) to hi (top)
    cv::Rect bar(area.x + area.width + 8, area.y, 10, area.height);
    cv::Mat ramp(bar.height, 1, CV_8UC1), rc;
    for (int y = 0; y < bar.height; y++)
        ramp.at<uint8_t>(y, 0) = (uint8_t)lround(255.0 * (bar.height - 1 - y) / std::max(1, bar.height - 1));
    cv::applyColorMap(ramp, rc, cv::COLORMAP_INFERNO);
    cv::Mat rb;
    cv::resize(rc, rb, bar.size(), 0, 0, cv::INTER_NEAREST);
    rb.copyTo(img(bar));
    std::snprintf(buf, sizeof buf, "%.1f", hi);
    text(img, buf, {bar.x - 2, bar.y - 3}, 0.33);
    std::snprintf(buf, sizeof buf, "%.1f", lo);
    text(img, buf, {bar.x - 2, bar.y + bar.height + 11}, 0.33);
    text(img, "u", {bar.x + 13, bar.y + bar.height / 2}, 0.4);
    std::snprintf(buf, sizeof buf, "u from %.2f to %.2f, %d snapshots (one column each), %d neurons", lo, hi, ncol,
                  v.n_som);
    text(img, buf, {r.x + 8, r.y + r.height - 2}, 0.4);
}

void draw_ring(const View &v, cv::Mat &img, cv::Rect r)
{
    text(img, "the ring of neurons (0 at the top, clockwise): centroids by label", {r.x + 8, r.y + 18});
    if (v.cens.empty())
        text(img, v.wait_ring, {r.x + 8, r.y + 40}, 0.42, {150, 150, 150});
    // what every mark is, in the panel's lower left
    {
        int ly = r.y + r.height - 76, lx = r.x + 8;
        cv::circle(img, {lx + 4, ly}, 2, sodnf_colour(0), -1);
        text(img, "a centroid, coloured by label: older ones further in", {lx + 12, ly + 4}, 0.36);
        cv::circle(img, {lx + 4, ly + 14}, 5, {255, 255, 255}, -1, cv::LINE_AA);
        text(img, "the last presentation's peak", {lx + 12, ly + 18}, 0.36);
        cv::line(img, {lx, ly + 28}, {lx + 8, ly + 28}, sodnf_colour(1), 3);
        text(img, "outer arcs: each label's central half (quartiles)", {lx + 12, ly + 32}, 0.36);
        cv::line(img, {lx + 4, ly + 38}, {lx + 4, ly + 46}, sodnf_colour(2), 2);
        text(img, "Pn: the daemon's places, tick and spread, named and coloured by type (grey: dormant)", {lx + 12, ly + 46},
             0.36);
    }
    if (v.n_som <= 0)
        return;
    // the label list at the right; the ring centred in what is left,
    // above the legend (76 px at the panel's foot)
    std::vector<std::pair<std::string, int>> shown;
    for (size_t i = 0; i < v.label_names.size(); i++) {
        const char *nm = v.names.n ? sodnf_labelmap_get(&v.names, v.label_names[i].c_str()) : nullptr;
        shown.emplace_back(nm ? nm : v.label_names[i], (int)i);
    }
    std::sort(shown.begin(), shown.end());
    // a fixed width (the ring's place does not move as labels arrive):
    // 120 px, a third of the panel with --names
    int listw = v.names.n ? r.width / 3 : 120;
    cv::Point c(r.x + (r.width - listw) / 2, r.y + 30 + (r.height - 40 - 76) / 2);
    // room round the ring for the place labels and the neuron indices
    // (R + 36 at most): none of them reaches the legend
    double R = std::max(20.0, std::min(r.width - listw, r.height - 40 - 76) / 2.0 - 40);
    cv::circle(img, c, (int)R, {90, 90, 90}, 1, cv::LINE_AA);
    for (int q = 0; q < 4; q++) { // neuron indices round the ring
        char nb[16];
        std::snprintf(nb, sizeof nb, "%d", q * v.n_som / 4);
        cv::Point t = ring_point(c, R + 36, q * v.n_som / 4.0, v.n_som);
        text(img, nb, {t.x - 12, t.y + 4}, 0.33, {150, 150, 150});
    }
    // each label's dispersion arc: the central half of its last centroids
    std::map<int, std::vector<double>> by;
    for (auto &x : v.cens)
        if (x.valid && x.label >= 0)
            by[x.label].push_back(x.centre);
    for (auto &kv : by) {
        auto &xs = kv.second;
        double sx = 0, sy = 0;
        for (double x : xs) {
            sx += cos(2 * M_PI * x / v.n_som);
            sy += sin(2 * M_PI * x / v.n_som);
        }
        double mean = atan2(sy, sx) * v.n_som / (2 * M_PI);
        std::vector<double> d;
        for (double x : xs) {
            double e = std::fmod(x - mean + 1.5 * v.n_som, (double)v.n_som) - 0.5 * v.n_som;
            d.push_back(e);
        }
        std::sort(d.begin(), d.end());
        double q1 = d[d.size() / 4], q3 = d[(3 * d.size()) / 4];
        cv::Scalar col = sodnf_colour(kv.first);
        double rr = R + 10 + 5 * (kv.first % 4);
        for (double e = q1; e <= q3; e += 0.5)
            cv::circle(img, ring_point(c, rr, mean + e, v.n_som), 2, col, -1);
    }
    // the daemon's places: a tick outside the ring at each centre, the id
    // of its movement type (what the centroids say: places joined into one
    // type share it and its colour), and an arc of +- its spread; dormant
    // places (not seen lately) grey
    std::vector<cv::Point> drawn;
    for (auto &pl : v.places) {
        cv::Scalar col = pl.active ? sodnf_colour(pl.type) : cv::Scalar(120, 120, 120);
        double half = std::max(2.0, pl.width);
        for (double e = -half; e <= half; e += 0.5)
            cv::circle(img, ring_point(c, R + 4, pl.centre + e, v.n_som), 1, col, -1);
        cv::line(img, ring_point(c, R - 4, pl.centre, v.n_som), ring_point(c, R + 8, pl.centre, v.n_som), col, 2,
                 cv::LINE_AA);
        // the id outside the tick; a label that would overlap one drawn
        // already steps further out (nearby places: P10, P14, P15)
        cv::Point t;
        for (int step = 0; step < 4; step++) {
            t = ring_point(c, R + 22 + 11 * step, pl.centre, v.n_som);
            bool clash = false;
            for (auto &q : drawn)
                clash |= std::abs(q.x - t.x) < 26 && std::abs(q.y - t.y) < 12;
            if (!clash)
                break;
        }
        drawn.push_back(t);
        text(img, "P" + std::to_string(pl.type), {t.x - 8, t.y + 4}, 0.38, col);
        // the place predicted for the movement under way: lit (a ring
        // round its tick) until that movement's centroid arrives
        bool pending = v.pred_place == pl.type &&
                       (v.cens.empty() || v.pred_index > (int64_t)v.cens.back().index);
        if (pending) {
            cv::circle(img, ring_point(c, R + 2, pl.centre, v.n_som), 9, col, 2, cv::LINE_AA);
            char buf[96];
            std::snprintf(buf, sizeof buf, "under way: P%d (match %.2f, %.1f s in, ~%.0f %% done)", pl.type, v.pred_conf,
                          v.pred_elapsed, 100 * v.pred_share);
            text(img, buf, {r.x + 8, r.y + r.height - 10}, 0.4, col);
        }
    }
    // every centroid, the later ones further in
    int n = (int)v.cens.size(), k = 0;
    for (auto &x : v.cens) {
        double rr = R - 8 - 0.6 * (R - 30) * (n > 1 ? (double)(n - 1 - k) / (n - 1) : 0);
        k++;
        if (!x.valid)
            continue;
        cv::circle(img, ring_point(c, rr, x.centre, v.n_som), 2,
                   x.label >= 0 ? sodnf_colour(x.label) : cv::Scalar(150, 150, 150), -1);
    }
    if (!v.cens.empty()) {
        const Centroid &last = v.cens.back();
        if (last.valid) // the last presentation's peak: white, on the ring itself
            cv::circle(img, ring_point(c, R, last.centre, v.n_som), 7, {255, 255, 255}, -1, cv::LINE_AA);
        char buf[192], where[48];
        if (last.place >= 0)
            std::snprintf(where, sizeof where, "place P%d", last.place);
        else
            std::snprintf(where, sizeof where, "no place");
        char nov[40];
        if (std::isnan(last.novelty_score))
            std::snprintf(nov, sizeof nov, "%s (raw %.3f)", last.novel ? "new: young field" : "novelty -",
                          last.novelty);
        else
            std::snprintf(nov, sizeof nov, "%s: score %.1f", last.novel ? "NEW" : "known", last.novelty_score);
        std::snprintf(buf, sizeof buf, "presentation %ld: %s %.1f, %s, %s", last.index,
                      last.valid ? "centre" : "no valid peak", last.centre, where, nov);
        text(img, buf, {r.x + 8, r.y + r.height - 2}, 0.4);
    }
    // the labels sorted (each in its own colour, its index in order of
    // first appearance as every picture has it), named with --names
    int y = r.y + 40;
    for (size_t i = 0; i < shown.size() && i < 16; i++, y += 16) {
        char safe[64];
        text(img, sodnf_text_safe(shown[i].first.c_str(), safe, sizeof safe), {r.x + r.width - listw + 4, y}, 0.4,
             sodnf_colour(shown[i].second));
    }
}

void draw_arm(const View &v, cv::Mat &img, cv::Rect r)
{
    text(img, "the followed arms (front view) and their angles", {r.x + 8, r.y + 18});
    if (!v.have_arm[0] && !v.have_arm[1]) {
        text(img, v.wait_arm, {r.x + 8, r.y + 44}, 0.42, {150, 150, 150});
        if (!v.reject[0].empty() || !v.reject[1].empty())
            text(img, "arms seen but not read: " + v.reject[0] + (v.reject[1].empty() ? "" : " / " + v.reject[1]),
                 {r.x + 8, r.y + 64}, 0.42, {80, 80, 255});
        return;
    }
    sodnf_kin_body_t b;
    sodnf_kin_body_default(&b);
    sodnf_arm_points_t p;
    // an arm not (yet) read hangs
    static const double hang[7] = {0, 0, 0, 0.1, 0, 0, 0};
    sodnf_kin_pose_both(&b, v.have_arm[0] ? v.theta[0] : hang, v.have_arm[1] ? v.theta[1] : hang,
                        SODNF_JOINT_SET_KINECT_V2, &p);
    const sodnf_joint_set_t *set = sodnf_joints_get(SODNF_JOINT_SET_KINECT_V2);
    // camera x, y around the spine, 400 px per metre
    const double *base = p.position[set->arm[0].spine_shoulder];
    cv::Point c0(r.x + r.width / 3, r.y + r.height / 3);
    auto P = [&](int j) {
        return cv::Point((int)lround(c0.x + 400 * (p.position[j][0] - base[0])),
                         (int)lround(c0.y - 400 * (p.position[j][1] - base[1])));
    };
    const sodnf_joints_arm_t *J = &set->arm[0];
    cv::line(img, P(J->spine_mid), P(J->spine_shoulder), {160, 160, 160}, 3, cv::LINE_AA);
    static const cv::Scalar colour[2] = {{80, 220, 80}, {230, 160, 60}}; // right green, left blue
    for (int s = 0; s < 2; s++) {
        const sodnf_joints_arm_t *A = &set->arm[s];
        cv::line(img, P(J->spine_shoulder), P(A->shoulder), {160, 160, 160}, 3, cv::LINE_AA);
        int chain[] = {A->shoulder, A->elbow, A->wrist, A->hand};
        cv::Scalar c = v.have_arm[s] ? colour[s] : cv::Scalar(110, 110, 110);
        for (int i = 0; i + 1 < 4; i++)
            cv::line(img, P(chain[i]), P(chain[i + 1]), c, 4, cv::LINE_AA);
        for (int j : chain)
            cv::circle(img, P(j), 5, {255, 255, 255}, -1, cv::LINE_AA);
    }
    static const char *names[7] = {"alpha", "beta", "gamma", "eps", "rho", "phi", "psi"};
    static const char *arm_name[2] = {"right", "left"};
    for (int s = 0; s < 2; s++) {
        int x = r.x + r.width / 2 + 60 + s * (r.width / 5);
        text(img, arm_name[s], {x, r.y + 40}, 0.45, colour[s]);
        for (int k = 0; k < 7; k++) {
            char buf[64];
            if (v.have_arm[s] && v.mask[s] >> k & 1)
                std::snprintf(buf, sizeof buf, "%-5s %6.1f", names[k], v.theta[s][k] * 180 / M_PI);
            else
                std::snprintf(buf, sizeof buf, "%-5s      -", names[k]);
            text(img, buf, {x, r.y + 60 + 20 * k}, 0.42);
        }
    }
    text(img, "degrees; grey: an arm not read", {r.x + r.width / 2 + 60, r.y + 60 + 20 * 7 + 4}, 0.38);
    std::string why;
    for (int s = 0; s < 2; s++)
        if (!v.reject[s].empty())
            why += std::string(why.empty() ? "" : ", ") + arm_name[s] + " arm: " + v.reject[s];
    if (!why.empty())
        text(img, "last frame not read: " + why, {r.x + 8, r.y + r.height - 8}, 0.45, {80, 80, 255});
}

void draw_status(const View &v, cv::Mat &img, cv::Rect r)
{
    text(img, "status", {r.x + 8, r.y + 18});
    char buf[160];
    int y = r.y + 44;
    if (!v.have_status && v.cens.empty()) {
        text(img, v.wait_status, {r.x + 12, y}, 0.42, {150, 150, 150});
        return;
    }
    auto line = [&](const char *s) {
        text(img, s, {r.x + 12, y}, 0.45);
        y += 19;
    };
    // presentations from the centroids (as current as the picture); the
    // rest is the daemon's last status message, whose age is said
    long pres = v.cens.empty() ? v.presentations : std::max(v.presentations, v.cens.back().index + 1);
    std::snprintf(buf, sizeof buf, "presentations %ld (the last: its centroid, left)", pres);
    line(buf);
    double age = v.cens.empty() || !v.status_utime ? 0 : (double)(v.last_centroid_utime - v.status_utime) * 1e-6;
    std::snprintf(buf, sizeof buf, "as of the daemon's status %.1f s before that presentation:", age > 0 ? age : 0.0);
    line(buf);
    std::snprintf(buf, sizeof buf, "frames %ld: accepted %ld, rejected %ld", v.frames, v.accepted, v.rejected);
    line(buf);
    std::snprintf(buf, sizeof buf, "demonstrations %ld", std::max(v.demos, pres));
    line(buf);
    if (v.run_frames != v.frames || v.run_presentations != v.presentations) {
        std::snprintf(buf, sizeof buf, "this run: frames %ld, presentations %ld (the rest: the checkpoint's)",
                      v.run_frames, v.run_presentations);
        line(buf);
    }
    std::snprintf(buf, sizeof buf, "bad messages %ld", v.bad);
    line(buf);
    if (v.checkpoints > 0)
        std::snprintf(buf, sizeof buf, "checkpoints %ld, the last %.1f s before this status", v.checkpoints,
                      (double)(v.status_utime - v.checkpoint_utime) * 1e-6);
    else
        std::snprintf(buf, sizeof buf, "no checkpoint written yet");
    line(buf);
    for (auto &kv : v.reasons) {
        if (kv.second == 0)
            continue;
        char safe[64];
        std::snprintf(buf, sizeof buf, "  %-22s %ld", sodnf_text_safe(kv.first.c_str(), safe, sizeof safe),
                      kv.second);
        line(buf);
        if (y > r.y + r.height - 10)
            break;
    }
}

cv::Mat render(const View &v)
{
    cv::Mat img(v.H, v.W, CV_8UC3, cv::Scalar(24, 24, 24));
    int w2 = v.W / 2, h2 = v.H / 2;
    draw_field(v, img, {0, 0, w2, h2});
    draw_ring(v, img, {w2, 0, v.W - w2, h2});
    draw_arm(v, img, {0, h2, w2, v.H - h2});
    draw_status(v, img, {w2, h2, v.W - w2, v.H - h2});
    cv::line(img, {w2, 0}, {w2, v.H}, {60, 60, 60});
    cv::line(img, {0, h2}, {v.W, h2}, {60, 60, 60});
    return img;
}

struct Channels {
    const char *field = SODNF_MSG_CH_FIELD, *centroid = SODNF_MSG_CH_CENTROID, *angles = SODNF_MSG_CH_ANGLES,
               *status = SODNF_MSG_CH_STATUS, *places = SODNF_MSG_CH_PLACES,
               *prediction = SODNF_MSG_CH_PREDICTION;
};

// One message into the view. Returns 1 for a centroid (a presentation).
int take(View &v, const Channels &ch, const char *channel, const void *data, int len)
{
    if (!std::strcmp(channel, ch.field)) {
        sodnf_field_t m;
        if (sodnf_msg_decode_field(data, len, &m) != SODNF_MSG_OK)
            return 0;
        if (m.field_size > 0 && m.field_size <= 1 << 16) {
            if (v.n_som != m.field_size)
                v.field.clear();
            v.n_som = m.field_size;
            v.field.emplace_back(m.u, m.u + m.field_size);
            while ((int)v.field.size() > 300)
                v.field.pop_front();
        }
        sodnf_field_t_decode_cleanup(&m);
    } else if (!std::strcmp(channel, ch.centroid)) {
        sodnf_centroid_t m;
        if (sodnf_msg_decode_centroid_any(data, len, &m, nullptr) != SODNF_MSG_OK)
            return 0;
        if (m.field_size > 0)
            v.n_som = m.field_size;
        std::string l = m.label ? m.label : "";
        v.cens.push_back({(long)m.demo_index, m.centre, m.valid != 0, l.empty() ? -1 : label_of(v, l), (int)m.place,
                          m.novelty, m.place_distance, m.novelty_score, m.novel != 0});
        v.last_centroid_utime = m.utime;
        while ((int)v.cens.size() > v.history)
            v.cens.pop_front();
        sodnf_centroid_t_decode_cleanup(&m);
        v.presented++;
        return 1;
    } else if (!std::strcmp(channel, ch.prediction)) {
        sodnf_prediction_t m;
        if (sodnf_msg_decode_prediction(data, len, &m) != SODNF_MSG_OK)
            return 0;
        v.pred_place = m.place;
        v.pred_conf = m.confidence;
        v.pred_elapsed = m.elapsed;
        v.pred_share = m.share;
        v.pred_index = m.demo_index;
        sodnf_prediction_t_decode_cleanup(&m);
    } else if (!std::strcmp(channel, ch.places)) {
        sodnf_place_table_t m;
        if (sodnf_msg_decode_places(data, len, &m) != SODNF_MSG_OK)
            return 0;
        v.places.clear();
        for (int i = 0; i < m.num_places; i++)
            v.places.push_back({(int)m.id[i], m.centre[i], m.width[i], (long)m.count[i], m.active[i] != 0, (int)m.type[i]});
        v.peak_width = m.peak_width;
        sodnf_place_table_t_decode_cleanup(&m);
    } else if (!std::strcmp(channel, ch.angles)) {
        sodnf_arm_angles_t m;
        if (sodnf_msg_decode_angles(data, len, &m) != SODNF_MSG_OK)
            return 0;
        int s = m.side == SODNF_ARM_ANGLES_T_LEFT ? 1 : 0;
        if (m.reject == 0) {
            std::memcpy(v.theta[s], m.theta, sizeof v.theta[s]);
            v.mask[s] = (uint8_t)m.valid_mask;
            v.have_arm[s] = true;
            v.reject[s].clear();
        } else
            v.reject[s] = m.reject_name ? m.reject_name : "?";
        sodnf_arm_angles_t_decode_cleanup(&m);
    } else if (!std::strcmp(channel, ch.status)) {
        sodnf_status_t m;
        if (sodnf_msg_decode_status(data, len, &m) != SODNF_MSG_OK)
            return 0;
        v.frames = (long)m.frames_received;
        v.accepted = (long)m.frames_accepted;
        v.rejected = (long)m.frames_rejected;
        v.demos = (long)m.demonstrations;
        v.presentations = (long)m.presentations;
        v.run_frames = (long)m.run_frames_received;
        v.run_presentations = (long)m.run_presentations;
        v.bad = (long)m.bad_messages;
        v.checkpoints = (long)m.checkpoints;
        v.checkpoint_utime = m.checkpoint_utime;
        v.status_utime = m.utime;
        v.have_status = true;
        v.reasons.clear();
        for (int i = 0; i < m.num_reasons && i < 32; i++)
            v.reasons.emplace_back(m.reason_name[i] ? m.reason_name[i] : "?", (long)m.reason_count[i]);
        sodnf_status_t_decode_cleanup(&m);
    }
    return 0;
}

int save_png(const View &v, const std::string &dir, long n, std::string *path_out = nullptr)
{
    char p[SODNF_PATH_MAX];
    std::snprintf(p, sizeof p, "%s/view_%06ld.png", dir.c_str(), n);
    sodnf_outfile_t of;
    char err[SODNF_PATH_MAX + 256];
    if (sodnf_outfile_begin(&of, p, nullptr, 0, err, sizeof err) < 0) {
        cli_eprintf("sodnf-view: %s\n", err);
        return -1;
    }
    cv::Mat img = render(v);
    bool ok = false;
    try {
        ok = cv::imwrite(of.tmp, img);
    } catch (const cv::Exception &e) {
        ok = false;
    }
    if (!ok || sodnf_outfile_commit(&of, err, sizeof err) < 0) {
        sodnf_outfile_abort(&of);
        cli_eprintf("sodnf-view: cannot write %s\n", p);
        return -1;
    }
    if (path_out)
        *path_out = p;
    return 0;
}

struct Live {
    View *v;
    Channels *ch;
    int centroids = 0;
};

void on_raw(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    Live *L = static_cast<Live *>(user);
    L->centroids += take(*L->v, *L->ch, channel, rbuf->data, (int)rbuf->data_size);
}

} // namespace

int main(int argc, char **argv)
{
    View v;
    Channels ch;
    const char *url = nullptr, *replay = nullptr, *snap = nullptr;
    int every = 1;
    cli_spec_t spec = {"sodnf-view", usage, nullptr, nullptr, 0, nullptr};
    cli_t cl;
    if (cli_begin(&cl, &spec, argc, argv) != 0)
        return cli_exit(&cl);
    while (cli_more(&cl))
        if (!(cli_opt(&cl, "u", &url) || cli_opt(&cl, "replay", &replay) || cli_opt(&cl, "snapshot", &snap) ||
              cli_opt_int(&cl, "every", 1, 1 << 20, &every) || cli_opt_int(&cl, "width", 400, 8000, &v.W) ||
              cli_opt_int(&cl, "height", 300, 8000, &v.H) || cli_opt_int(&cl, "history", 1, 100000, &v.history) ||
              cli_opt(&cl, "field_channel", &ch.field) || cli_opt(&cl, "centroid_channel", &ch.centroid) ||
              cli_opt(&cl, "angles_channel", &ch.angles) || cli_opt(&cl, "status_channel", &ch.status) ||
              cli_opt(&cl, "places_channel", &ch.places) || cli_opt(&cl, "prediction_channel", &ch.prediction))) {
            const char *nv = nullptr;
            if (cli_opt(&cl, "names", &nv)) {
                char err[1024];
                sodnf_labelmap_free(&v.names);
                if (nv && cli_readable(&cl, "--names", nv) == 0 && sodnf_labelmap_read(nv, &v.names, err, sizeof err) < 0)
                    cli_fail(&cl, "--names %s: %s", nv, err);
            } else
                cli_param(&cl);
        }
    if (cli_end(&cl) != 0)
        return cli_exit(&cl);
    // what each empty panel is waiting for, by the channels it listens to
    v.wait_field = std::string("waiting for field snapshots on ") + ch.field + " (sodnfd --field_every K)";
    v.wait_ring = std::string("waiting for the first centroid on ") + ch.centroid;
    v.wait_arm = std::string("waiting for arm angles on ") + ch.angles + " (sodnfd publish_angles 1)";
    v.wait_status = std::string("waiting for the daemon's status on ") + ch.status;
    cli_free(&cl);
    if (snap) {
        struct stat st;
        char ferr[SODNF_PATH_MAX + 256];
        // a folder another user planted as a link (in /tmp) is not ours to fill
        if (sodnf_outfile_follow_check(snap, ferr, sizeof ferr) < 0) {
            cli_eprintf("sodnf-view: --snapshot %s\n", ferr);
            return 1;
        }
        if (stat(snap, &st) != 0 && mkdir(snap, 0755) != 0) {
            cli_eprintf("sodnf-view: --snapshot %s: %s\n", snap, std::strerror(errno));
            return 1;
        }
    }
    if (replay) {
        if (!snap) {
            cli_eprintf("sodnf-view: --replay draws into --snapshot DIR\n");
            return 2;
        }
        char err[SODNF_PATH_MAX + 256];
        sodnf_log_reader_t *rd = sodnf_log_open(replay, 0, err, sizeof err);
        if (!rd) {
            cli_eprintf("sodnf-view: %s\n", err);
            return 1;
        }
        sodnf_log_event_t ev;
        int r;
        long written = 0, pres = 0;
        while ((r = sodnf_log_next(rd, &ev, err, sizeof err)) > 0)
            if (take(v, ch, ev.channel, ev.data, ev.datalen) && ++pres % every == 0) {
                if (save_png(v, snap, pres) < 0) {
                    sodnf_log_close(rd);
                    return 1;
                }
                written++;
            }
        sodnf_log_close(rd);
        if (r < 0) {
            cli_eprintf("sodnf-view: %s\n", err);
            return 1;
        }
        cli_eprintf("sodnf-view: %ld presentations in %s, %ld pictures in %s\n", pres, replay, written,
                     snap);
        return 0;
    }
    // live
    const char *disp = std::getenv("DISPLAY"), *way = std::getenv("WAYLAND_DISPLAY");
    if (!snap && !(disp && *disp) && !(way && *way)) {
        cli_eprintf("sodnf-view: no display: give --snapshot DIR for pictures instead\n");
        return 2;
    }
    static const int sigs[] = {SIGINT, SIGTERM};
    int sig_fd = cli_signals_install(sigs, 2);
    lcm_t *lcm = lcm_create(url);
    if (!lcm || sig_fd < 0) {
        cli_eprintf("sodnf-view: cannot open LCM %s\n", url ? url : "(default URL)");
        return 1;
    }
    Live L{&v, &ch};
    const char *chans[] = {ch.field, ch.centroid, ch.angles, ch.status, ch.places, ch.prediction};
    for (const char *c : chans) {
        lcm_subscription_t *s = lcm_subscribe(lcm, c, on_raw, &L);
        // what cannot be drawn in time is dropped, never queued
        if (s)
            lcm_subscription_set_queue_capacity(s, c == ch.field ? 4 : 64);
    }
    const char *shown = url ? url : std::getenv("LCM_DEFAULT_URL");
    if (snap)
        cli_eprintf("sodnf-view: listening on %s, a picture every %d presentation%s into %s (Ctrl-C stops)\n",
                     shown && *shown ? shown : "LCM's default URL", every, every == 1 ? "" : "s", snap);
    else
        cv::namedWindow("sodnf-view", cv::WINDOW_AUTOSIZE);
    bool paused = false, stop = false;
    long saved = 0, last_drawn = 0, pictures = 0; // pictures at multiples of --every, as a replay
    int stop_sig = 0;
    double last_draw = 0;
    while (!stop) {
        struct pollfd pf[2] = {{lcm_get_fileno(lcm), POLLIN, 0}, {sig_fd, POLLIN, 0}};
        int r = poll(pf, 2, 30);
        if (r > 0 && (pf[0].revents & POLLIN))
            lcm_handle(lcm);
        if (r > 0 && (pf[1].revents & POLLIN)) {
            stop = true;
            int got[8];
            int n = cli_signals_read(sig_fd, got, 8);
            stop_sig = n > 0 ? got[0] : 0;
        }
        double now = cli_now();
        if (snap) {
            if (L.centroids / every > last_drawn && L.centroids > 0) {
                last_drawn = L.centroids / every;
                std::string path;
                if (save_png(v, snap, L.centroids, &path) < 0)
                    break;
                pictures++;
                cli_eprintf("sodnf-view: presentation %d: %s\n", L.centroids, path.c_str());
            }
        } else if (!paused && now - last_draw > 1.0 / 25) {
            last_draw = now;
            cv::imshow("sodnf-view", render(v));
        }
        if (!snap) {
            int k = cv::waitKey(1);
            if (k == 'q' || k == 27)
                stop = true;
            else if (k == ' ')
                paused = !paused;
            else if (k == 's') {
                save_png(v, ".", ++saved);
                cli_eprintf("sodnf-view: saved ./view_%06ld.png\n", saved);
            }
        }
    }
    lcm_destroy(lcm);
    if (snap)
        cli_eprintf("sodnf-view: stopped%s%s: %d presentations seen, %ld pictures in %s\n",
                     stop_sig ? " on " : "", stop_sig == SIGINT ? "SIGINT" : stop_sig == SIGTERM ? "SIGTERM" : "",
                     L.centroids, pictures, snap);
    return 0;
}
