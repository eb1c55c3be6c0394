/*
 * local_error.c - a surrogate's error near a value, where a probability's
 * threshold or a quantile lies: the held-out residuals of the samples
 * whose values lie nearest it. A bootstrap's refits share the bias of a
 * fit that cannot follow the output there (a kink, a tail); the samples
 * held out of the fit see it.
 */
#include <math.h>
#include <stdlib.h>

#include "bootstrap.h"

double mq_local_error(const double *y, const double *res, int n, double at)
{
    int *used = calloc((size_t)(n > 0 ? n : 1), sizeof(int));
    double sum = 0;
    int count = 0;
    /* MQ_LOCAL_SAMPLES rounds of the nearest remaining (n is at most a
     * study's samples, the rounds few) */
    for (int round = 0; used && round < MQ_LOCAL_SAMPLES; round++) {
        int best = -1;
        for (int j = 0; j < n; j++)
            if (!used[j] && !isnan(res[j]) &&
                (best < 0 || fabs(y[j] - at) < fabs(y[best] - at)))
                best = j;
        if (best < 0)
            break;
        used[best] = 1;
        sum += res[best] * res[best];
        count++;
    }
    free(used);
    return count ? sqrt(sum / count) : NAN;
}

mq_errcode mq_surrogate_local_error(mq_surrogate *s, int k, int nat, const double *at,
                                    double *sigma, mq_error *err)
{
    for (int j = 0; j < nat; j++)
        sigma[j] = NAN;
    mq_study *study = mq_surrogate_study(s);
    if (mq_study_weights(study) || mq_study_done(study) < 2 * MQ_LOCAL_FOLDS)
        return MQ_OK;
    double *y, *res;
    int n;
    mq_errcode rc = mq_surrogate_held_out(s, k, MQ_LOCAL_FOLDS, &y, &res, &n, err);
    for (int j = 0; rc == MQ_OK && j < nat; j++)
        sigma[j] = mq_local_error(y, res, n, at[j]);
    free(y);
    free(res);
    return rc;
}
