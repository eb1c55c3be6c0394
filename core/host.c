/*
 * host.c - the table of host services handed to every instance in
 * env->host: what a plugin would otherwise link from libmavuq.
 */
#include <stdarg.h>
#include <stdio.h>

#include "mavuq/eigen.h"
#include "mavuq/mission.h"
#include "mavuq/multirotor.h"
#include "mavuq/qp.h"
#include "mavuq/uq.h"

/* Format the message into err and return -1. */
static int host_error(char *err, size_t errlen, const char *fmt, ...)
{
    if (err && errlen > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errlen, fmt, ap);
        va_end(ap);
    }
    return -1;
}

static const mq_host host = {
    .size = sizeof host,
    .abi_major = MQ_ABI_MAJOR,
    .abi_minor = MQ_ABI_MINOR,
    .error = host_error,
    .random_units = mq_random_units,
    .mission_reference = mq_mission_reference,
    .mission_points = mq_mission_points,
    .mission_point = mq_mission_point,
    .mission_speed = mq_mission_speed,
    .mission_length = mq_mission_length,
    .qp_settings_default = mq_qp_settings_default,
    .qp_new = mq_qp_new,
    .qp_free = mq_qp_free,
    .qp_solve = mq_qp_solve,
    .qp_reset = mq_qp_reset,
    .qp_iterations = mq_qp_iterations,
    .qp_active_count = mq_qp_active_count,
    .eigen_largest = mq_eigen_largest,
    .mixer_forward = mq_mixer_forward,
    .mixer_inverse = mq_mixer_inverse,
    .thrust_to_attitude = mq_thrust_to_attitude,
    .attitude_control = mq_attitude_control,
    .thrust_clip = mq_thrust_clip,
};

const mq_host *mq_host_services(void)
{
    return &host;
}
