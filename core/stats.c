/* stats.c - sample moments with their standard errors, and quantiles. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/uq.h"

void mq_sample_stats_compute(const double *y, int n, mq_sample_stats *out)
{
    *out = (mq_sample_stats){ NAN, NAN, NAN, NAN, NAN, NAN };
    if (n < 1)
        return; /* no sample: nothing is defined */
    if (n < 2) {
        out->mean = y[0]; /* one sample: a mean, no spread */
        return;
    }
    double mean = 0;
    for (int i = 0; i < n; i++)
        mean += y[i];
    mean /= n;
    double m2 = 0, m4 = 0;
    for (int i = 0; i < n; i++) {
        double e = y[i] - mean, e2 = e * e;
        m2 += e2;
        m4 += e2 * e2;
    }
    m2 /= n;
    m4 /= n;
    double var = m2 * n / (n - 1);
    /* Var(s^2) = (mu4 - (n - 3)/(n - 1) sigma^4) / n */
    double var_of_var = (m4 - (double)(n - 3) / (n - 1) * var * var) / n;
    out->mean = mean;
    out->var = var;
    out->std = sqrt(var);
    out->se_mean = sqrt(var / n);
    out->se_var = sqrt(fmax(var_of_var, 0));
    out->se_std = out->std > 0 ? out->se_var / (2 * out->std) : 0;
}

static int ascending(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double mq_sample_quantile(const double *y, int n, double q, double *work)
{
    memcpy(work, y, sizeof(double) * (size_t)n);
    qsort(work, (size_t)n, sizeof(double), ascending);
    double h = (n - 1) * q;
    int lo = (int)floor(h);
    if (lo >= n - 1)
        return work[n - 1];
    return work[lo] + (h - lo) * (work[lo + 1] - work[lo]);
}
