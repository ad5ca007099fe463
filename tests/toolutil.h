#ifndef SODNF_TEST_TOOLUTIL_H
#define SODNF_TEST_TOOLUTIL_H
/* Helpers for tests that run the programs: where they are, temporary
 * files, and LCM logs written with the eventlog API. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sodnf/lcm/msg.h"
#include "sodnf/segment.h"

/* Path of a built program: $SODNF_BIN (set by tests/run.sh) or build/bin. */
static inline const char *tool(const char *name, char *buf, size_t len)
{
    const char *bin = getenv("SODNF_BIN");
    snprintf(buf, len, "%s/%s", bin ? bin : "build/bin", name);
    return buf;
}

/* How much slower than native the programs run: 1, or SODNF_TEST_SLOW
 * for an emulated target (make cross-test). Waits for a program to start
 * or to get somewhere are multiplied by it. */
static inline double test_slow(void)
{
    const char *s = getenv("SODNF_TEST_SLOW");
    double k = s ? atof(s) : 1;
    return k >= 1 ? k : 1;
}

/* A fresh temporary directory for one test; its path in dir. */
static inline void tmpdir(char *dir, size_t len)
{
    snprintf(dir, len, "/tmp/sodnf_test_XXXXXX");
    if (!mkdtemp(dir))
        abort();
}

/* Exit status of a shell command (-1 if it did not exit). */
static inline int run_status(const char *cmd)
{
    int r = system(cmd);
    return WIFEXITED(r) ? WEXITSTATUS(r) : -1;
}

/* The first 64 KiB of a file as a string (a static buffer), NULL if none. */
static inline char *slurp(const char *path)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return NULL;
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    buf[n] = 0;
    fclose(f);
    return buf;
}

static inline void rmtree(const char *dir)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
}

/* A temporary directory `dir` for a test program, with cmocka group
 * setup and teardown functions that make and remove it. */
#define TMPDIR_FIXTURE                                                                    \
    static char dir[64];                                                                  \
    static int setup(void **state)                                                        \
    {                                                                                     \
        (void)state;                                                                      \
        tmpdir(dir, sizeof dir);                                                          \
        return 0;                                                                         \
    }                                                                                     \
    static int teardown(void **state)                                                     \
    {                                                                                     \
        (void)state;                                                                      \
        rmtree(dir);                                                                      \
        return 0;                                                                         \
    }

static inline void log_frame(lcm_eventlog_t *log, const char *ch, const sodnf_joints_frame_t *f)
{
    unsigned char buf[1024];
    int n = sodnf_msg_encode_frame(f, buf, sizeof buf);
    if (n < 0 || sodnf_msg_log_write(log, ch, f->utime, buf, n) < 0)
        abort();
}

static inline void log_marker(lcm_eventlog_t *log, const char *ch, int64_t utime, int event,
                              const char *label)
{
    unsigned char buf[4096];
    int n = sodnf_msg_encode_marker(utime, 0, event, label, buf, sizeof buf);
    if (n < 0 || sodnf_msg_log_write(log, ch, utime, buf, n) < 0)
        abort();
}

#endif

#ifdef SODNF_TEST_FK_H
/* A log of labelled arm movements: K classes (each its own smooth joint
 * trajectories), `per` demonstrations of each in a shuffled order, 30 Hz
 * Kinect v2 skeletons between START/END markers labelled "c<k>", one second
 * apart. Returns the number of demonstrations written. */
static inline int write_class_log(const char *path, int K, int per, unsigned seed, double noise)
{
    lcm_eventlog_t *log = lcm_eventlog_create(path, "w");
    if (!log)
        abort();
    srand(seed);
    double a[8][7], b[8][7], ph[8][7];
    for (int k = 0; k < K; k++)
        for (int j = 0; j < 7; j++) {
            a[k][j] = urand(-0.6, 0.6) + (j == 3 ? 1.2 : 0) + (j == 1 ? 0.3 : 0);
            b[k][j] = urand(0.2, 0.8) * (j == 1 ? 0.5 : 1);
            ph[k][j] = urand(0, 2 * M_PI);
        }
    int n = K * per, order[512];
    for (int i = 0; i < n; i++)
        order[i] = i % K;
    for (int i = n - 1; i > 0; i--) {
        int j = rand() % (i + 1), t = order[i];
        order[i] = order[j];
        order[j] = t;
    }
    m3 I = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    double o[3] = {0.05, -0.1, 2.3};
    int64_t t = 1000000;
    for (int d = 0; d < n; d++) {
        int k = order[d], nf = 30 + rand() % 16;
        char label[16];
        snprintf(label, sizeof label, "c%d", k);
        double amp = 1 + noise * urand(-1, 1), shift = noise * urand(-0.3, 0.3);
        log_marker(log, SODNF_MSG_CH_MARKER, t, SODNF_SEGMENT_MARK_START, label);
        for (int i = 0; i < nf; i++, t += 33333) {
            double s = (double)i / (nf - 1), th[7];
            for (int j = 0; j < 7; j++)
                th[j] = a[k][j] + amp * b[k][j] * sin(M_PI * s + ph[k][j] + shift) +
                        noise * 0.02 * urand(-1, 1);
            sodnf_arm_points_t pts;
            pose(th, SODNF_JOINT_SET_KINECT_V2, SODNF_ARM_RIGHT, I, o, &pts);
            sodnf_joints_frame_t f;
            memset(&f, 0, sizeof f);
            f.utime = t;
            f.body_id = 1;
            f.joint_set = pts.joint_set;
            f.num_joints = pts.num_joints;
            for (int jj = 0; jj < SODNF_JOINTS_MAX; jj++) {
                f.state[jj] = pts.state[jj];
                for (int c = 0; c < 3; c++)
                    f.position[jj][c] = (float)pts.position[jj][c];
            }
            log_frame(log, SODNF_MSG_CH_SKELETON, &f);
        }
        log_marker(log, SODNF_MSG_CH_MARKER, t, SODNF_SEGMENT_MARK_END, "");
        t += 1000000;
    }
    lcm_eventlog_destroy(log);
    return n;
}
#endif
