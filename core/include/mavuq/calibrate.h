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
 * end, for the covariance), and the relative tolerance on the cost and
 * the step (1e-10). mq_calibrate_defaults fills in those defaults. */
typedef struct {
    mq_calibrate_method method;
    int max_evaluations;
    double tolerance;
} mq_calibrate_settings;

MQ_API void mq_calibrate_defaults(mq_calibrate_settings *s);

/* How a calibration ended: at a minimum (to the tolerance, or where no
 * step lowers the cost), out of evaluations, or stopped by its callback. */
typedef enum {
    MQ_CALIBRATE_CONVERGED = 0, MQ_CALIBRATE_MAX_EVALUATIONS, MQ_CALIBRATE_INTERRUPTED
} mq_calibrate_status;

/* The m residuals at each of n points x (n x d, row-major) into r (n x m):
 * 0; 1 when interrupted (the fit so far is kept); -1 with err, which stops
 * the calibration with that error. A batch is independent points: a
 * Jacobian's d, run at once (an ensemble, in parallel). */
typedef int (*mq_residual_fn)(void *ctx, int n, const double *x, double *r, mq_error *err);

/* A fit: its d parameters, the m residuals there and cost = |r|^2 / 2, the
 * parameters' covariance s^2 (J'J)^-1 (d x d; s^2 = 2 cost / (m - d), the
 * residuals' variance; NAN when m <= d or J'J is singular), the
 * evaluations of residuals made, the iterations and the status. */
typedef struct {
    double *x, *r, *cov;
    double cost;
    int evaluations, iterations;
    mq_calibrate_status status;
} mq_calibration;

/* Minimise |f(x)|^2 / 2 over lo <= x <= hi (d parameters, finite bounds)
 * from x0, by set's method: a Levenberg-Marquardt step clamped into the
 * box, a forward-difference Jacobian stepping inward at a bound; or
 * Nelder-Mead with its vertices clamped. Into out (mq_calibration_free
 * gives it back); an error for bad arguments or from f. */
MQ_API mq_errcode mq_calibrate(int d, int m, const double *lo, const double *hi,
                               const double *x0, mq_residual_fn f, void *ctx,
                               const mq_calibrate_settings *set, mq_calibration *out,
                               mq_error *err);
MQ_API void mq_calibration_free(mq_calibration *c);

#ifdef __cplusplus
}
#endif

#endif
