/*
 * rotorcraft_batch.c - rotorcraft.c's derivative for MQ_BATCH instances at
 * once (the plant ops batch_new, batch_free and deriv_batch), each lane
 * through the very operations of rc_deriv in their order, so that a lane
 * is bit for bit its instance alone: the same polynomial sin and cos of
 * the attitude (libm's beyond pi/4, lane by lane), no fused multiply-add.
 *
 * The lanes are GCC vector types of MQ_BATCH doubles, which the compiler
 * maps on the machine's registers. deriv_batch is built twice (GCC's
 * target_clones): for AVX2, four doubles a register, and for the baseline
 * x86-64 (SSE2, two), and the loader picks the one the running processor
 * has. AVX2's clone does not enable FMA, and the sources are built with
 * -ffp-contract=off, so neither clone fuses what rc_deriv does not.
 *
 * Lanes batch when they share what decides rc_deriv's branches: the
 * number of rotors, the seed's x arithmetic or the general one, tilt,
 * ideal rotors, aerodynamics, the fault's kind and rotor. Their numbers
 * (mass, inertia, rotor constants, fault onset ...) are free.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rotorcraft.h"


typedef double vd __attribute__((vector_size(MQ_BATCH * sizeof(double))));
typedef long long vm __attribute__((vector_size(MQ_BATCH * sizeof(long long))));
/* A value of every lane read and written in place in the host's
 * structures of arrays (aligned as doubles are, aliasing them). */
typedef double vu __attribute__((vector_size(MQ_BATCH * sizeof(double)), aligned(8), may_alias));

/* The lanes' constants, each a vector of its lanes' values. */
typedef struct {
    int n, legacy_x, tilted, ideal_rotors, aero, fault, fault_rotor;
    vd inv_mass, inv_J[3], J[3], g, inv_tau, k_w, w_max, k_f;
    vd mixer_a, mixer_c;              /* the seed's mixer: l / sqrt 2, k_tau / k_f */
    vd gyro_inertia;
    vd column[MQ_ROTORS_MAX][6];
    vd gyro_spin[MQ_ROTORS_MAX];      /* I_r spin_i */
    vd axis[MQ_ROTORS_MAX][3];
    vd rotor_drag, flapping_height, body_drag;
    vd fault_keep, fault_time;
} lanes;

/* a in every lane (a - 0 is a, -0 included). Macros, not functions, so
 * that no vector crosses a call. */
#define SPLAT(a) ((a) - (vd){ 0 })
/* Where mask m is set, a; elsewhere b. */
#define PICK(m, a, b) ((vd)(((vm)(a) & (m)) | ((vm)(b) & ~(m))))

/* rc_sincos, lane by lane, but for the lanes `beyond` the reduction
 * (inlined, always: built once for the baseline and called from the AVX2
 * clone, it would run there without AVX2). */
__attribute__((always_inline))
static inline void angle_sincos(const vu *angle, vd *s, vd *c, vm *beyond)
{
    vd a = *angle, magnitude = (vd)((vm)a & ~(vm)SPLAT(-0.0));
    vm far = ~(magnitude <= MQ_PI / 4), huge = ~(magnitude <= RC_SINCOS_REDUCED);
    /* k + RC_ROUNDER holds k in its low bits, two's complement (0 where
     * not far): k's quadrant is theirs */
    vd shifted = PICK(far, a * RC_TWO_OVER_PI + RC_ROUNDER, SPLAT(RC_ROUNDER));
    vd k = shifted - RC_ROUNDER;
    vd r = a - k * RC_HALF_PI_1 - k * RC_HALF_PI_2 - k * RC_HALF_PI_3, z = r * r;
    vd sr = r + r * z * RC_SIN_POLY(z), cr = 1 + z * (-0.5 + z * RC_COS_POLY(z));
    vm q = (vm)shifted & 3;
    vm odd = (q & 1) != 0, negative_sin = (q & 2) != 0, negative_cos = ((q + 1) & 2) != 0;
    vd sq = PICK(odd, cr, sr), cq = PICK(odd, sr, cr);
    *s = PICK(negative_sin, -sq, sq);
    *c = PICK(negative_cos, -cq, cq);
    *beyond = huge;
}

/* libm's sin and cos of the lanes of a beyond the reduction (rare: no
 * branch of it among the polynomials' operations). */
static void sincos_beyond(const vu *a, const vm *beyond, vd *s, vd *c)
{
    for (int l = 0; l < MQ_BATCH; l++)
        if ((*beyond)[l]) {
            (*s)[l] = sin((*a)[l]);
            (*c)[l] = cos((*a)[l]);
        }
}

/* Whether rc_deriv takes its aerodynamic branch for q. */
static int has_aero(const rc_plant *q)
{
    return q->rotor_drag > 0 || q->body_drag > 0;
}

void *rc_batch_new(void *const *selves, int n)
{
    const rc_plant *first = selves[0];
    lanes *b;
    if (posix_memalign((void **)&b, sizeof(vd), sizeof *b) != 0)
        return NULL;
    memset(b, 0, sizeof *b);
    b->n = first->n;
    b->legacy_x = first->legacy_x;
    b->tilted = first->tilted;
    b->ideal_rotors = first->ideal_rotors;
    b->aero = has_aero(first);
    b->fault = first->fault;
    b->fault_rotor = first->fault_rotor;
    for (int l = 0; l < MQ_BATCH; l++) {
        const rc_plant *q = selves[l < n ? l : 0]; /* lanes past n: copies of the first */
        if (q->n != b->n || q->legacy_x != b->legacy_x || q->tilted != b->tilted ||
            q->ideal_rotors != b->ideal_rotors || has_aero(q) != b->aero ||
            q->fault != b->fault || q->fault_rotor != b->fault_rotor) {
            free(b);
            return NULL;
        }
        const mq_vehicle *v = &q->veh;
        b->inv_mass[l] = q->inv_mass;
        for (int i = 0; i < 3; i++) {
            b->inv_J[i][l] = q->inv_J[i];
            b->J[i][l] = v->J[i];
        }
        b->g[l] = v->g;
        b->inv_tau[l] = q->inv_tau;
        b->k_w[l] = v->k_w;
        b->w_max[l] = v->w_max;
        b->k_f[l] = v->k_f;
        b->mixer_a[l] = v->arm / sqrt(2.0);
        b->mixer_c[l] = v->k_tau / v->k_f;
        b->gyro_inertia[l] = q->gyro_inertia;
        for (int i = 0; i < b->n; i++) {
            for (int j = 0; j < 6; j++)
                b->column[i][j][l] = q->column[i][j];
            b->gyro_spin[i][l] = q->gyro_inertia * v->rotor[i].spin;
            for (int j = 0; j < 3; j++)
                b->axis[i][j][l] = v->rotor[i].axis[j];
        }
        b->rotor_drag[l] = q->rotor_drag;
        b->flapping_height[l] = q->flapping_height;
        b->body_drag[l] = q->body_drag;
        b->fault_keep[l] = q->fault_keep;
        b->fault_time[l] = q->fault_time;
    }
    return b;
}

void rc_batch_free(void *batch)
{
    free(batch);
}

/* rc_deriv's rotor_thrusts: speeds w, thrusts f, the speeds' derivatives
 * into dx. */
__attribute__((always_inline))
static inline void rotor_thrusts(const lanes *b, double t, const vu *x, const vu *u, vd *w,
                                 vd *f, vu *dx)
{
    vm faulty = SPLAT(t) >= b->fault_time;
    for (int i = 0; i < b->n; i++) {
        vd ui = u[i];
        vd target = b->k_w * PICK(ui < 0, SPLAT(0), PICK(ui > b->w_max, b->w_max, ui));
        w[i] = b->ideal_rotors ? target : (vd)x[12 + i];
        f[i] = b->k_f * w[i] * w[i];
        vd rate = b->ideal_rotors ? SPLAT(0) : (target - w[i]) * b->inv_tau;
        if (i == b->fault_rotor && b->fault == FAULT_LOSS)
            f[i] = PICK(faulty, f[i] * b->fault_keep, f[i]);
        else if (i == b->fault_rotor && b->fault == FAULT_STUCK)
            rate = PICK(faulty, SPLAT(0), rate);
        dx[12 + i] = rate;
    }
}

/* rc_deriv_batch, built for AVX2 and the baseline (static: a clone's
 * resolver is then no symbol the library exports). */
__attribute__((target_clones("avx2", "default")))
static void deriv_lanes(void *batch, double t, const double *x, const double *u,
                        const mq_wrench_batch *d, double *dx)
{
    const lanes *b = batch;
    const vu *X = (const vu *)x, *vel = X + 3, *W = X + 9;
    vu *D = (vu *)dx;

    vd w[MQ_ROTORS_MAX], f[MQ_ROTORS_MAX], Fb[3] = { SPLAT(0), SPLAT(0), SPLAT(0) }, T[3], G[3];
    rotor_thrusts(b, t, X, (const vu *)u, w, f, D);
    if (b->legacy_x) {
        Fb[2] = f[0] + f[1] + f[2] + f[3];
        T[0] = b->mixer_a * (f[0] - f[1] - f[2] + f[3]);
        T[1] = b->mixer_a * (-f[0] - f[1] + f[2] + f[3]);
        T[2] = b->mixer_c * (f[0] - f[1] + f[2] - f[3]);
        vd gyro = b->gyro_inertia * (-w[0] + w[1] - w[2] + w[3]);
        G[0] = gyro * W[1];
        G[1] = -(gyro * W[0]);
        G[2] = SPLAT(-0.0);
    } else {
        vd wrench[6], h[3];
        for (int j = 0; j < 6; j++)
            wrench[j] = SPLAT(0);
        for (int j = 0; j < 3; j++)
            h[j] = SPLAT(0);
        for (int i = 0; i < b->n; i++) {
            for (int j = 0; j < 6; j++)
                wrench[j] += f[i] * b->column[i][j];
            for (int j = 0; j < 3; j++)
                h[j] += b->gyro_spin[i] * w[i] * b->axis[i][j];
        }
        for (int j = 0; j < 3; j++) {
            Fb[j] = wrench[j];
            T[j] = wrench[3 + j];
        }
        G[0] = h[1] * W[2] - h[2] * W[1];
        G[1] = h[2] * W[0] - h[0] * W[2];
        G[2] = h[0] * W[1] - h[1] * W[0];
    }

    vd sph, cph, sth, cth, sps, cps;
    vm beyond[3];
    angle_sincos(&X[6], &sph, &cph, &beyond[0]);
    angle_sincos(&X[7], &sth, &cth, &beyond[1]);
    angle_sincos(&X[8], &sps, &cps, &beyond[2]);
    vm far = beyond[0] | beyond[1] | beyond[2];
    long long any = 0;
    for (int l = 0; l < MQ_BATCH; l++)
        any |= far[l];
    if (any) {
        sincos_beyond(&X[6], &beyond[0], &sph, &cph);
        sincos_beyond(&X[7], &beyond[1], &sth, &cth);
        sincos_beyond(&X[8], &beyond[2], &sps, &cps);
    }
    vd a = (cps * W[0] - sps * W[1]) / cth;
    D[6] = a;
    D[7] = sps * W[0] + cps * W[1];
    D[8] = W[2] - sth * a;

    vd JW[3] = { b->J[0] * W[0], b->J[1] * W[1], b->J[2] * W[2] };
    const vu *torque = (const vu *)d->torque, *force = (const vu *)d->force;
    const vu *wind = (const vu *)d->wind;
    D[9] = (JW[1] * W[2] - JW[2] * W[1] + G[0] + T[0] + torque[0]) * b->inv_J[0];
    D[10] = (JW[2] * W[0] - JW[0] * W[2] + G[1] + T[1] + torque[1]) * b->inv_J[1];
    D[11] = (JW[0] * W[1] - JW[1] * W[0] + G[2] + T[2] + torque[2]) * b->inv_J[2];

    vd Fm = Fb[2] * b->inv_mass;
    D[0] = vel[0];
    D[1] = vel[1];
    D[2] = vel[2];
    D[3] = Fm * sth + force[0] * b->inv_mass;
    D[4] = -Fm * sph * cth + force[1] * b->inv_mass;
    D[5] = Fm * cph * cth - b->g + force[2] * b->inv_mass;

    if (b->tilted || b->aero) {
        const vd R[9] = {
            cth * cps, -cth * sps, sth,
            sph * sth * cps + cph * sps, -sph * sth * sps + cph * cps, -sph * cth,
            -cph * sth * cps + sph * sps, cph * sth * sps + sph * cps, cph * cth,
        };
        for (int i = 0; b->tilted && i < 3; i++)
            D[3 + i] += (R[3 * i] * Fb[0] + R[3 * i + 1] * Fb[1]) * b->inv_mass;
        if (b->aero) {
            vd va[3] = { X[3] - wind[0], X[4] - wind[1], X[5] - wind[2] };
            vd sq = va[0] * va[0] + va[1] * va[1] + va[2] * va[2], speed;
            for (int l = 0; l < MQ_BATCH; l++)
                speed[l] = sqrt(sq[l]);
            vd bx = R[0] * va[0] + R[3] * va[1] + R[6] * va[2];
            vd by = R[1] * va[0] + R[4] * va[1] + R[7] * va[2];
            vd fb[2] = { -b->rotor_drag * Fb[2] * bx, -b->rotor_drag * Fb[2] * by };
            vd Ta[3] = { -b->flapping_height * fb[1], b->flapping_height * fb[0], SPLAT(0) };
            for (int i = 0; i < 3; i++) {
                vd Fa = R[3 * i] * fb[0] + R[3 * i + 1] * fb[1] - b->body_drag * speed * va[i];
                D[3 + i] += Fa * b->inv_mass;
                D[9 + i] += Ta[i] * b->inv_J[i];
            }
        }
    }
}

void rc_deriv_batch(void *batch, double t, const double *x, const double *u,
                    const mq_wrench_batch *d, double *dx)
{
    deriv_lanes(batch, t, x, u, d, dx);
}
