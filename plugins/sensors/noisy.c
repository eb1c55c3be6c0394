/*
 * noisy.c - a measurement model as a sensor: the controller sees the
 * position, velocity, attitude and body rates measured with a constant
 * bias and white Gaussian noise per group and axis, sampled at `rate` and
 * held between samples (measurement.h); the other states (rotor speeds)
 * pass through. Records what the controller sees of the 12 measured
 * states.
 */
#include <stdlib.h>
#include <string.h>

#include "measurement.h"

static const mq_param params[M_COUNT] = { MEASUREMENT_PARAMS };

static const mq_channel signals[MEASURED_STATES] = { MEASUREMENT_SIGNALS };

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    measurement *m = malloc(sizeof *m);
    if (!m) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    if (measurement_init(m, p, env, err, errlen) != 0) {
        free(m);
        return NULL;
    }
    return m;
}

static int measure(void *self, double t, const double *x, const double *u_prev, double *seen,
                   double *sig, char *err, size_t errlen)
{
    (void)t, (void)u_prev, (void)err, (void)errlen;
    measurement *m = self;
    measurement_step(m, x);
    memcpy(seen, m->held, sizeof m->held);
    memcpy(sig, m->held, sizeof m->held);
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

static const mq_component noisy = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SENSOR, "noisy", "1.0",
    "measured position, velocity, attitude and body rates: a bias and white Gaussian noise "
    "per axis, sampled at a rate and held",
    { params, M_COUNT, NULL, 0 },
    { .sensor = &ops }, NULL,
};

MQ_PLUGIN(noisy)
{
    return &noisy;
}
