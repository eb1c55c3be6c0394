/*
 * test_thrust.c - from thrust vector to rotor commands: the attitude whose
 * thrust direction n = R_GB e3 is the vector's, the attitude loop at rest
 * giving hover, the loop's torque realised through the mixer, the clip into
 * the tilt cone, the thrust-vector controllers' adapter and its refused
 * limits, and the seed's gust (Eq. 27) on the force and the torque, and
 * along the stage times of a long run.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fixture.h"

static double uniform(double a, double b)
{
    return a + (b - a) * (rand() / (RAND_MAX + 1.0));
}

static const mq_vehicle ardrone2 = { .mass = 0.429, .g = 9.80665, .arm = 0.1785,
                                     .J = { 2.238e-3, 2.986e-3, 4.804e-3 },
                                     .rotor_inertia = 2.030e-5, .k_f = 8.050e-6,
                                     .k_tau = 2.423e-7, .tau = 4.718e-3, .k_w = 1, .w_max = 1047 };

static void test_thrust_to_attitude(void)
{
    for (int trial = 0; trial < 200; trial++) {
        double f[3] = { uniform(-3, 3), uniform(-3, 3), uniform(0.5, 8) }, F, att[3];
        mq_thrust_to_attitude(f, 0.3, &F, att);
        double norm = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        CHECK_NEAR(F, norm, 1e-12);
        double ph = att[0], th = att[1];
        double n[3] = { sin(th), -sin(ph) * cos(th), cos(ph) * cos(th) };
        for (int i = 0; i < 3; i++)
            CHECK_NEAR(n[i] * F, f[i], 1e-12);
        CHECK_NEAR(att[2], 0.3, 0);
    }
}

static void test_attitude_loop(void)
{
    mq_attitude_gains k = { { 400, 400, 25 }, { 32, 32, 8 } };
    double x[16] = { 0 }, level[3] = { 0, 0, 0 }, w[4];
    double weight = ardrone2.mass * ardrone2.g;
    mq_attitude_control(&ardrone2, &k, x, weight, level, w);
    double hover = sqrt(weight / (4 * ardrone2.k_f));
    for (int i = 0; i < 4; i++)
        CHECK_NEAR(w[i], hover, 1e-9);

    /* an attitude error and body rates: the rotor thrusts realise, through
     * Gamma, the thrust and the loop's torque worked out here */
    x[6] = 0.05, x[7] = -0.03, x[8] = 0.2, x[9] = 0.4, x[10] = -0.2, x[11] = 0.1;
    double cmd[3] = { 0.1, 0.02, 0.25 }, f[4], FT[4];
    mq_attitude_control(&ardrone2, &k, x, weight, cmd, w);
    for (int i = 0; i < 4; i++)
        f[i] = ardrone2.k_f * w[i] * w[i];
    mq_mixer_forward(&ardrone2, f, FT);
    const double *J = ardrone2.J, *W = x + 9;
    double JW[3] = { J[0] * W[0], J[1] * W[1], J[2] * W[2] };
    double cross[3] = { W[1] * JW[2] - W[2] * JW[1], W[2] * JW[0] - W[0] * JW[2],
                        W[0] * JW[1] - W[1] * JW[0] };
    CHECK_NEAR(FT[0], weight, 1e-9);
    for (int i = 0; i < 3; i++) {
        double T = cross[i] + J[i] * (k.kp[i] * (cmd[i] - x[6 + i]) - k.kd[i] * W[i]);
        CHECK_NEAR(FT[1 + i], T, 1e-9);
    }
}

/* A thrust-vector controller of the registry, adapted: an instance for the
 * AR Drone 2 on a mission, or NULL with err. */
static mq_instance *adapted(const mq_component *c, const mq_params *p, const mq_mission *mission,
                            mq_error *err)
{
    mq_env env = { .dt = 1e-3, .duration = 5, .mission = mission, .vehicle = &ardrone2,
                   .nominal = &ardrone2, .nx = 16, .nu = 4 };
    return mq_instance_new(c, p, &env, err);
}

/* The clip into the cone of limits worked out here; the adapter of the
 * thrust-vector controllers: the shared parameters first in the schema,
 * the thrust vector held over a period, the refused limits. */
static void test_clip_and_limits(void)
{
    static const double wp[6] = { 0, 0, 0, 1, 0, 0 };
    double full = 4 * ardrone2.k_f * ardrone2.w_max * ardrone2.w_max;
    const mq_thrust_limits lim = { 30 * MQ_PI / 180, 0.1 * ardrone2.mass * ardrone2.g,
                                   0.8 * full };
    double f[3] = { 10, -10, 100 };
    CHECK(mq_thrust_clip(&lim, f) == 2, "both limits act");
    CHECK_NEAR(f[2], lim.f_max * cos(lim.tilt_max), 1e-12);
    CHECK_NEAR(hypot(f[0], f[1]), tan(lim.tilt_max) * f[2], 1e-9);
    CHECK_NEAR(f[0], -f[1], 1e-12); /* the direction of f_xy is kept */
    double g[3] = { 0.1, 0.2, 4 };
    CHECK(mq_thrust_clip(&lim, g) == 0 && g[0] == 0.1 && g[2] == 4, "inside: untouched");

    mq_registry *reg = mq_registry_new(NULL);
    mq_mission *mission = mq_mission_new(wp, 2, 1, NULL, 0);
    static const char *const shared[] = { "period", "phi_max", "f_max_ratio", "f_min_ratio",
                                          "yaw", "kp_attitude", "kd_attitude" };
    static const struct {
        const char *name;
        double period;
        long steps;
    } controllers[] = { { "mpc", 0.05, 50 }, { "pid", 0.01, 10 } };
    for (int k = 0; k < 2; k++) {
        const mq_component *c = component(reg, MQ_KIND_CONTROLLER, controllers[k].name);
        CHECK(c->kind == MQ_KIND_CONTROLLER && c->schema.nparams > 7, "%s: adapted", c->name);
        for (int i = 0; i < 7; i++)
            CHECK(strcmp(c->schema.params[i].name, shared[i]) == 0, "%s: parameter %d is %s",
                  c->name, i + 1, c->schema.params[i].name);
        CHECK_NEAR(c->schema.params[0].def, controllers[k].period, 0);
        CHECK(mq_component_channel_count(c) == 10 &&
                  strcmp(mq_component_channel(c, 0)->name, "thrust_cmd") == 0 &&
                  mq_component_channel(c, 0)->role == MQ_ROLE_THRUST_COMMAND,
              "%s: the thrust-loop signals", c->name);

        /* moving along x from rest: the thrust vector changes only at updates */
        CHECK(c->ops.controller->nsignals <= 16, "%s: %d signals", c->name,
              c->ops.controller->nsignals);
        if (c->ops.controller->nsignals > 16)
            continue;
        mq_params *p = mq_params_new(&c->schema);
        mq_error err;
        mq_instance *in = adapted(c, p, mission, &err);
        CHECK(in != NULL, "%s", err.msg);
        double x[16] = { 0 }, u[4], sig[16], last = 0;
        char msg[MQ_ERRMSG_SIZE];
        for (int i = 12; i < 16; i++)
            x[i] = sqrt(ardrone2.mass * ardrone2.g / (4 * ardrone2.k_f));
        for (long step = 0; in && step < 4 * controllers[k].steps; step++) {
            x[0] = 0.001 * (double)step; /* a position the reference does not match */
            CHECK(mq_controller_update(in, (double)step * 1e-3, x, u, sig, msg, sizeof msg) == 0,
                  "%s", msg);
            if (step % controllers[k].steps != 0)
                CHECK(sig[4] == last, "%s: f_x changed between updates at step %ld", c->name,
                      step);
            else if (step > 0)
                CHECK(sig[4] != last, "%s: f_x the same after an update at step %ld", c->name,
                      step);
            last = sig[4];
            double F, att[3];
            mq_thrust_to_attitude(sig + 4, 0, &F, att);
            CHECK_NEAR(sig[0], F, 1e-12);
        }
        mq_instance_free(in);

        set_number(p, "f_max_ratio", 0.05);
        CHECK(adapted(c, p, mission, &err) == NULL, "hover above the cap accepted");
        CHECK_CONTAINS(err.msg, "hover thrust");
        set_number(p, "f_min_ratio", 0.99);
        set_number(p, "f_max_ratio", 0.1);
        CHECK(adapted(c, p, mission, &err) == NULL, "f_min above the cap accepted");
        CHECK_CONTAINS(err.msg, "f_min_ratio");
        CHECK(adapted(c, p, NULL, &err) == NULL, "no mission accepted");
        CHECK_CONTAINS(err.msg, "mission");
        mq_params_free(p);
    }
    mq_mission_free(mission);
    mq_registry_free(reg);
}

/* Eq. 27 on each axis: F_i = amplitude_i sin(frequency_i t); the same law
 * on the torque with acts_on = "torque", and nothing on the force. */
static void test_sine_gust(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *gust = component(reg, MQ_KIND_DISTURBANCE, "sine_gust");
    mq_params *p = mq_params_new(&gust->schema);
    const double amp[3] = { 0.25, -0.1, 0.3 }, freq[3] = { 3.0, 2.5, 4.0 };
    set_param(p, "amplitude", 3, amp);
    set_param(p, "frequency", 3, freq);
    for (int torque = 0; torque < 2; torque++) {
        mq_error err;
        CHECK(mq_params_set_choice(p, mq_params_index(p, "acts_on", NULL),
                                   torque ? "torque" : "force", &err) == MQ_OK, "%s", err.msg);
        void *self = make_disturbance(gust, p, 1e-3, 5, 0);
        double x[16] = { 0 };
        for (double t = 0; t < 5; t += 0.37) {
            mq_wrench w = eval_disturbance(gust, self, t, x);
            for (int i = 0; i < 3; i++) {
                double want = amp[i] * sin(freq[i] * t);
                CHECK_NEAR(torque ? w.torque[i] : w.force[i], want, 1e-15);
                CHECK((torque ? w.force[i] : w.torque[i]) == 0 && w.wind[i] == 0,
                      "the %s gust set something else", torque ? "torque" : "force");
            }
        }
        mq_instance_free(self);
    }
    /* the law at the last time asked is kept: asked again, and after an
     * earlier time, the same numbers (on the torque, as p was left above) */
    void *kept = make_disturbance(gust, p, 1e-3, 5, 0);
    double x0[16] = { 0 };
    const double ts[] = { 0.25, 0.25, 0.1, 0.25, 0 };
    for (int j = 0; j < 5; j++) {
        mq_wrench w = eval_disturbance(gust, kept, ts[j], x0);
        for (int i = 0; i < 3; i++)
            CHECK_NEAR(w.torque[i], amp[i] * sin(freq[i] * ts[j]), 1e-15);
    }
    mq_instance_free(kept);
    /* the defaults: the seed's nominal gust, 0.2 N and pi rad/s on every axis */
    mq_params *d = mq_params_new(&gust->schema);
    void *self = make_disturbance(gust, d, 1e-3, 5, 0);
    double x[16] = { 0 };
    mq_wrench w = eval_disturbance(gust, self, 0.7, x);
    for (int i = 0; i < 3; i++)
        CHECK_NEAR(w.force[i], 0.2 * sin(MQ_PI * 0.7), 1e-15);
    mq_instance_free(self);
    mq_params_free(d);
    mq_params_free(p);
    mq_registry_free(reg);
}

/* sin(w t) to an ulp, the product w t carried exactly (fma gives its
 * rounding error). */
static double sin_of_product(double w, double t)
{
    double hi = w * t, lo = fma(w, t, -hi);
    return sin(hi) + cos(hi) * lo;
}

/* On the stage times of a run, which the gust follows by angle addition,
 * every axis stays within 1e-14 of the amplitude of the true sine over a
 * mission of 10 s; times off the grid and times asked out of order too. */
static void test_sine_gust_stages(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *gust = component(reg, MQ_KIND_DISTURBANCE, "sine_gust");
    mq_params *p = mq_params_new(&gust->schema);
    const double amp[3] = { 0.2, -0.3, 5 }, freq[3] = { MQ_PI, 2.7, 4 }, dt = 1e-3;
    set_param(p, "amplitude", 3, amp);
    set_param(p, "frequency", 3, freq);
    void *self = make_disturbance(gust, p, dt, 10, 0);
    double x[16] = { 0 }, worst = 0;
    for (long k = 0; k < 10000; k++) {
        double t = (double)k * dt, t_end = (double)(k + 1) * dt, h2 = 0.5 * (t_end - t);
        const double stage[4] = { t, t + h2, t + h2, t_end };
        for (int j = 0; j < 4; j++) {
            mq_wrench w = eval_disturbance(gust, self, stage[j], x);
            for (int i = 0; i < 3; i++)
                worst = fmax(worst, fabs(w.force[i] / amp[i] - sin_of_product(freq[i], stage[j])));
        }
    }
    CHECK(worst <= 1e-14, "largest error %.3g of the amplitude, expected at most 1e-14", worst);
    const double ts[] = { 3.3e-4, 7.25, 0.5, 1e-7, 9.0005, 9.0005, 2.00025 };
    for (int j = 0; j < (int)(sizeof ts / sizeof ts[0]); j++) {
        mq_wrench w = eval_disturbance(gust, self, ts[j], x);
        for (int i = 0; i < 3; i++)
            CHECK_NEAR(w.force[i] / amp[i], sin_of_product(freq[i], ts[j]), 1e-14);
    }
    mq_instance_free(self);
    mq_params_free(p);
    mq_registry_free(reg);
}

int main(void)
{
    srand(7);
    test_thrust_to_attitude();
    test_attitude_loop();
    test_clip_and_limits();
    test_sine_gust();
    test_sine_gust_stages();
    return check_report("test_thrust");
}
