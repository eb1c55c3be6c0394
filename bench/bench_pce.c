/*
 * bench_pce.c - the cost of polynomial chaos on a trajectory-sized problem:
 * a regression fit of 300 samples in 6 normal germs at order 3 (84 terms)
 * for 7500 outputs (a 75 s record of 100 channels, say), then the mean,
 * variance and Sobol indices of every output, then evaluating the
 * surrogate at random points. Prints medians over repeated runs.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "mavuq/uq.h"
#include "bench_util.h"

enum { REPEATS = 7, SAMPLES = 300, GERMS = 6, ORDER = 3, OUTPUTS = 7500, POINTS = 100000 };

static uint64_t state = 0x2545f4914f6cdd1du;

/* A uniform number in (0, 1) (xorshift64*). */
static double unit(void)
{
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return ((double)((state * 0x2545f4914f6cdd1du) >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(void)
{
    return sqrt(-2 * log(unit())) * cos((2 * MQ_PI) * unit());
}

int main(void)
{
    mq_germ germs[GERMS] = { 0 };
    mq_error err;
    mq_basis *b = mq_basis_new(germs, GERMS, ORDER, 1, &err);
    double *xi = malloc(sizeof(double) * SAMPLES * GERMS);
    double *Y = malloc(sizeof(double) * SAMPLES * OUTPUTS);
    double *points = malloc(sizeof(double) * POINTS * GERMS);
    if (!b || !xi || !Y || !points) {
        fprintf(stderr, "bench: %s\n", b ? "out of memory" : err.msg);
        return 1;
    }
    for (int i = 0; i < SAMPLES * GERMS; i++)
        xi[i] = gauss();
    for (int i = 0; i < POINTS * GERMS; i++)
        points[i] = gauss();
    /* smooth, non-polynomial outputs that drift along the record */
    for (int k = 0; k < OUTPUTS; k++) {
        double t = 0.01 * k;
        for (int i = 0; i < SAMPLES; i++) {
            const double *x = xi + i * GERMS;
            Y[(size_t)k * SAMPLES + i] = sin(t + 0.3 * x[0]) * exp(0.1 * x[1]) +
                                          0.2 * x[2] * x[3] * cos(0.5 * t) +
                                          0.05 * x[4] * x[4] + 0.01 * t * x[5];
        }
    }

    double fit[REPEATS], moments[REPEATS], eval[REPEATS], cond = 0, checksum = 0;
    for (int r = 0; r < REPEATS; r++) {
        double t0 = bench_now();
        mq_pce *pce = mq_pce_regression(b, SAMPLES, xi, OUTPUTS, Y, &cond, &err);
        fit[r] = bench_now() - t0;
        if (!pce) {
            fprintf(stderr, "bench: %s\n", err.msg);
            return 1;
        }
        double first[GERMS], total[GERMS];
        t0 = bench_now();
        for (int k = 0; k < OUTPUTS; k++) {
            checksum += mq_pce_mean(pce, k) + mq_pce_variance(pce, k);
            mq_pce_sobol(pce, k, first, total);
            checksum += first[0] + total[GERMS - 1];
        }
        moments[r] = bench_now() - t0;
        t0 = bench_now();
        for (int i = 0; i < POINTS; i++)
            checksum += mq_pce_eval(pce, OUTPUTS / 2, points + (size_t)i * GERMS);
        eval[r] = bench_now() - t0;
        mq_pce_free(pce);
    }
    double f = bench_median(fit, REPEATS), m = bench_median(moments, REPEATS);
    double e = bench_median(eval, REPEATS);
    printf("pce regression: %d samples, %d normal germs, order %d (%d terms), %d outputs, "
           "cond %.3g\n",
           SAMPLES, GERMS, ORDER, mq_basis_size(b), OUTPUTS, cond);
    printf("  fit                        %8.4f s   (%.2f us per output; target <= 0.2 s)\n", f,
           1e6 * f / OUTPUTS);
    printf("  mean, variance, Sobol      %8.4f s   (%.2f us per output)\n", m, 1e6 * m / OUTPUTS);
    printf("  surrogate evaluation       %8.4f s   (%.0f ns per point, %d points)\n", e,
           1e9 * e / POINTS, POINTS);
    printf("  (checksum %.6g)\n", checksum);
    free(xi);
    free(Y);
    free(points);
    mq_basis_free(b);
    return 0;
}
