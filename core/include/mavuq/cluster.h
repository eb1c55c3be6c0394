/*
 * cluster.h - the processes of an MPI job. Part of <mavuq/uq.h>.
 */
#ifndef MAVUQ_CLUSTER_H
#define MAVUQ_CLUSTER_H

#include "mavuq/mavuq.h"
#include "mavuq/study.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Every rank of a job started by mpirun runs the same script: each runs its
 * share of every ensemble's samples, and gathering gives every rank the
 * whole study. Without MPI (MAVUQ_MPI off), or without mpirun, a process is
 * rank 0 of 1. */

/* Start MPI (threads funneled: only the caller calls it), and finish it. */
MQ_API void mq_cluster_start(int *argc, char ***argv);
MQ_API void mq_cluster_stop(void);
/* Whether this process is a rank of an MPI job (started by a launcher,
 * MPI running), also of a job of one process: its standard output and
 * error then go through the launcher. */
MQ_API int mq_cluster_launched(void);
/* This process's rank, and the job's number of processes. */
MQ_API int mq_cluster_rank(void);
MQ_API int mq_cluster_size(void);
/* Stop every process of the job with status (after an error on one). */
MQ_API void mq_cluster_abort(int status);
/* The samples lo .. hi - 1 of n that rank runs of size: floor(n rank /
 * size) to floor(n (rank + 1) / size), the same split as shards. */
MQ_API void mq_cluster_range(int n, int rank, int size, int *lo, int *hi);
/* Make s whole on every rank, each holding the samples of its range (a
 * collective call: every rank calls it, in the same order). */
MQ_API mq_errcode mq_cluster_gather(mq_study *s, mq_error *err);
/* Whether flag is set on any rank (collective). */
MQ_API int mq_cluster_any(int flag);

#ifdef __cplusplus
}
#endif

#endif
