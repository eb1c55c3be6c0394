/* normal.h - the standard normal distribution (core-private). */
#ifndef MQ_NORMAL_H
#define MQ_NORMAL_H

/* Phi(z), the CDF of the standard normal: erfc(-z / sqrt 2) / 2. */
double mq_normal_cdf(double z);

/* Phi^-1(p), about 1e-16 relative for p in (0, 1) (Wichura, AS 241,
 * Appl. Statist. 37, 1988); -inf at 0, inf at 1, NaN elsewhere. */
double mq_normal_quantile(double p);

/* The Mills ratio R(x) = Q(x) / phi(x) of the upper tail Q = 1 - Phi for
 * x >= 0, to about 1e-16 relative however far out (0 at infinity):
 * sqrt(pi / 2) erfcx(x / sqrt 2). */
double mq_normal_mills(double x);

#endif
