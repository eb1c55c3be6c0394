/*
 * random.c - distributions and their germs: parameter checks, the map from
 * germ to physical value, the tables of empirical and tabulated
 * distributions, and each germ's quantile and CDF, passed on to the
 * standard normal (normal.c), the uniform, or the germ's family (family.c).
 */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "distributions.h"
#include "family.h"
#include "mavuq/uq.h"
#include "normal.h"

/* ---- distributions ------------------------------------------------------ */

/* Writes x into buf as messages show it ("nan" without a sign). */
static const char *show(double x, char *buf, size_t len)
{
    if (isnan(x))
        snprintf(buf, len, "nan");
    else
        snprintf(buf, len, "%g", x);
    return buf;
}

/* MQ_OK when x is finite; else an error naming field. */
static mq_errcode check_finite(const char *field, double x, mq_error *err)
{
    char got[32];
    if (isfinite(x))
        return MQ_OK;
    return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a finite number, got %s", field,
                        show(x, got, sizeof got));
}

/* MQ_OK when x is a finite number > 0; else an error naming field. */
static mq_errcode check_positive(const char *field, double x, mq_error *err)
{
    if (check_finite(field, x, err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (x > 0)
        return MQ_OK;
    return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a number > 0, got %g", field, x);
}

/* MQ_OK when the mean and variance of d are finite numbers: parameters
 * that are each finite may still overflow them (uniform(-1e308, 1e308):
 * b - a is infinite), and every statistic would then be NaN. */
static mq_errcode check_moments(const mq_dist *d, const char *param, mq_error *err)
{
    double mean, var;
    mq_dist_moments(d, &mean, &var);
    if (isfinite(mean) && isfinite(var) && isfinite(d->p2 - d->p1))
        return MQ_OK;
    return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a distribution of finite mean and "
                        "variance, got %g and %g (mean %g, variance %g)", param, d->p1, d->p2,
                        mean, var);
}

mq_errcode mq_dist_check(const mq_dist *d, mq_error *err)
{
    switch (d->kind) {
    case MQ_DIST_NORMAL:
        if (check_finite("mu", d->p1, err) != MQ_OK ||
            check_positive("sigma", d->p2, err) != MQ_OK)
            return MQ_ERR_INVALID;
        return check_moments(d, "mu, sigma", err);
    case MQ_DIST_UNIFORM:
        if (check_finite("a", d->p1, err) != MQ_OK || check_finite("b", d->p2, err) != MQ_OK)
            return MQ_ERR_INVALID;
        if (d->p2 > d->p1)
            return check_moments(d, "a, b", err);
        return mq_error_set(err, MQ_ERR_INVALID, "b: expected a number > a = %g, got %g", d->p1,
                            d->p2);
    case MQ_DIST_LOGNORMAL:
        if (check_finite("mu_log", d->p1, err) != MQ_OK ||
            check_positive("sigma_log", d->p2, err) != MQ_OK)
            return MQ_ERR_INVALID;
        return check_moments(d, "mu_log, sigma_log", err);
    case MQ_DIST_EMPIRICAL:
    case MQ_DIST_TABULATED:
        if (mq_family_get(d->germ))
            return MQ_OK;
        return mq_error_set(err, MQ_ERR_INVALID, "values: expected the table of an empirical "
                            "or tabulated distribution, got none");
    default:
        return mq_transformed_check(d, err);
    }
}

/* Whether d's kind has its own polynomials. */
static int has_family(const mq_dist *d)
{
    return d->kind > MQ_DIST_LOGNORMAL;
}

static const char *const kind_names[] = { "normal", "uniform", "lognormal", "beta", "gamma",
                                          "triangular", "truncnormal", "weibull", "loguniform",
                                          "empirical", "tabulated" };

const char *mq_dist_kind_name(mq_dist_kind kind)
{
    return (unsigned)kind <= MQ_DIST_TABULATED ? kind_names[kind] : NULL;
}

int mq_dist_kind_lookup(const char *name)
{
    for (int k = 0; k <= MQ_DIST_TABULATED; k++)
        if (strcmp(kind_names[k], name) == 0)
            return k;
    return -1;
}

int mq_dist_table(const mq_dist *d, const double **values)
{
    const mq_family *f = d->kind >= MQ_DIST_EMPIRICAL ? mq_family_get(d->germ) : NULL;
    *values = NULL;
    return f ? mq_family_table(f, values) : 0;
}

mq_errcode mq_dist_prepare(mq_dist *d, mq_error *err)
{
    if (d->kind == MQ_DIST_EMPIRICAL || d->kind == MQ_DIST_TABULATED)
        return mq_error_set(err, MQ_ERR_INVALID, "kind: an empirical or tabulated distribution "
                            "is made from its values (mq_dist_empirical, mq_dist_tabulated)");
    mq_errcode rc = mq_dist_check(d, err);
    if (rc != MQ_OK || !has_family(d))
        return rc;
    return mq_family_acquire(d, NULL, 0, &d->germ, err);
}

/* qsort order of doubles, ascending. */
static int ascending(const void *pa, const void *pb)
{
    double a = *(const double *)pa, b = *(const double *)pb;
    return (a > b) - (a < b);
}

/* The distribution of kind `kind` from n values x (sorted when `sort`). */
static mq_errcode from_table(mq_dist *d, mq_dist_kind kind, const double *x, int n, int sort,
                             mq_error *err)
{
    const char *what = kind == MQ_DIST_EMPIRICAL ? "values" : "quantiles";
    if (n < 2)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected at least 2, got %d", what, n);
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i])) {
            char got[32];
            return mq_error_set(err, MQ_ERR_INVALID, "%s[%d]: expected a finite number, got %s",
                                what, i + 1, show(x[i], got, sizeof got));
        }
    double *sorted = malloc(sizeof(double) * (size_t)n);
    if (!sorted)
        return mq_error_set(err, MQ_ERR_NOMEM, "%s: out of memory for %d", what, n);
    memcpy(sorted, x, sizeof(double) * (size_t)n);
    if (sort)
        qsort(sorted, (size_t)n, sizeof(double), ascending);
    for (int i = 1; !sort && i < n; i++)
        if (sorted[i] < sorted[i - 1]) {
            free(sorted);
            return mq_error_set(err, MQ_ERR_INVALID, "quantiles[%d]: expected a value >= "
                                "quantiles[%d] = %g (a quantile function does not decrease), "
                                "got %g", i + 1, i, x[i - 1], x[i]);
        }
    if (!(sorted[n - 1] > sorted[0])) {
        free(sorted);
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected at least two distinct values, "
                            "got %d equal to %g", what, n, x[0]);
    }
    *d = (mq_dist){ kind, n, sorted[0], sorted[n - 1], 0, MQ_GERM_NORMAL };
    mq_errcode rc = mq_family_acquire(d, sorted, n, &d->germ, err);
    free(sorted);
    return rc;
}

mq_errcode mq_dist_empirical(mq_dist *d, const double *x, int n, mq_error *err)
{
    return from_table(d, MQ_DIST_EMPIRICAL, x, n, 1, err);
}

mq_errcode mq_dist_tabulated(mq_dist *d, const double *q, int m, mq_error *err)
{
    return from_table(d, MQ_DIST_TABULATED, q, m, 0, err);
}

void mq_dist_retain(const mq_dist *d)
{
    if (has_family(d))
        mq_family_retain(d->germ);
}

void mq_dist_release(const mq_dist *d)
{
    if (has_family(d))
        mq_family_release(d->germ);
}

mq_germ mq_dist_germ(const mq_dist *d)
{
    if (has_family(d)) /* an unprepared one has no germ: every check refuses -1 */
        return mq_family_get(d->germ) ? d->germ : (mq_germ)-1;
    return d->kind == MQ_DIST_UNIFORM ? MQ_GERM_UNIFORM : MQ_GERM_NORMAL;
}

const char *mq_germ_family(mq_germ g)
{
    if (g == MQ_GERM_NORMAL || g == MQ_GERM_UNIFORM)
        return g == MQ_GERM_UNIFORM ? "Legendre" : "Hermite";
    const mq_family *f = mq_family_get(g);
    return f ? mq_family_method(f) : NULL;
}

const mq_dist *mq_germ_dist(mq_germ g)
{
    const mq_family *f = mq_family_get(g);
    return f ? mq_family_dist(f) : NULL;
}

void mq_dist_moments(const mq_dist *d, double *mean, double *var)
{
    double s2 = d->p2 * d->p2;
    switch (d->kind) {
    case MQ_DIST_NORMAL:
        *mean = d->p1;
        *var = s2;
        return;
    case MQ_DIST_UNIFORM:
        *mean = d->p1 / 2 + d->p2 / 2;
        *var = (d->p2 - d->p1) * (d->p2 - d->p1) / 12;
        return;
    case MQ_DIST_LOGNORMAL:
        *mean = exp(d->p1 + s2 / 2);
        *var = expm1(s2) * exp(2 * d->p1 + s2);
        return;
    default:
        if (d->kind == MQ_DIST_EMPIRICAL || d->kind == MQ_DIST_TABULATED) {
            const mq_family *f = mq_family_get(d->germ);
            *mean = f ? mq_family_mean(f) : NAN;
            *var = f ? mq_family_std(f) * mq_family_std(f) : NAN;
            return;
        }
        mq_transformed_moments(d, mean, var);
    }
}

double mq_dist_value(const mq_dist *d, double xi)
{
    switch (d->kind) {
    case MQ_DIST_NORMAL:
        return d->p1 + d->p2 * xi;
    case MQ_DIST_UNIFORM: {
        double v = 0.5 * (d->p1 + d->p2) + 0.5 * (d->p2 - d->p1) * xi;
        if (fabs(xi) > 1) /* beyond the support: the line on */
            return v;
        return xi == 1 ? d->p2 : xi == -1 ? d->p1 : fmin(d->p2, fmax(d->p1, v));
    }
    case MQ_DIST_LOGNORMAL:
        return exp(d->p1 + d->p2 * xi);
    default: {
        const mq_family *f = mq_family_get(d->germ);
        if (!f)
            return NAN;
        double lo, hi, mean = mq_family_mean(f), std = mq_family_std(f);
        mq_family_support(f, &lo, &hi);
        if (xi <= (lo - mean) / std) /* the ends exactly, as mq_dist_germ_of gives them */
            return lo;
        if (xi >= (hi - mean) / std)
            return hi;
        return fmin(hi, fmax(lo, mean + std * xi));
    }
    }
}

double mq_dist_quantile(const mq_dist *d, double u)
{
    if (isnan(u))
        return NAN;
    u = fmin(1, fmax(0, u));
    if (!has_family(d))
        return mq_dist_value(d, mq_germ_quantile(mq_dist_germ(d), u));
    const mq_family *f = mq_family_get(d->germ);
    return f ? mq_family_quantile(f, u) : NAN;
}

double mq_dist_cdf(const mq_dist *d, double x)
{
    if (!has_family(d)) {
        double xi;
        if (d->kind == MQ_DIST_LOGNORMAL && !(x > 0))
            return isnan(x) ? NAN : 0;
        if (d->kind == MQ_DIST_UNIFORM)
            return isnan(x) ? NAN : fmin(1, fmax(0, (x - d->p1) / (d->p2 - d->p1)));
        xi = d->kind == MQ_DIST_NORMAL ? (x - d->p1) / d->p2 : (log(x) - d->p1) / d->p2;
        return mq_germ_cdf(MQ_GERM_NORMAL, xi);
    }
    const mq_family *f = mq_family_get(d->germ);
    return f ? mq_family_cdf(f, x) : NAN;
}

/* The error of a value x outside [lo, hi] (lo = hi = NAN: not finite;
 * hi = NAN: not above lo), x formatted only then. */
static mq_errcode value_outside(double x, double lo, double hi, mq_error *err)
{
    char given[32];
    mq_format_number(x, given, sizeof given);
    if (isnan(lo))
        return mq_error_set(err, MQ_ERR_INVALID, "expected a finite value, got %s", given);
    if (isnan(hi))
        return mq_error_set(err, MQ_ERR_INVALID, "expected a value > %g, got %s", lo, given);
    return mq_error_set(err, MQ_ERR_INVALID, "expected a value in [%g, %g], got %s", lo, hi,
                        given);
}

mq_errcode mq_dist_germ_of(const mq_dist *d, double x, double *xi, mq_error *err)
{
    if (!isfinite(x))
        return value_outside(x, NAN, NAN, err);
    switch (d->kind) {
    case MQ_DIST_NORMAL:
        *xi = (x - d->p1) / d->p2;
        return MQ_OK;
    case MQ_DIST_UNIFORM:
        if (x < d->p1 || x > d->p2)
            return value_outside(x, d->p1, d->p2, err);
        *xi = x == d->p1 ? -1 : x == d->p2 ? 1 /* the ends exactly, as mq_dist_value takes them */
                         : fmin(1, fmax(-1, (2 * x - d->p1 - d->p2) / (d->p2 - d->p1)));
        return MQ_OK;
    case MQ_DIST_LOGNORMAL:
        if (!(x > 0))
            return value_outside(x, 0, NAN, err);
        *xi = (log(x) - d->p1) / d->p2;
        return MQ_OK;
    default: {
        const mq_family *f = mq_family_get(d->germ);
        double lo, hi;
        if (!f)
            return mq_error_set(err, MQ_ERR_INVALID, "expected a prepared distribution");
        mq_family_support(f, &lo, &hi);
        if (x < lo || x > hi)
            return value_outside(x, lo, hi, err);
        *xi = (x - mq_family_mean(f)) / mq_family_std(f);
        return MQ_OK;
    }
    }
}

void mq_dist_support(const mq_dist *d, double *lo, double *hi)
{
    *lo = -INFINITY;
    *hi = INFINITY;
    if (d->kind == MQ_DIST_UNIFORM) {
        *lo = d->p1;
        *hi = d->p2;
    } else if (d->kind == MQ_DIST_LOGNORMAL) {
        *lo = 0;
    } else if (has_family(d)) {
        const mq_family *f = mq_family_get(d->germ);
        if (f)
            mq_family_support(f, lo, hi);
        else
            *lo = *hi = NAN;
    }
}

/* ---- germ quantiles ----------------------------------------------------- */

double mq_germ_quantile(mq_germ g, double u)
{
    if (g == MQ_GERM_UNIFORM)
        return 2 * u - 1;
    if (g != MQ_GERM_NORMAL) {
        const mq_family *f = mq_family_get(g);
        return f ? (mq_family_quantile(f, u) - mq_family_mean(f)) / mq_family_std(f) : NAN;
    }
    return mq_normal_quantile(u);
}

double mq_germ_cdf(mq_germ g, double xi)
{
    if (g == MQ_GERM_UNIFORM)
        return isnan(xi) ? NAN : fmin(1, fmax(0, (xi + 1) / 2));
    if (g == MQ_GERM_NORMAL)
        return mq_normal_cdf(xi);
    const mq_family *f = mq_family_get(g);
    return f ? mq_family_cdf(f, mq_family_mean(f) + mq_family_std(f) * xi) : NAN;
}

int mq_germ_valid(mq_germ g)
{
    return g == MQ_GERM_NORMAL || g == MQ_GERM_UNIFORM || mq_family_get(g) != NULL;
}

int mq_germ_continuous(mq_germ g)
{
    if (g == MQ_GERM_NORMAL || g == MQ_GERM_UNIFORM)
        return 1;
    const mq_family *f = mq_family_get(g);
    const double *values;
    return f && mq_family_table(f, &values) == 0;
}

int mq_germ_degree(mq_germ g)
{
    const mq_family *f = mq_family_get(g);
    return f ? mq_family_degree(f) : INT_MAX;
}
