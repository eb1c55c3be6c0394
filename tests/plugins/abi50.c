/* abi50.c - a test plugin built against the frozen header of ABI 5.0
 * (tests/abi/5.0/mavuq/plugin.h), as an out-of-tree plugin of that release
 * was: a constant force along z. It must keep loading and running in every
 * later minor of ABI 5. */
#include <stdlib.h>
#include <string.h>

#include "mavuq/plugin.h"

#if MQ_ABI_MAJOR != 5 || MQ_ABI_MINOR != 0
#error "abi50.c must be built against the header of ABI 5.0"
#endif

static const mq_param params[] = {
    { "force", MQ_NUMBER, 1, 0.5, NULL, 0, -1e3, 1e3, 0, "N", NULL, "force along z" },
};

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    double *f = malloc(sizeof *f);
    if (!f) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    *f = p[0].v[0];
    return f;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)t, (void)x, (void)err, (void)errlen;
    out->force[2] = *(const double *)self;
    return 0;
}

static const mq_disturbance_ops ops = {
    .size = sizeof ops, .create = create, .destroy = free, .eval = eval,
};

static const mq_component abi50 = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "abi50", "0.1",
    "test: a plugin of ABI 5.0", { params, 1, NULL, 0 }, { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(abi50)
{
    return &abi50;
}
