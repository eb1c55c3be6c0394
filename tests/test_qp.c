/*
 * test_qp.c - the dual active-set QP solver: the KKT conditions on random
 * and degenerate problems of the MPC's size, the optimum found by
 * enumerating every active set on tiny problems, infeasibility, warm
 * starts that agree with cold starts, and batches of solvers that give
 * each lane its own solve's bits.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "linsolve.h"
#include "mavuq/qp.h"

static double uniform(double a, double b)
{
    return a + (b - a) * (rand() / (RAND_MAX + 1.0));
}

static double gauss(void)
{
    double u = uniform(1e-12, 1), v = uniform(0, 1);
    return sqrt(-2 * log(u)) * cos(2 * MQ_PI * v);
}

/* A random symmetric positive definite n x n matrix: M'M + n I / 10. */
static void random_spd(int n, double *H)
{
    double *M = malloc(sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < n * n; i++)
        M[i] = gauss();
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
            double s = i == j ? n / 10.0 : 0;
            for (int k = 0; k < n; k++)
                s += M[k * n + i] * M[k * n + j];
            H[i * n + j] = s;
        }
    free(M);
}

/* The KKT conditions of min 1/2 x'Hx + g'x, Cx <= d at (x, lambda), each to
 * tol relative to the problem's scale. */
static void check_kkt(int n, int m, const double *H, const double *g, const double *C,
                      const double *d, const double *x, const double *lambda, double tol,
                      const char *what)
{
    double scale = 1, stat = 0, primal = 0, dual = 0, comp = 0;
    for (int i = 0; i < n; i++)
        scale = fmax(scale, fabs(g[i]));
    for (int i = 0; i < n; i++) {
        double r = g[i];
        for (int j = 0; j < n; j++)
            r += H[i * n + j] * x[j];
        for (int k = 0; k < m; k++)
            r += C[k * n + i] * lambda[k];
        stat = fmax(stat, fabs(r));
    }
    for (int k = 0; k < m; k++) {
        double s = -d[k];
        for (int j = 0; j < n; j++)
            s += C[k * n + j] * x[j];
        primal = fmax(primal, s);
        dual = fmax(dual, -lambda[k]);
        comp = fmax(comp, fabs(lambda[k] * s));
    }
    CHECK(stat <= tol * scale, "%s: stationarity %g", what, stat);
    CHECK(primal <= tol, "%s: primal infeasibility %g", what, primal);
    CHECK(dual <= tol, "%s: negative multiplier %g", what, -dual);
    CHECK(comp <= tol * scale, "%s: complementarity %g", what, comp);
}

/* Solve and check KKT; returns the number of active constraints. */
static int solve_and_check(int n, int m, const double *H, const double *g, const double *C,
                           const double *d, const char *what)
{
    char msg[128];
    mq_qp *qp = mq_qp_new(n, m, H, C, NULL, msg, sizeof msg);
    CHECK(qp != NULL, "%s", msg);
    if (!qp)
        return 0;
    double *x = malloc(sizeof(double) * (size_t)n), *lam = malloc(sizeof(double) * (size_t)m);
    mq_qp_status st = mq_qp_solve(qp, g, d, x, lam);
    CHECK(st == MQ_QP_SOLVED, "%s: status %d", what, st);
    check_kkt(n, m, H, g, C, d, x, lam, 1e-9, what);
    int active = mq_qp_active_count(qp);
    free(x);
    free(lam);
    mq_qp_free(qp);
    return active;
}

/* Random feasible problems of the MPC's size, with strong linear terms so
 * that many constraints are active. */
static void test_random_mpc_size(void)
{
    int n = 60;
    for (int trial = 0; trial < 12; trial++) {
        int m = 120 + 40 * (trial % 3);
        double *H = malloc(sizeof(double) * 3600), *C = malloc(sizeof(double) * (size_t)(m * n));
        double g[60], x0[60], *d = malloc(sizeof(double) * (size_t)m);
        random_spd(n, H);
        for (int i = 0; i < n; i++) {
            x0[i] = gauss();
            g[i] = 30 * gauss();
        }
        for (int k = 0; k < m; k++) {
            double s = 0;
            for (int j = 0; j < n; j++) {
                C[k * n + j] = gauss();
                s += C[k * n + j] * x0[j];
            }
            d[k] = s + uniform(0, 2); /* x0 is feasible */
        }
        char what[64];
        snprintf(what, sizeof what, "random n=60 m=%d #%d", m, trial);
        int active = solve_and_check(n, m, H, g, C, d, what);
        CHECK(active >= 5, "%s: only %d active", what, active);
        free(H);
        free(C);
        free(d);
    }
}

/* Duplicate rows, redundant rows (sums of others) and a box whose corner
 * holds the optimum, so that all n bounds are active at once. */
static void test_degenerate(void)
{
    int n = 30, m = 4 * n;
    double *H = malloc(sizeof(double) * (size_t)(n * n)), *C = calloc((size_t)(m * n), sizeof(double));
    double *d = malloc(sizeof(double) * (size_t)m), g[30];
    random_spd(n, H);
    for (int i = 0; i < n; i++) {
        C[i * n + i] = 1;            /* x_i <= 1 */
        d[i] = 1;
        C[(n + i) * n + i] = -1;     /* x_i >= -1 */
        d[n + i] = 1;
        C[(2 * n + i) * n + i] = 1;  /* a duplicate of x_i <= 1 */
        d[2 * n + i] = 1;
        g[i] = -200 - 50 * uniform(0, 1);
    }
    for (int i = 0; i < n; i++) { /* x_i + x_{i+1} <= 2, redundant with the box */
        int j = (i + 1) % n;
        C[(3 * n + i) * n + i] = 1;
        C[(3 * n + i) * n + j] = 1;
        d[3 * n + i] = 2;
    }
    int active = solve_and_check(n, m, H, g, C, d, "degenerate box corner");
    CHECK(active == n, "active %d, want %d (the independent bounds)", active, n);
    free(H);
    free(C);
    free(d);
}

/* The optimum by enumeration: the active set whose KKT system gives a
 * feasible x with non-negative multipliers. Returns 0 when none does. */
static int enumerate(int n, int m, const double *H, const double *g, const double *C,
                     const double *d, double *xbest)
{
    for (int set = 0; set < (1 << m); set++) {
        int S[6], k = 0;
        for (int i = 0; i < m; i++)
            if (set & (1 << i))
                S[k++] = i;
        if (k > n)
            continue;
        int dim = n + k;
        double A[81], b[9];
        for (int i = 0; i < dim * dim; i++)
            A[i] = 0;
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < n; j++)
                A[i * dim + j] = H[i * n + j];
            for (int a = 0; a < k; a++) {
                A[i * dim + n + a] = C[S[a] * n + i];
                A[(n + a) * dim + i] = C[S[a] * n + i];
            }
            b[i] = -g[i];
        }
        for (int a = 0; a < k; a++)
            b[n + a] = d[S[a]];
        if (!linsolve(dim, A, b))
            continue;
        int ok = 1;
        for (int a = 0; a < k; a++)
            ok &= b[n + a] >= -1e-12;
        for (int r = 0; r < m && ok; r++) {
            double s = -d[r];
            for (int j = 0; j < n; j++)
                s += C[r * n + j] * b[j];
            ok &= s <= 1e-10;
        }
        if (ok) {
            for (int j = 0; j < n; j++)
                xbest[j] = b[j];
            return 1;
        }
    }
    return 0;
}

static void test_tiny_enumeration(void)
{
    int compared = 0;
    for (int trial = 0; trial < 400; trial++) {
        int n = 1 + trial % 3, m = 1 + (trial / 3) % 6;
        double H[9], g[3], C[18], d[6], x0[3], x[3], xe[3];
        random_spd(n, H);
        for (int i = 0; i < n; i++) {
            g[i] = 3 * gauss();
            x0[i] = gauss();
        }
        for (int k = 0; k < m; k++) {
            double s = 0;
            for (int j = 0; j < n; j++) {
                C[k * n + j] = gauss();
                s += C[k * n + j] * x0[j];
            }
            d[k] = s + uniform(0, 1);
        }
        mq_qp *qp = mq_qp_new(n, m, H, C, NULL, NULL, 0);
        CHECK(mq_qp_solve(qp, g, d, x, NULL) == MQ_QP_SOLVED, "tiny #%d", trial);
        mq_qp_free(qp);
        if (!enumerate(n, m, H, g, C, d, xe)) {
            CHECK(0, "tiny #%d: enumeration found no optimum", trial);
            continue;
        }
        for (int j = 0; j < n; j++)
            CHECK_NEAR(x[j], xe[j], 1e-9 * (1 + fabs(xe[j])));
        compared++;
    }
    CHECK(compared == 400, "compared %d", compared);
}

static void test_infeasible(void)
{
    double H[4] = { 2, 0, 0, 2 }, g[2] = { 1, 1 }, x[2];
    double C[6] = { 1, 0, -1, 0, 0, 1 }, d[3] = { -1, -1, 5 }; /* x1 <= -1 and x1 >= 1 */
    mq_qp *qp = mq_qp_new(2, 3, H, C, NULL, NULL, 0);
    CHECK(mq_qp_solve(qp, g, d, x, NULL) == MQ_QP_INFEASIBLE, "contradictory bounds");
    d[0] = d[1] = 1; /* now -1 <= x1 <= 1: feasible again after an infeasible solve */
    CHECK(mq_qp_solve(qp, g, d, x, NULL) == MQ_QP_SOLVED, "feasible after infeasible");
    CHECK_NEAR(x[0], -0.5, 1e-12);
    mq_qp_free(qp);

    char msg[128];
    double notpd[4] = { 1, 2, 2, 1 };
    CHECK(mq_qp_new(2, 0, notpd, NULL, NULL, msg, sizeof msg) == NULL, "indefinite H accepted");
    CHECK_CONTAINS(msg, "positive definite");
}

/* A sequence of problems sharing H and C: warm starts give the cold-start
 * solution. */
static void test_warm_start(void)
{
    int n = 60, m = 120;
    double *H = malloc(sizeof(double) * 3600), *C = malloc(sizeof(double) * (size_t)(m * n));
    double d[120], g[60], xw[60], xc[60];
    random_spd(n, H);
    for (int k = 0; k < m; k++) {
        for (int j = 0; j < n; j++)
            C[k * n + j] = gauss();
        d[k] = uniform(0.5, 2); /* x = 0 feasible */
    }
    mq_qp_settings cold = mq_qp_settings_default(n, m);
    cold.warm_start = 0;
    mq_qp *warm = mq_qp_new(n, m, H, C, NULL, NULL, 0);
    mq_qp *fresh = mq_qp_new(n, m, H, C, &cold, NULL, 0);
    for (int i = 0; i < n; i++)
        g[i] = 20 * gauss();
    int fewer = 0;
    for (int step = 0; step < 50; step++) {
        for (int i = 0; i < n; i++)
            g[i] += 2 * gauss(); /* a slowly moving problem */
        CHECK(mq_qp_solve(warm, g, d, xw, NULL) == MQ_QP_SOLVED, "warm step %d", step);
        int iw = mq_qp_iterations(warm);
        CHECK(mq_qp_solve(fresh, g, d, xc, NULL) == MQ_QP_SOLVED, "cold step %d", step);
        fewer += iw < mq_qp_iterations(fresh);
        for (int i = 0; i < n; i++)
            CHECK_NEAR(xw[i], xc[i], 1e-9 * (1 + fabs(xc[i])));
    }
    CHECK(fewer > 25, "warm start took fewer iterations in only %d of 50 solves", fewer);
    mq_qp_free(warm);
    mq_qp_free(fresh);
    free(H);
    free(C);
}

/* An MPC-shaped problem: n = 3 N inputs, each row of C on one input's
 * three components. */
static void sparse_problem(int n, int m, double *H, double *C)
{
    random_spd(n, H);
    memset(C, 0, sizeof(double) * (size_t)(m * n));
    for (int k = 0; k < m; k++) {
        int at = 3 * (k % (n / 3));
        for (int a = 0; a < 3; a++)
            C[k * n + at + a] = gauss();
    }
}

/* A batch of four solvers against four twins solved one at a time, over a
 * sequence whose linear terms mostly leave the constraints slack and now
 * and then make some bind (so that lanes hold active sets, and rotated J
 * after they drop them), with lanes left out, a non-finite linear term and
 * a batch of three: the same x, status, iterations and active sets, bit
 * for bit. Solvers of different problems do not batch. */
static void test_batch_solves(void)
{
    enum { N = 30, M = 60 };
    double *H = malloc(sizeof(double) * N * N), *C = malloc(sizeof(double) * M * N);
    sparse_problem(N, M, H, C);
    for (int lanes = MQ_BATCH; lanes >= MQ_BATCH - 1; lanes--) {
        mq_qp *qp[MQ_BATCH], *twin[MQ_BATCH];
        double d[MQ_BATCH][M], g[N * MQ_BATCH], x[N * MQ_BATCH], gl[N], xl[N];
        const double *dl[MQ_BATCH];
        for (int l = 0; l < MQ_BATCH; l++) {
            qp[l] = mq_qp_new(N, M, H, C, NULL, NULL, 0);
            twin[l] = mq_qp_new(N, M, H, C, NULL, NULL, 0);
            for (int k = 0; k < M; k++)
                d[l][k] = uniform(0.5, 2); /* x = 0 feasible */
            dl[l] = d[l];
        }
        mq_qp_batch *b = mq_qp_batch_new(qp, lanes);
        CHECK(b != NULL, "a batch of %d solvers of one problem", lanes);
        int differ = 0, bound = 0;
        for (int step = 0; step < 300 && b; step++) {
            int solve[MQ_BATCH];
            double scale = step % 7 == 3 ? 40 : 0.3;
            for (int l = 0; l < MQ_BATCH; l++) {
                solve[l] = step % 11 != l + 2;
                for (int i = 0; i < N; i++)
                    g[i * MQ_BATCH + l] = scale * (1 + l) * gauss();
            }
            if (step == 150)
                g[5 * MQ_BATCH + 1] = INFINITY;
            memset(x, 0, sizeof x);
            mq_qp_status st[MQ_BATCH];
            mq_qp_batch_solve(b, solve, g, dl, x, st);
            for (int l = 0; l < lanes; l++) {
                if (!solve[l])
                    continue;
                for (int i = 0; i < N; i++)
                    gl[i] = g[i * MQ_BATCH + l];
                mq_qp_status want = mq_qp_solve(twin[l], gl, d[l], xl, NULL);
                for (int i = 0; i < N; i++)
                    differ += memcmp(&xl[i], &x[i * MQ_BATCH + l], sizeof(double)) != 0;
                differ += want != st[l] || mq_qp_iterations(twin[l]) != mq_qp_iterations(qp[l]) ||
                          mq_qp_active_count(twin[l]) != mq_qp_active_count(qp[l]);
                bound += mq_qp_active_count(twin[l]) > 0;
            }
        }
        CHECK(differ == 0, "batch of %d: %d values or statuses differ from the solves alone",
              lanes, differ);
        CHECK(bound > 50, "batch of %d: constraints bound in only %d solves", lanes, bound);
        mq_qp_batch_free(b);
        for (int l = 0; l < MQ_BATCH; l++) {
            mq_qp_free(qp[l]);
            mq_qp_free(twin[l]);
        }
    }
    mq_qp *pair[2] = { mq_qp_new(N, M, H, C, NULL, NULL, 0), NULL };
    C[7] += 1; /* another problem */
    pair[1] = mq_qp_new(N, M, H, C, NULL, NULL, 0);
    CHECK(mq_qp_batch_new(pair, 2) == NULL, "solvers of different C in one batch");
    mq_qp_free(pair[1]);
    C[7] -= 1;
    H[1] += 1e-9;
    H[N] += 1e-9;
    pair[1] = mq_qp_new(N, M, H, C, NULL, NULL, 0);
    CHECK(mq_qp_batch_new(pair, 2) == NULL, "solvers of different H in one batch");
    mq_qp_free(pair[0]);
    mq_qp_free(pair[1]);
    free(H);
    free(C);
}

int main(void)
{
    srand(2024);
    test_random_mpc_size();
    test_degenerate();
    test_tiny_enumeration();
    test_infeasible();
    test_warm_start();
    test_batch_solves();
    return check_report("test_qp");
}
