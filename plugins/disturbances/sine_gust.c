/*
 * sine_gust.c - the sinusoidal gust of the seed's Eq. 27, a force in the
 * ground frame:
 *   F_i = amplitude_i sin(frequency_i t),   i = x, y, z,
 * with the seed's nominal values 0.2 N and pi rad/s on every axis. The
 * seed makes each amplitude and frequency random: with inputs
 *   amplitude = { uq.normal(0.2, 0.1), uq.normal(0.2, 0.1), uq.normal(0.2, 0.1) },
 *   frequency = { uq.normal(math.pi, 0.3), uq.normal(math.pi, 0.3), uq.normal(math.pi, 0.3) }
 * it is Eq. 27 with six independent germs (the corrected form). As printed,
 * Eq. 27 lets xi_3 drive both the z amplitude and the x frequency (and
 * leaves xi_5 out): bind 0.2 + 0.1 * xi3 and math.pi + 0.3 * xi3 of one
 * input xi3 = uq.normal(0, 1). scenarios/seed.lua builds both forms; the
 * model itself only sees numbers.
 *
 * acts_on = "torque" applies the same law to the body-frame torque T^d
 * instead (the disturbance torque the seed leaves to future work), the
 * amplitudes then in N m; a scenario that lists two sine gusts, one on
 * each, has both.
 */
#include <math.h>
#include <stdlib.h>

#include "mavuq/plugin.h"

enum { P_AMP, P_FREQ, P_ACTS_ON, P_COUNT };

static const double amplitude_default[3] = { 0.2, 0.2, 0.2 };
static const double frequency_default[3] = { MQ_PI, MQ_PI, MQ_PI };

static const mq_param params[P_COUNT] = {
    { "amplitude", MQ_VECTOR, 3, 0, amplitude_default, 0, -1e4, 1e4, 0, "N", NULL,
      "amplitude of the gust on x, y, z (N m when acts_on = 'torque')" },
    { "frequency", MQ_VECTOR, 3, 0, frequency_default, 0, 0, 1e4, 0, "rad/s", NULL,
      "angular frequency of the gust on x, y, z" },
    { "acts_on", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "force|torque",
      "what the law drives: the force (ground frame) or the torque T^d (body frame)" },
};

/* RK4 asks for every stage time twice in a row or across steps (the two
 * middle stages share theirs, a step's last is the next one's first, an
 * output time is a step's first), so the law at the last time asked is kept. */
typedef struct {
    double amp[3], freq[3];
    int on_torque;
    double t, value[3];       /* the last time asked (NaN: none) and the law there */
} sine_gust;

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    sine_gust *s = malloc(sizeof *s);
    if (!s) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    s->on_torque = p[P_ACTS_ON].v[0] == 1;
    s->t = NAN;
    for (int i = 0; i < 3; i++) {
        s->amp[i] = p[P_AMP].v[i];
        s->freq[i] = p[P_FREQ].v[i];
    }
    return s;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)x, (void)err, (void)errlen;
    sine_gust *s = self;
    if (t != s->t) {
        for (int i = 0; i < 3; i++)
            s->value[i] = s->amp[i] * sin(s->freq[i] * t);
        s->t = t;
    }
    double *target = s->on_torque ? out->torque : out->force;
    for (int i = 0; i < 3; i++)
        target[i] = s->value[i];
    return 0;
}

static const mq_disturbance_ops ops = {
    .size = sizeof ops, .create = create, .destroy = free, .eval = eval,
};

static const mq_component sine_gust_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "sine_gust", "2.0",
    "the seed's sinusoidal gust force (Eq. 27), amplitude_i sin(frequency_i t) per axis; or the "
    "same law on the torque",
    { params, P_COUNT, NULL, 0 },
    { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(sine_gust)
{
    return &sine_gust_component;
}
