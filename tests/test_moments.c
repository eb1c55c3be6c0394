/* test_moments.c - moments merged block by block: the closed-form moments
 * of 1..n, a sample far from 0 whose variance a sum of squares loses, any
 * grouping of the blocks within rounding, an empty side leaving the other
 * bit for bit; studies: the moments of a study that keeps its samples
 * equal, bit for bit, those folded piece by piece into a moments study,
 * with or without its points, failed samples left out; folds out of order
 * or of other points refused. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "mavuq/uq.h"

static int same_moments(const mq_moments *a, const mq_moments *b)
{
    return memcmp(a, b, sizeof *a) == 0;
}

static void closed_form(void)
{
    /* 1..n: mean (n + 1)/2, variance n (n + 1)/12 unbiased, fourth central
     * moment (n^2 - 1)(3 n^2 - 7)/240 */
    enum { N = 1000 };
    double y[N];
    for (int i = 0; i < N; i++)
        y[i] = i + 1;
    mq_moments m;
    mq_moments_sample(y, N, &m);
    double n = N;
    CHECK(m.n == N && m.min == 1 && m.max == N, "count and extremes");
    CHECK_NEAR(m.mean, (n + 1) / 2, 1e-13 * n);
    CHECK_NEAR(m.m2 / (n - 1), n * (n + 1) / 12, 1e-13 * n * n);
    CHECK_NEAR(m.m3 / n, 0, 1e-10 * n * n * n);
    double mu4 = (n * n - 1) * (3 * n * n - 7) / 240;
    CHECK_NEAR(m.m4 / n, mu4, 1e-12 * mu4);
    mq_sample_stats st;
    mq_moments_stats(&m, &st);
    CHECK_NEAR(st.var, n * (n + 1) / 12, 1e-13 * n * n);
    CHECK_NEAR(st.se_mean, sqrt(st.var / n), 1e-15 * st.se_mean);
    /* no sample: nothing; one: the mean alone */
    mq_moments_sample(y, 0, &m);
    mq_moments_stats(&m, &st);
    CHECK(isnan(st.mean) && isnan(st.var), "no sample");
    mq_moments_sample(y + 4, 1, &m);
    mq_moments_stats(&m, &st);
    CHECK(st.mean == 5 && isnan(st.var) && isnan(st.se_mean), "one sample");
}

/* A value of a deterministic sequence in [-0.5, 0.5). */
static double unit(unsigned *state)
{
    *state = *state * 1664525u + 1013904223u;
    return (*state >> 8) * 0x1p-24 - 0.5;
}

static void far_from_zero(void)
{
    /* 10^5 values 1e9 + u: the variance of u (1/12 about) within 1e-7 of
     * it, relative, where E[y^2] - E[y]^2 in doubles keeps no digit (1e18
     * against 1e-1); what is left is the means' own resolution at 1e9
     * (1.2e-7) in the differences the merges take of them */
    enum { N = 100000 };
    double *y = malloc(sizeof(double) * N), *u = malloc(sizeof(double) * N);
    unsigned s = 7;
    long double mean = 0, m2 = 0;
    for (int i = 0; i < N; i++) {
        u[i] = unit(&s);
        y[i] = 1e9 + u[i];
        mean += u[i];
    }
    mean /= N;
    for (int i = 0; i < N; i++)
        m2 += (u[i] - mean) * (u[i] - mean);
    mq_moments m;
    mq_moments_sample(y, N, &m);
    CHECK_NEAR(m.m2 / (N - 1), (double)(m2 / (N - 1)), 1e-7 * (double)(m2 / (N - 1)));
    CHECK_NEAR(m.mean, 1e9 + (double)mean, 1e-6);

    /* the blocks in other groupings: the same moments within rounding */
    mq_moments left, right, halves;
    mq_moments_sample(y, N / 2, &left);
    mq_moments_sample(y + N / 2, N - N / 2, &right);
    halves = left;
    mq_moments_merge(&halves, &right);
    CHECK_NEAR(halves.mean, m.mean, 1e-6);
    CHECK_NEAR(halves.m2, m.m2, 1e-8 * m.m2);
    CHECK_NEAR(halves.m3, m.m3, 1e-6 * fabs(m.m2));
    CHECK_NEAR(halves.m4, m.m4, 1e-8 * m.m4);
    CHECK(halves.min == m.min && halves.max == m.max, "extremes");

    /* an empty side changes nothing */
    mq_moments empty, copy = m;
    mq_moments_block(y, 0, &empty);
    mq_moments_merge(&copy, &empty);
    CHECK(same_moments(&copy, &m), "merging an empty sample");
    mq_moments_merge(&empty, &m);
    CHECK(same_moments(&empty, &m), "merging into an empty sample");
    free(y);
    free(u);
}

/* A study of n points of one input with one scalar output, sample i
 * worth y(i), every seventh failed. */
static mq_study *scalar_study(int n, mq_design *d, int moments)
{
    static const char *const names[] = { "y" };
    mq_dist in = { MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL };
    mq_study_shape shape = { 0, NULL, 0, NULL, NULL, 1, names, NULL, &in, NULL, NULL };
    mq_error err;
    mq_study *s = moments ? mq_study_new_moments(d, &shape, &err)
                          : mq_study_new(d, &shape, 1e9, &err);
    CHECK(s != NULL, "study: %s", err.msg);
    (void)n;
    return s;
}

static void fill(mq_study *s, int lo, int n)
{
    for (int i = 0; i < n; i++) {
        int k = lo + i;
        double y = sin(k) * 1e3 + k % 17;
        if (k % 7 == 3)
            mq_study_fail(s, i, "every seventh");
        else
            mq_study_set(s, i, &y);
    }
}

static void studies(void)
{
    enum { N = 1000, PIECE = 2 * MQ_MOMENTS_BLOCK };
    double xi[N];
    for (int i = 0; i < N; i++)
        xi[i] = i * 1e-3;
    mq_design d = { N, 1, xi, NULL, NULL };
    mq_study *kept = scalar_study(N, &d, 0), *folded = scalar_study(N, &d, 1);
    fill(kept, 0, N);
    mq_error err;
    for (int lo = 0; lo < N; lo += PIECE) {
        int n = N - lo < PIECE ? N - lo : PIECE;
        mq_design part = { n, 1, xi + lo, NULL, NULL };
        mq_study *piece = mq_study_like(folded, &part, 1, &err);
        CHECK(piece && mq_study_keeps_samples(piece), "piece: %s", err.msg);
        fill(piece, lo, n);
        CHECK(mq_study_fold(folded, lo, piece, &err) == MQ_OK, "fold at %d: %s", lo, err.msg);
        /* the same piece again: out of order */
        CHECK(mq_study_fold(folded, lo, piece, &err) != MQ_OK, "a fold out of order");
        mq_study_free(piece);
    }
    mq_moments a, b, c;
    mq_study_moments(kept, 0, &a);
    mq_study_moments(folded, 0, &b);
    CHECK(same_moments(&a, &b), "kept and folded: mean %.17g and %.17g", a.mean, b.mean);

    /* a study of moments that keeps no points: the same moments */
    mq_design bare = { N, 1, NULL, NULL, NULL };
    mq_study *pointless = scalar_study(N, &bare, 1);
    for (int lo = 0; pointless && lo < N; lo += PIECE) {
        int n = N - lo < PIECE ? N - lo : PIECE;
        mq_design part = { n, 1, xi + lo, NULL, NULL };
        mq_study *piece = mq_study_like(pointless, &part, 1, &err);
        fill(piece, lo, n);
        CHECK(mq_study_fold(pointless, lo, piece, &err) == MQ_OK, "fold: %s", err.msg);
        mq_study_free(piece);
    }
    mq_study_moments(pointless, 0, &c);
    CHECK(same_moments(&a, &c) && mq_study_point(pointless, 0) == NULL &&
          strcmp(mq_study_reason(pointless, 3), "every seventh") == 0, "no points kept");
    mq_study_free(pointless);
    CHECK(a.n == mq_study_done(kept) && mq_study_done(folded) == mq_study_done(kept) &&
          strcmp(mq_study_reason(folded, 3), "every seventh") == 0, "states and reasons");
    CHECK(!mq_study_keeps_samples(folded) && mq_study_column(folded, 0, xi) == 0 &&
          isnan(mq_study_value(folded, 0, 0)), "a moments study gives no sample");
    CHECK(mq_study_need_samples(folded, "quantiles", &err) != MQ_OK, "need samples");
    CHECK_CONTAINS(err.msg, "quantiles: expected a result that keeps its samples");

    /* refused: a piece of other points, or not of whole blocks */
    mq_study *fresh = scalar_study(N, &d, 1);
    mq_design shifted = { MQ_MOMENTS_BLOCK, 1, xi + 1, NULL, NULL };
    mq_study *other = mq_study_like(fresh, &shifted, 1, &err);
    CHECK(mq_study_fold(fresh, 0, other, &err) != MQ_OK, "a piece of other points");
    CHECK_CONTAINS(err.msg, "point 1 is not the design's point 1");
    mq_study_free(other);
    mq_design short_part = { 10, 1, xi, NULL, NULL };
    other = mq_study_like(fresh, &short_part, 1, &err);
    CHECK(mq_study_fold(fresh, 0, other, &err) != MQ_OK, "a piece of part of a block");
    CHECK_CONTAINS(err.msg, "expected whole blocks of 256");
    CHECK(mq_study_fold(other, 0, fresh, &err) != MQ_OK, "moments folded into samples");
    mq_study_free(other);
    mq_study_free(fresh);
    mq_study_free(kept);
    mq_study_free(folded);
}

int main(void)
{
    closed_form();
    far_from_zero();
    studies();
    return check_report("test_moments");
}
