/*
 * lars.c - the sparse polynomial chaos surrogate whose terms come from least
 * angle regression (Efron et al. 2004): the candidate most correlated with
 * the residual joins, the fit moving along the direction equally correlated
 * with every active term; each step refitted by least squares (hybrid LARS,
 * Blatman and Sudret 2011). The step of the smallest corrected leave-one-out
 * error is kept; the rest (candidates, degree adaptivity, compressed
 * trajectories) is in sparse_pce.c and the files it names.
 */
#include "sparse_pce.h"

static const mq_selector selector = MQ_SELECT_LARS;

static const mq_component lars = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "lars", "1.0",
    "sparse polynomial chaos expansion: terms chosen by least angle regression (hybrid),"
    " degree adaptive, trajectories by their SVD modes",
    { sparse_options, SP_OPTIONS, NULL, 0 },
    { .surrogate = &sparse_ops }, &selector,
};

MQ_PLUGIN(lars)
{
    return &lars;
}
