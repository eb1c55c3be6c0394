/*
 * explore.c - a surrogate enriched where its prediction variance is
 * largest (mq_result_explore): the greedy sequential design of maximum
 * variance, refitted after each run. A refit is the honest update (its
 * hyperparameters follow the runs); the method gives no posterior
 * covariance from which a cheaper rank-one update of the variances could
 * be made.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "learning.h"
#include "mavuq/refine.h"
#include "mavuq/uq.h"

/* The variance of each output's done samples of s into var (outputs of
 * s; 0 for fewer than 2). y is work space (room for s's samples). */
static void sample_variances(const mq_study *s, double *y, double *var)
{
    for (int o = 0; o < mq_study_outputs(s); o++) {
        int n = mq_study_column(s, o, y);
        double mean = 0, sum2 = 0;
        for (int i = 0; i < n; i++)
            mean += y[i] / n;
        for (int i = 0; i < n; i++)
            sum2 += (y[i] - mean) * (y[i] - mean);
        var[o] = n > 1 ? sum2 / (n - 1) : 0;
    }
}

/* The candidate of fit's largest prediction variance, summed over its
 * outputs each over its samples' variance (scale; outputs of none left
 * out), among the m points xi (m x d), into *best; y and v are work space
 * (m values each). */
static mq_errcode most_uncertain(const mq_surrogate *fit, long m, const double *xi,
                                 const double *scale, double *y, double *v, double *sum,
                                 long *best, mq_error *err)
{
    int outputs = mq_study_outputs(mq_surrogate_study(fit));
    for (long j = 0; j < m; j++)
        sum[j] = 0;
    for (int o = 0; o < outputs; o++) {
        if (!(scale[o] > 0))
            continue;
        mq_errcode rc = mq_surrogate_eval_variance(fit, (int)m, xi, o, 1, y, v, err);
        if (rc != MQ_OK)
            return rc;
        for (long j = 0; j < m; j++)
            sum[j] += v[j] / scale[o];
    }
    *best = 0;
    for (long j = 1; j < m; j++)
        if (sum[j] > sum[*best])
            *best = j;
    return MQ_OK;
}

/* The method of given fitted to study s into *fit (replacing it). */
static mq_errcode refit(const mq_surrogate *given, mq_study *s, mq_surrogate **fit,
                        mq_error *err)
{
    mq_surrogate *next = mq_surrogate_fit(mq_surrogate_method(given),
                                          mq_surrogate_options(given), s, err);
    if (!next)
        return err->code;
    if (*fit)
        mq_surrogate_free(*fit);
    *fit = next;
    return MQ_OK;
}

mq_errcode mq_result_explore(mq_result *r, const mq_model *model, const mq_plan *plan, int n,
                             mq_result **out, mq_engine_report *report, mq_error *err)
{
    *out = NULL;
    memset(report, 0, sizeof *report);
    mq_surrogate *given = mq_result_surrogate(r);
    mq_study *study = mq_result_study(r);
    if (!given || !mq_surrogate_has_variance(given))
        return mq_error_set(err, MQ_ERR_INVALID, "where: \"variance\" expected a method that "
                            "gives its prediction variance (kriging), got %s",
                            given ? mq_surrogate_method(given)->name : "Monte Carlo");
    if (mq_study_need_samples(study, "where", err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (mq_study_weights(study))
        return mq_error_set(err, MQ_ERR_INVALID, "where: expected a sampling design, got a "
                            "quadrature (its nodes take no chosen point)");
    if (n < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "samples: expected at least 1, got %d", n);
    const mq_space *sp = mq_study_space(study);
    int d = mq_space_dim(sp), outputs = mq_study_outputs(study);
    long m = MQ_EXPLORE_CANDIDATES;
    mq_germ *germs = mq_space_germs(sp, 1);
    double *y = malloc(sizeof(double) * (size_t)(m + mq_study_samples(study) + n));
    double *v = malloc(sizeof(double) * (size_t)m), *sum = malloc(sizeof(double) * (size_t)m);
    double *scale = malloc(sizeof(double) * (size_t)(outputs > 0 ? outputs : 1));
    mq_design cand = { 0 };
    mq_errcode rc = !germs || !y || !v || !sum || !scale
                        ? mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %ld candidates", m)
                        : mq_design_sample(MQ_DESIGN_MC, germs, d, (int)m,
                                           mq_random_word(mq_study_provenance(study)->seed, 4),
                                           &cand, err);
    mq_engine *e = rc == MQ_OK ? mq_learning_engine(model, study, plan, err) : NULL;
    if (rc == MQ_OK && !e)
        rc = err->code;
    mq_study *cur = mq_study_retain(study);
    mq_surrogate *fit = NULL;
    if (rc == MQ_OK)
        sample_variances(cur, y, scale);
    for (int added = 0; rc == MQ_OK && added < n; added++) {
        long best;
        const mq_surrogate *now = fit ? fit : given;
        rc = most_uncertain(now, m, cand.xi, scale, y, v, sum, &best, err);
        mq_study *next = NULL;
        if (rc == MQ_OK)
            rc = mq_learning_run(e, cur, d, 1, cand.xi + (size_t)best * (size_t)d, &next,
                                 report, err);
        if (rc != MQ_OK)
            break;
        mq_study_free(cur);
        cur = next;
        rc = refit(given, cur, &fit, err);
        if (report->status == MQ_ENSEMBLE_INTERRUPTED)
            break;
    }
    if (e)
        mq_engine_close(e);
    if (rc == MQ_OK && fit) {
        *out = mq_result_new(cur, fit, err);
        if (!*out)
            rc = err->code;
        else
            fit = NULL;
    }
    if (fit)
        mq_surrogate_free(fit);
    mq_study_free(cur);
    mq_design_free(&cand);
    free(scale);
    free(sum);
    free(v);
    free(y);
    free(germs);
    return rc;
}
