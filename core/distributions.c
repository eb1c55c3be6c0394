/*
 * distributions.c - the CDF, quantile function, support, moments and
 * parameter checks of the distributions beyond the normal, uniform and
 * lognormal: their germs and polynomials are their own (family.c). The
 * quantiles of beta and gamma invert their regularized incomplete functions
 * by bisection, to the last bits.
 *
 *   beta(alpha, beta, a, b)        on [a, b]
 *   gamma(k, theta)                shape k, scale theta
 *   triangular(a, c, b)            mode c in [a, b]
 *   truncnormal(mu, sigma, lo, hi) the normal restricted to [lo, hi]
 *   weibull(k, lambda)             shape k, scale lambda
 *   loguniform(a, b)               log x uniform on [log a, log b], 0 < a < b
 */
#include <math.h>
#include <stdio.h>

#include "distributions.h"

/* Phi(z), through the germ CDF. */
static double normal_cdf(double z)
{
    return mq_germ_cdf(MQ_GERM_NORMAL, z);
}

/* Phi^-1, through the germ quantile (in (0, 1)). */
static double normal_quantile(double p)
{
    return mq_germ_quantile(MQ_GERM_NORMAL, p);
}

/* Continued fraction of the incomplete beta function (modified Lentz). */
static double beta_fraction(double a, double b, double x)
{
    const double tiny = 1e-300;
    double qab = a + b, qap = a + 1, qam = a - 1, c = 1, d = 1 - qab * x / qap;
    d = 1 / (fabs(d) < tiny ? tiny : d);
    double h = d;
    for (int m = 1; m <= 300; m++) {
        int m2 = 2 * m;
        double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
        d = 1 + aa * d;
        c = 1 + aa / c;
        d = 1 / (fabs(d) < tiny ? tiny : d);
        c = fabs(c) < tiny ? tiny : c;
        h *= d * c;
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
        d = 1 + aa * d;
        c = 1 + aa / c;
        d = 1 / (fabs(d) < tiny ? tiny : d);
        c = fabs(c) < tiny ? tiny : c;
        double del = d * c;
        h *= del;
        if (fabs(del - 1) < 1e-16)
            break;
    }
    return h;
}

/* The regularized incomplete beta function I_x(a, b). */
static double incomplete_beta(double a, double b, double x)
{
    if (x <= 0)
        return 0;
    if (x >= 1)
        return 1;
    double front = exp(lgamma(a + b) - lgamma(a) - lgamma(b) + a * log(x) + b * log1p(-x));
    if (x < (a + 1) / (a + b + 2))
        return front * beta_fraction(a, b, x) / a;
    return 1 - front * beta_fraction(b, a, 1 - x) / b;
}

/* The regularized lower incomplete gamma function P(a, x). */
static double incomplete_gamma(double a, double x)
{
    if (x <= 0)
        return 0;
    double front = exp(-x + a * log(x) - lgamma(a));
    if (x < a + 1) { /* the series */
        double term = 1 / a, sum = term;
        for (int n = 1; n < 1000 && fabs(term) > 1e-17 * fabs(sum); n++) {
            term *= x / (a + n);
            sum += term;
        }
        return fmin(1, front * sum);
    }
    const double tiny = 1e-300; /* the continued fraction of Q = 1 - P (Lentz) */
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 1000; i++) {
        double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        d = fabs(d) < tiny ? tiny : d;
        c = b + an / c;
        c = fabs(c) < tiny ? tiny : c;
        d = 1 / d;
        double del = d * c;
        h *= del;
        if (fabs(del - 1) < 1e-16)
            break;
    }
    return fmax(0, 1 - front * h);
}

/* The x in [lo, hi] where the increasing cdf(x) reaches p, by bisection. */
static double invert(double (*cdf)(const mq_dist *, double), const mq_dist *d, double p,
                     double lo, double hi)
{
    for (int it = 0; it < 200 && hi - lo > 1e-15 * (fabs(lo) + fabs(hi)); it++) {
        double mid = 0.5 * (lo + hi);
        if (cdf(d, mid) < p)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

/* The CDF of d at x. */
static double cdf(const mq_dist *d, double x)
{
    switch (d->kind) {
    case MQ_DIST_BETA:
        return incomplete_beta(d->p1, d->p2, (x - d->p3) / (d->p4 - d->p3));
    case MQ_DIST_GAMMA:
        return incomplete_gamma(d->p1, x / d->p2);
    case MQ_DIST_TRIANGULAR: {
        double a = d->p1, c = d->p2, b = d->p3;
        if (x <= a)
            return 0;
        if (x >= b)
            return 1;
        return x <= c ? (x - a) * (x - a) / ((b - a) * (c - a))
                      : 1 - (b - x) * (b - x) / ((b - a) * (b - c));
    }
    case MQ_DIST_TRUNCNORMAL: {
        double lo = normal_cdf((d->p3 - d->p1) / d->p2);
        double hi = normal_cdf((d->p4 - d->p1) / d->p2);
        return (normal_cdf((x - d->p1) / d->p2) - lo) / (hi - lo);
    }
    case MQ_DIST_WEIBULL:
        return x <= 0 ? 0 : -expm1(-pow(x / d->p2, d->p1));
    case MQ_DIST_LOGUNIFORM:
        return x <= d->p1 ? 0 : x >= d->p2 ? 1 : log(x / d->p1) / log(d->p2 / d->p1);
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
    case MQ_DIST_BETA:
        return d->p3 + (d->p4 - d->p3) * invert(cdf, &(mq_dist){ MQ_DIST_BETA, d->p1, d->p2, 0,
                                                                1, 0 }, u, 0, 1);
    case MQ_DIST_GAMMA: {
        double hi = d->p2 * (d->p1 + 10 * sqrt(d->p1) + 10);
        while (cdf(d, hi) < u && hi < 1e300)
            hi *= 2;
        return invert(cdf, d, u, 0, hi);
    }
    case MQ_DIST_TRIANGULAR: {
        double a = d->p1, c = d->p2, b = d->p3, f = (c - a) / (b - a);
        return u < f ? a + sqrt(u * (b - a) * (c - a)) : b - sqrt(v * (b - a) * (b - c));
    }
    case MQ_DIST_TRUNCNORMAL: {
        double lo = normal_cdf((d->p3 - d->p1) / d->p2);
        double hi = normal_cdf((d->p4 - d->p1) / d->p2);
        double p = lo + u * (hi - lo);
        double x = d->p1 + d->p2 * normal_quantile(fmin(fmax(p, 1e-300), 1 - 1e-16));
        return fmin(d->p4, fmax(d->p3, x));
    }
    case MQ_DIST_WEIBULL:
        return d->p2 * pow(-log(v), 1 / d->p1);
    case MQ_DIST_LOGUNIFORM:
        return d->p1 * exp(u * log(d->p2 / d->p1));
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

void mq_transformed_moments(const mq_dist *d, double *mean, double *var)
{
    switch (d->kind) {
    case MQ_DIST_BETA: {
        double a = d->p1, b = d->p2, w = d->p4 - d->p3;
        *mean = d->p3 + w * a / (a + b);
        *var = w * w * a * b / ((a + b) * (a + b) * (a + b + 1));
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
    case MQ_DIST_TRUNCNORMAL: {
        double al = (d->p3 - d->p1) / d->p2, be = (d->p4 - d->p1) / d->p2;
        double z = normal_cdf(be) - normal_cdf(al);
        double pa = exp(-al * al / 2) / sqrt(2 * 3.14159265358979323846);
        double pb = exp(-be * be / 2) / sqrt(2 * 3.14159265358979323846);
        double r = (pa - pb) / z;
        double al_pa = isfinite(al) ? al * pa : 0, be_pb = isfinite(be) ? be * pb : 0;
        *mean = d->p1 + d->p2 * r;
        *var = d->p2 * d->p2 * (1 + (al_pa - be_pb) / z - r * r);
        return;
    }
    case MQ_DIST_WEIBULL: {
        double g1 = tgamma(1 + 1 / d->p1), g2 = tgamma(1 + 2 / d->p1);
        *mean = d->p2 * g1;
        *var = d->p2 * d->p2 * (g2 - g1 * g1);
        return;
    }
    case MQ_DIST_LOGUNIFORM: {
        double l = log(d->p2 / d->p1);
        *mean = (d->p2 - d->p1) / l;
        *var = (d->p2 * d->p2 - d->p1 * d->p1) / (2 * l) - *mean * *mean;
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
        if (!(normal_cdf((d->p4 - d->p1) / d->p2) -
                  normal_cdf((d->p3 - d->p1) / d->p2) > 1e-300))
            return mq_error_set(err, MQ_ERR_INVALID, "lo, hi: expected bounds the normal "
                                "reaches, got [%g, %g], beyond 37 sigmas of mu", d->p3, d->p4);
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
    double mean, var;
    mq_transformed_moments(d, &mean, &var);
    if (!isfinite(mean) || !isfinite(var))
        return mq_error_set(err, MQ_ERR_INVALID, "parameters: expected a distribution of "
                            "finite mean and variance, got mean %g, variance %g", mean, var);
    return MQ_OK;
}
