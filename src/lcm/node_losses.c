/*
 * What was lost before a message reached the node: the followed body's
 * frames that never came (from its own frame times) and the datagrams the
 * kernel dropped on the node's sockets (read through sodnf/platform.h),
 * both into fixed buffers.
 */
#include "node_internal.h"

#include <string.h>

#include "sodnf/platform.h"

/* Frames of the followed body that never came, estimated from its own
 * times: a tracker sends at a steady rate, so an interval of k times the
 * recent median is k - 1 frames lost (on the network, in LCM's queues, or
 * by the tracker itself): what no counter of LCM 1.3.1 shows. The median
 * of the last GAP_RING intervals (gaps themselves kept out of it); fixed
 * buffers, a few dozen compares a frame. */
void count_gaps(sodnf_node_t *d, int64_t utime, int64_t body)
{
    if (body != d->gap_body) {
        d->gap_body = body;
        d->gap_last = utime;
        d->gap_n = 0;
        return;
    }
    int64_t dt = utime - d->gap_last;
    d->gap_last = utime;
    if (dt <= 0)
        return;
    int64_t med = 0;
    if (d->gap_n >= 8) {
        int64_t s[GAP_RING];
        int n = d->gap_n < GAP_RING ? d->gap_n : GAP_RING;
        memcpy(s, d->gap_ring, sizeof(int64_t) * (size_t)n);
        for (int i = 1; i < n; i++) /* insertion sort: n <= 32 */
            for (int j = i; j > 0 && s[j - 1] > s[j]; j--) {
                int64_t x = s[j];
                s[j] = s[j - 1];
                s[j - 1] = x;
            }
        med = s[n / 2];
    }
    if (med > 0 && dt > 10 * med)
        return; /* a pause (nobody in view), not lost frames: nor part of the rate */
    if (med > 0 && 2 * dt > 3 * med)
        d->frames_missing += (dt + med / 2) / med - 1;
    d->gap_ring[d->gap_n % GAP_RING] = dt;
    d->gap_n++;
}

void sodnf_node_watch_udp(sodnf_node_t *d)
{
    d->n_sock = sodnf_platform_socket_inodes(d->sock_ino, (int)(sizeof d->sock_ino / sizeof d->sock_ino[0]));
    int64_t now = d->n_sock ? sodnf_platform_udp_drops(d->sock_ino, d->n_sock) : -1;
    d->udp_base = now > 0 ? now : 0;
    d->udp_watch = now >= 0;
}

