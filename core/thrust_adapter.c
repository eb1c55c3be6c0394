/*
 * thrust_adapter.c - what the thrust-vector controllers share, as an
 * adapter: a controller of kind MQ_KIND_THRUST_CONTROLLER gives a thrust
 * vector every period; the adapter adds the shared parameters to its
 * schema, checks the plant and the limits, calls it when due, holds its
 * thrust vector between updates and runs the attitude loop and the
 * allocation at every integration step, recording the thrust-loop
 * signals. The yaw command is the yaw parameter plus the mission's heading
 * reference at each step, its rate and acceleration fed forward; unless
 * that command is 0 throughout (the seed's loop, DESIGN section 5), the
 * attitude errors are turned into the body frame. The
 * seed's x quadrotor keeps the seed's loop (the inverse mixer,
 * each rotor thrust clamped), so that its published figures stay; every
 * other vehicle gets the allocation with its saturation priority.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/mission.h"
#include "mavuq/multirotor.h"
#include "thrust_adapter.h"

static const double kp_default[3] = { 400, 400, 25 };
static const double kd_default[3] = { 32, 32, 8 };

/* The shared parameters; the period's default is the controller's. */
static const mq_param shared_params[MQ_TL_PARAMS] = {
    { "period", MQ_NUMBER, 1, 0, NULL, 0, 0, 10, MQ_MIN_OPEN, "s", NULL,
      "update period of the position controller (a whole number of integration steps)" },
    { "phi_max", MQ_NUMBER, 1, 30, NULL, 0, 0, 90, MQ_MIN_OPEN | MQ_MAX_OPEN, "deg", NULL,
      "largest tilt of the thrust vector from the vertical" },
    { "f_max_ratio", MQ_NUMBER, 1, 0.8, NULL, 0, 0, 1, MQ_MIN_OPEN, "", NULL,
      "f_max as a fraction of the rotors' full thrust, sum k_f w_max^2 along body Z (4 k_f "
      "w_max^2 on a quadrotor); f_z <= f_max cos(phi_max)" },
    { "f_min_ratio", MQ_NUMBER, 1, 0.1, NULL, 0, 0, 1, MQ_MAX_OPEN, "", NULL,
      "f_min as a fraction of the weight m g; f_z >= f_min" },
    { "yaw", MQ_NUMBER, 1, 0, NULL, 0, -180, 180, 0, "deg", NULL,
      "yaw command psi: an offset to the mission's heading reference (0 without headings)" },
    { "kp_attitude", MQ_VECTOR, 3, 0, kp_default, 0, 0, 1e6, 0, "1/s^2", NULL,
      "attitude loop proportional gains (phi, theta, psi)" },
    { "kd_attitude", MQ_VECTOR, 3, 0, kd_default, 0, 0, 1e6, 0, "1/s", NULL,
      "attitude loop rate gains (phi, theta, psi)" },
};

/* Recorded signals, in this order. */
enum {
    SIG_THRUST, SIG_PHI, SIG_THETA, SIG_PSI, SIG_FX, SIG_FY, SIG_FZ, SIG_ACTIVE, SIG_LIMITED,
    SIG_SATURATION, SIGNALS
};
static const mq_channel signals[SIGNALS] = {
    { "thrust_cmd", "N", MQ_ROLE_THRUST_COMMAND, 0 },
    { "phi_cmd", "rad", MQ_ROLE_ATTITUDE_COMMAND, 0 },
    { "theta_cmd", "rad", MQ_ROLE_ATTITUDE_COMMAND, 1 },
    { "psi_cmd", "rad", MQ_ROLE_ATTITUDE_COMMAND, 2 },
    { "fx_cmd", "N", MQ_ROLE_THRUST_VECTOR, 0 },
    { "fy_cmd", "N", MQ_ROLE_THRUST_VECTOR, 1 },
    { "fz_cmd", "N", MQ_ROLE_THRUST_VECTOR, 2 },
    { "active_limits", "", MQ_ROLE_ACTIVE_LIMITS, 0 },
    { "limited_updates", "", MQ_ROLE_LIMITED_UPDATES, 0 },
    { "allocation_stage", "", MQ_ROLE_NONE, 0 },
};

/* An adapted controller: the inner instance and the loop around it. */
typedef struct {
    const mq_thrust_ops *ops;
    void *inner;
    mq_vehicle vehicle;  /* the one designed for */
    mq_allocation *allocation;  /* of vehicle's rotors; NULL for the seed's x quadrotor */
    mq_thrust_limits limits;
    mq_attitude_gains gains;
    double yaw;          /* rad */
    const mq_mission *heading;  /* the mission when it has headings, else NULL */
    long period_steps;   /* integration steps per update */
    long step;           /* steps taken */
    int nx;              /* the plant's state size */
    double f[3], thrust, att[3];
    int active;
    long limited;
} adapter;

/* Take a new thrust vector on which `active` limits bind. */
static void set_thrust(adapter *a, const double f[3], int active)
{
    for (int i = 0; i < 3; i++)
        a->f[i] = f[i];
    mq_thrust_to_attitude(f, a->yaw, &a->thrust, a->att);
    a->active = active;
    a->limited += active > 0;
}

static void destroy(void *self)
{
    adapter *a = self;
    if (a->inner && a->ops->destroy)
        a->ops->destroy(a->inner);
    mq_allocation_free(a->allocation);
    free(a);
}

/* Check the plant, the mission, the period and the limits, then make the
 * inner controller from its own parameters (after the shared ones). */
static void *create(const mq_component *c, const mq_value *p, const mq_env *env, char *err,
                    size_t errlen)
{
    const mq_component *inner = c->data;
    const mq_vehicle *given = env->nominal ? env->nominal : env->vehicle;
    mq_vehicle rotors;
    const mq_vehicle *v = given ? &rotors : NULL;
    if (given) {
        rotors = *given;
        mq_vehicle_rotors(&rotors);
    }
    if (!v || v->nrotors < 4 || env->nu != v->nrotors || env->nx < MQ_X_ROTORS + env->nu) {
        snprintf(err, errlen, "expected a multirotor plant (a vehicle description of at least 4 "
                              "rotors, a command and a speed state for each), got a plant with "
                              "%d commands%s", env->nu, !v ? " and no vehicle description"
                              : v->nrotors != env->nu ? " for a vehicle of another rotor count"
                              : "");
        return NULL;
    }
    if (!env->mission) {
        snprintf(err, errlen, "expected a mission to follow (waypoints and speed in the "
                              "scenario), got none");
        return NULL;
    }
    adapter *a = calloc(1, sizeof *a);
    if (!a) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    a->ops = inner->ops.thrust;
    a->nx = env->nx;
    double period = p[MQ_TL_PERIOD].v[0], steps = period / env->dt;
    a->period_steps = lround(steps);
    if (a->period_steps < 1 || fabs(steps - (double)a->period_steps) > 1e-9 * steps) {
        snprintf(err, errlen,
                 "period: expected a whole number of integration steps of dt = %g s, got %g s",
                 env->dt, period);
        destroy(a);
        return NULL;
    }
    if (mq_thrust_limits_make(v, p[MQ_TL_PHI_MAX].v[0], p[MQ_TL_F_MAX_RATIO].v[0],
                              p[MQ_TL_F_MIN_RATIO].v[0], &a->limits, err, errlen) != 0) {
        destroy(a);
        return NULL;
    }
    a->vehicle = *v;
    if (!mq_vehicle_is_x_quadrotor(v) && !(a->allocation = mq_allocation_new(v, err, errlen))) {
        destroy(a);
        return NULL;
    }
    for (int i = 0; i < 3; i++) {
        a->gains.kp[i] = p[MQ_TL_KP_ATTITUDE].v[i];
        a->gains.kd[i] = p[MQ_TL_KD_ATTITUDE].v[i];
    }
    a->yaw = p[MQ_TL_YAW].v[0] * MQ_PI / 180;
    a->heading = mq_mission_has_headings(env->mission) ? env->mission : NULL;
    double hover[3] = { 0, 0, v->mass * v->g };
    set_thrust(a, hover, 0);
    mq_thrust_env tenv = { sizeof tenv, env, &a->vehicle, a->limits, period };
    a->inner = a->ops->create(inner, p + MQ_TL_PARAMS, &tenv, err, errlen);
    if (!a->inner) {
        destroy(a);
        return NULL;
    }
    return a;
}

static int update(void *self, double t, const double *x, double *u, double *sig, char *err,
                  size_t errlen)
{
    adapter *a = self;
    if (a->step % a->period_steps == 0) {
        double f[3] = { a->f[0], a->f[1], a->f[2] };
        int active = 0;
        if (a->ops->update(a->inner, t, x, f, &active, err, errlen) != 0)
            return -1;
        set_thrust(a, f, active);
    }
    mq_rate_reference turn = { { 0, 0, 0 }, { 0, 0, 0 } }, *ref = NULL;
    if (a->heading) { /* the heading's rate and acceleration as the body's about Z */
        double d[3];
        mq_mission_heading_derivatives(a->heading, t, 3, d);
        a->att[2] = a->yaw + d[0];
        turn.rate[2] = d[1];
        turn.accel[2] = d[2];
        ref = &turn;
    } else if (a->yaw != 0) { /* a held yaw away from 0: the errors turned, no feed-forward */
        ref = &turn;
    }
    int stage = a->allocation ? mq_rotor_attitude_control(a->allocation, &a->gains, x, a->thrust,
                                                          a->att, ref, u)
                              : mq_seed_attitude_control(&a->vehicle, &a->gains, x, a->thrust,
                                                         a->att, ref, u);
    sig[SIG_THRUST] = a->thrust;
    sig[SIG_PHI] = a->att[0];
    sig[SIG_THETA] = a->att[1];
    sig[SIG_PSI] = a->att[2];
    sig[SIG_FX] = a->f[0];
    sig[SIG_FY] = a->f[1];
    sig[SIG_FZ] = a->f[2];
    sig[SIG_ACTIVE] = a->active;
    sig[SIG_LIMITED] = (double)a->limited;
    sig[SIG_SATURATION] = stage;
    a->step++;
    return 0;
}

/* The signals of update, lane l of the structure of arrays sig. */
static void lane_signals(const adapter *a, int stage, double *sig, int l)
{
    const double values[SIGNALS] = { a->thrust, a->att[0], a->att[1], a->att[2], a->f[0],
                                     a->f[1], a->f[2], a->active, (double)a->limited, stage };
    for (int i = 0; i < SIGNALS; i++)
        sig[i * MQ_BATCH + l] = values[i];
}

/* A batch of adapters: the seed's loop of the x quadrotor at yaw 0, its
 * vehicles' and gains' lanes. */
typedef struct {
    adapter *lane[MQ_BATCH];
    int n;
    mq_seed_attitude_lanes loop;
    void *inner; /* the inner controllers' batch, or NULL: they update one by one */
} adapter_batch;

static void batch_free(void *batch)
{
    adapter_batch *b = batch;
    if (b && b->inner)
        b->lane[0]->ops->batch_free(b->inner);
    free(b);
}

/* Lanes batch when each runs the seed's loop (no allocation, no heading,
 * yaw 0) on the same schedule; their vehicles and gains are free. */
static void *batch_new(void *const *selves, int n)
{
    adapter_batch *b = malloc(sizeof *b);
    if (!b)
        return NULL;
    const mq_vehicle *v[MQ_BATCH];
    const mq_attitude_gains *k[MQ_BATCH];
    adapter *first = selves[0];
    b->n = n;
    for (int l = 0; l < MQ_BATCH; l++) {
        adapter *a = b->lane[l] = selves[l < n ? l : 0]; /* lanes past n: the first's */
        if (a->allocation || a->heading || a->yaw != 0 || a->period_steps != first->period_steps ||
            a->step != first->step || a->nx != first->nx || a->ops != first->ops) {
            free(b);
            return NULL;
        }
        v[l] = &a->vehicle;
        k[l] = &a->gains;
    }
    mq_seed_attitude_lanes_make(v, k, &b->loop);
    const mq_thrust_ops *ops = first->ops;
    void *inner[MQ_BATCH];
    for (int l = 0; l < n; l++)
        inner[l] = b->lane[l]->inner;
    b->inner = MQ_OPTIONAL(mq_thrust_ops, ops, batch_new) && ops->batch_free && ops->update_batch
                   ? ops->batch_new(inner, n)
                   : NULL;
    return b;
}

/* The inner controllers' update of the lanes due at t: at once when they
 * batch, else one by one. */
static void inner_updates(adapter_batch *b, double t, const double *x, const int *due,
                          int *failed, char *err, size_t errlen)
{
    double f[3 * MQ_BATCH], xl[MQ_X_ROTORS + MQ_ROTORS_MAX];
    int active[MQ_BATCH] = { 0 };
    for (int l = 0; l < MQ_BATCH; l++)
        for (int i = 0; i < 3; i++)
            f[i * MQ_BATCH + l] = b->lane[l]->f[i];
    if (b->inner)
        b->lane[0]->ops->update_batch(b->inner, t, x, due, f, active, failed, err, errlen);
    for (int l = 0; l < b->n; l++) {
        adapter *a = b->lane[l];
        if (!due[l])
            continue;
        double fl[3] = { f[l], f[MQ_BATCH + l], f[2 * MQ_BATCH + l] };
        if (!b->inner) {
            for (int i = 0; i < a->nx; i++)
                xl[i] = x[i * MQ_BATCH + l];
            failed[l] = a->ops->update(a->inner, t, xl, fl, &active[l],
                                       err + (size_t)l * errlen, errlen) != 0;
        }
        if (!failed[l])
            set_thrust(a, fl, active[l]);
    }
}

/* update of every running lane: the inner controllers on their schedule,
 * the attitude loops at once. */
static void update_batch(void *batch, double t, const double *x, const int *running, double *u,
                         double *sig, int *failed, char *err, size_t errlen)
{
    adapter_batch *b = batch;
    double thrust[MQ_BATCH], att[3 * MQ_BATCH];
    int due[MQ_BATCH] = { 0 }, any = 0;
    for (int l = 0; l < b->n; l++) {
        adapter *a = b->lane[l];
        due[l] = running[l] && a->step % a->period_steps == 0;
        any |= due[l];
    }
    if (any)
        inner_updates(b, t, x, due, failed, err, errlen);
    for (int l = 0; l < MQ_BATCH; l++) {
        adapter *a = b->lane[l];
        thrust[l] = a->thrust;
        for (int i = 0; i < 3; i++)
            att[i * MQ_BATCH + l] = a->att[i];
    }
    int stage[MQ_BATCH];
    mq_seed_attitude_control_batch(&b->loop, x, thrust, att, u, stage);
    for (int l = 0; l < b->n; l++)
        if (running[l] && !failed[l]) {
            lane_signals(b->lane[l], stage[l], sig, l);
            b->lane[l]->step++;
        }
}

static const mq_controller_ops adapter_ops = {
    .size = sizeof adapter_ops,
    .nsignals = SIGNALS,
    .signals = signals,
    .create = create,
    .destroy = destroy,
    .update = update,
    .batch_new = batch_new,
    .batch_free = batch_free,
    .update_batch = update_batch,
};

/* The adapted component and its merged parameter array, in one block. */
typedef struct {
    mq_component component;
    mq_param params[];
} adapted;

mq_component *mq_thrust_adapter_new(const mq_component *inner, mq_error *err)
{
    int own = inner->schema.nparams, n = MQ_TL_PARAMS + own;
    adapted *a = malloc(sizeof *a + sizeof(mq_param) * (size_t)n);
    if (!a) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        return NULL;
    }
    memcpy(a->params, shared_params, sizeof shared_params);
    a->params[MQ_TL_PERIOD].def = inner->ops.thrust->default_period;
    if (own > 0)
        memcpy(a->params + MQ_TL_PARAMS, inner->schema.params, sizeof(mq_param) * (size_t)own);
    a->component = *inner;
    a->component.kind = MQ_KIND_CONTROLLER;
    a->component.schema.params = a->params;
    a->component.schema.nparams = n;
    a->component.ops.controller = &adapter_ops;
    a->component.data = inner;
    return &a->component;
}

void mq_thrust_adapter_free(mq_component *c)
{
    free(c); /* the component is the first member of its block */
}
