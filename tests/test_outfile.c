/* Output files (src/core/outfile.c): nothing partial, nothing destroyed. */
#include "testutil.h"

#include <dirent.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_commit_replaces_whole),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_failed_write),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
