/*
 * measurement.h - the measurement model the built-in sensors share (private
 * to plugins/sensors/): per group of a multirotor's state (position,
 * velocity, attitude, body rates) a constant bias and white Gaussian
 * noise of a standard deviation per axis, sampled at a rate and held
 * between samples. Its parameters come first in each sensor's schema
 * (MEASUREMENT_PARAMS). The normals are a pure function of (seed, run
 * stream, key, sample), drawn through the host's counter-based
 * random_units: the same on any thread, in any order of runs.
 */
#ifndef MEASUREMENT_H
#define MEASUREMENT_H

#include <stddef.h>
#include <stdint.h>

#include "mavuq/plugin.h"

enum { GROUP_POSITION, GROUP_VELOCITY, GROUP_ATTITUDE, GROUP_RATES, GROUPS };
/* The states a measurement covers: the 12 first of a multirotor. */
enum { MEASURED_STATES = 3 * GROUPS };

/* The indices of the shared parameters in a sensor's schema. */
enum { M_SEED, M_RATE, M_STD, M_BIAS = M_STD + GROUPS, M_COUNT = M_BIAS + GROUPS };

#define MEASUREMENT_STD(group, unit, what)                                                  \
    { group "_std", MQ_VECTOR, 3, 0, NULL, 0, 0, 1e3, 0, unit, NULL,                        \
      "standard deviation of the white noise on the measured " what ", per axis" }
#define MEASUREMENT_BIAS(group, unit, what)                                                 \
    { group "_bias", MQ_VECTOR, 3, 0, NULL, 0, -1e3, 1e3, 0, unit, NULL,                    \
      "constant bias of the measured " what ", per axis" }
/* The shared parameters, M_COUNT of them, in the order of the enum. */
#define MEASUREMENT_PARAMS                                                                  \
    { "seed", MQ_INTEGER, 1, 1, NULL, 0, 0, 1e15, 0, "", NULL,                              \
      "seed of the noise, mixed with the run's own stream" },                               \
    { "rate", MQ_NUMBER, 1, 0, NULL, 0, 0, 1e6, 0, "Hz", NULL,                              \
      "sampling rate of the measurements, held between samples; its period a whole "        \
      "number of steps (0: every integration step)" },                                      \
    MEASUREMENT_STD("position", "m", "position r"),                                         \
    MEASUREMENT_STD("velocity", "m/s", "velocity v"),                                       \
    MEASUREMENT_STD("attitude", "rad", "Euler angles"),                                     \
    MEASUREMENT_STD("rate", "rad/s", "body rates"),                                         \
    MEASUREMENT_BIAS("position", "m", "position"),                                          \
    MEASUREMENT_BIAS("velocity", "m/s", "velocity"),                                        \
    MEASUREMENT_BIAS("attitude", "rad", "Euler angles"),                                    \
    MEASUREMENT_BIAS("rate", "rad/s", "body rates")

/* The signals of the 12 measured states as the controller sees them. */
#define MEASUREMENT_SIGNALS                                                                 \
    { "seen_rx", "m", MQ_ROLE_NONE, 0 },          { "seen_ry", "m", MQ_ROLE_NONE, 1 },      \
    { "seen_rz", "m", MQ_ROLE_NONE, 2 },          { "seen_vx", "m/s", MQ_ROLE_NONE, 0 },    \
    { "seen_vy", "m/s", MQ_ROLE_NONE, 1 },        { "seen_vz", "m/s", MQ_ROLE_NONE, 2 },    \
    { "seen_phi", "rad", MQ_ROLE_NONE, 0 },       { "seen_theta", "rad", MQ_ROLE_NONE, 1 }, \
    { "seen_psi", "rad", MQ_ROLE_NONE, 2 },       { "seen_Omega_x", "rad/s", MQ_ROLE_NONE, 0 }, \
    { "seen_Omega_y", "rad/s", MQ_ROLE_NONE, 1 }, { "seen_Omega_z", "rad/s", MQ_ROLE_NONE, 2 }

typedef struct {
    const mq_host *host;
    uint64_t seed, stream;
    double std[GROUPS][3], bias[GROUPS][3];
    long long period[GROUPS];       /* steps between samples, per group (from rate) */
    long long step;                 /* steps measured so far */
    double held[MEASURED_STATES];   /* the last sample */
} measurement;

/* The model of the shared parameters p for env; 0, or -1 with err naming
 * the parameter at fault (rate) or saying that the plant has no
 * multirotor's states. */
int measurement_init(measurement *m, const mq_value *p, const mq_env *env, char *err,
                     size_t errlen);
/* Called at every integration step in order with the true state x: each
 * group sampled into m->held at steps 0, period, 2 period, ... of its
 * period (held otherwise). 1 when the position was sampled, else 0. */
int measurement_step(measurement *m, const double *x);
/* Two independent standard normals of key and index of m's stream. */
void measurement_normals(const measurement *m, uint64_t key, uint64_t index, double z[2]);
/* The capabilities op of a sensor whose schema starts with the shared
 * parameters: MQ_CAP_OWN_NOISE when some standard deviation among them is
 * not zero, with the first such parameter named in why. */
unsigned measurement_capabilities(const mq_component *component, const mq_value *p, char *why,
                                  size_t whylen);
/* The standard deviations in std (n numbers) not all zero. */
int measurement_any(const double *std, int n);

#endif
