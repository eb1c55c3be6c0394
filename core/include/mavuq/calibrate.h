/*
 * calibrate.h - calibration: model parameters fitted to observations. Part
 * of <mavuq/uq.h>.
 */
#ifndef MAVUQ_CALIBRATE_H
#define MAVUQ_CALIBRATE_H

#include "mavuq/mavuq.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { MQ_CALIBRATE_LM = 0, MQ_CALIBRATE_NELDER_MEAD } mq_calibrate_method;

/* How a calibration runs: its method (Levenberg-Marquardt on finite
 * differences, or Nelder-Mead where the residuals are not smooth), the
 * most residual evaluations (0: 100 (d + 1); one Jacobian of d more at the
 * end, for the covariance), the relative tolerance on the cost and the
 * step (1e-10), and the d parameters' names for messages and the caution
 * (NULL: x1, x2, ...). mq_calibrate_defaults fills in those defaults. */
typedef struct {
    mq_calibrate_method method;
    int max_evaluations;
    double tolerance;
    const char *const *names;
} mq_calibrate_settings;

MQ_API void mq_calibrate_defaults(mq_calibrate_settings *s);

/* How a calibration ended: at a minimum (to the tolerance, or where no
 * step lowers the cost), out of evaluations, stopped by its callback, or
 * at a minimum with some parameter on a bound of its box (the minimum
 * within the box, where the unconstrained one may lie beyond). */
typedef enum {
    MQ_CALIBRATE_CONVERGED = 0, MQ_CALIBRATE_MAX_EVALUATIONS, MQ_CALIBRATE_INTERRUPTED,
    MQ_CALIBRATE_AT_BOUND
} mq_calibrate_status;

/* The m residuals at each of n points x (n x d, row-major) into r (n x m):
 * 0; 1 when interrupted (the fit so far is kept); -1 with err, which stops
 * the calibration with that error. A batch is independent points: a
 * Jacobian's d, run at once (an ensemble, in parallel). */
typedef int (*mq_residual_fn)(void *ctx, int n, const double *x, double *r, mq_error *err);

/* A fit: its d parameters, the m residuals there and cost = |r|^2 / 2, the
 * residuals' variance s2 = 2 cost / (m - d) (NAN when m <= d), the
 * parameters' covariance s2 (J'J)^-1 (d x d; NAN when m <= d or J'J is
 * singular), where each parameter lies (bound: -1 on its lower bound, 1 on
 * its upper, 0 inside), the evaluations of residuals made, the iterations,
 * the status, and a caution ("" for none) when the fit should not be
 * trusted as it stands: s2 far above 1 (above 4, and above the 0.999
 * quantile of chi^2(m - d) / (m - d): the residuals far larger than the
 * noise the weights assume, as 1/sigma), a standard error above the width
 * of the parameter's bounds (the targets hardly determine it), a pair of
 * parameters whose correlation is within 1e-3 of +-1 or a singular J'J
 * (not identifiable apart), or no covariance for m <= d; it names the
 * parameters. */
typedef struct {
    double *x, *r, *cov;
    int *bound;
    double cost, s2;
    int evaluations, iterations;
    mq_calibrate_status status;
    char caution[1024];
} mq_calibration;

/* Minimise |f(x)|^2 / 2 over lo <= x <= hi (d parameters, finite bounds)
 * from x0, by set's method: a Levenberg-Marquardt step clamped into the
 * box, a forward-difference Jacobian stepping inward at a bound; or
 * Nelder-Mead with its vertices clamped. Every point f sees lies in the
 * box, its ends exactly. Into out (mq_calibration_free gives it back); an
 * error for bad arguments, from f, for a residual that is not finite, for
 * a cost that is not (residuals whose squares overflow) at the start, and
 * for a Jacobian that is not; a trial step whose cost is not finite is
 * refused as one that does not lower it. Messages name the parameters by
 * set->names. */
MQ_API mq_errcode mq_calibrate(int d, int m, const double *lo, const double *hi,
                               const double *x0, mq_residual_fn f, void *ctx,
                               const mq_calibrate_settings *set, mq_calibration *out,
                               mq_error *err);
MQ_API void mq_calibration_free(mq_calibration *c);

#ifdef __cplusplus
}
#endif

#endif
