/*
 * What a user of the installed library sees: `make test` installs into
 * $SODNF_STAGE (build/stage), and these tests build small programs against
 * it with pkg-config alone, run them, and check the tree's shape (exported
 * symbols, headers that stand alone, includes that point only downward).
 */
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sodnf/sodnf.h"
#include "toolutil.h"

static char dir[64];
static char stage[4096];

static int setup(void **state)
{
    (void)state;
    const char *s = getenv("SODNF_STAGE");
    snprintf(stage, sizeof stage, "%s", s ? s : "build/stage");
    tmpdir(dir, sizeof dir);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    rmtree(dir);
    return 0;
}

static int exists(const char *rel)
{
    char p[4600];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", stage, rel);
    return stat(p, &st) == 0;
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

/* Build src with `CC ... $(pkg-config --cflags --libs PKG)` and run it with
 * the staged libraries; its stdout is returned (static buffer). */
static char *build_and_run(const char *cc, const char *lang, const char *src, const char *pkg)
{
    char cmd[16384], exe[200], out[260];
    snprintf(exe, sizeof exe, "%s/user_%s_%s", dir, pkg, lang);
    snprintf(out, sizeof out, "%s.out", exe);
    snprintf(cmd, sizeof cmd,
             "PKG_CONFIG_PATH='%s/lib/pkgconfig' && export PKG_CONFIG_PATH && "
             "%s -x %s %s -Wall -Wextra -Werror -o '%s' '%s' $(pkg-config --cflags --libs %s) && "
             "LD_LIBRARY_PATH='%s/lib' '%s' > '%s'",
             stage, cc, lang, !strcmp(lang, "c") ? "-std=c11 -Wpedantic" : "-std=c++17", exe, src,
             pkg, stage, exe, out);
    assert_int_equal(run_status(cmd), 0);
    return slurp(out);
}

static const char *user_core =
    "#include <stdio.h>\n"
    "#include <string.h>\n"
    "#include <sodnf/sodnf.h>\n"
    "#include <sodnf/version.h>\n"
    "int main(void)\n"
    "{\n"
    "    if (strcmp(sodnf_version(), SODNF_VERSION) != 0)\n"
    "        return 3;\n"
    "    sodnf_params_t p;\n"
    "    sodnf_params_default(&p);\n"
    "    p.n_obs = 20;\n"
    "    char err[256];\n"
    "    sodnf_t *s = sodnf_create(&p, err, sizeof err);\n"
    "    if (!s) {\n"
    "        fprintf(stderr, \"%s\\n\", err);\n"
    "        return 1;\n"
    "    }\n"
    "    float q[20];\n"
    "    sodnf_peak_t c;\n"
    "    int valid = 0;\n"
    "    for (int k = 0; k < 12; k++) {\n"
    "        for (int i = 0; i < 20; i++)\n"
    "            q[i] = (float)((i * 7 + k * 3) % 11) - 5.0f;\n"
    "        if (sodnf_present(s, q, &c) < 0)\n"
    "            return 2;\n"
    "        valid += c.valid;\n"
    "    }\n"
    "    printf(\"valid %d centre %.6f n_som %d\\n\", valid, c.centre, sodnf_get_params(s)->n_som);\n"
    "    sodnf_destroy(s);\n"
    "    return 0;\n"
    "}\n";

/* The same presentations in this process, with the library of the build
 * tree: the installed shared library must compute the same. */
static void expected_core(char *buf, size_t len)
{
    sodnf_params_t p;
    sodnf_params_default(&p);
    p.n_obs = 20;
    char err[256];
    sodnf_t *s = sodnf_create(&p, err, sizeof err);
    assert_non_null(s);
    float q[20];
    sodnf_peak_t c;
    int valid = 0;
    for (int k = 0; k < 12; k++) {
        for (int i = 0; i < 20; i++)
            q[i] = (float)((i * 7 + k * 3) % 11) - 5.0f;
        assert_int_equal(sodnf_present(s, q, &c), 0);
        valid += c.valid;
    }
    snprintf(buf, len, "valid %d centre %.6f n_som %d\n", valid, c.centre, p.n_som);
    sodnf_destroy(s);
}

static void test_core_program_with_pkg_config(void **state)
{
    (void)state;
    char src[200], want[200];
    snprintf(src, sizeof src, "%s/user.c", dir);
    write_file(src, user_core);
    expected_core(want, sizeof want);
    char *got = build_and_run("cc", "c", src, "sodnf");
    assert_non_null(got);
    assert_string_equal(got, want);
    /* the headers' extern "C" guards: the same program as C++ links */
    got = build_and_run("g++", "c++", src, "sodnf");
    assert_non_null(got);
    assert_string_equal(got, want);
}

static const char *user_lcm =
    "#include <stdio.h>\n"
    "#include <string.h>\n"
    "#include <sodnf/lcm/msg.h>\n"
    "int main(void)\n"
    "{\n"
    "    sodnf_joints_frame_t f, g;\n"
    "    memset(&f, 0, sizeof f);\n"
    "    f.utime = 123456;\n"
    "    f.body_id = 7;\n"
    "    f.joint_set = SODNF_JOINT_SET_KINECT_V2;\n"
    "    f.num_joints = 25;\n"
    "    for (int j = 0; j < 25; j++) {\n"
    "        f.position[j][0] = 0.01f * (float)j;\n"
    "        f.state[j] = SODNF_JOINT_TRACKED;\n"
    "    }\n"
    "    unsigned char buf[4096];\n"
    "    int n = sodnf_msg_encode_frame(&f, buf, sizeof buf);\n"
    "    if (n <= 0 || sodnf_msg_decode_frame(buf, n, &g) != SODNF_MSG_OK)\n"
    "        return 1;\n"
    "    int same = g.utime == f.utime && g.body_id == 7 && g.position[24][0] == f.position[24][0];\n"
    "    buf[n / 2] ^= 0xff;\n"
    "    printf(\"%d bytes, round trip %s, fingerprint %s\\n\", n, same ? \"ok\" : \"WRONG\",\n"
    "           sodnf_msg_decode_frame(buf, 7, &g) == SODNF_MSG_BAD_DECODE ? \"checked\" : \"NOT CHECKED\");\n"
    "    return 0;\n"
    "}\n";

static void test_lcm_program_with_pkg_config(void **state)
{
    (void)state;
    char src[200];
    snprintf(src, sizeof src, "%s/user_lcm.c", dir);
    write_file(src, user_lcm);
    char *got = build_and_run("cc", "c", src, "sodnf-lcm");
    assert_non_null(got);
    assert_non_null(strstr(got, "round trip ok, fingerprint checked"));
}

/* The example program of docs/programs.md (docs/examples/learn_from_files.c), built
 * exactly as its comment says: pkg-config and an rpath, no
 * LD_LIBRARY_PATH. Its centres must be the daemon's for the same files
 * (sodnf-import, sodnfd --replay, sodnf-log), to the 6 decimals both print. */
static void test_example_program(void **state)
{
    (void)state;
    char cmd[16384], exe[200], out[260], imp[256], d[256], lg[256], cwd[4096];
    assert_non_null(getcwd(cwd, sizeof cwd));
    snprintf(exe, sizeof exe, "%s/learn_from_files", dir);
    snprintf(out, sizeof out, "%s/example.csv", dir);
    static const char *runs[][2] = {{"bvh", "tests/fixtures/bvh/boxing_toes.bvh tests/fixtures/bvh/cmu_01_01.bvh"},
                                    {"kard", "tests/fixtures/kard/a15_s01_e01_realworld.txt tests/fixtures/kard/a15_s02_e01_realworld.txt"}};
    snprintf(cmd, sizeof cmd,
             "PKG_CONFIG_PATH='%s/lib/pkgconfig' && export PKG_CONFIG_PATH && unset LD_LIBRARY_PATH && "
             "cc -std=c11 -Wall -Wextra -Wpedantic -Werror docs/examples/learn_from_files.c -o '%s' "
             "$(pkg-config --cflags --libs sodnf-offline) -Wl,-rpath,$(pkg-config --variable=libdir sodnf) && "
             "'%s' %s %s > '%s' 2>/dev/null && '%s' %s %s >> '%s' 2>/dev/null",
             stage, exe, exe, runs[0][0], runs[0][1], out, exe, runs[1][0], runs[1][1], out);
    assert_int_equal(run_status(cmd), 0);
    /* the daemon's centres for the same files */
    tool("sodnf-import", imp, sizeof imp);
    tool("sodnfd", d, sizeof d);
    tool("sodnf-log", lg, sizeof lg);
    for (int r = 0; r < 2; r++) {
        snprintf(cmd, sizeof cmd,
                 "cd '%s' && '%s' %s %s --out '%s/i.lcm' 2>/dev/null && '%s' --replay '%s/i.lcm' --out '%s/o.lcm' "
                 "2>/dev/null && '%s' --replay '%s/o.lcm' --centroids '%s/c.csv' 2>/dev/null && "
                 "grep -v '^#' '%s/c.csv' | tail -n +2 >> '%s/daemon.csv' && rm -f '%s/i.lcm' '%s/o.lcm' '%s/c.csv'",
                 cwd, imp, runs[r][0], runs[r][1], dir, d, dir, dir, lg, dir, dir, dir, dir, dir, dir, dir);
        assert_int_equal(run_status(cmd), 0);
    }
    char dp[300];
    snprintf(dp, sizeof dp, "%s/daemon.csv", dir);
    FILE *e = fopen(out, "r"), *g = fopen(dp, "r");
    assert_non_null(e);
    assert_non_null(g);
    char a[4096], b[4096];
    int rows = 0, valid = 0;
    while (fgets(a, sizeof a, e)) {
        if (!strncmp(a, "label,", 6))
            continue;
        assert_non_null(fgets(b, sizeof b, g));
        /* daemon: demo_index,utime,label,valid,centre,... */
        char label[256], dl[256];
        double c = -1, dc;
        int dv;
        int n = sscanf(a, "%255[^,],%lf", label, &c);
        assert_int_equal(sscanf(b, "%*d,%*d,%255[^,],%d,%lf", dl, &dv, &dc), 3);
        assert_string_equal(label, dl);
        assert_int_equal(n == 2, dv);
        if (dv) {
            assert_true(fabs(c - dc) < 5e-7);
            valid++;
        }
        rows++;
    }
    assert_null(fgets(b, sizeof b, g));
    fclose(e);
    fclose(g);
    assert_int_equal(rows, 4);
    assert_true(valid >= 2); /* a fresh field's first presentation may form no peak */
}

static void test_installed_files(void **state)
{
    (void)state;
    static const char *want[] = {
        "bin/sodnfd", "bin/sodnf-log", "bin/sodnf-group", "bin/sodnf-plot",
        "lib/libsodnf.a", "lib/libsodnf.so", "lib/libsodnf-lcm.so", "lib/libsodnf-offline.so",
        "lib/pkgconfig/sodnf.pc", "lib/pkgconfig/sodnf-lcm.pc", "lib/pkgconfig/sodnf-offline.pc",
        "include/sodnf/sodnf.h", "include/sodnf/pipeline.h", "include/sodnf/lcm/node.h",
        "include/sodnf/lcm/sodnf_skeleton_t.h", "include/sodnf/offline/sim.h",
        "share/sodnf/lcmtypes/sodnf_skeleton_t.lcm", "share/sodnf/lcmtypes/sodnf_marker_t.lcm",
        "share/sodnf/python/sodnf/centroid_t.py", "bin/sodnf-view", "share/man/man1/sodnf-view.1",
        "share/man/man1/sodnfd.1", "share/man/man1/sodnf-log.1", "share/man/man1/sodnf-trial.1",
        "lib/systemd/system/sodnfd.service", "bin/sodnf-bench", "bin/sodnf-demo-engine",
        "share/man/man1/sodnf-bench.1", "share/man/man1/sodnf-demo-engine.1", "bin/sodnf-import",
        "include/sodnf/offline/import.h", "include/sodnf/error.h",
        "share/doc/sodnf/examples/learn_from_files.c", "bin/sodnf-mark", "share/man/man1/sodnf-mark.1",
        "bin/sodnf-bridge-mediapipe", "share/sodnf/bridge/requirements.txt", "share/man/man1/sodnf-bridge-mediapipe.1"};
    for (size_t i = 0; i < sizeof want / sizeof want[0]; i++)
        if (!exists(want[i]))
            fail_msg("not installed: %s/%s", stage, want[i]);
    /* private headers stay private */
    assert_false(exists("include/sodnf/kernels.h"));
    assert_false(exists("include/sodnf/cli.h"));
    char man[4600];
    snprintf(man, sizeof man, "%s/share/man/man1/sodnfd.1", stage);
    char *t = slurp(man);
    assert_non_null(t);
    assert_non_null(strstr(t, "replay"));
}

/* Every symbol a shared library exports carries the library's prefix
 * (lcm-gen's own helpers are __sodnf_...). */
static void test_exported_symbols_are_prefixed(void **state)
{
    (void)state;
    static const char *libs[] = {"libsodnf.so", "libsodnf-lcm.so", "libsodnf-offline.so"};
    for (int i = 0; i < 3; i++) {
        char cmd[5000], out[200];
        snprintf(out, sizeof out, "%s/syms.txt", dir);
        snprintf(cmd, sizeof cmd, "nm -D --defined-only '%s/lib/%s' | awk '{print $3}' > '%s'",
                 stage, libs[i], out);
        assert_int_equal(run_status(cmd), 0);
        FILE *f = fopen(out, "r");
        assert_non_null(f);
        char line[512];
        int n = 0;
        while (fgets(line, sizeof line, f)) {
            line[strcspn(line, "\n")] = 0;
            if (!line[0])
                continue;
            n++;
            if (strncmp(line, "sodnf_", 6) != 0 && strncmp(line, "__sodnf_", 8) != 0)
                fail_msg("%s exports '%s' without the sodnf_ prefix", libs[i], line);
        }
        fclose(f);
        assert_true(n > 10);
    }
}

/* Each installed header compiles on its own, strictly, as C and C++. */
static void test_headers_stand_alone(void **state)
{
    (void)state;
    static const char *sub[] = {"", "/lcm", "/offline"};
    int n = 0;
    for (int s = 0; s < 3; s++) {
        char d[4600];
        snprintf(d, sizeof d, "%s/include/sodnf%s", stage, sub[s]);
        DIR *dp = opendir(d);
        assert_non_null(dp);
        struct dirent *e;
        while ((e = readdir(dp))) {
            size_t l = strlen(e->d_name);
            if (l < 3 || strcmp(e->d_name + l - 2, ".h") != 0)
                continue;
            char cmd[24000];
            snprintf(cmd, sizeof cmd,
                     "echo '#include \"%s/%s\"' | cc -std=c11 -Wall -Wextra -Wpedantic -Werror "
                     "-fsyntax-only -I'%s/include' -x c - && "
                     "echo '#include \"%s/%s\"' | g++ -std=c++17 -Wall -Wextra -Werror "
                     "-fsyntax-only -I'%s/include' -x c++ -",
                     d, e->d_name, stage, d, e->d_name, stage);
            if (run_status(cmd) != 0)
                fail_msg("%s/%s does not compile on its own", d, e->d_name);
            n++;
        }
        closedir(dp);
    }
    assert_true(n >= 20);
}

/* Includes point only downward: the core knows neither the offline modules
 * nor LCM; the offline modules do not know LCM; no library includes a
 * program's header. */
static int grep_dir(const char *d, const char *const *banned, int nb)
{
    DIR *dp = opendir(d);
    if (!dp)
        fail_msg("no %s (run the tests from the repository's top)", d);
    struct dirent *e;
    int bad = 0;
    while ((e = readdir(dp))) {
        if (e->d_name[0] == '.')
            continue;
        char p[600];
        snprintf(p, sizeof p, "%s/%s", d, e->d_name);
        FILE *f = fopen(p, "r");
        if (!f)
            continue;
        char line[1024];
        while (fgets(line, sizeof line, f))
            if (strncmp(line, "#include", 8) == 0)
                for (int b = 0; b < nb; b++)
                    if (strstr(line, banned[b])) {
                        fprintf(stderr, "%s: %s", p, line);
                        bad++;
                    }
        fclose(f);
    }
    closedir(dp);
    return bad;
}

static void test_includes_point_downward(void **state)
{
    (void)state;
    static const char *core_ban[] = {"sodnf/lcm/", "sodnf/offline/", "lcm/", "cli.h", "_t.h\""};
    static const char *offline_ban[] = {"sodnf/lcm/", "lcm/", "cli.h", "_t.h\""};
    static const char *lcm_ban[] = {"sodnf/offline/", "cli.h"};
    int bad = grep_dir("src/core", core_ban, 5) + grep_dir("include/sodnf", core_ban, 5) +
              grep_dir("src/offline", offline_ban, 4) + grep_dir("include/sodnf/offline", offline_ban, 4) +
              grep_dir("src/lcm", lcm_ban, 2) + grep_dir("include/sodnf/lcm", lcm_ban, 2);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_installed_files),
        cmocka_unit_test(test_core_program_with_pkg_config),
        cmocka_unit_test(test_lcm_program_with_pkg_config),
        cmocka_unit_test(test_example_program),
        cmocka_unit_test(test_exported_symbols_are_prefixed),
        cmocka_unit_test(test_headers_stand_alone),
        cmocka_unit_test(test_includes_point_downward),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
