/* space_struct.h - the stochastic space of a study or an ensemble (core-private):
 * its inputs' distributions, names and copula, embedded in a study. */
#ifndef MQ_SPACE_STRUCT_H
#define MQ_SPACE_STRUCT_H

#include "mavuq/uq.h"

struct mq_space {
    int d;
    mq_dist *dists;
    char **names;
    double *R, *L;             /* the copula's correlation and its factor, or NULL */
};

/* Fill *sp, zeroed, with copies of the d distributions (each retained),
 * the names (NULL: x1, x2, ...) and the correlation R of their Gaussian
 * copula (NULL, or one without a correlation off the diagonal: independent
 * inputs); an error (out of memory, R not a correlation) leaves what was
 * made for space_clear. */
mq_errcode space_init(mq_space *sp, int d, const mq_dist *dists, const char *const *names,
                      const double *R, mq_error *err);
/* Free what space_init made in *sp. */
void space_clear(mq_space *sp);

/* Every input's physical value at germ point xi into x, as
 * mq_space_values, but an input outside a copula whose germ is its
 * family's standardized variable takes its distribution's quantile of the
 * probability u[k] its germ value was drawn at (u NULL: none known): a
 * germ value resolves x only to about 1e-16 of the standard deviation,
 * which merges the values nearest a bound. */
void space_values_drawn(const mq_space *sp, const double *xi, const double *u, double *x);

#endif
