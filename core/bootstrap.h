/*
 * bootstrap.h - what the bootstrap estimates share (private to core/):
 * their arguments' checks, the resampled rows, and the refits of a
 * surrogate evaluated at draws (for the statistics of its draws).
 */
#ifndef MQ_BOOTSTRAP_H
#define MQ_BOOTSTRAP_H

#include <stdint.h>

#include "mavuq/uq.h"

/* MQ_OK when `replicates` (>= 2) resamplings at level (in (0, 1)) can be
 * made; else an error naming the option (bootstrap, ci). */
mq_errcode mq_bootstrap_check(int replicates, double level, mq_error *err);
/* The row (of n) that row j of replicate b draws: uniform, with repeats,
 * a function of (seed, b, j) alone. */
int mq_bootstrap_row(uint64_t seed, int b, int j, int n);

/* A statistic of a surrogate output's values y at n draws (which it may
 * reorder), into its estimates est; ctx is only read (the replicates call
 * it from several threads at once). */
typedef void (*mq_draws_statistic)(const void *ctx, double *y, long n, double *est);
/* The method of s refitted to `replicates` resamplings of the done samples
 * (rows as mq_bootstrap_row draws them from seed), on output k alone,
 * each refit evaluated at the n germ points xi (n x d, its values checked
 * as the fit's are) and its values reduced by statistic into nv
 * estimates: *est (allocated, nv x replicates, estimate m of replicate b
 * at m * replicates + b; freed by the caller, also after an error); NAN
 * estimates for a resampling whose refit the method refused (too few
 * distinct samples for its terms, say), left out by the caller. On
 * the host's threads, each replicate from its own resampling. Refused for
 * a quadrature (its nodes are not a sample). */
mq_errcode mq_surrogate_replicate_draws(mq_surrogate *s, int k, int replicates, uint64_t seed,
                                        long n, const double *xi, int nv,
                                        mq_draws_statistic statistic, const void *ctx,
                                        double **est, mq_error *err);

/* The held-out residuals of output k at the done samples: the method
 * refitted (as a bootstrap's refits are, by its refit op when it has one)
 * without each of `folds` folds (contiguous blocks of the done samples,
 * so that a refinement's runs, added batch after batch, are held out
 * with their neighbours), predicting it: (*res)[j] = (*y)[j] - the prediction, y the samples'
 * values; *n of each, the done samples in order (allocated: freed by the
 * caller, also after an error); NAN for a fold whose refit the method
 * refused. On the host's threads. Refused for a quadrature. */
mq_errcode mq_surrogate_held_out(mq_surrogate *s, int k, int folds, double **y, double **res,
                                 int *n, mq_error *err);
/* The folds of the held-out residuals that tell the surrogate's error
 * near a value, and the samples nearest it whose residuals tell it. */
enum { MQ_LOCAL_FOLDS = 10, MQ_LOCAL_SAMPLES = 20 };
/* The surrogate's error near value `at`: the root mean square of the
 * held-out residuals res of the MQ_LOCAL_SAMPLES samples whose values y
 * (n of each) lie nearest `at` (NAN residuals left out); NAN when none. */
double mq_local_error(const double *y, const double *res, int n, double at);
/* The surrogate's error of output k near value `at` (mq_local_error of its
 * held-out residuals, mq_surrogate_held_out in MQ_LOCAL_FOLDS folds) into
 * *sigma; NAN for a quadrature or fewer than 2 MQ_LOCAL_FOLDS samples. */
mq_errcode mq_surrogate_local_error(mq_surrogate *s, int k, int nat, const double *at,
                                    double *sigma, mq_error *err);

/* The draws each refit of a statistic of draws is evaluated at (the first
 * of the fit's): the refits' differences from the fit need fewer than the
 * fit's own estimate, and the refits are many. */
enum { MQ_REFIT_DRAWS = 20000 };

/* Estimate m (of nv) of the refits in est (as mq_surrogate_replicate_draws
 * gives them) moved onto the fit's: value + (a refit's - fit's), the
 * fit's own on the same draws, the refits the method refused left out,
 * into moved (replicates values); how many are kept, or -1 with err when
 * the method refused more than half. */
int mq_bootstrap_moved(const double *est, int replicates, int m, double value, double fit,
                       double *moved, mq_error *err);
/* The interval at level of a statistic's value joined from the draws'
 * [draws_lo, draws_hi] and the n refits' estimates (reordered): each side
 * the root of the sum of the squares of the draws' and of the refits'
 * quantile's distance from value (two independent errors, their variances
 * added), a refits' quantile on the wrong side of value counting 0. */
void mq_bootstrap_join(double value, double draws_lo, double draws_hi, double *refits, int n,
                       double level, double *lo, double *hi);

#endif
