/*
 * test_quantiles.c - sample quantiles: by binning and selection they equal
 * the type-7 quantiles of the sorted values exactly, for every size, ties,
 * outliers and constant samples; and the order-statistic interval of a
 * quantile covers the true one (the median of a standard normal, 0) at its
 * level over repeated samples.
 */
#include <stdlib.h>

#include "check.h"
#include "mavuq/uq.h"

static int ascending(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Type 7 from the sorted copy, as Hyndman and Fan define it. */
static double by_sorting(const double *y, int n, double q)
{
    double *s = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++)
        s[i] = y[i];
    qsort(s, (size_t)n, sizeof(double), ascending);
    double h = (n - 1) * q;
    int lo = (int)floor(h);
    double v = lo >= n - 1 ? s[n - 1] : s[lo] + (h - lo) * (s[lo + 1] - s[lo]);
    free(s);
    return v;
}

/* Every q of qs on y (n values, of the given kind), against sorting. */
static void check_against_sorting(int n, int kind)
{
    static const double qs[] = { 0, 1, 0.05, 0.5, 0.95, 0.5, 1e-4, 0.999, 0.25 };
    enum { NQ = sizeof qs / sizeof *qs };
    double *y = malloc(sizeof(double) * (size_t)n), *copy = malloc(sizeof(double) * (size_t)n);
    for (int i = 0; i < n; i++) {
        double u = mq_random_unit(7, (uint64_t)i, 0);
        y[i] = kind == 0   ? u                          /* distinct */
               : kind == 1 ? floor(10 * u)              /* ties */
               : kind == 2 ? (i == 3 ? 1e300 : u)       /* one outlier: uneven bins */
                           : 2.5;                        /* constant */
        copy[i] = y[i];
    }
    double out[NQ];
    mq_sample_quantiles(copy, n, NQ, qs, out);
    for (int m = 0; m < NQ; m++) {
        double want = by_sorting(y, n, qs[m]);
        CHECK(out[m] == want, "n %d kind %d q %g: got %.17g, want %.17g", n, kind, qs[m], out[m],
              want);
    }
    free(y);
    free(copy);
}

int main(void)
{
    static const int sizes[] = { 1, 2, 3, 10, 1000, 16383, 16384, 20000, 100001 };
    for (size_t s = 0; s < sizeof sizes / sizeof *sizes; s++)
        for (int kind = 0; kind < 4; kind++)
            check_against_sorting(sizes[s], kind);

    /* coverage of the 95% interval of the median of 200 standard normals */
    enum { REPS = 2000, N = 200 };
    double y[N];
    int covered = 0, defined = 0;
    for (int r = 0; r < REPS; r++) {
        for (int i = 0; i < N; i++)
            y[i] = mq_germ_quantile(MQ_GERM_NORMAL, mq_random_unit(11, (uint64_t)r, (uint64_t)i));
        double lo, hi;
        mq_sample_quantile_interval(y, N, 0.5, 0.95, &lo, &hi);
        defined += !isnan(lo) && !isnan(hi);
        covered += lo <= 0 && 0 <= hi;
    }
    printf("median interval: %d of %d cover 0 (95%%)\n", covered, REPS);
    CHECK(defined == REPS, "%d intervals defined", defined);
    /* Binomial(2000, 0.95) has SD 9.7: 1860 is more than 4 SD below */
    CHECK(covered >= 1860 && covered <= 1990, "covered %d of %d", covered, REPS);
    /* too few samples for the interval's bounds: NaN, not a sample */
    double few[3] = { 1, 2, 3 }, lo, hi;
    mq_sample_quantile_interval(few, 3, 0.5, 0.95, &lo, &hi);
    CHECK(isnan(lo) && isnan(hi), "lo %g hi %g from 3 samples", lo, hi);
    return check_report("test_quantiles");
}
