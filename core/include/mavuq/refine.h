/*
 * refine.h - a surrogate's probability or quantile refined by running its
 * model where the surrogate cannot tell the side of the threshold (active
 * learning),
 * through the engine (<mavuq/engine.h>, which it includes).
 */
#ifndef MAVUQ_REFINE_H
#define MAVUQ_REFINE_H

#include "mavuq/engine.h"
#include "mavuq/result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* How a refinement spends its runs. */
typedef struct {
    int budget;  /* the most model runs it adds (>= 1) */
    int batch;   /* runs added per step (0: MQ_REFINE_BATCH) */
    int judges;  /* bootstrap refits that judge the draws at each step (0: MQ_REFINE_JUDGES) */
} mq_refine_options;

enum { MQ_REFINE_BATCH = 20, MQ_REFINE_JUDGES = 20 };

/* A draw's side of the threshold is certain when its learning function
 * U = |mean - threshold| / std is at least this (AK-MCS's rule: the side
 * wrong with a probability below Phi(-2) = 2.3% by the prediction's
 * normal law). */
#define MQ_REFINE_CERTAIN_U 2.0

/* How a refinement ended. */
typedef enum {
    MQ_REFINE_SETTLED = 0,   /* the surrogate's error no longer dominates the interval:
                                the spread of its refits' probabilities and the width its
                                local error makes, together, are within the draws'
                                interval (by its prediction variance: every draw's U is
                                at least MQ_REFINE_CERTAIN_U), and the threshold within
                                the samples' values */
    MQ_REFINE_BUDGET,        /* the budget was spent first */
    MQ_REFINE_INTERRUPTED    /* the plan's interrupt stopped the runs */
} mq_refine_status;

typedef struct {
    mq_refine_status status;
    int runs;   /* model runs added */
    int steps;  /* fits judged */
    int variance; /* 1 when judged by the method's prediction variance (AK-MCS), 0 by
                     its bootstrap refits */
    double min_u; /* the smallest learning function U over the draws at the last step
                     judged (NAN when none was) */
} mq_refine_report;

/* Surrogate result r's probability that output o lies above (above = 1)
 * or below the threshold, refined: at each step the method of r is
 * fitted to output o of the samples so far and judged by ref's bootstrap
 * refits at the probability's draws (the first MQ_REFIT_DRAWS of opt's;
 * importance sampling's when the probability is found so) and by its
 * local error near the threshold (the held-out residuals of the samples
 * whose values lie nearest it); when the threshold lies beyond every
 * sample's value, or the spread of the refits' probabilities and the
 * width the local error makes (the probabilities beyond the threshold
 * moved by z times it either way), in quadrature, exceed the draws'
 * interval, the model runs at the batch of draws whose side of the
 * threshold is least certain (the smallest |mean - threshold| / std, the
 * refits' std joined by the local error, apart from one another), through
 * the engine (plan's threads, progress and
 * interrupt; its seed and design name the study's), and the step
 * repeats, within ref's budget. Into *out a surrogate result of every
 * output: r's method fitted to r's samples and the runs added (their
 * points the refinement's: the study no longer continues its design); or
 * NULL when settled with no run added (r stands).
 * A method that gives the variance of its predictions
 * (mq_surrogate_has_variance: Kriging) is judged by it instead, as AK-MCS
 * (Echard, Gayton and Lemaire 2011) does: no refit, the std of a draw
 * the prediction's, the pool every draw of the probability (opt's draws,
 * or importance sampling's), and the step is settled when every draw's
 * U is at least MQ_REFINE_CERTAIN_U and the threshold within the samples'
 * values.
 * Errors: r without a surrogate or samples, a quadrature's result, a bad
 * option (named), the model's or a fit's. */
MQ_API mq_errcode mq_result_refine(mq_result *r, const mq_model *model, const mq_plan *plan,
                                   int o, int above, double threshold,
                                   const mq_draw_options *opt, const mq_refine_options *ref,
                                   mq_result **out, mq_refine_report *report, mq_error *err);

/* Surrogate result r's quantile of output o at `level` (in (0, 1)),
 * refined as mq_result_refine refines a probability: at each step the
 * threshold is the fit's quantile at the first MQ_REFIT_DRAWS of opt's
 * plain draws (the tail above it for a level above 0.5, else below), and
 * the step is settled when the spread of the refits' quantiles there and
 * twice z times the local error, in quadrature, lie within the draws'
 * order-statistic interval (mq_sample_quantile_interval) and the
 * threshold within the samples' values (by a prediction variance, as
 * mq_result_refine, at the first MQ_REFIT_DRAWS plain draws). Errors as
 * mq_result_refine's, and a level outside (0, 1). */
MQ_API mq_errcode mq_result_refine_quantile(mq_result *r, const mq_model *model,
                                            const mq_plan *plan, int o, double level,
                                            const mq_draw_options *opt,
                                            const mq_refine_options *ref, mq_result **out,
                                            mq_refine_report *report, mq_error *err);

/* The candidates mq_result_explore chooses among. */
enum { MQ_EXPLORE_CANDIDATES = 10000 };

/* Surrogate result r, whose method gives its prediction variance
 * (mq_surrogate_has_variance), enriched by n runs of its model where the
 * surrogate is least sure: greedily, one at a time, the model runs at the
 * one of MQ_EXPLORE_CANDIDATES points drawn from the inputs' law (of the
 * study's seed) of largest prediction variance, summed over the outputs
 * each relative to its samples' variance, and the method is refitted to
 * the runs so far before the next is chosen; through the engine (plan's
 * threads, progress and interrupt; the study's seed and design name).
 * Into *out a result of the method fitted to r's samples and the runs
 * added (their points chosen: the study no longer continues its design),
 * into *report the engine's report of the last run (interrupted: the
 * runs done stand).
 * Errors: r without a surrogate, samples or prediction variance ("where"
 * named), a quadrature's result, n < 1, the model's or a fit's. */
MQ_API mq_errcode mq_result_explore(mq_result *r, const mq_model *model, const mq_plan *plan,
                                    int n, mq_result **out, mq_engine_report *report,
                                    mq_error *err);

#ifdef __cplusplus
}
#endif

#endif
