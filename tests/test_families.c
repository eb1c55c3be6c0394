/*
 * test_families.c - every distribution's germ family against closed forms:
 * the n-point Gauss rule of its germ integrates x^j for every j <= 2n - 1
 * to 1e-12 of the raw moment E[X^j] written from the distribution's own
 * formulas (products of Gamma-function ratios, the truncated normal's
 * moment recurrence, sums over an empirical table), its polynomials are
 * orthonormal under that rule, a germ's quantile and CDF invert each
 * other, only the empirical and tabulated germs hold atoms, and a bounded
 * support's ends go to a germ value and back exactly (a uniform's too:
 * [6e-6, 1e-5] and [0.1, 0.3], whose ends the affine map misses by an
 * ulp). Families are shared by equal distributions and freed with their
 * last reference.
 */
#include <stdlib.h>

#include "check.h"
#include "mavuq/uq.h"
#include "raw_moments.h"

/* The raw moments of mu + sigma Z for Z the standard normal on [lo, hi]
 * (finite) in standard units, by Romberg integration in long double of
 * x^j exp(-(z - c)(z + c) / 2), c the bound nearer 0: the trapezoid rule
 * on up to 2^14 panels extrapolated by Richardson, independent of the
 * Gauss panels of the code. */
static void truncnormal_romberg(double mu, double sigma, double lo, double hi, double *m)
{
    enum { LEVELS = 15 };
    long double c = lo > 0 ? lo : hi < 0 ? hi : 0, h = (long double)hi - lo;
    long double sum[TOP + 1] = { 0 }, row[TOP + 1][LEVELS], next[LEVELS];
    for (int k = 0; k < LEVELS; k++) {
        long panels = 1L << k;
        for (long i = k ? 1 : 0; i <= panels; i += k ? 2 : 1) { /* the new points */
            long double z = lo + h * i / panels, x = mu + sigma * z;
            long double xj = expl(-0.5L * (z - c) * (z + c)) * (k ? 1 : 0.5L);
            for (int j = 0; j <= TOP; j++, xj *= x)
                sum[j] += xj;
        }
        for (int j = 0; j <= TOP; j++) {
            next[0] = sum[j] * h / panels;
            long double four = 4;
            for (int e = 1; e <= k; e++, four *= 4)
                next[e] = next[e - 1] + (next[e - 1] - row[j][e - 1]) / (four - 1);
            for (int e = 0; e <= k; e++)
                row[j][e] = next[e];
        }
    }
    for (int j = 0; j <= TOP; j++)
        m[j] = (double)(row[j][LEVELS - 1] / row[0][LEVELS - 1]);
}

/* The mean and variance of normal(mu, sigma) on [lo, hi] in closed form,
 * evaluated in long double: the mass Phi(b) - Phi(a) through erfcl of the
 * tail it lies in, r = (phi(a) - phi(b)) / mass, mean mu + sigma r and
 * variance sigma^2 (1 + (a phi(a) - b phi(b)) / mass - r^2). */
static void truncnormal_closed(long double mu, long double sigma, long double lo,
                               long double hi, long double *mean, long double *var)
{
    const long double rt2 = sqrtl(2.0L), rt2pi = sqrtl(2 * 3.14159265358979323846264338L);
    long double a = (lo - mu) / sigma, b = (hi - mu) / sigma;
    long double mass = a > 0 ? 0.5L * (erfcl(a / rt2) - erfcl(b / rt2))
                             : 0.5L * (erfcl(-b / rt2) - erfcl(-a / rt2));
    long double pa = isinf(a) ? 0 : expl(-a * a / 2) / rt2pi, pb = isinf(b) ? 0 : expl(-b * b / 2) / rt2pi;
    long double r = (pa - pb) / mass;
    *mean = mu + sigma * r;
    *var = sigma * sigma * (1 + ((isinf(a) ? 0 : a * pa) - (isinf(b) ? 0 : b * pb)) / mass - r * r);
}


/* The Gauss rules of d's germ against the moments m, up to n points. */
static void check_rules(const char *name, const mq_dist *d, const double *m, int most)
{
    double mean, var, x[TOP], w[TOP];
    mq_dist_moments(d, &mean, &var);
    CHECK(fabs(mean - m[1]) <= 1e-13 * (fabs(m[1]) + sqrt(var)), "%s: mean %.17g, want %.17g",
          name, mean, m[1]);
    CHECK(fabs(var - (m[2] - m[1] * m[1])) <= 1e-11 * var, "%s: variance %.17g, want %.17g",
          name, var, m[2] - m[1] * m[1]);
    mq_germ g = mq_dist_germ(d);
    double worst = 0;
    int worst_n = 0, worst_j = 0;
    for (int n = 1; n <= most; n++) {
        mq_error err;
        if (mq_gauss_rule(g, n, x, w, &err) != MQ_OK) {
            CHECK(0, "%s: %d-point rule: %s", name, n, err.msg);
            return;
        }
        for (int j = 0; j <= 2 * n - 1 && j <= TOP; j++) {
            double s = 0, scale = 0;
            for (int i = 0; i < n; i++) {
                double v = pow(mq_dist_value(d, x[i]), j);
                s += w[i] * v;
                scale += w[i] * fabs(v);
            }
            double e = fabs(s - m[j]) / fmax(scale, fabs(m[j]));
            if (e > worst) {
                worst = e;
                worst_n = n;
                worst_j = j;
            }
        }
    }
    printf("%-34s %-9s rules of 1..%d points: worst relative error %.2e (n = %d, x^%d)\n",
           name, mq_germ_family(g), most, worst, worst_n, worst_j);
    CHECK(worst <= 1e-12, "%s: %.3g on x^%d with %d points", name, worst, worst_j, worst_n);
}

/* The orthonormality of germ g's polynomials up to degree p under its
 * (p + 1)-point rule, which integrates their products exactly. */
static void check_orthonormal(const char *name, mq_germ g, int p)
{
    double x[TOP], w[TOP], worst = 0;
    mq_error err;
    CHECK(mq_gauss_rule(g, p + 1, x, w, &err) == MQ_OK, "%s: %s", name, err.msg);
    for (int a = 0; a <= p; a++)
        for (int b = 0; b <= a; b++) {
            double s = 0;
            for (int i = 0; i <= p; i++)
                s += w[i] * mq_poly(g, a, x[i]) * mq_poly(g, b, x[i]);
            worst = fmax(worst, fabs(s - (a == b)));
        }
    CHECK(worst <= 1e-11, "%s: orthonormality off by %.3g up to degree %d", name, worst, p);
}

/* The germ's quantile and CDF invert each other at a few probabilities. */
static void check_quantiles(const char *name, const mq_dist *d)
{
    mq_germ g = mq_dist_germ(d);
    static const double us[] = { 0.01, 0.1, 0.37, 0.5, 0.8, 0.99 };
    for (size_t i = 0; i < sizeof us / sizeof *us; i++) {
        double xi = mq_germ_quantile(g, us[i]);
        CHECK(fabs(mq_germ_cdf(g, xi) - us[i]) <= 1e-9, "%s: CDF(quantile(%g)) = %.17g", name,
              us[i], mq_germ_cdf(g, xi));
        CHECK(fabs(mq_dist_value(d, xi) - mq_dist_quantile(d, us[i])) <=
                  1e-12 * (1 + fabs(mq_dist_quantile(d, us[i]))),
              "%s: value of the germ quantile %.17g, quantile %.17g", name,
              mq_dist_value(d, xi), mq_dist_quantile(d, us[i]));
    }
}

/* A truncated normal far in a tail or not: its mean and variance against
 * the long double closed form (or, at [1000, inf), the asymptotic series of
 * the Mills ratio R(a) = Q(a) / phi(a) = (1 - 1/a^2 + 3/a^4 - 15/a^6 +
 * 105/a^8 ...) / a, mean 1 / R(a), variance 1 - (mean)(mean - a)), its
 * CDF at the middle against the closed form, and its quantiles: in [lo,
 * hi], non-decreasing, inverted by the CDF to what double resolves there. */
static void check_truncnormal_tail(double mu, double sigma, double lo, double hi)
{
    char name[96];
    snprintf(name, sizeof name, "truncnormal(%g, %g, %g, %g)", mu, sigma, lo, hi);
    mq_dist d = { MQ_DIST_TRUNCNORMAL, mu, sigma, lo, hi, 0 };
    mq_error err;
    if (mq_dist_prepare(&d, &err) != MQ_OK) {
        CHECK(0, "%s: %s", name, err.msg);
        return;
    }
    long double mean, var, a = (lo - mu) / sigma;
    if (isinf(hi) && a >= 1000) {
        /* 1 - a R(a) = e, so 1 / R(a) - a = a e / (1 - e) without cancelling */
        long double ia2 = 1 / (a * a), e = ia2 * (1 - ia2 * (3 - ia2 * (15 - ia2 * 105)));
        long double over = a * e / (1 - e);
        mean = lo + sigma * over;
        var = sigma * sigma * (1 - (a + over) * over);
    } else {
        truncnormal_closed(mu, sigma, lo, hi, &mean, &var);
    }
    double m, v;
    mq_dist_moments(&d, &m, &v);
    printf("%-34s mean %.17g (want %.17Lg), variance %.17g (want %.17Lg)\n", name, m, mean, v,
           var);
    CHECK(fabsl(m - mean) <= 1e-14L * (fabsl(mean) + sqrtl(var)), "%s: mean %.17g, want %.17Lg",
          name, m, mean);
    CHECK(fabsl(v - var) <= 1e-11L * var, "%s: variance %.17g, want %.17Lg", name, v, var);
    if (isfinite(hi)) {
        const long double rt2 = sqrtl(2.0L);
        long double b = (hi - mu) / sigma, z = (a + b) / 2, x = mu + sigma * z;
        long double want = a > 0 ? (erfcl(a / rt2) - erfcl(z / rt2)) / (erfcl(a / rt2) - erfcl(b / rt2))
                                 : (erfcl(-z / rt2) - erfcl(-a / rt2)) / (erfcl(-b / rt2) - erfcl(-a / rt2));
        CHECK(fabsl(mq_dist_cdf(&d, (double)x) - want) <= 1e-13L, "%s: CDF(%Lg) = %.17g, want "
              "%.17Lg", name, x, mq_dist_cdf(&d, (double)x), want);
    }
    double prev = -INFINITY;
    int inside = 1, rising = 1, inverted = 1;
    for (int i = 0; i <= 1000; i++) {
        double u = i == 1 ? 1e-300 : i == 999 ? 1 - 0x1p-53 : i / 1000.0, q = mq_dist_quantile(&d, u);
        inside &= q >= lo && q <= hi;
        rising &= q >= prev;
        double tol = 1e-12 + 8e-16 * fabs(q) / sqrt(v);
        if (i > 0 && i < 1000 && !(fabs(mq_dist_cdf(&d, q) - u) <= tol)) {
            CHECK(0, "%s: CDF(quantile(%.17g)) = %.17g", name, u, mq_dist_cdf(&d, q));
            inverted = 0;
        }
        prev = q;
    }
    CHECK(inside && rising && inverted, "%s: quantiles inside %d, rising %d, inverted %d", name,
          inside, rising, inverted);
    mq_dist_release(&d);
}

/* Each finite end of d's support to its germ value and back, exactly. */
static void check_ends(const char *name, const mq_dist *d)
{
    double ends[2];
    mq_dist_support(d, &ends[0], &ends[1]);
    for (int k = 0; k < 2; k++) {
        double xi;
        mq_error err;
        if (!isfinite(ends[k]))
            continue;
        CHECK(mq_dist_germ_of(d, ends[k], &xi, &err) == MQ_OK, "%s: end %.17g: %s", name, ends[k],
              err.msg);
        CHECK(mq_dist_value(d, xi) == ends[k], "%s: end %.17g comes back as %.17g", name,
              ends[k], mq_dist_value(d, xi));
    }
}

/* A parametric distribution through its checks and family. */
static void check_parametric(const char *name, mq_dist d, const double *m, int most)
{
    mq_error err;
    if (mq_dist_prepare(&d, &err) != MQ_OK) {
        CHECK(0, "%s: %s", name, err.msg);
        return;
    }
    check_rules(name, &d, m, most);
    check_orthonormal(name, mq_dist_germ(&d), 12);
    check_quantiles(name, &d);
    CHECK(mq_germ_continuous(mq_dist_germ(&d)) == 1, "%s: a germ without a density", name);
    check_ends(name, &d);
    mq_dist_release(&d);
}

int main(void)
{
    double m[TOP + 1];
    CHECK(mq_germ_continuous(MQ_GERM_NORMAL) && mq_germ_continuous(MQ_GERM_UNIFORM) &&
              !mq_germ_continuous((mq_germ)(MQ_GERM_FAMILY + 65535)),
          "the normal and uniform germs have densities; no germ has none");
    const mq_dist narrow[] = { { MQ_DIST_UNIFORM, 6e-6, 1e-5, 0, 0, MQ_GERM_UNIFORM },
                               { MQ_DIST_UNIFORM, 0.1, 0.3, 0, 0, MQ_GERM_UNIFORM } };
    for (int k = 0; k < 2; k++) {
        double lo, hi;
        mq_dist_support(&narrow[k], &lo, &hi);
        CHECK(lo == narrow[k].p1 && hi == narrow[k].p2, "uniform(%g, %g): support [%.17g, %.17g]",
              narrow[k].p1, narrow[k].p2, lo, hi);
        check_ends("a narrow uniform", &narrow[k]);
    }
    beta_moments(2, 5, 0, 1, m);
    check_parametric("beta(2, 5)", (mq_dist){ MQ_DIST_BETA, 2, 5, 0, 1, 0 }, m, 20);
    beta_moments(0.5, 0.7, 1, 3, m);
    check_parametric("beta(0.5, 0.7, 1, 3)", (mq_dist){ MQ_DIST_BETA, 0.5, 0.7, 1, 3, 0 }, m,
                     20);
    gamma_moments(2.5, 0.4, m);
    check_parametric("gamma(2.5, 0.4)", (mq_dist){ MQ_DIST_GAMMA, 2.5, 0.4, 0, 0, 0 }, m, 20);
    gamma_moments(0.6, 3, m);
    check_parametric("gamma(0.6, 3)", (mq_dist){ MQ_DIST_GAMMA, 0.6, 3, 0, 0, 0 }, m, 20);
    triangular_moments(0, 1, 3, m);
    check_parametric("triangular(0, 1, 3)", (mq_dist){ MQ_DIST_TRIANGULAR, 0, 1, 3, 0, 0 }, m,
                     20);
    truncnormal_moments(1, 2, -0.5, 4, m);
    check_parametric("truncnormal(1, 2, -0.5, 4)",
                     (mq_dist){ MQ_DIST_TRUNCNORMAL, 1, 2, -0.5, 4, 0 }, m, 20);
    truncnormal_moments(2, 1, -INFINITY, 3.5, m);
    check_parametric("truncnormal(2, 1, -inf, 3.5)",
                     (mq_dist){ MQ_DIST_TRUNCNORMAL, 2, 1, -INFINITY, 3.5, 0 }, m, 12);
    /* in the tails, where Phi(b) - Phi(a) is 0 in double ([8.5, 9]) or all
     * its digits cancel: against Romberg sums (standard units [30, 31] and
     * [1000, 1000.2] shifted to [0, 1] and [0, inf)) */
    truncnormal_romberg(0, 1, 8.5, 9, m);
    check_parametric("truncnormal(0, 1, 8.5, 9)", (mq_dist){ MQ_DIST_TRUNCNORMAL, 0, 1, 8.5, 9, 0 },
                     m, 20);
    truncnormal_romberg(0, 1, -9, -8.5, m);
    check_parametric("truncnormal(0, 1, -9, -8.5)",
                     (mq_dist){ MQ_DIST_TRUNCNORMAL, 0, 1, -9, -8.5, 0 }, m, 20);
    truncnormal_romberg(-30, 1, 30, 31, m);
    check_parametric("truncnormal(-30, 1, 0, 1)", (mq_dist){ MQ_DIST_TRUNCNORMAL, -30, 1, 0, 1, 0 },
                     m, 20);
    truncnormal_romberg(-1000, 1, 1000, 1000.2, m);
    check_parametric("truncnormal(-1000, 1, 0, inf)",
                     (mq_dist){ MQ_DIST_TRUNCNORMAL, -1000, 1, 0, INFINITY, 0 }, m, 12);
    check_truncnormal_tail(0, 1, 8.5, 9);
    check_truncnormal_tail(0, 1, -9, -8.5);
    check_truncnormal_tail(0, 1, 30, 31);
    check_truncnormal_tail(0, 1, -31, -30);
    check_truncnormal_tail(0, 1, -1, 1);
    check_truncnormal_tail(1, 2, -0.5, 4);
    check_truncnormal_tail(5, 0.5, 5 + 0.5 * 37, 5 + 0.5 * 38);
    check_truncnormal_tail(0, 1, 1000, INFINITY);
    weibull_moments(1.5, 2, m);
    check_parametric("weibull(1.5, 2)", (mq_dist){ MQ_DIST_WEIBULL, 1.5, 2, 0, 0, 0 }, m, 12);
    loguniform_moments(0.5, 4, m);
    check_parametric("loguniform(0.5, 4)", (mq_dist){ MQ_DIST_LOGUNIFORM, 0.5, 4, 0, 0, 0 }, m,
                     20);
    normal_moments(0.3, 0.2, m);
    check_parametric("normal(0.3, 0.2)", (mq_dist){ MQ_DIST_NORMAL, 0.3, 0.2, 0, 0, 0 }, m, 20);

    enum { N = 500 };
    double data[N], q[N];
    for (int i = 0; i < N; i++) {
        double u = mq_random_unit(3, (uint64_t)i, 0);
        data[i] = 1 + 0.5 * log(u / (1 - u)); /* logistic data, unsorted */
        q[i] = -log(1 - (i + 0.5) / N);      /* the unit exponential's quantiles */
    }
    mq_dist d;
    mq_error err;
    CHECK(mq_dist_empirical(&d, data, N, &err) == MQ_OK, "%s", err.msg);
    empirical_moments(data, N, m);
    check_rules("empirical(500 logistic values)", &d, m, 20);
    check_orthonormal("empirical", mq_dist_germ(&d), 12);
    CHECK(mq_germ_continuous(mq_dist_germ(&d)) == 0, "empirical: its values are atoms");
    mq_dist_release(&d);
    CHECK(mq_dist_tabulated(&d, q, N, &err) == MQ_OK, "%s", err.msg);
    tabulated_moments(q, N, m);
    check_rules("tabulated(exponential, 500)", &d, m, 12);
    check_quantiles("tabulated", &d);
    CHECK(mq_germ_continuous(mq_dist_germ(&d)) == 0, "tabulated: its ends are atoms");
    mq_dist_release(&d);

    /* a family of 5 distinct values has polynomials of degree 4 at most */
    const double few[] = { 1, 2, 2, 3, 5, 8 };
    CHECK(mq_dist_empirical(&d, few, 6, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_germ_degree(mq_dist_germ(&d)) == 4, "degree %d", mq_germ_degree(mq_dist_germ(&d)));
    double x[8], w[8];
    CHECK(mq_gauss_rule(mq_dist_germ(&d), 6, x, w, &err) == MQ_ERR_INVALID, "a 6-point rule");
    CHECK_CONTAINS(err.msg, "points: expected at most 5");
    mq_germ g = mq_dist_germ(&d);
    mq_dist_release(&d);
    CHECK(!mq_germ_valid(g), "a released family's germ is still valid");

    /* equal distributions share a family; it lives while one holds it */
    mq_dist b1 = { MQ_DIST_BETA, 2, 3, 0, 1, 0 }, b2 = b1;
    CHECK(mq_dist_prepare(&b1, &err) == MQ_OK && mq_dist_prepare(&b2, &err) == MQ_OK, "beta");
    CHECK(b1.germ == b2.germ, "two families for one beta: %d, %d", b1.germ, b2.germ);
    mq_dist_release(&b1);
    CHECK(mq_germ_valid(b2.germ), "the family went with one of its two references");
    mq_dist_release(&b2);
    CHECK(!mq_germ_valid(b2.germ), "the family outlived its references");

    /* bad tables are refused, naming the entry */
    const double down[] = { 1, 3, 2 }, flat[] = { 2, 2, 2 }, hole[] = { 1, NAN, 2 };
    CHECK(mq_dist_tabulated(&d, down, 3, &err) == MQ_ERR_INVALID, "a decreasing table");
    CHECK_CONTAINS(err.msg, "quantiles[3]: expected a value >= quantiles[2] = 3");
    CHECK(mq_dist_empirical(&d, flat, 3, &err) == MQ_ERR_INVALID, "equal values");
    CHECK_CONTAINS(err.msg, "at least two distinct values");
    CHECK(mq_dist_empirical(&d, hole, 3, &err) == MQ_ERR_INVALID, "a NaN value");
    CHECK_CONTAINS(err.msg, "values[2]: expected a finite number, got nan");
    return check_report("test_families");
}
