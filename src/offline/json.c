/*
 * A small JSON reader for the trackers' body files: a whole document
 * parsed into a tree of nodes, with the line of every refusal.
 */
#include "sodnf/offline/json.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    int type, line, count, first, next, last;
    size_t key, str, slen; /* offsets into the pool; key (size_t)-1 for none */
    double num;
} node_t;

struct sodnf_json {
    node_t *n;
    int nn, capn;
    char *pool;
    size_t np, capp;
};

typedef struct {
    const char *s, *end, *line_start;
    int line;
    sodnf_json_t *d;
    char *err;
    size_t errlen;
    int failed;
} parser_t;

#define NOKEY ((size_t)-1)

static int fail(parser_t *p, const char *fmt, ...)
{
    if (p->failed)
        return -1;
    p->failed = 1;
    int n = snprintf(p->err, p->errlen, "line %d, column %d: ", p->line, (int)(p->s - p->line_start) + 1);
    if (n < 0 || (size_t)n >= p->errlen)
        return -1;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(p->err + n, p->errlen - (size_t)n, fmt, ap);
    va_end(ap);
    return -1;
}

static int new_node(parser_t *p, int type)
{
    sodnf_json_t *d = p->d;
    if (d->nn >= SODNF_JSON_MAX_NODES)
        return fail(p, "more than %d values", SODNF_JSON_MAX_NODES);
    if (d->nn == d->capn) {
        int nc = d->capn ? 2 * d->capn : 1024;
        node_t *nn = realloc(d->n, sizeof(node_t) * (size_t)nc);
        if (!nn)
            return fail(p, "out of memory");
        d->n = nn;
        d->capn = nc;
    }
    node_t *x = &d->n[d->nn];
    memset(x, 0, sizeof *x);
    x->type = type;
    x->line = p->line;
    x->first = x->next = x->last = -1;
    x->key = NOKEY;
    x->num = NAN;
    return d->nn++;
}

static int pool_put(parser_t *p, const char *b, size_t n)
{
    sodnf_json_t *d = p->d;
    if (d->np + n + 1 > d->capp) {
        size_t nc = d->capp ? d->capp : 4096;
        while (nc < d->np + n + 1)
            nc *= 2;
        char *np = realloc(d->pool, nc);
        if (!np)
            return fail(p, "out of memory");
        d->pool = np;
        d->capp = nc;
    }
    memcpy(d->pool + d->np, b, n);
    d->np += n;
    return 0;
}

static void skip_ws(parser_t *p)
{
    while (p->s < p->end) {
        char c = *p->s;
        if (c == '\n') {
            p->line++;
            p->line_start = p->s + 1;
        } else if (c != ' ' && c != '\t' && c != '\r')
            return;
        p->s++;
    }
}

static int hex4(parser_t *p, unsigned *out)
{
    if (p->end - p->s < 4)
        return fail(p, "a \\u escape needs four hex digits");
    unsigned v = 0;
    for (int i = 0; i < 4; i++) {
        char c = p->s[i];
        v <<= 4;
        if (c >= '0' && c <= '9')
            v |= (unsigned)(c - '0');
        else if (c >= 'a' && c <= 'f')
            v |= (unsigned)(c - 'a' + 10);
        else if (c >= 'A' && c <= 'F')
            v |= (unsigned)(c - 'A' + 10);
        else
            return fail(p, "a \\u escape needs four hex digits");
    }
    p->s += 4;
    *out = v;
    return 0;
}

/* A string at p->s (after the quote) into the pool; *off and *len. */
static int string(parser_t *p, size_t *off, size_t *len)
{
    *off = p->d->np;
    for (;;) {
        if (p->s >= p->end)
            return fail(p, "a string is not closed");
        const char *run = p->s;
        while (p->s < p->end && *p->s != '"' && *p->s != '\\' && (unsigned char)*p->s >= 0x20)
            p->s++;
        if (pool_put(p, run, (size_t)(p->s - run)) < 0)
            return -1;
        if (p->s >= p->end)
            return fail(p, "a string is not closed");
        char c = *p->s++;
        if (c == '"')
            break;
        if (c != '\\') {
            p->s--;
            return fail(p, "a control character inside a string");
        }
        if (p->s >= p->end)
            return fail(p, "a string is not closed");
        char e = *p->s++, o;
        switch (e) {
        case '"': o = '"'; break;
        case '\\': o = '\\'; break;
        case '/': o = '/'; break;
        case 'b': o = '\b'; break;
        case 'f': o = '\f'; break;
        case 'n': o = '\n'; break;
        case 'r': o = '\r'; break;
        case 't': o = '\t'; break;
        case 'u': {
            unsigned cp;
            if (hex4(p, &cp) < 0)
                return -1;
            if (cp >= 0xD800 && cp < 0xDC00) { /* a surrogate pair */
                unsigned lo;
                if (p->end - p->s < 2 || p->s[0] != '\\' || p->s[1] != 'u')
                    return fail(p, "a lone UTF-16 surrogate");
                p->s += 2;
                if (hex4(p, &lo) < 0)
                    return -1;
                if (lo < 0xDC00 || lo > 0xDFFF)
                    return fail(p, "a lone UTF-16 surrogate");
                cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
            } else if (cp >= 0xDC00 && cp <= 0xDFFF)
                return fail(p, "a lone UTF-16 surrogate");
            char u[4];
            size_t k;
            if (cp < 0x80) {
                u[0] = (char)cp;
                k = 1;
            } else if (cp < 0x800) {
                u[0] = (char)(0xC0 | cp >> 6);
                u[1] = (char)(0x80 | (cp & 0x3F));
                k = 2;
            } else if (cp < 0x10000) {
                u[0] = (char)(0xE0 | cp >> 12);
                u[1] = (char)(0x80 | (cp >> 6 & 0x3F));
                u[2] = (char)(0x80 | (cp & 0x3F));
                k = 3;
            } else {
                u[0] = (char)(0xF0 | cp >> 18);
                u[1] = (char)(0x80 | (cp >> 12 & 0x3F));
                u[2] = (char)(0x80 | (cp >> 6 & 0x3F));
                u[3] = (char)(0x80 | (cp & 0x3F));
                k = 4;
            }
            if (pool_put(p, u, k) < 0)
                return -1;
            continue;
        }
        default:
            p->s--;
            return fail(p, "an unknown escape \\%c", e);
        }
        if (pool_put(p, &o, 1) < 0)
            return -1;
    }
    *len = p->d->np - *off;
    return pool_put(p, "", 1);
}

static int number(parser_t *p, double *out)
{
    const char *b = p->s;
    if (p->s < p->end && *p->s == '-')
        p->s++;
    if (p->s >= p->end || *p->s < '0' || *p->s > '9')
        return fail(p, "not a value");
    if (*p->s == '0')
        p->s++;
    else
        while (p->s < p->end && *p->s >= '0' && *p->s <= '9')
            p->s++;
    if (p->s < p->end && *p->s == '.') {
        p->s++;
        if (p->s >= p->end || *p->s < '0' || *p->s > '9')
            return fail(p, "a digit must follow the decimal point");
        while (p->s < p->end && *p->s >= '0' && *p->s <= '9')
            p->s++;
    }
    if (p->s < p->end && (*p->s == 'e' || *p->s == 'E')) {
        p->s++;
        if (p->s < p->end && (*p->s == '+' || *p->s == '-'))
            p->s++;
        if (p->s >= p->end || *p->s < '0' || *p->s > '9')
            return fail(p, "a digit must follow the exponent");
        while (p->s < p->end && *p->s >= '0' && *p->s <= '9')
            p->s++;
    }
    char buf[64];
    size_t n = (size_t)(p->s - b);
    if (n >= sizeof buf)
        return fail(p, "a number of more than %zu characters", sizeof buf - 1);
    memcpy(buf, b, n);
    buf[n] = 0;
    *out = strtod(buf, NULL);
    return 0;
}

static int value(parser_t *p, int depth);

static void append(sodnf_json_t *d, int parent, int child)
{
    node_t *x = &d->n[parent];
    if (x->last < 0)
        x->first = child;
    else
        d->n[x->last].next = child;
    x->last = child;
    x->count++;
}

/* qsort over key offsets into one pool: no globals, the pool rides along */
typedef struct {
    const char *key;
    int node;
} keyref_t;

static int cmp_key(const void *a, const void *b)
{
    return strcmp(((const keyref_t *)a)->key, ((const keyref_t *)b)->key);
}

/* A key given twice in one object is refused: which of the two values a
 * reader takes would otherwise be an accident of the reader (the first,
 * here). Sorted, so that a hostile object of many keys stays
 * O(k log k). */
static int unique_keys(parser_t *p, int obj)
{
    node_t *x = &p->d->n[obj];
    if (x->count < 2)
        return 0;
    keyref_t *k = malloc(sizeof *k * (size_t)x->count);
    if (!k)
        return fail(p, "out of memory");
    int n = 0;
    for (int c = x->first; c >= 0; c = p->d->n[c].next)
        k[n++] = (keyref_t){p->d->pool + p->d->n[c].key, c};
    qsort(k, (size_t)n, sizeof *k, cmp_key);
    for (int i = 1; i < n; i++)
        if (!strcmp(k[i].key, k[i - 1].key)) {
            char shown[64];
            snprintf(shown, sizeof shown, "%s", k[i].key);
            for (char *q = shown; *q; q++)
                if ((unsigned char)*q < 32 || *q == 127)
                    *q = '?';
            int line = p->d->n[k[i].node].line > p->d->n[k[i - 1].node].line ? p->d->n[k[i].node].line
                                                                                : p->d->n[k[i - 1].node].line;
            free(k);
            p->failed = 1;
            snprintf(p->err, p->errlen, "line %d: key \"%s\" given twice in one object", line, shown);
            return -1;
        }
    free(k);
    return 0;
}

static int container(parser_t *p, int depth, int is_obj)
{
    int me = new_node(p, is_obj ? SODNF_JSON_OBJECT : SODNF_JSON_ARRAY);
    if (me < 0)
        return -1;
    p->s++;
    skip_ws(p);
    char close = is_obj ? '}' : ']';
    if (p->s < p->end && *p->s == close) {
        p->s++;
        return me;
    }
    for (;;) {
        size_t koff = NOKEY, klen;
        if (is_obj) {
            skip_ws(p);
            if (p->s >= p->end || *p->s != '"')
                return fail(p, "an object member must start with a quoted key");
            p->s++;
            if (string(p, &koff, &klen) < 0)
                return -1;
            skip_ws(p);
            if (p->s >= p->end || *p->s != ':')
                return fail(p, "':' expected after a key");
            p->s++;
        }
        int v = value(p, depth + 1);
        if (v < 0)
            return -1;
        p->d->n[v].key = koff;
        append(p->d, me, v);
        skip_ws(p);
        if (p->s < p->end && *p->s == ',') {
            p->s++;
            continue;
        }
        if (p->s < p->end && *p->s == close) {
            p->s++;
            return is_obj && unique_keys(p, me) < 0 ? -1 : me;
        }
        return fail(p, "',' or '%c' expected", close);
    }
}

static int literal(parser_t *p, const char *word, int type)
{
    size_t n = strlen(word);
    if ((size_t)(p->end - p->s) < n || memcmp(p->s, word, n) != 0)
        return fail(p, "not a value");
    p->s += n;
    return new_node(p, type);
}

static int value(parser_t *p, int depth)
{
    if (depth > SODNF_JSON_MAX_DEPTH)
        return fail(p, "nested deeper than %d", SODNF_JSON_MAX_DEPTH);
    skip_ws(p);
    if (p->s >= p->end)
        return fail(p, "the text ends where a value should be");
    switch (*p->s) {
    case '{': return container(p, depth, 1);
    case '[': return container(p, depth, 0);
    case '"': {
        int me = new_node(p, SODNF_JSON_STRING);
        if (me < 0)
            return -1;
        p->s++;
        size_t off, len;
        if (string(p, &off, &len) < 0)
            return -1;
        p->d->n[me].str = off;
        p->d->n[me].slen = len;
        return me;
    }
    case 't': return literal(p, "true", SODNF_JSON_TRUE);
    case 'f': return literal(p, "false", SODNF_JSON_FALSE);
    case 'n': return literal(p, "null", SODNF_JSON_NULL);
    default: {
        int me = new_node(p, SODNF_JSON_NUMBER);
        if (me < 0)
            return -1;
        double v = 0;
        if (number(p, &v) < 0)
            return -1;
        p->d->n[me].num = v;
        return me;
    }
    }
}

sodnf_json_t *sodnf_json_parse(const char *text, size_t len, char *err, size_t errlen)
{
    sodnf_json_t *d = calloc(1, sizeof *d);
    if (!d) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    parser_t p = {text, text + len, text, 1, d, err, errlen, 0};
    if (len >= 3 && (unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB &&
        (unsigned char)text[2] == 0xBF)
        p.s += 3; /* a byte order mark */
    if (value(&p, 0) < 0)
        goto fail;
    skip_ws(&p);
    if (p.s != p.end) {
        fail(&p, "more text after the value");
        goto fail;
    }
    return d;
fail:
    sodnf_json_destroy(d);
    return NULL;
}

void sodnf_json_destroy(sodnf_json_t *d)
{
    if (!d)
        return;
    free(d->n);
    free(d->pool);
    free(d);
}

static const node_t *at(const sodnf_json_t *d, int node)
{
    return d && node >= 0 && node < d->nn ? &d->n[node] : NULL;
}

int sodnf_json_type(const sodnf_json_t *d, int node)
{
    const node_t *x = at(d, node);
    return x ? x->type : -1;
}

int sodnf_json_count(const sodnf_json_t *d, int node)
{
    const node_t *x = at(d, node);
    return x ? x->count : 0;
}

int sodnf_json_first(const sodnf_json_t *d, int node)
{
    const node_t *x = at(d, node);
    return x ? x->first : -1;
}

int sodnf_json_next(const sodnf_json_t *d, int node)
{
    const node_t *x = at(d, node);
    return x ? x->next : -1;
}

int sodnf_json_get(const sodnf_json_t *d, int object, const char *key)
{
    const node_t *x = at(d, object);
    if (!x || x->type != SODNF_JSON_OBJECT)
        return -1;
    for (int c = x->first; c >= 0; c = d->n[c].next)
        if (strcmp(d->pool + d->n[c].key, key) == 0)
            return c;
    return -1;
}

const char *sodnf_json_key(const sodnf_json_t *d, int node)
{
    const node_t *x = at(d, node);
    return x && x->key != NOKEY ? d->pool + x->key : NULL;
}

double sodnf_json_number(const sodnf_json_t *d, int node)
{
    const node_t *x = at(d, node);
    return x && x->type == SODNF_JSON_NUMBER ? x->num : NAN;
}

int sodnf_json_finite(const sodnf_json_t *d, int node, double *out)
{
    const node_t *x = at(d, node);
    if (!x || x->type != SODNF_JSON_NUMBER || !isfinite(x->num))
        return -1;
    *out = x->num;
    return 0;
}

const char *sodnf_json_string(const sodnf_json_t *d, int node)
{
    const node_t *x = at(d, node);
    return x && x->type == SODNF_JSON_STRING ? d->pool + x->str : NULL;
}

size_t sodnf_json_strlen(const sodnf_json_t *d, int node)
{
    const node_t *x = at(d, node);
    return x && x->type == SODNF_JSON_STRING ? x->slen : 0;
}

int sodnf_json_line(const sodnf_json_t *d, int node)
{
    const node_t *x = at(d, node);
    return x ? x->line : 0;
}
