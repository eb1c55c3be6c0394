/*
 * surrogate.h - surrogates: methods fitted to a study. Part of <mavuq/uq.h>.
 */
#ifndef MAVUQ_SURROGATE_H
#define MAVUQ_SURROGATE_H

#include <stdint.h>

#include "mavuq/mavuq.h"
#include "mavuq/study.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A surrogate fitted by a component of kind MQ_KIND_SURROGATE (its ops in
 * <mavuq/plugin.h>). The wrappers below give the defaults of the ops a
 * method leaves out: moments and Sobol indices from the coefficients of
 * its expansion when it gives one; else moments from MQ_SURROGATE_DRAWS
 * quasi-random draws of the surrogate (a scrambled Halton sequence in the
 * germs; random draws beyond 100 dimensions), Sobol indices by
 * pick-freeze estimates (Saltelli 2010, centred, for the first order,
 * Jansen 1999 for the total) from MQ_SURROGATE_DRAWS / 2 quasi-random
 * pairs of points; and a validation
 * error by 10-fold cross-validation (refits on nine tenths of the samples,
 * in sample order i mod 10, predicting the tenth; NAN on a quadrature
 * design or below 10 samples). */
typedef struct mq_surrogate mq_surrogate;

/* Draws of a surrogate for its default moments and Sobol indices and for a
 * result's quantiles, at a fixed seed. */
#define MQ_SURROGATE_DRAWS 20000
#define MQ_SURROGATE_SEED 0x5eed5eedu

/* What method needs for options in the space of d germs (see
 * mq_fit_plan); a method without a plan needs nothing the host can plan
 * (all zero). space may be NULL when the plan is asked before a study
 * exists. MQ_ERR_MODEL when the method plans more than 10^8 samples or a
 * level above 30 (or below 0); its text is cut at its buffer. */
MQ_API mq_errcode mq_surrogate_plan(const mq_component *method, const mq_params *options,
                                    const mq_space *space, int d, const mq_germ *germs,
                                    mq_fit_plan *out, mq_error *err);
/* Fit method with options (a complete parameter set of its schema) to the
 * done samples of study (kept referenced). Refuses a study without a done
 * sample, a quadrature method on a sampling design or with a sample
 * missing, whatever the method refuses (its message), and a fit whose
 * answers are refused (its values at the germs' origin, its own moments
 * and validation errors, its expansions; see below), naming the method
 * and what it gave. */
MQ_API mq_surrogate *mq_surrogate_fit(const mq_component *method, const mq_params *options,
                                      mq_study *study, mq_error *err);
MQ_API void mq_surrogate_free(mq_surrogate *s);
MQ_API const mq_component *mq_surrogate_method(const mq_surrogate *s);
MQ_API const mq_params *mq_surrogate_options(const mq_surrogate *s);
MQ_API mq_study *mq_surrogate_study(const mq_surrogate *s);
MQ_API const mq_fit_report *mq_surrogate_report(const mq_surrogate *s);
/* 1 when the fit check flagged output o of s (its mean or variance away
 * from its samples' by more than 4 standard errors of theirs, or a
 * caution of the method's about the whole fit), with a sentence naming
 * the output, how it departs and what to do into buf (len); else 0. The
 * report's warning sums up every flagged output. */
MQ_API int mq_surrogate_output_warning(const mq_surrogate *s, int o, char *buf, size_t len);
/* Outputs k0 .. k0 + nk - 1 at n germ points xi (n x d, row-major) into
 * out, column-major n x nk. MQ_ERR_MODEL when the method gives a value
 * that is not finite (err names the method, the output and the point). */
MQ_API mq_errcode mq_surrogate_eval(const mq_surrogate *s, int n, const double *xi, int k0,
                                    int nk, double *out, mq_error *err);
/* True when s's method gives the variance of its predictions (its
 * eval_variance op: Kriging). */
MQ_API int mq_surrogate_has_variance(const mq_surrogate *s);
/* As mq_surrogate_eval, and the variances of the predictions into var
 * (n x nk, column-major, clipped to 0 from within rounding). MQ_ERR_INVALID
 * when the method gives none (see mq_surrogate_has_variance), MQ_ERR_MODEL
 * when it gives a value or variance that is not finite or a negative
 * variance. */
MQ_API mq_errcode mq_surrogate_eval_variance(const mq_surrogate *s, int n, const double *xi,
                                             int k0, int nk, double *out, double *var,
                                             mq_error *err);
/* Mean and variance of output k (*var clipped to 0 from within rounding:
 * -1e-12 (1 + mean^2)); first and total Sobol indices (d each; a method's
 * own clipped into [0, 1] and first <= total from within 1e-12).
 * MQ_ERR_MODEL when the method answers beyond those (a NaN, a negative
 * variance, an index of 5), or a value of the draws of a default is not
 * finite; err names the method, the output and what it gave. */
MQ_API mq_errcode mq_surrogate_moments(mq_surrogate *s, int k, double *mean, double *var,
                                       mq_error *err);
MQ_API mq_errcode mq_surrogate_sobol(mq_surrogate *s, int k, double *first, double *total,
                                     mq_error *err);
/* The validation error of output k: the method's own, asked once after
 * the fit or the load and checked then (at least 0, or NaN for none), or
 * the default cross-validation's. */
MQ_API double mq_surrogate_validation(mq_surrogate *s, int k);
/* True when the validation error is the method's own (leave-one-out for
 * the PCE regression), false when it is the default cross-validation. */
MQ_API int mq_surrogate_validation_is_own(const mq_surrogate *s);
/* The expansion of output k: its number of terms, their degrees (d per
 * term) and coefficients, or -1 when the method has none. Asked of the
 * method once, after the fit or the load, and checked then (at most
 * 200000 terms and 10^8 degrees, both arrays given, degrees 0 to 1000,
 * finite coefficients, an expansion of every output or of none): a fit or
 * load that gives another is refused. */
MQ_API int mq_surrogate_expansion(const mq_surrogate *s, int k, const int **degrees,
                                  const double **coefficients);
/* The second-order (pairwise) Sobol indices of output k into second (d x
 * d, symmetric, the diagonal 0): the share of the variance of the terms of
 * the expansion in exactly those two germs; 0, or -1 when the method
 * gives no expansion (second untouched). */
MQ_API int mq_surrogate_sobol2(const mq_surrogate *s, int k, double *second);
/* The closed and total Sobol indices of output k for the group of germs
 * with member[i] set: the share of the variance of the expansion's terms
 * in those germs alone, and in any of them; 0, or -1 when the method gives
 * no expansion. The germs of a copula's inputs as a group give indices of
 * those inputs that do not depend on the Cholesky order. */
MQ_API int mq_surrogate_sobol_group(const mq_surrogate *s, int k, const unsigned char *member,
                                    double *closed, double *total);
/* Bootstrap intervals at level (0.95, say) of output k's mean, variance,
 * first and total Sobol indices (lo and hi: 2 + 2d values in that order):
 * the method refitted to `replicates` resamplings of the done samples
 * (seeded), with its options, on that output alone; the basic bootstrap
 * (2 theta minus the replicates' quantiles), which takes out the upward
 * bias of squared coefficients, clipped to [0, 1] for an index. The
 * replicates are refitted on the host's threads, each from its own
 * resampling: the same intervals on any number of them. Refused for a
 * quadrature (its nodes are not a sample) and for a method that gives
 * neither moments and Sobol ops of its own nor an expansion. */
MQ_API mq_errcode mq_surrogate_bootstrap(mq_surrogate *s, int k, int replicates, double level,
                                         uint64_t seed, double *lo, double *hi, mq_error *err);
/* How many compressed modes output k was recombined from (0: fitted by
 * itself). */
MQ_API int mq_surrogate_modes(const mq_surrogate *s, int k);
/* The bytes of s into buf (cap bytes; buf may be NULL to ask); *len how
 * many it takes. MQ_ERR_INVALID when the method cannot save; MQ_ERR_MODEL
 * (*len 0) when, given buf, it says it wrote more than cap bytes, or none
 * (a surrogate is saved in at least one byte). */
MQ_API mq_errcode mq_surrogate_save(const mq_surrogate *s, void *buf, size_t cap, size_t *len,
                                    mq_error *err);
/* The surrogate saved in buf (len bytes) by method with options, for the
 * space and outputs of study (kept referenced), with the report of its fit
 * (NULL: none); NULL with err, also when its answers are refused as a
 * fit's are. */
MQ_API mq_surrogate *mq_surrogate_load(const mq_component *method, const mq_params *options,
                                       mq_study *study, const void *buf, size_t len,
                                       const mq_fit_report *report, mq_error *err);

#ifdef __cplusplus
}
#endif

#endif
