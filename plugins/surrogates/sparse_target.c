/*
 * sparse_target.c - one target's sparse fit (sparse_pce.h): its terms
 * chosen among the candidates by the host's sparse regression, its degree
 * and its error.
 *
 * Degree adaptivity: each fit runs for p = min_order, min_order + 1, ...,
 * max_order and keeps the degree of the smallest error; it stops after
 * DEGREE_PATIENCE degrees in a row without a smaller one, or at an exact
 * fit.
 *
 * The error of a degree: the corrected leave-one-out error of its
 * selection while it keeps at most LOO_TRUSTED of the N samples' number in
 * terms. Beyond, that error was measured on the samples that chose the
 * terms and is optimistic (OMP on the borehole function, 8 inputs: K = 25
 * terms of N = 100 reported 0.23 to 0.9 of the error on 10^4 new points,
 * K = 50 of 200 0.27 to 0.74, K = N - 2 1e-4). The degree is then chosen
 * by CV_FOLDS-fold cross-validation of the whole selection, cv (sample i
 * in fold i mod CV_FOLDS, each fold predicted by the selector run anew on
 * the other samples: the path, its step and for ols its least squares
 * refitted without them), and cv over the folds' own corrected errors,
 * fold_loo, measures the selection's optimism. The error reported is
 *     loo * sqrt(cv / fold_loo)
 * (corrected_error): not the whole correction, as cv is the error of
 * fits on fewer samples, and where the terms nearly match the samples in
 * number each sample counts (OMP, borehole, N = 100, K near N / 2: the
 * fits on 9/10 of the samples were 3 to 30 times worse than the fit on
 * all). On the borehole function (bench/error_ratio.lua, 100 seeds) the
 * error so made lies within a factor 3 of the error on 10^4 new points
 * for 95 and 96 seeds at N = 100 and 200 by lars, 84 and 85 by omp; cv
 * did for 87 and 77, and 39 and 87; loo for 97 and 98, and 76 and 26.
 * ols selects nothing and reports cv. The held-out residuals, scaled to
 * the error reported, stand for the leave-one-out ones wherever these
 * are used (the modes of a series: sparse_groups.c). A degree whose
 * folds would hold fewer samples than its terms and one is not tried, but
 * the first.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sparse_pce.h"

/* Degrees in a row without a smaller error before the degree stops rising. */
enum { DEGREE_PATIENCE = 2 };
/* The folds of the cross-validation of a selection (fewer, one sample
 * each, below as many samples). */
enum { CV_FOLDS = 10 };
/* The most terms, as a share of the samples, whose corrected
 * leave-one-out error is taken as the error of a selection. */
static const double LOO_TRUSTED = 0.2;
/* Values that agree to within this share of their largest magnitude do
 * not vary: the host's rule (core/rounding.h), so that an output constant
 * but for rounding is that constant, its error 0. */
static const double ROUNDING = 1e-12;

void target_free(target *t)
{
    free(t->terms);
    free(t->coef);
    free(t->res);
}

int target_init(target *t, int n, int P)
{
    memset(t, 0, sizeof *t);
    t->terms = malloc(sizeof(int) * (size_t)P);
    t->coef = malloc(sizeof(double) * (size_t)P);
    t->res = malloc(sizeof(double) * (size_t)n);
    if (!t->terms || !t->coef || !t->res) {
        target_free(t);
        return -1;
    }
    return 0;
}

double variance_of(int n, const double *z)
{
    if (is_constant(n, z))
        return 0;
    double mean = 0, var = 0;
    for (int i = 0; i < n; i++)
        mean += z[i] / n;
    for (int i = 0; i < n; i++)
        var += (z[i] - mean) * (z[i] - mean);
    return var / n;
}

/* The number of folds of the cross-validation of n samples. */
static int folds_of(int n)
{
    return n < CV_FOLDS ? n : CV_FOLDS;
}

double corrected_error(double loo, double cv, double fold_loo)
{
    return loo >= 0 && fold_loo > 0 && cv > 0 ? loo * sqrt(cv / fold_loo) : cv;
}

void scale_residuals(int n, double *res, double cv, double error)
{
    double scale = cv > 0 ? sqrt(error / cv) : 0;
    for (int i = 0; i < n; i++)
        res[i] *= scale;
}

/* The residuals of the cross-validation of the selection among the first
 * ncand candidates for z (n values) into res, their mean square over the
 * variance of z into *error and the folds' own corrected errors, weighted
 * by their shares of the samples, into *fold_loo (see the top of the
 * file); 0, or -1 with f->err. */
static int cross_validate(const fitter *f, int ncand, const double *z, double *res,
                          double *error, double *fold_loo)
{
    *fold_loo = 0;
    const mq_host *host = f->host;
    int n = f->n, folds = folds_of(n), cols = ncand + 1, rc = 0;
    double *A = malloc(sizeof(double) * (size_t)n * (size_t)cols);
    double *y = malloc(sizeof(double) * (size_t)n), *coef = malloc(sizeof(double) * (size_t)cols);
    int *terms = malloc(sizeof(int) * (size_t)cols);
    if (!A || !y || !coef || !terms)
        rc = host->error(f->err, f->errlen, "out of memory for the cross-validation of %d "
                         "terms", cols);
    for (int k = 0; k < folds && rc == 0; k++) {
        int m = 0;
        for (int i = 0; i < n; i++)
            m += i % folds != k;
        for (int i = 0, r = 0; i < n; i++)
            if (i % folds != k) {
                for (int j = 0; j < cols; j++)
                    A[(size_t)j * (size_t)m + (size_t)r] = f->A[(size_t)j * (size_t)n + (size_t)i];
                y[r++] = z[i];
            }
        mq_sparse *design = host->sparse_new(m, cols, A, f->err, f->errlen);
        double loo;
        int nt = design ? host->sparse_select(design, f->how, ncand, NULL, y, terms, coef, NULL,
                                              &loo, f->err, f->errlen)
                        : -1;
        if (design)
            host->sparse_free(design);
        if (nt < 0) {
            rc = -1;
            break;
        }
        *fold_loo += loo * variance_of(m, y) * (n - m) / n; /* relative to var z below */
        for (int i = k; i < n; i += folds) {
            double v = 0;
            for (int u = 0; u < nt; u++)
                v += coef[u] * f->A[(size_t)terms[u] * (size_t)n + (size_t)i];
            res[i] = z[i] - v;
        }
    }
    if (rc == 0) {
        double var = variance_of(n, z), sq = 0;
        for (int i = 0; i < n; i++)
            sq += res[i] * res[i];
        *error = var > 0 ? sq / (n * var) : 0;
        *fold_loo = var > 0 ? *fold_loo / var : 0;
    }
    free(A);
    free(y);
    free(coef);
    free(terms);
    return rc;
}

/* Fit z (n values) with the degree adaptive into out (target_init'd, its
 * terms then those of the basis); 0, or -1 with f->err. */
int fit_target(const fitter *f, const double *z, target *out)
{
    target trial;
    if (target_init(&trial, f->n, f->P) != 0)
        return f->host->error(f->err, f->errlen, "out of memory for a fit of %d terms", f->P);
    double best = INFINITY;
    int found = 0, worse = 0, rc = 0, smallest_fold = f->n - (f->n + folds_of(f->n) - 1) /
                                                             folds_of(f->n);
    for (int p = f->min_order; p <= f->max_order; p++) {
        if (p > f->min_order && f->ncand[p] == f->ncand[p - 1])
            continue; /* no new candidate */
        if (f->how == MQ_SELECT_ALL && f->ncand[p] + 1 > f->n) {
            if (!found)
                rc = f->host->error(f->err, f->errlen, "samples: expected at least %d for "
                                    "the %d terms of order %d, got %d", f->ncand[p] + 1,
                                    f->ncand[p] + 1, p, f->n);
            break;
        }
        if (found && f->how == MQ_SELECT_ALL && f->ncand[p] + 1 > smallest_fold)
            break; /* its folds could not be fitted */
        double loo;
        int nt = f->host->sparse_select(f->design, f->how, f->ncand[p], NULL, z, trial.terms,
                                        trial.coef, trial.res, &loo, f->err, f->errlen);
        if (nt < 0) {
            rc = -1;
            break;
        }
        double score = loo; /* what chooses the degree; loo becomes what is reported */
        if (nt > LOO_TRUSTED * f->n && loo > 0 &&
            (f->how != MQ_SELECT_ALL || f->ncand[p] + 1 <= smallest_fold)) {
            double fold_loo;
            if (cross_validate(f, f->ncand[p], z, trial.res, &score, &fold_loo) != 0) {
                rc = -1;
                break;
            }
            /* least squares of every term select none: no optimism to correct */
            loo = f->how == MQ_SELECT_ALL ? score : corrected_error(loo, score, fold_loo);
            scale_residuals(f->n, trial.res, score, loo);
        }
        for (int u = 0; u < nt; u++)
            trial.terms[u] = f->term[trial.terms[u]];
        if (!found || score < best) {
            target swap = *out;
            *out = trial;
            trial = swap;
            out->nterms = nt;
            out->loo = loo;
            out->degree = p;
            best = score;
            found = 1;
            worse = 0;
        } else if (++worse >= DEGREE_PATIENCE) {
            break;
        }
        if (score == 0)
            break;
    }
    target_free(&trial);
    return rc;
}

int is_constant(int n, const double *y)
{
    double lo = INFINITY, hi = -INFINITY, big = 0;
    for (int i = 0; i < n; i++) {
        lo = y[i] < lo ? y[i] : lo;
        hi = y[i] > hi ? y[i] : hi;
        big = fabs(y[i]) > big ? fabs(y[i]) : big;
    }
    return n < 2 || hi - lo <= ROUNDING * big;
}
