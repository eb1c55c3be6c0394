/*
 * measurement.c - the measurement model of the built-in sensors
 * (measurement.h): sample n of axis a of group g adds bias[g][a] and
 * std[g][a] times the standard normal of key 3 g + a and index n; a group
 * whose noise, or bias, is zero adds nothing, so that a model of zeros
 * gives back the state bit for bit.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "measurement.h"

int measurement_init(measurement *m, const mq_value *p, const mq_env *env, char *err,
                     size_t errlen)
{
    const mq_host *host = env->host;
    memset(m, 0, sizeof *m);
    if (env->nx < MEASURED_STATES)
        return host->error(err, errlen, "expected a plant whose first %d states are a "
                           "multirotor's (position, velocity, attitude, body rates), got one "
                           "of %d states", MEASURED_STATES, env->nx);
    double rate = p[M_RATE].v[0];
    long long period = 1;
    if (rate > 0) {
        double per = 1.0 / (rate * env->dt);
        if (per < 1 - 1e-9)
            return host->error(err, errlen, "rate: expected at most 1/dt = %g Hz, got %g Hz",
                               1 / env->dt, rate);
        period = llround(per);
        if (fabs(per - (double)period) > 1e-9 * per)
            return host->error(err, errlen, "rate: expected a rate whose period is a whole "
                               "number of steps of dt = %g s, got %g Hz (%g steps)", env->dt,
                               rate, per);
    }
    m->host = host;
    m->seed = (uint64_t)p[M_SEED].v[0];
    m->stream = env->stream;
    for (int g = 0; g < GROUPS; g++)
        for (int a = 0; a < 3; a++) {
            m->period[g] = period;
            m->std[g][a] = p[M_STD + g].v[a];
            m->bias[g][a] = p[M_BIAS + g].v[a];
        }
    return 0;
}

void measurement_normals(const measurement *m, uint64_t key, uint64_t index, double z[2])
{
    double u[2];
    m->host->random_units(m->seed, m->stream, key, index, u);
    double radius = sqrt(-2 * log(u[0]));
    double angle = 2 * MQ_PI * u[1];
    z[0] = radius * cos(angle);
    z[1] = radius * sin(angle);
}

int measurement_step(measurement *m, const double *x)
{
    long long k = m->step++;
    for (int g = 0; g < GROUPS; g++) {
        if (k % m->period[g] != 0)
            continue;
        uint64_t sample = (uint64_t)(k / m->period[g]);
        for (int a = 0; a < 3; a++) {
            int i = 3 * g + a;
            double v = x[i];
            if (m->std[g][a] != 0) {
                double z[2];
                measurement_normals(m, (uint64_t)i, sample, z);
                v += m->std[g][a] * z[0];
            }
            if (m->bias[g][a] != 0)
                v += m->bias[g][a];
            m->held[i] = v;
        }
    }
    return k % m->period[GROUP_POSITION] == 0;
}

int measurement_any(const double *std, int n)
{
    for (int i = 0; i < n; i++)
        if (std[i] != 0)
            return 1;
    return 0;
}

unsigned measurement_capabilities(const mq_component *component, const mq_value *p, char *why,
                                  size_t whylen)
{
    for (int g = 0; g < GROUPS; g++)
        if (measurement_any(p[M_STD + g].v, 3)) {
            snprintf(why, whylen, "%s is not zero", component->schema.params[M_STD + g].name);
            return MQ_CAP_OWN_NOISE;
        }
    return 0;
}
