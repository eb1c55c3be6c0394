/*
 * distributions.c - the CDF, quantile function, support, moments and
 * parameter checks of the distributions beyond the normal, uniform and
 * lognormal: their germs and polynomials are their own (family.c). The
 * quantiles of beta and gamma invert their regularized incomplete functions
 * by bisection, to the last bits. A truncated normal in a tail (both bounds
 * on one side of mu) works with the upper tail Q = 1 - Phi relative to its
 * value at the near bound, through the Mills ratio Q / phi, so that
 * [8.5, 9] or [30, 31] sigmas lose no digits to Phi(b) - Phi(a); its mean
 * and variance are sums over the density relative to the near bound.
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
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "distributions.h"
#include "gauss_rules.h"
#include "normal.h"

#define SQRT_2PI 2.50662827463100050242
#define SQRT1_2 0.70710678118654752440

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

/* ---- the truncated normal ------------------------------------------------ */

/* The Mills ratio R(x) = Q(x) / phi(x) of the standard normal for x >= 0:
 * below 3 from erfc, with exp(x^2 / 2) of x^2 split exactly in two (its
 * rounding would cost x^2 ulps); from 3 on by the continued fraction
 * 1 / (x + 1 / (x + 2 / (x + 3 / (x + ...)))) (modified Lentz), of 52
 * terms at 3 and fewer beyond. */
static double mills(double x)
{
    if (x < 3) {
        double h = x * x, l = fma(x, x, -h);
        return 0.5 * erfc(x * SQRT1_2) * exp(0.5 * h) * exp(0.5 * l) * SQRT_2PI;
    }
    if (isinf(x))
        return 0;
    const double tiny = 1e-300;
    double f = x, c = x, dd = 0;
    for (int n = 1; n < 200; n++) {
        dd = x + n * dd;
        dd = 1 / (fabs(dd) < tiny ? tiny : dd);
        c = x + n / c;
        c = fabs(c) < tiny ? tiny : c;
        double del = c * dd;
        f *= del;
        if (fabs(del - 1) < 1e-16)
            break;
    }
    return 1 / f;
}

/* A truncated normal in standard units: bounds [a, b] = (lo - mu, hi -
 * mu) / sigma, reflected (z -> -z, flip -1) when b <= 0 so that b > 0.
 * In a tail (a >= 0) its numbers are relative to the near bound: ra =
 * R(a), logsb = log(Q(b) / Q(a)) and mass = 1 - Q(b) / Q(a); in the centre
 * (a < 0 < b) pa = Phi(a), pb = Phi(b) and mass = pb - pa. */
typedef struct {
    double a, b;
    int flip, tail;
    double ra, logsb, pa, pb, mass;
} tnorm;

/* log(Q(y) / Q(a)) for y in [a, b] of a tail, ry = R(y). */
static double tail_log_at(const tnorm *t, double y, double ry)
{
    if (y <= t->a)
        return 0;
    if (isinf(y))
        return -INFINITY;
    return -0.5 * (y - t->a) * (y + t->a) + log(ry / t->ra);
}

static double tail_log(const tnorm *t, double y)
{
    return tail_log_at(t, y, mills(y));
}

static tnorm tnorm_of(const mq_dist *d)
{
    tnorm t = { (d->p3 - d->p1) / d->p2, (d->p4 - d->p1) / d->p2, 1, 0, 0, 0, 0, 0, 0 };
    if (t.b <= 0) {
        double a = t.a;
        t.a = -t.b;
        t.b = -a;
        t.flip = -1;
    }
    t.tail = t.a >= 0;
    if (t.tail) {
        t.ra = mills(t.a);
        t.logsb = tail_log(&t, t.b);
        t.mass = -expm1(t.logsb);
    } else {
        t.pa = mq_normal_cdf(t.a);
        t.pb = mq_normal_cdf(t.b);
        t.mass = t.pb - t.pa;
    }
    return t;
}

/* The CDF of t at the standard z. */
static double tnorm_cdf(const tnorm *t, double z)
{
    if (isnan(z))
        return NAN;
    if (!t->tail)
        return fmin(1, fmax(0, (mq_normal_cdf(z) - t->pa) / t->mass));
    double y = t->flip * z;
    if (y <= t->a)
        return t->flip > 0 ? 0 : 1;
    if (y >= t->b)
        return t->flip > 0 ? 1 : 0;
    double ls = tail_log(t, y); /* below y: 1 - Q(y) / Q(a); above: Q(y) / Q(a) - Q(b) / Q(a) */
    double p = t->flip > 0 ? -expm1(ls) : exp(ls) * -expm1(t->logsb - ls);
    return fmin(1, fmax(0, p / t->mass));
}

/* The standard z where the CDF of t reaches u (v = 1 - u): in a tail by
 * Newton's method on log(Q(y) / Q(a)), which is concave: after its first
 * step it closes in from above, its derivative -1 / R(y). */
static double tnorm_quantile(const tnorm *t, double u, double v)
{
    if (!t->tail) {
        double p = t->pa + u * t->mass;
        return mq_normal_quantile(fmin(fmax(p, 1e-300), 1 - 1e-16));
    }
    if (t->flip < 0) { /* the reflected variable's quantile at v */
        double w = u;
        u = v;
        v = w;
    }
    double y;
    if (!(u > 0)) {
        y = t->a;
    } else if (!(v > 0)) {
        y = t->b;
    } else {
        double target = u < 0.5 ? log1p(-u * t->mass) : log(v + u * exp(t->logsb));
        y = t->a;
        for (int it = 0; it < 100; it++) {
            double ry = mills(y), next = y + (tail_log_at(t, y, ry) - target) * ry;
            next = fmin(t->b, fmax(t->a, next));
            if (!(fabs(next - y) > 2e-16 * fabs(next)))
                break;
            y = next;
        }
    }
    return t->flip * y;
}

/* The 32-point Gauss-Legendre rule on [-1, 1] (weights of sum 1), made
 * once. */
static double gl_x[32], gl_w[32];
static pthread_once_t gl_once = PTHREAD_ONCE_INIT;

static void make_rule(void)
{
    mq_gauss_legendre_rule(32, gl_x, gl_w, NULL);
}

/* The mean of t in standard units less c, the near bound a of a tail or 0
 * in the centre (times flip: the mean's offset from the bound that is its
 * own), and its variance. The density relative to phi(c) at z = c + s is exp(-c s -
 * s^2 / 2), summed by Gauss-Legendre panels over the s where it exceeds
 * e^-60 (panels of at most e^-2.5 of decay), the variance about the mean
 * in a second pass: no sum cancels, however far the tail. */
static void tnorm_moments(const tnorm *t, double *mean, double *var)
{
    pthread_once(&gl_once, make_rule);
    double c = t->tail ? t->a : 0;
    double reach = 120 / (c + hypot(c, sqrt(120.0))); /* c s + s^2 / 2 = 60 */
    double lo = fmax(t->a - c, t->tail ? 0 : -reach), hi = fmin(t->b - c, reach);
    int panels = (int)fmin(256, fmax(1, ceil((hi - lo) / (reach / 24))));
    double h = (hi - lo) / panels, s0 = 0, s1 = 0, s2 = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int p = 0; p < panels; p++)
            for (int j = 0; j < 32; j++) {
                double s = lo + (p + 0.5) * h + 0.5 * h * gl_x[j];
                double w = h * gl_w[j] * exp(-c * s - 0.5 * s * s);
                if (pass == 0) {
                    s0 += w;
                    s1 += w * s;
                } else {
                    s2 += w * (s - s1 / s0) * (s - s1 / s0);
                }
            }
    *mean = t->flip * (s1 / s0);
    *var = s2 / s0;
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
        tnorm t = tnorm_of(d);
        return tnorm_cdf(&t, (x - d->p1) / d->p2);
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
        tnorm t = tnorm_of(d);
        return fmin(d->p4, fmax(d->p3, d->p1 + d->p2 * tnorm_quantile(&t, u, v)));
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
    case MQ_DIST_TRUNCNORMAL: {
        tnorm t = tnorm_of(d);
        double m, v;
        tnorm_moments(&t, &m, &v); /* from the near bound, which is exact */
        *mean = (!t.tail ? d->p1 : t.flip > 0 ? d->p3 : d->p4) + d->p2 * m;
        *var = d->p2 * d->p2 * v;
        return;
    }
    case MQ_DIST_WEIBULL: {
        double g1 = tgamma(1 + 1 / d->p1);
        *mean = d->p2 * g1;
        *var = d->p2 * d->p2 * g1 * g1 * weibull_spread(1 / d->p1);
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
        if (!(tnorm_of(d).mass > 0))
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
