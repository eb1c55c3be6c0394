/* push.c - a test plugin: the force F(t) = force + cubic t^3 (ground frame)
 * and a constant torque. A cubic in time shows whether the disturbance is
 * evaluated at every RK4 stage: only then is the velocity exact. */
#include <stdlib.h>
#include <string.h>

#include "mavuq/plugin.h"

static const mq_param params[] = {
    { "force", MQ_VECTOR, 3, 0, NULL, 0, -1e3, 1e3, 0, "N", NULL, "constant force" },
    { "cubic", MQ_VECTOR, 3, 0, NULL, 0, -1e3, 1e3, 0, "N/s^3", NULL, "coefficient of t^3" },
    { "torque", MQ_VECTOR, 3, 0, NULL, 0, -1e3, 1e3, 0, "N m", NULL, "constant torque" },
};

typedef struct {
    double f[3], c[3], tq[3];
} push;

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component, (void)env, (void)err, (void)errlen;
    push *d = malloc(sizeof *d);
    if (d) {
        memcpy(d->f, p[0].v, sizeof d->f);
        memcpy(d->c, p[1].v, sizeof d->c);
        memcpy(d->tq, p[2].v, sizeof d->tq);
    }
    return d;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)x, (void)err, (void)errlen;
    const push *d = self;
    for (int i = 0; i < 3; i++) {
        out->force[i] = d->f[i] + d->c[i] * t * t * t;
        out->torque[i] = d->tq[i];
    }
    return 0;
}

static const mq_disturbance_ops ops = {
    .size = sizeof ops, .create = create, .destroy = free, .eval = eval,
};

static const mq_component push_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "push", "0.1",
    "test: a force constant plus cubic in time, and a constant torque",
    { params, 3, NULL, 0 },
    { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(push)
{
    return &push_component;
}
