/* test_random.h - the C tests' own random numbers (splitmix64), independent
 * of the generators under test, with a fixed start so runs repeat. */
#ifndef MQ_TEST_RANDOM_H
#define MQ_TEST_RANDOM_H

#include <math.h>
#include <stdint.h>

#include "mavuq/plugin.h"

static uint64_t test_rng_state = 0x9e3779b97f4a7c15u;

/* A uniform number in (0, 1). */
static inline double unit(void)
{
    uint64_t z = (test_rng_state += 0x9e3779b97f4a7c15u);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9u;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebu;
    z ^= z >> 31;
    return ((double)(z >> 11) + 0.5) / 9007199254740992.0;
}

/* A standard normal number (Box-Muller). */
static inline double gauss(void)
{
    return sqrt(-2 * log(unit())) * cos(2 * MQ_PI * unit());
}

#endif
