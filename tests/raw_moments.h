/* raw_moments.h - the raw moments E[X^j], j = 0 .. TOP, of the
 * distributions in closed form, written from each one's own formulas
 * (products of Gamma-function ratios, the truncated normal's halves by the
 * incomplete gamma function, sums over a table), for tests that check
 * the code's moments against independent facts. */
#ifndef MQ_RAW_MOMENTS_H
#define MQ_RAW_MOMENTS_H

#include <math.h>

#include "mavuq/plugin.h"

enum { TOP = 40 }; /* raw moments 0 .. TOP */

/* Binomial coefficient C(n, k). */
static inline double choose(int n, int k)
{
    double c = 1;
    for (int i = 1; i <= k; i++)
        c = c * (n - k + i) / i;
    return c;
}

/* The moments of shift + scale T into m, from those of T in t. */
static inline void affine(const double *t, double shift, double scale, double *m)
{
    for (int j = 0; j <= TOP; j++) {
        m[j] = 0;
        for (int i = 0; i <= j; i++)
            m[j] += choose(j, i) * pow(shift, j - i) * pow(scale, i) * t[i];
    }
}

static inline void beta_moments(double a, double b, double lo, double hi, double *m)
{
    double t[TOP + 1] = { 1 };
    for (int j = 1; j <= TOP; j++)
        t[j] = t[j - 1] * (a + j - 1) / (a + b + j - 1);
    affine(t, lo, hi - lo, m);
}

static inline void gamma_moments(double k, double theta, double *m)
{
    m[0] = 1;
    for (int j = 1; j <= TOP; j++)
        m[j] = m[j - 1] * theta * (k + j - 1);
}

static inline void triangular_moments(double a, double c, double b, double *m)
{
    for (int j = 0; j <= TOP; j++)
        m[j] = 2 / ((b - a) * (j + 1) * (j + 2)) *
               ((pow(b, j + 2) - pow(c, j + 2)) / (b - c) -
                (pow(c, j + 2) - pow(a, j + 2)) / (c - a));
}

/* The integral of z^j phi(z) over [0, c], c >= 0: 2^((j-1)/2) gamma((j+1)/2,
 * c^2/2) / sqrt(2 pi), the lower incomplete gamma function by its series
 * x^s e^-x sum_n x^n / (s (s+1) ... (s+n)), or Gamma(s) for c infinite. */
static inline double half_moment(int j, double c)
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
static inline void truncnormal_moments(double mu, double sigma, double lo, double hi, double *m)
{
    double al = (lo - mu) / sigma, be = (hi - mu) / sigma, t[TOP + 1];
    for (int j = 0; j <= TOP; j++)
        t[j] = half_moment(j, be) + (j % 2 ? -1 : 1) * half_moment(j, -al);
    for (int j = TOP; j >= 0; j--)
        t[j] /= t[0];
    affine(t, mu, sigma, m);
}

static inline void weibull_moments(double k, double lambda, double *m)
{
    for (int j = 0; j <= TOP; j++)
        m[j] = pow(lambda, j) * tgamma(1 + j / k);
}

static inline void loguniform_moments(double a, double b, double *m)
{
    m[0] = 1;
    for (int j = 1; j <= TOP; j++)
        m[j] = (pow(b, j) - pow(a, j)) / (j * log(b / a));
}

static inline void normal_moments(double mu, double sigma, double *m)
{
    double t[TOP + 1] = { 1, 0 };
    for (int j = 2; j <= TOP; j++)
        t[j] = (j - 1) * t[j - 2];
    affine(t, mu, sigma, m);
}

static inline void empirical_moments(const double *x, int n, double *m)
{
    for (int j = 0; j <= TOP; j++) {
        m[j] = 0;
        for (int i = 0; i < n; i++)
            m[j] += pow(x[i], j) / n;
    }
}

/* A piecewise-linear quantile through q at (i + 1/2) / n: atoms of 1/(2n)
 * at both ends, uniform pieces of 1/n between. */
static inline void tabulated_moments(const double *q, int n, double *m)
{
    for (int j = 0; j <= TOP; j++) {
        m[j] = 0.5 / n * (pow(q[0], j) + pow(q[n - 1], j));
        for (int i = 0; i + 1 < n; i++)
            m[j] += q[i + 1] > q[i] ? (pow(q[i + 1], j + 1) - pow(q[i], j + 1)) /
                                          ((j + 1) * (q[i + 1] - q[i]) * n)
                                    : pow(q[i], j) / n;
    }
}

#endif
