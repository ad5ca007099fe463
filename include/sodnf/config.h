#ifndef SODNF_CONFIG_H
#define SODNF_CONFIG_H
/*
 * Generic key = value configuration over tables of typed keys.
 *
 * A module describes its parameter struct with a table of sodnf_config_key_t
 * (name, type, offset into the struct, range, unit, meaning). This module
 * parses values into such structs, prints them and documents them; it
 * knows nothing about what the keys mean. Every error message names the key.
 */
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    SODNF_CONFIG_INT,     /* int */
    SODNF_CONFIG_DOUBLE,  /* double */
    SODNF_CONFIG_BOOL,    /* int 0/1; accepts 0 1 true false yes no on off */
    SODNF_CONFIG_U64,     /* uint64_t */
    SODNF_CONFIG_STRING,  /* char[SODNF_CONFIG_STRING_MAX] */
    SODNF_CONFIG_ENUM     /* int; value is one of the '|'-separated names in .choices */
} sodnf_config_type_t;

#define SODNF_CONFIG_STRING_MAX 256

typedef struct {
    const char *name;
    sodnf_config_type_t type;
    size_t offset;        /* offsetof the field in the owning struct */
    double min, max;      /* inclusive range for INT/DOUBLE/U64 */
    const char *unit;     /* "" when dimensionless */
    const char *doc;      /* one line */
    const char *choices;  /* SODNF_CONFIG_ENUM only: "a|b|c", value = index */
} sodnf_config_key_t;

/* A group of keys bound to one struct instance. */
typedef struct {
    const sodnf_config_key_t *keys;
    size_t nkeys;
    void *base;
} sodnf_config_group_t;

/* Set key to the text value in the first group that has the key.
 * Returns 0, or -1 with a message naming the key in err. */
int sodnf_config_set(const sodnf_config_group_t *groups, size_t ngroups,
               const char *key, const char *value, char *err, size_t errlen);

/* Read a file of "key = value" lines ('#' starts a comment). Stops at the
 * first error and returns -1 with "path:line: message" in err. */
int sodnf_config_load_file(const sodnf_config_group_t *groups, size_t ngroups,
                     const char *path, char *err, size_t errlen);

/* Called for each "key = value" line of a file (path and 1-based line for
 * messages). Returns 0, or -1 with the reason in err (the reader prefixes
 * "path:line: "). */
typedef int (*sodnf_config_line_fn)(const char *key, const char *value, const char *path,
                                    int line, void *user, char *err, size_t errlen);

/* The one reader of key = value files: '#' at the start of a line or
 * after a blank starts a comment (inside a value, as in a path "run#3",
 * it is kept), blank lines are skipped, whitespace around key and value is
 * trimmed, and a key given twice is an error naming both lines. Returns 0, or
 * -1 at the first error (unreadable file, a directory, a line without '=',
 * or fn's refusal) with "path:line: message" in err. */
int sodnf_config_read_file(const char *path, sodnf_config_line_fn fn, void *user, char *err,
                           size_t errlen);

/* Apply "--key=value" or "--key value" arguments from argv[*i] (a boolean
 * key with nothing after it, or another option, means 1). Returns 1 if
 * argv[*i] was a config key (advancing *i past a separate value), 0 if it is
 * not one of ours, -1 on a bad value. */
int sodnf_config_parse_arg(const sodnf_config_group_t *groups, size_t ngroups,
                     int argc, char **argv, int *i, char *err, size_t errlen);

/* Format one key's current value into buf. Returns 0 or -1. */
int sodnf_config_format(const sodnf_config_key_t *k, const void *base, char *buf, size_t len);

/* Write "key = value" lines for every key of every group. */
void sodnf_config_print(FILE *f, const sodnf_config_group_t *groups, size_t ngroups,
                  const char *prefix);

/* Write every key with its range, unit and meaning (for --help). */
void sodnf_config_help(FILE *f, const sodnf_config_group_t *groups, size_t ngroups);

/* Write a Markdown table (key, default, unit, meaning) of every key. */
void sodnf_config_markdown(FILE *f, const sodnf_config_group_t *groups, size_t ngroups);

/* Write "key = value" lines into buf (always NUL-terminated); returns the
 * length that was needed, like snprintf. */
size_t sodnf_config_snprint(char *buf, size_t len, const sodnf_config_group_t *groups,
                      size_t ngroups);

/* Check every numeric key of the group against its range. Returns 0 or -1
 * with the first offending key named in err. */
int sodnf_config_check_ranges(const sodnf_config_key_t *keys, size_t nkeys,
                        const void *base, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
