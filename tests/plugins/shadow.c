/* shadow.c - a test plugin that takes a name of the API: a disturbance
 * called "define" would replace uq.disturbance.define, so the loader
 * refuses it. */
#include "mavuq/plugin.h"

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component, (void)p, (void)env, (void)err, (void)errlen;
    return (void *)1;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)self, (void)t, (void)x, (void)out, (void)err, (void)errlen;
    return 0;
}

static const mq_disturbance_ops ops = { .size = sizeof ops, .create = create, .eval = eval };

static const mq_component shadow = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "define", "1.0",
    "a disturbance that would shadow uq.disturbance.define", { NULL, 0, NULL, 0 },
    { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(shadow)
{
    return &shadow;
}
