/*
 * digest.c - the one digest of libmavuq: 64-bit FNV-1a (Fowler, Noll and
 * Vo), of study files' contents and of models' code in fingerprints.
 * Not a cryptographic hash: it tells damage and change, not intent.
 */
#include "mavuq/mavuq.h"

uint64_t mq_digest(uint64_t h, const void *bytes, size_t n)
{
    for (size_t i = 0; i < n; i++)
        h = (h ^ ((const unsigned char *)bytes)[i]) * 1099511628211ULL;
    return h;
}
