/*
 * Reading LCM event logs safely: every event checked before it is used,
 * the reader's position for progress and resumes.
 */
#include "sodnf/lcm/log.h"

#include "sodnf/error.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sodnf/hash.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/outfile.h"

#define SYNC 0xEDA1DA01u
#define HEADER 28 /* sync, eventnum, timestamp, channel length, data length */
/* LCM channels are short; a longer one is damage, not a channel */
#define CHANNEL_MAX 1024
/* nobody's message: our largest is a status with its config, well under */
#define DATA_MAX (256 << 20)

struct sodnf_log_reader {
    FILE *f;
    char path[SODNF_PATH_MAX];
    int64_t size, pos, count, damaged, skipped;
    int64_t fpos;       /* where the FILE is: seek only when elsewhere */
    uint64_t hash;      /* FNV-1a of every event read so far, bytes as stored */
    int skip;
    char *chan;
    unsigned char *data;
    size_t datacap;
};

static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static int64_t be64(const unsigned char *p) { return (int64_t)((uint64_t)be32(p) << 32 | be32(p + 4)); }

sodnf_log_reader_t *sodnf_log_open(const char *path, int skip_damaged, char *err, size_t errlen)
{
    if (sodnf_input_check(path, err, errlen) < 0)
        return NULL;
    sodnf_log_reader_t *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    snprintf(r->path, sizeof r->path, "%s", path);
    r->skip = skip_damaged;
    r->f = fopen(path, "rb");
    struct stat st;
    r->chan = malloc(CHANNEL_MAX + 1);
    if (!r->f || fstat(fileno(r->f), &st) != 0 || !r->chan) {
        int e = errno ? errno : ENOMEM;
        snprintf(err, errlen, "%s: %s", path, strerror(e));
        sodnf_log_close(r);
        errno = e;
        return NULL;
    }
    r->size = (int64_t)st.st_size;
    r->hash = SODNF_FNV_INIT;
    return r;
}

void sodnf_log_close(sodnf_log_reader_t *r)
{
    if (!r)
        return;
    if (r->f)
        fclose(r->f);
    free(r->chan);
    free(r->data);
    free(r);
}

int64_t sodnf_log_count(const sodnf_log_reader_t *r) { return r->count; }
uint64_t sodnf_log_hash(const sodnf_log_reader_t *r) { return r->hash; }

int sodnf_log_prefix_hash(const char *path, int64_t events, uint64_t *hash, char *err, size_t errlen)
{
    sodnf_log_reader_t *r = sodnf_log_open(path, 0, err, errlen);
    if (!r)
        return -1;
    sodnf_log_event_t ev;
    int rc = 0;
    while (r->count < events && (rc = sodnf_log_next(r, &ev, err, errlen)) > 0)
        ;
    if (rc == 0 && r->count < events) {
        snprintf(err, errlen, "%s: %lld events, fewer than %lld", path, (long long)r->count, (long long)events);
        errno = SODNF_EDAMAGED; /* not the recording it names */
        rc = -1;
    }
    *hash = r->hash;
    int e = errno;
    sodnf_log_close(r);
    errno = e;
    return rc < 0 ? -1 : 0;
}
int64_t sodnf_log_damaged(const sodnf_log_reader_t *r) { return r->damaged; }
int64_t sodnf_log_skipped_bytes(const sodnf_log_reader_t *r) { return r->skipped; }
int64_t sodnf_log_position(const sodnf_log_reader_t *r) { return r->pos; }
int64_t sodnf_log_size(const sodnf_log_reader_t *r) { return r->size; }

/* Is there a plausible event header at offset off? Fills the lengths. */
static int header_at(sodnf_log_reader_t *r, int64_t off, unsigned char *h, const char **why)
{
    if (r->size - off < HEADER) {
        *why = "a truncated event header";
        return 0;
    }
    if (r->fpos != off && fseek(r->f, (long)off, SEEK_SET) != 0) {
        r->fpos = -1;
        *why = "unreadable";
        return 0;
    }
    r->fpos = off;
    if (fread(h, 1, HEADER, r->f) != HEADER) {
        r->fpos = -1;
        *why = "unreadable";
        return 0;
    }
    r->fpos += HEADER;
    if (be32(h) != SYNC) {
        *why = "no sync word where an event should start";
        return 0;
    }
    int32_t cl = (int32_t)be32(h + 20), dl = (int32_t)be32(h + 24);
    if (cl < 1 || cl > CHANNEL_MAX || dl < 0 || dl > DATA_MAX) {
        *why = "impossible channel or data length";
        return 0;
    }
    if ((int64_t)HEADER + cl + dl > r->size - off) {
        *why = "an event that runs past the end of the file";
        return 0;
    }
    return 1;
}

int sodnf_log_next(sodnf_log_reader_t *r, sodnf_log_event_t *ev, char *err, size_t errlen)
{
    unsigned char h[HEADER];
again:
    for (;;) {
        if (r->pos >= r->size)
            return 0;
        const char *why = NULL;
        if (header_at(r, r->pos, h, &why))
            break;
        if (!r->skip) {
            snprintf(err, errlen, "%s: damaged at byte %lld, after event %lld of those read: %s",
                     r->path, (long long)r->pos, (long long)r->count, why);
            errno = SODNF_EDAMAGED;
            return -1;
        }
        /* skip to the next offset where a whole plausible event starts */
        int64_t from = r->pos, off = r->pos + 1;
        while (off < r->size) {
            const char *w2;
            if (header_at(r, off, h, &w2))
                break;
            off++;
        }
        r->damaged++;
        r->skipped += off - from;
        r->pos = off;
    }
    int32_t cl = (int32_t)be32(h + 20), dl = (int32_t)be32(h + 24);
    if ((size_t)dl > r->datacap) {
        size_t cap = (size_t)dl + 1024;
        unsigned char *d = realloc(r->data, cap);
        if (!d) {
            snprintf(err, errlen, "%s: out of memory for an event of %d bytes", r->path, dl);
            errno = ENOMEM;
            return -1;
        }
        r->data = d;
        r->datacap = cap;
    }
    if (fread(r->chan, 1, (size_t)cl, r->f) != (size_t)cl ||
        (dl && fread(r->data, 1, (size_t)dl, r->f) != (size_t)dl)) {
        int e = errno ? errno : EIO;
        snprintf(err, errlen, "%s: read error at byte %lld: %s", r->path, (long long)r->pos, strerror(e));
        errno = e;
        return -1;
    }
    r->fpos += cl + dl;
    /* a channel name with a NUL inside would read as its first part
     * ("SKELETON\0x" as SKELETON): such an event is damage, not a message */
    if (memchr(r->chan, 0, (size_t)cl)) {
        if (!r->skip) {
            snprintf(err, errlen, "%s: damaged at byte %lld, after event %lld of those read: a channel name with a "
                                  "NUL byte", r->path, (long long)r->pos, (long long)r->count);
            errno = SODNF_EDAMAGED;
            return -1;
        }
        r->damaged++;
        r->skipped += HEADER + cl + dl;
        r->pos += HEADER + cl + dl;
        goto again;
    }
    r->hash = sodnf_fnv1a(r->hash, h, HEADER);
    r->hash = sodnf_fnv1a(r->hash, r->chan, (size_t)cl);
    r->hash = sodnf_fnv1a(r->hash, r->data, (size_t)dl);
    r->chan[cl] = 0;
    ev->eventnum = be64(h + 4);
    ev->utime = be64(h + 12);
    ev->channel = r->chan;
    ev->data = r->data;
    ev->datalen = dl;
    ev->offset = r->pos;
    r->pos += HEADER + cl + dl;
    r->count++;
    return 1;
}

int sodnf_log_check(const char *path, int64_t *events, char *err, size_t errlen)
{
    sodnf_log_reader_t *r = sodnf_log_open(path, 0, err, errlen);
    if (!r)
        return -1;
    unsigned char h[HEADER];
    int64_t n = 0;
    int rc = 0;
    while (r->pos < r->size) {
        const char *why = NULL;
        if (!header_at(r, r->pos, h, &why)) {
            snprintf(err, errlen, "%s: damaged at byte %lld, after event %lld: %s", r->path,
                     (long long)r->pos, (long long)n, why);
            rc = -1;
            errno = SODNF_EDAMAGED;
            break;
        }
        /* headers and channel names only: the payloads are skipped */
        int32_t cl = (int32_t)be32(h + 20);
        if (fread(r->chan, 1, (size_t)cl, r->f) != (size_t)cl || memchr(r->chan, 0, (size_t)cl)) {
            r->fpos = -1;
            snprintf(err, errlen, "%s: damaged at byte %lld, after event %lld: %s", r->path, (long long)r->pos,
                     (long long)n, ferror(r->f) ? "unreadable" : "a channel name with a NUL byte");
            rc = -1;
            errno = SODNF_EDAMAGED;
            break;
        }
        r->fpos += cl;
        r->pos += HEADER + cl + (int32_t)be32(h + 24);
        n++;
    }
    if (events)
        *events = n;
    int e = errno;
    sodnf_log_close(r);
    errno = e;
    return rc;
}

/* ---- writing ---- */

int sodnf_log_writer_begin(sodnf_log_writer_t *w, const char *path, const char *const *inputs, int n, char *err,
                           size_t errlen)
{
    memset(w, 0, sizeof *w);
    if (sodnf_outfile_begin(&w->of, path, inputs, n, err, errlen) < 0) {
        w->refused = 1;
        return -1;
    }
    if (!(w->log = lcm_eventlog_create(w->of.tmp, "w"))) {
        int e = errno ? errno : EIO;
        snprintf(err, errlen, "%s: %s", path, strerror(e));
        sodnf_outfile_abort(&w->of);
        errno = e;
        return -1;
    }
    return 0;
}

int sodnf_log_writer_close(sodnf_log_writer_t *w)
{
    lcm_eventlog_t *log = w->log;
    w->log = NULL;
    w->closed = 1;
    return log ? sodnf_msg_log_finish(log) : 0;
}

int sodnf_log_writer_commit(sodnf_log_writer_t *w, char *err, size_t errlen)
{
    if (!w->log && !w->closed) {
        snprintf(err, errlen, "%s: no log to commit", w->of.path);
        return -1;
    }
    errno = 0;
    if (sodnf_log_writer_close(w) < 0) {
        snprintf(err, errlen, "writing %s failed: %s (nothing written there)", w->of.path,
                 strerror(errno ? errno : EIO));
        sodnf_outfile_abort(&w->of);
        return -1;
    }
    return sodnf_outfile_commit(&w->of, err, errlen);
}

void sodnf_log_writer_abort(sodnf_log_writer_t *w)
{
    if (w->log)
        lcm_eventlog_destroy(w->log);
    w->log = NULL;
    sodnf_outfile_abort(&w->of);
}
