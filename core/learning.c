/*
 * learning.c - the model run at the points an active learning chooses,
 * the study joined by their runs.
 */
#include "learning.h"

mq_engine *mq_learning_engine(const mq_model *model, mq_study *study, const mq_plan *plan,
                              mq_error *err)
{
    mq_plan open_plan = *plan;
    const mq_provenance *pv = mq_study_provenance(study);
    if (pv->runs)
        open_plan.seed = pv->seed;
    open_plan.design_name = mq_study_design_name(study);
    return mq_engine_open(model, mq_study_space(study), &open_plan, err);
}

mq_errcode mq_learning_run(mq_engine *e, mq_study *cur, int d, int k, double *chosen,
                           mq_study **next, mq_engine_report *rep, mq_error *err)
{
    mq_design points = { k, d, chosen, NULL, NULL };
    mq_study *part = NULL;
    mq_errcode rc = mq_engine_points(e, &points, mq_study_samples(cur), &part, rep, err);
    if (rc != MQ_OK)
        return rc;
    *next = mq_study_join(cur, part, MQ_STUDY_MAX_BYTES, err);
    mq_study_free(part);
    if (!*next)
        return err->code;
    mq_provenance pv = *mq_study_provenance(*next);
    pv.made = 0; /* its points are no longer its design's alone */
    pv.design_seed = 0;
    pv.scramble = 0;
    mq_study_set_provenance(*next, &pv);
    return MQ_OK;
}

