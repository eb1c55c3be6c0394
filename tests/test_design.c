/*
 * test_design.c - germs, distributions and designs against independent
 * facts: moments of the counter-based generator, known inverse normal
 * values, the strata of Latin hypercubes, the box discrepancy of Halton
 * points, the first Sobol' points, its direction numbers (the primitive
 * polynomials they encode, counted), its nets and their integration
 * error, enriched designs against designs drawn whole, exact moments of
 * the germ measures for Gauss rules, tensor grids and Smolyak grids, and
 * the messages of refused arguments.
 */
#include <limits.h>
#include <stdint.h>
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
    mq_dist normal = { MQ_DIST_NORMAL, 2, 0.5, 0, 0, MQ_GERM_NORMAL }, uniform = { MQ_DIST_UNIFORM, 1, 3, 0, 0, MQ_GERM_NORMAL };
    mq_dist lognormal = { MQ_DIST_LOGNORMAL, 0.1, 0.2, 0, 0, MQ_GERM_NORMAL };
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
        { { MQ_DIST_NORMAL, 0, -1, 0, 0, MQ_GERM_NORMAL }, "sigma: expected a number > 0, got -1" },
        { { MQ_DIST_NORMAL, 0, 0, 0, 0, MQ_GERM_NORMAL }, "sigma: expected a number > 0, got 0" },
        { { MQ_DIST_NORMAL, NAN, 1, 0, 0, MQ_GERM_NORMAL }, "mu: expected a finite number, got nan" },
        { { MQ_DIST_NORMAL, 0, INFINITY, 0, 0, MQ_GERM_NORMAL }, "sigma: expected a finite number, got inf" },
        { { MQ_DIST_UNIFORM, 2, 1, 0, 0, MQ_GERM_NORMAL }, "b: expected a number > a = 2, got 1" },
        { { MQ_DIST_UNIFORM, 2, 2, 0, 0, MQ_GERM_NORMAL }, "b: expected a number > a = 2, got 2" },
        { { MQ_DIST_UNIFORM, -INFINITY, 2, 0, 0, MQ_GERM_NORMAL }, "a: expected a finite number, got -inf" },
        { { MQ_DIST_UNIFORM, 0, NAN, 0, 0, MQ_GERM_NORMAL }, "b: expected a finite number, got nan" },
        { { MQ_DIST_LOGNORMAL, NAN, 1, 0, 0, MQ_GERM_NORMAL }, "mu_log: expected a finite number, got nan" },
        { { MQ_DIST_LOGNORMAL, 0, -0.5, 0, 0, MQ_GERM_NORMAL }, "sigma_log: expected a number > 0, got -0.5" },
        /* each finite, their moments not */
        { { MQ_DIST_UNIFORM, -1e308, 1e308, 0, 0, MQ_GERM_NORMAL }, "a, b: expected a distribution of finite mean "
                                              "and variance, got -1e+308 and 1e+308" },
        { { MQ_DIST_NORMAL, 0, 1e200, 0, 0, MQ_GERM_NORMAL }, "mu, sigma: expected a distribution of finite mean" },
        { { MQ_DIST_LOGNORMAL, 0, 30, 0, 0, MQ_GERM_NORMAL }, "mu_log, sigma_log: expected a distribution of finite" },
        { { MQ_DIST_LOGNORMAL, 800, 0.1, 0, 0, MQ_GERM_NORMAL }, "(mean inf, variance inf)" },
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

/* The integer X of a Sobol' coordinate xi of a uniform germ, where
 * xi = 2 (X + 1/2) 2^-32 - 1 holds exactly. */
static uint32_t sobol_bits(double xi)
{
    return (uint32_t)((xi + 1) * 0x1p31 - 0.5);
}

/* The unscrambled Sobol' points 0..7 in Joe and Kuo's dimensions 1, 2 and 3,
 * worked out by hand from the recurrence (dimension 1: v_j = 2^-j;
 * dimension 2, s = 1, m_1 = 1: v = 1/2, 3/4, 5/8; dimension 3, s = 2,
 * a = 1, m = 1, 3: v = 1/2, 3/4, 3/8) in Gray-code order, point i the XOR of
 * v_j over the bits j of i ^ (i >> 1). */
static void test_sobol_points(void)
{
    static const double want[8][3] = {
        { 0, 0, 0 },             { 0.5, 0.5, 0.5 },       { 0.75, 0.25, 0.25 },
        { 0.25, 0.75, 0.75 },    { 0.375, 0.375, 0.625 }, { 0.875, 0.875, 0.125 },
        { 0.625, 0.125, 0.875 }, { 0.125, 0.625, 0.375 }
    };
    const mq_germ germs[3] = { MQ_GERM_UNIFORM, MQ_GERM_UNIFORM, MQ_GERM_UNIFORM };
    mq_design s;
    mq_error err;
    CHECK(mq_design_sobol(germs, 3, 0, 8, 0, 0, &s, &err) == MQ_OK, "%s", err.msg);
    CHECK(s.n == 8 && s.d == 3 && s.w == NULL, "shape %d x %d", s.n, s.d);
    /* each coordinate sits at the centre of its interval of 2^-32 */
    for (int i = 0; i < 8; i++)
        for (int k = 0; k < 3; k++)
            CHECK(s.xi[i * 3 + k] == 2 * (want[i][k] + 0x1p-33) - 1,
                  "point %d, dimension %d: u = %.17g, want %g + 2^-33", i, k + 1,
                  (s.xi[i * 3 + k] + 1) / 2, want[i][k]);
    mq_design_free(&s);
    /* normal germs: the same u through the quantile */
    const mq_germ normal[2] = { MQ_GERM_NORMAL, MQ_GERM_NORMAL };
    CHECK(mq_design_sobol(normal, 2, 0, 8, 0, 0, &s, &err) == MQ_OK, "%s", err.msg);
    for (int i = 0; i < 16; i++)
        CHECK(s.xi[i] == mq_germ_quantile(MQ_GERM_NORMAL, want[i / 2][i % 2] + 0x1p-33),
              "normal point %d, dimension %d", i / 2, i % 2 + 1);
    CHECK(isfinite(s.xi[0]) && s.xi[0] < -5.9, "point 0 at %g", s.xi[0]);
    mq_design_free(&s);
}

/* The connection polynomial 1 + c_1 x + ... + c_L x^L (bit i: c_i) of the
 * shortest linear recurrence s_j = c_1 s_(j-1) ^ ... ^ c_L s_(j-L) of the n
 * bits s (Berlekamp-Massey over GF(2)); *length receives L. */
static uint64_t berlekamp_massey(const int *s, int n, int *length)
{
    uint64_t c = 1, b = 1;
    int L = 0, shift = 1;
    for (int j = 0; j < n; j++) {
        int discrepancy = s[j];
        for (int i = 1; i <= L; i++)
            discrepancy ^= (int)((c >> i) & 1) & s[j - i];
        if (!discrepancy) {
            shift++;
        } else if (2 * L <= j) {
            uint64_t t = c;
            c ^= b << shift;
            L = j + 1 - L;
            b = t;
            shift = 1;
        } else {
            c ^= b << shift;
            shift++;
        }
    }
    *length = L;
    return c;
}

/* The multiplicative order of x modulo the polynomial p of degree s over
 * GF(2) (bit i: the coefficient of x^i; p(0) = 1); 2^s - 1 when p is
 * primitive. */
static int order_of_x(uint64_t p, int s)
{
    uint64_t r = 1;
    int order = 0;
    do {
        r <<= 1;
        if ((r >> s) & 1)
            r ^= p;
        order++;
    } while (r != 1 && order <= (1 << s));
    return order;
}

/* Euler's totient of n. */
static int totient(int n)
{
    int phi = n;
    for (int q = 2; q * q <= n; q++)
        if (n % q == 0) {
            while (n % q == 0)
                n /= q;
            phi -= phi / q;
        }
    return n > 1 ? phi - phi / n : phi;
}

/* The direction numbers through the public points: unscrambled point
 * 2^j - 1 (Gray code 2^(j-1)) is v_j itself, j = 1..31, in every one of the
 * 1111 dimensions. Each m_j = v_j 2^(j-32) must be an odd integer below
 * 2^j; the top bits of v_1..v_31 recur with the dimension's primitive
 * polynomial, which Berlekamp-Massey recovers: their degrees never
 * decrease, each is primitive, and dimensions 2..1111 hold every one of
 * degree 1..13 exactly once (there are phi(2^s - 1) / s of degree s). The
 * initial m_1..m_s of every dimension, in order, hash (h = 31 h + m mod
 * 2^64) to the value computed from the lines d = 2..1111 of Joe and Kuo's
 * file new-joe-kuo-6.21201; its last line is checked in full. */
static void test_sobol_directions(void)
{
    enum { D = 1111, J = 31 };
    mq_germ *germs = malloc(sizeof(mq_germ) * D);
    uint32_t(*v)[J] = calloc(D, sizeof(uint32_t[J]));
    for (int k = 0; k < D; k++)
        germs[k] = MQ_GERM_UNIFORM;
    mq_error err;
    for (int j = 1; j <= J; j++) {
        mq_design p;
        int first = (int)((UINT64_C(1) << j) - 1);
        CHECK(mq_design_sobol(germs, D, first, 1, 0, 0, &p, &err) == MQ_OK, "%s", err.msg);
        for (int k = 0; k < D && p.xi; k++) {
            v[k][j - 1] = sobol_bits(p.xi[k]);
            CHECK((v[k][j - 1] + 0.5) * 0x1p-31 - 1 == p.xi[k], "not a 32-bit point");
        }
        mq_design_free(&p);
    }
    int bad_m = 0, vdc = 1;
    for (int k = 0; k < D; k++)
        for (int j = 1; j <= J; j++) {
            uint32_t m = v[k][j - 1] >> (32 - j);
            bad_m += (v[k][j - 1] & ((UINT32_C(1) << (32 - j)) - 1)) != 0 || m % 2 == 0 ||
                     m >= UINT32_C(1) << j;
            if (k == 0)
                vdc &= m == 1;
        }
    CHECK(bad_m == 0, "%d direction numbers m_j not odd integers below 2^j", bad_m);
    CHECK(vdc, "dimension 1 is not van der Corput's");

    int count[14] = { 0 }, prev = 1, ordered = 1, primitive = 1, distinct = 1;
    uint64_t *polys = malloc(sizeof(uint64_t) * D), hash = 0;
    for (int k = 1; k < D; k++) {
        int top[J], s;
        for (int j = 0; j < J; j++)
            top[j] = (int)(v[k][j] >> 31);
        uint64_t c = berlekamp_massey(top, J, &s), p = 0;
        for (int i = 0; i <= s; i++) /* p(x) = x^s c(1/x) */
            p |= ((c >> i) & 1) << (s - i);
        polys[k] = p;
        ordered &= s >= prev;
        prev = s;
        if (s < 1 || s > 13) {
            primitive = 0;
            continue;
        }
        count[s]++;
        primitive &= order_of_x(p, s) == (1 << s) - 1;
        for (int j = 1; j <= s; j++)
            hash = hash * 31 + (v[k][j - 1] >> (32 - j));
        for (int i = 1; i < k; i++)
            distinct &= polys[i] != p;
    }
    CHECK(ordered, "polynomial degrees decrease somewhere");
    CHECK(primitive, "a dimension's polynomial is not primitive of degree <= 13");
    CHECK(distinct, "two dimensions share a polynomial");
    for (int s = 1; s <= 13; s++)
        CHECK(count[s] == totient((1 << s) - 1) / s, "degree %d: %d polynomials, want %d", s,
              count[s], totient((1 << s) - 1) / s);
    CHECK(polys[1] == 3 && polys[2] == 7 && polys[3] == 11, "x + 1, x^2 + x + 1, x^3 + x + 1: "
          "%#llx %#llx %#llx", (unsigned long long)polys[1], (unsigned long long)polys[2],
          (unsigned long long)polys[3]);
    CHECK(hash == UINT64_C(0xd9ad7758a4294453), "the initial direction numbers hash to %#llx",
          (unsigned long long)hash);
    /* "1111 13 4094 1 1 5 15 19 1 7 211 157 603 403 1387 1583": the
     * polynomial x^13 + 2 a + 1 */
    static const uint32_t last[13] = { 1, 1, 5, 15, 19, 1, 7, 211, 157, 603, 403, 1387, 1583 };
    CHECK(polys[D - 1] == (UINT64_C(1) << 13) + 2 * 4094 + 1, "dimension 1111: polynomial %#llx",
          (unsigned long long)polys[D - 1]);
    for (int j = 1; j <= 13; j++)
        CHECK(v[D - 1][j - 1] >> (32 - j) == last[j - 1], "dimension 1111: m_%d = %u, want %u", j,
              (unsigned)(v[D - 1][j - 1] >> (32 - j)), (unsigned)last[j - 1]);
    free(polys);
    free(v);
    free(germs);
}

/* How many of the intervals [j 2^-m, (j + 1) 2^-m) of coordinate k hold
 * exactly one of the n = 2^m points of s from point `from` on. */
static int intervals_once(const mq_design *s, const mq_germ *germs, int k, int from, int m)
{
    int n = 1 << m, once = 0;
    int *count = calloc((size_t)n, sizeof(int));
    for (int i = from; i < from + n; i++) {
        int j = (int)floor(germ_cdf(germs[k], s->xi[(size_t)i * s->d + k]) * n);
        if (j >= 0 && j < n)
            count[j]++;
    }
    for (int j = 0; j < n; j++)
        once += count[j] == 1;
    free(count);
    return once;
}

/* The nets: the first 2^m points (m = 1..10), and the 2^m from 3 2^10 on,
 * of each of 20 dimensions put exactly one point in each interval of length
 * 2^-m, unscrambled and scrambled, for uniform and normal germs (the
 * points are 2^-33 inside their intervals, far above the CDF's rounding). */
static void test_sobol_nets(void)
{
    enum { D = 20 };
    mq_germ germs[D];
    for (int k = 0; k < D; k++)
        germs[k] = k % 3 == 2 ? MQ_GERM_NORMAL : MQ_GERM_UNIFORM;
    for (int scramble = 0; scramble < 2; scramble++)
        for (int block = 0; block < 2; block++) {
            mq_design s;
            mq_error err;
            CHECK(mq_design_sobol(germs, D, 3072 * block, 1024, 99, scramble, &s, &err) == MQ_OK,
                  "%s", err.msg);
            for (int k = 0; k < D; k++)
                for (int m = 1; m <= 10; m++) {
                    int once = intervals_once(&s, germs, k, 0, m);
                    CHECK(once == 1 << m, "%s, from %d, dimension %d: %d of %d intervals of "
                          "2^-%d hold one point", scramble ? "scrambled" : "unscrambled",
                          3072 * block, k + 1, once, 1 << m, m);
                }
            /* and the aligned blocks inside: points 512..767 at m = 8 */
            for (int k = 0; k < D; k++)
                CHECK(intervals_once(&s, germs, k, 512, 8) == 256, "dimension %d: block of 256",
                      k + 1);
            mq_design_free(&s);
        }
}

/* Nested scrambling is stratified sampling: the first n = 2^m scrambled
 * points put one point in each interval of 2^-m of a coordinate, uniformly
 * and independently within it, so the mean of u_k has variance
 * 1 / (12 n^3) (a random digital shift, one offset for all intervals,
 * would leave 1 / (12 n^2)). Over 400 seeds, n = 64, dimensions 1..5. */
static void test_sobol_stratified(void)
{
    enum { D = 5, N = 64, SEEDS = 400 };
    const mq_germ germs[D] = { MQ_GERM_UNIFORM, MQ_GERM_UNIFORM, MQ_GERM_UNIFORM,
                               MQ_GERM_UNIFORM, MQ_GERM_UNIFORM };
    double sq[D] = { 0 };
    for (int seed = 0; seed < SEEDS; seed++) {
        mq_design s;
        mq_error err;
        CHECK(mq_design_sobol(germs, D, 0, N, (uint64_t)seed, 1, &s, &err) == MQ_OK, "%s",
              err.msg);
        for (int k = 0; k < D && s.xi; k++) {
            double mean = 0;
            for (int i = 0; i < N; i++)
                mean += (s.xi[i * D + k] + 1) / 2 / N;
            sq[k] += (mean - 0.5) * (mean - 0.5);
        }
        mq_design_free(&s);
    }
    /* the mean of 400 squares of a near-normal error: 7% relative spread */
    for (int k = 0; k < D; k++)
        CHECK_NEAR(sq[k] / SEEDS * 12 * N * N * N, 1, 0.3);
}

/* Scrambling: reproducible, seed-dependent, unlike the plain sequence;
 * mq_design_sample's sobol is the scrambled sequence from 0; any range of
 * indices is the same rows of a longer design. */
static void test_sobol_scrambling(void)
{
    const mq_germ germs[4] = { MQ_GERM_UNIFORM, MQ_GERM_NORMAL, MQ_GERM_UNIFORM,
                               MQ_GERM_NORMAL };
    mq_design a, b, other, plain, sampled, range;
    mq_error err;
    CHECK(mq_design_sobol(germs, 4, 0, 200, 42, 1, &a, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_design_sobol(germs, 4, 0, 200, 42, 1, &b, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_design_sobol(germs, 4, 0, 200, 43, 1, &other, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_design_sobol(germs, 4, 0, 200, 42, 0, &plain, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_design_sample(MQ_DESIGN_SOBOL, germs, 4, 200, 42, &sampled, &err) == MQ_OK, "%s",
          err.msg);
    CHECK(mq_design_sobol(germs, 4, 120, 80, 42, 1, &range, &err) == MQ_OK, "%s", err.msg);
    CHECK(memcmp(a.xi, b.xi, sizeof(double) * 800) == 0, "same seed, other points");
    CHECK(memcmp(a.xi, sampled.xi, sizeof(double) * 800) == 0,
          "mq_design_sample is not the scrambled sequence");
    CHECK(memcmp(a.xi + 480, range.xi, sizeof(double) * 320) == 0, "points 120..199 differ");
    int differ_seed = 0, differ_plain = 0, inside = 1;
    for (int i = 0; i < 800; i++) {
        differ_seed += a.xi[i] != other.xi[i];
        differ_plain += a.xi[i] != plain.xi[i];
        inside &= germs[i % 4] == MQ_GERM_UNIFORM ? fabs(a.xi[i]) < 1 : isfinite(a.xi[i]);
    }
    CHECK(differ_seed == 800, "only %d of 800 coordinates change with the seed", differ_seed);
    CHECK(differ_plain == 800, "only %d of 800 coordinates change by scrambling", differ_plain);
    CHECK(inside, "a scrambled coordinate outside its germ's range");
    mq_design_free(&range);
    CHECK(mq_design_sobol(germs, 4, 120, 80, 42, 0, &range, &err) == MQ_OK, "%s", err.msg);
    CHECK(memcmp(plain.xi + 480, range.xi, sizeof(double) * 320) == 0, "plain 120..199 differ");
    mq_design_free(&a);
    mq_design_free(&b);
    mq_design_free(&other);
    mq_design_free(&plain);
    mq_design_free(&sampled);
    mq_design_free(&range);
}

/* RMS error over `seeds` seeds of the estimate by n points of design kind
 * of the integral over [0, 1]^d of prod_k (pi / 2) sin(pi u_k), exactly 1
 * (uniform germs: u = (xi + 1) / 2). */
static double sine_product_error(mq_design_kind kind, int d, int n, int seeds)
{
    const double pi = MQ_PI;
    mq_germ germs[8];
    for (int k = 0; k < d; k++)
        germs[k] = MQ_GERM_UNIFORM;
    double sq = 0;
    for (int seed = 1; seed <= seeds; seed++) {
        mq_design s;
        mq_error err;
        CHECK(mq_design_sample(kind, germs, d, n, (uint64_t)seed, &s, &err) == MQ_OK, "%s",
              err.msg);
        double sum = 0;
        for (int i = 0; i < n && s.xi; i++) {
            double f = 1;
            for (int k = 0; k < d; k++)
                f *= pi / 2 * sin(pi * (s.xi[i * d + k] + 1) / 2);
            sum += f;
        }
        sq += (sum / n - 1) * (sum / n - 1);
        mq_design_free(&s);
    }
    return sqrt(sq / seeds);
}

/* Integration of the sine product: in 5 dimensions with 4096 points the
 * Monte Carlo error is its standard error sqrt((pi^2 / 8)^5 - 1) / 64, the
 * scrambled Sobol' error an order of magnitude below; in 1 dimension the
 * Owen-scrambled net's error of a smooth integrand falls as n^-3/2 (Monte
 * Carlo's as n^-1/2): 16 times the points, at least 30 times less error. */
static void test_sobol_integration(void)
{
    const double pi = MQ_PI;
    double se = sqrt(pow(pi * pi / 8, 5) - 1) / sqrt(4096.0);
    double mc = sine_product_error(MQ_DESIGN_MC, 5, 4096, 8);
    double sobol = sine_product_error(MQ_DESIGN_SOBOL, 5, 4096, 8);
    CHECK(mc > se / 3 && mc < 3 * se, "MC error %g, standard error %g", mc, se);
    CHECK(sobol < se / 10, "Sobol' error %g not far below MC's %g", sobol, se);
    double coarse = sine_product_error(MQ_DESIGN_SOBOL, 1, 256, 32);
    double fine = sine_product_error(MQ_DESIGN_SOBOL, 1, 4096, 32);
    CHECK(fine < coarse / 30, "1-D error %g at 256 points, %g at 4096", coarse, fine);
}

/* Enrichment: mc, halton and sobol continue their sequences bit for bit;
 * lhs doubled (twice) is a Latin hypercube of the whole; lhs enriched by a
 * non-multiple fills distinct strata that old points leave empty. */
static void test_enrich(void)
{
    const mq_germ germs[4] = { MQ_GERM_UNIFORM, MQ_GERM_NORMAL, MQ_GERM_UNIFORM,
                               MQ_GERM_NORMAL };
    const mq_design_kind sequences[3] = { MQ_DESIGN_MC, MQ_DESIGN_HALTON, MQ_DESIGN_SOBOL };
    mq_error err;
    for (int s = 0; s < 3; s++) {
        mq_design old, more, whole, again;
        CHECK(mq_design_sample(sequences[s], germs, 4, 150, 17, &old, &err) == MQ_OK, "%s",
              err.msg);
        CHECK(mq_design_enrich(sequences[s], germs, 4, &old, 150, 17, &more, &err) == MQ_OK,
              "%s", err.msg);
        CHECK(mq_design_sample(sequences[s], germs, 4, 300, 17, &whole, &err) == MQ_OK, "%s",
              err.msg);
        CHECK(more.n == 150 && more.d == 4 && more.w == NULL, "%s: shape %d x %d",
              mq_design_name(sequences[s]), more.n, more.d);
        CHECK(memcmp(whole.xi, old.xi, sizeof(double) * 600) == 0 &&
                  memcmp(whole.xi + 600, more.xi, sizeof(double) * 600) == 0,
              "%s: 150 + 150 is not the design of 300", mq_design_name(sequences[s]));
        /* and again, from the 300 */
        CHECK(mq_design_enrich(sequences[s], germs, 4, &whole, 1, 17, &again, &err) == MQ_OK,
              "%s", err.msg);
        mq_design_free(&old);
        CHECK(mq_design_sample(sequences[s], germs, 4, 301, 17, &old, &err) == MQ_OK, "%s",
              err.msg);
        CHECK(memcmp(old.xi + 1200, again.xi, sizeof(double) * 4) == 0,
              "%s: point 300 differs", mq_design_name(sequences[s]));
        mq_design_free(&old);
        mq_design_free(&more);
        mq_design_free(&whole);
        mq_design_free(&again);
    }

    /* lhs: 150 -> 300 -> 600, a Latin hypercube at each step */
    mq_design parts[3];
    double *all = malloc(sizeof(double) * 600 * 4);
    CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, 4, 150, 5, &parts[0], &err) == MQ_OK, "%s",
          err.msg);
    memcpy(all, parts[0].xi, sizeof(double) * 600);
    for (int step = 1; step <= 2; step++) {
        int had = 150 << (step - 1), total = 2 * had;
        mq_design old = { had, 4, all, NULL, NULL };
        CHECK(mq_design_enrich(MQ_DESIGN_LHS, germs, 4, &old, had, 5, &parts[step], &err) ==
                  MQ_OK, "%s", err.msg);
        if (parts[step].n != had)
            continue;
        memcpy(all + (size_t)had * 4, parts[step].xi, sizeof(double) * (size_t)had * 4);
        mq_design whole = { total, 4, all, NULL, NULL };
        int *count = calloc((size_t)total, sizeof(int));
        for (int k = 0; k < 4; k++) {
            memset(count, 0, sizeof(int) * (size_t)total);
            for (int i = 0; i < total; i++)
                count[(int)floor(germ_cdf(germs[k], whole.xi[i * 4 + k]) * total)]++;
            int once = 0;
            for (int j = 0; j < total; j++)
                once += count[j] == 1;
            CHECK(once == total, "%d enriched to %d, dimension %d: %d of %d strata hold one "
                  "point", had, total, k + 1, once, total);
        }
        free(count);
    }
    /* the two enrichments drew their positions afresh: new point j's place
     * within its stratum is not the same in both */
    int same = 0;
    for (int i = 0; i < 150 * 4; i++) {
        double u1 = germ_cdf(germs[i % 4], parts[1].xi[i]) * 300;
        double u2 = germ_cdf(germs[i % 4], parts[2].xi[i]) * 600;
        same += fabs((u1 - floor(u1)) - (u2 - floor(u2))) < 1e-9;
    }
    CHECK(same == 0, "%d positions repeated by the second enrichment", same);
    for (int step = 0; step < 3; step++)
        mq_design_free(&parts[step]);

    /* 100 -> 150: the 50 new points take distinct strata of 150 that hold
     * no old point */
    mq_design old, more;
    CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, 4, 100, 8, &old, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_design_enrich(MQ_DESIGN_LHS, germs, 4, &old, 50, 8, &more, &err) == MQ_OK, "%s",
          err.msg);
    for (int k = 0; k < 4; k++) {
        int held[150] = { 0 }, fresh[150] = { 0 }, clash = 0, filled = 0;
        for (int i = 0; i < 100; i++)
            held[(int)floor(germ_cdf(germs[k], old.xi[i * 4 + k]) * 150)]++;
        for (int i = 0; i < 50; i++)
            fresh[(int)floor(germ_cdf(germs[k], more.xi[i * 4 + k]) * 150)]++;
        for (int j = 0; j < 150; j++) {
            clash += fresh[j] > 1 || (fresh[j] && held[j]);
            filled += held[j] > 0 || fresh[j] > 0;
        }
        int distinct_old = 0;
        for (int j = 0; j < 150; j++)
            distinct_old += held[j] > 0;
        CHECK(clash == 0, "dimension %d: %d strata with a new point and another", k + 1, clash);
        CHECK(filled == distinct_old + 50, "dimension %d: %d strata filled, want %d", k + 1,
              filled, distinct_old + 50);
    }
    mq_design_free(&old);
    mq_design_free(&more);
    free(all);
}

static void test_enrich_refusals(void)
{
    const mq_germ germs[3] = { MQ_GERM_NORMAL, MQ_GERM_NORMAL, MQ_GERM_UNIFORM };
    mq_design old, q, out;
    mq_error err;
    CHECK(mq_design_sample(MQ_DESIGN_SOBOL, germs, 2, 16, 1, &old, &err) == MQ_OK, "%s",
          err.msg);
    CHECK(mq_design_quadrature(MQ_DESIGN_TENSOR, germs, 2, 3, &q, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_design_enrich(MQ_DESIGN_TENSOR, germs, 2, &q, 5, 1, &out, &err) == MQ_ERR_INVALID,
          "tensor enriched");
    CHECK_CONTAINS(err.msg, "design: 'tensor' is a quadrature design; it cannot be enriched");
    CHECK(mq_design_enrich(MQ_DESIGN_SOBOL, germs, 2, &old, 0, 1, &out, &err) == MQ_ERR_INVALID,
          "0 more");
    CHECK_CONTAINS(err.msg, "samples: expected at least 1, got 0");
    CHECK(mq_design_enrich(MQ_DESIGN_SOBOL, germs, 3, &old, 4, 1, &out, &err) == MQ_ERR_INVALID,
          "3-D enrichment of a 2-D design");
    CHECK_CONTAINS(err.msg, "old: expected a design in 3 dimensions, got 2");
    CHECK(mq_design_enrich(MQ_DESIGN_MC, germs, 2, NULL, 4, 1, &out, &err) == MQ_ERR_INVALID,
          "no old design");
    CHECK_CONTAINS(err.msg, "old: expected the design to enrich, got none");
    CHECK(mq_design_enrich(MQ_DESIGN_LHS, germs, 2, &q, 4, 1, &out, &err) == MQ_ERR_INVALID,
          "a quadrature design enriched as lhs");
    CHECK_CONTAINS(err.msg, "old: expected a sampling design, got one with quadrature weights");
    mq_design huge = { INT_MAX - 5, 2, old.xi, NULL, NULL };
    CHECK(mq_design_enrich(MQ_DESIGN_HALTON, germs, 2, &huge, 10, 1, &out, &err) ==
              MQ_ERR_INVALID, "more than INT_MAX points");
    CHECK_CONTAINS(err.msg, "samples: expected at most 5 after the 2147483642 points of old, "
                            "got 10");
    CHECK(mq_design_enrich((mq_design_kind)9, germs, 2, &old, 4, 1, &out, &err) ==
              MQ_ERR_INVALID, "kind 9");
    CHECK_CONTAINS(err.msg, "design: expected 'mc', 'lhs', 'halton' or 'sobol', got kind 9");
    CHECK(out.xi == NULL && out.n == 0, "refused design not empty");

    mq_germ *many = calloc(1112, sizeof(mq_germ));
    CHECK(mq_design_sample(MQ_DESIGN_SOBOL, many, 1112, 4, 1, &out, &err) == MQ_ERR_INVALID,
          "1112-D Sobol'");
    CHECK_CONTAINS(err.msg, "dimensions: expected at most 1111 for 'sobol', got 1112");
    CHECK(mq_design_sobol(many, 1111, 0, 4, 1, 1, &out, &err) == MQ_OK, "%s", err.msg);
    mq_design_free(&out);
    CHECK(mq_design_sobol(germs, 2, -1, 4, 1, 1, &out, &err) == MQ_ERR_INVALID, "first -1");
    CHECK_CONTAINS(err.msg, "first: expected at least 0, got -1");
    CHECK(mq_design_sobol(germs, 2, 0, 0, 1, 1, &out, &err) == MQ_ERR_INVALID, "0 Sobol' points");
    CHECK_CONTAINS(err.msg, "samples: expected at least 1, got 0");
    CHECK(mq_design_sobol(germs, 2, INT_MAX - 1, 2, 1, 1, &out, &err) == MQ_OK &&
              fabs(out.xi[3]) < 40, "the last indices: %s", err.msg);
    mq_design_free(&out);
    CHECK(mq_design_sobol(germs, 2, 0, 4, 1, 1, NULL, &err) == MQ_ERR_INVALID, "no design");
    CHECK_CONTAINS(err.msg, "design: expected a design to fill, got none");
    CHECK(mq_design_quadrature(MQ_DESIGN_SOBOL, germs, 2, 2, &out, &err) == MQ_ERR_INVALID,
          "sobol with a level");
    CHECK_CONTAINS(err.msg, "design: 'sobol' is a sampling design; give samples, not a level");
    free(many);
    mq_design_free(&old);
    mq_design_free(&q);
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
    CHECK_CONTAINS(err.msg, "germs[2]: expected normal (0), uniform (1) or a distribution's family, got 7");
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
    for (int i = MQ_DESIGN_MC; i <= MQ_DESIGN_SOBOL; i++) {
        mq_design_kind kind = MQ_DESIGN_MC;
        CHECK(mq_design_lookup(mq_design_name((mq_design_kind)i), &kind, &err) == MQ_OK, "%s",
              err.msg);
        CHECK(kind == (mq_design_kind)i, "%s found as %d", mq_design_name((mq_design_kind)i),
              (int)kind);
        CHECK(mq_design_is_quadrature(kind) == (i == MQ_DESIGN_TENSOR || i == MQ_DESIGN_SMOLYAK),
              "%s quadrature?",
              mq_design_name(kind));
    }
    CHECK(strcmp(mq_design_name(MQ_DESIGN_HALTON), "halton") == 0, "halton's name");
    mq_design_kind kind;
    /* two letters swapped: one typo, so a suggestion */
    CHECK(mq_design_lookup("lsh", &kind, &err) == MQ_ERR_NOTFOUND, "lsh found");
    CHECK_CONTAINS(err.msg, "design: expected one of 'mc', 'lhs', 'halton', 'tensor', 'smolyak', "
                            "'sobol', got 'lsh' (did you mean 'lhs'?)");
    CHECK(mq_design_lookup("sobel", &kind, &err) == MQ_ERR_NOTFOUND, "sobel found");
    CHECK_CONTAINS(err.msg, "got 'sobel' (did you mean 'sobol'?)");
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
    test_sobol_points();
    test_sobol_directions();
    test_sobol_nets();
    test_sobol_stratified();
    test_sobol_scrambling();
    test_sobol_integration();
    test_enrich();
    test_enrich_refusals();
    test_gauss_rules();
    test_tensor();
    test_smolyak();
    test_refusals();
    test_names();
    return check_report("test_design");
}
