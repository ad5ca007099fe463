#ifndef SODNF_TEST_TOOLUTIL_H
#define SODNF_TEST_TOOLUTIL_H
/* Helpers for tests that run the programs: where they are, temporary
 * files, and LCM logs written with the eventlog API. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "msg.h"

/* Path of a built program: $SODNF_BIN (set by tests/run.sh) or build/bin. */
static inline const char *tool(const char *name, char *buf, size_t len)
{
    const char *bin = getenv("SODNF_BIN");
    snprintf(buf, len, "%s/%s", bin ? bin : "build/bin", name);
    return buf;
}

/* A fresh temporary directory for one test; its path in dir. */
static inline void tmpdir(char *dir, size_t len)
{
    snprintf(dir, len, "/tmp/sodnf_test_XXXXXX");
    if (!mkdtemp(dir))
        abort();
}

static inline void rmtree(const char *dir)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove %s\n", dir);
}

static inline void log_frame(lcm_eventlog_t *log, const char *ch, const joints_frame_t *f)
{
    unsigned char buf[1024];
    int n = msg_encode_frame(f, buf, sizeof buf);
    if (n < 0 || msg_log_write(log, ch, f->utime, buf, n) < 0)
        abort();
}

static inline void log_marker(lcm_eventlog_t *log, const char *ch, int64_t utime, int event,
                              const char *label)
{
    unsigned char buf[4096];
    int n = msg_encode_marker(utime, 0, event, label, buf, sizeof buf);
    if (n < 0 || msg_log_write(log, ch, utime, buf, n) < 0)
        abort();
}

#endif
