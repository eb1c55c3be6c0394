/* sobol_directions.h - direction numbers of Sobol' sequences (core-private). */
#ifndef MQ_SOBOL_DIRECTIONS_H
#define MQ_SOBOL_DIRECTIONS_H

#include <stdint.h>

enum {
    MQ_SOBOL_DIMENSIONS = 1111, /* dimensions with direction numbers */
    MQ_SOBOL_BITS = 32          /* bits of each coordinate */
};

/* The direction numbers of dimension k = 0 .. MQ_SOBOL_DIMENSIONS - 1
 * (Joe and Kuo's dimension k + 1; 0 is the van der Corput sequence):
 * v[j] = m_(j+1) 2^(31 - j), m_(j+1) odd and below 2^(j+1). */
void mq_sobol_directions(int k, uint32_t v[MQ_SOBOL_BITS]);

#endif
