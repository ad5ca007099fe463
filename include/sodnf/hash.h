#ifndef SODNF_HASH_H
#define SODNF_HASH_H
/* FNV-1a, 64 bits: the checksum of checkpoints and vector files and the
 * parameter hash. Not cryptographic: it finds corruption, not forgery. */
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SODNF_FNV_INIT 0xcbf29ce484222325ULL

static inline uint64_t sodnf_fnv1a(uint64_t h, const void *data, size_t n)
{
    const unsigned char *b = (const unsigned char *)data;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

#ifdef __cplusplus
}
#endif

#endif
