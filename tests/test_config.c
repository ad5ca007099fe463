#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sodnf/config.h"

typedef struct {
    int n;
    double x;
    int flag;
    uint64_t seed;
    char name[SODNF_CONFIG_STRING_MAX];
    int mode;
} opts_t;

static const sodnf_config_key_t keys[] = {
    {"n", SODNF_CONFIG_INT, offsetof(opts_t, n), 1, 100, "", "count", NULL},
    {"x", SODNF_CONFIG_DOUBLE, offsetof(opts_t, x), -1, 1, "m", "position", NULL},
    {"flag", SODNF_CONFIG_BOOL, offsetof(opts_t, flag), 0, 1, "", "switch", NULL},
    {"seed", SODNF_CONFIG_U64, offsetof(opts_t, seed), 0, 0, "", "seed", NULL},
    {"name", SODNF_CONFIG_STRING, offsetof(opts_t, name), 0, 0, "", "name", NULL},
    {"mode", SODNF_CONFIG_ENUM, offsetof(opts_t, mode), 0, 0, "", "mode", "first|nearest|id"},
};

static opts_t o;
static sodnf_config_group_t g = {keys, 6, &o};

static void expect_err(const char *k, const char *v, const char *needle)
{
    char err[256] = "";
    assert_int_equal(sodnf_config_set(&g, 1, k, v, err, sizeof err), -1);
    if (!strstr(err, needle))
        fail_msg("'%s' lacks '%s'", err, needle);
}

static void test_set_values(void **state)
{
    (void)state;
    char err[256];
    memset(&o, 0, sizeof o);
    assert_int_equal(sodnf_config_set(&g, 1, "n", "42", err, sizeof err), 0);
    assert_int_equal(o.n, 42);
    assert_int_equal(sodnf_config_set(&g, 1, "x", "-0.25", err, sizeof err), 0);
    assert_close(o.x, -0.25, 0);
    assert_int_equal(sodnf_config_set(&g, 1, "flag", "yes", err, sizeof err), 0);
    assert_int_equal(o.flag, 1);
    assert_int_equal(sodnf_config_set(&g, 1, "seed", "18446744073709551615", err, sizeof err), 0);
    assert_true(o.seed == UINT64_MAX);
    assert_int_equal(sodnf_config_set(&g, 1, "name", "robot", err, sizeof err), 0);
    assert_string_equal(o.name, "robot");
    assert_int_equal(sodnf_config_set(&g, 1, "mode", "nearest", err, sizeof err), 0);
    assert_int_equal(o.mode, 1);
}

static void test_bad_values_named(void **state)
{
    (void)state;
    expect_err("n", "0", "n:");
    expect_err("n", "12abc", "n:");
    expect_err("n", "", "n:");
    expect_err("x", "nan", "x:");
    expect_err("x", "2", "x:");
    expect_err("flag", "maybe", "flag:");
    expect_err("seed", "-1", "seed:");
    expect_err("mode", "closest", "mode:");
    expect_err("bogus", "1", "bogus: unknown key");
}

static void test_file_and_args(void **state)
{
    (void)state;
    char path[] = "/tmp/sodnf_cfg_XXXXXX", err[512];
    int fd = mkstemp(path);
    FILE *f = fdopen(fd, "w");
    fprintf(f, "# comment\n\n  n = 7   # trailing\nx=0.5\nmode = id\n");
    fclose(f);
    memset(&o, 0, sizeof o);
    assert_int_equal(sodnf_config_load_file(&g, 1, path, err, sizeof err), 0);
    assert_int_equal(o.n, 7);
    assert_close(o.x, 0.5, 0);
    assert_int_equal(o.mode, 2);
    f = fopen(path, "w");
    fprintf(f, "n = 7\nx = 9\n");
    fclose(f);
    assert_int_equal(sodnf_config_load_file(&g, 1, path, err, sizeof err), -1);
    assert_non_null(strstr(err, ":2: x:"));
    f = fopen(path, "w");
    fprintf(f, "just words\n");
    fclose(f);
    assert_int_equal(sodnf_config_load_file(&g, 1, path, err, sizeof err), -1);
    assert_non_null(strstr(err, ":1:"));
    unlink(path);
    assert_int_equal(sodnf_config_load_file(&g, 1, path, err, sizeof err), -1);

    char *argv[] = {"prog", "--n=9", "--x", "0.125", "--other", "--x"};
    int i = 1;
    assert_int_equal(sodnf_config_parse_arg(&g, 1, 6, argv, &i, err, sizeof err), 1);
    assert_int_equal(o.n, 9);
    i = 2;
    assert_int_equal(sodnf_config_parse_arg(&g, 1, 6, argv, &i, err, sizeof err), 1);
    assert_int_equal(i, 3);
    assert_close(o.x, 0.125, 0);
    i = 4;
    assert_int_equal(sodnf_config_parse_arg(&g, 1, 6, argv, &i, err, sizeof err), 0);
    i = 5;
    assert_int_equal(sodnf_config_parse_arg(&g, 1, 6, argv, &i, err, sizeof err), -1);
    /* a bare boolean switch */
    char *argv2[] = {"prog", "--flag", "--n=2", "--flag"};
    o.flag = 0;
    i = 1;
    assert_int_equal(sodnf_config_parse_arg(&g, 1, 4, argv2, &i, err, sizeof err), 1);
    assert_int_equal(o.flag, 1);
    assert_int_equal(i, 1);
    o.flag = 0;
    i = 3;
    assert_int_equal(sodnf_config_parse_arg(&g, 1, 4, argv2, &i, err, sizeof err), 1);
    assert_int_equal(o.flag, 1);
}

static void test_print_roundtrip(void **state)
{
    (void)state;
    char buf[2048], err[256];
    memset(&o, 0, sizeof o);
    o.n = 3;
    o.x = 0.1; /* not exact in binary: %.17g must still round-trip */
    o.mode = 2;
    strcpy(o.name, "a b");
    sodnf_config_snprint(buf, sizeof buf, &g, 1);
    opts_t saved = o;
    memset(&o, 0, sizeof o);
    char *line = strtok(buf, "\n");
    while (line) {
        char *eq = strstr(line, " = ");
        *eq = 0;
        assert_int_equal(sodnf_config_set(&g, 1, line, eq + 3, err, sizeof err), 0);
        line = strtok(NULL, "\n");
    }
    assert_memory_equal(&o, &saved, sizeof o);
}

/* A NUL inside a config line would cut a key or a name short: refused
 * with its line. */
static void test_nul_refused(void **state)
{
    (void)state;
    char path[] = "/tmp/sodnf_cfg_nul_XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    assert_int_equal(write(fd, "n = 5\nname = ab\0cd\n", 20), 20);
    close(fd);
    char err[256] = "";
    memset(&o, 0, sizeof o);
    assert_int_equal(sodnf_config_load_file(&g, 1, path, err, sizeof err), -1);
    assert_non_null(strstr(err, ":2: a NUL byte inside the line"));
    unlink(path);
}

/* --help lines: an empty string default reads "none", never "(default )" */
static void test_help_defaults(void **state)
{
    (void)state;
    memset(&o, 0, sizeof o);
    o.n = 7;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    sodnf_config_help(f, &g, 1);
    assert_int_equal(fclose(f), 0);
    assert_non_null(strstr(buf, "--n                    count (default 7)\n"));
    assert_non_null(strstr(buf, "--name                 name (default none)\n"));
    assert_null(strstr(buf, "(default )"));
    free(buf);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_set_values),
        cmocka_unit_test(test_bad_values_named),
        cmocka_unit_test(test_file_and_args),
        cmocka_unit_test(test_print_roundtrip),
        cmocka_unit_test(test_help_defaults),
        cmocka_unit_test(test_nul_refused),
    };
    return cmocka_run_group_tests_name("config", tests, NULL, NULL);
}
