#ifndef SODNF_LCM_LOG_H
#define SODNF_LCM_LOG_H
/*
 * Reading LCM event logs so that a damaged log is an error, not its end.
 *
 * LCM's own reader returns NULL both at the end of a log and at the first
 * damaged byte, so a log cut or corrupted in the middle reads as a short
 * one. This reader checks every event of the standard format (sync word
 * 0xEDA1DA01, event number, timestamp, channel and data lengths, big
 * endian) against the file's size and tells the end from damage, with the
 * byte offset and the event number. Buffers grow to the largest event
 * once; nothing is allocated per event after that.
 */
#include <stddef.h>
#include <stdint.h>

#include <lcm/eventlog.h>

#include "sodnf/outfile.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    int64_t eventnum;
    int64_t utime;       /* the event's timestamp, microseconds */
    const char *channel; /* NUL-terminated; valid until the next call */
    const void *data;
    int datalen;
    int64_t offset;      /* byte offset of the event in the file */
} sodnf_log_event_t;

typedef struct sodnf_log_reader sodnf_log_reader_t;

/* Opens a regular file (a directory, FIFO or device is refused). With
 * skip_damaged, damaged stretches are skipped up to the next good event
 * and counted instead of ending the read. NULL with the reason in err;
 * errno says the kind (sodnf/error.h). */
sodnf_log_reader_t *sodnf_log_open(const char *path, int skip_damaged, char *err, size_t errlen);
void sodnf_log_close(sodnf_log_reader_t *r);

/* 1: the next event is in *ev; 0: the log ended cleanly; -1: the log is
 * damaged here (err: "PATH: damaged at byte N, after event K: why") and
 * reading should stop. With skip_damaged it returns -1 only for a read
 * error of the file itself. */
int sodnf_log_next(sodnf_log_reader_t *r, sodnf_log_event_t *ev, char *err, size_t errlen);

/* Check a whole log's structure without reading its payloads (fast: the
 * headers only). 0 with the number of events, or -1 with where it is
 * damaged in err; errno says the kind (sodnf/error.h: SODNF_EDAMAGED for
 * damage, the system's errno when the file could not be read). */
int sodnf_log_check(const char *path, int64_t *events, char *err, size_t errlen);

int64_t sodnf_log_count(const sodnf_log_reader_t *r);   /* events read so far */
/* FNV-1a over the bytes of every event read so far: with the count, the
 * identity of what a replay has consumed (checkpoints record it). */
uint64_t sodnf_log_hash(const sodnf_log_reader_t *r);
/* The same for the first `events` events of the log at path. 0, or -1 if
 * the log has fewer or is damaged before them. */
int sodnf_log_prefix_hash(const char *path, int64_t events, uint64_t *hash, char *err, size_t errlen);
int64_t sodnf_log_damaged(const sodnf_log_reader_t *r); /* stretches skipped */
int64_t sodnf_log_skipped_bytes(const sodnf_log_reader_t *r);
int64_t sodnf_log_position(const sodnf_log_reader_t *r); /* bytes consumed */
int64_t sodnf_log_size(const sodnf_log_reader_t *r);

/* Writing an event log whole or not at all, the one way every program
 * writes one: begun beside its path under sodnf/outfile.h's rules (never
 * over one of the n inputs, never through another user's link), filled
 * with sodnf_msg_log_write on w->log, then committed (flushed, synced,
 * renamed into place) or aborted (nothing left at the path). */
typedef struct {
    sodnf_outfile_t of;
    lcm_eventlog_t *log; /* open until _commit or _abort */
    int refused;         /* after a failed _begin: 1 if the path itself was refused */
    int closed;          /* _close was called: the log is complete at of.tmp */
} sodnf_log_writer_t;
/* 0, or -1 with the reason in err ("PATH: why") and nothing left behind. */
int sodnf_log_writer_begin(sodnf_log_writer_t *w, const char *path, const char *const *inputs, int n, char *err,
                           size_t errlen);
/* Flush, sync and close the log, keeping it at w->of.tmp (to read it back
 * before _commit or _abort): 0, or -1 (errno) if any write failed. */
int sodnf_log_writer_close(sodnf_log_writer_t *w);
/* Close (if still open), then rename into place: 0, or -1 with err
 * ("writing PATH failed: why (nothing written there)", or the rename's
 * refusal) and nothing left behind. */
int sodnf_log_writer_commit(sodnf_log_writer_t *w, char *err, size_t errlen);
/* Give up: the log closed, the temporary file removed (safe to call twice,
 * or after _commit). */
void sodnf_log_writer_abort(sodnf_log_writer_t *w);

#ifdef __cplusplus
}
#endif

#endif
