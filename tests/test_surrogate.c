/*
 * test_surrogate.c - surrogate methods as components: the built-in PCE
 * surrogates give, bit for bit, what the PCE engine gives on the same
 * samples (regression on the Ishigami function, projection on a tensor
 * grid); the generic defaults of the optional ops (moments and Sobol
 * indices from draws, 10-fold cross-validation) against the analytic
 * values of a linear model and a cross-validation worked out here; saving
 * and loading a PCE; the plans and refusals; the example surrogate of
 * plugins/examples against the moments of a quadratic by Gauss quadrature;
 * and a method whose values are NaN away from the germs' origin, whose save
 * overflows its buffer: the defaults drawn of it, the quantiles,
 * probabilities and samples of its result, and its save are refused naming
 * it.
 */
#define _GNU_SOURCE /* RTLD_DEFAULT */
#include <dlfcn.h>
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "test_random.h"
#include "mavuq/uq.h"

static const double PI = MQ_PI;

static mq_registry *reg;

/* OpenBLAS's setter of its thread count, found in the process (NULL with
 * another BLAS): the engine is asked with the thread count of a fit, and
 * the policy of fits is seen from a count of 2. */
static void (*set_blas_threads)(int);

static void blas_threads_to(int n)
{
    if (set_blas_threads)
        set_blas_threads(n);
}

static const mq_component *method(const char *name)
{
    mq_error err;
    const mq_component *c = mq_registry_find(reg, MQ_KIND_SURROGATE, name, &err);
    if (!c) {
        fprintf(stderr, "%s\n", err.msg);
        exit(2);
    }
    return c;
}

/* Options of c with order (and its defaults otherwise). */
static mq_params *options(const mq_component *c, int order)
{
    mq_params *p = mq_params_new(&c->schema);
    int i = mq_params_index(p, "order", NULL);
    double x = order;
    if (i >= 0)
        mq_params_set(p, i, &x, 1, NULL);
    return p;
}

/* A study of design d over inputs, with the scalar outputs "f" and "g"
 * of f and g at every point (g may be NULL: only "f"). */
static mq_study *study_of(const mq_design *d, const mq_dist *inputs,
                          double (*f)(const double *), double (*g)(const double *))
{
    const char *names[2] = { "f", "g" }, *units[2] = { "m", "" };
    mq_study_shape shape = { 0, NULL, 0, NULL, NULL, g ? 2 : 1, names, units, inputs, NULL, NULL };
    mq_error err;
    mq_study *s = mq_study_new(d, &shape, 1e9, &err);
    CHECK(s != NULL, "%s", err.msg);
    for (int i = 0; i < d->n; i++) {
        double xi[8], phys[8], y[2];
        for (int k = 0; k < d->d; k++) {
            xi[k] = d->xi[(size_t)i * (size_t)d->d + k];
            phys[k] = mq_dist_value(&inputs[k], xi[k]);
        }
        y[0] = f(phys);
        if (g)
            y[1] = g(phys);
        mq_study_set(s, i, y);
    }
    return s;
}

static double ishigami(const double *x)
{
    return sin(x[0]) + 7 * sin(x[1]) * sin(x[1]) + 0.1 * pow(x[2], 4) * sin(x[0]);
}

/* A smooth function of one input, not a polynomial. */
static double ishigami_1d(const double *x)
{
    return sin(3 * x[0]) + x[0];
}

static double product(const double *x)
{
    return x[0] * x[1] + x[2];
}

/* The surrogate and the engine agree bit for bit on the moments, Sobol
 * indices, LOO errors and values of every output. */
static void expect_same(mq_surrogate *s, const mq_pce *p, int nout, int d)
{
    double S[8], ST[8], E[8], ET[8];
    for (int k = 0; k < nout; k++) {
        double mean, var;
        mq_error err;
        CHECK(mq_surrogate_moments(s, k, &mean, &var, &err) == MQ_OK, "%s", err.msg);
        CHECK(mean == mq_pce_mean(p, k) && var == mq_pce_variance(p, k),
              "output %d: moments %.17g %.17g, engine %.17g %.17g", k, mean, var,
              mq_pce_mean(p, k), mq_pce_variance(p, k));
        CHECK(mq_surrogate_sobol(s, k, S, ST, &err) == MQ_OK, "%s", err.msg);
        mq_pce_sobol(p, k, E, ET);
        CHECK(memcmp(S, E, sizeof(double) * (size_t)d) == 0 &&
                  memcmp(ST, ET, sizeof(double) * (size_t)d) == 0,
              "output %d: Sobol indices differ from the engine's", k);
        double loo = mq_surrogate_validation(s, k), want = mq_pce_loo(p, k);
        CHECK(loo == want || (isnan(loo) && isnan(want)), "output %d: LOO %.17g, engine %.17g",
              k, loo, want);
        double xi[3] = { 0.3, -0.7, 0.2 }, y;
        CHECK(mq_surrogate_eval(s, 1, xi, k, 1, &y, &err) == MQ_OK, "%s", err.msg);
        CHECK(y == mq_pce_eval(p, k, xi), "output %d: value %.17g, engine %.17g", k, y,
              mq_pce_eval(p, k, xi));
    }
}

static void test_same_as_engine(void)
{
    mq_dist in[3];
    mq_germ germs[3];
    for (int k = 0; k < 3; k++) {
        in[k] = (mq_dist){ MQ_DIST_UNIFORM, -PI, PI, 0, 0, MQ_GERM_NORMAL };
        germs[k] = MQ_GERM_UNIFORM;
    }
    mq_error err;
    int blas = mq_blas_threads();
    blas_threads_to(1); /* the engine's sums as a fit's, which runs the BLAS on one thread */
    /* regression on 400 LHS points, order 8 */
    mq_design d;
    CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, 3, 400, 7, &d, &err) == MQ_OK, "%s", err.msg);
    mq_study *study = study_of(&d, in, ishigami, product);
    const mq_component *reg_m = method("pce_regression");
    mq_params *opt = options(reg_m, 8);
    mq_surrogate *s = mq_surrogate_fit(reg_m, opt, study, &err);
    CHECK(s != NULL, "%s", err.msg);
    mq_basis *b = mq_basis_new(germs, 3, 8, 1, &err);
    double *Y = malloc(sizeof(double) * 2 * 400), cond;
    for (int i = 0; i < 400; i++) {
        Y[i] = mq_study_value(study, i, 0);
        Y[400 + i] = mq_study_value(study, i, 1);
    }
    mq_pce *p = mq_pce_regression(b, 400, d.xi, 2, Y, &cond, &err);
    CHECK(p != NULL, "%s", err.msg);
    expect_same(s, p, 2, 3);
    CHECK(mq_surrogate_report(s)->condition == cond, "condition %.17g, engine %.17g",
          mq_surrogate_report(s)->condition, cond);
    CHECK(mq_surrogate_validation_is_own(s), "the PCE's LOO is its own");
    const int *deg;
    const double *coef;
    CHECK(mq_surrogate_expansion(s, 1, &deg, &coef) == mq_basis_size(b) &&
              memcmp(coef, mq_pce_coefficients(p, 1), sizeof(double) * (size_t)mq_basis_size(b))
                  == 0 &&
              memcmp(deg, mq_basis_term(b, 0), sizeof(int) * 3 * (size_t)mq_basis_size(b)) == 0,
          "the expansion is the engine's");

    /* saved and loaded back: the same bits */
    size_t len;
    CHECK(mq_surrogate_save(s, NULL, 0, &len, &err) == MQ_OK, "%s", err.msg);
    unsigned char *bytes = malloc(len);
    size_t len2;
    CHECK(mq_surrogate_save(s, bytes, len, &len2, &err) == MQ_OK && len2 == len, "save");
    mq_surrogate *back = mq_surrogate_load(reg_m, opt, study, bytes, len, NULL, &err);
    CHECK(back != NULL, "%s", err.msg);
    if (back)
        expect_same(back, p, 2, 3);
    mq_surrogate_free(back);
    bytes[3] ^= 1;
    CHECK(mq_surrogate_load(reg_m, opt, study, bytes, len, NULL, &err) == NULL, "bad bytes loaded");
    CHECK_CONTAINS(err.msg, "expected a saved PCE");
    bytes[3] ^= 1;
    CHECK(mq_surrogate_load(reg_m, opt, study, bytes, len - 8, NULL, &err) == NULL,
          "short bytes loaded");
    CHECK_CONTAINS(err.msg, "bytes");
    free(bytes);

    /* a plan: as many samples as terms */
    mq_fit_plan plan;
    CHECK(mq_surrogate_plan(reg_m, opt, NULL, 3, germs, &plan, &err) == MQ_OK, "%s", err.msg);
    CHECK(plan.min_samples == mq_basis_size(b) && plan.level == 0, "plan %d", plan.min_samples);
    CHECK_CONTAINS(plan.what, "165 terms of order 8 in 3 inputs");
    mq_pce_free(p);
    mq_basis_free(b);
    mq_surrogate_free(s);
    mq_params_free(opt);

    /* projection on a tensor grid of level 6, order 5; refused on a sampling design */
    const mq_component *proj = method("pce_projection");
    opt = options(proj, 5);
    CHECK(mq_surrogate_fit(proj, opt, study, &err) == NULL, "projection on LHS points");
    CHECK_CONTAINS(err.msg, "quadrature");
    CHECK(mq_surrogate_plan(proj, opt, NULL, 3, germs, &plan, &err) == MQ_OK && plan.level == 6,
          "projection's level %d", plan.level);
    mq_study_free(study);
    mq_design_free(&d);
    mq_design q;
    CHECK(mq_design_quadrature(MQ_DESIGN_TENSOR, germs, 3, 6, &q, &err) == MQ_OK, "%s", err.msg);
    study = study_of(&q, in, ishigami, product);
    s = mq_surrogate_fit(proj, opt, study, &err);
    CHECK(s != NULL, "%s", err.msg);
    b = mq_basis_new(germs, 3, 5, 1, &err);
    Y = realloc(Y, sizeof(double) * 2 * (size_t)q.n);
    for (int i = 0; i < q.n; i++) {
        Y[i] = mq_study_value(study, i, 0);
        Y[q.n + i] = mq_study_value(study, i, 1);
    }
    p = mq_pce_projection(b, &q, 2, Y, &err);
    expect_same(s, p, 2, 3);
    /* a failed point: projection needs them all */
    mq_study_fail(study, 5, "test");
    CHECK(mq_surrogate_fit(proj, opt, study, &err) == NULL, "projection with a failed point");
    CHECK_CONTAINS(err.msg, "every quadrature point");
    mq_pce_free(p);
    mq_basis_free(b);
    mq_surrogate_free(s);
    mq_params_free(opt);
    mq_study_free(study);
    mq_design_free(&q);
    free(Y);
    blas_threads_to(blas);
}

/* ---- a surrogate with the required ops only -------------------------------- */

enum { LINEAR_D = 3 };

/* y = c_0 + sum c_k xi_k by least squares on the normal equations of the
 * (d + 1) columns, solved by Gauss-Jordan: enough for a test. */
typedef struct {
    int nout;
    double c[8][LINEAR_D + 1];
} linear;

static void *linear_fit(const mq_component *component, const mq_value *options,
                        const mq_fit_data *data, mq_fit_report *report, char *err,
                        size_t errlen)
{
    (void)component, (void)options, (void)report;
    enum { P = LINEAR_D + 1 };
    if (data->d != LINEAR_D || data->nout > 8 || data->n < P) {
        data->host->error(err, errlen, "linear: expected %d germs, at most 8 outputs and %d "
                          "samples", LINEAR_D, P);
        return NULL;
    }
    linear *l = calloc(1, sizeof *l);
    l->nout = data->nout;
    for (int k = 0; k < data->nout; k++) {
        double M[P][P + 1] = { { 0 } };
        for (int i = 0; i < data->n; i++) {
            double row[P] = { 1 };
            for (int j = 0; j < LINEAR_D; j++)
                row[j + 1] = data->xi[(size_t)i * LINEAR_D + j];
            for (int a = 0; a < P; a++) {
                for (int b = 0; b < P; b++)
                    M[a][b] += row[a] * row[b];
                M[a][P] += row[a] * data->y[(size_t)k * (size_t)data->n + (size_t)i];
            }
        }
        for (int a = 0; a < P; a++)
            for (int r = 0; r < P; r++)
                if (r != a) {
                    double f = M[r][a] / M[a][a];
                    for (int b = 0; b <= P; b++)
                        M[r][b] -= f * M[a][b];
                }
        for (int a = 0; a < P; a++)
            l->c[k][a] = M[a][P] / M[a][a];
    }
    return l;
}

static void linear_eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    const linear *l = self;
    for (int k = 0; k < nk; k++)
        for (int i = 0; i < n; i++) {
            double y = l->c[k0 + k][0];
            for (int j = 0; j < LINEAR_D; j++)
                y += l->c[k0 + k][j + 1] * xi[(size_t)i * LINEAR_D + j];
            out[(size_t)k * n + i] = y;
        }
}

static const mq_surrogate_ops linear_ops = {
    .size = sizeof linear_ops, .family = "linear", .fit = linear_fit, .destroy = free,
    .eval = linear_eval,
};

static const mq_component linear_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "linear", "0.1",
    "test: a linear surface, the required ops only", { NULL, 0, NULL, 0 },
    { .surrogate = &linear_ops }, NULL,
};

static const double lin_b[LINEAR_D] = { 2, -1, 0.5 };

/* 3 + 2 x1 - x2 + 0.5 x3 in the germs of normal inputs N(0, 1). */
static double linear_function(const double *x)
{
    return 3 + lin_b[0] * x[0] + lin_b[1] * x[1] + lin_b[2] * x[2];
}

/* The same with a deterministic wiggle, so that a linear fit has errors. */
static double wiggly(const double *x)
{
    return linear_function(x) + 0.3 * sin(3 * x[0] * x[1]);
}

/* A study of n Monte Carlo points (seed) in LINEAR_D inputs N(0, 1), of
 * the outputs linear_function and g (may be NULL); its design into *d, its
 * germs into germs. */
static mq_study *normal_study(int n, uint64_t seed, double (*g)(const double *),
                              mq_germ *germs, mq_design *d)
{
    mq_dist in[LINEAR_D];
    for (int k = 0; k < LINEAR_D; k++) {
        in[k] = (mq_dist){ MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL };
        germs[k] = MQ_GERM_NORMAL;
    }
    mq_error err;
    CHECK(mq_design_sample(MQ_DESIGN_MC, germs, LINEAR_D, n, seed, d, &err) == MQ_OK, "%s",
          err.msg);
    return study_of(d, in, linear_function, g);
}

static void test_defaults(void)
{
    mq_error err;
    CHECK(mq_registry_add(reg, &linear_component, "test", &err) == MQ_OK, "%s", err.msg);
    const mq_component *c = method("linear");
    mq_params *opt = mq_params_new(&c->schema);
    mq_germ germs[LINEAR_D];
    mq_design d;
    mq_study *study = normal_study(200, 11, wiggly, germs, &d);
    mq_surrogate *s = mq_surrogate_fit(c, opt, study, &err);
    CHECK(s != NULL, "%s", err.msg);

    /* moments from 20000 draws: within 4 standard errors of the analytic ones */
    double var = 0, mean, v, S[LINEAR_D], ST[LINEAR_D];
    for (int k = 0; k < LINEAR_D; k++)
        var += lin_b[k] * lin_b[k];
    CHECK(mq_surrogate_moments(s, 0, &mean, &v, &err) == MQ_OK, "%s", err.msg);
    double n = MQ_SURROGATE_DRAWS;
    CHECK(fabs(mean - 3) < 4 * sqrt(var / n), "default mean %.6f, analytic 3", mean);
    CHECK(fabs(v - var) < 4 * var * sqrt(2 / n), "default variance %.6f, analytic %.6f", v, var);
    /* Sobol: b_k^2 / var, and no interactions */
    CHECK(mq_surrogate_sobol(s, 0, S, ST, &err) == MQ_OK, "%s", err.msg);
    for (int k = 0; k < LINEAR_D; k++) {
        double want = lin_b[k] * lin_b[k] / var;
        CHECK(fabs(S[k] - want) < 0.005 && fabs(ST[k] - want) < 0.005,
              "default Sobol of input %d: %.4f, %.4f, analytic %.4f", k + 1, S[k], ST[k], want);
        printf("input %d: default S %.4f, ST %.4f, analytic %.4f\n", k + 1, S[k], ST[k], want);
    }
    printf("default moments: mean %.5f (3), variance %.5f (%.5f)\n", mean, v, var);

    /* cross-validation: about 0 for the exact linear output; for the
     * wiggly one, what refitting by hand on the folds gives */
    CHECK(!mq_surrogate_validation_is_own(s), "the linear test surrogate has no validation");
    double cv0 = mq_surrogate_validation(s, 0), cv1 = mq_surrogate_validation(s, 1);
    CHECK(cv0 >= 0 && cv0 < 1e-20, "cross-validation of an exact fit: %g", cv0);
    double sse = 0, ys = 0, yy = 0;
    for (int f = 0; f < 10; f++) {
        /* the fold's fit by this test's own least squares */
        double *xi = malloc(sizeof(double) * 200 * LINEAR_D), *y = malloc(sizeof(double) * 200);
        int m = 0;
        for (int i = 0; i < 200; i++)
            if (i % 10 != f) {
                memcpy(xi + (size_t)m * LINEAR_D, mq_study_point(study, i),
                       sizeof(double) * LINEAR_D);
                y[m++] = mq_study_value(study, i, 1);
            }
        mq_fit_data data = { sizeof data, mq_host_services(), NULL, LINEAR_D, germs, m, xi, NULL,
                             1, y, 0, 0, 1, 1 };
        char msg[MQ_ERRMSG_SIZE];
        linear *l = linear_fit(c, NULL, &data, NULL, msg, sizeof msg);
        for (int i = f; i < 200; i += 10) {
            double pred;
            linear_eval(l, 1, mq_study_point(study, i), 0, 1, &pred);
            double e = mq_study_value(study, i, 1) - pred;
            sse += e * e;
        }
        free(l);
        free(xi);
        free(y);
    }
    for (int i = 0; i < 200; i++) {
        ys += mq_study_value(study, i, 1);
        yy += mq_study_value(study, i, 1) * mq_study_value(study, i, 1);
    }
    double pop = yy / 200 - (ys / 200) * (ys / 200), want = sse / 200 / pop;
    CHECK(fabs(cv1 - want) < 1e-9 * want, "cross-validation %.12g, by hand %.12g", cv1, want);
    printf("10-fold cross-validation of the wiggly output: %.6g (by hand %.6g)\n", cv1, want);

    /* no save op: it cannot be saved, and says so */
    size_t len;
    CHECK(mq_surrogate_save(s, NULL, 0, &len, &err) != MQ_OK, "saved without a save op");
    CHECK_CONTAINS(err.msg, "cannot save");
    const int *deg;
    const double *coef;
    CHECK(mq_surrogate_expansion(s, 0, &deg, &coef) == -1, "an expansion without the op");
    mq_surrogate_free(s);

    /* refusals: no done sample */
    for (int i = 0; i < d.n; i++)
        mq_study_fail(study, i, "test");
    CHECK(mq_surrogate_fit(c, opt, study, &err) == NULL, "a fit of no sample");
    CHECK_CONTAINS(err.msg, "at least one done sample");
    mq_study_free(study);
    mq_design_free(&d);
    mq_params_free(opt);
}

/* ---- a surrogate with an expansion and no moments or Sobol ops ------------ */

/* The fits of the probe below, and the fewest and most BLAS threads they
 * saw. */
static atomic_int probe_fits, probe_threads_min = 1000, probe_threads_max = -1;

/* linear_fit, seeing the BLAS's thread count. */
static void *probe_fit(const mq_component *component, const mq_value *options,
                       const mq_fit_data *data, mq_fit_report *report, char *err, size_t errlen)
{
    int t = mq_blas_threads();
    atomic_fetch_add(&probe_fits, 1);
    for (int m = atomic_load(&probe_threads_min); t < m;)
        if (atomic_compare_exchange_weak(&probe_threads_min, &m, t))
            break;
    for (int m = atomic_load(&probe_threads_max); t > m;)
        if (atomic_compare_exchange_weak(&probe_threads_max, &m, t))
            break;
    return linear_fit(component, options, data, report, err, errlen);
}

/* The degrees of the terms 1, xi_1, ..., xi_d (d = LINEAR_D). */
static const int linear_degrees[LINEAR_D + 1][LINEAR_D] = { { 0, 0, 0 }, { 1, 0, 0 },
                                                            { 0, 1, 0 }, { 0, 0, 1 } };

/* The linear surface in normal germs is its expansion on the orthonormal
 * Hermite polynomials He_0 = 1 and He_1(xi) = xi. */
static int linear_expansion(void *self, int k, const int **degrees, const double **coefficients)
{
    const linear *l = self;
    *degrees = &linear_degrees[0][0];
    *coefficients = l->c[k];
    return LINEAR_D + 1;
}

static const mq_surrogate_ops probe_ops = {
    .size = sizeof probe_ops, .family = "linear", .fit = probe_fit, .destroy = free,
    .eval = linear_eval, .expansion = linear_expansion,
};

static const mq_component probe_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "linear_expansion", "0.1",
    "test: a linear surface with its expansion, no moments or Sobol ops",
    { NULL, 0, NULL, 0 }, { .surrogate = &probe_ops }, NULL,
};

/* The moments and Sobol indices of a method that gives an expansion and no
 * moments or Sobol ops are the host's from the coefficients: for the exact
 * linear output 3 + 2 x1 - x2 + 0.5 x3 of N(0, 1) inputs, the mean 3, the
 * variance 5.25 and the indices b_k^2 / 5.25 (no interaction), bootstrap
 * intervals too (every refit is the same line). Every fit, refit and
 * bootstrap replicate runs the BLAS on one thread (from 2 before), and the
 * count is back after. */
static void test_expansion_defaults(void)
{
    mq_error err;
    int blas = mq_blas_threads();
    blas_threads_to(2);
    int before = mq_blas_threads();
    mq_germ germs[LINEAR_D];
    mq_design d;
    mq_study *study = normal_study(60, 5, wiggly, germs, &d);
    mq_params *opt = mq_params_new(&probe_component.schema);
    mq_surrogate *s = mq_surrogate_fit(&probe_component, opt, study, &err);
    CHECK(s != NULL, "%s", err.msg);
    double mean, var, S[LINEAR_D], ST[LINEAR_D], S2[LINEAR_D * LINEAR_D], closed, total;
    CHECK(mq_surrogate_moments(s, 0, &mean, &var, &err) == MQ_OK, "%s", err.msg);
    CHECK_NEAR(mean, 3, 1e-12);
    CHECK_NEAR(var, 5.25, 1e-12);
    CHECK(mq_surrogate_sobol(s, 0, S, ST, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_surrogate_sobol2(s, 0, S2) == 0, "second-order indices of an expansion");
    unsigned char first_two[LINEAR_D] = { 1, 1, 0 };
    CHECK(mq_surrogate_sobol_group(s, 0, first_two, &closed, &total) == 0, "group indices");
    for (int k = 0; k < LINEAR_D; k++) {
        CHECK_NEAR(S[k], lin_b[k] * lin_b[k] / 5.25, 1e-12);
        CHECK(S[k] == ST[k], "input %d: a first-order index %.17g, total %.17g, of a sum of "
              "single-germ terms", k + 1, S[k], ST[k]);
        for (int j = 0; j < LINEAR_D; j++)
            CHECK(S2[k * LINEAR_D + j] == 0, "second-order index (%d, %d): %g", k, j,
                  S2[k * LINEAR_D + j]);
    }
    CHECK_NEAR(closed, 5.0 / 5.25, 1e-12);
    CHECK(closed == total, "the group of inputs 1 and 2: closed %.17g, total %.17g", closed,
          total);
    /* the cross-validation refits (no validation op) and the bootstrap's */
    CHECK(mq_surrogate_validation(s, 0) < 1e-20, "cross-validation of an exact fit");
    double lo[2 + 2 * LINEAR_D], hi[2 + 2 * LINEAR_D];
    CHECK(mq_surrogate_bootstrap(s, 0, 20, 0.9, 1, lo, hi, &err) == MQ_OK, "%s", err.msg);
    CHECK_NEAR(lo[0], 3, 1e-9);
    CHECK_NEAR(hi[0], 3, 1e-9);
    CHECK_NEAR(lo[1], 5.25, 1e-9);
    CHECK_NEAR(hi[2 + LINEAR_D], lin_b[0] * lin_b[0] / 5.25, 1e-9);
    CHECK(probe_fits == 1 + 10 + 20, "fits %d: expected the fit, 10 folds and 20 replicates",
          (int)probe_fits);
    if (before > 1)
        CHECK(probe_threads_min == 1 && probe_threads_max == 1,
              "the BLAS ran on %d to %d threads in the fits, expected 1",
              (int)probe_threads_min, (int)probe_threads_max);
    else
        printf("the BLAS has %d threads: its count in the fits is not seen\n", before);
    CHECK(mq_blas_threads() == before, "the BLAS has %d threads after the fits, %d before",
          mq_blas_threads(), before);
    printf("expansion defaults: mean %.15g, variance %.15g, S1 %.15g; BLAS threads %d in %d "
           "fits (%d before)\n", mean, var, S[0], (int)probe_threads_max, (int)probe_fits,
           before);
    mq_surrogate_free(s);
    mq_params_free(opt);
    mq_study_free(study);
    mq_design_free(&d);
    blas_threads_to(blas);
}

/* ---- the example surrogate ------------------------------------------------ */

/* 1 + 2 x1 - x2 + 0.5 x1^2 + 0.3 x1 x2 - 0.2 x2^2 + x3^2 in the germs. */
static double quadratic_function(const double *x)
{
    return 1 + 2 * x[0] - x[1] + 0.5 * x[0] * x[0] + 0.3 * x[0] * x[1] - 0.2 * x[1] * x[1] +
           x[2] * x[2];
}

/* Mean and variance of quadratic_function under the germs g (normal or
 * uniform), by a tensor Gauss rule of 5 points a germ (exact: degree 4),
 * built by the library's mq_gauss_rule. */
static void quadratic_moments(const mq_germ *g, double *mean, double *var)
{
    double x[3][5], w[3][5], m1 = 0, m2 = 0;
    for (int k = 0; k < 3; k++)
        mq_gauss_rule(g[k], 5, x[k], w[k], NULL);
    for (int a = 0; a < 5; a++)
        for (int b = 0; b < 5; b++)
            for (int c = 0; c < 5; c++) {
                double p[3] = { x[0][a], x[1][b], x[2][c] }, wt = w[0][a] * w[1][b] * w[2][c];
                double y = quadratic_function(p);
                m1 += wt * y;
                m2 += wt * y * y;
            }
    *mean = m1;
    *var = m2 - m1 * m1;
}

/* The example surrogate of plugins/examples at path, built against the
 * header of ABI 5.minor, loaded into registry r: its moments and Sobol
 * indices against Gauss quadrature, the defaults of the ops it lacks. */
static void test_example(mq_registry *r, const char *path, int minor)
{
    mq_error err;
    const mq_component *c = mq_registry_load(r, path, &err);
    CHECK(c != NULL, "%s", err.msg);
    if (!c)
        return;
    CHECK(c->abi_major == 5 && c->abi_minor == minor, "built for %d.%d, want 5.%d",
          c->abi_major, c->abi_minor, minor);
    mq_params *opt = mq_params_new(&c->schema);
    mq_dist in[3] = { { MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL }, { MQ_DIST_UNIFORM, -1, 1, 0, 0, MQ_GERM_NORMAL },
                      { MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL } };
    mq_germ germs[3] = { MQ_GERM_NORMAL, MQ_GERM_UNIFORM, MQ_GERM_NORMAL };
    mq_design d;
    CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, 3, 40, 5, &d, &err) == MQ_OK, "%s", err.msg);
    mq_study *study = study_of(&d, in, quadratic_function, NULL);
    mq_surrogate *s = mq_surrogate_fit(c, opt, study, &err);
    CHECK(s != NULL, "%s", err.msg);
    double mean, var, want_mean, want_var;
    CHECK(mq_surrogate_moments(s, 0, &mean, &var, &err) == MQ_OK, "%s", err.msg);
    quadratic_moments(germs, &want_mean, &want_var);
    CHECK_NEAR(mean, want_mean, 1e-12);
    CHECK_NEAR(var, want_var, 1e-12);
    printf("quadratic example: mean %.15g (Gauss %.15g), variance %.15g (Gauss %.15g)\n", mean,
           want_mean, var, want_var);
    double S[3], ST[3];
    CHECK(mq_surrogate_sobol(s, 0, S, ST, &err) == MQ_OK, "%s", err.msg);
    /* x3 enters alone: its first and total indices are its variance share,
     * Var(x3^2) = 2 */
    CHECK_NEAR(S[2], 2 / want_var, 1e-12);
    CHECK_NEAR(ST[2], 2 / want_var, 1e-12);
    /* the x1 x2 term: in the totals of both, in neither first-order index */
    double cross = 0.09 * 1 * (1.0 / 3) / want_var;
    CHECK_NEAR(ST[0] - S[0], cross, 1e-12);
    CHECK_NEAR(ST[1] - S[1], cross, 1e-12);
    CHECK_NEAR(S[0] + S[1] + S[2] + cross, 1, 1e-12);
    mq_fit_plan plan;
    CHECK(mq_surrogate_plan(c, opt, NULL, 3, germs, &plan, &err) == MQ_OK &&
              plan.min_samples == 10, "the example's plan: %d", plan.min_samples);
    CHECK(mq_surrogate_modes(s, 0) == 0, "no modes op: every output fitted by itself");
    mq_surrogate_free(s);
    mq_study_free(study);
    mq_design_free(&d);
    mq_params_free(opt);
}

/* A sparse surrogate saved and loaded back answers with the same bits;
 * damaged or cut bytes, or other options, are refused. */
static void test_sparse_saved(void)
{
    mq_dist in[3];
    mq_germ germs[3];
    for (int k = 0; k < 3; k++) {
        in[k] = (mq_dist){ k == 2 ? MQ_DIST_NORMAL : MQ_DIST_UNIFORM, -PI, PI, 0, 0, MQ_GERM_NORMAL };
        germs[k] = k == 2 ? MQ_GERM_NORMAL : MQ_GERM_UNIFORM;
    }
    in[2].p1 = 0, in[2].p2 = 1;
    mq_error err;
    mq_design d;
    CHECK(mq_design_sample(MQ_DESIGN_SOBOL, germs, 3, 128, 3, &d, &err) == MQ_OK, "%s", err.msg);
    mq_study *study = study_of(&d, in, ishigami, product);
    for (int transform = 0; transform < 2; transform++) {
        const mq_component *m = method(transform ? "omp" : "lars");
        mq_params *opt = options(m, 0);
        double t = transform, top = 7;
        mq_params_set(opt, mq_params_index(opt, "transform", NULL), &t, 1, NULL);
        mq_params_set(opt, mq_params_index(opt, "max_order", NULL), &top, 1, NULL);
        mq_surrogate *s = mq_surrogate_fit(m, opt, study, &err);
        CHECK(s != NULL, "%s", err.msg);
        size_t len, len2;
        CHECK(mq_surrogate_save(s, NULL, 0, &len, &err) == MQ_OK, "%s", err.msg);
        unsigned char *bytes = malloc(len);
        CHECK(mq_surrogate_save(s, bytes, len, &len2, &err) == MQ_OK && len2 == len, "save");
        mq_surrogate *back = mq_surrogate_load(m, opt, study, bytes, len, NULL, &err);
        CHECK(back != NULL, "%s", err.msg);
        for (int k = 0; back && k < 2; k++) {
            double m1, v1, m2, v2, f1[3], t1[3], f2[3], t2[3], xi[3] = { 0.3, -0.7, 1.9 }, y1, y2;
            mq_errcode rc = mq_surrogate_moments(s, k, &m1, &v1, &err);
            rc |= mq_surrogate_moments(back, k, &m2, &v2, &err);
            rc |= mq_surrogate_sobol(s, k, f1, t1, &err);
            rc |= mq_surrogate_sobol(back, k, f2, t2, &err);
            rc |= mq_surrogate_eval(s, 1, xi, k, 1, &y1, &err);
            rc |= mq_surrogate_eval(back, 1, xi, k, 1, &y2, &err);
            CHECK(rc == MQ_OK, "%s", err.msg);
            CHECK(m1 == m2 && v1 == v2 && y1 == y2 && memcmp(f1, f2, sizeof f1) == 0 &&
                      memcmp(t1, t2, sizeof t1) == 0 &&
                      mq_surrogate_validation(s, k) == mq_surrogate_validation(back, k),
                  "output %d differs after loading", k);
        }
        mq_surrogate_free(back);
        bytes[2] ^= 1;
        CHECK(mq_surrogate_load(m, opt, study, bytes, len, NULL, &err) == NULL, "bad tag loaded");
        CHECK_CONTAINS(err.msg, "expected a saved sparse PCE");
        bytes[2] ^= 1;
        CHECK(mq_surrogate_load(m, opt, study, bytes, len - 8, NULL, &err) == NULL, "cut bytes");
        CHECK_CONTAINS(err.msg, "bytes");
        double other = 5;
        mq_params_set(opt, mq_params_index(opt, "max_order", NULL), &other, 1, NULL);
        CHECK(mq_surrogate_load(m, opt, study, bytes, len, NULL, &err) == NULL, "other options");
        CHECK_CONTAINS(err.msg, "candidates");
        free(bytes);
        mq_surrogate_free(s);
        mq_params_free(opt);
    }
    mq_study_free(study);
    mq_design_free(&d);
}

/* Too few samples give NaN, never a zero that means "undefined": no done
 * sample, one done sample (a mean, no spread), and a regression with as
 * many samples as terms (it interpolates: no leave-one-out error), which
 * says why. */
static void test_too_few(void)
{
    mq_dist in = { MQ_DIST_UNIFORM, -1, 1, 0, 0, MQ_GERM_NORMAL };
    mq_germ g = MQ_GERM_UNIFORM;
    mq_error err;
    mq_design d;
    CHECK(mq_design_sample(MQ_DESIGN_LHS, &g, 1, 3, 1, &d, &err) == MQ_OK, "%s", err.msg);
    const char *names[1] = { "f" };
    mq_study_shape shape = { 0, NULL, 0, NULL, NULL, 1, names, NULL, &in, NULL, NULL };
    mq_study *study = mq_study_new(&d, &shape, 1e9, &err);
    for (int done = 0; done < 2; done++) {
        if (done == 1) {
            double y = 0.25;
            mq_study_set(study, 0, &y);
        }
        mq_result *r = mq_result_new(study, NULL, &err);
        double se_mean, se_std, se_var, mean, std, var;
        CHECK(mq_result_mean(r, 0, &mean, &se_mean, &err) == MQ_OK &&
                  mq_result_std(r, 0, &std, &se_std, &err) == MQ_OK &&
                  mq_result_var(r, 0, &var, &se_var, &err) == MQ_OK,
              "Monte Carlo moments refused");
        CHECK(done ? mean == 0.25 : isnan(mean), "%d done: mean %g", done, mean);
        CHECK(isnan(std) && isnan(var) && isnan(se_mean) && isnan(se_std) && isnan(se_var),
              "%d done: std %g, var %g, SEs %g %g %g", done, std, var, se_mean, se_std, se_var);
        mq_result_free(r);
    }
    mq_study_free(study);
    mq_design_free(&d);

    /* order 2 in one input: 3 terms from 3 samples */
    CHECK(mq_design_sample(MQ_DESIGN_LHS, &g, 1, 3, 1, &d, &err) == MQ_OK, "%s", err.msg);
    study = study_of(&d, &in, ishigami_1d, NULL);
    const mq_component *m = method("pce_regression");
    mq_params *opt = options(m, 2);
    mq_surrogate *s = mq_surrogate_fit(m, opt, study, &err);
    CHECK(s != NULL, "%s", err.msg);
    if (s) {
        CHECK(isnan(mq_surrogate_validation(s, 0)), "LOO %g of an interpolation",
              mq_surrogate_validation(s, 0));
        CHECK_CONTAINS(mq_surrogate_report(s)->warning, "as many samples as terms (3)");
    }
    mq_surrogate_free(s);
    mq_params_free(opt);
    mq_study_free(study);
    mq_design_free(&d);
}

/* A method that is xi_1, and NaN beyond xi_1 = far_edge,
 * whose save says it wrote 4096 bytes more than its buffer holds. */
static int far_token;
static double far_edge = 2;

static void *far_fit(const mq_component *component, const mq_value *options,
                     const mq_fit_data *data, mq_fit_report *report, char *err, size_t errlen)
{
    (void)component, (void)options, (void)data, (void)report, (void)err, (void)errlen;
    return &far_token;
}

static void far_eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    (void)self, (void)k0;
    for (int i = 0; i < n * nk; i++)
        out[i] = xi[(size_t)(i % n) * LINEAR_D] > far_edge ? NAN
                                                           : xi[(size_t)(i % n) * LINEAR_D];
}

static size_t far_save(void *self, void *buf, size_t cap)
{
    (void)self;
    return buf ? cap + 4096 : 4;
}

static void *far_load(const mq_component *component, const mq_value *options,
                      const mq_fit_data *data, const void *buf, size_t len, char *err,
                      size_t errlen)
{
    (void)component, (void)options, (void)data, (void)buf, (void)len, (void)err, (void)errlen;
    return &far_token;
}

static const mq_surrogate_ops far_ops = {
    .size = sizeof far_ops, .family = "far", .fit = far_fit, .eval = far_eval,
    .save = far_save, .load = far_load,
};

static const mq_component far_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "far_nan", "0.1",
    "test: NaN away from the origin", { NULL, 0, NULL, 0 }, { .surrogate = &far_ops }, NULL,
};

static void test_refused_answers(void)
{
    mq_error err;
    CHECK(mq_registry_add(reg, &far_component, "test", &err) == MQ_OK, "%s", err.msg);
    const mq_component *c = method("far_nan");
    mq_params *opt = mq_params_new(&c->schema);
    mq_germ germs[LINEAR_D];
    mq_design d;
    mq_study *study = normal_study(20, 3, NULL, germs, &d);
    mq_surrogate *s = mq_surrogate_fit(c, opt, study, &err);
    CHECK(s != NULL, "finite at the origin, so fitted: %s", err.msg);
    if (!s)
        return;
    const char *want = "far_nan: gave the value nan at germ point ";
    double mean = 0, var = 0, S[LINEAR_D], ST[LINEAR_D];
    CHECK(mq_surrogate_moments(s, 0, &mean, &var, &err) == MQ_ERR_MODEL, "default moments %g %g",
          mean, var);
    CHECK_CONTAINS(err.msg, want);
    CHECK_CONTAINS(err.msg, "for output f; expected a finite number");
    CHECK(mq_surrogate_sobol(s, 0, S, ST, &err) == MQ_ERR_MODEL, "default Sobol indices");
    CHECK_CONTAINS(err.msg, want);

    /* its save: the length asked, then more than the buffer given */
    size_t len = 1;
    unsigned char bytes[4];
    CHECK(mq_surrogate_save(s, NULL, 0, &len, &err) == MQ_OK && len == 4, "asked: %zu", len);
    CHECK(mq_surrogate_save(s, bytes, sizeof bytes, &len, &err) == MQ_ERR_MODEL && len == 0,
          "an overflowing save accepted (%zu bytes)", len);
    CHECK_CONTAINS(err.msg, "far_nan: save gave 4100 bytes into a buffer of 4");

    /* what its result draws */
    mq_result *r = mq_result_new(study, s, &err);
    double y[MQ_SURROGATE_DRAWS], q;
    mq_sample_stats st;
    mq_probability pr;
    CHECK(mq_result_stats(r, 0, &st, &err) == MQ_ERR_MODEL, "the result's moments");
    CHECK_CONTAINS(err.msg, want);
    CHECK(mq_result_quantile(r, 0, 0.5, &q, &err) == MQ_ERR_MODEL, "a median of %g", q);
    CHECK_CONTAINS(err.msg, want);
    mq_draw_options popt = { .level = 0.95, .seed = 1 };
    CHECK(mq_result_probability(r, 0, 1, 3, &popt, &pr, &err) == MQ_ERR_MODEL,
          "a probability of %g", pr.p);
    CHECK_CONTAINS(err.msg, want);
    CHECK(mq_result_sample(r, 0, y, &err) == -1, "samples of NaN");
    CHECK_CONTAINS(err.msg, want);
    /* NaN beyond 4.2 only: the 20000 default draws, and the 10000 a
     * probability of seed 1 draws, are finite (Phi(-4.2) = 1.3e-5: a draw
     * beyond is told by the message, naming it); none is above 4.5, so the
     * probability is sought around the design point, at xi_1 = 4.5, where
     * it is NaN */
    far_edge = 4.2;
    double ends[2], at[2] = { 0, 1 };
    CHECK(mq_result_quantiles(r, 0, 1, 2, at, MQ_SURROGATE_DRAWS, ends, &err) == MQ_OK &&
              ends[1] < 4.2, "the draws' largest %g: %s", ends[1], err.msg);
    popt.draws = 10000;
    CHECK(mq_result_probability(r, 0, 1, 4.5, &popt, &pr, &err) == MQ_ERR_MODEL,
          "a probability of %g beyond the design point", pr.p);
    CHECK_CONTAINS(err.msg, "far_nan: gave the value nan at germ point 1 of 1, xi = (4.5");
    mq_result_free(r);
    mq_study_free(study);
    mq_design_free(&d);
    mq_params_free(opt);
}

/* A kriging fit loaded while the host's interrupt is raised: its own
 * moments' draws stop, and the error says so (not that the method gave a
 * mean of NaN). */
static void test_interrupted_moments(void)
{
    mq_dist in[3];
    mq_germ germs[3];
    for (int k = 0; k < 3; k++) {
        in[k] = (mq_dist){ MQ_DIST_UNIFORM, -PI, PI, 0, 0, MQ_GERM_UNIFORM };
        germs[k] = MQ_GERM_UNIFORM;
    }
    mq_error err;
    mq_design d;
    CHECK(mq_design_sample(MQ_DESIGN_LHS, germs, 3, 40, 5, &d, &err) == MQ_OK, "%s", err.msg);
    mq_study *study = study_of(&d, in, ishigami, NULL);
    const mq_component *m = method("kriging");
    mq_params *opt = options(m, 0);
    mq_surrogate *s = mq_surrogate_fit(m, opt, study, &err);
    CHECK(s != NULL, "%s", err.msg);
    size_t len = 0;
    CHECK(s && mq_surrogate_save(s, NULL, 0, &len, &err) == MQ_OK, "%s", err.msg);
    unsigned char *bytes = malloc(len);
    CHECK(s && mq_surrogate_save(s, bytes, len, &len, &err) == MQ_OK, "%s", err.msg);
    static volatile sig_atomic_t flag = 1;
    mq_parallel_interrupt(&flag);
    mq_surrogate *back = mq_surrogate_load(m, opt, study, bytes, len, NULL, &err);
    mq_parallel_interrupt(NULL);
    CHECK(back == NULL, "a load whose moments were interrupted succeeded");
    CHECK_CONTAINS(err.msg, "kriging: interrupted while computing output f");
    mq_surrogate_free(back);
    mq_surrogate_free(s);
    free(bytes);
    mq_params_free(opt);
    mq_study_free(study);
    mq_design_free(&d);
}

int main(void)
{
    void *setter = dlsym(RTLD_DEFAULT, "openblas_set_num_threads");
    memcpy(&set_blas_threads, &setter, sizeof setter); /* POSIX: a function pointer survives */
    reg = mq_registry_new(NULL);
    test_too_few();
    test_same_as_engine();
    test_sparse_saved();
    test_defaults();
    test_expansion_defaults();
    test_refused_answers();
    test_interrupted_moments();
    test_example(reg, QUADRATIC_PLUGIN, MQ_ABI_MINOR);
    /* the same example built against the header of ABI 5.1, which knew no
     * modes op, no series in the fit data and no threads */
    mq_registry *old = mq_registry_new(NULL);
    test_example(old, QUADRATIC51_PLUGIN, 1);
    mq_registry_free(old);
    /* against the header of ABI 5.2, which knew no matmul service; of
     * 5.3, which knew no germ families; of 5.4, the last before the
     * component's own data and parallel_for; of 5.5, the last before
     * germ_continuous; of 5.6, the last before sparse_select_path; of
     * 5.7, the last before the refit op; of 5.8, the last before the
     * Cholesky services and the eval_variance op; of 5.9, the last before
     * cholesky_inverse; of 5.10, the last before the sensors and rotors;
     * of 5.11, the last before batches; of 5.12, the last before the
     * thrust controllers' batches and the batched QP */
    const char *const frozen[] = { QUADRATIC52_PLUGIN, QUADRATIC53_PLUGIN, QUADRATIC54_PLUGIN,
                                   QUADRATIC55_PLUGIN, QUADRATIC56_PLUGIN, QUADRATIC57_PLUGIN,
                                   QUADRATIC58_PLUGIN, QUADRATIC59_PLUGIN, QUADRATIC510_PLUGIN,
                                   QUADRATIC511_PLUGIN, QUADRATIC512_PLUGIN };
    for (int minor = 2; minor <= 12; minor++) {
        old = mq_registry_new(NULL);
        test_example(old, frozen[minor - 2], minor);
        mq_registry_free(old);
    }
    mq_registry_free(reg);
    return check_report("test_surrogate");
}
