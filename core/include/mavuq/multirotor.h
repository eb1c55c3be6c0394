/*
 * multirotor.h - what multirotor models share: the vehicle description, the
 * state layout, the mixer of the "x" quadrotor (seed Eqs. 4-6), the
 * conversion of a thrust vector into thrust and attitude commands, and the
 * attitude loop that turns those into rotor-speed commands (DESIGN section 5).
 */
#ifndef MAVUQ_MULTIROTOR_H
#define MAVUQ_MULTIROTOR_H

/* Offsets in a multirotor's state: position, velocity (ground frame), Euler
 * 1-2-3 angles, body rates, then the rotor speeds. */
enum { MQ_X_R = 0, MQ_X_V = 3, MQ_X_ALPHA = 6, MQ_X_OMEGA = 9, MQ_X_ROTORS = 12 };

/* A multirotor's physical description, in SI units, as a plant exposes it to
 * controllers (a controller designs itself on these numbers). */
typedef struct {
    double mass;           /* kg */
    double g;              /* gravitational acceleration, m/s^2 */
    double arm;            /* arm length l, m */
    double J[3];           /* principal inertias Jx, Jy, Jz, kg m^2 */
    double rotor_inertia;  /* I_r, kg m^2 */
    double k_f;            /* thrust coefficient, N/(rad/s)^2 */
    double k_tau;          /* drag-torque coefficient, N m/(rad/s)^2 */
    double tau;            /* rotor time constant, s */
    double k_w;            /* rotor speed gain */
    double w_max;          /* maximum rotor speed command, rad/s */
} mq_vehicle;

/* Total thrust and torques FT = [F, Tx, Ty, Tz] = Gamma f of rotor thrusts f. */
void mq_mixer_forward(const mq_vehicle *v, const double f[4], double FT[4]);
/* Rotor thrusts f = Gamma^-1 FT (not clamped). */
void mq_mixer_inverse(const mq_vehicle *v, const double FT[4], double f[4]);

/* Thrust vector f (ground frame, N) to the thrust command |f| and the
 * attitude command (phi, theta, psi) in rad: theta = asin(f_x/|f|),
 * phi = atan2(-f_y, f_z), psi = yaw. */
void mq_thrust_to_attitude(const double f[3], double yaw, double *thrust, double att[3]);

/* Gains of the attitude loop: T = Omega x (J Omega) + J (kp (att_cmd - alpha)
 * - kd Omega), element-wise; kp in 1/s^2, kd in 1/s. */
typedef struct {
    double kp[3], kd[3];
} mq_attitude_gains;

/* Rotor speed commands (rad/s) that realise the thrust command and attitude
 * command at state x (multirotor layout): the attitude loop's torque, the
 * inverse mixer, each rotor thrust clamped to [0, k_f w_max^2]. */
void mq_attitude_control(const mq_vehicle *v, const mq_attitude_gains *k, const double *x,
                         double thrust, const double att_cmd[3], double wbar[4]);

#endif
