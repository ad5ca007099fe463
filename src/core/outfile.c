/* readlink */
#define _XOPEN_SOURCE 700

#include "sodnf/outfile.h"
#include "sodnf/platform.h"

#include <dirent.h>
#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const char *kind(mode_t m)
{
    if (S_ISDIR(m))
        return "a directory";
    if (S_ISFIFO(m))
        return "a FIFO";
    if (S_ISCHR(m) || S_ISBLK(m))
        return "a device";
    if (S_ISSOCK(m))
        return "a socket";
    return "not a regular file";
}

static int follow(const char *path, char *out, size_t cap);

static void say_not_followed(const char *path, const char *target, char *err, size_t errlen)
{
    snprintf(err, errlen, "%s: %s is a symlink another user owns in a world-writable directory: not "
                          "followed (remove it, or write elsewhere)", path, target);
}

int sodnf_outfile_follow_check(const char *path, char *err, size_t errlen)
{
    char target[SODNF_PATH_MAX];
    if (follow(path, target, sizeof target) == -2) {
        say_not_followed(path, target, err, errlen);
        return -1;
    }
    return 0;
}

int sodnf_input_check(const char *path, char *err, size_t errlen)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        int e = errno;
        snprintf(err, errlen, "%s: %s", path, strerror(e));
        errno = e;
        return -1;
    }
    if (!S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: is %s, not a file to read", path, kind(st.st_mode));
        errno = S_ISDIR(st.st_mode) ? EISDIR : ENXIO;
        return -1;
    }
    return 0;
}

/* The kernel's protected_symlinks rule, applied here because a rename
 * over the target bypasses it: in a sticky world-writable directory (/tmp)
 * a symlink is followed only when this user or the directory's owner owns
 * it. Another user could otherwise plant a link there that points our
 * output (or our lock) at a file of ours. 1: may follow. */
static int may_follow(const char *link_path, const struct stat *li)
{
    char dir[SODNF_PATH_MAX];
    const char *slash = strrchr(link_path, '/');
    if (slash)
        snprintf(dir, sizeof dir, "%.*s", (int)(slash - link_path) ? (int)(slash - link_path) : 1, link_path);
    else
        snprintf(dir, sizeof dir, ".");
    struct stat ds;
    if (stat(dir, &ds) != 0)
        return 1; /* the lstat above saw it: a race, judged by the open */
    int open_dir = (ds.st_mode & S_ISVTX) && (ds.st_mode & S_IWOTH);
    return !open_dir || li->st_uid == geteuid() || li->st_uid == ds.st_uid;
}

/* The file a path names, following symlinks (at most 16) even when the
 * last one points at a file that does not exist yet. 0 or -1; -2 for a
 * link that must not be followed (may_follow), its path in out. */
static int follow(const char *path, char *out, size_t cap)
{
    char cur[SODNF_PATH_MAX], link[SODNF_PATH_MAX];
    snprintf(cur, sizeof cur, "%s", path);
    for (int depth = 0; depth < 16; depth++) {
        struct stat li;
        if (lstat(cur, &li) != 0 || !S_ISLNK(li.st_mode)) {
            snprintf(out, cap, "%s", cur);
            return 0;
        }
        if (!may_follow(cur, &li)) {
            errno = EACCES;
            snprintf(out, cap, "%s", cur);
            return -2;
        }
        ssize_t n = readlink(cur, link, sizeof link - 1);
        if (n < 0)
            return -1;
        link[n] = 0;
        if (link[0] == '/') {
            snprintf(cur, sizeof cur, "%s", link);
        } else {
            /* relative to the link's own directory */
            char next[SODNF_PATH_MAX];
            const char *slash = strrchr(cur, '/');
            int dl = slash ? (int)(slash - cur + 1) : 0;
            if (snprintf(next, sizeof next, "%.*s%s", dl, cur, link) >= (int)sizeof next)
                return -1;
            snprintf(cur, sizeof cur, "%s", next);
        }
    }
    errno = ELOOP;
    return -1;
}

int sodnf_outfile_resolve(const char *path, char *out, size_t cap)
{
    char t[SODNF_PATH_MAX], d[SODNF_PATH_MAX], rd[PATH_MAX];
    if (follow(path, t, sizeof t) < 0)
        return -1;
    const char *slash = strrchr(t, '/');
    const char *base = slash ? slash + 1 : t;
    if (slash == t)
        snprintf(d, sizeof d, "/");
    else
        snprintf(d, sizeof d, "%.*s", slash ? (int)(slash - t) : 1, slash ? t : ".");
    if (!realpath(d, rd))
        return -1;
    if (snprintf(out, cap, "%s/%s", strcmp(rd, "/") ? rd : "", base) >= (int)cap) {
        errno = ENAMETOOLONG;
        return -1;
    }
    return 0;
}

/* The same rule for the directories on the way: an output directory that
 * another user planted as a link in /tmp (sodnf-view's snapshot folder)
 * would put every file in it where they chose. Each directory component
 * of path that is a symlink must pass may_follow. 0, or -1 with the
 * component in bad. */
static int dirs_followable(const char *path, char *bad, size_t cap)
{
    char pre[SODNF_PATH_MAX];
    size_t len = strlen(path);
    if (len >= sizeof pre)
        return 0; /* refused as too long where it is opened */
    for (size_t i = 1; i < len; i++) {
        if (path[i] != '/')
            continue;
        memcpy(pre, path, i);
        pre[i] = 0;
        struct stat li;
        if (lstat(pre, &li) == 0 && S_ISLNK(li.st_mode) && !may_follow(pre, &li)) {
            snprintf(bad, cap, "%s", pre);
            return -1;
        }
    }
    return 0;
}

int sodnf_outfile_check(const char *path, const char *const *inputs, int n, char *err, size_t errlen)
{
    struct stat st;
    if (!path || !path[0]) {
        snprintf(err, errlen, "an output path is empty");
        return -1;
    }
    char bad_dir[SODNF_PATH_MAX];
    if (dirs_followable(path, bad_dir, sizeof bad_dir) < 0) {
        say_not_followed(path, bad_dir, err, errlen);
        return -1;
    }
    char target[SODNF_PATH_MAX];
    int fr = follow(path, target, sizeof target);
    if (fr == -2) {
        say_not_followed(path, target, err, errlen);
        return -1;
    }
    if (fr < 0) {
        snprintf(err, errlen, "%s: cannot follow the symlink: %s", path, strerror(errno));
        return -1;
    }
    path = target;
    if (dirs_followable(path, bad_dir, sizeof bad_dir) < 0) { /* and where the links led */
        say_not_followed(path, bad_dir, err, errlen);
        return -1;
    }
    if (stat(path, &st) != 0)
        return 0; /* a new file: nothing to protect */
    if (!S_ISREG(st.st_mode)) {
        snprintf(err, errlen, "%s: is %s; outputs are regular files", path, kind(st.st_mode));
        return -1;
    }
    for (int i = 0; i < n; i++) {
        struct stat in;
        if (inputs[i] && stat(inputs[i], &in) == 0 && in.st_dev == st.st_dev && in.st_ino == st.st_ino) {
            snprintf(err, errlen, "%s: is the input %s; refusing to overwrite it", path, inputs[i]);
            return -1;
        }
    }
    return 0;
}

static unsigned long counter;

/* The temporaries not yet committed or aborted, so that a program that
 * returns early (an input that cannot be opened after its outputs were
 * begun) leaves none behind: removed at exit. Fixed capacity, copies of
 * the names (the outfile_t may live in main's frame, gone by then); an
 * entry is removed only by the process that made it (a forked child that
 * exits must not remove its parent's). Past the capacity a temporary is
 * simply not tracked: the next commit's sweep still finds it. */
#define PENDING_MAX 32
static struct {
    char name[SODNF_PATH_MAX + 64];
    pid_t pid;
} pending[PENDING_MAX];
static int pending_hooked;

static void pending_remove_all(void)
{
    for (int i = 0; i < PENDING_MAX; i++)
        if (pending[i].name[0] && pending[i].pid == getpid()) {
            unlink(pending[i].name);
            pending[i].name[0] = 0;
        }
}

static void pending_add(const char *name)
{
    if (!pending_hooked)
        pending_hooked = atexit(pending_remove_all) == 0;
    for (int i = 0; i < PENDING_MAX; i++)
        if (!pending[i].name[0]) {
            snprintf(pending[i].name, sizeof pending[i].name, "%s", name);
            pending[i].pid = getpid();
            return;
        }
}

static void pending_drop(const char *name)
{
    for (int i = 0; i < PENDING_MAX; i++)
        if (pending[i].name[0] && !strcmp(pending[i].name, name)) {
            pending[i].name[0] = 0;
            return;
        }
}

int sodnf_outfile_leftover(const char *name, const char *base)
{
    long pid;
    unsigned long n;
    int used = 0;
    if (sscanf(name, ".tmp.%ld.%lu.%n", &pid, &n, &used) != 2 || used == 0 || strcmp(name + used, base) != 0)
        return 0;
    if (pid <= 0 || (pid_t)pid == getpid())
        return 0; /* ours, still being written */
    /* EPERM means it runs under another user: not ours to judge */
    if (kill((pid_t)pid, 0) != 0)
        return errno == ESRCH;
    /* a zombie writes nothing more: a killed writer whose parent is gone
     * may wait for a reaper that never comes (Linux: its state is Z) */
    return sodnf_platform_is_zombie(pid);
}

/* dir (without the trailing slash, "." for none) and base of a path */
static void split(const char *path, char *dir, size_t cap, const char **base)
{
    const char *slash = strrchr(path, '/');
    if (slash)
        snprintf(dir, cap, "%.*s", slash == path ? 1 : (int)(slash - path), path);
    else
        snprintf(dir, cap, ".");
    *base = slash ? slash + 1 : path;
}

int sodnf_outfile_sweep(const char *path)
{
    char target[SODNF_PATH_MAX], dir[SODNF_PATH_MAX];
    const char *base;
    if (follow(path, target, sizeof target) < 0)
        return -1;
    split(target, dir, sizeof dir, &base);
    DIR *dp = opendir(dir);
    if (!dp)
        return -1;
    int removed = 0;
    struct dirent *e;
    while ((e = readdir(dp))) {
        char p[2 * SODNF_PATH_MAX];
        if (!sodnf_outfile_leftover(e->d_name, base))
            continue;
        snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        struct stat st;
        if (lstat(p, &st) == 0 && S_ISREG(st.st_mode) && unlink(p) == 0)
            removed++;
    }
    closedir(dp);
    return removed;
}

int sodnf_outfile_begin(sodnf_outfile_t *o, const char *path, const char *const *inputs, int n,
                        char *err, size_t errlen)
{
    memset(o, 0, sizeof *o);
    if (sodnf_outfile_check(path, inputs, n, err, errlen) < 0)
        return -1;
    /* a symlink stays a link: write beside the file it points to (the
     * check above refused one that must not be followed) */
    char target[SODNF_PATH_MAX];
    if (follow(path, target, sizeof target) < 0) {
        snprintf(err, errlen, "%s: cannot follow the symlink: %s", path, strerror(errno));
        return -1;
    }
    if (strlen(target) >= sizeof o->path) {
        snprintf(err, errlen, "%s: path too long", path);
        return -1;
    }
    snprintf(o->path, sizeof o->path, "%s", target);
    const char *slash = strrchr(o->path, '/');
    int dirlen = slash ? (int)(slash - o->path + 1) : 0;
    /* hidden, unique, and ending in the target's own name, so that a
     * writer that picks the format by extension (PNG) picks the same */
    snprintf(o->tmp, sizeof o->tmp, "%.*s.tmp.%ld.%lu.%s", dirlen, o->path, (long)getpid(), ++counter,
             slash ? slash + 1 : o->path);
    int fd = open(o->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0) {
        snprintf(err, errlen, "%s: cannot create %s: %s", path, o->tmp, strerror(errno));
        return -1;
    }
    /* replacing a file keeps what its owner set: its mode (a 600 table
     * stays 600) and, where this user may give it, its owner and group */
    struct stat old;
    if (stat(o->path, &old) == 0 && S_ISREG(old.st_mode)) {
        if (fchmod(fd, old.st_mode & 07777) != 0) {
            snprintf(err, errlen, "%s: cannot give %s the mode of the file it replaces: %s", path, o->tmp,
                     strerror(errno));
            close(fd);
            unlink(o->tmp);
            return -1;
        }
        /* not permitted (EPERM): ours then, as any new file */
        if ((old.st_uid != geteuid() || old.st_gid != getegid()) && fchown(fd, old.st_uid, old.st_gid) != 0)
            errno = 0;
    }
    close(fd);
    o->active = 1;
    pending_add(o->tmp);
    return 0;
}

FILE *sodnf_outfile_open(sodnf_outfile_t *o, const char *path, const char *const *inputs, int n,
                         char *err, size_t errlen)
{
    if (sodnf_outfile_begin(o, path, inputs, n, err, errlen) < 0)
        return NULL;
    o->f = fopen(o->tmp, "w");
    if (!o->f) {
        snprintf(err, errlen, "%s: %s", o->tmp, strerror(errno));
        sodnf_outfile_abort(o);
        return NULL;
    }
    return o->f;
}

int sodnf_outfile_commit(sodnf_outfile_t *o, char *err, size_t errlen)
{
    if (!o->active) {
        snprintf(err, errlen, "%s: not open", o->path);
        return -1;
    }
    int e = 0;
    if (o->f) {
        if (fflush(o->f) != 0 || ferror(o->f))
            e = errno ? errno : EIO;
        if (!e && fsync(fileno(o->f)) != 0)
            e = errno;
        if (fclose(o->f) != 0 && !e)
            e = errno ? errno : EIO;
        o->f = NULL;
    } else {
        /* written by someone else through the name: make it durable */
        int fd = open(o->tmp, O_RDONLY | O_CLOEXEC);
        if (fd < 0 || fsync(fd) != 0)
            e = errno ? errno : EIO;
        if (fd >= 0)
            close(fd);
    }
    if (e) {
        snprintf(err, errlen, "%s: write failed: %s (nothing written there)", o->path, strerror(e));
        sodnf_outfile_abort(o);
        return -1;
    }
    if (rename(o->tmp, o->path) != 0) {
        snprintf(err, errlen, "%s: %s (nothing written there)", o->path, strerror(errno));
        sodnf_outfile_abort(o);
        return -1;
    }
    o->active = 0;
    pending_drop(o->tmp);
    /* the target is complete: what killed writers of it left is obsolete */
    sodnf_outfile_sweep(o->path);
    /* and the rename itself */
    char dir[SODNF_PATH_MAX];
    const char *base;
    split(o->path, dir, sizeof dir, &base);
    int dfd = open(dir, O_RDONLY | O_CLOEXEC);
    if (dfd >= 0) {
        fsync(dfd);
        close(dfd);
    }
    return 0;
}

void sodnf_outfile_abort(sodnf_outfile_t *o)
{
    if (o->f) {
        fclose(o->f);
        o->f = NULL;
    }
    if (o->active) {
        unlink(o->tmp);
        pending_drop(o->tmp);
        o->active = 0;
    }
}

/* What a path names for comparing: the file (device, inode) when it
 * exists, else the absolute path it would be created at (its directory
 * resolved, its symlinks followed); 0 when neither can be known. */
typedef struct {
    int exists;
    dev_t dev;
    ino_t ino;
    char where[SODNF_PATH_MAX];
} ident_t;

static int identify(const char *path, ident_t *id)
{
    memset(id, 0, sizeof *id);
    struct stat st;
    if (stat(path, &st) == 0) {
        id->exists = 1;
        id->dev = st.st_dev;
        id->ino = st.st_ino;
        return 1;
    }
    char target[SODNF_PATH_MAX], dir[SODNF_PATH_MAX], real[PATH_MAX];
    if (follow(path, target, sizeof target) < 0)
        return 0;
    const char *base;
    split(target, dir, sizeof dir, &base);
    if (!realpath(dir, real))
        return 0;
    return snprintf(id->where, sizeof id->where, "%s/%s", real, base) < (int)sizeof id->where;
}

static int same(const ident_t *a, const ident_t *b)
{
    if (a->exists != b->exists)
        return 0;
    return a->exists ? a->dev == b->dev && a->ino == b->ino : !strcmp(a->where, b->where);
}

int sodnf_paths_distinct(const sodnf_path_use_t *u, int n, char *err, size_t errlen)
{
    /* the standard streams, when they are files, are named by the shell:
     * an output there (or an input that the shell has just truncated)
     * would be written twice or read while written */
    static const char *const streams[3] = {"standard input", "standard output", "standard error"};
    ident_t std[3];
    for (int s = 0; s < 3; s++) {
        struct stat st;
        memset(&std[s], 0, sizeof std[s]);
        if (fstat(s, &st) == 0 && S_ISREG(st.st_mode)) {
            std[s].exists = 1;
            std[s].dev = st.st_dev;
            std[s].ino = st.st_ino;
        }
    }
    ident_t *ids = calloc((size_t)(n > 0 ? n : 1), sizeof *ids);
    if (!ids) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int rc = 0;
    for (int i = 0; i < n && !rc; i++)
        if (u[i].path && u[i].path[0] && !identify(u[i].path, &ids[i]))
            ids[i].exists = -1; /* cannot be known: compared with nothing */
    for (int i = 0; i < n && !rc; i++) {
        if (!u[i].path || !u[i].path[0] || ids[i].exists < 0)
            continue;
        for (int j = i + 1; j < n && !rc; j++) {
            if (!u[j].path || !u[j].path[0] || ids[j].exists < 0 || (!u[i].output && !u[j].output))
                continue;
            if (same(&ids[i], &ids[j])) {
                snprintf(err, errlen, "%s %s and %s %s are the same file: refusing to overwrite %s", u[i].what,
                         u[i].path, u[j].what, u[j].path,
                         u[i].output && u[j].output ? "the one with the other" : "what is read");
                rc = -1;
            }
        }
        for (int s = 0; s < 3 && !rc; s++) {
            if (!std[s].exists || !ids[i].exists)
                continue;
            int out_stream = s > 0;
            if ((u[i].output || out_stream) && same(&ids[i], &std[s])) {
                snprintf(err, errlen, "%s %s is also %s (redirected there): give it another file", u[i].what,
                         u[i].path, streams[s]);
                rc = -1;
            }
        }
    }
    free(ids);
    return rc;
}

int sodnf_outfile_probe(const char *path, const char *const *inputs, int n, char *err, size_t errlen)
{
    sodnf_outfile_t o;
    if (sodnf_outfile_begin(&o, path, inputs, n, err, errlen) < 0)
        return -1;
    sodnf_outfile_abort(&o);
    return 0;
}
