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

typedef enum {
    MQ_GERM_NORMAL = 0,  /* standard normal; orthonormal Hermite He_n / sqrt(n!) */
    MQ_GERM_UNIFORM      /* uniform on [-1, 1]; orthonormal Legendre sqrt(2n+1) P_n */
} mq_germ;

typedef enum {
    MQ_DIST_NORMAL = 0,  /* p1 = mu, p2 = sigma > 0:  mu + sigma xi */
    MQ_DIST_UNIFORM,     /* p1 = a < p2 = b:          (a + b)/2 + (b - a)/2 xi */
    MQ_DIST_LOGNORMAL    /* p1 = mu_log, p2 = sigma_log > 0:  exp(mu_log + sigma_log xi) */
} mq_dist_kind;

typedef struct {
    mq_dist_kind kind;
    double p1, p2;
} mq_dist;

/* MQ_OK when d's parameters are valid (finite, sigma > 0, a < b); otherwise
 * an error naming the parameter, what was expected and what was given. */
MQ_API mq_errcode mq_dist_check(const mq_dist *d, mq_error *err);
/* The germ of d: normal for normal and lognormal, uniform for uniform. */
MQ_API mq_germ mq_dist_germ(const mq_dist *d);
/* The physical value of d at germ value xi. */
MQ_API double mq_dist_value(const mq_dist *d, double xi);
/* The germ value whose CDF is u, for u in (0, 1): Phi^-1(u) or 2u - 1. */
MQ_API double mq_germ_quantile(mq_germ g, double u);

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
    MQ_DESIGN_SMOLYAK   /* Smolyak sparse grid of Gauss rules */
} mq_design_kind;

/* "mc", "lhs", "halton", "tensor", "smolyak". */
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

/* A sampling design (mc, lhs, halton) of n points for the d >= 0 germs
 * (with d = 0, n empty points: runs that differ only by their own random
 * streams). Point i depends only on (seed, i) (for lhs, also on n: its
 * strata). Halton takes at most 100 dimensions. */
MQ_API mq_errcode mq_design_sample(mq_design_kind kind, const mq_germ *germs, int d, int n,
                            uint64_t seed, mq_design *out, mq_error *err);
/* A quadrature design: tensor grid of `level` Gauss points per dimension, or
 * Smolyak sparse grid of level `level` (level 1: the single centre point)
 * built by the combination technique with merged duplicate points, exact
 * for total degree 2 level - 1; its weights sum to 1 but some are negative.
 * Levels up to 100, grids up to 10^7 points, points in lexicographic
 * order. */
MQ_API mq_errcode mq_design_quadrature(mq_design_kind kind, const mq_germ *germs, int d, int level,
                                mq_design *out, mq_error *err);
/* Free the arrays of a design (the struct itself is the caller's). */
MQ_API void mq_design_free(mq_design *design);
/* The n-point Gauss rule of germ g's measure: nodes x (ascending) and
 * weights w summing to 1; exact for polynomials of degree 2n - 1. */
MQ_API mq_errcode mq_gauss_rule(mq_germ g, int n, double *x, double *w, mq_error *err);

/* ---- orthonormal bases ---------------------------------------------------- */

typedef struct mq_basis mq_basis;

/* The basis of products of orthonormal polynomials in the d germs whose
 * degree vectors alpha satisfy (sum_k alpha_k^q)^(1/q) <= order: q = 1 is
 * total degree ((order + d)! / (order! d!) terms), q in (0, 1) the
 * hyperbolic truncation. Term 0 is the constant; terms are ordered by total
 * degree, then lexicographically descending (terms 1..d are x_1..x_d).
 * NULL with err on bad arguments or a basis of more than 200000 terms. */
MQ_API mq_basis *mq_basis_new(const mq_germ *germs, int d, int order, double q, mq_error *err);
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

typedef struct mq_pce mq_pce;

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
 * exactly constant); infinite when a sample has leverage 1 (n = P); NAN for
 * projection. */
MQ_API double mq_pce_loo(const mq_pce *p, int k);
/* Output k at germ point xi. */
MQ_API double mq_pce_eval(const mq_pce *p, int k, const double *xi);

/* ---- sample statistics (Monte Carlo) ----------------------------------- */

/* Moments of n >= 2 samples with their standard errors: the unbiased
 * variance, SE(mean) = std / sqrt(n), SE(var) from the fourth central
 * moment, SE(std) = SE(var) / (2 std). */
typedef struct {
    double mean, var, std;
    double se_mean, se_var, se_std;
} mq_sample_stats;

MQ_API void mq_sample_stats_compute(const double *y, int n, mq_sample_stats *out);
/* The q-quantile (q in [0, 1]) of n samples, linear between order
 * statistics (Hyndman-Fan type 7); work holds n doubles. */
MQ_API double mq_sample_quantile(const double *y, int n, double q, double *work);

/* ---- studies: outputs at every point of a design ----------------------- */

/* The outputs of n samples in d germ dimensions: nseries series of ntimes
 * values (channels over time) and nscalars scalars (metrics); output index
 * s ntimes + k for series s at time k, nseries ntimes + m for scalar m. A
 * sample is pending, done, or failed with a reason. */
typedef struct mq_study mq_study;

/* A study with every sample pending; names and times are copied. NULL
 * with err when out of memory, or when the outputs would take more than
 * max_bytes (the error gives the estimate). */
MQ_API mq_study *mq_study_new(const mq_design *design, int ntimes, const double *times, int nseries,
                       const char *const *series_names, int nscalars,
                       const char *const *scalar_names, double max_bytes, mq_error *err);
MQ_API void mq_study_free(mq_study *s);
/* Store sample i's nout outputs (thread-safe for distinct i). */
MQ_API void mq_study_set(mq_study *s, int i, const double *outputs);
/* Mark sample i failed with a reason (copied; thread-safe for distinct i). */
MQ_API void mq_study_fail(mq_study *s, int i, const char *reason);
MQ_API int mq_study_samples(const mq_study *s);
MQ_API int mq_study_dim(const mq_study *s);
MQ_API const double *mq_study_point(const mq_study *s, int i);
MQ_API int mq_study_times(const mq_study *s);
MQ_API double mq_study_time(const mq_study *s, int k);
MQ_API int mq_study_series(const mq_study *s);
MQ_API const char *mq_study_series_name(const mq_study *s, int j);
MQ_API int mq_study_scalars(const mq_study *s);
MQ_API const char *mq_study_scalar_name(const mq_study *s, int j);
MQ_API int mq_study_outputs(const mq_study *s);
/* Find the series or scalar named name: *series is 1 for a series, 0 for a
 * scalar, *index its number. MQ_ERR_NOTFOUND with a suggestion otherwise. */
MQ_API mq_errcode mq_study_find(const mq_study *s, const char *name, int *series, int *index,
                         mq_error *err);
/* The output time nearest t (index), or an error naming t when t lies
 * outside the recorded times by more than one output period. */
MQ_API mq_errcode mq_study_time_index(const mq_study *s, double t, int *k, mq_error *err);
/* The design's weights (NULL for sampling designs). */
MQ_API const double *mq_study_weights(const mq_study *s);
/* 0 pending, 1 done, -1 failed; the reason of a failed sample. */
MQ_API int mq_study_state(const mq_study *s, int i);
MQ_API const char *mq_study_reason(const mq_study *s, int i);
MQ_API int mq_study_done(const mq_study *s);
/* Output o of the done samples, in sample order, into y (room for n);
 * returns how many. */
MQ_API int mq_study_column(const mq_study *s, int o, double *y);
/* Fit a PCE of every output on the done samples: regression, or projection
 * when the design has weights (then every sample must be done). *cond as
 * for mq_pce_regression. */
MQ_API mq_pce *mq_study_fit(const mq_study *s, const mq_basis *b, double *cond, mq_error *err);

/* ---- ensembles: a scenario run at every point of a design ------------- */

/* The parts of a loop: disturbance j is part MQ_PART_DISTURBANCE + j. */
enum { MQ_PART_PLANT = 0, MQ_PART_CONTROLLER, MQ_PART_DISTURBANCE,
       MQ_PARTS = MQ_PART_DISTURBANCE + MQ_MAX_DISTURBANCES };

/* A random input bound to one number of a scenario's parameters: element
 * `element` of parameter `param` of part `part` takes the value of input
 * `input` of the stochastic space. */
typedef struct {
    int part, param, element, input;
} mq_binding;

/* What an ensemble runs: the loop with its nominal parameters (set
 * loop.pure for a surrogate fit), settings, the stochastic space and
 * its bindings, the recorded channels (NULL for all), and the seed of the
 * runs' own random streams: sample i runs with loop.stream =
 * mq_random_word(seed, i). */
typedef struct {
    mq_loop loop;
    uint64_t seed;
    const mq_params *settings;
    int ninputs;
    const mq_dist *inputs;
    int nbindings;
    const mq_binding *bindings;
    int nchannels;
    const char *const *channels;
} mq_ensemble_spec;

/* Called after each finished sample with how many are finished. */
typedef void (*mq_progress_fn)(void *ctx, int finished, int total);

/* How an ensemble ended. */
typedef enum { MQ_ENSEMBLE_COMPLETED = 0, MQ_ENSEMBLE_INTERRUPTED } mq_ensemble_status;

/* Run spec at every point of design (germ values; each input's value is
 * mq_dist_value of its germ) on `threads` threads (0: every core). A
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
