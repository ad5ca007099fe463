/*
 * sodnf-trial: one batch trial, straight to the engine (no LCM, no angles).
 *
 *   sodnf-trial --make LOG ... -o V.svec [pipeline keys]   precompute once
 *   sodnf-trial V.svec --centroids C.csv [--order file|shuffle] [--order-seed S]
 *               [--passes P] [--subset N] [engine and vector keys]
 *   sodnf-trial --vectors V.csv --centroids C.csv ...       vectors as given
 *   [--weights-in W.txt] [--weights-out W.txt] [--preset NAME] [--config F]
 *   [--print-config]
 *
 * A .svec file holds each demonstration's resampled vector before scaling
 * and centring (with its label and last utime), so a trial applies the
 * statistics exactly as the daemon does: in file order, one pass, the
 * centroid CSV equals what `sodnfd --replay` and `sodnf-log` give for the
 * same log (tests/test_sodnf_trial.c). Layout: "SODNFVEC", u32 version 1,
 * u32 count, u32 n_obs, u32 M, u32 mask, u32 length + source text, then per
 * vector i64 utime, u16 length + label, f64 x[n_obs]; u64 FNV-1a hash of
 * everything before it. A --vectors CSV (label, then n_obs values per row)
 * is presented as it is, without statistics, to compare with other
 * implementations of the model (docs/model.md); so are the weights files: n_obs rows of n_som
 * values (row i: weight i of every field neuron).
 */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "cli.h"
#include "sodnf/offline/csv.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/outfile.h"
#include "sodnf/hash.h"
#include "sodnf/pipeline.h"
#include "sodnf/rng.h"

typedef struct {
    int n, n_obs, M, mask;
    int64_t *utime;
    char **label;
    double *x; /* n x n_obs */
    char source[1024];
} svec_t;

#define fnv sodnf_fnv1a

typedef struct {
    FILE *f;
    uint64_t h;
    int bad;
} wr_t;

static void put(wr_t *w, const void *d, size_t n)
{
    if (fwrite(d, 1, n, w->f) != n)
        w->bad = 1;
    w->h = fnv(w->h, d, n);
}

static int svec_write(const char *path, const svec_t *v, const char *const *inputs, int ninputs,
                      char *err, size_t errlen)
{
    sodnf_outfile_t of;
    wr_t w = {sodnf_outfile_open(&of, path, inputs, ninputs, err, errlen), SODNF_FNV_INIT, 0};
    if (!w.f)
        return -1;
    uint32_t hdr[5] = {1, (uint32_t)v->n, (uint32_t)v->n_obs, (uint32_t)v->M, (uint32_t)v->mask};
    put(&w, "SODNFVEC", 8);
    put(&w, hdr, sizeof hdr);
    uint32_t sl = (uint32_t)strlen(v->source);
    put(&w, &sl, 4);
    put(&w, v->source, sl);
    for (int i = 0; i < v->n; i++) {
        uint16_t ll = (uint16_t)strlen(v->label[i]);
        put(&w, &v->utime[i], 8);
        put(&w, &ll, 2);
        put(&w, v->label[i], ll);
        put(&w, v->x + (size_t)i * v->n_obs, sizeof(double) * (size_t)v->n_obs);
    }
    uint64_t h = w.h;
    put(&w, &h, 8);
    if (w.bad) {
        snprintf(err, errlen, "%s: write failed: %s", path, strerror(errno ? errno : EIO));
        sodnf_outfile_abort(&of);
        return -1;
    }
    return sodnf_outfile_commit(&of, err, errlen);
}

static int svec_read(const char *path, svec_t *v, char *err, size_t errlen)
{
    memset(v, 0, sizeof *v);
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    fseek(f, 0, SEEK_END);
    long size = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = size > 40 ? malloc((size_t)size) : NULL;
    if (!b || fread(b, 1, (size_t)size, f) != (size_t)size) {
        fclose(f);
        free(b);
        snprintf(err, errlen, "%s: not a vectors file (too short or unreadable)", path);
        return -1;
    }
    fclose(f);
    uint64_t stored;
    memcpy(&stored, b + size - 8, 8);
    if (memcmp(b, "SODNFVEC", 8) != 0 || fnv(SODNF_FNV_INIT, b, (size_t)size - 8) != stored) {
        free(b);
        snprintf(err, errlen, "%s: not a sodnf vectors file, or corrupt (checksum)", path);
        return -1;
    }
    uint32_t hdr[5], sl;
    size_t p = 8;
    memcpy(hdr, b + p, sizeof hdr);
    p += sizeof hdr;
    memcpy(&sl, b + p, 4);
    p += 4;
    if (hdr[0] != 1 || sl >= sizeof v->source || p + sl > (size_t)size) {
        free(b);
        snprintf(err, errlen, "%s: unsupported version or bad header", path);
        return -1;
    }
    memcpy(v->source, b + p, sl);
    v->source[sl] = 0;
    p += sl;
    v->n = (int)hdr[1];
    v->n_obs = (int)hdr[2];
    v->M = (int)hdr[3];
    v->mask = (int)hdr[4];
    v->utime = malloc(sizeof(int64_t) * (size_t)(v->n ? v->n : 1));
    v->label = calloc((size_t)(v->n ? v->n : 1), sizeof(char *));
    v->x = malloc(sizeof(double) * (size_t)v->n * v->n_obs + 1);
    for (int i = 0; i < v->n; i++) {
        uint16_t ll;
        memcpy(&v->utime[i], b + p, 8);
        memcpy(&ll, b + p + 8, 2);
        p += 10;
        v->label[i] = malloc((size_t)ll + 1);
        memcpy(v->label[i], b + p, ll);
        v->label[i][ll] = 0;
        p += ll;
        memcpy(v->x + (size_t)i * v->n_obs, b + p, sizeof(double) * (size_t)v->n_obs);
        p += sizeof(double) * (size_t)v->n_obs;
    }
    free(b);
    return 0;
}

static void svec_free(svec_t *v)
{
    for (int i = 0; i < v->n; i++)
        free(v->label[i]);
    free(v->label);
    free(v->utime);
    free(v->x);
}

static int make_vectors(int nlogs, char **logs, const char *out, sodnf_pipeline_params_t *pp)
{
    char err[SODNF_PATH_MAX + 256];
    pp->opts.learn = 0;
    sodnf_pipeline_t *pl = sodnf_pipeline_create(pp, err, sizeof err);
    if (!pl) {
        cli_eprintf("sodnf-trial: %s\n", err);
        return 2;
    }
    svec_t v = {0};
    v.n_obs = sodnf_pipeline_params(pl)->eng.n_obs;
    v.M = pp->vec.M;
    v.mask = pp->vec.mask;
    int cap = 0;
    for (int L = 0; L < nlogs; L++) {
        snprintf(v.source + strlen(v.source), sizeof v.source - strlen(v.source), "%s%s", L ? " " : "", logs[L]);
        sodnf_log_reader_t *log = sodnf_log_open(logs[L], 0, err, sizeof err);
        if (!log) {
            cli_eprintf("sodnf-trial: %s\n", err);
            return 1;
        }
        sodnf_log_event_t e_;
        const sodnf_log_event_t *ev = &e_;
        int lr;
        while ((lr = sodnf_log_next(log, &e_, err, sizeof err)) > 0) {
            sodnf_pipeline_out_t o;
            memset(&o, 0, sizeof o);
            if (!strcmp(ev->channel, SODNF_MSG_CH_SKELETON)) {
                sodnf_joints_frame_t f;
                if (sodnf_msg_decode_frame(ev->data, ev->datalen, &f) == SODNF_MSG_OK)
                    sodnf_pipeline_frame(pl, &f, &o);
            } else if (!strcmp(ev->channel, SODNF_MSG_CH_MARKER)) {
                int64_t ut, body;
                int e;
                char label[SODNF_SEGMENT_LABEL_MAX];
                if (sodnf_msg_decode_marker(ev->data, ev->datalen, &ut, &body, &e, label, sizeof label) == SODNF_MSG_OK)
                    sodnf_pipeline_marker(pl, ut, body, e, label, &o);
            }
            if (!o.raw)
                continue;
            if (v.n == cap) {
                cap = cap ? 2 * cap : 256;
                v.utime = realloc(v.utime, sizeof(int64_t) * (size_t)cap);
                v.label = realloc(v.label, sizeof(char *) * (size_t)cap);
                v.x = realloc(v.x, sizeof(double) * (size_t)cap * v.n_obs);
            }
            memcpy(v.x + (size_t)v.n * v.n_obs, o.raw, sizeof(double) * (size_t)v.n_obs);
            v.utime[v.n] = o.demo_utime;
            v.label[v.n] = strdup(o.label);
            v.n++;
        }
        sodnf_log_close(log);
        sodnf_pipeline_finish(pl);
        if (lr < 0) {
            cli_eprintf("sodnf-trial: %s\nsodnf-trial: no vectors written\n", err);
            svec_free(&v);
            sodnf_pipeline_destroy(pl);
            return 1;
        }
    }
    int rc = svec_write(out, &v, (const char *const *)logs, nlogs, err, sizeof err);
    if (rc)
        cli_eprintf("sodnf-trial: %s\n", err);
    else
        cli_eprintf("sodnf-trial: %d vectors (n_obs %d) from %d log%s to %s\n", v.n, v.n_obs, nlogs,
                nlogs > 1 ? "s" : "", out);
    svec_free(&v);
    sodnf_pipeline_destroy(pl);
    return rc ? 1 : 0;
}

static int write_weights(const char *path, sodnf_t *s, const char *const *inputs, int n, char *err,
                         size_t errlen)
{
    sodnf_sol_t *sol = sodnf_sol(s);
    int n_obs = sodnf_sol_n_obs(sol), n_som = sodnf_sol_n_som(sol);
    sodnf_outfile_t of;
    FILE *f = sodnf_outfile_open(&of, path, inputs, n, err, errlen);
    if (!f)
        return -1;
    for (int i = 0; i < n_obs; i++)
        for (int j = 0; j < n_som; j++)
            fprintf(f, "%.9g%c", sodnf_sol_column(sol, j)[i], j + 1 < n_som ? ' ' : '\n');
    return sodnf_outfile_commit(&of, err, errlen);
}

static int read_weights(const char *path, sodnf_t *s, char *err, size_t errlen)
{
    sodnf_sol_t *sol = sodnf_sol(s);
    int n_obs = sodnf_sol_n_obs(sol), n_som = sodnf_sol_n_som(sol);
    float *w = malloc(sizeof(float) * (size_t)n_obs * n_som);
    if (!w) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = sodnf_weights_read(path, n_obs, n_som, w, err, errlen);
    if (rc == 0)
        sodnf_sol_set_weights(sol, w);
    free(w);
    return rc;
}

int main(int argc, char **argv)
{
    sodnf_pipeline_params_t pp;
    sodnf_pipeline_params_default(&pp);
    sodnf_config_group_t g[SODNF_PIPELINE_GROUPS];
    sodnf_pipeline_config_groups(&pp, g);
    const char *svec_path = NULL, *csv_vectors = NULL, *out = NULL, *centroids = NULL, *win = NULL, *wout = NULL,
               *stats = NULL;
    int make = 0, shuffle = 0, passes = 1, subset = 0;
    uint64_t order_seed = 1;
    char *logs[1024];
    int nlogs = 0;
    char err[1024];
    static const char usage[] =
        "usage: sodnf-trial --make LOG ... -o V.svec [keys]\n"
        "       sodnf-trial V.svec | --vectors V.csv --centroids C.csv [options] [keys]\n"
        "  --make LOG ...        precompute each demonstration's resampled vector once\n"
        "  -o V.svec             (with --make) where to write them\n"
        "  --centroids C.csv     the centroid table of the trial\n"
        "  --vectors V.csv       present these vectors as given (label, then n_obs values),\n"
        "                        without statistics\n"
        "  --order file|shuffle  presentation order of each pass (default file)\n"
        "  --order_seed S        seed of the shuffle (default 1)\n"
        "  --passes P            passes over the vectors (default 1)\n"
        "  --subset N            a random N of them per pass\n"
        "  --stats FILE          frozen vector statistics (from sodnf-angles --stats)\n"
        "  --weights_in W.txt    initial weights: n_obs rows of n_som values\n"
        "  --weights_out W.txt   the learnt weights, in the same layout\n"
        "  --preset NAME         engine parameters: default, faithful or thesis\n";
    cli_spec_t spec = {"sodnf-trial", usage, "every parameter of the pipeline", g,
                       SODNF_PIPELINE_GROUPS, &pp};
    cli_t c;
    if (cli_begin(&c, &spec, argc, argv) != 0)
        return cli_exit(&c);
    while (cli_more(&c)) {
        const char *order = NULL, *pos = NULL;
        if (cli_opt(&c, "order", &order)) {
            if (order && strcmp(order, "file") && strcmp(order, "shuffle"))
                cli_fail(&c, "--order: '%s' is not file or shuffle", order);
            shuffle = order && !strcmp(order, "shuffle");
        } else if (cli_flag(&c, "make", &make) || cli_opt(&c, "o", &out) ||
                   cli_opt(&c, "centroids", &centroids) || cli_opt(&c, "vectors", &csv_vectors) ||
                   cli_opt(&c, "weights_in", &win) || cli_opt(&c, "weights_out", &wout) ||
                   cli_opt(&c, "stats", &stats) || cli_opt_u64(&c, "order_seed", &order_seed) ||
                   cli_opt_int(&c, "passes", 1, 10000, &passes) ||
                   cli_opt_int(&c, "subset", 1, 1 << 30, &subset)) {
        } else if (cli_positional(&c, &pos)) {
            if (make && nlogs < 1024)
                logs[nlogs++] = (char *)pos;
            else if (!svec_path && !make)
                svec_path = pos;
            else
                cli_fail(&c, "unexpected '%s'", pos);
        } else
            cli_param(&c);
    }
    if (cli_end(&c) != 0)
        return cli_exit(&c);
    if (make) {
        if (!out || !nlogs) {
            cli_eprintf("sodnf-trial: --make needs logs and -o V.svec\n");
            return 2;
        }
        return make_vectors(nlogs, logs, out, &pp);
    }
    if ((!svec_path && !csv_vectors) || !centroids) {
        cli_eprintf("sodnf-trial: give V.svec or --vectors V.csv, and --centroids C.csv (see --help)\n");
        return 2;
    }
    /* the inputs */
    svec_t v = {0};
    sodnf_vectors_t cv = {0};
    int n, n_obs;
    if (svec_path) {
        if (svec_read(svec_path, &v, err, sizeof err) < 0) {
            cli_eprintf("sodnf-trial: %s\n", err);
            return 1;
        }
        if (v.M != pp.vec.M || v.mask != pp.vec.mask) {
            cli_eprintf("sodnf-trial: %s was made with M %d mask %d; this run has M %d mask %d\n", svec_path, v.M,
                    v.mask, pp.vec.M, pp.vec.mask);
            return 2;
        }
        n = v.n;
        n_obs = v.n_obs;
    } else {
        if (sodnf_vectors_read(csv_vectors, &cv, err, sizeof err) < 0) {
            cli_eprintf("sodnf-trial: %s\n", err);
            return 1;
        }
        n = cv.n;
        n_obs = cv.dim;
    }
    /* precomputed vectors enter the pipeline at its vector step, so a
     * trial applies statistics, scaling and the engine exactly as the
     * daemon does; --vectors CSV goes straight to the engine */
    sodnf_pipeline_t *pl = NULL;
    sodnf_t *eng = NULL;
    sodnf_vector_t *vec = NULL;
    if (svec_path) {
        pl = sodnf_pipeline_create(&pp, err, sizeof err);
        if (pl) {
            eng = sodnf_pipeline_engine(pl);
            vec = sodnf_pipeline_vector(pl);
        }
    } else {
        pp.eng.n_obs = n_obs;
        eng = sodnf_create(&pp.eng, err, sizeof err);
    }
    if (!eng) {
        cli_eprintf("sodnf-trial: %s\n", err);
        return 2;
    }
    if (svec_path && sodnf_vector_n_obs(vec) != n_obs) {
        int here = sodnf_vector_n_obs(vec);
        cli_eprintf("sodnf-trial: %s has n_obs %d, the vector layout gives %d%s\n", svec_path, n_obs, here,
                    here == 2 * n_obs   ? " (the file holds one arm's vectors: --side right or left)"
                    : 2 * here == n_obs ? " (the file holds both arms' vectors: --side both)"
                                        : "");
        return 2;
    }
    if (stats && !vec) {
        cli_eprintf("sodnf-trial: --stats applies to .svec vectors, not to --vectors\n");
        return 2;
    }
    if (stats && sodnf_vector_load_stats(vec, stats, err, sizeof err) < 0) {
        cli_eprintf("sodnf-trial: %s\n", err);
        return 2;
    }
    if (win && read_weights(win, eng, err, sizeof err) < 0) {
        cli_eprintf("sodnf-trial: %s\n", err);
        return 2;
    }
    const char *ins[] = {svec_path, csv_vectors, win, stats};
    {
        sodnf_path_use_t use[6 + CLI_MAX_READ] = {{"the vectors", svec_path, 0},   {"--vectors", csv_vectors, 0},
                                                  {"--weights_in", win, 0},        {"--stats", stats, 0},
                                                  {"--centroids", centroids, 1},   {"--weights_out", wout, 1}};
        int nu = cli_inputs_add(&c, use, 6, 6 + CLI_MAX_READ);
        if (sodnf_paths_distinct(use, nu, err, sizeof err) < 0) {
            cli_eprintf("sodnf-trial: %s\n", err);
            return 2;
        }
    }
    if (wout && !strcmp(wout, centroids)) {
        cli_eprintf("sodnf-trial: --centroids and --weights_out are both %s\n", centroids);
        return 2;
    }
    if (wout && sodnf_outfile_probe(wout, ins, 4, err, sizeof err) < 0) { /* before the table is written */
        cli_eprintf("sodnf-trial: %s: nothing written\n", err);
        return 1;
    }
    sodnf_outfile_t cof;
    FILE *cf = sodnf_outfile_open(&cof, centroids, ins, 4, err, sizeof err);
    if (!cf) {
        cli_eprintf("sodnf-trial: %s\n", err);
        return 1;
    }
    fprintf(cf, "# sodnf-trial %s, %d vectors, order %s (seed %" PRIu64 "), %d pass%s%s\n",
            svec_path ? svec_path : csv_vectors, n, shuffle ? "shuffled" : "file", order_seed, passes,
            passes > 1 ? "es" : "", subset ? ", a random subset" : "");
    fprintf(cf, "# daemon config, seed %" PRIu64 ":\n", pp.eng.seed);
    sodnf_config_print(cf, g, SODNF_PIPELINE_GROUPS, "# ");
    fprintf(cf, "%s\n", SODNF_CENTROIDS_HEADER);
    int *order = malloc(sizeof(int) * (size_t)(n ? n : 1));
    sodnf_rng_t r;
    sodnf_rng_seed(&r, order_seed);
    float *q = malloc(sizeof(float) * (size_t)n_obs);
    int64_t idx = 0;
    cli_progress_t prog;
    cli_progress_init(&prog, "sodnf-trial");
    double t0 = cli_now();
    int m = subset && subset < n ? subset : n, dropped = 0, first_dropped = -1;
    for (int pass = 0; pass < passes; pass++) {
        for (int i = 0; i < n; i++)
            order[i] = i;
        if (shuffle || (subset && subset < n))
            for (int i = n - 1; i > 0; i--) {
                int j = (int)sodnf_rng_below(&r, (uint64_t)i + 1), t = order[i];
                order[i] = order[j];
                order[j] = t;
            }
        for (int k = 0; k < m; k++) {
            int i = order[k];
            sodnf_peak_t cen;
            const char *label;
            int64_t ut;
            int place = -1, novel = -1;
            double dist = NAN, score = NAN;
            if (svec_path) {
                sodnf_pipeline_out_t o;
                if (sodnf_pipeline_raw(pl, v.x + (size_t)i * n_obs, v.label[i], v.utime[i], &o) < 0 ||
                    !o.presented) {
                    if (!dropped++)
                        first_dropped = i;
                    continue;
                }
                cen = o.centroid;
                place = o.place;
                dist = o.place_distance;
                score = o.novelty_score;
                novel = o.novel;
                label = v.label[i];
                ut = v.utime[i];
            } else {
                memcpy(q, cv.x + (size_t)i * n_obs, sizeof(float) * (size_t)n_obs);
                if (sodnf_present(eng, q, &cen) < 0) {
                    if (!dropped++)
                        first_dropped = i;
                    continue;
                }
                label = cv.label[i];
                ut = i;
            }
            sodnf_centroids_write_row(cf, idx++, ut, label, cen.valid, cen.centre, cen.weighted,
                                      cen.region_length, cen.peak, pp.eng.n_som, place, 1 - cen.fit, dist, score,
                                      novel);
            if ((idx & 63) == 0)
                cli_progress_update(&prog, (double)idx, (double)m * passes, "presentations");
        }
    }
    cli_progress_end(&prog);
    if (dropped) {
        char safe[128];
        /* a trial that skipped some of its vectors is not the trial asked for */
        cli_eprintf("sodnf-trial: %d presentation%s refused by the field (the first: vector %d, '%s': a value "
                        "that is not finite once scaled); nothing written\n",
                dropped, dropped > 1 ? "s" : "", first_dropped + 1,
                sodnf_text_safe(svec_path ? v.label[first_dropped] : cv.label[first_dropped], safe, sizeof safe));
        sodnf_outfile_abort(&cof);
        return 1;
    }
    if (sodnf_outfile_commit(&cof, err, sizeof err) < 0) {
        cli_eprintf("sodnf-trial: %s\n", err);
        return 1;
    }
    double el = cli_now() - t0;
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    cli_eprintf("sodnf-trial: %" PRId64 " presentations in %.2f s (%.1f us per step), peak memory %ld MB, centroids in %s\n",
            idx, el, idx ? el / ((double)idx * pp.eng.c_T) * 1e6 : 0, ru.ru_maxrss / 1024, centroids);
    if (sodnf_get_params(eng)->engine == SODNF_ENGINE_GRAM) {
        double last, max;
        int64_t nref;
        sodnf_sol_gram_stats(sodnf_sol(eng), &last, &max, &nref);
        cli_eprintf("sodnf-trial: gram engine: %" PRId64 " exact refreshes of G (every %d presentations), "
                        "largest drift |G - a^T a| corrected %.3g\n",
                nref, pp.eng.gram_refresh, max);
    }
    if (wout && write_weights(wout, eng, ins, 4, err, sizeof err) != 0) {
        cli_eprintf("sodnf-trial: %s\n", err);
        return 1;
    }
    free(order);
    free(q);
    if (pl)
        sodnf_pipeline_destroy(pl);
    else
        sodnf_destroy(eng);
    cli_free(&c);
    if (svec_path)
        svec_free(&v);
    else
        sodnf_vectors_free(&cv);
    return 0;
}
