/* wild_fit.c - a test surrogate method that misbehaves as its `mode`
 * says: a fit that fails without a message or with one that is not
 * terminated; a fitted surrogate whose values are NaN (at the germs'
 * origin, or away from it beyond |xi| = 0.5), whose moments are NaN or
 * negative (or negative within rounding), whose Sobol indices are 5, -1,
 * NaN, a first order above the total (or above 1 within rounding), whose
 * expansion claims 10^6 terms of a one-term array, lacks its degrees or
 * coefficients, has a negative degree or a NaN coefficient, or whose save
 * gives more bytes than its buffer holds, or none, whose plan asks for
 * INT_MAX samples with a text that is not terminated, or whose fit's
 * warning is not terminated or holds control characters, whose condition
 * number is 0.5, or whose validation error is -1. In the
 * other modes it is
 * the constant 1 (mean 1, variance 0, indices 0, the one-term expansion
 * 1, no validation error: NaN), saved as its mode; load_huge_expansion saves as one and loads back
 * as huge_expansion. */
#include <limits.h>
#include <math.h>
#include <string.h>

#include "mavuq/plugin.h"

enum {
    SILENT, GARBAGE, NAN_EVAL, NAN_MOMENTS, NEGATIVE_VARIANCE, ROUNDED_VARIANCE,
    NAN_AWAY_FROM_ORIGIN, SOBOL_FIVE, SOBOL_NEGATIVE, SOBOL_NAN, FIRST_ABOVE_TOTAL,
    ROUNDED_SOBOL, HUGE_EXPANSION, NULL_DEGREES, NULL_COEFFICIENTS, NEGATIVE_DEGREE,
    NAN_COEFFICIENT, SAVE_OVERFLOW, SAVE_EMPTY, LOAD_HUGE_EXPANSION, WILD_PLAN,
    LONG_WARNING, NEGATIVE_VALIDATION, CONTROL_WARNING, LOW_CONDITION, MODES
};

static const mq_param options[] = {
    { "mode", MQ_CHOICE, 1, 0, NULL, 0, 0, MODES - 1, 0, "",
      "silent|garbage|nan_eval|nan_moments|negative_variance|rounded_variance|"
      "nan_away_from_origin|sobol_five|sobol_negative|sobol_nan|first_above_total|"
      "rounded_sobol|huge_expansion|null_degrees|null_coefficients|negative_degree|"
      "nan_coefficient|save_overflow|save_empty|load_huge_expansion|wild_plan|long_warning|"
      "negative_validation|control_warning|low_condition",
      "how it misbehaves" },
};

/* A fitted surrogate: its mode in d germs. */
typedef struct {
    int mode, d;
} wild;

static wild made[64]; /* no allocation: nothing to leak whatever the host does */
static int count;

static wild *new_self(int mode, int d)
{
    wild *self = &made[count++ % 64];
    self->mode = mode;
    self->d = d;
    return self;
}

static int plan(const mq_component *component, const mq_value *opt, const mq_fit_data *data,
                mq_fit_plan *out, char *err, size_t errlen)
{
    (void)component, (void)data, (void)err, (void)errlen;
    if ((int)opt[0].v[0] != WILD_PLAN)
        return 0;
    out->min_samples = INT_MAX;
    memset(out->what, 'w', sizeof out->what);
    return 0;
}

static void *fit(const mq_component *component, const mq_value *opt, const mq_fit_data *data,
                 mq_fit_report *report, char *err, size_t errlen)
{
    (void)component;
    int mode = (int)opt[0].v[0];
    if (mode == LONG_WARNING)
        memset(report->warning, 'w', sizeof report->warning); /* not terminated */
    if (mode == CONTROL_WARNING)
        strcpy(report->warning, "bad\r\033[1m\377 fit");
    if (mode == LOW_CONDITION)
        report->condition = 0.5;
    if (mode == SILENT)
        return NULL;
    if (mode == GARBAGE) {
        memset(err, 'x', errlen);
        return NULL;
    }
    if (data->d > 8) {
        data->host->error(err, errlen, "expected at most 8 germs, got %d", data->d);
        return NULL;
    }
    return new_self(mode, data->d);
}

static void eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    (void)k0;
    const wild *w = self;
    for (int j = 0; j < nk; j++)
        for (int i = 0; i < n; i++)
            out[j * n + i] = w->mode == NAN_EVAL || (w->mode == NAN_AWAY_FROM_ORIGIN &&
                                                     fabs(xi[i * w->d]) > 0.5) ? NAN : 1;
}

static void moments(void *self, int k, double *mean, double *var)
{
    (void)k;
    int mode = ((const wild *)self)->mode;
    *mean = 1;
    *var = mode == NAN_MOMENTS ? NAN : mode == NEGATIVE_VARIANCE ? -1
           : mode == ROUNDED_VARIANCE ? -1e-14 : 0;
}

static void sobol(void *self, int k, double *first, double *total)
{
    (void)k;
    const wild *w = self;
    int mode = w->mode;
    for (int i = 0; i < w->d; i++)
        first[i] = total[i] = 0;
    first[0] = mode == SOBOL_FIVE ? 5 : mode == SOBOL_NEGATIVE ? -1 : mode == SOBOL_NAN ? NAN
               : mode == FIRST_ABOVE_TOTAL ? 0.6 : mode == ROUNDED_SOBOL ? 1 + 1e-13 : 0;
    total[0] = mode == FIRST_ABOVE_TOTAL ? 0.4 : mode == ROUNDED_SOBOL ? 1 + 1e-13 : first[0];
}

static double validation(void *self, int k)
{
    (void)k;
    return ((const wild *)self)->mode == NEGATIVE_VALIDATION ? -1 : NAN;
}

static const int zero_degrees[8], negative_degrees[8] = { -3 };
static const double one[1] = { 1 }, not_a_number[1] = { NAN };

static int expansion(void *self, int k, const int **degrees, const double **coefficients)
{
    (void)k;
    int mode = ((const wild *)self)->mode;
    *degrees = mode == NULL_DEGREES ? NULL : mode == NEGATIVE_DEGREE ? negative_degrees
                                                                      : zero_degrees;
    *coefficients = mode == NULL_COEFFICIENTS ? NULL : mode == NAN_COEFFICIENT ? not_a_number
                                                                                : one;
    return mode == HUGE_EXPANSION ? 1000000 : 1;
}

static size_t save(void *self, void *buf, size_t cap)
{
    int mode = ((const wild *)self)->mode;
    if (mode == SAVE_EMPTY)
        return 0;
    if (buf && cap >= sizeof mode)
        memcpy(buf, &mode, sizeof mode);
    return mode == SAVE_OVERFLOW && buf ? cap + 4096 : sizeof mode;
}

static void *load(const mq_component *component, const mq_value *opt, const mq_fit_data *data,
                  const void *buf, size_t len, char *err, size_t errlen)
{
    (void)component, (void)opt;
    int mode;
    if (len != sizeof mode) {
        data->host->error(err, errlen, "expected %zu bytes, got %zu", sizeof mode, len);
        return NULL;
    }
    memcpy(&mode, buf, sizeof mode);
    return new_self(mode == LOAD_HUGE_EXPANSION ? HUGE_EXPANSION : mode, data->d);
}

static const mq_surrogate_ops ops = {
    .size = sizeof ops, .family = "wild", .plan = plan, .fit = fit, .eval = eval, .moments = moments,
    .sobol = sobol, .validation = validation, .expansion = expansion, .save = save, .load = load,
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
