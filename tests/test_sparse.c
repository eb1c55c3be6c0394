/*
 * test_sparse.c - sparse regression over a candidate basis against facts
 * that do not come from it: a sparse polynomial recovered exactly (support
 * and coefficients) by LARS and OMP from fewer samples than the basis has
 * terms; least squares on every candidate equal to the dense QR fit; the
 * corrected leave-one-out error against its definition computed by brute
 * force (n refits) times the Chapelle factor; a constant output; refusals;
 * the held-out predictions along a path against least squares by LAPACK's
 * dgels on each step's terms, and a kept number of terms.
 */
#include <lapacke.h>
#undef I /* complex.h's, which lapacke.h includes: the inverse below is I */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "test_random.h"
#include "mavuq/uq.h"

/* The n x P design matrix of basis b at n random uniform points (kept in
 * *points, n x d), column-major. */
static double *design_matrix(const mq_basis *b, int n, double **points)
{
    int P = mq_basis_size(b), d = mq_basis_dim(b);
    double *A = malloc(sizeof(double) * (size_t)n * (size_t)P);
    double *xi = malloc(sizeof(double) * (size_t)n * (size_t)d), *psi = malloc(sizeof(double) * P);
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < d; k++)
            xi[i * d + k] = 2 * unit() - 1;
        mq_basis_eval(b, xi + i * d, psi);
        for (int j = 0; j < P; j++)
            A[(size_t)j * n + i] = psi[j];
    }
    free(psi);
    *points = xi;
    return A;
}

/* A polynomial of 6 terms up to degree 8 in 8 inputs, from 120 samples
 * where the basis of degree 8 has 12870 terms. */
static void test_exact_recovery(mq_selector how, const char *name)
{
    enum { D = 8, N = 120 };
    mq_germ germs[D];
    for (int k = 0; k < D; k++)
        germs[k] = MQ_GERM_UNIFORM;
    mq_error err;
    mq_basis *b = mq_basis_new(germs, D, 8, 1, &err);
    CHECK(b != NULL, "%s", err.msg);
    int P = mq_basis_size(b);
    CHECK(P == 12870, "%d terms", P);
    /* terms chosen by their degrees: 1, x3, x1 x5, x2^3 x7, x8^8, x4^2 x6^2 x1 */
    static const int want_alpha[6][D] = { { 0 },
                                          { 0, 0, 1, 0, 0, 0, 0, 0 },
                                          { 1, 0, 0, 0, 1, 0, 0, 0 },
                                          { 0, 3, 0, 0, 0, 0, 1, 0 },
                                          { 0, 0, 0, 0, 0, 0, 0, 8 },
                                          { 1, 0, 0, 2, 0, 2, 0, 0 } };
    static const double want_coef[6] = { 0.7, -1.3, 2.1, 0.9, -0.6, 1.7 };
    int want_term[6];
    for (int t = 0; t < 6; t++) {
        want_term[t] = -1;
        for (int j = 0; j < P; j++) {
            const int *a = mq_basis_term(b, j);
            int same = 1;
            for (int k = 0; k < D; k++)
                same &= a[k] == want_alpha[t][k];
            if (same)
                want_term[t] = j;
        }
        CHECK(want_term[t] >= 0, "term %d not in the basis", t);
    }
    double *xi, *A = design_matrix(b, N, &xi), y[N];
    for (int i = 0; i < N; i++) {
        y[i] = 0;
        for (int t = 0; t < 6; t++)
            y[i] += want_coef[t] * A[(size_t)want_term[t] * N + i];
    }
    mq_sparse *s = mq_sparse_new(N, P, A, &err);
    CHECK(s != NULL, "%s", err.msg);
    int *terms = malloc(sizeof(int) * P);
    double *coef = malloc(sizeof(double) * P);
    mq_selection sel = { 0, terms, coef, NULL, 0, 0 };
    CHECK(mq_sparse_select(s, how, P - 1, NULL, y, &sel, &err) == MQ_OK, "%s", err.msg);
    /* the support, up to terms with coefficients below 1e-10 */
    int kept = 0;
    for (int t = 0; t < sel.nterms; t++) {
        int found = -1;
        for (int u = 0; u < 6; u++)
            if (terms[t] == want_term[u])
                found = u;
        if (found >= 0) {
            kept++;
            CHECK_NEAR(coef[t], want_coef[found], 1e-10);
        } else {
            CHECK(fabs(coef[t]) < 1e-10, "%s: term %d not in the polynomial has coefficient "
                  "%g", name, terms[t], coef[t]);
        }
    }
    CHECK(kept == 6, "%s: %d of the 6 terms kept (%d terms, %d steps)", name, kept,
          sel.nterms, sel.steps);
    CHECK(sel.nterms == 6, "%s: %d terms kept, want 6", name, sel.nterms);
    CHECK(sel.loo < 1e-20, "%s: leave-one-out error %g of an exact fit", name, sel.loo);
    free(terms);
    free(coef);
    free(A);
    free(xi);
    mq_sparse_free(s);
    mq_basis_free(b);
}

/* Least squares on every candidate (MQ_SELECT_ALL) against the dense QR
 * regression, and its corrected leave-one-out error against the
 * definition: n refits without one sample each, times the factor. */
static void test_all_and_loo(void)
{
    enum { D = 3, N = 60 };
    mq_germ germs[D] = { MQ_GERM_UNIFORM, MQ_GERM_UNIFORM, MQ_GERM_UNIFORM };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, D, 3, 1, &err);
    int P = mq_basis_size(b);
    double *xi, *A = design_matrix(b, N, &xi), y[N];
    for (int i = 0; i < N; i++) {
        const double *x = xi + i * D;
        y[i] = sin(3 * x[0]) + x[1] * x[2] * x[2] + 0.3 * exp(x[2]);
    }
    mq_sparse *s = mq_sparse_new(N, P, A, &err);
    int terms[64];
    double coef[64], res[N];
    mq_selection sel = { 0, terms, coef, res, 0, 0 };
    CHECK(mq_sparse_select(s, MQ_SELECT_ALL, P - 1, NULL, y, &sel, &err) == MQ_OK, "%s",
          err.msg);
    CHECK(sel.nterms == P, "%d terms, want %d", sel.nterms, P);
    double cond;
    mq_pce *dense = mq_pce_regression(b, N, xi, 1, y, &cond, &err);
    CHECK(dense != NULL, "%s", err.msg);
    for (int t = 0; t < sel.nterms; t++)
        CHECK_NEAR(coef[t], mq_pce_coefficients(dense, 0)[terms[t]], 1e-12);

    /* brute force: refit without sample l, predict it */
    double mean = 0, var = 0, sum = 0;
    for (int i = 0; i < N; i++)
        mean += y[i] / N;
    for (int i = 0; i < N; i++)
        var += (y[i] - mean) * (y[i] - mean) / N;
    double *xl = malloc(sizeof(double) * N * D), yl[N];
    for (int l = 0; l < N; l++) {
        int m = 0;
        for (int i = 0; i < N; i++)
            if (i != l) {
                for (int k = 0; k < D; k++)
                    xl[m * D + k] = xi[i * D + k];
                yl[m++] = y[i];
            }
        mq_pce *p = mq_pce_regression(b, N - 1, xl, 1, yl, NULL, &err);
        double r = y[l] - mq_pce_eval(p, 0, xi + l * D);
        sum += r * r;
        mq_pce_free(p);
    }
    /* tr((A'A)^-1) by the dense fit's own route: the inverse of A'A */
    double *G = calloc((size_t)P * P, sizeof(double));
    for (int j = 0; j < P; j++)
        for (int k = 0; k < P; k++)
            for (int i = 0; i < N; i++)
                G[j * P + k] += A[(size_t)j * N + i] * A[(size_t)k * N + i];
    /* Gauss-Jordan inverse of G, its trace */
    double *I = calloc((size_t)P * P, sizeof(double));
    for (int j = 0; j < P; j++)
        I[j * P + j] = 1;
    for (int c = 0; c < P; c++) {
        double piv = G[c * P + c];
        for (int k = 0; k < P; k++) {
            G[c * P + k] /= piv;
            I[c * P + k] /= piv;
        }
        for (int r = 0; r < P; r++)
            if (r != c) {
                double f = G[r * P + c];
                for (int k = 0; k < P; k++) {
                    G[r * P + k] -= f * G[c * P + k];
                    I[r * P + k] -= f * I[c * P + k];
                }
            }
    }
    double trace = 0;
    for (int j = 0; j < P; j++)
        trace += I[j * P + j];
    double want = sum / N / var * N / (N - P) * (1 + trace);
    CHECK(fabs(sel.loo - want) <= 1e-8 * want, "corrected LOO %.12g, brute force %.12g",
          sel.loo, want);
    double sq = 0;
    for (int i = 0; i < N; i++)
        sq += res[i] * res[i];
    CHECK(fabs(sq / N / var - sel.loo) <= 1e-10 * sel.loo, "residuals give %.12g, loo %.12g",
          sq / N / var, sel.loo);

    /* a constant output: the constant alone, error 0 */
    for (int i = 0; i < N; i++)
        y[i] = 2.5;
    CHECK(mq_sparse_select(s, MQ_SELECT_LARS, P - 1, NULL, y, &sel, &err) == MQ_OK, "%s",
          err.msg);
    CHECK(sel.nterms == 1 && terms[0] == 0 && coef[0] == 2.5 && sel.loo == 0,
          "constant: %d terms, c0 %g, loo %g", sel.nterms, coef[0], sel.loo);

    /* refusals name the field */
    int bad = P;
    CHECK(mq_sparse_select(s, MQ_SELECT_OMP, 1, &bad, y, &sel, &err) == MQ_ERR_INVALID,
          "a candidate out of range");
    CHECK_CONTAINS(err.msg, "candidates[1]");
    y[3] = NAN;
    CHECK(mq_sparse_select(s, MQ_SELECT_OMP, P - 1, NULL, y, &sel, &err) == MQ_ERR_INVALID,
          "NaN output");
    CHECK_CONTAINS(err.msg, "sample 4");
    A[5] = 3;
    CHECK(mq_sparse_new(N, P, A, &err) == NULL, "a first column that is not 1");
    CHECK_CONTAINS(err.msg, "terms");
    free(G);
    free(I);
    free(xl);
    free(A);
    free(xi);
    mq_pce_free(dense);
    mq_sparse_free(s);
    mq_basis_free(b);
}

/* The interaction cap against counts by hand: in 4 inputs at degree 3,
 * 1 + 4 x 3 terms of one input, 6 pairs x 3 of two ((1,1), (2,1), (1,2)),
 * 4 triples (1,1,1); and every term within the cap. */
static void test_interaction_cap(void)
{
    mq_germ germs[4] = { MQ_GERM_NORMAL, MQ_GERM_UNIFORM, MQ_GERM_NORMAL, MQ_GERM_UNIFORM };
    static const int want[5] = { 35, 13, 31, 35, 35 };
    mq_error err;
    for (int cap = 0; cap <= 4; cap++) {
        mq_basis *b = mq_basis_new_limited(germs, 4, 3, 1, cap, &err);
        CHECK(b != NULL, "%s", err.msg);
        CHECK(mq_basis_size(b) == want[cap], "cap %d: %d terms, want %d", cap, mq_basis_size(b),
              want[cap]);
        for (int j = 0; j < mq_basis_size(b); j++) {
            int used = 0;
            for (int k = 0; k < 4; k++)
                used += mq_basis_term(b, j)[k] > 0;
            CHECK(cap == 0 || used <= cap, "cap %d: term %d uses %d inputs", cap, j, used);
        }
        mq_basis_free(b);
    }
    /* with q = 0.5 and a cap of 2 at degree 4: singles 4 x 4, pairs (1,1) only */
    mq_basis *b = mq_basis_new_limited(germs, 4, 4, 0.5, 2, &err);
    CHECK(b && mq_basis_size(b) == 1 + 16 + 6, "q = 0.5: %d terms", b ? mq_basis_size(b) : -1);
    mq_basis_free(b);
    CHECK(mq_basis_new_limited(germs, 4, 3, 1, -1, &err) == NULL, "a negative cap");
    CHECK_CONTAINS(err.msg, "interaction");
}

/* Cross-validation along the path: a design of 80 samples predicts 25
 * held-out ones at every step; each step's prediction equals the least
 * squares (dgels) of the training samples on that step's terms, which
 * keep = K returns; columns past the path's end repeat its last. */
static void test_held_out_path(mq_selector how, const char *name)
{
    enum { D = 3, N = 80, H = 25, ROOM = 60 };
    mq_germ germs[D] = { MQ_GERM_UNIFORM, MQ_GERM_UNIFORM, MQ_GERM_UNIFORM };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, D, 5, 1, &err);
    int P = mq_basis_size(b);
    double *xi, *A = design_matrix(b, N + H, &xi), *y = malloc(sizeof(double) * (N + H));
    for (int i = 0; i < N + H; i++) {
        const double *x = xi + i * D;
        y[i] = exp(x[0]) * cos(2 * x[1]) + x[2] * x[2] * x[0] + 0.01 * (2 * unit() - 1);
    }
    double *train = malloc(sizeof(double) * N * P), *held = malloc(sizeof(double) * H * P);
    for (int j = 0; j < P; j++) {
        memcpy(train + (size_t)j * N, A + (size_t)j * (N + H), sizeof(double) * N);
        memcpy(held + (size_t)j * H, A + (size_t)j * (N + H) + N, sizeof(double) * H);
    }
    mq_sparse *s = mq_sparse_new(N, P, train, &err);
    double *pred = malloc(sizeof(double) * H * ROOM), *coef = malloc(sizeof(double) * P);
    int *terms = malloc(sizeof(int) * P);
    mq_path_request req = { 0, H, held, ROOM, pred };
    mq_selection sel = { 0, terms, coef, NULL, 0, 0 };
    CHECK(mq_sparse_select_path(s, how, P - 1, NULL, y, &req, &sel, &err) == MQ_OK, "%s: %s",
          name, err.msg);
    int steps = sel.steps;
    CHECK(steps >= 5 && (how == MQ_SELECT_ALL ? steps == P : steps <= N / 2), "%s: %d steps",
          name, steps);
    for (int K = 1; K <= steps && K <= ROOM; K++) {
        mq_path_request keep = { K, 0, NULL, 0, NULL };
        CHECK(mq_sparse_select_path(s, how, P - 1, NULL, y, &keep, &sel, &err) == MQ_OK, "%s",
              err.msg);
        CHECK(sel.nterms == K, "%s: keep %d gave %d terms", name, K, sel.nterms);
        double *Ak = malloc(sizeof(double) * N * K), rhs[N];
        for (int u = 0; u < K; u++)
            memcpy(Ak + (size_t)u * N, train + (size_t)terms[u] * N, sizeof(double) * N);
        memcpy(rhs, y, sizeof rhs);
        CHECK(LAPACKE_dgels(LAPACK_COL_MAJOR, 'N', N, K, 1, Ak, N, rhs, N) == 0, "dgels");
        double worst = 0;
        for (int i = 0; i < H; i++) {
            double v = 0;
            for (int u = 0; u < K; u++)
                v += rhs[u] * held[(size_t)terms[u] * H + i];
            worst = fmax(worst, fabs(v - pred[(size_t)(K - 1) * H + i]));
        }
        CHECK(worst < 1e-9, "%s: step of %d terms predicts %.3g away from dgels", name, K, worst);
        for (int u = 0; u < K; u++)
            CHECK_NEAR(coef[u], rhs[u], 1e-8);
        free(Ak);
    }
    for (int k = steps; k < ROOM; k++)
        CHECK(memcmp(pred + (size_t)k * H, pred + (size_t)(steps - 1) * H, sizeof(double) * H) == 0,
              "%s: column %d past the path's end is not its last", name, k + 1);
    mq_path_request bad = { -1, 0, NULL, 0, NULL };
    CHECK(mq_sparse_select_path(s, how, P - 1, NULL, y, &bad, &sel, &err) == MQ_ERR_INVALID &&
              strstr(err.msg, "keep:"), "%s: keep = -1: %s", name, err.msg);
    mq_path_request no_buffer = { 0, H, held, ROOM, NULL };
    CHECK(mq_sparse_select_path(s, how, P - 1, NULL, y, &no_buffer, &sel, &err) ==
              MQ_ERR_INVALID && strstr(err.msg, "held:"), "%s: no buffer: %s", name, err.msg);
    mq_sparse_free(s);
    mq_basis_free(b);
    free(xi);
    free(A);
    free(y);
    free(train);
    free(held);
    free(pred);
    free(coef);
    free(terms);
}

int main(void)
{
    test_interaction_cap();
    test_exact_recovery(MQ_SELECT_LARS, "lars");
    test_exact_recovery(MQ_SELECT_OMP, "omp");
    test_all_and_loo();
    test_held_out_path(MQ_SELECT_LARS, "lars");
    test_held_out_path(MQ_SELECT_OMP, "omp");
    test_held_out_path(MQ_SELECT_ALL, "all");
    return check_report("test_sparse");
}
