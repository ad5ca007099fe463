/* Every input the fuzzers found a crash with (tests/fuzz-regress/), run
 * again through the same entry point; under the sanitizer build of
 * make test a regression aborts this test. */
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define LLVMFuzzerTestOneInput fuzz_daemon_one
#include "../fuzz/fuzz_daemon.c"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_files_one
#include "../fuzz/fuzz_files.c"
#undef LLVMFuzzerTestOneInput

static int replay_dir(const char *prefix, int (*fn)(const uint8_t *, size_t))
{
    DIR *d = opendir("tests/fuzz-regress");
    if (!d)
        fail_msg("no tests/fuzz-regress (run from the repository root)");
    struct dirent *e;
    int n = 0;
    while ((e = readdir(d))) {
        if (strncmp(e->d_name, prefix, strlen(prefix)) != 0)
            continue;
        char p[512];
        snprintf(p, sizeof p, "tests/fuzz-regress/%s", e->d_name);
        FILE *f = fopen(p, "rb");
        static uint8_t buf[1 << 16];
        size_t len = fread(buf, 1, sizeof buf, f);
        fclose(f);
        fn(buf, len);
        n++;
    }
    closedir(d);
    return n;
}

static void test_daemon_inputs(void **state)
{
    (void)state;
    assert_true(replay_dir("daemon-", fuzz_daemon_one) >= 2);
    /* ... and the daemon still works afterwards */
    assert_non_null(d);
    assert_true(sodnf_node_count(d, SODNF_NODE_MSG_BASE + SODNF_MSG_BAD_UTIME) + sodnf_node_count(d, SODNF_NODE_MSG_BASE + SODNF_MSG_BAD_DECODE) >= 1);
}

/* the file parsers' crash inputs, and the corpus the long runs kept
 * (fuzz/corpus/files): every one is read again without a fault */
static void test_file_inputs(void **state)
{
    (void)state;
    int n = replay_dir("files-", fuzz_files_one);
    DIR *dd = opendir("fuzz/corpus/files");
    assert_non_null(dd);
    struct dirent *e;
    while ((e = readdir(dd))) {
        if (e->d_name[0] == '.')
            continue;
        char p[512];
        snprintf(p, sizeof p, "fuzz/corpus/files/%s", e->d_name);
        FILE *f = fopen(p, "rb");
        if (!f)
            continue;
        static uint8_t buf[1 << 16];
        size_t len = fread(buf, 1, sizeof buf, f);
        fclose(f);
        fuzz_files_one(buf, len);
        n++;
    }
    closedir(dd);
    assert_true(n >= 8);
    unlink(path);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_daemon_inputs),
        cmocka_unit_test(test_file_inputs),
    };
    int r = cmocka_run_group_tests_name("fuzz regressions", tests, NULL, NULL);
    if (d)
        sodnf_node_destroy(d);
    if (lcm)
        lcm_destroy(lcm);
    return r;
}
