/*
 * dryden.c - Dryden turbulence after MIL-F-8785C (Flying Qualities of Piloted
 * Airplanes, 1980: the Dryden form of its random turbulence), as a wind in
 * the ground frame:
 *   wind(t) = mean + (u(t), v(t), w(t)),
 * the gust components u along world x, v along y, w along z: u is the
 * longitudinal one, so align the mean wind with x. They are independent
 * zero-mean Gaussian processes with intensities sigma and scale lengths L.
 * Taylor's frozen-turbulence hypothesis turns the spectra in space into
 * spectra in time for air passing the vehicle at `speed` V, with
 * tau = L / V; the one-sided PSDs (their integral over omega in [0, inf) is
 * sigma^2) are
 *   S_u(omega) = sigma_u^2 (2 tau_u / pi) / (1 + (tau_u omega)^2)
 *   S_v(omega) = sigma_v^2 (tau_v / pi) (1 + 3 (tau_v omega)^2) / (1 + (tau_v omega)^2)^2
 * and S_w as S_v. The share of the variance below omega, with x = tau omega
 * = tan theta:
 *   F_u = (2/pi) atan x = 2 theta / pi
 *   F_v = (1/pi) (2 atan x - x / (1 + x^2)) = (2 theta - sin(2 theta) / 2) / pi.
 * The covariances at lag s are
 *   R_u(s) = sigma_u^2 exp(-|s| / tau_u)
 *   R_v(s) = sigma_v^2 (1 - |s| / (2 tau_v)) exp(-|s| / tau_v),   R_w as R_v.
 * Check that they are the Fourier pairs of S: one-sided,
 * S(omega) = (2/pi) int_0^inf R(s) cos(omega s) ds (so that int_0^inf S =
 * R(0) = sigma^2). With x = tau omega, int_0^inf e^(-s/tau) cos(omega s) ds
 * = tau / (1 + x^2) and int_0^inf s e^(-s/tau) cos(omega s) ds = Re 1 /
 * (1/tau - i omega)^2 = tau^2 (1 - x^2) / (1 + x^2)^2, so R_u gives
 * sigma^2 (2/pi) tau / (1 + x^2) = S_u, and R_v gives (2/pi) sigma^2 tau
 * ((1 + x^2) - (1 - x^2) / 2) / (1 + x^2)^2 = sigma^2 (tau/pi) (1 + 3 x^2) /
 * (1 + x^2)^2 = S_v. (At omega = 0 also: int_0^inf R_u = sigma^2 tau,
 * int_0^inf R_v = sigma^2 tau / 2.)
 *
 * Three realisations: "kl" and "sines" are linear in the germs xi
 * (standard normals: the inputs of a PCE or of a Monte Carlo), "noise"
 * draws its own random numbers (Monte Carlo only).
 *
 * Realisation "kl" (the default): the truncated Karhunen-Loeve expansion of
 * each gust component over the run's window [0, D], D = the run's duration:
 *   gust_a(t) = sigma_a sum_k sqrt(lambda_k) xi[3k + a] phi_k(t)
 * (C indices, mode k < modes and axis a from 0), where lambda_k, phi_k are
 * the largest eigenvalues and their orthonormal eigenfunctions on [0, D] of
 * the correlation operator (C phi)(t) = int_0^D rho_a(t - s) phi(s) ds,
 * rho_a = R_a / sigma_a^2, with phi_k(0) > 0. With standard-normal germs the
 * gust has the covariance sigma^2 sum_k lambda_k phi_k(t) phi_k(s), and its
 * mean-square error over the window, E int_0^D (gust - exact)^2 dt =
 * sigma^2 (D - sum_k lambda_k), is the smallest of all expansions in
 * `modes` terms. Why it is the default: one germ per mode and axis (3 per
 * mode, "sines" needs 6); optimal over the window the run actually covers;
 * and so the statistics of the vehicle's response converge quickly with
 * modes. "sines" fits its frequencies to the whole of [0, inf) rather than
 * to the window: its top band's single frequency stands for a wide band and
 * poorly represents R(s) over the mission. Measured on the quadrotor
 * "ardrone2_aero" under mpc holding a point 5 s (mean 2 m/s, speed 3 m/s,
 * default sigma and length), std(r_x at 5 s) over 2000 runs for modes 1, 2,
 * 4, 8, 16: "kl" 0.778, 0.795, 0.800, 0.802, 0.803 m, "sines" 0.852, 0.821,
 * 0.688, 0.844, 0.802 m, "noise" 0.722 m, each +- 0.06 to 0.08 m (the
 * response is heavy-tailed: a few % of the runs stray by metres); over
 * 20000 runs the robust spread IQR / 1.349 of r_x at 5 s is 0.2533, 0.2614,
 * 0.2627, 0.2623 m for "kl" with modes 1, 2, 4, 16, 0.2651, 0.2647, 0.2611 m
 * for "sines" with modes 1, 4, 16, and 0.2616 m for "noise".
 * The price of "kl": its variance at a given t, sigma^2 sum_k lambda_k
 * phi_k(t)^2, is below sigma^2 (by the variance of the neglected modes:
 * the fast part of the gusts), and a window much longer than tau needs many
 * modes: the share of the variance captured, sum_k lambda_k / D, is at most
 * 2 modes tau_u / D for u and 9/8 modes tau / D for v, w (lambda_k is below
 * the largest value of the two-sided spectrum pi S(omega) / sigma^2); use
 * "noise" then.
 *
 * Numerics of "kl". Nystrom's method on M = max(256, 2 D / tau + 1) equally
 * spaced nodes t_j = j h over [0, D] (h <= tau / 2), with the end-corrected
 * trapezoid rule w = h (3/8, 7/6, 23/24, 1, ..., 1, 23/24, 7/6, 3/8) (exact
 * for cubics, weights positive) and singularity subtraction:
 *   int_0^D rho(t_i - s) phi(s) ds
 *     ~ sum_j w_j rho(t_i - t_j) (phi(t_j) - phi(t_i)) + I(t_i) phi(t_i),
 * I(t) = int_0^D rho(t - s) ds in closed form. Why: rho has a kink at zero
 * lag, which in row i lies at node t_i. Any rule applied across the kink
 * loses its order (to O(h^2): measured, plain trapezoid eigenvalues are off
 * by 1e-2 to 1e-3 at M = 128 to 512, and Gauss-Legendre nodes, spectrally
 * accurate for a smooth kernel, would have the kink between nodes at a
 * different place in every row); subtracting phi(t_i) leaves an integrand
 * with a continuous first derivative there, so the rule keeps O(h^4) - the
 * eigenvalues of the exponential kernel against the analytic ones: worst
 * relative error of the first 16 at M = 256 is 3e-6 (D = 2 tau), 6e-6 (D =
 * 10 tau), 3e-5 (D = 100 tau). The subtraction adds to the diagonal only, so
 * the matrix stays symmetric: W^(1/2) K W^(1/2) + diag(I(t_i) - sum_j w_j
 * K_ij), W = diag(w), K_ij = rho(t_i - t_j), with eigenvectors W^(1/2) phi.
 * Its MAX_MODES largest eigenpairs come from mq_eigen_largest (LAPACK's
 * dsyevr, in libmavuq). The eigenfunctions at any t by the Nystrom extension of that rule,
 *   phi_k(t) = sum_j w_j rho(t - t_j) phi_k(t_j) / (lambda_k - c(t)),
 *   c(t) = I(t) - sum_j w_j rho(t - t_j)
 * (at a node it gives the node's value back), tabulated on P points of
 * step D / (P - 1), P = D / min(0.01 s, tau / 20) + 1 (rounded up), kept
 * within [1025, 8193] (mode k has about k / 2 periods over the window or, in a
 * window much longer than tau, periods near 2 pi sqrt(3) tau, the peak of
 * S_v: over 125 points a period either way), and interpolated linearly at
 * eval, which so does O(1) work; outside [0, D] the gust holds its end value.
 * A window longer than MAX_WINDOW_TAUS tau (M would exceed KL_MAX_NODES) is
 * refused.
 *
 * Cost and memoisation of "kl". A create costs a decomposition per axis and
 * kernel (O(M^3): 4/3 M^3 flops for the tridiagonalisation)
 * and the tabulation (P M MAX_MODES): measured 30 ms for the three bases of
 * the defaults at D = 15 s (0.3 s a basis at the longest window, M = 1023),
 * against the 1 ms a create may take, and an ensemble makes an instance for
 * every run. The basis (lambda_k and sqrt(lambda_k) phi_k on the table, for
 * MAX_MODES modes and unit sigma) depends only on (kernel kind, tau, D) - M,
 * P and the modes computed follow from them, and a run with fewer modes uses
 * the leading ones - so it is memoised in a fixed array of KL_CACHE_SLOTS
 * entries, the least recently used replaced when all are taken. The look-up,
 * the replacement and the instance summing its modes with its germs into its
 * own table hold one mutex, so no entry is freed while read; the computation
 * runs without it, so that the runs of an ensemble whose tau varies compute
 * their bases at once (two threads that need the same new basis may both
 * compute it: the first memoised is kept). A memoised create costs
 * 0.007 ms. The memo holds at most
 * KL_CACHE_SLOTS x 8193 x 16 numbers (8 MB); an entry is immutable once made
 * and freed only when replaced, under the mutex; the last ones stay for the
 * process's life. The wind of an instance is a pure function of (parameters,
 * D): a memoised basis holds the very numbers a fresh one would.
 *
 * Realisation "sines": each axis splits [0, inf) into `modes` bands of
 * equal variance sigma^2 / modes and puts one sinusoid at each band's
 * median, where F reaches (k + 1/2) / modes:
 *   gust_a(t) = sum_k sigma_a sqrt(1 / modes) (xi[6k + 2a] cos(omega_k t)
 *                                              + xi[6k + 2a + 1] sin(omega_k t))
 * (C indices, mode k and axis a from 0). With standard-normal germs the
 * gust is Gaussian with variance exactly sigma^2 at every t; at xi = 0 the
 * wind is exactly `mean` (as it is for "kl"). Nonzero germs of modes
 * beyond `modes` are refused, for "kl" as for "sines".
 *
 * Realisation "noise" (for Monte Carlo): unit-intensity white noise n
 * (E n(t) n(s) = delta(t - s)) through the forming filters
 *   H_u(s) = sigma sqrt(2 tau) / (1 + tau s),
 *   H_v(s) = sigma sqrt(tau) (1 + sqrt(3) tau s) / (1 + tau s)^2,
 * whose output has the one-sided PSD |H(i omega)|^2 / pi = S above. Each
 * filter is discretised exactly on a grid of step h = min(0.01 s,
 * tau_min / 20): x_{k+1} = Phi x_k + chol(Q) n_k with Phi = exp(A h) and
 * Q = P - Phi P Phi^T the covariance the noise adds over a step (P the
 * stationary covariance), in closed form for these 1- and 2-state filters.
 * The states are scaled so that P = I, and the run starts from the
 * stationary distribution. Between grid points the wind is interpolated
 * linearly. The normals are a pure function of (seed, run stream, axis,
 * index) - pair 0 the initial state, pair k the step from point k - 1 to k -
 * so the grid is generated lazily forward and, should t go back, again from
 * the start, always the same. "noise" refuses a run of a PCE fit (it is no
 * function of the germs), nonzero germs xi (they would be ignored) and a
 * grid of more than MAX_GRID_POINTS over the run.
 *
 * Defaults: MIL-F-8785C low altitude at h = 10 m = 32.81 ft in light
 * turbulence, W20 = 15 kt = 7.7 m/s. With 0.177 + 0.000823 h_ft = 0.2040:
 *   sigma_w = 0.1 W20 = 0.77 m/s, sigma_u = sigma_v = sigma_w / 0.2040^0.4
 *   = 1.454 m/s (1.45 here); L_w = h = 10 m, L_u = L_v = h_ft / 0.2040^1.2
 *   = 221.0 ft = 67.37 m (67.4 here).
 */
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/plugin.h"

enum { P_MEAN, P_SIGMA, P_LENGTH, P_SPEED, P_REALISATION, P_MODES, P_XI, P_SEED, P_COUNT };
enum { KL, SINES, NOISE };
enum {
    MAX_MODES = 16,
    GERMS_PER_MODE = 6,    /* "sines": a cosine and a sine germ per axis */
    KL_GERMS_PER_MODE = 3, /* "kl": one germ per axis */
    KL_MIN_NODES = 256,    /* Nystrom nodes over the window, at least */
    KL_MAX_NODES = 1024,   /* and at most: windows up to MAX_WINDOW_TAUS tau */
    KL_MIN_POINTS = 1025,  /* points of the table of the modes over the window */
    KL_MAX_POINTS = 8193,
    KL_CACHE_SLOTS = 8     /* memoised bases */
};
/* "kl": modes whose eigenvalue is below this share of the largest carry no
 * variance worth the name and are left out (rounding would make them
 * noise, or their eigenvalue negative, for a window far shorter than tau) */
#define KL_LAMBDA_FLOOR 1e-12

#define MAX_GRID_STEP 0.01     /* s */
#define STEPS_PER_TAU 20       /* grid points per tau_min, at least */
#define MAX_GRID_POINTS 1e9    /* over a run */
#define MAX_WINDOW_TAUS (0.5 * (KL_MAX_NODES - 1)) /* "kl": D / tau at most */

static const double sigma_default[3] = { 1.45, 1.45, 0.77 };
static const double length_default[3] = { 67.4, 67.4, 10 };

static const mq_param params[P_COUNT] = {
    { "mean", MQ_VECTOR, 3, 0, NULL, 0, -1e3, 1e3, 0, "m/s", NULL,
      "mean wind (ground frame); align it with x, the longitudinal axis u" },
    { "sigma", MQ_VECTOR, 3, 0, sigma_default, 0, 0, 1e3, 0, "m/s", NULL,
      "turbulence intensities sigma_u, sigma_v, sigma_w (standard deviations)" },
    { "length", MQ_VECTOR, 3, 0, length_default, 0, 0, 1e5, MQ_MIN_OPEN, "m", NULL,
      "turbulence scale lengths L_u, L_v, L_w" },
    { "speed", MQ_NUMBER, 1, 5, NULL, 0, 0, 1e3, MQ_MIN_OPEN, "m/s", NULL,
      "speed V of the air past the vehicle; Taylor's hypothesis: tau = L / V" },
    { "realisation", MQ_CHOICE, 1, KL, NULL, 0, 0, 2, 0, "", "kl|sines|noise",
      "'kl' (Karhunen-Loeve modes over the run, linear in the germs xi, for PCE or Monte "
      "Carlo), 'sines' (sinusoids at band medians, linear in xi) or 'noise' (seeded filtered "
      "white noise, for Monte Carlo)" },
    { "modes", MQ_INTEGER, 1, 4, NULL, 0, 1, MAX_MODES, 0, "", NULL,
      "terms per axis: Karhunen-Loeve modes of 'kl', or sinusoids of 'sines' (one per band "
      "of equal variance)" },
    { "xi", MQ_VECTOR, MAX_MODES * GERMS_PER_MODE, 0, NULL, 0, -1e3, 1e3, MQ_LEADING, "", NULL,
      "standard-normal germs: of 'kl', mode k, axis a (1-based) has xi[3(k-1) + a]; of "
      "'sines', xi[6(k-1) + 2a - 1] (cosine) and xi[6(k-1) + 2a] (sine)" },
    { "seed", MQ_INTEGER, 1, 1, NULL, 0, 0, 1e15, 0, "", NULL,
      "seed of 'noise', mixed with the run's own stream" },
};

static const char axis_name[3] = { 'u', 'v', 'w' };

/* One axis of "sines": frequencies and amplitudes of its modes. */
typedef struct {
    double omega[MAX_MODES];                       /* rad/s */
    double amp_cos[MAX_MODES], amp_sin[MAX_MODES]; /* m/s */
} sines_axis;

/* One axis of "noise": the exactly discretised forming filter, its state in
 * coordinates where the stationary covariance is I, and the gust at the two
 * grid points around the last t. */
typedef struct {
    int nstates;         /* 1 (u) or 2 (v, w) */
    double phi[2][2];    /* state transition over one grid step */
    double chol[2][2];   /* lower Cholesky factor of the noise added over a step */
    double out[2];       /* gust = out . state, m/s */
    double state[2];     /* at grid point k + 1 */
    double gust0, gust1; /* at grid points k and k + 1, m/s */
} noise_axis;

typedef struct {
    double mean[3];
    int realisation; /* KL, SINES or NOISE */
    int modes;
    double *kl_gust[3];  /* "kl": the gust on the table of axis a, m/s */
    int kl_points[3];    /* its points */
    double kl_step[3];   /* and step, s */
    sines_axis sines[3];
    noise_axis noise[3];
    uint64_t seed, stream;
    double step;   /* grid step h, s */
    long long k;   /* the last t lay in [k h, (k + 1) h] */
} dryden;

/* ---- the band medians of "sines" -------------------------------------- */

/* The share of an axis's variance below omega = tan(theta) / tau. */
static double variance_below(int transverse, double theta)
{
    return transverse ? (2 * theta - sin(2 * theta) / 2) / MQ_PI : 2 * theta / MQ_PI;
}

/* tau omega at which the share of the variance below omega is p, 0 < p < 1
 * (bisection on theta = atan(tau omega), where the share increases). */
static double share_point(int transverse, double p)
{
    double lo = 0, hi = MQ_PI / 2;
    for (int i = 0; i < 64; i++) {
        double mid = 0.5 * (lo + hi);
        if (variance_below(transverse, mid) < p)
            lo = mid;
        else
            hi = mid;
    }
    return tan(0.5 * (lo + hi));
}

/* ---- counter-based normals -------------------------------------------- */

/* The splitmix64 finalizer: a bijection of 64-bit words in which every
 * input bit affects every output bit. */
static uint64_t mix64(uint64_t z)
{
    z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
    return z ^ (z >> 31);
}

/* A uniform number in (0, 1) from the top 53 bits of h. */
static double unit_of(uint64_t h)
{
    return ((double)(h >> 11) + 0.5) * 0x1p-53;
}

/* Two independent standard normals, a pure function of their address:
 * the address hashed to two uniforms, then Box-Muller. */
static void normal_pair(uint64_t seed, uint64_t stream, int axis, uint64_t index, double z[2])
{
    const uint64_t golden = UINT64_C(0x9e3779b97f4a7c15); /* 2^64 / golden ratio, odd */
    uint64_t h = mix64(seed + golden);
    h = mix64(h ^ (stream * golden + UINT64_C(0x632be59bd9b4e019)));
    h = mix64(h ^ ((uint64_t)axis * UINT64_C(0xd6e8feb86659fd93) + UINT64_C(0x85ebca77c2b2ae63)));
    h = mix64(h ^ (index * UINT64_C(0xc2b2ae3d27d4eb4f) + UINT64_C(0x165667b19e3779f9)));
    double radius = sqrt(-2 * log(unit_of(h)));
    double angle = 2 * MQ_PI * unit_of(mix64(h + golden));
    z[0] = radius * cos(angle);
    z[1] = radius * sin(angle);
}

/* ---- the forming filters of "noise" ----------------------------------- */

/* 1 - e^-x (1 + x + x^2/2) for x >= 0, as e^-x times the tail of the
 * exponential series from x^3/3!: no cancellation for small x. */
static double exp_tail3(double x)
{
    double term = x * x * x / 6, sum = term;
    for (int k = 4; term > 1e-17 * sum; k++) {
        term *= x / k;
        sum += term;
    }
    return exp(-x) * sum;
}

/* The filter of an axis (u, or transverse: v, w) of intensity sigma over a
 * grid step of r = h / tau.
 * u: dx = -x/tau dt + sqrt(2/tau) dW, gust = sigma x; Phi = e^-r,
 * Q = 1 - e^-2r. v, w: the canonical states of H_v scaled to unit
 * stationary variance, gust = sigma (x1 + sqrt(3) x2) / 2; as A + I/tau is
 * nilpotent, Phi = e^-r [[1 + r, r], [-r, 1 - r]] and Q = I - Phi Phi^T. */
static void make_filter(noise_axis *f, int transverse, double sigma, double r)
{
    f->nstates = transverse ? 2 : 1;
    double e = exp(-r);
    if (!transverse) {
        f->phi[0][0] = e;
        f->chol[0][0] = sqrt(-expm1(-2 * r));
        f->out[0] = sigma;
        return;
    }
    f->phi[0][0] = e * (1 + r), f->phi[0][1] = e * r;
    f->phi[1][0] = -e * r, f->phi[1][1] = e * (1 - r);
    double x = 2 * r;
    double q11 = exp_tail3(x);
    double q12 = 0.5 * x * x * exp(-x);
    double q22 = -expm1(-x) + x * exp(-x) * (1 - 0.5 * x);
    double l11 = sqrt(q11), l21 = l11 > 0 ? q12 / l11 : 0;
    f->chol[0][0] = l11, f->chol[0][1] = 0;
    f->chol[1][0] = l21, f->chol[1][1] = sqrt(fmax(q22 - l21 * l21, 0));
    f->out[0] = 0.5 * sigma, f->out[1] = 0.5 * sqrt(3.0) * sigma;
}

static double filter_gust(const noise_axis *f)
{
    double g = 0;
    for (int i = 0; i < f->nstates; i++)
        g += f->out[i] * f->state[i];
    return g;
}

/* Take the state of axis a one grid step on with normal pair `index`. */
static void filter_step(dryden *d, int a, uint64_t index)
{
    noise_axis *f = &d->noise[a];
    double z[2], next[2] = { 0, 0 };
    normal_pair(d->seed, d->stream, a, index, z);
    for (int i = 0; i < f->nstates; i++)
        for (int j = 0; j < f->nstates; j++)
            next[i] += f->phi[i][j] * f->state[j] + f->chol[i][j] * z[j];
    f->state[0] = next[0], f->state[1] = next[1];
}

/* Back to grid points 0 and 1: the state drawn from the stationary
 * distribution with pair 0, then stepped with pair 1. */
static void noise_restart(dryden *d)
{
    for (int a = 0; a < 3; a++) {
        noise_axis *f = &d->noise[a];
        double z[2];
        normal_pair(d->seed, d->stream, a, 0, z);
        f->state[0] = z[0], f->state[1] = f->nstates == 2 ? z[1] : 0;
        f->gust0 = filter_gust(f);
        filter_step(d, a, 1);
        f->gust1 = filter_gust(f);
    }
    d->k = 0;
}

/* From interval k to k + 1. */
static void noise_advance(dryden *d)
{
    d->k++;
    for (int a = 0; a < 3; a++) {
        noise_axis *f = &d->noise[a];
        f->gust0 = f->gust1;
        filter_step(d, a, (uint64_t)d->k + 1);
        f->gust1 = filter_gust(f);
    }
}

/* ---- the Karhunen-Loeve basis of "kl" ---------------------------------- */

/* The correlation rho(s) = R(s) / sigma^2 at lag s >= 0 of an axis (u, or
 * transverse: v, w) with tau, from e = exp(-s / tau). */
static double kl_rho(int transverse, double s, double tau, double e)
{
    return transverse ? (1 - 0.5 * s / tau) * e : e;
}

/* int_0^x rho(s) ds for x >= 0 (see the header: tau (1 - e^-u) for u,
 * (tau / 2) (1 - e^-u + u e^-u) for v, w, with u = x / tau). */
static double kl_rho_integral0(int transverse, double x, double tau)
{
    double u = x / tau;
    return transverse ? 0.5 * tau * (-expm1(-u) + u * exp(-u)) : tau * -expm1(-u);
}

/* I(t) = int_0^D rho(t - s) ds for t in [0, D]. */
static double kl_rho_integral(int transverse, double t, double window, double tau)
{
    return kl_rho_integral0(transverse, t, tau) + kl_rho_integral0(transverse, window - t, tau);
}

/* Nystrom nodes over a window of D s for tau: M = max(KL_MIN_NODES, 2 D /
 * tau + 1), or 0 when that exceeds KL_MAX_NODES. */
static int kl_nodes(double window, double tau)
{
    double m = ceil(2 * window / tau) + 1;
    if (!(m <= KL_MAX_NODES))
        return 0;
    return m < KL_MIN_NODES ? KL_MIN_NODES : (int)m;
}

/* Table points over a window of D s for tau (see the header). */
static int kl_points(double window, double tau)
{
    double p = ceil(window / fmin(MAX_GRID_STEP, tau / STEPS_PER_TAU) - 1e-9) + 1;
    return p < KL_MIN_POINTS ? KL_MIN_POINTS : p > KL_MAX_POINTS ? KL_MAX_POINTS : (int)p;
}

/* A memoised basis: the key (kernel kind, tau, window) and, at unit sigma,
 * the eigenvalues and sqrt(lambda_k) phi_k on the table. */
typedef struct {
    int transverse;           /* key: 0 for u, 1 for v, w */
    double tau, window;       /* key, s */
    int nodes;                /* M */
    int points;               /* P */
    double step;              /* of the table, D / (P - 1), s */
    double lambda[MAX_MODES]; /* s */
    double *shape;            /* P x MAX_MODES: sqrt(lambda_k) phi_k(t_i), row i */
    unsigned long long used;  /* when last used, for the replacement */
} kl_basis;

static void kl_basis_free(kl_basis *b)
{
    if (b)
        free(b->shape);
    free(b);
}

/* The basis for (transverse, tau, window), or NULL when out of memory
 * (the window was checked by kl_nodes). */
static kl_basis *kl_basis_compute(int transverse, double tau, double window)
{
    const int n = kl_nodes(window, tau), nev = MAX_MODES;
    const double h = window / (n - 1);
    static const double end_weights[3] = { 3.0 / 8, 7.0 / 6, 23.0 / 24 };
    kl_basis *b = calloc(1, sizeof *b);
    double *a = malloc(sizeof(double) * (size_t)n * n);
    double *work = malloc(sizeof(double) * (size_t)n * (3 + 2 * nev));
    if (!b || !a || !work)
        goto fail;
    double *w = work, *sw = w + n, *rho = sw + n, *vec = rho + n, *wphi = vec + (size_t)nev * n;
    double lam[MAX_MODES];
    b->transverse = transverse, b->tau = tau, b->window = window, b->nodes = n;
    b->points = kl_points(window, tau);
    b->step = window / (b->points - 1);
    b->shape = malloc(sizeof(double) * (size_t)b->points * nev);
    if (!b->shape)
        goto fail;

    /* weights, the kernel by lag (Toeplitz), the matrix (lower triangle) */
    for (int j = 0; j < n; j++)
        w[j] = h;
    for (int j = 0; j < 3; j++)
        w[j] = w[n - 1 - j] = h * end_weights[j];
    for (int j = 0; j < n; j++) {
        sw[j] = sqrt(w[j]);
        rho[j] = kl_rho(transverse, j * h, tau, exp(-j * h / tau));
    }
    for (int i = 0; i < n; i++) {
        double sum = 0;
        for (int j = 0; j < n; j++)
            sum += w[j] * rho[abs(i - j)];
        for (int j = 0; j <= i; j++)
            a[(size_t)i * n + j] = sw[i] * rho[i - j] * sw[j];
        a[(size_t)i * n + i] += kl_rho_integral(transverse, i * h, window, tau) - sum;
    }
    char msg[MQ_ERRMSG_SIZE];
    if (mq_eigen_largest(n, a, nev, lam, vec, msg, sizeof msg) != 0)
        goto fail;
    for (int k = 0; k < nev; k++) {
        /* too small a mode is left out */
        b->lambda[k] = lam[k] > KL_LAMBDA_FLOOR * lam[0] ? lam[k] : 0;
        /* phi = W^-1/2 y with phi(0) > 0 (or the first clear value) */
        const double *y = vec + (size_t)k * n;
        double big = 0, sign = 1;
        for (int i = 0; i < n; i++)
            big = fmax(big, fabs(y[i]));
        for (int i = 0; i < n; i++)
            if (fabs(y[i]) > 1e-6 * big) {
                sign = y[i] < 0 ? -1 : 1;
                break;
            }
        for (int j = 0; j < n; j++)
            wphi[(size_t)k * n + j] = sign * y[j] * sw[j]; /* w_j phi(t_j) */
    }

    /* the extension on the table; rho(t - t_j) by powers of exp(-h / tau) */
    const double ratio = exp(-h / tau);
    for (int i = 0; i < b->points; i++) {
        double t = i == b->points - 1 ? window : i * b->step;
        int j0 = (int)(t / h);
        if (j0 > n - 1)
            j0 = n - 1;
        double el = exp(-(t - j0 * h) / tau), sum = 0;
        for (int j = j0; j >= 0; j--, el *= ratio) {
            rho[j] = kl_rho(transverse, t - j * h, tau, el);
            sum += w[j] * rho[j];
        }
        double er = exp(-((j0 + 1) * h - t) / tau);
        for (int j = j0 + 1; j < n; j++, er *= ratio) {
            rho[j] = kl_rho(transverse, j * h - t, tau, er);
            sum += w[j] * rho[j];
        }
        double c = kl_rho_integral(transverse, t, window, tau) - sum;
        for (int k = 0; k < nev; k++) {
            const double *wp = wphi + (size_t)k * n;
            double s = 0;
            for (int j = 0; j < n; j++)
                s += wp[j] * rho[j];
            b->shape[(size_t)i * nev + k] =
                b->lambda[k] > 0 ? sqrt(b->lambda[k]) * s / (b->lambda[k] - c) : 0;
        }
    }
    free(a);
    free(work);
    return b;
fail:
    kl_basis_free(b);
    free(a);
    free(work);
    return NULL;
}

/* The memo of bases, every access under kl_lock. */
static pthread_mutex_t kl_lock = PTHREAD_MUTEX_INITIALIZER;
static kl_basis *kl_cache[KL_CACHE_SLOTS];
static unsigned long long kl_clock;

/* The memoised basis for (transverse, tau, window), or NULL. Call with
 * kl_lock held: the basis stays valid while it is held. */
static kl_basis *kl_basis_find(int transverse, double tau, double window)
{
    for (int i = 0; i < KL_CACHE_SLOTS; i++) {
        kl_basis *b = kl_cache[i];
        if (b && b->transverse == transverse && b->tau == tau && b->window == window) {
            b->used = ++kl_clock;
            return b;
        }
    }
    return NULL;
}

/* Memoise b in an empty slot, else in place of the least recently used,
 * unless another thread memoised the same basis meanwhile: then b is freed.
 * Returns the memoised one. Call with kl_lock held. */
static kl_basis *kl_basis_keep(kl_basis *b)
{
    kl_basis *same = kl_basis_find(b->transverse, b->tau, b->window);
    if (same) {
        kl_basis_free(b);
        return same;
    }
    int slot = 0;
    for (int i = 0; i < KL_CACHE_SLOTS; i++)
        if (!kl_cache[i] || (kl_cache[slot] && kl_cache[i]->used < kl_cache[slot]->used))
            slot = i;
    kl_basis_free(kl_cache[slot]);
    kl_cache[slot] = b;
    b->used = ++kl_clock;
    return b;
}

/* The basis for (transverse, tau, window), from the memo or computed (with
 * the lock released, so that threads needing different bases compute them
 * at once) and memoised; NULL when out of memory. Call with kl_lock held;
 * it is held again on return, and the basis stays valid while it is. */
static kl_basis *kl_basis_get(int transverse, double tau, double window)
{
    kl_basis *b = kl_basis_find(transverse, tau, window);
    if (b)
        return b;
    pthread_mutex_unlock(&kl_lock);
    b = kl_basis_compute(transverse, tau, window);
    pthread_mutex_lock(&kl_lock);
    return b ? kl_basis_keep(b) : NULL;
}

/* ---- ops --------------------------------------------------------------- */

/* 0 when the germs fit the realisation; else -1 with err naming the first
 * that does not. */
static int check_germs(const dryden *d, const double *xi, char *err, size_t errlen)
{
    int per_mode = d->realisation == KL ? KL_GERMS_PER_MODE : GERMS_PER_MODE;
    int used = d->realisation == NOISE ? 0 : d->modes * per_mode;
    for (int i = used; i < MAX_MODES * GERMS_PER_MODE; i++) {
        if (xi[i] == 0)
            continue;
        if (d->realisation == NOISE)
            snprintf(err, errlen, "xi[%d]: expected 0 (the germs drive realisations 'kl' and "
                     "'sines', but realisation = 'noise'), got %g", i + 1, xi[i]);
        else if (i < MAX_MODES * per_mode)
            snprintf(err, errlen, "xi[%d]: expected 0 (a germ of mode %d, axis %c, but "
                     "modes = %d), got %g", i + 1, i / per_mode + 1,
                     axis_name[i % per_mode / (per_mode / 3)], d->modes, xi[i]);
        else
            snprintf(err, errlen, "xi[%d]: expected 0 (realisation 'kl' has %d germs per "
                     "mode, xi[1..%d] with modes = %d), got %g", i + 1, per_mode, used,
                     d->modes, xi[i]);
        return -1;
    }
    return 0;
}

static void destroy(void *self)
{
    dryden *d = self;
    if (d)
        free(d->kl_gust[0]);
    free(d);
}

/* "kl": the gust of every axis on its table, sigma_a sum_k xi[3k + a]
 * sqrt(lambda_k) phi_k(t_i), from the memoised bases. */
static int kl_create(dryden *d, const double *sigma, const double *tau, const double *length,
                     double speed, const double *xi, double window, char *err, size_t errlen)
{
    if (!(window > 0 && window < HUGE_VAL)) {
        snprintf(err, errlen, "realisation: 'kl' expands the gusts over the run, expected a "
                 "run of positive finite duration, got %g s", window);
        return -1;
    }
    size_t total = 0;
    for (int a = 0; a < 3; a++) {
        if (!(tau[a] < HUGE_VAL)) {
            snprintf(err, errlen, "speed: expected a speed that makes tau = length / speed "
                     "finite, got tau_%c = %g m / %g m/s", axis_name[a], length[a], speed);
            return -1;
        }
        if (!kl_nodes(window, tau[a])) {
            double share = 100 * d->modes * (a ? 9.0 / 8 : 2.0) * tau[a] / window;
            snprintf(err, errlen, "length: realisation 'kl' expects a run of at most %g tau, "
                     "got %g s = %.4g tau_%c (tau_%c = length / speed = %g m / %g m/s = %g s), "
                     "over which %d modes would capture at most %.2g %% of the variance: use "
                     "realisation = 'noise'", MAX_WINDOW_TAUS, window, window / tau[a],
                     axis_name[a], axis_name[a], length[a], speed, tau[a], d->modes, share);
            return -1;
        }
        d->kl_points[a] = kl_points(window, tau[a]);
        total += (size_t)d->kl_points[a];
    }
    double *table = malloc(sizeof(double) * total);
    if (!table) {
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    pthread_mutex_lock(&kl_lock);
    for (int a = 0; a < 3; a++) {
        const kl_basis *b = kl_basis_get(a > 0, tau[a], window);
        if (!b) {
            pthread_mutex_unlock(&kl_lock);
            free(table);
            d->kl_gust[0] = d->kl_gust[1] = d->kl_gust[2] = NULL;
            snprintf(err, errlen, "out of memory");
            return -1;
        }
        double *g = table + (a > 0) * d->kl_points[0] + (a > 1) * d->kl_points[1];
        d->kl_gust[a] = g;
        d->kl_step[a] = b->step;
        for (int i = 0; i < b->points; i++) {
            const double *shape = b->shape + (size_t)i * MAX_MODES;
            double sum = 0;
            for (int k = 0; k < d->modes; k++)
                sum += xi[KL_GERMS_PER_MODE * k + a] * shape[k];
            g[i] = sigma[a] * sum;
        }
    }
    pthread_mutex_unlock(&kl_lock);
    return 0;
}

static void *create(const mq_component *component, const mq_value *p,
                    const mq_disturbance_env *env, char *err, size_t errlen)
{
    (void)component;
    dryden *d = calloc(1, sizeof *d);
    if (!d) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    const double *sigma = p[P_SIGMA].v, *length = p[P_LENGTH].v, *xi = p[P_XI].v;
    double speed = p[P_SPEED].v[0], tau[3], tau_min = HUGE_VAL;
    int tau_min_axis = 0;
    d->realisation = (int)p[P_REALISATION].v[0];
    d->modes = (int)p[P_MODES].v[0];
    for (int a = 0; a < 3; a++) {
        d->mean[a] = p[P_MEAN].v[a];
        tau[a] = length[a] / speed;
        if (tau[a] < tau_min)
            tau_min = tau[a], tau_min_axis = a;
    }
    if (check_germs(d, xi, err, errlen) != 0)
        goto refused;
    if (d->realisation == KL) {
        if (kl_create(d, sigma, tau, length, speed, xi, env->duration, err, errlen) != 0)
            goto refused;
        return d;
    }
    if (d->realisation == SINES) {
        double scale = sqrt(1.0 / d->modes);
        for (int a = 0; a < 3; a++)
            for (int k = 0; k < d->modes; k++) {
                sines_axis *s = &d->sines[a];
                s->omega[k] = share_point(a > 0, (k + 0.5) / d->modes) / tau[a];
                s->amp_cos[k] = sigma[a] * scale * xi[GERMS_PER_MODE * k + 2 * a];
                s->amp_sin[k] = sigma[a] * scale * xi[GERMS_PER_MODE * k + 2 * a + 1];
            }
        return d;
    }
    if (env->germs_only) {
        snprintf(err, errlen, "realisation: 'noise' draws its own random numbers, so a PCE "
                 "cannot represent it: use realisation = 'kl' or 'sines' for a PCE, or a "
                 "Monte Carlo");
        goto refused;
    }
    d->step = fmin(MAX_GRID_STEP, tau_min / STEPS_PER_TAU);
    double points = env->duration / d->step + 1;
    if (points > MAX_GRID_POINTS) {
        snprintf(err, errlen, "length: expected tau = length / speed long enough for at most "
                 "%g grid points over the run, got tau_%c = %g m / %g m/s = %g s, a grid step "
                 "of %g s and %g points over %g s", MAX_GRID_POINTS, axis_name[tau_min_axis],
                 length[tau_min_axis], speed, tau_min, d->step, points, env->duration);
        goto refused;
    }
    d->seed = (uint64_t)p[P_SEED].v[0];
    d->stream = env->stream;
    for (int a = 0; a < 3; a++)
        make_filter(&d->noise[a], a > 0, sigma[a], d->step / tau[a]);
    noise_restart(d);
    return d;
refused:
    destroy(d);
    return NULL;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)x, (void)err, (void)errlen;
    dryden *d = self;
    if (d->realisation == KL) {
        for (int a = 0; a < 3; a++) {
            int last = d->kl_points[a] - 1;
            double pos = t > 0 ? t / d->kl_step[a] : 0;
            if (!(pos < last)) /* also NaN */
                pos = last;
            int i = (int)pos;
            if (i > last - 1)
                i = last - 1;
            const double *g = d->kl_gust[a];
            out->wind[a] = d->mean[a] + g[i] + (pos - i) * (g[i + 1] - g[i]);
        }
        return 0;
    }
    if (d->realisation == SINES) {
        for (int a = 0; a < 3; a++) {
            const sines_axis *s = &d->sines[a];
            double gust = 0;
            for (int k = 0; k < d->modes; k++)
                gust += s->amp_cos[k] * cos(s->omega[k] * t)
                        + s->amp_sin[k] * sin(s->omega[k] * t);
            out->wind[a] = d->mean[a] + gust;
        }
        return 0;
    }
    double pos = (t > 0 ? t : 0) / d->step, k = floor(pos);
    if ((long long)k < d->k)
        noise_restart(d);
    while (d->k < (long long)k)
        noise_advance(d);
    double frac = pos - k;
    for (int a = 0; a < 3; a++) {
        const noise_axis *f = &d->noise[a];
        out->wind[a] = d->mean[a] + f->gust0 + frac * (f->gust1 - f->gust0);
    }
    return 0;
}

static const mq_disturbance_ops ops = { create, destroy, eval };

static const mq_component dryden_component = {
    MQ_ABI_VERSION, MQ_KIND_DISTURBANCE, "dryden", "1.0",
    "Dryden turbulence (MIL-F-8785C) as a wind: mean + Gaussian gusts, as Karhunen-Loeve modes "
    "or sines of germs xi (for PCE or Monte Carlo) or seeded filtered white noise (for Monte "
    "Carlo)",
    { params, P_COUNT, NULL, 0 },
    { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(dryden)
{
    return &dryden_component;
}
