/*
 * test_design.c - germs, distributions and designs against independent
 * facts: moments of the counter-based generator, known inverse normal
 * values, the strata of Latin hypercubes, the box discrepancy of Halton
 * points, exact moments of the germ measures for Gauss rules, tensor grids
 * and Smolyak grids, and the messages of refused arguments.
 */
#include <stdlib.h>

#include "check.h"
#include "mavuq/uq.h"

/* E[x^k] under germ g: (k - 1)!! (normal) or 1 / (k + 1) (uniform on
 * [-1, 1]) for even k, 0 for odd k. */
static double germ_moment(mq_germ g, int k)
{
    if (k % 2)
        return 0;
    if (g == MQ_GERM_UNIFORM)
        return 1.0 / (k + 1);
    double m = 1;
    for (int j = k - 1; j > 1; j -= 2)
        m *= j;
    return m;
}

/* The CDF of germ g at x, back to the unit interval. */
static double germ_cdf(mq_germ g, double x)
{
    return g == MQ_GERM_UNIFORM ? (x + 1) / 2 : 0.5 * erfc(-x / sqrt(2.0));
}

static void test_random_unit(void)
{
    const int n = 1000000;
    double sum = 0, sumsq = 0, cross = 0, prev = 0;
    int inside = 1;
    for (int i = 0; i < n; i++) {
        double u = mq_random_unit(2024, (uint64_t)i, 3);
        inside &= u > 0 && u < 1;
        sum += u;
        sumsq += (u - 0.5) * (u - 0.5);
        if (i > 0)
            cross += (u - 0.5) * (prev - 0.5);
        prev = u;
    }
    CHECK(inside, "a draw outside (0, 1)");
    double mean = sum / n, var = sumsq / n - (mean - 0.5) * (mean - 0.5);
    CHECK_NEAR(mean, 0.5, 4 * sqrt(1.0 / 12 / n));
    CHECK_NEAR(var, 1.0 / 12, 4 * sqrt(1.0 / 180 / n)); /* Var((u - 1/2)^2) = 1/180 */
    CHECK_NEAR(cross / (n - 1) / (1.0 / 12), 0, 4 / sqrt((double)n));

    /* neighbouring j, and neighbouring seeds, uncorrelated as well */
    double cross_j = 0, cross_seed = 0;
    for (int i = 0; i < n; i++) {
        double a = mq_random_unit(7, (uint64_t)i, 0) - 0.5;
        cross_j += a * (mq_random_unit(7, (uint64_t)i, 1) - 0.5);
        cross_seed += a * (mq_random_unit(8, (uint64_t)i, 0) - 0.5);
    }
    CHECK_NEAR(cross_j / n * 12, 0, 4 / sqrt((double)n));
    CHECK_NEAR(cross_seed / n * 12, 0, 4 / sqrt((double)n));

    CHECK(mq_random_unit(1, 2, 3) == mq_random_unit(1, 2, 3), "not reproducible");
    CHECK(mq_random_unit(1, 2, 3) != mq_random_unit(1, 3, 2), "i and j interchangeable");
    CHECK(mq_random_unit(1, 2, 3) != mq_random_unit(2, 2, 3), "seed ignored");
    double zero = mq_random_unit(0, 0, 0), top = mq_random_unit(UINT64_MAX, UINT64_MAX, UINT64_MAX);
    CHECK(zero > 0 && zero < 1 && top > 0 && top < 1, "extreme counters: %g %g", zero, top);
}

static void test_quantile(void)
{
    CHECK_NEAR(mq_germ_quantile(MQ_GERM_NORMAL, 0.975), 1.959963984540054, 2e-15);
    CHECK_NEAR(mq_germ_quantile(MQ_GERM_NORMAL, 0.5), 0, 0);
    CHECK_NEAR(mq_germ_quantile(MQ_GERM_NORMAL, 1e-10), -6.361340902404056, 1e-14);
    CHECK_NEAR(mq_germ_quantile(MQ_GERM_NORMAL, 0.8413447460685429), 1, 1e-14); /* Phi(1) */
    const double us[] = { 1e-300, 1e-20, 1e-6, 0.01, 0.075, 0.2, 0.3, 0.49 };
    for (size_t i = 0; i < sizeof us / sizeof us[0]; i++) {
        double lo = mq_germ_quantile(MQ_GERM_NORMAL, us[i]);
        double hi = mq_germ_quantile(MQ_GERM_NORMAL, 1 - us[i]);
        /* 1 - u is rounded (to 1 when u < 2^-54): compare q(1 - u) with
         * the quantile of the tail 1 - u actually leaves */
        double tail = 1 - (1 - us[i]);
        if (tail > 0)
            CHECK_NEAR(hi, -mq_germ_quantile(MQ_GERM_NORMAL, tail), 1e-15 * fabs(hi));
        else
            CHECK(hi == INFINITY, "q(1) = %g", hi);
        if (us[i] >= 0.01)
            CHECK_NEAR(hi, -lo, 1e-14 * fabs(lo));
        CHECK_NEAR(germ_cdf(MQ_GERM_NORMAL, lo), us[i], 1e-13 * us[i]);
    }
    CHECK_NEAR(mq_germ_quantile(MQ_GERM_UNIFORM, 0.25), -0.5, 0);
    CHECK_NEAR(mq_germ_quantile(MQ_GERM_UNIFORM, 0.5), 0, 0);
}

static void test_distributions(void)
{
    mq_error err;
    mq_dist normal = { MQ_DIST_NORMAL, 2, 0.5 }, uniform = { MQ_DIST_UNIFORM, 1, 3 };
    mq_dist lognormal = { MQ_DIST_LOGNORMAL, 0.1, 0.2 };
    CHECK(mq_dist_check(&normal, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_dist_check(&uniform, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_dist_check(&lognormal, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_dist_germ(&normal) == MQ_GERM_NORMAL, "normal germ");
    CHECK(mq_dist_germ(&uniform) == MQ_GERM_UNIFORM, "uniform germ");
    CHECK(mq_dist_germ(&lognormal) == MQ_GERM_NORMAL, "lognormal germ");
    CHECK_NEAR(mq_dist_value(&normal, -2), 1, 1e-15);
    CHECK_NEAR(mq_dist_value(&uniform, -1), 1, 1e-15);
    CHECK_NEAR(mq_dist_value(&uniform, 0.5), 2.5, 1e-15);
    CHECK_NEAR(mq_dist_value(&lognormal, 1.5), exp(0.4), 1e-15);

    struct {
        mq_dist d;
        const char *msg;
    } bad[] = {
        { { MQ_DIST_NORMAL, 0, -1 }, "sigma: expected a number > 0, got -1" },
        { { MQ_DIST_NORMAL, 0, 0 }, "sigma: expected a number > 0, got 0" },
        { { MQ_DIST_NORMAL, NAN, 1 }, "mu: expected a finite number, got nan" },
        { { MQ_DIST_NORMAL, 0, INFINITY }, "sigma: expected a finite number, got inf" },
        { { MQ_DIST_UNIFORM, 2, 1 }, "b: expected a number > a = 2, got 1" },
        { { MQ_DIST_UNIFORM, 2, 2 }, "b: expected a number > a = 2, got 2" },
        { { MQ_DIST_UNIFORM, -INFINITY, 2 }, "a: expected a finite number, got -inf" },
        { { MQ_DIST_UNIFORM, 0, NAN }, "b: expected a finite number, got nan" },
        { { MQ_DIST_LOGNORMAL, NAN, 1 }, "mu_log: expected a finite number, got nan" },
        { { MQ_DIST_LOGNORMAL, 0, -0.5 }, "sigma_log: expected a number > 0, got -0.5" },
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        err.msg[0] = '\0';
        CHECK(mq_dist_check(&bad[i].d, &err) == MQ_ERR_INVALID, "accepted: %s", bad[i].msg);
        CHECK_CONTAINS(err.msg, bad[i].msg);
    }
}

static void test_mc(void)
{
    const mq_germ germs[3] = { MQ_GERM_NORMAL, MQ_GERM_UNIFORM, MQ_GERM_NORMAL };
    mq_design small, large, other;
    mq_error err;
    CHECK(mq_design_sample(MQ_DESIGN_MC, germs, 3, 10, 5, &small, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_design_sample(MQ_DESIGN_MC, germs, 3, 100000, 5, &large, &err) == MQ_OK, "%s",
          err.msg);
    CHECK(mq_design_sample(MQ_DESIGN_MC, germs, 3, 10, 6, &other, &err) == MQ_OK, "%s", err.msg);
    CHECK(small.n == 10 && small.d == 3 && small.w == NULL, "shape %d x %d", small.n, small.d);
    CHECK(memcmp(small.xi, large.xi, sizeof(double) * 30) == 0, "prefix depends on n");
    int differ = 0;
    for (int i = 0; i < 30; i++)
        differ += small.xi[i] != other.xi[i];
    CHECK(differ == 30, "only %d of 30 coordinates change with the seed", differ);
    int n = large.n;
    for (int k = 0; k < 3; k++) {
        double sum = 0, sumsq = 0;
        for (int i = 0; i < n; i++) {
            double x = large.xi[i * 3 + k];
            sum += x;
            sumsq += x * x;
        }
        double mean = sum / n, var = sumsq / n - mean * mean;
        double want_var = germs[k] == MQ_GERM_NORMAL ? 1 : 1.0 / 3;
        /* Var(x^2): 2 for a standard normal, 1/5 - 1/9 for uniform on [-1, 1] */
        double var_of_sq = germs[k] == MQ_GERM_NORMAL ? 2 : 1.0 / 5 - 1.0 / 9;
        CHECK_NEAR(mean, 0, 4 * sqrt(want_var / n));
        CHECK_NEAR(var, want_var, 4 * sqrt(var_of_sq / n));
    }
    mq_design_free(&small);
    mq_design_free(&large);
    mq_design_free(&other);
    CHECK(small.xi == NULL && small.w == NULL && small.n == 0 && small.d == 0, "not zeroed");
}

static void test_lhs(void)
{
    const mq_germ germs[4] = { MQ_GERM_UNIFORM, MQ_GERM_NORMAL, MQ_GERM_UNIFORM, MQ_GERM_NORMAL };
    const int sizes[] = { 1, 2, 7, 500 };
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        int n = sizes[s];
        mq_design lhs;
        mq_error err;
        CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, 4, n, 11, &lhs, &err) == MQ_OK, "%s",
              err.msg);
        int *count = calloc((size_t)n, sizeof(int));
        for (int k = 0; k < 4; k++) {
            memset(count, 0, sizeof(int) * (size_t)n);
            for (int i = 0; i < n; i++) {
                int stratum = (int)floor(germ_cdf(germs[k], lhs.xi[i * 4 + k]) * n);
                if (stratum >= 0 && stratum < n)
                    count[stratum]++;
            }
            int once = 0;
            for (int j = 0; j < n; j++)
                once += count[j] == 1;
            CHECK(once == n, "n = %d, dimension %d: %d of %d strata hold one point", n, k + 1,
                  once, n);
        }
        free(count);
        mq_design_free(&lhs);
    }
    /* the strata are permuted differently in each dimension and seed */
    mq_design a, b;
    CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, 4, 50, 1, &a, NULL) == MQ_OK, "lhs");
    CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, 4, 50, 2, &b, NULL) == MQ_OK, "lhs");
    int same_strata = 0, same_seed = 0;
    for (int i = 0; i < 50; i++) {
        same_strata += floor((a.xi[i * 4] + 1) * 25) == floor((a.xi[i * 4 + 2] + 1) * 25);
        same_seed += floor((a.xi[i * 4] + 1) * 25) == floor((b.xi[i * 4] + 1) * 25);
    }
    CHECK(same_strata < 10 && same_seed < 10, "strata shared: %d across dimensions, %d seeds",
          same_strata, same_seed);
    mq_design_free(&a);
    mq_design_free(&b);
}

static void test_halton(void)
{
    const mq_germ germs[2] = { MQ_GERM_UNIFORM, MQ_GERM_UNIFORM };
    mq_design h, mc, prefix;
    mq_error err;
    CHECK(mq_design_sample(MQ_DESIGN_HALTON, germs, 2, 1024, 3, &h, &err) == MQ_OK, "%s",
          err.msg);
    CHECK(mq_design_sample(MQ_DESIGN_MC, germs, 2, 1024, 3, &mc, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_design_sample(MQ_DESIGN_HALTON, germs, 2, 17, 3, &prefix, &err) == MQ_OK, "%s",
          err.msg);
    CHECK(memcmp(prefix.xi, h.xi, sizeof(double) * 34) == 0, "prefix depends on n");
    double worst = 0, worst_mc = 0;
    for (int box = 0; box < 200; box++) {
        double a = mq_random_unit(99, (uint64_t)box, 0), b = mq_random_unit(99, (uint64_t)box, 1);
        int in = 0, in_mc = 0;
        for (int i = 0; i < 1024; i++) {
            in += (h.xi[2 * i] + 1) / 2 < a && (h.xi[2 * i + 1] + 1) / 2 < b;
            in_mc += (mc.xi[2 * i] + 1) / 2 < a && (mc.xi[2 * i + 1] + 1) / 2 < b;
        }
        worst = fmax(worst, fabs(in / 1024.0 - a * b));
        worst_mc = fmax(worst_mc, fabs(in_mc / 1024.0 - a * b));
    }
    CHECK(worst < 0.01, "Halton box error %g", worst);
    CHECK(worst < worst_mc / 2, "Halton box error %g not well below MC's %g", worst, worst_mc);
    mq_design_free(&h);
    mq_design_free(&mc);
    mq_design_free(&prefix);

    /* 100 dimensions: the last two (bases 523 and 541) are not correlated
     * as plain Halton's are, and the first digit still stratifies: the 500
     * points lie in 500 distinct strata of width 1/541 */
    mq_germ many[100];
    for (int k = 0; k < 100; k++)
        many[k] = MQ_GERM_UNIFORM;
    const int n = 500;
    CHECK(mq_design_sample(MQ_DESIGN_HALTON, many, 100, n, 3, &h, &err) == MQ_OK, "%s", err.msg);
    double cross = 0, sq98 = 0, sq99 = 0;
    int inside = 1, distinct = 0;
    unsigned char *taken = calloc(541, 1);
    for (int i = 0; i < n; i++) {
        double x = h.xi[i * 100 + 98], y = h.xi[i * 100 + 99];
        cross += x * y;
        sq98 += x * x;
        sq99 += y * y;
        inside &= fabs(x) < 1 && fabs(y) < 1;
        int stratum = (int)floor((y + 1) / 2 * 541);
        if (stratum >= 0 && stratum < 541 && !taken[stratum]) {
            taken[stratum] = 1;
            distinct++;
        }
    }
    CHECK(inside, "a coordinate on or outside the ends of [-1, 1]");
    CHECK_NEAR(cross / sqrt(sq98 * sq99), 0, 4 / sqrt((double)n));
    CHECK(distinct == n, "%d points in %d distinct strata", n, distinct);
    free(taken);
    mq_design_free(&h);
}

/* Sum over the rule's points of w x^k. */
static double rule_moment(const double *x, const double *w, int n, int k)
{
    double s = 0;
    for (int i = 0; i < n; i++)
        s += w[i] * pow(x[i], k);
    return s;
}

static void test_gauss_rules(void)
{
    double x[100], w[100];
    mq_error err;
    for (int g = 0; g < 2; g++)
        for (int n = 1; n <= 20; n++) {
            CHECK(mq_gauss_rule((mq_germ)g, n, x, w, &err) == MQ_OK, "%s", err.msg);
            for (int i = 1; i < n; i++)
                CHECK(x[i] > x[i - 1], "germ %d, n = %d: nodes not ascending", g, n);
            for (int k = 0; k <= 2 * n - 1; k++) {
                double want = germ_moment((mq_germ)g, k);
                /* scale: the sum of |terms| (odd moments cancel exactly in
                 * a symmetric rule, even ones have no cancellation) */
                double scale = rule_moment(x, w, n, k % 2 ? k + 1 : k);
                CHECK_NEAR(rule_moment(x, w, n, k), want, 1e-13 * fmax(1, fmax(want, scale)));
            }
        }
    CHECK(mq_gauss_rule(MQ_GERM_NORMAL, 3, x, w, &err) == MQ_OK, "%s", err.msg);
    CHECK_NEAR(x[0], -sqrt(3.0), 1e-14);
    CHECK_NEAR(x[1], 0, 0);
    CHECK_NEAR(x[2], sqrt(3.0), 1e-14);
    CHECK_NEAR(w[0], 1.0 / 6, 1e-15);
    CHECK_NEAR(w[1], 2.0 / 3, 1e-15);
    CHECK_NEAR(w[2], 1.0 / 6, 1e-15);
    CHECK(mq_gauss_rule(MQ_GERM_UNIFORM, 2, x, w, &err) == MQ_OK, "%s", err.msg);
    CHECK_NEAR(x[1], 1 / sqrt(3.0), 1e-15);
    CHECK_NEAR(w[0], 0.5, 1e-15);
    CHECK(mq_gauss_rule(MQ_GERM_NORMAL, 100, x, w, &err) == MQ_OK, "%s", err.msg);
    double sum = 0;
    for (int i = 0; i < 100; i++)
        sum += w[i];
    CHECK_NEAR(sum, 1, 1e-13);
    CHECK(mq_gauss_rule(MQ_GERM_NORMAL, 0, x, w, &err) == MQ_ERR_INVALID, "0 points");
    CHECK_CONTAINS(err.msg, "points: expected at least 1, got 0");
    CHECK(mq_gauss_rule(MQ_GERM_UNIFORM, 101, x, w, &err) == MQ_ERR_INVALID, "101 points");
    CHECK_CONTAINS(err.msg, "got 101");
}

/* Largest error of design q over the monomials prod_k x_k^a_k with
 * a_k <= max_each and sum_k a_k <= max_total, relative to
 * max(1, sum_i |w_i x^a|); monomials of higher degree are skipped. */
static double worst_monomial_error(const mq_design *q, const mq_germ *germs, int max_each,
                                   int max_total)
{
    int d = q->d, a[8] = { 0 };
    double worst = 0;
    for (;;) {
        int total = 0;
        for (int k = 0; k < d; k++)
            total += a[k];
        if (total <= max_total) {
            double got = 0, scale = 0, want = 1;
            for (int i = 0; i < q->n; i++) {
                double term = q->w[i];
                for (int k = 0; k < d; k++)
                    term *= pow(q->xi[i * d + k], a[k]);
                got += term;
                scale += fabs(term);
            }
            for (int k = 0; k < d; k++)
                want *= germ_moment(germs[k], a[k]);
            worst = fmax(worst, fabs(got - want) / fmax(1, scale));
        }
        int k = d - 1;
        while (k >= 0 && ++a[k] > max_each)
            a[k--] = 0;
        if (k < 0)
            return worst;
    }
}

static double weight_sum(const mq_design *q)
{
    double s = 0;
    for (int i = 0; i < q->n; i++)
        s += q->w[i];
    return s;
}

static void test_tensor(void)
{
    const mq_germ germs[3] = { MQ_GERM_NORMAL, MQ_GERM_UNIFORM, MQ_GERM_NORMAL };
    mq_error err;
    for (int level = 1; level <= 5; level++) {
        mq_design t;
        CHECK(mq_design_quadrature(MQ_DESIGN_TENSOR, germs, 2, level, &t, &err) == MQ_OK, "%s",
              err.msg);
        CHECK(t.n == level * level && t.d == 2, "level %d: %d points", level, t.n);
        CHECK_NEAR(weight_sum(&t), 1, 1e-14);
        CHECK(worst_monomial_error(&t, germs, 2 * level - 1, 2 * (2 * level - 1)) < 1e-13,
              "level %d: a monomial of degree <= %d in each germ is not exact", level,
              2 * level - 1);
        mq_design_free(&t);
    }
    mq_design t;
    CHECK(mq_design_quadrature(MQ_DESIGN_TENSOR, germs, 3, 3, &t, &err) == MQ_OK, "%s", err.msg);
    CHECK(t.n == 27, "3 x 3 x 3 grid has %d points", t.n);
    CHECK_NEAR(t.xi[0], -sqrt(3.0), 1e-14); /* lexicographic order: the lowest corner first */
    CHECK_NEAR(t.xi[1], -sqrt(0.6), 1e-15);
    mq_design_free(&t);
    mq_germ eight[8] = { 0 };
    CHECK(mq_design_quadrature(MQ_DESIGN_TENSOR, eight, 8, 8, &t, &err) == MQ_ERR_INVALID,
          "8^8 points accepted");
    CHECK_CONTAINS(err.msg, "16777216 points");
    CHECK(t.xi == NULL && t.n == 0, "refused design not empty");
}

static void test_smolyak(void)
{
    mq_germ germs[5] = { MQ_GERM_NORMAL, MQ_GERM_UNIFORM, MQ_GERM_NORMAL, MQ_GERM_UNIFORM,
                         MQ_GERM_NORMAL };
    const int dims[] = { 2, 3, 5 };
    /* distinct points of the combination, counted by a separate brute-force
     * enumeration; Gauss rules are not nested, so in 3-D level 4 already
     * needs more points (69) than the tensor grid (64) */
    const int points[3][4] = { { 1, 5, 13, 29 }, { 1, 7, 25, 69 }, { 1, 11, 61, 241 } };
    mq_error err;
    for (size_t s = 0; s < 3; s++)
        for (int level = 1; level <= 4; level++) {
            int d = dims[s];
            mq_design q;
            CHECK(mq_design_quadrature(MQ_DESIGN_SMOLYAK, germs, d, level, &q, &err) == MQ_OK,
                  "%s", err.msg);
            CHECK_NEAR(weight_sum(&q), 1, 1e-13);
            double worst = worst_monomial_error(&q, germs, 2 * level - 1, 2 * level - 1);
            CHECK(worst < 1e-13, "d = %d, level %d: total degree <= %d off by %g", d, level,
                  2 * level - 1, worst);
            for (int i = 1; i < q.n; i++)
                CHECK(memcmp(q.xi + (i - 1) * d, q.xi + i * d, sizeof(double) * (size_t)d) != 0,
                      "d = %d, level %d: point %d repeated", d, level, i);
            if (level == 1)
                CHECK(q.n == 1 && q.xi[0] == 0 && q.w[0] == 1, "level 1: %d points", q.n);
            CHECK(q.n == points[s][level - 1], "d = %d, level %d: %d points, want %d", d,
                  level, q.n, points[s][level - 1]);
            if ((d == 3 && level == 3) || (d >= 5 && level >= 3))
                CHECK(q.n < pow(level, d), "d = %d, level %d: %d points, tensor %g", d, level,
                      q.n, pow(level, d));
            mq_design_free(&q);
        }
    /* d = 2, level 2: rules (1, 2) + (2, 1) - (1, 1), the 2-point rules at
     * +-1 (normal) and +-1/sqrt(3) (uniform): four points of weight 1/2 and
     * the centre, of weight -1, in lexicographic order */
    mq_design q;
    CHECK(mq_design_quadrature(MQ_DESIGN_SMOLYAK, germs, 2, 2, &q, &err) == MQ_OK, "%s", err.msg);
    CHECK(q.n == 5, "level 2 in 2-D: %d points", q.n);
    if (q.n == 5) {
        CHECK(q.xi[4] == 0 && q.xi[5] == 0, "middle point (%g, %g)", q.xi[4], q.xi[5]);
        CHECK_NEAR(q.w[2], -1, 1e-15);
        CHECK_NEAR(q.w[0], 0.5, 1e-15);
        CHECK_NEAR(q.xi[0], -1, 1e-15);
        CHECK_NEAR(q.xi[3], -1 / sqrt(3.0), 1e-15);
    }
    mq_design_free(&q);
    /* many dimensions at a low level stay small: 2d + 1 points at level 2 */
    mq_germ many[40] = { 0 };
    CHECK(mq_design_quadrature(MQ_DESIGN_SMOLYAK, many, 40, 2, &q, &err) == MQ_OK, "%s", err.msg);
    CHECK(q.n == 81, "level 2 in 40-D: %d points", q.n);
    mq_design_free(&q);
    CHECK(mq_design_quadrature(MQ_DESIGN_SMOLYAK, many, 40, 60, &q, &err) == MQ_ERR_INVALID,
          "a huge grid accepted");
    CHECK_CONTAINS(err.msg, "more than 10^7");
}

static void test_refusals(void)
{
    const mq_germ germs[2] = { MQ_GERM_NORMAL, MQ_GERM_NORMAL };
    const mq_germ bad_germ[2] = { MQ_GERM_NORMAL, (mq_germ)7 };
    mq_design q;
    mq_error err;
    CHECK(mq_design_sample(MQ_DESIGN_MC, germs, 2, 0, 1, &q, &err) == MQ_ERR_INVALID, "0 samples");
    CHECK_CONTAINS(err.msg, "samples: expected at least 1, got 0");
    CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, -1, 5, 1, &q, &err) == MQ_ERR_INVALID,
          "-1 dims");
    CHECK_CONTAINS(err.msg, "dimensions: expected at least 0, got -1");
    CHECK(mq_design_sample(MQ_DESIGN_LHS, NULL, 0, 5, 1, &q, &err) == MQ_OK && q.n == 5 &&
              q.d == 0, "5 points of no dimension");
    mq_design_free(&q);
    CHECK(mq_design_sample(MQ_DESIGN_MC, bad_germ, 2, 5, 1, &q, &err) == MQ_ERR_INVALID, "germ 7");
    CHECK_CONTAINS(err.msg, "germs[2]: expected normal (0) or uniform (1), got 7");
    CHECK(mq_design_sample(MQ_DESIGN_TENSOR, germs, 2, 5, 1, &q, &err) == MQ_ERR_INVALID,
          "tensor sampled");
    CHECK_CONTAINS(err.msg, "design: 'tensor' is a quadrature design; give a level, not samples");
    mq_germ many[101] = { 0 };
    CHECK(mq_design_sample(MQ_DESIGN_HALTON, many, 101, 5, 1, &q, &err) == MQ_ERR_INVALID,
          "101-D Halton");
    CHECK_CONTAINS(err.msg, "dimensions: expected at most 100 for 'halton', got 101");
    CHECK(mq_design_quadrature(MQ_DESIGN_SMOLYAK, germs, 2, 0, &q, &err) == MQ_ERR_INVALID,
          "level 0");
    CHECK_CONTAINS(err.msg, "level: expected at least 1, got 0");
    CHECK(mq_design_quadrature(MQ_DESIGN_TENSOR, germs, 0, 2, &q, &err) == MQ_ERR_INVALID,
          "0 dims");
    CHECK_CONTAINS(err.msg, "dimensions: expected at least 1, got 0");
    CHECK(mq_design_quadrature(MQ_DESIGN_LHS, germs, 2, 2, &q, &err) == MQ_ERR_INVALID,
          "lhs with a level");
    CHECK_CONTAINS(err.msg, "design: 'lhs' is a sampling design; give samples, not a level");
    CHECK(q.xi == NULL && q.w == NULL && q.n == 0, "refused design not empty");
}

static void test_names(void)
{
    mq_error err;
    for (int i = MQ_DESIGN_MC; i <= MQ_DESIGN_SMOLYAK; i++) {
        mq_design_kind kind = MQ_DESIGN_MC;
        CHECK(mq_design_lookup(mq_design_name((mq_design_kind)i), &kind, &err) == MQ_OK, "%s",
              err.msg);
        CHECK(kind == (mq_design_kind)i, "%s found as %d", mq_design_name((mq_design_kind)i),
              (int)kind);
        CHECK(mq_design_is_quadrature(kind) == (i >= MQ_DESIGN_TENSOR), "%s quadrature?",
              mq_design_name(kind));
    }
    CHECK(strcmp(mq_design_name(MQ_DESIGN_HALTON), "halton") == 0, "halton's name");
    mq_design_kind kind;
    /* two letters swapped: one typo, so a suggestion */
    CHECK(mq_design_lookup("lsh", &kind, &err) == MQ_ERR_NOTFOUND, "lsh found");
    CHECK_CONTAINS(err.msg, "design: expected one of 'mc', 'lhs', 'halton', 'tensor', 'smolyak', "
                            "got 'lsh' (did you mean 'lhs'?)");
    CHECK(mq_design_lookup("haltn", &kind, &err) == MQ_ERR_NOTFOUND, "haltn found");
    CHECK_CONTAINS(err.msg, "got 'haltn' (did you mean 'halton'?)");
    CHECK(mq_design_lookup("sparse", &kind, &err) == MQ_ERR_NOTFOUND, "sparse found");
    CHECK(strstr(err.msg, "did you mean") == NULL, "a far-fetched suggestion: %s", err.msg);
}

int main(void)
{
    test_random_unit();
    test_quantile();
    test_distributions();
    test_mc();
    test_lhs();
    test_halton();
    test_gauss_rules();
    test_tensor();
    test_smolyak();
    test_refusals();
    test_names();
    return check_report("test_design");
}
