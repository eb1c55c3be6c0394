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
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cluster_agree.h"
#include "mavuq/engine.h"
#include "message.h"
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

/* What a rank is about to do, as the ranks compare it before an ensemble
 * and at the end: { step, its number, digest of the ensemble's text,
 * digest of its points }. */
enum { STEP_ENSEMBLE = 1, STEP_STOP = 2, STEP_WORDS = 4 };
static uint64_t ensembles; /* the ensembles this rank entered */

/* Every rank's record into all (size * STEP_WORDS words, MPI_Allgather's
 * new array, NULL when out of memory); the first rank whose record is not
 * rank 0's, or 0 when they agree. */
static int exchange(const uint64_t mine[STEP_WORDS], uint64_t **all)
{
    int size = mq_cluster_size();
    *all = malloc(sizeof(uint64_t) * STEP_WORDS * (size_t)size);
    uint64_t dummy[STEP_WORDS];
    MPI_Allgather(mine, STEP_WORDS, MPI_UINT64_T, *all ? *all : dummy, *all ? STEP_WORDS : 0,
                  MPI_UINT64_T, MPI_COMM_WORLD);
    for (int r = 1; *all && r < size; r++)
        if (memcmp(*all, *all + (size_t)r * STEP_WORDS, sizeof(uint64_t) * STEP_WORDS) != 0)
            return r;
    return 0;
}

void mq_cluster_stop(void)
{
    int finalized;
    MPI_Finalized(&finalized);
    if (started && !finalized && mq_cluster_size() > 1) {
        /* a rank still in an ensemble would wait for this one forever */
        uint64_t mine[STEP_WORDS] = { STEP_STOP, 0, 0, 0 }, *all;
        int r = exchange(mine, &all);
        for (int k = 0; all && r > 0 && k < mq_cluster_size(); k++)
            if (all[(size_t)k * STEP_WORDS] == STEP_ENSEMBLE) {
                fprintf(stderr, "mavuq: rank %d ended its script while rank %d entered its "
                        "ensemble %llu: every rank must run the same ensembles; stopping the "
                        "job\n", mq_cluster_rank(), k,
                        (unsigned long long)all[(size_t)k * STEP_WORDS + 1]);
                free(all);
                MPI_Abort(MPI_COMM_WORLD, 1);
            }
        free(all);
    }
    if (started && !finalized)
        MPI_Finalize();
    started = 0;
}

/* The text of every rank (each gives its own), gathered; NULL when out of
 * memory. *at gets each rank's offset. */
static char *gather_texts(const char *text, int *at)
{
    int size = mq_cluster_size(), len = (int)strlen(text) + 1, *lens = at + size;
    MPI_Allgather(&len, 1, MPI_INT, lens, 1, MPI_INT, MPI_COMM_WORLD);
    long total = 0;
    for (int r = 0; r < size; r++) {
        at[r] = (int)total;
        total += lens[r];
    }
    char *all = malloc((size_t)total);
    int ok = all != NULL, all_ok;
    MPI_Allreduce(&ok, &all_ok, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
    if (all_ok)
        MPI_Allgatherv(text, len, MPI_CHAR, all, lens, at, MPI_CHAR, MPI_COMM_WORLD);
    if (!all_ok) {
        free(all);
        return NULL;
    }
    return all;
}

mq_errcode mq_cluster_agree(const char *text, uint64_t points, mq_error *err)
{
    int size = mq_cluster_size();
    if (size == 1)
        return MQ_OK;
    uint64_t mine[STEP_WORDS] = { STEP_ENSEMBLE, ++ensembles,
                                  mq_digest(MQ_DIGEST_START, text, strlen(text)), points };
    uint64_t *all;
    int r = exchange(mine, &all);
    if (!all)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory to compare the ranks");
    const uint64_t *theirs = all + (size_t)r * STEP_WORDS;
    mq_errcode rc = MQ_OK;
    if (r == 0) {
        /* the ranks agree */
    } else if (theirs[0] == STEP_STOP || all[0] == STEP_STOP) {
        rc = mq_error_set(err, MQ_ERR_INVALID, "rank %d ended its script while rank %d entered "
                          "its ensemble %llu: every rank must run the same ensembles",
                          theirs[0] == STEP_STOP ? r : 0, theirs[0] == STEP_STOP ? 0 : r,
                          (unsigned long long)(theirs[0] == STEP_STOP ? all[1] : theirs[1]));
    } else if (theirs[1] != all[1]) {
        rc = mq_error_set(err, MQ_ERR_INVALID, "rank %d entered its ensemble %llu while rank 0 "
                          "entered its ensemble %llu: every rank must run the same ensembles",
                          r, (unsigned long long)theirs[1], (unsigned long long)all[1]);
    } else if (theirs[2] != all[2]) {
        int *at = malloc(sizeof(int) * 2 * (size_t)size);
        char *texts = at ? gather_texts(text, at) : NULL;
        char here[160] = "?", there[160] = "?";
        if (texts)
            mq_text_first_difference(texts, texts + at[r], here, there, sizeof here);
        rc = mq_error_set(err, MQ_ERR_INVALID, "the ranks run different ensembles: rank 0 "
                          "'%s', rank %d '%s'", here, r, there);
        free(texts);
        free(at);
    } else {
        rc = mq_error_set(err, MQ_ERR_INVALID, "rank %d runs other points than rank 0: another "
                          "design, sample count or seed", r);
    }
    free(all);
    return rc;
}

int mq_cluster_launched(void)
{
    return started;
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

int mq_cluster_launched(void)
{
    return 0;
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

mq_errcode mq_cluster_agree(const char *text, uint64_t points, mq_error *err)
{
    (void)text, (void)points, (void)err;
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
