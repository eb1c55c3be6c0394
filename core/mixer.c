/*
 * mixer.c - rotor thrusts <-> total thrust and torques for the "x"
 * quadrotor (seed Eqs. 4-6): rotors 1 and 2 at the front, X_B between them,
 * rotors 1 and 3 turning clockwise.
 */
#include <math.h>

#include "mavuq/multirotor.h"

void mq_mixer_forward(const mq_vehicle *v, const double f[4], double FT[4])
{
    double a = v->arm / sqrt(2.0), c = v->k_tau / v->k_f;
    FT[0] = f[0] + f[1] + f[2] + f[3];
    FT[1] = a * (f[0] - f[1] - f[2] + f[3]);
    FT[2] = a * (-f[0] - f[1] + f[2] + f[3]);
    FT[3] = c * (f[0] - f[1] + f[2] - f[3]);
}

void mq_mixer_inverse(const mq_vehicle *v, const double FT[4], double f[4])
{
    /* Gamma's rows are orthogonal with squared norms 4, 4a^2, 4a^2, 4c^2, so
     * Gamma^-1 = Gamma^T diag(1/4, 1/4a^2, 1/4a^2, 1/4c^2). */
    double a = v->arm / sqrt(2.0), c = v->k_tau / v->k_f;
    double F = FT[0] / 4, X = FT[1] / (4 * a), Y = FT[2] / (4 * a), Z = FT[3] / (4 * c);
    f[0] = F + X - Y + Z;
    f[1] = F - X - Y - Z;
    f[2] = F - X + Y + Z;
    f[3] = F + X + Y - Z;
}
