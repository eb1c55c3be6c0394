/*
 * test_transform.c - the sparse surrogates (lars, omp, ols) on one input of
 * every distribution, y = x and y = x^2, with each transform:
 *
 *   none     the input's own orthonormal polynomials hold both exactly:
 *            the mean and variance from the coefficients are the closed
 *            forms (raw_moments.h) to 1e-10;
 *   uniform  Legendre polynomials of u = 2 F(xi) - 1: orthonormal under
 *            the input's own law, so the variance from the coefficients
 *            is the variance of 10^6 draws of the same surrogate within 3
 *            standard errors, and the closed-form mean and variance lie
 *            within what the fit's own validation error eps allows: for
 *            the surrogate s = y + e with E e^2 <= eps Var y, |E s - E y|
 *            <= sqrt(eps Var y) and |Var s - Var y| <= (2 sqrt(eps) +
 *            eps) Var y (Cauchy-Schwarz).
 *
 * The draws are 2 10^5 (4 10^4 under the sanitizers), their variance
 * freed of its sampling noise by the true output's at the same points
 * (drawn_variances).
 *
 * And y = 10 b + 0.5 n, b beta(2, 5) on [0, 0.2] and n normal: with the
 * transform, the variance from the coefficients against draws, and the
 * first-order index of b against its closed form 100 Var b / (100 Var b +
 * 0.25) = 0.29 within eps / (1 - eps): a least-squares fit close to the
 * projection on its terms loses delta <= eps Var y of the variance, and
 * the part of b delta_b in [0, delta] of it, which moves S_b by at most
 * delta / (Var y - delta). Its fits are saved and loaded back, and bytes
 * of the earlier transform (the normal germs alone) refused.
 */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "raw_moments.h"
#include "test_random.h"
#include "mavuq/uq.h"

enum { SAMPLES = 200, INPUTS_MAX = 2 };

/* Draws of each surrogate: every one maps its points through the input's
 * CDF (3 us for the truncated normal's, 0.6 us for a beta's), so 10^6 of
 * them for each of the 36 fits take 10 s; 2 10^5 with the control
 * variate resolve a variance to 0.01-1% at 3 standard errors. Fewer under
 * the sanitizers, whose checks cost ten times as much. */
#ifdef __SANITIZE_ADDRESS__
enum { DRAWS = 40000 };
#else
enum { DRAWS = 200000 };
#endif

static const char *const methods[] = { "lars", "omp", "ols" };

static mq_registry *reg;

/* The options of method with the transform (0 none, 1 uniform). */
static mq_params *transform_options(const mq_component *method, int transform)
{
    mq_params *p = mq_params_new(&method->schema);
    set_number(p, "transform", transform);
    return p;
}

/* A study of SAMPLES Latin hypercube points over the d inputs, with the
 * outputs f (and g, unless NULL) of their physical values. */
static mq_study *study_of(const mq_dist *inputs, int d, double (*f)(const double *),
                          double (*g)(const double *), mq_design *design)
{
    mq_germ germs[INPUTS_MAX];
    for (int k = 0; k < d; k++)
        germs[k] = mq_dist_germ(&inputs[k]);
    mq_error err;
    CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, d, SAMPLES, 7, design, &err) == MQ_OK, "%s",
          err.msg);
    const char *names[2] = { "f", "g" };
    mq_study_shape shape = { 0, NULL, 0, NULL, NULL, g ? 2 : 1, names, NULL, inputs, NULL, NULL };
    mq_study *s = mq_study_new(design, &shape, 1e9, &err);
    CHECK(s != NULL, "%s", err.msg);
    for (int i = 0; s && i < SAMPLES; i++) {
        double x[INPUTS_MAX], y[2];
        for (int k = 0; k < d; k++)
            x[k] = mq_dist_value(&inputs[k], design->xi[(size_t)i * (size_t)d + (size_t)k]);
        y[0] = f(x);
        if (g)
            y[1] = g(x);
        mq_study_set(s, i, y);
    }
    return s;
}

/* A gamma(k, 1) number by Marsaglia and Tsang's squeeze (k >= 1), or
 * for k < 1 that of k + 1 times U^(1/k). */
static double gamma_draw(double k)
{
    if (k < 1)
        return gamma_draw(k + 1) * pow(unit(), 1 / k);
    double d = k - 1.0 / 3, c = 1 / sqrt(9 * d);
    for (;;) {
        double z = gauss(), v = pow(1 + c * z, 3);
        if (v > 0 && log(unit()) < z * z / 2 + d - d * v + d * log(v))
            return d * v;
    }
}

/* A value of the parametric distribution d, drawn by its own textbook
 * sampler (not by the code's quantiles, whose CDF the transform uses). */
static double physical_draw(const mq_dist *d)
{
    double a = d->p1, b = d->p2, u = unit();
    switch (d->kind) {
    case MQ_DIST_NORMAL:
        return a + b * gauss();
    case MQ_DIST_UNIFORM:
        return a + (b - a) * u;
    case MQ_DIST_LOGNORMAL:
        return exp(a + b * gauss());
    case MQ_DIST_BETA: {
        double x = gamma_draw(a), y = gamma_draw(b);
        return d->p3 + (d->p4 - d->p3) * x / (x + y);
    }
    case MQ_DIST_GAMMA:
        return b * gamma_draw(a);
    case MQ_DIST_TRIANGULAR: { /* a, mode b, d->p3 */
        double c = d->p3, at_mode = (b - a) / (c - a);
        return u < at_mode ? a + sqrt(u * (c - a) * (b - a))
                           : c - sqrt((1 - u) * (c - a) * (c - b));
    }
    case MQ_DIST_TRUNCNORMAL:
        for (;;) { /* rejection from the whole normal */
            double x = a + b * gauss();
            if (x >= d->p3 && x <= d->p4)
                return x;
        }
    case MQ_DIST_LOGUNIFORM:
        return a * pow(b / a, u);
    case MQ_DIST_WEIBULL:
        return b * pow(-log(u), 1 / a);
    default: /* the tables: their quantile is their definition */
        return mq_dist_quantile(d, u);
    }
}

/* Draws for the variance check: germ points and the outputs' true values
 * there, with the outputs' closed-form variances. */
typedef struct {
    int d, nk;
    double *xi;    /* DRAWS x d germ points, row-major */
    double *truth; /* DRAWS x nk true values, column-major */
    double var[2]; /* nk closed-form variances */
} draws;

/* DRAWS points of the d inputs from their own laws, with the values of
 * the nk outputs f there, whose variances are var. 0, or -1 when out of
 * memory. */
static int draws_make(draws *w, const mq_dist *inputs, int d, int nk,
                      double (*const *f)(const double *), const double *var)
{
    w->d = d;
    w->nk = nk;
    w->xi = malloc(sizeof(double) * DRAWS * (size_t)d);
    w->truth = malloc(sizeof(double) * DRAWS * (size_t)nk);
    for (int i = 0; w->xi && w->truth && i < DRAWS; i++) {
        double x[INPUTS_MAX];
        for (int k = 0; k < d; k++) {
            mq_error err;
            x[k] = physical_draw(&inputs[k]);
            CHECK(mq_dist_germ_of(&inputs[k], x[k], &w->xi[(size_t)i * (size_t)d + (size_t)k],
                                  &err) == MQ_OK, "%s", err.msg);
        }
        for (int k = 0; k < nk; k++)
            w->truth[(size_t)k * DRAWS + (size_t)i] = f[k](x);
    }
    for (int k = 0; k < nk; k++)
        w->var[k] = var[k];
    return w->xi && w->truth ? 0 : -1;
}

static void draws_free(draws *w)
{
    free(w->xi);
    free(w->truth);
}

/* The variance of each output of s under the inputs' law, estimated from
 * the draws w: that of the surrogate's values, its sampling noise taken
 * out by the same points' true values, whose variance is known (a control
 * variate): mean(a) - mean(b) + var, a and b the squared deviations of
 * the surrogate and the truth from their means, its standard error
 * sqrt(var(a - b) / n). */
static void drawn_variances(const mq_surrogate *s, const draws *w, double *var, double *se)
{
    double *y = malloc(sizeof(double) * DRAWS * (size_t)w->nk);
    mq_error err;
    CHECK(y && mq_surrogate_eval(s, DRAWS, w->xi, 0, w->nk, y, &err) == MQ_OK, "eval: %s",
          err.msg);
    for (int k = 0; y && k < w->nk; k++) {
        const double *v = y + (size_t)k * DRAWS, *t = w->truth + (size_t)k * DRAWS;
        double mv = 0, mt = 0, m1 = 0, m2 = 0;
        for (int i = 0; i < DRAWS; i++) {
            mv += v[i] / DRAWS;
            mt += t[i] / DRAWS;
        }
        for (int i = 0; i < DRAWS; i++) {
            double diff = (v[i] - mv) * (v[i] - mv) - (t[i] - mt) * (t[i] - mt);
            m1 += diff / DRAWS;
            m2 += diff * diff / DRAWS;
        }
        var[k] = m1 + w->var[k];
        se[k] = sqrt(fmax(m2 - m1 * m1, 0) / DRAWS);
    }
    free(y);
}

/* Whether the variance from the coefficients var is the drawn one within
 * 3 standard errors (and rounding). */
static int as_drawn(double var, double drawn, double se)
{
    return fabs(var - drawn) <= 3 * se + 1e-12 * fabs(drawn);
}

/* Whether mean and var are the closed forms (want_mean, v) within what
 * the validation error eps allows (and rounding). */
static int within_error(double mean, double var, double want_mean, double v, double eps)
{
    double rounding = 1e-12 * (fabs(want_mean) + v);
    return fabs(mean - want_mean) <= sqrt(eps * v) + rounding &&
           fabs(var - v) <= (2 * sqrt(eps) + eps) * v + rounding;
}

static double identity(const double *x)
{
    return x[0];
}

static double square(const double *x)
{
    return x[0] * x[0];
}

/* One input of distribution d (named), its raw moments m: every method and
 * transform on y = x and y = x^2. */
static void check_input(const char *name, const mq_dist *d, const double *m)
{
    double want_mean[2] = { m[1], m[2] };
    double want_var[2] = { m[2] - m[1] * m[1], m[4] - m[2] * m[2] };
    mq_design design;
    mq_study *study = study_of(d, 1, identity, square, &design);
    double (*const outputs[2])(const double *) = { identity, square };
    draws w;
    CHECK(draws_make(&w, d, 1, 2, outputs, want_var) == 0, "out of memory");
    for (size_t i = 0; study && w.xi && w.truth && i < sizeof methods / sizeof *methods; i++)
        for (int transform = 0; transform < 2; transform++) {
            const mq_component *c = component(reg, MQ_KIND_SURROGATE, methods[i]);
            mq_params *opt = transform_options(c, transform);
            mq_error err;
            mq_surrogate *s = mq_surrogate_fit(c, opt, study, &err);
            CHECK(s != NULL, "%s %s: %s", name, methods[i], err.msg);
            double drawn[2], se[2];
            if (s && transform)
                drawn_variances(s, &w, drawn, se);
            for (int k = 0; s && k < 2; k++) {
                double mean, var;
                CHECK(mq_surrogate_moments(s, k, &mean, &var, &err) == MQ_OK, "%s", err.msg);
                double v = want_var[k], eps = mq_surrogate_validation(s, k);
                const char *y = k ? "x^2" : "x";
                if (!transform && d->kind == MQ_DIST_LOGNORMAL) { /* exp of its normal germ */
                    CHECK(within_error(mean, var, want_mean[k], v, eps), "%s %s none, y = %s: "
                          "mean %.17g (want %.17g), variance %.17g (want %.17g), beyond the "
                          "validation error %.3g", name, methods[i], y, mean, want_mean[k], var,
                          v, eps);
                    continue;
                }
                if (!transform) {
                    CHECK(fabs(mean - want_mean[k]) <= 1e-10 * (fabs(want_mean[k]) + sqrt(v)) &&
                              fabs(var - v) <= 1e-10 * v,
                          "%s %s none, y = %s: mean %.17g (want %.17g), variance %.17g (want "
                          "%.17g)", name, methods[i], y, mean, want_mean[k], var, v);
                    continue;
                }
                printf("%-24s %-4s uniform y = %-3s variance %.6g, of draws %.6g +- %.2g, "
                       "closed form %.6g, validation error %.2g\n", name, methods[i], y, var,
                       drawn[k], se[k], v, eps);
                CHECK(as_drawn(var, drawn[k], se[k]), "%s %s uniform, y = %s: variance "
                      "%.17g, of draws %.17g +- %.3g", name, methods[i], y, var, drawn[k], se[k]);
                CHECK(within_error(mean, var, want_mean[k], v, eps), "%s %s uniform, y = %s: mean "
                      "%.17g (want %.17g), variance %.17g (want %.17g), beyond the validation "
                      "error %.3g", name, methods[i], y, mean, want_mean[k], var, v, eps);
            }
            mq_surrogate_free(s);
            mq_params_free(opt);
        }
    draws_free(&w);
    mq_study_free(study);
    mq_design_free(&design);
}

/* A parametric distribution, prepared, through check_input. */
static void check_parametric(const char *name, mq_dist d, const double *m)
{
    mq_error err;
    CHECK(mq_dist_prepare(&d, &err) == MQ_OK, "%s: %s", name, err.msg);
    check_input(name, &d, m);
    mq_dist_release(&d);
}

static double beta_and_normal(const double *x)
{
    return 10 * x[0] + 0.5 * x[1];
}

/* Surrogate s of study (method c, options opt), which maps a beta germ,
 * saved and loaded back answers the same; its bytes with the transform of
 * the normal germs alone (1 where 2 is saved, as before the families were
 * mapped) are refused, naming both. */
static void check_saved(const mq_component *c, const mq_params *opt, mq_study *study,
                        mq_surrogate *s)
{
    mq_error err;
    size_t len, len2;
    CHECK(mq_surrogate_save(s, NULL, 0, &len, &err) == MQ_OK, "%s", err.msg);
    unsigned char *bytes = malloc(len);
    CHECK(bytes && mq_surrogate_save(s, bytes, len, &len2, &err) == MQ_OK, "%s", err.msg);
    mq_surrogate *back = bytes ? mq_surrogate_load(c, opt, study, bytes, len, NULL, &err) : NULL;
    CHECK(back != NULL, "%s", err.msg);
    double xi[2] = { 0.7, -1.3 }, y1 = 0, y2 = 1;
    if (back) {
        mq_surrogate_eval(s, 1, xi, 0, 1, &y1, &err);
        mq_surrogate_eval(back, 1, xi, 0, 1, &y2, &err);
    }
    CHECK(y1 == y2, "loaded back: %.17g, saved %.17g", y2, y1);
    mq_surrogate_free(back);
    double transform; /* the fifth double after the 16-byte tag */
    memcpy(&transform, bytes + 16 + 4 * sizeof(double), sizeof transform);
    CHECK(transform == 2, "saved transform %g, want 2 (a family mapped)", transform);
    transform = 1;
    memcpy(bytes + 16 + 4 * sizeof(double), &transform, sizeof transform);
    CHECK(mq_surrogate_load(c, opt, study, bytes, len, NULL, &err) == NULL,
          "the transform of the normal germs alone loaded");
    CHECK_CONTAINS(err.msg, "transform uniform (every germ with a density), got");
    CHECK_CONTAINS(err.msg, "transform uniform (normal germs)");
    free(bytes);
}

/* y = 10 b + 0.5 n: the variance against draws, S_b against its closed
 * form; the fit saved and loaded. */
static void check_sobol(void)
{
    mq_dist in[2] = { { MQ_DIST_BETA, 2, 5, 0, 0.2, 0 }, { MQ_DIST_NORMAL, 0, 1, 0, 0, 0 } };
    mq_error err;
    CHECK(mq_dist_prepare(&in[0], &err) == MQ_OK && mq_dist_prepare(&in[1], &err) == MQ_OK,
          "%s", err.msg);
    double m[TOP + 1];
    beta_moments(2, 5, 0, 0.2, m);
    double vb = 100 * (m[2] - m[1] * m[1]), want = vb / (vb + 0.25);
    mq_design design;
    mq_study *study = study_of(in, 2, beta_and_normal, NULL, &design);
    double (*const outputs[1])(const double *) = { beta_and_normal }, var_y = vb + 0.25;
    draws w;
    CHECK(draws_make(&w, in, 2, 1, outputs, &var_y) == 0, "out of memory");
    for (size_t i = 0; study && w.xi && w.truth && i < sizeof methods / sizeof *methods; i++) {
        const mq_component *c = component(reg, MQ_KIND_SURROGATE, methods[i]);
        mq_params *opt = transform_options(c, 1);
        mq_surrogate *s = mq_surrogate_fit(c, opt, study, &err);
        CHECK(s != NULL, "%s: %s", methods[i], err.msg);
        double mean, var, drawn, se, first[2], total[2];
        CHECK(s && mq_surrogate_moments(s, 0, &mean, &var, &err) == MQ_OK &&
                  mq_surrogate_sobol(s, 0, first, total, &err) == MQ_OK,
              "%s: %s", methods[i], err.msg);
        if (!s)
            continue;
        drawn_variances(s, &w, &drawn, &se);
        double eps = mq_surrogate_validation(s, 0);
        printf("y = 10 b + 0.5 n, %-4s uniform: S_b %.4f (closed form %.4f), variance %.6g, of "
               "draws %.6g +- %.2g, validation error %.2g\n", methods[i], first[0], want, var,
               drawn, se, eps);
        CHECK(as_drawn(var, drawn, se), "%s: variance %.17g, of draws %.17g +- %.3g",
              methods[i], var, drawn, se);
        CHECK(fabs(first[0] - want) <= eps / (1 - eps), "%s: S_b %.6f, want %.6f (validation "
              "error %.3g)", methods[i], first[0], want, eps);
        check_saved(c, opt, study, s);
        mq_surrogate_free(s);
        mq_params_free(opt);
    }
    draws_free(&w);
    mq_study_free(study);
    mq_design_free(&design);
    mq_dist_release(&in[0]);
    mq_dist_release(&in[1]);
}

/* The empirical and tabulated inputs, which keep their own polynomials. */
static void check_tables(void)
{
    enum { N = 300 };
    double data[N], q[N], m[TOP + 1];
    for (int i = 0; i < N; i++) {
        double u = (i + 0.5) / N;
        data[i] = 1 + 0.5 * log(u / (1 - u)) + 0.3 * sin(i); /* unsorted */
        q[i] = -log(1 - u);                                  /* the unit exponential's */
    }
    mq_dist d;
    mq_error err;
    CHECK(mq_dist_empirical(&d, data, N, &err) == MQ_OK, "%s", err.msg);
    empirical_moments(data, N, m);
    check_input("empirical(300 values)", &d, m);
    mq_dist_release(&d);
    CHECK(mq_dist_tabulated(&d, q, N, &err) == MQ_OK, "%s", err.msg);
    tabulated_moments(q, N, m);
    check_input("tabulated(exponential)", &d, m);
    mq_dist_release(&d);
}

int main(void)
{
    mq_error err;
    reg = mq_registry_new(&err);
    CHECK(reg != NULL, "%s", err.msg);
    double m[TOP + 1];
    normal_moments(1, 2, m);
    check_parametric("normal(1, 2)", (mq_dist){ MQ_DIST_NORMAL, 1, 2, 0, 0, 0 }, m);
    beta_moments(1, 1, -1, 3, m); /* beta(1, 1) is uniform */
    check_parametric("uniform(-1, 3)", (mq_dist){ MQ_DIST_UNIFORM, -1, 3, 0, 0, 0 }, m);
    for (int j = 0; j <= TOP; j++)
        m[j] = exp(0.1 * j + 0.125 * j * j); /* E exp(j X), X normal(0.1, 0.5) */
    check_parametric("lognormal(0.1, 0.5)", (mq_dist){ MQ_DIST_LOGNORMAL, 0.1, 0.5, 0, 0, 0 }, m);
    beta_moments(2, 5, 0, 1, m);
    check_parametric("beta(2, 5)", (mq_dist){ MQ_DIST_BETA, 2, 5, 0, 1, 0 }, m);
    beta_moments(0.5, 0.7, 1, 3, m);
    check_parametric("beta(0.5, 0.7, 1, 3)", (mq_dist){ MQ_DIST_BETA, 0.5, 0.7, 1, 3, 0 }, m);
    gamma_moments(3, 0.5, m);
    check_parametric("gamma(3, 0.5)", (mq_dist){ MQ_DIST_GAMMA, 3, 0.5, 0, 0, 0 }, m);
    triangular_moments(0, 1, 4, m);
    check_parametric("triangular(0, 1, 4)", (mq_dist){ MQ_DIST_TRIANGULAR, 0, 1, 4, 0, 0 }, m);
    truncnormal_moments(0, 1, -1, 2, m);
    check_parametric("truncnormal(0, 1, -1, 2)",
                     (mq_dist){ MQ_DIST_TRUNCNORMAL, 0, 1, -1, 2, 0 }, m);
    loguniform_moments(1, 10, m);
    check_parametric("loguniform(1, 10)", (mq_dist){ MQ_DIST_LOGUNIFORM, 1, 10, 0, 0, 0 }, m);
    weibull_moments(1.5, 2, m);
    check_parametric("weibull(1.5, 2)", (mq_dist){ MQ_DIST_WEIBULL, 1.5, 2, 0, 0, 0 }, m);
    check_tables();
    check_sobol();
    mq_registry_free(reg);
    return check_report("test_transform");
}
