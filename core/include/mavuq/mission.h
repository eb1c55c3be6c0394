/*
 * mission.h - a waypoint mission: the reference point moves from the first
 * waypoint along the polyline through the others at constant speed, from
 * t = 0, and holds at the last one. Plugins query the mission of their run
 * through the host services.
 *
 * A mission is a parameter set of its own schema (mq_mission_schema: its
 * speed and its waypoints' coordinates), so that random inputs bind to its
 * numbers like to a component's: an ensemble binds them as part
 * MQ_PART_MISSION (<mavuq/ensemble.h>) and flies, in each sample, the
 * mission made from the resolved parameters.
 */
#ifndef MAVUQ_MISSION_H
#define MAVUQ_MISSION_H

#include "mavuq/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A parameter set (<mavuq/mavuq.h>). */
typedef struct mq_params mq_params;

/* The mission's parameters: speed (m/s, > 0) and waypoints (rows x, y, z,
 * m, each a finite number; the first row is the start), both required. A
 * binding's element of the waypoints is 3 (i - 1) + (k - 1) for coordinate
 * k of point i. */
MQ_API const mq_schema *mq_mission_schema(void);
enum { MQ_MISSION_SPEED, MQ_MISSION_WAYPOINTS };

/* A mission through npoints points (x, y, z row after row, the first being
 * the start), flown at speed (m/s). NULL with errmsg (errlen bytes) saying
 * why: fewer than two points, a non-finite coordinate, a speed that is not a
 * positive number, or a path of zero length. */
MQ_API mq_mission *mq_mission_new(const double *points, int npoints, double speed,
                                  char *errmsg, int errlen);
/* The mission of p, a parameter set of mq_mission_schema() (copied: p may
 * change or go afterwards). NULL with errmsg (errlen bytes) saying why: a
 * parameter set of another schema, a parameter not given, fewer than two
 * points or a path of zero length (the schema checked the numbers). */
MQ_API mq_mission *mq_mission_from_params(const mq_params *p, char *errmsg, int errlen);
MQ_API void mq_mission_free(mq_mission *m);
/* The parameters the mission was made from (of mq_mission_schema()). */
MQ_API const mq_params *mq_mission_params(const mq_mission *m);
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
