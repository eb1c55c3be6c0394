/* lcalibration.h - a calibration's fit as a Lua table (private to lua/). */
#ifndef LCALIBRATION_H
#define LCALIBRATION_H

#include <lua.h>

#include "mavuq/uq.h"

/* Push the fit c of d parameters (their names in the array at names) to m
 * residuals by method ("lm", "nelder_mead") as a table: names, parameters
 * and std_errors by name, at_bound (by name, "lower" or "upper", for those
 * on a bound), covariance, residuals, cost, s2, evaluations, iterations,
 * status, caution (nil for none), method and report. */
void lbind_push_calibration(lua_State *L, int names, int d, const mq_calibration *c, int m,
                            const char *method);

#endif
