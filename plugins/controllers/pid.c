/*
 * pid.c - a cascaded position/velocity PID producing a thrust vector, as in
 * common autopilots (PX4's multicopter position control): every `period`,
 *   v_sp = v_ref + kp_position (r_ref - r),
 *   a_sp = kp_velocity (v_sp - v) + ki_velocity * integral(v_sp - v),
 *   f = m (a_sp + g e3),
 * clipped to the same tilt and thrust limits as the MPC (the tilt cone,
 * f_min <= f_z <= f_max cos(phi_max)); the integral is held while a limit
 * acts. It is a thrust-vector controller: the host's adapter adds the
 * shared parameters and runs the attitude loop.
 */
#include <stdlib.h>

#include "mavuq/plugin.h"

enum { P_KPR, P_KPV, P_KIV, P_COUNT };

static const double kpr_def[3] = { 2, 2, 3 }, kpv_def[3] = { 5, 5, 6 }, kiv_def[3] = { 1, 1, 2 };

static const mq_param params[P_COUNT] = {
    { "kp_position", MQ_VECTOR, 3, 0, kpr_def, 0, 0, 1e4, 0, "1/s", NULL,
      "position loop gain, per axis" },
    { "kp_velocity", MQ_VECTOR, 3, 0, kpv_def, 0, 0, 1e4, 0, "1/s", NULL,
      "velocity loop proportional gain, per axis" },
    { "ki_velocity", MQ_VECTOR, 3, 0, kiv_def, 0, 0, 1e4, 0, "1/s^2", NULL,
      "velocity loop integral gain, per axis" },
};

typedef struct {
    const mq_host *host;
    const mq_mission *mission;
    mq_vehicle vehicle;
    mq_thrust_limits limits;
    double period, kpr[3], kpv[3], kiv[3], integral[3];
} pid;

static void *create(const mq_component *component, const mq_value *p, const mq_thrust_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    pid *c = calloc(1, sizeof *c);
    if (!c) {
        env->env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    c->host = env->env->host;
    c->mission = env->env->mission;
    c->vehicle = *env->vehicle;
    c->limits = env->limits;
    c->period = env->period;
    for (int a = 0; a < 3; a++) {
        c->kpr[a] = p[P_KPR].v[a];
        c->kpv[a] = p[P_KPV].v[a];
        c->kiv[a] = p[P_KIV].v[a];
    }
    return c;
}

static int update(void *self, double t, const double *x, double f[3], int *active, char *err,
                  size_t errlen)
{
    (void)err, (void)errlen;
    pid *c = self;
    double r[3], v[3], e[3];
    const mq_vehicle *veh = &c->vehicle;
    c->host->mission_reference(c->mission, t, r, v);
    for (int a = 0; a < 3; a++) {
        e[a] = v[a] + c->kpr[a] * (r[a] - x[MQ_X_R + a]) - x[MQ_X_V + a];
        f[a] = veh->mass * (c->kpv[a] * e[a] + c->kiv[a] * c->integral[a]);
    }
    f[2] += veh->mass * veh->g;
    *active = c->host->thrust_clip(&c->limits, f);
    for (int a = 0; a < 3 && !*active; a++)
        c->integral[a] += e[a] * c->period;
    return 0;
}

static const mq_thrust_ops ops = {
    .size = sizeof ops,
    .default_period = 0.01,
    .create = create,
    .destroy = free,
    .update = update,
};

static const mq_component pid_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_THRUST_CONTROLLER, "pid", "1.0",
    "cascaded position/velocity PID of the thrust vector, same limits and attitude loop as mpc",
    { params, P_COUNT, NULL, 0 },
    { .thrust = &ops }, NULL,
};

MQ_PLUGIN(pid)
{
    return &pid_component;
}
