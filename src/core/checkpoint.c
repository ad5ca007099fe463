/*
 * Versioned, checksummed checkpoints of the learning state, encoded into
 * the caller's memory and committed by an atomic rename.
 */
#include "sodnf/checkpoint.h"

#include "sodnf/error.h"
#include "sodnf/hash.h"
#include "sodnf/outfile.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char MAGIC[8] = {'S', 'O', 'D', 'N', 'F', 'C', 'K', 0};
/* 4: the novelty reference after the Gram part; 3 (none: it loads
 * empty, a young field again for novelty_min_reads presentations), 2 (no
 * use part: use_anneal off, which the params hash makes sure of) and 1 (no
 * places) still load */
#define VERSION 4u

#define fnv sodnf_fnv1a
#define FNV0 SODNF_FNV_INIT

uint64_t sodnf_checkpoint_params_hash(const sodnf_pipeline_t *pl)
{
    sodnf_pipeline_params_t p = *sodnf_pipeline_params(pl);
    sodnf_config_group_t g[SODNF_PIPELINE_GROUPS];
    sodnf_pipeline_config_groups(&p, g);
    /* groups 3 and 4: vector and engine; printed values, not struct bytes.
     * The keys that choose how a step is computed (the same model either
     * way) are left out, so a checkpoint moves between engines. */
    char buf[8192];
    size_t n = sodnf_config_snprint(buf, sizeof buf, &g[3], 2);
    if (n >= sizeof buf)
        n = sizeof buf - 1;
    uint64_t h = FNV0;
    /* the arm read is part of what was learnt; right, the only arm there
     * was when checkpoints began, adds nothing, so theirs still resume */
    if (p.arm.side != SODNF_ARM_RIGHT) {
        char side[32];
        int sn = snprintf(side, sizeof side, "side = %s\n", sodnf_arm_side_name(p.arm.side));
        h = fnv(h, side, (size_t)sn);
    }
    for (const char *line = buf; line < buf + n;) {
        const char *nl = memchr(line, '\n', (size_t)(buf + n - line));
        size_t len = nl ? (size_t)(nl - line) + 1 : (size_t)(buf + n - line);
        /* with path_share 0 the vectors are what they were before the
         * path keys existed: their lines are left out, so checkpoints made
         * then resume under --path_share 0 */
        int timeonly = p.vec.path_share == 0 &&
                       (!strncmp(line, "path_share = ", 13) || !strncmp(line, "path_floor = ", 13));
        /* use_anneal off is the model as it was before the key: states
         * saved then resume */
        int useoff = (p.eng.use_anneal == 0 && !strncmp(line, "use_anneal = ", 13)) ||
                     (p.eng.recruit == 0 && !strncmp(line, "recruit = ", 10));
        /* the two-arm keys change nothing of one arm's vectors (nor
         * arm_activity 0 of both arms'): one arm's checkpoints saved
         * before them resume */
        int onearm = (p.arm.side != SODNF_ARM_BOTH && !strncmp(line, "arm_scale = ", 12)) ||
                     ((p.arm.side != SODNF_ARM_BOTH || p.vec.arm_activity == 0) &&
                      !strncmp(line, "arm_activity = ", 15));
        if (strncmp(line, "engine = ", 9) != 0 && strncmp(line, "gram_refresh = ", 15) != 0 && !timeonly &&
            !useoff && !onearm)
            h = fnv(h, line, len);
        line += len;
    }
    return h;
}

/* The encoder: into the caller's buffer, refusing rather than growing. */
typedef struct {
    unsigned char *p;
    size_t n, cap;
    int bad;
} enc_t;

static void put(enc_t *w, const void *data, size_t n)
{
    if (w->bad || n > w->cap - w->n) {
        w->bad = 1;
        return;
    }
    memcpy(w->p + w->n, data, n);
    w->n += n;
}

static void put_u32(enc_t *w, uint32_t v) { put(w, &v, sizeof v); }
static void put_u64(enc_t *w, uint64_t v) { put(w, &v, sizeof v); }
static void put_i64(enc_t *w, int64_t v) { put(w, &v, sizeof v); }

/* the vector state goes through an aligned scratch at the buffer's end */
static size_t scratch_bytes(const sodnf_pipeline_t *pl)
{
    return sizeof(double) * (sodnf_vector_state_len(sodnf_pipeline_vector((sodnf_pipeline_t *)pl)) + 1);
}

size_t sodnf_checkpoint_size_max(const sodnf_pipeline_t *cpl, int nx)
{
    sodnf_pipeline_t *pl = (sodnf_pipeline_t *)cpl;
    sodnf_t *eng = sodnf_pipeline_engine(pl);
    if (!eng)
        return 0;
    sodnf_sol_t *sol = sodnf_sol(eng);
    size_t nv = sodnf_vector_state_len(sodnf_pipeline_vector(pl));
    return 8 + 3 * 4 + 8 + 2 * 8 + 4 * 8 + 4 + 8 + 4 + sizeof(double) * nv + 4 + 8 * SODNF_PIPE_COUNT + 4 +
           8 * (size_t)(nx > 0 ? nx : 0) + sizeof(float) * (size_t)sodnf_sol_n_obs(sol) * (size_t)sodnf_sol_n_som(sol) +
           8 + sodnf_places_state_size_max(sodnf_pipeline_places(pl)) + 8 + sizeof(double) * (size_t)sodnf_sol_n_som(sol) +
           8 + sodnf_sol_gram_state_size_max(sol) + 8 + sodnf_novelty_state_size_max(sodnf_pipeline_novelty(pl)) +
           scratch_bytes(pl) + 8;
}

int sodnf_checkpoint_encode(const sodnf_pipeline_t *cpl, const uint64_t *extra, int nx, unsigned char *buf,
                            size_t cap, size_t *len, char *err, size_t errlen)
{
    sodnf_pipeline_t *pl = (sodnf_pipeline_t *)cpl;
    sodnf_t *eng = sodnf_pipeline_engine(pl);
    if (!eng) {
        snprintf(err, errlen, "checkpoint: no engine to save (learn = 0)");
        return -1;
    }
    if (nx < 0 || nx > SODNF_CHECKPOINT_MAX_EXTRA) {
        snprintf(err, errlen, "checkpoint: %d extra counters (at most %d)", nx, SODNF_CHECKPOINT_MAX_EXTRA);
        return -1;
    }
    size_t sb = scratch_bytes(pl);
    if (cap < sb + 64) {
        snprintf(err, errlen, "checkpoint: a buffer of %zu bytes is too small", cap);
        return -1;
    }
    /* nothing is refreshed for the save: the gram engine's G goes into
     * the file as it is, so saving changes nothing of what is learnt */
    size_t room = (cap - sb) & ~(size_t)7;
    double *vs = (double *)(void *)(buf + room); /* 8-aligned when buf is */
    enc_t w = {buf, 0, room, 0};
    sodnf_sol_t *sol = sodnf_sol(eng);
    int n_obs = sodnf_sol_n_obs(sol), n_som = sodnf_sol_n_som(sol);
    const sodnf_rng_t *r = sodnf_rng(eng);
    sodnf_vector_t *v = sodnf_pipeline_vector(pl);
    uint64_t counts[SODNF_PIPE_COUNT];
    sodnf_pipeline_counts_get(pl, counts);

    put(&w, MAGIC, sizeof MAGIC);
    put_u32(&w, VERSION);
    put_u32(&w, (uint32_t)n_obs);
    put_u32(&w, (uint32_t)n_som);
    put_u64(&w, sodnf_checkpoint_params_hash(pl));
    put_i64(&w, sodnf_presentations(eng));
    put_i64(&w, sodnf_pipeline_demo_index(pl));
    for (int i = 0; i < 4; i++)
        put_u64(&w, r->s[i]);
    int32_t spare_flag = r->has_spare;
    put(&w, &spare_flag, sizeof spare_flag);
    put(&w, &r->spare, sizeof r->spare);
    uint32_t nv = (uint32_t)sodnf_vector_state_len(v);
    put_u32(&w, nv);
    sodnf_vector_state_get(v, vs);
    put(&w, vs, sizeof(double) * nv);
    put_u32(&w, SODNF_PIPE_COUNT);
    put(&w, counts, sizeof counts);
    put_u32(&w, (uint32_t)nx);
    if (nx)
        put(&w, extra, sizeof(uint64_t) * (size_t)nx);
    for (int j = 0; j < n_som; j++)
        put(&w, sodnf_sol_column(sol, j), sizeof(float) * (size_t)n_obs);
    sodnf_places_t *places = sodnf_pipeline_places(pl);
    uint64_t plen = sodnf_places_state_size(places), glen = sodnf_sol_gram_state_size(sol);
    put_u64(&w, plen);
    if (!w.bad && plen <= w.cap - w.n) {
        sodnf_places_state_get(places, w.p + w.n);
        w.n += plen;
    } else
        w.bad = 1;
    const double *use = sodnf_use(eng);
    put_u64(&w, use ? sizeof(double) * (uint64_t)n_som : 0);
    if (use)
        put(&w, use, sizeof(double) * (size_t)n_som);
    put_u64(&w, glen);
    if (!w.bad && glen <= w.cap - w.n) {
        if (glen)
            sodnf_sol_gram_state_get(sol, w.p + w.n);
        w.n += glen;
    } else
        w.bad = 1;
    sodnf_novelty_t *nov = sodnf_pipeline_novelty(pl);
    uint64_t nlen = sodnf_novelty_state_size(nov);
    put_u64(&w, nlen);
    if (!w.bad && nlen <= w.cap - w.n) {
        sodnf_novelty_state_get(nov, w.p + w.n);
        w.n += nlen;
    } else
        w.bad = 1;
    /* the checksum is the writer's (sodnf_checkpoint_write): a byte at a
     * time over megabytes, it does not belong on the frame path */
    if (w.bad) {
        snprintf(err, errlen, "checkpoint: a buffer of %zu bytes is too small", cap);
        return -1;
    }
    *len = w.n;
    return 0;
}

int sodnf_checkpoint_write(const char *path, const unsigned char *buf, size_t len, char *err, size_t errlen)
{
    /* a unique temporary file beside it, renamed over it only when every
     * byte is written and synced (src/core/outfile.c) */
    sodnf_outfile_t of;
    char why[SODNF_PATH_MAX + 128];
    if (!sodnf_outfile_open(&of, path, NULL, 0, why, sizeof why)) {
        snprintf(err, errlen, "checkpoint %s (the previous checkpoint is kept)", why);
        return -1;
    }
    errno = 0;
    uint64_t h = fnv(FNV0, buf, len);
    if (fwrite(buf, 1, len, of.f) != len || fwrite(&h, 1, sizeof h, of.f) != sizeof h) {
        int e = errno ? errno : EIO;
        sodnf_outfile_abort(&of);
        snprintf(err, errlen, "checkpoint %s: write failed: %s (the previous checkpoint is kept)", path, strerror(e));
        return -1;
    }
    if (sodnf_outfile_commit(&of, why, sizeof why) < 0) {
        snprintf(err, errlen, "checkpoint %s (the previous checkpoint is kept)", why);
        return -1;
    }
    return 0;
}

int sodnf_checkpoint_save(const char *path, sodnf_pipeline_t *pl, const uint64_t *extra, int nx,
                    char *err, size_t errlen)
{
    size_t cap = sodnf_checkpoint_size_max(pl, nx), len = 0;
    if (!cap) {
        snprintf(err, errlen, "checkpoint: no engine to save (learn = 0)");
        return -1;
    }
    unsigned char *buf = malloc(cap);
    if (!buf) {
        snprintf(err, errlen, "checkpoint %s: out of memory (%zu bytes; the previous checkpoint is kept)", path, cap);
        return -1;
    }
    int rc = sodnf_checkpoint_encode(pl, extra, nx, buf, cap, &len, err, errlen);
    if (rc == 0)
        rc = sodnf_checkpoint_write(path, buf, len, err, errlen);
    free(buf);
    return rc;
}

int sodnf_checkpoint_lock(const char *path, char *err, size_t errlen)
{
    /* the lock is named after the file the path resolves to, so that two
     * spellings of one checkpoint (a symlink, ../dir/ck) take one lock */
    char real[SODNF_PATH_MAX], lp[SODNF_PATH_MAX + 8];
    if (sodnf_outfile_resolve(path, real, sizeof real) < 0)
        snprintf(real, sizeof real, "%s", path); /* refused below with the reason */
    if (snprintf(lp, sizeof lp, "%s.lock", real) >= (int)sizeof lp) {
        snprintf(err, errlen, "checkpoint %s: path too long", path);
        return -1;
    }
    if (sodnf_outfile_check(path, NULL, 0, err, errlen) < 0 || sodnf_outfile_follow_check(lp, err, errlen) < 0)
        return -1;
    int fd = open(lp, O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) {
        snprintf(err, errlen, "checkpoint lock %s: %s", lp, strerror(errno));
        return -1;
    }
    /* a POSIX record lock: the kernel drops it when the process ends,
     * however it ends, so a stale lock file locks nothing */
    struct flock fl;
    memset(&fl, 0, sizeof fl);
    fl.l_type = F_WRLCK;
    fl.l_whence = SEEK_SET;
    if (fcntl(fd, F_SETLK, &fl) != 0) {
        int e = errno;
        struct flock who;
        memset(&who, 0, sizeof who);
        who.l_type = F_WRLCK;
        who.l_whence = SEEK_SET;
        int held = (e == EACCES || e == EAGAIN) && fcntl(fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK;
        if (held)
            snprintf(err, errlen,
                     "checkpoint %s is in use by process %ld (lock %s); give this run another checkpoint "
                     "path, or stop that process",
                     path, (long)who.l_pid, lp);
        else
            snprintf(err, errlen, "checkpoint lock %s: %s", lp, strerror(e));
        close(fd);
        errno = held ? EBUSY : e;
        return -1;
    }
    char pid[32];
    int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
    if (ftruncate(fd, 0) != 0 || write(fd, pid, (size_t)n) != n) {
        /* the lock holds even if the PID could not be written down */
    }
    return fd;
}

void sodnf_checkpoint_unlock(int fd)
{
    if (fd >= 0)
        close(fd);
}

typedef struct {
    const unsigned char *p;
    size_t left;
} rd_t;

static int get(rd_t *r, void *out, size_t n)
{
    if (r->left < n)
        return -1;
    memcpy(out, r->p, n);
    r->p += n;
    r->left -= n;
    return 0;
}

int sodnf_checkpoint_load(const char *path, sodnf_pipeline_t *pl, int restore_counters, uint64_t *extra,
                    int *nx, char *err, size_t errlen)
{
    sodnf_t *eng = sodnf_pipeline_engine(pl);
    if (!eng) {
        snprintf(err, errlen, "checkpoint: no engine to load into (learn = 0)");
        errno = SODNF_EOTHER;
        return -1;
    }
    FILE *f = fopen(path, "rb");
    if (!f) {
        int e = errno, missing = e == ENOENT;
        snprintf(err, errlen, "%s: %s", path, strerror(e));
        errno = e;
        return missing ? SODNF_CHECKPOINT_MISSING : -1;
    }
    struct stat st;
    if (fstat(fileno(f), &st) != 0) {
        int e = errno;
        fclose(f);
        snprintf(err, errlen, "%s: %s", path, strerror(e));
        errno = e;
        return -1;
    }
    if (st.st_size < 64 || st.st_size > (1LL << 34)) {
        fclose(f);
        snprintf(err, errlen, "%s: not a checkpoint (size %lld)", path, (long long)st.st_size);
        errno = SODNF_EDAMAGED;
        return -1;
    }
    size_t size = (size_t)st.st_size;
    unsigned char *buf = malloc(size);
    if (!buf || fread(buf, 1, size, f) != size) {
        int e = !buf ? ENOMEM : ferror(f) && errno ? errno : EIO;
        fclose(f);
        free(buf);
        snprintf(err, errlen, "%s: %s", path, !buf ? "out of memory" : strerror(e));
        errno = e;
        return -1;
    }
    fclose(f);
    const char *why = NULL;
    int other = 0; /* sound, but made for another configuration */
    uint64_t stored;
    memcpy(&stored, buf + size - 8, 8);
    sodnf_sol_t *sol = sodnf_sol(eng);
    sodnf_vector_t *v = sodnf_pipeline_vector(pl);
    rd_t r = {buf, size - 8};
    char magic[8];
    uint32_t version, n_obs, n_som, nv, nc, nxx;
    uint64_t hash, rs[4];
    int64_t pres, demo;
    int32_t has_spare;
    double spare, *vs = NULL, *use_copy = NULL;
    uint64_t counts[SODNF_PIPE_COUNT];
    if (get(&r, magic, 8) || memcmp(magic, MAGIC, 8) != 0) {
        why = "not a sodnf checkpoint (bad magic)";
        goto bad;
    }
    if (fnv(FNV0, buf, size - 8) != stored) {
        why = "checksum mismatch: the file is corrupt or truncated";
        goto bad;
    }
    if (get(&r, &version, 4) || version < 1 || version > VERSION) {
        why = "unsupported version";
        goto bad;
    }
    if (get(&r, &n_obs, 4) || get(&r, &n_som, 4) || get(&r, &hash, 8)) {
        why = "truncated header";
        goto bad;
    }
    if ((int)n_obs != sodnf_sol_n_obs(sol) || (int)n_som != sodnf_sol_n_som(sol)) {
        int arms = sodnf_pipeline_params(pl)->vec.arms, here = sodnf_sol_n_obs(sol);
        const char *hint = arms == 2 && 2 * (int)n_obs == here   ? " (it read one arm; this run reads both: side)"
                           : arms == 1 && (int)n_obs == 2 * here ? " (it read both arms; this run reads one: side)"
                                                                 : "";
        snprintf(err, errlen, "%s: made for n_obs %u n_som %u, this run has n_obs %d n_som %d%s", path, n_obs,
                 n_som, here, sodnf_sol_n_som(sol), hint);
        free(buf);
        errno = SODNF_EOTHER;
        return -1;
    }
    if (hash != sodnf_checkpoint_params_hash(pl)) {
        other = 1;
        why = "made with other engine or vector parameters (use the same config, or start fresh; "
              "one saved before path_share existed resumes with path_share 0, one of a single arm saved "
              "before both arms were the default with --side right --M 50)";
        goto bad;
    }
    if (get(&r, &pres, 8) || get(&r, &demo, 8) || get(&r, rs, sizeof rs) ||
        get(&r, &has_spare, 4) || get(&r, &spare, 8) || get(&r, &nv, 4)) {
        why = "truncated state";
        goto bad;
    }
    if (nv != sodnf_vector_state_len(v)) {
        why = "inconsistent vector state";
        goto bad;
    }
    /* a checksum finds corruption, not a forged or hand-made file: the
     * values themselves must be this model's (a count near INT64_MAX would
     * wrap at the next presentation) */
    if (pres < 0 || demo < 0 || pres > SODNF_CHECKPOINT_MAX_COUNT || demo > SODNF_CHECKPOINT_MAX_COUNT) {
        why = "presentation counts out of range (0..1e15)";
        goto bad;
    }
    vs = (double *)malloc(sizeof(double) * nv);
    /* a checkpoint of an earlier release has fewer counters: the rest start at 0 */
    memset(counts, 0, sizeof counts);
    if (!vs || get(&r, vs, sizeof(double) * nv) || get(&r, &nc, 4) || nc > SODNF_PIPE_COUNT ||
        get(&r, counts, sizeof(uint64_t) * nc) || get(&r, &nxx, 4) || nxx > SODNF_CHECKPOINT_MAX_EXTRA) {
        why = "truncated or inconsistent counters";
        goto bad;
    }
    for (uint32_t i = 0; i < nc; i++)
        if (counts[i] > (uint64_t)SODNF_CHECKPOINT_MAX_COUNT) {
            why = "a counter out of range (0..1e15)";
            goto bad;
        }
    uint64_t ex[SODNF_CHECKPOINT_MAX_EXTRA];
    size_t wbytes = sizeof(float) * (size_t)n_obs * n_som;
    if (get(&r, ex, sizeof(uint64_t) * nxx) || r.left < wbytes || (version == 1 && r.left != wbytes)) {
        why = "truncated weights";
        goto bad;
    }
    const unsigned char *weights = r.p;
    r.p += wbytes;
    r.left -= wbytes;
    /* every column finite and of unit norm: the layer renormalises each
     * column it changes, so a learnt state has no other */
    for (uint32_t j = 0; j < n_som; j++) {
        double q = 0;
        for (uint32_t i = 0; i < n_obs; i++) {
            float w;
            memcpy(&w, weights + sizeof(float) * ((size_t)j * n_obs + i), sizeof w);
            q += (double)w * w;
        }
        if (!(fabs(sqrt(q) - 1) <= SODNF_CHECKPOINT_NORM_TOL)) {
            snprintf(err, errlen, "%s: weight column %u has norm %g, not 1 within %g (not a state this model "
                                  "learns: hand-made or corrupt)",
                     path, j, sqrt(q), SODNF_CHECKPOINT_NORM_TOL);
            free(vs);
            free(use_copy);
            free(buf);
            errno = SODNF_EDAMAGED;
            return -1;
        }
    }
    /* the places: checked by their module before anything changes (a
     * scratch table of the same shape), then copied in */
    sodnf_places_t *places = sodnf_pipeline_places(pl);
    uint64_t plen = 0;
    const unsigned char *pstate = NULL;
    uint64_t glen = 0;
    const unsigned char *gstate = NULL;
    if (version >= 2) {
        if (get(&r, &plen, 8) || plen > r.left) {
            why = "truncated or inconsistent places";
            goto bad;
        }
        pstate = r.p;
        r.p += plen;
        r.left -= plen;
    }
    uint64_t ulen = 0;
    const double *ustate = NULL;
    if (version >= 3) {
        if (get(&r, &ulen, 8) || ulen > r.left || ulen % sizeof(double)) {
            why = "truncated or inconsistent neuron use";
            goto bad;
        }
        ustate = (const double *)(const void *)r.p; /* 8-aligned: copied below */
        r.p += ulen;
        r.left -= ulen;
    }
    /* a state made with use_anneal has it, one without has none (the
     * params hash has matched, so only damage gets here otherwise) */
    if ((ulen != 0) != (sodnf_use(eng) != NULL)) {
        why = "neuron use missing or unexpected (use_anneal)";
        goto bad;
    }
    if (ulen) {
        use_copy = malloc(ulen);
        if (!use_copy) {
            why = "out of memory for the neuron use";
            goto bad;
        }
        memcpy(use_copy, ustate, ulen);
        if (sodnf_use_check(eng, use_copy, (int)(ulen / sizeof(double))) < 0) {
            why = "invalid neuron use (another field size, or values out of 0..1e15)";
            goto bad;
        }
    }
    if (version >= 2) {
        if (get(&r, &glen, 8) || (version >= 4 ? glen > r.left : glen != r.left)) {
            why = "truncated or inconsistent Gram matrix";
            goto bad;
        }
        gstate = glen ? r.p : NULL;
        r.p += glen;
        r.left -= glen;
        /* G of a gram run: used by a gram run (checked), ignored by a
         * direct one, which needs none */
        if (gstate && sodnf_get_params(eng)->engine == SODNF_ENGINE_GRAM &&
            sodnf_sol_gram_state_check(sol, gstate, glen) < 0) {
            why = "invalid Gram matrix (another field size, or non-finite values)";
            goto bad;
        }
        char perr[256];
        sodnf_places_t *check = sodnf_places_create(sodnf_places_params(places), sodnf_places_field_size(places),
                                                    perr, sizeof perr);
        int ok = check && sodnf_places_state_set(check, pstate, plen, perr, sizeof perr) == 0;
        sodnf_places_destroy(check);
        if (!ok) {
            snprintf(err, errlen, "%s: %s", path, perr);
            free(vs);
            free(use_copy);
            free(buf);
            errno = SODNF_EDAMAGED;
            return -1;
        }
    }
    /* the novelty reference (version 4): checked now, taken below; an
     * older file has none and the field scores as young again */
    uint64_t nlen = 0;
    const unsigned char *nstate = NULL;
    if (version >= 4) {
        char nerr[160];
        if (get(&r, &nlen, 8) || nlen != r.left) {
            why = "truncated or inconsistent novelty reference";
            goto bad;
        }
        nstate = r.p;
        if (sodnf_novelty_state_check(sodnf_pipeline_novelty(pl), nstate, nlen, nerr, sizeof nerr) < 0) {
            snprintf(err, errlen, "%s: %s", path, nerr);
            free(vs);
            free(use_copy);
            free(buf);
            errno = SODNF_EDAMAGED;
            return -1;
        }
    }
    /* everything checked: now change pl (sodnf_vector_state_set checks its
     * values before it changes anything) */
    if (sodnf_vector_state_set(v, vs) < 0) {
        why = "invalid vector statistics";
        goto bad;
    }
    sodnf_sol_set_weights(sol, (const float *)weights);
    /* the gram engine's G: as the saving run had it, else built now from
     * the weights (never in the first presentation) */
    if (sodnf_get_params(eng)->engine == SODNF_ENGINE_GRAM &&
        !(gstate && sodnf_sol_gram_state_set(sol, gstate, glen) == 0))
        sodnf_sol_gram_build(sol);
    if (pstate) {
        char perr[256];
        sodnf_places_state_set(places, pstate, plen, perr, sizeof perr); /* checked above */
    }
    if (use_copy)
        sodnf_use_set(eng, use_copy, (int)(ulen / sizeof(double))); /* checked above */
    {
        /* checked above; an older file's field is young again */
        char nerr[160];
        static const unsigned char none[8];
        sodnf_novelty_state_set(sodnf_pipeline_novelty(pl), nstate ? nstate : none, nstate ? nlen : 8, nerr,
                                sizeof nerr);
    }
    sodnf_rng_t *rng = sodnf_rng(eng);
    memcpy(rng->s, rs, sizeof rs);
    rng->has_spare = has_spare;
    rng->spare = spare;
    sodnf_set_presentations(eng, pres);
    sodnf_pipeline_set_demo_index(pl, demo);
    if (restore_counters)
        sodnf_pipeline_counts_set(pl, counts);
    if (extra && nx) {
        int n = (int)nxx < *nx ? (int)nxx : *nx;
        memcpy(extra, ex, sizeof(uint64_t) * (size_t)n);
        *nx = n;
    }
    free(vs);
    free(use_copy);
    free(buf);
    return 0;
bad:
    snprintf(err, errlen, "%s: %s", path, why);
    free(vs);
    free(use_copy);
    free(buf);
    errno = other ? SODNF_EOTHER : SODNF_EDAMAGED;
    return -1;
}
