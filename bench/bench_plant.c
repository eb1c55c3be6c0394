/*
 * bench_plant.c - the cost of the quadrotor plant under RK4: per step and per
 * 15 s trajectory at dt = 1 ms, for the plant alone (RK4 on its derivative),
 * the plant with its aerodynamic terms in a wind, a whole open-loop
 * simulation (controller calls and recording at 100 Hz included), the
 * scalar floor (a bare RK4 of the same equations written out here, no
 * call through an ops table), and MQ_BATCH samples integrated together by
 * the plant's batched derivative, per sample, against that floor (target:
 * at most 0.5 of it). Prints medians over repeated runs, measured in one
 * process so the figures compare.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/mavuq.h"
#include "bench_util.h"

enum { REPEATS = 41, STEPS = 15000 };
static const double DT = 1e-3;

static void set(mq_params *p, const char *name, int n, const double *v)
{
    mq_error err;
    int i = mq_params_index(p, name, &err);
    if (i < 0 || mq_params_set(p, i, v, n, &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
}

/* The seed's x quadrotor of the plant's defaults (rotorcraft.c), written
 * out: the floor of a scalar RK4 of these equations. */
typedef struct {
    double m, g, a, c, J[3], Ir, kf, tau, wmax;
    const double *u;
} bare_quad;

static void bare_deriv(void *ctx, double t, const double *x, double *dx)
{
    (void)t;
    const bare_quad *q = ctx;
    double f[4], w[4];
    for (int i = 0; i < 4; i++) {
        double target = q->u[i] < 0 ? 0 : q->u[i] > q->wmax ? q->wmax : q->u[i];
        w[i] = x[12 + i];
        f[i] = q->kf * w[i] * w[i];
        dx[12 + i] = (target - w[i]) / q->tau;
    }
    double F = f[0] + f[1] + f[2] + f[3], T[3] = { q->a * (f[0] - f[1] - f[2] + f[3]),
                                                   q->a * (-f[0] - f[1] + f[2] + f[3]),
                                                   q->c * (f[0] - f[1] + f[2] - f[3]) };
    double gyro = q->Ir * (-w[0] + w[1] - w[2] + w[3]);
    const double *W = x + 9;
    double sph = sin(x[6]), cph = cos(x[6]), sth = sin(x[7]), cth = cos(x[7]);
    double sps = sin(x[8]), cps = cos(x[8]);
    double a = (cps * W[0] - sps * W[1]) / cth;
    dx[6] = a;
    dx[7] = sps * W[0] + cps * W[1];
    dx[8] = W[2] - sth * a;
    dx[9] = (q->J[1] * W[1] * W[2] - q->J[2] * W[2] * W[1] + gyro * W[1] + T[0]) / q->J[0];
    dx[10] = (q->J[2] * W[2] * W[0] - q->J[0] * W[0] * W[2] - gyro * W[0] + T[1]) / q->J[1];
    dx[11] = (q->J[0] * W[0] * W[1] - q->J[1] * W[1] * W[0] + T[2]) / q->J[2];
    double Fm = F / q->m;
    for (int i = 0; i < 3; i++)
        dx[i] = x[3 + i];
    dx[3] = Fm * sth;
    dx[4] = -Fm * sph * cth;
    dx[5] = Fm * cph * cth - q->g;
}

/* One RK4 step of MQ_BATCH lanes (structures of arrays of n values) through
 * the plant's batched derivative, as the core's batched simulation steps. */
static void batch_rk4(const mq_plant_ops *ops, void *batch, double t, double h, int n, double *x,
                      const double *u, double *work)
{
    static const mq_wrench_batch none;
    int m = n * MQ_BATCH;
    double *k1 = work, *k2 = k1 + m, *k3 = k2 + m, *k4 = k3 + m, *xs = k4 + m, h2 = 0.5 * h;
    ops->deriv_batch(batch, t, x, u, &none, k1);
    for (int i = 0; i < m; i++)
        xs[i] = x[i] + h2 * k1[i];
    ops->deriv_batch(batch, t + h2, xs, u, &none, k2);
    for (int i = 0; i < m; i++)
        xs[i] = x[i] + h2 * k2[i];
    ops->deriv_batch(batch, t + h2, xs, u, &none, k3);
    for (int i = 0; i < m; i++)
        xs[i] = x[i] + h * k3[i];
    ops->deriv_batch(batch, t + h, xs, u, &none, k4);
    for (int i = 0; i < m; i++)
        x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

int main(void)
{
    mq_error err;
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *quad = mq_registry_find(reg, MQ_KIND_PLANT, "quadrotor", &err);
    const mq_component *ol = mq_registry_find(reg, MQ_KIND_CONTROLLER, "openloop", &err);
    if (!quad || !ol) {
        fprintf(stderr, "bench: %s\n", err.msg);
        return 1;
    }
    /* a manoeuvre, not a trivial hover: the rotors spin up from unequal
     * speeds, the vehicle climbs and yaws faster and faster */
    double ws[4] = { 350, 370, 355, 365 }, cmd[4] = { 366, 365, 366, 365 };
    double W[3] = { 0, 0, 0.1 }, one = 15, rate = 100, dt = DT, low = -1e6;
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&ol->schema);
    mq_params *sp = mq_params_new(mq_sim_schema());
    set(pp, "rotor_speeds", 4, ws);
    set(pp, "body_rates", 3, W);
    set(cp, "speed", 4, cmd);
    set(sp, "duration", 1, &one);
    set(sp, "output_rate", 1, &rate);
    set(sp, "dt", 1, &dt);
    set(sp, "floor", 1, &low); /* tilted, it sinks: let it */

    mq_instance *self = bench_instance(quad, pp, DT, NULL, NULL);
    bench_plant ctx = { self, cmd, NULL };
    double x[16], work[5 * 16], alone[REPEATS], aero[REPEATS], loop[REPEATS], checksum = 0;

    for (int r = 0; r < REPEATS; r++) {
        mq_plant_initial_state(self, x);
        double t0 = bench_now();
        for (int k = 0; k < STEPS; k++)
            mq_rk4_step(bench_plant_deriv, &ctx, k * DT, (k + 1) * DT, 16, x, work);
        alone[r] = bench_now() - t0;
        checksum += x[2];
    }
    /* the same with rotor drag, flapping and body drag in a 3 m/s wind */
    mq_params *pa = mq_params_copy(pp);
    if (mq_params_apply_preset(pa, "ardrone2_aero", &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        return 1;
    }
    set(pa, "rotor_speeds", 4, ws);
    set(pa, "body_rates", 3, W);
    mq_instance *aero_self = bench_instance(quad, pa, DT, NULL, NULL);
    const mq_wrench wind = { { 0, 0, 0 }, { 0, 0, 0 }, { 3, 0, 0 } };
    bench_plant actx = { aero_self, cmd, &wind };
    for (int r = 0; r < REPEATS; r++) {
        mq_plant_initial_state(aero_self, x);
        double t0 = bench_now();
        for (int k = 0; k < STEPS; k++)
            mq_rk4_step(bench_plant_deriv, &actx, k * DT, (k + 1) * DT, 16, x, work);
        aero[r] = bench_now() - t0;
        checksum += x[2];
    }
    mq_loop lp = { .plant = quad, .plant_params = pp, .controller = ol, .controller_params = cp };
    for (int r = 0; r < REPEATS; r++) {
        mq_run *run;
        double t0 = bench_now();
        if (mq_sim_run(&lp, sp, NULL, &run, &err) != MQ_OK) {
            fprintf(stderr, "bench: %s\n", err.msg);
            return 1;
        }
        loop[r] = bench_now() - t0;
        checksum += mq_run_value(run, mq_run_samples(run) - 1, 2);
        mq_run_free(run);
    }
    /* the floor: the same manoeuvre on the bare equations */
    bare_quad bq = { 0.429, 9.80665, 0.1785 / sqrt(2.0), 2.423e-7 / 2.030e-5,
                     { 2.238e-3, 2.986e-3, 4.804e-3 }, 8.050e-6, 2.030e-5, 4.718e-3, 1047, cmd };
    double floor_t[REPEATS], batched[REPEATS];
    for (int r = 0; r < REPEATS; r++) {
        mq_plant_initial_state(self, x);
        double t0 = bench_now();
        for (int k = 0; k < STEPS; k++)
            mq_rk4_step(bare_deriv, &bq, k * DT, (k + 1) * DT, 16, x, work);
        floor_t[r] = bench_now() - t0;
        checksum += x[2];
    }
    /* MQ_BATCH instances, each of its own mass, stepped together */
    const mq_plant_ops *ops = quad->ops.plant;
    void *selves[MQ_BATCH];
    mq_env env = { .size = sizeof env, .host = mq_host_services(), .dt = DT, .duration = 1e3 };
    int mass = mq_params_index(pp, "mass", NULL);
    for (int l = 0; l < MQ_BATCH; l++) {
        double m = 0.429 * (1 + 0.01 * l);
        set(pp, "mass", 1, &m);
        selves[l] = ops->create(quad, mq_params_values(pp), &env, err.msg, sizeof err.msg);
        if (!selves[l]) {
            fprintf(stderr, "bench: %s\n", err.msg);
            return 1;
        }
    }
    (void)mass;
    void *batch = ops->batch_new(selves, MQ_BATCH);
    if (!batch) {
        fprintf(stderr, "bench: the quadrotor refused a batch\n");
        return 1;
    }
    double X[16 * MQ_BATCH], U[4 * MQ_BATCH], bwork[5 * 16 * MQ_BATCH];
    for (int i = 0; i < 4; i++)
        for (int l = 0; l < MQ_BATCH; l++)
            U[i * MQ_BATCH + l] = cmd[i];
    for (int r = 0; r < REPEATS; r++) {
        for (int l = 0; l < MQ_BATCH; l++) {
            ops->initial_state(selves[l], x);
            for (int i = 0; i < 16; i++)
                X[i * MQ_BATCH + l] = x[i];
        }
        double t0 = bench_now();
        for (int k = 0; k < STEPS; k++)
            batch_rk4(ops, batch, k * DT, DT, 16, X, U, bwork);
        batched[r] = bench_now() - t0;
        checksum += X[2 * MQ_BATCH];
    }
    ops->batch_free(batch);
    for (int l = 0; l < MQ_BATCH; l++)
        ops->destroy(selves[l]);
    double a = bench_median(alone, REPEATS), l = bench_median(loop, REPEATS);
    double fl = bench_median(floor_t, REPEATS), ba = bench_median(batched, REPEATS) / MQ_BATCH;
    double ae = bench_median(aero, REPEATS);
    printf("quadrotor plant, RK4, dt = 1 ms, 15 s = %d steps, median of %d runs\n", STEPS,
           REPEATS);
    printf("  plant alone        %7.3f us/step  %7.3f ms/trajectory\n", a / STEPS * 1e6, a * 1e3);
    printf("  with aerodynamics  %7.3f us/step  %7.3f ms/trajectory  (%.2fx the plant alone)\n",
           ae / STEPS * 1e6, ae * 1e3, ae / a);
    printf("  open-loop run      %7.3f us/step  %7.3f ms/trajectory  (%.2fx the plant alone)\n",
           l / STEPS * 1e6, l * 1e3, l / a);
    printf("  bare RK4 (floor)   %7.3f us/step  %7.3f ms/trajectory  (%.2fx the plant alone)\n",
           fl / STEPS * 1e6, fl * 1e3, fl / a);
    printf("  batches of %d      %7.3f us/step  %7.3f ms/trajectory per sample  (%.2fx the "
           "floor; target <= 0.5)\n", MQ_BATCH, ba / STEPS * 1e6, ba * 1e3, ba / fl);
    printf("  (checksum %.6g)\n", checksum);
    mq_instance_free(self);
    mq_instance_free(aero_self);
    mq_params_free(pa);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(sp);
    mq_registry_free(reg);
    return 0;
}
