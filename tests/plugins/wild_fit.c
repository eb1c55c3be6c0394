/* wild_fit.c - a test surrogate method that misbehaves as its `mode`
 * says: a fit that fails without a message or with one that is not
 * terminated, or a fitted surrogate whose values or moments are NaN. */
#include <math.h>
#include <string.h>

#include "mavuq/plugin.h"

enum { SILENT, GARBAGE, NAN_EVAL, NAN_MOMENTS };

static const mq_param options[] = {
    { "mode", MQ_CHOICE, 1, 0, NULL, 0, 0, 3, 0, "", "silent|garbage|nan_eval|nan_moments",
      "how it misbehaves" },
};

static int modes[64]; /* no allocation: nothing to leak whatever the host does */
static int made;

static void *fit(const mq_component *component, const mq_value *opt, const mq_fit_data *data,
                 mq_fit_report *report, char *err, size_t errlen)
{
    (void)component, (void)data, (void)report;
    int mode = (int)opt[0].v[0];
    if (mode == SILENT)
        return NULL;
    if (mode == GARBAGE) {
        memset(err, 'x', errlen);
        return NULL;
    }
    int *self = &modes[made++ % 64];
    *self = mode;
    return self;
}

static void eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    (void)xi, (void)k0;
    for (int i = 0; i < n * nk; i++)
        out[i] = *(int *)self == NAN_EVAL ? NAN : 1;
}

static void moments(void *self, int k, double *mean, double *var)
{
    (void)k;
    *mean = 1;
    *var = *(int *)self == NAN_MOMENTS ? NAN : 0;
}

static const mq_surrogate_ops ops = {
    .size = sizeof ops, .family = "wild", .fit = fit, .eval = eval, .moments = moments,
};

static const mq_component wild_fit = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "wild_fit", "0.1",
    "test: a surrogate method that misbehaves", { options, 1, NULL, 0 },
    { .surrogate = &ops }, NULL,
};

MQ_PLUGIN(wild_fit)
{
    return &wild_fit;
}
