/*
 * distributions.h - the distributions with their own germ (private to
 * core/): beta, gamma, triangular, truncated normal, Weibull, log-uniform
 * (random.c keeps the normal, uniform and lognormal, linear or exponential
 * in a normal or uniform germ; family.c the polynomials of all of these).
 */
#ifndef MQ_DISTRIBUTIONS_H
#define MQ_DISTRIBUTIONS_H

#include "mavuq/uq.h"

/* For a kind of this file: its parameters' check (naming the parameter),
 * its CDF at x, its quantile at probability u (v = 1 - u, given apart for
 * the upper tail's digits), its support [lo, hi], and its mean and
 * variance in closed form. */
mq_errcode mq_transformed_check(const mq_dist *d, mq_error *err);
double mq_transformed_cdf(const mq_dist *d, double x);
double mq_transformed_quantile(const mq_dist *d, double u, double v);
void mq_transformed_support(const mq_dist *d, double *lo, double *hi);
void mq_transformed_moments(const mq_dist *d, double *mean, double *var);

#endif
