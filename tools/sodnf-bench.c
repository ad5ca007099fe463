/*
 * sodnf-bench: cost of one SODNF step against the memory floor.
 *
 * The step is a memory-bound matrix-vector problem: a^T z reads every
 * weight once. The floor is the time to stream-read the same matrix once
 * (a plain sum), measured in the same run, interleaved with the step, so
 * machine noise hits both; figures are medians and the ratio is what counts.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#define CLI_PROG "sodnf-bench"
#include "cli.h"
#include "sodnf/lcm/node.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/offline/kin.h"
#include "sodnf/sodnf.h"
#include "sodnf/offline/synth.h"

/* an allocation that cannot fail quietly: a message and exit 1 (tools/cli) */

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
    qsort(v, n, sizeof *v, cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static volatile double sink;

/* The plain loop a first implementation would write: row-major weights,
 * double accumulation, one column at a time. */
static void scalar_dots(const float *a, int n_obs, int n_som, const float *z, double *out)
{
    for (int j = 0; j < n_som; j++)
        out[j] = 0;
    for (int i = 0; i < n_obs; i++)
        for (int j = 0; j < n_som; j++)
            out[j] += (double)a[(size_t)i * n_som + j] * z[i];
}

#define ROUNDS 7

static sodnf_t *make_engine(const sodnf_params_t *p, int engine)
{
    sodnf_params_t q = *p;
    q.engine = engine;
    char err[256];
    sodnf_t *s = sodnf_create(&q, err, sizeof err);
    if (!s) {
        cli_eprintf("sodnf-bench: %s\n", err);
        exit(1);
    }
    return s;
}

static void bench_size(int n_som, int n_obs, double budget)
{
    sodnf_params_t p;
    /* the steady state: the field after annealing (the defaults anneal a
     * 3x wider kernel over their first presentations) */
    sodnf_params_faithful(&p);
    p.n_som = n_som;
    p.n_obs = n_obs;
    /* keep the peak a typical width (~7 % of the ring) at every size */
    p.k_sigma_w = 26.0;
    /* the two engines from the same seed, fed the same inputs */
    sodnf_t *s = make_engine(&p, SODNF_ENGINE_DIRECT), *g = make_engine(&p, SODNF_ENGINE_GRAM);
    sodnf_rng_t r, rg;
    sodnf_rng_seed(&r, 3);
    float *protos = NEW(float, 4 * n_obs), *x = NEW(float, n_obs);
    sodnf_synth_prototypes(protos, 4, n_obs, &r);
    rg = r;
    sodnf_peak_t c;
    int active = 0;
    for (int t = 0; t < 8; t++) { /* learn a little: a realistic active set */
        sodnf_synth_sample(protos + (t % 4) * n_obs, n_obs, 0.5, &r, x);
        sodnf_present(s, x, &c);
        sodnf_present(g, x, &c);
        active += c.region_length;
    }
    rg = r;
    sodnf_sol_t *sol = sodnf_sol(s), *gsol = sodnf_sol(g);
    size_t stride = sodnf_sol_stride(sol), total = stride * (size_t)n_som;
    const float *a = sodnf_sol_column(sol, 0);
    float *arow = NEW(float, (size_t)n_obs * n_som);
    float *qh = aligned_alloc(64, (sizeof(float) * stride + 63) / 64 * 64);
    double *out = NEW(double, n_som);
    for (int j = 0; j < n_som; j++)
        for (int i = 0; i < n_obs; i++)
            arow[(size_t)i * n_som + j] = a[(size_t)j * stride + i];
    memset(qh, 0, sizeof(float) * stride);
    for (int i = 0; i < n_obs; i++)
        qh[i] = 1.0f / sqrtf((float)n_obs);

    double t_step[ROUNDS], t_floor[ROUNDS], t_scalar[ROUNDS], t_gram[ROUNDS], t_fixed[ROUNDS];
    int reps_floor = 1, reps_step = 1;
    /* size repetitions so each round takes ~budget seconds */
    double t0 = now();
    sink += sodnf_sol_stream_sum(a, total);
    double one = now() - t0;
    reps_floor = (int)(budget / (one > 1e-7 ? one : 1e-7)) + 1;
    reps_step = reps_floor / p.c_T + 1;
    for (int k = 0; k < ROUNDS; k++) {
        t0 = now();
        for (int i = 0; i < reps_floor; i++)
            sink += sodnf_sol_stream_sum(a, total);
        t_floor[k] = (now() - t0) / reps_floor;
        t0 = now();
        for (int i = 0; i < reps_step; i++) {
            sodnf_synth_sample(protos + (i % 4) * n_obs, n_obs, 0.5, &r, x);
            sodnf_present(s, x, &c);
        }
        t_step[k] = (now() - t0) / ((double)reps_step * p.c_T);
        t0 = now();
        for (int i = 0; i < reps_step; i++) {
            sodnf_synth_sample(protos + (i % 4) * n_obs, n_obs, 0.5, &rg, x);
            sodnf_present(g, x, &c);
        }
        t_gram[k] = (now() - t0) / reps_step;
        /* the gram engine's fixed part of a presentation: p0 (one read of
         * the weights) and the refresh share, without steps */
        int rf = reps_step * 4;
        t0 = now();
        for (int i = 0; i < rf; i++) {
            sodnf_sol_gram_begin(gsol, qh);
            sodnf_sol_gram_end(gsol, qh);
        }
        t_fixed[k] = (now() - t0) / rf;
        int rs = reps_floor / 10 + 1;
        t0 = now();
        for (int i = 0; i < rs; i++) {
            scalar_dots(arow, n_obs, n_som, x, out);
            sink += out[0];
        }
        t_scalar[k] = (now() - t0) / rs;
    }
    double f = median(t_floor, ROUNDS), st = median(t_step, ROUNDS), sc = median(t_scalar, ROUNDS);
    double gp = median(t_gram, ROUNDS), gf = median(t_fixed, ROUNDS), gs = (gp - gf) / p.c_T;
    double mb = total * sizeof(float) / 1e6;
    printf("%6d %6d %7.2f %8.2f | %8.2f %6.2f | %8.2f %6.2f %8.1f %7.1f | %8.2f %6.2f | %5.1f%%\n",
           n_som, n_obs, mb, f * 1e6, st * 1e6, st / f, gs * 1e6, gs / f, gf * 1e6, gp * 1e6,
           sc * 1e6, sc / f, 100.0 * active / (8.0 * n_som));
    fflush(stdout);
    free(protos);
    free(x);
    free(arow);
    free(qh);
    free(out);
    sodnf_destroy(s);
    sodnf_destroy(g);
}

static void bench_conv(int n)
{
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_som = n;
    sodnf_dnf_t *d = sodnf_dnf_create(&p);
    double *f = NEW(double, n), *o = NEW(double, n);
    const double *w = sodnf_dnf_kernel(d);
    for (int i = 0; i < n; i++)
        f[i] = (i % 13) < 3;
    double tf[ROUNDS], td[ROUNDS];
    int reps = 2000000 / n + 1, repd = 20000000 / ((long)n * n) + 1;
    for (int k = 0; k < ROUNDS; k++) {
        double t0 = now();
        for (int i = 0; i < reps; i++)
            sodnf_dnf_convolve(d, f, o);
        tf[k] = (now() - t0) / reps;
        t0 = now();
        for (int rr = 0; rr < repd; rr++)
            for (int i = 0; i < n; i++) {
                double acc = 0;
                for (int j = 0; j < n; j++) {
                    int dd = i - j < 0 ? j - i : i - j;
                    acc += w[dd] * f[j];
                }
                o[i] = acc;
            }
        td[k] = (now() - t0) / repd;
        sink += o[0];
    }
    double a = median(tf, ROUNDS), b = median(td, ROUNDS);
    printf("%6d %10.2f %10.2f %8.1fx\n", n, a * 1e6, b * 1e6, b / a);
    free(f);
    free(o);
    sodnf_dnf_destroy(d);
}

/* Pre-encoded messages for `demos` demonstrations of nf frames each,
 * START, frames, END: the benches measure the daemon, not the encoding.
 * kind: 0 frame, 1 START, 2 END. `vary` adds a little per demonstration
 * so that not every one of a kind is the same. Returns the count. */
static int encode_demos(int demos, int nf, int vary, unsigned char (**buf)[512], int **len, int **kind)
{
    sodnf_kin_body_t b;
    sodnf_kin_body_default(&b);
    int nmsg = demos * (nf + 2);
    *buf = cli_xrealloc("sodnf-bench", NULL, (size_t)nmsg, sizeof **buf);
    *len = NEW(int, (size_t)nmsg);
    *kind = NEW(int, (size_t)nmsg);
    int64_t t = 0;
    int m = 0;
    for (int k = 0; k < demos; k++) {
        (*kind)[m] = 1;
        (*len)[m] = sodnf_msg_encode_marker(t, 1, SODNF_SEGMENT_MARK_START, "x", (*buf)[m], 512);
        m++;
        for (int i = 0; i < nf; i++, t += 33333) {
            double s2 = (double)i / (nf - 1), th[7];
            for (int j = 0; j < 7; j++)
                th[j] = 0.3 + (j == 3) + 0.4 * sin(3.14159 * s2 + j + (k % (vary ? 6 : 4))) +
                        (vary ? 0.05 * sin(k * 0.7 + j) : 0);
            sodnf_arm_points_t pts;
            sodnf_joints_frame_t f;
            sodnf_kin_pose(&b, th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, &pts);
            sodnf_kin_to_frame(&pts, t, 1, &f);
            (*kind)[m] = 0;
            (*len)[m] = sodnf_msg_encode_frame(&f, (*buf)[m], 512);
            m++;
        }
        (*kind)[m] = 2;
        (*len)[m] = sodnf_msg_encode_marker(t, 1, SODNF_SEGMENT_MARK_END, "", (*buf)[m], 512);
        m++;
        t += 500000;
    }
    return m;
}

/* Ingest while learning: the daemon's whole path for encoded messages
 * (decode, angles, segmentation, vector, presentation, encode, publish on
 * memq:// with nobody listening), 40-frame demonstrations of 4 kinds. */
static void bench_ingest(int demos)
{
    lcm_t *lcm = lcm_create("memq://");
    sodnf_node_opts_t o;
    sodnf_pipeline_params_t p;
    sodnf_node_opts_default(&o);
    o.log_demos = 2; /* a line per demonstration would be the bench's output */
    sodnf_pipeline_params_default(&p);
    char err[512];
    sodnf_node_t *d = sodnf_node_create(&o, &p, lcm, NULL, 0, err, sizeof err);
    if (!d) {
        cli_eprintf("sodnf-bench: %s\n", err);
        exit(1);
    }
    enum { NF = 40 };
    unsigned char(*buf)[512];
    int *len, *is_marker, m = encode_demos(demos, NF, 0, &buf, &len, &is_marker);
    double *lat = NEW(double, (size_t)demos);
    int nl = 0;
    double t0 = now();
    for (int i = 0; i < m; i++) {
        double a = is_marker[i] == 2 ? now() : 0;
        sodnf_node_handle(d, is_marker[i] ? SODNF_MSG_CH_MARKER : SODNF_MSG_CH_SKELETON, buf[i], len[i]);
        if (is_marker[i] == 2)
            lat[nl++] = now() - a;
    }
    double el = now() - t0;
    double frames = (double)demos * NF;
    uint64_t acc = sodnf_pipeline_count(sodnf_node_pipeline(d), SODNF_PIPE_ACCEPTED);
    uint64_t pres = sodnf_pipeline_count(sodnf_node_pipeline(d), SODNF_PIPE_PRESENTATIONS);
    qsort(lat, (size_t)nl, sizeof(double), cmp);
    printf("%d demonstrations, %.0f frames in %.3f s: %.0f frames/s (%.0fx a 30 Hz tracker), "
           "%llu accepted, %llu presentations\n",
           demos, frames, el, frames / el, frames / el / 30, (unsigned long long)acc,
           (unsigned long long)pres);
    printf("END marker -> published centroid: p50 %.2f ms, p99 %.2f ms, max %.2f ms\n",
           lat[nl / 2] * 1e3, lat[(int)(nl * 0.99)] * 1e3, lat[nl - 1] * 1e3);
    free(lat);
    free(buf);
    free(len);
    free(is_marker);
    sodnf_node_destroy(d);
    lcm_destroy(lcm);
}

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

static double pct(double *v, int n, double q)
{
    if (n <= 0)
        return NAN;
    int k = (int)ceil(q * n) - 1;
    return v[k < 0 ? 0 : k >= n ? n - 1 : k];
}

static void latency_line(const char *what, double *wall, double *cpu, int n)
{
    if (n <= 0) {
        printf("  %-34s (none)\n", what);
        return;
    }
    qsort(wall, (size_t)n, sizeof *wall, cmp);
    qsort(cpu, (size_t)n, sizeof *cpu, cmp);
    printf("  %-34s %6d  %8.3f %8.3f %8.3f %8.3f | %8.3f %8.3f %8.3f\n", what, n, pct(wall, n, 0.5) * 1e3,
           pct(wall, n, 0.99) * 1e3, pct(wall, n, 0.999) * 1e3, wall[n - 1] * 1e3, pct(cpu, n, 0.5) * 1e3,
           pct(cpu, n, 0.99) * 1e3, cpu[n - 1] * 1e3);
}

/* Latency of the daemon's own path at the given parameters, as a robot
 * sees it: every message handled in-process (memq://, nobody listening),
 * wall and CPU time of each frame and of each END marker (the
 * presentation, its outputs and, when one is due, the checkpoint's save).
 * Run once without a checkpoint and once with one (in a temporary
 * directory), in the same process: the ratios are what count. */
static void bench_latency(const sodnf_node_opts_t *o0, const sodnf_pipeline_params_t *p, int demos)
{
    enum { NF = 40 };
    unsigned char(*buf)[512];
    int *len, *kind, m = encode_demos(demos, NF, 1, &buf, &len, &kind);
    double *fw = NEW(double, (size_t)m), *fc = NEW(double, (size_t)m);
    double *ew = NEW(double, (size_t)demos), *ec = NEW(double, (size_t)demos);
    double *sw = NEW(double, (size_t)demos), *sc = NEW(double, (size_t)demos);
    char dir[] = "/tmp/sodnf-bench-XXXXXX";
    if (!mkdtemp(dir)) {
        perror("sodnf-bench: mkdtemp");
        exit(1);
    }
    printf("%d demonstrations of %d frames; times in ms: wall p50 p99 p99.9 max | CPU p50 p99 max\n", demos, NF);
    double p99_end[2] = {0, 0};
    for (int with = 0; with < 2; with++) {
        sodnf_node_opts_t o = *o0;
        o.log_demos = 2;
        if (with)
            snprintf(o.checkpoint, sizeof o.checkpoint, "%s/bench.ck", dir);
        else
            o.checkpoint[0] = 0;
        char err[512];
        lcm_t *lcm = lcm_create("memq://");
        sodnf_node_t *d = lcm ? sodnf_node_create(&o, p, lcm, NULL, 0, err, sizeof err) : NULL;
        if (!d) {
            cli_eprintf("sodnf-bench: %s\n", lcm ? err : "memq:// failed");
            exit(1);
        }
        int nf = 0, ne = 0, ns = 0;
        for (int i = 0; i < m; i++) {
            double a = now(), ac = cpu_now();
            sodnf_node_handle(d, kind[i] ? SODNF_MSG_CH_MARKER : SODNF_MSG_CH_SKELETON, buf[i], len[i]);
            double w = now() - a, c = cpu_now() - ac;
            if (kind[i] == 0) {
                fw[nf] = w;
                fc[nf++] = c;
            } else if (kind[i] == 2) {
                int64_t pres = (int64_t)sodnf_pipeline_count(sodnf_node_pipeline(d), SODNF_PIPE_PRESENTATIONS);
                if (with && pres % o.checkpoint_every == 0) {
                    sw[ns] = w;
                    sc[ns++] = c;
                } else {
                    ew[ne] = w;
                    ec[ne++] = c;
                }
            }
        }
        sodnf_node_finish(d, 0);
        printf("%s:\n", with ? (o.checkpoint_background ? "with a checkpoint every checkpoint_every presentations "
                                                           "(written in the background)"
                                                         : "with a checkpoint every checkpoint_every presentations "
                                                           "(written in place)")
                              : "without checkpoints");
        latency_line("frame (not ending a movement)", fw, fc, nf);
        latency_line(with ? "END -> centroid, no save" : "END -> centroid", ew, ec, ne);
        if (with)
            latency_line("END -> centroid, the one that saves", sw, sc, ns);
        /* every END together, for the p99 with and without */
        for (int i = 0; i < ns; i++) {
            ew[ne] = sw[i];
            ec[ne++] = sc[i];
        }
        qsort(ew, (size_t)ne, sizeof *ew, cmp);
        p99_end[with] = pct(ew, ne, 0.99);
        if (with) {
            printf("  checkpoints written %llu, failed %llu\n",
                   (unsigned long long)sodnf_node_count(d, SODNF_NODE_CHECKPOINTS),
                   (unsigned long long)sodnf_node_count(d, SODNF_NODE_CHECKPOINT_FAILED));
            qsort(sw, (size_t)ns, sizeof *sw, cmp);
            double nosave = pct(ew, ne, 0.5);
            printf("  the save's END against a median END: %.2fx (p50); p99 of every END with/without: %.2fx\n",
                   ns ? pct(sw, ns, 0.5) / nosave : NAN, p99_end[1] / p99_end[0]);
        }
        sodnf_node_destroy(d);
        lcm_destroy(lcm);
    }
    char ck[sizeof dir + 32];
    snprintf(ck, sizeof ck, "%s/bench.ck", dir);
    unlink(ck);
    snprintf(ck, sizeof ck, "%s/bench.ck.lock", dir);
    unlink(ck);
    rmdir(dir);
    free(buf), free(len), free(kind), free(fw), free(fc), free(ew), free(ec), free(sw), free(sc);
}

/* A thesis-sized trial: 15,000 presentations, c_T 30, n_som 600, n_obs 700
 * (the thesis's field, Table 4.1), 10 classes of synthetic vectors. */
static void bench_thesis_trial(int presentations, int engine)
{
    sodnf_params_t p;
    sodnf_params_thesis(&p);
    p.n_obs = 700;
    sodnf_t *s = make_engine(&p, engine);
    sodnf_rng_t r;
    sodnf_rng_seed(&r, 5);
    float *protos = NEW(float, 10 * 700);
    sodnf_synth_prototypes(protos, 10, 700, &r);
    sodnf_peak_t c;
    size_t total = sodnf_sol_stride(sodnf_sol(s)) * 600;
    double f[ROUNDS];
    for (int k = 0; k < ROUNDS; k++) {
        double t0 = now();
        for (int i = 0; i < 200; i++)
            sink += sodnf_sol_stream_sum(sodnf_sol_column(sodnf_sol(s), 0), total);
        f[k] = (now() - t0) / 200;
    }
    /* the inputs are made before the clock starts, as a trial reads them
     * from a file: the figure is the model's, not the generator's */
    float *xs = NEW(float, 700 * (size_t)presentations);
    for (int t = 0; t < presentations; t++)
        sodnf_synth_sample(protos + (t % 10) * 700, 700, 0.6, &r, xs + (size_t)t * 700);
    double floor_s = median(f, ROUNDS), t0 = now();
    int valid = 0;
    for (int t = 0; t < presentations; t++) {
        sodnf_present(s, xs + (size_t)t * 700, &c);
        valid += c.valid;
    }
    double el = now() - t0, step = el / ((double)presentations * p.c_T);
    free(xs);
    printf("%-6s %d presentations x c_T %d at n_som 600, n_obs 700: %.1f s on one core, %.1f us per "
           "step = %.2fx the floor (%.1f us); %d valid centroids\n",
           engine == SODNF_ENGINE_GRAM ? "gram" : "direct", presentations, p.c_T, el, step * 1e6,
           step / floor_s, floor_s * 1e6, valid);
    if (engine == SODNF_ENGINE_GRAM) {
        double last, max;
        int64_t n;
        sodnf_sol_gram_stats(sodnf_sol(s), &last, &max, &n);
        printf("       gram: %lld exact refreshes (every %d presentations), drift max |G - a^T a| "
               "%.2e before a refresh\n",
               (long long)n, p.gram_refresh, max);
    }
    free(protos);
    sodnf_destroy(s);
}

int main(int argc, char **argv)
{
    double budget = 0.02;
    int quick = 0, trial_only = 0, one_engine = -1, latency = 0, demos = 0;
    const char *eng = NULL;
    static sodnf_node_opts_t no;
    static sodnf_pipeline_params_t pp;
    sodnf_node_opts_default(&no);
    sodnf_pipeline_params_default(&pp);
    sodnf_config_group_t g[SODNF_NODE_GROUPS];
    sodnf_node_config_groups(&no, &pp, g);
    static const char usage[] =
        "usage: sodnf-bench [--quick]\n"
        "  cost of one step of the field against the memory floor (one streaming read of\n"
        "  the weights, measured in the same run), the FFT convolution, ingest while\n"
        "  learning and a thesis-sized trial; figures are medians, ratios are what count\n"
        "  --quick               shorter budgets (a smoke test, not a measurement)\n"
        "  --trial               only the thesis-sized trial (both engines)\n"
        "  --trial-engine E      only the trial, only engine E (direct or gram: for a profiler)\n"
        "  --latency             only the daemon's latency, at any parameters below (--preset,\n"
        "                        --n_som, --engine, --gram_refresh, --checkpoint_every,\n"
        "                        --checkpoint_background, ...): frames and END -> centroid,\n"
        "                        p50 / p99 / p99.9 / max, wall and CPU, without and with checkpoints\n"
        "  --demos N             demonstrations for --latency (default 600)\n";
    cli_spec_t spec = {"sodnf-bench", usage, "parameters of the daemon (--latency)", g, SODNF_NODE_GROUPS, &pp};
    cli_t cl;
    if (cli_begin(&cl, &spec, argc, argv) != 0)
        return cli_exit(&cl);
    while (cli_more(&cl))
        if (!cli_flag(&cl, "quick", &quick) && !cli_flag(&cl, "trial", &trial_only) &&
            !cli_flag(&cl, "latency", &latency) && !cli_opt_int(&cl, "demos", 1, 1000000, &demos)) {
            if (cli_opt(&cl, "trial_engine", &eng)) {
                one_engine = !eng ? -1 : !strcmp(eng, "direct") ? SODNF_ENGINE_DIRECT
                             : !strcmp(eng, "gram")             ? SODNF_ENGINE_GRAM
                                                                : -1;
                if (one_engine < 0)
                    cli_fail(&cl, "--trial-engine: '%s' is not direct or gram", eng ? eng : "");
            } else
                cli_param(&cl);
        }
    if (cli_end(&cl) != 0)
        return cli_exit(&cl);
    cli_free(&cl);
    if (quick)
        budget = 0.002;
    if (latency) {
        bench_latency(&no, &pp, demos ? demos : quick ? 60 : 600);
        return 0;
    }
    if (one_engine >= 0) {
        bench_thesis_trial(quick ? 500 : 15000, one_engine);
        return 0;
    }
    if (trial_only) {
        /* the two engines in one run: their ratio is the figure that travels */
        bench_thesis_trial(quick ? 500 : 15000, SODNF_ENGINE_DIRECT);
        bench_thesis_trial(quick ? 500 : 15000, SODNF_ENGINE_GRAM);
        return 0;
    }
    printf("sodnf-bench: kernels dispatched to '%s'; medians of %d interleaved rounds\n",
           sodnf_sol_kernel_variant(), ROUNDS);
    printf("floor = one streaming read of the weight matrix (the least a step can cost)\n\n");
    printf("direct: the step reads every weight; gram: the step in Gram space, plus a fixed\n"
           "part per presentation (p0 = a^T q, one read of the weights, and the share of the\n"
           "exact refreshes); scalar: a plain loop over row-major weights\n");
    printf("%6s %6s %7s %8s | %8s %6s | %8s %6s %8s %7s | %8s %6s | %6s\n", "n_som", "n_obs", "MB",
           "floor_us", "direct", "/floor", "gram", "/floor", "fixed_us", "pres_us", "scalar",
           "/floor", "active");
    int soms[] = {256, 600, 1024, 2048}, obss[] = {350, 700, 1400, 2800};
    bench_size(600, 700, budget);
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++)
            if (!(soms[i] == 600 && obss[j] == 700))
                bench_size(soms[i], obss[j], budget);
    printf("\ncircular convolution of the field, FFT (r2c/c2r) vs direct O(n^2):\n");
    printf("%6s %10s %10s %9s\n", "n_som", "fft_us", "direct_us", "speedup");
    int ns[] = {256, 600, 1024, 2048};
    for (int i = 0; i < 4; i++)
        bench_conv(ns[i]);
    {
        sodnf_params_t dp;
        sodnf_params_default(&dp);
        printf("\ningest while learning (defaults: n_som %d, n_obs %d, c_T %d, engine %s), in-process daemon:\n",
               dp.n_som, dp.n_obs, dp.c_T,
               sodnf_engine_resolve(dp.engine, dp.n_obs, dp.n_som) == SODNF_ENGINE_GRAM ? "gram" : "direct");
    }
    bench_ingest(quick ? 50 : 500);
    printf("\na thesis-sized trial (the thesis preset's field, synthetic vectors):\n");
    bench_thesis_trial(quick ? 500 : 15000, SODNF_ENGINE_DIRECT);
    bench_thesis_trial(quick ? 500 : 15000, SODNF_ENGINE_GRAM);
    return 0;
}
