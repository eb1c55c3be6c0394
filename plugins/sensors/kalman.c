/*
 * kalman.c - a state estimator as a sensor: the measurement model of
 * measurement.h, and a linear Kalman filter of position and velocity per
 * axis that gives the controller its estimate (with the measured attitude
 * and body rates; the rotor speeds pass through).
 *
 * The filter's input is an accelerometer: at every step the mean
 * acceleration over the step that ended, (v(t) - v(t - dt)) / dt, plus
 * white noise of std acceleration_std (an ideal, gravity-compensated
 * accelerometer in the ground frame, as an inertial unit's velocity
 * increment). The prediction is exact for it: with dv the measured
 * velocity increment, r += v dt + dv dt / 2, v += dv, and the process noise
 * over a step, from the noise w of dv (std acceleration_std dt), is
 * Q = var(w) [dt^2/4, dt/2; dt/2, 1]. Because the input measures what the
 * vehicle does, the estimation error evolves by the filter's own model
 * whatever the controller commands, and the filter is consistent: its
 * error has the covariance P it predicts (NEES chi-square distributed).
 * The attitude and body rates are measured at every step (an inertial
 * unit's rate, as the accelerometer's); `rate` is that of the position
 * and velocity measurements. At each of their samples the position (and
 * the velocity, on an axis whose velocity_std is not zero; a velocity of
 * zero noise is not measured) updates the estimate with the measurement
 * noise's variance; a measurement of zero variance into a zero covariance
 * is taken as it is.
 * The filter assumes noise_scale times the noise it is given (1: tuned to
 * its sensors; another value, a mistuned filter). The estimate starts at
 * the true state plus normals of std initial_std, P at their variances.
 * Biases are unknown to the filter. Records what the controller sees and
 * P per axis (P_rr, P_rv, P_vv).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "measurement.h"

enum { P_ACCELERATION_STD = M_COUNT, P_INITIAL_STD, P_NOISE_SCALE, P_COUNT };
/* Keys of the filter's normals beside the measurements' (0 .. 11). */
enum { KEY_ACCELERATION = MEASURED_STATES, KEY_INITIAL = KEY_ACCELERATION + 3 };
enum { NSIGNALS = MEASURED_STATES + 9 };

static const mq_param params[P_COUNT] = {
    MEASUREMENT_PARAMS,
    { "acceleration_std", MQ_VECTOR, 3, 0, NULL, 0, 0, 1e3, 0, "m/s^2", NULL,
      "standard deviation of the white noise on each step's measured mean acceleration, the "
      "filter's input, per axis" },
    { "initial_std", MQ_VECTOR, 2, 0, NULL, 0, 0, 1e3, 0, "m, m/s", NULL,
      "standard deviations {position, velocity} of the initial estimate's error, every axis" },
    { "noise_scale", MQ_NUMBER, 1, 1, NULL, 0, 0, 1e3, MQ_MIN_OPEN, "", NULL,
      "the filter assumes this times every noise's standard deviation (1: tuned to its "
      "sensors)" },
};

static const mq_channel signals[NSIGNALS] = {
    MEASUREMENT_SIGNALS,
    { "P_rr_x", "m^2", MQ_ROLE_NONE, 0 },     { "P_rr_y", "m^2", MQ_ROLE_NONE, 1 },
    { "P_rr_z", "m^2", MQ_ROLE_NONE, 2 },     { "P_rv_x", "m^2/s", MQ_ROLE_NONE, 0 },
    { "P_rv_y", "m^2/s", MQ_ROLE_NONE, 1 },   { "P_rv_z", "m^2/s", MQ_ROLE_NONE, 2 },
    { "P_vv_x", "m^2/s^2", MQ_ROLE_NONE, 0 }, { "P_vv_y", "m^2/s^2", MQ_ROLE_NONE, 1 },
    { "P_vv_z", "m^2/s^2", MQ_ROLE_NONE, 2 },
};

/* One axis: the estimate of position and velocity and its covariance. */
typedef struct {
    double r, v;
    double prr, prv, pvv;
} axis_filter;

typedef struct {
    measurement m;
    double dt;
    double acc_std[3];   /* the input's noise */
    double q[3];         /* the variance of each step's velocity increment, as assumed */
    double rr[3], rv[3]; /* the measurements' variances, as assumed (rv 0: not measured) */
    double initial[2];   /* initial_std */
    long long steps;     /* steps filtered so far */
    double v_prev[3];    /* the true velocity at the last step */
    axis_filter axis[3];
} kalman;

/* The estimate from a step's velocity increment dv. */
static void predict(axis_filter *f, double dt, double dv, double q)
{
    f->r += f->v * dt + 0.5 * dv * dt;
    f->v += dv;
    double prr = f->prr + 2 * dt * f->prv + dt * dt * f->pvv;
    double prv = f->prv + dt * f->pvv;
    f->prr = prr + 0.25 * dt * dt * q;
    f->prv = prv + 0.5 * dt * q;
    f->pvv += q;
}

/* The update by a measurement z of the position (which = 0) or the
 * velocity (1) of variance var. */
static void update(axis_filter *f, int which, double z, double var)
{
    double *own = which == 0 ? &f->r : &f->v, *other = which == 0 ? &f->v : &f->r;
    double pown = which == 0 ? f->prr : f->pvv, s = pown + var;
    if (s == 0) { /* an exact measurement of an exact estimate */
        *own = z;
        return;
    }
    double k_own = pown / s, k_other = f->prv / s, innovation = z - *own;
    *own += k_own * innovation;
    *other += k_other * innovation;
    double prr = f->prr, prv = f->prv, pvv = f->pvv;
    if (which == 0) {
        f->prr = (1 - k_own) * prr;
        f->prv = (1 - k_own) * prv;
        f->pvv = pvv - k_other * prv;
    } else {
        f->prr = prr - k_other * prv;
        f->prv = (1 - k_own) * prv;
        f->pvv = (1 - k_own) * pvv;
    }
}

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    kalman *k = calloc(1, sizeof *k);
    if (!k) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    if (measurement_init(&k->m, p, env, err, errlen) != 0) {
        free(k);
        return NULL;
    }
    double scale = p[P_NOISE_SCALE].v[0], dt = env->dt;
    k->dt = dt;
    k->m.period[GROUP_ATTITUDE] = k->m.period[GROUP_RATES] = 1;
    for (int a = 0; a < 3; a++) {
        k->acc_std[a] = p[P_ACCELERATION_STD].v[a];
        double dv_std = scale * k->acc_std[a] * dt;
        double r_std = scale * k->m.std[GROUP_POSITION][a];
        double v_std = scale * k->m.std[GROUP_VELOCITY][a];
        k->q[a] = dv_std * dv_std;
        k->rr[a] = r_std * r_std;
        k->rv[a] = v_std * v_std;
    }
    k->initial[0] = p[P_INITIAL_STD].v[0];
    k->initial[1] = p[P_INITIAL_STD].v[1];
    return k;
}

/* The initial estimate from the true state x: normals of key KEY_INITIAL + a. */
static void start(kalman *k, const double *x)
{
    const double *initial = k->initial;
    for (int a = 0; a < 3; a++) {
        axis_filter *f = &k->axis[a];
        double z[2];
        measurement_normals(&k->m, KEY_INITIAL + (uint64_t)a, 0, z);
        f->r = x[MQ_X_R + a] + initial[0] * z[0];
        f->v = x[MQ_X_V + a] + initial[1] * z[1];
        f->prr = initial[0] * initial[0];
        f->prv = 0;
        f->pvv = initial[1] * initial[1];
        k->v_prev[a] = x[MQ_X_V + a];
    }
}

static int measure(void *self, double t, const double *x, const double *u_prev, double *seen,
                   double *sig, char *err, size_t errlen)
{
    (void)t, (void)u_prev, (void)err, (void)errlen;
    kalman *k = self;
    long long step = k->steps++;
    if (step == 0)
        start(k, x);
    for (int a = 0; a < 3 && step > 0; a++) {
        double dv = x[MQ_X_V + a] - k->v_prev[a];
        if (k->acc_std[a] != 0) {
            double z[2];
            measurement_normals(&k->m, KEY_ACCELERATION + (uint64_t)a, (uint64_t)step, z);
            dv += k->acc_std[a] * k->dt * z[0];
        }
        predict(&k->axis[a], k->dt, dv, k->q[a]);
        k->v_prev[a] = x[MQ_X_V + a];
    }
    if (measurement_step(&k->m, x))
        for (int a = 0; a < 3; a++) {
            update(&k->axis[a], 0, k->m.held[MQ_X_R + a], k->rr[a]);
            if (k->rv[a] > 0)
                update(&k->axis[a], 1, k->m.held[MQ_X_V + a], k->rv[a]);
        }
    memcpy(seen, k->m.held, sizeof k->m.held);
    for (int a = 0; a < 3; a++) {
        const axis_filter *f = &k->axis[a];
        seen[MQ_X_R + a] = f->r;
        seen[MQ_X_V + a] = f->v;
        sig[MEASURED_STATES + a] = f->prr;
        sig[MEASURED_STATES + 3 + a] = f->prv;
        sig[MEASURED_STATES + 6 + a] = f->pvv;
    }
    memcpy(sig, seen, sizeof k->m.held);
    return 0;
}

static unsigned capabilities(const mq_component *component, const mq_value *p, char *why,
                             size_t whylen)
{
    unsigned caps = measurement_capabilities(component, p, why, whylen);
    for (int i = P_ACCELERATION_STD; !caps && i <= P_INITIAL_STD; i++)
        if (measurement_any(p[i].v, p[i].n)) {
            snprintf(why, whylen, "%s is not zero", params[i].name);
            caps = MQ_CAP_OWN_NOISE;
        }
    return caps;
}

static const mq_sensor_ops ops = {
    .size = sizeof ops,
    .nsignals = NSIGNALS,
    .signals = signals,
    .create = create,
    .destroy = free,
    .measure = measure,
    .capabilities = capabilities,
};

static const mq_component kalman_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SENSOR, "kalman", "1.0",
    "a linear Kalman filter of position and velocity per axis, driven by an accelerometer and "
    "updated by the measured position (and velocity): the controller sees its estimate",
    { params, P_COUNT, NULL, 0 },
    { .sensor = &ops }, NULL,
};

MQ_PLUGIN(kalman)
{
    return &kalman_component;
}
