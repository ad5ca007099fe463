/*
 * Key = value configuration: one table of keys drives files, the command
 * line, printing and range checks.
 */
#include "sodnf/config.h"

#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static void *field(const sodnf_config_key_t *k, void *base) { return (char *)base + k->offset; }
static const void *cfield(const sodnf_config_key_t *k, const void *base)
{
    return (const char *)base + k->offset;
}

static const sodnf_config_key_t *find_key(const sodnf_config_group_t *g, size_t ng, const char *key,
                                    void **base)
{
    for (size_t i = 0; i < ng; i++)
        for (size_t j = 0; j < g[i].nkeys; j++)
            if (strcmp(g[i].keys[j].name, key) == 0) {
                *base = g[i].base;
                return &g[i].keys[j];
            }
    return NULL;
}

static int parse_enum(const sodnf_config_key_t *k, const char *v, int *out)
{
    const char *c = k->choices;
    size_t vl = strlen(v);
    for (int idx = 0; c && *c; idx++) {
        const char *bar = strchr(c, '|');
        size_t len = bar ? (size_t)(bar - c) : strlen(c);
        if (len == vl && strncmp(c, v, len) == 0) {
            *out = idx;
            return 0;
        }
        if (!bar)
            break;
        c = bar + 1;
    }
    return -1;
}

static int enum_name(const sodnf_config_key_t *k, int idx, char *buf, size_t len)
{
    const char *c = k->choices;
    for (int i = 0; c && *c; i++) {
        const char *bar = strchr(c, '|');
        size_t l = bar ? (size_t)(bar - c) : strlen(c);
        if (i == idx) {
            snprintf(buf, len, "%.*s", (int)l, c);
            return 0;
        }
        if (!bar)
            break;
        c = bar + 1;
    }
    return -1;
}

static int set_one(const sodnf_config_key_t *k, void *base, const char *value, char *err,
                   size_t errlen)
{
    char *end = NULL;
    errno = 0;
    switch (k->type) {
    case SODNF_CONFIG_INT: {
        long v = strtol(value, &end, 10);
        if (end == value || *end || errno || v < k->min || v > k->max) {
            snprintf(err, errlen, "%s: '%s' is not an integer in [%.15g, %.15g]", k->name, value,
                     k->min, k->max);
            return -1;
        }
        *(int *)field(k, base) = (int)v;
        return 0;
    }
    case SODNF_CONFIG_U64: {
        if (value[0] == '-') {
            snprintf(err, errlen, "%s: '%s' must not be negative", k->name, value);
            return -1;
        }
        /* base 10 always: "010" is ten, not an octal eight */
        unsigned long long v = strtoull(value, &end, 10);
        if (end == value || *end || errno) {
            snprintf(err, errlen, "%s: '%s' is not an unsigned integer", k->name, value);
            return -1;
        }
        *(uint64_t *)field(k, base) = (uint64_t)v;
        return 0;
    }
    case SODNF_CONFIG_DOUBLE: {
        double v = strtod(value, &end);
        if (end == value || *end || errno || !isfinite(v) || v < k->min || v > k->max) {
            snprintf(err, errlen, "%s: '%s' is not a finite number in [%.15g, %.15g]", k->name,
                     value, k->min, k->max);
            return -1;
        }
        *(double *)field(k, base) = v;
        return 0;
    }
    case SODNF_CONFIG_BOOL: {
        static const char *t[] = {"1", "true", "yes", "on"}, *f[] = {"0", "false", "no", "off"};
        for (int i = 0; i < 4; i++) {
            if (strcasecmp(value, t[i]) == 0) {
                *(int *)field(k, base) = 1;
                return 0;
            }
            if (strcasecmp(value, f[i]) == 0) {
                *(int *)field(k, base) = 0;
                return 0;
            }
        }
        snprintf(err, errlen, "%s: '%s' is not a boolean (0/1, true/false, yes/no, on/off)",
                 k->name, value);
        return -1;
    }
    case SODNF_CONFIG_STRING:
        if (strlen(value) >= SODNF_CONFIG_STRING_MAX) {
            snprintf(err, errlen, "%s: value longer than %d characters", k->name,
                     SODNF_CONFIG_STRING_MAX - 1);
            return -1;
        }
        strcpy((char *)field(k, base), value);
        return 0;
    case SODNF_CONFIG_ENUM: {
        int idx;
        if (parse_enum(k, value, &idx) < 0) {
            snprintf(err, errlen, "%s: '%s' is not one of %s", k->name, value, k->choices);
            return -1;
        }
        *(int *)field(k, base) = idx;
        return 0;
    }
    }
    snprintf(err, errlen, "%s: unknown key type", k->name);
    return -1;
}

int sodnf_config_set(const sodnf_config_group_t *groups, size_t ngroups, const char *key,
               const char *value, char *err, size_t errlen)
{
    void *base = NULL;
    const sodnf_config_key_t *k = find_key(groups, ngroups, key, &base);
    if (!k) {
        snprintf(err, errlen, "%s: unknown key", key);
        return -1;
    }
    return set_one(k, base, value, err, errlen);
}

static char *trim(char *s)
{
    while (isspace((unsigned char)*s))
        s++;
    char *e = s + strlen(s);
    while (e > s && isspace((unsigned char)e[-1]))
        *--e = 0;
    return s;
}

int sodnf_config_read_file(const char *path, sodnf_config_line_fn fn, void *user, char *err,
                           size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    char line[1024], msg[512];
    /* keys seen so far (a config has tens of keys; past 256 duplicates go
     * unnoticed, nothing worse) */
    struct {
        char key[64];
        int line;
    } seen[256];
    int lineno = 0, rc = 0, nseen = 0;
    for (;;) {
        /* the buffer filled with newlines first: where the first one is
         * after fgets says how many bytes the line had, so a NUL inside it
         * (which would cut a key or a channel name short, silently) is
         * seen and refused */
        memset(line, '\n', sizeof line);
        if (!fgets(line, sizeof line, f))
            break;
        lineno++;
        size_t len = strlen(line);
        const char *nl = memchr(line, '\n', sizeof line);
        if (nl && len + 1 < (size_t)(nl - line)) {
            snprintf(err, errlen, "%s:%d: a NUL byte inside the line", path, lineno);
            rc = -1;
            break;
        }
        if (len == sizeof line - 1 && line[len - 1] != '\n') {
            snprintf(err, errlen, "%s:%d: line too long", path, lineno);
            rc = -1;
            break;
        }
        /* '#' starts a comment at the start of a line or after a blank:
         * inside a value (a path "run#3") it is part of the value */
        for (char *h = line; *h; h++)
            if (*h == '#' && (h == line || h[-1] == ' ' || h[-1] == '\t')) {
                *h = 0;
                break;
            }
        char *s = trim(line);
        if (!*s)
            continue;
        char *eq = strchr(s, '=');
        if (!eq) {
            snprintf(err, errlen, "%s:%d: expected 'key = value'", path, lineno);
            rc = -1;
            break;
        }
        *eq = 0;
        char *key = trim(s), *val = trim(eq + 1);
        /* a key given twice is a mistake in one of the two lines */
        int dup = 0;
        for (int k = 0; k < nseen && !dup; k++)
            if (!strcmp(seen[k].key, key)) {
                snprintf(err, errlen, "%s:%d: %s was already given on line %d", path, lineno, key,
                         seen[k].line);
                dup = 1;
            }
        if (dup) {
            rc = -1;
            break;
        }
        if (nseen < (int)(sizeof seen / sizeof seen[0])) {
            snprintf(seen[nseen].key, sizeof seen[nseen].key, "%s", key);
            seen[nseen++].line = lineno;
        }
        msg[0] = 0;
        if (fn(key, val, path, lineno, user, msg, sizeof msg) < 0) {
            snprintf(err, errlen, "%s:%d: %s", path, lineno, msg);
            rc = -1;
            break;
        }
    }
    /* a directory opens but reads nothing: that is no config */
    if (rc == 0 && ferror(f)) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno ? errno : EIO));
        rc = -1;
    }
    fclose(f);
    return rc;
}

typedef struct {
    const sodnf_config_group_t *groups;
    size_t ngroups;
} load_ctx_t;

static int load_line(const char *key, const char *value, const char *path, int line, void *user,
                     char *err, size_t errlen)
{
    (void)path;
    (void)line;
    const load_ctx_t *c = user;
    return sodnf_config_set(c->groups, c->ngroups, key, value, err, errlen);
}

int sodnf_config_load_file(const sodnf_config_group_t *groups, size_t ngroups, const char *path,
                           char *err, size_t errlen)
{
    load_ctx_t c = {groups, ngroups};
    return sodnf_config_read_file(path, load_line, &c, err, errlen);
}

int sodnf_config_parse_arg(const sodnf_config_group_t *groups, size_t ngroups, int argc, char **argv,
                     int *i, char *err, size_t errlen)
{
    const char *a = argv[*i];
    if (strncmp(a, "--", 2) != 0)
        return 0;
    a += 2;
    char key[128];
    const char *eq = strchr(a, '=');
    size_t kl = eq ? (size_t)(eq - a) : strlen(a);
    if (kl >= sizeof key)
        return 0;
    memcpy(key, a, kl);
    key[kl] = 0;
    for (char *p = key; *p; p++)
        if (*p == '-')
            *p = '_';
    void *base;
    const sodnf_config_key_t *k = find_key(groups, ngroups, key, &base);
    if (!k)
        return 0;
    const char *val;
    if (eq)
        val = eq + 1;
    else if (k->type == SODNF_CONFIG_BOOL && (*i + 1 >= argc || argv[*i + 1][0] == '-')) {
        val = "1"; /* a bare switch */
    } else {
        if (*i + 1 >= argc) {
            snprintf(err, errlen, "%s: missing value", key);
            return -1;
        }
        val = argv[++*i];
    }
    return sodnf_config_set(groups, ngroups, key, val, err, errlen) < 0 ? -1 : 1;
}

int sodnf_config_format(const sodnf_config_key_t *k, const void *base, char *buf, size_t len)
{
    const void *p = cfield(k, base);
    switch (k->type) {
    case SODNF_CONFIG_INT:
        snprintf(buf, len, "%d", *(const int *)p);
        return 0;
    case SODNF_CONFIG_BOOL:
        snprintf(buf, len, "%d", *(const int *)p ? 1 : 0);
        return 0;
    case SODNF_CONFIG_U64:
        snprintf(buf, len, "%" PRIu64, *(const uint64_t *)p);
        return 0;
    case SODNF_CONFIG_DOUBLE:
    {
        /* the shortest form that reads back to the same double, so a printed
         * config reproduces the run exactly and still reads well */
        double v = *(const double *)p;
        for (int prec = 15; prec <= 17; prec++) {
            snprintf(buf, len, "%.*g", prec, v);
            if (strtod(buf, NULL) == v)
                break;
        }
        return 0;
    }
    case SODNF_CONFIG_STRING:
        snprintf(buf, len, "%s", (const char *)p);
        return 0;
    case SODNF_CONFIG_ENUM:
        return enum_name(k, *(const int *)p, buf, len);
    }
    return -1;
}

void sodnf_config_print(FILE *f, const sodnf_config_group_t *groups, size_t ngroups, const char *prefix)
{
    char v[SODNF_CONFIG_STRING_MAX + 32];
    for (size_t i = 0; i < ngroups; i++)
        for (size_t j = 0; j < groups[i].nkeys; j++) {
            sodnf_config_format(&groups[i].keys[j], groups[i].base, v, sizeof v);
            fprintf(f, "%s%s = %s\n", prefix ? prefix : "", groups[i].keys[j].name, v);
        }
}

size_t sodnf_config_snprint(char *buf, size_t len, const sodnf_config_group_t *groups, size_t ngroups)
{
    char v[SODNF_CONFIG_STRING_MAX + 32];
    size_t used = 0;
    if (len)
        buf[0] = 0;
    for (size_t i = 0; i < ngroups; i++)
        for (size_t j = 0; j < groups[i].nkeys; j++) {
            sodnf_config_format(&groups[i].keys[j], groups[i].base, v, sizeof v);
            int n = snprintf(used < len ? buf + used : NULL, used < len ? len - used : 0,
                             "%s = %s\n", groups[i].keys[j].name, v);
            if (n > 0)
                used += (size_t)n;
        }
    return used;
}

void sodnf_config_help(FILE *f, const sodnf_config_group_t *groups, size_t ngroups)
{
    char v[SODNF_CONFIG_STRING_MAX + 32];
    for (size_t i = 0; i < ngroups; i++)
        for (size_t j = 0; j < groups[i].nkeys; j++) {
            const sodnf_config_key_t *k = &groups[i].keys[j];
            sodnf_config_format(k, groups[i].base, v, sizeof v);
            fprintf(f, "  --%-20s %s", k->name, k->doc);
            if (k->unit && *k->unit)
                fprintf(f, " [%s]", k->unit);
            if (k->type == SODNF_CONFIG_ENUM)
                fprintf(f, " (%s)", k->choices);
            /* a doc that says its own default (what empty means) is not
             * followed by an empty "(default )" */
            if (strstr(k->doc, "(default"))
                fprintf(f, "\n");
            else
                fprintf(f, " (default %s)\n", v[0] ? v : "none");
        }
}

int sodnf_config_check_ranges(const sodnf_config_key_t *keys, size_t nkeys, const void *base, char *err,
                        size_t errlen)
{
    for (size_t j = 0; j < nkeys; j++) {
        const sodnf_config_key_t *k = &keys[j];
        const void *p = cfield(k, base);
        double v;
        if (k->type == SODNF_CONFIG_INT)
            v = *(const int *)p;
        else if (k->type == SODNF_CONFIG_DOUBLE)
            v = *(const double *)p;
        else
            continue;
        if (!isfinite(v) || v < k->min || v > k->max) {
            snprintf(err, errlen, "%s: %g is outside [%.15g, %.15g]", k->name, v, k->min, k->max);
            return -1;
        }
    }
    return 0;
}

void sodnf_config_markdown(FILE *f, const sodnf_config_group_t *groups, size_t ngroups)
{
    char v[SODNF_CONFIG_STRING_MAX + 32];
    fprintf(f, "| key | default | unit | meaning |\n|---|---|---|---|\n");
    for (size_t i = 0; i < ngroups; i++)
        for (size_t j = 0; j < groups[i].nkeys; j++) {
            const sodnf_config_key_t *k = &groups[i].keys[j];
            sodnf_config_format(k, groups[i].base, v, sizeof v);
            fprintf(f, "| `%s` | %s | %s | %s", k->name, v, k->unit, k->doc);
            if (k->type == SODNF_CONFIG_ENUM) {
                fprintf(f, " (");
                for (const char *c = k->choices; *c; c++)
                    fputs(*c == '|' ? ", " : (char[]){*c, 0}, f);
                fprintf(f, ")");
            }
            fprintf(f, " |\n");
        }
}
