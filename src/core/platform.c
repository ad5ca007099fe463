/*
 * The operating system's calls that POSIX lacks (include/sodnf/platform.h):
 * Linux's, and a fallback that does nothing elsewhere.
 */
#define _GNU_SOURCE /* CPU_SET, sched_setaffinity, MADV_DONTFORK, PR_SET_PDEATHSIG */
#include "sodnf/platform.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

int sodnf_platform_keep_from_children(void *p, size_t bytes, int on)
{
#ifdef MADV_DONTFORK
    if (!p)
        return 0;
    long pg = sysconf(_SC_PAGESIZE);
    uintptr_t lo = ((uintptr_t)p + (uintptr_t)pg - 1) & ~((uintptr_t)pg - 1);
    uintptr_t hi = ((uintptr_t)p + bytes) & ~((uintptr_t)pg - 1);
    if (pg > 0 && hi > lo)
        return madvise((void *)lo, hi - lo, on ? MADV_DONTFORK : MADV_DOFORK);
    return 0;
#else
    (void)p;
    (void)bytes;
    (void)on;
    errno = ENOSYS;
    return -1;
#endif
}

void sodnf_platform_die_with_parent(void)
{
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
}

int sodnf_platform_is_zombie(long pid)
{
#ifdef __linux__
    char sp[64], buf[256];
    snprintf(sp, sizeof sp, "/proc/%ld/stat", pid);
    FILE *f = fopen(sp, "r");
    if (!f)
        return 0;
    size_t got = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[got] = 0;
    const char *close = strrchr(buf, ')'); /* the name may hold spaces and ')' */
    return close && close[1] == ' ' && close[2] == 'Z';
#else
    (void)pid;
    return 0;
#endif
}

#ifdef __linux__
/* LCM 1.3.1 counts nothing when a socket's receive buffer overflows under
 * load (31 % of frames lost at 13k messages/s, no counter moving); the
 * kernel does, per socket, in /proc/net/udp's last column. */
int sodnf_platform_socket_inodes(unsigned long *ino, int max)
{
    DIR *dp = opendir("/proc/self/fd");
    if (!dp)
        return 0;
    int n = 0;
    struct dirent *e;
    char p[64], link[64];
    while ((e = readdir(dp)) && n < max) {
        snprintf(p, sizeof p, "/proc/self/fd/%.20s", e->d_name);
        ssize_t l = readlink(p, link, sizeof link - 1);
        if (l <= 0)
            continue;
        link[l] = 0;
        unsigned long i;
        if (sscanf(link, "socket:[%lu]", &i) == 1)
            ino[n++] = i;
    }
    closedir(dp);
    return n;
}

int64_t sodnf_platform_udp_drops(const unsigned long *ino, int n)
{
    static const char *const files[2] = {"/proc/net/udp", "/proc/net/udp6"};
    static char buf[8192];
    int64_t sum = 0;
    int any = 0;
    for (int k = 0; k < 2; k++) {
        int fd = open(files[k], O_RDONLY | O_CLOEXEC);
        if (fd < 0)
            continue;
        any = 1;
        size_t have = 0;
        for (;;) {
            ssize_t r = read(fd, buf + have, sizeof buf - 1 - have);
            if (r <= 0 && have == 0)
                break;
            have += r > 0 ? (size_t)r : 0;
            buf[have] = 0;
            char *line = buf, *nl;
            while ((nl = strchr(line, '\n')) || (r <= 0 && *line)) {
                if (nl)
                    *nl = 0;
                unsigned long inode;
                long long drops;
                /* sl local rem st tx:rx tr:tm retrnsmt uid timeout inode ref pointer drops */
                if (sscanf(line, " %*s %*s %*s %*s %*s %*s %*s %*s %*s %lu %*s %*s %lld", &inode, &drops) == 2)
                    for (int i = 0; i < n; i++)
                        if (ino[i] == inode)
                            sum += drops;
                if (!nl) {
                    line += strlen(line);
                    break;
                }
                line = nl + 1;
            }
            have = strlen(line);
            memmove(buf, line, have);
            if (r <= 0 || have == sizeof buf - 1)
                break; /* the end, or a line longer than the buffer */
        }
        close(fd);
    }
    return any ? sum : -1;
}

#else
int sodnf_platform_socket_inodes(unsigned long *ino, int max)
{
    (void)ino;
    (void)max;
    return 0;
}

int64_t sodnf_platform_udp_drops(const unsigned long *ino, int n)
{
    (void)ino;
    (void)n;
    return -1;
}
#endif

#ifdef __linux__
static int parse_cpus(const char *s, cpu_set_t *set, char *err, size_t errlen)
{
    CPU_ZERO(set);
    long ncpu = sysconf(_SC_NPROCESSORS_CONF);
    const char *p = s;
    while (*p) {
        char *e;
        long a = strtol(p, &e, 10), b = a;
        if (e == p || a < 0)
            goto bad;
        if (*e == '-') {
            p = e + 1;
            b = strtol(p, &e, 10);
            if (e == p || b < a)
                goto bad;
        }
        if (b >= ncpu || b >= CPU_SETSIZE) {
            snprintf(err, errlen, "cpu_affinity %s: CPU %ld does not exist here (CPUs 0-%ld)", s, b, ncpu - 1);
            return -1;
        }
        for (long c = a; c <= b; c++)
            CPU_SET((int)c, set);
        if (*e == ',')
            e++;
        else if (*e)
            goto bad;
        p = e;
    }
    return 0;
bad:
    snprintf(err, errlen, "cpu_affinity %s: not a list of CPUs like 2 or 0,2-3", s);
    return -1;
}

#endif

int sodnf_platform_set_cpus(const char *cpus, char *err, size_t errlen)
{
    if (errlen)
        err[0] = 0;
#ifdef __linux__
    cpu_set_t set;
    if (parse_cpus(cpus, &set, err, errlen) < 0) {
        errno = EINVAL;
        return -1;
    }
    return sched_setaffinity(0, sizeof set, &set);
#else
    (void)cpus;
    errno = ENOSYS;
    return -1;
#endif
}

int sodnf_platform_lock_memory(void)
{
#if defined(MCL_CURRENT) && defined(MCL_FUTURE)
    return mlockall(MCL_CURRENT | MCL_FUTURE);
#else
    errno = ENOSYS;
    return -1;
#endif
}

int sodnf_platform_set_fifo(int priority)
{
#ifdef SCHED_FIFO
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = priority;
    return sched_setscheduler(0, SCHED_FIFO, &sp);
#else
    (void)priority;
    errno = ENOSYS;
    return -1;
#endif
}
