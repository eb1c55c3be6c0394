/*
 * pick_freeze.c - Sobol indices estimated from the model itself, without a
 * surrogate: two independent n-point samples A and B of the germs and the
 * d hybrids AB_i (A with column i taken from B) give the first-order
 * indices by Saltelli et al. (2010) and the total ones by Jansen (1999),
 *   S_i  = mean( f(B) (f(AB_i) - f(A)) ) / V,
 *   ST_i = mean( (f(A) - f(AB_i))^2 ) / (2 V),
 * V the variance of f over A and B together; their intervals by the
 * bootstrap (percentiles of the estimates on resampled rows).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bootstrap.h"
#include "mavuq/uq.h"
#include "rounding.h"

/* The rows of the pick-freeze design from the n rows v of a 2d-germ
 * design (its points, or their probabilities) into out: A, B, then A with
 * column i of B for each input i. */
static void hybrids(int n, int d, const double *v, double *out)
{
    for (int block = 0; block < d + 2; block++)
        for (int j = 0; j < n; j++) {
            const double *a = v + (size_t)j * 2 * (size_t)d, *b = a + d;
            double *x = out + ((size_t)block * (size_t)n + (size_t)j) * (size_t)d;
            /* block 0: A, 1: B, 2 + i: A with column i of B */
            memcpy(x, block == 1 ? b : a, sizeof(double) * (size_t)d);
            if (block >= 2)
                x[block - 2] = b[block - 2];
        }
}

mq_errcode mq_design_pick_freeze(mq_design_kind kind, const mq_germ *germs, int d, int n,
                                 uint64_t seed, mq_design *out, mq_error *err)
{
    memset(out, 0, sizeof *out);
    if (d < 1 || n < 2)
        return mq_error_set(err, MQ_ERR_INVALID, "samples: expected at least 2 rows of at "
                            "least one input, got %d of %d", n, d);
    if ((double)n * (d + 2) > 1e8)
        return mq_error_set(err, MQ_ERR_INVALID, "samples: %d rows in %d inputs take %.3g "
                            "evaluations, more than 10^8", n, d, (double)n * (d + 2));
    mq_germ *twice = malloc(sizeof(mq_germ) * 2 * (size_t)d);
    if (!twice)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    for (int k = 0; k < d; k++)
        twice[k] = twice[d + k] = germs[k];
    mq_design base;
    mq_errcode rc = mq_design_sample(kind, twice, 2 * d, n, seed, &base, err);
    free(twice);
    if (rc != MQ_OK)
        return rc;
    size_t rows = (size_t)n * (size_t)(d + 2);
    out->xi = malloc(sizeof(double) * rows * (size_t)d);
    out->u = malloc(sizeof(double) * rows * (size_t)d);
    if (!out->xi || !out->u) {
        mq_design_free(out);
        mq_design_free(&base);
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %zu points", rows);
    }
    out->n = (int)rows;
    out->d = d;
    hybrids(n, d, base.xi, out->xi);
    hybrids(n, d, base.u, out->u); /* the probabilities they were drawn at */
    mq_design_free(&base);
    return MQ_OK;
}

void mq_sobol_pick_freeze(const double *y, int n, int d, const int *rows, double *first,
                          double *total)
{
    const double *fa = y, *fb = y + n;
    double mean = 0, var = 0, lo = INFINITY, hi = -INFINITY;
    for (int j = 0; j < n; j++) {
        int r = rows ? rows[j] : j;
        mean += fa[r] + fb[r];
        lo = fmin(lo, fmin(fa[r], fb[r]));
        hi = fmax(hi, fmax(fa[r], fb[r]));
    }
    mean /= 2.0 * n;
    for (int j = 0; j < n; j++) {
        int r = rows ? rows[j] : j;
        var += (fa[r] - mean) * (fa[r] - mean) + (fb[r] - mean) * (fb[r] - mean);
    }
    var = mq_spread_is_rounding(lo, hi) ? 0 : var / (2.0 * n - 1); /* constant: no index */
    for (int i = 0; i < d; i++) {
        const double *fab = y + (size_t)(2 + i) * (size_t)n;
        double s = 0, st = 0;
        for (int j = 0; j < n; j++) {
            int r = rows ? rows[j] : j;
            s += fb[r] * (fab[r] - fa[r]);
            st += (fa[r] - fab[r]) * (fa[r] - fab[r]);
        }
        first[i] = var > 0 ? s / n / var : 0;
        total[i] = var > 0 ? st / (2.0 * n) / var : 0;
    }
}

mq_errcode mq_sobol_pick_freeze_ci(const double *y, int n, int d, int replicates, double level,
                                   uint64_t seed, double *first_lo, double *first_hi,
                                   double *total_lo, double *total_hi, mq_error *err)
{
    if (mq_bootstrap_check(replicates, level, err) != MQ_OK)
        return MQ_ERR_INVALID;
    int *rows = malloc(sizeof(int) * (size_t)n);
    double *est = malloc(sizeof(double) * (size_t)replicates * 2 * (size_t)d);
    double *one = malloc(sizeof(double) * 2 * (size_t)d);
    if (!rows || !est || !one) {
        free(rows);
        free(est);
        free(one);
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    }
    for (int b = 0; b < replicates; b++) {
        for (int j = 0; j < n; j++)
            rows[j] = mq_bootstrap_row(seed, b, j, n);
        mq_sobol_pick_freeze(y, n, d, rows, one, one + d);
        for (int k = 0; k < 2 * d; k++)
            est[(size_t)k * (size_t)replicates + (size_t)b] = one[k];
    }
    double q[2] = { (1 - level) / 2, (1 + level) / 2 }, bounds[2];
    for (int k = 0; k < 2 * d; k++) {
        mq_sample_quantiles(est + (size_t)k * (size_t)replicates, replicates, 2, q, bounds);
        double *lo = k < d ? first_lo : total_lo, *hi = k < d ? first_hi : total_hi;
        lo[k % d] = bounds[0];
        hi[k % d] = bounds[1];
    }
    free(rows);
    free(est);
    free(one);
    return MQ_OK;
}
