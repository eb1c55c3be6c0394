/*
 * test_ensemble.c - ensembles: the same study for one and two threads (bit
 * for bit), the nominal and sampled parameter values each sample ran with,
 * samples whose parameters are refused recorded as failed with the reason,
 * an interrupt that keeps what was done, a request too large for memory
 * refused with its estimate, and a controller designed for each sample's
 * plant or for the nominal one.
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "mavuq/engine.h"
#include "mavuq/uq.h"

static mq_registry *reg;
static const mq_component *quad, *ol;
static mq_params *pp, *cp, *sp;

/* Open loop with the mass random: hovering rotors then accelerate the
 * vehicle by 4 k_f w^2 / m - g, so r_z(1 s) tells which mass a sample had. */
static mq_ensemble_spec make_spec(const mq_dist *mass)
{
    static mq_binding bind = { MQ_PART_PLANT, 0, 0, 0, 1, 0 };
    static const char *const channels[] = { "rz", "vz" };
    mq_error err;
    bind.param = mq_params_index(pp, "mass", &err);
    mq_ensemble_spec spec = {
        .loop = { .plant = quad, .plant_params = pp, .controller = ol, .controller_params = cp },
        .settings = sp, .ninputs = 1, .inputs = mass, .nbindings = 1, .bindings = &bind,
        .nchannels = 2, .channels = channels };
    return spec;
}

static mq_study *run(const mq_ensemble_spec *spec, const mq_design *d, int threads,
                     const volatile sig_atomic_t *stop, mq_ensemble_status *status)
{
    mq_study *s;
    mq_error err;
    if (mq_ensemble_run(spec, d, threads, NULL, NULL, stop, status, &s, &err) != MQ_OK) {
        fprintf(stderr, "ensemble: %s\n", err.msg);
        exit(2);
    }
    return s;
}

static void test_threads_and_values(void)
{
    mq_dist mass = { MQ_DIST_NORMAL, 0.429, 0.02, 0, 0, MQ_GERM_NORMAL };
    mq_ensemble_spec spec = make_spec(&mass);
    mq_germ g = MQ_GERM_NORMAL;
    mq_design d;
    mq_error err;
    CHECK(mq_design_sample(MQ_DESIGN_LHS, &g, 1, 40, 7, &d, &err) == MQ_OK, "%s", err.msg);
    mq_ensemble_status st1, st2;
    mq_study *one = run(&spec, &d, 1, NULL, &st1), *two = run(&spec, &d, 2, NULL, &st2);
    CHECK(st1 == MQ_ENSEMBLE_COMPLETED && st2 == MQ_ENSEMBLE_COMPLETED, "status");
    CHECK(mq_study_done(one) == 40 && mq_study_done(two) == 40, "done");
    CHECK(mq_study_series(one) == 2 && mq_study_times(one) == 101, "shape");
    int nout = mq_study_outputs(one), same = 1;
    double a[40], b[40];
    for (int o = 0; o < nout; o++) {
        mq_study_column(one, o, a);
        mq_study_column(two, o, b);
        same &= memcmp(a, b, sizeof a) == 0;
    }
    CHECK(same, "threads = 1 and threads = 2 differ");

    /* each sample flew with its own mass: a = 4 k_f w^2 / m - g from rest */
    double w = 380, kf = 8.050e-6, g0 = 9.80665;
    int rz_end = 100; /* series 0 (rz) at t = 1 s */
    mq_study_column(one, rz_end, a);
    for (int i = 0; i < 40; i++) {
        double m = 0.429 + 0.02 * d.xi[i];
        double acc = 4 * kf * w * w / m - g0;
        CHECK_NEAR(a[i], 1 + acc / 2, 1e-9);
    }
    mq_study_free(one);
    mq_study_free(two);
    mq_design_free(&d);
}

static void test_failures_and_interrupt(void)
{
    /* sigma so large that some masses are negative: those samples fail */
    mq_dist mass = { MQ_DIST_NORMAL, 0.429, 0.4, 0, 0, MQ_GERM_NORMAL };
    mq_ensemble_spec spec = make_spec(&mass);
    mq_germ g = MQ_GERM_NORMAL;
    mq_design d;
    mq_design_sample(MQ_DESIGN_MC, &g, 1, 60, 3, &d, NULL);
    mq_ensemble_status st;
    mq_study *s = run(&spec, &d, 2, NULL, &st);
    int expect_failed = 0;
    for (int i = 0; i < 60; i++) {
        int negative = 0.429 + 0.4 * d.xi[i] <= 0;
        expect_failed += negative;
        CHECK(mq_study_state(s, i) == (negative ? -1 : 1), "sample %d state %d", i,
              mq_study_state(s, i));
        if (negative)
            CHECK_CONTAINS(mq_study_reason(s, i), "quadrotor: mass: expected a number in (0");
    }
    CHECK(expect_failed > 0, "the test needs failing samples");
    CHECK(mq_study_done(s) == 60 - expect_failed, "done %d", mq_study_done(s));
    mq_study_free(s);

    volatile sig_atomic_t stop = 1;
    s = run(&spec, &d, 2, &stop, &st);
    CHECK(st == MQ_ENSEMBLE_INTERRUPTED, "status %d", st);
    CHECK(mq_study_done(s) == 0, "done %d after an interrupt before the start", mq_study_done(s));
    mq_study_free(s);
    mq_design_free(&d);
}

static void test_refusals(void)
{
    mq_dist mass = { MQ_DIST_NORMAL, 0.429, 0.02, 0, 0, MQ_GERM_NORMAL };
    mq_ensemble_spec spec = make_spec(&mass);
    spec.channels = NULL; /* every channel */
    mq_germ g = MQ_GERM_NORMAL;
    mq_design d;
    mq_design_sample(MQ_DESIGN_MC, &g, 1, 2000000, 3, &d, NULL);
    mq_study *s;
    mq_ensemble_status st;
    mq_error err;
    CHECK(mq_ensemble_run(&spec, &d, 1, NULL, NULL, NULL, &st, &s, &err) == MQ_ERR_NOMEM,
          "a huge study accepted");
    CHECK_CONTAINS(err.msg, "GiB");
    CHECK_CONTAINS(err.msg, "2000000 samples");
    mq_design_free(&d);

    static const char *const bad[] = { "rzz" };
    spec.channels = bad;
    spec.nchannels = 1;
    mq_design_sample(MQ_DESIGN_MC, &g, 1, 4, 3, &d, NULL);
    CHECK(mq_ensemble_run(&spec, &d, 1, NULL, NULL, NULL, &st, &s, &err) != MQ_OK, "rzz");
    CHECK_CONTAINS(err.msg, "did you mean 'rz'");
    mq_design_free(&d);
}

/* A climb under the PID with the mass random: designed for each sample's
 * own vehicle (design_per_sample), the controller's thrust scales with the
 * mass it knows and every sample climbs alike (r_z the same to rounding);
 * designed for the nominal 0.429 kg, the heavier samples lag. */
static void test_design_per_sample(void)
{
    const mq_component *pid = component(reg, MQ_KIND_CONTROLLER, "pid");
    mq_params *plant = mq_params_new(&quad->schema), *ctrl = mq_params_new(&pid->schema);
    const double wp[] = { 0, 0, 1, 0, 0, 2 };
    mq_mission *mission = mq_mission_new(wp, 2, 1, NULL, 0);
    mq_dist mass = { MQ_DIST_UNIFORM, 0.35, 0.55, 0, 0, MQ_GERM_UNIFORM };
    mq_error err;
    mq_binding bind = { MQ_PART_PLANT, mq_params_index(plant, "mass", &err), 0, 0, 1, 0 };
    static const char *const channels[] = { "rz" };
    mq_ensemble_spec spec = {
        .loop = { .plant = quad, .plant_params = plant, .controller = pid,
                  .controller_params = ctrl, .mission = mission },
        .settings = sp, .ninputs = 1, .inputs = &mass, .nbindings = 1, .bindings = &bind,
        .nchannels = 1, .channels = channels };
    double xi[] = { -1, -0.3, 0.4, 1 };
    mq_design d = { 4, 1, xi, NULL, NULL };
    for (int per_sample = 1; per_sample >= 0; per_sample--) {
        spec.design_per_sample = per_sample;
        mq_study *s = NULL;
        mq_ensemble_status st;
        CHECK(mq_ensemble_run(&spec, &d, 2, NULL, NULL, NULL, &st, &s, &err) == MQ_OK, "%s",
              err.msg);
        double spread = 0;
        for (int k = 0; s && k < mq_study_times(s); k++)
            for (int i = 1; i < 4; i++)
                spread = fmax(spread, fabs(mq_study_value(s, i, k) - mq_study_value(s, 0, k)));
        if (per_sample)
            CHECK(spread < 1e-9, "designed per sample, r_z spreads by %g m", spread);
        else
            CHECK(spread > 1e-3, "designed for the nominal mass, r_z spreads by %g m", spread);
        CHECK(s && (strstr(mq_study_fingerprint(s), "designed for each sample") != NULL) ==
                       per_sample, "the fingerprint tells the design");
        mq_study_free(s);
    }
    mq_mission_free(mission);
    mq_params_free(plant);
    mq_params_free(ctrl);
}

int main(void)
{
    reg = mq_registry_new(NULL);
    quad = component(reg, MQ_KIND_PLANT, "quadrotor");
    ol = component(reg, MQ_KIND_CONTROLLER, "openloop");
    pp = mq_params_new(&quad->schema);
    cp = mq_params_new(&ol->schema);
    double z[3] = { 0, 0, 1 }, w[4] = { 380, 380, 380, 380 };
    set_param(pp, "position", 3, z);
    set_param(pp, "rotor_speeds", 4, w);
    set_param(cp, "speed", 4, w);
    sp = sim_settings(1e-3, 1, 100);
    test_threads_and_values();
    test_failures_and_interrupt();
    test_refusals();
    test_design_per_sample();
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(sp);
    mq_registry_free(reg);
    return check_report("test_ensemble");
}
