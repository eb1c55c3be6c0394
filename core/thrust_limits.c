/*
 * thrust_limits.c - the limits of a thrust vector: from the tilt bound and
 * the thrust ratios of a thrust-vector controller, and the clip into them.
 */
#include <math.h>
#include <stdio.h>

#include "mavuq/multirotor.h"
#include "thrust_adapter.h"

int mq_thrust_limits_make(const mq_vehicle *v, double tilt_max_deg, double f_max_ratio,
                          double f_min_ratio, mq_thrust_limits *out, char *err, size_t errlen)
{
    double tilt = tilt_max_deg * MQ_PI / 180;
    double weight = v->mass * v->g, full = mq_vehicle_full_thrust(v);
    out->tilt_max = tilt;
    out->f_max = f_max_ratio * full;
    out->f_min = f_min_ratio * weight;
    double cap = out->f_max * cos(tilt);
    if (out->f_min >= cap) {
        snprintf(err, errlen,
                 "f_min_ratio: expected f_min = %g N below f_max cos(phi_max) = %g N, got "
                 "f_min_ratio = %g", out->f_min, cap, f_min_ratio);
        return -1;
    }
    if (weight > cap || weight < out->f_min) {
        snprintf(err, errlen,
                 "f_max_ratio: expected the hover thrust m g = %g N within [f_min, f_max "
                 "cos(phi_max)] = [%g, %g] N, got f_max_ratio = %g", weight, out->f_min, cap,
                 f_max_ratio);
        return -1;
    }
    return 0;
}

int mq_thrust_clip(const mq_thrust_limits *lim, double f[3])
{
    int active = 0;
    double cap = lim->f_max * cos(lim->tilt_max);
    if (f[2] < lim->f_min || f[2] > cap) {
        f[2] = f[2] < lim->f_min ? lim->f_min : cap;
        active++;
    }
    double h = hypot(f[0], f[1]), hmax = tan(lim->tilt_max) * f[2];
    if (h > hmax) {
        f[0] *= hmax / h;
        f[1] *= hmax / h;
        active++;
    }
    return active;
}
