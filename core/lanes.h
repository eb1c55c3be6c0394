/*
 * lanes.h - the lanes of a batch of runs (plugin.h, MQ_BATCH) as one GCC
 * vector: lanes_v is MQ_BATCH doubles, aligned as a double is and
 * aliasing doubles, so that a value of every lane is read and written in
 * place in a structure of arrays, and the lanes' arithmetic is each
 * run's, element by element (core-private).
 */
#ifndef MQ_LANES_H
#define MQ_LANES_H

#include "mavuq/plugin.h"

typedef double lanes_v __attribute__((vector_size(MQ_BATCH * sizeof(double)), aligned(8),
                                      may_alias));
typedef long long lanes_mask __attribute__((vector_size(MQ_BATCH * sizeof(long long)),
                                            aligned(8), may_alias));

/* Lane by lane: a where the mask m is set, b elsewhere (a macro, so that no
 * vector crosses a call). */
#define LANES_PICK(m, a, b) ((lanes_v)(((lanes_mask)(a) & (m)) | ((lanes_mask)(b) & ~(m))))

#endif
