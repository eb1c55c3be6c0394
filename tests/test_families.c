/*
 * test_families.c - every distribution's germ family against closed forms:
 * the n-point Gauss rule of its germ integrates x^j for every j <= 2n - 1
 * to 1e-12 of the raw moment E[X^j] written from the distribution's own
 * formulas (products of Gamma-function ratios, the truncated normal's
 * moment recurrence, sums over an empirical table), its polynomials are
 * orthonormal under that rule, and a germ's quantile and CDF invert each
 * other. Families are shared by equal distributions and freed with their
 * last reference.
 */
#include <stdlib.h>

#include "check.h"
#include "mavuq/uq.h"

enum { TOP = 40 }; /* raw moments 0 .. TOP */

/* Binomial coefficient C(n, k). */
static double choose(int n, int k)
{
    double c = 1;
    for (int i = 1; i <= k; i++)
        c = c * (n - k + i) / i;
    return c;
}

/* The moments of shift + scale T into m, from those of T in t. */
static void affine(const double *t, double shift, double scale, double *m)
{
    for (int j = 0; j <= TOP; j++) {
        m[j] = 0;
        for (int i = 0; i <= j; i++)
            m[j] += choose(j, i) * pow(shift, j - i) * pow(scale, i) * t[i];
    }
}

static void beta_moments(double a, double b, double lo, double hi, double *m)
{
    double t[TOP + 1] = { 1 };
    for (int j = 1; j <= TOP; j++)
        t[j] = t[j - 1] * (a + j - 1) / (a + b + j - 1);
    affine(t, lo, hi - lo, m);
}

static void gamma_moments(double k, double theta, double *m)
{
    m[0] = 1;
    for (int j = 1; j <= TOP; j++)
        m[j] = m[j - 1] * theta * (k + j - 1);
}

static void triangular_moments(double a, double c, double b, double *m)
{
    for (int j = 0; j <= TOP; j++)
        m[j] = 2 / ((b - a) * (j + 1) * (j + 2)) *
               ((pow(b, j + 2) - pow(c, j + 2)) / (b - c) -
                (pow(c, j + 2) - pow(a, j + 2)) / (c - a));
}

/* The integral of z^j phi(z) over [0, c], c >= 0: 2^((j-1)/2) gamma((j+1)/2,
 * c^2/2) / sqrt(2 pi), the lower incomplete gamma function by its series
 * x^s e^-x sum_n x^n / (s (s+1) ... (s+n)), or Gamma(s) for c infinite. */
static double half_moment(int j, double c)
{
    double s = (j + 1) / 2.0, front = pow(2, (j - 1) / 2.0) / sqrt(2 * MQ_PI);
    if (isinf(c))
        return front * tgamma(s);
    double x = c * c / 2, term = 1 / s, sum = term;
    for (int n = 1; n < 10000 && term > 1e-18 * sum; n++) {
        term *= x / (s + n);
        sum += term;
    }
    return front * pow(x, s) * exp(-x) * sum;
}

/* Truncation to [lo, hi] with lo < 0 < hi in standard units: the halves
 * [0, hi] and [lo, 0] apart, each by the incomplete gamma function. */
static void truncnormal_moments(double mu, double sigma, double lo, double hi, double *m)
{
    double al = (lo - mu) / sigma, be = (hi - mu) / sigma, t[TOP + 1];
    for (int j = 0; j <= TOP; j++)
        t[j] = half_moment(j, be) + (j % 2 ? -1 : 1) * half_moment(j, -al);
    for (int j = TOP; j >= 0; j--)
        t[j] /= t[0];
    affine(t, mu, sigma, m);
}

static void weibull_moments(double k, double lambda, double *m)
{
    for (int j = 0; j <= TOP; j++)
        m[j] = pow(lambda, j) * tgamma(1 + j / k);
}

static void loguniform_moments(double a, double b, double *m)
{
    m[0] = 1;
    for (int j = 1; j <= TOP; j++)
        m[j] = (pow(b, j) - pow(a, j)) / (j * log(b / a));
}

static void normal_moments(double mu, double sigma, double *m)
{
    double t[TOP + 1] = { 1, 0 };
    for (int j = 2; j <= TOP; j++)
        t[j] = (j - 1) * t[j - 2];
    affine(t, mu, sigma, m);
}

static void empirical_moments(const double *x, int n, double *m)
{
    for (int j = 0; j <= TOP; j++) {
        m[j] = 0;
        for (int i = 0; i < n; i++)
            m[j] += pow(x[i], j) / n;
    }
}

/* A piecewise-linear quantile through q at (i + 1/2) / n: atoms of 1/(2n)
 * at both ends, uniform pieces of 1/n between. */
static void tabulated_moments(const double *q, int n, double *m)
{
    for (int j = 0; j <= TOP; j++) {
        m[j] = 0.5 / n * (pow(q[0], j) + pow(q[n - 1], j));
        for (int i = 0; i + 1 < n; i++)
            m[j] += q[i + 1] > q[i] ? (pow(q[i + 1], j + 1) - pow(q[i], j + 1)) /
                                          ((j + 1) * (q[i + 1] - q[i]) * n)
                                    : pow(q[i], j) / n;
    }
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
    mq_dist_release(&d);
}

int main(void)
{
    double m[TOP + 1];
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
    mq_dist_release(&d);
    CHECK(mq_dist_tabulated(&d, q, N, &err) == MQ_OK, "%s", err.msg);
    tabulated_moments(q, N, m);
    check_rules("tabulated(exponential, 500)", &d, m, 12);
    check_quantiles("tabulated", &d);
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
