/*
 * sparse.c - sparse regression over a candidate basis: least angle
 * regression (LARS, Efron et al. 2004) and orthogonal matching pursuit
 * (OMP) choose terms one by one; every step of the path is refitted by
 * ordinary least squares on its terms ("hybrid LARS", Blatman and Sudret
 * 2011), and the step kept is the one with the smallest corrected
 * leave-one-out error (Chapelle et al. 2002).
 *
 * The least squares of the path are one QR factorisation that grows by a
 * column per step: Gram-Schmidt, repeated when it cancels (twice is
 * enough, Giraud et al. 2005), appends
 * the new term to Q (n x k, orthonormal columns) and R; the coefficients
 * Q'y, the residual y - Q Q'y and the leverages h_i = |row i of Q|^2 are
 * updated by the new column alone. The normal equations are never formed
 * and nothing is factored again.
 *
 * The constant (column 0) is in every model. LARS moves along the
 * candidates centred and scaled to unit norm; its equiangular direction
 * comes from the same R: the block of R without the constant is the R of
 * the centred active columns.
 *
 * Corrected leave-one-out error of a step with K terms (the constant
 * included) on N samples:
 *     loo = mean_i (e_i / (1 - h_i))^2 / var(y) * N / (N - K) * (1 + tr((A'A)^-1))
 * e the least-squares residuals, var the population variance of y, A the
 * N x K matrix of the step's columns; tr((A'A)^-1) = |R^-1|_F^2 is updated
 * per step. The path stops when its best error has not fallen for
 * max(MIN_PATIENCE, 10% of the longest path) steps, when the residual
 * vanishes, or at K = min(candidates + 1, N / 2) terms (N - 1 below
 * N = 4): past N / 2
 * the correction is above 3 and climbing (N / (N - K) alone doubles), and
 * the error no longer ranks the steps: on the borehole function OMP kept
 * K = N - 2 terms whose corrected error was 1e-4 of their error on new
 * points (the terms were chosen on the same samples). A step that cannot
 * leave every sample out (K = N, or a leverage of 1) has no error (NAN):
 * it is never kept, but the last step of MQ_SELECT_ALL, which then reports
 * NAN.
 *
 * Values y that do not vary but for rounding (rounding.h) are their
 * constant: the constant term alone, its error 0.
 *
 * Cross-validation along the path (mq_sparse_select_path): the path of a
 * fold's design predicts the fold's held-out rows at each of its steps,
 * so that the error of every number of terms is known from one path per
 * fold, and a selection can then keep a given number of terms.
 */
#include <cblas.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/uq.h"
#include "rounding.h"

/* Steps without a better error before a path stops, at least. */
enum { MIN_PATIENCE = 10 };
/* A new column whose part orthogonal to the model is this small, relative
 * to its centred norm, adds nothing: it is dropped from the candidates. */
static const double DEPENDENT = 1e-10;
/* A residual this small relative to the centred data is an exact fit. */
static const double EXACT = 1e-13;
/* A projection that leaves less than this share of a column's norm is
 * repeated. */
static const double REPEAT = 0.5;
/* A leverage this close to 1 leaves the fit without its sample undetermined. */
static const double LEVERAGE_GAP = 1e-10;

struct mq_sparse {
    int n, P;
    double *A;      /* n x P raw columns, column-major */
    double *X;      /* n x P centred columns of unit norm (column 0 zero) */
    double *norm;   /* P centred norms */
};

#define COL(M, rows, j) ((M) + (size_t)(j) * (size_t)(rows))

void mq_sparse_free(mq_sparse *s)
{
    if (!s)
        return;
    free(s->A);
    free(s->X);
    free(s->norm);
    free(s);
}

mq_sparse *mq_sparse_new(int n, int P, const double *A, mq_error *err)
{
    if (n < 2 || P < 1 || !A) {
        mq_error_set(err, MQ_ERR_INVALID, "samples: expected a design matrix of at least 2 "
                     "samples and 1 term, got %d x %d", n, P);
        return NULL;
    }
    for (int i = 0; i < n; i++)
        if (A[i] != 1) {
            mq_error_set(err, MQ_ERR_INVALID, "terms: expected the constant 1 as term 1, got "
                         "%g at sample %d", A[i], i + 1);
            return NULL;
        }
    mq_sparse *s = calloc(1, sizeof *s);
    size_t size = (size_t)n * (size_t)P;
    if (s) {
        s->A = malloc(sizeof(double) * size);
        s->X = malloc(sizeof(double) * size);
        s->norm = malloc(sizeof(double) * (size_t)P);
    }
    if (!s || !s->A || !s->X || !s->norm) {
        mq_sparse_free(s);
        mq_error_set(err, MQ_ERR_NOMEM, "samples: out of memory for a design matrix of %d x %d",
                     n, P);
        return NULL;
    }
    s->n = n;
    s->P = P;
    memcpy(s->A, A, sizeof(double) * size);
    for (int j = 0; j < P; j++) {
        const double *a = COL(A, n, j);
        double *x = COL(s->X, n, j), mean = 0, sq = 0;
        for (int i = 0; i < n; i++)
            mean += a[i];
        mean /= n;
        for (int i = 0; i < n; i++) {
            x[i] = a[i] - mean;
            sq += x[i] * x[i];
        }
        s->norm[j] = j == 0 ? 0 : sqrt(sq);
        for (int i = 0; i < n; i++)
            x[i] = s->norm[j] > 0 ? x[i] / s->norm[j] : 0;
    }
    return s;
}

/* ---- the growing least-squares model ---------------------------------- */

/* The model of a path: k columns so far, Q and R, the residual e of y,
 * the leverages h and Q'y, and per step its corrected error. */
typedef struct {
    int n, room;
    double *Q;     /* n x room */
    double *R;     /* room x room, upper triangle */
    double *qy;    /* room: Q'y */
    double *e;     /* n: y - Q Q'y */
    double *h;     /* n */
    double *work;  /* room */
    double *loo;   /* room: the corrected error with k + 1 terms at loo[k] */
    double *trace; /* room: |R^-1|_F^2 with k + 1 terms */
    int *col;      /* room: the columns in order of entry */
    int k;
    double var;    /* population variance of y */
} model;

static void model_free(model *m)
{
    free(m->Q);
    free(m->R);
    free(m->qy);
    free(m->e);
    free(m->h);
    free(m->work);
    free(m->loo);
    free(m->trace);
    free(m->col);
}

static int model_init(model *m, int n, int room, const double *y)
{
    memset(m, 0, sizeof *m);
    m->n = n;
    m->room = room;
    m->Q = malloc(sizeof(double) * (size_t)n * (size_t)room);
    m->R = calloc((size_t)room * (size_t)room, sizeof(double));
    m->qy = malloc(sizeof(double) * (size_t)room);
    m->e = malloc(sizeof(double) * (size_t)n);
    m->h = calloc((size_t)n, sizeof(double));
    m->work = malloc(sizeof(double) * (size_t)room);
    m->loo = malloc(sizeof(double) * (size_t)room);
    m->trace = malloc(sizeof(double) * (size_t)room);
    m->col = malloc(sizeof(int) * (size_t)room);
    if (!m->Q || !m->R || !m->qy || !m->e || !m->h || !m->work || !m->loo || !m->trace ||
        !m->col) {
        model_free(m);
        return -1;
    }
    memcpy(m->e, y, sizeof(double) * (size_t)n);
    double mean = 0;
    for (int i = 0; i < n; i++)
        mean += y[i];
    mean /= n;
    for (int i = 0; i < n; i++)
        m->var += (y[i] - mean) * (y[i] - mean);
    /* no rounding error makes a constant vary */
    m->var = mq_values_agree(n, y) ? 0 : m->var / n;
    return 0;
}

/* The corrected leave-one-out error of the current model; NAN when a
 * sample cannot be left out. */
static double model_loo(const model *m)
{
    int n = m->n, K = m->k;
    if (!(m->var > 0))
        return 0;
    if (K >= n)
        return NAN;
    double sum = 0;
    for (int i = 0; i < n; i++) {
        double gap = 1 - m->h[i];
        if (gap < LEVERAGE_GAP)
            return NAN;
        double r = m->e[i] / gap;
        sum += r * r;
    }
    return sum / n / m->var * n / (n - K) * (1 + m->trace[K - 1]);
}

/* Append column a (n values) as column `col`: 0, or -1 when it depends on
 * the model's columns (its orthogonal part below DEPENDENT * scale). The
 * projection out of Q is repeated when it removed more than half of the
 * column's norm (Daniel, Gragg, Kaufman and Stewart 1976): once is then
 * not enough for orthogonality to working precision, twice is. */
static int model_append(model *m, const double *a, int col, double scale)
{
    int n = m->n, k = m->k;
    double *q = COL(m->Q, n, k), *r = COL(m->R, m->room, k);
    memcpy(q, a, sizeof(double) * (size_t)n);
    memset(r, 0, sizeof(double) * (size_t)(k + 1));
    double before = cblas_dnrm2(n, q, 1), rho = before;
    for (int pass = 0; pass < 2 && k > 0 && (pass == 0 || rho <= REPEAT * before); pass++) {
        cblas_dgemv(CblasColMajor, CblasTrans, n, k, 1.0, m->Q, n, q, 1, 0.0, m->work, 1);
        cblas_dgemv(CblasColMajor, CblasNoTrans, n, k, -1.0, m->Q, n, m->work, 1, 1.0, q, 1);
        for (int j = 0; j < k; j++)
            r[j] += m->work[j];
        before = rho;
        rho = cblas_dnrm2(n, q, 1);
    }
    if (!(rho > DEPENDENT * scale))
        return -1;
    cblas_dscal(n, 1 / rho, q, 1);
    r[k] = rho;
    double b = cblas_ddot(n, q, 1, m->e, 1); /* q'y = q'e, e being y less its part in Q */
    m->qy[k] = b;
    cblas_daxpy(n, -b, q, 1, m->e, 1);
    for (int i = 0; i < n; i++)
        m->h[i] += q[i] * q[i];
    /* |R_new^-1|_F^2 = |R^-1|_F^2 + (|R^-1 r|^2 + 1) / rho^2 */
    memcpy(m->work, r, sizeof(double) * (size_t)k);
    if (k > 0)
        cblas_dtrsv(CblasColMajor, CblasUpper, CblasNoTrans, CblasNonUnit, k, m->R, m->room,
                    m->work, 1);
    double extra = k > 0 ? cblas_ddot(k, m->work, 1, m->work, 1) : 0;
    m->trace[k] = (k > 0 ? m->trace[k - 1] : 0) + (extra + 1) / (rho * rho);
    m->col[k] = col;
    m->k = k + 1;
    m->loo[k] = model_loo(m);
    return 0;
}

/* ---- the selectors ------------------------------------------------------ */

/* What a path shares: the data, the candidates still open and the model. */
typedef struct {
    const mq_sparse *s;
    const double *y;
    int span;         /* columns 0 .. span - 1 hold every candidate */
    int ncand;
    int *cand;        /* ncand columns, active or dropped ones marked by open[] */
    unsigned char *open;
    double *c;        /* P: correlations of the centred columns with the residual */
    double *a;        /* P */
    double *u;        /* n */
    double *w;        /* room */
    model m;
    int best, since;  /* the step of the smallest error, steps since it fell */
    int patience, limit;
    const mq_path_request *req; /* NULL, or what the caller asked more */
    double *held_b;   /* nheld x limit: R^-T of the held-out rows, column k for term k */
} path;

/* The held-out rows' predictions at the model's new step of k + 1 terms:
 * with b = R^-T a for a held-out row a (forward substitution, one entry
 * per step), the prediction of the step of k + 1 terms is
 * a' R^-1 (Q'y) = sum_{j <= k} b_j (Q'y)_j, so each step adds one term to
 * the last prediction. */
static void predict_held(path *p)
{
    const mq_path_request *r = p->req;
    if (!r || r->nheld <= 0)
        return;
    const model *m = &p->m;
    int nh = r->nheld, k = m->k - 1;
    const double *Rk = COL(m->R, m->room, k);
    double *b = COL(p->held_b, nh, k);
    memcpy(b, COL(r->held, nh, m->col[k]), sizeof(double) * (size_t)nh);
    if (k > 0)
        cblas_dgemv(CblasColMajor, CblasNoTrans, nh, k, -1.0, p->held_b, nh, Rk, 1, 1.0, b, 1);
    cblas_dscal(nh, 1 / Rk[k], b, 1);
    if (k >= r->room)
        return;
    double *pred = COL(r->held_pred, nh, k);
    if (k > 0)
        memcpy(pred, COL(r->held_pred, nh, k - 1), sizeof(double) * (size_t)nh);
    else
        memset(pred, 0, sizeof(double) * (size_t)nh);
    cblas_daxpy(nh, m->qy[k], b, 1, pred, 1);
}

/* Record the model's new step; true when the path should go on. */
static int path_step(path *p)
{
    int K = p->m.k;
    if (p->best < 0 || p->m.loo[K - 1] < p->m.loo[p->best]) {
        p->best = K - 1;
        p->since = 0;
    } else {
        p->since++;
    }
    double rest = cblas_dnrm2(p->s->n, p->m.e, 1);
    return K < p->limit && p->since < p->patience &&
           rest > EXACT * sqrt(p->m.var * p->s->n);
}

/* Add candidate j to the model; 0, or -1 when it was dependent (then it is
 * closed, and the path goes on without it). */
static int path_add(path *p, int slot)
{
    int j = p->cand[slot];
    p->open[slot] = 0;
    if (model_append(&p->m, COL(p->s->A, p->s->n, j), j, p->s->norm[j]) != 0)
        return -1;
    predict_held(p);
    return 0;
}

/* The open candidate of the largest |c_j|, or -1. */
static int most_correlated(const path *p)
{
    int best = -1;
    double top = -1;
    for (int i = 0; i < p->ncand; i++)
        if (p->open[i] && fabs(p->c[p->cand[i]]) > top) {
            top = fabs(p->c[p->cand[i]]);
            best = i;
        }
    return best;
}

/* The correlations of the columns up to the last candidate with v (n
 * values) into out. */
static void correlate(const path *p, const double *v, double *out)
{
    cblas_dgemv(CblasColMajor, CblasTrans, p->s->n, p->span, 1.0, p->s->X, p->s->n, v, 1, 0.0,
                out, 1);
}

/* OMP: the open candidate most correlated with the residual joins. */
static void run_omp(path *p)
{
    for (;;) {
        correlate(p, p->m.e, p->c);
        int slot = most_correlated(p);
        if (slot < 0)
            return;
        if (path_add(p, slot) == 0 && !path_step(p))
            return;
    }
}

/* LARS: move the path fit along the equiangular direction of the active
 * columns until an open candidate is as correlated with the residual as
 * they are; it joins. */
static void run_lars(path *p)
{
    const mq_sparse *s = p->s;
    int n = s->n, room = p->m.room;
    correlate(p, p->y, p->c); /* the columns are centred: X'y = X'(y - mean) */
    int slot = most_correlated(p);
    if (slot < 0 || path_add(p, slot) != 0 || !path_step(p))
        return;
    for (;;) {
        int m = p->m.k - 1; /* active columns besides the constant */
        double C = 0;
        for (int i = 1; i <= m; i++)
            C = fmax(C, fabs(p->c[p->m.col[i]]));
        /* G w = s for the unit centred columns: w = D R'^-1 R'^-T D s, R'
         * the block of R without the constant, D their norms */
        for (int i = 0; i < m; i++) {
            int j = p->m.col[i + 1];
            p->w[i] = (p->c[j] >= 0 ? 1 : -1) * s->norm[j];
        }
        const double *Rb = p->m.R + room + 1;
        cblas_dtrsv(CblasColMajor, CblasUpper, CblasTrans, CblasNonUnit, m, Rb, room, p->w, 1);
        cblas_dtrsv(CblasColMajor, CblasUpper, CblasNoTrans, CblasNonUnit, m, Rb, room, p->w, 1);
        double sw = 0;
        for (int i = 0; i < m; i++) {
            int j = p->m.col[i + 1];
            p->w[i] *= s->norm[j];
            sw += (p->c[j] >= 0 ? 1 : -1) * p->w[i];
        }
        double AA = 1 / sqrt(sw);
        memset(p->u, 0, sizeof(double) * (size_t)n);
        for (int i = 0; i < m; i++)
            cblas_daxpy(n, AA * p->w[i], COL(s->X, n, p->m.col[i + 1]), 1, p->u, 1);
        correlate(p, p->u, p->a);
        double gamma = C / AA;
        int next = -1;
        for (int i = 0; i < p->ncand; i++) {
            if (!p->open[i])
                continue;
            int j = p->cand[i];
            double g1 = (C - p->c[j]) / (AA - p->a[j]), g2 = (C + p->c[j]) / (AA + p->a[j]);
            double g = g1 > 1e-15 * C / AA ? g1 : INFINITY;
            if (g2 > 1e-15 * C / AA && g2 < g)
                g = g2;
            if (g < gamma) {
                gamma = g;
                next = i;
            }
        }
        if (next < 0)
            return; /* the path has reached the least squares of every candidate */
        for (int j = 0; j < p->span; j++)
            p->c[j] -= gamma * p->a[j];
        if (path_add(p, next) == 0 && !path_step(p))
            return;
    }
}

/* Every candidate in order (up to the limit a kept step sets): the last
 * step is the least squares of all. */
static mq_errcode run_all(path *p, mq_error *err)
{
    for (int i = 0; i < p->ncand && p->m.k < p->limit; i++)
        if (path_add(p, i) != 0)
            return mq_error_set(err, MQ_ERR_INVALID, "samples: the design matrix is "
                                "rank-deficient: term %d depends on the terms before it; "
                                "are samples repeated?", p->cand[i] + 1);
    p->best = p->m.k - 1;
    return MQ_OK;
}

static void path_free(path *p)
{
    free(p->cand);
    free(p->open);
    free(p->c);
    free(p->a);
    free(p->u);
    free(p->w);
    free(p->held_b);
    model_free(&p->m);
}

/* ---- selections ------------------------------------------------------------ */

/* The selection's terms, coefficients and residuals from the first K
 * columns of the model: c = R_K^-1 (Q'y)_K; the residuals of the leave-one-
 * out of that step, recomputed from its columns. */
static void keep_step(const path *p, int K, mq_selection *out)
{
    const model *m = &p->m;
    int n = m->n;
    out->nterms = K;
    memcpy(out->terms, m->col, sizeof(int) * (size_t)K);
    memcpy(out->coef, m->qy, sizeof(double) * (size_t)K);
    cblas_dtrsv(CblasColMajor, CblasUpper, CblasNoTrans, CblasNonUnit, K, m->R, m->room,
                out->coef, 1);
    out->loo = m->loo[K - 1];
    if (!out->residuals)
        return;
    double *e = out->residuals, scale = K < n ? (double)n / (n - K) * (1 + m->trace[K - 1]) : 0;
    memcpy(e, p->y, sizeof(double) * (size_t)n);
    for (int j = 0; j < K; j++)
        cblas_daxpy(n, -m->qy[j], COL(m->Q, n, j), 1, e, 1);
    for (int i = 0; i < n; i++) {
        double h = 0;
        for (int j = 0; j < K; j++)
            h += COL(m->Q, n, j)[i] * COL(m->Q, n, j)[i];
        e[i] = 1 - h >= LEVERAGE_GAP ? e[i] / (1 - h) * sqrt(scale) : NAN;
    }
}

/* The request's fields checked against the design s: MQ_OK, or an error
 * naming the field. */
static mq_errcode check_request(const mq_sparse *s, const mq_path_request *r, mq_error *err)
{
    if (r->keep < 0)
        return mq_error_set(err, MQ_ERR_INVALID, "keep: expected 0 (the smallest error) or a "
                            "number of terms >= 1, got %d", r->keep);
    if (r->nheld < 0 || (r->nheld > 0 && (!r->held || !r->held_pred || r->room < 1)))
        return mq_error_set(err, MQ_ERR_INVALID, "held: expected nheld >= 0 rows of %d "
                            "columns with room >= 1 for their predictions, got nheld = %d, "
                            "room = %d%s", s->P, r->nheld, r->room,
                            r->nheld > 0 && (!r->held || !r->held_pred) ? " and no buffer" : "");
    return MQ_OK;
}

/* The held-out predictions past the path's last step: the last's. */
static void repeat_last_prediction(const path *p)
{
    const mq_path_request *r = p->req;
    if (!r || r->nheld <= 0)
        return;
    for (int k = p->m.k; k < r->room; k++)
        memcpy(COL(r->held_pred, r->nheld, k), COL(r->held_pred, r->nheld, k - 1),
               sizeof(double) * (size_t)r->nheld);
}

mq_errcode mq_sparse_select(const mq_sparse *s, mq_selector how, int ncand, const int *cand,
                            const double *y, mq_selection *out, mq_error *err)
{
    return mq_sparse_select_path(s, how, ncand, cand, y, NULL, out, err);
}

mq_errcode mq_sparse_select_path(const mq_sparse *s, mq_selector how, int ncand,
                                 const int *cand, const double *y, const mq_path_request *req,
                                 mq_selection *out, mq_error *err)
{
    int n = s->n, P = s->P;
    mq_errcode checked = req ? check_request(s, req, err) : MQ_OK;
    if (checked != MQ_OK)
        return checked;
    if (how != MQ_SELECT_LARS && how != MQ_SELECT_OMP && how != MQ_SELECT_ALL)
        return mq_error_set(err, MQ_ERR_INVALID, "selector: expected lars, omp or all (0, 1, "
                            "2), got %d", (int)how);
    if (ncand < 0 || ncand > P - 1)
        return mq_error_set(err, MQ_ERR_INVALID, "candidates: expected 0 to %d, got %d", P - 1,
                            ncand);
    for (int i = 0; cand && i < ncand; i++)
        if (cand[i] < 1 || cand[i] >= P)
            return mq_error_set(err, MQ_ERR_INVALID, "candidates[%d]: expected a column in "
                                "[1, %d], got %d", i + 1, P - 1, cand[i]);
    for (int i = 0; i < n; i++)
        if (!isfinite(y[i]))
            return mq_error_set(err, MQ_ERR_INVALID, "outputs: expected finite values, got %g "
                                "at sample %d", y[i], i + 1);
    if (how == MQ_SELECT_ALL && ncand + 1 > n)
        return mq_error_set(err, MQ_ERR_INVALID, "samples: expected at least P = %d samples "
                            "for %d terms, got %d", ncand + 1, ncand + 1, n);
    int longest = n / 2 >= 2 ? n / 2 : n - 1;
    int limit = how == MQ_SELECT_ALL ? ncand + 1 : ncand + 1 < longest ? ncand + 1 : longest;
    int keep = req ? req->keep : 0;
    if (keep > 0 && keep < limit)
        limit = keep;
    path p = { .s = s, .y = y, .ncand = ncand, .best = -1, .limit = limit, .req = req };
    p.patience = keep > 0 ? limit : limit / 10 > MIN_PATIENCE ? limit / 10 : MIN_PATIENCE;
    if (req && req->nheld > 0)
        p.held_b = malloc(sizeof(double) * (size_t)req->nheld * (size_t)limit);
    p.cand = malloc(sizeof(int) * (size_t)(ncand > 0 ? ncand : 1));
    p.open = malloc((size_t)(ncand > 0 ? ncand : 1));
    p.c = malloc(sizeof(double) * (size_t)P);
    p.a = malloc(sizeof(double) * (size_t)P);
    p.u = malloc(sizeof(double) * (size_t)n);
    p.w = malloc(sizeof(double) * (size_t)limit);
    if (!p.cand || !p.open || !p.c || !p.a || !p.u || !p.w ||
        (req && req->nheld > 0 && !p.held_b) || model_init(&p.m, n, limit, y) != 0) {
        path_free(&p);
        return mq_error_set(err, MQ_ERR_NOMEM, "samples: out of memory for a selection of "
                            "%d terms from %d samples", limit, n);
    }
    p.span = 1;
    for (int i = 0; i < ncand; i++) {
        p.cand[i] = cand ? cand[i] : i + 1;
        p.open[i] = s->norm[p.cand[i]] > 0;
        if (p.cand[i] >= p.span)
            p.span = p.cand[i] + 1;
    }
    mq_errcode rc = MQ_OK;
    model_append(&p.m, s->A, 0, 1); /* the constant: never dependent */
    predict_held(&p);
    if (path_step(&p) || how == MQ_SELECT_ALL) {
        if (how == MQ_SELECT_LARS)
            run_lars(&p);
        else if (how == MQ_SELECT_OMP)
            run_omp(&p);
        else
            rc = run_all(&p, err);
    }
    out->steps = p.m.k;
    if (keep > 0)
        p.best = p.m.k - 1;
    repeat_last_prediction(&p);
    if (rc == MQ_OK)
        keep_step(&p, p.best + 1, out);
    if (rc == MQ_OK && !(p.m.var > 0)) { /* the constant alone, without rounding */
        out->nterms = 1;
        out->coef[0] = y[0];
        for (int i = 0; out->residuals && i < n; i++)
            out->residuals[i] = 0;
    }
    path_free(&p);
    return rc;
}
