/* newer_minor.c - a test plugin that claims a minor ABI version above the
 * host's: it could use tables the host does not have, so it is refused.
 * Built with CLAIMED_MINOR=-1, it claims a minor no header has, refused
 * as such. */
#include <stdlib.h>

#include "mavuq/plugin.h"

#ifndef CLAIMED_MINOR
#define CLAIMED_MINOR (MQ_ABI_MINOR + 1)
#endif

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component, (void)p, (void)env, (void)err, (void)errlen;
    return malloc(1);
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)self, (void)t, (void)x, (void)out, (void)err, (void)errlen;
    return 0;
}

static const mq_disturbance_ops ops = { .size = sizeof ops, .create = create, .eval = eval };

static const mq_component newer = {
    MQ_ABI_MAJOR, CLAIMED_MINOR, MQ_KIND_DISTURBANCE, "newer", "0.1",
    "test: a minor ABI version the host does not have", { NULL, 0, NULL, 0 }, { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(newer)
{
    return &newer;
}
