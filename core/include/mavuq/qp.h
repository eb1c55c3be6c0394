/*
 * qp.h - a dense convex QP solver: min 1/2 x'Hx + g'x subject to Cx <= d,
 * with H symmetric positive definite, solved exactly by the dual active-set
 * method of Goldfarb and Idnani. H's factorization is made once; between
 * solves the solver keeps the last active set and its factorization, so a
 * sequence of problems that share H and C (an MPC) restarts from where the
 * previous one ended. The types (mq_qp, mq_qp_status, mq_qp_settings) are
 * in <mavuq/plugin.h>; plugins reach these functions through the host
 * services.
 */
#ifndef MAVUQ_QP_H
#define MAVUQ_QP_H

#include "mavuq/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Default settings for a problem of n variables and m constraints. */
MQ_API mq_qp_settings mq_qp_settings_default(int n, int m);
/* A solver for n variables and m constraints (m may be 0): H is n x n and C
 * is m x n, both row-major, copied. NULL when H is not positive definite,
 * sizes are bad or memory runs out; errmsg (errlen bytes, may be NULL) says
 * which. settings may be NULL for the defaults. */
MQ_API mq_qp *mq_qp_new(int n, int m, const double *H, const double *C,
                        const mq_qp_settings *settings, char *errmsg, int errlen);
MQ_API void mq_qp_free(mq_qp *qp);
/* Solve for linear term g (n) and bounds d (m): x (n) receives the
 * minimizer, lambda (m, may be NULL) the multipliers (H x + g + C'lambda = 0,
 * lambda >= 0, lambda_i (C x - d)_i = 0). */
MQ_API mq_qp_status mq_qp_solve(mq_qp *qp, const double *g, const double *d, double *x,
                                double *lambda);
/* A batch of the solvers qps[0 .. lanes - 1] (1 <= lanes <= MQ_BATCH),
 * which must have been made from the same H, C and settings: NULL when
 * they were not, or memory runs out. It refers to the solvers, which
 * outlive it. */
MQ_API mq_qp_batch *mq_qp_batch_new(mq_qp *const *qps, int lanes);
MQ_API void mq_qp_batch_free(mq_qp_batch *batch);
/* mq_qp_solve of every lane l whose solve[l] is set, with g and x the
 * structures of arrays of the lanes' linear terms and minimizers (value i
 * of lane l at [i * MQ_BATCH + l]), d[l] lane l's bounds and status[l] its
 * status; each lane's solver ends as its own solve leaves it, bit for bit.
 * The lanes whose solvers hold no active constraint and whose unconstrained
 * minimizer is feasible are solved at once, the others one by one. */
MQ_API void mq_qp_batch_solve(mq_qp_batch *batch, const int *solve, const double *g,
                              const double *const *d, double *x, mq_qp_status *status);
/* Forget the warm-start active set. */
MQ_API void mq_qp_reset(mq_qp *qp);
/* Active-set changes in the last solve, and the size of its active set. */
MQ_API int mq_qp_iterations(const mq_qp *qp);
MQ_API int mq_qp_active_count(const mq_qp *qp);

#ifdef __cplusplus
}
#endif

#endif
