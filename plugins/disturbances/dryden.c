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
 * Three realisations, each in its own file: "kl" (dryden_kl.c, the
 * default) and "sines" (dryden_sines.c) are linear in the germs xi
 * (standard normals: the inputs of a PCE or of a Monte Carlo), so the
 * component says MQ_CAP_GERMS for them; "noise" (dryden_noise.c) draws its
 * own random numbers and says MQ_CAP_OWN_NOISE, for which the host refuses
 * a surrogate fit. At xi = 0 the wind is exactly `mean`. Nonzero germs of
 * modes beyond `modes`, and any nonzero germ under "noise", are refused.
 *
 * Defaults: MIL-F-8785C low altitude at h = 10 m = 32.81 ft in light
 * turbulence, W20 = 15 kt = 7.7 m/s. With 0.177 + 0.000823 h_ft = 0.2040:
 *   sigma_w = 0.1 W20 = 0.77 m/s, sigma_u = sigma_v = sigma_w / 0.2040^0.4
 *   = 1.454 m/s (1.45 here); L_w = h = 10 m, L_u = L_v = h_ft / 0.2040^1.2
 *   = 221.0 ft = 67.37 m (67.4 here).
 */
#include <stdio.h>
#include <stdlib.h>

#include "dryden.h"

enum { P_MEAN, P_SIGMA, P_LENGTH, P_SPEED, P_REALISATION, P_MODES, P_XI, P_SEED, P_COUNT };
enum { KL, SINES, NOISE };
enum { MAX_MODES = DRYDEN_MAX_MODES, NGERMS = MAX_MODES * DRYDEN_SINES_GERMS };

const char dryden_axis_name[3] = { 'u', 'v', 'w' };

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
    { "xi", MQ_VECTOR, NGERMS, 0, NULL, 0, -1e3, 1e3, MQ_LEADING | MQ_GERMS, "", NULL,
      "standard-normal germs: of 'kl', mode k, axis a (1-based) has xi[3(k-1) + a]; of "
      "'sines', xi[6(k-1) + 2a - 1] (cosine) and xi[6(k-1) + 2a] (sine)" },
    { "seed", MQ_INTEGER, 1, 1, NULL, 0, 0, 1e15, 0, "", NULL,
      "seed of 'noise', mixed with the run's own stream" },
};

typedef struct {
    double mean[3];
    int realisation; /* KL, SINES or NOISE */
    int modes;
    dryden_kl kl;
    dryden_sines_axis sines[3];
    dryden_noise noise;
} dryden;

/* 0 when the germs fit the realisation; else -1 with err naming the first
 * that does not. */
static int check_germs(const mq_host *host, const dryden *d, const double *xi, char *err,
                       size_t errlen)
{
    int per_mode = d->realisation == KL ? DRYDEN_KL_GERMS : DRYDEN_SINES_GERMS;
    int used = d->realisation == NOISE ? 0 : d->modes * per_mode;
    for (int i = used; i < NGERMS; i++) {
        if (xi[i] == 0)
            continue;
        if (d->realisation == NOISE)
            return host->error(err, errlen, "xi[%d]: expected 0 (the germs drive realisations "
                               "'kl' and 'sines', but realisation = 'noise'), got %g", i + 1,
                               xi[i]);
        if (i < MAX_MODES * per_mode)
            return host->error(err, errlen, "xi[%d]: expected 0 (a germ of mode %d, axis %c, "
                               "but modes = %d), got %g", i + 1, i / per_mode + 1,
                               dryden_axis_name[i % per_mode / (per_mode / 3)], d->modes, xi[i]);
        return host->error(err, errlen, "xi[%d]: expected 0 (realisation 'kl' has %d germs per "
                           "mode, xi[1..%d] with modes = %d), got %g", i + 1, per_mode, used,
                           d->modes, xi[i]);
    }
    return 0;
}

static void destroy(void *self)
{
    dryden *d = self;
    if (d)
        dryden_kl_free(&d->kl);
    free(d);
}

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    const mq_host *host = env->host;
    dryden *d = calloc(1, sizeof *d);
    if (!d) {
        host->error(err, errlen, "out of memory");
        return NULL;
    }
    const double *sigma = p[P_SIGMA].v, *length = p[P_LENGTH].v, *xi = p[P_XI].v;
    double speed = p[P_SPEED].v[0], tau[3];
    d->realisation = (int)p[P_REALISATION].v[0];
    d->modes = (int)p[P_MODES].v[0];
    for (int a = 0; a < 3; a++) {
        d->mean[a] = p[P_MEAN].v[a];
        tau[a] = length[a] / speed;
    }
    int rc = check_germs(host, d, xi, err, errlen);
    if (rc == 0 && d->realisation == KL)
        rc = dryden_kl_init(&d->kl, host, sigma, tau, length, speed, d->modes, xi,
                            env->duration, err, errlen);
    else if (rc == 0 && d->realisation == SINES)
        dryden_sines_init(d->sines, sigma, tau, d->modes, xi);
    else if (rc == 0)
        rc = dryden_noise_init(&d->noise, host, sigma, tau, length, speed, env->duration,
                               (uint64_t)p[P_SEED].v[0], env->stream, err, errlen);
    if (rc != 0) {
        destroy(d);
        return NULL;
    }
    return d;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)x, (void)err, (void)errlen;
    dryden *d = self;
    if (d->realisation == KL)
        dryden_kl_wind(&d->kl, d->mean, t, out->wind);
    else if (d->realisation == SINES)
        dryden_sines_wind(d->sines, d->modes, d->mean, t, out->wind);
    else
        dryden_noise_wind(&d->noise, d->mean, t, out->wind);
    return 0;
}

/* "noise" draws its own numbers; "kl" and "sines" are functions of xi. */
static unsigned capabilities(const mq_component *component, const mq_value *p, char *why,
                             size_t whylen)
{
    (void)component;
    if ((int)p[P_REALISATION].v[0] != NOISE)
        return MQ_CAP_GERMS;
    snprintf(why, whylen, "realisation = 'noise'; 'kl' and 'sines' are functions of the germs "
             "xi");
    return MQ_CAP_OWN_NOISE;
}

static const mq_disturbance_ops ops = {
    .size = sizeof ops,
    .create = create,
    .destroy = destroy,
    .eval = eval,
    .capabilities = capabilities,
};

static const mq_component dryden_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "dryden", "1.0",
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
