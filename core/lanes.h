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

/* Per lane, whether its n values of the structure of arrays v are finite. */
__attribute__((always_inline))
static inline void lanes_all_finite(const double *v, int n, int *finite)
{
    const lanes_v *w = (const lanes_v *)v;
    lanes_mask all = ~(lanes_mask){ 0 };
    for (int i = 0; i < n; i++)
        all &= w[i] - w[i] == 0; /* NaN where not finite */
    for (int l = 0; l < MQ_BATCH; l++)
        finite[l] = all[l] != 0;
}

/* Whether every lane's n values of the structure of arrays v are finite. */
__attribute__((always_inline))
static inline int lanes_every_finite(const double *v, int n)
{
    int finite[MQ_BATCH], every = 1;
    lanes_all_finite(v, n, finite);
    for (int l = 0; l < MQ_BATCH; l++)
        every &= finite[l];
    return every;
}

#endif
