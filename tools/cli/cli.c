#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <time.h>
#include <unistd.h>

/* Does arg name the option name? Long names: "--name" or "--name=V",
 * '-' and '_' alike; one-letter names: "-n". *inline_value is the text
 * after '=' or NULL. */
static int name_match(const char *arg, const char *name, const char **inline_value)
{
    *inline_value = NULL;
    if (name[1] == 0)
        return arg[0] == '-' && arg[1] == name[0] && arg[2] == 0;
    if (arg[0] != '-' || arg[1] != '-')
        return 0;
    const char *a = arg + 2, *n = name;
    for (; *a && *a != '=' && *n; a++, n++) {
        char x = *a == '-' ? '_' : *a, y = *n == '-' ? '_' : *n;
        if (x != y)
            return 0;
    }
    if (*n || (*a && *a != '='))
        return 0;
    if (*a == '=')
        *inline_value = a + 1;
    return 1;
}

/* The one way text reaches the terminal from the programs: formatted,
 * then every control character but newline and tab shown as '?', so that
 * a file name, a label or a string from a message cannot move the cursor,
 * rewrite a line (CR) or send escape sequences (ESC). */
static void vsay(FILE *f, const char *fmt, va_list ap)
{
    char small[4096], *buf = small;
    va_list aq;
    va_copy(aq, ap);
    int n = vsnprintf(small, sizeof small, fmt, aq);
    va_end(aq);
    if (n < 0)
        return;
    if ((size_t)n >= sizeof small && (buf = malloc((size_t)n + 1)) != NULL)
        vsnprintf(buf, (size_t)n + 1, fmt, ap);
    if (!buf)
        buf = small; /* out of memory: the first 4 KiB */
    for (unsigned char *p = (unsigned char *)buf; *p; p++)
        if ((*p < 0x20 && *p != '\n' && *p != '\t') || *p == 0x7f)
            *p = '?';
    fputs(buf, f);
    if (buf != small)
        free(buf);
}

void cli_eprintf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsay(stderr, fmt, ap);
    va_end(ap);
}

void cli_printf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsay(stdout, fmt, ap);
    va_end(ap);
}

static void vfail(cli_t *c, const char *fmt, va_list ap)
{
    if (c->failed)
        return;
    c->failed = 1;
    cli_eprintf("%s: ", c->spec->prog);
    if (c->origin && c->i < c->argc && c->origin[c->i])
        cli_eprintf("%s: ", c->origin[c->i]);
    vsay(stderr, fmt, ap);
    fputc('\n', stderr);
}

void cli_fail(cli_t *c, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vfail(c, fmt, ap);
    va_end(ap);
}

int cli_readable(cli_t *c, const char *what, const char *path)
{
    FILE *f = path ? fopen(path, "r") : NULL;
    if (f) {
        fclose(f);
        if (c->nread < CLI_MAX_READ) {
            c->read_what[c->nread] = what;
            c->read[c->nread++] = path;
        } else
            cli_fail(c, "%s %s: more than %d input files", what, path, CLI_MAX_READ);
        return 0;
    }
    cli_fail(c, "%s %s: %s", what, path ? path : "", path ? strerror(errno) : "no file given");
    c->file_failed = 1;
    return -1;
}

int cli_inputs_add(const cli_t *c, sodnf_path_use_t *use, int nu, int cap)
{
    for (int i = 0; i < c->nread && nu < cap; i++)
        use[nu++] = (sodnf_path_use_t){c->read_what[i], c->read[i], 0};
    return nu;
}

/* Tokens from files are kept as offsets into one growing buffer until
 * every file is read; pointers are made once it no longer moves. */
typedef struct {
    cli_t *c;
    size_t *off, *orig;
    int n, cap;
} tokens_t;

static int store_add(cli_t *c, const char *a, const char *b, size_t *off)
{
    size_t need = strlen(a) + strlen(b) + 1;
    if (c->store_len + need > c->store_cap) {
        size_t cap = (c->store_cap + need) * 2;
        char *s = realloc(c->store, cap);
        if (!s)
            return -1;
        c->store = s;
        c->store_cap = cap;
    }
    *off = c->store_len;
    sprintf(c->store + c->store_len, "%s%s", a, b);
    c->store_len += need;
    return 0;
}

static int tokens_push(tokens_t *t, size_t off, size_t orig)
{
    if (t->n == t->cap) {
        int cap = t->cap ? 2 * t->cap : 16;
        size_t *o = realloc(t->off, cap * sizeof *o), *g;
        if (!o)
            return -1;
        t->off = o;
        if (!(g = realloc(t->orig, cap * sizeof *g)))
            return -1;
        t->orig = g;
        t->cap = cap;
    }
    t->off[t->n] = off;
    t->orig[t->n] = orig;
    t->n++;
    return 0;
}

static int file_line(const char *key, const char *value, const char *path, int line, void *user,
                     char *err, size_t errlen)
{
    tokens_t *t = user;
    if (!strcmp(key, "preset") || !strcmp(key, "config")) {
        snprintf(err, errlen, "%s: give --%s on the command line, not in a config file", key, key);
        return -1;
    }
    char where[64], tok_key[300];
    snprintf(where, sizeof where, ":%d", line);
    snprintf(tok_key, sizeof tok_key, "--%s=", key);
    size_t off, orig;
    if (store_add(t->c, tok_key, value, &off) < 0 || store_add(t->c, path, where, &orig) < 0 ||
        tokens_push(t, off, orig) < 0) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    return 0;
}

static void print_help(const cli_spec_t *s)
{
    fputs(s->usage, stdout);
    printf("  --config FILE        key = value lines, each the same as --key=value here;\n"
           "                       applied after --preset and before the command line\n"
           "  --help, --version\n");
    if (s->ngroups) {
        printf("  --print-config       print the effective parameters and exit\n");
        printf("\n%s (--key value, --key=value, or key = value in a --config file):\n",
               s->params_title ? s->params_title : "parameters");
        sodnf_config_help(stdout, s->groups, s->ngroups);
    }
}

/* What cli_begin allocated, so that a program that returns from main
 * without cli_free (every early error exit) still leaks nothing. */
static void *owned[3];

static void free_owned(void)
{
    for (int i = 0; i < 3; i++) {
        free(owned[i]);
        owned[i] = NULL;
    }
}

int cli_begin(cli_t *c, const cli_spec_t *spec, int argc, char **argv)
{
    static int registered;
    if (!registered && atexit(free_owned) == 0)
        registered = 1;
    free_owned(); /* a second cli_begin in one process (tests) */
    memset(c, 0, sizeof *c);
    /* every program: a closed pipe (sodnf-log --follow | head -1) or the
     * file size limit (ulimit -f) is a failed write the program sees and
     * handles (EPIPE, EFBIG: its table committed or nothing written), not
     * a signal that kills it with its temporary files in place */
    signal(SIGPIPE, SIG_IGN);
    signal(SIGXFSZ, SIG_IGN);
    c->spec = spec;
    const char *v;
    /* --help and --version first: they only print */
    for (int i = 1; i < argc && strcmp(argv[i], "--"); i++) {
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            print_help(spec);
            c->done = 1;
            return 1;
        }
        if (!strcmp(argv[i], "--version")) {
            printf("%s (sodnf) %s\n", spec->prog, SODNF_VERSION);
            c->done = 1;
            return 1;
        }
    }
    /* the preset, then the files, then the command line */
    for (int i = 1; i < argc && strcmp(argv[i], "--"); i++) {
        if (!name_match(argv[i], "preset", &v) || !spec->preset)
            continue;
        if (!v && !(v = i + 1 < argc ? argv[++i] : NULL)) {
            cli_fail(c, "--preset needs a name");
            return -1;
        }
        if (sodnf_pipeline_preset(spec->preset, v) < 0) {
            cli_fail(c, "--preset: '%s' is not default, faithful or thesis", v);
            return -1;
        }
    }
    tokens_t t = {c, NULL, NULL, 0, 0};
    char err[1024];
    int rc = 0, rest = 0;
    for (int i = 1; i < argc && !rest; i++) {
        rest = !strcmp(argv[i], "--");
        if (rest || !name_match(argv[i], "config", &v))
            continue;
        if (!v && !(v = i + 1 < argc ? argv[++i] : NULL)) {
            cli_fail(c, "--config needs a file");
            rc = -1;
            break;
        }
        FILE *probe = fopen(v, "r");
        if (!probe) {
            /* a file that cannot be read is a failure (exit 1), not a
             * wrong command line (2): the one rule of every program */
            cli_fail(c, "--config %s: %s", v, strerror(errno));
            c->file_failed = 1;
            rc = -1;
            break;
        }
        fclose(probe);
        if (c->nread < CLI_MAX_READ) { /* an input no output may replace */
            c->read_what[c->nread] = "--config";
            c->read[c->nread++] = v;
        }
        if (sodnf_config_read_file(v, file_line, &t, err, sizeof err) < 0) {
            cli_fail(c, "--config %s", err);
            rc = -1;
            break;
        }
    }
    if (rc == 0) {
        c->argv = calloc((size_t)t.n + (size_t)argc + 1, sizeof *c->argv);
        c->origin = calloc((size_t)t.n + (size_t)argc + 1, sizeof *c->origin);
        if (!c->argv || !c->origin) {
            cli_fail(c, "out of memory");
            rc = -1;
        }
    }
    if (rc == 0) {
        int n = 0;
        for (int k = 0; k < t.n; k++) {
            c->origin[n] = c->store + t.orig[k];
            c->argv[n++] = c->store + t.off[k];
        }
        for (int i = 1, rest2 = 0; i < argc; i++) {
            const char *dummy;
            if (!rest2 && !strcmp(argv[i], "--"))
                rest2 = 1;
            if (!rest2 && (name_match(argv[i], "config", &dummy) ||
                           (spec->preset && name_match(argv[i], "preset", &dummy)))) {
                if (!dummy)
                    i++;
                continue;
            }
            c->argv[n++] = argv[i];
        }
        c->argc = n;
    }
    free(t.off);
    free(t.orig);
    owned[0] = c->argv;
    owned[1] = (void *)c->origin;
    owned[2] = c->store;
    return rc;
}

int cli_more(cli_t *c)
{
    while (!c->failed && c->i < c->argc) {
        const char *v;
        if (!c->rest && c->spec->ngroups && name_match(c->argv[c->i], "print_config", &v)) {
            c->print_config = 1;
            c->i++;
            continue;
        }
        return 1;
    }
    return 0;
}

/* Remember an option name the program knows (for a suggestion when an
 * argument matches none): every name is asked about before cli_param. */
static void tried(cli_t *c, const char *name)
{
    for (int k = 0; k < c->ntried; k++)
        if (c->tried[k] == name || !strcmp(c->tried[k], name))
            return;
    if (c->ntried < (int)(sizeof c->tried / sizeof c->tried[0]))
        c->tried[c->ntried++] = name;
}

/* Edit distance of a[0..la) and b (Levenshtein), capped: above cap it
 * returns cap + 1 (the rows of a small table, no allocation) */
static int distance(const char *a, size_t la, const char *b, int cap)
{
    size_t lb = strlen(b);
    if (la > 63 || lb > 63)
        return cap + 1;
    int prev[64], cur[64];
    for (size_t j = 0; j <= lb; j++)
        prev[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        cur[0] = (int)i;
        int best = cur[0];
        for (size_t j = 1; j <= lb; j++) {
            int d = prev[j - 1] + (a[i - 1] != b[j - 1]);
            if (prev[j] + 1 < d)
                d = prev[j] + 1;
            if (cur[j - 1] + 1 < d)
                d = cur[j - 1] + 1;
            cur[j] = d;
            if (d < best)
                best = d;
        }
        if (best > cap)
            return cap + 1;
        memcpy(prev, cur, sizeof(int) * (lb + 1));
    }
    return prev[lb];
}

/* The known option or key nearest to word[0..len) if it is near enough
 * to be a typo (at most 2 edits, and fewer than half its letters), else NULL. */
static const char *nearest(const cli_t *c, const char *word, size_t len)
{
    const char *best = NULL;
    int bd = 3;
    for (int k = 0; k < c->ntried; k++) {
        int d = distance(word, len, c->tried[k], bd - 1);
        if (d < bd && (size_t)(2 * d) < strlen(c->tried[k])) {
            bd = d;
            best = c->tried[k];
        }
    }
    for (size_t g = 0; g < c->spec->ngroups; g++)
        for (size_t k = 0; k < c->spec->groups[g].nkeys; k++) {
            const char *n = c->spec->groups[g].keys[k].name;
            int d = distance(word, len, n, bd - 1);
            if (d < bd && (size_t)(2 * d) < strlen(n)) {
                bd = d;
                best = n;
            }
        }
    return best;
}

int cli_opt(cli_t *c, const char *name, const char **value)
{
    const char *v;
    tried(c, name);
    if (c->failed || c->rest || c->i >= c->argc || !name_match(c->argv[c->i], name, &v))
        return 0;
    if (!v) {
        if (c->i + 1 >= c->argc) {
            cli_fail(c, "%s%s needs a value", name[1] ? "--" : "-", name);
            return 1;
        }
        v = c->argv[++c->i];
    }
    *value = v;
    c->i++;
    return 1;
}

int cli_opt_int(cli_t *c, const char *name, long lo, long hi, int *out)
{
    const char *v = NULL;
    if (!cli_opt(c, name, &v))
        return 0;
    if (!c->failed && cli_parse_int(v, lo, hi, out) < 0) {
        c->i--;
        cli_fail(c, "--%s: '%s' is not a whole number in [%ld, %ld]", name, v, lo, hi);
    }
    return 1;
}

int cli_opt_u64(cli_t *c, const char *name, uint64_t *out)
{
    const char *v = NULL;
    if (!cli_opt(c, name, &v))
        return 0;
    if (!c->failed && cli_parse_u64(v, out) < 0) {
        c->i--;
        cli_fail(c, "--%s: '%s' is not a whole number >= 0", name, v);
    }
    return 1;
}

int cli_opt_double(cli_t *c, const char *name, double lo, double hi, double *out)
{
    const char *v = NULL;
    if (!cli_opt(c, name, &v))
        return 0;
    if (c->failed)
        return 1;
    char *e;
    errno = 0;
    double x = strtod(v, &e);
    if (e == v || *e || errno || !(x >= lo && x <= hi)) {
        c->i--;
        cli_fail(c, "--%s: '%s' is not a number in [%.15g, %.15g]", name, v, lo, hi);
        return 1;
    }
    *out = x;
    return 1;
}

int cli_flag(cli_t *c, const char *name, int *out)
{
    const char *v;
    tried(c, name);
    if (c->failed || c->rest || c->i >= c->argc || !name_match(c->argv[c->i], name, &v))
        return 0;
    if (!v) {
        *out = 1;
    } else {
        static const char *t[] = {"1", "true", "yes", "on"}, *f[] = {"0", "false", "no", "off"};
        int ok = 0;
        for (int k = 0; k < 4 && !ok; k++) {
            if (!strcasecmp(v, t[k]))
                *out = 1, ok = 1;
            else if (!strcasecmp(v, f[k]))
                *out = 0, ok = 1;
        }
        if (!ok) {
            cli_fail(c, "--%s: '%s' is not 0/1, true/false, yes/no or on/off", name, v);
            return 1;
        }
    }
    c->i++;
    return 1;
}

int cli_positional(cli_t *c, const char **value)
{
    if (c->failed || c->i >= c->argc)
        return 0;
    if (!c->rest && !strcmp(c->argv[c->i], "--")) {
        /* everything after it is positional: drop the marker itself */
        memmove(c->argv + c->i, c->argv + c->i + 1, (size_t)(c->argc - c->i - 1) * sizeof *c->argv);
        memmove(c->origin + c->i, c->origin + c->i + 1,
                (size_t)(c->argc - c->i - 1) * sizeof *c->origin);
        c->argc--;
        c->rest = 1;
        if (c->i >= c->argc)
            return 0;
    }
    const char *a = c->argv[c->i];
    if (!c->rest && a[0] == '-' && a[1] != 0)
        return 0;
    *value = a;
    c->i++;
    return 1;
}

int cli_param(cli_t *c)
{
    if (c->failed || c->i >= c->argc)
        return 0;
    char err[1024];
    int i = c->i, r = 0;
    if (c->spec->ngroups && !c->rest)
        r = sodnf_config_parse_arg(c->spec->groups, c->spec->ngroups, c->argc, c->argv, &i, err,
                                   sizeof err);
    if (r < 0) {
        cli_fail(c, "%s", err);
        return 1;
    }
    if (r == 0) {
        const char *a = c->argv[c->i];
        if (c->origin[c->i]) {
            const char *k = a + 2, *eq = strchr(k, '=');
            size_t kl = eq ? (size_t)(eq - k) : strlen(k);
            const char *near = nearest(c, k, kl);
            char hint[96] = "";
            if (near)
                snprintf(hint, sizeof hint, "did you mean %s? ", near);
            cli_fail(c, "%.*s: unknown key (%ssee %s --help)", (int)kl, k, hint, c->spec->prog);
        } else if (a[0] == '-' && !c->rest) {
            const char *k = a + (a[1] == '-' ? 2 : 1), *eq = strchr(k, '=');
            const char *near = nearest(c, k, eq ? (size_t)(eq - k) : strlen(k));
            if (near)
                cli_fail(c, "unknown option '%s' (did you mean --%s? see --help)", a, near);
            else
                cli_fail(c, "unknown option '%s' (see --help)", a);
        } else {
            cli_fail(c, "unexpected argument '%s' (see --help)", a);
        }
        return 0;
    }
    c->i = i + 1;
    return 1;
}

int cli_end(cli_t *c)
{
    if (c->failed)
        return -1;
    if (c->print_config) {
        sodnf_config_print(stdout, c->spec->groups, c->spec->ngroups, NULL);
        c->done = 1;
        return 1;
    }
    return 0;
}

int cli_exit(const cli_t *c) { return c->file_failed ? 1 : c->failed ? 2 : 0; }

void cli_free(cli_t *c)
{
    /* the arrays only: the text of a config file's tokens (store) is what
     * the options the program took point into (an --out given in a config
     * file), so it lives until exit (free_owned) */
    for (int i = 0; i < 3; i++)
        if (owned[i] == c->argv || owned[i] == (void *)c->origin)
            owned[i] = NULL;
    free(c->argv);
    free(c->origin);
    c->argv = NULL;
    c->origin = NULL;
}

int cli_parse_u64(const char *s, uint64_t *out)
{
    char *e;
    errno = 0;
    unsigned long long v = strtoull(s, &e, 10);
    if (!*s || *s == '-' || *e || errno)
        return -1;
    *out = v;
    return 0;
}

int cli_parse_int(const char *s, long lo, long hi, int *out)
{
    char *e;
    errno = 0;
    long v = strtol(s, &e, 10);
    if (!*s || *e || errno || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + ts.tv_nsec * 1e-9;
}

void cli_progress_init(cli_progress_t *p, const char *what)
{
    p->tty = isatty(2);
    p->last = 0;
    p->what = what;
}

void cli_progress_update(cli_progress_t *p, double done, double total, const char *unit)
{
    if (!p->tty)
        return;
    double t = cli_now();
    if (t - p->last < 0.25)
        return;
    p->last = t;
    if (total > 0)
        fprintf(stderr, "\r%s: %.0f / %.0f %s (%.0f%%)   ", p->what, done, total, unit,
                100 * done / total);
    else
        fprintf(stderr, "\r%s: %.0f %s   ", p->what, done, unit);
}

void cli_progress_end(cli_progress_t *p)
{
    if (p->tty && p->last > 0)
        fprintf(stderr, "\r\033[K");
}

static int sig_pipe[2] = {-1, -1}; /* the one global: a signal handler has no user data */

static void on_signal(int sig)
{
    int e = errno;
    unsigned char b = (unsigned char)sig;
    if (write(sig_pipe[1], &b, 1) < 0) {
        /* pipe full: a signal of the same kind is already pending */
    }
    errno = e;
}

int cli_signals_install(const int *sigs, int n)
{
    if (sig_pipe[0] < 0) {
        if (pipe(sig_pipe) < 0)
            return -1;
        for (int i = 0; i < 2; i++) {
            fcntl(sig_pipe[i], F_SETFL, fcntl(sig_pipe[i], F_GETFL) | O_NONBLOCK);
            fcntl(sig_pipe[i], F_SETFD, FD_CLOEXEC);
        }
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < n; i++)
        if (sigaction(sigs[i], &sa, NULL) < 0)
            return -1;
    signal(SIGPIPE, SIG_IGN);
    return sig_pipe[0];
}

int cli_signals_read(int fd, int *buf, int cap)
{
    unsigned char b[16];
    if (cap > (int)sizeof b)
        cap = (int)sizeof b;
    ssize_t n;
    do
        n = read(fd, b, (size_t)cap);
    while (n < 0 && errno == EINTR);
    for (ssize_t i = 0; i < n; i++)
        buf[i] = b[i];
    return n > 0 ? (int)n : 0;
}

void *cli_xrealloc(const char *prog, void *p, size_t n, size_t size)
{
    size_t bytes = n * size;
    void *q = NULL;
    if (size == 0 || bytes / size == n)
        q = realloc(p, bytes ? bytes : 1);
    if (!q) {
        fprintf(stderr, "%s: out of memory (%zu x %zu bytes): nothing written\n", prog, n, size);
        exit(1);
    }
    return q;
}

int cli_stages_parse(const char *plan, cli_stage_t *st, char *err, size_t errlen)
{
    int n = 0;
    const char *p = plan;
    while (*p) {
        int lo, hi, passes, used = 0;
        if (sscanf(p, "%d-%d:%d%n", &lo, &hi, &passes, &used) != 3) {
            used = 0;
            if (sscanf(p, "%d:%d%n", &lo, &passes, &used) != 2) {
                snprintf(err, errlen, "'%s': a stage is FIRST-LAST:PASSES (classes 1-based), stages apart by commas",
                         p);
                return -1;
            }
            hi = lo;
        }
        if (lo < 1 || hi < lo || passes < 1 || passes > 1000) {
            snprintf(err, errlen, "'%.*s': classes from 1, LAST >= FIRST, passes 1..1000", used, p);
            return -1;
        }
        if (n == CLI_MAX_STAGES) {
            snprintf(err, errlen, "more than %d stages", CLI_MAX_STAGES);
            return -1;
        }
        st[n++] = (cli_stage_t){lo, hi, passes};
        p += used;
        if (*p == ',')
            p++;
        else if (*p) {
            snprintf(err, errlen, "'%s': expected ',' between stages", p);
            return -1;
        }
    }
    if (!n) {
        snprintf(err, errlen, "no stage");
        return -1;
    }
    return n;
}
