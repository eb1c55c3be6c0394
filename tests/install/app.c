/*
 * app.c - a C program of libmavuq's public API, built against an installed
 * mavuq (tests/install/test_install.sh builds it through pkg-config and
 * through find_package(mavuq)).
 *
 *   app NAME...
 *
 * The registry holds the built-in components NAME... (the names the build
 * was configured with) and no other. Then y = a (1 + b), a ~ N(1, 2^2)
 * and b ~ U(0, 1) independent, whose moments are in closed form:
 *   E y = E a E(1 + b) = 3/2,
 *   E y^2 = E a^2 E(1 + b)^2 = 5 * 7/3, so var y = 35/3 - 9/4 = 113/12,
 * and whose Sobol indices are S_a = Var(3/2 a) / var y = 108/113,
 * S_b = Var(1 + b) (E a)^2 / var y = 1/113, the interaction
 * Var a Var b / var y = 4/113. The PCE projection of order 2 on a tensor
 * grid of 3 Gauss points per input holds y exactly: its moments and
 * indices agree to rounding. The Monte Carlo estimates of 20000 runs agree
 * within 4 of their standard errors. Exits 1 when a check fails, 2 on an
 * error of the library.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mavuq/engine.h>

static int failures;

static void check_near(const char *what, double got, double want, double tol)
{
    int ok = fabs(got - want) <= tol;
    printf("%s: %.15g, want %.15g (tolerance %.3g)%s\n", what, got, want, tol,
           ok ? "" : ": FAILED");
    failures += !ok;
}

static void stop_on(mq_errcode rc, const char *what, const mq_error *err)
{
    if (rc != MQ_OK) {
        fprintf(stderr, "app: %s: %s\n", what, err->msg);
        exit(2);
    }
}

static int product(void *ctx, const double *x, double *y, char *why, size_t len)
{
    (void)ctx, (void)why, (void)len;
    y[0] = x[0] * (1 + x[1]);
    return 0;
}

/* Every name of names is a component of reg, and reg has no other. */
static void check_registry(const mq_registry *reg, int n, char **names)
{
    for (int i = 0; i < n; i++) {
        int found = 0;
        for (int k = 0; k < mq_registry_count(reg); k++)
            found |= strcmp(mq_registry_at(reg, k)->name, names[i]) == 0;
        if (!found) {
            printf("registry: no component '%s': FAILED\n", names[i]);
            failures++;
        }
    }
    printf("registry: %d components, want %d%s\n", mq_registry_count(reg), n,
           mq_registry_count(reg) == n ? "" : ": FAILED");
    failures += mq_registry_count(reg) != n;
}

/* The study of model over space at the points of design d, made as plan says. */
static mq_study *run(const mq_model *model, const mq_space *space, const mq_design *d,
                     mq_design_kind kind)
{
    mq_plan plan;
    mq_plan_defaults(&plan);
    plan.kind = kind;
    plan.design_name = mq_design_name(kind);
    mq_study *study;
    mq_error err;
    stop_on(mq_engine_run(model, space, d, &plan, &study, NULL, &err), "mq_engine_run", &err);
    return study;
}

static void check_projection(const mq_registry *reg, const mq_model *model,
                             const mq_space *space)
{
    mq_error err;
    mq_germ *germs = mq_space_germs(space, 1);
    mq_design grid;
    stop_on(germs ? mq_design_quadrature(MQ_DESIGN_TENSOR, germs, 2, 3, &grid, &err)
                  : mq_error_set(&err, MQ_ERR_NOMEM, "out of memory"),
            "mq_design_quadrature", &err);
    mq_study *study = run(model, space, &grid, MQ_DESIGN_TENSOR);
    const mq_component *method = mq_registry_find(reg, MQ_KIND_SURROGATE, "pce_projection",
                                                  &err);
    stop_on(method ? MQ_OK : err.code, "mq_registry_find", &err);
    mq_params *options = mq_params_new(&method->schema);
    int order = options ? mq_params_index(options, "order", &err) : -1;
    stop_on(order >= 0 ? mq_params_set(options, order, &(double){ 2 }, 1, &err) : err.code,
            "order", &err);
    mq_surrogate *pce = mq_surrogate_fit(method, options, study, &err);
    stop_on(pce ? MQ_OK : err.code, "mq_surrogate_fit", &err);
    double mean, var, first[2], total[2];
    stop_on(mq_surrogate_moments(pce, 0, &mean, &var, &err), "mq_surrogate_moments", &err);
    stop_on(mq_surrogate_sobol(pce, 0, first, total, &err), "mq_surrogate_sobol", &err);
    check_near("PCE mean", mean, 1.5, 1e-12);
    check_near("PCE variance", var, 113.0 / 12, 1e-11);
    check_near("PCE first-order index of a", first[0], 108.0 / 113, 1e-12);
    check_near("PCE first-order index of b", first[1], 1.0 / 113, 1e-12);
    check_near("PCE total index of a", total[0], 112.0 / 113, 1e-12);
    check_near("PCE total index of b", total[1], 5.0 / 113, 1e-12);
    mq_surrogate_free(pce);
    mq_params_free(options);
    mq_study_free(study);
    mq_design_free(&grid);
    free(germs);
}

static void check_monte_carlo(const mq_model *model, const mq_space *space)
{
    mq_design draws = { 20000, 2, NULL, NULL, NULL }; /* points made by the engine */
    mq_study *study = run(model, space, &draws, MQ_DESIGN_MC);
    mq_error err;
    mq_result *mc = mq_result_new(study, NULL, &err);
    stop_on(mc ? MQ_OK : err.code, "mq_result_new", &err);
    double mean, mean_se, var, var_se;
    stop_on(mq_result_mean(mc, 0, &mean, &mean_se, &err), "mq_result_mean", &err);
    stop_on(mq_result_var(mc, 0, &var, &var_se, &err), "mq_result_var", &err);
    check_near("Monte Carlo mean", mean, 1.5, 4 * mean_se);
    check_near("Monte Carlo variance", var, 113.0 / 12, 4 * var_se);
    mq_result_free(mc);
    mq_study_free(study);
}

int main(int argc, char **argv)
{
    mq_error err;
    mq_registry *reg = mq_registry_new(&err);
    stop_on(reg ? MQ_OK : err.code, "mq_registry_new", &err);
    check_registry(reg, argc - 1, argv + 1);

    mq_dist inputs[2] = { { MQ_DIST_NORMAL, 1, 2, 0, 0, MQ_GERM_NORMAL },
                          { MQ_DIST_UNIFORM, 0, 1, 0, 0, MQ_GERM_UNIFORM } };
    static const char *const input_names[] = { "a", "b" }, *const output_names[] = { "y" };
    mq_space *space = mq_space_new(2, inputs, input_names, NULL, &err);
    stop_on(space ? MQ_OK : err.code, "mq_space_new", &err);
    mq_model *model = mq_function_model_new(product, NULL, 1, output_names, 1, NULL, &err);
    stop_on(model ? MQ_OK : err.code, "mq_function_model_new", &err);

    check_projection(reg, model, space);
    check_monte_carlo(model, space);

    mq_model_free(model);
    mq_space_free(space);
    mq_registry_free(reg);
    printf("app: %s\n", failures ? "checks failed" : "all checks passed");
    return failures != 0;
}
