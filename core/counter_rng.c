/*
 * counter_rng.c - a counter-based generator of uniform numbers: each number
 * a function of its seed and counters alone (the splitmix64 finalizer
 * chained over them), so that a draw never depends on how many were drawn
 * before it or on which thread draws it.
 */
#include <stdint.h>

#include "mavuq/uq.h"

/* The splitmix64 finalizer: a bijection of 64-bit words in which every
 * input bit affects every output bit. */
static uint64_t mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
    return z ^ (z >> 31);
}

double mq_random_unit(uint64_t seed, uint64_t i, uint64_t j)
{
    const uint64_t golden = UINT64_C(0x9e3779b97f4a7c15); /* 2^64 / golden ratio, odd */
    uint64_t h = mix64(seed + golden);
    h = mix64(h ^ (i * golden + UINT64_C(0x632be59bd9b4e019)));
    h = mix64(h ^ (j * UINT64_C(0xd6e8feb86659fd93) + UINT64_C(0x85ebca77c2b2ae63)));
    /* 53 bits k / 2^53, k = 0 replaced by the next word of the chain: every
     * value is a double in (0, 1), symmetric about 1/2 */
    uint64_t k = h >> 11;
    while (k == 0) {
        h = mix64(h + golden);
        k = h >> 11;
    }
    return (double)k * 0x1p-53;
}

/* A uniform number in (0, 1) from the top 53 bits of h, never 0 or 1. */
static double unit_of(uint64_t h)
{
    return ((double)(h >> 11) + 0.5) * 0x1p-53;
}

void mq_random_units(uint64_t seed, uint64_t stream, uint64_t key, uint64_t index, double u[2])
{
    const uint64_t golden = UINT64_C(0x9e3779b97f4a7c15);
    uint64_t h = mix64(seed + golden);
    h = mix64(h ^ (stream * golden + UINT64_C(0x632be59bd9b4e019)));
    h = mix64(h ^ (key * UINT64_C(0xd6e8feb86659fd93) + UINT64_C(0x85ebca77c2b2ae63)));
    h = mix64(h ^ (index * UINT64_C(0xc2b2ae3d27d4eb4f) + UINT64_C(0x165667b19e3779f9)));
    u[0] = unit_of(h);
    u[1] = unit_of(mix64(h + golden));
}

uint64_t mq_random_word(uint64_t seed, uint64_t i)
{
    const uint64_t golden = UINT64_C(0x9e3779b97f4a7c15);
    return mix64(mix64(seed + golden) ^ (i * UINT64_C(0xd6e8feb86659fd93) + golden));
}
