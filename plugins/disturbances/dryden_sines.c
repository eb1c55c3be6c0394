/*
 * dryden_sines.c - realisation "sines" of the Dryden turbulence: each axis
 * splits [0, inf) into `modes` bands of equal variance sigma^2 / modes and
 * puts one sinusoid at each band's median, where the share of the variance
 * below omega, F(omega), reaches (k + 1/2) / modes:
 *   gust_a(t) = sum_k sigma_a sqrt(1 / modes) (xi[6k + 2a] cos(omega_k t)
 *                                              + xi[6k + 2a + 1] sin(omega_k t))
 * (C indices, mode k and axis a from 0). With standard-normal germs the
 * gust is Gaussian with variance exactly sigma^2 at every t. With x =
 * tau omega = tan theta, F_u = (2/pi) atan x = 2 theta / pi and F_v = F_w =
 * (1/pi) (2 atan x - x / (1 + x^2)) = (2 theta - sin(2 theta) / 2) / pi.
 */
#include <math.h>

#include "dryden.h"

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

void dryden_sines_init(dryden_sines_axis s[3], const double sigma[3], const double tau[3],
                       int modes, const double *xi)
{
    double scale = sqrt(1.0 / modes);
    for (int a = 0; a < 3; a++)
        for (int k = 0; k < modes; k++) {
            s[a].omega[k] = share_point(a > 0, (k + 0.5) / modes) / tau[a];
            s[a].amp_cos[k] = sigma[a] * scale * xi[DRYDEN_SINES_GERMS * k + 2 * a];
            s[a].amp_sin[k] = sigma[a] * scale * xi[DRYDEN_SINES_GERMS * k + 2 * a + 1];
        }
}

void dryden_sines_wind(const dryden_sines_axis s[3], int modes, const double mean[3], double t,
                       double wind[3])
{
    for (int a = 0; a < 3; a++) {
        double gust = 0;
        for (int k = 0; k < modes; k++)
            gust += s[a].amp_cos[k] * cos(s[a].omega[k] * t)
                    + s[a].amp_sin[k] * sin(s[a].omega[k] * t);
        wind[a] = mean[a] + gust;
    }
}
