/*
 * thrust_loop.c - what the thrust-vector controllers share: their limits,
 * the clip into the tilt cone, and the inner loop that holds a thrust vector
 * between updates and runs the attitude loop at every step.
 */
#include <math.h>
#include <stdio.h>

#include "mavuq/plugin.h"

const double mq_attitude_kp_default[3] = { 400, 400, 25 };
const double mq_attitude_kd_default[3] = { 32, 32, 8 };

const char *const mq_thrust_signal_names[MQ_THRUST_SIGNALS] = {
    "thrust_cmd", "phi_cmd", "theta_cmd", "psi_cmd", "fx_cmd", "fy_cmd", "fz_cmd",
    "active_limits", "limited_updates",
};

/* Limits from the tilt bound (deg), f_max as a fraction of the rotors' full
 * thrust and f_min as a fraction of the weight; 0, or -1 with err. */
static int make_limits(const mq_vehicle *v, double tilt_max_deg, double f_max_ratio,
                       double f_min_ratio, mq_thrust_limits *out, char *err, size_t errlen)
{
    double tilt = tilt_max_deg * 3.14159265358979323846 / 180;
    double weight = v->mass * v->g, full = 4 * v->k_f * v->w_max * v->w_max;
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

int mq_thrust_loop_init(mq_thrust_loop *tl, const mq_controller_env *env, const mq_value *p,
                        char *err, size_t errlen)
{
    const mq_vehicle *v = env->nominal ? env->nominal : env->vehicle;
    if (!v || env->nx < MQ_X_ROTORS || env->nu != 4) {
        snprintf(err, errlen, "expected a quadrotor plant (a vehicle description, 4 rotor "
                              "commands), got a plant with %d commands%s",
                 env->nu, v ? "" : " and no vehicle description");
        return -1;
    }
    if (!env->mission) {
        snprintf(err, errlen, "expected a mission to follow (waypoints and speed in the "
                              "scenario), got none");
        return -1;
    }
    double period = p[MQ_TL_PERIOD].v[0], steps = period / env->dt;
    tl->period_steps = lround(steps);
    if (tl->period_steps < 1 || fabs(steps - (double)tl->period_steps) > 1e-9 * steps) {
        snprintf(err, errlen,
                 "period: expected a whole number of integration steps of dt = %g s, got %g s",
                 env->dt, period);
        return -1;
    }
    if (make_limits(v, p[MQ_TL_PHI_MAX].v[0], p[MQ_TL_F_MAX_RATIO].v[0],
                    p[MQ_TL_F_MIN_RATIO].v[0], &tl->limits, err, errlen) != 0)
        return -1;
    tl->vehicle = *v;
    for (int i = 0; i < 3; i++) {
        tl->gains.kp[i] = p[MQ_TL_KP_ATTITUDE].v[i];
        tl->gains.kd[i] = p[MQ_TL_KD_ATTITUDE].v[i];
    }
    tl->yaw = p[MQ_TL_YAW].v[0] * 3.14159265358979323846 / 180;
    tl->step = 0;
    tl->limited = 0;
    double hover[3] = { 0, 0, v->mass * v->g };
    mq_thrust_loop_set(tl, hover, 0);
    return 0;
}

int mq_thrust_loop_due(const mq_thrust_loop *tl)
{
    return tl->step % tl->period_steps == 0;
}

void mq_thrust_loop_set(mq_thrust_loop *tl, const double f[3], int active)
{
    for (int i = 0; i < 3; i++)
        tl->f[i] = f[i];
    mq_thrust_to_attitude(f, tl->yaw, &tl->thrust, tl->att);
    tl->active = active;
    tl->limited += active > 0;
}

void mq_thrust_loop_step(mq_thrust_loop *tl, const double *x, double *u, double *signals)
{
    mq_attitude_control(&tl->vehicle, &tl->gains, x, tl->thrust, tl->att, u);
    signals[MQ_SIG_THRUST] = tl->thrust;
    signals[MQ_SIG_PHI] = tl->att[0];
    signals[MQ_SIG_THETA] = tl->att[1];
    signals[MQ_SIG_PSI] = tl->att[2];
    signals[MQ_SIG_FX] = tl->f[0];
    signals[MQ_SIG_FY] = tl->f[1];
    signals[MQ_SIG_FZ] = tl->f[2];
    signals[MQ_SIG_ACTIVE] = tl->active;
    signals[MQ_SIG_LIMITED] = (double)tl->limited;
    tl->step++;
}
