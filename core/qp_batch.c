/*
 * qp_batch.c - the solves of several QP solvers of one problem (the MPCs of
 * a batch of runs) at once.
 *
 * A solver that holds no active constraint and has not rotated J since its
 * last reset starts its solve at the unconstrained minimizer x = -J0 J0'g,
 * J0 = L^-T, and ends there when x is feasible: the common case of an MPC
 * whose constraints do not bind. Solvers made from the same H and C share
 * J0, so their lanes compute that minimizer and its feasibility test
 * together, value by value in lane vectors, with qp.c's operations in
 * qp.c's order: each lane's bits are its own solve's. A lane that needs
 * more (an active set, a violated constraint) is solved by mq_qp_solve
 * from where it started, which repeats the same first steps.
 */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "lanes.h"
#include "mavuq/qp.h"
#include "qp_state.h"

struct mq_qp_batch {
    mq_qp *qp[MQ_BATCH];
    int lanes;
    int zero_rows;   /* a row of C is 0: its bound is checked by mq_qp_solve */
    double *gl, *xl; /* one lane's g and x, n each */
    double *xs;      /* the lanes' x together, MQ_BATCH n */
};

/* Whether solvers a and b were made from the same H, C and settings. */
static int same_problem(const mq_qp *a, const mq_qp *b)
{
    size_t nn = (size_t)a->n * (size_t)a->n;
    if (a->n != b->n || a->m != b->m || a->set.max_iterations != b->set.max_iterations ||
        a->set.warm_start != b->set.warm_start ||
        memcmp(&a->set.tolerance, &b->set.tolerance, sizeof(double)) != 0)
        return 0;
    int nnz = a->nz_start[a->m];
    return nnz == b->nz_start[b->m] && memcmp(a->J0, b->J0, sizeof(double) * nn) == 0 &&
           memcmp(a->nz_start, b->nz_start, sizeof(int) * (size_t)(a->m + 1)) == 0 &&
           memcmp(a->nz_col, b->nz_col, sizeof(int) * (size_t)nnz) == 0 &&
           memcmp(a->nz_val, b->nz_val, sizeof(double) * (size_t)nnz) == 0 &&
           memcmp(a->norm, b->norm, sizeof(double) * (size_t)a->m) == 0;
}

mq_qp_batch *mq_qp_batch_new(mq_qp *const *qps, int lanes)
{
    if (lanes < 1 || lanes > MQ_BATCH)
        return NULL;
    for (int l = 1; l < lanes; l++)
        if (!same_problem(qps[0], qps[l]))
            return NULL;
    mq_qp_batch *b = calloc(1, sizeof *b);
    int n = qps[0]->n;
    if (!b || !(b->gl = malloc(sizeof(double) * (2 + MQ_BATCH) * (size_t)n))) {
        free(b);
        return NULL;
    }
    b->xl = b->gl + n;
    b->xs = b->xl + n;
    b->lanes = lanes;
    for (int l = 0; l < lanes; l++)
        b->qp[l] = qps[l];
    for (int i = 0; i < qps[0]->m; i++)
        b->zero_rows |= qps[0]->norm[i] == 0;
    return b;
}

void mq_qp_batch_free(mq_qp_batch *b)
{
    if (!b)
        return;
    free(b->gl);
    free(b);
}

/* x = -J0 J0'g of every lane, equality_solution of qp.c with no active
 * constraint: each J0'g by dot's four partial sums. J0 = L^-T is upper
 * triangular, and below the diagonal a term is 0 g_i or 0 w: with g and w
 * finite that is a zero, which leaves a sum that is not -0 (none here is)
 * as it was, so those terms are skipped; otherwise every term is taken. */
__attribute__((target_clones("avx2", "default")))
static void unconstrained(const mq_qp *qp, const double *g, double *x)
{
    int n = qp->n, finite_g = lanes_every_finite(g, n);
    lanes_v *X = (lanes_v *)x;
    const lanes_v *G = (const lanes_v *)g;
    for (int i = 0; i < n; i++)
        X[i] = (lanes_v){ 0 };
    for (int j = 0; j < n; j++) {
        const double *col = COL(qp->J0, n, j);
        int end = finite_g ? j + 1 : n; /* col[i] = 0 from j + 1 on */
        lanes_v s0 = { 0 }, s1 = { 0 }, s2 = { 0 }, s3 = { 0 };
        int i = 0;
        for (; i + 4 <= n && i < end; i += 4) {
            s0 += col[i] * G[i];
            s1 += col[i + 1] * G[i + 1];
            s2 += col[i + 2] * G[i + 2];
            s3 += col[i + 3] * G[i + 3];
        }
        for (; i < end; i++)
            s0 += col[i] * G[i];
        lanes_v w = (s0 + s1) + (s2 + s3);
        end = finite_g && lanes_every_finite((const double *)&w, 1) ? j + 1 : n;
        for (i = 0; i < end; i++)
            X[i] -= w * col[i];
    }
}

/* The lanes whose x violates a constraint, most_violated of qp.c with no
 * active constraint and no zero row: set where some row's scaled residual
 * is below -tolerance (1 + |x|inf), into bad[l]. */
__attribute__((target_clones("avx2", "default")))
static void violated(const mq_qp *qp, const double *const *d, const double *x, int *bad)
{
    const lanes_v *X = (const lanes_v *)x;
    const lanes_mask magnitude = (lanes_mask){ 0 } + INT64_MAX;
    lanes_v xmax = { 0 };
    for (int i = 0; i < qp->n; i++) {
        lanes_v a = (lanes_v)((lanes_mask)X[i] & magnitude);
        xmax = LANES_PICK(a > xmax, a, xmax); /* fmax: a NaN is skipped */
    }
    lanes_v tol = qp->set.tolerance * (1 + xmax);
    lanes_mask out = { 0 };
    for (int i = 0; i < qp->m; i++) {
        lanes_v s = { 0 }, b;
        for (int k = qp->nz_start[i]; k < qp->nz_start[i + 1]; k++)
            s += qp->nz_val[k] * X[qp->nz_col[k]];
        for (int l = 0; l < MQ_BATCH; l++)
            b[l] = -d[l][i];
        out |= (s - b) / qp->norm[i] < -tol;
    }
    for (int l = 0; l < MQ_BATCH; l++)
        bad[l] = out[l] != 0;
}

/* mq_qp_solve of lane l alone, through the batch's scratch. */
static mq_qp_status solve_lane(mq_qp_batch *b, int l, const double *g, const double *d,
                               double *x)
{
    int n = b->qp[l]->n;
    for (int i = 0; i < n; i++)
        b->gl[i] = g[i * MQ_BATCH + l];
    mq_qp_status st = mq_qp_solve(b->qp[l], b->gl, d, b->xl, NULL);
    for (int i = 0; i < n; i++)
        x[i * MQ_BATCH + l] = b->xl[i];
    return st;
}

void mq_qp_batch_solve(mq_qp_batch *b, const int *solve, const double *g,
                       const double *const *d, double *x, mq_qp_status *status)
{
    mq_qp *first = b->qp[0];
    int n = first->n, together = 0, at_once[MQ_BATCH], bad[MQ_BATCH] = { 0 }, f = -1;
    for (int l = 0; l < MQ_BATCH; l++) {
        at_once[l] = l < b->lanes && solve[l] && !b->zero_rows && b->qp[l]->q == 0 &&
                     b->qp[l]->pristine;
        together += at_once[l];
        if (at_once[l] && f < 0)
            f = l;
    }
    if (together > 1) {
        const double *dl[MQ_BATCH];
        for (int l = 0; l < MQ_BATCH; l++)
            dl[l] = d[at_once[l] ? l : f]; /* lanes apart: any bounds, ignored */
        unconstrained(first, g, b->xs);
        violated(first, dl, b->xs, bad);
        for (int l = 0; l < MQ_BATCH; l++) {
            if (!at_once[l] || bad[l])
                continue;
            mq_qp *qp = b->qp[l];
            for (int i = 0; i < qp->m; i++)
                qp->b[i] = -d[l][i];
            qp->iterations = 0;
            for (int i = 0; i < n; i++)
                x[i * MQ_BATCH + l] = b->xs[i * MQ_BATCH + l];
            status[l] = MQ_QP_SOLVED;
        }
    }
    for (int l = 0; l < b->lanes; l++)
        if (solve[l] && (together <= 1 || !at_once[l] || bad[l]))
            status[l] = solve_lane(b, l, g, d[l], x);
}
