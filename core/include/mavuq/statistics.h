/*
 * statistics.h - sample statistics (Monte Carlo): moments with their
 * standard errors, merged block by block, quantiles and kernel density
 * estimates. Part of <mavuq/uq.h>.
 */
#ifndef MAVUQ_STATISTICS_H
#define MAVUQ_STATISTICS_H

#include "mavuq/mavuq.h"

#ifdef __cplusplus
extern "C" {
#endif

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

#ifdef __cplusplus
}
#endif

#endif
