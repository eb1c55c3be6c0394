/*
 * test_loader.c - plugins: a good one loads and flies (its cubic force
 * evaluated at every RK4 stage, so the velocity is exact), a wrong-ABI one,
 * one without the entry symbol and a file that is no shared object are
 * refused with messages that say why; a second load of the same name too.
 */
#include <math.h>

#include "check.h"
#include "fixture.h"

static void test_good_plugin(mq_registry *reg)
{
    mq_error err;
    const mq_component *push = mq_registry_load(reg, PUSH_PLUGIN, &err);
    CHECK(push != NULL, "%s", err.msg);
    if (!push)
        return;
    CHECK(push == mq_registry_find(reg, MQ_KIND_DISTURBANCE, "push", &err), "find");
    CHECK_CONTAINS(mq_registry_origin(reg, mq_registry_count(reg) - 1), "push");

    const mq_component *quad = component(reg, MQ_KIND_PLANT, "quadrotor");
    const mq_component *ol = component(reg, MQ_KIND_CONTROLLER, "openloop");
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&ol->schema);
    mq_params *dp = mq_params_new(&push->schema);
    double f[3] = { 0.3, -0.2, 1.0 }, c[3] = { 0, 0, 0.5 };
    set_param(dp, "force", 3, f);
    set_param(dp, "cubic", 3, c);
    mq_params *s = sim_settings(1e-3, 2, 100);
    mq_loop loop = { .plant = quad, .plant_params = pp, .controller = ol, .controller_params = cp,
                     .ndisturbances = 1, .disturbance = { push }, .disturbance_params = { dp } };
    mq_run *run = run_loop(&loop, s);
    double m = 0.429, g = 9.80665;
    for (int k = 0; k < mq_run_samples(run); k++) {
        double t = mq_run_time(run, k);
        /* v = int a dt with a = F(t)/m + g: Simpson's rule is exact on cubics */
        CHECK_NEAR(channel(run, k, "vz"), (f[2] / m - g) * t + c[2] * pow(t, 4) / (4 * m), 1e-9);
        CHECK_NEAR(channel(run, k, "vx"), f[0] / m * t, 1e-9);
        CHECK_NEAR(channel(run, k, "rx"), f[0] / m * t * t / 2, 1e-9);
        CHECK_NEAR(channel(run, k, "rz"),
                   (f[2] / m - g) * t * t / 2 + c[2] * pow(t, 5) / (20 * m), 1e-7);
    }
    mq_run_free(run);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(dp);
    mq_params_free(s);

    CHECK(mq_registry_load(reg, PUSH_PLUGIN, &err) == NULL, "second load accepted");
    CHECK_CONTAINS(err.msg, "already registered");
}

static void test_refusals(mq_registry *reg)
{
    mq_error err;
    int before = mq_registry_count(reg);
    char want[64];

    CHECK(mq_registry_load(reg, WRONG_ABI_PLUGIN, &err) == NULL, "wrong ABI accepted");
    CHECK(err.code == MQ_ERR_PLUGIN, "code %d", err.code);
    snprintf(want, sizeof want, "ABI version %d", MQ_ABI_VERSION + 41);
    CHECK_CONTAINS(err.msg, want);
    snprintf(want, sizeof want, "ABI version %d", MQ_ABI_VERSION);
    CHECK_CONTAINS(err.msg, want);

    CHECK(mq_registry_load(reg, NO_ENTRY_PLUGIN, &err) == NULL, "no entry accepted");
    CHECK_CONTAINS(err.msg, "no entry symbol 'mavuq_plugin'");

    CHECK(mq_registry_load(reg, __FILE__, &err) == NULL, "a C file accepted");
    CHECK_CONTAINS(err.msg, "not a loadable shared object");

    CHECK(mq_registry_load(reg, "/nonexistent/plugin.so", &err) == NULL, "missing accepted");
    CHECK_CONTAINS(err.msg, "/nonexistent/plugin.so");

    CHECK(mq_registry_count(reg) == before, "a refused plugin was registered");
}

int main(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    CHECK(reg != NULL, "registry");
    mq_error err;
    CHECK(mq_registry_find(reg, MQ_KIND_PLANT, "quadrotr", &err) == NULL, "typo found");
    CHECK_CONTAINS(err.msg, "did you mean 'quadrotor'");
    test_good_plugin(reg);
    test_refusals(reg);
    mq_registry_free(reg);
    return check_report("test_loader");
}
