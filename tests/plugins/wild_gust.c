/* wild_gust.c - a test disturbance that misbehaves from time `at` on, as
 * its `mode` says: a NaN or an infinite force, a huge one (the state then
 * overflows), a failure without a message or with one that is not
 * terminated; or that fails to be made, likewise. */
#include <math.h>
#include <string.h>

#include "mavuq/plugin.h"

enum { NAN_FORCE, INF_TORQUE, HUGE_FORCE, SILENT, GARBAGE, CREATE_SILENT, CREATE_GARBAGE };

static const mq_param params[] = {
    { "mode", MQ_CHOICE, 1, 0, NULL, 0, 0, 6, 0, "",
      "nan|inf|huge|silent|garbage|create_silent|create_garbage", "how it misbehaves" },
    { "at", MQ_NUMBER, 1, 0.1, NULL, 0, 0, 1e3, 0, "s", NULL, "from when" },
};

typedef struct {
    int mode;
    double at;
} wild;

static wild instances[64]; /* no allocation: nothing to leak whatever the host does */
static int made;

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component, (void)env;
    int mode = (int)p[0].v[0];
    if (mode == CREATE_SILENT)
        return NULL;
    if (mode == CREATE_GARBAGE) {
        memset(err, 'x', errlen);
        return NULL;
    }
    wild *w = &instances[made++ % 64];
    w->mode = mode;
    w->at = p[1].v[0];
    return w;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)x;
    const wild *w = self;
    if (t < w->at)
        return 0;
    switch (w->mode) {
    case NAN_FORCE:
        out->force[1] = NAN;
        return 0;
    case INF_TORQUE:
        out->torque[2] = -INFINITY;
        return 0;
    case HUGE_FORCE:
        out->force[0] = 1e308; /* over the mass: beyond the largest double */
        return 0;
    case SILENT:
        return -1;
    default: /* GARBAGE */
        memset(err, 'x', errlen);
        return -1;
    }
}

static const mq_disturbance_ops ops = { .size = sizeof ops, .create = create, .eval = eval };

static const mq_component wild_gust = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "wild_gust", "0.1",
    "test: a disturbance that misbehaves", { params, 2, NULL, 0 }, { .disturbance = &ops },
    NULL,
};

MQ_PLUGIN(wild_gust)
{
    return &wild_gust;
}
