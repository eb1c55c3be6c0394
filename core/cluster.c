/*
 * cluster.c - the processes of one MPI job running the same script: each
 * rank runs its share of every ensemble's samples, and the shares are
 * gathered so that every rank holds the whole study, the one a single
 * process makes (each sample runs with its own random stream, stored at its
 * index). Only the calling thread calls MPI (MPI_THREAD_FUNNELED): the
 * ensemble's worker threads never do.
 *
 * Built without MPI (MAVUQ_MPI off), or started without a launcher (mpirun,
 * srun), a process is rank 0 of 1, MPI is not started, and gathering is a
 * no-op.
 */
#include <stdlib.h>
#include <string.h>

#include "mavuq/uq.h"
#include "study_row.h"

#ifdef MQ_WITH_MPI
#include <mpi.h>

static int started; /* this process called MPI_Init_thread */

/* Whether a launcher (mpirun, srun) started this process as a rank: a
 * process started otherwise runs alone, without MPI, so that it can start
 * mpirun itself. */
static int launched(void)
{
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_SIZE");
}

void mq_cluster_start(int *argc, char ***argv)
{
    int provided, already;
    MPI_Initialized(&already);
    if (!already && launched() &&
        MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) == MPI_SUCCESS)
        started = 1;
}

void mq_cluster_stop(void)
{
    int finalized;
    MPI_Finalized(&finalized);
    if (started && !finalized)
        MPI_Finalize();
    started = 0;
}

int mq_cluster_rank(void)
{
    int rank = 0;
    if (started)
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    return rank;
}

int mq_cluster_size(void)
{
    int size = 1;
    if (started)
        MPI_Comm_size(MPI_COMM_WORLD, &size);
    return size;
}

void mq_cluster_abort(int status)
{
    if (started)
        MPI_Abort(MPI_COMM_WORLD, status);
}

/* Every rank's count of values (counts) and their displacements. */
static void gather_counts(int mine, int *counts, int *displs, int size)
{
    MPI_Allgather(&mine, 1, MPI_INT, counts, 1, MPI_INT, MPI_COMM_WORLD);
    for (int r = 0, at = 0; r < size; r++) {
        displs[r] = at;
        at += counts[r];
    }
}

mq_errcode mq_cluster_gather(mq_study *s, mq_error *err)
{
    int size = mq_cluster_size(), rank = mq_cluster_rank();
    if (size == 1)
        return MQ_OK;
    if (mq_study_need_samples(s, "gather", err) != MQ_OK) /* the same on every rank */
        return MQ_ERR_INVALID;
    int n = mq_study_samples(s), nout = mq_study_outputs(s);
    int shape[2] = { n, nout }, low[2], high[2];
    MPI_Allreduce(shape, low, 2, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    MPI_Allreduce(shape, high, 2, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (low[0] != high[0] || low[1] != high[1])
        return mq_error_set(err, MQ_ERR_INVALID, "the ranks' studies differ: %d to %d samples "
                            "of %d to %d outputs", low[0], high[0], low[1], high[1]);
    int lo, hi;
    mq_cluster_range(n, rank, size, &lo, &hi);
    int mine = hi - lo;
    /* the reasons of this rank's failures, one after the other */
    size_t text = 1, at = 0;
    for (int i = lo; i < hi; i++)
        if (mq_study_state(s, i) < 0)
            text += strlen(mq_study_reason(s, i)) + 1;
    char *reasons = malloc(text);
    int *counts = malloc(sizeof(int) * 2 * (size_t)size), *displs = counts + size;
    signed char *state = malloc((size_t)(n > 0 ? n : 1));
    int ok = reasons && counts && state, all_ok;
    MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    mq_errcode rc = MQ_OK;
    if (!all_ok) {
        rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory to gather the ranks' samples");
    } else {
        for (int i = lo; i < hi; i++) {
            state[i] = (signed char)mq_study_state(s, i);
            if (state[i] < 0) {
                size_t len = strlen(mq_study_reason(s, i)) + 1;
                memcpy(reasons + at, mq_study_reason(s, i), len);
                at += len;
            }
        }
        /* the states, and every rank's rows straight into the study's (each
         * rank's are in place already; a row is one datatype, so that the
         * counts stay small) */
        gather_counts(mine, counts, displs, size);
        MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, state, counts, displs,
                       MPI_SIGNED_CHAR, MPI_COMM_WORLD);
        if (nout > 0) {
            MPI_Datatype row;
            MPI_Type_contiguous(nout, MPI_DOUBLE, &row);
            MPI_Type_commit(&row);
            MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, mq_study_row(s, 0), counts,
                           displs, row, MPI_COMM_WORLD);
            MPI_Type_free(&row);
        }
        /* then the reasons */
        long total_text = 0;
        gather_counts((int)at, counts, displs, size);
        for (int r = 0; r < size; r++)
            total_text += counts[r];
        char *all_reasons = malloc((size_t)total_text + 1);
        ok = all_reasons != NULL;
        MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
        if (!all_ok) {
            rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory to gather the ranks' samples");
        } else {
            MPI_Allgatherv(reasons, (int)at, MPI_CHAR, all_reasons, counts, displs, MPI_CHAR,
                           MPI_COMM_WORLD);
            const char *why = all_reasons;
            for (int i = 0; i < n; i++) {
                int local = i >= lo && i < hi;
                if (state[i] == 1 && !local)
                    mq_study_row_done(s, i);
                else if (state[i] < 0 && !local)
                    mq_study_fail(s, i, why);
                why += state[i] < 0 ? strlen(why) + 1 : 0;
            }
        }
        free(all_reasons);
    }
    free(state);
    free(reasons);
    free(counts);
    return rc;
}

int mq_cluster_any(int flag)
{
    int any = flag;
    if (started)
        MPI_Allreduce(&flag, &any, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return any;
}

#else /* without MPI: one process */

void mq_cluster_start(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
}

void mq_cluster_stop(void)
{
}

int mq_cluster_rank(void)
{
    return 0;
}

int mq_cluster_size(void)
{
    return 1;
}

void mq_cluster_abort(int status)
{
    (void)status;
}

mq_errcode mq_cluster_gather(mq_study *s, mq_error *err)
{
    (void)s;
    (void)err;
    return MQ_OK;
}

int mq_cluster_any(int flag)
{
    return flag;
}

#endif

void mq_cluster_range(int n, int rank, int size, int *lo, int *hi)
{
    *lo = (int)((long long)n * rank / size);
    *hi = (int)((long long)n * (rank + 1) / size);
}
