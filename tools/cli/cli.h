#ifndef SODNF_CLI_H
#define SODNF_CLI_H
/*
 * The command line every sodnf program shares (private to the programs,
 * not installed).
 *
 * Order of precedence, the same everywhere: --preset NAME (engine
 * parameters), then each --config FILE in the order given, then the rest
 * of the command line, left to right. A config file holds "key = value"
 * lines; each line means exactly "--key=value" on the command line, so a
 * file can set a program's own options as well as its parameters, and an
 * unknown key in a file is an error like an unknown option.
 *
 * Spelling: "--key value" and "--key=value" are the same; '-' and '_' in
 * a name are the same (--print-config = --print_config). A boolean
 * option or key alone means 1; "--flag=0" turns it off.
 *
 * Handled here for every program: --help / -h (print the usage and exit
 * 0, doing nothing else), --version, --config and --preset (where the
 * program has parameters) and --print-config.
 *
 * Usage:
 *     cli_t c;
 *     if (cli_begin(&c, &spec, argc, argv) != 0) return cli_exit(&c);
 *     while (cli_more(&c)) {
 *         if (cli_opt(&c, "out", &out)) ...
 *         else if (cli_flag(&c, "fresh", &fresh)) ...
 *         else if (cli_positional(&c, &path)) ...
 *         else cli_param(&c);   (a parameter key, or an unknown option)
 *     }
 *     if (cli_end(&c) != 0) return cli_exit(&c);
 *
 * Errors are printed once, as "PROG: message", and cli_exit() is then 2
 * (usage), or 1 when the error is a named file that cannot be read: one
 * rule for every program, 2 for a wrong command line, 1 for a failure.
 */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "sodnf/config.h"
#include "sodnf/outfile.h"
#include "sodnf/params.h"
#include "sodnf/pipeline.h"
#include "sodnf/version.h"

#ifdef __cplusplus
extern "C" {
#endif



typedef struct {
    const char *prog;   /* program name for messages */
    const char *usage;  /* the --help text before the parameter list */
    const char *params_title; /* heading of the parameter list, or NULL */
    sodnf_config_group_t *groups; /* the program's parameters (may be NULL) */
    size_t ngroups;
    sodnf_pipeline_params_t *preset; /* where --preset applies; NULL: no --preset */
} cli_spec_t;

#define CLI_MAX_READ 64
typedef struct {
    const cli_spec_t *spec;
    int argc;           /* the merged arguments: config files, then argv */
    char **argv;
    const char **origin; /* "path:line" of file tokens, NULL for argv */
    int i;
    int failed, done, print_config;
    int file_failed; /* the error was a file that cannot be read: exit 1 */
    int rest;           /* past "--": every argument is positional */
    char *store;        /* the text the file tokens point into */
    size_t store_len, store_cap;
    /* the option names the program asked about: for "did you mean" */
    const char *tried[160];
    int ntried;
    /* every file cli_readable checked: inputs an output must not be */
    const char *read[CLI_MAX_READ];
    const char *read_what[CLI_MAX_READ];
    int nread;
} cli_t;

/* 0: go on; 1: --help or --version was printed (exit 0); -1: an error was
 * printed (exit 2). */
int cli_begin(cli_t *c, const cli_spec_t *spec, int argc, char **argv);
int cli_more(cli_t *c);
/* An option with a value: --name V, --name=V (one-letter names: -n V). */
int cli_opt(cli_t *c, const char *name, const char **value);
/* The same, parsed strictly: a whole number in [lo, hi], or any finite
 * number in [lo, hi]. A bad value is an error naming the option. */
int cli_opt_int(cli_t *c, const char *name, long lo, long hi, int *out);
int cli_opt_u64(cli_t *c, const char *name, uint64_t *out);
int cli_opt_double(cli_t *c, const char *name, double lo, double hi, double *out);
/* A switch: --name (1) or --name=0|1|true|false|yes|no|on|off. */
int cli_flag(cli_t *c, const char *name, int *out);
/* An argument that is not an option (or anything after "--"). */
int cli_positional(cli_t *c, const char **value);
/* A parameter key of spec->groups; anything else is reported as unknown.
 * Always consumes the argument; returns 1 if it was a key. */
int cli_param(cli_t *c);
/* Report an error (printf-style) and stop the loop. */
void cli_fail(cli_t *c, const char *fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* After the loop: 0 go on, 1 done (--print-config printed), -1 error. */
int cli_end(cli_t *c);
/* Exit status after cli_begin/cli_end returned non-zero: 0 or 2. */
int cli_exit(const cli_t *c);
/* fprintf to stderr / printf, with every control character of the result
 * but newline and tab shown as '?' (tools/cli/cli.c): how the programs
 * write anything that may hold a file name, a label or message text. */
void cli_eprintf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
void cli_printf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* 0 if path can be opened for reading; else the error "WHAT PATH: reason"
 * as a failure (cli_exit 1, not 2) and -1. */
int cli_readable(cli_t *c, const char *what, const char *path);
/* The files cli_readable was given and the --config files read,
 * appended to use[nu..cap) as inputs
 * (for sodnf_paths_distinct): every input an option names, so that no
 * output can replace one however it is spelt. Returns the new count. */
int cli_inputs_add(const cli_t *c, sodnf_path_use_t *use, int nu, int cap);
/* Frees the merged argument arrays. The text the options point into (a
 * config file's tokens) stays until exit: a program may use what it took
 * from the options after this. */
void cli_free(cli_t *c);

/* Whole numbers, strictly: the whole text, in range. 0, or -1 (out
 * unchanged). */
int cli_parse_u64(const char *s, uint64_t *out);
int cli_parse_int(const char *s, long lo, long hi, int *out);

/* Monotonic seconds. */
double cli_now(void);

/* A class-incremental stream plan, "1-8:2,1-16:2" (sodnf-import --stages,
 * sodnf-sim --stages): each stage a range of classes (1-based, in an order
 * the program states) and a number of passes. Returns the number of
 * stages (1..CLI_MAX_STAGES), or -1 with the reason in err. */
#define CLI_MAX_STAGES 16
typedef struct {
    int lo, hi, passes;
} cli_stage_t;
int cli_stages_parse(const char *plan, cli_stage_t *st, char *err, size_t errlen);

/* realloc that does not return on failure: the batch tools write their
 * outputs through temporary files at the end, so running out of memory
 * prints "PROG: out of memory (N bytes): nothing written" and exits 1.
 * p may be NULL (a fresh block); n x size is checked for overflow. */
void *cli_xrealloc(const char *prog, void *p, size_t n, size_t size);
/* n objects of T from cli_xrealloc, for a program that names itself by
 * defining CLI_PROG ("sodnf-group") before it includes this header. */
#define NEW(T, n) ((T *)cli_xrealloc(CLI_PROG, NULL, (size_t)(n), sizeof(T)))

/* Progress on stderr, only when it is a terminal, at most 4 times a
 * second; the caller prints its own summary at the end. */
typedef struct {
    int tty;
    double last;
    const char *what;
} cli_progress_t;

void cli_progress_init(cli_progress_t *p, const char *what);
/* done so far of total (total <= 0: unknown) */
void cli_progress_update(cli_progress_t *p, double done, double total, const char *unit);
void cli_progress_end(cli_progress_t *p);

/* The signal self-pipe (one per process: a handler has no user data).
 * Installs a handler for each of sigs[0..n) that writes the signal number
 * into a non-blocking pipe, saving errno; ignores SIGPIPE. Returns the
 * pipe's read end for poll(), or -1. */
int cli_signals_install(const int *sigs, int n);
/* Read pending signals into buf (at most cap); returns how many (0 if
 * none). */
int cli_signals_read(int fd, int *buf, int cap);

#ifdef __cplusplus
}
#endif

#endif
