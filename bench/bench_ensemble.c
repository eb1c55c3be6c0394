/*
 * bench_ensemble.c - Monte Carlo of the seed's mission (v = 1 m/s,
 * phi_max = 30 deg, the gust of Eq. 27 with six standard-normal germs):
 * 1000 runs recording every channel, wall time on 1 and on 2 threads, the
 * speed-up, and the cost of a run (thread time) against one mq_sim_run of
 * the nominal scenario, which records every channel too. The target
 * (issue 15): 2 threads within 1.1 x 1000 single runs / 2. Medians of
 * repetitions in one process, each timing single runs (the median of 15)
 * beside both ensembles.
 */
#include <stdio.h>
#include <stdlib.h>

#include "bench_util.h"
#include "mavuq/uq.h"

enum { RUNS = 1000, REPEATS = 5, SINGLE_RUNS = 15 };

/* Wall and CPU time of mq_sim_run of the loop; exits when it fails. */
static double single_run(const mq_ensemble_spec *spec, double *cpu, double *checksum)
{
    mq_error err;
    mq_run *run;
    double t0 = bench_now(), c0 = bench_cpu_now();
    if (mq_sim_run(&spec->loop, spec->settings, NULL, &run, &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    double t = bench_now() - t0;
    *cpu = bench_cpu_now() - c0;
    *checksum += mq_run_metric_value(run, 0);
    mq_run_free(run);
    return t;
}

/* Wall and CPU time of the ensemble of d on `threads` threads; exits when
 * it fails. */
static double ensemble(const mq_ensemble_spec *spec, const mq_design *d, int threads,
                       double *cpu, int *outputs, double *checksum)
{
    mq_error err;
    mq_study *s;
    mq_ensemble_status st;
    double t0 = bench_now(), c0 = bench_cpu_now();
    if (mq_ensemble_run(spec, d, threads, NULL, NULL, NULL, &st, &s, &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    double t = bench_now() - t0;
    *cpu = bench_cpu_now() - c0;
    *outputs = mq_study_outputs(s);
    *checksum += mq_study_done(s) + mq_study_value(s, RUNS - 1, *outputs - 1);
    mq_study_free(s);
    return t;
}

int main(void)
{
    mq_error err;
    mq_registry *reg = mq_registry_new(&err);
    bench_seed seed;
    bench_seed_init(&seed, reg);
    mq_design d;
    if (mq_design_sample(MQ_DESIGN_MC, seed.germs, 6, RUNS, 2, &d, &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        return 1;
    }
    /* every repetition times single runs and both ensembles, so that their
     * ratios see the same load of the machine */
    double single[REPEATS], single_cpu[REPEATS], wall[2][REPEATS], ratio[2][REPEATS];
    double cpu_ratio[2][REPEATS], checksum = 0;
    int outputs = 0;
    for (int r = 0; r < REPEATS; r++) {
        double runs[SINGLE_RUNS], cpus[SINGLE_RUNS];
        for (int k = 0; k < SINGLE_RUNS; k++)
            runs[k] = single_run(&seed.spec, &cpus[k], &checksum);
        single[r] = bench_median(runs, SINGLE_RUNS);
        single_cpu[r] = bench_median(cpus, SINGLE_RUNS);
        for (int t = 0; t < 2; t++) {
            double cpu;
            wall[t][r] = ensemble(&seed.spec, &d, t + 1, &cpu, &outputs, &checksum);
            ratio[t][r] = (t + 1) * wall[t][r] / (RUNS * single[r]);
            cpu_ratio[t][r] = cpu / (RUNS * single_cpu[r]);
        }
    }
    double run = bench_median(single, REPEATS);
    double one = bench_median(wall[0], REPEATS), two = bench_median(wall[1], REPEATS);
    double r1 = bench_median(ratio[0], REPEATS), r2 = bench_median(ratio[1], REPEATS);
    double c1 = bench_median(cpu_ratio[0], REPEATS), c2 = bench_median(cpu_ratio[1], REPEATS);
    printf("Monte Carlo of the seed's mission, %d runs of %.0f s, %d outputs each (every "
           "channel), medians of %d\n", RUNS, seed.duration, outputs, REPEATS);
    printf("  one mq_sim_run (nominal)  %7.3f ms\n", run * 1e3);
    printf("  1 thread   %7.3f s   a run %.2f ms = %.2f x mq_sim_run (CPU time: %.2f x)\n", one,
           one / RUNS * 1e3, r1, c1);
    printf("  2 threads  %7.3f s   a run %.2f ms of thread time = %.2f x mq_sim_run (CPU time: "
           "%.2f x)\n", two, 2 * two / RUNS * 1e3, r2, c2);
    printf("  speed-up   %.2fx\n", one / two);
    printf("  target: 2 threads within 1.1 x %d mq_sim_run / 2 (%.3f s here): %.2f of it\n", RUNS,
           1.1 * RUNS * run / 2, r2 / 1.1);
    printf("  (checksum %.6g)\n", checksum);
    mq_design_free(&d);
    bench_seed_free(&seed);
    mq_registry_free(reg);
    return 0;
}
