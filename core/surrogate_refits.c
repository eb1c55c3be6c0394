/*
 * surrogate_refits.c - a fitted surrogate's method refitted on the host's
 * threads: to resamplings of its done samples (the bootstrap of its
 * moments, Sobol indices and statistics of its draws) and without each
 * fold of them (held-out residuals), each refit by the method's refit op
 * when it has one, its answers checked as the fit's are.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "blas_threads.h"
#include "bootstrap.h"
#include "parallel.h"
#include "surrogate_struct.h"

/* What the replicates of a bootstrap share: the done samples, the output
 * k, and where each writes its estimates (est, nv columns of `replicates`)
 * and the code of its error (codes); for a statistic of draws, the n germ
 * points xi its refits are evaluated at and the statistic (NULL: the
 * moments and Sobol indices of the refits). */
typedef struct {
    const mq_surrogate *s;
    const fit_input *all;
    int k, replicates, nv;
    uint64_t seed;
    double *est;
    mq_errcode *codes;
    long n;
    const double *xi;
    mq_draws_statistic statistic;
    const void *ctx;
} bootstrap_work;

/* The mean, variance and Sobol indices of output 0 of self, a refit of
 * s's method to output k, into v (2 + 2d values): by the method's own ops,
 * else from the refit's expansion (checked as a fit's); checked as the
 * fit's answers are. */
static mq_errcode refit_answers(const mq_surrogate *s, void *self, int k, double *v,
                                mq_error *err)
{
    int d = s->d;
    mq_expansion e = { -1, d, NULL, NULL, NULL, NULL };
    mq_errcode rc = MQ_OK;
    int (*expansion)(void *, int, const int **, const double **) = OP(s, expansion);
    if (!OP(s, moments) || !OP(s, sobol)) { /* the fit's answers came from its expansion */
        e.P = expansion(self, 0, &e.degrees, &e.coefficients);
        rc = e.P == -1 ? mq_surrogate_refuse(s, k, "no expansion (-1) of a refit",
                                             "an expansion, as of the fit", err)
                       : mq_surrogate_check_expansion(s, k, e.P, e.degrees, e.coefficients, err);
    }
    for (int m = 0; m < 2 + 2 * d; m++)
        v[m] = NAN; /* refused unless written */
    if (rc == MQ_OK) {
        mq_surrogate_exact_moments(s, self, 0, &e, &v[0], &v[1]);
        mq_surrogate_exact_sobol(s, self, 0, &e, v + 2, v + 2 + d);
        rc = mq_surrogate_check_moments(s, k, &v[0], &v[1], err);
    }
    return rc == MQ_OK ? mq_surrogate_check_indices(s, k, v + 2, v + 2 + d, err) : rc;
}

/* The statistic w asks of self, a refit of s's method to output k, into
 * v: its values at w's draws, checked as the fit's are, reduced. */
static mq_errcode refit_draws(const bootstrap_work *w, void *self, double *v, mq_error *err)
{
    const mq_surrogate *s = w->s;
    double *y = malloc(sizeof(double) * (size_t)(w->n > 0 ? w->n : 1));
    if (!y)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %ld draws", w->n);
    s->ops->eval(self, (int)w->n, w->xi, 0, 1, y);
    mq_errcode rc = mq_surrogate_check_values(s, (int)w->n, w->xi, w->k, 1, y, err);
    if (rc == MQ_OK)
        w->statistic(w->ctx, y, w->n, v);
    free(y);
    return rc;
}

/* Replicate b of the bootstrap ctx (a body of mq_parallel_for): the
 * method refitted to a resampling of the done samples, its answers (or
 * the statistic of its draws) written to its place; 0, or -1 with msg. */
static int replicate(void *ctx, int b, char *msg, size_t len)
{
    const bootstrap_work *w = ctx;
    const mq_surrogate *s = w->s;
    int n = w->all->data.n, d = s->d;
    fit_input one = *w->all;
    one.xi = malloc(sizeof(double) * (size_t)n * (size_t)(d > 0 ? d : 1));
    one.y = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    double *v = malloc(sizeof(double) * (size_t)w->nv);
    mq_error err;
    mq_errcode rc = !one.xi || !one.y || !v ? mq_error_set(&err, MQ_ERR_NOMEM, "out of memory")
                                            : MQ_OK;
    const double *y = w->all->y + (size_t)w->k * (size_t)n;
    for (int j = 0; rc == MQ_OK && j < n; j++) { /* row j: a done sample drawn at random */
        int r = mq_bootstrap_row(w->seed, b, j, n);
        memcpy(one.xi + (size_t)j * (size_t)d, w->all->xi + (size_t)r * (size_t)d,
               sizeof(double) * (size_t)d);
        one.y[j] = y[r];
    }
    one.data.xi = one.xi;
    one.data.y = one.y;
    one.data.nout = 1;
    one.data.nseries = one.data.ntimes = 0;
    mq_fit_report report = { sizeof report, NAN, "" };
    void *self = rc == MQ_OK ? mq_surrogate_fit_with(s, w->k, &one, &report, &err) : NULL;
    int refused = rc == MQ_OK && !self;
    if (refused)
        rc = MQ_ERR_INVALID;
    if (self) {
        rc = w->statistic ? refit_draws(w, self, v, &err) : refit_answers(s, self, w->k, v, &err);
        void (*destroy)(void *) = OP(s, destroy);
        if (destroy)
            destroy(self);
    }
    if (refused && w->statistic) { /* left out: NAN estimates */
        for (int m = 0; m < w->nv; m++)
            v[m] = NAN;
        rc = MQ_OK;
    }
    for (int m = 0; rc == MQ_OK && m < w->nv; m++)
        w->est[(size_t)m * (size_t)w->replicates + (size_t)b] = v[m];
    w->codes[b] = rc;
    if (rc != MQ_OK)
        snprintf(msg, len, "%s", err.msg);
    free(one.xi);
    free(one.y);
    free(v);
    return rc == MQ_OK ? 0 : -1;
}

/* The replicates of w (its s, k, replicates, nv, seed and what each
 * answers) refitted on the host's threads, each writing its estimates to
 * w->est (nv x replicates, allocated here: freed by the caller, also on
 * an error). Refused for a method without moments to refit and for a
 * quadrature. */
static mq_errcode run_replicates(bootstrap_work *w, mq_error *err)
{
    const mq_surrogate *s = w->s;
    w->est = NULL;
    if (!w->statistic && (!OP(s, moments) || !OP(s, sobol)) && !s->terms)
        return mq_error_set(err, MQ_ERR_INVALID, "bootstrap: method '%s' gives no moments and "
                            "Sobol indices to refit, of its own or from an expansion",
                            s->method->name);
    if (mq_study_weights(s->study))
        return mq_error_set(err, MQ_ERR_INVALID, "bootstrap: a quadrature's nodes cannot be "
                            "resampled (fit a sampling design)");
    fit_input all;
    mq_errcode rc = mq_fit_input_make(s->study, NULL, &all, err);
    if (rc != MQ_OK)
        return rc;
    w->all = &all;
    w->est = malloc(sizeof(double) * (size_t)w->replicates * (size_t)w->nv);
    w->codes = calloc((size_t)w->replicates, sizeof *w->codes);
    if (!w->est || !w->codes)
        rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    char msg[MQ_ERRMSG_SIZE];
    mq_blas_serial_begin();
    if (rc == MQ_OK && mq_parallel_for(w->replicates, replicate, w, msg, sizeof msg) != 0) {
        int b = 0; /* the first replicate that failed, whose message msg is */
        while (b < w->replicates && w->codes[b] == MQ_OK)
            b++;
        rc = mq_error_set(err, b < w->replicates ? w->codes[b] : MQ_ERR_INVALID, "%s", msg);
    }
    mq_blas_serial_end();
    free(w->codes);
    mq_fit_input_free(&all);
    return rc;
}

mq_errcode mq_surrogate_bootstrap(mq_surrogate *s, int k, int replicates, double level,
                                  uint64_t seed, double *lo, double *hi, mq_error *err)
{
    mq_errcode rc = mq_bootstrap_check(replicates, level, err);
    if (rc != MQ_OK)
        return rc;
    int d = s->d, nv = 2 + 2 * d;
    bootstrap_work w = { .s = s, .k = k, .replicates = replicates, .nv = nv, .seed = seed };
    rc = run_replicates(&w, err);
    double *est = w.est, *v = malloc(sizeof(double) * (size_t)nv);
    if (rc == MQ_OK && !v)
        rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    /* the basic bootstrap, 2 theta - the replicates' upper and lower
     * quantiles: shares of the variance are sums of squared coefficients,
     * which the noise of a refit pushes up; the reflection takes that bias
     * out of the interval, which the percentiles alone would keep (an index
     * of 0 would never be covered). Clipped to the values each can take. */
    double q[2] = { (1 - level) / 2, (1 + level) / 2 }, bounds[2], theta[2];
    double *index = v; /* the fitted indices, first then total */
    if (rc == MQ_OK)
        rc = mq_surrogate_moments(s, k, &theta[0], &theta[1], err);
    if (rc == MQ_OK)
        rc = mq_surrogate_sobol(s, k, index + 2, index + 2 + d, err);
    for (int m = 0; rc == MQ_OK && m < nv; m++) {
        double at = m < 2 ? theta[m] : index[m];
        mq_sample_quantiles(est + (size_t)m * (size_t)replicates, replicates, 2, q, bounds);
        lo[m] = 2 * at - bounds[1];
        hi[m] = 2 * at - bounds[0];
        if (m >= 1) { /* a variance or an index: at least 0; an index at most 1 */
            lo[m] = fmax(lo[m], 0);
            hi[m] = fmax(hi[m], 0);
        }
        if (m >= 2) {
            lo[m] = fmin(lo[m], 1);
            hi[m] = fmin(hi[m], 1);
        }
    }
    free(est);
    free(v);
    return rc;
}

mq_errcode mq_surrogate_replicate_draws(mq_surrogate *s, int k, int replicates, uint64_t seed,
                                        long n, const double *xi, int nv,
                                        mq_draws_statistic statistic, const void *ctx,
                                        double **est, mq_error *err)
{
    bootstrap_work w = { .s = s, .k = k, .replicates = replicates, .nv = nv, .seed = seed,
                         .n = n, .xi = xi, .statistic = statistic, .ctx = ctx };
    mq_errcode rc = run_replicates(&w, err);
    *est = w.est;
    return rc;
}

/* What the folds of a held-out estimate share: the done samples, output
 * k, the residuals each writes and the code of its error. */
typedef struct {
    const mq_surrogate *s;
    const fit_input *all;
    int k, folds;
    double *res;
    mq_errcode *codes;
} held_work;

/* The fold of done sample j of n: contiguous blocks, so that the runs a
 * refinement added, in the order of its batches, are held out a block of
 * batches at a time (their neighbours, chosen beside them, held out with
 * them); a design's own points are in no order that blocks would bias. */
static int fold_of(int j, int n, int folds)
{
    return (int)((long)j * folds / n);
}

/* Fold f of ctx (a body of mq_parallel_for): the method refitted to the
 * done samples outside fold f, predicting fold f into their residuals
 * (NAN when the method refused the refit); 0, or -1 with msg. */
static int held_out_fold(void *ctx, int f, char *msg, size_t len)
{
    const held_work *w = ctx;
    const mq_surrogate *s = w->s;
    int n = w->all->data.n, d = s->d, m = 0, h = 0;
    const double *y = w->all->y + (size_t)w->k * (size_t)n;
    fit_input one = *w->all;
    size_t rows = (size_t)(n > 0 ? n : 1) * (size_t)(d > 0 ? d : 1);
    one.xi = malloc(sizeof(double) * rows);
    one.y = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    double *held = malloc(sizeof(double) * rows), *pred = malloc(sizeof(double) * (size_t)n);
    mq_error err;
    mq_errcode rc = !one.xi || !one.y || !held || !pred
                        ? mq_error_set(&err, MQ_ERR_NOMEM, "out of memory")
                        : MQ_OK;
    for (int j = 0; rc == MQ_OK && j < n; j++) {
        const double *x = w->all->xi + (size_t)j * (size_t)d;
        if (fold_of(j, n, w->folds) != f) {
            memcpy(one.xi + (size_t)m * (size_t)d, x, sizeof(double) * (size_t)d);
            one.y[m++] = y[j];
        } else {
            memcpy(held + (size_t)h++ * (size_t)d, x, sizeof(double) * (size_t)d);
        }
    }
    one.data.n = m;
    one.data.xi = one.xi;
    one.data.y = one.y;
    one.data.nout = 1;
    one.data.nseries = one.data.ntimes = 0;
    mq_fit_report report = { sizeof report, NAN, "" };
    void *self = rc == MQ_OK && h > 0 ? mq_surrogate_fit_with(s, w->k, &one, &report, &err) : NULL;
    if (self) {
        s->ops->eval(self, h, held, 0, 1, pred);
        rc = mq_surrogate_check_values(s, h, held, w->k, 1, pred, &err);
        void (*destroy)(void *) = OP(s, destroy);
        if (destroy)
            destroy(self);
    }
    for (int j = 0, l = 0; rc == MQ_OK && j < n; j++)
        if (fold_of(j, n, w->folds) == f)
            w->res[j] = self ? y[j] - pred[l++] : NAN; /* a refit refused: left out */
    w->codes[f] = rc;
    if (rc != MQ_OK)
        snprintf(msg, len, "%s", err.msg);
    free(one.xi);
    free(one.y);
    free(held);
    free(pred);
    return rc == MQ_OK ? 0 : -1;
}

mq_errcode mq_surrogate_held_out(mq_surrogate *s, int k, int folds, double **y, double **res,
                                 int *n, mq_error *err)
{
    *y = *res = NULL;
    *n = 0;
    if (mq_study_weights(s->study))
        return mq_error_set(err, MQ_ERR_INVALID, "held out: a quadrature's nodes are no "
                            "sample to hold out");
    fit_input all;
    mq_errcode rc = mq_fit_input_make(s->study, NULL, &all, err);
    if (rc != MQ_OK)
        return rc;
    int m = all.data.n;
    held_work w = { s, &all, k, folds, malloc(sizeof(double) * (size_t)(m > 0 ? m : 1)),
                    calloc((size_t)folds, sizeof(mq_errcode)) };
    *y = malloc(sizeof(double) * (size_t)(m > 0 ? m : 1));
    if (!w.res || !w.codes || !*y)
        rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    char msg[MQ_ERRMSG_SIZE];
    mq_blas_serial_begin();
    if (rc == MQ_OK && mq_parallel_for(folds < m ? folds : m, held_out_fold, &w, msg,
                                       sizeof msg) != 0) {
        int f = 0; /* the first fold that failed, whose message msg is */
        while (f < folds && w.codes[f] == MQ_OK)
            f++;
        rc = mq_error_set(err, f < folds ? w.codes[f] : MQ_ERR_INVALID, "%s", msg);
    }
    mq_blas_serial_end();
    if (rc == MQ_OK)
        memcpy(*y, all.y + (size_t)k * (size_t)m, sizeof(double) * (size_t)m);
    free(w.codes);
    mq_fit_input_free(&all);
    *res = w.res;
    *n = rc == MQ_OK ? m : 0;
    return rc;
}
