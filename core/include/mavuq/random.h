/*
 * random.h - counter-based random numbers: each a function of its seed and
 * counters alone. Part of <mavuq/uq.h>.
 */
#ifndef MAVUQ_RANDOM_H
#define MAVUQ_RANDOM_H

#include <stdint.h>

#include "mavuq/mavuq.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A uniform number in (0, 1) that depends only on (seed, i, j): a
 * counter-based generator, so sample i of a design never depends on how
 * many samples were drawn before it or on which thread draws it. */
MQ_API double mq_random_unit(uint64_t seed, uint64_t i, uint64_t j);
/* Two independent uniform numbers in (0, 1), (k + 1/2) / 2^53, that depend
 * only on (seed, stream, key, index): what a model drawing its own noise
 * uses (the host services' random_units). */
MQ_API void mq_random_units(uint64_t seed, uint64_t stream, uint64_t key, uint64_t index,
                            double u[2]);
/* A 64-bit word that depends only on (seed, i), every bit mixed: the
 * random stream of run i of an ensemble seeded with seed. */
MQ_API uint64_t mq_random_word(uint64_t seed, uint64_t i);

#ifdef __cplusplus
}
#endif

#endif
