/* incomplete.h - the regularized incomplete gamma and beta functions and
 * their inverses (core-private). */
#ifndef MQ_INCOMPLETE_H
#define MQ_INCOMPLETE_H

/* For a > 0, x >= 0: log P(a, x) into *lp, log Q(a, x) = log(1 - P) into
 * *lq, each to about 1e-15 of the tail (absolute in the logarithm), and
 * log(x^a e^-x / Gamma(a + 1)) into *lfront (x times the gamma density,
 * over a). */
void mq_gamma_log_tails(double a, double x, double *lp, double *lq, double *lfront);
/* The x where P(a, x) = u (v = 1 - u, given apart for the upper tail). */
double mq_gamma_quantile(double a, double u, double v);

/* For a, b > 0, x in [0, 1] and y = 1 - x (given apart for its digits
 * near 1): log I_x(a, b) into *lp, log(1 - I_x) into *lq, and
 * log(x^a y^b / B(a, b)) into *lfront. */
void mq_beta_log_tails(double a, double b, double x, double y, double *lp, double *lq,
                       double *lfront);
/* The x where I_x(a, b) = u (v = 1 - u), or, with *from_one set when
 * that x is beyond 1/2, 1 - x (so that a quantile near 1 keeps the digits
 * of its distance from 1). */
double mq_beta_quantile(double a, double b, double u, double v, int *from_one);

#endif
