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
    mq_error err;
    mq_registry *reg = mq_registry_new(&err);
    bench_seed seed;
    bench_seed_init(&seed, reg);
    mq_ensemble_spec spec = seed.spec;
    double duration = seed.duration;
    mq_design d;
    if (mq_design_sample(MQ_DESIGN_MC, seed.germs, 6, RUNS, 2, &d, &err) != MQ_OK) {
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
    bench_seed_free(&seed);
    mq_registry_free(reg);
    return 0;
}
