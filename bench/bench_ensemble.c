/*
 * bench_ensemble.c - Monte Carlo of the seed's mission (v = 1 m/s,
 * phi_max = 30 deg, the gust of Eq. 27 with six standard-normal germs):
 * 1000 runs recording every channel, wall time on 1 and on 2 threads and
 * the speed-up, medians of 3 repetitions in one process.
 */
#include <stdio.h>
#include <stdlib.h>

#include "bench_util.h"
#include "mavuq/uq.h"

enum { RUNS = 1000, REPEATS = 3 };

int main(void)
{
    static const double wp[] = { 1, 1, 0, 1, 1, 1, 2, 1, 1, 2, 2, 1, 1, 2, 1, 1, 1, 1 };
    mq_error err;
    mq_registry *reg = mq_registry_new(&err);
    const mq_component *quad = bench_find(reg, MQ_KIND_PLANT, "quadrotor");
    const mq_component *mpc = bench_find(reg, MQ_KIND_CONTROLLER, "mpc");
    const mq_component *gust = bench_find(reg, MQ_KIND_DISTURBANCE, "sine_gust");
    mq_mission *mission = mq_mission_new(wp, 6, 1.0, NULL, 0);
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&mpc->schema);
    mq_params *gp = mq_params_new(&gust->schema), *sp = mq_params_new(mq_sim_schema());
    double duration = mq_mission_default_duration(mission);
    mq_params_set(sp, MQ_SIM_DURATION, &duration, 1, NULL);

    mq_dist germ = { MQ_DIST_NORMAL, 0, 1 }, inputs[6];
    mq_binding bind[6];
    mq_germ germs[6];
    /* Eq. 27: amplitudes 0.2 + 0.1 xi_1..3, frequencies pi + 0.3 xi_4..6 */
    int amp = mq_params_index(gp, "amplitude", NULL);
    int freq = mq_params_index(gp, "frequency", NULL);
    for (int k = 0; k < 6; k++) {
        inputs[k] = germ;
        germs[k] = MQ_GERM_NORMAL;
        bind[k] = k < 3 ? (mq_binding){ MQ_PART_DISTURBANCE, amp, k, k, 0.1, 0.2 }
                        : (mq_binding){ MQ_PART_DISTURBANCE, freq, k - 3, k, 0.3, MQ_PI };
    }
    mq_ensemble_spec spec = {
        .loop = { .plant = quad, .plant_params = pp, .controller = mpc, .controller_params = cp,
                  .ndisturbances = 1, .disturbance = { gust }, .disturbance_params = { gp },
                  .mission = mission },
        .settings = sp, .ninputs = 6, .inputs = inputs, .nbindings = 6, .bindings = bind };
    mq_design d;
    if (mq_design_sample(MQ_DESIGN_MC, germs, 6, RUNS, 2, &d, &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        return 1;
    }
    double wall[2][REPEATS], checksum = 0;
    int outputs = 0;
    for (int r = 0; r < REPEATS; r++)
        for (int t = 0; t < 2; t++) {
            mq_study *s;
            mq_ensemble_status st;
            double t0 = bench_now();
            if (mq_ensemble_run(&spec, &d, t + 1, NULL, NULL, NULL, &st, &s, &err) != MQ_OK) {
                fprintf(stderr, "bench: %s\n", err.msg);
                return 1;
            }
            wall[t][r] = bench_now() - t0;
            outputs = mq_study_outputs(s);
            checksum += mq_study_done(s);
            mq_study_free(s);
        }
    double one = bench_median(wall[0], REPEATS), two = bench_median(wall[1], REPEATS);
    printf("Monte Carlo of the seed's mission, %d runs of %.0f s, %d outputs each, median of %d\n",
           RUNS, duration, outputs, REPEATS);
    printf("  1 thread   %7.3f s  (%.2f ms a run)\n", one, one / RUNS * 1e3);
    printf("  2 threads  %7.3f s  (%.2f ms a run)\n", two, two / RUNS * 1e3);
    printf("  speed-up   %.2fx\n", one / two);
    printf("  (checksum %g)\n", checksum);
    mq_design_free(&d);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(gp);
    mq_params_free(sp);
    mq_mission_free(mission);
    mq_registry_free(reg);
    return 0;
}
