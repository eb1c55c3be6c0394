/*
 * design.c - sampling designs of experiments in germ space: Monte Carlo,
 * Latin hypercube, scrambled Halton and Owen-scrambled Sobol' samples, and
 * their nested enrichment; the designs' names and what every design shares
 * (design_points.h). The quadrature designs are quadrature.c's.
 */
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design_points.h"
#include "mavuq/uq.h"
#include "sobol_directions.h"
#include "suggest.h"

enum { MAX_HALTON_DIMENSIONS = 100 }; /* one prime base per dimension */

/* Stream tags mixed into the seed so that the permutations of LHS and
 * Halton, the scrambling of Sobol' and the draws of an LHS extension are
 * numbers independent of the points' own draws. */
static const uint64_t LHS_STREAM = UINT64_C(0x4c48535045524d53);
static const uint64_t HALTON_STREAM = UINT64_C(0x48414c544f4e5052);
static const uint64_t SOBOL_STREAM = UINT64_C(0x534f424f4c4f5745);
static const uint64_t EXTEND_STREAM = UINT64_C(0x4c4853455854454e);

/* Indices of points are ints, first + n - 1 <= 2 INT_MAX - 1: every index
 * a design can ask for is one of the 2^32 points of 32-bit Sobol'. */
_Static_assert((uint64_t)INT_MAX * 2 < UINT64_C(1) << MQ_SOBOL_BITS,
               "Sobol' indices of int designs exceed 32 bits");

/* ---- names ---------------------------------------------------------------- */

static const char *const design_names[] = { "mc", "lhs", "halton", "tensor", "smolyak",
                                             "sobol" };
enum { DESIGN_COUNT = sizeof design_names / sizeof design_names[0] };

const char *mq_design_name(mq_design_kind kind)
{
    return (unsigned)kind < DESIGN_COUNT ? design_names[kind] : "unknown";
}

/* The design names as suggestion candidates. */
static const char *design_at(const void *list, int i)
{
    (void)list;
    return design_names[i];
}

mq_errcode mq_design_lookup(const char *name, mq_design_kind *kind, mq_error *err)
{
    for (int i = 0; i < DESIGN_COUNT; i++)
        if (strcmp(name, design_names[i]) == 0) {
            *kind = (mq_design_kind)i;
            return MQ_OK;
        }
    char expected[96] = "", hint[96];
    for (int i = 0; i < DESIGN_COUNT; i++) {
        size_t used = strlen(expected);
        snprintf(expected + used, sizeof expected - used, "%s'%s'", i ? ", " : "",
                 design_names[i]);
    }
    mq_suggest_phrase(hint, sizeof hint, name, design_at, NULL, DESIGN_COUNT);
    return mq_error_set(err, MQ_ERR_NOTFOUND, "design: expected one of %s, got '%s'%s", expected,
                        name, hint);
}

int mq_design_is_quadrature(mq_design_kind kind)
{
    return kind == MQ_DESIGN_TENSOR || kind == MQ_DESIGN_SMOLYAK;
}

/* True for the sampling designs (mc, lhs, halton, sobol). */
int design_is_sampling(mq_design_kind kind)
{
    return kind == MQ_DESIGN_MC || kind == MQ_DESIGN_LHS || kind == MQ_DESIGN_HALTON ||
           kind == MQ_DESIGN_SOBOL;
}

void mq_design_free(mq_design *design)
{
    if (!design)
        return;
    free(design->xi);
    free(design->w);
    free(design->u);
    memset(design, 0, sizeof *design);
}

double *mq_design_take_points(mq_design *design)
{
    double *xi = design->xi;
    design->xi = NULL;
    mq_design_free(design);
    return xi;
}

/* ---- shared checks and allocation ----------------------------------------- */

/* MQ_OK when germs holds d >= min_d valid germs. */
mq_errcode design_check_germs(const mq_germ *germs, int d, int min_d, mq_error *err)
{
    if (d < min_d)
        return mq_error_set(err, MQ_ERR_INVALID, "dimensions: expected at least %d, got %d",
                            min_d, d);
    if (!germs && d > 0)
        return mq_error_set(err, MQ_ERR_INVALID, "germs: expected %d germs, got none", d);
    for (int k = 0; k < d; k++)
        if (!mq_germ_valid(germs[k]))
            return mq_error_set(err, MQ_ERR_INVALID, "germs[%d]: expected normal (%d), uniform "
                                "(%d) or a distribution's family, got %d", k + 1,
                                MQ_GERM_NORMAL, MQ_GERM_UNIFORM, (int)germs[k]);
    return MQ_OK;
}

/* Gives out room for n points in d dimensions, with weights when weighted
 * and the probabilities they were drawn at when drawn. */
mq_errcode design_alloc(mq_design *out, int n, int d, int weighted, int drawn,
                        mq_error *err)
{
    size_t room = d > 0 ? (size_t)d : 1; /* points of no dimension still get a pointer */
    if ((size_t)n > SIZE_MAX / sizeof(double) / room)
        return mq_error_set(err, MQ_ERR_NOMEM,
                            "design: %d points in %d dimensions do not fit in memory", n, d);
    out->xi = malloc(sizeof(double) * (size_t)n * room);
    out->w = weighted ? malloc(sizeof(double) * (size_t)n) : NULL;
    out->u = drawn ? malloc(sizeof(double) * (size_t)n * room) : NULL;
    if (!out->xi || (weighted && !out->w) || (drawn && !out->u)) {
        mq_design_free(out);
        return mq_error_set(err, MQ_ERR_NOMEM,
                            "design: out of memory for %d points in %d dimensions", n, d);
    }
    out->n = n;
    out->d = d;
    return MQ_OK;
}

/* Coordinate k of point i of out drawn at probability u: its germ value,
 * the germ's quantile of u, and u itself. */
static void place(mq_design *out, int i, int k, mq_germ g, double u)
{
    size_t at = (size_t)i * (size_t)out->d + (size_t)k;
    out->xi[at] = mq_germ_quantile(g, u);
    out->u[at] = u;
}

/* u moved inside (0, 1) when rounding put it on an end. */
static double strictly_inside(double u)
{
    return u <= 0 ? 0x1p-53 : u >= 1 ? 1 - 0x1p-53 : u;
}

/* A uniformly drawn permutation of 0..n-1 into perm (Fisher-Yates), its
 * draws mq_random_unit(seed, stream, first + step). */
static void draw_permutation(int *perm, int n, uint64_t seed, uint64_t stream, uint64_t first)
{
    for (int i = 0; i < n; i++)
        perm[i] = i;
    for (int step = n - 1; step > 0; step--) {
        int j = (int)(mq_random_unit(seed, stream, first + (uint64_t)step) * (step + 1));
        if (j > step) /* u * (step + 1) may round up to step + 1 */
            j = step;
        int t = perm[step];
        perm[step] = perm[j];
        perm[j] = t;
    }
}

/* ---- sampling designs ----------------------------------------------------- */

/* MQ_OK when n >= 1 points of the sampling design kind can be drawn for the
 * d germs (halton has primes for 100 dimensions, sobol direction numbers
 * for 1111). */
static mq_errcode check_sampling(mq_design_kind kind, const mq_germ *germs, int d, int n,
                                 mq_error *err)
{
    if (!design_is_sampling(kind))
        return mq_error_set(err, MQ_ERR_INVALID,
                            "design: expected 'mc', 'lhs', 'halton' or 'sobol', got kind %d",
                            (int)kind);
    if (design_check_germs(germs, d, 0, err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (n < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "samples: expected at least 1, got %d", n);
    int most = kind == MQ_DESIGN_HALTON  ? MAX_HALTON_DIMENSIONS
               : kind == MQ_DESIGN_SOBOL ? MQ_SOBOL_DIMENSIONS
                                         : INT_MAX;
    if (d > most)
        return mq_error_set(err, MQ_ERR_INVALID, "dimensions: expected at most %d for '%s', got %d",
                            most, mq_design_name(kind), d);
    return MQ_OK;
}

/* Independent draws: point i, coordinate k from mq_random_unit(seed, i, k),
 * for i = first..first + n - 1. */
static void fill_mc(const mq_germ *germs, int d, int first, int n, uint64_t seed,
                    mq_design *out)
{
    for (int i = 0; i < n; i++)
        for (int k = 0; k < d; k++)
            place(out, i, k, germs[k], mq_random_unit(seed, (uint64_t)first + i, k));
}

/* Latin hypercube: in dimension k point i lies in stratum perm_k[i] of n,
 * at the position mq_random_unit(seed, i, k) within it. */
static mq_errcode fill_lhs(const mq_germ *germs, int d, int n, uint64_t seed, mq_design *out,
                           mq_error *err)
{
    int *perm = malloc(sizeof(int) * (size_t)n);
    if (!perm)
        return mq_error_set(err, MQ_ERR_NOMEM, "design: out of memory for %d strata", n);
    for (int k = 0; k < d; k++) {
        draw_permutation(perm, n, seed ^ LHS_STREAM, (uint64_t)k, 0);
        for (int i = 0; i < n; i++) {
            double u = (perm[i] + mq_random_unit(seed, i, k)) / n;
            place(out, i, k, germs[k], strictly_inside(u));
        }
    }
    free(perm);
    return MQ_OK;
}

/* The k-th prime, k = 0, 1, ... (trial division: only small k are asked). */
static int nth_prime(int k)
{
    int p = 1;
    for (int found = -1; found < k;) {
        p++;
        int prime = 1;
        for (int q = 2; q * q <= p && prime; q++)
            prime = p % q != 0;
        found += prime;
    }
    return p;
}

/* How many base-b digits of a number in [0, 1) a double can hold. */
static int digit_positions(int base)
{
    int m = 0;
    for (double scale = 1; scale < 0x1p53; scale *= base)
        m++;
    return m;
}

/* Scrambled Halton, points first..first + n - 1: coordinate k of point i is
 * the radical inverse of i + 1 in the k-th prime base b, each digit position
 * m passed through its own random permutation of 0..b-1 (trailing zero
 * digits too, down to double precision), which breaks the correlation of
 * plain Halton in high dimensions and keeps each coordinate's
 * stratification. */
static mq_errcode fill_halton(const mq_germ *germs, int d, int first, int n, uint64_t seed,
                              mq_design *out, mq_error *err)
{
    int largest = 0;
    for (int k = 0; k < d; k++) {
        int b = nth_prime(k);
        if (b * digit_positions(b) > largest)
            largest = b * digit_positions(b);
    }
    int *perm = malloc(sizeof(int) * (size_t)largest);
    if (!perm)
        return mq_error_set(err, MQ_ERR_NOMEM, "design: out of memory for Halton permutations");
    for (int k = 0; k < d; k++) {
        int base = nth_prime(k), positions = digit_positions(base);
        for (int m = 0; m < positions; m++)
            draw_permutation(perm + m * base, base, seed ^ HALTON_STREAM, (uint64_t)k,
                             (uint64_t)m * (uint64_t)base);
        for (int i = 0; i < n; i++) {
            unsigned rest = (unsigned)first + (unsigned)i + 1;
            double u = 0, scale = 1.0 / base;
            for (int m = 0; m < positions; m++) {
                u += perm[m * base + (int)(rest % (unsigned)base)] * scale;
                rest /= (unsigned)base;
                scale /= base;
            }
            place(out, i, k, germs[k], strictly_inside(u));
        }
    }
    free(perm);
    return MQ_OK;
}

/* Coordinate X in [0, 2^32) of Sobol' point `index` in the dimension of
 * direction numbers v: the XOR of v[j] over the bits j of the Gray code
 * index ^ (index >> 1) (Antonov and Saleev's order, the order of Joe and
 * Kuo's generator), computed from the index alone. */
static uint32_t sobol_integer(const uint32_t *v, uint32_t index)
{
    uint32_t gray = index ^ (index >> 1), x = 0;
    for (int j = 0; gray; j++, gray >>= 1)
        if (gray & 1)
            x ^= v[j];
    return x;
}

/* Nested uniform (Owen) scrambling of X in dimension k: bit b (from the
 * top) is flipped by a random bit of (seed, k, the b bits of X above it),
 * one flip per node of the binary tree of dyadic intervals. Points sharing
 * their first b bits get the same flips of them, so the scrambling maps
 * every dyadic interval onto one of the same length: strata are permuted,
 * never merged, and the image depends only on (seed, k, X). */
static uint32_t owen_scramble(uint32_t x, uint64_t seed, int k)
{
    uint64_t key = mq_random_word(seed ^ SOBOL_STREAM, (uint64_t)k), flips = 0;
    for (int b = 0; b < MQ_SOBOL_BITS; b++) {
        /* the node: the b bits above, under a leading 1 that tells its depth */
        uint64_t node = (UINT64_C(1) << b) | ((uint64_t)x >> (MQ_SOBOL_BITS - b));
        flips |= (mq_random_word(key, node) >> 63) << (MQ_SOBOL_BITS - 1 - b);
    }
    return x ^ (uint32_t)flips;
}

/* Sobol' points first..first + n - 1 (Joe and Kuo's direction numbers),
 * Owen-scrambled with seed when scramble is set. Coordinate k of a point
 * with integer X takes u = (X + 1/2) 2^-32, the centre of X's interval of
 * length 2^-32 rather than its left end: never 0 or 1, so normal germs stay
 * finite, and inside every dyadic interval of length >= 2^-32 that holds
 * X 2^-32, so the germ quantile keeps each stratification of the integers. */
static mq_errcode fill_sobol(const mq_germ *germs, int d, int first, int n, uint64_t seed,
                             int scramble, mq_design *out, mq_error *err)
{
    size_t room = d > 0 ? (size_t)d : 1;
    uint32_t *v = malloc(sizeof(uint32_t) * MQ_SOBOL_BITS * room);
    if (!v)
        return mq_error_set(err, MQ_ERR_NOMEM,
                            "design: out of memory for the direction numbers of %d dimensions",
                            d);
    for (int k = 0; k < d; k++)
        mq_sobol_directions(k, v + (size_t)k * MQ_SOBOL_BITS);
    for (int i = 0; i < n; i++) {
        uint32_t index = (uint32_t)first + (uint32_t)i;
        for (int k = 0; k < d; k++) {
            uint32_t x = sobol_integer(v + (size_t)k * MQ_SOBOL_BITS, index);
            if (scramble)
                x = owen_scramble(x, seed, k);
            place(out, i, k, germs[k], (x + 0.5) * 0x1p-32);
        }
    }
    free(v);
    return MQ_OK;
}

/* Points first..first + n - 1 of the sequence kind (mc, halton or sobol,
 * scrambled) into out. */
static mq_errcode fill_sequence(mq_design_kind kind, const mq_germ *germs, int d, int first,
                                int n, uint64_t seed, mq_design *out, mq_error *err)
{
    if (kind == MQ_DESIGN_MC) {
        fill_mc(germs, d, first, n, seed, out);
        return MQ_OK;
    }
    if (kind == MQ_DESIGN_HALTON)
        return fill_halton(germs, d, first, n, seed, out, err);
    return fill_sobol(germs, d, first, n, seed, 1, out, err);
}

/* The stratum of [0, 1) cut in n that holds u (the ends and NAN clamped). */
static int stratum_of(double u, int n)
{
    return u > 0 ? (int)fmin(floor(u * n), n - 1) : 0;
}

/* LHS extension of old by n points on the grid of N = old->n + n strata per
 * dimension: in dimension k the strata holding no old point (at least n of
 * them) are listed and permuted at random, and new point j takes the j-th
 * of them, at a uniform position within it. The draws come from a seed
 * mixed with old->n (the permutations from it ^ LHS_STREAM, as in
 * fill_lhs), so that successive enrichments of a design differ. */
static mq_errcode extend_lhs(const mq_germ *germs, int d, const mq_design *old, int n,
                             uint64_t seed, mq_design *out, mq_error *err)
{
    int total = old->n + n;
    int *vacant = malloc(sizeof(int) * (size_t)total), *perm = malloc(sizeof(int) * (size_t)total);
    unsigned char *held = malloc((size_t)total);
    if (!vacant || !perm || !held) {
        free(vacant);
        free(perm);
        free(held);
        return mq_error_set(err, MQ_ERR_NOMEM, "design: out of memory for %d strata", total);
    }
    uint64_t draws = mq_random_word(seed ^ EXTEND_STREAM, (uint64_t)old->n);
    for (int k = 0; k < d; k++) {
        memset(held, 0, (size_t)total);
        for (int i = 0; i < old->n; i++)
            held[stratum_of(mq_germ_cdf(germs[k], old->xi[(size_t)i * d + k]), total)] = 1;
        int nvacant = 0;
        for (int s = 0; s < total; s++)
            if (!held[s])
                vacant[nvacant++] = s;
        draw_permutation(perm, nvacant, draws ^ LHS_STREAM, (uint64_t)k, 0);
        for (int j = 0; j < n; j++) {
            double u = (vacant[perm[j]] + mq_random_unit(draws, (uint64_t)j, (uint64_t)k)) / total;
            place(out, j, k, germs[k], strictly_inside(u));
        }
    }
    free(vacant);
    free(perm);
    free(held);
    return MQ_OK;
}

mq_errcode mq_design_sample(mq_design_kind kind, const mq_germ *germs, int d, int n,
                            uint64_t seed, mq_design *out, mq_error *err)
{
    if (!out)
        return mq_error_set(err, MQ_ERR_INVALID, "design: expected a design to fill, got none");
    memset(out, 0, sizeof *out);
    if (mq_design_is_quadrature(kind))
        return mq_error_set(err, MQ_ERR_INVALID,
                            "design: '%s' is a quadrature design; give a level, not samples",
                            mq_design_name(kind));
    if (check_sampling(kind, germs, d, n, err) != MQ_OK)
        return MQ_ERR_INVALID;
    mq_errcode rc = design_alloc(out, n, d, 0, 1, err);
    if (rc != MQ_OK)
        return rc;
    if (kind == MQ_DESIGN_LHS)
        rc = fill_lhs(germs, d, n, seed, out, err);
    else
        rc = fill_sequence(kind, germs, d, 0, n, seed, out, err);
    if (rc != MQ_OK)
        mq_design_free(out);
    return rc;
}

mq_errcode mq_design_sobol(const mq_germ *germs, int d, int first, int n, uint64_t seed,
                           int scramble, mq_design *out, mq_error *err)
{
    if (!out)
        return mq_error_set(err, MQ_ERR_INVALID, "design: expected a design to fill, got none");
    memset(out, 0, sizeof *out);
    if (check_sampling(MQ_DESIGN_SOBOL, germs, d, n, err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (first < 0)
        return mq_error_set(err, MQ_ERR_INVALID, "first: expected at least 0, got %d", first);
    mq_errcode rc = design_alloc(out, n, d, 0, 1, err);
    if (rc == MQ_OK)
        rc = fill_sobol(germs, d, first, n, seed, scramble, out, err);
    if (rc != MQ_OK)
        mq_design_free(out);
    return rc;
}

mq_errcode mq_design_range(mq_design_kind kind, const mq_germ *germs, int d, int first, int n,
                           uint64_t seed, int scramble, mq_design *out, mq_error *err)
{
    if (!out)
        return mq_error_set(err, MQ_ERR_INVALID, "design: expected a design to fill, got none");
    memset(out, 0, sizeof *out);
    if (kind == MQ_DESIGN_LHS)
        return mq_error_set(err, MQ_ERR_INVALID, "design: 'lhs' has no points by index (its "
                            "strata depend on the sample count)");
    if (check_sampling(kind, germs, d, n, err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (first < 0 || n > INT_MAX - first)
        return mq_error_set(err, MQ_ERR_INVALID, "first: expected 0 to %d, got %d",
                            INT_MAX - n, first);
    mq_errcode rc = design_alloc(out, n, d, 0, 1, err);
    if (rc == MQ_OK)
        rc = kind == MQ_DESIGN_SOBOL ? fill_sobol(germs, d, first, n, seed, scramble, out, err)
                                     : fill_sequence(kind, germs, d, first, n, seed, out, err);
    if (rc != MQ_OK)
        mq_design_free(out);
    return rc;
}

mq_errcode mq_design_enrich(mq_design_kind kind, const mq_germ *germs, int d,
                            const mq_design *old, int n, uint64_t seed, mq_design *out,
                            mq_error *err)
{
    if (!out)
        return mq_error_set(err, MQ_ERR_INVALID, "design: expected a design to fill, got none");
    memset(out, 0, sizeof *out);
    if (mq_design_is_quadrature(kind))
        return mq_error_set(err, MQ_ERR_INVALID,
                            "design: '%s' is a quadrature design; it cannot be enriched, give "
                            "a higher level instead",
                            mq_design_name(kind));
    if (check_sampling(kind, germs, d, n, err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (!old || !old->xi)
        return mq_error_set(err, MQ_ERR_INVALID, "old: expected the design to enrich, got none");
    if (old->w)
        return mq_error_set(err, MQ_ERR_INVALID,
                            "old: expected a sampling design, got one with quadrature weights");
    if (old->d != d)
        return mq_error_set(err, MQ_ERR_INVALID,
                            "old: expected a design in %d dimensions, got %d", d, old->d);
    if (old->n < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "old: expected at least 1 point, got %d",
                            old->n);
    if (n > INT_MAX - old->n)
        return mq_error_set(err, MQ_ERR_INVALID,
                            "samples: expected at most %d after the %d points of old, got %d",
                            INT_MAX - old->n, old->n, n);
    mq_errcode rc = design_alloc(out, n, d, 0, 1, err);
    if (rc != MQ_OK)
        return rc;
    if (kind == MQ_DESIGN_LHS)
        rc = extend_lhs(germs, d, old, n, seed, out, err);
    else
        rc = fill_sequence(kind, germs, d, old->n, n, seed, out, err);
    if (rc != MQ_OK)
        mq_design_free(out);
    return rc;
}
