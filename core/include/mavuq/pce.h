/*
 * pce.h - polynomial chaos expansions, by regression or projection, and
 * their moments and Sobol indices. Part of <mavuq/uq.h>.
 */
#ifndef MAVUQ_PCE_H
#define MAVUQ_PCE_H

#include "mavuq/design.h"
#include "mavuq/mavuq.h"

#ifdef __cplusplus
extern "C" {
#endif

/* mq_pce is declared in <mavuq/plugin.h>. */

/* An expansion refers to its basis, which must outlive it.
 *
 * Fit nout outputs by least squares on n samples: xi is n x d (row-major),
 * Y is column-major n x nout (Y[k n + i] is output k at sample i). One QR
 * of the n x P design matrix serves every output. Refuses n < P, saying
 * the minimum. *cond (may be NULL) receives the 2-norm condition number
 * estimate of the design matrix; callers warn when it is large. */
MQ_API mq_pce *mq_pce_regression(const mq_basis *b, int n, const double *xi, int nout, const double *Y,
                          double *cond, mq_error *err);
/* Fit by projection on a quadrature design: c_j = sum_i w_i psi_j(xi_i) y_i. */
MQ_API mq_pce *mq_pce_projection(const mq_basis *b, const mq_design *q, int nout, const double *Y,
                          mq_error *err);
/* An expansion on b of nout outputs with the given coefficients (P per
 * output, output after output) and leave-one-out errors (nout, or NULL for
 * none: NAN): a saved expansion read back. */
MQ_API mq_pce *mq_pce_from_coefficients(const mq_basis *b, int nout, const double *coef,
                                        const double *loo, mq_error *err);
MQ_API void mq_pce_free(mq_pce *p);
MQ_API int mq_pce_outputs(const mq_pce *p);
MQ_API const mq_basis *mq_pce_basis(const mq_pce *p);
/* The P coefficients of output k. */
MQ_API const double *mq_pce_coefficients(const mq_pce *p, int k);
/* Mean c_0 and variance sum_{j>0} c_j^2 of output k. */
MQ_API double mq_pce_mean(const mq_pce *p, int k);
MQ_API double mq_pce_variance(const mq_pce *p, int k);
/* First-order and total Sobol indices of output k, d values each (zeros
 * when the variance is zero). */
MQ_API void mq_pce_sobol(const mq_pce *p, int k, double *first, double *total);
/* Leave-one-out error of output k relative to its sample variance,
 * mean_i ((y_i - yhat_i) / (1 - h_i))^2 / var(y), h_i the leverage of sample
 * i; 0 when the output does not vary over the samples (its expansion is then
 * exactly constant); NAN when a sample has leverage 1 (n = P: the fit
 * interpolates, and no sample can be left out) and for projection. */
MQ_API double mq_pce_loo(const mq_pce *p, int k);
/* Output k at germ point xi. */
MQ_API double mq_pce_eval(const mq_pce *p, int k, const double *xi);

#ifdef __cplusplus
}
#endif

#endif
