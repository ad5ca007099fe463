/*
 * sodnf-sweep: grids of batch trials, on this machine or a cluster.
 *
 *   sodnf-sweep SPEC --vectors V.svec --out DIR [-j N]     run what is not done
 *   sodnf-sweep SPEC --vectors V.svec --out DIR --emit parallel|slurm
 *   sodnf-sweep SPEC --vectors V.svec --out DIR --merge    rankings only
 *
 * SPEC, one "key = value ..." per line ('#' comments):
 *   k_bp = 0.5 0.7 0.9          a parameter and its values (any engine or
 *   tau_a = 1800 3600 7200      vector key of sodnf-trial)
 *   mode = grid                 grid: every combination; each: one parameter
 *                               at a time, the others at their first value
 *   trials = 5                  trials per combination (seeds 1..trials:
 *                               presentation order and engine seed)
 *   passes = 2                  passes over the vectors per trial
 *   score_from = half           presentations scored: half (the last pass
 *                               of two), or a number
 *   criterion = action[=MAP]    as sodnf-group's --criterion (repeatable)
 * Every job writes DIR/jobs/cCOMBO_tTRIAL.csv through a temporary file and
 * a rename, so a killed sweep resumes where it stopped: finished jobs are
 * never run again. Results: DIR/scores.csv and DIR/ranking.txt. Jobs run
 * as argument vectors, never through a shell; the emitted job lines quote
 * every argument.
 */
/* realpath */
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <math.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "sodnf/offline/csv.h"
#include "sodnf/outfile.h"
#include "sodnf/pipeline.h"

#define MAXP 16
#define MAXV 32

typedef struct {
    char key[64];
    char val[MAXV][64];
    int nval;
} param_t;

typedef struct {
    param_t p[MAXP];
    int np, each, trials, passes, score_from; /* score_from < 0: half */
    char crit[8][512];
    int ncrit;
    int rank_by; /* RB_*: the readout the ranking sorts by */
    /* the files this run reads (the spec, the vectors, --config files):
     * none of its outputs may be one of them */
    const char *inputs[2 + CLI_MAX_READ];
    int ninputs;
} spec_t;

/* The readouts a ranking shows (each as mean and sd over trials), the
 * first four sortable: the ring cut into k arcs, the k-free places, the
 * daemon's online places, the field's own groups. */
enum { RB_RING, RB_PLACES, RB_ONLINE, RB_GROUPS, RB_N };
static const char *const rb_names[RB_N] = {"ring", "places", "online", "groups"};
static const char *const rb_what[RB_N] = {"the ring cut into k arcs", "the field's k-free places",
                                          "the daemon's online places", "the field's own groups"};

/* Per combination and criterion: sums over its trials */
typedef struct {
    double n, agree, exact, succ, groups;
    double sum[RB_N], sq[RB_N];
} agg_t;

static int known_key(const char *k)
{
    sodnf_pipeline_params_t pp;
    sodnf_pipeline_params_default(&pp);
    sodnf_config_group_t g[SODNF_PIPELINE_GROUPS];
    sodnf_pipeline_config_groups(&pp, g);
    for (int i = 0; i < SODNF_PIPELINE_GROUPS; i++)
        for (size_t j = 0; j < g[i].nkeys; j++)
            if (!strcmp(g[i].keys[j].name, k))
                return 1;
    return 0;
}

/* Check one value by setting it on a scratch copy of the parameters. */
static int valid_value(const char *k, const char *v, char *err, size_t errlen)
{
    sodnf_pipeline_params_t pp;
    sodnf_pipeline_params_default(&pp);
    sodnf_config_group_t g[SODNF_PIPELINE_GROUPS];
    sodnf_pipeline_config_groups(&pp, g);
    return sodnf_config_set(g, SODNF_PIPELINE_GROUPS, k, v, err, errlen);
}

/* The values tok[0..nt) of key on line ln of the spec at path, into s:
 * 0, or -1 with "PATH:LINE: reason" in err. */
static int spec_values(spec_t *s, const char *path, int ln, const char *key, char **tok, int nt, char *err,
                       size_t errlen)
{
    char msg[512];
    if (!strcmp(key, "mode") || !strcmp(key, "trials") || !strcmp(key, "passes") || !strcmp(key, "score_from")) {
        char *e;
        long v = strtol(tok[0], &e, 10);
        if (nt != 1)
            goto one_value;
        if (!strcmp(key, "mode")) {
            if (strcmp(tok[0], "grid") && strcmp(tok[0], "each")) {
                snprintf(err, errlen, "%s:%d: mode: '%s' is not grid or each", path, ln, tok[0]);
                return -1;
            }
            s->each = !strcmp(tok[0], "each");
        } else if (!strcmp(key, "score_from") && !strcmp(tok[0], "half"))
            s->score_from = -1;
        else if (*e || v < (strcmp(key, "score_from") ? 1 : 0) || v > (strcmp(key, "score_from") ? 10000 : 100000000)) {
            snprintf(err, errlen, "%s:%d: %s: '%s' is not a valid count", path, ln, key, tok[0]);
            return -1;
        } else if (!strcmp(key, "trials"))
            s->trials = (int)v;
        else if (!strcmp(key, "passes"))
            s->passes = (int)v;
        else
            s->score_from = (int)v;
        return 0;
    }
    if (!strcmp(key, "rank_by")) {
        if (nt != 1)
            goto one_value;
        for (int q = 0; q < RB_N; q++)
            if (!strcmp(tok[0], rb_names[q])) {
                s->rank_by = q;
                return 0;
            }
        snprintf(err, errlen, "%s:%d: rank_by: '%s' is not ring, places, online or groups", path, ln, tok[0]);
        return -1;
    }
    if (!strcmp(key, "criterion")) {
        if (nt != 1)
            goto one_value;
        for (int q = 0; q < s->ncrit; q++)
            if (!strcmp(s->crit[q], tok[0])) {
                snprintf(err, errlen, "%s:%d: criterion %s given twice", path, ln, tok[0]);
                return -1;
            }
        if (s->ncrit == 8) {
            snprintf(err, errlen, "%s:%d: more than 8 criteria", path, ln);
            return -1;
        }
        snprintf(s->crit[s->ncrit++], sizeof s->crit[0], "%s", tok[0]);
        return 0;
    }
    if (!known_key(key)) {
        snprintf(err, errlen, "%s:%d: %s: not a parameter of sodnf-trial", path, ln, key);
        return -1;
    }
    /* the precomputed vectors were resampled with these: one value says
     * which vectors the file holds (side = right for one arm's); more
     * are a sweep over .svec files, one per value */
    static const char *const made_with[] = {"side", "M", "mask", "path_share", "path_floor"};
    for (size_t q = 0; q < sizeof made_with / sizeof made_with[0] && nt > 1; q++)
        if (!strcmp(key, made_with[q])) {
            snprintf(err, errlen,
                     "%s:%d: %s: the vectors are made with it (sodnf-trial --make LOG --%s VALUE -o V.svec): "
                     "sweep each value's .svec on its own",
                     path, ln, key, key);
            return -1;
        }
    if (nt > MAXV) {
        snprintf(err, errlen, "%s:%d: %s: more than %d values", path, ln, key, MAXV);
        return -1;
    }
    if (s->np == MAXP) {
        snprintf(err, errlen, "%s:%d: more than %d parameters", path, ln, MAXP);
        return -1;
    }
    param_t *pr = &s->p[s->np++];
    snprintf(pr->key, sizeof pr->key, "%s", key);
    for (int i = 0; i < nt; i++) {
        if (valid_value(key, tok[i], msg, sizeof msg) < 0) {
            snprintf(err, errlen, "%s:%d: %s", path, ln, msg);
            return -1;
        }
        snprintf(pr->val[i], sizeof pr->val[i], "%s", tok[i]);
    }
    pr->nval = nt;
    return 0;
one_value:
    snprintf(err, errlen, "%s:%d: %s takes one value", path, ln, key);
    return -1;
}

static int parse_spec(const char *path, spec_t *s, char *err, size_t errlen)
{
    memset(s, 0, sizeof *s);
    s->trials = 5;
    s->passes = 2;
    s->score_from = -1;
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    char line[4096];
    int ln = 0, nseen = 0;
    struct {
        char key[64];
        int line;
    } seen[256];
    while (fgets(line, sizeof line, f)) {
        ln++;
        char *h = strchr(line, '#');
        if (h)
            *h = 0;
        char *eq = strchr(line, '=');
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        if (!*p || *p == '\n')
            continue;
        if (!eq) {
            snprintf(err, errlen, "%s:%d: expected 'key = value ...'", path, ln);
            fclose(f);
            return -1;
        }
        *eq = 0;
        char key[64];
        if (sscanf(p, "%63s", key) != 1) {
            snprintf(err, errlen, "%s:%d: no key before '='", path, ln);
            fclose(f);
            return -1;
        }
        /* a key twice: which of the two is meant cannot be known
         * (criterion lines add up: one per criterion) */
        for (int q = 0; q < nseen && strcmp(key, "criterion"); q++)
            if (!strcmp(seen[q].key, key)) {
                snprintf(err, errlen, "%s:%d: %s already given on line %d", path, ln, key, seen[q].line);
                fclose(f);
                return -1;
            }
        if (nseen < (int)(sizeof seen / sizeof seen[0])) {
            snprintf(seen[nseen].key, sizeof seen[nseen].key, "%s", key);
            seen[nseen++].line = ln;
        }
        char *vals = eq + 1;
        char *tok[MAXV + 1];
        int nt = 0;
        for (char *t = strtok(vals, " \t\r\n"); t && nt <= MAXV; t = strtok(NULL, " \t\r\n"))
            tok[nt++] = t;
        if (nt == 0) {
            snprintf(err, errlen, "%s:%d: %s: no value", path, ln, key);
            fclose(f);
            return -1;
        }
        if (spec_values(s, path, ln, key, tok, nt, err, errlen) < 0) {
            fclose(f);
            return -1;
        }
    }
    fclose(f);
    if (s->np == 0) {
        snprintf(err, errlen, "%s: no parameter to sweep", path);
        return -1;
    }
    /* refuse rather than spend days: more jobs than this is a typo */
    double jobs = s->trials;
    for (int i = 0; i < s->np && !s->each; i++)
        jobs *= s->p[i].nval;
    if (jobs > 1e6) {
        snprintf(err, errlen, "%s: %.0f jobs (combinations x trials): more than 1,000,000", path, jobs);
        return -1;
    }
    return 0;
}

/* Combination c: the value index of each parameter. */
static int combos(const spec_t *s)
{
    if (s->each) {
        int n = 1;
        for (int i = 0; i < s->np; i++)
            n += s->p[i].nval - 1;
        return n;
    }
    int n = 1;
    for (int i = 0; i < s->np; i++)
        n *= s->p[i].nval;
    return n;
}

static void combo_values(const spec_t *s, int c, int *vi)
{
    memset(vi, 0, sizeof(int) * MAXP);
    if (s->each) { /* 0: every parameter at its first value; then one at a time */
        int k = c - 1;
        for (int i = 0; i < s->np && k >= 0; i++) {
            if (k < s->p[i].nval - 1) {
                vi[i] = k + 1;
                return;
            }
            k -= s->p[i].nval - 1;
        }
        return;
    }
    for (int i = s->np - 1; i >= 0; i--) {
        vi[i] = c % s->p[i].nval;
        c /= s->p[i].nval;
    }
}

static void combo_name(const spec_t *s, int c, char *buf, size_t len)
{
    int vi[MAXP];
    combo_values(s, c, vi);
    buf[0] = 0;
    for (int i = 0; i < s->np; i++)
        snprintf(buf + strlen(buf), len - strlen(buf), "%s%s=%s", i ? " " : "", s->p[i].key, s->p[i].val[vi[i]]);
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

/* One job as an argument vector: no shell ever sees a spec value or a
 * path. sodnf-trial writes its table through a temporary file and renames
 * it into place, so a finished job is one whose table exists. The strings
 * live in store (cap bytes); argv gets at most MAXARGS entries. */
#define MAXARGS (16 + MAXP)
static int job_argv(const spec_t *s, const char *trial_bin, const char *vec, const char *dir, int c, int t,
                    char *store, size_t cap, char **argv)
{
    int vi[MAXP], n = 0;
    size_t used = 0;
    combo_values(s, c, vi);
    char seed[32], passes[32], out[4200];
    snprintf(seed, sizeof seed, "%d", t + 1);
    snprintf(passes, sizeof passes, "%d", s->passes);
    snprintf(out, sizeof out, "%s/jobs/c%d_t%d.csv", dir, c, t);
    const char *fixed[] = {trial_bin, vec, "--order", "shuffle", "--order_seed", seed, "--seed", seed,
                           "--passes", passes};
    char kv[MAXP][160];
    for (int i = 0; i < s->np; i++)
        snprintf(kv[i], sizeof kv[i], "--%s=%s", s->p[i].key, s->p[i].val[vi[i]]);
    const char *all[MAXARGS];
    int na = 0;
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++)
        all[na++] = fixed[i];
    for (int i = 0; i < s->np; i++)
        all[na++] = kv[i];
    all[na++] = "--centroids";
    all[na++] = out;
    for (int i = 0; i < na; i++) {
        size_t l = strlen(all[i]) + 1;
        if (used + l > cap)
            return -1;
        memcpy(store + used, all[i], l);
        argv[n++] = store + used;
        used += l;
    }
    argv[n] = NULL;
    return n;
}

/* An argument for a shell line (--emit): single-quoted, a quote inside
 * written as '\'' so that spaces, quotes, ';', '$' and commas stay data. */
static void put_quoted(FILE *f, const char *a)
{
    fputc('\'', f);
    for (; *a; a++)
        if (*a == '\'')
            fputs("'\\''", f);
        else
            fputc(*a, f);
    fputc('\'', f);
}

/* A control character in an emitted argument: a newline would split a
 * job into two lines of the list (GNU parallel and the Slurm script read
 * one job per line), and an escape would reach the terminal raw. Such
 * arguments are refused, not quoted: no quoting survives both. */
static const char *control_arg(char *const *av, int n)
{
    for (int i = 0; i < n; i++)
        for (const unsigned char *p = (const unsigned char *)av[i]; p && *p; p++)
            if (*p < 0x20 || *p == 0x7f)
                return av[i];
    return NULL;
}

/* Start argv[0] with stdout to out_fd (-1: /dev/null) and stderr to
 * err_path; execvp, so a program beside no path is looked up. */
static pid_t spawn(char *const *argv, int out_fd, const char *err_path)
{
    pid_t pid = fork();
    if (pid != 0)
        return pid;
    int null = open("/dev/null", O_RDWR);
    int efd = err_path ? open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644) : -1;
    dup2(out_fd >= 0 ? out_fd : null, 1);
    dup2(efd >= 0 ? efd : null, 2);
    execvp(argv[0], argv);
    _exit(127);
}

/* Where sodnf-trial and sodnf-group are: $SODNF_BIN when it is an
 * absolute path (the directory of the sodnf programs: make cross-test puts
 * an emulated target's wrappers there), else beside this program. */
static void sibling(const char *argv0, const char *name, char *out, size_t len)
{
    const char *bin = getenv("SODNF_BIN");
    if (bin && bin[0] == '/') {
        snprintf(out, len, "%s/%s", bin, name);
        return;
    }
    const char *sl = strrchr(argv0, '/');
    if (sl)
        snprintf(out, len, "%.*s/%s", (int)(sl - argv0), argv0, name);
    else
        snprintf(out, len, "%s", name);
}

/* The columns of sodnf-group's CSV the sweep reads, by name. */
static const char *const group_cols[] = {"criterion", "success", "groups", "agreement", "exact", "ari_groups",
                                         "ari_ring", "nmi_ring", "ari_places", "ari_online"};
enum { GC_CRIT, GC_SUCCESS, GC_GROUPS, GC_AGREE, GC_EXACT, GC_ARI_G, GC_ARI_R, GC_NMI_R, GC_ARI_P, GC_ARI_O, GC_N };

/* One finished job's centroid table f scored by sodnf-group (combination
 * c, trial t): its rows into out and agg. How many rows, or -1 if it
 * could not run; *ok: sodnf-group succeeded. */
static int score_job(const spec_t *s, const char *group, const char *f, int c, int t, FILE *out, agg_t *agg,
                     int *ok)
{
    /* the scored range: the last pass by default */
    FILE *cf = fopen(f, "r");
    int rows = 0;
    char line[4096];
    while (cf && fgets(line, sizeof line, cf))
        rows += line[0] != '#';
    if (cf)
        fclose(cf);
    rows -= 1;
    int from = s->score_from >= 0 ? s->score_from : rows / 2;
    char from_s[32], store[8192];
    snprintf(from_s, sizeof from_s, "%d", from);
    char *gargv[32];
    int ga = 0;
    gargv[ga++] = (char *)group; /* execvp does not write them */
    gargv[ga++] = (char *)f;
    gargv[ga++] = "--from";
    gargv[ga++] = from_s;
    gargv[ga++] = "--format";
    gargv[ga++] = "csv";
    size_t su = 0;
    for (int k = 0; k < s->ncrit && ga < 30; k++) {
        gargv[ga++] = "--criterion";
        size_t l = strlen(s->crit[k]) + 1;
        if (su + l > sizeof store)
            break;
        memcpy(store + su, s->crit[k], l);
        gargv[ga++] = store + su;
        su += l;
    }
    gargv[ga] = NULL;
    int pfd[2];
    if (pipe(pfd) != 0)
        return -1;
    pid_t pid = spawn(gargv, pfd[1], NULL);
    close(pfd[1]);
    FILE *p = pid > 0 ? fdopen(pfd[0], "r") : NULL;
    if (!p) {
        close(pfd[0]);
        return -1;
    }
    int k = 0, col[GC_N];
    for (int q = 0; q < GC_N; q++)
        col[q] = -1;
    while (fgets(line, sizeof line, p)) {
        line[strcspn(line, "\r\n")] = 0;
        /* sodnf-group quotes a file name that holds a comma */
        char *fl[64];
        int header = !strncmp(line, "file,", 5), nf = sodnf_csv_split(line, fl, 64);
        if (header) { /* where each column is */
            for (int q = 0; q < GC_N; q++)
                for (int x = 0; x < nf; x++)
                    if (!strcmp(fl[x], group_cols[q]))
                        col[q] = x;
            continue;
        }
        int have = nf > 0;
        for (int q = 0; q < GC_N; q++)
            have &= col[q] >= 0 && col[q] < nf;
        if (!have)
            continue;
        const char *crit = fl[col[GC_CRIT]];
        int exact = atoi(fl[col[GC_EXACT]]), groups = atoi(fl[col[GC_GROUPS]]);
        double succ = atof(fl[col[GC_SUCCESS]]), agree = atof(fl[col[GC_AGREE]]), ag = atof(fl[col[GC_ARI_G]]),
               ar = atof(fl[col[GC_ARI_R]]), nr = atof(fl[col[GC_NMI_R]]), ap = atof(fl[col[GC_ARI_P]]);
        /* the online places are empty in an older table: 0 then */
        double ao = fl[col[GC_ARI_O]][0] ? atof(fl[col[GC_ARI_O]]) : 0;
        char name[2048];
        combo_name(s, c, name, sizeof name);
        fprintf(out, "%d,", c);
        sodnf_csv_put_string(out, name);
        fprintf(out, ",%d,", t + 1);
        sodnf_csv_put_string(out, crit);
        fprintf(out, ",%.6f,%d,%.6f,%d,%.6f,%.6f,%.6f,%.6f,%.6f\n", agree, exact, succ, groups, ag, ar, nr, ap, ao);
        agg_t *a = &agg[(size_t)c * (s->ncrit ? s->ncrit : 1) + (size_t)k];
        const double v[RB_N] = {ar, ap, ao, ag};
        a->n += 1;
        a->agree += agree;
        a->exact += exact;
        a->succ += succ;
        a->groups += groups;
        for (int q = 0; q < RB_N; q++) {
            a->sum[q] += v[q];
            a->sq[q] += v[q] * v[q];
        }
        k++;
    }
    fclose(p);
    int st;
    while (waitpid(pid, &st, 0) < 0 && errno == EINTR)
        ;
    *ok = WIFEXITED(st) && WEXITSTATUS(st) == 0;
    return k;
}

/* A readout's mean and sd (n - 1; 0 for one trial) over a's trials */
static double rb_mean(const agg_t *a, int q) { return a->n ? a->sum[q] / a->n : -1; }
static double rb_sd(const agg_t *a, int q)
{
    if (a->n < 2)
        return 0;
    double m = a->sum[q] / a->n, v = (a->sq[q] - a->n * m * m) / (a->n - 1);
    return v > 0 ? sqrt(v) : 0;
}

/* ranking.txt (and the terminal): per criterion, the combinations sorted
 * by the mean ARI of the readout rank_by names (ties: the ring arcs, then
 * the order of the spec), every readout's mean and sd over trials beside
 * it, and the sort said in the file; agg is freed. 0, or -1 said. */
static int write_ranking(const spec_t *s, const char *dir, agg_t *agg, int nc)
{
    char path[4200], err[SODNF_PATH_MAX + 256];
    sodnf_outfile_t ro;
    snprintf(path, sizeof path, "%s/ranking.txt", dir);
    FILE *r = sodnf_outfile_open(&ro, path, s->inputs, s->ninputs, err, sizeof err);
    if (!r) {
        cli_eprintf("sodnf-sweep: %s\n", err);
        free(agg);
        return -1;
    }
    int ncr = s->ncrit ? s->ncrit : 1, rb = s->rank_by;
    for (int k = 0; k < ncr; k++) {
        int *ord = cli_xrealloc("sodnf-sweep", NULL, (size_t)nc, sizeof(int));
        for (int c = 0; c < nc; c++)
            ord[c] = c;
        for (int i = 0; i < nc; i++) /* stable: a later combination moves up only when better */
            for (int j = i + 1; j < nc; j++) {
                const agg_t *x = &agg[(size_t)ord[i] * ncr + k], *y = &agg[(size_t)ord[j] * ncr + k];
                double sx = rb_mean(x, rb), sy = rb_mean(y, rb), rx = rb_mean(x, RB_RING), ry = rb_mean(y, RB_RING);
                if (sy > sx || (sy == sx && ry > rx) || (sy == sx && ry == rx && ord[j] < ord[i])) {
                    int t = ord[i];
                    ord[i] = ord[j];
                    ord[j] = t;
                }
            }
        for (FILE *o2 = r; o2; o2 = o2 == r ? stdout : NULL) {
            fprintf(o2, "ranking by %s (%d combinations x %d trials): sorted by the mean ARI of %s (rank_by = %s; "
                        "ties: the ring arcs); every readout's ARI as mean +- sd over the trials\n",
                    s->ncrit ? s->crit[k] : "label", nc, s->trials, rb_what[rb], rb_names[rb]);
            fprintf(o2, "  %4s %15s %15s %15s %15s %9s %6s  %s\n", "rank", "ring arcs", "k-free places",
                    "online places", "own groups", "agreement", "groups", "parameters");
            for (int i = 0; i < nc && i < 20; i++) {
                const agg_t *a = &agg[(size_t)ord[i] * ncr + k];
                if (!a->n)
                    continue;
                char name[2048], cell[RB_N][32];
                combo_name(s, ord[i], name, sizeof name);
                for (int q = 0; q < RB_N; q++)
                    snprintf(cell[q], sizeof cell[q], "%.3f +- %.3f", rb_mean(a, q), rb_sd(a, q));
                fprintf(o2, "  %4d %15s %15s %15s %15s %8.0f%% %6.1f  %s\n", i + 1, cell[RB_RING], cell[RB_PLACES],
                        cell[RB_ONLINE], cell[RB_GROUPS], 100 * a->agree / a->n, a->groups / a->n, name);
            }
            fprintf(o2, "\n");
        }
        free(ord);
    }
    free(agg);
    if (sodnf_outfile_commit(&ro, err, sizeof err) < 0) {
        cli_eprintf("sodnf-sweep: %s\n", err);
        return -1;
    }
    return 0;
}

static int merge(const spec_t *s, const char *argv0, const char *vec, const char *dir)
{
    (void)vec;
    char group[4096], path[4200], err[SODNF_PATH_MAX + 256];
    sibling(argv0, "sodnf-group", group, sizeof group);
    int nc = combos(s), missing = 0, scored = 0, failed = 0;
    snprintf(path, sizeof path, "%s/scores.csv", dir);
    sodnf_outfile_t so;
    FILE *out = sodnf_outfile_open(&so, path, s->inputs, s->ninputs, err, sizeof err);
    if (!out) {
        cli_eprintf("sodnf-sweep: %s\n", err);
        return -1;
    }
    fprintf(out, "combination,parameters,trial,criterion,agreement,exact,success,groups,ari_groups,ari_ring,nmi_ring,"
                 "ari_places,ari_online\n");
    agg_t *agg = cli_xrealloc("sodnf-sweep", NULL, (size_t)nc * (s->ncrit ? s->ncrit : 1), sizeof *agg);
    memset(agg, 0, (size_t)nc * (s->ncrit ? s->ncrit : 1) * sizeof *agg);
    for (int c = 0; c < nc; c++)
        for (int t = 0; t < s->trials; t++) {
            char f[4200];
            snprintf(f, sizeof f, "%s/jobs/c%d_t%d.csv", dir, c, t);
            if (!exists(f)) {
                missing++;
                continue;
            }
            int ok = 0, k = score_job(s, group, f, c, t, out, agg, &ok);
            if (k < 0)
                return -1;
            scored += k;
            /* its reason is on stderr already (sodnf-group's own) */
            failed += !ok || k == 0;
        }
    /* a ranking of nothing, or of some trials only, is not a result */
    if (failed || !scored) {
        sodnf_outfile_abort(&so);
        free(agg);
        cli_eprintf("sodnf-sweep: %d of %d trial analyses failed (above: a criterion map that cannot be read, "
                    "score_from past the data, ...)%s: no scores or ranking written\n",
                    failed, nc * s->trials - missing, scored ? "" : ", none was scored");
        return -1;
    }
    if (sodnf_outfile_commit(&so, err, sizeof err) < 0) {
        cli_eprintf("sodnf-sweep: %s\n", err);
        free(agg);
        return -1;
    }
    if (write_ranking(s, dir, agg, nc) < 0)
        return -1;
    if (missing)
        cli_eprintf("sodnf-sweep: %d jobs not done yet: the rankings cover the others\n", missing);
    return 0;
}

int main(int argc, char **argv)
{
    const char *specp = NULL, *vec = NULL, *dir = NULL, *emit = NULL;
    int jobs = 1, merge_only = 0;
    static const char usage[] =
        "usage: sodnf-sweep SPEC --vectors V.svec --out DIR [-j N] [--emit parallel|slurm] [--merge]\n"
        "  SPEC                  lines 'key = v1 v2 ...' for any engine or vector key, and\n"
        "                        mode = grid|each, trials = N, passes = N,\n"
        "                        score_from = half|N, criterion = NAME[=MAP],\n"
        "                        rank_by = ring|places|online|groups (the readout the\n"
        "                        ranking sorts by, default ring)\n"
        "  --vectors V.svec      the precomputed vectors (sodnf-trial --make)\n"
        "  --out DIR             where jobs, results and rankings go (resumable)\n"
        "  -j N                  trials run at once (default 1)\n"
        "  --emit parallel|slurm write the jobs not done yet as a job list instead\n"
        "  --merge               only merge finished jobs into the results\n";
    cli_spec_t cs = {"sodnf-sweep", usage, NULL, NULL, 0, NULL};
    cli_t cl;
    if (cli_begin(&cl, &cs, argc, argv) != 0)
        return cli_exit(&cl);
    while (cli_more(&cl)) {
        const char *pos;
        if (cli_opt(&cl, "emit", &emit)) {
            if (emit && strcmp(emit, "parallel") && strcmp(emit, "slurm"))
                cli_fail(&cl, "--emit: '%s' is not parallel or slurm", emit);
        } else if (cli_opt(&cl, "vectors", &vec) || cli_opt(&cl, "out", &dir) ||
                   cli_opt_int(&cl, "j", 1, 256, &jobs) || cli_flag(&cl, "merge", &merge_only)) {
        } else if (cli_positional(&cl, &pos)) {
            if (specp)
                cli_fail(&cl, "one SPEC only ('%s')", pos);
            specp = pos;
        } else
            cli_param(&cl);
    }
    if (cli_end(&cl) != 0)
        return cli_exit(&cl);
    cli_free(&cl);
    if (!specp || !vec || !dir) {
        cli_eprintf("sodnf-sweep: give SPEC, --vectors V.svec and --out DIR (see --help)\n");
        return 2;
    }
    spec_t s;
    char err[1024];
    FILE *probe = fopen(specp, "r");
    if (!probe) { /* a file that cannot be read: a failure, 1; a bad spec: usage, 2 */
        cli_eprintf("sodnf-sweep: %s: %s\n", specp, strerror(errno));
        return 1;
    }
    fclose(probe);
    if (parse_spec(specp, &s, err, sizeof err) < 0) {
        cli_eprintf("sodnf-sweep: %s\n", err);
        return 2;
    }
    char *given[] = {(char *)specp, (char *)vec, (char *)dir};
    if (emit && control_arg(given, 3)) {
        cli_eprintf("sodnf-sweep: --emit: '%s' holds a control character (a newline would split a job line): "
                    "give the paths without them\n", control_arg(given, 3));
        return 2;
    }
    char jd[4200], trial_bin[4096];
    snprintf(jd, sizeof jd, "%s/jobs", dir);
    if ((mkdir(dir, 0755) && errno != EEXIST) || (mkdir(jd, 0755) && errno != EEXIST)) {
        cli_eprintf("sodnf-sweep: cannot create %s: %s\n", jd, strerror(errno));
        return 1;
    }
    sibling(argv[0], "sodnf-trial", trial_bin, sizeof trial_bin);
    /* absolute paths: job lines run later, elsewhere (a cluster node) */
    static char abs_trial[SODNF_PATH_MAX], abs_vec[SODNF_PATH_MAX], abs_dir[SODNF_PATH_MAX];
    if (strchr(trial_bin, '/') && realpath(trial_bin, abs_trial))
        snprintf(trial_bin, sizeof trial_bin, "%s", abs_trial);
    if (!realpath(vec, abs_vec)) {
        cli_eprintf("sodnf-sweep: --vectors %s: %s\n", vec, strerror(errno));
        return 1;
    }
    vec = abs_vec;
    s.ninputs = 0;
    s.inputs[s.ninputs++] = specp;
    s.inputs[s.ninputs++] = vec;
    for (int i = 0; i < cl.nread; i++)
        s.inputs[s.ninputs++] = cl.read[i];
    {
        /* what it may write in DIR is none of what it reads: said before
         * anything is run (exit 2) */
        static const char *const outs[] = {"jobs.txt", "sweep.slurm", "scores.csv", "ranking.txt"};
        char op[4][4200], perr[2 * SODNF_PATH_MAX + 256];
        sodnf_path_use_t use[4 + 2 + CLI_MAX_READ];
        int nu = 0;
        for (int i = 0; i < 4; i++) {
            snprintf(op[i], sizeof op[i], "%s/%s", dir, outs[i]);
            use[nu++] = (sodnf_path_use_t){outs[i], op[i], 1};
        }
        for (int i = 0; i < s.ninputs; i++)
            use[nu++] = (sodnf_path_use_t){i == 0 ? "the spec" : i == 1 ? "--vectors" : "--config", s.inputs[i], 0};
        if (sodnf_paths_distinct(use, nu, perr, sizeof perr) < 0) {
            cli_eprintf("sodnf-sweep: %s\n", perr);
            return 2;
        }
    }
    if (realpath(dir, abs_dir))
        dir = abs_dir;
    int nc = combos(&s), total = nc * s.trials;
    if (merge_only)
        return merge(&s, argv[0], vec, dir) ? 1 : 0;
    if (emit) {
        char jl[4200];
        snprintf(jl, sizeof jl, "%s/jobs.txt", dir);
        char *named[] = {argv[0], (char *)specp, (char *)vec, (char *)dir, (char *)trial_bin};
        const char *bad = control_arg(named, 5);
        if (bad) {
            cli_eprintf("sodnf-sweep: --emit: '%s' holds a control character (a newline would split a job line): "
                        "give the paths without them\n", bad);
            return 2;
        }
        sodnf_outfile_t jo, slo;
        FILE *f = sodnf_outfile_open(&jo, jl, s.inputs, s.ninputs, err, sizeof err);
        if (!f) {
            cli_eprintf("sodnf-sweep: --emit: %s\n", err);
            return 1;
        }
        int n = 0;
        for (int c = 0; c < nc; c++)
            for (int t = 0; t < s.trials; t++) {
                char f2[4200], store[16384], *av[MAXARGS + 1];
                snprintf(f2, sizeof f2, "%s/jobs/c%d_t%d.csv", dir, c, t);
                if (exists(f2))
                    continue;
                int na = job_argv(&s, trial_bin, vec, dir, c, t, store, sizeof store, av);
                if ((bad = control_arg(av, na)) != NULL) {
                    sodnf_outfile_abort(&jo);
                    cli_eprintf("sodnf-sweep: --emit: a job's argument '%s' holds a control character: no job "
                                "list written\n", bad);
                    return 2;
                }
                for (int i = 0; i < na; i++) {
                    if (i)
                        fputc(' ', f);
                    put_quoted(f, av[i]);
                }
                fputc('\n', f);
                n++;
            }
        if (sodnf_outfile_commit(&jo, err, sizeof err) < 0) {
            cli_eprintf("sodnf-sweep: --emit: %s\n", err);
            return 1;
        }
        if (!strcmp(emit, "parallel")) {
            cli_printf("# %d jobs not done yet; run them with:\nparallel < ", n);
            put_quoted(stdout, jl);
            cli_printf("\n# then: ");
        } else {
            char sp[4200];
            snprintf(sp, sizeof sp, "%s/sweep.slurm", dir);
            FILE *sl = sodnf_outfile_open(&slo, sp, s.inputs, s.ninputs, err, sizeof err);
            if (!sl) {
                cli_eprintf("sodnf-sweep: --emit: %s\n", err);
                return 1;
            }
            fprintf(sl, "#!/bin/sh\n#SBATCH --job-name=sodnf-sweep\n#SBATCH --array=1-%d\n#SBATCH --cpus-per-task=1\n"
                        "# one job per line of the job list (resubmitting skips nothing: re-emit after a partial run)\n"
                        "jobs=", n > 0 ? n : 1);
            put_quoted(sl, jl);
            fprintf(sl, "\nsh -c \"$(sed -n \"${SLURM_ARRAY_TASK_ID}p\" \"$jobs\")\"\n");
            if (sodnf_outfile_commit(&slo, err, sizeof err) < 0) {
                cli_eprintf("sodnf-sweep: --emit: %s\n", err);
                return 1;
            }
            cli_printf("# %d jobs in the list: sbatch ", n);
            put_quoted(stdout, sp);
            cli_printf("\n# then: ");
        }
        const char *again[] = {argv[0], specp, "--vectors", vec, "--out", dir, "--merge"};
        for (int i = 0; i < 7; i++) {
            if (i)
                putchar(' ');
            put_quoted(stdout, again[i]);
        }
        putchar('\n');
        return 0;
    }
    /* run locally: at most `jobs` children at a time, each an argument
     * vector (no shell); a failed job says why (its stderr is kept in
     * DIR/jobs/cC_tT.err) */
    int ran = 0, skipped = 0, failed = 0, running = 0;
    pid_t *pids = cli_xrealloc("sodnf-sweep", NULL, (size_t)jobs, sizeof *pids);
    int(*which)[2] = cli_xrealloc("sodnf-sweep", NULL, (size_t)jobs, sizeof *which);
    memset(pids, 0, (size_t)jobs * sizeof *pids);
    memset(which, 0, (size_t)jobs * sizeof *which);
    cli_progress_t prog;
    cli_progress_init(&prog, "sodnf-sweep");
    double t0 = cli_now();
    for (int c = 0; c <= nc; c++)
        for (int t = 0; t < (c < nc ? s.trials : 1); t++) {
            char f2[4200], store[16384], *av[MAXARGS + 1], ep[4200];
            if (c < nc) {
                snprintf(f2, sizeof f2, "%s/jobs/c%d_t%d.csv", dir, c, t);
                if (exists(f2)) {
                    skipped++;
                    continue;
                }
            }
            /* wait for a free slot (or, at the end, for all) */
            while (running >= jobs || (c == nc && running > 0)) {
                int st;
                pid_t w = wait(&st);
                if (w < 0) {
                    if (errno == EINTR)
                        continue;
                    break;
                }
                for (int k = 0; k < jobs; k++)
                    if (pids[k] == w) {
                        pids[k] = 0;
                        running--;
                        snprintf(ep, sizeof ep, "%s/jobs/c%d_t%d.err", dir, which[k][0], which[k][1]);
                        if (WIFEXITED(st) && WEXITSTATUS(st) == 0) {
                            unlink(ep);
                        } else {
                            failed++;
                            char why[512] = "";
                            FILE *ef = fopen(ep, "r");
                            if (ef) {
                                if (!fgets(why, sizeof why, ef))
                                    why[0] = 0;
                                fclose(ef);
                            }
                            why[strcspn(why, "\n")] = 0;
                            cli_eprintf("\nsodnf-sweep: job c%d_t%d failed (%s %d): %s\n", which[k][0],
                                    which[k][1], WIFEXITED(st) ? "exit" : "signal",
                                    WIFEXITED(st) ? WEXITSTATUS(st) : WTERMSIG(st), why[0] ? why : "(no message)");
                        }
                    }
            }
            if (c == nc)
                break;
            if (job_argv(&s, trial_bin, vec, dir, c, t, store, sizeof store, av) < 0) {
                cli_eprintf("sodnf-sweep: job c%d_t%d: arguments too long\n", c, t);
                failed++;
                continue;
            }
            snprintf(ep, sizeof ep, "%s/jobs/c%d_t%d.err", dir, c, t);
            pid_t pid = spawn(av, -1, ep);
            if (pid < 0) {
                cli_eprintf("sodnf-sweep: fork: %s\n", strerror(errno));
                return 1;
            }
            for (int k = 0; k < jobs; k++)
                if (!pids[k]) {
                    pids[k] = pid;
                    which[k][0] = c;
                    which[k][1] = t;
                    break;
                }
            running++;
            ran++;
            cli_progress_update(&prog, (double)(ran + skipped), (double)total, "trials");
        }
    free(pids);
    free(which);
    cli_progress_end(&prog);
    cli_eprintf("sodnf-sweep: %d combinations x %d trials: ran %d, %d already done, %d failed, in %.1f s with -j %d\n",
            nc, s.trials, ran, skipped, failed, cli_now() - t0, jobs);
    if (merge(&s, argv[0], vec, dir) < 0)
        return 1;
    return failed ? 1 : 0;
}
