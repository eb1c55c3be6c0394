/*
 * allocation.c - rotor thrusts for a commanded body wrench: the
 * minimum-norm solution f = A^+ w (A's pseudo-inverse by SVD, made once per
 * vehicle), and, when that leaves [0, f_max,i], a saturation that keeps the
 * thrust vector's direction first: the yaw torque gives way, then the
 * collective thrust, then the roll and pitch torques.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/eigen.h"
#include "mavuq/multirotor.h"
#include "thrust_adapter.h"

struct mq_allocation {
    mq_vehicle vehicle;
    int n;
    double pinv[MQ_ROTORS_MAX][6];  /* A^+, n x 6 */
    double f_max[MQ_ROTORS_MAX];    /* k_f w_max^2 of each rotor */
};

/* A (6 x n, column-major): column i the wrench of a unit thrust of rotor i. */
static void allocation_matrix(const mq_vehicle *v, double *A)
{
    for (int i = 0; i < v->nrotors; i++) {
        double f[MQ_ROTORS_MAX] = { 0 };
        f[i] = 1;
        mq_rotor_wrench(v, f, A + 6 * i);
    }
}

/* The rank of the rows `rows` (nrows of them) of A, singular values below
 * 1e-9 of the largest taken as zero; -1 with err when the SVD fails. */
static int rows_rank(const double *A, int n, const int *rows, int nrows, char *err,
                     size_t errlen)
{
    double M[4 * MQ_ROTORS_MAX], s[4], u[16], vt[4 * MQ_ROTORS_MAX];
    for (int i = 0; i < n; i++)
        for (int k = 0; k < nrows; k++)
            M[k + nrows * i] = A[rows[k] + 6 * i];
    if (mq_svd(nrows, n, M, s, u, vt, err, errlen) != 0)
        return -1;
    int r = nrows < n ? nrows : n, rank = 0;
    for (int k = 0; k < r; k++)
        rank += s[k] > 1e-9 * s[0];
    return rank;
}

/* 0 when the rows of F_z and the three torques of A have rank 4; else -1
 * with err naming the rows that depend on the others. */
static int check_authority(const double *A, int n, char *err, size_t errlen)
{
    static const int all[4] = { 2, 3, 4, 5 };
    static const char *const names[4] = { "collective thrust", "roll torque", "pitch torque",
                                          "yaw torque" };
    int rank = rows_rank(A, n, all, 4, err, errlen);
    if (rank < 0 || rank == 4)
        return rank < 0 ? -1 : 0;
    char missing[128] = "";
    for (int k = 0; k < 4; k++) {
        int others[3], m = 0;
        for (int j = 0; j < 4; j++)
            if (j != k)
                others[m++] = all[j];
        if (rows_rank(A, n, others, 3, err, errlen) == rank)
            snprintf(missing + strlen(missing), sizeof missing - strlen(missing), "%s%s",
                     missing[0] ? ", " : "", names[k]);
    }
    snprintf(err, errlen, "rotors: expected a layout whose %d rotors give the collective thrust "
             "and the roll, pitch and yaw torques independently (rank 4), got rank %d: no "
             "independent %s", n, rank, missing);
    return -1;
}

/* A^+ = V S^+ U' from the SVD of A (overwritten). */
static int pseudo_inverse(double *A, int n, double pinv[][6], char *err, size_t errlen)
{
    double s[6], u[36], vt[6 * MQ_ROTORS_MAX];
    if (mq_svd(6, n, A, s, u, vt, err, errlen) != 0)
        return -1;
    int r = n < 6 ? n : 6;
    double tol = 6 * MQ_ROTORS_MAX * DBL_EPSILON * s[0];
    for (int i = 0; i < n; i++)
        for (int j = 0; j < 6; j++) {
            double sum = 0;
            for (int k = 0; k < r; k++)
                if (s[k] > tol)
                    sum += vt[k + r * i] * u[j + 6 * k] / s[k];
            pinv[i][j] = sum;
        }
    return 0;
}

mq_allocation *mq_allocation_new(const mq_vehicle *v, char *err, size_t errlen)
{
    mq_allocation *a = calloc(1, sizeof *a);
    if (!a) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    if (v->nrotors > MQ_ROTORS_MAX) {
        snprintf(err, errlen, "rotors: expected at most %d, got %d", MQ_ROTORS_MAX, v->nrotors);
        free(a);
        return NULL;
    }
    a->vehicle = *v;
    mq_vehicle_rotors(&a->vehicle);
    v = &a->vehicle;
    a->n = v->nrotors;
    double A[6 * MQ_ROTORS_MAX];
    allocation_matrix(v, A);
    if (check_authority(A, a->n, err, errlen) != 0 ||
        pseudo_inverse(A, a->n, a->pinv, err, errlen) != 0) {
        free(a);
        return NULL;
    }
    double weight = v->mass * v->g;
    for (int i = 0; i < a->n; i++) {
        const mq_rotor *r = &v->rotor[i];
        a->f_max[i] = r->k_f * r->w_max * r->w_max;
        double hover = a->pinv[i][2] * weight, slack = 1e-12 * weight;
        if (hover < -slack || hover > a->f_max[i] + slack) {
            snprintf(err, errlen, "rotors: expected hover thrusts A^+ [0, 0, m g, 0, 0, 0] "
                     "within [0, k_f w_max^2] = [0, %g] N, got %g N for rotor %d", a->f_max[i],
                     hover, i + 1);
            free(a);
            return NULL;
        }
    }
    return a;
}

void mq_allocation_free(mq_allocation *a)
{
    free(a);
}

const mq_vehicle *mq_allocation_vehicle(const mq_allocation *a)
{
    return &a->vehicle;
}

/* 1 when every f_i is within [0, f_max,i]. */
static int feasible(const mq_allocation *a, const double *f)
{
    for (int i = 0; i < a->n; i++)
        if (!(f[i] >= 0 && f[i] <= a->f_max[i]))
            return 0;
    return 1;
}

/* The largest s in [0, 1] with base + s d feasible, base feasible. */
static double largest_step(const mq_allocation *a, const double *base, const double *d)
{
    double s = 1;
    for (int i = 0; i < a->n; i++) {
        double room = d[i] > 0 ? (a->f_max[i] - base[i]) / d[i]
                      : d[i] < 0 ? -base[i] / d[i] : 1;
        if (room < s)
            s = room;
    }
    return s > 0 ? s : 0;
}

/* The collective thrusts F with r + F p feasible, as [*lo, *hi]; 1 when
 * there are any. */
static int thrust_interval(const mq_allocation *a, const double *r, const double *p, double *lo,
                           double *hi)
{
    *lo = -HUGE_VAL;
    *hi = HUGE_VAL;
    for (int i = 0; i < a->n; i++) {
        if (p[i] == 0) {
            if (!(r[i] >= 0 && r[i] <= a->f_max[i]))
                return 0;
            continue;
        }
        double b0 = -r[i] / p[i], b1 = (a->f_max[i] - r[i]) / p[i];
        *lo = fmax(*lo, fmin(b0, b1));
        *hi = fmin(*hi, fmax(b0, b1));
    }
    return *lo <= *hi;
}

/* Stages 2 and 3: the collective thrust nearest F for the roll and pitch
 * part k r (k the largest in [0, 1] that leaves one), into f, yaw left
 * out. Returns the stage that acted. */
static int move_thrust(const mq_allocation *a, double F, const double *rp, const double *pF,
                       double *f)
{
    double r[MQ_ROTORS_MAX], lo, hi, k = 1;
    int stage = 2;
    if (!thrust_interval(a, rp, pF, &lo, &hi)) {
        /* k = 0 leaves F = 0, f = 0: bisect for the largest k that works */
        double ok = 0, bad = 1;
        for (int it = 0; it < 60; it++) {
            double mid = 0.5 * (ok + bad);
            for (int i = 0; i < a->n; i++)
                r[i] = mid * rp[i];
            if (thrust_interval(a, r, pF, &lo, &hi))
                ok = mid;
            else
                bad = mid;
        }
        k = ok;
        stage = 3;
    }
    for (int i = 0; i < a->n; i++)
        r[i] = k * rp[i];
    thrust_interval(a, r, pF, &lo, &hi);
    double Fn = F < lo ? lo : F > hi ? hi : F;
    for (int i = 0; i < a->n; i++)
        f[i] = r[i] + Fn * pF[i];
    return stage;
}

int mq_allocate(const mq_allocation *a, const double w[6], double *f)
{
    int n = a->n;
    for (int i = 0; i < n; i++)
        f[i] = a->pinv[i][2] * w[2] + a->pinv[i][3] * w[3] + a->pinv[i][4] * w[4] +
               a->pinv[i][5] * w[5];
    if (feasible(a, f))
        return 0;
    double pF[MQ_ROTORS_MAX], rp[MQ_ROTORS_MAX], yaw[MQ_ROTORS_MAX];
    for (int i = 0; i < n; i++) {
        pF[i] = a->pinv[i][2];
        rp[i] = a->pinv[i][3] * w[3] + a->pinv[i][4] * w[4];
        yaw[i] = a->pinv[i][5] * w[5];
        f[i] = rp[i] + w[2] * pF[i];
    }
    int stage = feasible(a, f) ? 1 : move_thrust(a, w[2], rp, pF, f);
    double s = largest_step(a, f, yaw);
    int clamped = 0;
    for (int i = 0; i < n; i++) {
        f[i] += s * yaw[i];
        double c = f[i] < 0 ? 0 : f[i] > a->f_max[i] ? a->f_max[i] : f[i];
        clamped |= fabs(c - f[i]) > 1e-9 * a->f_max[i];
        f[i] = c;
    }
    return clamped ? MQ_ALLOCATION_CLAMPED : stage;
}
