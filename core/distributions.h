/*
 * distributions.h - the distributions written through an isoprobabilistic
 * transform of a normal or uniform germ (private to core/): beta, gamma,
 * triangular, truncated normal, Weibull, log-uniform (random.c keeps the
 * normal, uniform and lognormal, linear or exponential in their germs).
 */
#ifndef MQ_DISTRIBUTIONS_H
#define MQ_DISTRIBUTIONS_H

#include "mavuq/uq.h"

/* For a kind of this file: its parameters' check (naming the parameter),
 * its germ, its value at a germ value (its quantile at the germ's CDF),
 * the germ value of a physical value (an error outside the support), and
 * its mean and variance. */
mq_errcode mq_transformed_check(const mq_dist *d, mq_error *err);
mq_germ mq_transformed_germ(const mq_dist *d);
double mq_transformed_value(const mq_dist *d, double xi);
mq_errcode mq_transformed_germ_of(const mq_dist *d, double x, double *xi, mq_error *err);
void mq_transformed_moments(const mq_dist *d, double *mean, double *var);

#endif
