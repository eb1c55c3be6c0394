/*
 * distributions.c - the CDF, quantile function, support, moments and
 * parameter checks of the distributions beyond the normal, uniform and
 * lognormal: their germs and polynomials are their own (family.c). Beta
 * and gamma go through the incomplete functions and their inverses
 * (incomplete.c), the truncated normal through its band integrals
 * (truncnormal.c); the others are in closed form, each quantile written
 * from the end of the support its probability is nearest, so that both
 * tails keep their digits: Weibull's from -log1p(-u) in the lower half and
 * -log(1 - u) in the upper, the log-uniform's as a power of b / a from a or
 * from b.
 *
 *   beta(alpha, beta, a, b)        on [a, b]
 *   gamma(k, theta)                shape k, scale theta
 *   triangular(a, c, b)            mode c in [a, b]
 *   truncnormal(mu, sigma, lo, hi) the normal restricted to [lo, hi]
 *   weibull(k, lambda)             shape k, scale lambda
 *   loguniform(a, b)               log x uniform on [log a, log b], 0 < a < b
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "distributions.h"
#include "incomplete.h"
#include "truncnormal.h"

/* log(b / a) of a log-uniform distribution, without overflow or
 * cancelling. */
static double log_width(const mq_dist *d)
{
    double r = (d->p2 - d->p1) / d->p1;
    return isfinite(r) ? log1p(r) : log(d->p2) - log(d->p1);
}

/* The CDF of d at x. */
static double cdf(const mq_dist *d, double x)
{
    switch (d->kind) {
    case MQ_DIST_BETA: {
        double w = d->p4 - d->p3, lp, lq, front;
        if (isnan(x))
            return NAN;
        mq_beta_log_tails(d->p1, d->p2, (x - d->p3) / w, (d->p4 - x) / w, &lp, &lq, &front);
        return exp(lp);
    }
    case MQ_DIST_GAMMA: {
        double lp, lq, front;
        if (isnan(x))
            return NAN;
        mq_gamma_log_tails(d->p1, x / d->p2, &lp, &lq, &front);
        return exp(lp);
    }
    case MQ_DIST_TRIANGULAR: {
        double a = d->p1, c = d->p2, b = d->p3;
        if (x <= a)
            return 0;
        if (x >= b)
            return 1;
        return x <= c ? (x - a) * (x - a) / ((b - a) * (c - a))
                      : 1 - (b - x) * (b - x) / ((b - a) * (b - c));
    }
    case MQ_DIST_TRUNCNORMAL:
        return mq_truncnormal_cdf(d, x);
    case MQ_DIST_WEIBULL:
        return x <= 0 ? 0 : -expm1(-pow(x / d->p2, d->p1));
    case MQ_DIST_LOGUNIFORM:
        return x <= d->p1 ? 0 : x >= d->p2 ? 1 : log(x / d->p1) / log_width(d);
    default:
        return NAN;
    }
}

double mq_transformed_cdf(const mq_dist *d, double x)
{
    return cdf(d, x);
}

double mq_transformed_quantile(const mq_dist *d, double u, double v)
{
    switch (d->kind) {
    case MQ_DIST_BETA: {
        int from_one;
        double w = d->p4 - d->p3, t = mq_beta_quantile(d->p1, d->p2, u, v, &from_one);
        if (!(u > 0) || !(v > 0))
            return u > 0 ? d->p4 : d->p3;
        return from_one ? fmax(d->p3, d->p4 - w * t) : fmin(d->p4, d->p3 + w * t);
    }
    case MQ_DIST_GAMMA:
        return d->p2 * mq_gamma_quantile(d->p1, u, v);
    case MQ_DIST_TRIANGULAR: {
        double a = d->p1, c = d->p2, b = d->p3, f = (c - a) / (b - a);
        return u < f ? a + sqrt(u * (b - a) * (c - a)) : b - sqrt(v * (b - a) * (b - c));
    }
    case MQ_DIST_TRUNCNORMAL:
        return mq_truncnormal_quantile(d, u, v);
    case MQ_DIST_WEIBULL:
        return d->p2 * pow(u <= v ? -log1p(-u) : -log(v), 1 / d->p1);
    case MQ_DIST_LOGUNIFORM:
        return u <= v ? fmin(d->p2, d->p1 * exp(u * log_width(d)))
                      : fmax(d->p1, d->p2 * exp(-v * log_width(d)));
    default:
        return NAN;
    }
}

void mq_transformed_support(const mq_dist *d, double *lo, double *hi)
{
    *lo = 0;
    *hi = INFINITY;
    switch (d->kind) {
    case MQ_DIST_BETA:
    case MQ_DIST_TRUNCNORMAL:
        *lo = d->p3;
        *hi = d->p4;
        break;
    case MQ_DIST_TRIANGULAR:
        *lo = d->p1;
        *hi = d->p3;
        break;
    case MQ_DIST_LOGUNIFORM:
        *lo = d->p1;
        *hi = d->p2;
        break;
    default:
        break;
    }
}

/* h coth h - 1, for h > 0: by its series sum 2^2n B_2n h^2n / (2n)! up to
 * h = 0.3 (the first term cancels beyond in the closed form), then in
 * closed form. */
static double coth_excess(double h)
{
    if (h > 0.3)
        return h / tanh(h) - 1;
    static const double c[] = { 1.0 / 3, -1.0 / 45, 2.0 / 945, -1.0 / 4725, 2.0 / 93555,
                                -1382.0 / 638512875, 4.0 / 18243225, -3617.0 / 162820783125,
                                87734.0 / 38979295480125 };
    double h2 = h * h, sum = 0;
    for (int n = 8; n >= 0; n--)
        sum = sum * h2 + c[n];
    return sum * h2;
}

/* Gamma(1 + 2h) / Gamma(1 + h)^2 - 1, the variance of a Weibull
 * distribution of shape k = 1 / h over its squared mean: for small h (k >=
 * 20) by the series of its logarithm, lgamma(1 + 2h) - 2 lgamma(1 + h) =
 * sum over n >= 2 of (-1)^n zeta(n) (2^n - 2) h^n / n, whose terms do not
 * cancel as Gamma(1 + 2h) - Gamma(1 + h)^2 does (all of them for k = 1e8). */
static double weibull_spread(double h)
{
    if (h > 0.05)
        return expm1(lgamma(1 + 2 * h) - 2 * lgamma(1 + h));
    static const double zeta[] = { 0, 0, 1.6449340668482264, 1.2020569031595943,
                                   1.0823232337111382, 1.0369277551433699, 1.0173430619844491,
                                   1.0083492773819228, 1.0040773561979443, 1.0020083928260822,
                                   1.0009945751278181, 1.0004941886041195, 1.0002460865533080,
                                   1.0001227133475785, 1.0000612481350587, 1.0000305882363070,
                                   1.0000152822594087, 1.0000076371976379, 1.0000038172932650 };
    double sum = 0, hn = h, two = 2;
    for (int n = 2; n < (int)(sizeof zeta / sizeof *zeta); n++) {
        hn *= h;
        two *= 2;
        sum += (n % 2 ? -1 : 1) * zeta[n] * (two - 2) / n * hn;
    }
    return expm1(sum);
}

void mq_transformed_moments(const mq_dist *d, double *mean, double *var)
{
    switch (d->kind) {
    case MQ_DIST_BETA: { /* as ratios, which hold for shapes up to 1e308 */
        double a = d->p1, b = d->p2, w = d->p4 - d->p3, fa = a / (a + b), fb = b / (a + b);
        *mean = d->p3 + w * fa;
        *var = w * w * fa * (fb / (a + b + 1));
        return;
    }
    case MQ_DIST_GAMMA:
        *mean = d->p1 * d->p2;
        *var = d->p1 * d->p2 * d->p2;
        return;
    case MQ_DIST_TRIANGULAR: {
        double a = d->p1, c = d->p2, b = d->p3;
        *mean = (a + b + c) / 3;
        *var = (a * a + b * b + c * c - a * b - a * c - b * c) / 18;
        return;
    }
    case MQ_DIST_TRUNCNORMAL:
        mq_truncnormal_moments(d, mean, var);
        return;
    case MQ_DIST_WEIBULL: {
        double g1 = tgamma(1 + 1 / d->p1);
        *mean = d->p2 * g1;
        *var = d->p2 * d->p2 * g1 * g1 * weibull_spread(1 / d->p1);
        return;
    }
    case MQ_DIST_LOGUNIFORM: { /* var = mean^2 (h coth h - 1), h = log(b / a) / 2 */
        double l = log_width(d);
        *mean = (d->p2 - d->p1) / l;
        *var = *mean * *mean * coth_excess(0.5 * l);
        return;
    }
    default:
        *mean = *var = NAN;
    }
}

/* MQ_OK when x is a finite number (> 0 with positive): else an error. */
static mq_errcode need(const char *field, double x, int positive, mq_error *err)
{
    if (isfinite(x) && (!positive || x > 0))
        return MQ_OK;
    char given[32];
    mq_format_number(x, given, sizeof given);
    return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a finite number%s, got %s", field,
                        positive ? " > 0" : "", given);
}

mq_errcode mq_transformed_check(const mq_dist *d, mq_error *err)
{
    mq_errcode rc = MQ_OK;
    switch (d->kind) {
    case MQ_DIST_BETA:
        if ((rc = need("alpha", d->p1, 1, err)) || (rc = need("beta", d->p2, 1, err)) ||
            (rc = need("a", d->p3, 0, err)) || (rc = need("b", d->p4, 0, err)))
            return rc;
        if (!(d->p4 > d->p3))
            return mq_error_set(err, MQ_ERR_INVALID, "b: expected a number > a = %g, got %g",
                                d->p3, d->p4);
        break;
    case MQ_DIST_GAMMA:
    case MQ_DIST_WEIBULL:
        if ((rc = need("k", d->p1, 1, err)) ||
            (rc = need(d->kind == MQ_DIST_GAMMA ? "theta" : "lambda", d->p2, 1, err)))
            return rc;
        break;
    case MQ_DIST_TRIANGULAR:
        if ((rc = need("a", d->p1, 0, err)) || (rc = need("c", d->p2, 0, err)) ||
            (rc = need("b", d->p3, 0, err)))
            return rc;
        if (!(d->p3 > d->p1))
            return mq_error_set(err, MQ_ERR_INVALID, "b: expected a number > a = %g, got %g",
                                d->p1, d->p3);
        if (d->p2 < d->p1 || d->p2 > d->p3)
            return mq_error_set(err, MQ_ERR_INVALID, "c: expected a mode in [%g, %g], got %g",
                                d->p1, d->p3, d->p2);
        break;
    case MQ_DIST_TRUNCNORMAL:
        if ((rc = need("mu", d->p1, 0, err)) || (rc = need("sigma", d->p2, 1, err)))
            return rc;
        if (isnan(d->p3) || isnan(d->p4) || !(d->p4 > d->p3))
            return mq_error_set(err, MQ_ERR_INVALID, "hi: expected a bound > lo = %g, got %g",
                                d->p3, d->p4);
        if (!mq_truncnormal_resolved(d))
            return mq_error_set(err, MQ_ERR_INVALID, "lo, hi: expected bounds whose interval "
                                "has a probability under normal(%g, %g) that double precision "
                                "holds, got [%g, %g], %g to %g sigmas from mu", d->p1, d->p2,
                                d->p3, d->p4, (d->p3 - d->p1) / d->p2, (d->p4 - d->p1) / d->p2);
        break;
    case MQ_DIST_LOGUNIFORM:
        if ((rc = need("a", d->p1, 1, err)) || (rc = need("b", d->p2, 1, err)))
            return rc;
        if (!(d->p2 > d->p1))
            return mq_error_set(err, MQ_ERR_INVALID, "b: expected a number > a = %g, got %g",
                                d->p1, d->p2);
        break;
    default:
        return mq_error_set(err, MQ_ERR_INVALID, "kind: unknown distribution %d", (int)d->kind);
    }
    /* a variance that is a normal double, and a spread of at least some hundred
     * doubles about the mean, whose values would be one or a few otherwise */
    double mean, var;
    mq_transformed_moments(d, &mean, &var);
    if (isfinite(mean) && isfinite(var) && var >= DBL_MIN && sqrt(var) >= 1e-13 * fabs(mean))
        return MQ_OK;
    static const char *const names[] = { [MQ_DIST_BETA] = "alpha, beta, a, b",
                                         [MQ_DIST_GAMMA] = "k, theta",
                                         [MQ_DIST_TRIANGULAR] = "a, c, b",
                                         [MQ_DIST_TRUNCNORMAL] = "mu, sigma, lo, hi",
                                         [MQ_DIST_WEIBULL] = "k, lambda",
                                         [MQ_DIST_LOGUNIFORM] = "a, b" };
    char given[160] = "", one[32];
    const double p[4] = { d->p1, d->p2, d->p3, d->p4 };
    for (int i = 0; i < (d->kind == MQ_DIST_BETA || d->kind == MQ_DIST_TRUNCNORMAL ? 4
                         : d->kind == MQ_DIST_TRIANGULAR ? 3 : 2); i++) {
        mq_format_number(p[i], one, sizeof one);
        size_t at = strlen(given);
        snprintf(given + at, sizeof given - at, "%s%s", i ? ", " : "", one);
    }
    if (isfinite(mean) && isfinite(var) && var >= DBL_MIN)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a spread that double precision "
                            "resolves, a standard deviation of at least 1e-13 of the mean, got "
                            "%s: mean %g, standard deviation %g", names[d->kind], given, mean,
                            sqrt(var));
    return mq_error_set(err, MQ_ERR_INVALID, "%s: expected parameters of a finite mean and a "
                        "variance > 0 in double precision, got %s: mean %g, variance %g",
                        names[d->kind], given, mean, var);
}
