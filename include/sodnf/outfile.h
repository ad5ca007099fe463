#ifndef SODNF_OUTFILE_H
#define SODNF_OUTFILE_H
/*
 * Output files that never destroy inputs and never look complete when
 * they are not. Every program and the checkpoints write through this:
 *
 *   - an output that exists and is not a regular file (a directory, a
 *     device, a FIFO, a socket) is refused, and so is an output that is
 *     the same file as one of the inputs;
 *   - a symlink is followed: the file it points to is written (created if
 *     it does not exist yet) and the link stays a link;
 *   - the data goes to a temporary file beside the target, named
 *     ".tmp.PID.N.NAME" (unique per process and call, created exclusively,
 *     ending in the target's name so its extension is kept); _commit checks every write,
 *     flushes, fsyncs and renames it over the target; after a failure
 *     _abort removes the temporary file, so the target is either the old
 *     file or the complete new one;
 *   - a program that exits (returns from main, calls exit) with outputs
 *     neither committed nor aborted leaves no temporary: they are removed
 *     at exit (atexit, by the process that began them);
 *   - a writer killed before _commit (SIGKILL, power loss) leaves its
 *     temporary file; the next successful _commit of the same target
 *     removes every such leftover whose process is gone.
 *
 * Errors: -1 (NULL) with "path: reason" in err.
 */
#include <stddef.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_PATH_MAX 4096

typedef struct {
    char path[SODNF_PATH_MAX];     /* the target, symlinks resolved */
    char tmp[SODNF_PATH_MAX + 64]; /* where the data goes until _commit */
    FILE *f;                       /* open on tmp (NULL after _begin) */
    int active;
} sodnf_outfile_t;

/* The one name of the file path names, however it is spelt: its symlinks
 * followed (a dangling one to where it points), its directory made
 * absolute and canonical; the file itself need not exist. 0, or -1 with
 * errno. */
int sodnf_outfile_resolve(const char *path, char *out, size_t cap);

/* Is path acceptable as an output next to these inputs (n of them, any may
 * be NULL)? 0 or -1. */
int sodnf_outfile_check(const char *path, const char *const *inputs, int n, char *err, size_t errlen);

/* Check, then create the temporary file and open it for writing ("w" or
 * "wb"). Returns o->f, or NULL. */
FILE *sodnf_outfile_open(sodnf_outfile_t *o, const char *path, const char *const *inputs, int n,
                         char *err, size_t errlen);

/* Check and reserve the temporary name (created empty) for a writer that
 * opens it itself (e.g. an LCM event log on o->tmp); o->f stays NULL. */
int sodnf_outfile_begin(sodnf_outfile_t *o, const char *path, const char *const *inputs, int n,
                        char *err, size_t errlen);

/* Finish: if o->f is open, fflush, check for any write error, fsync and
 * close it; then rename tmp over path and fsync the directory. On any
 * failure the temporary file is removed and -1 returned (the target is
 * untouched). */
int sodnf_outfile_commit(sodnf_outfile_t *o, char *err, size_t errlen);

/* Give up: close and remove the temporary file (safe to call twice, or
 * after _commit). */
void sodnf_outfile_abort(sodnf_outfile_t *o);

/* Is a directory entry NAME a temporary file of target BASE (a name
 * without directories) left by a process that no longer runs? 1 or 0. */
int sodnf_outfile_leftover(const char *name, const char *base);

/* Remove the leftovers (see above) beside path. Returns how many were
 * removed, or -1 if its directory cannot be read. */
int sodnf_outfile_sweep(const char *path);

/* Can path be written as an output (its temporary created and removed
 * again)? A program with several outputs probes them all before writing
 * any, so that one it cannot create does not leave the others behind.
 * 0, or -1 with the reason. */
int sodnf_outfile_probe(const char *path, const char *const *inputs, int n, char *err, size_t errlen);

/* Refuses (-1, err) a path whose symlinks must not be followed: a link in a
 * sticky world-writable directory owned neither by this user nor by the
 * directory's owner (the kernel's protected_symlinks rule, which a rename
 * over the target would bypass). For files opened in place (a lock, a
 * log file); sodnf_outfile_check and _begin apply it themselves. */
int sodnf_outfile_follow_check(const char *path, char *err, size_t errlen);

/* The files one run names, each read (output 0) or written (output 1):
 * refused (-1, err naming both) when two resolve to the same file and one
 * of them is written (a checkpoint on the output, a log file on the
 * recording, the lock beside a checkpoint), or when one is the file a
 * standard stream is redirected to and one of the two is written (a table
 * that is also stdout). Symlinks are followed; a file not yet there is
 * compared by the path it would be created at. */
typedef struct {
    const char *what; /* "--out", "the checkpoint", ... */
    const char *path; /* NULL or "": not used */
    int output;
} sodnf_path_use_t;
int sodnf_paths_distinct(const sodnf_path_use_t *u, int n, char *err, size_t errlen);

/* Inputs too are refused when they are not regular files (a directory
 * reads as an empty file on Linux). 0 or -1; errno says the kind
 * (sodnf/error.h: stat's errno, EISDIR, or ENXIO for a FIFO or device). */
int sodnf_input_check(const char *path, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif

#endif
