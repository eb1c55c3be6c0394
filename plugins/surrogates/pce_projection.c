/*
 * pce_projection.c - the polynomial chaos expansion by projection (DESIGN
 * section 6): c_j = sum_i w_i psi_j(xi_i) y_i on the points and weights of
 * a quadrature design (a tensor grid or a Smolyak sparse grid), every
 * point needed. The default level of the design is order + 1 (a Gauss
 * rule of order + 1 points integrates a product of two terms of degree
 * order exactly). It has no leave-one-out error (NAN).
 */
#include "pce.h"

/* No least number of samples; a design of level order + 1. */
static int plan(const mq_component *component, const mq_value *options,
                const mq_fit_data *data, mq_fit_plan *out, char *err, size_t errlen)
{
    (void)component;
    if (pce_terms(data->host, options, data->d, data->germs, err, errlen) < 0)
        return -1;
    out->level = (int)options[PCE_ORDER].v[0] + 1;
    return 0;
}

static void *fit(const mq_component *component, const mq_value *options,
                 const mq_fit_data *data, mq_fit_report *report, char *err, size_t errlen)
{
    (void)component, (void)report;
    pce_fit *f = pce_fit_new(options, data, err, errlen);
    if (!f)
        return NULL;
    f->pce = data->host->pce_projection(f->basis, data->n, data->xi, data->w, data->nout,
                                        data->y, err, errlen);
    if (!f->pce) {
        pce_destroy(f);
        return NULL;
    }
    return f;
}

static const mq_surrogate_ops ops = {
    .size = sizeof ops,
    .family = "pce",
    .flags = MQ_SURROGATE_QUADRATURE,
    .plan = plan,
    .fit = fit,
    .destroy = pce_destroy,
    .eval = pce_eval,
    .validation = pce_validation,
    .expansion = pce_expansion,
    .save = pce_save,
    .load = pce_load,
};

static const mq_component pce_projection = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "pce_projection", "1.0",
    "polynomial chaos expansion by projection on a quadrature design (tensor or Smolyak)",
    { pce_options, PCE_OPTIONS, NULL, 0 },
    { .surrogate = &ops }, NULL,
};

MQ_PLUGIN(pce_projection)
{
    return &pce_projection;
}
