/*
 * rotors.c - a vehicle's rotors: the seed's "x" quadrotor for a vehicle
 * that describes none, the body wrench of rotor thrusts (the columns of
 * the allocation matrix A) and the rotors' full thrust.
 */
#include <math.h>
#include <string.h>

#include "mavuq/multirotor.h"

/* The x quadrotor's rotor i of v's fields: rotors 1 (front left), 2 (front
 * right), 3 (rear right), 4 (rear left), 1 and 3 clockwise seen from above
 * (spin -1), so that the wrench is the mixer's (seed Eqs. 4-6). */
static mq_rotor x_rotor(const mq_vehicle *v, int i)
{
    static const double sx[4] = { 1, 1, -1, -1 }, sy[4] = { 1, -1, -1, 1 };
    double a = v->arm / sqrt(2.0);
    mq_rotor r = { { sx[i] * a, sy[i] * a, 0 }, { 0, 0, 1 }, i % 2 ? 1 : -1,
                   v->k_f, v->k_tau, v->tau, v->w_max };
    return r;
}

void mq_vehicle_rotors(mq_vehicle *v)
{
    if (v->nrotors > 0)
        return;
    v->nrotors = 4;
    for (int i = 0; i < 4; i++)
        v->rotor[i] = x_rotor(v, i);
}

int mq_vehicle_is_x_quadrotor(const mq_vehicle *v)
{
    if (v->nrotors != 4)
        return 0;
    for (int i = 0; i < 4; i++) {
        mq_rotor r = x_rotor(v, i);
        const mq_rotor *o = &v->rotor[i];
        for (int j = 0; j < 3; j++)
            if (o->position[j] != r.position[j] || o->axis[j] != r.axis[j])
                return 0;
        if (o->spin != r.spin || o->k_f != r.k_f || o->k_tau != r.k_tau)
            return 0;
    }
    return 1;
}

void mq_rotor_wrench(const mq_vehicle *v, const double *f, double w[6])
{
    mq_vehicle x;
    if (v->nrotors == 0) {
        x = *v;
        mq_vehicle_rotors(&x);
        v = &x;
    }
    memset(w, 0, 6 * sizeof *w);
    for (int i = 0; i < v->nrotors; i++) {
        const mq_rotor *r = &v->rotor[i];
        const double *p = r->position, *a = r->axis;
        double drag = r->spin * r->k_tau / r->k_f;
        double moment[3] = { p[1] * a[2] - p[2] * a[1], p[2] * a[0] - p[0] * a[2],
                             p[0] * a[1] - p[1] * a[0] };
        for (int j = 0; j < 3; j++) {
            w[j] += f[i] * a[j];
            w[3 + j] += f[i] * (moment[j] - drag * a[j]);
        }
    }
}

/* The sum of x[0..n-1] in pairs, so that n equal terms of a power of two
 * sum to n x[0] exactly. */
static double pairwise_sum(const double *x, int n)
{
    if (n == 1)
        return x[0];
    return pairwise_sum(x, n / 2) + pairwise_sum(x + n / 2, n - n / 2);
}

double mq_vehicle_full_thrust(const mq_vehicle *v)
{
    mq_vehicle x = *v;
    mq_vehicle_rotors(&x);
    double full[MQ_ROTORS_MAX] = { 0 };
    if (x.nrotors < 1 || x.nrotors > MQ_ROTORS_MAX)
        return 0;
    for (int i = 0; i < x.nrotors; i++) {
        const mq_rotor *r = &x.rotor[i];
        full[i] = r->k_f * r->w_max * r->w_max * r->axis[2];
    }
    return pairwise_sum(full, x.nrotors);
}
