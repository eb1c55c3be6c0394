/*
 * mission.h - a waypoint mission: the reference point moves from the first
 * waypoint through the others from t = 0 and holds at the last one, along
 * its path: the polyline at constant speed (segments), or minimum-snap
 * polynomials (Mellinger and Kumar 2011): per axis one polynomial of degree
 * 7 a segment, lasting the segment's length / speed (so the mission's mean
 * speed and duration are the segments'), minimising the integral of the
 * squared snap, through every waypoint, at rest (zero velocity,
 * acceleration and jerk) at both ends, with velocity, acceleration, jerk
 * and snap continuous at the interior waypoints. A mission may give a
 * heading (yaw angle) at each waypoint: the heading reference then goes
 * linearly in time along each segment, or along a minimum-snap polynomial
 * of its own with the segments' times (at rest at both ends, continuous to
 * its snap); the thrust-vector controllers command their yaw parameter
 * plus this heading. Plugins query the mission of their run through the
 * host services.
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
 * m, each a finite number; the first row is the start), both required,
 * path (a choice of mq_path, segments by default) and headings (deg, none
 * by default, or one per waypoint, taken as given: 0, 90, 180 turn one way
 * through 180 degrees). A binding's element of the waypoints is 3 (i - 1) +
 * (k - 1) for coordinate k of point i, of the headings i - 1. */
MQ_API const mq_schema *mq_mission_schema(void);
enum { MQ_MISSION_SPEED, MQ_MISSION_WAYPOINTS, MQ_MISSION_PATH, MQ_MISSION_HEADINGS };

/* How the reference goes from waypoint to waypoint. */
typedef enum { MQ_PATH_SEGMENTS, MQ_PATH_MINIMUM_SNAP } mq_path;

/* A mission through npoints points (x, y, z row after row, the first being
 * the start), flown at speed (m/s). NULL with errmsg (errlen bytes) saying
 * why: fewer than two points, a non-finite coordinate, a speed that is not a
 * positive number, or a path of zero length. */
MQ_API mq_mission *mq_mission_new(const double *points, int npoints, double speed,
                                  char *errmsg, int errlen);
/* The same along path: a minimum-snap path is also refused when two
 * consecutive points coincide (a segment of no length has no time). */
MQ_API mq_mission *mq_mission_new_path(const double *points, int npoints, double speed,
                                       mq_path path, char *errmsg, int errlen);
/* The same with nheadings headings (deg, one per point; none when
 * nheadings is 0): also refused when their count is another. */
MQ_API mq_mission *mq_mission_new_headings(const double *points, int npoints, double speed,
                                           mq_path path, const double *headings, int nheadings,
                                           char *errmsg, int errlen);
/* The mission of p, a parameter set of mq_mission_schema() (copied: p may
 * change or go afterwards). NULL with errmsg (errlen bytes) saying why: a
 * parameter set of another schema, a parameter not given, fewer than two
 * points, a path of zero length, or a minimum-snap path through the same
 * point twice in a row, or headings not one per waypoint (the schema
 * checked the numbers). */
MQ_API mq_mission *mq_mission_from_params(const mq_params *p, char *errmsg, int errlen);
MQ_API void mq_mission_free(mq_mission *m);
/* The parameters the mission was made from (of mq_mission_schema()). */
MQ_API const mq_params *mq_mission_params(const mq_mission *m);
/* The reference position r and velocity v at time t: on segments v = speed
 * times the direction of the current segment, on minimum-snap polynomials
 * their derivative; zero before t = 0 and after the end. */
MQ_API void mq_mission_reference(const mq_mission *m, double t, double r[3], double v[3]);
/* The reference's time derivatives 0 to n - 1 (1 <= n <= 8) at t, d[j] the
 * j-th (position, velocity, acceleration, jerk, snap, ...): on segments
 * those above the velocity are 0 (the corners' impulses left out); all but
 * the position are 0 before t = 0 and after the end. */
MQ_API void mq_mission_derivatives(const mq_mission *m, double t, int n, double (*d)[3]);
/* 1 when the mission was given headings, else 0. */
MQ_API int mq_mission_has_headings(const mq_mission *m);
/* The heading reference psi (rad) and its rate (rad/s) at t: on segments
 * linear in time from heading to heading, on minimum-snap polynomials their
 * own polynomial; the first heading before t = 0, the last after the end
 * (rate 0 there); 0 and 0 without headings. */
MQ_API void mq_mission_heading(const mq_mission *m, double t, double *psi, double *rate);
/* The heading's time derivatives 0 to n - 1 (1 <= n <= 8) at t, d[j] the
 * j-th (rad/s^j): those above the rate are 0 on segments, all but the
 * heading 0 before t = 0 and after the end; all 0 without headings. */
MQ_API void mq_mission_heading_derivatives(const mq_mission *m, double t, int n, double *d);
/* Length of the path (m), and the default duration: length / speed + 3 s. */
MQ_API double mq_mission_length(const mq_mission *m);
MQ_API double mq_mission_default_duration(const mq_mission *m);
/* Number of points and point i (0-based). */
MQ_API int mq_mission_points(const mq_mission *m);
MQ_API const double *mq_mission_point(const mq_mission *m, int i);
MQ_API double mq_mission_speed(const mq_mission *m);
MQ_API mq_path mq_mission_path(const mq_mission *m);

#ifdef __cplusplus
}
#endif

#endif
