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
#include <string.h>

#include "bench_util.h"
#include "mavuq/engine.h"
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

/* Wall and CPU time of the ensemble of d on `threads` threads, `batch`
 * samples at a time on each (0: the scenario's batches); exits when it
 * fails. The study into *out when out is not NULL (else freed). */
static double ensemble(const mq_ensemble_spec *spec, const mq_design *d, int threads, int batch,
                       double *cpu, int *outputs, double *checksum, mq_study **out)
{
    mq_error err;
    mq_study *s;
    mq_space *space = mq_space_new(spec->ninputs, spec->inputs, NULL, NULL, &err);
    mq_model *model = space ? mq_scenario_model_new(spec, NULL, &err) : NULL;
    if (!model) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    mq_plan plan;
    mq_plan_defaults(&plan);
    plan.seed = spec->seed;
    plan.threads = threads;
    plan.batch = batch;
    mq_engine_report report;
    double t0 = bench_now(), c0 = bench_cpu_now();
    if (mq_engine_run(model, space, d, &plan, &s, &report, &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    double t = bench_now() - t0;
    *cpu = bench_cpu_now() - c0;
    *outputs = mq_study_outputs(s);
    *checksum += mq_study_done(s) + mq_study_value(s, RUNS - 1, *outputs - 1);
    if (out)
        *out = s;
    else
        mq_study_free(s);
    mq_model_free(model);
    mq_space_free(space);
    return t;
}

/* Whether studies a and b hold the same outputs, bit for bit. */
static int same_bits(const mq_study *a, const mq_study *b)
{
    int n = mq_study_outputs(a);
    for (int i = 0; i < RUNS; i++)
        for (int o = 0; o < n; o++) {
            double x = mq_study_value(a, i, o), y = mq_study_value(b, i, o);
            if (memcmp(&x, &y, sizeof x) != 0)
                return 0;
        }
    return mq_study_done(a) == mq_study_done(b);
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
    /* every repetition times single runs and the four ensembles, so that
     * their ratios see the same load of the machine */
    enum { SCALAR, BATCHED };
    double single[REPEATS], wall[2][2][REPEATS], cost[2][2][REPEATS], gain[2][REPEATS];
    double checksum = 0;
    int outputs = 0, identical = 1;
    for (int r = 0; r < REPEATS; r++) {
        double runs[SINGLE_RUNS], cpus[SINGLE_RUNS];
        for (int k = 0; k < SINGLE_RUNS; k++)
            runs[k] = single_run(&seed.spec, &cpus[k], &checksum);
        single[r] = bench_median(runs, SINGLE_RUNS);
        for (int t = 0; t < 2; t++) {
            mq_study *s[2];
            for (int m = SCALAR; m <= BATCHED; m++) {
                double cpu;
                wall[m][t][r] = ensemble(&seed.spec, &d, t + 1, m == SCALAR ? 1 : 0, &cpu,
                                         &outputs, &checksum, &s[m]);
                cost[m][t][r] = (t + 1) * wall[m][t][r] / (RUNS * single[r]);
            }
            identical &= same_bits(s[SCALAR], s[BATCHED]);
            mq_study_free(s[SCALAR]);
            mq_study_free(s[BATCHED]);
            if (t == 1)
                gain[1][r] = wall[BATCHED][1][r] / wall[SCALAR][1][r];
            else
                gain[0][r] = wall[BATCHED][0][r] / wall[SCALAR][0][r];
        }
    }
    double run = bench_median(single, REPEATS);
    printf("Monte Carlo of the seed's mission, %d runs of %.0f s, %d outputs each (every "
           "channel), medians of %d\n", RUNS, seed.duration, outputs, REPEATS);
    printf("  one mq_sim_run (nominal)  %7.3f ms\n", run * 1e3);
    static const char *const how[2] = { "one sample at a time", "batches of " };
    for (int m = SCALAR; m <= BATCHED; m++)
        for (int t = 0; t < 2; t++)
            printf("  %s%-*s %d thread%s  %7.3f s   a run %.2f ms of thread time = %.2f x "
                   "mq_sim_run\n", how[m], m == BATCHED ? 9 : 1,
                   m == BATCHED ? (char[]){ (char)('0' + MQ_BATCH), 0 } : "", t + 1,
                   t ? "s" : " ", bench_median(wall[m][t], REPEATS),
                   (t + 1) * bench_median(wall[m][t], REPEATS) / RUNS * 1e3,
                   bench_median(cost[m][t], REPEATS));
    double g1 = bench_median(gain[0], REPEATS), g2 = bench_median(gain[1], REPEATS);
    printf("  batched / one at a time: %.2f on 1 thread, %.2f on 2 (target <= 0.5 on 2)\n", g1,
           g2);
    printf("  the batched studies equal the others bit for bit: %s\n", identical ? "yes" : "NO");
    printf("  (checksum %.6g)\n", checksum);
    mq_design_free(&d);
    bench_seed_free(&seed);
    mq_registry_free(reg);
    return identical ? 0 : 1;
}
