/*
 * bootstrap.h - what the bootstrap estimates share (private to core/):
 * their arguments' checks and the resampled rows.
 */
#ifndef MQ_BOOTSTRAP_H
#define MQ_BOOTSTRAP_H

#include <stdint.h>

#include "mavuq/mavuq.h"

/* MQ_OK when `replicates` (>= 2) resamplings at level (in (0, 1)) can be
 * made; else an error naming the option (bootstrap, ci). */
mq_errcode mq_bootstrap_check(int replicates, double level, mq_error *err);
/* The row (of n) that row j of replicate b draws: uniform, with repeats,
 * a function of (seed, b, j) alone. */
int mq_bootstrap_row(uint64_t seed, int b, int j, int n);

#endif
