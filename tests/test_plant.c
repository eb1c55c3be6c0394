/*
 * test_plant.c - the quadrotor plant against facts derived by hand: hover,
 * free fall, the mixer, the thrust direction n = R_GB e3, yaw at constant
 * body rate, the rotor step response, the gyroscopic term, RK4's order, and
 * the aerodynamic forces at a constant airspeed.
 */
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "fixture.h"

static mq_registry *reg;
static const mq_component *quad, *openloop;

/* A uniform random number in [a, b) (deterministic sequence). */
static double uniform(double a, double b)
{
    return a + (b - a) * (rand() / (RAND_MAX + 1.0));
}

/* An instance of the quadrotor from p, with its vehicle description. */
static mq_instance *make_plant(const mq_params *p, mq_vehicle *veh)
{
    mq_error err;
    mq_env env = { .dt = 1e-3, .duration = 1 };
    mq_instance *self = mq_instance_new(quad, p, &env, &err);
    if (!self) {
        fprintf(stderr, "create: %s\n", err.msg);
        exit(2);
    }
    CHECK(mq_plant_vehicle(self, veh) == 0, "the quadrotor describes no vehicle");
    return self;
}

static mq_run *fly(const mq_params *plant, const double cmd[4], double dt, double duration)
{
    mq_params *c = mq_params_new(&openloop->schema);
    set_param(c, "speed", 4, cmd);
    mq_params *s = sim_settings(dt, duration, 100);
    mq_loop loop = { .plant = quad, .plant_params = plant, .controller = openloop,
                     .controller_params = c };
    mq_run *run = run_loop(&loop, s);
    mq_params_free(c);
    mq_params_free(s);
    return run;
}

static void test_hover(void)
{
    mq_params *p = mq_params_new(&quad->schema);
    double m = 0.429, g = 9.80665, kf = 8.050e-6;
    double w = sqrt(m * g / (4 * kf));
    CHECK_NEAR(w, 361.46, 0.005);
    double ws[4] = { w, w, w, w }, r0[3] = { 1, 2, 3 };
    set_param(p, "rotor_speeds", 4, ws);
    set_param(p, "position", 3, r0);

    mq_vehicle veh;
    mq_instance *self = make_plant(p, &veh);
    double x[16], dx[16];
    mq_wrench none = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    mq_plant_initial_state(self, x);
    mq_plant_deriv(self, 0, x, ws, &none, dx);
    for (int i = 3; i < 16; i++)
        CHECK(fabs(dx[i]) < 1e-9, "hover: d%s/dt = %g", mq_component_channel(quad, i)->name, dx[i]);
    mq_instance_free(self);

    mq_run *run = fly(p, ws, 1e-3, 5);
    int last = mq_run_samples(run) - 1;
    CHECK(mq_run_get_status(run) == MQ_RUN_COMPLETED, "%s", mq_run_reason(run));
    CHECK_NEAR(mq_run_time(run, last), 5, 1e-12);
    CHECK_NEAR(channel(run, last, "rx"), 1, 1e-9);
    CHECK_NEAR(channel(run, last, "ry"), 2, 1e-9);
    CHECK_NEAR(channel(run, last, "rz"), 3, 1e-9);
    mq_run_free(run);
    mq_params_free(p);
}

/* By default the rotors start at the hover speed of the plant's own mass
 * and k_f: whatever the first command, the vertical acceleration at t = 0
 * is 0 (4 k_f w^2 = m g), for the defaults and for another mass and k_f. */
static void test_hover_start(void)
{
    double masses[2] = { 0.429, 0.61 }, kfs[2] = { 8.050e-6, 6.5e-6 }, g = 9.80665;
    double cmd[4] = { 0, 100, 500, 1000 };
    mq_wrench none = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    for (int c = 0; c < 2; c++) {
        mq_params *p = mq_params_new(&quad->schema);
        if (c > 0) {
            set_param(p, "mass", 1, &masses[c]);
            set_param(p, "k_f", 1, &kfs[c]);
        }
        mq_vehicle veh;
        mq_instance *self = make_plant(p, &veh);
        double x[16], dx[16], w = sqrt(masses[c] * g / (4 * kfs[c]));
        mq_plant_initial_state(self, x);
        mq_plant_deriv(self, 0, x, cmd, &none, dx);
        for (int i = 0; i < 4; i++)
            CHECK_NEAR(x[12 + i], w, 1e-9 * w);
        CHECK(fabs(dx[5]) < 1e-9, "a_z(0) = %g for mass %g", dx[5], masses[c]);
        mq_instance_free(self);
        mq_params_free(p);
    }
}

static void test_free_fall(void)
{
    mq_params *p = mq_params_new(&quad->schema);
    double r0[3] = { 0, 0, 10 }, zero[4] = { 0, 0, 0, 0 }, g = 9.80665;
    set_param(p, "position", 3, r0);
    set_param(p, "rotor_speeds", 4, zero); /* at rest: no thrust at all */
    mq_run *run = fly(p, zero, 1e-3, 1.4);
    for (int k = 0; k < mq_run_samples(run); k++) {
        double t = mq_run_time(run, k);
        CHECK_NEAR(channel(run, k, "rz"), 10 - g * t * t / 2, 1e-9);
        CHECK_NEAR(channel(run, k, "vz"), -g * t, 1e-9);
        CHECK_NEAR(channel(run, k, "rx"), 0, 1e-15);
    }
    mq_run_free(run);
    mq_params_free(p);
}

/* Gamma of seed Eq. 5 written out, and Gamma Gamma^-1 = I through the mixer. */
static void test_mixer(void)
{
    for (int trial = 0; trial < 20; trial++) {
        mq_vehicle v = { 0 };
        v.arm = uniform(0.05, 1);
        v.k_f = uniform(1e-6, 1e-4);
        v.k_tau = uniform(1e-8, 1e-6);
        double a = v.arm / sqrt(2), c = v.k_tau / v.k_f;
        double G[4][4] = { { 1, 1, 1, 1 }, { a, -a, -a, a }, { -a, -a, a, a }, { c, -c, c, -c } };
        double Gm[4][4], Gi[4][4];
        for (int j = 0; j < 4; j++) {
            double e[4] = { 0, 0, 0, 0 }, col[4];
            e[j] = 1;
            mq_mixer_forward(&v, e, col);
            for (int i = 0; i < 4; i++)
                Gm[i][j] = col[i];
            mq_mixer_inverse(&v, e, col);
            for (int i = 0; i < 4; i++)
                Gi[i][j] = col[i];
        }
        for (int i = 0; i < 4; i++)
            for (int j = 0; j < 4; j++) {
                CHECK_NEAR(Gm[i][j], G[i][j], 1e-15);
                double s = 0;
                for (int k = 0; k < 4; k++)
                    s += Gm[i][k] * Gi[k][j];
                CHECK_NEAR(s, i == j, 1e-12);
            }
    }
}

/* R = Rx(phi) Ry(theta) Rz(psi), multiplied out here. */
static void rotation_123(double phi, double theta, double psi, double R[3][3])
{
    double Rx[3][3] = { { 1, 0, 0 }, { 0, cos(phi), -sin(phi) }, { 0, sin(phi), cos(phi) } };
    double Ry[3][3] = { { cos(theta), 0, sin(theta) }, { 0, 1, 0 }, { -sin(theta), 0, cos(theta) } };
    double Rz[3][3] = { { cos(psi), -sin(psi), 0 }, { sin(psi), cos(psi), 0 }, { 0, 0, 1 } };
    double T[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            T[i][j] = 0;
            for (int k = 0; k < 3; k++)
                T[i][j] += Rx[i][k] * Ry[k][j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            R[i][j] = 0;
            for (int k = 0; k < 3; k++)
                R[i][j] += T[i][k] * Rz[k][j];
        }
}

/* The thrust acts along n = R_GB e3, a unit vector, for random angles. */
static void test_thrust_direction(void)
{
    mq_params *p = mq_params_new(&quad->schema);
    double w = 400, ws[4] = { w, w, w, w };
    set_param(p, "rotor_speeds", 4, ws);
    mq_vehicle veh;
    mq_instance *self = make_plant(p, &veh);
    double F = 4 * veh.k_f * w * w;
    mq_wrench none = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    for (int trial = 0; trial < 100; trial++) {
        double x[16], dx[16], R[3][3];
        mq_plant_initial_state(self, x);
        x[6] = uniform(-MQ_PI, MQ_PI);
        x[7] = uniform(-1.5, 1.5);
        x[8] = uniform(-MQ_PI, MQ_PI);
        mq_plant_deriv(self, 0, x, ws, &none, dx);
        double n[3] = { dx[3] * veh.mass / F, dx[4] * veh.mass / F,
                        (dx[5] + veh.g) * veh.mass / F };
        CHECK_NEAR(sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]), 1, 1e-12);
        rotation_123(x[6], x[7], x[8], R);
        for (int i = 0; i < 3; i++)
            CHECK_NEAR(n[i], R[i][2], 1e-12);
    }
    mq_instance_free(self);
    mq_params_free(p);
}

/* Omega = (0, 0, w) from level attitude: psi = w t, phi = theta = 0. */
static void test_constant_yaw_rate(void)
{
    mq_params *p = mq_params_new(&quad->schema);
    double W[3] = { 0, 0, 0.7 }, zero[4] = { 0, 0, 0, 0 };
    set_param(p, "body_rates", 3, W);
    mq_run *run = fly(p, zero, 1e-3, 4);
    for (int k = 0; k < mq_run_samples(run); k++) {
        double t = mq_run_time(run, k);
        CHECK_NEAR(channel(run, k, "psi"), 0.7 * t, 1e-9);
        CHECK_NEAR(channel(run, k, "phi"), 0, 1e-12);
        CHECK_NEAR(channel(run, k, "theta"), 0, 1e-12);
    }
    mq_run_free(run);
    mq_params_free(p);
}

/* From rest, a constant command gives w(t) = k_w wbar (1 - exp(-t/tau)); RK4
 * reproduces it as 1 - R(z)^n exactly, R its stability polynomial. */
static void test_rotor_step(void)
{
    mq_params *p = mq_params_new(&quad->schema);
    double kw = 1.3, wbar = 500, cmd[4] = { wbar, wbar, wbar, wbar }, dt = 1e-3;
    double up[3] = { 0, 0, 1e3 }, rest[4] = { 0, 0, 0, 0 };
    set_number(p, "k_w", kw);
    set_param(p, "position", 3, up);
    set_param(p, "rotor_speeds", 4, rest);
    mq_run *run = fly(p, cmd, dt, 0.1);
    double tau = 4.718e-3, z = -dt / tau;
    double R = 1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24;
    for (int k = 0; k < mq_run_samples(run); k++) {
        double t = mq_run_time(run, k), n = round(t / dt);
        double exact = kw * wbar * (1 - exp(-t / tau));
        double rk4 = kw * wbar * (1 - pow(R, n));
        for (int i = 1; i <= 4; i++) {
            char name[24]; /* room for any int, as the compiler counts it */
            snprintf(name, sizeof name, "omega%d", i);
            CHECK_NEAR(channel(run, k, name), rk4, 1e-9 * kw * wbar);
            /* RK4's global error on this decay stays below (dt/tau)^4/24 */
            CHECK_NEAR(channel(run, k, name), exact, pow(dt / tau, 4) / 24 * kw * wbar);
        }
    }
    mq_run_free(run);
    mq_params_free(p);
}

/* With Omega_x != 0 and unequal rotor speeds, dOmega_y/dt is the sum of the
 * Euler term, the gyroscopic term and the control torque, worked out here. */
static void test_gyroscopic_term(void)
{
    mq_params *p = mq_params_new(&quad->schema);
    double W[3] = { 1.5, -0.4, 0.8 }, ws[4] = { 300, 420, 350, 380 };
    set_param(p, "body_rates", 3, W);
    set_param(p, "rotor_speeds", 4, ws);
    mq_vehicle v;
    mq_instance *self = make_plant(p, &v);
    double x[16], dx[16];
    mq_wrench none = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    mq_plant_initial_state(self, x);
    mq_plant_deriv(self, 0, x, ws, &none, dx);

    double sum = -ws[0] + ws[1] - ws[2] + ws[3];
    double f[4];
    for (int i = 0; i < 4; i++)
        f[i] = v.k_f * ws[i] * ws[i];
    double a = v.arm / sqrt(2);
    double Tx = a * (f[0] - f[1] - f[2] + f[3]), Ty = a * (-f[0] - f[1] + f[2] + f[3]);
    double Tz = v.k_tau / v.k_f * (f[0] - f[1] + f[2] - f[3]);
    double Jx = v.J[0], Jy = v.J[1], Jz = v.J[2], Ir = v.rotor_inertia;
    double dWx = ((Jy - Jz) * W[1] * W[2] + Ir * W[1] * sum + Tx) / Jx;
    double dWy = ((Jz - Jx) * W[2] * W[0] - Ir * W[0] * sum + Ty) / Jy;
    double dWz = ((Jx - Jy) * W[0] * W[1] + Tz) / Jz;
    CHECK_NEAR(dx[9], dWx, 1e-9 * fabs(dWx));
    CHECK_NEAR(dx[10], dWy, 1e-9 * fabs(dWy));
    CHECK_NEAR(dx[11], dWz, 1e-9 * fabs(dWz));

    /* the gyroscopic part alone: switch I_r off and compare */
    set_number(p, "rotor_inertia", 0);
    mq_vehicle v0;
    mq_instance *self0 = make_plant(p, &v0);
    double dx0[16];
    mq_plant_deriv(self0, 0, x, ws, &none, dx0);
    CHECK_NEAR(dx[10] - dx0[10], -Ir * W[0] * sum / Jy, 1e-9 * fabs(Ir * W[0] * sum / Jy));
    mq_instance_free(self);
    mq_instance_free(self0);
    mq_params_free(p);
}

/* Error of the position and attitude against a reference. */
static double state_error(const double *x, const double *ref)
{
    double e = 0;
    for (int i = 0; i < 9; i++)
        e = fmax(e, fabs(x[i] - ref[i]));
    return e;
}

/* Without the gyroscopic term the rotation differs by exactly that term:
 * nothing when sum (-1)^i omega_i = 0, I_r sum (Omega_y, -Omega_x, 0) / J
 * otherwise. */
static void test_no_gyroscopic_variant(void)
{
    double W[3] = { 1.2, -0.7, 0.3 };
    double balanced[4] = { 350, 380, 370, 340 }, unbalanced[4] = { 300, 420, 350, 380 };
    for (int c = 0; c < 2; c++) {
        const double *ws = c ? unbalanced : balanced;
        double dx[2][16], x[16];
        mq_vehicle v;
        for (int variant = 0; variant < 2; variant++) {
            mq_params *p = mq_params_new(&quad->schema);
            mq_error err;
            set_param(p, "body_rates", 3, W);
            set_param(p, "rotor_speeds", 4, ws);
            mq_params_set_choice(p, mq_params_index(p, "gyroscopic", NULL), variant ? "off" : "on",
                                 &err);
            mq_instance *self = make_plant(p, &v);
            mq_wrench none = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
            mq_plant_initial_state(self, x);
            mq_plant_deriv(self, 0, x, ws, &none, dx[variant]);
            mq_instance_free(self);
            mq_params_free(p);
        }
        double sum = -ws[0] + ws[1] - ws[2] + ws[3], Ir = v.rotor_inertia;
        double want[3] = { Ir * sum * W[1] / v.J[0], -Ir * sum * W[0] / v.J[1], 0 };
        for (int i = 0; i < 16; i++) {
            double diff = dx[0][i] - dx[1][i];
            double expect = i >= 9 && i < 12 ? want[i - 9] : 0;
            CHECK_NEAR(diff, expect, 1e-12 * (1 + fabs(expect)));
        }
        if (c == 0)
            CHECK(sum == 0, "the balanced case has sum %g", sum);
    }
}

/* The final state of a rotor-command step from hover with time constant
 * tau (ideal rotors when tau is 0), at dt = 0.1 ms. */
static void rotor_step(double tau, double xf[16])
{
    mq_params *p = mq_params_new(&quad->schema);
    double h = sqrt(0.429 * 9.80665 / (4 * 8.050e-6)), ws[4] = { h, h, h, h };
    double cmd[4] = { h + 30, h - 20, h + 30, h - 20 }, up[3] = { 0, 0, 10 };
    mq_error err;
    set_param(p, "rotor_speeds", 4, ws);
    set_param(p, "position", 3, up);
    if (tau > 0)
        set_number(p, "tau_rotor", tau);
    else
        mq_params_set_choice(p, mq_params_index(p, "rotors", NULL), "ideal", &err);
    mq_run *run = fly(p, cmd, 1e-4, 1.0);
    int last = mq_run_samples(run) - 1;
    for (int i = 0; i < 16; i++)
        xf[i] = mq_run_value(run, last, i);
    mq_run_free(run);
    mq_params_free(p);
}

/* Ideal rotors are the limit tau_rotor -> 0 of the first-order ones: the
 * difference shrinks in proportion to tau. */
static void test_ideal_rotor_limit(void)
{
    double ideal[16], e[3], x[16], taus[3] = { 4.718e-3, 4.718e-3 / 4, 4.718e-3 / 16 };
    rotor_step(0, ideal);
    for (int k = 0; k < 3; k++) {
        rotor_step(taus[k], x);
        e[k] = state_error(x, ideal);
    }
    printf("ideal rotors: differences %.3g %.3g %.3g for tau / 1, 4, 16; ratios %.2f %.2f\n",
           e[0], e[1], e[2], e[0] / e[1], e[1] / e[2]);
    CHECK(e[0] > 0 && e[0] / e[1] > 3 && e[0] / e[1] < 5, "ratio %g", e[0] / e[1]);
    CHECK(e[1] / e[2] > 3 && e[1] / e[2] < 5, "ratio %g", e[1] / e[2]);
}

/* The final state of a smooth manoeuvre at step dt. */
static void manoeuvre(double dt, double xf[16])
{
    mq_params *p = mq_params_new(&quad->schema);
    double W[3] = { 0.6, -0.3, 0.4 }, ws[4] = { 330, 370, 350, 390 }, up[3] = { 0, 0, 10 };
    double att[3] = { 10, -5, 30 };
    double cmd[4] = { 380, 340, 390, 345 };
    set_param(p, "body_rates", 3, W);
    set_param(p, "rotor_speeds", 4, ws);
    set_param(p, "position", 3, up);
    set_param(p, "attitude", 3, att);
    mq_run *run = fly(p, cmd, dt, 1.0);
    int last = mq_run_samples(run) - 1;
    for (int i = 0; i < 16; i++)
        xf[i] = mq_run_value(run, last, i);
    mq_run_free(run);
    mq_params_free(p);
}


/* Halving dt divides RK4's global error by 16 (within 20 %). */
static void test_rk4_order(void)
{
    double ref[16], x1[16], x2[16], x4[16];
    manoeuvre(1e-3 / 32, ref);
    manoeuvre(1e-3, x1);
    manoeuvre(1e-3 / 2, x2);
    manoeuvre(1e-3 / 4, x4);
    double e1 = state_error(x1, ref), e2 = state_error(x2, ref), e4 = state_error(x4, ref);
    printf("rk4 order: errors %.3g %.3g %.3g, ratios %.2f %.2f\n", e1, e2, e4, e1 / e2, e2 / e4);
    CHECK(fabs(e1 / e2 - 16) <= 0.2 * 16, "ratio %g", e1 / e2);
    CHECK(fabs(e2 / e4 - 16) <= 0.2 * 16, "ratio %g", e2 / e4);
}

/* Rotor drag and body drag at a constant airspeed, against the formulas
 * written in the ground frame: the rotor drag is -c T times the airspeed's
 * part across the thrust axis n, v_a - (n . v_a) n; the body drag is
 * -c_b |v_a| v_a; the flapping torque is h e3 x F_B. Read from the change
 * in dv/dt and dOmega/dt against the same state without aerodynamics. */
static void test_aerodynamic_forces(void)
{
    double c = 0.05, h = 0.04, cb = 0.03;
    mq_params *plain = mq_params_new(&quad->schema), *aero = mq_params_new(&quad->schema);
    set_number(aero, "rotor_drag", c);
    set_number(aero, "flapping_height", h);
    set_number(aero, "body_drag", cb);
    mq_vehicle veh;
    mq_instance *p0 = make_plant(plain, &veh), *p1 = make_plant(aero, &veh);
    for (int trial = 0; trial < 50; trial++) {
        double x[16], dx0[16], dx1[16], u[4], R[3][3];
        mq_plant_initial_state(p0, x);
        for (int i = 0; i < 3; i++)
            x[3 + i] = uniform(-4, 4);
        x[6] = uniform(-0.8, 0.8);
        x[7] = uniform(-0.8, 0.8);
        x[8] = uniform(-MQ_PI, MQ_PI);
        double T = 0;
        for (int i = 0; i < 4; i++) {
            x[12 + i] = u[i] = uniform(300, 420);
            T += veh.k_f * x[12 + i] * x[12 + i];
        }
        mq_wrench d = { { 0, 0, 0 }, { 0, 0, 0 }, { uniform(-3, 3), uniform(-3, 3), uniform(-1, 1) } };
        mq_plant_deriv(p0, 0, x, u, &d, dx0);
        mq_plant_deriv(p1, 0, x, u, &d, dx1);
        rotation_123(x[6], x[7], x[8], R);
        double va[3], n[3] = { R[0][2], R[1][2], R[2][2] }, dot = 0, speed = 0;
        for (int i = 0; i < 3; i++) {
            va[i] = x[3 + i] - d.wind[i];
            dot += n[i] * va[i];
            speed += va[i] * va[i];
        }
        speed = sqrt(speed);
        double FG[3], FB[3] = { 0, 0, 0 };
        for (int i = 0; i < 3; i++) {
            double rotor = -c * T * (va[i] - dot * n[i]);
            FG[i] = rotor - cb * speed * va[i];
            CHECK_NEAR((dx1[3 + i] - dx0[3 + i]) * veh.mass, FG[i], 1e-12);
            for (int k = 0; k < 3; k++) /* the rotor drag in the body frame */
                FB[k] += R[i][k] * rotor;
        }
        CHECK_NEAR(FB[2], 0, 1e-12); /* it lies in the rotor plane */
        double torque[3] = { -h * FB[1], h * FB[0], 0 };
        for (int i = 0; i < 3; i++)
            CHECK_NEAR((dx1[9 + i] - dx0[9 + i]) * veh.J[i], torque[i], 1e-12);
        /* no airspeed, no aerodynamics */
        for (int i = 0; i < 3; i++)
            d.wind[i] = x[3 + i];
        mq_plant_deriv(p1, 0, x, u, &d, dx1);
        for (int i = 3; i < 12; i++)
            CHECK_NEAR(dx1[i], dx0[i], 1e-12);
    }
    mq_instance_free(p0);
    mq_instance_free(p1);
    mq_params_free(plain);
    mq_params_free(aero);
}

int main(void)
{
    reg = mq_registry_new(NULL);
    quad = component(reg, MQ_KIND_PLANT, "quadrotor");
    openloop = component(reg, MQ_KIND_CONTROLLER, "openloop");
    srand(12345);
    test_hover();
    test_hover_start();
    test_free_fall();
    test_mixer();
    test_thrust_direction();
    test_constant_yaw_rate();
    test_rotor_step();
    test_gyroscopic_term();
    test_rk4_order();
    test_no_gyroscopic_variant();
    test_ideal_rotor_limit();
    test_aerodynamic_forces();
    mq_registry_free(reg);
    return check_report("test_plant");
}
