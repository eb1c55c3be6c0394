/* short_ops.c - a test disturbance whose ops table is that of a header
 * from before the optional op `capabilities` (its size ends at eval) and
 * which gives no destroy: it loads, and the host supplies the defaults (a
 * function of its parameters; nothing to destroy). Its instance is a
 * static constant: there is nothing to free. */
#include "mavuq/plugin.h"

static const mq_param params[] = {
    { "force", MQ_VECTOR, 3, 0, NULL, 0, -1e3, 1e3, 0, "N", NULL, "constant force" },
};

static const double instance_tag = 1;

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component, (void)p, (void)env, (void)err, (void)errlen;
    return (void *)&instance_tag;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)self, (void)t, (void)x, (void)err, (void)errlen;
    out->force[2] = 0.25;
    return 0;
}

/* The size a table of that header had: the required part, up to eval. */
static const mq_disturbance_ops ops = {
    .size = offsetof(mq_disturbance_ops, eval) + sizeof(void *), .create = create, .eval = eval,
};

static const mq_component short_ops = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "short_ops", "0.1",
    "test: an ops table without its optional tail", { params, 1, NULL, 0 },
    { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(short_ops)
{
    return &short_ops;
}
