/*
 * test_pce.c - orthonormal bases and polynomial chaos expansions: the 1-D
 * polynomials against their closed forms, orthonormality under Gauss rules
 * built here, basis sizes and order, exact recovery of polynomials by
 * regression and projection, moments and Sobol indices with known values
 * (linear Gaussian, products, Ishigami), convergence on a lognormal,
 * leave-one-out errors against brute force, and the refusals.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "test_random.h"
#include "mavuq/uq.h"

static const double PI = MQ_PI;

/* A germ value drawn from g's measure. */
static double draw(mq_germ g)
{
    return g == MQ_GERM_NORMAL ? gauss() : 2 * unit() - 1;
}

/* n random points of the germs, row-major n x d. */
static double *random_points(const mq_germ *germs, int d, int n)
{
    double *xi = malloc(sizeof(double) * (size_t)n * (size_t)d);
    for (int i = 0; i < n * d; i++)
        xi[i] = draw(germs[i % d]);
    return xi;
}

/* ---- Gauss rules built here, independently of the library --------------- */

/* The orthonormal polynomials 0 .. n of g at x into p (n + 1 values), from
 * the classic forms: He_{k+1} = x He_k - k He_{k-1} scaled by 1/sqrt(k!),
 * (k+1) P_{k+1} = (2k+1) x P_k - k P_{k-1} scaled by sqrt(2k+1). */
static void classic_polys(mq_germ g, int n, double x, double *p)
{
    double prev = 0, cur = 1, fact = 1;
    for (int k = 0; k <= n; k++) {
        if (k > 0)
            fact *= k;
        p[k] = g == MQ_GERM_NORMAL ? cur / sqrt(fact) : cur * sqrt(2.0 * k + 1);
        double next = g == MQ_GERM_NORMAL ? x * cur - k * prev
                                          : ((2.0 * k + 1) * x * cur - k * prev) / (k + 1);
        prev = cur;
        cur = next;
    }
}

/* The n-point Gauss rule of g's probability measure: the roots of p_n by
 * scanning for sign changes and bisecting, the weights 1 / sum_{k<n} p_k^2
 * (Christoffel numbers). Returns the number of roots found. */
static int gauss_rule(mq_germ g, int n, double *x, double *w)
{
    double p[64], L = g == MQ_GERM_NORMAL ? sqrt(4.0 * n + 2) + 1 : 1;
    double h = 1e-3, a = -L + 1.234567e-4;
    int found = 0;
    classic_polys(g, n, a, p);
    double fa = p[n];
    for (; a < L && found < n; a += h) {
        classic_polys(g, n, a + h, p);
        double fb = p[n];
        if (fa * fb < 0) {
            double lo = a, hi = a + h, flo = fa;
            for (int it = 0; it < 200 && hi - lo > 0; it++) {
                double mid = 0.5 * (lo + hi);
                if (mid == lo || mid == hi)
                    break;
                classic_polys(g, n, mid, p);
                if ((p[n] < 0) == (flo < 0)) {
                    lo = mid;
                    flo = p[n];
                } else {
                    hi = mid;
                }
            }
            x[found++] = 0.5 * (lo + hi);
        }
        fa = fb;
    }
    for (int i = 0; i < found; i++) {
        classic_polys(g, n, x[i], p);
        double s = 0;
        for (int k = 0; k < n; k++)
            s += p[k] * p[k];
        w[i] = 1 / s;
    }
    return found;
}

/* E[x^m] under g's measure. */
static double moment(mq_germ g, int m)
{
    if (m % 2)
        return 0;
    if (g == MQ_GERM_UNIFORM)
        return 1.0 / (m + 1);
    double s = 1;
    for (int k = m - 1; k > 0; k -= 2)
        s *= k;
    return s;
}

/* The tensor grid of `points` Gauss points per germ. */
static mq_design tensor_grid(const mq_germ *germs, int d, int points)
{
    double x[2][64], w[2][64];
    for (int g = 0; g < 2; g++)
        gauss_rule((mq_germ)g, points, x[g], w[g]);
    int n = 1;
    for (int k = 0; k < d; k++)
        n *= points;
    mq_design q = { n, d, malloc(sizeof(double) * (size_t)(n * d)),
                    malloc(sizeof(double) * (size_t)n), NULL };
    for (int i = 0; i < n; i++) {
        int rest = i;
        q.w[i] = 1;
        for (int k = 0; k < d; k++) {
            int at = rest % points;
            rest /= points;
            q.xi[i * d + k] = x[germs[k]][at];
            q.w[i] *= w[germs[k]][at];
        }
    }
    return q;
}

static void free_grid(mq_design *q)
{
    free(q->xi);
    free(q->w);
}

/* ---- helpers on bases --------------------------------------------------- */

/* The index of the term with degrees alpha, or -1. */
static int term_index(const mq_basis *b, const int *alpha)
{
    int d = mq_basis_dim(b);
    for (int j = 0; j < mq_basis_size(b); j++) {
        const int *t = mq_basis_term(b, j);
        int same = 1;
        for (int k = 0; k < d; k++)
            same &= t[k] == alpha[k];
        if (same)
            return j;
    }
    return -1;
}

/* Y (column-major n x nout) = sum_j C[k P + j] psi_j(xi_i). */
static void expansion_values(const mq_basis *b, int n, const double *xi, int nout,
                             const double *C, double *Y)
{
    int P = mq_basis_size(b), d = mq_basis_dim(b);
    double *psi = malloc(sizeof(double) * (size_t)P);
    for (int i = 0; i < n; i++) {
        mq_basis_eval(b, xi + i * d, psi);
        for (int k = 0; k < nout; k++) {
            double y = 0;
            for (int j = 0; j < P; j++)
                y += C[k * P + j] * psi[j];
            Y[k * n + i] = y;
        }
    }
    free(psi);
}

static double binomial(int n, int k)
{
    double c = 1;
    for (int i = 1; i <= k; i++)
        c = c * (n - k + i) / i;
    return c;
}

/* ---- the 1-D polynomials ------------------------------------------------ */

static void test_closed_forms(void)
{
    const double xs[] = { -2.5, -1, -0.3, 0, 0.7, 1, 1.9 };
    for (int i = 0; i < 7; i++) {
        double x = xs[i];
        CHECK_NEAR(mq_poly(MQ_GERM_NORMAL, 0, x), 1, 1e-15);
        CHECK_NEAR(mq_poly(MQ_GERM_NORMAL, 1, x), x, 1e-15);
        CHECK_NEAR(mq_poly(MQ_GERM_NORMAL, 2, x), (x * x - 1) / sqrt(2), 1e-13);
        CHECK_NEAR(mq_poly(MQ_GERM_NORMAL, 3, x), (x * x * x - 3 * x) / sqrt(6), 1e-13);
        CHECK_NEAR(mq_poly(MQ_GERM_NORMAL, 4, x), (pow(x, 4) - 6 * x * x + 3) / sqrt(24), 1e-13);
        CHECK_NEAR(mq_poly(MQ_GERM_UNIFORM, 0, x), 1, 1e-15);
        CHECK_NEAR(mq_poly(MQ_GERM_UNIFORM, 1, x), sqrt(3) * x, 1e-14);
        CHECK_NEAR(mq_poly(MQ_GERM_UNIFORM, 2, x), sqrt(5) * (3 * x * x - 1) / 2, 1e-13);
        CHECK_NEAR(mq_poly(MQ_GERM_UNIFORM, 3, x), sqrt(7) * (5 * x * x * x - 3 * x) / 2, 1e-13);
    }
    CHECK(isnan(mq_poly(MQ_GERM_NORMAL, -1, 0.5)), "a negative degree is not a polynomial");
}

/* The test's own Gauss rules integrate every moment up to degree 2n - 1 and
 * agree with the classic tables. */
static void test_gauss_rules(void)
{
    double x[64], w[64];
    for (int g = 0; g < 2; g++)
        for (int n = 1; n <= 20; n++) {
            int found = gauss_rule((mq_germ)g, n, x, w);
            CHECK(found == n, "germ %d: %d of %d roots", g, found, n);
            for (int m = 0; m < 2 * n; m++) {
                double s = 0, scale = 0; /* scale: E|x|^m, what rounding is relative to */
                for (int i = 0; i < n; i++) {
                    s += w[i] * pow(x[i], m);
                    scale += w[i] * pow(fabs(x[i]), m);
                }
                double want = moment((mq_germ)g, m);
                CHECK(fabs(s - want) <= 1e-12 * scale + 1e-14,
                      "germ %d n %d moment %d: %.17g vs %.17g", g, n, m, s, want);
            }
        }
    gauss_rule(MQ_GERM_NORMAL, 3, x, w);
    CHECK_NEAR(x[0], -sqrt(3), 1e-14);
    CHECK_NEAR(x[1], 0, 1e-14);
    CHECK_NEAR(w[0], 1.0 / 6, 1e-14);
    CHECK_NEAR(w[1], 2.0 / 3, 1e-14);
    gauss_rule(MQ_GERM_NORMAL, 5, x, w);
    CHECK_NEAR(x[0], -sqrt(5 + sqrt(10)), 1e-13);
    CHECK_NEAR(x[1], -sqrt(5 - sqrt(10)), 1e-13);
    CHECK_NEAR(w[0], (7 - 2 * sqrt(10)) / 60, 1e-14);
    CHECK_NEAR(w[1], (7 + 2 * sqrt(10)) / 60, 1e-14);
    CHECK_NEAR(w[2], 8.0 / 15, 1e-14);
    gauss_rule(MQ_GERM_UNIFORM, 4, x, w);
    CHECK_NEAR(x[0], -0.8611363115940526, 1e-14);
    CHECK_NEAR(x[1], -0.3399810435848563, 1e-14);
    CHECK_NEAR(w[0], 0.3478548451374538 / 2, 1e-14);
    CHECK_NEAR(w[1], 0.6521451548625461 / 2, 1e-14);
}

/* ---- bases --------------------------------------------------------------- */

/* E[psi_i psi_j] = delta_ij on a tensor Gauss rule exact for the products,
 * and every term the product of its 1-D polynomials. */
static void test_orthonormality(void)
{
    mq_germ germs[3] = { MQ_GERM_NORMAL, MQ_GERM_UNIFORM, MQ_GERM_NORMAL };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, 3, 5, 1, &err);
    CHECK(b != NULL, "%s", err.msg);
    if (!b)
        return;
    int P = mq_basis_size(b);
    mq_design q = tensor_grid(germs, 3, 6); /* exact to degree 11 per dimension */
    double *gram = calloc((size_t)(P * P), sizeof(double));
    double *psi = malloc(sizeof(double) * (size_t)P);
    for (int i = 0; i < q.n; i++) {
        mq_basis_eval(b, q.xi + 3 * i, psi);
        for (int r = 0; r < P; r++)
            for (int c = 0; c < P; c++)
                gram[r * P + c] += q.w[i] * psi[r] * psi[c];
    }
    double worst = 0;
    for (int r = 0; r < P; r++)
        for (int c = 0; c < P; c++)
            worst = fmax(worst, fabs(gram[r * P + c] - (r == c)));
    CHECK(worst < 1e-12, "E[psi_i psi_j] off the identity by %g", worst);

    double x[3];
    for (int trial = 0; trial < 20; trial++) {
        for (int k = 0; k < 3; k++)
            x[k] = draw(germs[k]);
        mq_basis_eval(b, x, psi);
        for (int j = 0; j < P; j++) {
            const int *alpha = mq_basis_term(b, j);
            double want = 1;
            for (int k = 0; k < 3; k++)
                want *= mq_poly(germs[k], alpha[k], x[k]);
            CHECK(fabs(psi[j] - want) <= 1e-12 * fmax(1, fabs(want)), "term %d: %g vs %g", j,
                  psi[j], want);
        }
    }
    free(gram);
    free(psi);
    free_grid(&q);
    mq_basis_free(b);
}

/* Number of alpha in [0, p]^d with sum alpha_k^q <= p^q, by brute force. */
static int brute_force_count(int d, int p, double q)
{
    int count = 0, total = 1, alpha[8];
    for (int k = 0; k < d; k++)
        total *= p + 1;
    for (int i = 0; i < total; i++) {
        int rest = i;
        double s = 0;
        for (int k = 0; k < d; k++) {
            alpha[k] = rest % (p + 1);
            rest /= p + 1;
            s += pow(alpha[k], q);
        }
        count += pow(s, 1 / q) <= p + 1e-9;
    }
    return count;
}

static void test_basis_sizes(void)
{
    mq_germ germs[8] = { 0 };
    mq_error err;
    for (int d = 1; d <= 7; d++)
        for (int p = 0; p <= 6; p++) {
            mq_basis *b = mq_basis_new(germs, d, p, 1, &err);
            CHECK(b && mq_basis_size(b) == (int)binomial(p + d, d), "d %d p %d: %d terms", d, p,
                  b ? mq_basis_size(b) : -1);
            CHECK(b && mq_basis_dim(b) == d, "d %d", d);
            mq_basis_free(b);
        }
    mq_basis *b = mq_basis_new(germs, 6, 3, 1, &err);
    CHECK(b && mq_basis_size(b) == 84, "d 6 p 3: %d terms", b ? mq_basis_size(b) : -1);
    mq_basis_free(b);

    for (int d = 2; d <= 5; d++)
        for (int p = 2; p <= 6; p++) {
            b = mq_basis_new(germs, d, p, 0.5, &err);
            int P = b ? mq_basis_size(b) : -1;
            CHECK(P > 0 && P < (int)binomial(p + d, d), "q 0.5, d %d p %d: %d terms", d, p, P);
            CHECK(P == brute_force_count(d, p, 0.5), "q 0.5, d %d p %d: %d terms, want %d", d, p,
                  P, brute_force_count(d, p, 0.5));
            int alpha[8] = { 0 };
            for (int k = 0; b && k < d; k++) {
                alpha[k] = p;
                CHECK(term_index(b, alpha) >= 0, "q 0.5, d %d p %d: x_%d^%d missing", d, p, k, p);
                alpha[k] = 0;
            }
            mq_basis_free(b);
        }
    for (int d = 2; d <= 4; d++)
        for (int p = 1; p <= 7; p++) {
            b = mq_basis_new(germs, d, p, 0.7, &err);
            CHECK(b && mq_basis_size(b) == brute_force_count(d, p, 0.7), "q 0.7 d %d p %d", d, p);
            mq_basis_free(b);
        }
}

/* Constant first, then by total degree, lexicographically descending within
 * a degree; the boundary (1, 1) of sqrt a + sqrt b <= 2 is included. */
static void test_basis_order(void)
{
    mq_germ germs[3] = { MQ_GERM_NORMAL, MQ_GERM_NORMAL, MQ_GERM_UNIFORM };
    static const int want3[10][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 },
                                      { 2, 0, 0 }, { 1, 1, 0 }, { 1, 0, 1 }, { 0, 2, 0 },
                                      { 0, 1, 1 }, { 0, 0, 2 } };
    static const int want_hyp[10][2] = { { 0, 0 }, { 1, 0 }, { 0, 1 }, { 2, 0 }, { 1, 1 },
                                         { 0, 2 }, { 3, 0 }, { 0, 3 }, { 4, 0 }, { 0, 4 } };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, 3, 2, 1, &err);
    CHECK(b && mq_basis_size(b) == 10, "d 3 p 2");
    for (int j = 0; b && j < 10; j++) {
        const int *t = mq_basis_term(b, j);
        CHECK(t[0] == want3[j][0] && t[1] == want3[j][1] && t[2] == want3[j][2],
              "term %d is (%d,%d,%d)", j, t[0], t[1], t[2]);
    }
    mq_basis_free(b);
    b = mq_basis_new(germs, 2, 4, 0.5, &err);
    CHECK(b && mq_basis_size(b) == 10, "d 2 p 4 q 0.5: %d terms", b ? mq_basis_size(b) : -1);
    for (int j = 0; b && j < 10 && j < mq_basis_size(b); j++) {
        const int *t = mq_basis_term(b, j);
        CHECK(t[0] == want_hyp[j][0] && t[1] == want_hyp[j][1], "term %d is (%d,%d)", j, t[0],
              t[1]);
    }
    mq_basis_free(b);
    b = mq_basis_new(germs, 3, 0, 1, &err);
    CHECK(b && mq_basis_size(b) == 1, "order 0");
    double psi[1], x[3] = { 0.3, -1, 0.2 };
    if (b)
        mq_basis_eval(b, x, psi);
    CHECK(b && psi[0] == 1, "the constant");
    mq_basis_free(b);
}

static void test_basis_errors(void)
{
    mq_germ germs[40] = { 0 }, bad[2] = { MQ_GERM_NORMAL, (mq_germ)7 };
    mq_error err;
    CHECK(!mq_basis_new(germs, 3, -1, 1, &err), "order -1");
    CHECK(err.code == MQ_ERR_INVALID, "code %d", err.code);
    CHECK_CONTAINS(err.msg, "order: expected a whole number in [0, 30], got -1");
    CHECK(!mq_basis_new(germs, 3, 31, 1, &err), "order 31");
    CHECK_CONTAINS(err.msg, "got 31");
    CHECK(!mq_basis_new(germs, 3, 2, 1.5, &err), "q 1.5");
    CHECK_CONTAINS(err.msg, "truncation: expected q in (0, 1], got 1.5");
    CHECK(!mq_basis_new(germs, 3, 2, 0, &err), "q 0");
    CHECK_CONTAINS(err.msg, "truncation: expected q in (0, 1], got 0");
    CHECK(!mq_basis_new(germs, 3, 2, NAN, &err), "q nan");
    CHECK(!mq_basis_new(germs, 0, 2, 1, &err), "d 0");
    CHECK_CONTAINS(err.msg, "dimensions: expected at least 1, got 0");
    CHECK(!mq_basis_new(bad, 2, 2, 1, &err), "germ 7");
    CHECK_CONTAINS(err.msg, "germ 2, got 7");
    /* C(40, 10) = 847660528 terms */
    CHECK(!mq_basis_new(germs, 30, 10, 1, &err), "a huge basis");
    CHECK_CONTAINS(err.msg, "847660528 terms");
    /* the hyperbolic truncation keeps it small enough */
    mq_basis *b = mq_basis_new(germs, 30, 10, 0.4, &err);
    CHECK(b != NULL, "%s", err.msg);
    mq_basis_free(b);
}

/* ---- regression and projection ------------------------------------------ */

/* Random coefficients for nout outputs on P terms. */
static double *random_coefficients(int P, int nout)
{
    double *C = malloc(sizeof(double) * (size_t)(P * nout));
    for (int i = 0; i < P * nout; i++)
        C[i] = gauss();
    return C;
}

/* max_j |got_j - want_j| over the coefficients of every output. */
static double coefficient_error(const mq_pce *pce, const double *C)
{
    int P = mq_basis_size(mq_pce_basis(pce));
    double worst = 0;
    for (int k = 0; k < mq_pce_outputs(pce); k++) {
        const double *c = mq_pce_coefficients(pce, k);
        for (int j = 0; j < P; j++)
            worst = fmax(worst, fabs(c[j] - C[k * P + j]));
    }
    return worst;
}

static void test_regression_exact(void)
{
    const mq_germ sets[3][3] = { { MQ_GERM_NORMAL, MQ_GERM_NORMAL, MQ_GERM_NORMAL },
                                 { MQ_GERM_UNIFORM, MQ_GERM_UNIFORM, MQ_GERM_UNIFORM },
                                 { MQ_GERM_NORMAL, MQ_GERM_UNIFORM, MQ_GERM_NORMAL } };
    mq_error err;
    for (int s = 0; s < 3; s++) {
        mq_basis *b = mq_basis_new(sets[s], 3, 4, 1, &err);
        int P = mq_basis_size(b), n = 3 * P, nout = 5;
        double *xi = random_points(sets[s], 3, n), *C = random_coefficients(P, nout);
        double *Y = malloc(sizeof(double) * (size_t)(n * nout)), cond = 0;
        expansion_values(b, n, xi, nout, C, Y);
        mq_pce *pce = mq_pce_regression(b, n, xi, nout, Y, &cond, &err);
        CHECK(pce != NULL, "%s", err.msg);
        if (pce) {
            CHECK(mq_pce_outputs(pce) == nout && mq_pce_basis(pce) == b, "shape");
            double e = coefficient_error(pce, C);
            CHECK(e < 1e-10, "germ set %d: coefficients off by %g", s, e);
            CHECK(cond >= 1 && cond < 1e6, "germ set %d: condition number %g", s, cond);
            for (int k = 0; k < nout; k++) {
                CHECK(mq_pce_loo(pce, k) < 1e-20, "exact fit: LOO %g", mq_pce_loo(pce, k));
                double x[3] = { draw(sets[s][0]), draw(sets[s][1]), draw(sets[s][2]) }, y;
                expansion_values(b, 1, x, 1, C + k * P, &y);
                CHECK_NEAR(mq_pce_eval(pce, k, x), y, 1e-10 * fmax(1, fabs(y)));
            }
        }
        mq_pce_free(pce);
        free(xi);
        free(C);
        free(Y);
        mq_basis_free(b);
    }
}

/* A polynomial written in monomials: y = x1^2 x2 + 3 x3 with x1, x3 normal,
 * x2 uniform: x1^2 = 1 + sqrt2 psi_2, x2 = psi_1 / sqrt3. */
static void test_regression_monomials(void)
{
    mq_germ germs[3] = { MQ_GERM_NORMAL, MQ_GERM_UNIFORM, MQ_GERM_NORMAL };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, 3, 3, 1, &err);
    int P = mq_basis_size(b), n = 60;
    double *xi = random_points(germs, 3, n), *Y = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) {
        const double *x = xi + 3 * i;
        Y[i] = x[0] * x[0] * x[1] + 3 * x[2];
    }
    double *want = calloc((size_t)P, sizeof(double));
    const int a010[3] = { 0, 1, 0 }, a210[3] = { 2, 1, 0 }, a001[3] = { 0, 0, 1 };
    want[term_index(b, a010)] = 1 / sqrt(3);
    want[term_index(b, a210)] = sqrt(2) / sqrt(3);
    want[term_index(b, a001)] = 3;
    mq_pce *pce = mq_pce_regression(b, n, xi, 1, Y, NULL, &err);
    CHECK(pce != NULL, "%s", err.msg);
    if (pce) {
        CHECK(coefficient_error(pce, want) < 1e-10, "off by %g", coefficient_error(pce, want));
        /* mean E[x1^2] E[x2] = 0, variance E[x1^4] E[x2^2] + 9 = 3 / 3 + 9 */
        CHECK_NEAR(mq_pce_mean(pce, 0), 0, 1e-10);
        CHECK_NEAR(mq_pce_variance(pce, 0), 10, 1e-10);
    }
    mq_pce_free(pce);
    free(xi);
    free(Y);
    free(want);
    mq_basis_free(b);
}

static void test_projection_exact(void)
{
    const mq_germ sets[3][3] = { { MQ_GERM_NORMAL, MQ_GERM_NORMAL, MQ_GERM_NORMAL },
                                 { MQ_GERM_UNIFORM, MQ_GERM_UNIFORM, MQ_GERM_UNIFORM },
                                 { MQ_GERM_UNIFORM, MQ_GERM_NORMAL, MQ_GERM_UNIFORM } };
    mq_error err;
    for (int s = 0; s < 3; s++) {
        mq_basis *b = mq_basis_new(sets[s], 3, 4, 1, &err);
        int P = mq_basis_size(b), nout = 4;
        mq_design q = tensor_grid(sets[s], 3, 5); /* exact to degree 9 >= 4 + 4 */
        double *C = random_coefficients(P, nout);
        double *Y = malloc(sizeof(double) * (size_t)(q.n * nout));
        expansion_values(b, q.n, q.xi, nout, C, Y);
        mq_pce *pce = mq_pce_projection(b, &q, nout, Y, &err);
        CHECK(pce != NULL, "%s", err.msg);
        if (pce) {
            double e = coefficient_error(pce, C);
            CHECK(e < 1e-10, "germ set %d: coefficients off by %g", s, e);
            CHECK(isnan(mq_pce_loo(pce, 0)), "projection has no LOO");
        }
        mq_pce_free(pce);
        free_grid(&q);
        free(C);
        free(Y);
        mq_basis_free(b);
    }
}

/* ---- moments and Sobol indices ------------------------------------------ */

/* y = a'xi + b, xi standard normal: mean b, variance |a|^2, S_i = ST_i =
 * a_i^2 / |a|^2. */
static void test_linear_gaussian(void)
{
    enum { D = 4 };
    mq_germ germs[D] = { 0 };
    const double a[D] = { 1.5, -0.5, 2, 0.25 }, b0 = 3.25;
    double norm2 = 0;
    for (int k = 0; k < D; k++)
        norm2 += a[k] * a[k];
    mq_error err;
    for (int order = 1; order <= 2; order++) {
        mq_basis *b = mq_basis_new(germs, D, order, 1, &err);
        int n = 4 * mq_basis_size(b);
        double *xi = random_points(germs, D, n), *Y = malloc(sizeof(double) * (size_t)n);
        for (int i = 0; i < n; i++) {
            Y[i] = b0;
            for (int k = 0; k < D; k++)
                Y[i] += a[k] * xi[i * D + k];
        }
        mq_pce *pce = mq_pce_regression(b, n, xi, 1, Y, NULL, &err);
        CHECK(pce != NULL, "%s", err.msg);
        if (pce) {
            double first[D], total[D];
            CHECK_NEAR(mq_pce_mean(pce, 0), b0, 1e-10);
            CHECK_NEAR(mq_pce_variance(pce, 0), norm2, 1e-10);
            mq_pce_sobol(pce, 0, first, total);
            for (int k = 0; k < D; k++) {
                CHECK_NEAR(first[k], a[k] * a[k] / norm2, 1e-10);
                CHECK_NEAR(total[k], a[k] * a[k] / norm2, 1e-10);
            }
        }
        mq_pce_free(pce);
        free(xi);
        free(Y);
        mq_basis_free(b);
    }
}

/* Interactions: y1 = x1 x2 (S = 0, ST = 1 both), y2 = x1 + x1 x2 (var 2,
 * S1 = 1/2, S2 = 0, ST1 = 1, ST2 = 1/2), y3 = 7 (zeros), x3 idle. */
static void test_sobol_interactions(void)
{
    mq_germ germs[3] = { MQ_GERM_NORMAL, MQ_GERM_NORMAL, MQ_GERM_UNIFORM };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, 3, 3, 1, &err);
    int n = 80;
    double *xi = random_points(germs, 3, n), *Y = malloc(sizeof(double) * (size_t)(3 * n));
    for (int i = 0; i < n; i++) {
        double x1 = xi[3 * i], x2 = xi[3 * i + 1];
        Y[i] = x1 * x2;
        Y[n + i] = x1 + x1 * x2;
        Y[2 * n + i] = 7;
    }
    mq_pce *pce = mq_pce_regression(b, n, xi, 3, Y, NULL, &err);
    CHECK(pce != NULL, "%s", err.msg);
    if (pce) {
        static const double want_first[3][3] = { { 0, 0, 0 }, { 0.5, 0, 0 }, { 0, 0, 0 } };
        static const double want_total[3][3] = { { 1, 1, 0 }, { 1, 0.5, 0 }, { 0, 0, 0 } };
        double first[3], total[3];
        for (int k = 0; k < 3; k++) {
            mq_pce_sobol(pce, k, first, total);
            for (int m = 0; m < 3; m++) {
                CHECK_NEAR(first[m], want_first[k][m], 1e-10);
                CHECK_NEAR(total[m], want_total[k][m], 1e-10);
            }
        }
        CHECK_NEAR(mq_pce_variance(pce, 1), 2, 1e-10);
        CHECK_NEAR(mq_pce_mean(pce, 2), 7, 1e-10);
        CHECK(mq_pce_variance(pce, 2) < 1e-20, "constant: variance %g", mq_pce_variance(pce, 2));
        CHECK(mq_pce_loo(pce, 2) == 0, "constant: LOO %g", mq_pce_loo(pce, 2));
    }
    mq_pce_free(pce);
    free(xi);
    free(Y);
    mq_basis_free(b);
}

/* Ishigami y = sin x1 + 7 sin^2 x2 + 0.1 x3^4 sin x1 on [-pi, pi]^3 (germ
 * xi = x / pi): the analytical mean, variance and Sobol indices. */
static void test_ishigami(void)
{
    enum { ORDER = 12, SAMPLES = 2000 };
    const double A = 7, B = 0.1, pi4 = pow(PI, 4), pi8 = pow(PI, 8);
    const double V1 = 0.5 * pow(1 + B * pi4 / 5, 2), V2 = A * A / 8, V13 = 8 * B * B * pi8 / 225;
    const double V = V1 + V2 + V13;
    const double want_first[3] = { V1 / V, V2 / V, 0 };
    const double want_total[3] = { (V1 + V13) / V, V2 / V, V13 / V };
    mq_germ germs[3] = { MQ_GERM_UNIFORM, MQ_GERM_UNIFORM, MQ_GERM_UNIFORM };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, 3, ORDER, 1, &err);
    double *xi = random_points(germs, 3, SAMPLES), *Y = malloc(sizeof(double) * SAMPLES);
    for (int i = 0; i < SAMPLES; i++) {
        double x1 = PI * xi[3 * i], x2 = PI * xi[3 * i + 1], x3 = PI * xi[3 * i + 2];
        Y[i] = sin(x1) + A * sin(x2) * sin(x2) + B * pow(x3, 4) * sin(x1);
    }
    double cond = 0;
    mq_pce *pce = mq_pce_regression(b, SAMPLES, xi, 1, Y, &cond, &err);
    CHECK(pce != NULL, "%s", err.msg);
    if (pce) {
        double first[3], total[3], worst = 0;
        mq_pce_sobol(pce, 0, first, total);
        double mean_err = fabs(mq_pce_mean(pce, 0) - A / 2);
        double var_err = fabs(mq_pce_variance(pce, 0) - V);
        for (int k = 0; k < 3; k++)
            worst = fmax(worst, fmax(fabs(first[k] - want_first[k]),
                                     fabs(total[k] - want_total[k])));
        printf("ishigami: order %d (%d terms), %d random samples, cond %.3g: mean error %.2g, "
               "variance error %.2g, worst Sobol error %.2g, LOO %.2g\n",
               ORDER, mq_basis_size(b), SAMPLES, cond, mean_err, var_err, worst,
               mq_pce_loo(pce, 0));
        CHECK(mean_err < 1e-3, "mean %.10g, want 3.5", mq_pce_mean(pce, 0));
        CHECK(var_err < 1e-3, "variance %.10g, want %.10g", mq_pce_variance(pce, 0), V);
        for (int k = 0; k < 3; k++) {
            CHECK_NEAR(first[k], want_first[k], 1e-3);
            CHECK_NEAR(total[k], want_total[k], 1e-3);
        }
    }
    mq_pce_free(pce);
    free(xi);
    free(Y);
    mq_basis_free(b);
}

/* y = exp(sigma xi): the PCE mean tends to exp(sigma^2 / 2) as the order
 * grows. */
static void test_lognormal(void)
{
    enum { SAMPLES = 2000, TOP = 10 };
    const double sigma = 0.5, want = exp(sigma * sigma / 2);
    mq_germ germ = MQ_GERM_NORMAL;
    mq_error err;
    double *xi = random_points(&germ, 1, SAMPLES), *Y = malloc(sizeof(double) * SAMPLES);
    for (int i = 0; i < SAMPLES; i++)
        Y[i] = exp(sigma * xi[i]);
    double error[TOP + 1];
    printf("lognormal sigma %.2f, %d samples: mean error by order:", sigma, SAMPLES);
    for (int order = 1; order <= TOP; order++) {
        mq_basis *b = mq_basis_new(&germ, 1, order, 1, &err);
        mq_pce *pce = mq_pce_regression(b, SAMPLES, xi, 1, Y, NULL, &err);
        CHECK(pce != NULL, "%s", err.msg);
        error[order] = pce ? fabs(mq_pce_mean(pce, 0) - want) : INFINITY;
        printf(" %.1e", error[order]);
        mq_pce_free(pce);
        mq_basis_free(b);
    }
    printf("\n");
    for (int order = 2; order <= TOP; order++)
        CHECK(error[order] < error[order - 1], "order %d: error %g, order %d: %g", order,
              error[order], order - 1, error[order - 1]);
    CHECK(error[TOP] < 1e-6, "order %d: error %g", TOP, error[TOP]);
    free(xi);
    free(Y);
}

/* ---- leave-one-out ------------------------------------------------------- */

/* Population variance of n values. */
static double population_variance(int n, const double *y)
{
    double mean = 0, s = 0;
    for (int i = 0; i < n; i++)
        mean += y[i] / n;
    for (int i = 0; i < n; i++)
        s += (y[i] - mean) * (y[i] - mean);
    return s / n;
}

/* Noise of variance s^2 on a polynomial: LOO ~ s^2 / var(y). */
static void test_loo_noise(void)
{
    mq_germ germs[2] = { MQ_GERM_NORMAL, MQ_GERM_UNIFORM };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, 2, 3, 1, &err);
    int n = 800;
    const double noise = 0.3;
    double *xi = random_points(germs, 2, n), *Y = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) {
        double x1 = xi[2 * i], x2 = xi[2 * i + 1];
        Y[i] = 1 + x1 - 0.5 * x1 * x2 + x2 * x2 * x2 + noise * gauss();
    }
    mq_pce *pce = mq_pce_regression(b, n, xi, 1, Y, NULL, &err);
    CHECK(pce != NULL, "%s", err.msg);
    if (pce) {
        double want = noise * noise / population_variance(n, Y), got = mq_pce_loo(pce, 0);
        printf("noisy LOO: %.4g, noise variance / var(y) %.4g\n", got, want);
        CHECK(fabs(got - want) <= 0.2 * want, "LOO %g, want %g", got, want);
    }
    mq_pce_free(pce);
    free(xi);
    free(Y);
    mq_basis_free(b);
}

/* The closed form against leaving each sample out and refitting. */
static void test_loo_brute_force(void)
{
    enum { N = 30, NOUT = 2, D = 2 };
    mq_germ germs[D] = { MQ_GERM_UNIFORM, MQ_GERM_NORMAL };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, D, 3, 1, &err);
    double *xi = random_points(germs, D, N), Y[N * NOUT];
    for (int i = 0; i < N; i++) {
        double x1 = xi[D * i], x2 = xi[D * i + 1];
        Y[i] = sin(3 * x1) + x2 * x2;
        Y[N + i] = exp(x1 * x2) + 0.1 * gauss();
    }
    mq_pce *pce = mq_pce_regression(b, N, xi, NOUT, Y, NULL, &err);
    CHECK(pce != NULL, "%s", err.msg);
    double sq[NOUT] = { 0 }, xi_out[(N - 1) * D], Y_out[(N - 1) * NOUT];
    for (int left = 0; left < N; left++) {
        int m = 0;
        for (int i = 0; i < N; i++) {
            if (i == left)
                continue;
            for (int k = 0; k < D; k++)
                xi_out[m * D + k] = xi[i * D + k];
            for (int k = 0; k < NOUT; k++)
                Y_out[k * (N - 1) + m] = Y[k * N + i];
            m++;
        }
        mq_pce *part = mq_pce_regression(b, N - 1, xi_out, NOUT, Y_out, NULL, &err);
        CHECK(part != NULL, "%s", err.msg);
        for (int k = 0; part && k < NOUT; k++) {
            double e = Y[k * N + left] - mq_pce_eval(part, k, xi + left * D);
            sq[k] += e * e;
        }
        mq_pce_free(part);
    }
    for (int k = 0; pce && k < NOUT; k++) {
        double want = sq[k] / N / population_variance(N, Y + k * N);
        printf("LOO of output %d: closed form %.15g, refitting %d times %.15g\n", k,
               mq_pce_loo(pce, k), N, want);
        CHECK(fabs(mq_pce_loo(pce, k) - want) <= 1e-10 * fmax(1, want), "output %d: %.17g vs %.17g",
              k, mq_pce_loo(pce, k), want);
    }
    mq_pce_free(pce);
    free(xi);
    mq_basis_free(b);
}

/* ---- refusals ------------------------------------------------------------ */

static void test_refusals(void)
{
    mq_germ germs[6] = { 0 };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, 6, 3, 1, &err);
    int n = 100;
    double *xi = random_points(germs, 6, n), *Y = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++)
        Y[i] = xi[6 * i] * xi[6 * i + 1];

    CHECK(!mq_pce_regression(b, 50, xi, 1, Y, NULL, &err), "50 samples for 84 terms");
    CHECK(err.code == MQ_ERR_INVALID, "code %d", err.code);
    CHECK_CONTAINS(err.msg, "samples: expected at least P = 84 samples for 84 terms, got 50");

    /* 20 distinct points, each five times */
    double *repeated = malloc(sizeof(double) * (size_t)(6 * n));
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 6; k++)
            repeated[6 * i + k] = xi[6 * (i % 20) + k];
    double cond = -1;
    CHECK(!mq_pce_regression(b, n, repeated, 1, Y, &cond, &err), "a rank-deficient design");
    CHECK(err.code == MQ_ERR_INVALID, "code %d", err.code);
    CHECK_CONTAINS(err.msg, "samples: the design matrix is rank-deficient (");
    CHECK(cond == -1, "cond untouched on failure");

    Y[17] = NAN;
    CHECK(!mq_pce_regression(b, n, xi, 1, Y, NULL, &err), "a NaN output");
    CHECK_CONTAINS(err.msg, "output 1 at sample 18");
    Y[17] = 0;
    CHECK(!mq_pce_regression(b, n, xi, 0, Y, NULL, &err), "no outputs");
    CHECK_CONTAINS(err.msg, "outputs: expected at least 1, got 0");

    mq_design sampling = { n, 6, xi, NULL, NULL };
    CHECK(!mq_pce_projection(b, &sampling, 1, Y, &err), "projection without weights");
    CHECK_CONTAINS(err.msg, "without weights");
    mq_design q = tensor_grid(germs, 2, 3);
    CHECK(!mq_pce_projection(b, &q, 1, Y, &err), "a design of 2 dimensions for 6");
    CHECK_CONTAINS(err.msg, "design: expected 6 dimensions (the basis's), got 2");
    free_grid(&q);
    free(repeated);
    free(xi);
    free(Y);
    mq_basis_free(b);
}

int main(void)
{
    test_closed_forms();
    test_gauss_rules();
    test_orthonormality();
    test_basis_sizes();
    test_basis_order();
    test_basis_errors();
    test_regression_exact();
    test_regression_monomials();
    test_projection_exact();
    test_linear_gaussian();
    test_sobol_interactions();
    test_ishigami();
    test_lognormal();
    test_loo_noise();
    test_loo_brute_force();
    test_refusals();
    return check_report("test_pce");
}
