/*
 * qp.c - the dual active-set method of Goldfarb and Idnani (Math. Prog. 27,
 * 1983) for min 1/2 x'Hx + g'x s.t. Cx <= d.
 *
 * In the method's terms the constraints are n_i'x >= b_i with n_i = -C_i and
 * b_i = -d_i. With H = L L', the matrix J = L^-T Q and the upper-triangular R
 * satisfy J'N_A = [R; 0] for the normals N_A of the active set A; J1, J2 are
 * J's first q and last n - q columns. Adding or dropping a constraint
 * updates J and R by Givens rotations. J and R depend on H and on which
 * constraints are active, not on g or d, so the next solve can start from
 * the last active set without refactorizing anything.
 */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/qp.h"
#include "qp_state.h"

mq_qp_settings mq_qp_settings_default(int n, int m)
{
    mq_qp_settings s = { 10 * (n + m), 1e-12, 1 };
    return s;
}

void mq_qp_free(mq_qp *qp)
{
    if (!qp)
        return;
    free(qp->J0);
    free(qp->J);
    free(qp->R);
    free(qp->nz_start);
    free(qp->nz_col);
    free(qp->nz_val);
    free(qp->norm);
    free(qp->b);
    free(qp->active);
    free(qp->is_active);
    free(qp->u);
    free(qp->dv);
    free(qp->z);
    free(qp->r);
    free(qp->w);
    free(qp);
}

static void set_msg(char *errmsg, int errlen, const char *msg)
{
    if (errmsg && errlen > 0)
        snprintf(errmsg, (size_t)errlen, "%s", msg);
}

mq_qp *mq_qp_new(int n, int m, const double *H, const double *C,
                 const mq_qp_settings *settings, char *errmsg, int errlen)
{
    if (n < 1 || m < 0) {
        set_msg(errmsg, errlen, "qp: expected n >= 1 variables and m >= 0 constraints");
        return NULL;
    }
    mq_qp *qp = calloc(1, sizeof *qp);
    size_t nn = (size_t)n * (size_t)n, mm = (size_t)(m > 0 ? m : 1);
    if (qp) {
        qp->n = n;
        qp->m = m;
        qp->set = settings ? *settings : mq_qp_settings_default(n, m);
        qp->J0 = malloc(sizeof(double) * nn);
        qp->J = malloc(sizeof(double) * nn);
        qp->R = calloc(nn, sizeof(double));
        qp->nz_start = malloc(sizeof(int) * (mm + 1));
        qp->nz_col = malloc(sizeof(int) * mm * (size_t)n);
        qp->nz_val = malloc(sizeof(double) * mm * (size_t)n);
        qp->norm = malloc(sizeof(double) * mm);
        qp->b = malloc(sizeof(double) * mm);
        qp->active = malloc(sizeof(int) * (size_t)n);
        qp->is_active = calloc(mm, 1);
        qp->u = malloc(sizeof(double) * (size_t)(n + 1));
        qp->dv = malloc(sizeof(double) * (size_t)n);
        qp->z = malloc(sizeof(double) * (size_t)n);
        qp->r = malloc(sizeof(double) * (size_t)n);
        qp->w = malloc(sizeof(double) * (size_t)n);
    }
    if (!qp || !qp->J0 || !qp->J || !qp->R || !qp->nz_start || !qp->nz_col ||
        !qp->nz_val || !qp->norm || !qp->b || !qp->active ||
        !qp->is_active || !qp->u || !qp->dv || !qp->z || !qp->r || !qp->w) {
        mq_qp_free(qp);
        set_msg(errmsg, errlen, "qp: out of memory");
        return NULL;
    }
    /* L (lower) then L^-1; read row-major L^-1 as column-major, it is L^-T */
    memcpy(qp->J0, H, sizeof(double) * nn);
    if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', n, qp->J0, n) != 0 ||
        LAPACKE_dtrtri(LAPACK_ROW_MAJOR, 'L', 'N', n, qp->J0, n) != 0) {
        mq_qp_free(qp);
        set_msg(errmsg, errlen, "qp: H is not positive definite");
        return NULL;
    }
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            qp->J0[(size_t)i * (size_t)n + (size_t)j] = 0;
    int nnz = 0;
    for (int i = 0; i < m; i++) {
        double s = 0;
        qp->nz_start[i] = nnz;
        for (int j = 0; j < n; j++) {
            double c = C[(size_t)i * (size_t)n + (size_t)j];
            s += c * c;
            if (c != 0) {
                qp->nz_col[nnz] = j;
                qp->nz_val[nnz++] = -c;
            }
        }
        qp->norm[i] = sqrt(s);
    }
    qp->nz_start[m] = nnz;
    mq_qp_reset(qp);
    return qp;
}

void mq_qp_reset(mq_qp *qp)
{
    memcpy(qp->J, qp->J0, sizeof(double) * (size_t)qp->n * (size_t)qp->n);
    qp->pristine = 1;
    for (int i = 0; i < qp->q; i++)
        qp->is_active[qp->active[i]] = 0;
    qp->q = 0;
}

int mq_qp_iterations(const mq_qp *qp)
{
    return qp->iterations;
}

int mq_qp_active_count(const mq_qp *qp)
{
    return qp->q;
}

/* ---- linear algebra on J and R ---------------------------------------- */

/* a'b, with four partial sums so the additions do not wait on each other */
static double dot(const double *a, const double *b, int n)
{
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
    int i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += a[i] * b[i];
        s1 += a[i + 1] * b[i + 1];
        s2 += a[i + 2] * b[i + 2];
        s3 += a[i + 3] * b[i + 3];
    }
    for (; i < n; i++)
        s0 += a[i] * b[i];
    return (s0 + s1) + (s2 + s3);
}

/* n_i'x over the nonzeros of normal i */
static double normal_dot(const mq_qp *qp, int i, const double *x)
{
    double s = 0;
    for (int k = qp->nz_start[i]; k < qp->nz_start[i + 1]; k++)
        s += qp->nz_val[k] * x[qp->nz_col[k]];
    return s;
}

/* A rotation (c, s) with c a + s b = h, -s a + c b = 0. */
static void givens(double a, double b, double *c, double *s, double *h)
{
    *h = hypot(a, b);
    *c = a / *h;
    *s = b / *h;
}

/* Columns a, b of J <- (c a + s b, -s a + c b). */
static void rotate_columns(double *J, int n, int a, int b, double c, double s)
{
    double *x = COL(J, n, a), *y = COL(J, n, b);
    for (int i = 0; i < n; i++) {
        double xi = x[i], yi = y[i];
        x[i] = c * xi + s * yi;
        y[i] = -s * xi + c * yi;
    }
}

/* dv = J' n_p, over the nonzeros of n_p */
static void project_normal(mq_qp *qp, int p)
{
    int n = qp->n;
    for (int j = 0; j < n; j++) {
        const double *col = COL(qp->J, n, j);
        double s = 0;
        for (int k = qp->nz_start[p]; k < qp->nz_start[p + 1]; k++)
            s += qp->nz_val[k] * col[qp->nz_col[k]];
        qp->dv[j] = s;
    }
}

/* Primal direction z = J2 dv2 and dual direction r = R^-1 dv1. */
static void step_directions(mq_qp *qp)
{
    int n = qp->n, q = qp->q;
    memset(qp->z, 0, sizeof(double) * (size_t)n);
    for (int j = q; j < n; j++) {
        const double *col = COL(qp->J, n, j);
        double dj = qp->dv[j];
        for (int i = 0; i < n; i++)
            qp->z[i] += dj * col[i];
    }
    for (int i = q - 1; i >= 0; i--) {
        double s = qp->dv[i];
        for (int j = i + 1; j < q; j++)
            s -= COL(qp->R, n, j)[i] * qp->r[j];
        qp->r[i] = s / COL(qp->R, n, i)[i];
    }
}

/* Add constraint p (dv = J' n_p): rotate dv's tail into dv[q], R gains a
 * column. */
static void add_constraint(mq_qp *qp, int p)
{
    int n = qp->n, q = qp->q;
    qp->pristine = 0;
    for (int j = n - 1; j > q; j--) {
        if (qp->dv[j] == 0)
            continue;
        double c, s, h;
        givens(qp->dv[j - 1], qp->dv[j], &c, &s, &h);
        rotate_columns(qp->J, n, j - 1, j, c, s);
        qp->dv[j - 1] = h;
        qp->dv[j] = 0;
    }
    memcpy(COL(qp->R, n, q), qp->dv, sizeof(double) * (size_t)(q + 1));
    qp->active[q] = p;
    qp->is_active[p] = 1;
    qp->q = q + 1;
}

/* Drop the k-th active constraint; `extra` multipliers after the active
 * ones (u[q .. q+extra-1]) move down with them. */
static void drop_constraint(mq_qp *qp, int k, int extra)
{
    int n = qp->n, q = qp->q;
    qp->pristine = 0;
    qp->is_active[qp->active[k]] = 0;
    for (int j = k; j < q - 1; j++) {
        memcpy(COL(qp->R, n, j), COL(qp->R, n, j + 1), sizeof(double) * (size_t)(j + 2));
        qp->active[j] = qp->active[j + 1];
    }
    memmove(qp->u + k, qp->u + k + 1, sizeof(double) * (size_t)(q - 1 - k + extra));
    /* R is now upper Hessenberg from column k on: restore the triangle */
    for (int j = k; j < q - 1; j++) {
        double c, s, h, *Rj = COL(qp->R, n, j);
        givens(Rj[j], Rj[j + 1], &c, &s, &h);
        Rj[j] = h;
        Rj[j + 1] = 0;
        for (int col = j + 1; col < q - 1; col++) {
            double *Rc = COL(qp->R, n, col), a = Rc[j], b = Rc[j + 1];
            Rc[j] = c * a + s * b;
            Rc[j + 1] = -s * a + c * b;
        }
        rotate_columns(qp->J, n, j, j + 1, c, s);
    }
    qp->q = q - 1;
}

/* The minimizer x of the problem with the active constraints as equalities,
 * and their multipliers u:
 *   x = -J2 J2'g + J1 R^-T b_A,  u = R^-1 (J1'g + R^-T b_A). */
static void equality_solution(mq_qp *qp, const double *g, double *x)
{
    int n = qp->n, q = qp->q;
    double *y = qp->w;
    memset(x, 0, sizeof(double) * (size_t)n);
    for (int j = q; j < n; j++) {
        const double *col = COL(qp->J, n, j);
        double wj = dot(col, g, n);
        for (int i = 0; i < n; i++)
            x[i] -= wj * col[i];
    }
    for (int i = 0; i < q; i++) {
        double s = qp->b[qp->active[i]];
        for (int j = 0; j < i; j++)
            s -= COL(qp->R, n, i)[j] * y[j];
        y[i] = s / COL(qp->R, n, i)[i];
    }
    for (int j = 0; j < q; j++) {
        const double *col = COL(qp->J, n, j);
        for (int i = 0; i < n; i++)
            x[i] += y[j] * col[i];
        qp->r[j] = dot(col, g, n) + y[j];
    }
    for (int i = q - 1; i >= 0; i--) {
        double s = qp->r[i];
        for (int j = i + 1; j < q; j++)
            s -= COL(qp->R, n, j)[i] * qp->u[j];
        qp->u[i] = s / COL(qp->R, n, i)[i];
    }
}

/* ---- the solve --------------------------------------------------------- */

/* The most violated inactive constraint at x, or -1 when x is feasible. */
static int most_violated(const mq_qp *qp, const double *x)
{
    double xmax = 0;
    for (int i = 0; i < qp->n; i++)
        xmax = fmax(xmax, fabs(x[i]));
    double tol = qp->set.tolerance * (1 + xmax);
    int p = -1;
    double worst = 0;
    for (int i = 0; i < qp->m; i++) {
        if (qp->is_active[i] || qp->norm[i] == 0)
            continue;
        double s = (normal_dot(qp, i, x) - qp->b[i]) / qp->norm[i];
        if (s < -tol && s < worst) {
            worst = s;
            p = i;
        }
    }
    return p;
}

/* Start from the previous active set: solve with it as equalities and
 * drop constraints whose multipliers are negative. */
static int warm_start(mq_qp *qp, const double *g, double *x)
{
    int changes = 0;
    for (;;) {
        equality_solution(qp, g, x);
        int k = -1;
        for (int i = 0; i < qp->q; i++)
            if (qp->u[i] < 0 && (k < 0 || qp->u[i] < qp->u[k]))
                k = i;
        if (k < 0)
            return changes;
        drop_constraint(qp, k, 0);
        changes++;
    }
}

/* Make constraint p active (it is violated at x): steps in the primal and
 * dual spaces, dropping blocking constraints, until p holds with equality.
 * Returns 0, or 1 when the problem is infeasible. */
static int enforce(mq_qp *qp, int p, double *x)
{
    int n = qp->n;
    qp->u[qp->q] = 0;
    for (;;) {
        project_normal(qp, p);
        step_directions(qp);
        int q = qp->q, k = -1;
        double t1 = INFINITY, t2 = INFINITY;
        for (int j = 0; j < q; j++)
            if (qp->r[j] > 0 && qp->u[j] / qp->r[j] < t1) {
                t1 = qp->u[j] / qp->r[j];
                k = j;
            }
        /* z'n_p = |dv2|^2: zero when n_p depends on the active normals */
        double zn = normal_dot(qp, p, qp->z);
        if (zn > 1e-20 * dot(qp->dv, qp->dv, n))
            t2 = -(normal_dot(qp, p, x) - qp->b[p]) / zn;
        if (isinf(t1) && isinf(t2))
            return 1;
        double t = fmin(t1, t2);
        for (int j = 0; j < q; j++)
            qp->u[j] -= t * qp->r[j];
        qp->u[q] += t;
        qp->iterations++;
        if (isfinite(t2)) {
            for (int i = 0; i < n; i++)
                x[i] += t * qp->z[i];
        }
        if (t == t2) {
            add_constraint(qp, p);
            return 0;
        }
        drop_constraint(qp, k, 1);
        if (qp->iterations > qp->set.max_iterations)
            return 0;
    }
}

mq_qp_status mq_qp_solve(mq_qp *qp, const double *g, const double *d, double *x,
                         double *lambda)
{
    for (int i = 0; i < qp->m; i++) {
        qp->b[i] = -d[i];
        if (qp->norm[i] == 0 && d[i] < 0) { /* 0 <= d[i] < 0 */
            mq_qp_reset(qp);
            return MQ_QP_INFEASIBLE;
        }
    }
    if (!qp->set.warm_start)
        mq_qp_reset(qp);
    qp->iterations = warm_start(qp, g, x);
    mq_qp_status status = MQ_QP_SOLVED;
    int p;
    while ((p = most_violated(qp, x)) >= 0) {
        if (qp->iterations > qp->set.max_iterations) {
            status = MQ_QP_ITERATION_LIMIT;
            break;
        }
        if (enforce(qp, p, x)) {
            status = MQ_QP_INFEASIBLE;
            break;
        }
    }
    if (lambda) {
        memset(lambda, 0, sizeof(double) * (size_t)qp->m);
        for (int i = 0; i < qp->q && status == MQ_QP_SOLVED; i++)
            lambda[qp->active[i]] = qp->u[i];
    }
    if (status != MQ_QP_SOLVED)
        mq_qp_reset(qp);
    return status;
}
