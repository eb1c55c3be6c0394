/*
 * learning.h - the model run at points an active learning chooses in a
 * study's space (refine.c, explore.c), through the engine.
 */
#ifndef MAVUQ_LEARNING_H
#define MAVUQ_LEARNING_H

#include "mavuq/engine.h"
#include "mavuq/study.h"

/* An engine of model over study's space for plan (its threads, progress
 * and interrupt), its seed and design name the study's, so that the runs
 * added draw their streams as the study's did; NULL with err. */
mq_engine *mq_learning_engine(const mq_model *model, mq_study *study, const mq_plan *plan,
                              mq_error *err);

/* The study of cur with the model run at the k points chosen (k x d germ
 * values, numbered on from cur's samples) into *next, its points no
 * longer its design's; the engine's report into rep. */
mq_errcode mq_learning_run(mq_engine *e, mq_study *cur, int d, int k, double *chosen,
                           mq_study **next, mq_engine_report *rep, mq_error *err);

#endif
