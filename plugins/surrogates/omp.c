/*
 * omp.c - the sparse polynomial chaos surrogate whose terms come from
 * orthogonal matching pursuit: the candidate most correlated with the
 * least-squares residual joins, and the terms chosen so far are fitted
 * again. The step of the smallest corrected leave-one-out error is kept;
 * the rest (candidates, degree adaptivity, compressed trajectories) is in
 * sparse_pce.c and the files it names.
 */
#include "sparse_pce.h"

static const mq_selector selector = MQ_SELECT_OMP;

static const mq_component omp = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "omp", "1.0",
    "sparse polynomial chaos expansion: terms chosen by orthogonal matching pursuit,"
    " degree adaptive, trajectories by their SVD modes",
    { sparse_options, SP_OPTIONS, NULL, 0 },
    { .surrogate = &sparse_ops }, &selector,
};

MQ_PLUGIN(omp)
{
    return &omp;
}
