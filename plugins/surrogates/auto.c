/*
 * auto.c - the surrogate method that chooses: a sparse polynomial chaos
 * expansion whose germ polynomials, q-norm, selector, degree and number of
 * terms come from K-fold cross-validation, per output (per mode of a
 * series), with nothing for the user to tune.
 *
 * Candidate sets: the inputs' own germ polynomials and, when some input
 * has a density and is not uniform, Legendre polynomials of u = 2 F(xi) - 1
 * (transform = "uniform" of lars and omp); each with q = 0.5, 0.75 and 1,
 * of degree up to max_order or the highest whose candidates stay within
 * max(CAP_LEAST, CAP_PER_SAMPLE N). Selectors: LARS and OMP, their paths
 * up to N/2 terms of the folds' samples, and MOST_STEPS.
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
 * A series chooses its set and selector once, by the variance-weighted
 * score of its leading modes (those holding LEADING_SHARE of the
 * variance, at most LEADING_MODES): the modes of one channel share their
 * polynomials, so that each time's expansion is one expansion. Every mode
 * then has its own degree and number of terms by its own cross-validation,
 * and its terms are fitted on every sample by the path kept at K terms.
 *
 * The error reported is not the score that chose: the smallest of many
 * cross-validated errors is optimistic, and the folds' fits, on fewer
 * samples, are not the fit on all. Each target's error is that of
 * sparse_pce.c, the corrected leave-one-out error of the kept terms on
 * every sample corrected by the square root of the optimism the folds
 * show (their held-out error over their own corrected errors at the kept
 * degree and number of terms); or the moment gap when larger. On the
 * borehole function (bench/error_ratio.lua, 100 seeds) it lies within a
 * factor 3 of the error on 10^4 new points for 92 and 93 seeds at N = 100
 * and 200; the cross-validated error with the bias estimate of Tibshirani
 * and Tibshirani (2009) did for 71 and 86. The held-out residuals of the
 * choice, scaled to it, stand for the leave-one-out ones in a series'
 * error at each time.
 *
 * The fit keeps one surrogate of sparse_pce.c per candidate set chosen by
 * some output; an output is evaluated and queried through its own.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sparse_pce.h"

enum { AUTO_MAX_ORDER, AUTO_SERIES, AUTO_COMPRESSION, AUTO_FOLDS, AUTO_OPTIONS };

/* The q-norms tried, the number of candidate sets at most (own germs and
 * uniform maps, each q). */
static const double QS[] = { 0.5, 0.75, 1 };
enum { NQ = sizeof QS / sizeof QS[0], MAX_SETS = 2 * NQ, NSELECTORS = 2 };
/* The most candidates of a set: max(CAP_LEAST, CAP_PER_SAMPLE N). */
enum { CAP_LEAST = 200, CAP_PER_SAMPLE = 5 };
/* Degrees in a row without a smaller error before the degree stops. */
enum { DEGREE_PATIENCE = 2 };
/* The most terms a cross-validated path may reach (its held-out
 * predictions take a column per step for every sample). */
enum { MOST_STEPS = 500 };
/* The leading modes of a series that choose its set and selector. */
enum { LEADING_MODES = 3 };
static const double LEADING_SHARE = 0.9;

static const mq_param auto_options[AUTO_OPTIONS] = {
    { "max_order", MQ_INTEGER, 1, 10, NULL, 0, 1, 30, 0, "", NULL,
      "highest degree tried (for each q-norm, up to the degree whose candidates stay within "
      "max(200, 5 N))" },
    { "series", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "modes|times",
      "a channel over time: fitted by the SVD modes of its samples (modes) or time by time" },
    { "compression", MQ_NUMBER, 1, 1e-8, NULL, 0, 0, 1, MQ_MAX_OPEN, "", NULL,
      "share of a channel's variance the modes left out may hold (0: keep every mode)" },
    { "folds", MQ_INTEGER, 1, 5, NULL, 0, 2, 20, 0, "", NULL,
      "folds of the cross-validation that chooses (samples i mod folds)" },
};

static const mq_selector SELECTORS[NSELECTORS] = { MQ_SELECT_LARS, MQ_SELECT_OMP };

/* A candidate set with its folds: the training samples' design and the
 * held-out rows of the design matrix of each. */
typedef struct {
    sparse *s;
    fitter f;
    int transform;     /* its polynomials: the germs' own (0) or of their uniform maps */
    double q;
    int drawn;         /* the samples are draws of the inputs' law: their moments count */
    int folds;
    mq_sparse **train; /* folds */
    double **held;     /* folds: nheld x P */
    int *nheld;        /* folds */
} cset;

/* What the fit chose for an output, which its refits keep: the
 * polynomials, q-norm and selector (with the highest degree its set
 * offered and the folds that chose). */
typedef struct {
    int transform, how, max_order, folds;
    double q;
} pick;

/* The fitted surrogate: the sets some output chose, and each output's,
 * with its pick. */
typedef struct {
    const mq_host *host;
    int nout, nsets;
    sparse *sub[MAX_SETS];
    int *owner; /* nout */
    pick *picks; /* nout */
} chosen;

/* What the fit shares with its tasks. */
typedef struct {
    const mq_fit_data *data;
    cset *sets;
    int nsets, series, T, folds;
    int P; /* the most candidates of a set */
    double compression;
    int *choice; /* per group: its set */
    pick *picks; /* per output */
} work;

/* One choice's fit of a target. */
typedef struct {
    int set, how, degree, K;
    double cv, gap, error;
    target t;           /* its terms fitted on every sample; t.res its held-out residuals */
} trial;

/* ---- the surrogate -------------------------------------------------------- */

static void auto_destroy(void *self)
{
    chosen *c = self;
    for (int j = 0; j < c->nsets; j++)
        if (c->sub[j])
            sparse_destroy(c->sub[j]);
    free(c->owner);
    free(c->picks);
    free(c);
}

static void auto_eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    const chosen *c = self;
    for (int j = 0; j < nk;) {
        int run = 1, owner = c->owner[k0 + j];
        while (j + run < nk && c->owner[k0 + j + run] == owner)
            run++;
        sparse_eval(c->sub[owner], n, xi, k0 + j, run, out + (size_t)j * (size_t)n);
        j += run;
    }
}

static double auto_validation(void *self, int k)
{
    const chosen *c = self;
    return sparse_validation(c->sub[c->owner[k]], k);
}

static int auto_modes(void *self, int k)
{
    const chosen *c = self;
    return sparse_modes(c->sub[c->owner[k]], k);
}

static int auto_expansion(void *self, int k, const int **degrees, const double **coefficients)
{
    const chosen *c = self;
    return sparse_expansion(c->sub[c->owner[k]], k, degrees, coefficients);
}

/* ---- candidate sets ---------------------------------------------------------- */

static void cset_free(cset *c)
{
    for (int k = 0; c->train && k < c->folds; k++)
        if (c->train[k])
            c->f.host->sparse_free(c->train[k]);
    for (int k = 0; c->held && k < c->folds; k++)
        free(c->held[k]);
    free(c->train);
    free(c->held);
    free(c->nheld);
    fitter_free(&c->f);
    if (c->s)
        sparse_destroy(c->s);
    memset(c, 0, sizeof *c);
}

/* The highest degree up to `most` whose basis of q-norm q stays within
 * cap candidates (at least 1). */
static int capped_degree(const mq_host *host, const mq_germ *germs, int d, double q, int most,
                         int cap)
{
    int p = 1;
    while (p < most) {
        char why[MQ_ERRMSG_SIZE];
        mq_basis *b = host->basis_new_limited(germs, d, p + 1, q, 0, why, sizeof why);
        int size = b ? host->basis_size(b) : cap + 1;
        if (b)
            host->basis_free(b);
        if (size > cap)
            break;
        p++;
    }
    return p;
}

/* Candidate set c: the candidates of the germs (own, or transform) at q
 * with its folds. 0, or -1 with how->err. */
static int cset_init(cset *c, const mq_fit_data *data, const fitter *how, int transform,
                     double q, int by_modes, int folds)
{
    const mq_host *host = data->host;
    int n = data->n;
    memset(c, 0, sizeof *c);
    c->s = sparse_prepare(data, how, transform, q, 0, by_modes, &c->f);
    if (!c->s)
        return -1;
    c->transform = transform;
    c->q = q;
    int P = c->f.P;
    c->drawn = MQ_HAS(mq_fit_data, data, drawn) && data->drawn;
    c->folds = folds;
    c->train = calloc((size_t)folds, sizeof *c->train);
    c->held = calloc((size_t)folds, sizeof *c->held);
    c->nheld = calloc((size_t)folds, sizeof *c->nheld);
    double *rows = malloc(sizeof(double) * (size_t)n * (size_t)P);
    if (!c->train || !c->held || !c->nheld || !rows) {
        free(rows);
        return host->error(how->err, how->errlen, "out of memory for %d folds of %d x %d",
                           folds, n, P);
    }
    for (int k = 0; k < folds; k++) {
        int m = 0, h = 0;
        for (int i = 0; i < n; i++)
            h += i % folds == k;
        m = n - h;
        c->nheld[k] = h;
        c->held[k] = malloc(sizeof(double) * (size_t)h * (size_t)P);
        if (!c->held[k])
            break;
        for (int j = 0; j < P; j++) {
            const double *a = c->f.A + (size_t)j * (size_t)n;
            for (int i = 0, r = 0, s = 0; i < n; i++)
                if (i % folds == k)
                    c->held[k][(size_t)j * (size_t)h + (size_t)s++] = a[i];
                else
                    rows[(size_t)j * (size_t)m + (size_t)r++] = a[i];
        }
        c->train[k] = host->sparse_new(m, P, rows, how->err, how->errlen);
        if (!c->train[k]) {
            free(rows);
            return -1;
        }
    }
    free(rows);
    for (int k = 0; k < folds; k++)
        if (!c->held[k])
            return host->error(how->err, how->errlen, "out of memory for the folds");
    return 0;
}

/* ---- cross-validation of one target ------------------------------------------------ */

static void trial_free(trial *t)
{
    target_free(&t->t);
    memset(t, 0, sizeof *t);
}

static int trial_init(trial *t, int n, int P)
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
static int choose_on(const cset *c, int set, int how, const double *z, trial *t, char *err,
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
static int report_error(const cset *c, const double *z, trial *t, char *err, size_t errlen)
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

/* ---- one group -------------------------------------------------------------------- */

/* The targets of a group: a series' modes, or one output's values. */
typedef struct {
    int count, leading;
    double *z;      /* count x n */
    double *weight; /* leading: shares of the leading modes' variance */
} targets;

/* The choice for the targets tg: every set and selector scored on the
 * leading targets, the best kept for all. The fits into t (count of
 * them), the set into *set. 0, or -1 with err. */
static int choose(const work *w, const targets *tg, trial *t, int *set, char *err,
                  size_t errlen)
{
    int n = w->data->n, rc = 0, best_set = 0, best_how = 0, P = w->P;
    trial *now = calloc((size_t)(tg->leading > 0 ? tg->leading : 1), sizeof(trial));
    if (!now)
        return w->data->host->error(err, errlen, "out of memory for a choice");
    for (int i = 0; i < tg->leading && rc == 0; i++)
        if (trial_init(&now[i], n, P) != 0 || trial_init(&t[i], n, P) != 0)
            rc = w->data->host->error(err, errlen, "out of memory for a choice");
    double best_score = INFINITY;
    for (int j = 0; j < w->nsets && rc == 0; j++)
        for (int h = 0; h < NSELECTORS && rc == 0; h++) {
            double score = 0;
            for (int i = 0; i < tg->leading && rc == 0; i++) {
                rc = choose_on(&w->sets[j], j, h, tg->z + (size_t)i * (size_t)n, &now[i], err,
                               errlen);
                score += tg->weight[i] * fmax(now[i].cv, now[i].gap);
            }
            if (rc == 0 && score < best_score) {
                best_score = score;
                best_set = j;
                best_how = h;
                for (int i = 0; i < tg->leading; i++) {
                    trial swap = t[i];
                    t[i] = now[i];
                    now[i] = swap;
                }
            }
        }
    for (int i = tg->leading; i < tg->count && rc == 0; i++) {
        if (trial_init(&t[i], n, P) != 0)
            rc = w->data->host->error(err, errlen, "out of memory for a choice");
        else
            rc = choose_on(&w->sets[best_set], best_set, best_how, tg->z + (size_t)i * (size_t)n,
                           &t[i], err, errlen);
    }
    for (int i = 0; i < tg->count && rc == 0; i++)
        rc = report_error(&w->sets[best_set], tg->z + (size_t)i * (size_t)n, &t[i], err, errlen);
    for (int i = 0; i < tg->leading; i++)
        trial_free(&now[i]);
    free(now);
    *set = best_set;
    return rc;
}

/* The leading targets of a series' modes and their weights. */
static void lead(const modes *md, targets *tg)
{
    double total = 0, held = 0;
    for (int i = 0; i < md->m; i++)
        total += md->sv[i] * md->sv[i];
    tg->leading = 0;
    while (tg->leading < md->m && tg->leading < LEADING_MODES &&
           (tg->leading == 0 || held < LEADING_SHARE * total)) {
        held += md->sv[tg->leading] * md->sv[tg->leading];
        tg->leading++;
    }
    for (int i = 0; i < tg->leading; i++)
        tg->weight[i] = md->sv[i] * md->sv[i] / held;
}

/* Output `first` of s, group g, the scalar fitted as fit: its terms and
 * coefficients, its error fit's; 0, or -1 when out of memory. */
static int keep_scalar(sparse *s, int g, int first, const target *fit, int *pos)
{
    group *gr = &s->groups[g];
    if (group_terms(s, gr, fit, 1, 1, pos) != 0)
        return -1;
    gr->first = first;
    for (int u = 0; u < fit->nterms; u++)
        gr->coef[pos[fit->terms[u]]] = fit->coef[u];
    s->group_of[first] = g;
    s->loo[first] = fit->loo;
    return 0;
}

/* Task g: group g's choice and fit into its set's surrogate. */
static int do_group(void *ctx, int g, char *err, size_t errlen)
{
    const work *w = ctx;
    const mq_fit_data *data = w->data;
    int n = data->n, rc = -1, set = 0;
    fitter f = w->sets[0].f;
    f.err = err;
    f.errlen = errlen;
    modes md = { 0 };
    targets tg = { 0 };
    trial *t = NULL;
    int *pos = NULL;
    const double *Y = NULL;
    int first;
    if (g < w->series) {
        first = g * w->T;
        Y = data->y + (size_t)first * (size_t)n;
        if (modes_of(&f, Y, w->T, w->compression, &md) != 0)
            return -1;
        tg.count = md.m;
    } else {
        first = w->series * w->T + (g - w->series);
        tg.count = 1;
    }
    tg.z = malloc(sizeof(double) * (size_t)n * (size_t)(tg.count > 0 ? tg.count : 1));
    tg.weight = malloc(sizeof(double) * LEADING_MODES);
    t = calloc((size_t)(tg.count > 0 ? tg.count : 1), sizeof(trial));
    pos = malloc(sizeof(int) * (size_t)w->P);
    if (!tg.z || !tg.weight || !t || !pos) {
        data->host->error(err, errlen, "out of memory for output %d", first + 1);
        goto done;
    }
    if (Y) {
        for (int i = 0; i < md.m; i++)
            mode_values(&md, n, i, tg.z + (size_t)i * (size_t)n);
        lead(&md, &tg);
    } else {
        memcpy(tg.z, data->y + (size_t)first * (size_t)n, sizeof(double) * (size_t)n);
        tg.leading = 1;
        tg.weight[0] = 1;
    }
    if (tg.count > 0 && choose(w, &tg, t, &set, err, errlen) != 0)
        goto done;
    cset *c = &w->sets[set];
    fitter fs = c->f;
    fs.err = err;
    fs.errlen = errlen;
    target *fits = malloc(sizeof(target) * (size_t)(tg.count > 0 ? tg.count : 1));
    if (!fits) {
        data->host->error(err, errlen, "out of memory for output %d", first + 1);
        goto done;
    }
    for (int i = 0; i < tg.count; i++)
        fits[i] = t[i].t;
    group *gr = &c->s->groups[g];
    if (Y)
        rc = modes_group(&fs, c->s, Y, first, &md, fits, gr, pos);
    else if ((rc = keep_scalar(c->s, g, first, &fits[0], pos)) != 0)
        data->host->error(err, errlen, "out of memory for output %d", first + 1);
    free(fits);
    w->choice[g] = set;
    /* a series' times keep its group's terms: their union over the modes */
    for (int k = first; rc == 0 && k < first + (Y ? w->T : 1); k++)
        w->picks[k] = (pick){ c->transform, t[0].how, c->f.max_order, w->folds, c->q };
done:
    for (int i = 0; t && i < tg.count; i++)
        trial_free(&t[i]);
    free(t);
    free(tg.z);
    free(tg.weight);
    free(pos);
    modes_free(&md);
    return rc;
}

/* ---- plan and fit ------------------------------------------------------------------------ */

static int auto_plan(const mq_component *component, const mq_value *options,
                     const mq_fit_data *data, mq_fit_plan *out, char *err, size_t errlen)
{
    (void)component;
    (void)err;
    (void)errlen;
    int folds = (int)options[AUTO_FOLDS].v[0], least = 2 * (data->d + 1);
    least = least > 2 * folds ? least : 2 * folds;
    out->min_samples = least > 10 ? least : 10;
    snprintf(out->what, sizeof out->what, "a sparse choice in %d inputs cross-validated in %d "
             "folds", data->d, folds);
    return 0;
}

static void *auto_fit(const mq_component *component, const mq_value *options,
                      const mq_fit_data *data, mq_fit_report *report, char *err, size_t errlen)
{
    (void)component;
    (void)report;
    const mq_host *host = data->host;
    int n = data->n, d = data->d, folds = (int)options[AUTO_FOLDS].v[0];
    int series = MQ_HAS(mq_fit_data, data, ntimes) ? data->nseries : 0;
    int T = series > 0 ? data->ntimes : 0;
    int by_modes = options[AUTO_SERIES].v[0] == 0 && series > 0;
    if (!MQ_HAS(mq_host, host, sparse_select_path)) {
        host->error(err, errlen, "auto: this host has no sparse_select_path (ABI 5.7)");
        return NULL;
    }
    if (n < 2 * folds) {
        host->error(err, errlen, "samples: expected at least %d for %d folds, got %d",
                    2 * folds, folds, n);
        return NULL;
    }
    chosen *out = calloc(1, sizeof *out);
    cset sets[MAX_SETS];
    memset(sets, 0, sizeof sets);
    int nsets = 0, cap = CAP_PER_SAMPLE * n > CAP_LEAST ? CAP_PER_SAMPLE * n : CAP_LEAST;
    int ngroups = count_groups(data, by_modes);
    int *choice = calloc((size_t)ngroups, sizeof(int));
    if (out)
        out->picks = calloc((size_t)(data->nout > 0 ? data->nout : 1), sizeof(pick));
    if (!out || !choice || !out->picks) {
        host->error(err, errlen, "out of memory");
        goto fail;
    }
    out->host = host;
    out->nout = data->nout;
    for (int transform = 0; transform <= 1; transform++)
        for (int qi = 0; qi < NQ; qi++) {
            fitter how = { .host = host, .min_order = 1, .err = err, .errlen = errlen };
            how.max_order = capped_degree(host, data->germs, d, QS[qi],
                                          (int)options[AUTO_MAX_ORDER].v[0], cap);
            if (cset_init(&sets[nsets], data, &how, transform, QS[qi], by_modes, folds) != 0) {
                cset_free(&sets[nsets]);
                goto fail;
            }
            int differs = 0;
            for (int k = 0; k < d; k++)
                differs |= sets[nsets].s->germs[d + k] != sets[nsets].s->germs[k];
            if (transform && !differs) { /* the same polynomials as the own germs' */
                cset_free(&sets[nsets]);
                break;
            }
            nsets++;
        }
    int widest = 0;
    for (int j = 0; j < nsets; j++)
        widest = sets[j].f.P > widest ? sets[j].f.P : widest;
    work w = { data, sets, nsets, by_modes ? series : 0, T, folds, widest,
               options[AUTO_COMPRESSION].v[0], choice, out->picks };
    if (host->parallel_for(ngroups, do_group, &w, err, errlen) != 0)
        goto fail;
    out->owner = malloc(sizeof(int) * (size_t)data->nout);
    if (!out->owner) {
        host->error(err, errlen, "out of memory");
        goto fail;
    }
    for (int j = 0; j < nsets; j++) {
        int used = 0;
        for (int g = 0; g < ngroups; g++)
            used |= choice[g] == j;
        if (used) {
            out->sub[out->nsets] = sets[j].s;
            sets[j].s = NULL;
            for (int k = 0; k < data->nout; k++)
                if (out->sub[out->nsets]->group_of[k] >= 0)
                    out->owner[k] = out->nsets;
            out->nsets++;
        }
        cset_free(&sets[j]);
    }
    free(choice);
    return out;
fail:
    for (int j = 0; j < MAX_SETS; j++)
        if (sets[j].s || sets[j].train)
            cset_free(&sets[j]);
    free(choice);
    if (out)
        auto_destroy(out);
    return NULL;
}

/* Output k of self refitted to data (one output) within its fit's
 * choice: the same polynomials, q-norm and selector, the degree and the
 * number of terms chosen anew by the same cross-validation, so that a
 * refit costs a twelfth of a fit or less. */
static void *auto_refit(void *self, int k, const mq_fit_data *data, mq_fit_report *report,
                        char *err, size_t errlen)
{
    (void)report;
    const chosen *c = self;
    const pick *pk = &c->picks[k];
    const mq_host *host = data->host;
    int n = data->n, F = pk->folds;
    fitter how = { .host = host, .min_order = 1, .max_order = pk->max_order, .err = err,
                   .errlen = errlen };
    cset set;
    trial t = { 0 };
    int rc = cset_init(&set, data, &how, pk->transform, pk->q, 0, F);
    chosen *out = rc == 0 ? calloc(1, sizeof *out) : NULL;
    int *pos = rc == 0 ? malloc(sizeof(int) * (size_t)set.s->P) : NULL;
    if (rc == 0 && (!out || !pos || trial_init(&t, n, set.f.P) != 0 ||
                    !(out->owner = calloc(1, sizeof(int))) ||
                    !(out->picks = malloc(sizeof(pick)))))
        rc = host->error(err, errlen, "out of memory for a refit");
    if (rc == 0)
        rc = choose_on(&set, 0, pk->how, data->y, &t, err, errlen);
    if (rc == 0 && (rc = keep_scalar(set.s, 0, 0, &t.t, pos)) != 0)
        host->error(err, errlen, "out of memory for a refit");
    if (rc == 0) {
        out->host = host;
        out->nout = 1;
        *out->picks = *pk;
        out->sub[0] = set.s;
        out->nsets = 1;
        set.s = NULL;
    }
    trial_free(&t);
    free(pos);
    cset_free(&set);
    if (rc != 0 && out) {
        auto_destroy(out);
        out = NULL;
    }
    return out;
}

/* ---- saved bytes ------------------------------------------------------------- */

static const char auto_tag[16] = "mavuq-auto 1\n";

/* Doubles per output in the saved bytes: owner, transform, how, max_order,
 * folds, q. */
enum { PICK_VALUES = 6 };

/* The bytes of a fit: the tag, then doubles: nout, nsets; per output its
 * set and pick; per set the length of its sparse surrogate's bytes, then
 * those bytes (sparse_save: a whole number of doubles). A set's
 * candidates are remade on load from the pick of an output it holds. */
static size_t auto_save(void *self, void *buf, size_t cap)
{
    const chosen *c = self;
    size_t len = sizeof auto_tag + sizeof(double) * (2 + (size_t)PICK_VALUES * c->nout);
    size_t sub[MAX_SETS];
    for (int j = 0; j < c->nsets; j++) {
        sub[j] = sparse_save(c->sub[j], NULL, 0);
        if (sub[j] == 0)
            return 0;
        len += sizeof(double) + sub[j];
    }
    if (!buf || cap < len)
        return len;
    char *at = buf;
    memcpy(at, auto_tag, sizeof auto_tag);
    at += sizeof auto_tag;
    double head[2] = { c->nout, c->nsets };
    memcpy(at, head, sizeof head);
    at += sizeof head;
    for (int k = 0; k < c->nout; k++) {
        const pick *pk = &c->picks[k];
        double v[PICK_VALUES] = { c->owner[k], pk->transform, pk->how, pk->max_order,
                                  pk->folds, pk->q };
        memcpy(at, v, sizeof v);
        at += sizeof v;
    }
    for (int j = 0; j < c->nsets; j++) {
        double n = (double)sub[j];
        memcpy(at, &n, sizeof n);
        at += sizeof n;
        if (sparse_save(c->sub[j], at, sub[j]) != sub[j])
            return 0;
        at += sub[j];
    }
    return len;
}

static void *auto_load(const mq_component *component, const mq_value *options,
                       const mq_fit_data *data, const void *buf, size_t len, char *err,
                       size_t errlen)
{
    (void)component;
    (void)options;
    const mq_host *host = data->host;
    size_t head = sizeof auto_tag, count = len > head ? (len - head) / sizeof(double) : 0;
    if (len < head || (len - head) % sizeof(double) != 0 || memcmp(buf, auto_tag, head) != 0) {
        host->error(err, errlen, "bytes: expected a saved auto fit (tag \"mavuq-auto 1\"), got "
                    "%zu bytes of something else", len);
        return NULL;
    }
    double *v = malloc(sizeof(double) * (count > 0 ? count : 1));
    chosen *c = calloc(1, sizeof *c);
    if (v)
        memcpy(v, (const char *)buf + head, sizeof(double) * count);
    reader r = { v, 0, v ? count : 0, 0 };
    int nout = read_int(&r, 1, 1e9), nsets = read_int(&r, 1, MAX_SETS);
    if (c && v && nout == data->nout && !r.bad) {
        c->owner = malloc(sizeof(int) * (size_t)nout);
        c->picks = malloc(sizeof(pick) * (size_t)nout);
    }
    if (!c || !v || r.bad || nout != data->nout || !c->owner || !c->picks) {
        host->error(err, errlen, !c || !v || (!r.bad && nout == data->nout)
                    ? "out of memory" : "bytes: expected an auto fit of %d outputs, got %d "
                    "outputs in %d sets", data->nout, nout, nsets);
        free(v);
        if (c)
            auto_destroy(c);
        return NULL;
    }
    c->host = host;
    c->nout = nout;
    for (int k = 0; k < nout && !r.bad; k++) {
        pick *pk = &c->picks[k];
        c->owner[k] = read_int(&r, 0, nsets - 1);
        pk->transform = read_int(&r, 0, 1);
        pk->how = read_int(&r, 0, NSELECTORS - 1);
        pk->max_order = read_int(&r, 1, 30);
        pk->folds = read_int(&r, 2, 20);
        pk->q = read_real(&r);
        r.bad |= !(pk->q > 0 && pk->q <= 1);
    }
    for (int j = 0; j < nsets && !r.bad; j++) {
        size_t n = (size_t)read_int(&r, 1, 1e9); /* bytes: a whole number of doubles */
        int owner = -1;
        for (int k = 0; k < nout && owner < 0; k++)
            owner = c->owner[k] == j ? k : -1;
        if (r.bad || n % sizeof(double) != 0 || n / sizeof(double) > r.count - r.at ||
            owner < 0) {
            r.bad = 1;
            break;
        }
        const pick *pk = &c->picks[owner];
        c->sub[j] = sparse_from_bytes(data, pk->transform, pk->q, pk->max_order, 0, 0,
                                      r.v + r.at, n, err, errlen);
        if (!c->sub[j]) {
            free(v);
            auto_destroy(c);
            return NULL;
        }
        c->nsets = j + 1;
        r.at += n / sizeof(double);
    }
    for (int k = 0; k < nout && !r.bad; k++)
        r.bad = c->sub[c->owner[k]]->group_of[k] < 0;
    free(v);
    if (r.bad || r.at != r.count) {
        host->error(err, errlen, "bytes: the saved auto fit is damaged or cut (%zu bytes)", len);
        auto_destroy(c);
        return NULL;
    }
    return c;
}

static const mq_surrogate_ops auto_ops = {
    .size = sizeof auto_ops,
    .family = "pce",
    .plan = auto_plan,
    .fit = auto_fit,
    .destroy = auto_destroy,
    .eval = auto_eval,
    .validation = auto_validation,
    .expansion = auto_expansion,
    .modes = auto_modes,
    .refit = auto_refit,
    .save = auto_save,
    .load = auto_load,
};

static const mq_component auto_method = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "auto", "1.0",
    "sparse polynomial chaos expansion with nothing to tune: germ polynomials, q-norm, "
    "selector, degree and terms chosen per output by K-fold cross-validation",
    { auto_options, AUTO_OPTIONS, NULL, 0 },
    { .surrogate = &auto_ops }, NULL,
};

MQ_PLUGIN(auto)
{
    return &auto_method;
}
