/* faulty.c - a test controller that hovers, then at time `at` fails: it
 * reports an error ("fail"), commands NaN rotor speeds ("nan"), or fails
 * without a message ("silent") or with one that is not terminated
 * ("garbage"). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/plugin.h"

static const mq_param params[] = {
    { "mode", MQ_CHOICE, 1, 0, NULL, 0, 0, 3, 0, "", "fail|nan|silent|garbage", "how it fails" },
    { "at", MQ_NUMBER, 1, 0.5, NULL, 0, 0, 1e3, 0, "s", NULL, "when it fails" },
};

typedef struct {
    const mq_host *host;
    int mode;
    double at, hover;
} faulty;

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    faulty *f = malloc(sizeof *f);
    if (!f || !env->vehicle) {
        free(f);
        env->host->error(err, errlen, "needs a vehicle");
        return NULL;
    }
    f->host = env->host;
    f->mode = (int)p[0].v[0];
    f->at = p[1].v[0];
    f->hover = sqrt(env->vehicle->mass * env->vehicle->g / (4 * env->vehicle->k_f));
    return f;
}

static int update(void *self, double t, const double *x, double *u, double *signals, char *err,
                  size_t errlen)
{
    (void)x, (void)signals;
    const faulty *f = self;
    if (t >= f->at && f->mode == 0)
        return f->host->error(err, errlen, "simulated solver failure");
    if (t >= f->at && f->mode == 2)
        return -1;
    if (t >= f->at && f->mode == 3) {
        memset(err, 'x', errlen);
        return -1;
    }
    for (int i = 0; i < 4; i++)
        u[i] = t >= f->at ? NAN : f->hover;
    return 0;
}

static const mq_controller_ops ops = {
    .size = sizeof ops, .create = create, .destroy = free, .update = update,
};

static const mq_component faulty_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_CONTROLLER, "faulty", "0.1", "test: hovers, then fails",
    { params, 2, NULL, 0 }, { .controller = &ops }, NULL,
};

MQ_PLUGIN(faulty)
{
    return &faulty_component;
}
