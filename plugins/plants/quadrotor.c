/*
 * quadrotor.c - the "x" quadrotor of the seed's section 2 (DESIGN section 4):
 * first-order rotors, the mixer, Euler 1-2-3 kinematics, rigid-body rotation
 * with the rotors' gyroscopic term, and translation under thrust along
 * n = R_GB e3 (the seed's Eq. 13 corrected). Defaults: AR Drone 2, seed
 * Table 1, with k_w = 1.
 *
 * State: r (3), v (3), alpha = (phi, theta, psi) (3), Omega (3), omega (4).
 * Commands: rotor speed commands, saturated to [0, w_max].
 *
 * Variants: `gyroscopic = "off"` drops the rotors' gyroscopic term;
 * `rotors = "ideal"` makes the rotor speeds follow k_w times the command at
 * once (the limit tau_rotor -> 0): thrust, torques and the gyroscopic term
 * then use the commanded speeds, and the rotor-speed states keep their
 * initial values.
 *
 * Aerodynamics (off by default, as in the seed), from the airspeed
 * v_a = v - wind, the wind coming from the disturbances:
 * - rotor drag and blade flapping, lumped as in Mahony, Kumar and Corke,
 *   "Multirotor aerial vehicles", IEEE Robotics & Automation Magazine 19(3),
 *   2012, section "Blade flapping and induced drag": a force in the rotor
 *   plane, F_B = -c T (I - e3 e3^T) v_a,B, proportional to the total thrust T
 *   and to the airspeed's part in that plane (body frame); it acts at the
 *   rotor hubs, flapping_height h above the centre of mass, so it also gives
 *   the torque h e3 x F_B. The rotors' own motion (Omega x hub position) is
 *   left out of their airspeed.
 * - quadratic body drag, F = -c_b |v_a| v_a (ground frame), c_b = rho C_D A / 2.
 */
#include <math.h>
#include <stdlib.h>

#include "mavuq/plugin.h"

enum {
    P_MASS, P_G, P_ARM, P_INERTIA, P_ROTOR_INERTIA, P_KF, P_KTAU, P_TAU, P_KW, P_WMAX,
    P_POSITION, P_VELOCITY, P_ATTITUDE, P_BODY_RATES, P_ROTOR_SPEEDS, P_GYRO, P_ROTORS,
    P_ROTOR_DRAG, P_FLAPPING_HEIGHT, P_BODY_DRAG, P_COUNT
};

#define POS MQ_MIN_OPEN
static const double ardrone2_inertia[3] = { 2.238e-3, 2.986e-3, 4.804e-3 };

static const mq_param params[P_COUNT] = {
    { "mass", MQ_NUMBER, 1, 0.429, NULL, 0, 0, 1e4, POS, "kg", NULL, "vehicle mass m" },
    { "g", MQ_NUMBER, 1, 9.80665, NULL, 0, 0, 100, 0, "m/s^2", NULL,
      "gravitational acceleration" },
    { "arm_length", MQ_NUMBER, 1, 0.1785, NULL, 0, 0, 100, POS, "m", NULL,
      "arm length l, centre of mass to rotor axis" },
    { "inertia", MQ_VECTOR, 3, 0, ardrone2_inertia, 0, 0, 1e6, POS, "kg m^2", NULL,
      "principal moments of inertia Jx, Jy, Jz" },
    { "rotor_inertia", MQ_NUMBER, 1, 2.030e-5, NULL, 0, 0, 1e3, 0, "kg m^2", NULL,
      "moment of inertia I_r of each rotor about its axis" },
    { "k_f", MQ_NUMBER, 1, 8.050e-6, NULL, 0, 0, 1e3, POS, "N/(rad/s)^2", NULL,
      "rotor thrust coefficient, f = k_f w^2" },
    { "k_tau", MQ_NUMBER, 1, 2.423e-7, NULL, 0, 0, 1e3, POS, "N m/(rad/s)^2", NULL,
      "rotor drag-torque coefficient, tau = k_tau w^2" },
    { "tau_rotor", MQ_NUMBER, 1, 4.718e-3, NULL, 0, 0, 100, POS, "s", NULL,
      "rotor time constant tau_w" },
    { "k_w", MQ_NUMBER, 1, 1, NULL, 0, 0, 100, POS, "", NULL,
      "rotor speed gain k_w: steady speed = k_w * command" },
    { "w_max", MQ_NUMBER, 1, 1047, NULL, 0, 0, 1e6, POS, "rad/s", NULL,
      "largest rotor speed command; commands are saturated to [0, w_max]" },
    { "position", MQ_VECTOR, 3, 0, NULL, 0, -1e6, 1e6, 0, "m", NULL,
      "initial position r (ground frame, Z up)" },
    { "velocity", MQ_VECTOR, 3, 0, NULL, 0, -1e4, 1e4, 0, "m/s", NULL,
      "initial velocity v (ground frame)" },
    { "attitude", MQ_VECTOR, 3, 0, NULL, 0, -180, 180, 0, "deg", NULL,
      "initial Euler 1-2-3 angles phi, theta, psi (|theta| < 90)" },
    { "body_rates", MQ_VECTOR, 3, 0, NULL, 0, -1e4, 1e4, 0, "rad/s", NULL,
      "initial body angular velocity Omega" },
    { "rotor_speeds", MQ_VECTOR, 4, -1, NULL, 0, -1, 1e6, 0, "rad/s", NULL,
      "initial rotor speeds omega_1..4; -1 (or any negative value): the hover speed "
      "sqrt(m g / (4 k_f)) of this vehicle's own mass and k_f" },
    { "gyroscopic", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "on|off",
      "the rotors' gyroscopic term I_r (Omega x e3) sum (-1)^i omega_i in the rotation" },
    { "rotors", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "first_order|ideal",
      "rotor dynamics: first-order lag tau_rotor, or ideal (speed = k_w * command at once)" },
    { "rotor_drag", MQ_NUMBER, 1, 0, NULL, 0, 0, 100, 0, "s/m", NULL,
      "rotor drag and blade flapping c: F_B = -c T (I - e3 e3^T) v_a,B (Mahony, Kumar, Corke "
      "2012); 0: none" },
    { "flapping_height", MQ_NUMBER, 1, 0, NULL, 0, -10, 10, 0, "m", NULL,
      "height h of the rotor plane above the centre of mass; rotor drag gives the torque "
      "h e3 x F_B" },
    { "body_drag", MQ_NUMBER, 1, 0, NULL, 0, 0, 1e3, 0, "kg/m", NULL,
      "quadratic body drag c_b = rho C_D A / 2: F = -c_b |v_a| v_a (ground frame); 0: none" },
};

/* Assumed values for a 0.4 kg quadrotor (not measured on the AR Drone 2):
 * c T / m = c g = 0.49 1/s, a linear drag rate in the range reported for
 * small quadrotors; rotors 5 cm above the centre of mass; c_b for
 * rho = 1.225 kg/m^3, C_D = 1, A = 0.05 m^2. */
static const double aero_rotor_drag = 0.05, aero_height = 0.05, aero_body_drag = 0.03;
static const mq_preset_value aero_values[] = {
    { "rotor_drag", &aero_rotor_drag, 1 },
    { "flapping_height", &aero_height, 1 },
    { "body_drag", &aero_body_drag, 1 },
};

static const mq_preset presets[] = {
    { "ardrone2", "Parrot AR Drone 2 (seed Table 1); the defaults", NULL, 0 },
    { "ardrone2_aero", "the AR Drone 2 with assumed rotor drag, flapping height and body drag",
      aero_values, 3 },
};

static const mq_channel states[16] = {
    { "rx", "m", MQ_ROLE_POSITION, 0 },           { "ry", "m", MQ_ROLE_POSITION, 1 },
    { "rz", "m", MQ_ROLE_POSITION, 2 },           { "vx", "m/s", MQ_ROLE_VELOCITY, 0 },
    { "vy", "m/s", MQ_ROLE_VELOCITY, 1 },         { "vz", "m/s", MQ_ROLE_VELOCITY, 2 },
    { "phi", "rad", MQ_ROLE_ATTITUDE, 0 },        { "theta", "rad", MQ_ROLE_ATTITUDE, 1 },
    { "psi", "rad", MQ_ROLE_ATTITUDE, 2 },        { "Omega_x", "rad/s", MQ_ROLE_BODY_RATE, 0 },
    { "Omega_y", "rad/s", MQ_ROLE_BODY_RATE, 1 }, { "Omega_z", "rad/s", MQ_ROLE_BODY_RATE, 2 },
    { "omega1", "rad/s", MQ_ROLE_ROTOR_SPEED, 0 }, { "omega2", "rad/s", MQ_ROLE_ROTOR_SPEED, 1 },
    { "omega3", "rad/s", MQ_ROLE_ROTOR_SPEED, 2 }, { "omega4", "rad/s", MQ_ROLE_ROTOR_SPEED, 3 },
};
static const mq_channel inputs[4] = {
    { "omega_cmd1", "rad/s", MQ_ROLE_ROTOR_COMMAND, 0 },
    { "omega_cmd2", "rad/s", MQ_ROLE_ROTOR_COMMAND, 1 },
    { "omega_cmd3", "rad/s", MQ_ROLE_ROTOR_COMMAND, 2 },
    { "omega_cmd4", "rad/s", MQ_ROLE_ROTOR_COMMAND, 3 },
};

typedef struct {
    const mq_host *host;
    mq_vehicle veh;
    double inv_mass, inv_J[3], inv_tau;
    double gyro_inertia;  /* I_r, or 0 without the gyroscopic term */
    int ideal_rotors;
    double rotor_drag, flapping_height, body_drag;
    double x0[16];
} quadrotor;

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    double theta = p[P_ATTITUDE].v[1];
    if (fabs(theta) >= 90) {
        env->host->error(err, errlen, "attitude[2]: expected a pitch angle in (-90, 90) deg, "
                         "got %g", theta);
        return NULL;
    }
    quadrotor *q = calloc(1, sizeof *q);
    if (!q) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    q->host = env->host;
    mq_vehicle *v = &q->veh;
    v->mass = p[P_MASS].v[0];
    v->g = p[P_G].v[0];
    v->arm = p[P_ARM].v[0];
    for (int i = 0; i < 3; i++) {
        v->J[i] = p[P_INERTIA].v[i];
        q->inv_J[i] = 1 / v->J[i];
    }
    v->rotor_inertia = p[P_ROTOR_INERTIA].v[0];
    v->k_f = p[P_KF].v[0];
    v->k_tau = p[P_KTAU].v[0];
    v->tau = p[P_TAU].v[0];
    v->k_w = p[P_KW].v[0];
    v->w_max = p[P_WMAX].v[0];
    q->inv_mass = 1 / v->mass;
    q->inv_tau = 1 / v->tau;
    q->gyro_inertia = p[P_GYRO].v[0] == 0 ? v->rotor_inertia : 0;
    q->ideal_rotors = p[P_ROTORS].v[0] == 1;
    q->rotor_drag = p[P_ROTOR_DRAG].v[0];
    q->flapping_height = p[P_FLAPPING_HEIGHT].v[0];
    q->body_drag = p[P_BODY_DRAG].v[0];
    const double deg = MQ_PI / 180;
    for (int i = 0; i < 3; i++) {
        q->x0[i] = p[P_POSITION].v[i];
        q->x0[3 + i] = p[P_VELOCITY].v[i];
        q->x0[6 + i] = p[P_ATTITUDE].v[i] * deg;
        q->x0[9 + i] = p[P_BODY_RATES].v[i];
    }
    /* hover trim: the four rotors' thrust k_f w^2 carries the weight */
    double hover = sqrt(v->mass * v->g / (4 * v->k_f));
    for (int i = 0; i < 4; i++)
        q->x0[12 + i] = p[P_ROTOR_SPEEDS].v[i] < 0 ? hover : p[P_ROTOR_SPEEDS].v[i];
    return q;
}

static void initial_state(void *self, double *x)
{
    const quadrotor *q = self;
    for (int i = 0; i < 16; i++)
        x[i] = q->x0[i];
}

static void vehicle(void *self, mq_vehicle *out)
{
    *out = ((const quadrotor *)self)->veh;
}

/* The aerodynamic force F (ground frame) and torque T (body frame) on q at
 * state x with total thrust `thrust` in the wind. R is R_GB, row-major. */
static void aerodynamics(const quadrotor *q, const double *x, const double R[9], double thrust,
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

/* sin and cos of an attitude angle a: on |a| <= pi/4 their Taylor
 * polynomials to a^17 and a^16, whose next terms are below 1e-19, libm
 * beyond. */
static void angle_sincos(double a, double *s, double *c)
{
    if (!(fabs(a) <= MQ_PI / 4)) {
        *s = sin(a);
        *c = cos(a);
        return;
    }
    double z = a * a;
    double ps = -1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 +
                z * (-1.0 / 39916800 + z * (1.0 / 6227020800 + z * (-1.0 / 1307674368000 +
                z * (1.0 / 355687428096000)))))));
    double pc = 1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 + z * (-1.0 / 3628800 +
                z * (1.0 / 479001600 + z * (-1.0 / 87178291200 + z * (1.0 / 20922789888000))))));
    *s = a + a * z * ps;
    *c = 1 + z * (-0.5 + z * pc);
}

static void deriv(void *self, double t, const double *x, const double *u, const mq_wrench *d,
                  double *dx)
{
    (void)t;
    const quadrotor *q = self;
    const mq_vehicle *v = &q->veh;
    const double *vel = x + 3, *W = x + 9;

    /* rotors: speeds (the state, or the commanded ones when ideal), thrusts,
     * then total thrust and torques through the mixer */
    double w[4], f[4], FT[4];
    for (int i = 0; i < 4; i++) {
        double target = v->k_w * (u[i] < 0 ? 0 : u[i] > v->w_max ? v->w_max : u[i]);
        w[i] = q->ideal_rotors ? target : x[12 + i];
        f[i] = v->k_f * w[i] * w[i];
        dx[12 + i] = q->ideal_rotors ? 0 : (target - w[i]) * q->inv_tau;
    }
    q->host->mixer_forward(v, f, FT);

    /* kinematics (seed Eq. 8), the 1-2-3 sequence */
    double sph, cph, sth, cth, sps, cps;
    angle_sincos(x[6], &sph, &cph);
    angle_sincos(x[7], &sth, &cth);
    angle_sincos(x[8], &sps, &cps);
    double a = (cps * W[0] - sps * W[1]) / cth;
    dx[6] = a;
    dx[7] = sps * W[0] + cps * W[1];
    dx[8] = W[2] - sth * a;

    /* rotation (Eq. 9): J dW = (J W) x W + I_r (W x e3) sum (-1)^i w_i + T */
    double JW[3] = { v->J[0] * W[0], v->J[1] * W[1], v->J[2] * W[2] };
    double gyro = q->gyro_inertia * (-w[0] + w[1] - w[2] + w[3]);
    dx[9] = (JW[1] * W[2] - JW[2] * W[1] + gyro * W[1] + FT[1] + d->torque[0]) * q->inv_J[0];
    dx[10] = (JW[2] * W[0] - JW[0] * W[2] - gyro * W[0] + FT[2] + d->torque[1]) * q->inv_J[1];
    dx[11] = (JW[0] * W[1] - JW[1] * W[0] + FT[3] + d->torque[2]) * q->inv_J[2];

    /* translation (Eqs. 12-13), n = R_GB e3 = (s th, -s ph c th, c ph c th) */
    double Fm = FT[0] * q->inv_mass;
    dx[0] = vel[0];
    dx[1] = vel[1];
    dx[2] = vel[2];
    dx[3] = Fm * sth + d->force[0] * q->inv_mass;
    dx[4] = -Fm * sph * cth + d->force[1] * q->inv_mass;
    dx[5] = Fm * cph * cth - v->g + d->force[2] * q->inv_mass;

    /* aerodynamics, when the vehicle has any: their force and torque added */
    if (q->rotor_drag > 0 || q->body_drag > 0) {
        /* R_GB = Rx(phi) Ry(theta) Rz(psi), whose third column is n above */
        const double R[9] = {
            cth * cps, -cth * sps, sth,
            sph * sth * cps + cph * sps, -sph * sth * sps + cph * cps, -sph * cth,
            -cph * sth * cps + sph * sps, cph * sth * sps + sph * cps, cph * cth,
        };
        double Fa[3], Ta[3];
        aerodynamics(q, x, R, FT[0], d->wind, Fa, Ta);
        for (int i = 0; i < 3; i++) {
            dx[3 + i] += Fa[i] * q->inv_mass;
            dx[9 + i] += Ta[i] * q->inv_J[i];
        }
    }
}

static const mq_plant_ops ops = {
    .size = sizeof ops,
    .nx = 16,
    .nu = 4,
    .states = states,
    .inputs = inputs,
    .create = create,
    .destroy = free,
    .initial_state = initial_state,
    .deriv = deriv,
    .vehicle = vehicle,
};

static const mq_component quadrotor_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_PLANT, "quadrotor", "1.0",
    "x-configuration quadrotor with rotor dynamics and gyroscopic effect (seed section 2), "
    "optional rotor drag, blade flapping and body drag",
    { params, P_COUNT, presets, 2 },
    { .plant = &ops }, NULL,
};

MQ_PLUGIN(quadrotor)
{
    return &quadrotor_component;
}
