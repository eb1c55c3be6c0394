/*
 * attitude.c - from a thrust vector to rotor-speed commands: the thrust
 * and attitude commands it implies, and the attitude loop with the inverse
 * mixer of the x quadrotor or the allocation of any rotors (DESIGN
 * section 5).
 */
#include <math.h>

#include "lanes.h"
#include "mavuq/multirotor.h"
#include "thrust_adapter.h"

void mq_thrust_to_attitude(const double f[3], double yaw, double *thrust, double att[3])
{
    double F = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    *thrust = F;
    att[0] = atan2(-f[1], f[2]);
    att[1] = F > 0 ? asin(f[0] / F) : 0;
    att[2] = yaw;
}

/* x wrapped into (-pi, pi]. Attitude errors are mostly well inside, where
 * the turn to take is 0 (x + 0.0 is what the formula gives there: x, and +0
 * for -0), without its division. */
static double wrap_angle(double x)
{
    if (fabs(x) <= 3)
        return x + 0.0;
    return x - 2 * MQ_PI * ceil((x - MQ_PI) / (2 * MQ_PI));
}

/* The Euler angle errors e (phi, theta, psi) as a rotation in the body
 * frame at attitude alpha, in place: the body rates of Euler rates e of the
 * 1-2-3 sequence (the plant's kinematics inverted), Omega = (c psi c theta
 * phi' + s psi theta', -s psi c theta phi' + c psi theta', psi' + s theta
 * phi'). */
static void to_body(const double alpha[3], double e[3])
{
    double ct = cos(alpha[1]), st = sin(alpha[1]), cp = cos(alpha[2]), sp = sin(alpha[2]);
    double roll = e[0], pitch = e[1];
    e[0] = cp * ct * roll + sp * pitch;
    e[1] = -sp * ct * roll + cp * pitch;
    e[2] += st * roll;
}

/* The attitude loop's torques at state x: Omega x (J Omega), which
 * cancels the rigid body's own coupling, plus J (kp err - kd Omega). ref
 * NULL is the seed's loop, for a yaw held near 0: the Euler angle errors
 * taken as the body's (exact at yaw 0, level). With ref (a turning yaw) the
 * errors are turned into the body frame first, and the reference's rates
 * and accelerations fed forward: J (kp err - kd (Omega - rate) + accel). */
static void attitude_torques(const mq_vehicle *v, const mq_attitude_gains *k, const double *x,
                             const double att_cmd[3], const mq_rate_reference *ref, double T[3])
{
    const double *alpha = x + MQ_X_ALPHA, *W = x + MQ_X_OMEGA;
    double JW[3] = { v->J[0] * W[0], v->J[1] * W[1], v->J[2] * W[2] };
    double cross[3] = { W[1] * JW[2] - W[2] * JW[1], W[2] * JW[0] - W[0] * JW[2],
                        W[0] * JW[1] - W[1] * JW[0] };
    double err[3];
    for (int i = 0; i < 3; i++)
        err[i] = wrap_angle(att_cmd[i] - alpha[i]);
    if (!ref) {
        for (int i = 0; i < 3; i++)
            T[i] = cross[i] + v->J[i] * (k->kp[i] * err[i] - k->kd[i] * W[i]);
        return;
    }
    to_body(alpha, err);
    for (int i = 0; i < 3; i++)
        T[i] = cross[i] + v->J[i] * (k->kp[i] * err[i] - k->kd[i] * (W[i] - ref->rate[i]) +
                                     ref->accel[i]);
}

int mq_seed_attitude_control(const mq_vehicle *v, const mq_attitude_gains *k, const double *x,
                              double thrust, const double att_cmd[3],
                              const mq_rate_reference *ref, double wbar[4])
{
    double FT[4] = { thrust, 0, 0, 0 }, f[4];
    attitude_torques(v, k, x, att_cmd, ref, FT + 1);
    mq_mixer_inverse(v, FT, f);
    double fmax = v->k_f * v->w_max * v->w_max;
    int clamped = 0;
    for (int i = 0; i < 4; i++) {
        double fi = f[i] < 0 ? 0 : f[i] > fmax ? fmax : f[i];
        clamped |= fi != f[i];
        wbar[i] = sqrt(fi / v->k_f) / v->k_w;
    }
    return clamped ? MQ_ALLOCATION_CLAMPED : 0;
}

void mq_attitude_control(const mq_vehicle *v, const mq_attitude_gains *k, const double *x,
                         double thrust, const double att_cmd[3], double wbar[4])
{
    mq_seed_attitude_control(v, k, x, thrust, att_cmd, NULL, wbar);
}

int mq_attitude_control_rotors(const mq_allocation *a, const mq_attitude_gains *k,
                               const double *x, double thrust, const double att_cmd[3],
                               double *wbar)
{
    return mq_rotor_attitude_control(a, k, x, thrust, att_cmd, NULL, wbar);
}

int mq_rotor_attitude_control(const mq_allocation *a, const mq_attitude_gains *k,
                              const double *x, double thrust, const double att_cmd[3],
                              const mq_rate_reference *ref, double *wbar)
{
    const mq_vehicle *v = mq_allocation_vehicle(a);
    double w[6] = { 0, 0, thrust, 0, 0, 0 }, f[MQ_ROTORS_MAX];
    attitude_torques(v, k, x, att_cmd, ref, w + 3);
    int stages = mq_allocate(a, w, f);
    for (int i = 0; i < v->nrotors; i++)
        wbar[i] = sqrt(f[i] / v->rotor[i].k_f) / v->k_w;
    return stages;
}

void mq_seed_attitude_lanes_make(const mq_vehicle *const *v, const mq_attitude_gains *const *k,
                                 mq_seed_attitude_lanes *out)
{
    for (int l = 0; l < MQ_BATCH; l++) {
        for (int i = 0; i < 3; i++) {
            out->J[i][l] = v[l]->J[i];
            out->kp[i][l] = k[l]->kp[i];
            out->kd[i][l] = k[l]->kd[i];
        }
        /* mq_mixer_inverse's divisors and the clamp's bound, as they compute them */
        out->four_a[l] = 4 * (v[l]->arm / sqrt(2.0));
        out->four_c[l] = 4 * (v[l]->k_tau / v[l]->k_f);
        out->fmax[l] = v[l]->k_f * v[l]->w_max * v[l]->w_max;
        out->k_f[l] = v[l]->k_f;
        out->k_w[l] = v[l]->k_w;
    }
}


/* mq_seed_attitude_control_batch, built for AVX2 and the baseline (static:
 * a clone's resolver is then no symbol the library exports). */
__attribute__((target_clones("avx2", "default")))
static void seed_attitude_lanes(const mq_seed_attitude_lanes *c, const double *x,
                                const double *thrust, const double *att, double *wbar,
                                int *stage)
{
    const lanes_v *X = (const lanes_v *)x, *alpha = X + MQ_X_ALPHA, *W = X + MQ_X_OMEGA;
    const lanes_v *cmd = (const lanes_v *)att;
    lanes_v JW[3], T[3];
    for (int i = 0; i < 3; i++)
        JW[i] = c->J[i] * W[i];
    lanes_v cross[3] = { W[1] * JW[2] - W[2] * JW[1], W[2] * JW[0] - W[0] * JW[2],
                         W[0] * JW[1] - W[1] * JW[0] };
    for (int i = 0; i < 3; i++) {
        lanes_v d = cmd[i] - alpha[i], err = d + 0.0;
        for (int l = 0; l < MQ_BATCH; l++)
            if (!(fabs(d[l]) <= 3))
                err[l] = wrap_angle(d[l]);
        T[i] = cross[i] + c->J[i] * (c->kp[i] * err - c->kd[i] * W[i]);
    }
    lanes_v F = *(const lanes_v *)thrust / 4, Xa = T[0] / c->four_a, Ya = T[1] / c->four_a;
    lanes_v Za = T[2] / c->four_c;
    lanes_v f[4] = { F + Xa - Ya + Za, F - Xa - Ya - Za, F - Xa + Ya + Za, F + Xa + Ya - Za };
    lanes_v *out = (lanes_v *)wbar, zero = { 0 };
    lanes_mask clamped = { 0 };
    for (int r = 0; r < 4; r++) {
        lanes_v fi = LANES_PICK(f[r] < 0, zero, LANES_PICK(f[r] > c->fmax, c->fmax, f[r]));
        lanes_v q = fi / c->k_f;
        clamped |= fi != f[r];
        lanes_v root;
        for (int l = 0; l < MQ_BATCH; l++)
            root[l] = sqrt(q[l]);
        out[r] = root / c->k_w;
    }
    for (int l = 0; l < MQ_BATCH; l++)
        stage[l] = clamped[l] ? MQ_ALLOCATION_CLAMPED : 0;
}

void mq_seed_attitude_control_batch(const mq_seed_attitude_lanes *c, const double *x,
                                    const double *thrust, const double *att, double *wbar,
                                    int *stage)
{
    seed_attitude_lanes(c, x, thrust, att, wbar, stage);
}
