/*
 * test_failures.c - a run that fails while flying stops with the reason and
 * the time and keeps what it recorded until then: a controller that reports
 * failure, one that commands NaN (blamed before it reaches the state), and
 * a vehicle that falls through the floor at the time free fall predicts.
 */
#include <math.h>

#include "check.h"
#include "fixture.h"

static mq_registry *reg;

/* Fly from 2 m up with the rotors at hover speed (spinning) or at rest. */
static mq_run *fly(const mq_component *ctrl, mq_params *cp, double floor, int spinning)
{
    const mq_component *quad = component(reg, MQ_KIND_PLANT, "quadrotor");
    mq_params *pp = mq_params_new(&quad->schema);
    double z[3] = { 0, 0, 2 }, hover = sqrt(0.429 * 9.80665 / (4 * 8.050e-6));
    double w[4] = { hover, hover, hover, hover };
    if (!spinning)
        w[0] = w[1] = w[2] = w[3] = 0;
    set_param(pp, "position", 3, z);
    set_param(pp, "rotor_speeds", 4, w);
    mq_params *s = sim_settings(1e-3, 3, 100);
    set_number(s, "floor", floor);
    mq_loop loop = { .plant = quad, .plant_params = pp, .controller = ctrl, .controller_params = cp };
    mq_run *run = run_loop(&loop, s);
    mq_params_free(pp);
    mq_params_free(s);
    return run;
}

static void test_controller_failure(const mq_component *faulty)
{
    mq_params *cp = mq_params_new(&faulty->schema);
    set_number(cp, "at", 0.5);
    mq_run *run = fly(faulty, cp, -100, 1);
    CHECK(mq_run_get_status(run) == MQ_RUN_FAILED, "status %d", mq_run_get_status(run));
    CHECK_CONTAINS(mq_run_reason(run),
                   "controller 'faulty': simulated solver failure at t = 0.5 s");
    CHECK_NEAR(mq_run_end_time(run), 0.5, 1e-12);
    CHECK(mq_run_samples(run) == 50, "samples %d (t = 0 .. 0.49)", mq_run_samples(run));
    CHECK_NEAR(channel(run, 49, "rz"), 2, 1e-9); /* hovering until then */
    mq_run_free(run);
    mq_params_free(cp);
}

static void test_nan_command(const mq_component *faulty)
{
    mq_params *cp = mq_params_new(&faulty->schema);
    mq_error err;
    mq_params_set_choice(cp, mq_params_index(cp, "mode", NULL), "nan", &err);
    set_number(cp, "at", 1.2);
    mq_run *run = fly(faulty, cp, -100, 1);
    CHECK(mq_run_get_status(run) == MQ_RUN_FAILED, "status %d", mq_run_get_status(run));
    CHECK_CONTAINS(mq_run_reason(run),
                   "controller 'faulty': gave a non-finite command (omega_cmd1 = nan) at t = 1.2 s");
    CHECK(mq_run_samples(run) == 120, "samples %d (t = 0 .. 1.19)", mq_run_samples(run));
    mq_run_free(run);
    mq_params_free(cp);
}

/* Rotors off from 2 m: r_z = 2 - g t^2 / 2 crosses the floor at -1 m at
 * t = sqrt(6 / g). */
static void test_floor(void)
{
    const mq_component *ol = component(reg, MQ_KIND_CONTROLLER, "openloop");
    mq_params *cp = mq_params_new(&ol->schema);
    mq_run *run = fly(ol, cp, -1, 0);
    double t_cross = sqrt(6 / 9.80665);
    CHECK(mq_run_get_status(run) == MQ_RUN_FAILED, "status %d", mq_run_get_status(run));
    CHECK_CONTAINS(mq_run_reason(run), "below the floor");
    CHECK(mq_run_end_time(run) >= t_cross && mq_run_end_time(run) < t_cross + 1.5e-3,
          "stopped at %g s, crossing at %g s", mq_run_end_time(run), t_cross);
    int last = mq_run_samples(run) - 1;
    CHECK(mq_run_time(run, last) <= t_cross && channel(run, last, "rz") >= -1, "last sample");
    mq_run_free(run);
    mq_params_free(cp);
}

int main(void)
{
    mq_error err;
    reg = mq_registry_new(NULL);
    const mq_component *faulty = mq_registry_load(reg, FAULTY_PLUGIN, &err);
    CHECK(faulty != NULL, "%s", err.msg);
    if (faulty) {
        test_controller_failure(faulty);
        test_nan_command(faulty);
    }
    test_floor();
    mq_registry_free(reg);
    return check_report("test_failures");
}
