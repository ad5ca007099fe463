/*
 * The import interface (include/sodnf/offline/import.h): the table of
 * formats, the importer's life, and the helpers every reader shares
 * (refusals and notes, growing the demonstrations, joints as the file
 * gives them, whole files, directory listing). Each format's reader is in
 * its own import_<format>.c; what every reader's frames must mean is in
 * import_check.c.
 */
#include "import_internal.h"

void REFUSE(set_t *s, const char *fmt, ...)
{
    if (!s->err || !s->errlen || s->err[0])
        return; /* the first refusal is the cause */
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s->err, s->errlen, fmt, ap);
    va_end(ap);
}

void NOTE(set_t *s, const char *fmt, ...)
{
    if (!s->note)
        return;
    char line[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    s->note(s->user, line);
}

/* realloc that counts its failure: the reader refuses the file then */
void *grow(set_t *s, void *p, size_t n, size_t size)
{
    void *q = n && size <= SIZE_MAX / n ? realloc(p, n * size) : NULL;
    if (!q && n) {
        s->oom = 1;
        REFUSE(s, "out of memory");
    }
    return q;
}

demo_t *add_demo(set_t *s)
{
    if (s->n == s->cap) {
        int nc = s->cap ? 2 * s->cap : 64;
        demo_t *nd = grow(s, s->d, (size_t)nc, sizeof(demo_t));
        if (!nd)
            return NULL;
        s->d = nd;
        s->cap = nc;
    }
    demo_t *d = &s->d[s->n++];
    memset(d, 0, sizeof *d);
    d->marker_body = -1; /* the first frame's body */
    return d;
}

int sodnf_import_list_check(const char *list, int names, char *err, size_t errlen)
{
    const char *t = list;
    while (*t) {
        const char *e = strchr(t, ',');
        size_t n = e ? (size_t)(e - t) : strlen(t);
        char item[128];
        if (n == 0 || n >= sizeof item) {
            snprintf(err, errlen, "'%s': %s", list, n ? "an item over 127 characters" : "an empty item");
            return -1;
        }
        memcpy(item, t, n);
        item[n] = 0;
        char *d = strchr(item, '-');
        long a, b;
        char *end;
        if (d && d != item) { /* a range */
            *d = 0;
            a = strtol(item, &end, 10);
            int ok = *item && !*end;
            b = strtol(d + 1, &end, 10);
            ok = ok && d[1] && !*end && a >= 0 && b >= a && b <= 1000000;
            if (!ok) {
                *d = '-';
                snprintf(err, errlen, "'%s': FIRST-LAST with 0 <= FIRST <= LAST", item);
                return -1;
            }
        } else if (item[0] >= '0' && item[0] <= '9') {
            a = strtol(item, &end, 10);
            if (*end || a > 1000000) {
                snprintf(err, errlen, "'%s': not a number", item);
                return -1;
            }
        } else if (!names) {
            snprintf(err, errlen, "'%s': a number or FIRST-LAST", item);
            return -1;
        }
        t += n;
        if (*t == ',' && !*++t) {
            snprintf(err, errlen, "'%s': an empty item at the end", list);
            return -1;
        }
    }
    return 0;
}

int in_list(const char *list, int v, const char *name)
{
    if (!list[0])
        return 1;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", list);
    for (char *t = strtok(buf, ","); t; t = strtok(NULL, ",")) {
        if (name && strcmp(t, name) == 0)
            return 1;
        int a, b;
        if (sscanf(t, "%d-%d", &a, &b) == 2 && v >= a && v <= b)
            return 1;
        if (sscanf(t, "%d", &a) == 1 && !strchr(t, '-') && a == v)
            return 1;
    }
    return 0;
}

/* A joint's position from the file: zero or NaN -> not tracked. */
void put_joint(sodnf_joints_frame_t *f, int j, double x, double y, double z, int8_t state, set_t *s)
{
    if (!isfinite(x) || !isfinite(y) || !isfinite(z)) {
        s->c.nan_joints++;
        state = SODNF_JOINT_NOT_TRACKED;
        x = y = z = 0;
    }
    f->position[j][0] = (float)x;
    f->position[j][1] = (float)y;
    f->position[j][2] = (float)z;
    f->state[j] = state;
}

int all_zero(const sodnf_joints_frame_t *f)
{
    for (int j = 0; j < f->num_joints; j++)
        if (f->position[j][0] != 0 || f->position[j][1] != 0 || f->position[j][2] != 0)
            return 0;
    return 1;
}

void mark_zero(sodnf_joints_frame_t *f, set_t *s)
{
    if (!all_zero(f))
        return;
    s->c.zero_frames++;
    for (int j = 0; j < f->num_joints; j++)
        f->state[j] = SODNF_JOINT_NOT_TRACKED;
}

static int cmp_str(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* The files of dir ending in suffix, sorted. */
int list_dir(const char *dir, const char *suffix, char ***out)
{
    DIR *dp = opendir(dir);
    if (!dp)
        return -1;
    struct dirent *e;
    int n = 0, cap = 0;
    *out = NULL;
    while ((e = readdir(dp))) {
        size_t l = strlen(e->d_name), sl = strlen(suffix);
        if (l < sl || strcmp(e->d_name + l - sl, suffix) != 0)
            continue;
        if (n == cap) {
            cap = cap ? 2 * cap : 64;
            char **no = n < INT32_MAX / 2 ? realloc(*out, sizeof(char *) * (size_t)cap) : NULL;
            if (!no)
                goto oom;
            *out = no;
        }
        char *p = malloc(strlen(dir) + l + 2);
        if (!p)
            goto oom;
        sprintf(p, "%s/%s", dir, e->d_name);
        (*out)[n++] = p;
    }
    closedir(dp);
    if (n)
        qsort(*out, (size_t)n, sizeof(char *), cmp_str);
    return n;
oom:
    closedir(dp);
    for (int i = 0; i < n; i++)
        free((*out)[i]);
    free(*out);
    *out = NULL;
    errno = ENOMEM;
    return -1;
}

/* ---- whole files (BVH, JSON) ---- */

#define MAX_FILE_BYTES (2LL << 30)

char *read_whole(set_t *s, const char *path, size_t *len)
{
    char err[SODNF_PATH_MAX + 128];
    if (sodnf_input_check(path, err, sizeof err) < 0) {
        REFUSE(s, "%s", err);
        return NULL;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        REFUSE(s, "%s: %s", path, strerror(errno));
        return NULL;
    }
    size_t cap = 1 << 16, n = 0;
    char *b = malloc(cap);
    while (b) {
        if (n + 1 >= cap) {
            if ((long long)cap >= MAX_FILE_BYTES) {
                REFUSE(s, "%s: larger than %lld bytes", path, MAX_FILE_BYTES);
                free(b);
                b = NULL;
                break;
            }
            char *nb = realloc(b, cap * 2);
            if (!nb) {
                free(b);
                b = NULL;
                REFUSE(s, "%s: out of memory", path);
                break;
            }
            b = nb;
            cap *= 2;
        }
        size_t got = fread(b + n, 1, cap - 1 - n, f);
        n += got;
        if (got == 0) {
            if (ferror(f)) {
                REFUSE(s, "%s: %s", path, strerror(errno));
                free(b);
                b = NULL;
            }
            break;
        }
    }
    fclose(f);
    if (b) {
        b[n] = 0;
        *len = n;
    }
    return b;
}

/* the demonstration's label: --tag, else the file's name without its
 * directory and extension */
void file_label(const opts_t *o, const char *path, demo_t *d)
{
    if (o->tag) {
        snprintf(d->label, sizeof d->label, "%s", o->tag);
        return;
    }
    const char *b = strrchr(path, '/');
    snprintf(d->label, sizeof d->label, "%s", b ? b + 1 : path);
    char *dot = strrchr(d->label, '.');
    if (dot && dot != d->label)
        *dot = 0;
}

/* frames (utime in the file's clock) -> one demonstration starting at 0 */
int add_file_demo(const char *path, const opts_t *o, set_t *s, sodnf_joints_frame_t *fr, int n,
                         int64_t marker_body)
{
    demo_t *d = add_demo(s);
    if (!d)
        return -1;
    file_label(o, path, d);
    snprintf(d->source, sizeof d->source, "%.120s", path);
    d->f = fr;
    d->nf = n;
    d->marker_body = marker_body;
    int64_t t0 = n ? fr[0].utime : 0;
    for (int i = 0; i < n; i++)
        fr[i].utime -= t0;
    return 0;
}

/* ---- the interface ---- */

/* The formats: a format is its reader's file and a row here. suffix: a
 * directory's files of the format; KARD's directories also hold the same
 * recordings in screen coordinates (_screen.txt): only _realworld. */
/* selects: what the format's files name, so --actions and --subjects can
 * choose among them (SELECT_*); a format without one refuses the option
 * rather than import everything */
enum { SELECT_ACTIONS = 1, SELECT_SUBJECTS = 2 };
static const struct {
    const char *name, *suffix;
    int (*read)(const char *path, set_t *s);
    int selects;
} formats[SODNF_IMPORT_FORMATS] = {
    [SODNF_IMPORT_MSR] = {"msr", "_skeleton3D.txt", sodnf_imp_read_msr, SELECT_ACTIONS | SELECT_SUBJECTS},
    [SODNF_IMPORT_UTKINECT] = {"utkinect", ".txt", sodnf_imp_read_utkinect, SELECT_ACTIONS | SELECT_SUBJECTS},
    [SODNF_IMPORT_CSV] = {"csv", ".csv", sodnf_imp_read_csv, 0},
    [SODNF_IMPORT_BVH] = {"bvh", ".bvh", sodnf_imp_read_bvh, 0},
    [SODNF_IMPORT_AZURE] = {"azure", ".json", sodnf_imp_read_azure, 0},
    [SODNF_IMPORT_MEDIAPIPE] = {"mediapipe", ".json", sodnf_imp_read_mediapipe, 0},
    [SODNF_IMPORT_KARD] = {"kard", "_realworld.txt", sodnf_imp_read_kard, SELECT_ACTIONS | SELECT_SUBJECTS},
};

void sodnf_import_opts_default(sodnf_import_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->fps = -1;
    o->markers = 1;
    o->min_visibility = 0.5;
    o->arm = SODNF_ARM_RIGHT;
}

const char *sodnf_import_format_name(int format)
{
    return format >= 0 && format < SODNF_IMPORT_FORMATS ? formats[format].name : NULL;
}

int sodnf_import_format_by_name(const char *name)
{
    for (int k = 0; name && k < SODNF_IMPORT_FORMATS; k++)
        if (!strcmp(name, formats[k].name))
            return k;
    return -1;
}

const char *sodnf_import_format_suffix(int format)
{
    return format >= 0 && format < SODNF_IMPORT_FORMATS ? formats[format].suffix : NULL;
}

static int fail(char *err, size_t errlen, const char *msg)
{
    if (err && errlen)
        snprintf(err, errlen, "%s", msg);
    return -1;
}

sodnf_import_t *sodnf_import_create(int format, const sodnf_import_opts_t *o, sodnf_import_note_fn note,
                                    void *user_data, char *err, size_t errlen)
{
    if (format < 0 || format >= SODNF_IMPORT_FORMATS) {
        fail(err, errlen, "no such import format");
        return NULL;
    }
    if ((o->actions[0] && !(formats[format].selects & SELECT_ACTIONS)) ||
        (o->subjects[0] && !(formats[format].selects & SELECT_SUBJECTS))) {
        snprintf(err, errlen,
                 "--%s: the %s format's files name no %s to choose by (msr, utkinect and kard do): give the files "
                 "wanted instead",
                 o->actions[0] && !(formats[format].selects & SELECT_ACTIONS) ? "actions" : "subjects",
                 formats[format].name,
                 o->actions[0] && !(formats[format].selects & SELECT_ACTIONS) ? "actions" : "subjects");
        errno = SODNF_ECONFIG;
        return NULL;
    }
    char lerr[200];
    if (sodnf_import_list_check(o->actions, format == SODNF_IMPORT_UTKINECT, lerr, sizeof lerr) < 0 ||
        sodnf_import_list_check(o->subjects, 0, lerr, sizeof lerr) < 0) {
        snprintf(err, errlen, "--%s: %s",
                 sodnf_import_list_check(o->actions, format == SODNF_IMPORT_UTKINECT, lerr, sizeof lerr) < 0
                     ? "actions" : "subjects", lerr);
        errno = SODNF_ECONFIG;
        return NULL;
    }
    set_t *s = calloc(1, sizeof *s);
    if (!s) {
        fail(err, errlen, "out of memory");
        return NULL;
    }
    s->format = format;
    s->o = *o;
    s->note = note;
    s->user = user_data;
    if (s->o.fps <= 0)
        s->o.fps = format == SODNF_IMPORT_MSR ? 15 : 30;
    if (s->o.units == SODNF_UNIT_SCALE && !(s->o.unit_scale > 0 && s->o.unit_scale <= 10)) {
        fail(err, errlen, "units: metres per unit must be in (0, 10]");
        free(s);
        errno = SODNF_ECONFIG;
        return NULL;
    }
    if (format == SODNF_IMPORT_UTKINECT && (s->o.markers || s->o.want_truth)) {
        s->nseg = s->o.labels[0] ? read_labels(s->o.labels, &s->segs) : -1;
        if (s->nseg <= 0) {
            if (err && errlen)
                snprintf(err, errlen, "%s: %s (give the label file, or no markers)",
                         s->o.labels[0] ? s->o.labels : "the UTKinect label file",
                         s->nseg < 0 && s->o.labels[0] ? strerror(errno) : "no label segments");
            free(s->segs);
            free(s);
            return NULL;
        }
    }
    return s;
}

void sodnf_import_destroy(sodnf_import_t *s)
{
    if (!s)
        return;
    for (int i = 0; i < s->n; i++)
        free(s->d[i].f);
    free(s->d);
    free(s->segs);
    free(s);
}

int sodnf_import_file(sodnf_import_t *s, const char *path, char *err, size_t errlen)
{
    char own[16];
    if (!err || !errlen) {
        err = own;
        errlen = sizeof own;
    }
    err[0] = 0;
    s->err = err;
    s->errlen = errlen;
    char why[SODNF_PATH_MAX + 128];
    if (sodnf_input_check(path, why, sizeof why) < 0) { /* missing, a directory, a FIFO: before its name */
        REFUSE(s, "%s", why);
        return -1;
    }
    int first = s->n, files = s->c.files, r;
    sodnf_import_counts_t before = s->c;
    r = formats[s->format].read(path, s);
    if (r < 0) {
        /* nothing of a refused file is kept, not even its counts */
        while (s->n > first)
            free(s->d[--s->n].f);
        s->c = before;
        s->c.files = files;
        if (!err[0])
            REFUSE(s, "%s: refused", path);
    }
    s->err = NULL;
    s->errlen = 0;
    return r < 0 ? -1 : 0;
}

int sodnf_import_list(int format, const char *dir, char ***out)
{
    const char *suffix = sodnf_import_format_suffix(format);
    if (!suffix)
        return -1;
    int n = list_dir(dir, suffix, out);
    if (n > 0 && format == SODNF_IMPORT_UTKINECT) {
        int m = 0; /* the label file sits among the joints files */
        for (int i = 0; i < n; i++) {
            if (strstr((*out)[i], "actionLabel"))
                free((*out)[i]);
            else
                (*out)[m++] = (*out)[i];
        }
        n = m;
    }
    return n;
}

int sodnf_import_num_demos(const sodnf_import_t *s) { return s->n; }

const sodnf_import_demo_t *sodnf_import_demo(const sodnf_import_t *s, int i)
{
    return i >= 0 && i < s->n ? &s->d[i] : NULL;
}

void sodnf_import_counts(const sodnf_import_t *s, sodnf_import_counts_t *c) { *c = s->c; }
