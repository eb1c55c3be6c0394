/*
 * multirotor.h - the multirotor helpers of libmavuq for programs: the mixer
 * of the "x" quadrotor (seed Eqs. 4-6), the wrench and its allocation for
 * any rotors, the conversion of a thrust vector
 * into thrust and attitude commands, and the attitude loop that turns those
 * into rotor-speed commands (DESIGN section 5). The types (mq_vehicle,
 * mq_attitude_gains, the state offsets MQ_X_*) are in <mavuq/plugin.h>;
 * plugins reach these functions through the host services.
 */
#ifndef MAVUQ_MULTIROTOR_H
#define MAVUQ_MULTIROTOR_H

#include "mavuq/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Total thrust and torques FT = [F, Tx, Ty, Tz] = Gamma f of rotor thrusts f. */
MQ_API void mq_mixer_forward(const mq_vehicle *v, const double f[4], double FT[4]);
/* Rotor thrusts f = Gamma^-1 FT (not clamped). */
MQ_API void mq_mixer_inverse(const mq_vehicle *v, const double FT[4], double f[4]);

/* Thrust vector f (ground frame, N) to the thrust command |f| and the
 * attitude command (phi, theta, psi) in rad: theta = asin(f_x/|f|),
 * phi = atan2(-f_y, f_z), psi = yaw. */
MQ_API void mq_thrust_to_attitude(const double f[3], double yaw, double *thrust, double att[3]);

/* Rotor speed commands (rad/s) that realise the thrust command and attitude
 * command at state x (multirotor layout): the attitude loop's torque, the
 * inverse mixer, each rotor thrust clamped to [0, k_f w_max^2]. */
MQ_API void mq_attitude_control(const mq_vehicle *v, const mq_attitude_gains *k,
                                const double *x, double thrust, const double att_cmd[3],
                                double wbar[4]);

/* Fill in the rotors of a vehicle that describes none (nrotors == 0: a
 * plant built before ABI minor 11): the seed's "x" quadrotor of v's arm,
 * k_f, k_tau, tau and w_max, rotors 1 and 2 at the front, 1 and 3 turning
 * clockwise seen from above. A vehicle with rotors is left as it is. */
MQ_API void mq_vehicle_rotors(mq_vehicle *v);

/* 1 when v's rotors are those mq_vehicle_rotors gives its fields: the
 * seed's x quadrotor. */
MQ_API int mq_vehicle_is_x_quadrotor(const mq_vehicle *v);

/* The body wrench w = [force; torque] (body frame) of rotor thrusts f:
 * w = A f, A's column i [a_i; p_i x a_i - spin_i (k_tau_i / k_f_i) a_i]. */
MQ_API void mq_rotor_wrench(const mq_vehicle *v, const double *f, double w[6]);

/* The rotors' full thrust along body Z, sum k_f_i w_max_i^2 a_i,z. */
MQ_API double mq_vehicle_full_thrust(const mq_vehicle *v);

/* The allocation of v's rotors (mq_vehicle_rotors first): the
 * pseudo-inverse of A by SVD, made once. NULL with err naming `rotors`
 * when the rows of F_z and the three torques have rank below 4 (the
 * rotors cannot produce the commanded wrench) or the hover thrusts
 * A^+ [0, 0, m g, 0, 0, 0] leave [0, k_f w_max^2], or out of memory. */
MQ_API mq_allocation *mq_allocation_new(const mq_vehicle *v, char *err, size_t errlen);
MQ_API void mq_allocation_free(mq_allocation *a);
/* The vehicle the allocation was made for (its rotors filled in). */
MQ_API const mq_vehicle *mq_allocation_vehicle(const mq_allocation *a);

/* Rotor thrusts f for the body wrench w = [0, 0, F, Tx, Ty, Tz] (w[0] and
 * w[1] read as 0): f = A^+ w when feasible, each f_i in [0, k_f_i
 * w_max_i^2]; otherwise, in this order until feasible: the yaw torque
 * scaled down, the collective thrust moved to the nearest feasible value
 * (without yaw, whose largest feasible part is then added back), the
 * roll and pitch torques scaled down, each thrust clamped. Returns the
 * last of those stages that acted, 1 to 4 (0 unsaturated). */
MQ_API int mq_allocate(const mq_allocation *a, const double w[6], double *f);

/* mq_attitude_control for any number of rotors: the same torques, then
 * mq_allocate, then speeds sqrt(f_i / k_f_i) / k_w into wbar (nrotors).
 * Returns what mq_allocate returned. */
MQ_API int mq_attitude_control_rotors(const mq_allocation *a, const mq_attitude_gains *k,
                                      const double *x, double thrust, const double att_cmd[3],
                                      double *wbar);

/* Clip f into the cone of the limits: f_z into [f_min, f_max cos(tilt_max)],
 * then the horizontal part to |f_xy| <= tan(tilt_max) f_z. Returns how many
 * of the two limits acted. */
MQ_API int mq_thrust_clip(const mq_thrust_limits *lim, double f[3]);

#ifdef __cplusplus
}
#endif

#endif
