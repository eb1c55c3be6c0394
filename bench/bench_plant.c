/*
 * bench_plant.c - the cost of the quadrotor plant under RK4: per step and per
 * 15 s trajectory at dt = 1 ms, for the plant alone (RK4 on its derivative),
 * the plant with its aerodynamic terms in a wind, and a whole open-loop
 * simulation (controller calls and recording at 100 Hz included). Prints
 * medians over repeated runs, measured in one process so the figures
 * compare.
 */
#include <stdio.h>
#include <stdlib.h>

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
    double a = bench_median(alone, REPEATS), l = bench_median(loop, REPEATS);
    double ae = bench_median(aero, REPEATS);
    printf("quadrotor plant, RK4, dt = 1 ms, 15 s = %d steps, median of %d runs\n", STEPS,
           REPEATS);
    printf("  plant alone        %7.3f us/step  %7.3f ms/trajectory\n", a / STEPS * 1e6, a * 1e3);
    printf("  with aerodynamics  %7.3f us/step  %7.3f ms/trajectory  (%.2fx the plant alone)\n",
           ae / STEPS * 1e6, ae * 1e3, ae / a);
    printf("  open-loop run      %7.3f us/step  %7.3f ms/trajectory  (%.2fx the plant alone)\n",
           l / STEPS * 1e6, l * 1e3, l / a);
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
