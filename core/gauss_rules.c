/*
 * gauss_rules.c - Gauss quadrature rules by the Golub-Welsch algorithm: the
 * nodes are the eigenvalues of the Jacobi matrix of the measure's monic
 * recurrence p_{k+1} = (x - a_k) p_k - b_k^2 p_{k-1} (diagonal a_k,
 * off-diagonal b_k), the weights the squared first components of its unit
 * eigenvectors (the measure has mass 1).
 */
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

#include "gauss_rules.h"

/* The rule of the Jacobi matrix of diagonal a_0 .. a_{n-1} (0 when a is
 * NULL) and off-diagonal b_1 .. b_{n-1} (off_diagonal(k) when b is NULL):
 * its nodes into x, its weights into w. */
static mq_errcode golub_welsch(int n, const double *a, const double *b,
                               double (*off_diagonal)(int k), double *x, double *w,
                               mq_error *err)
{
    double *work = malloc(sizeof(double) * (size_t)n * (size_t)(n + 1));
    if (!work)
        return mq_error_set(err, MQ_ERR_NOMEM, "points: out of memory for a %d-point rule", n);
    double *offdiag = work, *vectors = work + n;
    for (int k = 0; k < n; k++)
        x[k] = a ? a[k] : 0;
    for (int k = 1; k < n; k++)
        offdiag[k - 1] = b ? b[k] : off_diagonal(k);
    lapack_int info = LAPACKE_dstev(LAPACK_COL_MAJOR, 'V', n, x, offdiag, vectors, n);
    if (info != 0) {
        free(work);
        return mq_error_set(err, MQ_ERR_INVALID,
                            "points: the %d-point Gauss rule did not converge (LAPACK info %d)",
                            n, (int)info);
    }
    for (int k = 0; k < n; k++)
        w[k] = vectors[(size_t)k * n] * vectors[(size_t)k * n];
    free(work);
    return MQ_OK;
}

mq_errcode mq_gauss_recurrence_rule(int n, const double *a, const double *b, double *x,
                                    double *w, mq_error *err)
{
    return golub_welsch(n, a, b, NULL, x, w, err);
}

/* The rule of a measure symmetric about 0, its recurrence a_k = 0 and
 * b_k = off_diagonal(k). The exact rule is symmetric too: averaging
 * mirrored nodes and weights removes rounding asymmetry and puts the centre
 * node of odd rules exactly at 0. */
static mq_errcode symmetric_rule(int n, double (*off_diagonal)(int k), double *x, double *w,
                                 mq_error *err)
{
    mq_errcode rc = golub_welsch(n, NULL, NULL, off_diagonal, x, w, err);
    if (rc != MQ_OK)
        return rc;
    for (int k = 0; k < n / 2; k++) {
        int mirror = n - 1 - k;
        double node = 0.5 * (x[mirror] - x[k]), weight = 0.5 * (w[k] + w[mirror]);
        x[k] = -node;
        x[mirror] = node;
        w[k] = w[mirror] = weight;
    }
    if (n % 2)
        x[n / 2] = 0;
    return MQ_OK;
}

/* The orthonormal Hermite polynomials: b_k = sqrt(k). */
static double hermite_off_diagonal(int k)
{
    return sqrt((double)k);
}

/* The orthonormal Legendre polynomials: b_k = k / sqrt(4 k^2 - 1). */
static double legendre_off_diagonal(int k)
{
    return k / sqrt(4.0 * k * k - 1);
}

mq_errcode mq_gauss_hermite_rule(int n, double *x, double *w, mq_error *err)
{
    return symmetric_rule(n, hermite_off_diagonal, x, w, err);
}

mq_errcode mq_gauss_legendre_rule(int n, double *x, double *w, mq_error *err)
{
    return symmetric_rule(n, legendre_off_diagonal, x, w, err);
}
