/*
 * Resuming a replay: the output an interrupted run left (OUT, or a killed
 * run's temporary file), whether it holds the very centroids the
 * checkpoint was saved after, and the merge that gives the resumed run's
 * OUT every centroid exactly once.
 */
#include "sodnf/lcm/node.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "sodnf/hash.h"
#include "sodnf/lcm/log.h"
#include "sodnf/lcm/msg.h"
#include "sodnf/outfile.h"
#include "sodnf_centroid_t.h"
#include "sodnf_field_t.h"
#include "sodnf_prediction_t.h"

/* The output an interrupted run left: OUT itself (a stop by signal
 * commits it), or the temporary file of a run that was killed (its
 * process is gone), the newest one. 0 with its path, or -1. */
int sodnf_node_earlier_output(const char *out, char *path, size_t cap)
{
    struct stat st;
    if (stat(out, &st) == 0) {
        snprintf(path, cap, "%s", out);
        return 0;
    }
    char dirp[SODNF_PATH_MAX];
    const char *slash = strrchr(out, '/'), *base = slash ? slash + 1 : out;
    snprintf(dirp, sizeof dirp, "%.*s", slash ? (int)(slash - out) : 1, slash ? out : ".");
    DIR *dp = opendir(dirp);
    if (!dp)
        return -1;
    struct dirent *e;
    time_t best = 0;
    int found = -1;
    while ((e = readdir(dp))) {
        if (!sodnf_outfile_leftover(e->d_name, base))
            continue;
        char p[SODNF_PATH_MAX + 300];
        snprintf(p, sizeof p, "%s/%s", dirp, e->d_name);
        if (stat(p, &st) == 0 && S_ISREG(st.st_mode) && st.st_mtime >= best) {
            best = st.st_mtime;
            snprintf(path, cap, "%s", p);
            found = 0;
        }
    }
    closedir(dp);
    return found;
}

/* Does the earlier output hold, first, the very centroids the checkpoint
 * was saved after (their count and digest)? A checkpoint of an older
 * release recorded no digest: then the count of centroids before it must
 * be there. 1 yes, 0 no. */
int sodnf_node_earlier_matches(const char *path, const sodnf_node_source_t *src, int64_t learnt,
                           const sodnf_node_opts_t *o)
{
    char err[SODNF_PATH_MAX + 256];
    sodnf_log_reader_t *r = sodnf_log_open(path, 0, err, sizeof err);
    if (!r)
        return 0;
    int64_t want = src->out_count >= 0 ? src->out_count : learnt, n = 0, below = 0;
    uint64_t h = SODNF_FNV_INIT;
    sodnf_log_event_t ev;
    while (n < want && sodnf_log_next(r, &ev, err, sizeof err) > 0)
        if (!strcmp(ev.channel, o->centroid_channel)) {
            h = sodnf_node_outputs_digest(h, ev.data, ev.datalen);
            n++;
            sodnf_centroid_t m;
            if (sodnf_msg_decode_centroid_any(ev.data, ev.datalen, &m, NULL) == SODNF_MSG_OK) {
                below += m.demo_index < learnt;
                sodnf_centroid_t_decode_cleanup(&m);
            }
        }
    sodnf_log_close(r);
    if (n < want)
        return 0;
    return src->out_count >= 0 ? h == src->out_hash : below == learnt;
}

/* A resumed replay writes its outputs anew from the checkpoint on; the
 * centroids (and field snapshots and partial reads) of the presentations before it come
 * from the OUT of the run it resumes, so that OUT holds every centroid
 * exactly once. Both logs are in time order: merged by timestamp. */
int sodnf_node_merge_earlier(const char *old_out, const char *new_log, const char *out, const char *in,
                         int64_t learnt, const sodnf_node_opts_t *o, char *err, size_t errlen)
{
    sodnf_log_reader_t *a = sodnf_log_open(old_out, 0, err, errlen);
    sodnf_log_reader_t *b = a ? sodnf_log_open(new_log, 0, err, errlen) : NULL;
    sodnf_log_writer_t mw;
    const char *ins[] = {in};
    int rc = -1;
    if (!b || sodnf_log_writer_begin(&mw, out, ins, 1, err, errlen) < 0)
        goto done;
    lcm_eventlog_t *w = mw.log;
    sodnf_log_event_t ea, eb;
    int ra = 0, rb = sodnf_log_next(b, &eb, err, errlen), bad = 0;
    /* the next earlier output of the old log that is kept */
    for (;;) {
        while ((ra = sodnf_log_next(a, &ea, err, errlen)) > 0) {
            int64_t idx = -1;
            if (!strcmp(ea.channel, o->centroid_channel)) {
                sodnf_centroid_t m;
                if (sodnf_msg_decode_centroid_any(ea.data, ea.datalen, &m, NULL) == SODNF_MSG_OK) {
                    idx = m.demo_index;
                    sodnf_centroid_t_decode_cleanup(&m);
                }
            } else if (!strcmp(ea.channel, o->field_channel)) {
                sodnf_field_t m;
                if (sodnf_msg_decode_field(ea.data, ea.datalen, &m) == SODNF_MSG_OK) {
                    idx = m.demo_index;
                    sodnf_field_t_decode_cleanup(&m);
                }
            } else if (!strcmp(ea.channel, o->prediction_channel)) {
                /* the partial reads of those presentations too */
                sodnf_prediction_t m;
                if (sodnf_prediction_t_decode(ea.data, 0, ea.datalen, &m) >= 0) {
                    idx = m.demo_index;
                    sodnf_prediction_t_decode_cleanup(&m);
                }
            }
            if (idx >= 0 && idx < learnt)
                break;
        }
        if (ra < 0)
            ra = 0; /* an interrupted run's log ends in a cut event: its intact part counts */
        if (rb < 0) {
            bad = 1;
            break;
        }
        if (ra == 0 && rb == 0)
            break;
        int take_a = ra > 0 && (rb == 0 || ea.utime <= eb.utime);
        while (!take_a && rb > 0) {
            bad |= sodnf_msg_log_write(w, eb.channel, eb.utime, eb.data, eb.datalen) < 0;
            rb = sodnf_log_next(b, &eb, err, errlen);
            take_a = ra > 0 && (rb == 0 || ea.utime <= eb.utime);
        }
        if (rb < 0) {
            bad = 1;
            break;
        }
        if (ra > 0)
            bad |= sodnf_msg_log_write(w, ea.channel, ea.utime, ea.data, ea.datalen) < 0;
    }
    bad |= sodnf_log_writer_close(&mw) < 0;
    if (bad) {
        if (!err[0])
            snprintf(err, errlen, "%s: writing the merged outputs failed", out);
        sodnf_log_writer_abort(&mw);
        goto done;
    }
    rc = sodnf_log_writer_commit(&mw, err, errlen);
done:
    sodnf_log_close(a);
    sodnf_log_close(b);
    return rc;
}

