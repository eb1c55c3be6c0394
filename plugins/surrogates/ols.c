/*
 * ols.c - the sparse polynomial chaos surrogate whose terms come from
 * ordinary least squares on every candidate term: no choice of terms, the
 * degree alone chosen by the corrected leave-one-out error. The step of the
 * smallest corrected leave-one-out error is kept; the rest (candidates,
 * degree adaptivity, compressed trajectories) is in sparse_pce.c and the
 * files it names.
 */
#include "sparse_pce.h"

static const mq_selector selector = MQ_SELECT_ALL;

static const mq_component ols = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "ols", "1.0",
    "polynomial chaos expansion by least squares on every candidate,"
    " degree adaptive, trajectories by their SVD modes",
    { sparse_options, SP_OPTIONS, NULL, 0 },
    { .surrogate = &sparse_ops }, &selector,
};

MQ_PLUGIN(ols)
{
    return &ols;
}
