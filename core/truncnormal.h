/* truncnormal.h - the truncated normal distribution (core-private): d of
 * kind MQ_DIST_TRUNCNORMAL, normal(mu = p1, sigma = p2) on [p3, p4]. */
#ifndef MQ_TRUNCNORMAL_H
#define MQ_TRUNCNORMAL_H

#include "mavuq/uq.h"

/* Whether [lo, hi] has a probability that double precision holds (in
 * units of the density at its point nearest mu: not 0). */
int mq_truncnormal_resolved(const mq_dist *d);
/* The CDF at physical x; the quantile at probability u (v = 1 - u, given
 * apart for the upper tail's digits); the mean and variance. */
double mq_truncnormal_cdf(const mq_dist *d, double x);
double mq_truncnormal_quantile(const mq_dist *d, double u, double v);
void mq_truncnormal_moments(const mq_dist *d, double *mean, double *var);

#endif
