/*
 * rotorcraft.h - what the multirotor plants (quadrotor, hexarotor,
 * octorotor) share: their parameters, channels, rotor faults and
 * dynamics; each plant adds its layouts, defaults and presets.
 */
#ifndef MQ_ROTORCRAFT_H
#define MQ_ROTORCRAFT_H

#include "mavuq/plugin.h"

/* The parameters every multirotor plant has, in this order; a plant may
 * add its own after RC_PARAMS. */
enum {
    RC_MASS, RC_G, RC_ARM, RC_INERTIA, RC_ROTOR_INERTIA, RC_KF, RC_KTAU, RC_TAU, RC_KW, RC_WMAX,
    RC_POSITION, RC_VELOCITY, RC_ATTITUDE, RC_BODY_RATES, RC_ROTOR_SPEEDS, RC_GYRO, RC_ROTORS,
    RC_ROTOR_DRAG, RC_FLAPPING_HEIGHT, RC_BODY_DRAG, RC_LAYOUT, RC_FAULT, RC_FAULT_ROTOR,
    RC_FAULT_SEVERITY, RC_FAULT_TIME, RC_PARAMS
};

#define RC_STR(x) #x
#define RC_XSTR(x) RC_STR(x)

/* The entries of the parameters above for a plant of N rotors with these
 * defaults (INERTIA a vector of 3); LAYOUTS its layout names, LAYOUT_MAX
 * their count less one, LAYOUT_DOC what they are. */
#define RC_PARAM_ENTRIES(N, MASS, ARM, INERTIA, ROTOR_INERTIA, KF, KTAU, TAU, WMAX, LAYOUTS,     \
                         LAYOUT_MAX, LAYOUT_DOC)                                                \
    { "mass", MQ_NUMBER, 1, MASS, NULL, 0, 0, 1e4, MQ_MIN_OPEN, "kg", NULL, "vehicle mass m" }, \
    { "g", MQ_NUMBER, 1, 9.80665, NULL, 0, 0, 100, 0, "m/s^2", NULL,                            \
      "gravitational acceleration" },                                                           \
    { "arm_length", MQ_NUMBER, 1, ARM, NULL, 0, 0, 100, MQ_MIN_OPEN, "m", NULL,                 \
      "arm length l, centre of mass to rotor axis" },                                           \
    { "inertia", MQ_VECTOR, 3, 0, INERTIA, 0, 0, 1e6, MQ_MIN_OPEN, "kg m^2", NULL,              \
      "principal moments of inertia Jx, Jy, Jz" },                                              \
    { "rotor_inertia", MQ_NUMBER, 1, ROTOR_INERTIA, NULL, 0, 0, 1e3, 0, "kg m^2", NULL,         \
      "moment of inertia I_r of each rotor about its axis" },                                   \
    { "k_f", MQ_NUMBER, 1, KF, NULL, 0, 0, 1e3, MQ_MIN_OPEN, "N/(rad/s)^2", NULL,               \
      "rotor thrust coefficient, f = k_f w^2" },                                                \
    { "k_tau", MQ_NUMBER, 1, KTAU, NULL, 0, 0, 1e3, MQ_MIN_OPEN, "N m/(rad/s)^2", NULL,         \
      "rotor drag-torque coefficient, tau = k_tau w^2" },                                       \
    { "tau_rotor", MQ_NUMBER, 1, TAU, NULL, 0, 0, 100, MQ_MIN_OPEN, "s", NULL,                  \
      "rotor time constant tau_w" },                                                            \
    { "k_w", MQ_NUMBER, 1, 1, NULL, 0, 0, 100, MQ_MIN_OPEN, "", NULL,                           \
      "rotor speed gain k_w: steady speed = k_w * command" },                                   \
    { "w_max", MQ_NUMBER, 1, WMAX, NULL, 0, 0, 1e6, MQ_MIN_OPEN, "rad/s", NULL,                 \
      "largest rotor speed command; commands are saturated to [0, w_max]" },                    \
    { "position", MQ_VECTOR, 3, 0, NULL, 0, -1e6, 1e6, 0, "m", NULL,                            \
      "initial position r (ground frame, Z up)" },                                              \
    { "velocity", MQ_VECTOR, 3, 0, NULL, 0, -1e4, 1e4, 0, "m/s", NULL,                          \
      "initial velocity v (ground frame)" },                                                    \
    { "attitude", MQ_VECTOR, 3, 0, NULL, 0, -180, 180, 0, "deg", NULL,                          \
      "initial Euler 1-2-3 angles phi, theta, psi (|theta| < 90)" },                            \
    { "body_rates", MQ_VECTOR, 3, 0, NULL, 0, -1e4, 1e4, 0, "rad/s", NULL,                      \
      "initial body angular velocity Omega" },                                                  \
    { "rotor_speeds", MQ_VECTOR, N, -1, NULL, 0, -1, 1e6, 0, "rad/s", NULL,                     \
      "initial rotor speeds omega_1.." RC_XSTR(N) "; -1 (or any negative value): the hover "    \
      "trim, sqrt(f_i / k_f) of the hover thrusts f = A^+ (0, 0, m g, 0, 0, 0) of this "         \
      "vehicle's own layout, mass and k_f" },                                                   \
    { "gyroscopic", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "on|off",                            \
      "the rotors' gyroscopic term in the rotation" },                                          \
    { "rotors", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "first_order|ideal",                     \
      "rotor dynamics: first-order lag tau_rotor, or ideal (speed = k_w * command at once)" },   \
    { "rotor_drag", MQ_NUMBER, 1, 0, NULL, 0, 0, 100, 0, "s/m", NULL,                           \
      "rotor drag and blade flapping c: F_B = -c T (I - e3 e3^T) v_a,B (Mahony, Kumar, Corke "  \
      "2012); 0: none" },                                                                       \
    { "flapping_height", MQ_NUMBER, 1, 0, NULL, 0, -10, 10, 0, "m", NULL,                       \
      "height h of the rotor plane above the centre of mass; rotor drag gives the torque "      \
      "h e3 x F_B" },                                                                           \
    { "body_drag", MQ_NUMBER, 1, 0, NULL, 0, 0, 1e3, 0, "kg/m", NULL,                           \
      "quadratic body drag c_b = rho C_D A / 2: F = -c_b |v_a| v_a (ground frame); 0: none" },  \
    { "layout", MQ_CHOICE, 1, 0, NULL, 0, 0, LAYOUT_MAX, 0, "", LAYOUTS, LAYOUT_DOC },          \
    { "fault", MQ_CHOICE, 1, 0, NULL, 0, 0, 2, 0, "", "none|loss|stuck",                        \
      "rotor fault from fault_time on: none; loss, the rotor's thrust and drag torque scaled "  \
      "by 1 - fault_severity; stuck, its speed held at its value at fault_time" },              \
    { "fault_rotor", MQ_INTEGER, 1, 1, NULL, 0, 1, N, 0, "", NULL,                              \
      "the faulty rotor, 1.." RC_XSTR(N) },                                                     \
    { "fault_severity", MQ_NUMBER, 1, 1, NULL, 0, 0, 1, 0, "", NULL,                            \
      "loss of effectiveness s of a loss fault: 1, a dead rotor" },                             \
    { "fault_time", MQ_NUMBER, 1, 0, NULL, 0, 0, 1e6, 0, "s", NULL, "onset t0 of the fault" }

/* The kinds of rotor fault, parameter fault's choices. */
enum { FAULT_NONE, FAULT_LOSS, FAULT_STUCK };

/* An instance of a multirotor plant. */
typedef struct {
    const mq_host *host;
    mq_vehicle veh;
    int n, legacy_x, tilted;
    double inv_mass, inv_J[3], inv_tau;
    double gyro_inertia;  /* I_r, or 0 without the gyroscopic term */
    int ideal_rotors;
    double rotor_drag, flapping_height, body_drag;
    double column[MQ_ROTORS_MAX][6];  /* A's columns: the body wrench of a unit thrust */
    int fault, fault_rotor;      /* FAULT_*, the rotor from 0 */
    double fault_keep, fault_time;  /* 1 - s, t0 */
    double x0[12 + MQ_ROTORS_MAX];
} rc_plant;

/* The recorded states of a plant of n rotors: the first 12 + n of these. */
extern const mq_channel rc_states[12 + MQ_ROTORS_MAX];
/* Its commands: the first n of these. */
extern const mq_channel rc_inputs[MQ_ROTORS_MAX];

/* A layout's rotors: positions, axes and spins of n rotors of arm length
 * `arm` for the layout's index and a plant's own parameters p. */
typedef void (*rc_layout_fn)(int layout, double arm, const mq_value *p, mq_rotor *rotors);

/* The rotors of a ring layout: rotor i (from 0) at azimuth first + i step
 * (deg, counterclockwise from X_B seen from above) at distance arm,
 * pushing along Z_B, spin spins[i]. */
void rc_ring(int n, double arm, double first, double step, const int *spins, mq_rotor *rotors);

/* An instance of a multirotor of n rotors from its parameters p; legacy_x
 * when the layout is the seed's "x" quadrotor, whose arithmetic (the
 * mixer, the hover speed sqrt(m g / (4 k_f))) it keeps. NULL with err on
 * bad parameters or a layout that cannot hover. */
void *rc_create(int n, const mq_value *p, rc_layout_fn layout, int legacy_x, const mq_env *env,
                char *err, size_t errlen);
void rc_destroy(void *self);
void rc_initial_state(void *self, double *x);
void rc_deriv(void *self, double t, const double *x, const double *u, const mq_wrench *d,
              double *dx);
void rc_vehicle(void *self, mq_vehicle *out);
/* sin and cos of an attitude angle a, without libm on |a| <= 2^20: on
 * |a| <= pi/4 their Taylor polynomials to a^17 and a^16 (RC_SIN_POLY,
 * RC_COS_POLY: sin a = a + a z P_s(z), cos a = 1 + z (-1/2 + z P_c(z)),
 * z = a^2), whose next terms are below 1e-19; beyond, the same on
 * a - k pi/2 for the nearest whole k (pi/2 in three parts, Cody and Waite,
 * the first two exact times any such k), turned by k quarter turns. libm
 * beyond 2^20 and for what is not a number. The batched derivative
 * computes the very same, lane by lane. */
void rc_sincos(double a, double *s, double *c);
#define RC_SINCOS_REDUCED 0x1p20
#define RC_TWO_OVER_PI 0.63661977236758134308
#define RC_ROUNDER 0x1.8p52 /* x + this - this: x rounded to the nearest whole */
#define RC_HALF_PI_1 0x1.921fb54400000p+0
#define RC_HALF_PI_2 0x1.0b4611a600000p-34
#define RC_HALF_PI_3 0x1.3198a2e037073p-69
#define RC_SIN_POLY(z)                                                                       \
    (-1.0 / 6 + (z) * (1.0 / 120 + (z) * (-1.0 / 5040 + (z) * (1.0 / 362880 +                \
     (z) * (-1.0 / 39916800 + (z) * (1.0 / 6227020800 + (z) * (-1.0 / 1307674368000 +        \
     (z) * (1.0 / 355687428096000))))))))
#define RC_COS_POLY(z)                                                                       \
    (1.0 / 24 + (z) * (-1.0 / 720 + (z) * (1.0 / 40320 + (z) * (-1.0 / 3628800 +             \
     (z) * (1.0 / 479001600 + (z) * (-1.0 / 87178291200 + (z) * (1.0 / 20922789888000)))))))

/* The batched ops (rotorcraft_batch.c). */
void *rc_batch_new(void *const *selves, int lanes);
void rc_batch_free(void *batch);
void rc_deriv_batch(void *batch, double t, const double *x, const double *u,
                    const mq_wrench_batch *d, double *dx);

/* The ops of a plant of N rotors, whose create calls rc_create. */
#define RC_OPS(N, CREATE)                                                                     \
    { .size = sizeof(mq_plant_ops), .nx = 12 + (N), .nu = (N), .states = rc_states,            \
      .inputs = rc_inputs, .create = CREATE, .destroy = rc_destroy,                            \
      .initial_state = rc_initial_state, .deriv = rc_deriv, .vehicle = rc_vehicle,          \
      .batch_new = rc_batch_new, .batch_free = rc_batch_free, .deriv_batch = rc_deriv_batch }

#endif
