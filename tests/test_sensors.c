/*
 * test_sensors.c - the sensors in the closed loop: a measurement of zeros
 * gives the controller the true state (the run equals the one without a
 * sensor bit for bit), the Kalman filter's error has the covariance it
 * predicts (NEES within its chi-square bounds, and out of them for a
 * mistuned filter), the complementary filter removes the attitude's noise
 * as its low-pass does, the metrics measure the true state, bad parameters are
 * refused naming the field, a sensor that draws noise is refused where a
 * run must be pure, and the registry refuses malformed sensors.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "mavuq/mavuq.h"
#include "mavuq/mission.h"

static mq_registry *reg;
static mq_mission *mission;
static mq_params *settings, *plant_params, *pid_params;

/* A loop flying the straight mission, the quadrotor and the pid
 * controller at their defaults, with sensor (NULL: none) of parameters
 * sp. */
static mq_loop straight_loop(const mq_component *sensor, const mq_params *sp)
{
    return (mq_loop){ .plant = component(reg, MQ_KIND_PLANT, "quadrotor"),
                      .plant_params = plant_params,
                      .controller = component(reg, MQ_KIND_CONTROLLER, "pid"),
                      .controller_params = pid_params, .mission = mission, .sensor = sensor,
                      .sensor_params = sp };
}

static mq_params *sensor_params(const char *name)
{
    return mq_params_new(&component(reg, MQ_KIND_SENSOR, name)->schema);
}

static void set_vector3(mq_params *p, const char *name, double x)
{
    double v[3] = { x, x, x };
    set_param(p, name, 3, v);
}

/* The number of channels of a that b has too, every one equal sample for
 * sample; differences beyond tol counted into *bad. */
static int compare_runs(const mq_run *a, const mq_run *b, double tol, int *bad)
{
    int same = 0;
    *bad = 0;
    CHECK(mq_run_samples(a) == mq_run_samples(b), "%d samples against %d", mq_run_samples(a),
          mq_run_samples(b));
    for (int c = 0; c < mq_run_channels(a); c++) {
        mq_error err;
        int d = mq_run_channel_index(b, mq_run_channel_name(a, c), &err);
        if (d < 0)
            continue;
        same++;
        for (int k = 0; k < mq_run_samples(a) && k < mq_run_samples(b); k++)
            if (!(fabs(mq_run_value(a, k, c) - mq_run_value(b, k, d)) <= tol)) {
                if (*bad == 0)
                    fprintf(stderr, "%s at sample %d: %.17g against %.17g\n",
                            mq_run_channel_name(a, c), k, mq_run_value(a, k, c),
                            mq_run_value(b, k, d));
                (*bad)++;
            }
    }
    return same;
}

/* noisy with no noise and no bias, at every step: the run without a
 * sensor, bit for bit in every channel they share (the plant's states and
 * commands, the controller's signals, the reference). kalman with no
 * noise: its estimate is the true state to rounding (the velocity summed
 * from its increments), and so the run, to a tolerance. */
static void test_zero_noise(void)
{
    mq_loop loop = straight_loop(NULL, NULL);
    mq_run *bare = run_loop(&loop, settings);
    CHECK(mq_run_get_status(bare) == MQ_RUN_COMPLETED, "the bare run: %s", mq_run_reason(bare));
    mq_params *np = sensor_params("noisy");
    loop = straight_loop(component(reg, MQ_KIND_SENSOR, "noisy"), np);
    mq_run *noisy = run_loop(&loop, settings);
    int bad, same = compare_runs(bare, noisy, 0, &bad);
    CHECK(same == mq_run_channels(bare), "%d of the %d channels of the bare run in the noisy "
          "one", same, mq_run_channels(bare));
    CHECK(bad == 0, "noisy of zeros: %d values differ from the run without a sensor", bad);
    CHECK(mq_run_channels(noisy) == mq_run_channels(bare) + 12, "noisy records %d channels, "
          "expected the bare run's %d and the 12 it sees", mq_run_channels(noisy),
          mq_run_channels(bare));
    for (int k = 0; k < mq_run_samples(noisy); k++)
        if (channel(noisy, k, "seen_vx") != channel(noisy, k, "vx") ||
            channel(noisy, k, "seen_Omega_z") != channel(noisy, k, "Omega_z")) {
            CHECK(0, "noisy of zeros sees another state than the true one at sample %d", k);
            break;
        }

    mq_params *kp = sensor_params("kalman");
    loop = straight_loop(component(reg, MQ_KIND_SENSOR, "kalman"), kp);
    mq_run *kalman = run_loop(&loop, settings);
    double worst = 0;
    static const char *const pairs[][2] = { { "seen_rx", "rx" }, { "seen_rz", "rz" },
                                            { "seen_vx", "vx" }, { "seen_vz", "vz" } };
    for (int k = 0; k < mq_run_samples(kalman); k++)
        for (int j = 0; j < 4; j++)
            worst = fmax(worst, fabs(channel(kalman, k, pairs[j][0]) -
                                     channel(kalman, k, pairs[j][1])));
    CHECK(worst <= 1e-12, "kalman of zeros: its estimate %.3g from the true state", worst);
    compare_runs(bare, kalman, 1e-9, &bad);
    CHECK(bad == 0, "kalman of zeros: %d values more than 1e-9 from the run without a sensor",
          bad);
    mq_run_free(kalman);
    mq_params_free(kp);
    mq_run_free(noisy);
    mq_params_free(np);
    mq_run_free(bare);
}

/* The chi-square quantile of n degrees of freedom at the standard normal
 * quantile z, by Wilson and Hilferty's cube (relative error below 1e-3
 * for n in the hundreds). */
static double chi2_quantile(double n, double z)
{
    double c = 2 / (9 * n);
    return n * pow(1 - c + z * sqrt(c), 3);
}

/* The mean over runs of the NEES of kalman's position and velocity
 * estimate, 6 degrees of freedom, at the end of the straight flight. */
static double mean_nees(mq_params *kp, int runs)
{
    double sum = 0;
    for (int i = 0; i < runs; i++) {
        mq_loop loop = straight_loop(component(reg, MQ_KIND_SENSOR, "kalman"), kp);
        loop.stream = (uint64_t)i + 1;
        mq_run *run = run_loop(&loop, settings);
        CHECK(mq_run_get_status(run) == MQ_RUN_COMPLETED, "run %d: %s", i, mq_run_reason(run));
        int k = mq_run_samples(run) - 1;
        for (int a = 0; a < 3; a++) {
            char name[4][16];
            snprintf(name[0], 16, "P_rr_%c", "xyz"[a]);
            snprintf(name[1], 16, "P_rv_%c", "xyz"[a]);
            snprintf(name[2], 16, "P_vv_%c", "xyz"[a]);
            double prr = channel(run, k, name[0]), prv = channel(run, k, name[1]),
                   pvv = channel(run, k, name[2]);
            snprintf(name[0], 16, "seen_r%c", "xyz"[a]);
            snprintf(name[1], 16, "r%c", "xyz"[a]);
            snprintf(name[2], 16, "seen_v%c", "xyz"[a]);
            snprintf(name[3], 16, "v%c", "xyz"[a]);
            double er = channel(run, k, name[0]) - channel(run, k, name[1]);
            double ev = channel(run, k, name[2]) - channel(run, k, name[3]);
            double det = prr * pvv - prv * prv;
            sum += (pvv * er * er - 2 * prv * er * ev + prr * ev * ev) / det;
        }
        mq_run_free(run);
    }
    return sum / runs;
}

/* On the straight flight, position measured at 10 Hz with 0.1 m of noise
 * and the accelerometer's 0.5 m/s^2: the mean NEES over the runs within
 * the two-sided 99% bounds of chi-square(6 runs) / runs, and so with the
 * velocity measured too; a filter that assumes twice (or half) the noise
 * is out of them. */
static void test_nees(void)
{
    int runs = 120;
    mq_params *kp = sensor_params("kalman");
    set_number(kp, "rate", 10);
    set_vector3(kp, "position_std", 0.1);
    set_vector3(kp, "acceleration_std", 0.5);
    set_param(kp, "initial_std", 2, (const double[]){ 0.1, 0.1 });
    double z = 2.5758293035489004; /* the standard normal's 0.995 quantile */
    double lo = chi2_quantile(6.0 * runs, -z) / runs, hi = chi2_quantile(6.0 * runs, z) / runs;
    double tuned = mean_nees(kp, runs);
    printf("NEES over %d runs: %.3f, 99%% bounds [%.3f, %.3f] (6 dof)\n", runs, tuned, lo, hi);
    CHECK(tuned >= lo && tuned <= hi, "the tuned filter's NEES %.3f out of [%.3f, %.3f]", tuned,
          lo, hi);
    set_vector3(kp, "velocity_std", 0.05);
    double with_velocity = mean_nees(kp, runs);
    printf("NEES with the velocity measured: %.3f\n", with_velocity);
    CHECK(with_velocity >= lo && with_velocity <= hi, "the tuned filter's NEES %.3f with the "
          "velocity measured out of [%.3f, %.3f]", with_velocity, lo, hi);
    for (int j = 0; j < 2; j++) {
        double scale = j == 0 ? 2 : 0.5;
        set_number(kp, "noise_scale", scale);
        double nees = mean_nees(kp, runs);
        printf("NEES assuming %g times the noise: %.3f\n", scale, nees);
        CHECK(nees < lo || nees > hi, "a filter assuming %g times the noise: NEES %.3f within "
              "[%.3f, %.3f]", scale, nees, lo, hi);
    }
    mq_params_free(kp);
}

/* The root mean square of seen_<name> - <name> over the samples of run
 * from time t0 on. */
static double rms_error(const mq_run *run, const char *name, double t0)
{
    char seen[32];
    snprintf(seen, sizeof seen, "seen_%s", name);
    double sum = 0;
    int n = 0;
    for (int k = 0; k < mq_run_samples(run); k++)
        if (mq_run_time(run, k) >= t0) {
            double e = channel(run, k, seen) - channel(run, k, name);
            sum += e * e;
            n++;
        }
    return sqrt(sum / n);
}

/* complementary: without noise its attitude is the true one but for the
 * integration of the gyro; with white noise of std s on the measured
 * angles at every step, its error is that of the measurement through the
 * filter's low-pass, x += g (z - x) with g = 1 - exp(-dt / time_constant):
 * a stationary std of s sqrt(g / (2 - g)) while the vehicle hovers, below
 * a fifth of s on the straight flight, where noisy sees s itself. */
static void test_complementary(void)
{
    const mq_component *cf = component(reg, MQ_KIND_SENSOR, "complementary");
    mq_params *cp = sensor_params("complementary");
    mq_loop loop = straight_loop(cf, cp);
    mq_run *run = run_loop(&loop, settings);
    double worst = 0;
    for (int a = 0; a < 3; a++) {
        static const char *const angles[] = { "phi", "theta", "psi" };
        worst = fmax(worst, rms_error(run, angles[a], 0));
    }
    CHECK(worst < 1e-4, "complementary of zeros: its attitude %.3g rad from the true one", worst);
    mq_run_free(run);

    double s = 0.05, tau = 0.5, dt = 1e-3, g = 1 - exp(-dt / tau);
    set_vector3(cp, "attitude_std", s);
    set_number(cp, "time_constant", tau);
    run = run_loop(&loop, settings);
    double flight = rms_error(run, "theta", 3 * tau); /* past the first measurement's error */
    mq_run_free(run);
    mq_params *np = sensor_params("noisy");
    set_vector3(np, "attitude_std", s);
    loop = straight_loop(component(reg, MQ_KIND_SENSOR, "noisy"), np);
    run = run_loop(&loop, settings);
    double raw = rms_error(run, "theta", 3 * tau);
    mq_run_free(run);
    printf("attitude error on the straight flight: %.4f rad filtered, %.4f rad measured\n",
           flight, raw);
    CHECK(flight < s / 5, "complementary: %.4f rad of error, more than a fifth of %g", flight, s);
    CHECK(fabs(raw - s) < 0.1 * s, "noisy: %.4f rad of error, not the measurement's %g", raw, s);

    const double point[6] = { 0, 0, 1, 0.01, 0, 1 };
    mq_mission *hover = mq_mission_new(point, 2, 1, NULL, 0);
    mq_params *long_settings = sim_settings(dt, 10, 100);
    loop = straight_loop(cf, cp);
    loop.mission = hover;
    run = run_loop(&loop, long_settings);
    double steady = rms_error(run, "theta", 3 * tau), want = s * sqrt(g / (2 - g));
    printf("attitude error hovering: %.5f rad, the low-pass's %.5f rad\n", steady, want);
    CHECK(steady > 0.6 * want && steady < 1.5 * want, "complementary hovering: %.5f rad of "
          "error, the low-pass gives %.5f", steady, want);
    mq_run_free(run);
    mq_params_free(long_settings);
    mq_mission_free(hover);
    mq_params_free(np);
    mq_params_free(cp);
}

/* With noise and a bias on what the controller sees, rmse_x is that of
 * the true position rx against ref_x, not of what the controller saw (the
 * bias flies the vehicle off the reference, so that what it sees is on
 * it). */
static void test_metrics_true_state(void)
{
    mq_params *np = sensor_params("noisy");
    set_vector3(np, "position_std", 0.3);
    set_vector3(np, "position_bias", 0.5);
    mq_loop loop = straight_loop(component(reg, MQ_KIND_SENSOR, "noisy"), np);
    loop.stream = 7;
    mq_run *run = run_loop(&loop, settings);
    CHECK(mq_run_get_status(run) == MQ_RUN_COMPLETED, "%s", mq_run_reason(run));
    double true_sq = 0, seen_sq = 0;
    int n = mq_run_samples(run);
    for (int k = 0; k < n; k++) {
        double e = channel(run, k, "rx") - channel(run, k, "ref_x");
        double s = channel(run, k, "seen_rx") - channel(run, k, "ref_x");
        true_sq += e * e;
        seen_sq += s * s;
    }
    double rmse = NAN;
    for (int i = 0; i < mq_run_metric_count(run); i++)
        if (strcmp(mq_run_metric_name(run, i), "rmse_x") == 0)
            rmse = mq_run_metric_value(run, i);
    CHECK_NEAR(rmse, sqrt(true_sq / n), 1e-12 * sqrt(true_sq / n));
    CHECK(fabs(sqrt(seen_sq / n) - rmse) > 0.1, "the RMSE of what the controller saw, %.3f m, not "
          "apart from the true one, %.3f m", sqrt(seen_sq / n), rmse);
    mq_run_free(run);
    mq_params_free(np);
}

/* The message of the error of setting parameter name of sensor `sensor`
 * to the n numbers v into msg, or of making an instance of it; "" when
 * neither fails. */
static void refusal(const char *sensor, const char *name, int n, const double *v, char *msg)
{
    mq_params *p = sensor_params(sensor);
    mq_error err = { 0 };
    int i = mq_params_index(p, name, &err);
    msg[0] = '\0';
    if (i < 0 || mq_params_set(p, i, v, n, &err) != MQ_OK) {
        snprintf(msg, MQ_ERRMSG_SIZE, "%s", err.msg);
    } else {
        mq_loop loop = straight_loop(component(reg, MQ_KIND_SENSOR, sensor), p);
        mq_run *run = NULL;
        if (mq_sim_run(&loop, settings, NULL, &run, &err) != MQ_OK)
            snprintf(msg, MQ_ERRMSG_SIZE, "%s", err.msg);
        mq_run_free(run);
    }
    mq_params_free(p);
}

static void test_bad_input(void)
{
    char msg[MQ_ERRMSG_SIZE];
    static const char *const sensors[] = { "noisy", "kalman", "complementary" };
    for (int s = 0; s < 3; s++) {
        /* 300 Hz at dt = 1 ms is 3.33 steps */
        refusal(sensors[s], "rate", 1, (const double[]){ 300 }, msg);
        CHECK_CONTAINS(msg, "rate: expected a rate whose period is a whole number of steps");
        CHECK_CONTAINS(msg, "300 Hz");
        refusal(sensors[s], "rate", 1, (const double[]){ 2000 }, msg);
        CHECK_CONTAINS(msg, "rate: expected at most 1/dt = 1000 Hz, got 2000 Hz");
        refusal(sensors[s], "velocity_std", 3, (const double[]){ 0, -0.1, 0 }, msg);
        CHECK_CONTAINS(msg, "velocity_std");
        CHECK_CONTAINS(msg, "-0.1");
        refusal(sensors[s], "altitude_std", 3, (const double[]){ 1, 1, 1 }, msg);
        CHECK_CONTAINS(msg, "altitude_std");
        CHECK_CONTAINS(msg, "attitude_std"); /* the suggestion */
        refusal(sensors[s], "rate", 1, (const double[]){ 100 }, msg);
        CHECK(msg[0] == '\0', "%s at 100 Hz refused: %s", sensors[s], msg);
    }
    refusal("kalman", "noise_scale", 1, (const double[]){ 0 }, msg);
    CHECK_CONTAINS(msg, "noise_scale");
}

/* A sensor that draws noise makes the loop's own noise: a pure loop (a
 * surrogate's sample) refuses it, naming the sensor and why; one of zeros
 * is pure. */
static void test_own_noise(void)
{
    mq_params *np = sensor_params("noisy");
    const mq_component *noisy = component(reg, MQ_KIND_SENSOR, "noisy");
    mq_loop loop = straight_loop(noisy, np);
    loop.pure = 1;
    char why[256];
    CHECK(mq_loop_noise_source(&loop, why, sizeof why) == -1, "noisy of zeros draws noise: %s",
          why);
    set_vector3(np, "attitude_std", 0.01);
    CHECK(mq_disturbance_capabilities(noisy, np, why, sizeof why) == MQ_CAP_OWN_NOISE,
          "noisy with attitude noise: capabilities %#x",
          mq_disturbance_capabilities(noisy, np, NULL, 0));
    CHECK_CONTAINS(why, "attitude_std");
    mq_run *run = NULL;
    mq_error err;
    CHECK(mq_sim_run(&loop, settings, NULL, &run, &err) == MQ_ERR_MODEL, "a pure loop ran noisy");
    CHECK_CONTAINS(err.msg, "noisy: draws its own random numbers (attitude_std is not zero)");
    mq_run_free(run);
    mq_params_free(np);
    mq_params *kp = sensor_params("kalman");
    set_vector3(kp, "acceleration_std", 0.1);
    CHECK(mq_disturbance_capabilities(component(reg, MQ_KIND_SENSOR, "kalman"), kp, why,
                                      sizeof why) == MQ_CAP_OWN_NOISE, "kalman's accelerometer "
          "noise not its own");
    CHECK_CONTAINS(why, "acceleration_std");
    mq_params_free(kp);
}

/* A measure that sees the true state. */
static int pass_through(void *self, double t, const double *x, const double *u_prev,
                        double *seen, double *signals, char *err, size_t errlen)
{
    (void)self, (void)t, (void)x, (void)u_prev, (void)seen, (void)signals, (void)err;
    (void)errlen;
    return 0;
}

/* A measure that sees no y after t = 0.1 s. */
static int blind(void *self, double t, const double *x, const double *u_prev, double *seen,
                 double *signals, char *err, size_t errlen)
{
    (void)self, (void)x, (void)u_prev, (void)signals, (void)err, (void)errlen;
    if (t > 0.1)
        seen[MQ_X_R + 1] = NAN;
    return 0;
}

/* A measure that fails after t = 0.2 s. */
static int lost(void *self, double t, const double *x, const double *u_prev, double *seen,
                double *signals, char *err, size_t errlen)
{
    (void)self, (void)x, (void)u_prev, (void)seen, (void)signals;
    return t > 0.2 ? snprintf(err, errlen, "lost its fix") < 0 ? -1 : 1 : 0;
}

static void *make_nothing(const mq_component *c, const mq_value *p, const mq_env *env,
                          char *err, size_t errlen)
{
    (void)c, (void)p, (void)env, (void)err, (void)errlen;
    static int nothing;
    return &nothing;
}

/* The registry's message for the sensor c, "" when it is accepted. */
static const char *registered(const mq_component *c)
{
    static mq_error err;
    mq_registry *r = mq_registry_new(NULL);
    err.msg[0] = '\0';
    mq_registry_add(r, c, "test", &err);
    mq_registry_free(r);
    return err.msg;
}

/* A sensor of an ABI before the kind existed, one without its measure op
 * and one recording a metric's name are refused; a good one registers. */
static void test_registry_checks(void)
{
    static const mq_channel metric_name[1] = { { "rmse_x", "m", MQ_ROLE_NONE, 0 } };
    mq_sensor_ops good = { .size = sizeof good, .create = make_nothing,
                           .measure = pass_through };
    mq_sensor_ops no_measure = good, bad_signal = good;
    no_measure.measure = NULL;
    bad_signal.nsignals = 1;
    bad_signal.signals = metric_name;
    mq_component c = { MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SENSOR, "probe", "1.0", "a probe",
                       { NULL, 0, NULL, 0 }, { .sensor = &good }, NULL };
    CHECK(registered(&c)[0] == '\0', "a good sensor refused: %s", registered(&c));
    c.abi_minor = 10;
    CHECK_CONTAINS(registered(&c), "probe: kind: expected a kind of ABI 5.10, got the sensor "
                   "kind, new in 5.11");
    c.abi_minor = MQ_ABI_MINOR;
    c.ops.sensor = &no_measure;
    CHECK_CONTAINS(registered(&c), "sensor 'probe' lacks a valid measure");
    c.ops.sensor = &bad_signal;
    CHECK_CONTAINS(registered(&c), "rmse_x");

    /* a state that is not finite, or a failed measure, stops the run with
     * the sensor named */
    mq_sensor_ops blind_ops = good;
    blind_ops.measure = blind;
    c.ops.sensor = &blind_ops;
    mq_params *p = mq_params_new(&c.schema);
    mq_loop loop = straight_loop(&c, p);
    mq_run *run = run_loop(&loop, settings);
    CHECK(mq_run_get_status(run) == MQ_RUN_FAILED, "a blind sensor's run did not fail");
    CHECK_CONTAINS(mq_run_reason(run), "sensor 'probe': gave a non-finite state (ry = nan) at "
                   "t = 0.101 s");
    mq_run_free(run);
    blind_ops.measure = lost;
    run = run_loop(&loop, settings);
    CHECK_CONTAINS(mq_run_reason(run), "sensor 'probe': lost its fix at t = 0.201 s");
    mq_run_free(run);
    blind_ops.measure = pass_through;
    run = run_loop(&loop, settings);
    CHECK(mq_run_get_status(run) == MQ_RUN_COMPLETED, "%s", mq_run_reason(run));
    mq_run_free(run);
    mq_params_free(p);
}

int main(void)
{
    mq_error err;
    reg = mq_registry_new(&err);
    if (!reg) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    const double wp[6] = { 0, 0, 1, 2, 0, 1 };
    mission = mq_mission_new(wp, 2, 1, NULL, 0);
    settings = sim_settings(1e-3, mq_mission_default_duration(mission), 50);
    plant_params = mq_params_new(&component(reg, MQ_KIND_PLANT, "quadrotor")->schema);
    pid_params = mq_params_new(&component(reg, MQ_KIND_CONTROLLER, "pid")->schema);
    test_zero_noise();
    test_nees();
    test_complementary();
    test_metrics_true_state();
    test_bad_input();
    test_own_noise();
    test_registry_checks();
    mq_params_free(pid_params);
    mq_params_free(plant_params);
    mq_params_free(settings);
    mq_mission_free(mission);
    mq_registry_free(reg);
    return check_report("test_sensors");
}
