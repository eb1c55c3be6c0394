/*
 * refine.c - active learning of a probability or a quantile: the model
 * runs where the surrogate cannot tell the side of the threshold, until
 * the surrogate's own error no longer widens the answer's interval (or the
 * budget ends). A quantile's threshold is the fit's quantile at each step,
 * and its refits' spread is that of their quantiles against the draws'
 * order-statistic interval.
 *
 * The judge of a draw is the bootstrap (as Marelli and Sudret 2018 judge
 * a sparse PCE for reliability): refits of the method to resampled
 * samples, each evaluated at the draw. Where their mean lies several of
 * their standard deviations from the threshold the draw's side is
 * certain; the learning function is AK-MCS's U = |mean - threshold| / std
 * (Echard, Gayton and Lemaire 2011) with the refits' moments, and each
 * step runs the model at the batch of smallest U, apart from one another
 * (a draw within MIN_APART of a chosen one is passed over). A threshold
 * beyond every sample's value is never settled: the failure region has no
 * run yet, and the refits, fitted to the same samples, agree on their
 * extrapolation; the draws nearest the threshold run first.
 *
 * A method that gives its prediction variance (Kriging) is its own judge,
 * as in AK-MCS proper: U's std is the prediction's, over every draw of
 * the probability, without refits, and the step settles when no draw's U
 * is below MQ_REFINE_CERTAIN_U. The loop is the same; only the source of
 * the std and the rule that settles differ.
 *
 * Each step fits output o alone (a study of that one output), so that a
 * step costs a fit of one output and its refits; the result at the end is
 * the method fitted to every output of the enlarged study.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bootstrap.h"
#include "importance.h"
#include "learning.h"
#include "mavuq/refine.h"
#include "mavuq/uq.h"

/* Chosen draws are at least this far apart in germ space, per sqrt(d). */
static const double MIN_APART = 0.05;

/* What a refinement aims at: the probability beyond a threshold, or the
 * quantile at a level (its threshold the fit's quantile at each step). */
typedef struct {
    int above;
    double threshold;
    double level; /* a quantile's, in (0, 1); 0 for a probability */
} aim;

/* The name of output o of study s. */
static const char *output_name(const mq_study *s, int o)
{
    int T = mq_study_times(s), series = mq_study_series(s);
    return o < series * T ? mq_study_series_name(s, o / T)
                          : mq_study_scalar_name(s, o - series * T);
}

/* A study of output o of s alone (a scalar of its name) at s's points,
 * done and failed as they are; NULL with err. */
static mq_study *one_output(const mq_study *s, int o, mq_error *err)
{
    const mq_space *sp = mq_study_space(s);
    int n = mq_study_samples(s), d = mq_study_dim(s);
    mq_design points = { n, d, malloc(sizeof(double) * (size_t)n * (size_t)(d > 0 ? d : 1)),
                         NULL, NULL };
    if (!points.xi) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %d samples", n);
        return NULL;
    }
    for (int i = 0; i < n; i++)
        memcpy(points.xi + (size_t)i * (size_t)d, mq_study_point(s, i),
               sizeof(double) * (size_t)d);
    const char *name = output_name(s, o);
    mq_study_shape shape = { 0, NULL, 0, NULL, NULL, 1, &name, NULL, mq_space_dists(sp),
                             mq_space_names(sp), mq_space_correlation(sp) };
    mq_study *one = mq_study_new(&points, &shape, MQ_STUDY_MAX_BYTES, err);
    free(points.xi);
    if (one) /* its points drawn, or chosen, as s's are */
        mq_study_set_provenance(one, mq_study_provenance(s));
    for (int i = 0; one && i < n; i++) {
        int state = mq_study_state(s, i);
        double y = state > 0 ? mq_study_value(s, i, o) : NAN;
        if (state > 0)
            mq_study_set(one, i, &y);
        else if (state < 0)
            mq_study_fail(one, i, mq_study_reason(s, i));
    }
    return one;
}

/* The statistic of a refit's draws that is the draws' values themselves. */
static void values_of(const void *ctx, double *y, long n, double *est)
{
    (void)ctx;
    memcpy(est, y, sizeof(double) * (size_t)n);
}

/* The pool of draws the step judges: the first m of the probability's
 * (plain draws of opt's seed, or around the design point for importance
 * sampling), into xi (m x d) with their weights (1 for plain draws). */
static mq_errcode pool_of(const mq_space *sp, const mq_probability *p, const mq_draw_options *opt,
                          long m, double *xi, double *weight, mq_error *err)
{
    int d = mq_space_dim(sp);
    mq_germ *germs = mq_space_germs(sp, 1);
    if (!germs)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    mq_errcode rc = MQ_OK;
    if (p->method == MQ_PROBABILITY_IMPORTANCE) {
        double *star = malloc(sizeof(double) * (size_t)(d > 0 ? d : 1));
        if (!star) {
            rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        } else {
            for (int k = 0; k < d; k++)
                star[k] = mq_germ_quantile(MQ_GERM_NORMAL, mq_germ_cdf(germs[k],
                                                                       p->design_point[k]));
            mq_importance_points(germs, d, star, m, mq_random_word(opt->seed, 1), xi, weight);
        }
        free(star);
    } else {
        for (long j = 0; j < m; j++)
            weight[j] = 1;
        mq_design des = { 0 };
        rc = mq_design_sample(MQ_DESIGN_MC, germs, d, (int)m, mq_random_word(opt->seed, 0), &des,
                              err);
        if (rc == MQ_OK)
            memcpy(xi, des.xi, sizeof(double) * (size_t)m * (size_t)d);
        mq_design_free(&des);
    }
    free(germs);
    return rc;
}

/* The k draws of the pool (m x d points xi, learning function U) to run:
 * the smallest U first, each at least MIN_APART sqrt(d) from those chosen
 * before, into chosen (k x d); returns how many were found. */
static int choose_batch(int d, long m, const double *xi, const double *U, int k, double *chosen)
{
    long *order = malloc(sizeof(long) * (size_t)m);
    if (!order)
        return 0;
    for (long j = 0; j < m; j++)
        order[j] = j;
    /* a partial selection: k rounds of the smallest remaining */
    int found = 0;
    double apart2 = MIN_APART * MIN_APART * d;
    for (long r = 0; r < m && found < k; r++) {
        long best = r;
        for (long j = r + 1; j < m; j++)
            if (U[order[j]] < U[order[best]])
                best = j;
        long t = order[r];
        order[r] = order[best];
        order[best] = t;
        const double *x = xi + (size_t)order[r] * (size_t)d;
        if (!isfinite(U[order[r]]))
            break;
        int near = 0;
        for (int c = 0; c < found && !near; c++) {
            double dist2 = 0;
            for (int q = 0; q < d; q++)
                dist2 += (x[q] - chosen[(size_t)c * d + q]) * (x[q] - chosen[(size_t)c * d + q]);
            near = dist2 < apart2;
        }
        if (!near)
            memcpy(chosen + (size_t)found++ * (size_t)d, x, sizeof(double) * (size_t)d);
    }
    free(order);
    return found;
}

/* The std of each of the m pool draws into sd (y: the fit's values,
 * replaced by the mean): over the refits' values est (m x B, draw after
 * draw; NAN refits left out), joined in quadrature by the local error
 * sigma (0: none). */
static void refit_moments(long m, int B, const double *est, double sigma, double *y,
                          double *sd)
{
    for (long j = 0; j < m; j++) {
        double sum = 0, sum2 = 0;
        int n = 0;
        for (int b = 0; b < B; b++) {
            double v = est[(size_t)j * (size_t)B + (size_t)b];
            if (isfinite(v)) {
                sum += v;
                sum2 += v * v;
                n++;
            }
        }
        double mean = n ? sum / n : y[j], var = n > 1 ? (sum2 - sum * mean) / (n - 1) : 0;
        y[j] = mean;
        sd[j] = sqrt(fmax(var, 0) + sigma * sigma);
    }
}

/* The learning function |mean - threshold| / sd at the m pool draws into
 * U (INFINITY where sd is 0); returns its smallest. */
static double learning(long m, const double *mean, const double *sd, double threshold,
                       double *U)
{
    double least = INFINITY;
    for (long j = 0; j < m; j++) {
        U[j] = sd[j] > 0 ? fabs(mean[j] - threshold) / sd[j] : INFINITY;
        least = fmin(least, U[j]);
    }
    return least;
}

/* The weighted share of the m values y (weights w) beyond the threshold. */
static double share_beyond(long m, const double *y, const double *w, int above,
                           double threshold)
{
    double sum = 0;
    for (long j = 0; j < m; j++)
        sum += (above ? y[j] > threshold : y[j] < threshold) ? w[j] : 0;
    return sum / (double)m;
}

/* The spread at `level` of the refits' probabilities on the pool (m draws
 * of weights w; the refits' values est, m x B, NAN refits left out): the
 * width between their quantiles. */
static double refit_spread(long m, int B, const double *est, const double *w, int above,
                           double threshold, double level)
{
    double *pb = malloc(sizeof(double) * (size_t)B);
    if (!pb)
        return INFINITY;
    int kept = 0;
    for (int b = 0; b < B; b++) {
        double sum = 0;
        int valid = 1;
        for (long j = 0; j < m && valid; j++) {
            double v = est[(size_t)j * (size_t)B + (size_t)b];
            valid = !isnan(v);
            sum += (above ? v > threshold : v < threshold) ? w[j] : 0;
        }
        if (valid)
            pb[kept++] = sum / (double)m;
    }
    double width = INFINITY;
    if (kept >= 2) {
        for (int i = 1; i < kept; i++) /* insertion sort: B is small */
            for (int j = i; j > 0 && pb[j - 1] > pb[j]; j--) {
                double t = pb[j];
                pb[j] = pb[j - 1];
                pb[j - 1] = t;
            }
        double a = (1 - level) / 2 * (kept - 1), b = (1 + level) / 2 * (kept - 1);
        width = pb[(int)ceil(b)] - pb[(int)floor(a)];
    }
    free(pb);
    return width;
}

/* The q-quantile of each refit's m values (est, m x B; NAN refits left
 * out) into qb; returns how many. */
static int refit_quantiles(long m, int B, const double *est, double q, double *qb)
{
    double *col = malloc(sizeof(double) * (size_t)m);
    int kept = 0;
    for (int b = 0; col && b < B; b++) {
        int valid = 1;
        for (long j = 0; j < m && valid; j++)
            valid = !isnan(col[j] = est[(size_t)j * (size_t)B + (size_t)b]);
        if (valid)
            mq_sample_quantiles(col, (int)m, 1, &q, &qb[kept++]);
    }
    free(col);
    return kept;
}

/* The quantile aim a at the fit's values y on the pool (m of them): its
 * threshold, the fit's quantile there, and the width of the draws'
 * order-statistic interval at `level` into *noise (INFINITY when too few
 * draws lie beyond); an error when out of memory. */
static mq_errcode quantile_aim(aim *a, long m, const double *y, double level, double *noise,
                               mq_error *err)
{
    double *work = malloc(sizeof(double) * (size_t)m);
    *noise = INFINITY;
    if (!work)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %ld draws", m);
    memcpy(work, y, sizeof(double) * (size_t)m);
    mq_sample_quantiles(work, (int)m, 1, &a->level, &a->threshold);
    double lo, hi;
    mq_sample_quantile_interval(work, (int)m, a->level, level, &lo, &hi);
    if (isfinite(lo) && isfinite(hi))
        *noise = hi - lo;
    free(work);
    return MQ_OK;
}

/* The spread at `level` of the refits' q-quantiles (est, m x B; NAN
 * refits left out): the width between their quantiles, INFINITY for
 * fewer than 2. */
static double quantile_spread(long m, int B, const double *est, double q, double level)
{
    double *qb = malloc(sizeof(double) * (size_t)(B > 0 ? B : 1)), width = INFINITY;
    int kept = qb ? refit_quantiles(m, B, est, q, qb) : 0;
    if (kept >= 2) {
        double at[2] = { (1 - level) / 2, (1 + level) / 2 }, bounds[2];
        mq_sample_quantiles(qb, kept, 2, at, bounds);
        width = bounds[1] - bounds[0];
    }
    free(qb);
    return width;
}

/* One step: output o of study cur fitted and judged: *settled, or the
 * batch to run into chosen (*nchosen of room k); the smallest U into
 * *min_u and whether the method's prediction variance judged into
 * *variance. The fit's probability from opt's draws with their noise
 * alone. Its judges: a method's prediction variance at every one of
 * those draws (AK-MCS), settled when each draw's U reaches
 * MQ_REFINE_CERTAIN_U; else its refits at the first MQ_REFIT_DRAWS of
 * them, whose probabilities' spread is the surrogate's error. A
 * quantile's draws are the first MQ_REFIT_DRAWS plain ones, its threshold
 * the fit's quantile on them. */
static mq_errcode judge(const mq_surrogate *model_fit, mq_study *cur, int o, aim a,
                        const mq_draw_options *opt, int judges, int k, int *settled,
                        double *chosen, int *nchosen, double *min_u, int *variance,
                        mq_error *err)
{
    *settled = 0;
    *nchosen = 0;
    *min_u = NAN;
    mq_study *one = one_output(cur, o, err);
    if (!one)
        return err->code;
    mq_surrogate *fit = mq_surrogate_fit(mq_surrogate_method(model_fit),
                                         mq_surrogate_options(model_fit), one, err);
    mq_result *res = fit ? mq_result_new(one, fit, err) : NULL;
    mq_errcode rc = res ? MQ_OK : err->code;
    if (!res && fit)
        mq_surrogate_free(fit);
    int own = res && mq_surrogate_has_variance(fit); /* the std source */
    *variance = own;
    mq_draw_options plain = *opt;
    plain.bootstrap = 0;
    mq_probability p = { .method = MQ_PROBABILITY_DRAWS, .draws = MQ_REFIT_DRAWS };
    if (rc == MQ_OK && a.level == 0)
        rc = mq_result_probability(res, 0, a.above, a.threshold, &plain, &p, err);
    const mq_space *sp = mq_study_space(one);
    int d = mq_space_dim(sp), beyond = 0;
    long every = opt->draws > 0 ? opt->draws : MQ_PROBABILITY_DEFAULT_DRAWS;
    long m = own && a.level == 0 ? every
             : rc == MQ_OK && p.method == MQ_PROBABILITY_DRAWS && p.draws < MQ_REFIT_DRAWS
                 ? p.draws
                 : MQ_REFIT_DRAWS;
    double *xi = rc == MQ_OK ? malloc(sizeof(double) * (size_t)m * (size_t)(d > 0 ? d : 1)) : NULL;
    double *y = rc == MQ_OK ? malloc(sizeof(double) * (size_t)m) : NULL;
    double *w = rc == MQ_OK ? malloc(sizeof(double) * (size_t)m) : NULL;
    double *sd = rc == MQ_OK ? malloc(sizeof(double) * (size_t)m) : NULL;
    double *U = rc == MQ_OK ? malloc(sizeof(double) * (size_t)m) : NULL, *est = NULL;
    if (rc == MQ_OK && (!xi || !y || !w || !sd || !U))
        rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %ld draws", m);
    if (rc == MQ_OK)
        rc = pool_of(sp, &p, opt, m, xi, w, err);
    if (rc == MQ_OK && own) /* its variance into sd, and then its std */
        rc = mq_surrogate_eval_variance(mq_result_surrogate(res), (int)m, xi, 0, 1, y, sd, err);
    else if (rc == MQ_OK)
        rc = mq_surrogate_eval(mq_result_surrogate(res), (int)m, xi, 0, 1, y, err);
    double noise = p.hi - p.lo, spread = INFINITY;
    if (rc == MQ_OK && a.level > 0) /* the threshold first: the fit's quantile */
        rc = quantile_aim(&a, m, y, opt->level, &noise, err);
    beyond = mq_study_none_beyond(one, 0, a.above, a.threshold);
    int refits = !own && !beyond; /* beyond every run, the refits would agree anyway */
    if (rc == MQ_OK && refits)
        rc = mq_surrogate_replicate_draws(mq_result_surrogate(res), 0, judges,
                                          mq_random_word(opt->seed, 3), m, xi, (int)m,
                                          values_of, NULL, &est, err);
    if (rc == MQ_OK && refits && a.level > 0)
        spread = quantile_spread(m, judges, est, a.level, opt->level);
    else if (rc == MQ_OK && refits)
        spread = refit_spread(m, judges, est, w, a.above, a.threshold, opt->level);
    double sigma = NAN, moved = 0; /* the local error, and the answer's width it makes */
    if (rc == MQ_OK && refits)
        rc = mq_surrogate_local_error(mq_result_surrogate(res), 0, 1, &a.threshold, &sigma, err);
    if (rc == MQ_OK && sigma > 0) {
        double z = mq_germ_quantile(MQ_GERM_NORMAL, 0.5 + opt->level / 2);
        moved = a.level > 0 ? 2 * z * sigma
                            : fabs(share_beyond(m, y, w, a.above, a.threshold + z * sigma) -
                                   share_beyond(m, y, w, a.above, a.threshold - z * sigma));
    }
    if (rc == MQ_OK) {
        for (long j = 0; own && j < m; j++)
            sd[j] = sqrt(sd[j]);
        if (refits)
            refit_moments(m, judges, est, sigma > 0 ? sigma : 0, y, sd);
        for (long j = 0; !own && !refits && j < m; j++)
            sd[j] = 1; /* beyond: the fit's distance from the threshold */
        *min_u = learning(m, y, sd, a.threshold, U);
    }
    if (rc == MQ_OK && !beyond &&
        (own ? *min_u >= MQ_REFINE_CERTAIN_U : hypot(spread, moved) <= noise)) {
        *settled = 1;
    } else if (rc == MQ_OK) {
        *nchosen = choose_batch(d, m, xi, U, k, chosen);
        *settled = *nchosen == 0; /* no draw left whose side is uncertain */
    }
    free(est);
    free(U);
    free(sd);
    free(w);
    free(y);
    free(xi);
    if (res)
        mq_result_free(res);
    mq_study_free(one);
    return rc;
}

/* The refinement of r's output o towards aim a (mq_result_refine). */
static mq_errcode refine(mq_result *r, const mq_model *model, const mq_plan *plan, int o, aim a,
                         const mq_draw_options *opt, const mq_refine_options *ref,
                         mq_result **out, mq_refine_report *report, mq_error *err)
{
    *out = NULL;
    memset(report, 0, sizeof *report);
    report->min_u = NAN;
    mq_surrogate *given = mq_result_surrogate(r);
    mq_study *study = mq_result_study(r);
    if (!given)
        return mq_error_set(err, MQ_ERR_INVALID, "refine: expected a surrogate result, got "
                            "Monte Carlo (its probability is its samples')");
    if (mq_study_need_samples(study, "refine", err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (mq_study_weights(study))
        return mq_error_set(err, MQ_ERR_INVALID, "refine: expected a sampling design, got a "
                            "quadrature (its nodes take no chosen point)");
    if (o < 0 || o >= mq_study_outputs(study))
        return mq_error_set(err, MQ_ERR_INVALID, "output: expected 0 to %d, got %d",
                            mq_study_outputs(study) - 1, o);
    if (ref->budget < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "refine: expected a budget of at least 1 run, "
                            "got %d", ref->budget);
    if (ref->batch < 0 || ref->judges < 0 || (ref->judges > 0 && ref->judges < 10))
        return mq_error_set(err, MQ_ERR_INVALID, "batch, judges: expected a batch >= 0 and "
                            "judges 0 or >= 10, got %d and %d", ref->batch, ref->judges);
    int batch = ref->batch ? ref->batch : MQ_REFINE_BATCH;
    int judges = ref->judges ? ref->judges : MQ_REFINE_JUDGES;
    int d = mq_study_dim(study);
    mq_engine *e = mq_learning_engine(model, study, plan, err);
    if (!e)
        return err->code;
    double *chosen = malloc(sizeof(double) * (size_t)batch * (size_t)(d > 0 ? d : 1));
    mq_study *cur = mq_study_retain(study);
    mq_errcode rc = chosen ? MQ_OK : mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    report->status = MQ_REFINE_BUDGET;
    while (rc == MQ_OK) {
        int settled, k = batch < ref->budget - report->runs ? batch : ref->budget - report->runs;
        rc = judge(given, cur, o, a, opt, judges, k > 0 ? k : 1, &settled, chosen, &k,
                   &report->min_u, &report->variance, err);
        report->steps++;
        if (rc != MQ_OK)
            break;
        if (settled) {
            report->status = MQ_REFINE_SETTLED;
            break;
        }
        if (report->runs >= ref->budget)
            break;
        mq_study *next = NULL;
        mq_engine_report rep;
        rc = mq_learning_run(e, cur, d, k, chosen, &next, &rep, err);
        if (rc != MQ_OK)
            break;
        mq_study_free(cur);
        cur = next;
        report->runs += k;
        if (rep.status == MQ_ENSEMBLE_INTERRUPTED) {
            report->status = MQ_REFINE_INTERRUPTED;
            break;
        }
    }
    mq_engine_close(e);
    free(chosen);
    if (rc == MQ_OK && report->runs > 0) { /* with none added, r stands */
        mq_surrogate *fit = mq_surrogate_fit(mq_surrogate_method(given),
                                             mq_surrogate_options(given), cur, err);
        *out = fit ? mq_result_new(cur, fit, err) : NULL;
        if (!*out) {
            if (fit)
                mq_surrogate_free(fit);
            rc = err->code;
        }
    }
    mq_study_free(cur);
    return rc;
}

mq_errcode mq_result_refine(mq_result *r, const mq_model *model, const mq_plan *plan, int o,
                            int above, double threshold, const mq_draw_options *opt,
                            const mq_refine_options *ref, mq_result **out,
                            mq_refine_report *report, mq_error *err)
{
    aim a = { above != 0, threshold, 0 };
    return refine(r, model, plan, o, a, opt, ref, out, report, err);
}

mq_errcode mq_result_refine_quantile(mq_result *r, const mq_model *model, const mq_plan *plan,
                                     int o, double level, const mq_draw_options *opt,
                                     const mq_refine_options *ref, mq_result **out,
                                     mq_refine_report *report, mq_error *err)
{
    *out = NULL;
    memset(report, 0, sizeof *report);
    if (!(level > 0 && level < 1))
        return mq_error_set(err, MQ_ERR_INVALID, "refine: expected a quantile's level in "
                            "(0, 1), got %g", level);
    aim a = { level > 0.5, NAN, level };
    return refine(r, model, plan, o, a, opt, ref, out, report, err);
}
