/*
 * complementary.c - an attitude estimator as a sensor: the measurement
 * model of measurement.h, and a complementary filter of the Euler angles
 * whose estimate the controller sees (with the measured position, velocity
 * and body rates; the rotor speeds pass through).
 *
 * The gyro (the measured body rates) is read at every step; the other
 * groups at `rate`. Between steps the estimate integrates the Euler 1-2-3
 * kinematics of the mean of the last two gyro readings, trusted at high
 * frequency; at each attitude measurement it moves towards the measured
 * angles by the fraction 1 - exp(-T / time_constant), T the measurement's
 * period, trusted at low frequency: a first-order low-pass of the
 * measurement and its complementary high-pass of the gyro's integral.
 * Angle differences are wrapped into (-pi, pi]. The estimate starts at the
 * first measured attitude.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "measurement.h"

enum { P_TIME_CONSTANT = M_COUNT, P_COUNT };

static const mq_param params[P_COUNT] = {
    MEASUREMENT_PARAMS,
    { "time_constant", MQ_NUMBER, 1, 0.5, NULL, 0, 0, 1e3, MQ_MIN_OPEN, "s", NULL,
      "the filter's crossover: the measured attitude is followed below 1/time_constant rad/s, "
      "the integrated gyro above" },
};

static const mq_channel signals[MEASURED_STATES] = { MEASUREMENT_SIGNALS };

typedef struct {
    measurement m;
    double dt;
    double gain;      /* the fraction of the measurement taken at each sample */
    double gyro[3];   /* the last gyro reading */
    double att[3];    /* the estimate */
    long long steps;  /* steps filtered so far */
} complementary;

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    complementary *c = calloc(1, sizeof *c);
    if (!c) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    if (measurement_init(&c->m, p, env, err, errlen) != 0) {
        free(c);
        return NULL;
    }
    c->m.period[GROUP_RATES] = 1;
    c->dt = env->dt;
    double period = (double)c->m.period[GROUP_ATTITUDE] * env->dt;
    c->gain = -expm1(-period / p[P_TIME_CONSTANT].v[0]);
    return c;
}

/* The Euler 1-2-3 angle rates at attitude att of the body rates w. */
static void euler_rates(const double att[3], const double w[3], double rates[3])
{
    double sth = sin(att[1]), cth = cos(att[1]), sps = sin(att[2]), cps = cos(att[2]);
    double a = (cps * w[0] - sps * w[1]) / cth;
    rates[0] = a;
    rates[1] = sps * w[0] + cps * w[1];
    rates[2] = w[2] - sth * a;
}

/* a - b wrapped into (-pi, pi]. */
static double angle_difference(double a, double b)
{
    double d = remainder(a - b, 2 * MQ_PI);
    return d == -MQ_PI ? MQ_PI : d;
}

static int measure(void *self, double t, const double *x, const double *u_prev, double *seen,
                   double *sig, char *err, size_t errlen)
{
    (void)t, (void)u_prev, (void)err, (void)errlen;
    complementary *c = self;
    long long step = c->steps++;
    measurement_step(&c->m, x);
    const double *gyro = c->m.held + MQ_X_OMEGA, *measured = c->m.held + MQ_X_ALPHA;
    if (step == 0) {
        memcpy(c->att, measured, sizeof c->att);
    } else {
        double w[3], rates[3];
        for (int a = 0; a < 3; a++)
            w[a] = 0.5 * (c->gyro[a] + gyro[a]);
        euler_rates(c->att, w, rates);
        for (int a = 0; a < 3; a++)
            c->att[a] += c->dt * rates[a];
        if (step % c->m.period[GROUP_ATTITUDE] == 0)
            for (int a = 0; a < 3; a++)
                c->att[a] += c->gain * angle_difference(measured[a], c->att[a]);
    }
    memcpy(c->gyro, gyro, sizeof c->gyro);
    memcpy(seen, c->m.held, sizeof c->m.held);
    memcpy(seen + MQ_X_ALPHA, c->att, sizeof c->att);
    memcpy(sig, seen, sizeof c->m.held);
    return 0;
}

static const mq_sensor_ops ops = {
    .size = sizeof ops,
    .nsignals = MEASURED_STATES,
    .signals = signals,
    .create = create,
    .destroy = free,
    .measure = measure,
    .capabilities = measurement_capabilities,
};

static const mq_component complementary_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SENSOR, "complementary", "1.0",
    "a complementary filter of the attitude: the integrated gyro at high frequency, the "
    "measured angles at low; the controller sees its estimate",
    { params, P_COUNT, NULL, 0 },
    { .sensor = &ops }, NULL,
};

MQ_PLUGIN(complementary)
{
    return &complementary_component;
}
