/*
 * dryden.h - what the realisations of the Dryden turbulence share (private
 * to plugins/disturbances/dryden*.c). Each realisation gives the gusts
 * (u, v, w) along world (x, y, z) at time t, for intensities sigma and
 * time scales tau = L / V, and the wind, the mean plus the gusts.
 */
#ifndef DRYDEN_H
#define DRYDEN_H

#include <stddef.h>
#include <stdint.h>

#include "mavuq/plugin.h"

enum {
    DRYDEN_MAX_MODES = 16,
    DRYDEN_SINES_GERMS = 6, /* "sines": a cosine and a sine germ per mode and axis */
    DRYDEN_KL_GERMS = 3     /* "kl": one germ per mode and axis */
};
/* The grid of "noise" and the table of "kl": a step of at most this, and
 * at least this many points per tau. */
#define DRYDEN_MAX_STEP 0.01 /* s */
#define DRYDEN_STEPS_PER_TAU 20

/* 'u', 'v', 'w': the names of the axes in messages. */
extern const char dryden_axis_name[3];

/* ---- "sines" (dryden_sines.c) */

typedef struct {
    double omega[DRYDEN_MAX_MODES];                              /* rad/s */
    double amp_cos[DRYDEN_MAX_MODES], amp_sin[DRYDEN_MAX_MODES]; /* m/s */
} dryden_sines_axis;

/* The sinusoids of `modes` bands of equal variance per axis, their
 * amplitudes sigma sqrt(1 / modes) times the germs xi. */
void dryden_sines_init(dryden_sines_axis s[3], const double sigma[3], const double tau[3],
                       int modes, const double *xi);
void dryden_sines_wind(const dryden_sines_axis s[3], int modes, const double mean[3], double t,
                       double wind[3]);

/* ---- "kl" (dryden_kl.c) */

typedef struct {
    double *gust[3]; /* the gust of axis a on its table, m/s (one block) */
    int points[3];   /* its points */
    double step[3];  /* and step, s */
} dryden_kl;

/* The Karhunen-Loeve expansion of each axis over [0, window], summed with
 * its germs into the tables; 0, or -1 with err naming the parameter at
 * fault (length, speed) or saying that memory ran out. */
int dryden_kl_init(dryden_kl *k, const mq_host *host, const double sigma[3],
                   const double tau[3], const double length[3], double speed, int modes,
                   const double *xi, double window, char *err, size_t errlen);
void dryden_kl_free(dryden_kl *k);
void dryden_kl_wind(const dryden_kl *k, const double mean[3], double t, double wind[3]);

/* ---- "noise" (dryden_noise.c) */

/* One axis: the exactly discretised forming filter, its state in
 * coordinates where the stationary covariance is I, and the gust at the two
 * grid points around the last t. */
typedef struct {
    int nstates;         /* 1 (u) or 2 (v, w) */
    double phi[2][2];    /* state transition over one grid step */
    double chol[2][2];   /* lower Cholesky factor of the noise added over a step */
    double out[2];       /* gust = out . state, m/s */
    double state[2];     /* at grid point k + 1 */
    double gust0, gust1; /* at grid points k and k + 1, m/s */
} dryden_noise_axis;

typedef struct {
    const mq_host *host; /* its random_units */
    dryden_noise_axis axis[3];
    uint64_t seed, stream;
    double step;  /* grid step h, s */
    long long k;  /* the last t lay in [k h, (k + 1) h] */
} dryden_noise;

/* The filters over a run of `duration` s, drawing from (seed, stream);
 * 0, or -1 with err when the grid would be too fine. */
int dryden_noise_init(dryden_noise *n, const mq_host *host, const double sigma[3],
                      const double tau[3], const double length[3], double speed,
                      double duration, uint64_t seed, uint64_t stream, char *err,
                      size_t errlen);
void dryden_noise_wind(dryden_noise *n, const double mean[3], double t, double wind[3]);

#endif
