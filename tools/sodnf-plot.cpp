// sodnf-plot: PNG pictures of what the field did, readable without any other
// tool (C++: OpenCV 4 has no C API).
//
//   sodnf-plot centroids C.csv -o out.png   centre of every presentation over
//                                           time, coloured by label (thesis
//                                           Figures 4.23-4.33)
//   sodnf-plot groups C.csv -o out.png      each population's dispersion area
//                                           over time, coloured by the group it
//                                           ends in (Figure 4.1)
//   sodnf-plot field OUT.lcmlog -o out.png  the field activation over the steps
//                                           of consecutive presentations, from
//                                           field_t snapshots (Figure 3.1)
// Options: --width W --height H --title T --from N --count N (field: the
// presentations to show), and the analysis keys of sodnf-group (groups).
#include <cstdarg>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

extern "C" {
#include "cli.h"
#include "palette.h"
#include "sodnf/offline/csv.h"
#include "sodnf/offline/group.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/outfile.h"
}

namespace {

cv::Scalar colour(int i) { return sodnf_colour(i); }

double nice_step(double range, int ticks)
{
    double raw = range / std::max(1, ticks), mag = std::pow(10.0, std::floor(std::log10(raw)));
    double r = raw / mag;
    return (r < 1.5 ? 1 : r < 3.5 ? 2 : r < 7.5 ? 5 : 10) * mag;
}

struct Frame {
    cv::Mat img;
    cv::Rect area; // the plotting area
    double x0, x1, y0, y1;
    int x(double v) const { return area.x + (int)std::lround((v - x0) / (x1 - x0) * (area.width - 1)); }
    int y(double v) const
    {
        return area.y + area.height - 1 - (int)std::lround((v - y0) / (y1 - y0) * (area.height - 1));
    }
};

// Fonts grow with the picture: 1 at the default 1000 x 500
double g_font = 1.0;
// a legend's entries are cut to this many characters (more with --names)
size_t g_legend_chars = 16;

// -o OUT.svg: every mark drawn is also written as SVG (the same picture,
// as vectors for a paper); nullptr when the output is a PNG
std::string *g_svg = nullptr;

std::string svg_rgb(const cv::Scalar &c) // BGR
{
    char b[32];
    std::snprintf(b, sizeof b, "rgb(%d,%d,%d)", (int)c[2], (int)c[1], (int)c[0]);
    return b;
}

void svg_add(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void svg_add(const char *fmt, ...)
{
    if (!g_svg)
        return;
    char b[1024];
    va_list ap;
    va_start(ap, fmt);
    std::vsnprintf(b, sizeof b, fmt, ap);
    va_end(ap);
    *g_svg += b;
}

std::string xml_escape(const std::string &t)
{
    std::string o;
    for (char ch : t)
        o += ch == '<' ? "&lt;" : ch == '>' ? "&gt;" : ch == '&' ? "&amp;" : ch == '"' ? "&quot;" : std::string(1, ch);
    return o;
}

void d_line(cv::Mat &img, cv::Point a, cv::Point b, const cv::Scalar &c, int thick = 1)
{
    cv::line(img, a, b, c, thick, cv::LINE_AA);
    svg_add("<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" stroke=\"%s\" stroke-width=\"%d\"/>\n", a.x, a.y, b.x, b.y,
            svg_rgb(c).c_str(), thick);
}

void d_rect(cv::Mat &img, cv::Point a, cv::Point b, const cv::Scalar &c, bool filled)
{
    cv::rectangle(img, a, b, c, filled ? cv::FILLED : 1);
    int x = std::min(a.x, b.x), y = std::min(a.y, b.y), w = std::abs(b.x - a.x) + 1, h = std::abs(b.y - a.y) + 1;
    if (filled)
        svg_add("<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"%s\"/>\n", x, y, w, h, svg_rgb(c).c_str());
    else
        svg_add("<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"%s\"/>\n", x, y, w - 1, h - 1,
                svg_rgb(c).c_str());
}

void d_circle(cv::Mat &img, cv::Point c, int r, const cv::Scalar &col)
{
    cv::circle(img, c, r, col, cv::FILLED, cv::LINE_AA);
    svg_add("<circle cx=\"%d\" cy=\"%d\" r=\"%d\" fill=\"%s\"/>\n", c.x, c.y, r, svg_rgb(col).c_str());
}

// a legend's and a plot's mark: sodnf_mark's, and its SVG
void d_mark(cv::Mat &img, cv::Point c, int i, int r)
{
    sodnf_mark(img, c, i, r);
    if (!g_svg)
        return;
    std::string col = svg_rgb(sodnf_colour(i));
    switch (i < 0 ? 0 : (i / 20) % 4) {
    case 0: svg_add("<circle cx=\"%d\" cy=\"%d\" r=\"%d\" fill=\"%s\"/>\n", c.x, c.y, r, col.c_str()); break;
    case 1:
        svg_add("<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"%s\"/>\n", c.x - r, c.y - r, 2 * r + 1,
                2 * r + 1, col.c_str());
        break;
    case 2:
        svg_add("<polygon points=\"%d,%d %d,%d %d,%d\" fill=\"%s\"/>\n", c.x, c.y - r - 1, c.x - r - 1, c.y + r,
                c.x + r + 1, c.y + r, col.c_str());
        break;
    default:
        svg_add("<path d=\"M%d %dL%d %dM%d %dL%d %d\" stroke=\"%s\" stroke-width=\"2\"/>\n", c.x - r - 1, c.y - r - 1,
                c.x + r + 1, c.y + r + 1, c.x - r - 1, c.y + r + 1, c.x + r + 1, c.y - r - 1, col.c_str());
    }
}

void text(cv::Mat &img, const std::string &s, cv::Point p, double scale = 0.42, int thick = 1)
{
    cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale * g_font, cv::Scalar(0, 0, 0), thick, cv::LINE_AA);
    // Hershey simplex at scale 1 is about 30 px of sans-serif
    svg_add("<text x=\"%d\" y=\"%d\" font-family=\"sans-serif\" font-size=\"%.1f\">%s</text>\n", p.x, p.y,
            30 * scale * g_font, xml_escape(s).c_str());
}

Frame axes(int w, int h, const std::string &title, const std::string &xl, const std::string &yl,
           double x0, double x1, double y0, double y1, int legend_w)
{
    Frame f;
    g_font = std::max(1.0, std::min(w / 1000.0, h / 500.0));
    f.img = cv::Mat(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
    if (g_svg) {
        g_svg->clear();
        svg_add("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" "
                "height=\"%d\" viewBox=\"0 0 %d %d\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
                w, h, w, h);
    }
    int left = (int)(64 * g_font), right = (int)((legend_w + 16) * g_font), top = (int)(34 * g_font),
        bottom = (int)(46 * g_font);
    f.area = cv::Rect(left, top, std::max(10, w - left - right), std::max(10, h - top - bottom));
    f.x0 = x0;
    f.x1 = x1 > x0 ? x1 : x0 + 1;
    f.y0 = y0;
    f.y1 = y1 > y0 ? y1 : y0 + 1;
    d_rect(f.img, f.area.tl(), f.area.br() - cv::Point(1, 1), cv::Scalar(0, 0, 0), false);
    double xs = nice_step(f.x1 - f.x0, 8), ys = nice_step(f.y1 - f.y0, 6);
    char buf[64];
    for (double v = std::ceil(f.x0 / xs) * xs; v <= f.x1 + 1e-9; v += xs) {
        int px = f.x(v);
        d_line(f.img, {px, f.area.y + f.area.height}, {px, f.area.y + f.area.height + 4}, cv::Scalar(0, 0, 0));
        std::snprintf(buf, sizeof buf, "%g", v);
        text(f.img, buf, {px - 4 * (int)std::strlen(buf), f.area.y + f.area.height + 18});
    }
    for (double v = std::ceil(f.y0 / ys) * ys; v <= f.y1 + 1e-9; v += ys) {
        int py = f.y(v);
        d_line(f.img, {f.area.x - 4, py}, {f.area.x, py}, cv::Scalar(0, 0, 0));
        d_line(f.img, {f.area.x + 1, py}, {f.area.x + f.area.width - 2, py}, cv::Scalar(235, 235, 235));
        std::snprintf(buf, sizeof buf, "%g", v + 0.0); /* no "-0" */
        text(f.img, buf, {f.area.x - 8 - 8 * (int)std::strlen(buf), py + 4});
    }
    // the title fits: smaller until it does
    double ts_ = 0.55;
    while (ts_ > 0.3 && cv::getTextSize(title, cv::FONT_HERSHEY_SIMPLEX, ts_ * g_font, 1, nullptr).width > w - left - 8)
        ts_ -= 0.025;
    text(f.img, title, {left, (int)(22 * g_font)}, ts_, 1);
    text(f.img, xl, {f.area.x + f.area.width / 2 - 4 * (int)xl.size(), h - 10});
    // the y label, written rotated
    cv::Size ts = cv::getTextSize(yl, cv::FONT_HERSHEY_SIMPLEX, 0.42, 1, nullptr);
    cv::Mat lab(ts.height + 8, ts.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    std::string *svg = g_svg; // the label's picture is not the page's
    g_svg = nullptr;
    text(lab, yl, {2, ts.height + 2});
    g_svg = svg;
    cv::Mat rot;
    cv::rotate(lab, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
    int ry = f.area.y + f.area.height / 2 - rot.rows / 2;
    if (ry >= 0 && ry + rot.rows <= h && rot.cols + 2 <= left)
        rot.copyTo(f.img(cv::Rect(2, ry, rot.cols, rot.rows)));
    svg_add("<text transform=\"translate(%d %d) rotate(-90)\" text-anchor=\"middle\" font-family=\"sans-serif\" "
            "font-size=\"%.1f\">%s</text>\n",
            2 + rot.cols - 4, f.area.y + f.area.height / 2, 30 * 0.42, xml_escape(yl).c_str());
    return f;
}

// The legend right of the plot; reserve rows at its foot for the marks
// every plot of this kind has (returns the y of the first of them).
int legend(Frame &f, const std::vector<std::string> &names, const std::vector<int> &cols, int reserve = 0)
{
    int step = (int)(16 * g_font), x = f.area.x + f.area.width + 10, y = f.area.y + 6;
    size_t shown = std::min<size_t>(names.size(), (size_t)std::max(1, (f.area.height - 10) / step - reserve));
    for (size_t i = 0; i < shown; i++, y += step) {
        d_mark(f.img, {x + 5, y + step / 3}, cols[i], (int)(4 * g_font));
        std::string s = names[i].size() > g_legend_chars ? names[i].substr(0, g_legend_chars - 1) + "~" : names[i];
        if (i + 1 == shown && shown < names.size())
            s = "... +" + std::to_string(names.size() - shown + 1);
        text(f.img, s, {x + (int)(14 * g_font), y + step / 2 + 1});
    }
    return y + 6;
}

// The ring wraps: neuron N - 1 is neuron 0's neighbour. A time plot of
// positions shows a margin past both ends (MARGIN of the ring) with the
// marks near one end repeated past the other, and the seam marked.
const double MARGIN = 0.08;

void seam(Frame &f, int N)
{
    for (int e = 0; e <= 1; e++) {
        int py = f.y(e * N);
        for (int x = f.area.x; x < f.area.x + f.area.width; x += 8)
            d_line(f.img, {x, py}, {std::min(x + 4, f.area.x + f.area.width - 1), py}, cv::Scalar(90, 90, 90));
    }
    text(f.img, "ring seam: 0 = " + std::to_string(N) + " (marks near it shown on both sides)",
         {f.area.x + 6, f.y(N) - 4}, 0.36);
}

// t at position c (neurons), and again across the seam when c is near it
template <class Draw> void on_ring(double c, int N, Draw draw)
{
    draw(c);
    if (c < MARGIN * N)
        draw(c + N);
    if (c > (1 - MARGIN) * N)
        draw(c - N);
}

// A place's colour is its id's (as sodnf-view draws it); a label's its
// index in order of first appearance.
int colour_index(int by, char **names, int k)
{
    int id;
    if (by == SODNF_POP_ONLINE && k >= 0 && std::sscanf(names[k], "place %d", &id) == 1)
        return id;
    return k;
}

struct Opts {
    int w = 1000, h = 500, from = 0, count = 8;
    std::string title, out, input, mode, names_path;
    sodnf_group_params_t gp;
    sodnf_labelmap_t names{}; /* --names: label -> the name a legend shows */
    Opts() = default;
    Opts(const Opts &) = delete;
    Opts &operator=(const Opts &) = delete;
    ~Opts() { sodnf_labelmap_free(&names); } // on every way out of main
};

/* A legend's name for a population: its --names name, else itself */
std::string shown_name(const Opts &o, const char *label)
{
    const char *n = o.names.n ? sodnf_labelmap_get(&o.names, label) : nullptr;
    return n ? n : label;
}

int fail(const std::string &m)
{
    cli_eprintf("sodnf-plot: %s\n", m.c_str());
    return 1;
}

int save(const Opts &o, const cv::Mat &img)
{
    /* beside the target, renamed over it when complete: a failed write
     * leaves no picture that looks finished */
    sodnf_outfile_t of;
    char err[SODNF_PATH_MAX + 256];
    const char *in[] = {o.input.c_str()};
    sodnf_path_use_t use[] = {{"the input", o.input.c_str(), 0},
                              {"--names", o.names_path.empty() ? nullptr : o.names_path.c_str(), 0},
                              {"-o", o.out.c_str(), 1}};
    char perr[2 * SODNF_PATH_MAX + 256];
    if (sodnf_paths_distinct(use, 3, perr, sizeof perr) < 0)
        return fail(perr);
    if (sodnf_outfile_begin(&of, o.out.c_str(), in, 1, err, sizeof err) < 0)
        return fail(err);
    if (g_svg) {
        *g_svg += "</svg>\n";
        FILE *sf = std::fopen(of.tmp, "w");
        bool ok = sf && std::fwrite(g_svg->data(), 1, g_svg->size(), sf) == g_svg->size();
        ok = (sf && std::fclose(sf) == 0) && ok;
        if (!ok) {
            sodnf_outfile_abort(&of);
            return fail("cannot write " + o.out + ": " + std::strerror(errno ? errno : EIO));
        }
        if (sodnf_outfile_commit(&of, err, sizeof err) < 0)
            return fail(err);
        cli_eprintf("sodnf-plot: wrote %s (%dx%d, SVG)\n", o.out.c_str(), img.cols, img.rows);
        return 0;
    }
    try {
        if (!cv::imwrite(of.tmp, img)) {
            sodnf_outfile_abort(&of);
            return fail("cannot write " + o.out);
        }
    } catch (const cv::Exception &e) {
        sodnf_outfile_abort(&of);
        return fail("cannot write " + o.out + ": " + e.what());
    }
    if (sodnf_outfile_commit(&of, err, sizeof err) < 0)
        return fail(err);
    cli_eprintf("sodnf-plot: wrote %s (%dx%d)\n", o.out.c_str(), img.cols, img.rows);
    return 0;
}

int read_centroids(const Opts &o, sodnf_centroids_t &c)
{
    char err[1024];
    if (sodnf_centroids_read(o.input.c_str(), &c, err, sizeof err) < 0)
        return fail(err);
    if (c.n == 0) {
        sodnf_centroids_free(&c);
        return fail(o.input + ": no centroids to plot");
    }
    return 0;
}

// The populations a table is drawn by: its labels, or in an unlabelled
// table the field's places (sodnf-group's rule, the offline readout's
// defaults for an older table).
int populations(const sodnf_centroids_t &c, char ***names, int **pop, int *by)
{
    return sodnf_centroids_populations(&c, 0.2, 0.05, names, pop, by);
}

int plot_centroids(const Opts &o)
{
    sodnf_centroids_t c;
    if (read_centroids(o, c))
        return 1;
    char **pn = nullptr;
    int by, *pp = nullptr, np = populations(c, &pn, &pp, &by), invalid = 0;
    if (np < 0) {
        sodnf_centroids_free(&c);
        return fail("out of memory");
    }
    std::vector<std::string> names;
    for (int i = 0; i < np; i++)
        names.push_back(shown_name(o, pn[i]));
    bool unlabelled = false;
    for (int t = 0; t < c.n; t++) {
        invalid += !c.valid[t];
        unlabelled |= pp[t] < 0;
    }
    if (unlabelled)
        names.push_back(by == SODNF_POP_LABELS ? "(no label)" : "(no place)");
    int N = c.field_size[0];
    std::string title = o.title.empty() ? std::string(by == SODNF_POP_LABELS ? "centroid positions: "
                                                                             : "centroid positions by place: ") +
                                              o.input
                                        : o.title;
    char sub[96];
    std::snprintf(sub, sizeof sub, "  (%d presentations, %d without a peak)", c.n, invalid);
    Frame f = axes(o.w, o.h, title + sub, "presentation", "field position (neuron)", 0, c.n - 1, -MARGIN * N,
                   (1 + MARGIN) * N, o.names.n ? 210 : 130);
    seam(f, N);
    int r = std::max(2, (int)(2 * g_font));
    for (int t = 0; t < c.n; t++) {
        int k = pp[t] >= 0 ? colour_index(by, pn, pp[t]) : -1;
        if (c.valid[t])
            on_ring(c.centre[t], N, [&](double y) { d_mark(f.img, {f.x(t), f.y(y)}, k, r); });
        else // no peak: a grey tick under the axis
            d_line(f.img, {f.x(t), f.area.y + f.area.height - 4}, {f.x(t), f.area.y + f.area.height - 1},
                     cv::Scalar(150, 150, 150));
    }
    std::vector<int> cols(names.size());
    for (size_t i = 0; i < cols.size(); i++)
        cols[i] = (int)i < np ? colour_index(by, pn, (int)i) : -1;
    int y = legend(f, names, cols, 2);
    int x = f.area.x + f.area.width + 10;
    if (invalid) { // every mark in the legend
        d_line(f.img, {x + 5, y + 4}, {x + 5, y + 10}, cv::Scalar(150, 150, 150));
        text(f.img, "no peak (tick)", {x + 14, y + 9});
    }
    sodnf_csv_free_names(pn, np);
    std::free(pp);
    sodnf_centroids_free(&c);
    return save(o, f.img);
}

struct Band {
    Frame *f;
    const int *group;
    int N;
};

void on_band(int t, int pop, double lo, double hi, int stable, void *user)
{
    Band *b = static_cast<Band *>(user);
    if (b->group[pop] < 0) /* ignored by the analysis: not what the eye should see */
        return;
    cv::Scalar col = colour(b->group[pop]);
    if (!stable)
        col = col * 0.5 + cv::Scalar(127, 127, 127);
    // unwrapped [lo, hi] may cross the ring's ends: draw it, and its part
    // within the margin past the other end (the plot shows the seam)
    double lo_ = -MARGIN * b->N, hi_ = (1 + MARGIN) * b->N;
    for (int shift = -1; shift <= 1; shift++) {
        double a = lo + shift * b->N, z = hi + shift * b->N;
        if (z < lo_ || a > hi_)
            continue;
        // from this evaluation to the next, at least 3 px tall so narrow
        // areas stay visible
        int right = b->f->area.x + b->f->area.width - 1;
        int x0 = b->f->x(t), x1 = std::min(right, std::max(x0, b->f->x(t + 1) - 1));
        int ya = b->f->y(std::max(lo_, a)), yz = b->f->y(std::min(hi_, z));
        if (ya - yz < 3) {
            ya += 1;
            yz -= 1;
        }
        d_rect(b->f->img, cv::Point(x0, yz), cv::Point(x1, ya), col, true);
    }
}

int plot_groups(const Opts &o)
{
    sodnf_centroids_t c;
    if (read_centroids(o, c))
        return 1;
    char **pops = nullptr;
    int by, *pp = nullptr, npop = populations(c, &pops, &pp, &by);
    if (npop <= 0) {
        std::free(pp);
        sodnf_centroids_free(&c);
        return fail(o.input + (npop < 0 ? ": out of memory" : ": no labels and no valid centroid: nothing to draw"));
    }
    std::vector<int> pop(pp, pp + c.n);
    std::free(pp);
    sodnf_group_result_t r;
    if (sodnf_group_alloc(&r, npop) < 0)
        return fail(o.input + ": " + std::to_string(npop) + " populations: grouping takes at most " +
                    std::to_string(SODNF_GROUP_MAX_POPULATIONS) + " (every pair is compared), or out of memory");
    sodnf_group_input_t in = {c.n, pop.data(), c.valid, c.centre, npop, c.field_size[0]};
    // first pass: the groups each population ends in; second: draw
    sodnf_group_analyse(&o.gp, &in, &r, nullptr, nullptr);
    std::vector<int> g(npop);
    for (int i = 0; i < npop; i++)
        g[i] = r.pops[i].group;
    std::string title = o.title.empty() ? std::string(by == SODNF_POP_LABELS ? "dispersion areas by final group: "
                                                                             : "places' dispersion areas by final group: ") +
                                              o.input
                                        : o.title;
    char sub[64];
    std::snprintf(sub, sizeof sub, "  (%d groups)", r.ngroups);
    int N = c.field_size[0];
    Frame f = axes(o.w, o.h, title + sub, "presentation", "field position (neuron)", 0, c.n - 1, -MARGIN * N,
                   (1 + MARGIN) * N, o.names.n ? 230 : 150);
    Band b{&f, g.data(), N};
    sodnf_group_analyse(&o.gp, &in, &r, on_band, &b);
    seam(f, N);
    for (int t = 0; t < c.n; t++)
        if (c.valid[t] && pop[t] >= 0)
            on_ring(c.centre[t], N, [&](double y) { d_circle(f.img, {f.x(t), f.y(y)}, 1, cv::Scalar(0, 0, 0)); });
    std::vector<std::string> names;
    std::vector<int> cols;
    for (int i = 0; i < npop; i++) {
        /* the group first: a long name is what gets cut */
        names.push_back((g[i] < 0 ? std::string("ignored: ") : "group " + std::to_string(g[i] + 1) + ": ") +
                        shown_name(o, pops[i]));
        cols.push_back(g[i]);
        std::free(pops[i]);
    }
    std::free(pops);
    int y = legend(f, names, cols, 4);
    // the other marks, in plain words: pale bands, the dots, what is left out
    int x = f.area.x + f.area.width + 10, step = (int)(16 * g_font);
    cv::Scalar pale = colour(0) * 0.5 + cv::Scalar(127, 127, 127);
    d_rect(f.img, {x, y}, {x + 9, y + 9}, pale, true);
    text(f.img, "pale: still moving", {x + 14, y + 9});
    text(f.img, "(not settled yet)", {x + 14, y + 9 + step});
    d_circle(f.img, {x + 5, y + 2 * step + 5}, 1, cv::Scalar(0, 0, 0));
    text(f.img, "a presentation", {x + 14, y + 2 * step + 9});
    text(f.img, "ignored: not drawn", {x + 14, y + 3 * step + 9});
    sodnf_group_free(&r);
    sodnf_centroids_free(&c);
    return save(o, f.img);
}

int plot_field(const Opts &o)
{
    char err[SODNF_PATH_MAX + 256];
    sodnf_log_reader_t *log = sodnf_log_open(o.input.c_str(), 0, err, sizeof err);
    if (!log)
        return fail(err);
    std::vector<std::vector<float>> cols;
    std::vector<long> demo;
    int N = 0, lr;
    sodnf_log_event_t ev;
    while ((lr = sodnf_log_next(log, &ev, err, sizeof err)) > 0) {
        if (std::strcmp(ev.channel, SODNF_MSG_CH_FIELD) == 0) {
            sodnf_field_t m;
            if (sodnf_msg_decode_field(ev.data, ev.datalen, &m) == SODNF_MSG_OK) {
                if (m.demo_index >= o.from && m.demo_index < o.from + o.count &&
                    (N == 0 || m.field_size == N) && m.field_size > 0) {
                    N = m.field_size;
                    cols.emplace_back(m.u, m.u + m.field_size);
                    demo.push_back((long)m.demo_index);
                }
                sodnf_field_t_decode_cleanup(&m);
            }
        }
    }
    sodnf_log_close(log);
    if (lr < 0)
        return fail(err);
    if (cols.empty())
        return fail(o.input + ": no field snapshots (run sodnfd with --field_every K) in presentations " +
                    std::to_string(o.from) + ".." + std::to_string(o.from + o.count - 1));
    float lo = 1e30f, hi = -1e30f;
    for (auto &c : cols)
        for (float v : c) {
            lo = std::min(lo, v);
            hi = std::max(hi, v);
        }
    std::string title = o.title.empty() ? "field activation u, presentations " + std::to_string(demo.front()) +
                                              ".." + std::to_string(demo.back())
                                        : o.title;
    Frame f = axes(o.w, o.h, title, "snapshot (steps of consecutive presentations)", "neuron", 0,
                   (double)cols.size(), 0, N, 90);
    cv::Mat heat(N, (int)cols.size(), CV_8UC1);
    for (int x = 0; x < (int)cols.size(); x++)
        for (int y = 0; y < N; y++)
            heat.at<uint8_t>(N - 1 - y, x) = (uint8_t)std::lround(255.0 * (cols[x][y] - lo) / (hi - lo + 1e-12));
    cv::Mat big, colr;
    cv::resize(heat, big, f.area.size(), 0, 0, cv::INTER_NEAREST);
    cv::applyColorMap(big, colr, cv::COLORMAP_VIRIDIS);
    colr.copyTo(f.img(f.area));
    for (size_t x = 1; x < demo.size(); x++)
        if (demo[x] != demo[x - 1]) {
            int px = f.x((double)x);
            cv::line(f.img, {px, f.area.y}, {px, f.area.y + f.area.height - 1}, cv::Scalar(255, 255, 255));
        }
    // colour bar with its range
    int bx = f.area.x + f.area.width + 12;
    for (int y = 0; y < f.area.height; y++) {
        cv::Mat one(1, 1, CV_8UC1, cv::Scalar(255 - 255 * y / std::max(1, f.area.height - 1))), c1;
        cv::applyColorMap(one, c1, cv::COLORMAP_VIRIDIS);
        cv::line(f.img, {bx, f.area.y + y}, {bx + 14, f.area.y + y}, cv::Scalar(c1.at<cv::Vec3b>(0)));
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f", hi);
    text(f.img, buf, {bx + 18, f.area.y + 10});
    std::snprintf(buf, sizeof buf, "%.2f", lo);
    text(f.img, buf, {bx + 18, f.area.y + f.area.height});
    return save(o, f.img);
}

const char usage[] =
    "usage: sodnf-plot centroids|groups C.csv -o OUT.png [options]\n"
    "       sodnf-plot field OUT.lcmlog -o OUT.png [--from N] [--count N] [options]\n"
    "  -o OUT.png             the picture to write; OUT.svg writes it as vectors (SVG,\n"
    "                         the same marks and legends; centroids and groups)\n"
    "  --width W --height H   picture size in pixels (default 1000 x 500)\n"
    "  --title T              title (default: what and from where)\n"
    "  --names FILE           'label,name' lines: the legend shows each label's name\n"
    "                         (sodnf-sim --maps writes scenario_name.csv)\n"
    "  --from N --count N     field: the presentations shown (default 0, 8)\n";

} // namespace

int main(int argc, char **argv)
{
    Opts o;
    sodnf_group_params_default(&o.gp);
    size_t nk;
    const sodnf_config_key_t *gk = sodnf_group_params_keys(&nk);
    sodnf_config_group_t g = {gk, nk, &o.gp};
    cli_spec_t spec = {"sodnf-plot", usage, "groups: the analysis parameters of sodnf-group", &g, 1,
                       nullptr};
    cli_t cl;
    if (cli_begin(&cl, &spec, argc, argv) != 0)
        return cli_exit(&cl);
    while (cli_more(&cl)) {
        const char *v = nullptr;
        if (cli_opt_int(&cl, "width", 200, 20000, &o.w) || cli_opt_int(&cl, "height", 150, 20000, &o.h) ||
            cli_opt_int(&cl, "from", 0, 1 << 30, &o.from) || cli_opt_int(&cl, "count", 1, 1 << 20, &o.count)) {
        } else if (cli_opt(&cl, "o", &v) || cli_opt(&cl, "out", &v)) {
            if (v)
                o.out = v;
        } else if (cli_opt(&cl, "title", &v)) {
            if (v)
                o.title = v;
        } else if (cli_opt(&cl, "names", &v)) {
            char err[1024];
            g_legend_chars = 28;
            sodnf_labelmap_free(&o.names);
            if (v && cli_readable(&cl, "--names", v) == 0 && sodnf_labelmap_read(v, &o.names, err, sizeof err) < 0)
                cli_fail(&cl, "--names %s: %s", v, err);
            o.names_path = v ? v : "";
        } else if (cli_positional(&cl, &v)) {
            if (o.mode.empty())
                o.mode = v;
            else if (o.input.empty())
                o.input = v;
            else
                cli_fail(&cl, "unexpected '%s'", v);
        } else
            cli_param(&cl);
    }
    if (cli_end(&cl) != 0)
        return cli_exit(&cl);
    cli_free(&cl);
    if (o.mode.empty() || o.input.empty() || o.out.empty()) {
        cli_eprintf("sodnf-plot: give what to draw, its input and -o OUT.png (see --help)\n");
        sodnf_labelmap_free(&o.names);
        return 2;
    }
    {
        // the picture must be none of the files read: said before reading (exit 2)
        sodnf_path_use_t use[3 + CLI_MAX_READ] = {{"the input", o.input.c_str(), 0},
                                                  {"--names", o.names_path.empty() ? nullptr : o.names_path.c_str(), 0},
                                                  {"-o", o.out.c_str(), 1}};
        int nu = cli_inputs_add(&cl, use, 3, 3 + CLI_MAX_READ); // --config files too
        char perr[2 * SODNF_PATH_MAX + 256];
        if (sodnf_paths_distinct(use, nu, perr, sizeof perr) < 0) {
            cli_eprintf("sodnf-plot: %s\n", perr);
            return 2;
        }
    }
    // OUT.svg: the same picture as vectors (centroids and groups; the
    // field is a raster of snapshots and stays a PNG)
    static std::string svg;
    bool want_svg = o.out.size() > 4 && o.out.compare(o.out.size() - 4, 4, ".svg") == 0;
    if (want_svg && o.mode == "field") {
        cli_eprintf("sodnf-plot: field pictures are PNG only (the heat map is a raster); give -o OUT.png\n");
        sodnf_labelmap_free(&o.names);
        return 2;
    }
    if (want_svg)
        g_svg = &svg;
    int rc = 2;
    if (o.mode == "centroids")
        rc = plot_centroids(o);
    else if (o.mode == "groups")
        rc = plot_groups(o);
    else if (o.mode == "field")
        rc = plot_field(o);
    else
        cli_eprintf("sodnf-plot: '%s' is not centroids, groups or field\n", o.mode.c_str());
    sodnf_labelmap_free(&o.names);
    return rc;
}
