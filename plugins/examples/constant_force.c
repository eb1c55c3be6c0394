/*
 * constant_force.c - an example mavuq plugin: a disturbance that pushes
 * the vehicle with a constant force (ground frame, Z up) and twists it
 * with a constant torque (body frame).
 *
 * It needs <mavuq/plugin.h> alone and links nothing of mavuq. Build it
 * against an installed mavuq (see README):
 *   cc -shared -fPIC $(pkg-config --cflags mavuq-plugin) \
 *       constant_force.c -o constant_force.so
 * and use it from Lua:
 *   uq.load_plugin("./constant_force.so")
 *   d = uq.disturbance.constant_force { force = { 0.3, -0.2, 0.1 } }
 */
#include <stdlib.h>
#include <string.h>

#include <mavuq/plugin.h>

enum { P_FORCE, P_TORQUE, P_COUNT };

/* The parameter schema: mavuq checks every value against it, so
 * create() receives plain, valid numbers. */
static const mq_param params[P_COUNT] = {
    { .name = "force", .type = MQ_VECTOR, .size = 3, .def = 0,
      .min = -1e3, .max = 1e3, .unit = "N",
      .doc = "constant force, ground frame (Z up)" },
    { .name = "torque", .type = MQ_VECTOR, .size = 3, .def = 0,
      .min = -1e3, .max = 1e3, .unit = "N m",
      .doc = "constant torque, body frame" },
};

/* One instance per run: here, the wrench it applies. The host's
 * services (env->host) format the error message. */
static void *create(const mq_component *component, const mq_value *p,
                    const mq_env *env, char *err, size_t errlen)
{
    (void)component;
    mq_wrench *w = calloc(1, sizeof *w);
    if (!w) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    memcpy(w->force, p[P_FORCE].v, sizeof w->force);
    memcpy(w->torque, p[P_TORQUE].v, sizeof w->torque);
    return w;
}

/* Called at every RK4 stage: the same wrench at any time and state. */
static int eval(void *self, double t, const double *x, mq_wrench *out,
                char *err, size_t errlen)
{
    (void)t, (void)x, (void)err, (void)errlen;
    *out = *(const mq_wrench *)self;
    return 0;
}

/* The ops table starts with its size: the host reads no further. */
static const mq_disturbance_ops ops = {
    .size = sizeof ops, .create = create, .destroy = free, .eval = eval,
};

static const mq_component constant_force = {
    .abi_major = MQ_ABI_MAJOR,
    .abi_minor = MQ_ABI_MINOR,
    .kind = MQ_KIND_DISTURBANCE,
    .name = "constant_force",
    .version = "1.0",
    .doc = "a constant force (ground frame) and torque (body frame)",
    .schema = { params, P_COUNT, NULL, 0 },
    .ops.disturbance = &ops,
};

/* The entry symbol, mavuq_plugin(): it returns the descriptor. */
MQ_PLUGIN(constant_force)
{
    return &constant_force;
}
