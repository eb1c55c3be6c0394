/*
 * multirotor.h - the multirotor helpers of libmavuq for programs: the mixer
 * of the "x" quadrotor (seed Eqs. 4-6), the conversion of a thrust vector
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

/* Clip f into the cone of the limits: f_z into [f_min, f_max cos(tilt_max)],
 * then the horizontal part to |f_xy| <= tan(tilt_max) f_z. Returns how many
 * of the two limits acted. */
MQ_API int mq_thrust_clip(const mq_thrust_limits *lim, double f[3]);

#ifdef __cplusplus
}
#endif

#endif
