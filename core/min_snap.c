/*
 * min_snap.c - minimum-snap polynomials through waypoints: the equality
 * constrained QP min c'Hc subject to Ac = b, solved as its KKT system
 * [H A'; A 0] [c; lambda] = [0; b] by LAPACK's dgesv on one BLAS thread,
 * the axes as right-hand sides of one factorisation. H is
 * singular (the powers below 4 cost no snap) but positive definite on the
 * null space of A, so the KKT matrix is not singular.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <lapacke.h>

#include "blas_threads.h"
#include "min_snap.h"

enum { NC = MQ_MIN_SNAP_COEFS };

/* k! / (k - j)!, 0 when j > k. */
static double falling(int k, int j)
{
    double f = 1;
    for (int i = 0; i < j; i++)
        f *= k - i;
    return f;
}

void mq_min_snap_eval(const double *c, double T, double s, int n, double *d)
{
    for (int j = 0; j < n; j++) {
        double sum = 0;
        for (int k = NC - 1; k >= j; k--) /* Horner in s */
            sum = sum * s + falling(k, j) * c[k];
        d[j] = sum / pow(T, j);
    }
}

/* The system being built: the KKT matrix kkt (n x n, column-major), the
 * right-hand sides rhs (n x naxes) and the next constraint row. */
typedef struct {
    int n, naxes, row;
    double *kkt, *rhs;
    const double *times;
} kkt_system;

/* Add sign times derivative j at normalised time s of segment seg to the
 * current constraint row (and its transpose). */
static void add_term(kkt_system *sy, int seg, int j, double s, double sign)
{
    double scale = sign / pow(sy->times[seg], j);
    for (int k = j; k < NC; k++) {
        int col = seg * NC + k;
        double a = scale * falling(k, j) * pow(s, k - j);
        sy->kkt[(size_t)col * sy->n + sy->row] += a;
        sy->kkt[(size_t)sy->row * sy->n + col] += a;
    }
}

/* Close the current constraint row with right-hand sides value (naxes, or
 * NULL for zeros). */
static void end_row(kkt_system *sy, const double *value)
{
    for (int a = 0; a < sy->naxes; a++)
        sy->rhs[(size_t)a * sy->n + sy->row] = value ? value[a] : 0;
    sy->row++;
}

int mq_min_snap_solve(int nseg, int naxes, const double *points, const double *times,
                      double *coef, char *msg, size_t len)
{
    int nvar = NC * nseg, ncon = 2 * nseg + 6 + 4 * (nseg - 1), n = nvar + ncon;
    kkt_system sy = { n, naxes, nvar, calloc((size_t)n * (size_t)n, sizeof(double)),
                      calloc((size_t)n * (size_t)naxes, sizeof(double)), times };
    lapack_int *pivots = malloc(sizeof(lapack_int) * (size_t)n);
    if (!sy.kkt || !sy.rhs || !pivots) {
        free(sy.kkt);
        free(sy.rhs);
        free(pivots);
        snprintf(msg, len, "minimum snap: out of memory for %d segments", nseg);
        return -1;
    }
    /* the snap integral of segment i, T_i^-7 times that over s in [0, 1];
     * scaled by the mean duration^7 (which leaves the minimiser alone) */
    double mean = 0;
    for (int i = 0; i < nseg; i++)
        mean += times[i] / nseg;
    for (int i = 0; i < nseg; i++) {
        double w = pow(mean / times[i], 7);
        for (int k = 4; k < NC; k++)
            for (int l = 4; l < NC; l++)
                sy.kkt[(size_t)(i * NC + l) * n + i * NC + k] =
                    w * falling(k, 4) * falling(l, 4) / (k + l - 7);
    }
    for (int i = 0; i < nseg; i++) { /* the waypoints */
        add_term(&sy, i, 0, 0, 1);
        end_row(&sy, points + naxes * i);
        add_term(&sy, i, 0, 1, 1);
        end_row(&sy, points + naxes * (i + 1));
    }
    for (int j = 1; j <= 3; j++) { /* rest at both ends */
        add_term(&sy, 0, j, 0, 1);
        end_row(&sy, NULL);
        add_term(&sy, nseg - 1, j, 1, 1);
        end_row(&sy, NULL);
    }
    for (int i = 0; i + 1 < nseg; i++) /* velocity to snap continuous */
        for (int j = 1; j <= 4; j++) {
            add_term(&sy, i, j, 1, 1);
            add_term(&sy, i + 1, j, 0, -1);
            end_row(&sy, NULL);
        }
    mq_blas_serial_begin(); /* a small system: threads would cost more than they save */
    lapack_int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, n, naxes, sy.kkt, n, pivots, sy.rhs, n);
    mq_blas_serial_end();
    if (info == 0)
        for (int i = 0; i < nseg; i++)
            for (int a = 0; a < naxes; a++)
                for (int k = 0; k < NC; k++)
                    coef[(naxes * i + a) * NC + k] = sy.rhs[(size_t)a * n + i * NC + k];
    else
        snprintf(msg, len, "minimum snap: the KKT system of %d segments is singular (LAPACK "
                 "dgesv info %d)", nseg, (int)info);
    free(sy.kkt);
    free(sy.rhs);
    free(pivots);
    return info == 0 ? 0 : -1;
}
