/*
 * The programs under faults, one class at a time (docs/reliability.md):
 * one owner per checkpoint, damaged logs, outputs that would destroy
 * inputs, signals during a paced replay, failed writes, bad config files.
 * Everything runs the real binaries on a log of 40 demonstrations.
 */
#include "testutil.h"

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "fk.h"
#include "sodnf/lcm/log.h"
#include "toolutil.h"

static char dir[64], logp[160], d_bin[512], log_bin[512];

static int setup(void **state)
{
    (void)state;
    tmpdir(dir, sizeof dir);
    snprintf(logp, sizeof logp, "%s/in.lcmlog", dir);
    write_class_log(logp, 4, 10, 21, 0.3);
    tool("sodnfd", d_bin, sizeof d_bin);
    tool("sodnf-log", log_bin, sizeof log_bin);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    rmtree(dir);
    return 0;
}

static int exists(const char *p)
{
    struct stat st;
    return stat(p, &st) == 0;
}

/* stderr of a command into dir/err.txt; returns its exit status */
static int run_err(const char *cmd)
{
    char full[4096];
    snprintf(full, sizeof full, "{ %s ; } 2> '%s/err.txt'", cmd, dir);
    return run_status(full);
}

static const char *err_text(void)
{
    char p[128];
    snprintf(p, sizeof p, "%s/err.txt", dir);
    char *t = slurp(p);
    return t ? t : "";
}

/* The number of centroids in a replay's output log. */
static int centroids_in(const char *out)
{
    char cmd[1024], csv[160];
    snprintf(csv, sizeof csv, "%s/count.csv", dir);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --centroids '%s' 2>/dev/null", log_bin, out, csv);
    if (run_status(cmd) != 0)
        return -1;
    char *t = slurp(csv);
    int n = 0;
    for (char *p = t; p && *p; p++)
        if (*p == '\n' && p[1] && p[1] != '#' && p[1] != 'd')
            n++;
    return n;
}

/* A paced replay (--speed) takes the same wall time on any machine, but
 * the waits before a signal grow with test_slow(): the replay is slowed
 * as much, so the signal still lands part way (under emulation the
 * waits are 8 times longer and a replay at 20x had finished). */
static double replay_speed(void) { return 20.0 / test_slow(); }

static void test_one_owner_per_checkpoint(void **state)
{
    (void)state;
    char ck[160], out1[160], out2[160], cmd[2048];
    snprintf(ck, sizeof ck, "%s/shared.ck", dir);
    snprintf(out1, sizeof out1, "%s/o1.lcmlog", dir);
    snprintf(out2, sizeof out2, "%s/o2.lcmlog", dir);
    /* a slow replay holds the checkpoint ... */
    pid_t pid = fork();
    if (pid == 0) {
        execl(d_bin, d_bin, "--replay", logp, "--out", out1, "--checkpoint", ck, "--speed", "1", (char *)NULL);
        _exit(127);
    }
    struct timespec ts = {0, 300 * 1000 * 1000};
    nanosleep(&ts, NULL);
    /* ... a second process is refused, naming it, and changes nothing */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --checkpoint '%s'", d_bin, logp, out2, ck);
    assert_int_equal(run_err(cmd), 1); /* a failure, not a wrong command line */
    char want[64];
    snprintf(want, sizeof want, "in use by process %ld", (long)pid);
    if (!strstr(err_text(), want))
        fail_msg("no '%s' in: %s", want, err_text());
    assert_false(exists(out2));
    /* the same file through another spelling is the same checkpoint: a
     * symbolic link to it, and a path through "." (the lock is the file's) */
    char alias[160], alias2[200];
    snprintf(alias, sizeof alias, "%s/alias.ck", dir);
    unlink(alias);
    assert_int_equal(symlink("shared.ck", alias), 0);
    snprintf(alias2, sizeof alias2, "%s/./shared.ck", dir);
    const char *others[] = {alias, alias2};
    for (int i = 0; i < 2; i++) {
        snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --checkpoint '%s'", d_bin, logp, out2, others[i]);
        assert_int_equal(run_err(cmd), 1);
        if (!strstr(err_text(), want))
            fail_msg("%s: no '%s' in: %s", others[i], want, err_text());
        assert_false(exists(out2));
    }
    kill(pid, SIGTERM);
    int st;
    waitpid(pid, &st, 0);
    /* stopped by a signal: says so, exits 128 + 15, keeps what it learnt */
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 128 + SIGTERM);
    /* the lock went with the process: now it is free */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --checkpoint '%s' --fresh", d_bin, logp, out2, ck);
    assert_int_equal(run_err(cmd), 0);
}

/* Offset of event k of a log (its header), by the project's reader. */
static long event_offset(const char *path, int k)
{
    char err[512];
    sodnf_log_reader_t *r = sodnf_log_open(path, 0, err, sizeof err);
    assert_non_null(r);
    sodnf_log_event_t ev;
    long off = -1;
    for (int i = 0; i <= k && sodnf_log_next(r, &ev, err, sizeof err) > 0; i++)
        off = (long)ev.offset;
    sodnf_log_close(r);
    return off;
}

/* An event whose channel name holds a NUL would read as its first part
 * (a forged "SKELETON\0..." as a skeleton): damage, refused before
 * anything is learnt; skipped and counted with --skip_damaged. */
static void test_channel_with_nul_is_damage(void **state)
{
    (void)state;
    char bad[160], out[160], cmd[2048];
    snprintf(bad, sizeof bad, "%s/nul.lcmlog", dir);
    snprintf(out, sizeof out, "%s/nul_out.lcmlog", dir);
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", logp, bad);
    assert_int_equal(run_status(cmd), 0);
    /* event 100's channel "SKELETON" -> "SKEL\0TON" (same length: the log stays whole) */
    long off = event_offset(bad, 100);
    FILE *f = fopen(bad, "r+b");
    assert_non_null(f);
    unsigned char h[28];
    assert_int_equal(fseek(f, off, SEEK_SET), 0);
    assert_int_equal(fread(h, 1, 28, f), 28);
    assert_int_equal(fseek(f, off + 28 + 4, SEEK_SET), 0);
    assert_int_equal(fputc(0, f), 0);
    assert_int_equal(fclose(f), 0);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s'", d_bin, bad, out);
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "a channel name with a NUL byte"));
    assert_false(exists(out));
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --skip_damaged", d_bin, bad, out);
    run_err(cmd);
    assert_true(exists(out));
}

static void test_damaged_log_is_an_error(void **state)
{
    (void)state;
    char bad[160], out[160], ck[160], cmd[2048];
    snprintf(bad, sizeof bad, "%s/bad.lcmlog", dir);
    snprintf(out, sizeof out, "%s/bad_out.lcmlog", dir);
    snprintf(ck, sizeof ck, "%s/bad.ck", dir);
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", logp, bad);
    assert_int_equal(run_status(cmd), 0);
    /* one bad length byte in the header of event 200 */
    long off = event_offset(bad, 200);
    assert_true(off > 0);
    FILE *f = fopen(bad, "r+b");
    fseek(f, off + 24, SEEK_SET); /* the data length's high byte */
    fputc(0x7f, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --checkpoint '%s'", d_bin, bad, out, ck);
    assert_int_equal(run_err(cmd), 1);
    char want[64];
    snprintf(want, sizeof want, "damaged at byte %ld", off);
    if (!strstr(err_text(), want) || !strstr(err_text(), "after event 200"))
        fail_msg("the error does not say where: %s", err_text());
    /* nothing learnt, nothing written */
    assert_false(exists(out));
    assert_false(exists(ck));
    /* skipping damage, on request: the rest is read and counted */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --skip_damaged", d_bin, bad, out);
    assert_int_equal(run_err(cmd), 0);
    assert_non_null(strstr(err_text(), "damaged stretches"));
    int n = centroids_in(out);
    assert_true(n >= 38 && n <= 40);
    /* a directory, garbage and an empty name are no logs */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s/x.lcmlog'", d_bin, dir, dir);
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "directory"));
    snprintf(cmd, sizeof cmd, "head -c 5000 /dev/urandom > '%s/garbage' && '%s' --replay '%s/garbage' --out '%s/x.lcmlog'",
             dir, d_bin, dir, dir);
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "damaged at byte 0"));
    /* the logger and the angle tool refuse it too */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --centroids '%s/c.csv'", log_bin, bad, dir);
    assert_int_equal(run_err(cmd), 1);
    snprintf(bad + strlen(bad) - 7, 8, ".csv"); /* no table left */
    char table[160];
    snprintf(table, sizeof table, "%s/c.csv", dir);
    assert_false(exists(table));
}

static void test_outputs_never_destroy_inputs(void **state)
{
    (void)state;
    char cmd[2048], copy[160], fifo[160];
    snprintf(copy, sizeof copy, "%s/keep.lcmlog", dir);
    snprintf(cmd, sizeof cmd, "cp '%s' '%s'", logp, copy);
    assert_int_equal(run_status(cmd), 0);
    /* --out equal to the recording */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s'", d_bin, logp, logp);
    assert_int_equal(run_err(cmd), 2);
    assert_non_null(strstr(err_text(), "refusing to overwrite"));
    snprintf(cmd, sizeof cmd, "cmp -s '%s' '%s'", logp, copy);
    assert_int_equal(run_status(cmd), 0);
    /* two names for one output: the simulator's log and its trajectories */
    char sim[256];
    tool("sodnf-sim", sim, sizeof sim);
    snprintf(cmd, sizeof cmd, "'%s' --out '%s/two.lcmlog' --count 1 --trajectories '%s/./two.lcmlog'", sim, dir, dir);
    assert_int_equal(run_err(cmd), 2);
    assert_non_null(strstr(err_text(), "are the same file"));
    /* a FIFO as checkpoint: refused at once, no hang */
    snprintf(fifo, sizeof fifo, "%s/ck.fifo", dir);
    assert_int_equal(mkfifo(fifo, 0644), 0);
    snprintf(cmd, sizeof cmd, "timeout 20 '%s' --replay '%s' --out '%s/o.lcmlog' --checkpoint '%s'", d_bin, logp, dir,
             fifo);
    assert_int_equal(run_err(cmd), 2);
    assert_non_null(strstr(err_text(), "FIFO"));
    /* a device as the logger's table */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --centroids /dev/null", log_bin, logp);
    assert_int_equal(run_err(cmd), 2);
    /* a symlinked checkpoint stays a link, the file it names is written */
    char real[160], link[160];
    snprintf(real, sizeof real, "%s/real.ck", dir);
    snprintf(link, sizeof link, "%s/link.ck", dir);
    assert_int_equal(symlink("real.ck", link), 0);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s/o3.lcmlog' --checkpoint '%s'", d_bin, logp, dir, link);
    assert_int_equal(run_err(cmd), 0);
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    assert_true(exists(real));
}

static void test_signals_never_end_work(void **state)
{
    (void)state;
    char out[160], cmd[1024];
    snprintf(out, sizeof out, "%s/paced.lcmlog", dir);
    /* a paced replay (~2.5 s) under SIGUSR1 and SIGHUP: it runs to the end */
    pid_t pid = fork();
    if (pid == 0) {
        execl(d_bin, d_bin, "--replay", logp, "--out", out, "--speed", "40", (char *)NULL);
        _exit(127);
    }
    /* the signals once it runs (its handlers in place): at once natively,
     * later on an emulated target */
    double k = test_slow();
    struct timespec start = {(time_t)(0.1 * (k - 1)), (long)(fmod(0.1 * (k - 1), 1) * 1e9)};
    nanosleep(&start, NULL);
    for (int i = 0; i < 20; i++) {
        struct timespec ts = {0, 60 * 1000 * 1000};
        nanosleep(&ts, NULL);
        kill(pid, i % 2 ? SIGHUP : SIGUSR1);
    }
    int st;
    waitpid(pid, &st, 0);
    assert_true(WIFEXITED(st));
    assert_int_equal(WEXITSTATUS(st), 0);
    assert_int_equal(centroids_in(out), 40);
    /* SIGINT stops it, and it says so */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --speed %.3f & p=$!; sleep %.1f; kill -INT $p; wait $p",
             d_bin, logp, out, replay_speed(), 0.5 * k);
    assert_int_equal(run_err(cmd), 128 + SIGINT);
    assert_non_null(strstr(err_text(), "stopped by SIGINT"));
}

static void test_failed_writes_fail(void **state)
{
    (void)state;
    char out[160], cmd[2048], table[160];
    snprintf(out, sizeof out, "%s/full.lcmlog", dir);
    snprintf(table, sizeof table, "%s/full.csv", dir);
    /* the file-size limit stands in for a full disk */
    snprintf(cmd, sizeof cmd, "trap '' XFSZ; ulimit -f 64; '%s' --replay '%s' --out '%s'", d_bin, logp, out);
    assert_int_equal(run_err(cmd), 1);
    assert_false(exists(out));
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s'", d_bin, logp, out);
    assert_int_equal(run_status(cmd), 0);
    snprintf(cmd, sizeof cmd, "trap '' XFSZ; ulimit -f 4; '%s' --replay '%s' --centroids '%s'", log_bin, out, table);
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "failed"));
    assert_false(exists(table));
    snprintf(cmd, sizeof cmd, "trap '' XFSZ; ulimit -f 4; '%s' '%s' > '%s'", tool("sodnf-angles", out, sizeof out),
             logp, table);
    assert_int_equal(run_err(cmd), 1);
    /* the same without the shell's help: the programs handle SIGXFSZ
     * themselves (the default action would kill them, temporaries left) */
    snprintf(out, sizeof out, "%s/full.lcmlog", dir);
    snprintf(cmd, sizeof cmd, "rm -f '%s'; (ulimit -f 64; exec '%s' --replay '%s' --out '%s')", out, d_bin, logp, out);
    assert_int_equal(run_err(cmd), 1);
    assert_false(exists(out));
    snprintf(cmd, sizeof cmd, "ls -A '%s' | grep -q '^\\.tmp\\.'", dir);
    assert_int_equal(run_status(cmd), 1); /* no temporary left */
    /* a closed pipe: the --follow lines stop, the table is still whole */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' 2>/dev/null", d_bin, logp, out);
    assert_int_equal(run_status(cmd), 0);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --centroids '%s' --follow 2>/dev/null | head -1 > /dev/null; "
                              "test \"$(grep -v '^#' '%s' | wc -l)\" -eq 41",
             log_bin, out, table, table);
    assert_int_equal(run_status(cmd), 0); /* the header and 40 centroids */
    /* one table that cannot be created: refused at the start, and the
     * other is not left header-only (it was, with a retry per message) */
    snprintf(cmd, sizeof cmd, "rm -f '%s'; '%s' --replay '%s' --centroids '%s' --angles '%s/no/such/dir/a.csv'", table,
             log_bin, out, table, dir);
    assert_int_equal(run_err(cmd), 1);
    assert_false(exists(table));
    assert_true(strlen(err_text()) < 400); /* said once */
    /* the same rule for the programs with several outputs: one that
     * cannot be created means none is written */
    char tr[256], im[256], an[256], vp[200], cp[200], kp[200];
    tool("sodnf-trial", tr, sizeof tr);
    tool("sodnf-import", im, sizeof im);
    tool("sodnf-angles", an, sizeof an);
    snprintf(vp, sizeof vp, "%s/aon.vec", dir);
    snprintf(cp, sizeof cp, "%s/aon.csv", dir);
    snprintf(kp, sizeof kp, "%s/aon.lcmlog", dir);
    snprintf(cmd, sizeof cmd, "'%s' '%s' --vectors '%s' --stats '%s/no/such/s.csv' > /dev/null", an, logp, vp, dir);
    assert_int_equal(run_err(cmd), 1);
    assert_false(exists(vp));
    snprintf(cmd, sizeof cmd, "'%s' --vectors '%s' --centroids '%s' --weights_out '%s/no/such/w.txt'", tr, vp, cp, dir);
    run_err(cmd); /* no vectors file: refused either way; now with one */
    snprintf(cmd, sizeof cmd, "'%s' '%s' --vectors '%s' > /dev/null 2>&1", an, logp, vp);
    assert_int_equal(run_status(cmd), 0);
    snprintf(cmd, sizeof cmd, "'%s' --vectors '%s' --centroids '%s' --weights_out '%s/no/such/w.txt'", tr, vp, cp, dir);
    assert_int_equal(run_err(cmd), 1);
    assert_false(exists(cp));
    snprintf(cmd, sizeof cmd, "'%s' kard tests/fixtures/kard --no-markers --out '%s' --truth '%s/no/such/t.csv'", im, kp,
             dir);
    assert_int_equal(run_err(cmd), 1);
    assert_false(exists(kp));
    snprintf(cmd, sizeof cmd, "ls -A '%s' | grep -q '^\\.tmp\\.'", dir);
    assert_int_equal(run_status(cmd), 1);
}

/* --logfile: a reopen on SIGHUP that fails falls back to the stderr the
 * daemon started with and says so there; one that cannot be written at
 * the start fails the start; the recording or the output as the log file
 * is refused. */
static void test_logfile_fallback(void **state)
{
    (void)state;
    char lf[200], orig[200], cmd[2048];
    snprintf(lf, sizeof lf, "%s/d.log", dir);
    snprintf(orig, sizeof orig, "%s/orig.err", dir);
    snprintf(cmd, sizeof cmd,
             "rm -rf '%s'; '%s' -u memq:// --logfile '%s' 2>'%s' & p=$!; sleep %.1f; rm -f '%s'; mkdir '%s'; "
             "kill -HUP $p; sleep %.1f; kill -INT $p; wait $p",
             lf, d_bin, lf, orig, 0.5 * test_slow(), lf, lf, 0.3 * test_slow());
    assert_int_equal(run_status(cmd), 0);
    char *t = slurp(orig);
    if (!t || !strstr(t, "cannot reopen --logfile") || !strstr(t, "messages go to the stderr sodnfd started with") ||
        !strstr(t, "stopping on SIGINT"))
        fail_msg("after a failed reopen the daemon said '%s'", t ? t : "");
    /* not writable at the start: nothing starts */
    snprintf(cmd, sizeof cmd, "'%s' -u memq:// --logfile '%s'", d_bin, lf); /* a directory now */
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "nothing started"));
    snprintf(cmd, sizeof cmd, "rmdir '%s'", lf);
    assert_int_equal(run_status(cmd), 0);
    /* the recording as the log file */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s/lo.lcmlog' --logfile '%s'", d_bin, logp, dir, logp);
    assert_int_equal(run_err(cmd), 2);
    assert_non_null(strstr(err_text(), "are the same file"));
}

static void test_config_files_validated(void **state)
{
    (void)state;
    char cfg[160], cmd[2048], bin[512];
    snprintf(cfg, sizeof cfg, "%s/c.conf", dir);
    FILE *f;
    /* '#' inside a value is kept; after a blank it is a comment */
    f = fopen(cfg, "w");
    fprintf(f, "checkpoint = /data/run#3/state.ck # the third run\nseed = 010\n");
    fclose(f);
    snprintf(cmd, sizeof cmd, "'%s' --config '%s' --print-config > '%s/pc.txt'", d_bin, cfg, dir);
    assert_int_equal(run_status(cmd), 0);
    char pc[160];
    snprintf(pc, sizeof pc, "%s/pc.txt", dir);
    char *t = slurp(pc);
    assert_non_null(strstr(t, "checkpoint = /data/run#3/state.ck\n"));
    assert_non_null(strstr(t, "seed = 10\n"));
    /* a key twice, learn = 0, a hand-set n_obs, one channel for two things */
    const char *bad[][2] = {{"k_bp = 0.5\nk_bp = 0.7\n", "already given on line 1"},
                            {"learn = 0\n", "always learns"},
                            {"n_obs = 77\n", "set from the layout"},
                            {"marker_channel = SKELETON\n", "every channel needs its own name"}};
    for (int i = 0; i < 4; i++) {
        f = fopen(cfg, "w");
        fputs(bad[i][0], f);
        fclose(f);
        snprintf(cmd, sizeof cmd, "'%s' --config '%s' --replay '%s' --out '%s/x.lcmlog'", d_bin, cfg, logp, dir);
        assert_int_equal(run_err(cmd), 2);
        if (!strstr(err_text(), bad[i][1]))
            fail_msg("'%s': no '%s' in %s", bad[i][0], bad[i][1], err_text());
    }
    /* analysis ranges past the data */
    char csv[160];
    snprintf(csv, sizeof csv, "%s/g.csv", dir);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s/g.lcmlog' && '%s' --replay '%s/g.lcmlog' --centroids '%s'",
             d_bin, logp, dir, log_bin, dir, csv);
    assert_int_equal(run_status(cmd), 0);
    snprintf(cmd, sizeof cmd, "'%s' '%s' --from 5000", tool("sodnf-group", bin, sizeof bin), csv);
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "past its 40 presentations"));
}

/* Each demo_index of a replay's output, counted. */
static void centroid_indices(const char *out, int *count, int n)
{
    char cmd[1024], csv[160];
    snprintf(csv, sizeof csv, "%s/idx.csv", dir);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --centroids '%s' 2>/dev/null", log_bin, out, csv);
    assert_int_equal(run_status(cmd), 0);
    memset(count, 0, sizeof(int) * (size_t)n);
    FILE *f = fopen(csv, "r");
    char line[512];
    while (fgets(line, sizeof line, f)) {
        int k;
        if (line[0] != '#' && line[0] != 'd' && sscanf(line, "%d,", &k) == 1 && k >= 0 && k < n)
            count[k]++;
    }
    fclose(f);
}

static void test_resume_knows_what_it_resumes(void **state)
{
    (void)state;
    char ck[160], out[160], other[160], cmd[2048];
    snprintf(ck, sizeof ck, "%s/r.ck", dir);
    snprintf(out, sizeof out, "%s/r.lcmlog", dir);
    snprintf(other, sizeof other, "%s/other.lcmlog", dir);
    /* an interrupted replay, then the same command again */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --checkpoint '%s' --speed %.3f & p=$!; sleep %.1f; "
                              "kill -INT $p; wait $p",
             d_bin, logp, out, ck, replay_speed(), 0.8 * test_slow());
    assert_int_equal(run_err(cmd), 128 + SIGINT);
    int count[64];
    centroid_indices(out, count, 64);
    int before = 0;
    for (int k = 0; k < 64; k++)
        before += count[k];
    assert_true(before > 0 && before < 40);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --checkpoint '%s'", d_bin, logp, out, ck);
    assert_int_equal(run_err(cmd), 0);
    /* every centroid exactly once */
    centroid_indices(out, count, 64);
    for (int k = 0; k < 40; k++)
        if (count[k] != 1)
            fail_msg("centroid %d appears %d times (%d before the resume)", k, count[k], before);
    assert_int_equal(count[40], 0);
    /* the merged OUT is the checkpoint's own: the same command once more
     * recognises it (nothing relearnt, nothing refused, every centroid
     * still once) */
    assert_int_equal(run_err(cmd), 0);
    assert_null(strstr(err_text(), "refusing"));
    centroid_indices(out, count, 64);
    for (int k = 0; k < 40; k++)
        if (count[k] != 1)
            fail_msg("after a second resume: centroid %d appears %d times: %s", k, count[k], err_text());
    /* killed with SIGKILL: the killed run's unfinished output is merged */
    snprintf(cmd, sizeof cmd, "rm -f '%s' '%s' && '%s' --replay '%s' --out '%s' --checkpoint '%s' --checkpoint_every 1 "
                              "--speed %.3f & p=$!; sleep %.1f; kill -KILL $p; wait $p",
             out, ck, d_bin, logp, out, ck, replay_speed(), 0.8 * test_slow());
    run_err(cmd);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --checkpoint '%s' --checkpoint_every 1", d_bin, logp, out,
             ck);
    assert_int_equal(run_err(cmd), 0);
    centroid_indices(out, count, 64);
    for (int k = 0; k < 40; k++)
        if (count[k] != 1)
            fail_msg("after SIGKILL: centroid %d appears %d times", k, count[k]);
    /* and the leftover is gone */
    snprintf(cmd, sizeof cmd, "ls -A '%s' | grep -q '^\\.tmp\\.'", dir);
    assert_int_equal(run_status(cmd), 1);
    /* a checkpoint of this recording does not resume another one */
    write_class_log(other, 4, 10, 99, 0.3);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s/o2.lcmlog' --checkpoint '%s'", d_bin, other, dir, ck);
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "another recording"));
    assert_null(strstr(err_text(), "resumed")); /* never said before a refusal */
    /* unless told: then nothing of it is skipped */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s/o2.lcmlog' --checkpoint '%s' --resume_other", d_bin, other,
             dir, ck);
    assert_int_equal(run_err(cmd), 0);
    char o2[160];
    snprintf(o2, sizeof o2, "%s/o2.lcmlog", dir);
    assert_int_equal(centroids_in(o2), 40);
}

/* Resuming a recording after a stop, when the checkpoint was learnt on
 * another one first (--resume_other): the same command again goes on
 * where this recording stopped, not at the checkpoint's total (it once
 * skipped 40 + k presentations of a 40-presentation recording and said
 * "replay done"). Stopped by SIGINT and by SIGKILL; OUT ends with this
 * recording's 40 centroids, indices 40..79, each once. */
static void test_resume_other_after_a_stop(void **state)
{
    (void)state;
    char ck[160], b[160], out[160], cmd[2048];
    snprintf(ck, sizeof ck, "%s/ro.ck", dir);
    snprintf(b, sizeof b, "%s/ro_b.lcmlog", dir);
    snprintf(out, sizeof out, "%s/ro_out.lcmlog", dir);
    write_class_log(b, 4, 10, 77, 0.3);
    for (int kill9 = 0; kill9 < 2; kill9++) {
        snprintf(cmd, sizeof cmd, "rm -f '%s' '%s'; '%s' --replay '%s' --out '%s/ro_a.lcmlog' --checkpoint '%s'", ck,
                 out, d_bin, logp, dir, ck);
        assert_int_equal(run_err(cmd), 0);
        snprintf(cmd, sizeof cmd,
                 "'%s' --replay '%s' --out '%s' --checkpoint '%s' --resume_other %s--speed %.3f & p=$!; sleep %.1f; "
                 "kill -%s $p; wait $p",
                 d_bin, b, out, ck, kill9 ? "--checkpoint_every 1 " : "", replay_speed(), 0.8 * test_slow(),
                 kill9 ? "KILL" : "INT");
        int rc = run_err(cmd);
        assert_int_equal(rc, kill9 ? 128 + SIGKILL : 128 + SIGINT);
        snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --checkpoint '%s' --resume_other%s", d_bin, b, out, ck,
                 kill9 ? " --checkpoint_every 1" : "");
        assert_int_equal(run_err(cmd), 0);
        int count[128];
        centroid_indices(out, count, 128);
        for (int k = 0; k < 128; k++)
            if (count[k] != (k >= 40 && k < 80))
                fail_msg("%s: centroid %d appears %d times: %s", kill9 ? "SIGKILL" : "SIGINT", k, count[k],
                         err_text());
    }
}

/* The checkpoint is never ahead of the outputs really written. A write
 * that fails stops the checkpoints (and fails the run); the same command
 * again then gives every centroid. An OUT that is not the one the
 * checkpoint was saved with (another run's, or gone) is never merged:
 * learning starts again from the start, and OUT holds every centroid,
 * exactly what an uninterrupted run writes. */
static void test_checkpoint_never_ahead_of_outputs(void **state)
{
    (void)state;
    char ck[160], out[160], ref[160], cmd[3000];
    snprintf(ck, sizeof ck, "%s/c.ck", dir);
    snprintf(out, sizeof out, "%s/c.lcmlog", dir);
    snprintf(ref, sizeof ref, "%s/ref.lcmlog", dir);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --seed 5", d_bin, logp, ref);
    assert_int_equal(run_err(cmd), 0);
    /* a full disk part of the way: outputs lost, checkpoints written before it */
    snprintf(cmd, sizeof cmd, "rm -f '%s' '%s'; trap '' XFSZ; ulimit -f 200; '%s' --replay '%s' --out '%s' --seed 5 "
                              "--checkpoint '%s' --checkpoint_every 2",
             ck, out, d_bin, logp, out, ck);
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "no checkpoint from now on"));
    assert_false(exists(out));
    /* the output failed before a checkpoint held a presentation: the same
     * command learns it all (nothing learnt is lost) */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --seed 5 --checkpoint '%s' --checkpoint_every 2", d_bin, logp,
             out, ck);
    assert_int_equal(run_err(cmd), 0);
    assert_int_equal(centroids_in(out), 40);
    int count[64];
    centroid_indices(out, count, 64);
    for (int k = 0; k < 40; k++)
        assert_int_equal(count[k], 1);
    /* and the same centroids as a run that never failed: the table rows */
    char a[200], b[200];
    snprintf(a, sizeof a, "%s/ref.csv", dir);
    snprintf(b, sizeof b, "%s/c.csv", dir);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --centroids '%s' && '%s' --replay '%s' --centroids '%s' && "
                              "cmp -s <(grep -v '^#' '%s') <(grep -v '^#' '%s')",
             log_bin, ref, a, log_bin, out, b, a, b);
    char bash[4200];
    snprintf(bash, sizeof bash, "bash -c \"%s\"", cmd); /* process substitution: bash */
    assert_int_equal(run_status(bash), 0);
    /* a foreign OUT: an interrupted run's checkpoint, then OUT replaced by
     * another run's output of the same length */
    snprintf(cmd, sizeof cmd, "rm -f '%s' '%s' && '%s' --replay '%s' --out '%s' --seed 5 --checkpoint '%s' "
                              "--checkpoint_every 1 --speed %.3f & p=$!; sleep %.1f; kill -INT $p; wait $p",
             out, ck, d_bin, logp, out, ck, replay_speed(), 0.8 * test_slow());
    assert_int_equal(run_err(cmd), 128 + SIGINT);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --seed 6", d_bin, logp, out);
    assert_int_equal(run_status(cmd), 0); /* another seed: other centroids */
    /* refused, the checkpoint and the foreign OUT left as they are ... */
    struct stat before, after;
    assert_int_equal(stat(ck, &before), 0);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --seed 5 --checkpoint '%s' --checkpoint_every 1", d_bin,
             logp, out, ck);
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "does not hold their centroids"));
    assert_int_equal(stat(ck, &after), 0);
    assert_int_equal(before.st_ino, after.st_ino);
    assert_int_equal(before.st_mtime, after.st_mtime);
    /* ... and --fresh learns anew */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --seed 5 --checkpoint '%s' --checkpoint_every 1 --fresh",
             d_bin, logp, out, ck);
    assert_int_equal(run_err(cmd), 0);
    centroid_indices(out, count, 64);
    for (int k = 0; k < 40; k++)
        if (count[k] != 1)
            fail_msg("after a foreign OUT: centroid %d appears %d times", k, count[k]);
    assert_int_equal(run_status(bash), 0); /* the same table as the run that never stopped */
}

/* Real-time options: each one not permitted stops the daemon at start
 * (exit 2) with what would permit it; nothing learnt, no output. Here
 * without any capability and with zero limits (what an unprivileged
 * service has); as root they are permitted. */
static void test_realtime_refused_cleanly(void **state)
{
    (void)state;
    char out[160], cmd[2048];
    snprintf(out, sizeof out, "%s/rt.lcmlog", dir);
    const char *drop = "prlimit --rtprio=0:0 --memlock=0:0 setpriv --bounding-set=-all --inh-caps=-all";
    struct {
        const char *opt, *says;
    } cases[] = {{"--rt_priority 20", "needs CAP_SYS_NICE"},
                 {"--lock_memory 1", "needs CAP_IPC_LOCK"},
                 {"--cpu_affinity 4096", "does not exist here"},
                 {"--cpu_affinity 0-x", "not a list of CPUs"}};
    for (int i = 0; i < 4; i++) {
#ifdef __SANITIZE_ADDRESS__
        /* AddressSanitizer replaces mlockall with a no-op that succeeds
         * (it cannot lock its shadow memory): the plain build checks it */
        if (i == 1)
            continue;
#endif
        snprintf(cmd, sizeof cmd, "rm -f '%s'; %s '%s' --replay '%s' --out '%s' %s", out, drop, d_bin, logp, out,
                 cases[i].opt);
        assert_int_equal(run_err(cmd), 2);
        if (!strstr(err_text(), cases[i].says))
            fail_msg("%s: want '%s' in:\n%s", cases[i].opt, cases[i].says, err_text());
        assert_false(exists(out));
    }
    if (geteuid() == 0) {
        snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s' --rt_priority 5 --cpu_affinity 0 --lock_memory 1",
                 d_bin, logp, out);
        assert_int_equal(run_err(cmd), 0);
        assert_non_null(strstr(err_text(), "real-time: SCHED_FIFO"));
        assert_int_equal(centroids_in(out), 40);
    }
}

/* sodnf-log given the daemon's input instead of its output says so: exit
 * 1, what the log holds and which log is wanted, no table. */
static void test_logger_told_the_input(void **state)
{
    (void)state;
    char table[160], cmd[1024];
    snprintf(table, sizeof table, "%s/wrong.csv", dir);
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --centroids '%s'", log_bin, logp, table);
    assert_int_equal(run_err(cmd), 1);
    assert_non_null(strstr(err_text(), "a log the daemon reads"));
    assert_non_null(strstr(err_text(), "sodnfd --replay"));
    assert_false(exists(table));
}

/* What the daemon says: a line per demonstration (live by default, here
 * asked for in a replay), with its figures. */
static void test_a_line_per_demonstration(void **state)
{
    (void)state;
    char cmd[1024];
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s/lines.lcmlog' --log_demos on", d_bin, logp, dir);
    assert_int_equal(run_err(cmd), 0);
    const char *t = err_text();
    int n = 0;
    for (const char *p = t; (p = strstr(p, "sodnfd: demo ")); p++)
        n++;
    assert_int_equal(n, 40);
    assert_non_null(strstr(t, "body 1: "));
    assert_non_null(strstr(t, "presented in "));
    /* and none by default in a replay */
    snprintf(cmd, sizeof cmd, "'%s' --replay '%s' --out '%s/lines.lcmlog'", d_bin, logp, dir);
    assert_int_equal(run_err(cmd), 0);
    assert_null(strstr(err_text(), "sodnfd: demo "));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_one_owner_per_checkpoint),
        cmocka_unit_test(test_damaged_log_is_an_error),
        cmocka_unit_test(test_channel_with_nul_is_damage),
        cmocka_unit_test(test_outputs_never_destroy_inputs),
        cmocka_unit_test(test_signals_never_end_work),
        cmocka_unit_test(test_failed_writes_fail),
        cmocka_unit_test(test_logfile_fallback),
        cmocka_unit_test(test_config_files_validated),
        cmocka_unit_test(test_resume_knows_what_it_resumes),
        cmocka_unit_test(test_resume_other_after_a_stop),
        cmocka_unit_test(test_checkpoint_never_ahead_of_outputs),
        cmocka_unit_test(test_realtime_refused_cleanly),
        cmocka_unit_test(test_logger_told_the_input),
        cmocka_unit_test(test_a_line_per_demonstration),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
