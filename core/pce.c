/*
 * pce.c - polynomial chaos expansions on an orthonormal basis: fitted by
 * least squares (one QR of the design matrix for every output) or by
 * projection on a quadrature design; their moments, Sobol indices and
 * leave-one-out errors.
 *
 * Regression: Psi = Q1 R (Householder QR, Q1 n x P with orthonormal
 * columns), B = Q1' Y, C = R^-1 B, fitted values Yhat = Q1 B and leverages
 * h_i = |row i of Q1|^2, all outputs at once through BLAS 3. The normal
 * equations are never formed. The expansion keeps a pointer to its basis,
 * which must outlive it.
 */
#include <cblas.h>
#include <float.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "expansion.h"
#include "mavuq/uq.h"
#include "rounding.h"

/* Fitted values are formed for this many doubles' worth of outputs at a time. */
enum { FIT_BLOCK = 1 << 18 };
/* A leverage this close to 1 leaves the fit without its sample undetermined. */
static const double LEVERAGE_GAP = 1e-10;

struct mq_pce {
    const mq_basis *basis;
    int size, dim, nout;
    double *coef;    /* size x nout: output k's coefficients at coef + k size */
    double *loo;     /* nout leave-one-out errors, NAN for projection */
    int *uses, *uses_start; /* the germs of each term (mq_expansion_term_germs) */
};

#define COL(M, rows, j) ((M) + (size_t)(j) * (size_t)(rows))

void mq_pce_free(mq_pce *p)
{
    if (!p)
        return;
    free(p->coef);
    free(p->loo);
    free(p->uses);
    free(p->uses_start);
    free(p);
}

/* An expansion of nout outputs on b with room for its coefficients; NULL
 * with err when out of memory. */
static mq_pce *pce_new(const mq_basis *b, int nout, mq_error *err)
{
    int P = mq_basis_size(b), d = mq_basis_dim(b);
    mq_pce *p = calloc(1, sizeof *p);
    if (p) {
        p->basis = b;
        p->size = P;
        p->dim = d;
        p->nout = nout;
        p->coef = malloc(sizeof(double) * (size_t)P * (size_t)nout);
        p->loo = malloc(sizeof(double) * (size_t)nout);
    }
    if (!p || !p->coef || !p->loo ||
        mq_expansion_term_germs(P, d, mq_basis_term(b, 0), &p->uses, &p->uses_start) != 0) {
        mq_pce_free(p);
        mq_error_set(err, MQ_ERR_NOMEM,
                     "outputs: out of memory for %d outputs of %d coefficients", nout, P);
        return NULL;
    }
    return p;
}

/* The n x P design matrix, column-major, row i (basis at xi + i d) scaled
 * by w[i] when w is not NULL; NULL when out of memory. */
static double *design_matrix(const mq_basis *b, int n, const double *xi, const double *w)
{
    int P = mq_basis_size(b), d = mq_basis_dim(b);
    double *psi = malloc(sizeof(double) * (size_t)P);
    double *A = malloc(sizeof(double) * (size_t)n * (size_t)P);
    if (!psi || !A) {
        free(psi);
        free(A);
        return NULL;
    }
    for (int i = 0; i < n; i++) {
        mq_basis_eval(b, xi + (size_t)i * (size_t)d, psi);
        double scale = w ? w[i] : 1;
        for (int j = 0; j < P; j++)
            COL(A, n, j)[i] = scale * psi[j];
    }
    free(psi);
    return A;
}

/* Check what both fits share: a basis, nout >= 1 outputs, n finite germ
 * points xi (n x d) and finite outputs Y (n x nout). */
static mq_errcode check_data(const mq_basis *b, int n, const double *xi, int nout,
                             const double *Y, mq_error *err)
{
    if (!b)
        return mq_error_set(err, MQ_ERR_INVALID, "basis: expected a basis, got NULL");
    if (nout < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "outputs: expected at least 1, got %d", nout);
    if (!Y)
        return mq_error_set(err, MQ_ERR_INVALID, "outputs: expected %d x %d values, got NULL", n,
                            nout);
    int d = mq_basis_dim(b);
    for (size_t i = 0; i < (size_t)n * (size_t)d; i++)
        if (!isfinite(xi[i]))
            return mq_error_set(err, MQ_ERR_INVALID,
                                "samples: expected finite germ values, got %g in dimension %d "
                                "of sample %zu",
                                xi[i], (int)(i % (size_t)d) + 1, i / (size_t)d + 1);
    for (size_t i = 0; i < (size_t)n * (size_t)nout; i++)
        if (!isfinite(Y[i]))
            return mq_error_set(err, MQ_ERR_INVALID,
                                "outputs: expected finite values, got %g for output %zu at "
                                "sample %zu",
                                Y[i], i / (size_t)n + 1, i % (size_t)n + 1);
    return MQ_OK;
}

/* Give output k of p, whose n values y do not vary (rounding.h), the expansion of
 * a constant (c_0 = y times the weights' sum, nothing else) in place of a
 * fit that would carry rounding errors into its variance and Sobol indices. */
static void set_constant(mq_pce *p, int k, int n, const double *y, const double *w)
{
    double *c = COL(p->coef, p->size, k), weight = w ? 0 : 1;
    for (int i = 0; w && i < n; i++)
        weight += w[i];
    memset(c, 0, sizeof(double) * (size_t)p->size);
    c[0] = weight * y[0];
}

/* mean_i ((y_i - yhat_i) / (1 - h_i))^2 / var(y) over n samples, var the
 * population variance (divided by n, like the mean of the numerator); NAN,
 * undefined, when some h_i is 1 (n = P, say, one sample of order 0): that
 * sample cannot be left out, even when y does not vary; else 0 when y does
 * not vary. */
static double leave_one_out(int n, const double *y, const double *yhat, const double *h)
{
    for (int i = 0; i < n; i++)
        if (1 - h[i] < LEVERAGE_GAP)
            return NAN;
    if (mq_values_agree(n, y))
        return 0;
    double mean = 0;
    for (int i = 0; i < n; i++)
        mean += y[i];
    mean /= n;
    double var = 0, err = 0;
    for (int i = 0; i < n; i++) {
        double e = (y[i] - yhat[i]) / (1 - h[i]);
        var += (y[i] - mean) * (y[i] - mean);
        err += e * e;
    }
    return err / var;
}

/* The singular values of the P x P upper triangle R into sv (descending);
 * MQ_OK or an error. */
static mq_errcode singular_values(int P, const double *R, double *sv, mq_error *err)
{
    double *copy = malloc(sizeof(double) * (size_t)P * (size_t)P);
    double *superb = malloc(sizeof(double) * (size_t)(P > 1 ? P - 1 : 1));
    lapack_int info = -1;
    if (copy && superb) {
        memcpy(copy, R, sizeof(double) * (size_t)P * (size_t)P);
        info = LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'N', P, P, copy, P, sv, NULL, 1, NULL, 1,
                              superb);
    }
    free(copy);
    free(superb);
    if (!copy || !superb || info == LAPACK_WORK_MEMORY_ERROR)
        return mq_error_set(err, MQ_ERR_NOMEM,
                            "samples: out of memory for the condition number of %d terms", P);
    if (info != 0)
        return mq_error_set(err, MQ_ERR_INVALID,
                            "samples: the singular values of the design matrix did not converge "
                            "(LAPACK dgesvd info %d)",
                            (int)info);
    return MQ_OK;
}

/* Factor Psi (n x P, column-major; overwritten by Q1) into Q1 R, R into
 * the P x P array R; refuse a rank-deficient Psi; *cond its 2-norm
 * condition number. */
static mq_errcode factor_design(int n, int P, double *Psi, double *R, double *cond,
                                mq_error *err)
{
    double *tau = malloc(sizeof(double) * (size_t)P), *sv = malloc(sizeof(double) * (size_t)P);
    mq_errcode code = MQ_OK;
    lapack_int info = -1;
    if (tau && sv)
        info = LAPACKE_dgeqrf(LAPACK_COL_MAJOR, n, P, Psi, n, tau);
    if (info != 0) {
        code = mq_error_set(err, MQ_ERR_NOMEM,
                            "samples: out of memory for the QR factorization of %d x %d", n, P);
        goto done;
    }
    for (int j = 0; j < P; j++) {
        memcpy(COL(R, P, j), COL(Psi, n, j), sizeof(double) * (size_t)(j + 1));
        memset(COL(R, P, j) + j + 1, 0, sizeof(double) * (size_t)(P - j - 1));
    }
    if ((code = singular_values(P, R, sv, err)) != MQ_OK)
        goto done;
    double tol = (n > P ? n : P) * DBL_EPSILON * sv[0];
    if (!(sv[P - 1] > tol)) {
        code = mq_error_set(err, MQ_ERR_INVALID,
                            "samples: the design matrix is rank-deficient (smallest singular "
                            "value %.3g, largest %.3g): the %d samples do not determine the %d "
                            "terms; are samples repeated?",
                            sv[P - 1], sv[0], n, P);
        goto done;
    }
    *cond = sv[0] / sv[P - 1];
    if (LAPACKE_dorgqr(LAPACK_COL_MAJOR, n, P, P, Psi, n, tau) != 0)
        code = mq_error_set(err, MQ_ERR_NOMEM,
                            "samples: out of memory for the QR factorization of %d x %d", n, P);
done:
    free(tau);
    free(sv);
    return code;
}

mq_pce *mq_pce_regression(const mq_basis *b, int n, const double *xi, int nout, const double *Y,
                          double *cond, mq_error *err)
{
    if (!xi) {
        mq_error_set(err, MQ_ERR_INVALID, "samples: expected %d germ points, got NULL", n);
        return NULL;
    }
    if (check_data(b, n < 0 ? 0 : n, xi, nout, Y, err) != MQ_OK)
        return NULL;
    int P = mq_basis_size(b);
    if (n < P) {
        mq_error_set(err, MQ_ERR_INVALID,
                     "samples: expected at least P = %d samples for %d terms, got %d", P, P, n);
        return NULL;
    }
    int block = FIT_BLOCK / n > 1 ? FIT_BLOCK / n : 1;
    if (block > nout)
        block = nout;
    mq_pce *p = pce_new(b, nout, err);
    double *Q = p ? design_matrix(b, n, xi, NULL) : NULL;
    double *R = malloc(sizeof(double) * (size_t)P * (size_t)P);
    double *h = malloc(sizeof(double) * (size_t)n);
    double *fit = malloc(sizeof(double) * (size_t)n * (size_t)block);
    double cond_value = 1;
    if (!p || !Q || !R || !h || !fit) {
        if (p)
            mq_error_set(err, MQ_ERR_NOMEM,
                         "samples: out of memory for the design matrix of %d x %d", n, P);
        goto fail;
    }
    if (factor_design(n, P, Q, R, &cond_value, err) != MQ_OK)
        goto fail;

    memset(h, 0, sizeof(double) * (size_t)n);
    for (int j = 0; j < P; j++) {
        const double *q = COL(Q, n, j);
        for (int i = 0; i < n; i++)
            h[i] += q[i] * q[i];
    }
    /* B = Q1' Y into the coefficients; the fitted values Q1 B block by block */
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, P, nout, n, 1.0, Q, n, Y, n, 0.0,
                p->coef, P);
    for (int k0 = 0; k0 < nout; k0 += block) {
        int m = nout - k0 < block ? nout - k0 : block;
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, n, m, P, 1.0, Q, n,
                    COL(p->coef, P, k0), P, 0.0, fit, n);
        for (int k = 0; k < m; k++)
            p->loo[k0 + k] = leave_one_out(n, COL(Y, n, k0 + k), COL(fit, n, k), h);
    }
    /* C = R^-1 B */
    cblas_dtrsm(CblasColMajor, CblasLeft, CblasUpper, CblasNoTrans, CblasNonUnit, P, nout, 1.0,
                R, P, p->coef, P);
    for (int k = 0; k < nout; k++)
        if (mq_values_agree(n, COL(Y, n, k)))
            set_constant(p, k, n, COL(Y, n, k), NULL);
    if (cond)
        *cond = cond_value;
    free(Q);
    free(R);
    free(h);
    free(fit);
    return p;
fail:
    mq_pce_free(p);
    free(Q);
    free(R);
    free(h);
    free(fit);
    return NULL;
}

mq_pce *mq_pce_projection(const mq_basis *b, const mq_design *q, int nout, const double *Y,
                          mq_error *err)
{
    if (!q || !q->xi || !q->w || q->n < 1) {
        mq_error_set(err, MQ_ERR_INVALID,
                     "design: expected a quadrature design (points and weights), got %s",
                     !q ? "NULL" : q->n < 1 ? "no points" : "a design without weights");
        return NULL;
    }
    if (b && q->d != mq_basis_dim(b)) {
        mq_error_set(err, MQ_ERR_INVALID,
                     "design: expected %d dimensions (the basis's), got %d", mq_basis_dim(b),
                     q->d);
        return NULL;
    }
    if (check_data(b, q->n, q->xi, nout, Y, err) != MQ_OK)
        return NULL;
    int P = mq_basis_size(b);
    mq_pce *p = pce_new(b, nout, err);
    double *A = p ? design_matrix(b, q->n, q->xi, q->w) : NULL;
    if (!A) {
        if (p)
            mq_error_set(err, MQ_ERR_NOMEM,
                         "design: out of memory for the design matrix of %d x %d", q->n, P);
        mq_pce_free(p);
        return NULL;
    }
    /* c_j = sum_i w_i psi_j(xi_i) y_i: C = (W Psi)' Y */
    cblas_dgemm(CblasColMajor, CblasTrans, CblasNoTrans, P, nout, q->n, 1.0, A, q->n, Y, q->n,
                0.0, p->coef, P);
    for (int k = 0; k < nout; k++) {
        if (mq_values_agree(q->n, COL(Y, q->n, k)))
            set_constant(p, k, q->n, COL(Y, q->n, k), q->w);
        p->loo[k] = NAN;
    }
    free(A);
    return p;
}

mq_pce *mq_pce_from_coefficients(const mq_basis *b, int nout, const double *coef,
                                 const double *loo, mq_error *err)
{
    if (!b || nout < 1 || !coef) {
        mq_error_set(err, MQ_ERR_INVALID, "coefficients: expected a basis and %d outputs of "
                     "coefficients", nout);
        return NULL;
    }
    mq_pce *p = pce_new(b, nout, err);
    if (!p)
        return NULL;
    memcpy(p->coef, coef, sizeof(double) * (size_t)p->size * (size_t)nout);
    for (int k = 0; k < nout; k++)
        p->loo[k] = loo ? loo[k] : NAN;
    return p;
}

int mq_pce_outputs(const mq_pce *p)
{
    return p->nout;
}

const mq_basis *mq_pce_basis(const mq_pce *p)
{
    return p->basis;
}

const double *mq_pce_coefficients(const mq_pce *p, int k)
{
    return COL(p->coef, p->size, k);
}

/* Output k of p as an expansion: the basis's terms and k's coefficients. */
static mq_expansion output_expansion(const mq_pce *p, int k)
{
    return (mq_expansion){ p->size, p->dim, mq_basis_term(p->basis, 0), COL(p->coef, p->size, k),
                           p->uses, p->uses_start };
}

double mq_pce_mean(const mq_pce *p, int k)
{
    return COL(p->coef, p->size, k)[0]; /* the basis's first term is its constant one */
}

double mq_pce_variance(const mq_pce *p, int k)
{
    mq_expansion e = output_expansion(p, k);
    double mean, var;
    mq_expansion_moments(&e, &mean, &var);
    return var;
}

void mq_pce_sobol(const mq_pce *p, int k, double *first, double *total)
{
    mq_expansion e = output_expansion(p, k);
    mq_expansion_sobol(&e, &(mq_sobol_shares){ .first = first, .total = total });
}

double mq_pce_loo(const mq_pce *p, int k)
{
    return p->loo[k];
}

double mq_pce_eval(const mq_pce *p, int k, const double *xi)
{
    enum { ON_STACK = 512 };
    double local[ON_STACK];
    double *psi = p->size <= ON_STACK ? local : malloc(sizeof(double) * (size_t)p->size);
    if (!psi)
        return NAN;
    mq_basis_eval(p->basis, xi, psi);
    const double *c = COL(p->coef, p->size, k);
    double y = 0;
    for (int j = 0; j < p->size; j++)
        y += c[j] * psi[j];
    if (psi != local)
        free(psi);
    return y;
}
