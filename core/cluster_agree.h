/* cluster_agree.h - what the ranks of an MPI job agree on (core-private; the
 * rest of cluster.c is public in <mavuq/cluster.h>). */
#ifndef MQ_CLUSTER_AGREE_H
#define MQ_CLUSTER_AGREE_H

#include <stdint.h>

#include "mavuq/uq.h"

/* Before an ensemble, collectively: MQ_OK when every rank enters the same
 * ensemble (its number, its text and the digest of its points); an error
 * naming the rank and the difference otherwise (the same on every rank),
 * and when a rank has ended its script instead (mq_cluster_stop then
 * reports it and stops the job: the ranks could only wait for each
 * other). */
mq_errcode mq_cluster_agree(const char *text, uint64_t points, mq_error *err);

#endif
