/*
 * test_copula.c - the Gaussian copula's map between independent germs and
 * dependent inputs: the Cholesky factor reproduces R, the map keeps each
 * input's marginal (its value at score z is its quantile at Phi(z)), the
 * inverse map gives the germs back, inputs outside a copula keep their own
 * germ and map, and a matrix that is no correlation is refused for the
 * reason it is not one (an indefinite one with its smallest eigenvalue,
 * known in closed form).
 */
#include <stdlib.h>

#include "check.h"
#include "mavuq/uq.h"

enum { D = 5 };

/* a normal, a beta, a gamma and a lognormal in one copula, and an
 * independent uniform */
static const double R[D * D] = {
    1,    0.5,  -0.3, 0.2,  0,
    0.5,  1,    0.4,  -0.1, 0,
    -0.3, 0.4,  1,    0.25, 0,
    0.2,  -0.1, 0.25, 1,    0,
    0,    0,    0,    0,    1,
};

static void check_factor(void)
{
    double L[D * D];
    mq_error err;
    CHECK(mq_correlation_factor(R, D, L, &err) == MQ_OK, "%s", err.msg);
    for (int i = 0; i < D; i++)
        for (int j = 0; j < D; j++) {
            double s = 0;
            for (int k = 0; k < D; k++)
                s += L[i * D + k] * L[j * D + k];
            CHECK_NEAR(s, R[i * D + j], 1e-15);
            if (j > i)
                CHECK(L[i * D + j] == 0, "L[%d][%d] = %g above the diagonal", i, j, L[i * D + j]);
        }
}

/* Refusals, each naming what is wrong. */
static void check_refusals(void)
{
    mq_error err;
    double asym[4] = { 1, 0.5, 0.4, 1 }, diag[4] = { 1, 0.5, 0.5, 0.9 };
    double one[4] = { 1, 1, 1, 1 }, nan_[4] = { 1, NAN, NAN, 1 };
    CHECK(mq_correlation_factor(asym, 2, NULL, &err) != MQ_OK, "asymmetric accepted");
    CHECK_CONTAINS(err.msg, "symmetric");
    CHECK(mq_correlation_factor(diag, 2, NULL, &err) != MQ_OK, "diagonal 0.9 accepted");
    CHECK_CONTAINS(err.msg, "R[2][2]");
    CHECK(mq_correlation_factor(one, 2, NULL, &err) != MQ_OK, "correlation 1 accepted");
    CHECK_CONTAINS(err.msg, "R[1][2]");
    CHECK(mq_correlation_factor(nan_, 2, NULL, &err) != MQ_OK, "nan accepted");
    CHECK_CONTAINS(err.msg, "finite");
    /* 1 + 0.9 M, M = [0 1 1; 1 0 -1; 1 -1 0] of eigenvalues 1, 1, -2: the
     * smallest eigenvalue is 1 - 1.8 = -0.8 */
    double indefinite[9] = { 1, 0.9, 0.9, 0.9, 1, -0.9, 0.9, -0.9, 1 };
    CHECK(mq_correlation_factor(indefinite, 3, NULL, &err) != MQ_OK, "indefinite accepted");
    CHECK_CONTAINS(err.msg, "positive definite");
    CHECK_CONTAINS(err.msg, "-0.8");
}

static void check_map(void)
{
    mq_dist dists[D] = {
        { MQ_DIST_NORMAL, 2, 0.5, 0, 0, MQ_GERM_NORMAL },
        { MQ_DIST_BETA, 2, 5, -1, 3, MQ_GERM_NORMAL },
        { MQ_DIST_GAMMA, 2.5, 0.4, 0, 0, MQ_GERM_NORMAL },
        { MQ_DIST_LOGNORMAL, 0.1, 0.3, 0, 0, MQ_GERM_NORMAL },
        { MQ_DIST_UNIFORM, -1, 4, 0, 0, MQ_GERM_NORMAL },
    };
    mq_error err;
    for (int k = 0; k < D; k++)
        CHECK(mq_dist_prepare(&dists[k], &err) == MQ_OK, "%s", err.msg);
    double L[D * D];
    mq_correlation_factor(R, D, L, &err);
    for (int k = 0; k < D; k++) {
        int coupled = k < 4;
        CHECK(mq_inputs_coupled(L, D, k) == coupled, "input %d coupled: %d", k,
              mq_inputs_coupled(L, D, k));
        CHECK(mq_inputs_germ(dists, L, D, k) ==
                  (coupled ? MQ_GERM_NORMAL : mq_dist_germ(&dists[k])), "input %d's germ", k);
        CHECK(mq_inputs_germ(dists, NULL, D, k) == mq_dist_germ(&dists[k]),
              "input %d's germ without a copula", k);
    }
    double worst = 0;
    for (int trial = 0; trial < 200; trial++) {
        double xi[D], x[D], back[D], z[D] = { 0 };
        for (int k = 0; k < D; k++)
            xi[k] = k < 4 ? mq_germ_quantile(MQ_GERM_NORMAL, mq_random_unit(7, trial, k))
                          : 2 * mq_random_unit(7, trial, k) - 1;
        mq_inputs_values(dists, L, D, xi, x);
        for (int k = 0; k < 4; k++) {
            for (int j = 0; j <= k; j++)
                z[k] += L[k * D + j] * xi[j];
            /* the marginal: x_k is F_k^-1(Phi(z_k)) */
            double u = mq_germ_cdf(MQ_GERM_NORMAL, z[k]);
            CHECK_NEAR(mq_dist_cdf(&dists[k], x[k]), u, 1e-12);
        }
        CHECK_NEAR(x[4], mq_dist_value(&dists[4], xi[4]), 0);
        int bad;
        CHECK(mq_inputs_germs_of(dists, L, D, x, back, &bad, &err) == MQ_OK, "%s", err.msg);
        CHECK(bad == -1, "bad = %d", bad);
        for (int k = 0; k < D; k++)
            worst = fmax(worst, fabs(back[k] - xi[k]));
    }
    printf("copula: the inverse map gives the germs back to %.2g\n", worst);
    CHECK(worst < 1e-9, "round trip to %g", worst);
    double x[D] = { 2, 5, 1, 1, 0 }, xi[D]; /* the beta's support is [-1, 3] */
    int bad;
    CHECK(mq_inputs_germs_of(dists, L, D, x, xi, &bad, &err) != MQ_OK, "5 outside the beta");
    CHECK(bad == 1, "bad = %d", bad);
    CHECK_CONTAINS(err.msg, "[-1, 3]");
    for (int k = 0; k < D; k++)
        mq_dist_release(&dists[k]);
}

int main(void)
{
    check_factor();
    check_refusals();
    check_map();
    return check_report("test_copula");
}
