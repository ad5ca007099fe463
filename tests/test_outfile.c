/* Output files (src/core/outfile.c): nothing partial, nothing destroyed. */
#include "testutil.h"

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sodnf/outfile.h"
#include "toolutil.h"

TMPDIR_FIXTURE

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* nothing but the named files in dir */
static int entries(void)
{
    DIR *d = opendir(dir);
    int n = 0;
    struct dirent *e;
    while (d && (e = readdir(d)))
        n += strcmp(e->d_name, ".") && strcmp(e->d_name, "..");
    if (d)
        closedir(d);
    return n;
}

static void test_commit_replaces_whole(void **state)
{
    (void)state;
    char path[128], err[512];
    snprintf(path, sizeof path, "%s/t.csv", dir);
    put(path, "old\n");
    sodnf_outfile_t o;
    FILE *f = sodnf_outfile_open(&o, path, NULL, 0, err, sizeof err);
    assert_non_null(f);
    fputs("new\n", f);
    /* until the commit the old file is what readers see */
    assert_string_equal(slurp(path), "old\n");
    assert_int_equal(entries(), 2);
    assert_int_equal(sodnf_outfile_commit(&o, err, sizeof err), 0);
    assert_string_equal(slurp(path), "new\n");
    assert_int_equal(entries(), 1);
    /* abort leaves the old one and no temporary file */
    f = sodnf_outfile_open(&o, path, NULL, 0, err, sizeof err);
    fputs("never\n", f);
    sodnf_outfile_abort(&o);
    sodnf_outfile_abort(&o);
    assert_string_equal(slurp(path), "new\n");
    assert_int_equal(entries(), 1);
    unlink(path);
}

static void test_refusals(void **state)
{
    (void)state;
    char in[128], fifo[128], err[512], link[128], dangling[128];
    snprintf(in, sizeof in, "%s/in.log", dir);
    put(in, "precious\n");
    const char *inputs[] = {NULL, in};
    /* the input itself, and through another name */
    assert_int_equal(sodnf_outfile_check(in, inputs, 2, err, sizeof err), -1);
    assert_non_null(strstr(err, "is the input"));
    snprintf(link, sizeof link, "%s/alias", dir);
    assert_int_equal(symlink("in.log", link), 0);
    assert_int_equal(sodnf_outfile_check(link, inputs, 2, err, sizeof err), -1);
    assert_string_equal(slurp(in), "precious\n");
    /* a FIFO (it would block), a directory, a device */
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    assert_int_equal(mkfifo(fifo, 0644), 0);
    assert_int_equal(sodnf_outfile_check(fifo, NULL, 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "FIFO"));
    assert_int_equal(sodnf_outfile_check(dir, NULL, 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "directory"));
    assert_int_equal(sodnf_outfile_check("/dev/null", NULL, 0, err, sizeof err), -1);
    assert_non_null(strstr(err, "device"));
    /* inputs too */
    assert_int_equal(sodnf_input_check(dir, err, sizeof err), -1);
    assert_int_equal(sodnf_input_check(in, err, sizeof err), 0);
    /* a link to a file not made yet names where the file will be; a link
     * loop is refused; a link to a file is followed and stays a link */
    snprintf(dangling, sizeof dangling, "%s/dangling", dir);
    assert_int_equal(symlink("dangling", dangling), 0);
    assert_int_equal(sodnf_outfile_check(dangling, NULL, 0, err, sizeof err), -1);
    sodnf_outfile_t o;
    FILE *f = sodnf_outfile_open(&o, link, NULL, 0, err, sizeof err);
    assert_non_null(f);
    fputs("through the link\n", f);
    assert_int_equal(sodnf_outfile_commit(&o, err, sizeof err), 0);
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_string_equal(slurp(in), "through the link\n");
    unlink(link);
    unlink(dangling);
    unlink(fifo);
    unlink(in);
}

/* A write that fails (the file-size limit stands in for a full disk):
 * commit says so, the old file stays, no temporary file is left. */
static void test_failed_write(void **state)
{
    (void)state;
    char path[128];
    snprintf(path, sizeof path, "%s/big.csv", dir);
    put(path, "old\n");
    pid_t pid = fork();
    if (pid == 0) {
        signal(SIGXFSZ, SIG_IGN);
        struct rlimit rl = {4096, 4096};
        setrlimit(RLIMIT_FSIZE, &rl);
        char err[512];
        sodnf_outfile_t o;
        FILE *f = sodnf_outfile_open(&o, path, NULL, 0, err, sizeof err);
        if (!f)
            _exit(3);
        for (int i = 0; i < 10000; i++)
            fprintf(f, "row %d of a table that does not fit\n", i);
        int r = sodnf_outfile_commit(&o, err, sizeof err);
        _exit(r < 0 && strstr(err, "write failed") ? 0 : 4);
    }
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 0);
    assert_string_equal(slurp(path), "old\n");
    assert_int_equal(entries(), 1);
    unlink(path);
}

/* A pid that no longer runs: a child that has been reaped. */
static pid_t dead_pid(void)
{
    pid_t p = fork();
    assert_true(p >= 0);
    if (p == 0)
        _exit(0);
    assert_int_equal(waitpid(p, NULL, 0), p);
    return p;
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

/* What a SIGKILLed writer left is removed by the next commit of the same
 * target, and nothing else: not a live writer's file, not ours, not
 * another target's. */
static void test_commit_sweeps_leftovers(void **state)
{
    (void)state;
    char path[128], dead[192], dead2[192], other[192], live[192], own[192], err[512];
    snprintf(path, sizeof path, "%s/r.ck", dir);
    pid_t d = dead_pid();
    snprintf(dead, sizeof dead, "%s/.tmp.%ld.3.r.ck", dir, (long)d);
    snprintf(dead2, sizeof dead2, "%s/.tmp.%ld.17.r.ck", dir, (long)d);
    snprintf(other, sizeof other, "%s/.tmp.%ld.3.r.ck2", dir, (long)d);
    snprintf(live, sizeof live, "%s/.tmp.%ld.3.r.ck", dir, (long)getppid());
    snprintf(own, sizeof own, "%s/.tmp.%ld.999.r.ck", dir, (long)getpid());
    const char *all[] = {dead, dead2, other, live, own};
    for (int i = 0; i < 5; i++)
        put(all[i], "partial");
    assert_int_equal(sodnf_outfile_leftover(strrchr(dead, '/') + 1, "r.ck"), 1);
    assert_int_equal(sodnf_outfile_leftover(strrchr(other, '/') + 1, "r.ck"), 0);
    assert_int_equal(sodnf_outfile_leftover(strrchr(live, '/') + 1, "r.ck"), 0);
    assert_int_equal(sodnf_outfile_leftover(strrchr(own, '/') + 1, "r.ck"), 0);
    assert_int_equal(sodnf_outfile_leftover(".tmp.x.3.r.ck", "r.ck"), 0);
    assert_int_equal(sodnf_outfile_leftover("r.ck", "r.ck"), 0);
    sodnf_outfile_t o;
    FILE *f = sodnf_outfile_open(&o, path, NULL, 0, err, sizeof err);
    assert_non_null(f);
    fputs("whole\n", f);
    assert_int_equal(sodnf_outfile_commit(&o, err, sizeof err), 0);
    assert_string_equal(slurp(path), "whole\n");
    assert_false(exists(dead));
    assert_false(exists(dead2));
    assert_true(exists(other));
    assert_true(exists(live));
    assert_true(exists(own));
    for (int i = 2; i < 5; i++)
        unlink(all[i]);
    unlink(path);
    assert_int_equal(entries(), 0);
}

/* A writer that was killed and whose parent is gone can stay a zombie
 * (nobody reaps it); kill(pid, 0) still finds it, but it writes nothing
 * more: its leftover is a leftover. Here a child of ours that exited and
 * is not reaped yet. */
static void test_zombie_writer_is_gone(void **state)
{
    (void)state;
    pid_t z = fork();
    if (z == 0)
        _exit(0);
    assert_true(z > 0);
    char name[64], st[64];
    snprintf(name, sizeof name, ".tmp.%ld.1.r.ck", (long)z);
    snprintf(st, sizeof st, "/proc/%ld/stat", (long)z);
    /* until it has exited it is a live writer */
    for (int i = 0; i < 200; i++) {
        char *t = slurp(st);
        const char *c = t ? strrchr(t, ')') : NULL;
        if (c && c[2] == 'Z')
            break;
        nanosleep(&(struct timespec){0, 5000000}, NULL);
    }
    assert_int_equal(kill(z, 0), 0); /* still there, as a zombie */
    assert_int_equal(sodnf_outfile_leftover(name, "r.ck"), 1);
    int stt;
    waitpid(z, &stt, 0);
}

/* Two names for one file among what a run reads and writes: refused,
 * whatever spelling (./, a symlink, a file not there yet), and a file a
 * standard stream goes to counts as named. Reads of one file twice are
 * fine. */
static void test_paths_distinct(void **state)
{
    (void)state;
    char a[200], a2[200], ln[200], nw[200], nw2[200], err[2 * SODNF_PATH_MAX + 256];
    snprintf(a, sizeof a, "%s/a.csv", dir);
    snprintf(a2, sizeof a2, "%s/./a.csv", dir);
    snprintf(ln, sizeof ln, "%s/link.csv", dir);
    snprintf(nw, sizeof nw, "%s/new.lcm", dir);
    snprintf(nw2, sizeof nw2, "%s/../%s/new.lcm", dir, strrchr(dir, '/') + 1);
    put(a, "x\n");
    assert_int_equal(symlink(a, ln), 0);
    sodnf_path_use_t u1[] = {{"--in", a, 0}, {"--out", a2, 1}};
    assert_int_equal(sodnf_paths_distinct(u1, 2, err, sizeof err), -1);
    assert_non_null(strstr(err, "are the same file"));
    sodnf_path_use_t u2[] = {{"--in", a, 0}, {"--out", ln, 1}};
    assert_int_equal(sodnf_paths_distinct(u2, 2, err, sizeof err), -1);
    sodnf_path_use_t u3[] = {{"--out", nw, 1}, {"--checkpoint", nw2, 1}};
    assert_int_equal(sodnf_paths_distinct(u3, 2, err, sizeof err), -1);
    assert_non_null(strstr(err, "refusing to overwrite the one with the other"));
    sodnf_path_use_t u4[] = {{"--in", a, 0}, {"--also-in", ln, 0}, {"--out", nw, 1}, {"--unused", NULL, 1}};
    assert_int_equal(sodnf_paths_distinct(u4, 4, err, sizeof err), 0);
    /* an output that is also stdout: in a child, stdout redirected */
    pid_t pid = fork();
    if (pid == 0) {
        FILE *f = freopen(a, "w", stdout);
        sodnf_path_use_t u5[] = {{"--stats", a, 1}};
        char e2[1024];
        _exit(f && sodnf_paths_distinct(u5, 1, e2, sizeof e2) == -1 && strstr(e2, "standard output") ? 0 : 1);
    }
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
    unlink(ln);
    unlink(a);
}

/* In a sticky world-writable directory (/tmp's kind), a symlink another
 * user owns is not followed by an output (the rename would bypass the
 * kernel's protected_symlinks); the same link of ours is. Replacing a file
 * keeps its mode. */
static void test_planted_symlink_and_mode(void **state)
{
    (void)state;
    char pub[200], victim[200], ln[260], err[SODNF_PATH_MAX + 512];
    snprintf(pub, sizeof pub, "%s/pub", dir);
    snprintf(victim, sizeof victim, "%s/mine.ck", dir);
    snprintf(ln, sizeof ln, "%s/out.csv", pub);
    assert_int_equal(mkdir(pub, 0777), 0);
    assert_int_equal(chmod(pub, 01777), 0);
    put(victim, "precious\n");
    assert_int_equal(symlink(victim, ln), 0);
    /* ours: followed (written beside the target, the link kept) */
    assert_int_equal(sodnf_outfile_check(ln, NULL, 0, err, sizeof err), 0);
    /* another user's (root can make one; otherwise the rule is shown by
     * the directory's owner being someone else) */
    if (geteuid() == 0) {
        assert_int_equal(lchown(ln, 65534, 65534), 0);
        assert_int_equal(sodnf_outfile_check(ln, NULL, 0, err, sizeof err), -1);
        assert_non_null(strstr(err, "a symlink another user owns in a world-writable directory"));
        sodnf_outfile_t o;
        assert_int_equal(sodnf_outfile_begin(&o, ln, NULL, 0, err, sizeof err), -1);
        assert_int_equal(sodnf_outfile_follow_check(ln, err, sizeof err), -1);
        FILE *f = fopen(victim, "r");
        char got[32] = "";
        assert_non_null(fgets(got, sizeof got, f));
        fclose(f);
        assert_string_equal(got, "precious\n");
    } else {
        print_message("not root: the other-user link case needs lchown to another uid\n");
        assert_int_equal(sodnf_outfile_follow_check(ln, err, sizeof err), 0);
    }
    unlink(ln);
    /* a directory too: another user's link to a folder of ours, planted
     * where our output folder would be; nothing is written through it */
    char mydir[200], dln[260], inside[320];
    snprintf(mydir, sizeof mydir, "%s/mydir", dir);
    snprintf(dln, sizeof dln, "%s/snaps", pub);
    snprintf(inside, sizeof inside, "%s/view_000001.png", dln);
    assert_int_equal(mkdir(mydir, 0755), 0);
    assert_int_equal(symlink(mydir, dln), 0);
    assert_int_equal(sodnf_outfile_check(inside, NULL, 0, err, sizeof err), 0);
    if (geteuid() == 0) {
        assert_int_equal(lchown(dln, 65534, 65534), 0);
        assert_int_equal(sodnf_outfile_check(inside, NULL, 0, err, sizeof err), -1);
        assert_non_null(strstr(err, "a symlink another user owns in a world-writable directory"));
        assert_int_equal(sodnf_outfile_follow_check(dln, err, sizeof err), -1);
        sodnf_outfile_t od;
        assert_int_equal(sodnf_outfile_begin(&od, inside, NULL, 0, err, sizeof err), -1);
        DIR *dp = opendir(mydir);
        int entries = 0;
        for (struct dirent *e; dp && (e = readdir(dp));)
            entries += e->d_name[0] != '.';
        if (dp)
            closedir(dp);
        assert_int_equal(entries, 0);
    }
    unlink(dln);
    rmdir(mydir);
    /* a 600 file replaced stays 600 */
    assert_int_equal(chmod(victim, 0600), 0);
    sodnf_outfile_t o;
    FILE *f = sodnf_outfile_open(&o, victim, NULL, 0, err, sizeof err);
    assert_non_null(f);
    fputs("new\n", f);
    assert_int_equal(sodnf_outfile_commit(&o, err, sizeof err), 0);
    struct stat st;
    assert_int_equal(stat(victim, &st), 0);
    assert_int_equal(st.st_mode & 07777, 0600);
    unlink(victim);
    rmdir(pub);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_commit_replaces_whole),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_failed_write),
        cmocka_unit_test(test_commit_sweeps_leftovers),
        cmocka_unit_test(test_zombie_writer_is_gone),
        cmocka_unit_test(test_paths_distinct),
        cmocka_unit_test(test_planted_symlink_and_mode),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
