/*
 * rounding.c - when sampled values do not vary (see rounding.h).
 */
#include <math.h>

#include "rounding.h"

int mq_spread_is_rounding(double lo, double hi)
{
    return hi - lo <= MQ_ROUNDING * fmax(fabs(lo), fabs(hi));
}

int mq_values_agree(int n, const double *y)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        lo = y[i] < lo ? y[i] : lo;
        hi = y[i] > hi ? y[i] : hi;
    }
    return n < 2 || mq_spread_is_rounding(lo, hi);
}
