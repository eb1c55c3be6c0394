/*
 * one_cosine.c - the discrete gust of MIL-F-8785C ("Flying qualities of
 * piloted airplanes", 1980), section 3.7.5 "discrete gust model": a wind of
 * 1-cosine shape blowing along a fixed `direction` (ground frame), with the
 * time s = t - start since the gust began and d its `duration`:
 *   bump: w = (V_m / 2) (1 - cos(2 pi s / d)) for 0 <= s <= d, 0 outside:
 *         the full 1-cosine, peak V_m at s = d / 2;
 *   ramp: w = (V_m / 2) (1 - cos(pi s / d)) for 0 <= s <= d, V_m after,
 *         0 before: the specification's form, which builds up and holds.
 * The specification writes the gust in the distance x flown through it, with
 * the build-up over the gust length d_m; at flight speed V, x = V s, so the
 * bump (build-up and its mirror image) lasts d = 2 d_m / V and the ramp
 * builds up over d = d_m / V. A gust may run past the end of the run.
 *
 * Like `wind`, it produces no force or torque of its own: it acts through
 * the plant's aerodynamic terms, which take the airspeed v - wind (the
 * quadrotor's rotor_drag and body_drag), so a plant without them ignores it.
 */
#include <math.h>
#include <stdlib.h>

#include "mavuq/plugin.h"

enum { P_AMPLITUDE, P_DIRECTION, P_START, P_DURATION, P_SHAPE, P_COUNT };
enum { SHAPE_BUMP, SHAPE_RAMP };

static const double x_axis[3] = { 1, 0, 0 };

static const mq_param params[P_COUNT] = {
    { "amplitude", MQ_NUMBER, 1, 3, NULL, 0, 0, 100, 0, "m/s", NULL,
      "peak wind speed V_m of the gust" },
    { "direction", MQ_VECTOR, 3, 0, x_axis, 0, -1e6, 1e6, 0, "", NULL,
      "direction of the gust's wind, ground frame (Z up); normalised, not zero" },
    { "start", MQ_NUMBER, 1, 1, NULL, 0, 0, 1e6, 0, "s", NULL,
      "time the gust begins (before the end of the run)" },
    { "duration", MQ_NUMBER, 1, 2, NULL, 0, 0, 1e6, MQ_MIN_OPEN, "s", NULL,
      "bump: time the gust lasts, 2 d_m / V; ramp: time it builds up, d_m / V (gust length d_m "
      "at flight speed V)" },
    { "shape", MQ_CHOICE, 1, SHAPE_BUMP, NULL, 0, 0, 1, 0, "", "bump|ramp",
      "'bump': up to V_m and back to 0; 'ramp': up to V_m and held (MIL-F-8785C's form)" },
};

typedef struct {
    double amplitude;     /* V_m, m/s */
    double direction[3];  /* unit vector */
    double start, duration;
    int shape;
} one_cosine;

/* Refuses a zero direction and a start at or after the end of the run. */
static void *create(const mq_component *component, const mq_value *p,
                    const mq_env *env, char *err, size_t errlen)
{
    (void)component;
    const double *d = p[P_DIRECTION].v;
    double norm = hypot(hypot(d[0], d[1]), d[2]); /* hypot: no underflow for tiny vectors */
    if (norm == 0) {
        env->host->error(err, errlen, "direction: expected a non-zero vector, got {%g, %g, %g}", d[0],
                 d[1], d[2]);
        return NULL;
    }
    double start = p[P_START].v[0];
    if (start >= env->duration) {
        env->host->error(err, errlen, "start: expected a time before the end of the run at %g s, got %g s",
                 env->duration, start);
        return NULL;
    }
    one_cosine *g = malloc(sizeof *g);
    if (!g) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    g->amplitude = p[P_AMPLITUDE].v[0];
    for (int i = 0; i < 3; i++)
        g->direction[i] = d[i] / norm;
    g->start = start;
    g->duration = p[P_DURATION].v[0];
    g->shape = (int)p[P_SHAPE].v[0];
    return g;
}

/* The gust's speed along its direction at time t. */
static double speed(const one_cosine *g, double t)
{
    double s = t - g->start;
    if (s < 0)
        return 0;
    if (s > g->duration)
        return g->shape == SHAPE_RAMP ? g->amplitude : 0;
    double half_periods = g->shape == SHAPE_RAMP ? 1 : 2;  /* of the cosine in the duration */
    return 0.5 * g->amplitude * (1 - cos(half_periods * MQ_PI * s / g->duration));
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)x, (void)err, (void)errlen;
    const one_cosine *g = self;
    double w = speed(g, t);
    for (int i = 0; i < 3; i++)
        out->wind[i] = w * g->direction[i];
    return 0;
}

static const mq_disturbance_ops ops = {
    .size = sizeof ops, .create = create, .destroy = free, .eval = eval,
};

static const mq_component one_cosine_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "one_cosine", "1.0",
    "the discrete 1-cosine wind gust of MIL-F-8785C 3.7.5 (bump or ramp) along a direction; "
    "acts through the plant's aerodynamic terms (rotor_drag, body_drag)",
    { params, P_COUNT, NULL, 0 },
    { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(one_cosine)
{
    return &one_cosine_component;
}
