/* linsolve.h - a small dense linear solve for the C tests, independent of
 * the library's LAPACK calls. */
#ifndef MQ_LINSOLVE_H
#define MQ_LINSOLVE_H

#include <math.h>

/* Solve the small dense system A y = b (k x k) by Gaussian elimination with
 * partial pivoting; returns 0 when singular. */
static inline int linsolve(int k, double *A, double *b)
{
    for (int c = 0; c < k; c++) {
        int p = c;
        for (int r = c + 1; r < k; r++)
            if (fabs(A[r * k + c]) > fabs(A[p * k + c]))
                p = r;
        if (fabs(A[p * k + c]) < 1e-12)
            return 0;
        for (int j = 0; j < k; j++) {
            double t = A[c * k + j];
            A[c * k + j] = A[p * k + j];
            A[p * k + j] = t;
        }
        double t = b[c];
        b[c] = b[p];
        b[p] = t;
        for (int r = c + 1; r < k; r++) {
            double f = A[r * k + c] / A[c * k + c];
            for (int j = c; j < k; j++)
                A[r * k + j] -= f * A[c * k + j];
            b[r] -= f * b[c];
        }
    }
    for (int r = k - 1; r >= 0; r--) {
        for (int j = r + 1; j < k; j++)
            b[r] -= A[r * k + j] * b[j];
        b[r] /= A[r * k + r];
    }
    return 1;
}

#endif
