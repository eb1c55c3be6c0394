/*
 * sparse.h - sparse regression: terms chosen from a candidate basis. Part of
 * <mavuq/uq.h>.
 */
#ifndef MAVUQ_SPARSE_H
#define MAVUQ_SPARSE_H

#include "mavuq/mavuq.h"

#ifdef __cplusplus
extern "C" {
#endif

/* mq_selector (how terms are chosen) and mq_sparse (the design matrix of a
 * candidate basis at n samples, ready for many selections, one per output;
 * read-only once made, so selections may run on many threads at once) are
 * declared in <mavuq/plugin.h>. */

/* A selection: nterms terms (the constant, column 0, first, then the
 * others in the order they joined), their least-squares coefficients, the
 * corrected leave-one-out error relative to the variance of y (0 when y
 * does not vary), and the steps the path took. terms and coef are the
 * caller's, room for P each; residuals is NULL or room for n: the
 * leave-one-out residuals (y_i - yhat_i) / (1 - h_i) of the kept step,
 * times the square root of the correction, so that their mean square
 * relative to the variance is loo. */
typedef struct {
    int nterms;
    int *terms;
    double *coef;
    double *residuals;
    double loo;
    int steps;
} mq_selection;

/* The n x P design matrix A (column-major, column 0 the constant 1) of a
 * candidate basis at n >= 2 samples, copied; NULL with err. */
MQ_API mq_sparse *mq_sparse_new(int n, int P, const double *A, mq_error *err);
MQ_API void mq_sparse_free(mq_sparse *s);
/* Choose terms for y (n values) among the ncand candidate columns cand
 * (in [1, P); NULL: columns 1 .. ncand), the constant always in: along the path
 * of the selector, every step fitted by least squares on its terms, the
 * step of the smallest corrected leave-one-out error kept (for
 * MQ_SELECT_ALL the last, which needs n > ncand). The path stops after
 * max(10, limit / 10) steps without a smaller error, at an exact fit, or
 * at limit = min(ncand + 1, n / 2) terms (n - 1 below n = 4; beyond n / 2
 * the corrected error of a selection no longer ranks its steps). Columns that depend on the
 * model's are passed over. A step costs O(n c) for c the largest candidate
 * column: order the columns so that candidate sets are prefixes. */
MQ_API mq_errcode mq_sparse_select(const mq_sparse *s, mq_selector how, int ncand,
                                   const int *cand, const double *y, mq_selection *out,
                                   mq_error *err);
/* mq_sparse_select asked more by req (NULL: nothing; mq_path_request in
 * <mavuq/plugin.h>): with req->keep = K the path runs to K terms and keeps
 * that step; with req->nheld > 0 the held-out rows are predicted at every
 * step (O(nheld k) for the step of k terms), which is cross-validation
 * along the whole path for the price of one path per fold. */
MQ_API mq_errcode mq_sparse_select_path(const mq_sparse *s, mq_selector how, int ncand,
                                        const int *cand, const double *y,
                                        const mq_path_request *req, mq_selection *out,
                                        mq_error *err);

#ifdef __cplusplus
}
#endif

#endif
