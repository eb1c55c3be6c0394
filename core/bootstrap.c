/* bootstrap.c - the bootstrap's checks, resampled rows, and the joining of
 * its refits to the noise of draws (bootstrap.h). */
#include <math.h>

#include "bootstrap.h"
#include "mavuq/uq.h"

mq_errcode mq_bootstrap_check(int replicates, double level, mq_error *err)
{
    if (replicates < 2)
        return mq_error_set(err, MQ_ERR_INVALID, "bootstrap: expected at least 2 replicates, "
                            "got %d", replicates);
    if (!(level > 0 && level < 1))
        return mq_error_set(err, MQ_ERR_INVALID, "ci: expected a level in (0, 1), got %g",
                            level);
    return MQ_OK;
}

int mq_bootstrap_row(uint64_t seed, int b, int j, int n)
{
    int r = (int)(mq_random_unit(seed, (uint64_t)b, (uint64_t)j) * n);
    return r < n ? r : n - 1;
}

int mq_bootstrap_moved(const double *est, int replicates, int m, double value, double fit,
                       double *moved, mq_error *err)
{
    int kept = 0;
    for (int b = 0; b < replicates; b++) {
        double e = est[(size_t)m * (size_t)replicates + (size_t)b];
        if (!isnan(e))
            moved[kept++] = value + (e - fit);
    }
    if (2 * kept >= replicates)
        return kept;
    mq_error_set(err, MQ_ERR_INVALID, "bootstrap: the method refused %d of the %d refits to "
                 "resamplings of the samples (too few distinct samples for its terms?); "
                 "expected at most half (bootstrap = 0: the draws' noise alone)",
                 replicates - kept, replicates);
    return -1;
}

void mq_bootstrap_join(double value, double draws_lo, double draws_hi, double *refits, int n,
                       double level, double *lo, double *hi)
{
    double q[2] = { (1 - level) / 2, (1 + level) / 2 }, bounds[2];
    mq_sample_quantiles(refits, n, 2, q, bounds);
    double below = fmax(value - bounds[0], 0), beyond = fmax(bounds[1] - value, 0);
    double down = value - draws_lo, up = draws_hi - value;
    *lo = value - sqrt(down * down + below * below);
    *hi = value + sqrt(up * up + beyond * beyond);
}
