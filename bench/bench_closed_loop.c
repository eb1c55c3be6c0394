/*
 * bench_closed_loop.c - the seed's mission at v = 1 m/s, phi_max = 30 deg,
 * no disturbance, under the mpc controller: the median time of one MPC
 * update (the QP's linear term and its solve, at every period), and the
 * whole closed-loop run against the plant alone (RK4 on its derivative)
 * flying the same trajectory: the rotor commands of the closed loop,
 * replayed step by step. Medians over repeated runs in one process.
 */
#include <stdio.h>
#include <stdlib.h>

#include "mavuq/mavuq.h"
#include "bench_util.h"

enum { REPEATS = 31 };

int main(void)
{
    static const double wp[] = { 1, 1, 0, 1, 1, 1, 2, 1, 1, 2, 2, 1, 1, 2, 1, 1, 1, 1 };
    mq_error err;
    char msg[MQ_ERRMSG_SIZE];
    mq_registry *reg = mq_registry_new(&err);
    const mq_component *quad = bench_find(reg, MQ_KIND_PLANT, "quadrotor");
    const mq_component *mpc = bench_find(reg, MQ_KIND_CONTROLLER, "mpc");
    mq_mission *mission = mq_mission_new(wp, 6, 1.0, msg, sizeof msg);
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&mpc->schema);
    mq_params *sp = mq_params_new(mq_sim_schema());
    double duration = mq_mission_default_duration(mission), dt = 1e-3;
    long steps = (long)(duration / dt + 0.5);
    mq_params_set(sp, MQ_SIM_DURATION, &duration, 1, NULL);

    /* the closed loop stepped here, timing every MPC update */
    mq_instance *plant = bench_instance(quad, pp, dt, NULL, NULL);
    mq_vehicle veh;
    mq_plant_vehicle(plant, &veh);
    double x[16], u[4], sig[16], work[80];
    double *update = malloc(sizeof(double) * (size_t)steps);
    double *commands = malloc(sizeof(double) * 4 * (size_t)steps);
    int nupdates = 0;
    bench_plant ctx = { plant, u, NULL };
    mq_instance *ctrl = bench_instance(mpc, cp, dt, mission, &veh);
    mq_plant_initial_state(plant, x);
    x[0] = x[1] = 1;
    for (long k = 0; k < steps; k++) {
        double t0 = bench_now();
        mq_controller_update(ctrl, k * dt, x, u, sig, msg, sizeof msg);
        double t1 = bench_now();
        if (k % 50 == 0)
            update[nupdates++] = t1 - t0;
        for (int i = 0; i < 4; i++)
            commands[4 * k + i] = u[i];
        mq_rk4_step(bench_plant_deriv, &ctx, k * dt, (k + 1) * dt, 16, x, work);
    }
    mq_instance_free(ctrl);
    double upd = bench_median(update, nupdates);

    mq_loop loop = { .plant = quad, .plant_params = pp, .controller = mpc, .controller_params = cp,
                     .mission = mission };
    double closed[REPEATS], alone[REPEATS], checksum = 0;
    for (int r = 0; r < REPEATS; r++) {
        mq_run *run;
        double t0 = bench_now();
        if (mq_sim_run(&loop, sp, NULL, &run, &err) != MQ_OK) {
            fprintf(stderr, "bench: %s\n", err.msg);
            return 1;
        }
        closed[r] = bench_now() - t0;
        checksum += mq_run_metric_value(run, 0);
        mq_run_free(run);

        mq_plant_initial_state(plant, x);
        x[0] = x[1] = 1;
        t0 = bench_now();
        for (long k = 0; k < steps; k++) {
            ctx.u = commands + 4 * k;
            mq_rk4_step(bench_plant_deriv, &ctx, k * dt, (k + 1) * dt, 16, x, work);
        }
        alone[r] = bench_now() - t0;
        checksum += x[2];
    }
    double c = bench_median(closed, REPEATS), a = bench_median(alone, REPEATS);
    printf("seed mission, v = 1 m/s, phi_max = 30 deg, mpc, %.1f s = %ld steps, %d MPC updates\n",
           duration, steps, nupdates);
    printf("  MPC update (QP linear term + solve)  median %7.2f us\n", upd * 1e6);
    printf("  closed-loop run (mq_sim_run)         median %7.3f ms  (%.3f us/step)\n", c * 1e3,
           c / steps * 1e6);
    printf("  plant alone, same commands (RK4)     median %7.3f ms  (%.3f us/step)\n", a * 1e3,
           a / steps * 1e6);
    printf("  closed loop / plant alone            %.2fx\n", c / a);
    printf("  (checksum %.6g)\n", checksum);
    free(update);
    free(commands);
    mq_instance_free(plant);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(sp);
    mq_mission_free(mission);
    mq_registry_free(reg);
    return 0;
}
