/*
 * uq.h - uncertainty quantification: distributions and their germs, designs
 * of experiments, orthonormal polynomial bases, polynomial chaos expansions
 * (regression and projection) and their moments and Sobol indices.
 *
 * Germs are the standard variables a distribution is written in: a standard
 * normal xi (Hermite polynomials) or a uniform xi on [-1, 1] (Legendre).
 * Designs and expansions live in germ space; a distribution maps a germ
 * value to the physical value.
 */
#ifndef MAVUQ_UQ_H
#define MAVUQ_UQ_H

#include <stdint.h>

#include "mavuq/mavuq.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- germs and distributions ------------------------------------------ */

/* mq_germ (standard normal or uniform germs, or a family of the host) is
 * in <mavuq/plugin.h>. */

typedef enum {
    MQ_DIST_NORMAL = 0,  /* p1 = mu, p2 = sigma > 0:  mu + sigma xi */
    MQ_DIST_UNIFORM,     /* p1 = a < p2 = b:          (a + b)/2 + (b - a)/2 xi */
    MQ_DIST_LOGNORMAL,   /* p1 = mu_log, p2 = sigma_log > 0:  exp(mu_log + sigma_log xi) */
    /* with their own polynomials (a germ family): xi = (x - mean) / std */
    MQ_DIST_BETA,        /* p1 = alpha > 0, p2 = beta > 0 on [p3 = a, p4 = b]: Jacobi */
    MQ_DIST_GAMMA,       /* p1 = shape k > 0, p2 = scale theta > 0: Laguerre */
    MQ_DIST_TRIANGULAR,  /* p1 = a <= p2 = mode c <= p3 = b, a < b */
    MQ_DIST_TRUNCNORMAL, /* p1 = mu, p2 = sigma > 0, on [p3 = lo, p4 = hi] */
    MQ_DIST_WEIBULL,     /* p1 = shape k > 0, p2 = scale lambda > 0 */
    MQ_DIST_LOGUNIFORM,  /* 0 < p1 = a < p2 = b: log x uniform */
    MQ_DIST_EMPIRICAL,   /* p1 = n values of mass 1/n, p2 = min, p3 = max */
    MQ_DIST_TABULATED    /* p1 = m quantiles at (i + 1/2)/m, linear between, p2 = min, p3 = max */
} mq_dist_kind;

typedef struct {
    mq_dist_kind kind;
    double p1, p2, p3, p4;
    mq_germ germ;  /* the family of a kind with its own polynomials (mq_dist_prepare) */
} mq_dist;

/* The mean and variance of d (in closed form, or of its table). */
MQ_API void mq_dist_moments(const mq_dist *d, double *mean, double *var);

/* MQ_OK when d's parameters are valid (finite, sigma > 0, a < b); otherwise
 * an error naming the parameter, what was expected and what was given. */
MQ_API mq_errcode mq_dist_check(const mq_dist *d, mq_error *err);
/* mq_dist_check, then d's germ family made or shared (a reference the
 * caller gives back with mq_dist_release) for the kinds with their own
 * polynomials. */
MQ_API mq_errcode mq_dist_prepare(mq_dist *d, mq_error *err);
/* The empirical distribution of n >= 2 finite values (not all equal), or
 * the tabulated one of a quantile function's values q at u_i = (i + 1/2)/m
 * (non-decreasing), into *d, the values copied; a reference, as from
 * mq_dist_prepare. */
MQ_API mq_errcode mq_dist_empirical(mq_dist *d, const double *x, int n, mq_error *err);
MQ_API mq_errcode mq_dist_tabulated(mq_dist *d, const double *q, int m, mq_error *err);
/* One more reference to d's family (a copy that outlives its source), and
 * one fewer (no-ops for the kinds without one). */
MQ_API void mq_dist_retain(const mq_dist *d);
MQ_API void mq_dist_release(const mq_dist *d);
/* The germ of d: normal for normal and lognormal, uniform for uniform, its
 * family for the others. */
MQ_API mq_germ mq_dist_germ(const mq_dist *d);
/* The physical value of d at germ value xi. */
MQ_API double mq_dist_value(const mq_dist *d, double xi);
/* The germ value *xi whose physical value is x (the inverse of
 * mq_dist_value), or an error when x lies outside d's support. */
MQ_API mq_errcode mq_dist_germ_of(const mq_dist *d, double x, double *xi, mq_error *err);
/* The name of a kind ("normal", "beta", ..., as uq.<name> makes it; NULL
 * for no kind), and the kind of a name (-1 for none). */
MQ_API const char *mq_dist_kind_name(mq_dist_kind kind);
MQ_API int mq_dist_kind_lookup(const char *name);
/* The values an empirical or tabulated distribution was made of (sorted;
 * mq_dist_empirical or mq_dist_tabulated of them makes d again): their
 * number, 0 for the other kinds. */
MQ_API int mq_dist_table(const mq_dist *d, const double **values);
/* The quantile of d at probability u in [0, 1], and its CDF at x. */
MQ_API double mq_dist_quantile(const mq_dist *d, double u);
MQ_API double mq_dist_cdf(const mq_dist *d, double x);

/* Whether g is a germ: normal, uniform, or a family while referenced. */
MQ_API int mq_germ_valid(mq_germ g);
/* How germ g's polynomials are found: "Hermite", "Legendre", "Jacobi",
 * "Laguerre" or "Stieltjes" (NULL for no germ); and the distribution of
 * a family (NULL for the normal and uniform germs). */
MQ_API const char *mq_germ_family(mq_germ g);
MQ_API const mq_dist *mq_germ_dist(mq_germ g);
/* The highest polynomial degree germ g has (a family of an empirical
 * distribution of n distinct values: n - 1, at most 40; normal and
 * uniform: no limit but the basis's). */
MQ_API int mq_germ_degree(mq_germ g);
/* The germ value whose CDF is u, for u in (0, 1): Phi^-1(u), 2u - 1, or a
 * family's standardized quantile; and the germ's CDF at xi. */
MQ_API double mq_germ_quantile(mq_germ g, double u);
MQ_API double mq_germ_cdf(mq_germ g, double xi);

/* A uniform number in (0, 1) that depends only on (seed, i, j): a
 * counter-based generator, so sample i of a design never depends on how
 * many samples were drawn before it or on which thread draws it. */
MQ_API double mq_random_unit(uint64_t seed, uint64_t i, uint64_t j);
/* Two independent uniform numbers in (0, 1), (k + 1/2) / 2^53, that depend
 * only on (seed, stream, key, index): what a model drawing its own noise
 * uses (the host services' random_units). */
MQ_API void mq_random_units(uint64_t seed, uint64_t stream, uint64_t key, uint64_t index,
                            double u[2]);
/* A 64-bit word that depends only on (seed, i), every bit mixed: the
 * random stream of run i of an ensemble seeded with seed. */
MQ_API uint64_t mq_random_word(uint64_t seed, uint64_t i);

/* ---- designs ------------------------------------------------------------ */

typedef enum {
    MQ_DESIGN_MC = 0,   /* independent draws */
    MQ_DESIGN_LHS,      /* Latin hypercube */
    MQ_DESIGN_HALTON,   /* scrambled Halton low-discrepancy sequence */
    MQ_DESIGN_TENSOR,   /* Gauss quadrature tensor grid */
    MQ_DESIGN_SMOLYAK,  /* Smolyak sparse grid of Gauss rules */
    MQ_DESIGN_SOBOL     /* Owen-scrambled Sobol' low-discrepancy sequence */
} mq_design_kind;

/* "mc", "lhs", "halton", "tensor", "smolyak", "sobol". */
MQ_API const char *mq_design_name(mq_design_kind kind);
/* The design kind named name, or an error listing the names with the
 * closest one as a suggestion. */
MQ_API mq_errcode mq_design_lookup(const char *name, mq_design_kind *kind, mq_error *err);
/* True for the quadrature designs (tensor, smolyak). */
MQ_API int mq_design_is_quadrature(mq_design_kind kind);

/* n points in d germ dimensions: xi row-major (n x d); w the quadrature
 * weights (summing to 1), NULL for sampling designs. */
typedef struct {
    int n, d;
    double *xi;
    double *w;
} mq_design;

/* A sampling design (mc, lhs, halton, sobol) of n points for the d >= 0
 * germs (with d = 0, n empty points: runs that differ only by their own
 * random streams). Point i depends only on (seed, i) (for lhs, also on n:
 * its strata). Halton takes at most 100 dimensions, sobol (the sequence of
 * mq_design_sobol, scrambled) at most 1111. */
MQ_API mq_errcode mq_design_sample(mq_design_kind kind, const mq_germ *germs, int d, int n,
                            uint64_t seed, mq_design *out, mq_error *err);
/* Points first..first + n - 1 (first >= 0) of the Sobol' sequence in the
 * d <= 1111 germs: the direction numbers of Joe and Kuo (2008,
 * new-joe-kuo-6.21201) in 32 bits, points in Gray-code order, coordinate
 * u = (X + 1/2) 2^-32 of the point's integer X (never 0 or 1: unscrambled
 * point 0 is 2^-33 in every coordinate) mapped by the germ's quantile. With
 * scramble non-zero, each coordinate is Owen-scrambled (nested uniform
 * scrambling) by seed, which keeps the net: the first 2^m points, and any
 * 2^m from a multiple of 2^m, put one point in each interval
 * [j 2^-m, (j + 1) 2^-m) of every coordinate. Point i depends only on
 * (seed, i). */
MQ_API mq_errcode mq_design_sobol(const mq_germ *germs, int d, int first, int n, uint64_t seed,
                                  int scramble, mq_design *out, mq_error *err);
/* Points first .. first + n - 1 of the sampling design kind (mc, halton,
 * sobol with scramble; not lhs, whose strata depend on the count): the
 * same points as the design of any larger count has there, since point i
 * depends only on (seed, i). */
MQ_API mq_errcode mq_design_range(mq_design_kind kind, const mq_germ *germs, int d, int first,
                                  int n, uint64_t seed, int scramble, mq_design *out,
                                  mq_error *err);
/* The n >= 1 new points (only them; old->n + n <= INT_MAX) that continue
 * old, a design made by mq_design_sample of the same kind, germs and seed
 * (old->d must be d):
 *   mc, halton, sobol: the points old->n .. old->n + n - 1 of the same
 *     sequence, so that old then out is, bit for bit, mq_design_sample of
 *     old->n + n points;
 *   lhs: an extension on the grid of N = old->n + n strata per dimension:
 *     the new points take, paired across dimensions at random and uniformly
 *     within them, n of the strata that hold no old point (drawn from seed
 *     and old->n, so successive enrichments differ). When the old points
 *     lie in distinct strata of that grid (always when old is a Latin
 *     hypercube and N a multiple of old->n, doubling say), old and out
 *     together are a Latin hypercube of N points; otherwise strata shared
 *     by old points stay shared and the new points fill distinct empty ones.
 * Quadrature designs are refused (give a higher level instead). */
MQ_API mq_errcode mq_design_enrich(mq_design_kind kind, const mq_germ *germs, int d,
                                   const mq_design *old, int n, uint64_t seed, mq_design *out,
                                   mq_error *err);
/* A quadrature design: tensor grid of `level` Gauss points per dimension, or
 * Smolyak sparse grid of level `level` (level 1: the single centre point)
 * built by the combination technique with merged duplicate points, exact
 * for total degree 2 level - 1; its weights sum to 1 but some are negative.
 * Levels up to 100, grids up to 10^7 points, points in lexicographic
 * order. */
MQ_API mq_errcode mq_design_quadrature(mq_design_kind kind, const mq_germ *germs, int d, int level,
                                mq_design *out, mq_error *err);
/* The design of a pick-freeze estimate of Sobol indices: two independent
 * n-point samples A and B (the first and last d dimensions of a 2d-germ
 * design of kind), then for each input i the hybrid AB_i, A with column i
 * of B: (d + 2) n points, A's first, B's, then AB_1 .. AB_d. */
MQ_API mq_errcode mq_design_pick_freeze(mq_design_kind kind, const mq_germ *germs, int d, int n,
                                        uint64_t seed, mq_design *out, mq_error *err);
/* Sobol indices from the model's values y at such a design (A's n, B's n,
 * then each AB_i's n): first order by Saltelli et al. (2010), total by
 * Jansen (1999), over the rows listed (n row numbers, repeats allowed, for
 * the bootstrap; NULL: every row once). Zeros for an output that does not
 * vary. */
MQ_API void mq_sobol_pick_freeze(const double *y, int n, int d, const int *rows, double *first,
                                 double *total);
/* Percentile bootstrap intervals at level (0.95, say) of those indices,
 * from `replicates` resamplings of the rows (seeded): d bounds each. */
MQ_API mq_errcode mq_sobol_pick_freeze_ci(const double *y, int n, int d, int replicates,
                                          double level, uint64_t seed, double *first_lo,
                                          double *first_hi, double *total_lo, double *total_hi,
                                          mq_error *err);
/* Free the arrays of a design (the struct itself is the caller's). */
MQ_API void mq_design_free(mq_design *design);
/* The n-point Gauss rule of germ g's measure: nodes x (ascending) and
 * weights w summing to 1; exact for polynomials of degree 2n - 1. */
MQ_API mq_errcode mq_gauss_rule(mq_germ g, int n, double *x, double *w, mq_error *err);

/* ---- orthonormal bases ---------------------------------------------------- */

/* mq_basis is declared in <mavuq/plugin.h>. */

/* The basis of products of orthonormal polynomials in the d germs whose
 * degree vectors alpha satisfy (sum_k alpha_k^q)^(1/q) <= order: q = 1 is
 * total degree ((order + d)! / (order! d!) terms), q in (0, 1) the
 * hyperbolic truncation. Term 0 is the constant; terms are ordered by total
 * degree, then lexicographically descending (terms 1..d are x_1..x_d).
 * NULL with err on bad arguments or a basis of more than 200000 terms. */
MQ_API mq_basis *mq_basis_new(const mq_germ *germs, int d, int order, double q, mq_error *err);
/* The same with at most `interaction` germs of nonzero degree in a term
 * (0: no limit): the interaction cap of sparse candidate bases. */
MQ_API mq_basis *mq_basis_new_limited(const mq_germ *germs, int d, int order, double q,
                                      int interaction, mq_error *err);
MQ_API void mq_basis_free(mq_basis *b);
MQ_API int mq_basis_size(const mq_basis *b);
MQ_API int mq_basis_dim(const mq_basis *b);
/* The d degrees of term j. */
MQ_API const int *mq_basis_term(const mq_basis *b, int j);
/* Every term at germ point xi (d values) into psi (mq_basis_size values). */
MQ_API void mq_basis_eval(const mq_basis *b, const double *xi, double *psi);
/* The orthonormal polynomial of degree n of germ g at x. */
MQ_API double mq_poly(mq_germ g, int n, double x);

/* ---- polynomial chaos expansions --------------------------------------- */

/* mq_pce is declared in <mavuq/plugin.h>. */

/* An expansion refers to its basis, which must outlive it.
 *
 * Fit nout outputs by least squares on n samples: xi is n x d (row-major),
 * Y is column-major n x nout (Y[k n + i] is output k at sample i). One QR
 * of the n x P design matrix serves every output. Refuses n < P, saying
 * the minimum. *cond (may be NULL) receives the 2-norm condition number
 * estimate of the design matrix; callers warn when it is large. */
MQ_API mq_pce *mq_pce_regression(const mq_basis *b, int n, const double *xi, int nout, const double *Y,
                          double *cond, mq_error *err);
/* Fit by projection on a quadrature design: c_j = sum_i w_i psi_j(xi_i) y_i. */
MQ_API mq_pce *mq_pce_projection(const mq_basis *b, const mq_design *q, int nout, const double *Y,
                          mq_error *err);
/* An expansion on b of nout outputs with the given coefficients (P per
 * output, output after output) and leave-one-out errors (nout, or NULL for
 * none: NAN): a saved expansion read back. */
MQ_API mq_pce *mq_pce_from_coefficients(const mq_basis *b, int nout, const double *coef,
                                        const double *loo, mq_error *err);
MQ_API void mq_pce_free(mq_pce *p);
MQ_API int mq_pce_outputs(const mq_pce *p);
MQ_API const mq_basis *mq_pce_basis(const mq_pce *p);
/* The P coefficients of output k. */
MQ_API const double *mq_pce_coefficients(const mq_pce *p, int k);
/* Mean c_0 and variance sum_{j>0} c_j^2 of output k. */
MQ_API double mq_pce_mean(const mq_pce *p, int k);
MQ_API double mq_pce_variance(const mq_pce *p, int k);
/* First-order and total Sobol indices of output k, d values each (zeros
 * when the variance is zero). */
MQ_API void mq_pce_sobol(const mq_pce *p, int k, double *first, double *total);
/* Leave-one-out error of output k relative to its sample variance,
 * mean_i ((y_i - yhat_i) / (1 - h_i))^2 / var(y), h_i the leverage of sample
 * i; 0 when the output does not vary over the samples (its expansion is then
 * exactly constant); NAN when a sample has leverage 1 (n = P: the fit
 * interpolates, and no sample can be left out) and for projection. */
MQ_API double mq_pce_loo(const mq_pce *p, int k);
/* Output k at germ point xi. */
MQ_API double mq_pce_eval(const mq_pce *p, int k, const double *xi);

/* ---- sparse regression: terms chosen from a candidate basis -------------- */

/* mq_selector (how terms are chosen) and mq_sparse (the design matrix of a
 * candidate basis at n samples, ready for many selections, one per output;
 * read-only once made, so selections may run on many threads at once) are
 * declared in <mavuq/plugin.h>. */

/* A selection: nterms terms (the constant, column 0, first, then the
 * others in the order they joined), their least-squares coefficients, the
 * corrected leave-one-out error relative to the variance of y (0 when y
 * does not vary), and the steps the path took. terms and coef are the
 * caller's, room for P each; residuals is NULL or room for n: the
 * leave-one-out residuals (y_i - yhat_i) / (1 - h_i) of the kept step,
 * times the square root of the correction, so that their mean square
 * relative to the variance is loo. */
typedef struct {
    int nterms;
    int *terms;
    double *coef;
    double *residuals;
    double loo;
    int steps;
} mq_selection;

/* The n x P design matrix A (column-major, column 0 the constant 1) of a
 * candidate basis at n >= 2 samples, copied; NULL with err. */
MQ_API mq_sparse *mq_sparse_new(int n, int P, const double *A, mq_error *err);
MQ_API void mq_sparse_free(mq_sparse *s);
/* Choose terms for y (n values) among the ncand candidate columns cand
 * (in [1, P); NULL: columns 1 .. ncand), the constant always in: along the path
 * of the selector, every step fitted by least squares on its terms, the
 * step of the smallest corrected leave-one-out error kept (for
 * MQ_SELECT_ALL the last, which needs n > ncand). The path stops after
 * max(10, limit / 10) steps without a smaller error, at an exact fit, or
 * at limit = min(ncand + 1, n - 1) terms. Columns that depend on the
 * model's are passed over. A step costs O(n c) for c the largest candidate
 * column: order the columns so that candidate sets are prefixes. */
MQ_API mq_errcode mq_sparse_select(const mq_sparse *s, mq_selector how, int ncand,
                                   const int *cand, const double *y, mq_selection *out,
                                   mq_error *err);

/* ---- sample statistics (Monte Carlo) ----------------------------------- */

/* Moments of n samples with their standard errors: the unbiased
 * variance, SE(mean) = std / sqrt(n), SE(var) from the fourth central
 * moment, SE(std) = SE(var) / (2 std) (0 when every sample is the same).
 * What n does not define is NAN, never 0: with no sample everything, with
 * one sample all but the mean. The moments are mq_moments_sample's. */
typedef struct {
    double mean, var, std;
    double se_mean, se_var, se_std;
} mq_sample_stats;

MQ_API void mq_sample_stats_compute(const double *y, int n, mq_sample_stats *out);

/* Running moments of a sample: its count, mean, the sums of the second,
 * third and fourth powers of the deviations from the mean, and its least
 * and greatest values (an empty sample: n 0, min +inf, max -inf). */
typedef struct {
    double n, mean, m2, m3, m4, min, max;
} mq_moments;

/* The block of a sample's moments: values 0..255, 256..511, ... of the
 * sample (by index) are each reduced alone, then merged in index order. */
#define MQ_MOMENTS_BLOCK 256

/* The moments of n values (one block, n <= MQ_MOMENTS_BLOCK), by two
 * passes. */
MQ_API void mq_moments_block(const double *y, int n, mq_moments *out);
/* Merge b into a: the moments of a's sample followed by b's (Chan et al.
 * 1979, Pebay 2008); an empty side leaves the other as it is, bit for bit. */
MQ_API void mq_moments_merge(mq_moments *a, const mq_moments *b);
/* The moments of n values, block by block in index order. */
MQ_API void mq_moments_sample(const double *y, int n, mq_moments *out);
/* The statistics of mq_sample_stats_compute from moments. */
MQ_API void mq_moments_stats(const mq_moments *m, mq_sample_stats *out);
/* The q-quantile (q in [0, 1]) of n samples, linear between order
 * statistics (Hyndman-Fan type 7); work holds n doubles. */
MQ_API double mq_sample_quantile(const double *y, int n, double q, double *work);
/* The nq quantiles q (each in [0, 1]) of the n samples y (n >= 1), which
 * it reorders, into out: type 7 by selection, O(n) each. */
MQ_API void mq_sample_quantiles(double *y, int n, int nq, const double *q, double *out);
/* A distribution-free interval [*lo, *hi] holding the q-quantile with
 * probability `level` (0.95, say): order statistics of y (reordered) whose
 * ranks bound the binomial count of samples below it, by its normal
 * approximation; NAN for a bound beyond the samples (too few of them). */
MQ_API void mq_sample_quantile_interval(double *y, int n, double q, double level, double *lo,
                                        double *hi);

/* Silverman's rule of thumb for the bandwidth of a Gaussian kernel density
 * estimate of n samples: 0.9 min(s, IQR / 1.34) n^(-1/5) (the std when the
 * quartiles coincide); NAN below 2 samples. work holds n doubles. */
MQ_API double mq_kde_bandwidth(const double *y, int n, double *work);
/* The Gaussian kernel density estimate of the n samples y with bandwidth h
 * at the m points at, into out. */
MQ_API void mq_kde(const double *y, int n, double h, const double *at, int m, double *out);

/* ---- dependent inputs: a Gaussian copula (Nataf) ------------------------ */

/* Inputs in a Gaussian copula: their normal scores z_k = Phi^-1(F_k(x_k))
 * have the correlation matrix R = L L' (L lower triangular, by Cholesky).
 * Their germs are independent standard normals xi with z = L xi, so x_k =
 * F_k^-1(Phi(z_k)); a normal or lognormal input is its distribution's value
 * at z_k itself. An input correlated with no other keeps its own germ. L
 * (d x d, row-major) of NULL stands for independent inputs. */

/* Check that R (d x d, row-major) is a correlation matrix: finite,
 * symmetric and with ones on the diagonal (both to 1e-12), its other
 * entries strictly inside (-1, 1), positive definite. Its Cholesky factor
 * (read from R's lower triangle) into L (may be NULL). The error names the
 * entry R[i][j] (from 1), or gives the smallest eigenvalue. */
MQ_API mq_errcode mq_correlation_factor(const double *R, int d, double *L, mq_error *err);
/* Whether input k is correlated with another under the factor L. */
MQ_API int mq_inputs_coupled(const double *L, int d, int k);
/* The germ of input k of the d inputs dists under L: normal when coupled,
 * its distribution's own otherwise. */
MQ_API mq_germ mq_inputs_germ(const mq_dist *dists, const double *L, int d, int k);
/* The value of dist whose normal score is z: F^-1(Phi(z)). */
MQ_API double mq_input_at_score(const mq_dist *dist, double z);
/* The physical values x of the d inputs at germ point xi. */
MQ_API void mq_inputs_values(const mq_dist *dists, const double *L, int d, const double *xi,
                             double *x);
/* The germ point xi of the physical values x (the inverse of
 * mq_inputs_values), or an error for a value outside its distribution's
 * support, with *bad the input's index (-1 on success). */
MQ_API mq_errcode mq_inputs_germs_of(const mq_dist *dists, const double *L, int d,
                                     const double *x, double *xi, int *bad, mq_error *err);

/* ---- stochastic spaces ---------------------------------------------------- */

/* The random inputs of a study (mq_space, declared in <mavuq/plugin.h>):
 * their number, and input k's distribution, germ, name, and physical value
 * at germ value xi (for an input in a copula, at normal score xi). */
MQ_API int mq_space_dim(const mq_space *s);
MQ_API const mq_dist *mq_space_dist(const mq_space *s, int k);
MQ_API mq_germ mq_space_germ(const mq_space *s, int k);
MQ_API const char *mq_space_name(const mq_space *s, int k);
MQ_API double mq_space_value(const mq_space *s, int k, double xi);
/* Every input's physical value at germ point xi (d values) into x. */
MQ_API void mq_space_values(const mq_space *s, const double *xi, double *x);
/* The germ point xi of the physical values x, or an error naming the
 * input whose value lies outside its support. */
MQ_API mq_errcode mq_space_germs_of(const mq_space *s, const double *x, double *xi,
                                    mq_error *err);
/* The correlation R of the inputs' normal scores (d x d, row-major) and
 * its Cholesky factor; NULL for independent inputs. */
MQ_API const double *mq_space_correlation(const mq_space *s);
MQ_API const double *mq_space_factor(const mq_space *s);
/* The germs of s taken `copies` times side by side (copies d of them, at
 * least one element) in a new array for free(); NULL when out of memory. */
MQ_API mq_germ *mq_space_germs(const mq_space *s, int copies);

/* ---- studies: outputs at every point of a design ----------------------- */

/* The outputs of n samples in d germ dimensions: nseries series of ntimes
 * values (channels over time) and nscalars scalars (metrics); output index
 * s ntimes + k for series s at time k, nseries ntimes + m for scalar m. A
 * sample is pending, done, or failed with a reason. A study knows its
 * stochastic space, and is shared by the results made from it: it is
 * freed with its last reference. */
typedef struct mq_study mq_study;

/* The shape of a study: its outputs, their units (NULL for none) and its
 * inputs (d distributions and names, NULL names: x1, x2, ...; the
 * correlation of their Gaussian copula, NULL for independent inputs). */
typedef struct {
    int ntimes;
    const double *times;
    int nseries;
    const char *const *series_names;
    const char *const *series_units;
    int nscalars;
    const char *const *scalar_names;
    const char *const *scalar_units;
    const mq_dist *inputs;
    const char *const *input_names;
    const double *correlation;
} mq_study_shape;

/* The most bytes of outputs a study may hold (8 GiB): the limit every
 * ensemble, merge, join and load of libmavuq applies. */
#define MQ_STUDY_MAX_BYTES (8.0 * (1 << 30))

/* A study of the design's points with every sample pending; what shape
 * points to is copied. NULL with err when two inputs have the same name
 * (naming both), when out of memory, or when the outputs would take more
 * than max_bytes (the error gives the estimate). */
MQ_API mq_study *mq_study_new(const mq_design *design, const mq_study_shape *shape,
                              double max_bytes, mq_error *err);
/* A new study of a's samples followed by b's (done, failed or pending as
 * they are), of the same shape, inputs and sampling design kind: an
 * enriched design. NULL with err naming what differs, or when the outputs
 * would take more than max_bytes. */
MQ_API mq_study *mq_study_join(const mq_study *a, const mq_study *b, double max_bytes,
                               mq_error *err);
/* Copy the n samples of part (done or failed; pending ones stay as they
 * are) into samples lo .. lo + n - 1 of to, a study of the same outputs
 * and inputs whose points there are part's; err names what differs. */
MQ_API mq_errcode mq_study_copy_samples(mq_study *to, int lo, const mq_study *part,
                                        mq_error *err);
/* A study of design whose samples lo .. lo + n - 1 are those of part (a
 * study of those n points of it: a shard), the others pending. NULL with
 * err when part's points are not the design's there. */
MQ_API mq_study *mq_study_place(const mq_study *part, const mq_design *design, int lo,
                                double max_bytes, mq_error *err);
/* A study of the design of a and b (the same points, outputs and inputs)
 * holding each sample either has, done or failed: shards made whole. NULL
 * with err naming what differs, or a sample done in both with other
 * outputs. */
MQ_API mq_study *mq_study_merge(const mq_study *a, const mq_study *b, double max_bytes,
                                mq_error *err);
/* Another reference to s (returned). References are taken and dropped by
 * one thread at a time. */
MQ_API mq_study *mq_study_retain(mq_study *s);
/* Drop a reference; the last frees the study. NULL is allowed. */
MQ_API void mq_study_free(mq_study *s);
/* Store sample i's nout outputs (thread-safe for distinct i). */
MQ_API void mq_study_set(mq_study *s, int i, const double *outputs);
/* Mark sample i failed with a reason (copied; thread-safe for distinct i). */
MQ_API void mq_study_fail(mq_study *s, int i, const char *reason);
MQ_API int mq_study_samples(const mq_study *s);
MQ_API int mq_study_dim(const mq_study *s);
MQ_API const mq_space *mq_study_space(const mq_study *s);
/* The germ point of sample i (NULL for a study of moments that keeps no
 * points). */
MQ_API const double *mq_study_point(const mq_study *s, int i);
MQ_API int mq_study_times(const mq_study *s);
MQ_API double mq_study_time(const mq_study *s, int k);
MQ_API int mq_study_series(const mq_study *s);
MQ_API const char *mq_study_series_name(const mq_study *s, int j);
MQ_API int mq_study_scalars(const mq_study *s);
MQ_API const char *mq_study_scalar_name(const mq_study *s, int j);
/* The unit of series or scalar output name ("" when it has none). */
MQ_API const char *mq_study_unit(const mq_study *s, const char *name);
MQ_API int mq_study_outputs(const mq_study *s);
/* Find the series or scalar named name: *series is 1 for a series, 0 for a
 * scalar, *index its number. MQ_ERR_NOTFOUND with a suggestion otherwise. */
MQ_API mq_errcode mq_study_find(const mq_study *s, const char *name, int *series, int *index,
                                mq_error *err);
/* The output time nearest t (index), or an error naming t when t lies
 * outside the recorded times by more than one output period. */
MQ_API mq_errcode mq_study_time_index(const mq_study *s, double t, int *k, mq_error *err);
/* The design's name ("lhs", ...) as given to mq_study_set_design_name
 * ("" before: mq_result_save then calls the points "data", the caller's;
 * a weighted design must be named), and its weights (NULL for sampling
 * designs). */
MQ_API void mq_study_set_design_name(mq_study *s, const char *name);
MQ_API const char *mq_study_design_name(const mq_study *s);
MQ_API const double *mq_study_weights(const mq_study *s);
/* 0 pending, 1 done, -1 failed; the reason of a failed sample. */
MQ_API int mq_study_state(const mq_study *s, int i);
MQ_API const char *mq_study_reason(const mq_study *s, int i);
/* How many samples are done, and how many are pending (not run: an
 * interrupted ensemble). */
MQ_API int mq_study_done(const mq_study *s);
MQ_API int mq_study_pending(const mq_study *s);
/* Output o of the done samples, in sample order, into y (room for n);
 * returns how many. */
MQ_API int mq_study_column(const mq_study *s, int o, double *y);
/* Output o of sample i (meaningful when the sample is done). */
MQ_API double mq_study_value(const mq_study *s, int i, int o);

/* A study that keeps, instead of each sample's outputs, their moments
 * (mq_moments, one per output): its samples are run in pieces of whole
 * blocks of MQ_MOMENTS_BLOCK, and each piece, a study of those points,
 * folded into it in sample order. Its memory for outputs does not grow
 * with the samples; a state byte per sample is kept, the design's points
 * too unless design->xi is NULL (then mq_study_point gives NULL, and a
 * piece's points are taken as they come), and failures' reasons. mq_study_column gives no value
 * of it, and mq_study_value NAN. */
MQ_API mq_study *mq_study_new_moments(const mq_design *design, const mq_study_shape *shape,
                                      mq_error *err);
/* A study of design (pending) with the outputs, inputs and design name of
 * s, keeping its samples (samples non-zero) or their moments. NULL with
 * err when the points have another dimension, or out of memory. */
MQ_API mq_study *mq_study_like(const mq_study *s, const mq_design *design, int samples,
                               mq_error *err);
/* Whether s keeps its samples' outputs (not moments only). */
MQ_API int mq_study_keeps_samples(const mq_study *s);
/* MQ_OK when s keeps its samples; otherwise an error saying that `what`
 * (a query) needs them. */
MQ_API mq_errcode mq_study_need_samples(const mq_study *s, const char *what, mq_error *err);
/* Fold piece, a study that keeps its samples, of the points lo .. lo + n -
 * 1 of the moments study s, into s: its done samples' moments, block by
 * block, and every sample's state. lo must be where the last fold ended (0
 * first), and n a multiple of MQ_MOMENTS_BLOCK unless the piece ends the
 * design; err names what differs. */
MQ_API mq_errcode mq_study_fold(mq_study *s, int lo, const mq_study *piece, mq_error *err);
/* The samples folded into s so far (all of them for a study that keeps
 * its samples). */
MQ_API int mq_study_folded(const mq_study *s);
/* The moments of output o over the done samples: for a study that keeps
 * its samples, their blocks of sample indices 0 .. MQ_MOMENTS_BLOCK - 1,
 * ... merged in order, each over its done samples; for a moments study,
 * those folded. Both give the same bits for the same done samples. */
MQ_API void mq_study_moments(const mq_study *s, int o, mq_moments *out);
/* Give the moments study s the moments m (its nout outputs') of its
 * first `folded` samples: a study read back from a file. */
MQ_API void mq_study_set_moments(mq_study *s, int folded, const mq_moments *m);

/* ---- surrogates: methods fitted to a study ---------------------------------- */

/* A surrogate fitted by a component of kind MQ_KIND_SURROGATE (its ops in
 * <mavuq/plugin.h>). The wrappers below give the defaults of the ops a
 * method leaves out: moments and Sobol indices from the coefficients of
 * its expansion when it gives one; else moments from MQ_SURROGATE_DRAWS
 * quasi-random draws of the surrogate (a scrambled Halton sequence in the
 * germs; random draws beyond 100 dimensions), Sobol indices by
 * pick-freeze estimates (Saltelli 2010, centred, for the first order,
 * Jansen 1999 for the total) from MQ_SURROGATE_DRAWS / 2 quasi-random
 * pairs of points; and a validation
 * error by 10-fold cross-validation (refits on nine tenths of the samples,
 * in sample order i mod 10, predicting the tenth; NAN on a quadrature
 * design or below 10 samples). */
typedef struct mq_surrogate mq_surrogate;

/* Draws of a surrogate for its default moments and Sobol indices and for a
 * result's quantiles, at a fixed seed. */
#define MQ_SURROGATE_DRAWS 20000
#define MQ_SURROGATE_SEED 0x5eed5eedu

/* What method needs for options in the space of d germs (see
 * mq_fit_plan); a method without a plan needs nothing the host can plan
 * (all zero). space may be NULL when the plan is asked before a study
 * exists. MQ_ERR_MODEL when the method plans more than 10^8 samples or a
 * level above 30 (or below 0); its text is cut at its buffer. */
MQ_API mq_errcode mq_surrogate_plan(const mq_component *method, const mq_params *options,
                                    const mq_space *space, int d, const mq_germ *germs,
                                    mq_fit_plan *out, mq_error *err);
/* Fit method with options (a complete parameter set of its schema) to the
 * done samples of study (kept referenced). Refuses a study without a done
 * sample, a quadrature method on a sampling design or with a sample
 * missing, whatever the method refuses (its message), and a fit whose
 * answers are refused (its values at the germs' origin, its own moments
 * and validation errors, its expansions; see below), naming the method
 * and what it gave. */
MQ_API mq_surrogate *mq_surrogate_fit(const mq_component *method, const mq_params *options,
                                      mq_study *study, mq_error *err);
MQ_API void mq_surrogate_free(mq_surrogate *s);
MQ_API const mq_component *mq_surrogate_method(const mq_surrogate *s);
MQ_API const mq_params *mq_surrogate_options(const mq_surrogate *s);
MQ_API mq_study *mq_surrogate_study(const mq_surrogate *s);
MQ_API const mq_fit_report *mq_surrogate_report(const mq_surrogate *s);
/* Outputs k0 .. k0 + nk - 1 at n germ points xi (n x d, row-major) into
 * out, column-major n x nk. MQ_ERR_MODEL when the method gives a value
 * that is not finite (err names the method, the output and the point). */
MQ_API mq_errcode mq_surrogate_eval(const mq_surrogate *s, int n, const double *xi, int k0,
                                    int nk, double *out, mq_error *err);
/* Mean and variance of output k (*var clipped to 0 from within rounding:
 * -1e-12 (1 + mean^2)); first and total Sobol indices (d each; a method's
 * own clipped into [0, 1] and first <= total from within 1e-12).
 * MQ_ERR_MODEL when the method answers beyond those (a NaN, a negative
 * variance, an index of 5), or a value of the draws of a default is not
 * finite; err names the method, the output and what it gave. */
MQ_API mq_errcode mq_surrogate_moments(mq_surrogate *s, int k, double *mean, double *var,
                                       mq_error *err);
MQ_API mq_errcode mq_surrogate_sobol(mq_surrogate *s, int k, double *first, double *total,
                                     mq_error *err);
/* The validation error of output k: the method's own, asked once after
 * the fit or the load and checked then (at least 0, or NaN for none), or
 * the default cross-validation's. */
MQ_API double mq_surrogate_validation(mq_surrogate *s, int k);
/* True when the validation error is the method's own (leave-one-out for
 * the PCE regression), false when it is the default cross-validation. */
MQ_API int mq_surrogate_validation_is_own(const mq_surrogate *s);
/* The expansion of output k: its number of terms, their degrees (d per
 * term) and coefficients, or -1 when the method has none. Asked of the
 * method once, after the fit or the load, and checked then (at most
 * 200000 terms and 10^8 degrees, both arrays given, degrees 0 to 1000,
 * finite coefficients, an expansion of every output or of none): a fit or
 * load that gives another is refused. */
MQ_API int mq_surrogate_expansion(const mq_surrogate *s, int k, const int **degrees,
                                  const double **coefficients);
/* The second-order (pairwise) Sobol indices of output k into second (d x
 * d, symmetric, the diagonal 0): the share of the variance of the terms of
 * the expansion in exactly those two germs; 0, or -1 when the method
 * gives no expansion (second untouched). */
MQ_API int mq_surrogate_sobol2(const mq_surrogate *s, int k, double *second);
/* The closed and total Sobol indices of output k for the group of germs
 * with member[i] set: the share of the variance of the expansion's terms
 * in those germs alone, and in any of them; 0, or -1 when the method gives
 * no expansion. The germs of a copula's inputs as a group give indices of
 * those inputs that do not depend on the Cholesky order. */
MQ_API int mq_surrogate_sobol_group(const mq_surrogate *s, int k, const unsigned char *member,
                                    double *closed, double *total);
/* Bootstrap intervals at level (0.95, say) of output k's mean, variance,
 * first and total Sobol indices (lo and hi: 2 + 2d values in that order):
 * the method refitted to `replicates` resamplings of the done samples
 * (seeded), with its options, on that output alone; the basic bootstrap
 * (2 theta minus the replicates' quantiles), which takes out the upward
 * bias of squared coefficients, clipped to [0, 1] for an index. The
 * replicates are refitted on the host's threads, each from its own
 * resampling: the same intervals on any number of them. Refused for a
 * quadrature (its nodes are not a sample) and for a method that gives
 * neither moments and Sobol ops of its own nor an expansion. */
MQ_API mq_errcode mq_surrogate_bootstrap(mq_surrogate *s, int k, int replicates, double level,
                                         uint64_t seed, double *lo, double *hi, mq_error *err);
/* How many compressed modes output k was recombined from (0: fitted by
 * itself). */
MQ_API int mq_surrogate_modes(const mq_surrogate *s, int k);
/* The bytes of s into buf (cap bytes; buf may be NULL to ask); *len how
 * many it takes. MQ_ERR_INVALID when the method cannot save; MQ_ERR_MODEL
 * (*len 0) when, given buf, it says it wrote more than cap bytes, or none
 * (a surrogate is saved in at least one byte). */
MQ_API mq_errcode mq_surrogate_save(const mq_surrogate *s, void *buf, size_t cap, size_t *len,
                                    mq_error *err);
/* The surrogate saved in buf (len bytes) by method with options, for the
 * space and outputs of study (kept referenced), with the report of its fit
 * (NULL: none); NULL with err, also when its answers are refused as a
 * fit's are. */
MQ_API mq_surrogate *mq_surrogate_load(const mq_component *method, const mq_params *options,
                                       mq_study *study, const void *buf, size_t len,
                                       const mq_fit_report *report, mq_error *err);

/* ---- results: the statistics of a study ------------------------------------ */

/* A study read as Monte Carlo samples, or through a surrogate fitted to
 * it: the estimators users ask for. */
typedef struct mq_result mq_result;

/* A result of study (kept referenced) and surrogate (owned; NULL for Monte
 * Carlo); NULL when out of memory. */
MQ_API mq_result *mq_result_new(mq_study *study, mq_surrogate *surrogate, mq_error *err);
MQ_API void mq_result_free(mq_result *r);
MQ_API mq_study *mq_result_study(const mq_result *r);
MQ_API mq_surrogate *mq_result_surrogate(const mq_result *r);
/* The moments of output o: the surrogate's (standard errors NAN), or those
 * of the done samples with their standard errors. An error when the
 * surrogate's moments are refused (see mq_surrogate_moments). */
MQ_API mq_errcode mq_result_stats(mq_result *r, int o, mq_sample_stats *out, mq_error *err);
/* One of them: the mean, variance or standard deviation of output o into
 * *value, its standard error into *se (may be NULL); errors as above. */
MQ_API mq_errcode mq_result_mean(mq_result *r, int o, double *value, double *se, mq_error *err);
MQ_API mq_errcode mq_result_var(mq_result *r, int o, double *value, double *se, mq_error *err);
MQ_API mq_errcode mq_result_std(mq_result *r, int o, double *value, double *se, mq_error *err);
/* What the fits of outputs first .. first + count - 1 are: the fewest and
 * most terms of their expansions and the highest total degree among the
 * terms (-1 when the method gives no expansion), the most compressed modes
 * they come from, and the largest of the method's own validation errors
 * with its output (the first, and NAN, when it has none: the default
 * cross-validation is not run for a summary). Zeros for Monte Carlo. */
typedef struct {
    int terms_min, terms_max, degree, modes;
    double validation;
    int worst;
} mq_fit_summary;
MQ_API void mq_result_summary(mq_result *r, int first, int count, mq_fit_summary *out);
/* How many values mq_result_sample gives: MQ_SURROGATE_DRAWS for a
 * surrogate, the number of samples for Monte Carlo. */
MQ_API int mq_result_sample_room(const mq_result *r);
/* The values of output o: the surrogate at MQ_SURROGATE_DRAWS points
 * drawn from the germs (MQ_SURROGATE_SEED), or the done samples, into y
 * (room for mq_result_sample_room); returns how many, or -1 with err
 * (out of memory, or a value of the surrogate refused: not finite). */
MQ_API int mq_result_sample(mq_result *r, int o, double *y, mq_error *err);
/* The q-quantile (q in [0, 1]) of those values (type 7); an error without
 * a done sample. */
MQ_API mq_errcode mq_result_quantile(mq_result *r, int o, double q, double *out, mq_error *err);
/* The most draws of a surrogate for its quantiles and probabilities. */
#define MQ_MAX_DRAWS 10000000
/* The draws a surrogate's quantiles q (nq of them) default to: 100 beyond
 * the most extreme, at least MQ_SURROGATE_DRAWS, at most MQ_MAX_DRAWS. */
MQ_API int mq_result_default_draws(int nq, const double *q);
/* The nq quantiles q of outputs first .. first + count - 1 into out
 * (count x nq, output after output): of the done samples, or of the
 * surrogate at `draws` random draws of the germs (MQ_SURROGATE_SEED; 0:
 * mq_result_default_draws), evaluated a block of outputs at a time; an
 * error when a value of the surrogate is refused (not finite). */
MQ_API mq_errcode mq_result_quantiles(mq_result *r, int first, int count, int nq, const double *q,
                                      int draws, double *out, mq_error *err);
/* How a probability was estimated. */
typedef enum {
    MQ_PROBABILITY_SAMPLES = 0,  /* the done samples (Monte Carlo): Wilson's interval */
    MQ_PROBABILITY_DRAWS,        /* draws of the surrogate: Wilson's interval of the draws */
    MQ_PROBABILITY_IMPORTANCE    /* importance sampling of the surrogate around its design
                                    point: the normal interval of the weighted mean */
} mq_probability_method;

/* The germ values of a design point kept in an mq_probability. */
#define MQ_MAX_DESIGN_POINT 64

/* A probability, its interval at the level asked (which covers the
 * sampling error only: a surrogate's own error is its validation error,
 * given beside), how it was found and from how many evaluations. */
typedef struct {
    double p, lo, hi;
    mq_probability_method method;
    long draws;
    double beta;        /* the design point's distance from the origin in standard normal
                           space (importance sampling), else NAN */
    double validation;  /* the surrogate's validation error of the output, NAN for MC */
    double design_point[MQ_MAX_DESIGN_POINT]; /* its germ values (importance sampling) */
} mq_probability;

/* The probability that output o lies above (above = 1) or below the
 * threshold, with its interval at level (0.95, say): the share of the done
 * samples (Monte Carlo), or of `draws` draws of the surrogate (0: 10^5);
 * when fewer than 100 of those fail, by importance sampling with as many
 * draws around the design point, found on the surrogate in standard
 * normal space (a germ is its quantile at Phi(u) of a normal u: 2 Phi(u) - 1 for a uniform one).
 * An error when a value of the surrogate, at a draw or on the way to the
 * design point, is refused (not finite). */
MQ_API mq_errcode mq_result_probability(mq_result *r, int o, int above, double threshold,
                                        double level, long draws, mq_probability *out,
                                        mq_error *err);
/* Write the moments of the series listed (n indices; NULL for all) over
 * time as CSV: t, <name>_mean, <name>_std, then <name>_loo (a surrogate's
 * own validation error) or <name>_cv (the default cross-validation), or
 * <name>_mean_se, <name>_std_se (Monte Carlo). flags: MQ_CSV_UNITS. */
MQ_API mq_errcode mq_result_write_moments(mq_result *r, const char *path, const int *series,
                                          int n, unsigned flags, mq_error *err);
/* Write every sample as CSV: its number, state, germ values, physical
 * input values, metrics, then every series value as <name>@<t>. */
MQ_API mq_errcode mq_result_write_samples(const mq_result *r, const char *path, mq_error *err);

/* ---- the processes of an MPI job ----------------------------------------- */

/* Every rank of a job started by mpirun runs the same script: each runs its
 * share of every ensemble's samples, and gathering gives every rank the
 * whole study. Without MPI (MAVUQ_MPI off), or without mpirun, a process is
 * rank 0 of 1. */

/* Start MPI (threads funneled: only the caller calls it), and finish it. */
MQ_API void mq_cluster_start(int *argc, char ***argv);
MQ_API void mq_cluster_stop(void);
/* This process's rank, and the job's number of processes. */
MQ_API int mq_cluster_rank(void);
MQ_API int mq_cluster_size(void);
/* Stop every process of the job with status (after an error on one). */
MQ_API void mq_cluster_abort(int status);
/* The samples lo .. hi - 1 of n that rank runs of size: floor(n rank /
 * size) to floor(n (rank + 1) / size), the same split as shards. */
MQ_API void mq_cluster_range(int n, int rank, int size, int *lo, int *hi);
/* Make s whole on every rank, each holding the samples of its range (a
 * collective call: every rank calls it, in the same order). */
MQ_API mq_errcode mq_cluster_gather(mq_study *s, mq_error *err);
/* Whether flag is set on any rank (collective). */
MQ_API int mq_cluster_any(int flag);

/* ---- calibration: model parameters fitted to observations ------------- */

typedef enum { MQ_CALIBRATE_LM = 0, MQ_CALIBRATE_NELDER_MEAD } mq_calibrate_method;

/* How a calibration runs: its method (Levenberg-Marquardt on finite
 * differences, or Nelder-Mead where the residuals are not smooth), the
 * most residual evaluations (0: 100 (d + 1); one Jacobian of d more at the
 * end, for the covariance), and the relative tolerance on the cost and
 * the step (1e-10). mq_calibrate_defaults fills in those defaults. */
typedef struct {
    mq_calibrate_method method;
    int max_evaluations;
    double tolerance;
} mq_calibrate_settings;

MQ_API void mq_calibrate_defaults(mq_calibrate_settings *s);

/* How a calibration ended: at a minimum (to the tolerance, or where no
 * step lowers the cost), out of evaluations, or stopped by its callback. */
typedef enum {
    MQ_CALIBRATE_CONVERGED = 0, MQ_CALIBRATE_MAX_EVALUATIONS, MQ_CALIBRATE_INTERRUPTED
} mq_calibrate_status;

/* The m residuals at each of n points x (n x d, row-major) into r (n x m):
 * 0; 1 when interrupted (the fit so far is kept); -1 with err, which stops
 * the calibration with that error. A batch is independent points: a
 * Jacobian's d, run at once (an ensemble, in parallel). */
typedef int (*mq_residual_fn)(void *ctx, int n, const double *x, double *r, mq_error *err);

/* A fit: its d parameters, the m residuals there and cost = |r|^2 / 2, the
 * parameters' covariance s^2 (J'J)^-1 (d x d; s^2 = 2 cost / (m - d), the
 * residuals' variance; NAN when m <= d or J'J is singular), the
 * evaluations of residuals made, the iterations and the status. */
typedef struct {
    double *x, *r, *cov;
    double cost;
    int evaluations, iterations;
    mq_calibrate_status status;
} mq_calibration;

/* Minimise |f(x)|^2 / 2 over lo <= x <= hi (d parameters, finite bounds)
 * from x0, by set's method: a Levenberg-Marquardt step clamped into the
 * box, a forward-difference Jacobian stepping inward at a bound; or
 * Nelder-Mead with its vertices clamped. Into out (mq_calibration_free
 * gives it back); an error for bad arguments or from f. */
MQ_API mq_errcode mq_calibrate(int d, int m, const double *lo, const double *hi,
                               const double *x0, mq_residual_fn f, void *ctx,
                               const mq_calibrate_settings *set, mq_calibration *out,
                               mq_error *err);
MQ_API void mq_calibration_free(mq_calibration *c);

/* ---- study files: results saved in HDF5 -------------------------------- */

/* The newest layout version of the study files this build writes (1: a
 * study of samples; 2: one of moments only, /outputs/moments in place of
 * /outputs/values); it reads versions 1 to this one. */
#define MQ_STUDY_FORMAT 2

/* What a study file says besides its result: what made the samples
 * (description), and for a shard of an ensemble, which one it is (shard
 * of shards, from 1; shards 0 for a whole ensemble) and the fit to make
 * once the shards are merged (fit NULL: none, Monte Carlo); for a
 * checkpoint, the text of the models and settings its samples ran with
 * (fingerprint, NULL: none), which a resumed ensemble must match. */
typedef struct {
    const char *description;
    const mq_component *fit;
    const mq_params *fit_options;
    int shard, shards;
    const char *fingerprint;
} mq_study_info;

/* Save r in the HDF5 file at path, whole or not at all (written beside it,
 * then renamed over it): its design, inputs, outputs and failures, its
 * surrogate (method, options, state, expansion), what info says (may be
 * NULL) and the versions. mavuq(7), STUDY FILES, gives the layout. */
MQ_API mq_errcode mq_result_save(const mq_result *r, const char *path, const mq_study_info *info,
                                 mq_error *err);
/* The result saved at path, its surrogate's method found in reg (a method
 * without save and load ops refitted to the samples); into *info (may be
 * NULL) what the file says, the caller's to give back with
 * mq_study_info_free. Refuses, saying what: a file that is not a study,
 * one of a newer format version, and a damaged one (checksums of every
 * dataset and of the metadata). */
MQ_API mq_result *mq_result_load(const char *path, const mq_registry *reg, mq_study_info *info,
                                 mq_error *err);
/* Free what mq_result_load put in info (its description and fit options). */
MQ_API void mq_study_info_free(mq_study_info *info);

/* ---- ensembles: a scenario run at every point of a design ------------- */

/* The parts of a loop: disturbance j is part MQ_PART_DISTURBANCE + j. */
enum { MQ_PART_PLANT = 0, MQ_PART_CONTROLLER, MQ_PART_DISTURBANCE,
       MQ_PARTS = MQ_PART_DISTURBANCE + MQ_MAX_DISTURBANCES };

/* A random input bound to one number of a scenario's parameters: element
 * `element` of parameter `param` of part `part` takes the value offset +
 * scale X, X the value of input `input` of the stochastic space: scale 1
 * (or 0, an unset scale, taken as 1) and offset 0 bind X itself; another
 * affine map lets one input drive several terms with their own
 * coefficients. */
typedef struct {
    int part, param, element, input;
    double scale, offset;
} mq_binding;

/* What an ensemble runs: the loop with its nominal parameters (set
 * loop.pure for a surrogate fit), settings, the stochastic space and
 * its bindings, the recorded channels (NULL for all), and the seed of the
 * runs' own random streams: sample i runs with loop.stream =
 * mq_random_word(seed, first + i), first the number of the design's first
 * point in a design it continues (0 for a design of its own). */
typedef struct {
    mq_loop loop;
    uint64_t seed;
    const mq_params *settings;
    int ninputs;
    const mq_dist *inputs;
    const char *const *input_names; /* ninputs names, or NULL: x1, x2, ... */
    const double *correlation;      /* of the inputs' copula (mq_study_shape), or NULL */
    int nbindings;
    const mq_binding *bindings;
    int nchannels;
    const char *const *channels;
    int first;
    int lo, hi;                     /* the design's samples to run, lo .. hi - 1 (hi 0: every
                                       one); the others stay pending: a rank's share */
} mq_ensemble_spec;

/* Called after each finished sample with how many are finished. */
typedef void (*mq_progress_fn)(void *ctx, int finished, int total);

/* How an ensemble ended. */
typedef enum { MQ_ENSEMBLE_COMPLETED = 0, MQ_ENSEMBLE_INTERRUPTED } mq_ensemble_status;

/* The thread count of the BLAS: OpenBLAS's openblas_get_num_threads(), or
 * 0 for a BLAS without thread control. The policy of ensembles: while
 * their workers run, the BLAS runs on one thread (the workers are the
 * parallelism; a model calling LAPACK in every run, dryden's eigensolver
 * say, would otherwise start the BLAS's own threads from every worker,
 * which then spin against each other); the former count is restored before
 * mq_ensemble_run returns, whatever happened. So does every surrogate fit
 * (mq_surrogate_fit, the refits of the cross-validation and the
 * bootstrap): its parallelism is the host's own threads (parallel_for),
 * and its sums are those of one thread in any process, where OpenBLAS
 * would take a thread per core the process may use (2 alone, 1 under
 * mpirun binding it to a core) and round them differently. */
MQ_API int mq_blas_threads(void);
/* The flag that interrupts the host's parallel loops (the host service
 * parallel_for): the program's Ctrl-C flag, or NULL (the default) for
 * none. Once it is raised, a loop starts no further index and fails. */
MQ_API void mq_parallel_interrupt(const volatile sig_atomic_t *flag);

/* Refuse, before its design is made, an ensemble of n samples of spec
 * whose outputs would take more than mq_ensemble_run allows (8 GiB): its
 * nominal run, which must succeed, gives their shape. */
MQ_API mq_errcode mq_ensemble_check(const mq_ensemble_spec *spec, int n, mq_error *err);
/* Run spec at every point of design (germ values; the inputs' values are
 * mq_inputs_values of them), or at those of spec's range, on `threads`
 * threads (0: every core). A
 * nominal run at the germ origin first fixes the output shape and checks
 * the scenario (its failure is an error). Samples are stored by index, so
 * the study is the same for any thread count. A sample whose parameters
 * are refused or whose run fails is marked failed with the reason. progress
 * (may be NULL) is called serially. interrupt (may be NULL) stops the
 * ensemble; finished samples are kept. *status says how it ended. */
MQ_API mq_errcode mq_ensemble_run(const mq_ensemble_spec *spec, const mq_design *design, int threads,
                           mq_progress_fn progress, void *ctx,
                           const volatile sig_atomic_t *interrupt, mq_ensemble_status *status,
                           mq_study **out, mq_error *err);

#ifdef __cplusplus
}
#endif

#endif
