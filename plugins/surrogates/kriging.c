/*
 * kriging.c - the Kriging surrogate (Gaussian-process regression, DESIGN
 * section 6), universal Kriging on a trend, and PC-Kriging when the trend
 * is a sparse PCE chosen by LARS (Schobi, Sudret and Wiart 2015). It
 * builds on <mavuq/plugin.h> and the host services alone (kriging_gp.c
 * holds one process), so a copy builds out of tree as any plugin does;
 * such a copy, compiled with -DKRIGING_NAME='"name"', registers under
 * that name beside the built-in one.
 *
 * Its files, one concept each, on the insides in kriging_surrogate.h:
 * kriging.c the method (its options read, what it registers, its answers
 * of a fitted surrogate), kriging_surrogate.c the surrogate made and
 * freed, kriging_trend.c the trends, kriging_modes.c a series by the
 * modes of its samples, kriging_fit.c the fit and the validation errors,
 * kriging_predict.c the predictions, kriging_moments.c the moments and
 * Sobol indices, kriging_save.c the saved bytes; kriging_gp.c one
 * process (kriging.h).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "kriging_surrogate.h"

#ifndef KRIGING_NAME
#define KRIGING_NAME "kriging"
#endif

enum { O_TREND, O_DEGREE, O_KERNEL, O_NUGGET, O_FIT_NUGGET, O_STARTS, O_DESCENTS, O_EVALUATIONS,
       O_SCALE_BOUNDS, O_SCALES, O_COMPRESSION, O_OPTIONS };
/* The degree of a polynomial trend by default; a pce trend's highest
 * candidate degree by default: the highest whose candidates (every term of
 * total degree up to it) number at most max(PCE_CANDIDATES_LEAST,
 * PCE_CANDIDATES_PER_RUN N), as many as the auto method's sparse fits
 * choose among (LARS selects from more candidates than runs). */
enum { POLYNOMIAL_DEGREE = 2, PCE_CANDIDATES_LEAST = 200, PCE_CANDIDATES_PER_RUN = 5,
       MOST_DEGREE = 30 };
/* The most inputs whose length-scales may be given. */
enum { MOST_SCALES = 64 };

static const double scale_bounds[2] = { 0.01, 10 };

static const mq_param options[O_OPTIONS] = {
    { "trend", MQ_CHOICE, 1, 0, NULL, 0, 0, 3, 0, "", "constant|linear|polynomial|pce",
      "the trend: a constant, linear or polynomial (of total degree `degree`) in the germs' "
      "orthonormal polynomials, or a sparse PCE chosen by LARS (PC-Kriging)" },
    { "degree", MQ_INTEGER, 1, 0, NULL, 0, 0, 30, 0, "", NULL,
      "the degree of a polynomial trend (0: 2); of a pce trend, the highest candidate degree "
      "(0: the highest whose terms number at most max(200, 5 N) for N runs)" },
    { "kernel", MQ_CHOICE, 1, 0, NULL, 0, 0, 2, 0, "",
      "squared_exponential|matern32|matern52",
      "the correlation, a product over the germs of a kernel of |xi_j - xi'_j| / theta_j" },
    { "nugget", MQ_NUMBER, 1, 0, NULL, 0, 0, 1e6, 0, "", NULL,
      "the noise's variance over the process's (fixed; 0: the surrogate interpolates)" },
    { "fit_nugget", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "off|on",
      "on: the nugget ratio found with the length-scales, within [1e-10, 1], for noisy "
      "outputs" },
    { "starts", MQ_INTEGER, 1, 10, NULL, 0, 1, 1000, 0, "", NULL,
      "candidate starts of the likelihood's maximisation (a Halton design in the box of "
      "log-length-scales), at which the likelihood is evaluated" },
    { "descents", MQ_INTEGER, 1, 2, NULL, 0, 1, 1000, 0, "", NULL,
      "gradient descents of the likelihood, from the most likely starts, side by side on the "
      "threads" },
    { "max_evaluations", MQ_INTEGER, 1, 60, NULL, 0, 1, 1000000, 0, "", NULL,
      "evaluations of the likelihood and its gradient in each descent" },
    { "scale_bounds", MQ_VECTOR, 2, 0, scale_bounds, 0, 0, 1e6, MQ_MIN_OPEN, "", NULL,
      "the box of the length-scales, times each input's range over the samples" },
    { "scales", MQ_VECTOR, MOST_SCALES, 0, NULL, 0, 0, 1e12, MQ_LEADING, "", NULL,
      "length-scales fixed, one per input in germ units (default: none, found by "
      "maximum likelihood)" },
    { "compression", MQ_NUMBER, 1, 1e-6, NULL, 0, 0, 1, MQ_MAX_OPEN, "", NULL,
      "share of a channel's variance the SVD modes left out may hold (0: keep every mode)" },
};

/* A pce trend's highest candidate degree by default in d inputs from n
 * runs (at least 1): the terms of total degree up to p number
 * binomial(p + d, d). */
static int pce_degree(int d, int n)
{
    double cap = PCE_CANDIDATES_PER_RUN * (double)n, size = d + 1; /* p = 1 */
    if (cap < PCE_CANDIDATES_LEAST)
        cap = PCE_CANDIDATES_LEAST;
    int p = 1;
    while (p < MOST_DEGREE && size * (p + 1 + d) / (p + 1) <= cap) {
        size = size * (p + 1 + d) / (p + 1);
        p++;
    }
    return p;
}

/* The options read into sh and its candidate basis made; 0, or -1 with err
 * naming the option. */
static int shared_init(shared *sh, const mq_value *opt, const mq_fit_data *data, char *err,
                       size_t errlen)
{
    const mq_host *host = data->host;
    int d = data->d, n = data->n;
    memset(sh, 0, sizeof *sh);
    sh->data = data;
    sh->trend = (int)opt[O_TREND].v[0];
    sh->trend_in_u = sh->trend == TREND_PCE;
    sh->degree = (int)opt[O_DEGREE].v[0];
    if (sh->trend == TREND_LINEAR)
        sh->degree = 1;
    else if (sh->degree == 0)
        sh->degree = sh->trend == TREND_PCE ? pce_degree(d, n) : POLYNOMIAL_DEGREE;
    sh->kernel = (int)opt[O_KERNEL].v[0];
    sh->search.nugget = opt[O_NUGGET].v[0];
    sh->search.fit_nugget = (int)opt[O_FIT_NUGGET].v[0];
    sh->search.starts = (int)opt[O_STARTS].v[0];
    sh->search.descents = (int)opt[O_DESCENTS].v[0];
    sh->search.max_evaluations = (int)opt[O_EVALUATIONS].v[0];
    sh->compression = opt[O_COMPRESSION].v[0];
    sh->search.lo = opt[O_SCALE_BOUNDS].v[0];
    sh->search.hi = opt[O_SCALE_BOUNDS].v[1];
    if (!(sh->search.lo < sh->search.hi))
        return host->error(err, errlen, "scale_bounds: expected a lower bound below the upper "
                           "one, got {%g, %g}", sh->search.lo, sh->search.hi);
    const double *sc = opt[O_SCALES].v;
    int given = 0;
    while (given < MOST_SCALES && sc[given] > 0)
        given++;
    for (int j = given; j < MOST_SCALES; j++)
        if (sc[j] != 0)
            return host->error(err, errlen, "scales[%d]: expected a length-scale > 0 after "
                               "the %d before it, got %g", given + 1, given, sc[given]);
    if (given > 0 && given != d)
        return host->error(err, errlen, "scales: expected %d length-scales (one per input), "
                           "got %d", d, given);
    if (given > 0 && sh->search.fit_nugget)
        return host->error(err, errlen, "fit_nugget: expected off with fixed scales (a "
                           "nugget searched alone is not offered), got on");
    sh->scales = given > 0 ? sc : NULL;
    if (sh->trend == TREND_CONSTANT)
        return 0;
    return kriging_trend_candidates(sh, err, errlen);
}

static void *kriging_fit(const mq_component *component, const mq_value *opt,
                         const mq_fit_data *data, mq_fit_report *report, char *err,
                         size_t errlen)
{
    (void)component;
    if (data->w)
        return (void)data->host->error(err, errlen, "design: kriging fits a sampling "
                                       "design, got a quadrature"), NULL;
    shared sh;
    void *s = NULL;
    if (shared_init(&sh, opt, data, err, errlen) == 0)
        s = kriging_fit_all(&sh, data, report, err, errlen);
    kriging_trend_free(&sh);
    return s;
}

/* Output k of self refitted to data (one output, a resampling) with the
 * hyperparameters and trend of k's process (for a series, the mode of
 * the largest weight at k). */
static void *kriging_refit(void *self, int k, const mq_fit_data *data, mq_fit_report *report,
                           char *err, size_t errlen)
{
    const kriging *s = self;
    const group *g = &s->groups[s->group_of[k]];
    int t = k - g->first, lead = 0;
    for (int i = 1; i < g->m; i++)
        if (fabs(g->phi[(size_t)t * g->m + i]) > fabs(g->phi[(size_t)t * g->m + lead]))
            lead = i;
    shared sh;
    memset(&sh, 0, sizeof sh);
    sh.data = data;
    sh.like = g->m > 0 ? &g->proc[lead] : NULL;
    sh.trend_in_u = s->trend_in_u;
    sh.kernel = g->m > 0 ? g->proc[lead].gp.kernel : KR_SQUARED_EXPONENTIAL;
    if (!sh.like) { /* a constant: a constant trend at fixed unit scales */
        sh.trend = TREND_CONSTANT;
        sh.search.starts = 1;
        sh.search.descents = 1;
        sh.search.max_evaluations = 1;
        sh.search.lo = 0.5;
        sh.search.hi = 1;
    }
    return kriging_fit_all(&sh, data, report, err, errlen);
}

static void kriging_eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    kriging_predict(self, n, xi, k0, nk, out, NULL);
}

static void kriging_eval_variance(void *self, int n, const double *xi, int k0, int nk,
                                  double *out, double *var)
{
    kriging_predict(self, n, xi, k0, nk, out, var);
}

static double kriging_validation(void *self, int k)
{
    const kriging *s = self;
    return s->loo[k];
}

static int kriging_modes(void *self, int k)
{
    const kriging *s = self;
    return s->group_of[k] < s->nseries ? s->groups[s->group_of[k]].m : 0;
}

static int kriging_plan(const mq_component *component, const mq_value *opt,
                        const mq_fit_data *data, mq_fit_plan *out, char *err, size_t errlen)
{
    (void)component;
    shared sh;
    int rc = shared_init(&sh, opt, data, err, errlen);
    if (rc == 0) {
        int p = sh.trend == TREND_CONSTANT || sh.trend == TREND_PCE ? 1 : sh.P;
        out->min_samples = p + 2;
        snprintf(out->what, sizeof out->what, "Gaussian process on %d trend terms in %d "
                 "inputs", p, data->d);
    }
    kriging_trend_free(&sh);
    return rc;
}

static const mq_surrogate_ops ops = {
    .size = sizeof ops,
    .family = "kriging",
    .plan = kriging_plan,
    .fit = kriging_fit,
    .destroy = kriging_destroy,
    .eval = kriging_eval,
    .validation = kriging_validation,
    .save = kriging_save,
    .load = kriging_load,
    .modes = kriging_modes,
    .refit = kriging_refit,
    .eval_variance = kriging_eval_variance,
    .moments = kriging_moments,
    .sobol = kriging_sobol,
};

static const mq_component kriging_method = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, KRIGING_NAME, "1.0",
    "Kriging (Gaussian-process regression) on a constant, polynomial or sparse PCE trend, "
    "hyperparameters by maximum likelihood, with prediction variances",
    { options, O_OPTIONS, NULL, 0 },
    { .surrogate = &ops }, NULL,
};

MQ_PLUGIN(kriging)
{
    return &kriging_method;
}
