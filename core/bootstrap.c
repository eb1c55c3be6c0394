/* bootstrap.c - the bootstrap's checks and resampled rows (bootstrap.h). */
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
