/*
 * mission.h - a waypoint mission: the reference point moves from the first
 * waypoint along the polyline through the others at constant speed, from
 * t = 0, and holds at the last one. Plugins query the mission of their run
 * through the host services.
 */
#ifndef MAVUQ_MISSION_H
#define MAVUQ_MISSION_H

#include "mavuq/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A mission through npoints points (x, y, z row after row, the first being
 * the start), flown at speed (m/s). NULL with errmsg (errlen bytes) saying
 * why: fewer than two points, a non-finite coordinate, a speed that is not a
 * positive number, or a path of zero length. */
MQ_API mq_mission *mq_mission_new(const double *points, int npoints, double speed,
                                  char *errmsg, int errlen);
MQ_API void mq_mission_free(mq_mission *m);
/* The reference position r and velocity v at time t: v = speed times the
 * direction of the current segment, zero before t = 0 and after the end. */
MQ_API void mq_mission_reference(const mq_mission *m, double t, double r[3], double v[3]);
/* Length of the path (m), and the default duration: length / speed + 3 s. */
MQ_API double mq_mission_length(const mq_mission *m);
MQ_API double mq_mission_default_duration(const mq_mission *m);
/* Number of points and point i (0-based). */
MQ_API int mq_mission_points(const mq_mission *m);
MQ_API const double *mq_mission_point(const mq_mission *m, int i);
MQ_API double mq_mission_speed(const mq_mission *m);

#ifdef __cplusplus
}
#endif

#endif
