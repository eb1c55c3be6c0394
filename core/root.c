/*
 * root.c - the root of an increasing function by Newton's method kept
 * inside a bracket: each value of f moves one end of the bracket to the
 * point where it was taken, and a step that would leave the bracket (or a
 * slope of 0, infinite or NaN) is replaced by its midpoint. The quantiles
 * of the distributions invert their CDFs with it: their CDFs (and the
 * logarithms of them) are concave or nearly so, where Newton's steps close
 * in from one side, and the bracket guards the rest.
 */
#include <float.h>
#include <math.h>

#include "root.h"

/* The midpoint of [lo, hi]: geometric for log steps once both ends are
 * positive and finite; from an infinite end, a doubling away from the
 * other; towards 0 from hi with log steps while lo is 0; arithmetic once
 * the ends are within a factor 4. */
static double midpoint(double lo, double hi, int scale)
{
    if (isinf(hi))
        return scale == MQ_ROOT_LOG ? fmax(2 * lo, DBL_MIN) : lo + fmax(1, fabs(lo));
    if (scale == MQ_ROOT_LOG && !(lo > 0))
        return hi / 1024;
    if (scale == MQ_ROOT_LOG && hi > 4 * lo)
        return sqrt(lo) * sqrt(hi);
    return lo + 0.5 * (hi - lo);
}

double mq_root_increasing(mq_root_fn f, void *ctx, double x, double lo, double hi, int scale)
{
    if (!(x >= lo && x <= hi))
        x = midpoint(lo, hi, scale);
    for (int it = 0; it < 400; it++) {
        double slope = 0, fx = f(ctx, x, &slope);
        if (fx == 0)
            return x;
        if (fx < 0)
            lo = x;
        else if (fx > 0)
            hi = x;
        else /* NaN: nothing to learn but that the bracket must shrink */
            hi = x;
        double next = scale == MQ_ROOT_LOG ? x * exp(-fx / slope) : x - fx / slope;
        if (!(next > lo && next < hi))
            next = midpoint(lo, hi, scale);
        double moved = fabs(next - x);
        if (moved <= 0x1p-51 * fabs(next) || (isfinite(hi) && hi - lo <= 0x1p-52 * fabs(hi)) ||
            moved < DBL_MIN)
            return next;
        x = next;
    }
    return x;
}
