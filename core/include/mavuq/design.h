/*
 * design.h - designs of experiments in germ space: sampling designs and
 * their enrichment, quadrature grids, the pick-freeze design of Sobol
 * indices, and the Gauss rules of the germs. Part of <mavuq/uq.h>.
 */
#ifndef MAVUQ_DESIGN_H
#define MAVUQ_DESIGN_H

#include <stdint.h>

#include "mavuq/mavuq.h"

#ifdef __cplusplus
extern "C" {
#endif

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
 * weights (summing to 1), NULL for sampling designs; u, for the sampling
 * designs made here, the probability each coordinate was drawn at (n x d:
 * xi = the germ's quantile of u), NULL otherwise. An input's value is its
 * distribution's quantile of u: exact in the tails, where a germ value
 * near a bound no longer tells the values there apart. */
typedef struct {
    int n, d;
    double *xi;
    double *w;
    double *u;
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
/* The points of design (xi, for free()), the rest of it freed: design is
 * left empty. */
MQ_API double *mq_design_take_points(mq_design *design);
/* The n-point Gauss rule of germ g's measure: nodes x (ascending) and
 * weights w summing to 1; exact for polynomials of degree 2n - 1. */
MQ_API mq_errcode mq_gauss_rule(mq_germ g, int n, double *x, double *w, mq_error *err);

#ifdef __cplusplus
}
#endif

#endif
