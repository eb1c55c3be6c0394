/*
 * sine_gust.c - the gust force of the seed's Eq. 27, in the ground frame:
 *   F_i = (amplitude + amplitude_scale xi_a(i)) sin((frequency + frequency_scale xi_w(i)) t)
 * with six germs xi (standard normal in the seed; plain numbers here, zero by
 * default). Variant "corrected" (default): xi_a = (1, 2, 3), xi_w = (4, 5, 6).
 * Variant "seed", as printed: xi_a = (1, 2, 3), xi_w = (3, 4, 6), so xi_3
 * drives both the z amplitude and the x frequency and xi_5 is unused.
 *
 * acts_on = "torque" applies the same law to the body-frame torque T^d
 * instead (the disturbance torque the seed leaves to future work), the
 * amplitudes then in N m; a scenario that lists two sine gusts, one on each,
 * has both.
 */
#include <math.h>
#include <stdlib.h>

#include "mavuq/plugin.h"

enum { P_AMP, P_AMP_SCALE, P_FREQ, P_FREQ_SCALE, P_XI, P_VARIANT, P_ACTS_ON, P_COUNT };

static const mq_param params[P_COUNT] = {
    { "amplitude", MQ_NUMBER, 1, 0.2, NULL, 0, -1e4, 1e4, 0, "N", NULL,
      "amplitude at xi = 0 (N m when acts_on = 'torque')" },
    { "amplitude_scale", MQ_NUMBER, 1, 0.1, NULL, 0, -1e4, 1e4, 0, "N", NULL,
      "change of the amplitude per unit of its germ (N m when acts_on = 'torque')" },
    { "frequency", MQ_NUMBER, 1, MQ_PI, NULL, 0, 0, 1e4, 0, "rad/s", NULL,
      "angular frequency at xi = 0" },
    { "frequency_scale", MQ_NUMBER, 1, 0.3, NULL, 0, -1e4, 1e4, 0, "rad/s", NULL,
      "change of the angular frequency per unit of its germ" },
    { "xi", MQ_VECTOR, 6, 0, NULL, 0, -1e3, 1e3, 0, "", NULL,
      "the six germs xi_1..xi_6 of Eq. 27" },
    { "variant", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "corrected|seed",
      "which germ drives which term: 'corrected' (xi_4,5,6 for the frequencies) or 'seed' "
      "(Eq. 27 as printed)" },
    { "acts_on", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "force|torque",
      "what the law drives: the force (ground frame) or the torque T^d (body frame)" },
};

typedef struct {
    double amp[3], freq[3];
    int on_torque;
} sine_gust;

static void *create(const mq_component *component, const mq_value *p,
                    const mq_env *env, char *err, size_t errlen)
{
    (void)component;
    static const int freq_germ[2][3] = { { 3, 4, 5 }, { 2, 3, 5 } }; /* 0-based */
    sine_gust *s = malloc(sizeof *s);
    if (!s) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    const double *xi = p[P_XI].v;
    int variant = (int)p[P_VARIANT].v[0];
    s->on_torque = p[P_ACTS_ON].v[0] == 1;
    for (int i = 0; i < 3; i++) {
        s->amp[i] = p[P_AMP].v[0] + p[P_AMP_SCALE].v[0] * xi[i];
        s->freq[i] = p[P_FREQ].v[0] + p[P_FREQ_SCALE].v[0] * xi[freq_germ[variant][i]];
    }
    return s;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)x, (void)err, (void)errlen;
    const sine_gust *s = self;
    double *target = s->on_torque ? out->torque : out->force;
    for (int i = 0; i < 3; i++)
        target[i] = s->amp[i] * sin(s->freq[i] * t);
    return 0;
}

static const mq_disturbance_ops ops = {
    .size = sizeof ops, .create = create, .destroy = free, .eval = eval,
};

static const mq_component sine_gust_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "sine_gust", "1.0",
    "the seed's random sinusoidal gust force (Eq. 27), driven by six germs xi; or the same "
    "law on the torque",
    { params, P_COUNT, NULL, 0 },
    { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(sine_gust)
{
    return &sine_gust_component;
}
