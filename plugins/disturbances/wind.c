/*
 * wind.c - a steady wind: the air moves at a constant `velocity` (ground
 * frame) from time `start` on and is still before, a step at `start`. It
 * produces no force or torque of its own: it acts through the plant's
 * aerodynamic terms, which take the airspeed v - wind (the quadrotor's
 * rotor_drag and body_drag), so a plant without them ignores it.
 */
#include <stdlib.h>

#include "mavuq/plugin.h"

enum { P_VELOCITY, P_START, P_COUNT };

static const mq_param params[P_COUNT] = {
    { "velocity", MQ_VECTOR, 3, 0, NULL, 0, -100, 100, 0, "m/s", NULL,
      "velocity of the air, ground frame (Z up)" },
    { "start", MQ_NUMBER, 1, 0, NULL, 0, 0, 1e6, 0, "s", NULL,
      "time the wind begins to blow (still air before)" },
};

typedef struct {
    double velocity[3];
    double start;
} wind;

/* Refuses a start after the end of the run, where the wind would never blow. */
static void *create(const mq_component *component, const mq_value *p,
                    const mq_env *env, char *err, size_t errlen)
{
    (void)component;
    double start = p[P_START].v[0];
    if (start > env->duration) {
        env->host->error(err, errlen, "start: expected a time within the run's %g s, got %g s",
                 env->duration, start);
        return NULL;
    }
    wind *w = malloc(sizeof *w);
    if (!w) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    for (int i = 0; i < 3; i++)
        w->velocity[i] = p[P_VELOCITY].v[i];
    w->start = start;
    return w;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)x, (void)err, (void)errlen;
    const wind *w = self;
    if (t >= w->start)
        for (int i = 0; i < 3; i++)
            out->wind[i] = w->velocity[i];
    return 0;
}

static const mq_disturbance_ops ops = {
    .size = sizeof ops, .create = create, .destroy = free, .eval = eval,
};

static const mq_component wind_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "wind", "1.0",
    "a steady wind from time start on; acts through the plant's aerodynamic terms "
    "(rotor_drag, body_drag)",
    { params, P_COUNT, NULL, 0 },
    { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(wind)
{
    return &wind_component;
}
