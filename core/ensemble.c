/*
 * ensemble.c - a scenario run at every point of a design: the scenario as
 * a model (scenario_model.c) run by the engine (engine.c).
 */
#include "mavuq/engine.h"

mq_errcode mq_ensemble_run(const mq_ensemble_spec *spec, const mq_design *design, int threads,
                           mq_progress_fn progress, void *ctx,
                           const volatile sig_atomic_t *interrupt, mq_ensemble_status *status,
                           mq_study **out, mq_error *err)
{
    *out = NULL;
    mq_space *space = mq_space_new(spec->ninputs, spec->inputs, spec->input_names,
                                   spec->correlation, err);
    mq_model *model = space ? mq_scenario_model_new(spec, NULL, err) : NULL;
    if (!model) {
        mq_space_free(space);
        return err->code;
    }
    mq_plan plan;
    mq_plan_defaults(&plan);
    plan.seed = spec->seed;
    plan.first = spec->first;
    plan.threads = threads;
    plan.progress = progress;
    plan.progress_ctx = ctx;
    plan.interrupt = interrupt;
    mq_engine_report report;
    mq_errcode rc = mq_engine_run(model, space, design, &plan, out, &report, err);
    *status = report.status;
    mq_model_free(model);
    mq_space_free(space);
    return rc;
}
