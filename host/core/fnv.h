/* FNV-1a, 64 bits: the digests of profiles, rays and kept programs. Not cryptographic: what
 * it guards against is a stale or mismatched file, not an adversary. */
#ifndef TL_CORE_FNV_H
#define TL_CORE_FNV_H

#include <stddef.h>
#include <stdint.h>

#define FNV1A_OFFSET UINT64_C(0xcbf29ce484222325)

static inline uint64_t fnv1a(uint64_t hash, const void *bytes, size_t size)
{
    const unsigned char *b = bytes;
    for (size_t i = 0; i < size; i++)
        hash = (hash ^ b[i]) * UINT64_C(0x100000001b3);
    return hash;
}

#endif
