/* thrust_adapter.h - thrust-vector controllers as controllers (core-private). */
#ifndef MQ_THRUST_ADAPTER_H
#define MQ_THRUST_ADAPTER_H

#include "lanes.h"
#include "mavuq/mavuq.h"

/* The parameters the adapter puts before the controller's own. */
enum {
    MQ_TL_PERIOD, MQ_TL_PHI_MAX, MQ_TL_F_MAX_RATIO, MQ_TL_F_MIN_RATIO, MQ_TL_YAW,
    MQ_TL_KP_ATTITUDE, MQ_TL_KD_ATTITUDE, MQ_TL_PARAMS
};

/* The controller component that runs the thrust-vector controller inner
 * (kind MQ_KIND_THRUST_CONTROLLER, already checked): inner's name, version
 * and doc, the shared parameters then inner's, inner's presets, and the
 * adapter's ops; data points to inner. NULL with err when out of memory. */
mq_component *mq_thrust_adapter_new(const mq_component *inner, mq_error *err);
void mq_thrust_adapter_free(mq_component *c);

/* The last saturation stage of an allocation that acted (mq_allocate):
 * the clamp of every thrust. */
#define MQ_ALLOCATION_CLAMPED 4

/* What a turning attitude command adds to the attitude loop: the body
 * rates (rad/s) and their derivatives (rad/s^2) of the commanded attitude,
 * fed forward. */
typedef struct {
    double rate[3], accel[3];
} mq_rate_reference;

/* mq_attitude_control, the seed's loop of the x quadrotor, returning
 * MQ_ALLOCATION_CLAMPED when a rotor thrust was clamped, else 0; with ref
 * (NULL: none) the loop of a turning yaw (attitude.c). */
int mq_seed_attitude_control(const mq_vehicle *v, const mq_attitude_gains *k, const double *x,
                              double thrust, const double att_cmd[3],
                              const mq_rate_reference *ref, double wbar[4]);
/* mq_attitude_control_rotors, with ref (NULL: none) the loop of a turning
 * yaw (attitude.c). */
int mq_rotor_attitude_control(const mq_allocation *a, const mq_attitude_gains *k,
                              const double *x, double thrust, const double att_cmd[3],
                              const mq_rate_reference *ref, double *wbar);

/* What mq_seed_attitude_control_batch needs of MQ_BATCH lanes' vehicles
 * and gains (mq_seed_attitude_lanes_make: lane l of v[l] and k[l]). */
typedef struct {
    lanes_v J[3], kp[3], kd[3];
    lanes_v four_a, four_c, fmax, k_f, k_w;
} mq_seed_attitude_lanes;
void mq_seed_attitude_lanes_make(const mq_vehicle *const *v, const mq_attitude_gains *const *k,
                                 mq_seed_attitude_lanes *out);
/* mq_seed_attitude_control without ref of every lane at once, each lane
 * bit for bit: states x (a structure of arrays of the plant's state),
 * thrusts thrust[l], commands att[i * MQ_BATCH + l]; the speed commands
 * into wbar (a structure of arrays of 4), what each returned into stage. */
void mq_seed_attitude_control_batch(const mq_seed_attitude_lanes *c, const double *x,
                                    const double *thrust, const double *att, double *wbar,
                                    int *stage);

/* Limits from the tilt bound (deg), f_max as a fraction of the rotors' full
 * thrust and f_min as a fraction of the weight; 0, or -1 with err naming the
 * parameter at fault. */
int mq_thrust_limits_make(const mq_vehicle *v, double tilt_max_deg, double f_max_ratio,
                          double f_min_ratio, mq_thrust_limits *out, char *err, size_t errlen);

#endif
