#ifndef SODNF_CHECKPOINT_H
#define SODNF_CHECKPOINT_H
/*
 * Learning state files: what a pipeline has learnt (the weights, the
 * engine's RNG state and presentation count, the vector statistics, the
 * counters) so that a restarted daemon resumes where it stopped.
 *
 * Layout (native byte order, little-endian on every supported robot):
 *   "SODNFCK\0", u32 version (3), u32 n_obs, u32 n_som, u64 params hash,
 *   i64 presentations, i64 demo_index, u64 rng[4], i32 has_spare, f64 spare,
 *   u32 nv, f64 vector state[nv], u32 nc, u64 counters[nc],
 *   u32 nx, u64 extra[nx], f32 weights[n_obs * n_som] (column per neuron),
 *   u64 places_len, the places state (places_len bytes, sodnf/places.h),
 *   u64 use_len, f64 use[n_som] of use_anneal (sodnf_use; use_len 0 and
 *   nothing when it is off),
 *   u64 gram_len, the gram engine's G and refresh position (gram_len
 *   bytes, sodnf_sol_gram_state_*; 0 for the direct engine),
 *   u64 FNV-1a hash of every byte before it.
 * Version 2 has no use part (use_anneal did not exist: it loads as off);
 * version 1 (before places) has no places part either; it loads with no
 * places, which the next presentations build again.
 * The params hash covers the engine and vector parameters: a file made
 * with other ones is refused (its weights would mean something else).
 *
 * Saving writes PATH.tmp, fsyncs it, renames it over PATH and fsyncs the
 * directory: at any moment PATH is the old or the new complete file, and a
 * failed save leaves the old one untouched. Loading reads and checks the
 * whole file before changing anything.
 */
#include <stddef.h>
#include <stdint.h>

#include "sodnf/pipeline.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_CHECKPOINT_MAX_EXTRA 64

/* Hash of the parameters that give the state its meaning. */
uint64_t sodnf_checkpoint_params_hash(const sodnf_pipeline_t *pl);

/* Save pl's learning state and nx extra counters (the caller's). Returns 0
 * or -1 with the reason in err (nothing replaced). pl is not changed: the
 * gram engine's G is saved as it is, so this run and one resumed from the
 * file continue identically, and a run that saves learns exactly what one
 * that never saves does. */
int sodnf_checkpoint_save(const char *path, sodnf_pipeline_t *pl, const uint64_t *extra, int nx,
                    char *err, size_t errlen);

/* The save in its two halves, for a snapshot taken on the frame path and
 * written elsewhere (the daemon's background writer): encode pl's state
 * into buf (cap bytes, 8-aligned; sodnf_checkpoint_size_max is always
 * enough; allocates nothing; copies, no checksum) and set *len; then write
 * those bytes and their checksum as the checkpoint at path (temporary
 * file, fsync, rename, directory fsync).
 * Both 0, or -1 with the reason in err. */
size_t sodnf_checkpoint_size_max(const sodnf_pipeline_t *pl, int nx);
int sodnf_checkpoint_encode(const sodnf_pipeline_t *pl, const uint64_t *extra, int nx, unsigned char *buf,
                            size_t cap, size_t *len, char *err, size_t errlen);
int sodnf_checkpoint_write(const char *path, const unsigned char *buf, size_t len, char *err, size_t errlen);

/* One owner per checkpoint: take an exclusive lock (on PATH.lock, PATH as
 * it resolves: symlinks followed, the directory canonical; which
 * records the owner's PID) for as long as the returned descriptor is open;
 * a second process gets -1 and err names the holder's PID. The kernel
 * releases the lock when the process ends, however it ends. Also refuses a
 * PATH that is not a regular file (see sodnf/outfile.h; a symlink is
 * followed and stays a link). */
int sodnf_checkpoint_lock(const char *path, char *err, size_t errlen);
void sodnf_checkpoint_unlock(int fd);

/* What a checkpoint may hold (sodnf_checkpoint_load refuses the rest): counts
 * of presentations and of the pipeline's counters up to 1e15 (a million
 * years at 30 frames a second), weight columns of unit norm within 1e-3
 * (the layer renormalises every column it changes; float rounding stays
 * near 1e-6). */
#define SODNF_CHECKPOINT_MAX_COUNT 1000000000000000LL
#define SODNF_CHECKPOINT_NORM_TOL 1e-3

/* What sodnf_checkpoint_load returns besides 0 and -1. */
#define SODNF_CHECKPOINT_MISSING 1

/* Load into pl. On success returns 0, restores the engine, vector
 * statistics, demo index and (if restore_counters) the pipeline counters,
 * and copies up to *nx extra counters (*nx set to how many). Returns
 * SODNF_CHECKPOINT_MISSING when the file does not exist (a first run:
 * nothing changed, err names the path), and -1 with the reason in err, pl
 * untouched, for an unreadable, truncated, corrupt or mismatched file;
 * errno then says the kind (sodnf/error.h): SODNF_EDAMAGED corrupt or
 * truncated, SODNF_EOTHER made for another configuration, else the
 * system's errno of the read (a resource limit is not a bad checkpoint). */
int sodnf_checkpoint_load(const char *path, sodnf_pipeline_t *pl, int restore_counters, uint64_t *extra,
                    int *nx, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
