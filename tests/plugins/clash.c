/* clash.c - a test plugin whose surrogate method has an option named as a
 * key the binding reads itself from a fit's options: "checkpoint" would be
 * taken as the ensemble's checkpoint path and never reach the method, so
 * the binding refuses the plugin at load, naming the clash. */
#include "mavuq/plugin.h"

static void *fit(const mq_component *c, const mq_value *o, const mq_fit_data *d,
                 mq_fit_report *r, char *err, size_t errlen)
{
    (void)c, (void)o, (void)d, (void)r, (void)err, (void)errlen;
    return NULL;
}

static void eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    (void)self, (void)n, (void)xi, (void)k0, (void)nk, (void)out;
}

static const mq_param options[] = {
    { "checkpoint", MQ_NUMBER, 1, 0, NULL, 0, 0, 1, 0, "", NULL, "a clash" },
};

static const mq_surrogate_ops ops = { .size = sizeof ops, .family = "none", .fit = fit,
                                      .eval = eval };

static const mq_component clash = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "clash", "1.0",
    "a method with an option named checkpoint", { options, 1, NULL, 0 },
    { .surrogate = &ops }, NULL,
};

MQ_PLUGIN(clash)
{
    return &clash;
}
