/*
 * sparse_pce.c - sparse polynomial chaos expansions (DESIGN section 6):
 * terms chosen from a candidate basis by the host's sparse regression
 * (LARS, OMP, or all of them by least squares), the degree adaptive, whole
 * trajectories compressed.
 *
 * Candidates: the basis of degree max_order with the hyperbolic truncation
 * q and at most `interaction` inputs in a term; the candidates of degree p
 * are its terms of q-norm at most p.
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
 * are used (the modes of a series below). A degree whose folds would
 * hold fewer samples than its terms and one is not tried, but the first.
 *
 * Series (series = "modes"): the n x T matrix of a channel's samples over
 * its T times, centred by its mean over the samples mu(t) and scaled by
 * their standard deviation sd(t) (so that the quiet start of a mission
 * counts as much as its lively end: its modes are then simple and fitted
 * well, instead of being the small remainder of the late ones), is
 * factored by its SVD, Yc = U S V'. The leading modes that leave at most
 * `compression` of the total sum(S^2) out are kept; the scores z_i = S_i
 * U_i of each are fitted, and the series at time t is mu(t) + sd(t)
 * sum_i V_ti z_i(xi), so its coefficients are mu(t) e_0 + sd(t) sum_i V_ti
 * c_i on the union of the modes' terms: means, variances (with every cross
 * term between modes: var(t) = sd(t)^2 sum_ij V_ti V_tj sum_k c_ik c_jk)
 * and Sobol indices follow from them exactly (the host's, from the
 * expansion). The leave-one-out error at t
 * is the mean square of the recombined residuals, sum_i V_ti r_i (r_i mode
 * i's leave-one-out residuals, corrected) plus the part of the modes left
 * out, over the variance of the samples at t. A time at which every sample
 * is the same (but for rounding: is_constant) is that constant. series =
 * "times" fits every time
 * by itself; scalars (metrics) are always fitted by themselves.
 *
 * Transform (transform = "uniform"): every germ xi with a density enters
 * the basis as u = 2 F(xi) - 1, F its own CDF (erf(xi / sqrt 2) for a
 * normal one), uniform on [-1, 1] under xi's law, through Legendre
 * polynomials: bounded where no sample is, where Hermite polynomials of
 * high degree swing, and orthonormal under the inputs' own measure, so
 * that the moments and Sobol indices from the coefficients stay exact.
 * A uniform germ is its own u; an empirical or tabulated one, whose
 * values (or ends) are atoms that no CDF spreads uniformly, keeps its own
 * polynomials, bounded already.
 *
 * The series and the scalars are fitted as tasks on the host's worker
 * threads (parallel_for), each writing only its own group.
 */
#include <math.h>
#include <stdio.h>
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

const mq_param sparse_options[SP_OPTIONS] = {
    { "min_order", MQ_INTEGER, 1, 1, NULL, 0, 0, 30, 0, "", NULL,
      "lowest degree of the candidate basis tried" },
    { "max_order", MQ_INTEGER, 1, 5, NULL, 0, 1, 30, 0, "", NULL,
      "highest degree tried: the degree rises while the corrected leave-one-out error falls" },
    { "q", MQ_NUMBER, 1, 1, NULL, 0, 0, 1, MQ_MIN_OPEN, "", NULL,
      "q of the hyperbolic truncation of the candidates (1: total degree)" },
    { "interaction", MQ_INTEGER, 1, 0, NULL, 0, 0, 1000, 0, "", NULL,
      "the most inputs in one candidate term (0: no limit)" },
    { "series", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "modes|times",
      "a channel over time: fitted by the SVD modes of its samples (modes) or time by time" },
    { "compression", MQ_NUMBER, 1, 1e-8, NULL, 0, 0, 1, MQ_MAX_OPEN, "", NULL,
      "share of a channel's variance the modes left out may hold (0: keep every mode)" },
    { "transform", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "none|uniform",
      "polynomials of each input's own germ (none), or Legendre polynomials of u = 2 F(xi) - 1, "
      "each germ with a density mapped to a uniform one by its CDF F (uniform)" },
};

/* ---- the fitted surrogate ------------------------------------------------ */

void sparse_destroy(void *self)
{
    sparse *s = self;
    for (int g = 0; g < s->ngroups; g++) {
        free(s->groups[g].col);
        free(s->groups[g].alpha);
        free(s->groups[g].coef);
    }
    free(s->groups);
    free(s->group_of);
    free(s->loo);
    free(s->germs);
    if (s->basis)
        s->host->basis_free(s->basis);
    free(s);
}

/* Whether input k enters the basis mapped: a germ other than the uniform
 * one whose basis germ is uniform. */
static int mapped(const sparse *s, int k)
{
    return s->germs[s->d + k] == MQ_GERM_UNIFORM && s->germs[k] != MQ_GERM_UNIFORM;
}

/* The basis's variables at germ point xi into u (d values): xi itself, or
 * for a mapped germ 2 F(xi) - 1, uniform on [-1, 1] under xi's law (the
 * normal's in closed form, erf(xi / sqrt 2)). */
static void basis_point(const sparse *s, const double *xi, double *u)
{
    for (int k = 0; k < s->d; k++) {
        mq_germ g = s->germs[k];
        u[k] = !mapped(s, k)          ? xi[k]
               : g == MQ_GERM_NORMAL ? erf(xi[k] / sqrt(2.0))
                                     : 2 * s->host->germ_cdf(g, xi[k]) - 1;
    }
}

/* The germ of the basis for an input of germ g: g itself, or with
 * transform the uniform germ when g has a density (a host before
 * germ_continuous maps the normal germ alone). */
static mq_germ basis_germ(const mq_host *host, int transform, mq_germ g)
{
    if (!transform || g == MQ_GERM_UNIFORM)
        return g;
    if (g == MQ_GERM_NORMAL)
        return MQ_GERM_UNIFORM;
    int density = MQ_HAS(mq_host, host, germ_continuous) && host->germ_continuous(g);
    return density ? MQ_GERM_UNIFORM : g;
}

/* The germs of s (d set, transform read) for inputs of the given germs:
 * theirs, then the basis's. 0, or -1 when out of memory. */
int set_germs(sparse *s, const mq_germ *germs)
{
    s->germs = malloc(sizeof(mq_germ) * (size_t)(2 * s->d));
    if (!s->germs)
        return -1;
    for (int k = 0; k < s->d; k++) {
        s->germs[k] = germs[k];
        s->germs[s->d + k] = basis_germ(s->host, s->transform, germs[k]);
    }
    return 0;
}

/* The names of the saved transforms (saved_transform). */
static const char *const transform_names[3] = { "none", "uniform (normal germs)",
                                                "uniform (every germ with a density)" };

/* The transform as saved: 0 none, 1 the normal germs alone mapped (as
 * every saved surrogate before the others were), 2 a germ of a family
 * mapped too. */
static int saved_transform(const sparse *s)
{
    int families = 0;
    for (int k = 0; k < s->d; k++)
        families |= mapped(s, k) && s->germs[k] != MQ_GERM_NORMAL;
    return !s->transform ? 0 : families ? 2 : 1;
}

/* Every candidate at germ point xi into psi; u holds d values of room. */
void candidates_at(const sparse *s, const double *xi, double *u, double *psi)
{
    basis_point(s, xi, u);
    s->host->basis_eval(s->basis, u, psi);
}

void sparse_eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    const sparse *s = self;
    double *psi = malloc(sizeof(double) * (size_t)(s->P + s->d));
    for (int i = 0; i < n; i++) {
        if (psi)
            candidates_at(s, xi + (size_t)i * (size_t)s->d, psi + s->P, psi);
        for (int j = 0; j < nk; j++) {
            int k = k0 + j;
            const group *g = &s->groups[s->group_of[k]];
            const double *c = g->coef + (size_t)(k - g->first) * (size_t)g->nterms;
            double v = psi ? 0 : NAN;
            for (int u = 0; psi && u < g->nterms; u++)
                v += c[u] * psi[g->col[u]];
            out[(size_t)j * (size_t)n + (size_t)i] = v;
        }
    }
    free(psi);
}

/* Output k's group and coefficients. */
static const group *output(const sparse *s, int k, const double **c)
{
    const group *g = &s->groups[s->group_of[k]];
    *c = g->coef + (size_t)(k - g->first) * (size_t)g->nterms;
    return g;
}

double sparse_validation(void *self, int k)
{
    const sparse *s = self;
    return s->loo[k];
}

int sparse_modes(void *self, int k)
{
    const double *c;
    return output(self, k, &c)->modes;
}

int sparse_expansion(void *self, int k, const int **degrees, const double **coefficients)
{
    const group *g = output(self, k, coefficients);
    *degrees = g->alpha;
    return g->nterms;
}

/* ---- fitting one target -------------------------------------------------- */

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

/* Fit z (n values) with the degree adaptive; 0, or -1 with f->err. */
static int fit_target(const fitter *f, const double *z, target *out)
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

/* ---- groups ------------------------------------------------------------------ */

/* Give group g the union of the terms of the fits t (m of them, in
 * candidate columns, the constant always among them), with room for
 * count x nterms coefficients, zeroed; pos (P ints) maps a column to its
 * place. 0, or -1 when out of memory. */
int group_terms(const sparse *s, group *g, const target *t, int m, int count, int *pos)
{
    for (int j = 0; j < s->P; j++)
        pos[j] = -1;
    pos[0] = 0;
    for (int i = 0; i < m; i++)
        for (int u = 0; u < t[i].nterms; u++)
            pos[t[i].terms[u]] = 0;
    g->nterms = 0;
    for (int j = 0; j < s->P; j++)
        if (pos[j] >= 0)
            pos[j] = g->nterms++;
    g->count = count;
    g->col = malloc(sizeof(int) * (size_t)g->nterms);
    g->alpha = malloc(sizeof(int) * (size_t)g->nterms * (size_t)s->d);
    g->coef = calloc((size_t)count * (size_t)g->nterms, sizeof(double));
    if (!g->col || !g->alpha || !g->coef)
        return -1;
    for (int j = 0; j < s->P; j++)
        if (pos[j] >= 0) {
            g->col[pos[j]] = j;
            memcpy(g->alpha + (size_t)pos[j] * (size_t)s->d, s->host->basis_term(s->basis, j),
                   sizeof(int) * (size_t)s->d);
        }
    for (int i = 0; i < m; i++)
        if (t[i].degree > g->degree)
            g->degree = t[i].degree;
    return 0;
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

/* Output k (column k of y) fitted by itself into group g. */
static int fit_output(const fitter *f, sparse *s, const double *y, int k, int g, int *pos)
{
    target t;
    if (target_init(&t, f->n, f->P) != 0)
        return f->host->error(f->err, f->errlen, "out of memory for a fit of %d terms", f->P);
    group *gr = &s->groups[g];
    gr->first = k;
    int rc = fit_target(f, y + (size_t)k * (size_t)f->n, &t);
    if (rc == 0 && group_terms(s, gr, &t, 1, 1, pos) != 0)
        rc = f->host->error(f->err, f->errlen, "out of memory for output %d", k + 1);
    if (rc == 0) {
        for (int u = 0; u < t.nterms; u++)
            gr->coef[pos[t.terms[u]]] = t.coef[u];
        s->group_of[k] = g;
        s->loo[k] = t.loo;
    }
    target_free(&t);
    return rc;
}

/* The number of leading modes, of the r singular values sv, that leave at
 * most eps of their total square out. */
static int modes_kept(int r, const double *sv, double eps)
{
    double total = 0, rest = 0;
    for (int i = 0; i < r; i++)
        total += sv[i] * sv[i];
    if (!(total > 0))
        return 0;
    int m = r;
    for (; m > 0; m--) {
        rest += sv[m - 1] * sv[m - 1];
        if (rest > eps * total)
            break;
    }
    return m;
}

void modes_free(modes *md)
{
    free(md->mu);
    free(md->sd);
    free(md->Yc);
    free(md->sv);
    free(md->U);
    free(md->Vt);
    memset(md, 0, sizeof *md);
}

int modes_of(const fitter *f, const double *Y, int T, double eps, modes *md)
{
    const mq_host *host = f->host;
    int n = f->n, r = n < T ? n : T;
    memset(md, 0, sizeof *md);
    md->T = T;
    md->r = r;
    md->mu = malloc(sizeof(double) * (size_t)T);
    md->sd = malloc(sizeof(double) * (size_t)T);
    md->Yc = malloc(sizeof(double) * (size_t)n * (size_t)T);
    double *work = malloc(sizeof(double) * (size_t)n * (size_t)T);
    md->sv = malloc(sizeof(double) * (size_t)r);
    md->U = malloc(sizeof(double) * (size_t)n * (size_t)r);
    md->Vt = malloc(sizeof(double) * (size_t)r * (size_t)T);
    if (!md->mu || !md->sd || !md->Yc || !work || !md->sv || !md->U || !md->Vt) {
        free(work);
        modes_free(md);
        return host->error(f->err, f->errlen, "out of memory for the modes of %d x %d outputs",
                           n, T);
    }
    for (int k = 0; k < T; k++) {
        const double *y = Y + (size_t)k * (size_t)n;
        double *yc = md->Yc + (size_t)k * (size_t)n, mean = 0, sq = 0;
        for (int i = 0; i < n; i++)
            mean += y[i];
        md->mu[k] = mean / n;
        for (int i = 0; i < n; i++) {
            yc[i] = y[i] - md->mu[k];
            sq += yc[i] * yc[i];
        }
        md->sd[k] = is_constant(n, y) ? 0 : sqrt(sq / n);
        for (int i = 0; i < n; i++)
            yc[i] = md->sd[k] > 0 ? yc[i] / md->sd[k] : 0;
    }
    memcpy(work, md->Yc, sizeof(double) * (size_t)n * (size_t)T);
    int rc = host->svd(n, T, work, md->sv, md->U, md->Vt, f->err, f->errlen);
    free(work);
    if (rc != 0) {
        modes_free(md);
        return -1;
    }
    md->m = modes_kept(r, md->sv, eps);
    return 0;
}

void mode_values(const modes *md, int n, int i, double *z)
{
    for (int l = 0; l < n; l++)
        z[l] = md->sv[i] * md->U[(size_t)i * (size_t)n + (size_t)l];
}

int modes_group(const fitter *f, sparse *s, const double *Y, int first, const modes *md,
                const target *t, group *g, int *pos)
{
    int n = f->n, T = md->T, r = md->r, m = md->m;
    g->first = first;
    g->modes = m;
    if (group_terms(s, g, t, m, T, pos) != 0)
        return f->host->error(f->err, f->errlen, "out of memory for %d outputs", T);
    for (int k = 0; k < T; k++) {
        double *c = g->coef + (size_t)k * (size_t)g->nterms;
        const double *y = Y + (size_t)k * (size_t)n, *yc = md->Yc + (size_t)k * (size_t)n;
        s->group_of[first + k] = (int)(g - s->groups);
        if (is_constant(n, y)) { /* exactly that constant, without rounding */
            c[0] = y[0];
            s->loo[first + k] = 0;
            continue;
        }
        c[0] = md->mu[k];
        for (int i = 0; i < m; i++) {
            double phi = md->sd[k] * md->Vt[(size_t)k * r + i];
            for (int u = 0; u < t[i].nterms; u++)
                c[pos[t[i].terms[u]]] += phi * t[i].coef[u];
        }
        /* residual of sample l: Yc - sum_i V_ki (S_i U_li - r_li) */
        double sq = 0, var = 0;
        for (int l = 0; l < n; l++) {
            double e = yc[l];
            for (int i = 0; i < m; i++)
                e -= md->Vt[(size_t)k * r + i] * (md->sv[i] * md->U[(size_t)i * n + l] - t[i].res[l]);
            sq += e * e;
            var += yc[l] * yc[l];
        }
        s->loo[first + k] = sq / var;
    }
    return 0;
}

/* Series block Y (n x T, column-major) of outputs first.. fitted by its
 * SVD modes into group g. */
static int fit_modes(const fitter *f, sparse *s, const double *Y, int first, int T, double eps,
                     group *g, int *pos)
{
    modes md;
    if (modes_of(f, Y, T, eps, &md) != 0)
        return -1;
    int n = f->n, rc = -1;
    double *z = malloc(sizeof(double) * (size_t)n);
    target *t = calloc((size_t)(md.m > 0 ? md.m : 1), sizeof(target));
    if (!z || !t) {
        f->host->error(f->err, f->errlen, "out of memory for the modes of %d x %d outputs", n, T);
        goto done;
    }
    for (int i = 0; i < md.m; i++) {
        mode_values(&md, n, i, z);
        if (target_init(&t[i], n, f->P) != 0) {
            f->host->error(f->err, f->errlen, "out of memory for mode %d", i + 1);
            goto done;
        }
        if (fit_target(f, z, &t[i]) != 0)
            goto done;
    }
    rc = modes_group(f, s, Y, first, &md, t, g, pos);
done:
    for (int i = 0; t && i < md.m; i++)
        target_free(&t[i]);
    free(t);
    free(z);
    modes_free(&md);
    return rc;
}

/* ---- the fits as tasks ---------------------------------------------------------- */

/* The fit's tasks, one per group: a series by its modes (the first
 * `series` groups), or an output by itself, run by the host's
 * parallel_for. Each writes its own group and outputs, so the fit is the
 * same on any number of threads; the error kept is that of the first task
 * that fails, in task order. */
typedef struct {
    const fitter *f;
    sparse *s;
    const mq_fit_data *data;
    int series, T;
    double compression;
} work;

/* Task t of the work ctx, with a fitter of its own whose errors go to err. */
static int do_task(void *ctx, int t, char *err, size_t errlen)
{
    const work *w = ctx;
    fitter f = *w->f;
    f.err = err;
    f.errlen = errlen;
    int *pos = malloc(sizeof(int) * (size_t)f.P), n = w->data->n, rc;
    if (!pos)
        return f.host->error(err, errlen, "out of memory for a fit of %d terms", f.P);
    if (t < w->series)
        rc = fit_modes(&f, w->s, w->data->y + (size_t)t * (size_t)w->T * (size_t)n, t * w->T,
                       w->T, w->compression, &w->s->groups[t], pos);
    else /* the output of a group of its own */
        rc = fit_output(&f, w->s, w->data->y, w->series * w->T + (t - w->series), t, pos);
    free(pos);
    return rc;
}

/* ---- candidates, plan and fit ------------------------------------------------ */

/* The q-norm degree of each term of basis b: the least p whose basis
 * holds it (the basis's own test, sum_k alpha_k^q <= (p + 1e-12)^q). */
static void term_orders(const mq_host *host, const mq_basis *b, int P, int d, double q,
                        int top, int *order)
{
    for (int j = 0; j < P; j++) {
        const int *alpha = host->basis_term(b, j);
        double cost = 0;
        for (int k = 0; k < d; k++)
            cost += pow(alpha[k], q);
        int p = 0;
        while (p < top && cost > pow(p + 1e-12, q))
            p++;
        order[j] = p;
    }
}

/* The columns of f in order of their terms' q-norm degree (basis order
 * within a degree), and how many candidates each degree has. */
int order_columns(fitter *f, const mq_basis *b, int d, double q)
{
    int *order = malloc(sizeof(int) * (size_t)f->P);
    f->term = malloc(sizeof(int) * (size_t)f->P);
    f->ncand = calloc((size_t)f->max_order + 1, sizeof(int));
    if (!order || !f->term || !f->ncand) {
        free(order);
        return -1;
    }
    term_orders(f->host, b, f->P, d, q, f->max_order, order);
    int at = 0;
    for (int p = 0; p <= f->max_order; p++) {
        for (int j = 0; j < f->P; j++)
            if (order[j] == p)
                f->term[at++] = j;
        f->ncand[p] = at - 1; /* every column but the constant's */
    }
    free(order);
    return 0;
}

void fitter_free(fitter *f)
{
    free(f->term);
    free(f->ncand);
    free(f->A);
    if (f->design)
        f->host->sparse_free(f->design);
    f->term = NULL;
    f->ncand = NULL;
    f->A = NULL;
    f->design = NULL;
}

/* The options' orders, checked: min_order <= max_order. */
static int read_orders(const mq_host *host, const mq_value *options, int *lo, int *hi, char *err,
                       size_t errlen)
{
    *lo = (int)options[SP_MIN_ORDER].v[0];
    *hi = (int)options[SP_MAX_ORDER].v[0];
    if (*lo > *hi)
        return host->error(err, errlen, "min_order: expected at most max_order = %d, got %d",
                           *hi, *lo);
    return 0;
}

/* The candidates of degree at most `order` (the option `field`), q-norm q
 * and at most `interaction` inputs in a term: the host's basis, whose
 * errors name the option as the user gave it rather than the engine's
 * "order". */
static mq_basis *candidates(const mq_host *host, const mq_germ *germs, int d, int order,
                            const char *field, double q, int interaction, char *err,
                            size_t errlen)
{
    mq_basis *b = host->basis_new_limited(germs, d, order, q, interaction, err, errlen);
    if (!b && strncmp(err, "order: ", 7) == 0) {
        char why[MQ_ERRMSG_SIZE];
        snprintf(why, sizeof why, "%s", err + 7);
        snprintf(err, errlen, "%s: %s", field, why);
    }
    return b;
}

/* How the method chooses its terms: the selector its descriptor carries. */
static mq_selector selector_of(const mq_component *component)
{
    return *(const mq_selector *)component->data;
}

/* The least number of samples for the options. */
static int sparse_plan(const mq_component *component, const mq_value *options,
                       const mq_fit_data *data, mq_fit_plan *out, char *err, size_t errlen)
{
    mq_selector how = selector_of(component);
    const mq_host *host = data->host;
    int lo, hi;
    if (read_orders(host, options, &lo, &hi, err, errlen) != 0)
        return -1;
    mq_basis *b = candidates(host, data->germs, data->d, how == MQ_SELECT_ALL ? lo : hi,
                             how == MQ_SELECT_ALL ? "min_order" : "max_order",
                             options[SP_Q].v[0], (int)options[SP_INTERACTION].v[0], err,
                             errlen);
    if (!b)
        return -1;
    int P = host->basis_size(b);
    host->basis_free(b);
    if (how == MQ_SELECT_ALL) {
        out->min_samples = P + 1;
        snprintf(out->what, sizeof out->what, "%d terms of order %d in %d inputs, and one more",
                 P, lo, data->d);
    } else {
        out->min_samples = 2 * (data->d + 1) > 10 ? 2 * (data->d + 1) : 10;
        snprintf(out->what, sizeof out->what, "sparse choice among %d candidates of order "
                 "%d in %d inputs", P, hi, data->d);
    }
    return 0;
}

/* The number of groups of a fit: one per scalar, and per series one (modes)
 * or one per time. */
int count_groups(const mq_fit_data *data, int by_modes)
{
    int series = MQ_HAS(mq_fit_data, data, ntimes) ? data->nseries : 0;
    int T = series > 0 ? data->ntimes : 0;
    return by_modes ? data->nout - series * T + series : data->nout;
}

sparse *sparse_prepare(const mq_fit_data *data, const fitter *how, int transform, double q,
                       int interaction, int by_modes, fitter *f)
{
    const mq_host *host = data->host;
    int n = data->n, d = data->d;
    *f = *how;
    f->n = n;
    sparse *s = calloc(1, sizeof *s);
    if (!s) {
        host->error(f->err, f->errlen, "out of memory");
        return NULL;
    }
    s->host = host;
    s->d = d;
    s->nout = data->nout;
    s->transform = transform;
    double *psi = NULL;
    if (set_germs(s, data->germs) != 0) {
        host->error(f->err, f->errlen, "out of memory");
        goto fail;
    }
    s->basis = candidates(host, s->germs + d, d, f->max_order, "max_order", q, interaction,
                          f->err, f->errlen);
    if (!s->basis)
        goto fail;
    s->P = f->P = host->basis_size(s->basis);
    s->ngroups = count_groups(data, by_modes);
    s->groups = calloc((size_t)s->ngroups, sizeof(group));
    s->group_of = malloc(sizeof(int) * (size_t)data->nout);
    s->loo = malloc(sizeof(double) * (size_t)data->nout);
    f->A = malloc(sizeof(double) * (size_t)n * (size_t)s->P);
    psi = malloc(sizeof(double) * (size_t)(s->P + d));
    if (!s->groups || !s->group_of || !s->loo || !f->A || !psi ||
        order_columns(f, s->basis, d, q) != 0) {
        host->error(f->err, f->errlen, "out of memory for %d outputs of %d candidate terms",
                    data->nout, s->P);
        goto fail;
    }
    for (int k = 0; k < data->nout; k++)
        s->group_of[k] = -1;
    for (int i = 0; i < n; i++) {
        candidates_at(s, data->xi + (size_t)i * (size_t)d, psi + s->P, psi);
        for (int j = 0; j < s->P; j++)
            f->A[(size_t)j * (size_t)n + (size_t)i] = psi[f->term[j]];
    }
    free(psi);
    psi = NULL;
    if (!(f->design = host->sparse_new(n, s->P, f->A, f->err, f->errlen)))
        goto fail;
    return s;
fail:
    free(psi);
    fitter_free(f);
    sparse_destroy(s);
    return NULL;
}

static void *sparse_fit(const mq_component *component, const mq_value *options,
                        const mq_fit_data *data, mq_fit_report *report, char *err,
                        size_t errlen)
{
    (void)report;
    const mq_host *host = data->host;
    int series = MQ_HAS(mq_fit_data, data, ntimes) ? data->nseries : 0;
    int T = series > 0 ? data->ntimes : 0;
    int by_modes = options[SP_SERIES].v[0] == 0 && series > 0;
    fitter how = { .host = host, .how = selector_of(component), .err = err, .errlen = errlen };
    if (read_orders(host, options, &how.min_order, &how.max_order, err, errlen) != 0)
        return NULL;
    if (data->n < 3) {
        host->error(err, errlen, "samples: expected at least 3 for a sparse fit, got %d",
                    data->n);
        return NULL;
    }
    fitter f;
    sparse *s = sparse_prepare(data, &how, options[SP_TRANSFORM].v[0] == 1, options[SP_Q].v[0],
                               (int)options[SP_INTERACTION].v[0], by_modes, &f);
    if (!s)
        return NULL;
    work w = { &f, s, data, by_modes ? series : 0, T, options[SP_COMPRESSION].v[0] };
    int rc = host->parallel_for(s->ngroups, do_task, &w, err, errlen);
    fitter_free(&f);
    if (rc != 0) {
        sparse_destroy(s);
        return NULL;
    }
    return s;
}

/* ---- saved bytes ------------------------------------------------------------- */

static const char save_tag[16] = "mavuq-sparse 1\n";

/* The doubles of s's bytes after the tag, into v when not NULL; returns
 * how many. Layout: d, nout, P, the number of groups fitted, transform
 * (saved_transform); the nout leave-one-out errors; per group fitted:
 * first, count, modes, degree, nterms, the nterms columns, the count x
 * nterms coefficients. A group without terms (of an output another
 * surrogate holds, in auto's sets) is left out. */
static size_t save_values(const sparse *s, double *v)
{
    size_t at = 0;
    int fitted = 0;
    for (int g = 0; g < s->ngroups; g++)
        fitted += s->groups[g].nterms > 0;
#define PUT(x) (v ? (void)(v[at] = (double)(x)) : (void)0, at++)
    PUT(s->d);
    PUT(s->nout);
    PUT(s->P);
    PUT(fitted);
    PUT(saved_transform(s));
    for (int k = 0; k < s->nout; k++)
        PUT(s->loo[k]);
    for (int g = 0; g < s->ngroups; g++) {
        const group *gr = &s->groups[g];
        if (gr->nterms == 0)
            continue;
        PUT(gr->first);
        PUT(gr->count);
        PUT(gr->modes);
        PUT(gr->degree);
        PUT(gr->nterms);
        for (int u = 0; u < gr->nterms; u++)
            PUT(gr->col[u]);
        for (size_t c = 0; c < (size_t)gr->count * (size_t)gr->nterms; c++)
            PUT(gr->coef[c]);
    }
#undef PUT
    return at;
}

size_t sparse_save(void *self, void *buf, size_t cap)
{
    size_t count = save_values(self, NULL), len = sizeof save_tag + count * sizeof(double);
    if (!buf || cap < len)
        return len;
    double *v = malloc(sizeof(double) * count);
    if (!v)
        return 0;
    save_values(self, v);
    memcpy(buf, save_tag, sizeof save_tag);
    memcpy((char *)buf + sizeof save_tag, v, sizeof(double) * count);
    free(v);
    return len;
}

double read_real(reader *r)
{
    if (r->at < r->count)
        return r->v[r->at++];
    r->bad = 1;
    return NAN;
}

int read_int(reader *r, double lo, double hi)
{
    double x = read_real(r);
    if (!(x >= lo && x <= hi && x == floor(x)))
        r->bad = 1;
    return r->bad ? 0 : (int)x;
}

/* Rebuild the groups of s (basis made) from r; 0, or -1. */
static int load_groups(sparse *s, reader *r)
{
    int d = s->d;
    for (int k = 0; k < s->nout && !r->bad; k++)
        s->loo[k] = read_real(r);
    for (int g = 0; g < s->ngroups && !r->bad; g++) {
        group *gr = &s->groups[g];
        gr->first = read_int(r, 0, s->nout - 1);
        gr->count = read_int(r, 1, s->nout - gr->first);
        gr->modes = read_int(r, 0, 1e9);
        gr->degree = read_int(r, 0, 30);
        gr->nterms = read_int(r, 1, s->P);
        if (r->bad || r->count - r->at < (size_t)gr->nterms * (size_t)(1 + gr->count))
            return -1;
        gr->col = malloc(sizeof(int) * (size_t)gr->nterms);
        gr->alpha = malloc(sizeof(int) * (size_t)gr->nterms * (size_t)d);
        gr->coef = malloc(sizeof(double) * (size_t)gr->count * (size_t)gr->nterms);
        if (!gr->col || !gr->alpha || !gr->coef)
            return -1;
        for (int u = 0; u < gr->nterms; u++) {
            gr->col[u] = read_int(r, 0, s->P - 1);
            memcpy(gr->alpha + (size_t)u * (size_t)d, s->host->basis_term(s->basis, gr->col[u]),
                   sizeof(int) * (size_t)d);
        }
        memcpy(gr->coef, r->v + r->at, sizeof(double) * (size_t)gr->count * (size_t)gr->nterms);
        r->at += (size_t)gr->count * (size_t)gr->nterms;
        for (int k = gr->first; k < gr->first + gr->count; k++)
            s->group_of[k] = g;
    }
    return r->bad || r->at != r->count ? -1 : 0;
}

sparse *sparse_from_bytes(const mq_fit_data *data, int transform, double q, int max_order,
                          int interaction, int every_output, const void *buf, size_t len,
                          char *err, size_t errlen)
{
    const mq_host *host = data->host;
    size_t head = sizeof save_tag, count = len > head ? (len - head) / sizeof(double) : 0;
    if (len < head + 5 * sizeof(double) || (len - head) % sizeof(double) != 0 ||
        memcmp(buf, save_tag, head) != 0) {
        host->error(err, errlen, "bytes: expected a saved sparse PCE (tag \"mavuq-sparse 1\"), "
                    "got %zu bytes of something else", len);
        return NULL;
    }
    double *v = malloc(sizeof(double) * count);
    sparse *s = calloc(1, sizeof *s);
    if (!v || !s) {
        free(v);
        free(s);
        host->error(err, errlen, "out of memory");
        return NULL;
    }
    memcpy(v, (const char *)buf + head, sizeof(double) * count);
    reader r = { v, 0, count, 0 };
    int d = read_int(&r, 1, 1e6), nout = read_int(&r, 1, 1e9), P = read_int(&r, 1, 1e9);
    int ngroups = read_int(&r, 1, 1e9), saved = read_int(&r, 0, 2);
    s->host = host;
    s->d = data->d;
    s->nout = nout;
    s->transform = transform;
    if (set_germs(s, data->germs) != 0) {
        host->error(err, errlen, "out of memory");
        goto fail;
    }
    int want_transform = saved_transform(s);
    if (r.bad || d != data->d || nout != data->nout || saved != want_transform) {
        host->error(err, errlen, "bytes: expected a sparse PCE of %d outputs in %d inputs with "
                    "transform %s, got %d outputs in %d inputs with transform %s", data->nout,
                    data->d, transform_names[want_transform], nout, d,
                    transform_names[saved]);
        goto fail;
    }
    s->groups = calloc((size_t)ngroups, sizeof(group));
    s->group_of = malloc(sizeof(int) * (size_t)nout);
    s->loo = malloc(sizeof(double) * (size_t)nout);
    if (!s->groups || !s->group_of || !s->loo) {
        host->error(err, errlen, "out of memory");
        goto fail;
    }
    s->ngroups = ngroups;
    s->basis = candidates(host, s->germs + d, d, max_order, "max_order", q, interaction, err,
                          errlen);
    if (!s->basis)
        goto fail;
    s->P = host->basis_size(s->basis);
    if (s->P != P) {
        host->error(err, errlen, "bytes: expected candidates of %d terms (the options'), got "
                    "%d", s->P, P);
        goto fail;
    }
    for (int k = 0; k < nout; k++)
        s->group_of[k] = -1;
    int rc = load_groups(s, &r);
    for (int k = 0; rc == 0 && every_output && k < nout; k++)
        rc = s->group_of[k] < 0 ? -1 : 0;
    if (rc != 0) {
        host->error(err, errlen, "bytes: the groups of the saved sparse PCE are damaged or cut "
                    "(%zu bytes)", len);
        goto fail;
    }
    free(v);
    return s;
fail:
    free(v);
    sparse_destroy(s);
    return NULL;
}

static void *sparse_load(const mq_component *component, const mq_value *options,
                         const mq_fit_data *data, const void *buf, size_t len, char *err,
                         size_t errlen)
{
    (void)component;
    return sparse_from_bytes(data, options[SP_TRANSFORM].v[0] == 1, options[SP_Q].v[0],
                             (int)options[SP_MAX_ORDER].v[0],
                             (int)options[SP_INTERACTION].v[0], 1, buf, len, err, errlen);
}

const mq_surrogate_ops sparse_ops = {
    .size = sizeof sparse_ops,
    .family = "pce",
    .plan = sparse_plan,
    .fit = sparse_fit,
    .destroy = sparse_destroy,
    .eval = sparse_eval,
    .validation = sparse_validation,
    .expansion = sparse_expansion,
    .save = sparse_save,
    .load = sparse_load,
    .modes = sparse_modes,
};
