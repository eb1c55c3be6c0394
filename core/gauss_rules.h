/*
 * gauss_rules.h - Gauss quadrature rules of probability measures from their
 * orthonormal recurrences, by the Golub-Welsch algorithm (core-private).
 * Each gives the n-point rule, n >= 1: nodes x ascending, weights w of sum
 * 1, exact for polynomials of degree 2n - 1; an error when memory runs out
 * or the eigensolver does not converge.
 */
#ifndef MQ_GAUSS_RULES_H
#define MQ_GAUSS_RULES_H

#include "mavuq/mavuq.h"

/* The rule of the measure whose orthonormal recurrence is
 * z q_k = b_{k+1} q_{k+1} + a_k q_k + b_k q_{k-1}: a_0 .. a_{n-1} and
 * b_1 .. b_{n-1} are read (b_0 is not). */
mq_errcode mq_gauss_recurrence_rule(int n, const double *a, const double *b, double *x,
                                    double *w, mq_error *err);

/* The Gauss-Hermite rule of the standard normal and the Gauss-Legendre rule
 * of the uniform measure on [-1, 1], symmetric about 0 to the last bit (the
 * centre node of an odd rule exactly 0). */
mq_errcode mq_gauss_hermite_rule(int n, double *x, double *w, mq_error *err);
mq_errcode mq_gauss_legendre_rule(int n, double *x, double *w, mq_error *err);

#endif
