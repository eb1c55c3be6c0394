/*
 * rotorcraft.c - the dynamics every multirotor plant shares (DESIGN
 * section 4): first-order rotors with an optional fault, the rotors'
 * wrench, Euler 1-2-3 kinematics, rigid-body rotation with the rotors'
 * gyroscopic term, translation under the rotors' force, and the optional
 * aerodynamics (rotor drag and blade flapping after Mahony, Kumar and
 * Corke, "Multirotor aerial vehicles", IEEE Robotics & Automation Magazine
 * 19(3), 2012, and quadratic body drag).
 *
 * The seed's "x" quadrotor keeps the seed's arithmetic: the mixer (Eqs.
 * 4-6) and its gyroscopic term I_r (Omega x e3) sum (-1)^i omega_i, whose
 * sign, read with the mixer's yaw torques, reverses the rotors' angular
 * momentum. Every other layout takes its wrench from the rotors' geometry
 * (host service rotor_wrench) and the gyroscopic torque h x Omega of the
 * rotors' angular momentum h = I_r sum spin_i omega_i a_i, the spin the
 * one of the reaction torques.
 */
#include <math.h>
#include <stdlib.h>

#include "rotorcraft.h"

const mq_channel rc_states[12 + MQ_ROTORS_MAX] = {
    { "rx", "m", MQ_ROLE_POSITION, 0 },           { "ry", "m", MQ_ROLE_POSITION, 1 },
    { "rz", "m", MQ_ROLE_POSITION, 2 },           { "vx", "m/s", MQ_ROLE_VELOCITY, 0 },
    { "vy", "m/s", MQ_ROLE_VELOCITY, 1 },         { "vz", "m/s", MQ_ROLE_VELOCITY, 2 },
    { "phi", "rad", MQ_ROLE_ATTITUDE, 0 },        { "theta", "rad", MQ_ROLE_ATTITUDE, 1 },
    { "psi", "rad", MQ_ROLE_ATTITUDE, 2 },        { "Omega_x", "rad/s", MQ_ROLE_BODY_RATE, 0 },
    { "Omega_y", "rad/s", MQ_ROLE_BODY_RATE, 1 }, { "Omega_z", "rad/s", MQ_ROLE_BODY_RATE, 2 },
    { "omega1", "rad/s", MQ_ROLE_ROTOR_SPEED, 0 }, { "omega2", "rad/s", MQ_ROLE_ROTOR_SPEED, 1 },
    { "omega3", "rad/s", MQ_ROLE_ROTOR_SPEED, 2 }, { "omega4", "rad/s", MQ_ROLE_ROTOR_SPEED, 3 },
    { "omega5", "rad/s", MQ_ROLE_ROTOR_SPEED, 4 }, { "omega6", "rad/s", MQ_ROLE_ROTOR_SPEED, 5 },
    { "omega7", "rad/s", MQ_ROLE_ROTOR_SPEED, 6 }, { "omega8", "rad/s", MQ_ROLE_ROTOR_SPEED, 7 },
};
const mq_channel rc_inputs[MQ_ROTORS_MAX] = {
    { "omega_cmd1", "rad/s", MQ_ROLE_ROTOR_COMMAND, 0 },
    { "omega_cmd2", "rad/s", MQ_ROLE_ROTOR_COMMAND, 1 },
    { "omega_cmd3", "rad/s", MQ_ROLE_ROTOR_COMMAND, 2 },
    { "omega_cmd4", "rad/s", MQ_ROLE_ROTOR_COMMAND, 3 },
    { "omega_cmd5", "rad/s", MQ_ROLE_ROTOR_COMMAND, 4 },
    { "omega_cmd6", "rad/s", MQ_ROLE_ROTOR_COMMAND, 5 },
    { "omega_cmd7", "rad/s", MQ_ROLE_ROTOR_COMMAND, 6 },
    { "omega_cmd8", "rad/s", MQ_ROLE_ROTOR_COMMAND, 7 },
};


/* cos and sin of deg degrees, exact at the multiples of 90. */
static void cos_sin_deg(double deg, double *c, double *s)
{
    double quarter = deg / 90;
    if (quarter == floor(quarter)) {
        static const double cs[4][2] = { { 1, 0 }, { 0, 1 }, { -1, 0 }, { 0, -1 } };
        int k = (int)(fmod(fmod(quarter, 4) + 4, 4));
        *c = cs[k][0];
        *s = cs[k][1];
        return;
    }
    *c = cos(deg * MQ_PI / 180);
    *s = sin(deg * MQ_PI / 180);
}

void rc_ring(int n, double arm, double first, double step, const int *spins, mq_rotor *rotors)
{
    for (int i = 0; i < n; i++) {
        double c, s;
        cos_sin_deg(first + i * step, &c, &s);
        mq_rotor r = { { arm * c, arm * s, 0 }, { 0, 0, 1 }, spins[i], 0, 0, 0, 0 };
        rotors[i] = r;
    }
}

/* The hover trim of q's vehicle into speeds: its allocation of the weight.
 * 0, or -1 with err when the rotors cannot hover. */
static int hover_speeds(const rc_plant *q, double *speeds, char *err, size_t errlen)
{
    const mq_vehicle *v = &q->veh;
    if (q->legacy_x) { /* the seed's: the four rotors' thrust k_f w^2 carries the weight */
        double hover = sqrt(v->mass * v->g / (4 * v->k_f));
        for (int i = 0; i < 4; i++)
            speeds[i] = hover;
        return 0;
    }
    mq_allocation *a = q->host->allocation_new(v, err, errlen);
    if (!a)
        return -1;
    double w[6] = { 0, 0, v->mass * v->g, 0, 0, 0 }, f[MQ_ROTORS_MAX];
    q->host->allocate(a, w, f);
    q->host->allocation_free(a);
    for (int i = 0; i < q->n; i++)
        speeds[i] = sqrt(f[i] / v->rotor[i].k_f);
    return 0;
}

void *rc_create(int n, const mq_value *p, rc_layout_fn layout, int legacy_x, const mq_env *env,
                char *err, size_t errlen)
{
    double theta = p[RC_ATTITUDE].v[1];
    if (fabs(theta) >= 90) {
        env->host->error(err, errlen, "attitude[2]: expected a pitch angle in (-90, 90) deg, "
                         "got %g", theta);
        return NULL;
    }
    if (p[RC_FAULT].v[0] == FAULT_STUCK && p[RC_ROTORS].v[0] == 1) {
        env->host->error(err, errlen, "fault: expected none or loss with rotors = \"ideal\" "
                         "(an ideal rotor has no speed of its own to hold), got stuck");
        return NULL;
    }
    rc_plant *q = calloc(1, sizeof *q);
    if (!q) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    q->host = env->host;
    q->n = n;
    q->legacy_x = legacy_x;
    mq_vehicle *v = &q->veh;
    v->mass = p[RC_MASS].v[0];
    v->g = p[RC_G].v[0];
    v->arm = p[RC_ARM].v[0];
    for (int i = 0; i < 3; i++) {
        v->J[i] = p[RC_INERTIA].v[i];
        q->inv_J[i] = 1 / v->J[i];
    }
    v->rotor_inertia = p[RC_ROTOR_INERTIA].v[0];
    v->k_f = p[RC_KF].v[0];
    v->k_tau = p[RC_KTAU].v[0];
    v->tau = p[RC_TAU].v[0];
    v->k_w = p[RC_KW].v[0];
    v->w_max = p[RC_WMAX].v[0];
    v->nrotors = n;
    layout((int)p[RC_LAYOUT].v[0], v->arm, p, v->rotor);
    for (int i = 0; i < n; i++) {
        mq_rotor *r = &v->rotor[i];
        r->k_f = v->k_f;
        r->k_tau = v->k_tau;
        r->tau = v->tau;
        r->w_max = v->w_max;
        q->tilted |= r->axis[0] != 0 || r->axis[1] != 0;
    }
    for (int i = 0; i < n; i++) {
        double unit[MQ_ROTORS_MAX] = { 0 };
        unit[i] = 1;
        env->host->rotor_wrench(v, unit, q->column[i]);
    }
    q->inv_mass = 1 / v->mass;
    q->inv_tau = 1 / v->tau;
    q->gyro_inertia = p[RC_GYRO].v[0] == 0 ? v->rotor_inertia : 0;
    q->ideal_rotors = p[RC_ROTORS].v[0] == 1;
    q->rotor_drag = p[RC_ROTOR_DRAG].v[0];
    q->flapping_height = p[RC_FLAPPING_HEIGHT].v[0];
    q->body_drag = p[RC_BODY_DRAG].v[0];
    q->fault = (int)p[RC_FAULT].v[0];
    q->fault_rotor = (int)p[RC_FAULT_ROTOR].v[0] - 1;
    q->fault_keep = 1 - p[RC_FAULT_SEVERITY].v[0];
    q->fault_time = p[RC_FAULT_TIME].v[0];
    const double deg = MQ_PI / 180;
    for (int i = 0; i < 3; i++) {
        q->x0[i] = p[RC_POSITION].v[i];
        q->x0[3 + i] = p[RC_VELOCITY].v[i];
        q->x0[6 + i] = p[RC_ATTITUDE].v[i] * deg;
        q->x0[9 + i] = p[RC_BODY_RATES].v[i];
    }
    const double *given = p[RC_ROTOR_SPEEDS].v;
    double hover[MQ_ROTORS_MAX];
    int trim = 0;
    for (int i = 0; i < n; i++)
        trim |= given[i] < 0;
    if (trim && hover_speeds(q, hover, err, errlen) != 0) {
        free(q);
        return NULL;
    }
    for (int i = 0; i < n; i++)
        q->x0[12 + i] = given[i] < 0 ? hover[i] : given[i];
    return q;
}

void rc_destroy(void *self)
{
    free(self);
}

void rc_initial_state(void *self, double *x)
{
    const rc_plant *q = self;
    for (int i = 0; i < 12 + q->n; i++)
        x[i] = q->x0[i];
}

void rc_vehicle(void *self, mq_vehicle *out)
{
    *out = ((const rc_plant *)self)->veh;
}

/* The aerodynamic force F (ground frame) and torque T (body frame) on q at
 * state x with total thrust `thrust` in the wind. R is R_GB, row-major. */
static void aerodynamics(const rc_plant *q, const double *x, const double R[9], double thrust,
                         const double wind[3], double F[3], double T[3])
{
    double va[3] = { x[3] - wind[0], x[4] - wind[1], x[5] - wind[2] };
    double speed = sqrt(va[0] * va[0] + va[1] * va[1] + va[2] * va[2]);
    /* rotor drag in the body frame: the airspeed's part in the rotor plane */
    double bx = R[0] * va[0] + R[3] * va[1] + R[6] * va[2];
    double by = R[1] * va[0] + R[4] * va[1] + R[7] * va[2];
    double fb[2] = { -q->rotor_drag * thrust * bx, -q->rotor_drag * thrust * by };
    for (int i = 0; i < 3; i++)
        F[i] = R[3 * i] * fb[0] + R[3 * i + 1] * fb[1] - q->body_drag * speed * va[i];
    T[0] = -q->flapping_height * fb[1];
    T[1] = q->flapping_height * fb[0];
    T[2] = 0;
}

void rc_sincos(double a, double *s, double *c)
{
    double k = 0, r = a;
    if (!(fabs(a) <= MQ_PI / 4)) {
        if (!(fabs(a) <= RC_SINCOS_REDUCED)) { /* beyond, or not a number */
            *s = sin(a);
            *c = cos(a);
            return;
        }
        k = a * RC_TWO_OVER_PI + RC_ROUNDER - RC_ROUNDER;
        r = a - k * RC_HALF_PI_1 - k * RC_HALF_PI_2 - k * RC_HALF_PI_3;
    }
    double z = r * r;
    double ps = RC_SIN_POLY(z), pc = RC_COS_POLY(z);
    double sr = r + r * z * ps, cr = 1 + z * (-0.5 + z * pc);
    long long q = (long long)k & 3;
    double sq = q & 1 ? cr : sr, cq = q & 1 ? sr : cr;
    *s = q & 2 ? -sq : sq;
    *c = (q + 1) & 2 ? -cq : cq;
}

/* The rotors at time t: speeds w (the state, or the commanded ones when
 * ideal), their derivatives into dx, thrusts f with the fault applied. */
static void rotor_thrusts(const rc_plant *q, double t, const double *x, const double *u,
                          double *w, double *f, double *dx)
{
    const mq_vehicle *v = &q->veh;
    int faulty = q->fault != FAULT_NONE && t >= q->fault_time ? q->fault_rotor : -1;
    for (int i = 0; i < q->n; i++) {
        double target = v->k_w * (u[i] < 0 ? 0 : u[i] > v->w_max ? v->w_max : u[i]);
        w[i] = q->ideal_rotors ? target : x[12 + i];
        f[i] = v->k_f * w[i] * w[i];
        dx[12 + i] = q->ideal_rotors ? 0 : (target - w[i]) * q->inv_tau;
        if (i != faulty)
            continue;
        if (q->fault == FAULT_LOSS)
            f[i] *= q->fault_keep;
        else
            dx[12 + i] = 0;
    }
}

void rc_deriv(void *self, double t, const double *x, const double *u, const mq_wrench *d,
              double *dx)
{
    const rc_plant *q = self;
    const mq_vehicle *v = &q->veh;
    const double *vel = x + 3, *W = x + 9;

    /* the rotors' body force Fb and torque T, and the gyroscopic torque G */
    double w[MQ_ROTORS_MAX], f[MQ_ROTORS_MAX], Fb[3] = { 0, 0, 0 }, T[3], G[3];
    rotor_thrusts(q, t, x, u, w, f, dx);
    if (q->legacy_x) {
        double FT[4];
        q->host->mixer_forward(v, f, FT);
        double gyro = q->gyro_inertia * (-w[0] + w[1] - w[2] + w[3]);
        Fb[2] = FT[0];
        T[0] = FT[1];
        T[1] = FT[2];
        T[2] = FT[3];
        G[0] = gyro * W[1];
        G[1] = -(gyro * W[0]);
        G[2] = -0.0; /* adds nothing, not even a sign to a zero */
    } else {
        double wrench[6] = { 0, 0, 0, 0, 0, 0 }, h[3] = { 0, 0, 0 };
        for (int i = 0; i < q->n; i++) {
            for (int j = 0; j < 6; j++)
                wrench[j] += f[i] * q->column[i][j];
            for (int j = 0; j < 3; j++)
                h[j] += q->gyro_inertia * v->rotor[i].spin * w[i] * v->rotor[i].axis[j];
        }
        for (int j = 0; j < 3; j++) {
            Fb[j] = wrench[j];
            T[j] = wrench[3 + j];
        }
        G[0] = h[1] * W[2] - h[2] * W[1];
        G[1] = h[2] * W[0] - h[0] * W[2];
        G[2] = h[0] * W[1] - h[1] * W[0];
    }

    /* kinematics (seed Eq. 8), the 1-2-3 sequence */
    double sph, cph, sth, cth, sps, cps;
    rc_sincos(x[6], &sph, &cph);
    rc_sincos(x[7], &sth, &cth);
    rc_sincos(x[8], &sps, &cps);
    double a = (cps * W[0] - sps * W[1]) / cth;
    dx[6] = a;
    dx[7] = sps * W[0] + cps * W[1];
    dx[8] = W[2] - sth * a;

    /* rotation (Eq. 9): J dW = (J W) x W + G + T */
    double JW[3] = { v->J[0] * W[0], v->J[1] * W[1], v->J[2] * W[2] };
    dx[9] = (JW[1] * W[2] - JW[2] * W[1] + G[0] + T[0] + d->torque[0]) * q->inv_J[0];
    dx[10] = (JW[2] * W[0] - JW[0] * W[2] + G[1] + T[1] + d->torque[1]) * q->inv_J[1];
    dx[11] = (JW[0] * W[1] - JW[1] * W[0] + G[2] + T[2] + d->torque[2]) * q->inv_J[2];

    /* translation (Eqs. 12-13), n = R_GB e3 = (s th, -s ph c th, c ph c th) */
    double Fm = Fb[2] * q->inv_mass;
    dx[0] = vel[0];
    dx[1] = vel[1];
    dx[2] = vel[2];
    dx[3] = Fm * sth + d->force[0] * q->inv_mass;
    dx[4] = -Fm * sph * cth + d->force[1] * q->inv_mass;
    dx[5] = Fm * cph * cth - v->g + d->force[2] * q->inv_mass;

    /* tilted rotors' force in the body's X-Y plane, and aerodynamics */
    int aero = q->rotor_drag > 0 || q->body_drag > 0;
    if (!q->tilted && !aero)
        return;
    /* R_GB = Rx(phi) Ry(theta) Rz(psi), whose third column is n above */
    const double R[9] = {
        cth * cps, -cth * sps, sth,
        sph * sth * cps + cph * sps, -sph * sth * sps + cph * cps, -sph * cth,
        -cph * sth * cps + sph * sps, cph * sth * sps + sph * cps, cph * cth,
    };
    for (int i = 0; q->tilted && i < 3; i++)
        dx[3 + i] += (R[3 * i] * Fb[0] + R[3 * i + 1] * Fb[1]) * q->inv_mass;
    if (aero) {
        double Fa[3], Ta[3];
        aerodynamics(q, x, R, Fb[2], d->wind, Fa, Ta);
        for (int i = 0; i < 3; i++) {
            dx[3 + i] += Fa[i] * q->inv_mass;
            dx[9 + i] += Ta[i] * q->inv_J[i];
        }
    }
}
