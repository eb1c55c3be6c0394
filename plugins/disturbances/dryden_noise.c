/*
 * dryden_noise.c - realisation "noise" of the Dryden turbulence, for Monte
 * Carlo: unit-intensity white noise n (E n(t) n(s) = delta(t - s)) through
 * the forming filters
 *   H_u(s) = sigma sqrt(2 tau) / (1 + tau s),
 *   H_v(s) = sigma sqrt(tau) (1 + sqrt(3) tau s) / (1 + tau s)^2,
 * whose output has the one-sided PSD |H(i omega)|^2 / pi = S of dryden.c.
 * Each filter is discretised exactly on a grid of step h = min(0.01 s,
 * tau_min / 20): x_{k+1} = Phi x_k + chol(Q) n_k with Phi = exp(A h) and
 * Q = P - Phi P Phi^T the covariance the noise adds over a step (P the
 * stationary covariance), in closed form for these 1- and 2-state filters.
 * The states are scaled so that P = I, and the run starts from the
 * stationary distribution. Between grid points the wind is interpolated
 * linearly. The normals are a pure function of (seed, run stream, axis,
 * index) - pair 0 the initial state, pair k the step from point k - 1 to
 * k - drawn through the host's counter-based random_units, so the grid is
 * generated lazily forward and, should t go back, again from the start,
 * always the same. A grid of more than MAX_GRID_POINTS over the run is
 * refused.
 */
#include <math.h>

#include "dryden.h"

#define MAX_GRID_POINTS 1e9 /* over a run */

/* Two independent standard normals, a pure function of their address
 * (seed, stream, axis, index): two uniforms, then Box-Muller. */
static void normal_pair(const dryden_noise *d, int axis, uint64_t index, double z[2])
{
    double u[2];
    d->host->random_units(d->seed, d->stream, (uint64_t)axis, index, u);
    double radius = sqrt(-2 * log(u[0]));
    double angle = 2 * MQ_PI * u[1];
    z[0] = radius * cos(angle);
    z[1] = radius * sin(angle);
}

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
static void make_filter(dryden_noise_axis *f, int transverse, double sigma, double r)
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

static double filter_gust(const dryden_noise_axis *f)
{
    double g = 0;
    for (int i = 0; i < f->nstates; i++)
        g += f->out[i] * f->state[i];
    return g;
}

/* Take the state of axis a one grid step on with normal pair `index`. */
static void filter_step(dryden_noise *d, int a, uint64_t index)
{
    dryden_noise_axis *f = &d->axis[a];
    double z[2], next[2] = { 0, 0 };
    normal_pair(d, a, index, z);
    for (int i = 0; i < f->nstates; i++)
        for (int j = 0; j < f->nstates; j++)
            next[i] += f->phi[i][j] * f->state[j] + f->chol[i][j] * z[j];
    f->state[0] = next[0], f->state[1] = next[1];
}

/* Back to grid points 0 and 1: the state drawn from the stationary
 * distribution with pair 0, then stepped with pair 1. */
static void noise_restart(dryden_noise *d)
{
    for (int a = 0; a < 3; a++) {
        dryden_noise_axis *f = &d->axis[a];
        double z[2];
        normal_pair(d, a, 0, z);
        f->state[0] = z[0], f->state[1] = f->nstates == 2 ? z[1] : 0;
        f->gust0 = filter_gust(f);
        filter_step(d, a, 1);
        f->gust1 = filter_gust(f);
    }
    d->k = 0;
}

/* From interval k to k + 1. */
static void noise_advance(dryden_noise *d)
{
    d->k++;
    for (int a = 0; a < 3; a++) {
        dryden_noise_axis *f = &d->axis[a];
        f->gust0 = f->gust1;
        filter_step(d, a, (uint64_t)d->k + 1);
        f->gust1 = filter_gust(f);
    }
}

int dryden_noise_init(dryden_noise *n, const mq_host *host, const double sigma[3],
                      const double tau[3], const double length[3], double speed,
                      double duration, uint64_t seed, uint64_t stream, char *err,
                      size_t errlen)
{
    int shortest = 0;
    for (int a = 1; a < 3; a++)
        if (tau[a] < tau[shortest])
            shortest = a;
    double tau_min = tau[shortest];
    n->host = host;
    n->step = fmin(DRYDEN_MAX_STEP, tau_min / DRYDEN_STEPS_PER_TAU);
    double points = duration / n->step + 1;
    if (points > MAX_GRID_POINTS)
        return host->error(err, errlen, "length: expected tau = length / speed long enough "
                           "for at most %g grid points over the run, got tau_%c = %g m / %g "
                           "m/s = %g s, a grid step of %g s and %g points over %g s",
                           MAX_GRID_POINTS, dryden_axis_name[shortest], length[shortest],
                           speed, tau_min, n->step, points, duration);
    n->seed = seed;
    n->stream = stream;
    for (int a = 0; a < 3; a++)
        make_filter(&n->axis[a], a > 0, sigma[a], n->step / tau[a]);
    noise_restart(n);
    return 0;
}

void dryden_noise_wind(dryden_noise *n, const double mean[3], double t, double wind[3])
{
    double pos = (t > 0 ? t : 0) / n->step, k = floor(pos);
    if ((long long)k < n->k)
        noise_restart(n);
    while (n->k < (long long)k)
        noise_advance(n);
    double frac = pos - k;
    for (int a = 0; a < 3; a++) {
        const dryden_noise_axis *f = &n->axis[a];
        wind[a] = mean[a] + f->gust0 + frac * (f->gust1 - f->gust0);
    }
}
