/*
 * surrogate.c - surrogate methods fitted to a study, through their ops,
 * and the generic defaults of the ops a method leaves out: moments and
 * Sobol indices from the coefficients of the method's expansion when it
 * gives one (expansion.c), else estimated from quasi-random draws of the
 * surrogate, a validation error by 10-fold cross-validation. The draws and
 * the cross-validation are made when first needed and kept; a surrogate
 * is queried by one thread at a time. What a method answers is checked
 * (surrogate_checks.c) before it is passed on, its expansion once, after
 * the fit or the load, and kept; its saved bytes within the room they
 * were given. The method's instance is fitted by surrogate_instance.c,
 * the departures of its moments from its samples' are
 * surrogate_departures.c's, its refits (the bootstrap, held-out folds)
 * surrogate_refits.c's.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "expansion.h"
#include "rounding.h"
#include "surrogate_struct.h"

enum { FOLDS = 10 };
/* The most samples and the highest quadrature level a plan may ask: those
 * an ensemble may be given. */
enum { MAX_PLAN_SAMPLES = 100000000, MAX_PLAN_LEVEL = 30 };

mq_errcode mq_surrogate_plan(const mq_component *method, const mq_params *options,
                             const mq_space *space, int d, const mq_germ *germs,
                             mq_fit_plan *out, mq_error *err)
{
    memset(out, 0, sizeof *out);
    out->size = sizeof *out;
    const mq_surrogate_ops *ops = method->ops.surrogate;
    int (*plan)(const mq_component *, const mq_value *, const mq_fit_data *, mq_fit_plan *,
                char *, size_t) = MQ_OPTIONAL(mq_surrogate_ops, ops, plan);
    mq_fit_data shape = { sizeof shape, mq_host_services(), space, d, germs, 0, NULL, NULL, 0,
                          NULL, 0, 0, 1, 0 };
    char msg[MQ_ERRMSG_SIZE] = "";
    if (plan && plan(method, mq_params_values(options), &shape, out, msg, sizeof msg) != 0) {
        msg[sizeof msg - 1] = '\0'; /* a message left unterminated */
        return mq_error_set(err, MQ_ERR_INVALID, "%s: %s", method->name,
                            msg[0] ? msg : "refused its options");
    }
    out->what[sizeof out->what - 1] = '\0';
    if (out->min_samples < 0 || out->min_samples > MAX_PLAN_SAMPLES ||
        out->level < 0 || out->level > MAX_PLAN_LEVEL)
        return mq_error_set(err, MQ_ERR_MODEL, "%s: gave the plan of %d samples and level %d; "
                            "expected 0 to %d samples and a level 0 to %d", method->name,
                            out->min_samples, out->level, MAX_PLAN_SAMPLES, MAX_PLAN_LEVEL);
    return MQ_OK;
}

/* A surrogate of method with a copy of options on study, not yet fitted. */
static mq_surrogate *surrogate_new(const mq_component *method, const mq_params *options,
                                   mq_study *study, mq_error *err)
{
    if (!method || method->kind != MQ_KIND_SURROGATE) {
        mq_error_set(err, MQ_ERR_INVALID, "method: expected a surrogate component, got %s",
                     method ? mq_kind_name(method->kind) : "none");
        return NULL;
    }
    mq_error inner;
    if (!options || mq_params_schema(options) != &method->schema ||
        mq_params_check_complete(options, &inner) != MQ_OK) {
        mq_error_set(err, MQ_ERR_INVALID, "%s: %s", method->name,
                     options && mq_params_schema(options) == &method->schema
                         ? inner.msg
                         : "the options are not those of the method");
        return NULL;
    }
    int nout = mq_study_outputs(study);
    mq_surrogate *s = calloc(1, sizeof *s);
    if (s && (!(s->departures = calloc((size_t)(nout > 0 ? nout : 1), sizeof *s->departures)) ||
              !(s->options = mq_params_copy(options)))) {
        free(s->departures);
        free(s);
        s = NULL;
    }
    if (!s) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        return NULL;
    }
    s->method = method;
    s->ops = method->ops.surrogate;
    s->study = mq_study_retain(study);
    s->d = mq_study_dim(study);
    s->nout = nout;
    s->report.size = sizeof s->report;
    s->report.condition = NAN;
    return s;
}

/* Check and keep every output's expansion, when the method gives them:
 * each (by mq_surrogate_check_expansion) or none, for every output alike. */
static mq_errcode keep_expansions(mq_surrogate *s, mq_error *err)
{
    int (*expansion)(void *, int, const int **, const double **) = OP(s, expansion);
    if (!expansion || s->nout < 1)
        return MQ_OK;
    s->terms = calloc((size_t)s->nout, sizeof *s->terms);
    if (!s->terms)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    mq_errcode rc = MQ_OK;
    for (int o = 0; rc == MQ_OK && o < s->nout; o++) {
        mq_expansion *t = &s->terms[o];
        t->d = s->d;
        t->P = expansion(s->self, o, &t->degrees, &t->coefficients);
        int none = s->terms[0].P == -1;
        if (o > 0 && (t->P == -1) != none)
            rc = mq_surrogate_refuse(s, o, t->P == -1 ? "no expansion (-1)" : "an expansion",
                                     "an expansion of every output or of none, as of the first",
                                     err);
        else if (t->P != -1)
            rc = mq_surrogate_check_expansion(s, o, t->P, t->degrees, t->coefficients, err);
    }
    if (rc != MQ_OK || s->terms[0].P == -1) {
        free(s->terms);
        s->terms = NULL;
    }
    return rc;
}

/* Check and keep every output's validation error, when the method gives
 * its own: at least 0 (clipped from within rounding), or NaN for none. */
static mq_errcode keep_validations(mq_surrogate *s, mq_error *err)
{
    double (*validation)(void *, int) = OP(s, validation);
    if (!validation || s->nout < 1)
        return MQ_OK;
    s->validation = malloc(sizeof(double) * (size_t)s->nout);
    if (!s->validation)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    for (int o = 0; o < s->nout; o++) {
        double v = validation(s->self, o);
        s->validation[o] = v > 0 ? v : isnan(v) ? v : 0;
        if (isnan(v) || (isfinite(v) && v >= -MQ_SURROGATE_ROUNDING))
            continue;
        char gave[64], text[32];
        mq_format_number(v, text, sizeof text);
        snprintf(gave, sizeof gave, "the validation error %s", text);
        return mq_surrogate_refuse(s, o, gave, "a number of at least 0, or NaN for none", err);
    }
    return MQ_OK;
}

/* MQ_OK when s answers what the host reads of it without asking again:
 * finite values at the germs' origin and, by its own op, moments, for
 * every output; its expansions and own validation errors (kept). Else an
 * error naming the method, the output and what it gave. */
static mq_errcode check_answers(mq_surrogate *s, mq_error *err)
{
    double *at = malloc(sizeof(double) * (size_t)(s->nout > 0 ? s->nout : 1));
    double *origin = calloc((size_t)(s->d > 0 ? s->d : 1), sizeof(double));
    mq_errcode rc = !at || !origin ? mq_error_set(err, MQ_ERR_NOMEM, "out of memory")
                                   : mq_surrogate_eval(s, 1, origin, 0, s->nout, at, err);
    for (int o = 0; rc == MQ_OK && OP(s, moments) && o < s->nout; o++) {
        double mean, var;
        rc = mq_surrogate_moments(s, o, &mean, &var, err);
    }
    if (rc == MQ_OK)
        rc = keep_expansions(s, err);
    if (rc == MQ_OK)
        rc = keep_validations(s, err);
    free(at);
    free(origin);
    return rc;
}

/* Refuse every method on a study with inputs that are columns of joint
 * rows (uq.samples): no polynomials are orthogonal under the law of rows,
 * and a surrogate's moments, indices and probabilities come from
 * independent draws of its germs. */
static mq_errcode refuse_rows(const mq_surrogate *s, const mq_study *study, mq_error *err)
{
    char method[96];
    snprintf(method, sizeof method, "method '%s'", s->method->name);
    return mq_space_refuse_rows(mq_study_space(study), method,
                                OP(s, expansion) ? "no polynomials are orthogonal under a law "
                                                   "of rows"
                                                 : "a surrogate's moments, indices and "
                                                   "probabilities come from independent draws "
                                                   "of its germs", err);
}

mq_surrogate *mq_surrogate_fit(const mq_component *method, const mq_params *options,
                               mq_study *study, mq_error *err)
{
    if (mq_study_need_samples(study, "fit", err) != MQ_OK)
        return NULL;
    mq_surrogate *s = surrogate_new(method, options, study, err);
    if (!s || refuse_rows(s, study, err) != MQ_OK) {
        mq_surrogate_free(s);
        return NULL;
    }
    int n = mq_study_samples(study), done = mq_study_done(study), fitted = 0;
    int quadrature = (s->ops->flags & MQ_SURROGATE_QUADRATURE) != 0;
    if (quadrature && !mq_study_weights(study))
        mq_error_set(err, MQ_ERR_INVALID, "design: method '%s' fits by quadrature: expected a "
                     "quadrature design ('tensor' or 'smolyak'), got '%s'", method->name,
                     mq_study_design_name(study));
    else if (quadrature && done < n)
        mq_error_set(err, MQ_ERR_INVALID, "samples: projection needs every quadrature point, "
                     "but %d of %d failed or did not run", n - done, n);
    else if (done == 0)
        mq_error_set(err, MQ_ERR_INVALID, "samples: expected at least one done sample, got "
                     "none of %d", n);
    else {
        fit_input in;
        if (mq_fit_input_make(study, NULL, &in, err) == MQ_OK) {
            if (!quadrature)
                in.data.w = NULL;
            s->self = mq_surrogate_fit_with(s, -1, &in, &s->report, err);
            fitted = s->self && check_answers(s, err) == MQ_OK;
            if (fitted)
                mq_surrogate_check_moments_fit(s, &in);
            mq_fit_input_free(&in);
        }
    }
    if (!fitted) {
        mq_surrogate_free(s);
        return NULL;
    }
    return s;
}

void mq_surrogate_free(mq_surrogate *s)
{
    if (!s)
        return;
    void (*destroy)(void *) = OP(s, destroy);
    if (s->self && destroy)
        destroy(s->self);
    mq_params_free(s->options);
    mq_study_free(s->study);
    free(s->draws);
    free(s->pairs);
    free(s->validation);
    free(s->terms);
    free(s->departures);
    free(s);
}

const mq_component *mq_surrogate_method(const mq_surrogate *s)
{
    return s->method;
}

const mq_params *mq_surrogate_options(const mq_surrogate *s)
{
    return s->options;
}

mq_study *mq_surrogate_study(const mq_surrogate *s)
{
    return s->study;
}

const mq_fit_report *mq_surrogate_report(const mq_surrogate *s)
{
    return &s->report;
}

mq_errcode mq_surrogate_eval(const mq_surrogate *s, int n, const double *xi, int k0, int nk,
                             double *out, mq_error *err)
{
    s->ops->eval(s->self, n, xi, k0, nk, out);
    return mq_surrogate_check_values(s, n, xi, k0, nk, out, err);
}

int mq_surrogate_has_variance(const mq_surrogate *s)
{
    return OP(s, eval_variance) != NULL;
}

mq_errcode mq_surrogate_eval_variance(const mq_surrogate *s, int n, const double *xi, int k0,
                                      int nk, double *out, double *var, mq_error *err)
{
    void (*eval_variance)(void *, int, const double *, int, int, double *, double *) =
        OP(s, eval_variance);
    if (!eval_variance)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: the method gives no variance of its "
                            "predictions (kriging does)", s->method->name);
    eval_variance(s->self, n, xi, k0, nk, out, var);
    mq_errcode rc = mq_surrogate_check_values(s, n, xi, k0, nk, out, err);
    size_t all = (size_t)n * (size_t)nk;
    for (size_t j = 0; rc == MQ_OK && j < all; j++) {
        double scale = 1 + out[j] * out[j];
        if (isfinite(var[j]) && var[j] >= -MQ_SURROGATE_ROUNDING * scale) {
            var[j] = fmax(var[j], 0);
            continue;
        }
        char gave[96], v[32];
        mq_format_number(var[j], v, sizeof v);
        snprintf(gave, sizeof gave, "the prediction variance %s at germ point %d of %d", v,
                 (int)(j % (size_t)n) + 1, n);
        rc = mq_surrogate_refuse(s, k0 + (int)(j / (size_t)n), gave, "a finite number >= 0",
                                 err);
    }
    return rc;
}

/* n points of the study's germs, taken `copies` times side by side (n x
 * copies d): a scrambled Halton sequence, whose error falls faster than
 * random draws' on smooth outputs, or random draws beyond its 100
 * dimensions. NULL when out of memory. */
static double *quasi_random(const mq_surrogate *s, int n, int copies)
{
    int dims = copies * s->d;
    mq_germ *g = mq_space_germs(mq_study_space(s->study), copies);
    mq_design des = { 0, 0, NULL, NULL, NULL };
    if (g)
        mq_design_sample(dims <= 100 ? MQ_DESIGN_HALTON : MQ_DESIGN_MC, g, dims, n,
                         MQ_SURROGATE_SEED, &des, NULL);
    free(g);
    return mq_design_take_points(&des);
}

/* The points of the default moments (made once). */
static const double *draws(mq_surrogate *s)
{
    if (!s->draws)
        s->draws = quasi_random(s, MQ_SURROGATE_DRAWS, 1);
    return s->draws;
}

mq_errcode mq_surrogate_moments(mq_surrogate *s, int k, double *mean, double *var,
                                mq_error *err)
{
    *mean = *var = NAN; /* refused unless the method writes them */
    const mq_expansion *e = mq_surrogate_kept_expansion(s, k);
    if (mq_surrogate_exact_moments(s, s->self, k, e, mean, var) == 0)
        return mq_surrogate_check_moments(s, k, mean, var, err);
    const double *xi = draws(s);
    double *y = xi ? malloc(sizeof(double) * MQ_SURROGATE_DRAWS) : NULL;
    if (!y)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the draws of the moments");
    mq_errcode rc = mq_surrogate_eval(s, MQ_SURROGATE_DRAWS, xi, k, 1, y, err);
    if (rc == MQ_OK) {
        mq_sample_stats st;
        mq_sample_stats_compute(y, MQ_SURROGATE_DRAWS, &st);
        *mean = st.mean;
        *var = st.var;
    }
    free(y);
    return rc;
}

/* Pick-freeze estimates from the draws: A their first half, B the second,
 * AB_i A with column i from B; with f0 and V the mean and variance of f
 * over A and B, S_i = mean((f(B) - f0) (f(AB_i) - f(A))) / V (Saltelli
 * 2010, centred: the same expectation, a variance that does not grow with
 * the mean) and ST_i = mean((f(A) - f(AB_i))^2) / (2 V) (Jansen 1999). */
static mq_errcode sobol_by_draws(mq_surrogate *s, int k, double *first, double *total,
                                 mq_error *err)
{
    const int N = MQ_SURROGATE_DRAWS / 2, d = s->d;
    if (!s->pairs)
        s->pairs = quasi_random(s, N, 2);
    const double *pairs = s->pairs;
    double *ab = pairs ? malloc(sizeof(double) * 3 * (size_t)N * (size_t)d) : NULL;
    double *f = ab ? malloc(sizeof(double) * 3 * (size_t)N) : NULL;
    for (int i = 0; i < d; i++)
        first[i] = total[i] = f ? 0 : NAN;
    if (!f) {
        free(ab);
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the draws of the indices");
    }
    double *fa = f, *fb = f + N, *fab = f + 2 * N;
    double *A = ab + (size_t)N * (size_t)d, *B = A + (size_t)N * (size_t)d;
    for (int r = 0; r < N; r++) { /* point r of the pairs: A's in its first d, B's in the rest */
        memcpy(A + (size_t)r * d, pairs + (size_t)r * 2 * d, sizeof(double) * (size_t)d);
        memcpy(B + (size_t)r * d, pairs + ((size_t)r * 2 + 1) * d, sizeof(double) * (size_t)d);
    }
    mq_errcode rc = mq_surrogate_eval(s, 2 * N, A, k, 1, f, err); /* f(A), then f(B) */
    mq_sample_stats st;
    mq_sample_stats_compute(f, 2 * N, &st);
    for (int i = 0; rc == MQ_OK && i < d && st.var > 0; i++) {
        memcpy(ab, A, sizeof(double) * (size_t)N * (size_t)d);
        for (int r = 0; r < N; r++)
            ab[(size_t)r * d + i] = B[(size_t)r * d + i];
        if ((rc = mq_surrogate_eval(s, N, ab, k, 1, fab, err)) != MQ_OK)
            break;
        double sf = 0, st_sum = 0;
        for (int r = 0; r < N; r++) {
            sf += (fb[r] - st.mean) * (fab[r] - fa[r]);
            st_sum += (fa[r] - fab[r]) * (fa[r] - fab[r]);
        }
        first[i] = sf / N / st.var;
        total[i] = st_sum / N / (2 * st.var);
    }
    free(ab);
    free(f);
    return rc;
}

mq_errcode mq_surrogate_sobol(mq_surrogate *s, int k, double *first, double *total,
                              mq_error *err)
{
    for (int i = 0; i < s->d; i++)
        first[i] = total[i] = NAN; /* refused unless the method writes them */
    const mq_expansion *e = mq_surrogate_kept_expansion(s, k);
    if (mq_surrogate_exact_sobol(s, s->self, k, e, first, total) == 0)
        return mq_surrogate_check_indices(s, k, first, total, err);
    return sobol_by_draws(s, k, first, total, err);
}

int mq_surrogate_validation_is_own(const mq_surrogate *s)
{
    return OP(s, validation) != NULL;
}

/* 10-fold cross-validation of every output: refit without fold f (samples
 * i with i mod 10 = f), predict it; the mean squared error over the
 * samples relative to their population variance. NAN for a quadrature
 * design, a method that refuses a fold, or too few samples. */
static void cross_validate(mq_surrogate *s)
{
    int n = mq_study_samples(s->study), nout = s->nout, d = s->d;
    double *sse = calloc((size_t)nout, sizeof(double));
    double *pred = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1) * (size_t)nout);
    unsigned char *keep = malloc((size_t)(n > 0 ? n : 1));
    double *held = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1) * (size_t)(d > 0 ? d : 1));
    s->validation = malloc(sizeof(double) * (size_t)(nout > 0 ? nout : 1));
    int ok = sse && pred && keep && held && s->validation && !mq_study_weights(s->study) &&
             mq_study_done(s->study) >= FOLDS;
    for (int f = 0; ok && f < FOLDS; f++) {
        int m = 0;
        for (int i = 0; i < n; i++) {
            keep[i] = i % FOLDS != f;
            if (!keep[i] && mq_study_state(s->study, i) == 1)
                memcpy(held + (size_t)m++ * (size_t)d, mq_study_point(s->study, i),
                       sizeof(double) * (size_t)d);
        }
        fit_input in;
        mq_fit_report report = { sizeof report, NAN, "" };
        void *self = NULL;
        if (m > 0 && mq_fit_input_make(s->study, keep, &in, NULL) == MQ_OK) {
            self = mq_surrogate_fit_with(s, -1, &in, &report, NULL);
            mq_fit_input_free(&in);
        }
        ok = m == 0 || self != NULL;
        if (!self)
            continue;
        s->ops->eval(self, m, held, 0, nout, pred);
        for (int o = 0, r; o < nout; o++) {
            r = 0;
            for (int i = 0; i < n; i++)
                if (!keep[i] && mq_study_state(s->study, i) == 1) {
                    double e = mq_study_value(s->study, i, o) - pred[(size_t)o * m + r++];
                    sse[o] += e * e;
                }
        }
        void (*destroy)(void *) = OP(s, destroy);
        if (destroy)
            destroy(self);
    }
    int done = mq_study_done(s->study);
    double *y = ok ? malloc(sizeof(double) * (size_t)done) : NULL;
    for (int o = 0; s->validation && o < nout; o++) {
        if (!y) {
            s->validation[o] = NAN;
            continue;
        }
        mq_sample_stats st;
        mq_sample_stats_compute(y, mq_study_column(s->study, o, y), &st);
        double pop = st.var * (done - 1) / done;
        s->validation[o] = pop > 0 && !mq_values_agree(done, y) ? sse[o] / done / pop : 0;
    }
    free(y);
    free(sse);
    free(pred);
    free(keep);
    free(held);
}

double mq_surrogate_validation(mq_surrogate *s, int k)
{
    if (!s->validation && !OP(s, validation))
        cross_validate(s);
    return s->validation ? s->validation[k] : NAN;
}

int mq_surrogate_expansion(const mq_surrogate *s, int k, const int **degrees,
                           const double **coefficients)
{
    if (!s->terms)
        return -1;
    *degrees = s->terms[k].degrees;
    *coefficients = s->terms[k].coefficients;
    return s->terms[k].P;
}

int mq_surrogate_sobol2(const mq_surrogate *s, int k, double *second)
{
    if (!s->terms)
        return -1;
    mq_expansion_sobol(&s->terms[k], &(mq_sobol_shares){ .second = second });
    return 0;
}

int mq_surrogate_sobol_group(const mq_surrogate *s, int k, const unsigned char *member,
                             double *closed, double *total)
{
    if (!s->terms)
        return -1;
    mq_expansion_sobol(&s->terms[k], &(mq_sobol_shares){ .member = member, .closed = closed,
                                                         .touching = total });
    return 0;
}

int mq_surrogate_modes(const mq_surrogate *s, int k)
{
    int (*modes)(void *, int) = OP(s, modes);
    return modes ? modes(s->self, k) : 0;
}

mq_errcode mq_surrogate_save(const mq_surrogate *s, void *buf, size_t cap, size_t *len,
                             mq_error *err)
{
    size_t (*save)(void *, void *, size_t) = OP(s, save);
    if (!save || !OP(s, load))
        return mq_error_set(err, MQ_ERR_INVALID, "%s: the method cannot save a fitted "
                            "surrogate (it has no save and load ops)", s->method->name);
    size_t n = save(s->self, buf, cap);
    *len = 0; /* nothing to write, unless the bytes are accepted */
    if (buf && n > cap)
        return mq_error_set(err, MQ_ERR_MODEL, "%s: save gave %zu bytes into a buffer of %zu",
                            s->method->name, n, cap);
    if (buf && n == 0)
        return mq_error_set(err, MQ_ERR_MODEL, "%s: save gave 0 bytes; expected at least one "
                            "(a file without them could not be loaded)", s->method->name);
    *len = n;
    return MQ_OK;
}

mq_surrogate *mq_surrogate_load(const mq_component *method, const mq_params *options,
                                mq_study *study, const void *buf, size_t len,
                                const mq_fit_report *report, mq_error *err)
{
    mq_surrogate *s = surrogate_new(method, options, study, err);
    if (!s)
        return NULL;
    if (report) {
        s->report.condition = report->condition;
        snprintf(s->report.warning, sizeof s->report.warning, "%.*s",
                 (int)sizeof report->warning - 1, report->warning); /* terminated or not */
    }
    void *(*load)(const mq_component *, const mq_value *, const mq_fit_data *, const void *,
                  size_t, char *, size_t) = OP(s, load);
    mq_germ *germs = mq_space_germs(mq_study_space(study), 1);
    char msg[MQ_ERRMSG_SIZE] = "";
    if (!load || !OP(s, save))
        mq_error_set(err, MQ_ERR_INVALID, "%s: the method cannot load a fitted surrogate (it "
                     "has no save and load ops)", method->name);
    else if (!germs)
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    else {
        mq_fit_data shape = { sizeof shape, mq_host_services(), mq_study_space(study), s->d,
                              germs, 0, NULL, NULL, s->nout, NULL, mq_study_series(study),
                              mq_study_times(study), 1, 0 };
        s->self = load(method, mq_params_values(options), &shape, buf, len, msg, sizeof msg);
        msg[sizeof msg - 1] = '\0'; /* a message left unterminated */
        if (!s->self)
            mq_error_set(err, MQ_ERR_INVALID, "%s: %s", method->name,
                         msg[0] ? msg : "refused the bytes");
    }
    free(germs);
    if (!s->self || check_answers(s, err) != MQ_OK) {
        mq_surrogate_free(s);
        return NULL;
    }
    mq_surrogate_remeasure_departures(s);
    return s;
}
