/*
 * pce_regression.c - the full polynomial chaos expansion by least squares
 * (DESIGN section 6): every term of the basis of total degree `order`
 * (hyperbolic truncation `truncation`) fitted to the done samples by one QR
 * of the design matrix for all outputs; moments and Sobol indices from the
 * coefficients (by the host, from the expansion), the leave-one-out error
 * from the hat matrix. It needs at
 * least as many samples as terms, and warns when the design matrix is
 * ill-conditioned. On a quadrature design it fits the points by least
 * squares, ignoring the weights.
 */
#include <stdio.h>

#include "pce.h"

/* A condition number above this makes the fit warn. */
#define ILL_CONDITIONED 1e8

/* The least number of samples: the number of terms. */
static int plan(const mq_component *component, const mq_value *options,
                const mq_fit_data *data, mq_fit_plan *out, char *err, size_t errlen)
{
    (void)component;
    int P = pce_terms(data->host, options, data->d, data->germs, err, errlen);
    if (P < 0)
        return -1;
    out->min_samples = P;
    snprintf(out->what, sizeof out->what, "%d terms of order %d in %d inputs", P,
             (int)options[PCE_ORDER].v[0], data->d);
    return 0;
}

static void *fit(const mq_component *component, const mq_value *options,
                 const mq_fit_data *data, mq_fit_report *report, char *err, size_t errlen)
{
    (void)component;
    pce_fit *f = pce_fit_new(options, data, err, errlen);
    if (!f)
        return NULL;
    double cond = 1;
    f->pce = data->host->pce_regression(f->basis, data->n, data->xi, data->nout, data->y, &cond,
                                        err, errlen);
    if (!f->pce) {
        pce_destroy(f);
        return NULL;
    }
    report->condition = cond;
    if (data->n == f->nterms)
        snprintf(report->warning, sizeof report->warning, "as many samples as terms (%d): the "
                 "expansion interpolates them, and its leave-one-out error is undefined (NaN); "
                 "use more samples", data->n);
    else if (cond > ILL_CONDITIONED)
        snprintf(report->warning, sizeof report->warning, "the design matrix is "
                 "ill-conditioned (condition number %.3g); use more samples or a lower order",
                 cond);
    return f;
}

static const mq_surrogate_ops ops = {
    .size = sizeof ops,
    .family = "pce",
    .plan = plan,
    .fit = fit,
    .destroy = pce_destroy,
    .eval = pce_eval,
    .validation = pce_validation,
    .expansion = pce_expansion,
    .save = pce_save,
    .load = pce_load,
};

static const mq_component pce_regression = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "pce_regression", "1.0",
    "polynomial chaos expansion of total degree by least squares, with leave-one-out errors",
    { pce_options, PCE_OPTIONS, NULL, 0 },
    { .surrogate = &ops }, NULL,
};

MQ_PLUGIN(pce_regression)
{
    return &pce_regression;
}
