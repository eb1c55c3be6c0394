/* stats.c - sample moments with their standard errors, and quantiles. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/uq.h"

void mq_sample_stats_compute(const double *y, int n, mq_sample_stats *out)
{
    mq_moments m;
    mq_moments_sample(y, n, &m);
    mq_moments_stats(&m, out);
}

static void swap(double *a, int i, int j)
{
    double t = a[i];
    a[i] = a[j];
    a[j] = t;
}

/* Put the k-th smallest of a[lo .. hi] at a[k], the smaller ones before
 * it and the larger after: Floyd and Rivest's selection (1975), which
 * first selects within a sample around where k should fall, so that the
 * partitions that follow are short; about n + min(k, n - k) comparisons. */
static void select_kth(double *a, int lo, int hi, int k)
{
    while (hi > lo) {
        if (hi - lo > 600) {
            double n = hi - lo + 1, i = k - lo + 1, z = log(n);
            double s = 0.5 * exp(2 * z / 3);
            double sd = 0.5 * sqrt(z * s * (n - s) / n) * (i - n / 2 < 0 ? -1 : 1);
            int l2 = (int)fmax(lo, floor(k - i * s / n + sd));
            int h2 = (int)fmin(hi, floor(k + (n - i) * s / n + sd));
            select_kth(a, l2, h2, k);
        }
        double t = a[k];
        int i = lo, j = hi;
        swap(a, lo, k);
        if (a[hi] > t)
            swap(a, hi, lo);
        while (i < j) {
            swap(a, i, j);
            i++;
            j--;
            while (a[i] < t)
                i++;
            while (a[j] > t)
                j--;
        }
        if (a[lo] == t) {
            swap(a, lo, j);
        } else {
            j++;
            swap(a, j, hi);
        }
        if (j <= k)
            lo = j + 1;
        if (k <= j)
            hi = j - 1;
    }
}

/* The order statistic of rank k (0-based) of the n values y binned into
 * bin (count per bin): selected among the values of its bin alone, copied
 * into pick (room for n). */
enum { NBINS = 4096 };
static double order_statistic(const double *y, int n, int k, const unsigned short *bin,
                              const int *count, double *pick)
{
    int below = 0, b = 0;
    while (b < NBINS - 1 && below + count[b] <= k)
        below += count[b++];
    int m = 0;
    for (int i = 0; i < n; i++)
        if (bin[i] == b)
            pick[m++] = y[i];
    select_kth(pick, 0, m - 1, k - below);
    return pick[k - below];
}

void mq_sample_quantiles(double *y, int n, int nq, const double *q, double *out)
{
    double lo = y[0], hi = y[0];
    for (int i = 1; i < n; i++) {
        lo = y[i] < lo ? y[i] : lo;
        hi = y[i] > hi ? y[i] : hi;
    }
    /* many values: binned once, each order statistic selected within its
     * bin; few, or all equal: selected among them all */
    int binned = n >= 4 * NBINS && hi > lo && isfinite(hi - lo);
    int *count = binned ? calloc(NBINS, sizeof(int)) : NULL;
    unsigned short *bin = count ? malloc(sizeof(unsigned short) * (size_t)n) : NULL;
    double *pick = bin ? malloc(sizeof(double) * (size_t)n) : NULL;
    if (pick) {
        double scale = NBINS / (hi - lo);
        for (int i = 0; i < n; i++) {
            int b = (int)((y[i] - lo) * scale);
            bin[i] = (unsigned short)(b < NBINS ? b : NBINS - 1);
            count[bin[i]]++;
        }
    }
    for (int m = 0; m < nq; m++) {
        double h = (n - 1) * q[m];
        int r = (int)floor(h);
        if (r >= n - 1)
            r = n - 1;
        double below, above;
        if (pick) {
            below = order_statistic(y, n, r, bin, count, pick);
            above = r < n - 1 ? order_statistic(y, n, r + 1, bin, count, pick) : below;
        } else {
            select_kth(y, 0, n - 1, r);
            below = above = y[r];
            for (int i = r + 1; i < n; i++) /* the next: the least of those above */
                above = i == r + 1 || y[i] < above ? y[i] : above;
        }
        out[m] = below + (h - r) * (above - below);
    }
    free(count);
    free(bin);
    free(pick);
}

double mq_sample_quantile(const double *y, int n, double q, double *work)
{
    memcpy(work, y, sizeof(double) * (size_t)n);
    double out;
    mq_sample_quantiles(work, n, 1, &q, &out);
    return out;
}

void mq_sample_quantile_interval(double *y, int n, double q, double level, double *lo,
                                 double *hi)
{
    /* the order statistics y_(l) <= Q_q <= y_(u) (1-based): the number of
     * samples below Q_q is Binomial(n, q), by its normal approximation */
    double z = mq_germ_quantile(MQ_GERM_NORMAL, 0.5 + level / 2);
    double mean = n * q, sd = sqrt(n * q * (1 - q));
    int l = (int)floor(mean - z * sd), u = (int)ceil(mean + z * sd) + 1;
    *lo = *hi = NAN;
    if (n < 1 || !(level > 0 && level < 1))
        return;
    if (l >= 1) {
        select_kth(y, 0, n - 1, l - 1);
        *lo = y[l - 1];
    }
    if (u <= n) {
        select_kth(y, 0, n - 1, u - 1);
        *hi = y[u - 1];
    }
}

double mq_kde_bandwidth(const double *y, int n, double *work)
{
    if (n < 2)
        return NAN;
    mq_sample_stats st;
    mq_sample_stats_compute(y, n, &st);
    memcpy(work, y, sizeof(double) * (size_t)n);
    double q[2] = { 0.25, 0.75 }, iqr[2];
    mq_sample_quantiles(work, n, 2, q, iqr);
    double spread = fmin(st.std, (iqr[1] - iqr[0]) / 1.34);
    if (!(spread > 0))
        spread = st.std > 0 ? st.std : 1;
    return 0.9 * spread * pow(n, -0.2);
}

void mq_kde(const double *y, int n, double h, const double *at, int m, double *out)
{
    double norm = 1 / (n * h * sqrt(2 * MQ_PI));
    for (int j = 0; j < m; j++) {
        double sum = 0;
        for (int i = 0; i < n; i++) {
            double z = (at[j] - y[i]) / h;
            if (z > -9 && z < 9) /* beyond, exp(-z^2/2) < 3e-18: nothing to add */
                sum += exp(-0.5 * z * z);
        }
        out[j] = sum * norm;
    }
}
