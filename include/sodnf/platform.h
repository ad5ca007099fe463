#ifndef SODNF_PLATFORM_H
#define SODNF_PLATFORM_H
/*
 * The operating system's calls that POSIX lacks, in one place: what Linux
 * offers, and elsewhere a fallback that does nothing (or says it cannot),
 * so every other file is POSIX alone. Nothing here allocates.
 */
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Keep the whole pages inside [p, p + bytes) out of (on 1) or back in (on
 * 0) the address space of children made by fork (Linux: madvise
 * MADV_DONTFORK / MADV_DOFORK). 0, or -1 where it cannot (then a child
 * simply shares them copy on write). */
int sodnf_platform_keep_from_children(void *p, size_t bytes, int on);

/* In a child made by fork: be killed when the parent dies (Linux:
 * PR_SET_PDEATHSIG), so no orphan outlives the process it works for.
 * Elsewhere nothing; the caller checks getppid() after it either way. */
void sodnf_platform_die_with_parent(void);

/* 1 if process pid is a zombie (it has ended and waits for its reaper),
 * 0 if it is not or nobody can say (Linux: /proc/PID/stat). */
int sodnf_platform_is_zombie(long pid);

/* This process's sockets, as inodes (at most max; Linux: /proc/self/fd):
 * how many; 0 where nobody can say. */
int sodnf_platform_socket_inodes(unsigned long *ino, int max);
/* The datagrams the kernel dropped on those sockets since they were made
 * (Linux: the drops column of /proc/net/udp and udp6); -1 where the
 * system does not say. */
int64_t sodnf_platform_udp_drops(const unsigned long *ino, int n);

/* Real time. Each returns 0, or -1 with errno set (ENOSYS where the
 * system has no such call). cpus: "0,2-3"; a malformed list, or a CPU
 * this machine does not have, is -1 with errno EINVAL and the reason in
 * err (for the others err is left empty). */
int sodnf_platform_set_cpus(const char *cpus, char *err, size_t errlen);
int sodnf_platform_lock_memory(void);
int sodnf_platform_set_fifo(int priority);

#ifdef __cplusplus
}
#endif

#endif
