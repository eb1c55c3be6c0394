/*
 * auto_cv.c - the cross-validation of one target by the auto method
 * (auto.h): the error of a choice, which scores it, and the error reported
 * for the choice kept.
 *
 * The error of a choice (set, selector, degree p, number of terms K) for a
 * target z: the folds are the samples i mod F; the path of each fold's
 * other samples predicts the fold at every step (mq_path_request), so one
 * path per fold and degree gives the error of every K:
 *     cv(p, K) = sum over folds of |z_fold - prediction|^2 / (N var z).
 * For each set and selector the degree rises while min_K cv falls (two
 * degrees without a smaller one stop it); the choice's score is that
 * error or, when larger, the gap of its moments: a fit whose mean or
 * standard deviation, from its coefficients, lies farther from the
 * samples' than two standard errors of theirs is off by at least the
 * excess where no sample is, which cross-validation cannot see
 * (E (f - z)^2 >= (E f - E z)^2 + (sd f - sd z)^2). The gap counts only
 * where the samples are draws of the inputs' law (mq_fit_data's drawn):
 * chosen points' moments estimate nothing.
 *
 * The error reported is not the score that chose: the smallest of many
 * cross-validated errors is optimistic, and the folds' fits, on fewer
 * samples, are not the fit on all. Each target's error is that of
 * sparse_target.c, the corrected leave-one-out error of the kept terms on
 * every sample corrected by the square root of the optimism the folds
 * show (their held-out error over their own corrected errors at the kept
 * degree and number of terms); or the moment gap when larger. On the
 * borehole function (bench/error_ratio.lua, 100 seeds) it lies within a
 * factor 3 of the error on 10^4 new points for 92 and 93 seeds at N = 100
 * and 200; the cross-validated error with the bias estimate of Tibshirani
 * and Tibshirani (2009) did for 71 and 86. The held-out residuals of the
 * choice, scaled to it, stand for the leave-one-out ones in a series'
 * error at each time.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "auto.h"

/* Degrees in a row without a smaller error before the degree stops. */
enum { DEGREE_PATIENCE = 2 };
/* The most terms a cross-validated path may reach (its held-out
 * predictions take a column per step for every sample). */
enum { MOST_STEPS = 500 };

static const mq_selector SELECTORS[NSELECTORS] = { MQ_SELECT_LARS, MQ_SELECT_OMP };

void trial_free(trial *t)
{
    target_free(&t->t);
    memset(t, 0, sizeof *t);
}

int trial_init(trial *t, int n, int P)
{
    memset(t, 0, sizeof *t);
    if (target_init(&t->t, n, P) != 0) {
        trial_free(t);
        return -1;
    }
    t->cv = INFINITY;
    return 0;
}

/* The cross-validation of selector `how` on set c for target z: the best
 * degree and number of terms into *out (degree, K, cv, t.res). 0, or -1
 * with err. */
static int cross_validate(const cset *c, mq_selector how, const double *z, trial *out,
                          char *err, size_t errlen)
{
    const fitter *f = &c->f;
    const mq_host *host = f->host;
    int n = f->n, F = c->folds, P = f->P, smallest = n;
    for (int k = 0; k < F; k++)
        smallest = n - c->nheld[k] < smallest ? n - c->nheld[k] : smallest;
    double var = variance_of(n, z);
    int room_most = smallest / 2 > 1 ? smallest / 2 : 1, maxh = 0;
    room_most = room_most < MOST_STEPS ? room_most : MOST_STEPS;
    for (int k = 0; k < F; k++)
        maxh = c->nheld[k] > maxh ? c->nheld[k] : maxh;
    double *pred = malloc(sizeof(double) * (size_t)maxh * (size_t)room_most);
    double *ztrain = malloc(sizeof(double) * (size_t)n), *coef = malloc(sizeof(double) * P);
    double *sq = malloc(sizeof(double) * (size_t)room_most);
    double *resid = malloc(sizeof(double) * (size_t)n * (size_t)room_most);
    int *terms = malloc(sizeof(int) * (size_t)P), rc = 0, worse = 0;
    if (!pred || !ztrain || !coef || !sq || !resid || !terms)
        rc = host->error(err, errlen, "out of memory for the cross-validation of %d samples", n);
    for (int p = 1; rc == 0 && p <= f->max_order; p++) {
        int ncand = f->ncand[p];
        if (p > 1 && ncand == f->ncand[p - 1])
            continue;
        int room = ncand + 1 < room_most ? ncand + 1 : room_most;
        for (int K = 0; K < room; K++)
            sq[K] = 0;
        for (int k = 0; k < F && rc == 0; k++) {
            int m = 0, h = c->nheld[k];
            for (int i = 0; i < n; i++)
                if (i % F != k)
                    ztrain[m++] = z[i];
            mq_path_request req = { 0, h, c->held[k], room, pred };
            double loo;
            if (host->sparse_select_path(c->train[k], how, ncand, NULL, ztrain, &req, terms, coef,
                                         NULL, &loo, err, errlen) < 0) {
                rc = -1;
                break;
            }
            for (int K = 0; K < room; K++) {
                double s = 0;
                for (int i = k, l = 0; i < n; i += F, l++) {
                    double e = z[i] - pred[(size_t)K * (size_t)h + (size_t)l];
                    resid[(size_t)K * (size_t)n + (size_t)i] = e;
                    s += e * e;
                }
                sq[K] += s;
            }
        }
        if (rc != 0)
            break;
        int best = 0;
        double best_cv = INFINITY;
        for (int K = 0; K < room; K++) {
            double cv = var > 0 ? sq[K] / (n * var) : 0;
            if (cv < best_cv) {
                best_cv = cv;
                best = K;
            }
        }
        if (best_cv < out->cv) {
            out->degree = p;
            out->K = best + 1;
            out->cv = best_cv;
            memcpy(out->t.res, resid + (size_t)best * (size_t)n, sizeof(double) * (size_t)n);
            worse = 0;
        } else if (++worse >= DEGREE_PATIENCE) {
            break;
        }
        if (best_cv == 0)
            break;
    }
    free(pred);
    free(ztrain);
    free(coef);
    free(sq);
    free(resid);
    free(terms);
    return rc;
}

/* The gap of the moments of a fit of z (coefficients c on orthonormal
 * terms, the constant first) beyond two standard errors of the samples',
 * relative to the variance of z. */
static double moment_gap(int n, const double *z, int nterms, const double *c)
{
    if (is_constant(n, z))
        return 0;
    double mean = 0, m2 = 0, m4 = 0, fit = 0;
    for (int i = 0; i < n; i++)
        mean += z[i] / n;
    for (int i = 0; i < n; i++) {
        double e = (z[i] - mean) * (z[i] - mean);
        m2 += e / n;
        m4 += e * e / n;
    }
    if (!(m2 > 0))
        return 0;
    for (int u = 1; u < nterms; u++)
        fit += c[u] * c[u];
    double sd = sqrt(m2), kurtosis = m4 / (m2 * m2);
    double se_mean = sd / sqrt(n), se_sd = sd * sqrt(fmax(kurtosis - 1, 0) / (4.0 * n));
    double dm = fmax(fabs(c[0] - mean) - 2 * se_mean, 0);
    double ds = fmax(fabs(sqrt(fit) - sd) - 2 * se_sd, 0);
    return (dm * dm + ds * ds) / m2;
}

/* Target z fitted on every sample of f by selector how's path over the
 * candidates of degree p, kept at K terms, into t (its terms those of the
 * basis); 0, or -1 with err. */
static int path_kept(const fitter *f, int how, int p, int K, const double *z, target *t,
                     char *err, size_t errlen)
{
    mq_path_request req = { K, 0, NULL, 0, NULL };
    double loo;
    int nt = f->host->sparse_select_path(f->design, SELECTORS[how], f->ncand[p], NULL, z, &req,
                                         t->terms, t->coef, NULL, &loo, err, errlen);
    if (nt < 0)
        return -1;
    t->nterms = nt;
    t->degree = p;
    t->loo = loo;
    for (int u = 0; u < nt; u++)
        t->terms[u] = f->term[t->terms[u]];
    return 0;
}

/* The terms of trial t fitted on every sample (the path kept at its K),
 * its moment gap; 0, or -1 with err. */
static int fit_kept(const cset *c, const double *z, trial *t, char *err, size_t errlen)
{
    if (path_kept(&c->f, t->how, t->degree, t->K, z, &t->t, err, errlen) != 0)
        return -1;
    t->gap = c->drawn ? moment_gap(c->f.n, z, t->t.nterms, t->t.coef) : 0;
    return 0;
}

/* The best choice of selector how on set c for z, fitted: 0, or -1. */
int choose_on(const cset *c, int set, int how, const double *z, trial *t, char *err,
                     size_t errlen)
{
    t->set = set;
    t->how = how;
    t->cv = INFINITY;
    if (cross_validate(c, SELECTORS[how], z, t, err, errlen) != 0)
        return -1;
    return fit_kept(c, z, t, err, errlen);
}

/* Trial t's reported error (see the top of the file) and its held-out
 * residuals scaled to it, for target z on set c: its folds' paths kept at
 * its degree and number of terms give their own corrected errors. 0, or
 * -1 with err. */
int report_error(const cset *c, const double *z, trial *t, char *err, size_t errlen)
{
    const fitter *f = &c->f;
    int n = f->n, F = c->folds, rc = 0;
    double *ztrain = malloc(sizeof(double) * (size_t)n), fold_loo = 0;
    double *coef = malloc(sizeof(double) * (size_t)f->P);
    int *terms = malloc(sizeof(int) * (size_t)f->P);
    if (!ztrain || !coef || !terms)
        rc = f->host->error(err, errlen, "out of memory for the error of %d samples", n);
    for (int k = 0; k < F && rc == 0; k++) {
        int m = 0;
        for (int i = 0; i < n; i++)
            if (i % F != k)
                ztrain[m++] = z[i];
        mq_path_request req = { t->K, 0, NULL, 0, NULL };
        double loo;
        if (f->host->sparse_select_path(c->train[k], SELECTORS[t->how], f->ncand[t->degree], NULL,
                                        ztrain, &req, terms, coef, NULL, &loo, err, errlen) < 0)
            rc = -1;
        else
            fold_loo += loo * variance_of(m, ztrain) * c->nheld[k] / n;
    }
    double var = variance_of(n, z);
    if (rc == 0) {
        /* the folds' errors are relative to their own samples' variance */
        fold_loo = var > 0 ? fold_loo / var : 0;
        t->error = fmax(corrected_error(t->t.loo, t->cv, fold_loo), t->gap);
        scale_residuals(n, t->t.res, t->cv, t->error);
        t->t.loo = t->error;
    }
    free(ztrain);
    free(coef);
    free(terms);
    return rc;
}
