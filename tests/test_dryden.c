/*
 * test_dryden.c - the Dryden turbulence against facts of its definition
 * (MIL-F-8785C), none taken from the code under test:
 * - "noise": the Welch estimate of the one-sided PSD of long runs against
 *   the analytic S_u and S_v, and the mean square of the gusts against
 *   sigma^2 within the standard error of that estimator;
 * - "sines": single germs give sinusoids at the band medians found here by
 *   integrating S numerically, the variance over the germs is sigma^2
 *   (exactly by linearity, and by sampling germs), xi = 0 gives the mean,
 *   and the wind is linear in the germs;
 * - "kl": the eigenvalues of the exponential kernel (u) read from the
 *   realisation (the integral over the window of the gust of one germ
 *   squared) against the analytic ones, the modes orthogonal over the
 *   window, the covariance over the germs against R(t - s) for u and v and
 *   its mean-square error over the window falling with modes (for u equal
 *   to its value by Mercer's theorem from the analytic eigenvalues), the
 *   share of the variance captured at the defaults, xi = 0 the mean,
 *   linearity, memoised bases giving the same wind as fresh ones, also
 *   across threads;
 * - streams: a run's realisation depends on its stream only, not on when it
 *   is evaluated, also going back in time; and between grid points the wind
 *   is interpolated linearly;
 * - bad inputs refused, by the schema or at create, naming the field.
 */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdlib.h>
#include <time.h>

#include "check.h"
#include "fixture.h"
#include "test_random.h"

static const double PI = MQ_PI;
static const double state[16]; /* the turbulence does not read the state */

/* The test's parameters: tau = length / speed = (2.5, 1.5, 1) s. */
static const double mean[3] = { 3, -1, 0.5 };
static const double sigma[3] = { 1.5, 1.0, 0.7 };
static const double length[3] = { 20, 12, 8 };
static const double speed = 8;

/* ---- the definition ---------------------------------------------------- */

/* The one-sided PSD of MIL-F-8785C at omega (rad/s) of axis a (0 = u). */
static double psd(int a, double omega)
{
    double tau = length[a] / speed, x2 = tau * omega * tau * omega, s2 = sigma[a] * sigma[a];
    if (a == 0)
        return s2 * (2 * tau / PI) / (1 + x2);
    return s2 * (tau / PI) * (1 + 3 * x2) / ((1 + x2) * (1 + x2));
}

/* Integral of the PSD of axis a over [0, omega] (composite Simpson). */
static double variance_up_to(int a, double omega)
{
    enum { PANELS = 4000 };
    double h = omega / PANELS, sum = psd(a, 0) + psd(a, omega);
    for (int i = 1; i < PANELS; i++)
        sum += (i % 2 ? 4 : 2) * psd(a, i * h);
    return sum * h / 3;
}

/* The frequency below which axis a has the share p of its variance sigma^2:
 * Newton on the integral (whose derivative is the PSD), kept in a bracket. */
static double frequency_of_share(int a, double p)
{
    double target = p * sigma[a] * sigma[a], lo = 0, hi = speed / length[a];
    while (variance_up_to(a, hi) < target)
        hi *= 2;
    double omega = 0.5 * hi;
    for (int iter = 0; iter < 60; iter++) {
        double f = variance_up_to(a, omega) - target;
        if (f < 0)
            lo = omega;
        else
            hi = omega;
        double next = omega - f / psd(a, omega);
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        if (fabs(next - omega) <= 1e-15 * omega)
            return next;
        omega = next;
    }
    return omega;
}

/* ---- helpers ----------------------------------------------------------- */

/* Parameters of the dryden turbulence c with the test's values. */
static mq_params *test_params(const mq_component *c, const char *realisation)
{
    mq_params *p = mq_params_new(&c->schema);
    mq_error err;
    set_param(p, "mean", 3, mean);
    set_param(p, "sigma", 3, sigma);
    set_param(p, "length", 3, length);
    set_number(p, "speed", speed);
    if (mq_params_set_choice(p, mq_params_index(p, "realisation", NULL), realisation, &err)) {
        fprintf(stderr, "test_params: %s\n", err.msg);
        exit(2);
    }
    return p;
}

/* The wind of instance self at t; the force and torque must be zero. */
static mq_wrench wind_at(const mq_component *c, void *self, double t)
{
    mq_wrench w = eval_disturbance(c, self, t, state);
    for (int k = 0; k < 3; k++)
        CHECK(w.force[k] == 0 && w.torque[k] == 0, "at t = %g: force or torque %d set", t, k);
    return w;
}

static void swap(double *x, int i, int j)
{
    double t = x[i];
    x[i] = x[j];
    x[j] = t;
}

/* In-place radix-2 FFT of n (a power of 2) complex numbers:
 * X_j = sum_k x_k e^(-2 pi i j k / n). */
static void fft(double *re, double *im, int n)
{
    for (int i = 1, j = 0; i < n; i++) {
        int bit = n >> 1;
        for (; j & bit; bit >>= 1)
            j ^= bit;
        j ^= bit;
        if (i < j) {
            swap(re, i, j);
            swap(im, i, j);
        }
    }
    for (int len = 2; len <= n; len <<= 1) {
        double ang = -2 * PI / len;
        for (int i = 0; i < n; i += len)
            for (int k = 0; k < len / 2; k++) {
                double wr = cos(ang * k), wi = sin(ang * k);
                int p = i + k, q = i + k + len / 2;
                double xr = re[q] * wr - im[q] * wi, xi = re[q] * wi + im[q] * wr;
                re[q] = re[p] - xr, im[q] = im[p] - xi;
                re[p] += xr, im[p] += xi;
            }
    }
}

/* The FFT against the DFT summed directly, on random numbers. */
static void test_fft(void)
{
    enum { N = 64 };
    double re[N], im[N], x[N], y[N];
    for (int k = 0; k < N; k++)
        re[k] = x[k] = gauss(), im[k] = y[k] = gauss();
    fft(re, im, N);
    for (int j = 0; j < N; j++) {
        double sr = 0, si = 0;
        for (int k = 0; k < N; k++) {
            double c = cos(2 * PI * j * k / N), s = sin(2 * PI * j * k / N);
            sr += x[k] * c + y[k] * s, si += y[k] * c - x[k] * s;
        }
        CHECK_NEAR(re[j], sr, 1e-11);
        CHECK_NEAR(im[j], si, 1e-11);
    }
}

/* ---- noise: spectrum and variance -------------------------------------- */

/*
 * STREAMS runs of RUN_TIME s each, sampled every DT_SAMPLE s (a multiple of
 * the grid step 0.01 s, so the samples are grid values, free of the
 * interpolation). Welch: Hann windows of SEGMENT samples overlapping by
 * half, 632 segments in all; the one-sided PSD in rad/s is
 * DT_SAMPLE |X_j|^2 / (pi sum w^2). It is compared to S in log-spaced bins
 * from 0.25 rad/s (4 DFT bins up) to a tenth of the sampling Nyquist
 * frequency, where aliasing of S ~ omega^-2 adds at most
 * pi^2/12 (omega / omega_N)^2 = 0.8 %. A DFT bin's relative standard error
 * is sqrt(1.06 / 632) = 4 % (Hann, half overlap), 3.5 % for the lowest
 * bin's two (correlated) DFT bins and less above, where the bins hold more;
 * the window's leakage biases the lowest bins by a few %: PSD_TOL = 15 %
 * is about 4 standard errors in the worst bin.
 * The mean square of a gust about the known mean over T = STREAMS RUN_TIME
 * s estimates sigma^2 with relative standard error sqrt(2 I / T), I the
 * integral of rho^2 over the lags: tau for u (rho = e^-|s|/tau), 5 tau / 8
 * for v, w (rho = (1 - |s| / (2 tau)) e^-|s|/tau); checked within 4 of them.
 */
enum { STREAMS = 8, SEGMENT = 2048, BINS = 8 };
#define RUN_TIME 4096.0
#define DT_SAMPLE 0.05
#define PSD_TOL 0.15

static void test_noise_spectrum(const mq_component *c)
{
    mq_params *p = test_params(c, "noise");
    const int n = (int)(RUN_TIME / DT_SAMPLE + 0.5), half = SEGMENT / 2;
    double *run = malloc(sizeof(double) * 3 * (size_t)n);
    double *acc = calloc(3 * (half + 1), sizeof(double));
    double re[SEGMENT], im[SEGMENT], window[SEGMENT], wsum2 = 0, meansq[3] = { 0, 0, 0 };
    if (!run || !acc) {
        fprintf(stderr, "test_noise_spectrum: out of memory\n");
        exit(2);
    }
    for (int i = 0; i < SEGMENT; i++) {
        window[i] = 0.5 * (1 - cos(2 * PI * i / SEGMENT));
        wsum2 += window[i] * window[i];
    }
    int segments = 0;
    for (int s = 0; s < STREAMS; s++) {
        void *self = make_disturbance(c, p, 1e-3, RUN_TIME, 1000 + (uint64_t)s);
        for (int i = 0; i < n; i++) {
            mq_wrench w = wind_at(c, self, i * DT_SAMPLE);
            for (int a = 0; a < 3; a++) {
                run[a * n + i] = w.wind[a] - mean[a];
                meansq[a] += run[a * n + i] * run[a * n + i];
            }
        }
        mq_instance_free(self);
        for (int start = 0; start + SEGMENT <= n; start += half, segments++)
            for (int a = 0; a < 3; a++) {
                for (int i = 0; i < SEGMENT; i++)
                    re[i] = window[i] * run[a * n + start + i], im[i] = 0;
                fft(re, im, SEGMENT);
                for (int j = 0; j <= half; j++)
                    acc[a * (half + 1) + j] += re[j] * re[j] + im[j] * im[j];
            }
    }

    const double d_omega = 2 * PI / (SEGMENT * DT_SAMPLE), nyquist = PI / DT_SAMPLE;
    const double lo = 0.25, hi = 0.1 * nyquist;
    double worst = 1, worst_omega = 0;
    int worst_axis = 0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < BINS; b++) {
            double from = lo * pow(hi / lo, (double)b / BINS);
            double to = lo * pow(hi / lo, (double)(b + 1) / BINS);
            double est = 0, want = 0;
            int count = 0;
            for (int j = 1; j <= half; j++) {
                double omega = j * d_omega;
                if (omega < from || omega >= to)
                    continue;
                est += DT_SAMPLE * acc[a * (half + 1) + j] / (PI * wsum2 * segments);
                want += psd(a, omega);
                count++;
            }
            CHECK(count >= 2, "bin %d of axis %d holds %d DFT bins", b, a, count);
            double ratio = est / want;
            CHECK(fabs(ratio - 1) <= PSD_TOL, "axis %d, %.3g..%.3g rad/s: PSD ratio %.4f", a,
                  from, to, ratio);
            printf("noise PSD %c, %5.3f..%5.3f rad/s (%2d DFT bins): estimate/analytic %.4f\n",
                   "uvw"[a], from, to, count, ratio);
            if (fabs(ratio - 1) > fabs(worst - 1))
                worst = ratio, worst_omega = sqrt(from * to), worst_axis = a;
        }
    printf("noise PSD: %d segments, %d bins per axis over %.2f..%.2f rad/s; worst ratio "
           "estimate/analytic %.4f (axis %c at %.2f rad/s), tolerance %.0f %%\n",
           segments, BINS, lo, hi, worst, "uvw"[worst_axis], worst_omega, 100 * PSD_TOL);

    const double total = STREAMS * RUN_TIME;
    for (int a = 0; a < 3; a++) {
        double tau = length[a] / speed, lags = a == 0 ? tau : 5 * tau / 8;
        double se = sqrt(2 * lags / total), ratio = meansq[a] / (STREAMS * (double)n) /
                                                    (sigma[a] * sigma[a]);
        CHECK(fabs(ratio - 1) <= 4 * se, "axis %d: mean square / sigma^2 = %.4f, SE %.4f", a,
              ratio, se);
        printf("noise variance %c: mean square / sigma^2 = %.4f (SE %.4f, %.1f SE off)\n",
               "uvw"[a], ratio, se, fabs(ratio - 1) / se);
    }
    free(run);
    free(acc);
    mq_params_free(p);
}

/* ---- sines ------------------------------------------------------------- */

enum { MODES = 4, GERMS = 96, DRAWS = 20000 };

/* An instance with germs xi (GERMS numbers); with pure, the model must say
 * that it is a function of its germs, as a run of a PCE fit needs. */
static void *with_germs(const mq_component *c, mq_params *p, const double *xi, int pure)
{
    set_param(p, "xi", GERMS, xi);
    if (pure)
        CHECK(mq_disturbance_capabilities(c, p, NULL, 0) == MQ_CAP_GERMS,
              "capabilities %#x, expected a function of its germs", mq_disturbance_capabilities(c, p, NULL, 0));
    return make_disturbance(c, p, 1e-3, 60, 0);
}

/* xi = 0 gives exactly the mean, also in a PCE fit; germ (k, a) alone gives
 * sigma_a / sqrt(modes) times cos or sin of omega_k t on axis a, omega_k
 * the median of band k found here; and over the unit germs the sum of
 * squares of the gust, which is its variance over standard-normal germs by
 * linearity, is sigma^2. */
static void test_sines_modes(const mq_component *c)
{
    enum { NTIMES = 6 };
    static const double times[NTIMES] = { 0, 0.3, 1.7, 5.2, 13.9, 20 };
    mq_params *p = test_params(c, "sines");
    double xi[GERMS] = { 0 };

    void *self = with_germs(c, p, xi, 1);
    for (int i = 0; i < NTIMES; i++) {
        mq_wrench w = wind_at(c, self, times[i]);
        for (int a = 0; a < 3; a++)
            CHECK(w.wind[a] == mean[a], "xi = 0, t = %g: wind %d = %.17g", times[i], a,
                  w.wind[a]);
    }
    mq_instance_free(self);

    double sumsq[NTIMES][3] = { { 0 } }, worst_line = 0, worst_variance = 0;
    for (int k = 0; k < MODES; k++)
        for (int a = 0; a < 3; a++) {
            double omega = frequency_of_share(a, (k + 0.5) / MODES);
            double amp = sigma[a] / sqrt(MODES);
            for (int sine = 0; sine < 2; sine++) {
                xi[6 * k + 2 * a + sine] = 1;
                self = with_germs(c, p, xi, 0);
                xi[6 * k + 2 * a + sine] = 0;
                for (int i = 0; i < NTIMES; i++) {
                    double t = times[i], want = amp * (sine ? sin(omega * t) : cos(omega * t));
                    mq_wrench w = wind_at(c, self, t);
                    for (int b = 0; b < 3; b++) {
                        double gust = w.wind[b] - mean[b];
                        CHECK_NEAR(gust, b == a ? want : 0, 1e-9);
                        worst_line = fmax(worst_line, fabs(gust - (b == a ? want : 0)));
                        sumsq[i][b] += gust * gust;
                    }
                }
                mq_instance_free(self);
            }
        }
    for (int i = 0; i < NTIMES; i++)
        for (int a = 0; a < 3; a++) {
            CHECK_NEAR(sumsq[i][a] / (sigma[a] * sigma[a]), 1, 1e-12);
            worst_variance = fmax(worst_variance, fabs(sumsq[i][a] / (sigma[a] * sigma[a]) - 1));
        }
    printf("sines: single germs vs sinusoids at the quadrature's band medians: worst "
           "difference %.2g m/s; variance by linearity / sigma^2 - 1: worst %.2g\n",
           worst_line, worst_variance);
    mq_params_free(p);
}

/* Over DRAWS standard-normal germ vectors, the sample mean of the wind is
 * the mean and its sample variance sigma^2, each within 4 standard errors
 * (sigma / sqrt(N) and sigma^2 sqrt(2 / (N - 1)) for a Gaussian); and the
 * wind is linear in the germs. */
static void test_sines_sampled(const mq_component *c)
{
    enum { NTIMES = 3 };
    static const double times[NTIMES] = { 0.5, 7.3, 21 };
    mq_params *p = test_params(c, "sines");
    double xi[GERMS] = { 0 }, sum[NTIMES][3] = { { 0 } }, sum2[NTIMES][3] = { { 0 } };
    for (int draw = 0; draw < DRAWS; draw++) {
        for (int i = 0; i < 6 * MODES; i++)
            xi[i] = gauss();
        void *self = with_germs(c, p, xi, 1);
        for (int i = 0; i < NTIMES; i++) {
            mq_wrench w = wind_at(c, self, times[i]);
            for (int a = 0; a < 3; a++)
                sum[i][a] += w.wind[a], sum2[i][a] += w.wind[a] * w.wind[a];
        }
        mq_instance_free(self);
    }
    double se = sqrt(2.0 / (DRAWS - 1)), worst = 1;
    for (int i = 0; i < NTIMES; i++)
        for (int a = 0; a < 3; a++) {
            double m = sum[i][a] / DRAWS;
            double var = (sum2[i][a] - DRAWS * m * m) / (DRAWS - 1);
            double ratio = var / (sigma[a] * sigma[a]);
            CHECK_NEAR(m, mean[a], 4 * sigma[a] / sqrt(DRAWS));
            CHECK(fabs(ratio - 1) <= 4 * se, "t = %g, axis %d: variance / sigma^2 = %.4f",
                  times[i], a, ratio);
            if (fabs(ratio - 1) > fabs(worst - 1))
                worst = ratio;
        }
    printf("sines: variance over %d germ draws / sigma^2: worst %.4f (SE %.4f, %.1f SE off)\n",
           DRAWS, worst, se, fabs(worst - 1) / se);

    double xi1[GERMS] = { 0 }, xi2[GERMS] = { 0 }, xi3[GERMS] = { 0 };
    for (int i = 0; i < 6 * MODES; i++) {
        xi1[i] = gauss(), xi2[i] = gauss();
        xi3[i] = xi1[i] + 2 * xi2[i];
    }
    void *s1 = with_germs(c, p, xi1, 0), *s2 = with_germs(c, p, xi2, 0);
    void *s3 = with_germs(c, p, xi3, 0);
    for (double t = 0; t < 30; t += 1.3) {
        mq_wrench w1 = wind_at(c, s1, t), w2 = wind_at(c, s2, t), w3 = wind_at(c, s3, t);
        for (int a = 0; a < 3; a++)
            CHECK_NEAR(w3.wind[a] - mean[a],
                       (w1.wind[a] - mean[a]) + 2 * (w2.wind[a] - mean[a]), 1e-12);
    }
    mq_instance_free(s1);
    mq_instance_free(s2);
    mq_instance_free(s3);
    mq_params_free(p);
}

/* ---- noise: streams, evaluation order, interpolation -------------------- */

static int same_wind(const mq_wrench *x, const mq_wrench *y)
{
    return x->wind[0] == y->wind[0] && x->wind[1] == y->wind[1] && x->wind[2] == y->wind[2];
}

/* A run evaluated at the RK4 stages of every step gives, at the steps, what
 * a run of the same stream evaluated only now and then gives; another
 * stream or seed gives another realisation; going back in time gives what
 * a fresh run gives there. */
static void test_streams(const mq_component *c)
{
    const double dt = 0.004;
    const int steps = 2500;
    mq_params *p = test_params(c, "noise");
    void *run = make_disturbance(c, p, dt, steps * dt, 5);
    void *sparse = make_disturbance(c, p, dt, steps * dt, 5);
    void *other = make_disturbance(c, p, dt, steps * dt, 6);
    set_number(p, "seed", 2);
    void *reseeded = make_disturbance(c, p, dt, steps * dt, 5);
    double other_diff = 0, reseeded_diff = 0;
    int same = 1;
    for (int s = 0; s < steps; s++) {
        double t = s * dt;
        mq_wrench w = wind_at(c, run, t);
        wind_at(c, run, t + dt / 2);
        wind_at(c, run, t + dt / 2);
        wind_at(c, run, t + dt);
        if (s % 37 != 0)
            continue;
        mq_wrench ws = wind_at(c, sparse, t), wo = wind_at(c, other, t);
        mq_wrench wr = wind_at(c, reseeded, t);
        same = same && same_wind(&w, &ws);
        for (int a = 0; a < 3; a++) {
            other_diff = fmax(other_diff, fabs(w.wind[a] - wo.wind[a]) / sigma[a]);
            reseeded_diff = fmax(reseeded_diff, fabs(w.wind[a] - wr.wind[a]) / sigma[a]);
        }
    }
    CHECK(same, "the same stream gave another realisation when evaluated less often");
    CHECK(other_diff > 0.5, "streams 5 and 6 differ by at most %.3g sigma", other_diff);
    CHECK(reseeded_diff > 0.5, "seeds 1 and 2 differ by at most %.3g sigma", reseeded_diff);
    set_number(p, "seed", 1);
    static const double back[] = { 2.0, 7.77, 0, 9.5 };
    for (int i = 0; i < 4; i++) {
        void *fresh = make_disturbance(c, p, dt, steps * dt, 5);
        mq_wrench w = wind_at(c, run, back[i]), wf = wind_at(c, fresh, back[i]);
        CHECK(same_wind(&w, &wf), "going back to t = %g changed the realisation", back[i]);
        mq_instance_free(fresh);
    }
    printf("streams: max difference between streams 5 and 6 %.2f sigma, seeds 1 and 2 "
           "%.2f sigma\n", other_diff, reseeded_diff);
    mq_instance_free(run);
    mq_instance_free(sparse);
    mq_instance_free(other);
    mq_instance_free(reseeded);
    mq_params_free(p);
}

/* Between grid points (step h = min(0.01 s, tau_min / 20) = 0.01 s here)
 * the wind is the linear interpolation of the two. */
static void test_interpolation(const mq_component *c)
{
    const double h = 0.01;
    mq_params *p = test_params(c, "noise");
    void *grid = make_disturbance(c, p, 1e-3, 10, 9);
    void *between = make_disturbance(c, p, 1e-3, 10, 9);
    for (int k = 0; k < 900; k += 89) {
        mq_wrench g0 = wind_at(c, grid, k * h), g1 = wind_at(c, grid, (k + 1) * h);
        for (double f = 0.125; f < 1; f += 0.25) {
            mq_wrench w = wind_at(c, between, (k + f) * h);
            for (int a = 0; a < 3; a++)
                CHECK_NEAR(w.wind[a], g0.wind[a] + f * (g1.wind[a] - g0.wind[a]), 1e-12);
        }
    }
    mq_instance_free(grid);
    mq_instance_free(between);
    mq_params_free(p);
}

/* ---- kl ---------------------------------------------------------------- */

enum { KL_GRID = 6000 }; /* Simpson intervals over the window */

/* Parameters of the dryden turbulence c with realisation "kl", `modes`
 * modes, the test's mean and sigma and the given lengths and speed. */
static mq_params *kl_params(const mq_component *c, const double *len, double v, int modes)
{
    mq_params *p = test_params(c, "kl");
    set_param(p, "length", 3, len);
    set_number(p, "speed", v);
    set_number(p, "modes", modes);
    return p;
}

/* An instance for a run of `duration` s with germs xi (GERMS numbers);
 * with pure, the model must say that it is a function of its germs. */
static void *kl_instance(const mq_component *c, mq_params *p, const double *xi, double duration,
                         int pure)
{
    set_param(p, "xi", GERMS, xi);
    if (pure)
        CHECK(mq_disturbance_capabilities(c, p, NULL, 0) == MQ_CAP_GERMS,
              "capabilities %#x, expected a function of its germs", mq_disturbance_capabilities(c, p, NULL, 0));
    return make_disturbance(c, p, 1e-3, duration, 0);
}

/* The gust of axis a (wind - mean) with germ xi[3k + a] = 1 alone, at the
 * KL_GRID + 1 points i D / KL_GRID into g. */
static void kl_mode(const mq_component *c, mq_params *p, int k, int a, double duration,
                    double *g)
{
    double xi[GERMS] = { 0 };
    xi[3 * k + a] = 1;
    void *self = kl_instance(c, p, xi, duration, 0);
    for (int i = 0; i <= KL_GRID; i++) {
        mq_wrench w = wind_at(c, self, i * duration / KL_GRID);
        for (int b = 0; b < 3; b++)
            if (b != a)
                CHECK(w.wind[b] == mean[b], "germ %d of axis %d moved axis %d", k, a, b);
        g[i] = w.wind[a] - mean[a];
    }
    mq_instance_free(self);
}

/* Composite Simpson over [0, D] of f g sampled at KL_GRID + 1 points. */
static double simpson(const double *f, const double *g, double duration)
{
    double sum = f[0] * g[0] + f[KL_GRID] * g[KL_GRID];
    for (int i = 1; i < KL_GRID; i++)
        sum += (i % 2 ? 4 : 2) * f[i] * g[i];
    return sum * duration / KL_GRID / 3;
}

/* The eigenvalues of the kernel exp(-c |s - t|) on [-a, a], largest first:
 * lambda = 2 c / (c^2 + w^2) with w a in (k pi / 2, (k + 1) pi / 2) the
 * root of w tan(w a) = c (k even: even functions) or w cot(w a) = -c (k
 * odd), found by bisection of w sin(w a) - c cos(w a) or w cos(w a) +
 * c sin(w a), which change sign over the interval. */
static double exp_kernel_eigenvalue(double c, double a, int k)
{
    double lo = k * PI / 2 / a, hi = (k + 1) * PI / 2 / a;
#define SECULAR(w) (k % 2 == 0 ? (w) * sin((w) * a) - c * cos((w) * a) \
                               : (w) * cos((w) * a) + c * sin((w) * a))
    double flo = SECULAR(lo);
    for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; i++) {
        double mid = 0.5 * (lo + hi), f = SECULAR(mid);
        if ((f > 0) == (flo > 0))
            lo = mid, flo = f;
        else
            hi = mid;
    }
#undef SECULAR
    double w = 0.5 * (lo + hi);
    return 2 * c / (c * c + w * w);
}

/* The correlation R_a(s) / sigma_a^2 of axis a (0 = u) with tau at lag s. */
static double correlation(int a, double tau, double s)
{
    double x = fabs(s) / tau;
    return a == 0 ? exp(-x) : (1 - x / 2) * exp(-x);
}

/*
 * Eigenvalues and orthogonality, on the test's u axis (tau_u = 2.5 s) over
 * D = 10 s: the integral over [0, D] of (gust with germ k alone)^2 is
 * sigma^2 lambda_k by orthonormality, against the analytic lambda_k of the
 * exponential kernel; and for j != k the integral of the product is 0.
 * KL_TOL_LAMBDA = 2e-4 for the first 8: the Nystrom error is about 1e-6
 * (O(h^4)); the linear interpolation of the tabulated modes (step h =
 * D / 1024 here) lowers the integral by about (h w_k)^2 / 6, 9e-5 at mode
 * 8 (w_8 ~ 2.4 rad/s), growing as k^2; Simpson over 6000 intervals adds
 * less. KL_TOL_ORTHO = 1e-5 relative to sigma^2 sqrt(lambda_j lambda_k):
 * the Nystrom vectors are orthonormal to rounding in the rule's inner
 * product, the extension and the interpolation perturb that at second
 * order (about 1e-6).
 */
#define KL_TOL_LAMBDA 2e-4
#define KL_TOL_ORTHO 1e-5

static void test_kl_eigen(const mq_component *c)
{
    enum { CHECKED = 8, NK = 16 };
    const double duration = 10, tau = length[0] / speed, s2 = sigma[0] * sigma[0];
    mq_params *p = kl_params(c, length, speed, NK);
    double *g = malloc(sizeof(double) * NK * (KL_GRID + 1)), lambda[NK];
    if (!g) {
        fprintf(stderr, "test_kl_eigen: out of memory\n");
        exit(2);
    }
    double worst = 0, worst_ortho = 0;
    int worst_k = 0;
    for (int k = 0; k < NK; k++) {
        kl_mode(c, p, k, 0, duration, g + (size_t)k * (KL_GRID + 1));
        lambda[k] = simpson(g + (size_t)k * (KL_GRID + 1), g + (size_t)k * (KL_GRID + 1),
                            duration) / s2;
    }
    printf("kl eigenvalues of exp(-|s - t| / %.2g s) over %g s (int of gust^2 / sigma^2 "
           "vs analytic):\n", tau, duration);
    for (int k = 0; k < NK; k++) {
        double want = exp_kernel_eigenvalue(1 / tau, duration / 2, k), rel = lambda[k] / want - 1;
        if (k < CHECKED) {
            CHECK(fabs(rel) <= KL_TOL_LAMBDA, "lambda_%d = %.8g s, analytic %.8g s (%.2g)", k + 1,
                  lambda[k], want, rel);
            if (fabs(rel) > worst)
                worst = fabs(rel), worst_k = k;
        }
        printf("  lambda_%-2d %.8f s  analytic %.8f s  relative error %+.2e%s\n", k + 1,
               lambda[k], want, rel, k < CHECKED ? "" : " (not checked)");
        for (int j = 0; j < k; j++) {
            double dot = simpson(g + (size_t)j * (KL_GRID + 1), g + (size_t)k * (KL_GRID + 1),
                                 duration) / (s2 * sqrt(lambda[j] * lambda[k]));
            worst_ortho = fmax(worst_ortho, fabs(dot));
            CHECK(fabs(dot) <= KL_TOL_ORTHO, "modes %d and %d: normalised product %.3g", j + 1,
                  k + 1, dot);
        }
    }
    printf("kl eigenvalues: worst relative error of the first %d %.2e (mode %d), tolerance "
           "%.0e; orthogonality of the first %d: worst |int phi_j phi_k| %.2e, tolerance "
           "%.0e\n", CHECKED, worst, worst_k + 1, KL_TOL_LAMBDA, NK, worst_ortho, KL_TOL_ORTHO);
    free(g);
    mq_params_free(p);
}

/*
 * The covariance over the germs, sum_k (gust of germ k alone)(t) (...)(s) =
 * sigma^2 sum_k lambda_k phi_k(t) phi_k(s), against sigma^2 R(t - s) for u
 * and v with the defaults of the realisation's users here: D = 15 s, V = 3
 * m/s, L = 67.4 m, tau = 22.5 s. At t = s the error is the variance of the
 * neglected modes, which hold about 1 % of it on average over the window
 * (for u, sum_(k >= 16) lambda_k / D ~ 2 D / (16 pi^2 tau) = 0.8 %; 3 D /
 * (16 pi^2 tau) = 1.3 % for v) and about twice that at the window's ends:
 * KL_TOL_COV_DIAG = 0.04 sigma^2. Away from the diagonal the neglected
 * modes, fast oscillations, nearly cancel: KL_TOL_COV_OFF = 0.005 sigma^2.
 * The mean-square covariance error over the window, int int (R - R_N)^2 /
 * int int R^2, must fall with N = 2, 4, 8, 16 and equal, for u, its
 * analytic value 1 - sum_(k < N) lambda_k^2 / int int R^2 (Mercer;
 * lambda_k analytic, int int R^2 = D tau - tau^2 (1 - e^(-2 D / tau)) / 2
 * at unit sigma) within KL_TOL_MSE relative (trapezoid over a 301 x 301
 * grid; the modes' errors of 1e-5 sigma^2 against R - R_16 of about 1e-3
 * sigma^2 make 1 % at 16 modes, less for fewer).
 */
#define KL_TOL_COV_DIAG 0.04
#define KL_TOL_COV_OFF 0.005
#define KL_TOL_MSE 0.05

static void test_kl_covariance(const mq_component *c)
{
    enum { NK = 16, NG = 300, NPAIRS = 7, NN = 4 };
    static const double pairs[NPAIRS][2] = { { 0, 0 }, { 7.5, 7.5 }, { 15, 15 }, { 0, 15 },
                                             { 2, 9 }, { 11.3, 4.1 }, { 5, 6 } };
    static const int ns[NN] = { 2, 4, 8, 16 };
    static const double len[3] = { 67.4, 67.4, 10 };
    const double duration = 15, v = 3, step = duration / KL_GRID;
    double *g = malloc(sizeof(double) * NK * (KL_GRID + 1));
    if (!g) {
        fprintf(stderr, "test_kl_covariance: out of memory\n");
        exit(2);
    }
    for (int a = 0; a < 2; a++) {
        const double tau = len[a] / v, s2 = sigma[a] * sigma[a];
        double mse[NN];
        for (int n = 0; n < NN; n++) {
            mq_params *p = kl_params(c, len, v, ns[n]);
            for (int k = 0; k < ns[n]; k++)
                kl_mode(c, p, k, a, duration, g + (size_t)k * (KL_GRID + 1));
            mq_params_free(p);
            if (ns[n] == NK) {
                double worst[2] = { 0, 0 }; /* off the diagonal, on it */
                for (int q = 0; q < NPAIRS; q++) {
                    int i = (int)(pairs[q][0] / step + 0.5), j = (int)(pairs[q][1] / step + 0.5);
                    double cov = 0, want = s2 * correlation(a, tau, (i - j) * step);
                    for (int k = 0; k < NK; k++)
                        cov += g[(size_t)k * (KL_GRID + 1) + i] * g[(size_t)k * (KL_GRID + 1) + j];
                    double tol = (i == j ? KL_TOL_COV_DIAG : KL_TOL_COV_OFF) * s2;
                    CHECK(fabs(cov - want) <= tol, "axis %c, (t, s) = (%g, %g): covariance %.5g, "
                          "R = %.5g", "uvw"[a], i * step, j * step, cov, want);
                    worst[i == j] = fmax(worst[i == j], fabs(cov - want) / s2);
                    printf("kl covariance %c (16 modes) at (t, s) = (%4.1f, %4.1f) s: %.5f vs "
                           "R %.5f m^2/s^2\n", "uvw"[a], i * step, j * step, cov, want);
                }
                printf("kl covariance %c (16 modes): worst |sum_k lambda_k phi_k(t) phi_k(s) - "
                       "R(t - s)| / sigma^2 over %d pairs: %.4f at t = s (tolerance %.2g), "
                       "%.4f elsewhere (tolerance %.2g)\n", "uvw"[a], NPAIRS, worst[1],
                       KL_TOL_COV_DIAG, worst[0], KL_TOL_COV_OFF);
            }
            /* int int (R - R_N)^2 and int int R^2 by the trapezoid on NG + 1 points */
            const int stride = KL_GRID / NG;
            double err2 = 0, norm2 = 0;
            for (int i = 0; i <= NG; i++)
                for (int j = 0; j <= NG; j++) {
                    double wij = (i == 0 || i == NG ? 0.5 : 1) * (j == 0 || j == NG ? 0.5 : 1);
                    double r = s2 * correlation(a, tau, (i - j) * stride * step), cov = 0;
                    for (int k = 0; k < ns[n]; k++)
                        cov += g[(size_t)k * (KL_GRID + 1) + i * stride] *
                               g[(size_t)k * (KL_GRID + 1) + j * stride];
                    err2 += wij * (r - cov) * (r - cov);
                    norm2 += wij * r * r;
                }
            mse[n] = err2 / norm2;
        }
        printf("kl mean-square covariance error over the window, %c:", "uvw"[a]);
        for (int n = 0; n < NN; n++)
            printf(" %.3e (%d modes)", mse[n], ns[n]);
        printf("\n");
        for (int n = 1; n < NN; n++)
            CHECK(mse[n] < mse[n - 1], "axis %c: the error grew from %d to %d modes: %.3g, %.3g",
                  "uvw"[a], ns[n - 1], ns[n], mse[n - 1], mse[n]);
        if (a == 0) {
            double rr = duration * tau - tau * tau * -expm1(-2 * duration / tau) / 2;
            double sum2 = 0;
            for (int n = 0, k = 0; n < NN; n++) {
                for (; k < ns[n]; k++) {
                    double l = exp_kernel_eigenvalue(1 / tau, duration / 2, k);
                    sum2 += l * l;
                }
                double want = 1 - sum2 / rr;
                CHECK(fabs(mse[n] / want - 1) <= KL_TOL_MSE, "u, %d modes: mean-square error "
                      "%.5g, by Mercer %.5g", ns[n], mse[n], want);
                printf("  u, %2d modes: mean-square covariance error %.4e, by Mercer from the "
                       "analytic eigenvalues %.4e\n", ns[n], mse[n], want);
            }
        }
    }
    free(g);
}

static double seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/*
 * The defaults (sigma, length of MIL-F-8785C) at D = 15 s, V = 3 m/s: the
 * share of the variance the modes capture, sum_k lambda_k / D, for 4 and
 * 16 modes (printed; it must grow with modes and stay below 1), and the
 * time of create, first (the decomposition) and again (memoised).
 */
static void test_kl_defaults(const mq_component *c)
{
    enum { NN = 2 };
    static const int ns[NN] = { 4, 16 };
    const double duration = 15;
    mq_params *p = mq_params_new(&c->schema);
    set_number(p, "speed", 3);
    mq_value given = mq_params_get(p, mq_params_index(p, "sigma", NULL));
    const double sig[3] = { given.v[0], given.v[1], given.v[2] };
    double *g = malloc(sizeof(double) * (KL_GRID + 1)), xi[GERMS] = { 0 };
    if (!g) {
        fprintf(stderr, "test_kl_defaults: out of memory\n");
        exit(2);
    }
    double t0 = seconds();
    void *self = make_disturbance(c, p, 1e-3, duration, 0);
    double t1 = seconds();
    mq_instance_free(self);
    enum { AGAIN = 200 };
    double t2 = seconds();
    for (int i = 0; i < AGAIN; i++)
        mq_instance_free(make_disturbance(c, p, 1e-3, duration, 0));
    double t3 = seconds();
    printf("kl create, defaults at D = %g s: first %.2f ms, memoised %.4f ms\n", duration,
           1e3 * (t1 - t0), 1e3 * (t3 - t2) / AGAIN);
    double share[NN][3];
    for (int n = 0; n < NN; n++) {
        set_number(p, "modes", ns[n]);
        for (int a = 0; a < 3; a++) {
            double sum = 0;
            for (int k = 0; k < ns[n]; k++) {
                xi[3 * k + a] = 1;
                set_param(p, "xi", GERMS, xi);
                xi[3 * k + a] = 0;
                self = make_disturbance(c, p, 1e-3, duration, 0);
                for (int i = 0; i <= KL_GRID; i++) {
                    mq_wrench w = wind_at(c, self, i * duration / KL_GRID);
                    g[i] = w.wind[a]; /* the default mean is 0 */
                }
                mq_instance_free(self);
                sum += simpson(g, g, duration);
            }
            share[n][a] = sum / (sig[a] * sig[a] * duration);
            CHECK(share[n][a] > 0 && share[n][a] < 1, "share %.4g", share[n][a]);
            if (n > 0)
                CHECK(share[n][a] > share[n - 1][a], "axis %d: share fell with modes", a);
        }
        printf("kl defaults (D = %g s, V = 3 m/s), %2d modes: share of the variance captured "
               "sum lambda_k / (sigma^2 D): u %.4f, v %.4f, w %.4f\n", duration, ns[n],
               share[n][0], share[n][1], share[n][2]);
    }
    free(g);
    mq_params_free(p);
}

/* xi = 0 gives exactly the mean, also in a PCE fit; the wind is linear in
 * the germs; the gust is continuous and holds its end values outside the
 * window; "kl" is the default; a memoised basis gives the same wind as a
 * fresh one after its slot was taken by others (the memo's replacement),
 * also with threads making instances at once. */
static void test_kl_properties(const mq_component *c)
{
    mq_params *p = test_params(c, "kl");
    double xi[GERMS] = { 0 }, xi1[GERMS] = { 0 }, xi2[GERMS] = { 0 }, xi3[GERMS] = { 0 };
    void *self = kl_instance(c, p, xi, 20, 1);
    for (double t = 0; t <= 20; t += 0.37) {
        mq_wrench w = wind_at(c, self, t);
        for (int a = 0; a < 3; a++)
            CHECK(w.wind[a] == mean[a], "xi = 0, t = %g: wind %d = %.17g", t, a, w.wind[a]);
    }
    mq_instance_free(self);

    for (int i = 0; i < 3 * MODES; i++) {
        xi1[i] = gauss(), xi2[i] = gauss();
        xi3[i] = xi1[i] - 0.5 * xi2[i];
    }
    void *s1 = kl_instance(c, p, xi1, 20, 0), *s2 = kl_instance(c, p, xi2, 20, 0);
    void *s3 = kl_instance(c, p, xi3, 20, 1);
    double jump = 0;
    mq_wrench prev = wind_at(c, s1, 0);
    for (double t = 0; t < 20; t += 0.001) {
        mq_wrench w1 = wind_at(c, s1, t), w2 = wind_at(c, s2, t), w3 = wind_at(c, s3, t);
        for (int a = 0; a < 3; a++) {
            CHECK_NEAR(w3.wind[a] - mean[a],
                       (w1.wind[a] - mean[a]) - 0.5 * (w2.wind[a] - mean[a]), 1e-12);
            jump = fmax(jump, fabs(w1.wind[a] - prev.wind[a]) / sigma[a]);
        }
        prev = w1;
    }
    CHECK(jump < 0.02, "the gust moved by %.3g sigma in 1 ms", jump);
    mq_wrench end = wind_at(c, s1, 20), after = wind_at(c, s1, 25);
    mq_wrench start = wind_at(c, s1, 0), before = wind_at(c, s1, -1);
    for (int a = 0; a < 3; a++)
        CHECK(end.wind[a] == after.wind[a] && start.wind[a] == before.wind[a],
              "axis %d: the gust does not hold its end values", a);

    /* other windows fill the memo, then the first basis is made again */
    mq_wrench ref[4];
    for (int i = 0; i < 4; i++)
        ref[i] = wind_at(c, s1, 3.3 * i + 0.1);
    for (int k = 0; k < 3; k++) { /* 9 bases, more than the memo's 8 slots */
        void *other = kl_instance(c, p, xi1, 21 + k, 0);
        mq_instance_free(other);
    }
    void *again = kl_instance(c, p, xi1, 20, 0);
    for (int i = 0; i < 4; i++) {
        mq_wrench w = wind_at(c, again, 3.3 * i + 0.1);
        CHECK(same_wind(&w, &ref[i]), "the remade basis gave another wind at t = %g",
              3.3 * i + 0.1);
    }
    mq_instance_free(again);
    mq_instance_free(s1);
    mq_instance_free(s2);
    mq_instance_free(s3);

    mq_params *defaults = mq_params_new(&c->schema);
    CHECK(mq_params_get(defaults, mq_params_index(defaults, "realisation", NULL)).v[0] == 0,
          "the default realisation is not the first choice, 'kl'");
    mq_params_free(defaults);
    mq_params_free(p);
}

/* Threads making and evaluating instances at once (sharing the memoised
 * bases of two windows) get what one thread gets. */
enum { KL_THREADS = 4, KL_WINDOWS = 2, KL_ROUNDS = 3 };

typedef struct {
    const mq_component *c;
    const mq_params *p;
    int first;
    double got[KL_ROUNDS * KL_WINDOWS];
} kl_worker;

static void *kl_work(void *arg)
{
    kl_worker *w = arg;
    for (int r = 0; r < KL_ROUNDS; r++)
        for (int i = 0; i < KL_WINDOWS; i++) {
            int win = (w->first + i) % KL_WINDOWS;
            void *self = make_disturbance(w->c, w->p, 1e-3, 5 + win, 0);
            w->got[r * KL_WINDOWS + win] = eval_disturbance(w->c, self, 2.5, state).wind[1];
            mq_instance_free(self);
        }
    return NULL;
}

static void test_kl_threads(const mq_component *c)
{
    mq_params *p = test_params(c, "kl");
    double xi[GERMS] = { 0 };
    for (int i = 0; i < 3 * MODES; i++)
        xi[i] = gauss();
    set_param(p, "xi", GERMS, xi);
    kl_worker serial = { c, p, 0, { 0 } }, workers[KL_THREADS];
    kl_work(&serial);
    pthread_t th[KL_THREADS];
    for (int t = 0; t < KL_THREADS; t++) {
        workers[t] = (kl_worker){ c, p, 3 * t, { 0 } };
        CHECK(pthread_create(&th[t], NULL, kl_work, &workers[t]) == 0, "pthread_create");
    }
    int same = 1;
    for (int t = 0; t < KL_THREADS; t++) {
        pthread_join(th[t], NULL);
        for (int i = 0; i < KL_ROUNDS * KL_WINDOWS; i++)
            same = same && workers[t].got[i] == serial.got[i % KL_WINDOWS];
    }
    CHECK(same, "threads got another wind than one thread");
    mq_params_free(p);
}

/* ---- bad input --------------------------------------------------------- */

/* Setting parameter `name` of p to the n numbers v is refused with a
 * message holding a and b. */
static void expect_set_refused(mq_params *p, const char *name, int n, const double *v,
                               const char *a, const char *b)
{
    mq_error err;
    mq_errcode rc = mq_params_set(p, mq_params_index(p, name, NULL), v, n, &err);
    CHECK(rc != MQ_OK, "%s = %g ... accepted", name, v[0]);
    if (rc == MQ_OK)
        return;
    CHECK_CONTAINS(err.msg, a);
    CHECK_CONTAINS(err.msg, b);
}

/* c refuses parameters p at create for a run of `duration` s, with a
 * message holding a and b. */
static void expect_create_refused(const mq_component *c, const mq_params *p, double duration,
                                  const char *a, const char *b)
{
    mq_error err;
    mq_instance *self = try_disturbance(c, p, 1e-3, duration, 0, &err);
    CHECK(!self, "accepted (wanted an error with '%s')", a);
    if (self) {
        mq_instance_free(self);
        return;
    }
    CHECK_CONTAINS(err.msg, a);
    CHECK_CONTAINS(err.msg, b);
    printf("refused: %s\n", err.msg);
}

/* The noise realisation says it draws its own numbers, so that the host
 * refuses it in a run of a surrogate fit (a pure loop), naming it. */
static void expect_surrogate_refused(const mq_component *c, const mq_params *p)
{
    CHECK(mq_disturbance_capabilities(c, p, NULL, 0) == MQ_CAP_OWN_NOISE, "capabilities %#x, expected "
          "its own noise", mq_disturbance_capabilities(c, p, NULL, 0));
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *quad = component(reg, MQ_KIND_PLANT, "quadrotor");
    const mq_component *ol = component(reg, MQ_KIND_CONTROLLER, "openloop");
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&ol->schema);
    mq_params *s = sim_settings(1e-3, 1, 100);
    mq_loop loop = { .plant = quad, .plant_params = pp, .controller = ol, .controller_params = cp,
                     .ndisturbances = 1, .disturbance = { c }, .disturbance_params = { p },
                     .pure = 1 };
    mq_run *run = NULL;
    mq_error err;
    CHECK(mq_sim_run(&loop, s, NULL, &run, &err) != MQ_OK, "a pure loop took the noise");
    CHECK_CONTAINS(err.msg, "dryden");
    CHECK_CONTAINS(err.msg, "cannot represent it");
    printf("refused: %s\n", err.msg);
    loop.pure = 0;
    CHECK(mq_sim_run(&loop, s, NULL, &run, &err) == MQ_OK, "%s", err.msg);
    mq_run_free(run);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(s);
    mq_registry_free(reg);
}

static void test_bad_input(const mq_component *c)
{
    mq_params *p = mq_params_new(&c->schema);
    mq_error err;
    expect_set_refused(p, "sigma", 3, (const double[]){ -0.1, 1, 1 }, "sigma[1]", "got -0.1");
    expect_set_refused(p, "length", 3, (const double[]){ 10, 10, 0 }, "length[3]", "got 0");
    expect_set_refused(p, "length", 3, (const double[]){ -5, 10, 10 }, "length[1]", "got -5");
    expect_set_refused(p, "speed", 1, (const double[]){ 0 }, "speed", "got 0");
    expect_set_refused(p, "speed", 1, (const double[]){ -3 }, "speed", "got -3");
    expect_set_refused(p, "modes", 1, (const double[]){ 17 }, "modes", "got 17");
    expect_set_refused(p, "modes", 1, (const double[]){ 2.5 }, "modes", "whole number");
    int i = mq_params_index(p, "realisation", NULL);
    CHECK(mq_params_set_choice(p, i, "gaussian", &err) != MQ_OK, "'gaussian' accepted");
    CHECK_CONTAINS(err.msg, "realisation");
    CHECK_CONTAINS(err.msg, "'kl'");
    CHECK_CONTAINS(err.msg, "'sines'");
    CHECK_CONTAINS(err.msg, "'noise'");
    CHECK_CONTAINS(err.msg, "'gaussian'");

    /* "kl" (the default): 3 germs per mode */
    double xi[GERMS] = { 0 };
    xi[12] = 0.3; /* xi[13] in Lua: mode 5, axis u */
    set_param(p, "xi", GERMS, xi);
    expect_create_refused(c, p, 60, "xi[13]", "mode 5, axis u, but modes = 4");
    xi[12] = 0, xi[13] = -2; /* xi[14]: mode 5, axis v */
    set_param(p, "xi", GERMS, xi);
    expect_create_refused(c, p, 60, "xi[14]", "mode 5, axis v, but modes = 4");
    set_number(p, "modes", 16);
    xi[13] = 0, xi[48] = 1; /* beyond the 48 germs of 16 modes */
    set_param(p, "xi", GERMS, xi);
    expect_create_refused(c, p, 60, "xi[49]", "3 germs per mode");
    xi[48] = 0, xi[47] = 1; /* xi[48]: mode 16, axis w: used, also in a PCE fit */
    set_param(p, "xi", GERMS, xi);
    void *self = make_disturbance(c, p, 1e-3, 60, 0);
    mq_instance_free(self);
    CHECK(mq_disturbance_capabilities(c, p, NULL, 0) == MQ_CAP_GERMS,
          "kl is no function of its germs for a PCE fit: capabilities %#x",
          mq_disturbance_capabilities(c, p, NULL, 0));
    xi[47] = 0;
    set_param(p, "xi", GERMS, xi);
    set_number(p, "modes", 4);
    /* tau_w = 10 m / 5 m/s = 2 s: a window of 2000 s is 1000 tau_w */
    expect_create_refused(c, p, 2000, "length", "'noise'");
    expect_create_refused(c, p, 0, "realisation", "positive");

    /* "sines": 6 germs per mode */
    CHECK(mq_params_set_choice(p, i, "sines", &err) == MQ_OK, "%s", err.msg);
    xi[24] = 0.3; /* xi[25] in Lua: mode 5, axis u, cosine */
    set_param(p, "xi", GERMS, xi);
    expect_create_refused(c, p, 60, "xi[25]", "modes = 4");
    set_number(p, "modes", 5);
    self = make_disturbance(c, p, 1e-3, 60, 0);
    mq_instance_free(self);

    CHECK(mq_params_set_choice(p, i, "noise", &err) == MQ_OK, "%s", err.msg);
    expect_create_refused(c, p, 60, "xi[25]", "'sines'");
    xi[24] = 0;
    set_param(p, "xi", GERMS, xi);
    expect_surrogate_refused(c, p);
    set_param(p, "length", 3, (const double[]){ 1e-4, 10, 10 });
    set_number(p, "speed", 1000);
    expect_create_refused(c, p, 60, "length", "grid points");
    mq_params_free(p);
}

int main(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *c = component(reg, MQ_KIND_DISTURBANCE, "dryden");
    test_fft();
    test_noise_spectrum(c);
    test_sines_modes(c);
    test_sines_sampled(c);
    test_streams(c);
    test_interpolation(c);
    test_kl_defaults(c);
    test_kl_eigen(c);
    test_kl_covariance(c);
    test_kl_properties(c);
    test_kl_threads(c);
    test_bad_input(c);
    mq_registry_free(reg);
    return check_report("test_dryden");
}
