/*
 * sodnf-demo-engine: the engine alone on generated clustered inputs.
 *
 * K classes of synthetic vectors (zero-mean prototypes plus noise) are
 * presented in shuffled passes; each pass prints where every class's
 * presentations ended on the ring, and the end prints the separation:
 * the smallest gap between class positions against the largest spread of
 * a class. Usage: sodnf-demo-engine [--classes K] [--per N] [--passes P]
 * [--noise X] [--data_seed S] [--quiet 1] [engine --key=value ...]
 *
 * The last line counts the field's regimes over all presentations (one
 * peak, several, none, the whole ring) and the active region's length:
 * docs/parameters.md is measured with it.
 */
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CLI_PROG "sodnf-demo-engine"
#include "cli.h"
#include "sodnf/sodnf.h"
#include "sodnf/offline/synth.h"

/* an allocation that cannot fail quietly: a message and exit 1 (tools/cli) */

typedef struct {
    int classes, per, passes;
    double noise;
    uint64_t data_seed;
    int quiet;
} demo_opts_t;

static const sodnf_config_key_t demo_keys[] = {
    {"classes", SODNF_CONFIG_INT, offsetof(demo_opts_t, classes), 2, 26, "", "classes of inputs", NULL},
    {"per", SODNF_CONFIG_INT, offsetof(demo_opts_t, per), 1, 100000, "", "inputs per class and pass", NULL},
    {"passes", SODNF_CONFIG_INT, offsetof(demo_opts_t, passes), 1, 1000, "", "shuffled passes", NULL},
    {"noise", SODNF_CONFIG_DOUBLE, offsetof(demo_opts_t, noise), 0, 100, "", "noise relative to a prototype", NULL},
    {"data_seed", SODNF_CONFIG_U64, offsetof(demo_opts_t, data_seed), 0, 0, "", "seed of the data and orders", NULL},
    {"quiet", SODNF_CONFIG_BOOL, offsetof(demo_opts_t, quiet), 0, 1, "", "print only the summary lines", NULL},
};

#define PI 3.14159265358979323846

int cmp_int(const void *a, const void *b)
{
    return *(const int *)a - *(const int *)b;
}

int main(int argc, char **argv)
{
    demo_opts_t o = {6, 25, 3, 0.6, 7, 0};
    sodnf_pipeline_params_t pp; /* the engine's part alone is used */
    sodnf_pipeline_params_default(&pp);
    sodnf_params_t p;
    size_t nk;
    const sodnf_config_key_t *pk = sodnf_params_keys(&nk);
    sodnf_config_group_t g[2] = {{demo_keys, sizeof demo_keys / sizeof demo_keys[0], &o}, {pk, nk, &pp.eng}};
    char err[512];
    static const char usage[] =
        "usage: sodnf-demo-engine [--key=value ...]\n"
        "  the engine alone on synthetic clustered vectors: how well it groups them\n"
        "  --preset NAME         engine parameters: default, faithful or thesis\n"
        "  --params_markdown     print the engine's parameters as a Markdown table\n";
    cli_spec_t spec = {"sodnf-demo-engine", usage, "demo and engine parameters", g, 2, &pp};
    cli_t cl;
    int markdown = 0;
    if (cli_begin(&cl, &spec, argc, argv) != 0)
        return cli_exit(&cl);
    while (cli_more(&cl))
        if (!cli_flag(&cl, "params_markdown", &markdown))
            cli_param(&cl);
    if (cli_end(&cl) != 0)
        return cli_exit(&cl);
    cli_free(&cl);
    p = pp.eng;
    if (markdown) {
        sodnf_config_markdown(stdout, &g[1], 1);
        return 0;
    }
    sodnf_t *s = sodnf_create(&p, err, sizeof err);
    if (!s) {
        cli_eprintf("sodnf-demo-engine: %s\n", err);
        return 2;
    }
    int K = o.classes, n = K * o.per, nobs = p.n_obs, nsom = p.n_som;
    sodnf_rng_t r;
    sodnf_rng_seed(&r, o.data_seed);
    float *protos = NEW(float, K * nobs), *x = NEW(float, nobs);
    int *order = NEW(int, n), *lens = NEW(int, n * o.passes);
    double *pos = NEW(double, n);
    long single = 0, several = 0, none = 0, whole = 0, nlen = 0;
    sodnf_synth_prototypes(protos, K, nobs, &r);
    for (int i = 0; i < n; i++)
        order[i] = i % K;
    printf("# sodnf engine demo: %d classes x %d inputs, %d passes, noise %.2f, data seed %" PRIu64
           "\n# engine:\n",
           K, o.per, o.passes, o.noise, o.data_seed);
    sodnf_config_print(stdout, &g[1], 1, "#   ");
    double mean[26], spread[26];
    int invalid = 0;
    for (int pass = 0; pass < o.passes; pass++) {
        sodnf_synth_shuffle(order, n, &r);
        invalid = 0;
        for (int t = 0; t < n; t++) {
            sodnf_synth_sample(protos + order[t] * nobs, nobs, o.noise, &r, x);
            sodnf_peak_t c;
            sodnf_present(s, x, &c);
            pos[t] = c.valid ? c.centre : -1;
            invalid += !c.valid;
            if (c.region_length == 0)
                none++;
            else if (c.region_length == nsom)
                whole++;
            else if (c.num_regions > 1)
                several++;
            else {
                single++;
                lens[nlen++] = c.region_length;
            }
        }
        FILE *out = o.quiet ? NULL : stdout;
        if (out)
            fprintf(out, "\npass %d: where each class's presentations ended (neurons 0..%d)\n", pass + 1,
               nsom - 1);
        if (out)
            fprintf(out, "  class   mean  spread  positions (first 12)\n");
        for (int k = 0; k < K; k++) {
            double sx = 0, sy = 0;
            int cnt = 0;
            for (int t = 0; t < n; t++)
                if (order[t] == k && pos[t] >= 0) {
                    sx += cos(2 * PI * pos[t] / nsom);
                    sy += sin(2 * PI * pos[t] / nsom);
                    cnt++;
                }
            mean[k] = cnt ? fmod(atan2(sy, sx) * nsom / (2 * PI) + nsom, nsom) : -1;
            spread[k] = 0;
            if (out)
                fprintf(out, "  %5c %6.1f", 'A' + k, mean[k]);
            int shown = 0;
            char line[256] = "";
            for (int t = 0; t < n; t++)
                if (order[t] == k) {
                    if (pos[t] >= 0 && mean[k] >= 0) {
                        double d = fabs(sodnf_centroid_ring_diff(mean[k], pos[t], nsom));
                        spread[k] = d > spread[k] ? d : spread[k];
                    }
                    if (shown++ < 12)
                        snprintf(line + strlen(line), sizeof line - strlen(line), " %.0f",
                                 pos[t]);
                }
            if (out)
                fprintf(out, "  %6.1f %s\n", spread[k], line);
        }
        if (out)
            fprintf(out, "  presentations without a single valid peak: %d of %d\n", invalid, n);
    }
    double gap = nsom, worst = 0;
    for (int a = 0; a < K; a++) {
        worst = spread[a] > worst ? spread[a] : worst;
        for (int b = a + 1; b < K; b++) {
            double d = fabs(sodnf_centroid_ring_diff(mean[a], mean[b], nsom));
            gap = d < gap ? d : gap;
        }
    }
    printf("\nseparation after pass %d: closest two classes %.1f neurons apart, widest class "
           "spread +-%.1f: %s\n",
           o.passes, gap, worst, gap > 2 * worst ? "every class has its own place" : "classes overlap");
    long total = (long)n * o.passes;
    qsort(lens, nlen, sizeof(int), cmp_int);
    printf("regimes over %ld presentations: one peak %.1f%%, several %.1f%%, none %.1f%%, "
           "whole ring %.1f%%; region length p5/median/p95 %d/%d/%d neurons\n",
           total, 100.0 * single / total, 100.0 * several / total, 100.0 * none / total,
           100.0 * whole / total, nlen ? lens[nlen / 20] : 0, nlen ? lens[nlen / 2] : 0,
           nlen ? lens[nlen - 1 - nlen / 20] : 0);
    free(lens);
    free(protos);
    free(x);
    free(order);
    free(pos);
    sodnf_destroy(s);
    return 0;
}
