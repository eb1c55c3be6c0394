/*
 * bench_study_file.c - study files of the seed's mission: 1000 Monte Carlo
 * runs recording every channel, saved at every compression level (0: no
 * deflate; MQ_STUDY_COMPRESSION the default): the file's size against
 * level 0's, the save's wall and CPU time, the load's, and whether the
 * loaded values are the saved ones bit for bit (medians of 3). Then what
 * each channel compresses to at the default level (its samples x times
 * block shuffled and deflated as HDF5's filters do), by which the default
 * was chosen: references, zero torques and winds, integer signals and
 * held MPC commands to almost nothing, the states' low mantissa bytes not
 * at all. The targets: the default level's file saved in 2 s at most and
 * at most 25 % of the size of the file before compression.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#include "bench_util.h"
#include "mavuq/uq.h"

enum { RUNS = 1000, REPEATS = 3 };

/* Whether the values of a and b are the same bits. */
static int same_values(const mq_study *a, const mq_study *b)
{
    int n = mq_study_samples(a), nout = mq_study_outputs(a);
    if (mq_study_samples(b) != n || mq_study_outputs(b) != nout)
        return 0;
    for (int i = 0; i < n; i++)
        for (int o = 0; o < nout; o++) {
            double x = mq_study_value(a, i, o), y = mq_study_value(b, i, o);
            if (memcmp(&x, &y, sizeof x) != 0)
                return 0;
        }
    return 1;
}

/* The largest |b - a| / |a| over the values of a (a not 0) and b. */
static double worst_relative(const mq_study *a, const mq_study *b)
{
    double worst = 0;
    for (int i = 0; i < mq_study_samples(a); i++)
        for (int o = 0; o < mq_study_outputs(a); o++) {
            double x = mq_study_value(a, i, o), y = mq_study_value(b, i, o);
            if (x != 0)
                worst = fmax(worst, fabs(y - x) / fabs(x));
        }
    return worst;
}

/* The bytes channel j of s (samples x times float64) deflates to at
 * level, shuffled into byte planes first. */
static double channel_bytes(const mq_study *s, int j, int level)
{
    size_t n = (size_t)mq_study_samples(s), nt = (size_t)mq_study_times(s), count = n * nt;
    unsigned char *planes = malloc(count * 8);
    uLongf len = compressBound((uLong)(count * 8));
    unsigned char *out = malloc(len);
    for (size_t i = 0; i < n; i++)
        for (size_t k = 0; k < nt; k++) {
            double v = mq_study_value(s, (int)i, (int)(j * nt + k));
            unsigned char b[8];
            memcpy(b, &v, 8);
            for (int p = 0; p < 8; p++)
                planes[(size_t)p * count + i * nt + k] = b[p];
        }
    compress2(out, &len, planes, (uLong)(count * 8), level);
    free(planes);
    free(out);
    return (double)len;
}

/* r saved at path with info and loaded back: the save's wall and CPU time,
 * the load's and the file's size; exits when either fails. */
static mq_result *timed_round_trip(const mq_result *r, const mq_registry *reg,
                                   const char *path, const mq_study_info *info, double *save,
                                   double *cpu, double *load, double *size)
{
    mq_error err;
    struct stat sb = { 0 };
    double t0 = bench_now(), c0 = bench_cpu_now();
    if (mq_result_save(r, path, info, &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    *save = bench_now() - t0;
    *cpu = bench_cpu_now() - c0;
    stat(path, &sb);
    *size = (double)sb.st_size;
    t0 = bench_now();
    mq_result *back = mq_result_load(path, reg, NULL, &err);
    *load = bench_now() - t0;
    if (!back) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    return back;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "bench_study_file.h5";
    mq_error err;
    mq_registry *reg = mq_registry_new(&err);
    bench_seed seed;
    bench_seed_init(&seed, reg);
    mq_design d;
    mq_study *s;
    mq_ensemble_status st;
    if (mq_design_sample(MQ_DESIGN_MC, seed.germs, 6, RUNS, 2, &d, &err) != MQ_OK ||
        mq_ensemble_run(&seed.spec, &d, 0, NULL, NULL, NULL, &st, &s, &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        return 1;
    }
    mq_result *r = mq_result_new(s, NULL, &err);
    printf("Study files of the seed's mission: %d runs, %d outputs each (every channel: %d "
           "series x %d times, %d scalars), %.1f MB of values; medians of %d\n", RUNS,
           mq_study_outputs(s), mq_study_series(s), mq_study_times(s), mq_study_scalars(s),
           8e-6 * RUNS * mq_study_outputs(s), REPEATS);
    printf("  level   size [MB]  of level 0   save [s] (CPU)    load [s]  bit for bit\n");
    double plain = 0;
    for (int level = 0; level <= 9; level++) {
        double save[REPEATS], cpu[REPEATS], load[REPEATS], size = 0;
        int same = 1;
        for (int k = 0; k < REPEATS; k++) {
            mq_study_info info = { "bench", NULL, NULL, 0, 0, NULL, level, 0 };
            mq_result *back = timed_round_trip(r, reg, path, &info, &save[k], &cpu[k], &load[k],
                                               &size);
            same &= same_values(s, mq_result_study(back));
            mq_result_free(back);
        }
        if (level == 0)
            plain = size;
        printf("  %d%s  %10.1f  %9.1f %%  %9.3f (%.2f)  %9.3f  %s\n", level,
               level == MQ_STUDY_COMPRESSION ? "*" : " ", 1e-6 * size,
               100 * size / plain, bench_median(save, REPEATS),
               bench_median(cpu, REPEATS), bench_median(load, REPEATS), same ? "yes" : "NO");
    }
    printf("  (* the default, MQ_STUDY_COMPRESSION)\n");
    printf("Values kept to fewer bits of mantissa (r:save's precision), at level %d:\n"
           "  bits   size [MB]  of level 0   save [s]  load [s]  worst relative change "
           "(bound)\n", MQ_STUDY_COMPRESSION);
    static const int kept[] = { 40, 32, 24, 20, 16 };
    for (int k = 0; k < 5; k++) {
        double save[REPEATS], cpu, load[REPEATS], size = 0, worst = 0;
        for (int rep = 0; rep < REPEATS; rep++) {
            mq_study_info info = { "bench", NULL, NULL, 0, 0, NULL, MQ_STUDY_COMPRESSION,
                                   kept[k] };
            mq_result *back = timed_round_trip(r, reg, path, &info, &save[rep], &cpu,
                                               &load[rep], &size);
            worst = worst_relative(s, mq_result_study(back));
            mq_result_free(back);
        }
        printf("  %2d   %10.1f  %9.1f %%  %9.3f  %8.3f  %.3g (%.3g)\n", kept[k],
               1e-6 * size, 100 * size / plain,
               bench_median(save, REPEATS), bench_median(load, REPEATS), worst,
               ldexp(1, -(kept[k] + 1)));
    }
    printf("What each channel compresses to at level %d (its %d x %d values shuffled and "
           "deflated):\n", MQ_STUDY_COMPRESSION, RUNS, mq_study_times(s));
    double raw = 8.0 * RUNS * mq_study_times(s);
    for (int j = 0; j < mq_study_series(s); j++)
        printf("  %-18s %6.2f %%%s", mq_study_series_name(s, j),
               100 * channel_bytes(s, j, MQ_STUDY_COMPRESSION) / raw, j % 3 == 2 ? "\n" : "");
    printf("\n  target: level %d within 2 s and 25 %% of level 0's size\n",
           MQ_STUDY_COMPRESSION);
    remove(path);
    mq_result_free(r);
    mq_study_free(s);
    mq_design_free(&d);
    bench_seed_free(&seed);
    mq_registry_free(reg);
    return 0;
}
