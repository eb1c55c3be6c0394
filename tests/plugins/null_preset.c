/* null_preset.c - a test thrust-vector controller whose preset "stiff"
 * gives its parameter gain a count of 1 and no numbers (a NULL value):
 * refused at load, naming the component, the preset and the field. */
#include <stdlib.h>

#include "mavuq/plugin.h"

static void *create(const mq_component *component, const mq_value *p, const mq_thrust_env *env,
                    char *err, size_t errlen)
{
    (void)component, (void)p, (void)env, (void)err, (void)errlen;
    return malloc(1);
}

static int update(void *self, double t, const double *x, double f[3], int *active, char *err,
                  size_t errlen)
{
    (void)self, (void)t, (void)x, (void)active, (void)err, (void)errlen;
    f[0] = f[1] = f[2] = 0;
    return 0;
}

static const mq_thrust_ops ops = { .size = sizeof ops, .default_period = 0.01,
                                   .create = create, .destroy = free, .update = update };

static const mq_param params[] = {
    { "gain", MQ_NUMBER, 1, 1, NULL, 0, 0, 10, 0, "", NULL, "a gain" },
};
static const mq_preset_value stiff_values[] = { { "gain", NULL, 1 } };
static const mq_preset presets[] = { { "stiff", "a stiff gain, without its number",
                                       stiff_values, 1 } };

static const mq_component null_preset = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_THRUST_CONTROLLER, "null_preset", "0.1",
    "test: a preset value without its numbers", { params, 1, presets, 1 }, { .thrust = &ops },
    NULL,
};

MQ_PLUGIN(null_preset)
{
    return &null_preset;
}
