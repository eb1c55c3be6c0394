/*
 * moments.c - sample moments in one pass over fixed blocks: each block of
 * MQ_MOMENTS_BLOCK values by two passes (its mean, then the sums of the
 * powers of the deviations from it), the blocks merged one after the other
 * in index order by the pairwise update of Chan, Golub and LeVeque (1979)
 * extended to the third and fourth moments by Pebay (2008). The blocks and
 * their order depend on the sample indices alone, so a sample streamed
 * block by block, split over threads or processes, or held whole gives the
 * same moments bit for bit.
 */
#include <math.h>

#include "mavuq/uq.h"

void mq_moments_block(const double *y, int n, mq_moments *out)
{
    *out = (mq_moments){ 0, 0, 0, 0, 0, INFINITY, -INFINITY };
    if (n < 1)
        return;
    double sum = 0, lo = y[0], hi = y[0];
    for (int i = 0; i < n; i++) {
        sum += y[i];
        lo = fmin(lo, y[i]);
        hi = fmax(hi, y[i]);
    }
    double mean = sum / n, m2 = 0, m3 = 0, m4 = 0;
    for (int i = 0; i < n; i++) {
        double e = y[i] - mean, e2 = e * e;
        m2 += e2;
        m3 += e2 * e;
        m4 += e2 * e2;
    }
    *out = (mq_moments){ n, mean, m2, m3, m4, lo, hi };
}

void mq_moments_merge(mq_moments *a, const mq_moments *b)
{
    if (b->n == 0)
        return;
    if (a->n == 0) {
        *a = *b;
        return;
    }
    double na = a->n, nb = b->n, n = na + nb, nab = na * nb;
    double d = b->mean - a->mean, dn = d / n, dn2 = dn * dn;
    double m4 = a->m4 + b->m4 + d * dn2 * dn * nab * (na * na - nab + nb * nb) +
                6 * dn2 * (na * na * b->m2 + nb * nb * a->m2) + 4 * dn * (na * b->m3 - nb * a->m3);
    double m3 = a->m3 + b->m3 + d * dn2 * nab * (na - nb) + 3 * dn * (na * b->m2 - nb * a->m2);
    double m2 = a->m2 + b->m2 + d * dn * nab;
    *a = (mq_moments){ n, a->mean + dn * nb, m2, m3, m4, fmin(a->min, b->min),
                       fmax(a->max, b->max) };
}

void mq_moments_sample(const double *y, int n, mq_moments *out)
{
    *out = (mq_moments){ 0, 0, 0, 0, 0, INFINITY, -INFINITY };
    for (int lo = 0; lo < n; lo += MQ_MOMENTS_BLOCK) {
        mq_moments block;
        mq_moments_block(y + lo, n - lo < MQ_MOMENTS_BLOCK ? n - lo : MQ_MOMENTS_BLOCK, &block);
        mq_moments_merge(out, &block);
    }
}

void mq_moments_stats(const mq_moments *m, mq_sample_stats *out)
{
    *out = (mq_sample_stats){ NAN, NAN, NAN, NAN, NAN, NAN };
    double n = m->n;
    if (n < 1)
        return; /* no sample: nothing is defined */
    out->mean = m->mean;
    if (n < 2)
        return; /* one sample: a mean, no spread */
    double var = m->m2 / (n - 1);
    /* Var(s^2) = (mu4 - (n - 3)/(n - 1) sigma^4) / n */
    double var_of_var = (m->m4 / n - (n - 3) / (n - 1) * var * var) / n;
    out->var = var;
    out->std = sqrt(var);
    out->se_mean = sqrt(var / n);
    out->se_var = sqrt(fmax(var_of_var, 0));
    out->se_std = out->std > 0 ? out->se_var / (2 * out->std) : 0;
}
