/*
 * lreserved.c - the names the binding reads itself, which no component
 * may take: a component called "define" would shadow uq.<kind>.define, a
 * parameter called "preset" could never be set (a constructor's table
 * reads it), and a surrogate method's option named as an ensemble's option
 * of a fit (samples, ..., checkpoint) would be taken by the ensemble. The
 * registry asks lbind_check_names of every component added
 * (mq_registry_set_check): a clash is refused at load, naming it, and
 * nothing is registered.
 */
#include <string.h>

#include "lreserved.h"

static const mq_param fit_options[] = {
    { "samples", MQ_INTEGER, 1, 0, NULL, 0, 0, 1e8, 0, "", NULL,
      "regression samples (0: twice the least number the method needs)" },
    { "design", MQ_CHOICE, 1, 1, NULL, 0, 0, 5, 0, "", "mc|lhs|halton|tensor|smolyak|sobol",
      "design of experiments; tensor and smolyak are quadratures (s:pce fits them by "
      "projection)" },
    { "level", MQ_INTEGER, 1, 0, NULL, 0, 0, 30, 0, "", NULL,
      "quadrature level of tensor and smolyak designs (0: the method's, order + 1 for a PCE)" },
    { "seed", MQ_INTEGER, 1, 1, NULL, 0, 0, 9007199254740992.0, 0, "", NULL,
      "seed of the sampling design" },
    { "threads", MQ_INTEGER, 1, 0, NULL, 0, 0, 1024, 0, "", NULL,
      "simulation threads (0: every core)" },
};
const mq_schema lbind_fit_schema = { fit_options, 5, NULL, 0 };

const char *const lbind_fit_keys[] = { "method", "outputs", "scramble", "checkpoint",
                                       "checkpoint_every", NULL };

/* Whether name is a fit's ensemble option or key. */
static int fit_name(const char *name)
{
    for (int i = 0; i < lbind_fit_schema.nparams; i++)
        if (strcmp(name, lbind_fit_schema.params[i].name) == 0)
            return 1;
    for (const char *const *k = lbind_fit_keys; *k; k++)
        if (strcmp(name, *k) == 0)
            return 1;
    return 0;
}

mq_errcode lbind_check_names(void *ctx, const mq_component *c, mq_error *err)
{
    (void)ctx;
    if (strcmp(c->name, "define") == 0)
        return mq_error_set(err, MQ_ERR_PLUGIN, "component name 'define' is reserved: "
                            "uq.<kind>.define is the API's, for every kind");
    for (int i = 0; i < c->schema.nparams; i++) {
        const char *name = c->schema.params[i].name;
        if (strcmp(name, "preset") == 0 || (c->kind == MQ_KIND_SURROGATE && fit_name(name)))
            return mq_error_set(err, MQ_ERR_PLUGIN, "component '%s': parameter name '%s' is "
                                "reserved: the API reads '%s' itself%s", c->name, name, name,
                                c->kind == MQ_KIND_SURROGATE && fit_name(name)
                                    ? " as an option of the ensemble a fit runs"
                                    : " (a constructor's preset)");
    }
    return MQ_OK;
}
