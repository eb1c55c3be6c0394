/*
 * rounding.h - when sampled values do not vary: they agree to within
 * MQ_ROUNDING of the largest magnitude among them (a few thousand units
 * in the last place). A simulator's output that is constant in its inputs
 * but for rounding (a thrust cap reached by every run, 5.58427372688 N
 * give or take 1e-14) is that constant: its fit is the constant and its
 * error, relative to a variance of rounding noise, is 0, not the
 * meaningless ratio of noise to noise. The sparse surrogates
 * (plugins/surrogates/sparse_target.c) apply the same rule.
 */
#ifndef MAVUQ_ROUNDING_H
#define MAVUQ_ROUNDING_H

#define MQ_ROUNDING 1e-12

/* True when the n values y agree to within MQ_ROUNDING of the largest
 * |y_i| (all equal, all zero, or n < 2 included). */
int mq_values_agree(int n, const double *y);
/* The same for values that lie in [lo, hi]. */
int mq_spread_is_rounding(double lo, double hi);

#endif
