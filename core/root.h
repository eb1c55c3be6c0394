/* root.h - the root of an increasing function, by safeguarded Newton steps
 * (core-private). */
#ifndef MQ_ROOT_H
#define MQ_ROOT_H

/* f(ctx, x) and its slope into *slope: df/dx, or df/d(log x) with
 * MQ_ROOT_LOG (the steps then multiply x, so that x keeps its relative
 * digits however small or large). */
typedef double (*mq_root_fn)(void *ctx, double x, double *slope);

enum { MQ_ROOT_LINEAR = 0, MQ_ROOT_LOG = 1 };

/* The x in [lo, hi] (hi may be infinite; lo >= 0 with MQ_ROOT_LOG) where
 * the non-decreasing f crosses 0, from the first guess x: Newton steps
 * while they stay inside the bracket that the values of f narrow, a
 * bisection (geometric with MQ_ROOT_LOG) otherwise, until a step moves x
 * by less than 2^-51 of itself (or of the bracket's width). */
double mq_root_increasing(mq_root_fn f, void *ctx, double x, double lo, double hi, int scale);

#endif
