/*
 * qp_state.h - what a QP solver (qp.c) holds between solves, shared with
 * its batches (qp_batch.c); core-private. The method's terms are qp.c's.
 */
#ifndef MQ_QP_STATE_H
#define MQ_QP_STATE_H

#include "mavuq/plugin.h"

struct mq_qp {
    int n, m;
    mq_qp_settings set;
    double *J0;     /* L^-T, column-major n x n */
    double *J;      /* current J, column-major */
    double *R;      /* upper triangle, column-major n x n, q x q used */
    int *nz_start;  /* normal n_i = -C_i by its nonzeros: nz_col, nz_val[nz_start[i] ..
                       nz_start[i+1]) (MPC constraints are sparse) */
    int *nz_col;
    double *nz_val;
    double *norm;   /* |C_i| */
    double *b;      /* -d */
    int *active;    /* the q active constraints, in R's column order */
    char *is_active;
    double *u;      /* their multipliers; u[q] is the one being added */
    double *dv, *z, *r, *w;
    int q, iterations;
    int pristine;   /* J is J0: no rotation since the last reset */
};

/* Column j of the column-major matrix M with n rows. */
#define COL(M, n, j) ((M) + (size_t)(j) * (size_t)(n))

#endif
