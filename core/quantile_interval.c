/*
 * quantile_interval.c - a surrogate's quantiles with intervals that include
 * the surrogate's own error: the order-statistic interval of its draws
 * (their noise), joined with the spread of the bootstrap's refits, each
 * evaluated at the same draws (common random numbers, so that a refit's
 * difference from the fit is the fit's and not the draws' noise); and with
 * the surrogate's local error there (local_error.c), z times it added in
 * quadrature to each side.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bootstrap.h"
#include "mavuq/uq.h"

/* The levels of the quantiles a statistic of draws takes. */
typedef struct {
    int nq;
    const double *q;
} quantile_levels;

/* The statistic of the draws (mq_draws_statistic) that the quantiles are. */
static void draws_quantiles(const void *ctx, double *y, long n, double *est)
{
    const quantile_levels *l = ctx;
    mq_sample_quantiles(y, (int)n, l->nq, l->q, est);
}

/* The refits of opt's bootstrap joined to the draws' intervals [lo, hi]
 * of the quantiles v (nq) of output o: each refit evaluated at the first
 * m points xi (y: the fit's values there, reordered here), its quantiles
 * moved onto v by their differences from the fit's on those m. */
static mq_errcode join_refits(mq_surrogate *s, int o, const quantile_levels *l,
                              const mq_draw_options *opt, long m, const double *xi, double *y,
                              const double *v, double *lo, double *hi, mq_error *err)
{
    int nq = l->nq, b = opt->bootstrap;
    double *fit = malloc(sizeof(double) * (size_t)nq), *moved = malloc(sizeof(double) * (size_t)b);
    double *est = NULL;
    mq_errcode rc = !fit || !moved ? mq_error_set(err, MQ_ERR_NOMEM, "out of memory") : MQ_OK;
    if (rc == MQ_OK) {
        draws_quantiles(l, y, m, fit);
        rc = mq_surrogate_replicate_draws(s, o, b, mq_random_word(opt->seed, 2), m, xi, nq,
                                          draws_quantiles, l, &est, err);
    }
    for (int j = 0; rc == MQ_OK && j < nq; j++) {
        int kept = mq_bootstrap_moved(est, b, j, v[j], fit[j], moved, err);
        if (kept < 0)
            rc = MQ_ERR_INVALID;
        else
            mq_bootstrap_join(v[j], lo[j], hi[j], moved, kept, opt->level, &lo[j], &hi[j]);
    }
    free(est);
    free(moved);
    free(fit);
    return rc;
}

/* The surrogate's local error near each of the nq quantiles v, z times
 * it (z the normal quantile of level) added in quadrature to each side of
 * [lo, hi]. */
static mq_errcode join_local_error(mq_surrogate *s, int o, int nq, double level,
                                   const double *v, double *lo, double *hi, mq_error *err)
{
    double *sigma = malloc(sizeof(double) * (size_t)nq);
    if (!sigma)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    mq_errcode rc = mq_surrogate_local_error(s, o, nq, v, sigma, err);
    double z = mq_germ_quantile(MQ_GERM_NORMAL, 0.5 + level / 2);
    for (int j = 0; rc == MQ_OK && j < nq; j++)
        if (sigma[j] > 0) {
            lo[j] = v[j] - hypot(v[j] - lo[j], z * sigma[j]);
            hi[j] = v[j] + hypot(hi[j] - v[j], z * sigma[j]);
        }
    free(sigma);
    return rc;
}

mq_errcode mq_result_quantile_interval(mq_result *r, int o, int nq, const double *q,
                                       const mq_draw_options *opt, double *v, double *lo,
                                       double *hi, mq_error *err)
{
    mq_surrogate *s = mq_result_surrogate(r);
    if (!s)
        return mq_error_set(err, MQ_ERR_INVALID, "quantile: a Monte Carlo result's interval is "
                            "its samples' (mq_sample_quantile_interval)");
    long draws = opt->draws > 0 ? opt->draws : mq_result_default_draws(nq, q);
    mq_errcode rc = mq_result_quantiles(r, o, 1, nq, q, (int)draws, v, err);
    if (rc != MQ_OK)
        return rc;
    if (opt->bootstrap != 0 && mq_bootstrap_check(opt->bootstrap, opt->level, err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (!(opt->level > 0 && opt->level < 1))
        return mq_error_set(err, MQ_ERR_INVALID, "ci: expected a level in (0, 1), got %g",
                            opt->level);
    const mq_space *sp = mq_study_space(mq_result_study(r));
    mq_germ *germs = mq_space_germs(sp, 1);
    long m = draws < MQ_REFIT_DRAWS ? draws : MQ_REFIT_DRAWS;
    double *y = malloc(sizeof(double) * (size_t)(draws + m)), *head = y + draws;
    mq_design des = { 0 };
    rc = !germs || !y ? mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %ld draws", draws)
                      : mq_design_sample(MQ_DESIGN_MC, germs, mq_space_dim(sp), (int)draws,
                                         MQ_SURROGATE_SEED, &des, err);
    if (rc == MQ_OK) /* the draws of mq_result_quantiles */
        rc = mq_surrogate_eval(s, (int)draws, des.xi, o, 1, y, err);
    if (rc == MQ_OK)
        memcpy(head, y, sizeof(double) * (size_t)m); /* the first, in the draws' order */
    for (int j = 0; rc == MQ_OK && j < nq; j++)
        mq_sample_quantile_interval(y, (int)draws, q[j], opt->level, &lo[j], &hi[j]);
    quantile_levels l = { nq, q };
    if (rc == MQ_OK && opt->bootstrap != 0 && !mq_study_weights(mq_result_study(r)))
        rc = join_refits(s, o, &l, opt, m, des.xi, head, v, lo, hi, err);
    if (rc == MQ_OK && opt->bootstrap != 0)
        rc = join_local_error(s, o, nq, opt->level, v, lo, hi, err);
    mq_design_free(&des);
    free(y);
    free(germs);
    return rc;
}
