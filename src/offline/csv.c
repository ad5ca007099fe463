/*
 * The tools' own tables as CSV (centroids, angles, vectors: read and
 * written), not the skeleton CSV recordings (src/offline/import_skeleton_csv.c).
 */
#include "sodnf/offline/csv.h"
#include "sodnf/outfile.h"
#include "sodnf/offline/scores.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

int sodnf_csv_split(char *line, char **f, int max)
{
    int n = 0;
    char *p = line;
    for (;;) {
        if (n == max)
            return n + 1; /* too many: the caller sees more than it allows */
        if (*p == '"') {
            char *w = ++p;
            f[n++] = w;
            for (;;) {
                if (!*p)
                    return -1;
                if (*p == '"') {
                    if (p[1] == '"') {
                        *w++ = '"';
                        p += 2;
                        continue;
                    }
                    p++;
                    break;
                }
                *w++ = *p++;
            }
            *w = 0;
            if (*p == ',') {
                p++;
                continue;
            }
            if (*p)
                return -1;
            return n;
        }
        f[n++] = p;
        char *c = strchr(p, ',');
        if (!c)
            return n;
        *c = 0;
        p = c + 1;
    }
}

int sodnf_csv_intern(char ***names, int *n, const char *s)
{
    for (int i = 0; i < *n; i++)
        if (strcmp((*names)[i], s) == 0)
            return i;
    char **nn = realloc(*names, sizeof(char *) * (size_t)(*n + 1));
    if (!nn)
        return -1;
    *names = nn;
    nn[*n] = strdup(s);
    return (*n)++;
}

static void chomp(char *s)
{
    size_t l = strlen(s);
    while (l && (s[l - 1] == '\n' || s[l - 1] == '\r'))
        s[--l] = 0;
}

static int parse_d(const char *s, double *out)
{
    char *e;
    errno = 0;
    *out = strtod(s, &e);
    return *s && !*e && !errno ? 0 : -1;
}

static int parse_i64(const char *s, int64_t *out)
{
    char *e;
    errno = 0;
    long long v = strtoll(s, &e, 10);
    *out = v;
    return *s && !*e && !errno ? 0 : -1;
}

/* Labels go to terminals and pictures: a control character in one (an
 * escape code) becomes '?' as it is read. */
static char *safe_dup(const char *s)
{
    char *d = strdup(s);
    for (char *p = d; p && *p; p++)
        if ((unsigned char)*p < 0x20 || *p == 0x7f)
            *p = '?';
    return d;
}

#define CEN_HEADER SODNF_CENTROIDS_HEADER

void sodnf_centroids_free(sodnf_centroids_t *c)
{
    for (int i = 0; i < c->n; i++)
        free(c->label[i]);
    free(c->demo_index), free(c->utime), free(c->label), free(c->valid), free(c->centre);
    free(c->weighted), free(c->peak), free(c->region_length), free(c->field_size), free(c->comments);
    free(c->place), free(c->novelty), free(c->place_distance), free(c->novelty_score), free(c->novel);
    memset(c, 0, sizeof *c);
}

int sodnf_centroids_read(const char *path, sodnf_centroids_t *c, char *err, size_t errlen)
{
    memset(c, 0, sizeof *c);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    char line[8192];
    int lineno = 0, header = 0, cap = 0;
    size_t clen = 0;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        chomp(line);
        if (line[0] == '#') {
            size_t l = strlen(line);
            char *nc = realloc(c->comments, clen + l + 2);
            if (!nc)
                goto oom;
            c->comments = nc;
            memcpy(c->comments + clen, line, l);
            clen += l;
            c->comments[clen++] = '\n';
            c->comments[clen] = 0;
            continue;
        }
        if (!line[0])
            continue;
        if (!header) {
            if (strcmp(line, CEN_HEADER) != 0 && strcmp(line, SODNF_CENTROIDS_HEADER_V2) != 0 &&
                strcmp(line, SODNF_CENTROIDS_HEADER_V1) != 0) {
                snprintf(err, errlen, "%s:%d: not a centroid CSV (expected the header '%s')", path,
                         lineno, CEN_HEADER);
                goto fail;
            }
            c->old = strcmp(line, SODNF_CENTROIDS_HEADER_V1) == 0;
            c->unscored = strcmp(line, CEN_HEADER) != 0;
            header = 1;
            continue;
        }
        char *fl[15];
        int nf = sodnf_csv_split(line, fl, 15), want = c->old ? 9 : c->unscored ? 12 : 14;
        if (nf != want) {
            snprintf(err, errlen, "%s:%d: %d fields, expected %d", path, lineno, nf, want);
            goto fail;
        }
        if (c->n == cap) {
            cap = cap ? 2 * cap : 256;
#define GROW(a) \
    do { \
        void *np_ = realloc(c->a, sizeof(*c->a) * (size_t)cap); \
        if (!np_) goto oom; \
        c->a = np_; \
    } while (0)
            GROW(demo_index);
            GROW(utime);
            GROW(label);
            GROW(valid);
            GROW(centre);
            GROW(weighted);
            GROW(peak);
            GROW(region_length);
            GROW(field_size);
            GROW(place);
            GROW(novelty);
            GROW(place_distance);
            GROW(novelty_score);
            GROW(novel);
#undef GROW
        }
        int i = c->n;
        int64_t v, rl, fs;
        if (parse_i64(fl[0], &c->demo_index[i]) || parse_i64(fl[1], &c->utime[i]) ||
            parse_i64(fl[3], &v) || (v != 0 && v != 1) || parse_d(fl[4], &c->centre[i]) ||
            parse_d(fl[5], &c->weighted[i]) || parse_i64(fl[6], &rl) || parse_d(fl[7], &c->peak[i]) ||
            parse_i64(fl[8], &fs) || fs < 1 || rl < 0) {
            snprintf(err, errlen, "%s:%d: a field is not a number of its kind", path, lineno);
            goto fail;
        }
        /* one run's presentations are numbered upwards; an index that
         * repeats or goes back is two runs (or two daemons on one LCM
         * group) in one table, whose populations would be mixed */
        if (i > 0 && c->demo_index[i] <= c->demo_index[i - 1]) {
            snprintf(err, errlen, "%s:%d: demonstration index %lld after %lld: indices must increase (two runs, "
                                  "or two daemons, in one table? split it by run)",
                     path, lineno, (long long)c->demo_index[i], (long long)c->demo_index[i - 1]);
            goto fail;
        }
        c->valid[i] = (int)v;
        c->region_length[i] = (int)rl;
        c->field_size[i] = (int)fs;
        if (v && !(c->centre[i] >= 0 && c->centre[i] < fs)) {
            snprintf(err, errlen, "%s:%d: valid centre %g outside [0, %lld)", path, lineno,
                     c->centre[i], (long long)fs);
            goto fail;
        }
        c->place[i] = -1;
        c->novelty[i] = c->place_distance[i] = c->novelty_score[i] = NAN;
        c->novel[i] = -1;
        if (!c->unscored) {
            int64_t nv;
            if ((fl[12][0] && (parse_d(fl[12], &c->novelty_score[i]) || !isfinite(c->novelty_score[i]))) ||
                (fl[13][0] && (parse_i64(fl[13], &nv) || (nv != 0 && nv != 1)))) {
                snprintf(err, errlen, "%s:%d: novelty_score or novel is not a number of its kind "
                                      "(a finite score or empty; novel 0, 1 or empty)", path, lineno);
                goto fail;
            }
            c->novel[i] = fl[13][0] ? (int)nv : -1;
        }
        if (!c->old) {
            int64_t pv;
            /* empty novelty or distance: undefined; otherwise a finite number */
            if (parse_i64(fl[9], &pv) || pv < -1 || pv > INT32_MAX ||
                (fl[10][0] && (parse_d(fl[10], &c->novelty[i]) || !(c->novelty[i] >= -1e-6 && c->novelty[i] <= 2 + 1e-6))) ||
                (fl[11][0] && (parse_d(fl[11], &c->place_distance[i]) || !(c->place_distance[i] >= 0) ||
                               !isfinite(c->place_distance[i])))) {
                snprintf(err, errlen, "%s:%d: place, novelty or place_distance is not a number of its kind "
                                      "(place >= -1, novelty in [0, 2], place_distance >= 0, or empty)", path, lineno);
                goto fail;
            }
            c->place[i] = (int)pv;
        }
        c->label[i] = safe_dup(fl[2]);
        if (!c->label[i])
            goto oom;
        c->n++;
        if (c->field_size[i] != c->field_size[0]) {
            snprintf(err, errlen, "%s:%d: field_size changes within the file", path, lineno);
            goto fail;
        }
    }
    fclose(f);
    if (!header) {
        snprintf(err, errlen, "%s: empty (no header row)", path);
        sodnf_centroids_free(c);
        return -1;
    }
    return 0;
oom:
    snprintf(err, errlen, "%s: out of memory", path);
fail:
    fclose(f);
    sodnf_centroids_free(c);
    return -1;
}

void sodnf_vectors_free(sodnf_vectors_t *v)
{
    for (int i = 0; i < v->n; i++)
        free(v->label[i]);
    free(v->label);
    free(v->x);
    memset(v, 0, sizeof *v);
}

int sodnf_vectors_read(const char *path, sodnf_vectors_t *v, char *err, size_t errlen)
{
    memset(v, 0, sizeof *v);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 1 << 16;
    char *line = malloc(cap);
    int lineno = 0, rows_cap = 0;
    char **fl = NULL;
    int flcap = 0;
    while (line) {
        /* lines can be long: n_obs numbers */
        size_t len = 0;
        int c;
        while ((c = fgetc(f)) != EOF && c != '\n') {
            if (len + 2 > cap) {
                char *nl = realloc(line, cap *= 2);
                if (!nl)
                    goto oom;
                line = nl;
            }
            line[len++] = (char)c;
        }
        if (c == EOF && len == 0)
            break;
        line[len] = 0;
        lineno++;
        chomp(line);
        if (!line[0] || line[0] == '#')
            continue;
        if (v->n == 0 && strncmp(line, "label,", 6) == 0)
            continue; /* the header row */
        int commas = 1;
        for (char *p = line; *p; p++)
            commas += *p == ',';
        if (commas + 1 > flcap) {
            flcap = commas + 1;
            char **nf = realloc(fl, sizeof(char *) * (size_t)flcap);
            if (!nf)
                goto oom;
            fl = nf;
        }
        int nf = sodnf_csv_split(line, fl, flcap);
        if (nf < 2) {
            snprintf(err, errlen, "%s:%d: expected a label and values", path, lineno);
            goto fail;
        }
        if (v->dim == 0)
            v->dim = nf - 1;
        else if (nf - 1 != v->dim) {
            snprintf(err, errlen, "%s:%d: %d values, the first row had %d", path, lineno, nf - 1, v->dim);
            goto fail;
        }
        if (v->n == rows_cap) {
            rows_cap = rows_cap ? 2 * rows_cap : 256;
            char **nl = realloc(v->label, sizeof(char *) * (size_t)rows_cap);
            float *nx = realloc(v->x, sizeof(float) * (size_t)rows_cap * v->dim);
            if (nl)
                v->label = nl;
            if (nx)
                v->x = nx;
            if (!nl || !nx)
                goto oom;
        }
        for (int k = 0; k < v->dim; k++) {
            double d;
            if (parse_d(fl[k + 1], &d) || !isfinite(d)) {
                snprintf(err, errlen, "%s:%d: value %d is not a finite number", path, lineno, k + 1);
                goto fail;
            }
            /* stored as float: beyond its range it would be infinite */
            if (fabs(d) > FLT_MAX) {
                snprintf(err, errlen, "%s:%d: value %d (%g) is beyond a float's range (%g)", path, lineno, k + 1, d,
                         (double)FLT_MAX);
                goto fail;
            }
            v->x[(size_t)v->n * v->dim + k] = (float)d;
        }
        v->label[v->n] = safe_dup(fl[0]);
        v->n++;
    }
    free(line);
    free(fl);
    fclose(f);
    if (v->n == 0) {
        snprintf(err, errlen, "%s: no vectors", path);
        return -1;
    }
    return 0;
oom:
    snprintf(err, errlen, "%s: out of memory", path);
fail:
    free(line);
    free(fl);
    fclose(f);
    sodnf_vectors_free(v);
    return -1;
}

void sodnf_labelmap_free(sodnf_labelmap_t *m)
{
    for (int i = 0; i < m->n; i++) {
        free(m->key[i]);
        free(m->value[i]);
    }
    free(m->key);
    free(m->value);
    free(m->by_key);
    memset(m, 0, sizeof *m);
}

/* qsort has no user data: the keys being sorted, for this one call */
static char *const *sort_keys;
static int by_key_cmp(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b, c = strcmp(sort_keys[x], sort_keys[y]);
    return c ? c : (x > y) - (x < y); /* ties in file order: the first is kept */
}

int sodnf_labelmap_read(const char *path, sodnf_labelmap_t *m, char *err, size_t errlen)
{
    memset(m, 0, sizeof *m);
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    char line[4096];
    int lineno = 0, cap = 0, *lines = NULL;
    while (fgets(line, sizeof line, f)) {
        lineno++;
        chomp(line);
        if (!line[0] || line[0] == '#')
            continue;
        char *fl[3];
        if (sodnf_csv_split(line, fl, 3) != 2) {
            snprintf(err, errlen, "%s:%d: expected 'label,value'", path, lineno);
            goto fail;
        }
        if (m->n == cap) { /* doubling: linear in the lines */
            int nc = cap ? 2 * cap : 64;
            char **nk = realloc(m->key, sizeof(char *) * (size_t)nc);
            if (nk)
                m->key = nk;
            char **nv = nk ? realloc(m->value, sizeof(char *) * (size_t)nc) : NULL;
            if (nv)
                m->value = nv;
            int *nl = nv ? realloc(lines, sizeof(int) * (size_t)nc) : NULL;
            if (!nl) {
                snprintf(err, errlen, "%s:%d: out of memory", path, lineno);
                goto fail;
            }
            lines = nl;
            cap = nc;
        }
        m->key[m->n] = safe_dup(fl[0]);
        m->value[m->n] = safe_dup(fl[1]);
        lines[m->n] = lineno;
        m->n++;
        if (!m->key[m->n - 1] || !m->value[m->n - 1]) {
            snprintf(err, errlen, "%s:%d: out of memory", path, lineno);
            goto fail;
        }
    }
    fclose(f);
    f = NULL;
    if (m->n == 0) {
        snprintf(err, errlen, "%s: no 'label,value' lines", path);
        goto fail;
    }
    m->by_key = malloc(sizeof(int) * (size_t)m->n);
    if (!m->by_key) {
        snprintf(err, errlen, "%s: out of memory", path);
        goto fail;
    }
    for (int i = 0; i < m->n; i++)
        m->by_key[i] = i;
    sort_keys = m->key;
    qsort(m->by_key, (size_t)m->n, sizeof(int), by_key_cmp);
    for (int i = 1; i < m->n; i++)
        if (!strcmp(m->key[m->by_key[i]], m->key[m->by_key[i - 1]])) {
            snprintf(err, errlen, "%s:%d: label '%s' mapped twice (first on line %d)", path,
                     lines[m->by_key[i]], m->key[m->by_key[i]], lines[m->by_key[i - 1]]);
            goto fail;
        }
    free(lines);
    return 0;
fail:
    if (f)
        fclose(f);
    free(lines);
    sodnf_labelmap_free(m);
    return -1;
}

const char *sodnf_labelmap_get(const sodnf_labelmap_t *m, const char *label)
{
    int lo = 0, hi = m->n - 1;
    while (m->by_key && lo <= hi) {
        int mid = lo + (hi - lo) / 2, c = strcmp(m->key[m->by_key[mid]], label);
        if (!c)
            return m->value[m->by_key[mid]];
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return NULL;
}

void sodnf_csv_put_string(FILE *f, const char *s)
{
    /* no cell holds a control character (CR, LF, ESC, ...): each is
     * written '?', so a label or a file name from anywhere can neither
     * start a row of its own nor reach a terminal that shows the table */
    int quote = strpbrk(s, ",\"") != NULL;
    if (quote)
        fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"')
            fputc('"', f);
        fputc(*p < 0x20 || *p == 0x7f ? '?' : *p, f);
    }
    if (quote)
        fputc('"', f);
}

/* natural order: digit runs compare as numbers */
static int natcmp(const void *pa, const void *pb)
{
    const char *a = *(const char *const *)pa, *b = *(const char *const *)pb;
    while (*a && *b) {
        if (*a >= '0' && *a <= '9' && *b >= '0' && *b <= '9') {
            char *ea, *eb;
            unsigned long long x = strtoull(a, &ea, 10), y = strtoull(b, &eb, 10);
            if (x != y)
                return x < y ? -1 : 1;
            a = ea;
            b = eb;
        } else {
            if (*a != *b)
                return (unsigned char)*a - (unsigned char)*b;
            a++;
            b++;
        }
    }
    return (unsigned char)*a - (unsigned char)*b;
}

/* qsort has no user data: the table whose rows are being sorted */
static const sodnf_centroids_t *sort_rows;
static int row_label_cmp(const void *a, const void *b)
{
    return strcmp(sort_rows->label[*(const int *)a], sort_rows->label[*(const int *)b]);
}

typedef struct {
    const char *name;
    int uid;
} named_t;

static int named_cmp(const void *a, const void *b)
{
    const named_t *x = a, *y = b;
    int c = natcmp(&x->name, &y->name);
    return c ? c : strcmp(x->name, y->name); /* natural ties ("a1", "a01") in byte order */
}

/* O(n log n): the rows sorted by label give the distinct labels, those
 * sorted naturally give each its population. */
int sodnf_label_populations(const sodnf_centroids_t *c, char ***names, int **pop)
{
    *names = NULL;
    *pop = malloc(sizeof(int) * (size_t)(c->n ? c->n : 1));
    int *ord = malloc(sizeof(int) * (size_t)(c->n ? c->n : 1)), *uid = malloc(sizeof(int) * (size_t)(c->n ? c->n : 1));
    named_t *u = malloc(sizeof(named_t) * (size_t)(c->n ? c->n : 1));
    int m = 0, k = 0;
    if (!*pop || !ord || !uid || !u)
        goto fail;
    for (int t = 0; t < c->n; t++) {
        (*pop)[t] = -1;
        if (c->label[t][0])
            ord[m++] = t;
    }
    sort_rows = c;
    qsort(ord, (size_t)m, sizeof(int), row_label_cmp);
    for (int i = 0; i < m; i++) {
        if (i == 0 || strcmp(c->label[ord[i]], c->label[ord[i - 1]]) != 0) {
            u[k] = (named_t){c->label[ord[i]], k};
            k++;
        }
        uid[i] = k - 1;
    }
    qsort(u, (size_t)k, sizeof(named_t), named_cmp);
    int *rank = malloc(sizeof(int) * (size_t)(k ? k : 1));
    *names = malloc(sizeof(char *) * (size_t)(k ? k : 1));
    if (!rank || !*names) {
        free(rank);
        goto fail;
    }
    for (int r = 0; r < k; r++) {
        rank[u[r].uid] = r;
        (*names)[r] = strdup(u[r].name);
    }
    for (int i = 0; i < m; i++)
        (*pop)[ord[i]] = rank[uid[i]];
    free(rank);
    free(ord);
    free(uid);
    free(u);
    return k;
fail: /* out of memory: *pop NULL says so */
    free(*names);
    *names = NULL;
    free(*pop);
    *pop = NULL;
    free(ord);
    free(uid);
    free(u);
    return 0;
}

static int cmp_int(const void *a, const void *b)
{
    int x = *(const int *)a, y = *(const int *)b;
    return x < y ? -1 : x > y;
}

int sodnf_centroids_populations(const sodnf_centroids_t *c, double width, double floor, char ***names, int **pop,
                                int *by)
{
    *by = SODNF_POP_LABELS;
    int n = sodnf_label_populations(c, names, pop);
    if (!*pop)
        return -1;
    if (n > 0)
        return n;
    free(*names);
    *names = NULL;
    char name[32];
    int any = 0;
    for (int t = 0; t < c->n && !any; t++)
        any = c->place[t] >= 0;
    if (!c->old && any) {
        *by = SODNF_POP_ONLINE;
        /* ids in ascending order: intern them so */
        int maxid = -1;
        for (int t = 0; t < c->n; t++)
            if (c->place[t] > maxid)
                maxid = c->place[t];
        int *idx = malloc(sizeof(int) * (size_t)(maxid + 1));
        if (!idx)
            return -1;
        for (int i = 0; i <= maxid; i++)
            idx[i] = -1;
        for (int t = 0; t < c->n; t++)
            if (c->place[t] >= 0)
                idx[c->place[t]] = 1;
        for (int i = 0; i <= maxid; i++)
            if (idx[i] > 0) {
                snprintf(name, sizeof name, "place %d", i);
                idx[i] = sodnf_csv_intern(names, &n, name);
            }
        for (int t = 0; t < c->n; t++)
            (*pop)[t] = c->place[t] >= 0 ? idx[c->place[t]] : -1;
        free(idx);
        return n;
    }
    *by = SODNF_POP_READOUT;
    int nv = 0, *rl = malloc(sizeof(int) * (size_t)(c->n ? c->n : 1)), *as = malloc(sizeof(int) * (size_t)(c->n ? c->n : 1));
    double *x = malloc(sizeof(double) * (size_t)(c->n ? c->n : 1)), *modes = malloc(sizeof(double) * 4096);
    if (!rl || !as || !x || !modes) {
        free(rl), free(as), free(x), free(modes);
        return -1;
    }
    for (int t = 0; t < c->n; t++)
        if (c->valid[t]) {
            rl[nv] = c->region_length[t];
            x[nv++] = c->centre[t];
        }
    int k = 0;
    if (nv > 0) {
        qsort(rl, (size_t)nv, sizeof *rl, cmp_int); /* the median as the readout takes it */
        k = sodnf_scores_ring_modes(x, nv, c->field_size[0], rl[nv / 2] * width, floor, as, modes, 4096);
    }
    for (int i = 0; i < k; i++) {
        snprintf(name, sizeof name, "place %d", i);
        sodnf_csv_intern(names, &n, name);
    }
    for (int t = 0, j = 0; t < c->n; t++)
        (*pop)[t] = c->valid[t] && k > 0 ? as[j++] : -1;
    free(rl), free(as), free(x), free(modes);
    return k < 0 ? -1 : n;
}

void sodnf_csv_free_names(char **names, int n)
{
    for (int i = 0; i < n; i++)
        free(names[i]);
    free(names);
}

int sodnf_centroids_write_row(FILE *f, int64_t demo_index, int64_t utime, const char *label,
                              int valid, double centre, double weighted, int region_length,
                              double peak, int field_size, int place, double novelty, double place_distance,
                              double novelty_score, int novel)
{
    fprintf(f, "%" PRId64 ",%" PRId64 ",", demo_index, utime);
    sodnf_csv_put_string(f, label ? label : "");
    fprintf(f, ",%d,%.6f,%.6f,%d,%.6f,%d,%d,", valid ? 1 : 0, centre, weighted, region_length, peak,
            field_size, place);
    if (isfinite(novelty))
        fprintf(f, "%.6f", novelty);
    fputc(',', f);
    if (isfinite(place_distance))
        fprintf(f, "%.6f", place_distance);
    fputc(',', f);
    if (isfinite(novelty_score))
        fprintf(f, "%.6f", novelty_score);
    if (novel >= 0)
        fprintf(f, ",%d\n", novel ? 1 : 0);
    else
        fputs(",\n", f); /* not said: an older daemon's message */
    return ferror(f) ? -1 : 0;
}

int sodnf_angles_write_row(FILE *f, int64_t utime, int64_t body_id, int left,
                           const double theta[7], unsigned valid_mask, const char *reject)
{
    int ok = reject && !strcmp(reject, "ok");
    fprintf(f, "%" PRId64 ",%" PRId64 ",%s", utime, body_id, left ? "left" : "right");
    for (int k = 0; k < 7; k++) {
        if (ok && (valid_mask >> k & 1))
            fprintf(f, ",%.9g", theta[k]);
        else
            fputc(',', f);
    }
    fprintf(f, ",%u,%s\n", ok ? valid_mask : 0, reject ? reject : "?");
    return ferror(f) ? -1 : 0;
}

int sodnf_vectors_write_header(FILE *f, int dim)
{
    fprintf(f, "label");
    for (int k = 0; k < dim; k++)
        fprintf(f, ",v%d", k);
    fputc('\n', f);
    return ferror(f) ? -1 : 0;
}

int sodnf_vectors_write_row(FILE *f, const char *label, const float *x, int dim)
{
    sodnf_csv_put_string(f, label ? label : "");
    for (int k = 0; k < dim; k++)
        fprintf(f, ",%.9g", x[k]);
    fputc('\n', f);
    return ferror(f) ? -1 : 0;
}

void sodnf_json_put_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(f, "\\%c", *p);
        else if (*p < 0x20 || *p == 0x7f)
            fprintf(f, "\\u%04x", *p);
        else
            fputc(*p, f);
    }
    fputc('"', f);
}

const char *sodnf_text_safe(const char *s, char *buf, size_t cap)
{
    size_t n = 0;
    for (const unsigned char *p = (const unsigned char *)(s ? s : ""); *p && n + 1 < cap; p++)
        buf[n++] = *p < 0x20 || *p == 0x7f ? '?' : (char)*p;
    if (cap)
        buf[n] = 0;
    return buf;
}

/* n_obs rows of n_som values: the shape is checked row by row (a
 * transposed file is refused, not read in the wrong order), every value
 * must be finite and of a plausible size, and nothing may follow. */
int sodnf_weights_read(const char *path, int n_obs, int n_som, float *out, char *err, size_t errlen)
{
    if (sodnf_input_check(path, err, errlen) < 0)
        return -1;
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno));
        return -1;
    }
    float *w = malloc(sizeof(float) * (size_t)n_obs * n_som);
    size_t cap = 64 + (size_t)n_som * 32;
    char *line = malloc(cap);
    int rc = -1, row = 0;
    if (!w || !line) {
        snprintf(err, errlen, "out of memory");
        goto done;
    }
    while (fgets(line, (int)cap, f)) {
        size_t len = strlen(line);
        if (len == cap - 1 && line[len - 1] != '\n') {
            snprintf(err, errlen, "%s:%d: line too long for %d values", path, row + 1, n_som);
            goto done;
        }
        char *p = line, *e;
        while (*p == ' ' || *p == '\t')
            p++;
        if (*p == '\n' || *p == 0)
            continue; /* blank lines are nothing */
        if (row == n_obs) {
            snprintf(err, errlen, "%s:%d: more than %d rows (need %d rows of %d values)", path, row + 1,
                     n_obs, n_obs, n_som);
            goto done;
        }
        int j = 0;
        for (;; j++) {
            while (*p == ' ' || *p == '\t')
                p++;
            if (*p == '\n' || *p == '\r' || *p == 0)
                break;
            errno = 0;
            double v = strtod(p, &e);
            if (e == p) {
                snprintf(err, errlen, "%s:%d: value %d is not a number", path, row + 1, j + 1);
                goto done;
            }
            if (!isfinite(v) || errno == ERANGE || fabs(v) > 1e3) {
                snprintf(err, errlen, "%s:%d: value %d (%.3g) is not a finite weight of plausible size "
                                      "(columns are unit vectors)", path, row + 1, j + 1, v);
                goto done;
            }
            if (j < n_som)
                w[row + (size_t)j * n_obs] = (float)v;
            p = e;
        }
        if (j != n_som) {
            snprintf(err, errlen, "%s:%d: %d values, need %d (n_obs %d rows of n_som %d values: "
                                  "is the file transposed, or from another field?)",
                     path, row + 1, j, n_som, n_obs, n_som);
            goto done;
        }
        row++;
    }
    if (ferror(f)) {
        snprintf(err, errlen, "%s: %s", path, strerror(errno ? errno : EIO));
        goto done;
    }
    if (row != n_obs) {
        snprintf(err, errlen, "%s: %d rows, need %d rows of %d values", path, row, n_obs, n_som);
        goto done;
    }
    memcpy(out, w, sizeof(float) * (size_t)n_obs * n_som);
    rc = 0;
done:
    fclose(f);
    free(w);
    free(line);
    return rc;
}

