/* mission.c - waypoints to a reference: straight segments at constant
 * speed, or minimum-snap polynomials (min_snap.c) timed by the segments'
 * lengths at that speed, and the heading along the same times; the mission
 * as a parameter set of its schema. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/mavuq.h"
#include "mavuq/mission.h"
#include "min_snap.h"

struct mq_mission {
    mq_params *params;  /* what it was made from: speed and waypoints */
    int n;
    const double *p;    /* n x 3: the waypoints in params */
    double *s;          /* arc length at each point */
    double speed;
    mq_path path;
    double *coef;       /* MQ_PATH_MINIMUM_SNAP: the segments' polynomials (min_snap.h) */
    double *heading;    /* n headings (rad), or NULL when none were given */
    double *heading_coef; /* MQ_PATH_MINIMUM_SNAP with headings: the heading's polynomials */
};

static const mq_param mission_params[] = {
    { "speed", MQ_NUMBER, 1, 0, NULL, 0, 0, INFINITY, MQ_MIN_OPEN | MQ_REQUIRED, "m/s", NULL,
      "speed of the reference along the path" },
    { "waypoints", MQ_TABLE, 3, 0, NULL, 0, -INFINITY, INFINITY, MQ_REQUIRED, "m", NULL,
      "the points x, y, z of the path, the first being the start" },
    { "path", MQ_CHOICE, 1, MQ_PATH_SEGMENTS, NULL, 0, 0, 1, 0, "", "segments|minimum_snap",
      "straight segments at the speed, or minimum-snap polynomials through the waypoints "
      "(each segment lasting its length / speed, at rest at both ends)" },
    { "headings", MQ_TABLE, 1, 0, NULL, 0, -INFINITY, INFINITY, 0, "deg", NULL,
      "the yaw angle at each waypoint, taken as given (0, 90, 180 turn one way), reached "
      "along the path's times; none: heading 0 throughout" },
};
static const mq_schema mission_schema = { mission_params, 4, NULL, 0 };

const mq_schema *mq_mission_schema(void)
{
    return &mission_schema;
}

/* Report why a mission cannot be made: fmt with the value x as given
 * (a %s); returns NULL. */
static mq_mission *refuse(char *errmsg, int errlen, const char *fmt, double x)
{
    char given[32];
    mq_format_number(x, given, sizeof given);
    if (errmsg && errlen > 0)
        snprintf(errmsg, (size_t)errlen, fmt, given);
    return NULL;
}

/* Solve m's minimum-snap polynomials, each segment lasting its length /
 * speed; 0 with errmsg when a segment has no length (its time would be 0)
 * or the solver fails. */
static int plan_min_snap(mq_mission *m, char *errmsg, int errlen)
{
    int nseg = m->n - 1;
    double *times = malloc(sizeof(double) * (size_t)nseg);
    m->coef = malloc(sizeof(double) * 3 * MQ_MIN_SNAP_COEFS * (size_t)nseg);
    if (!times || !m->coef) {
        free(times);
        refuse(errmsg, errlen, "waypoints: out of memory for the polynomials of %s segments",
               nseg);
        return 0;
    }
    for (int i = 0; i < nseg; i++) {
        times[i] = (m->s[i + 1] - m->s[i]) / m->speed;
        if (!(times[i] > 0)) {
            free(times);
            if (errmsg && errlen > 0)
                snprintf(errmsg, (size_t)errlen, "waypoints[%d] and waypoints[%d]: expected "
                         "distinct points (a minimum_snap path times each segment by its "
                         "length), got the same point twice", i + 1, i + 2);
            return 0;
        }
    }
    char why[MQ_ERRMSG_SIZE];
    int ok = mq_min_snap_solve(nseg, 3, m->p, times, m->coef, why, sizeof why) == 0;
    if (ok && m->heading) {
        m->heading_coef = malloc(sizeof(double) * MQ_MIN_SNAP_COEFS * (size_t)nseg);
        ok = m->heading_coef && mq_min_snap_solve(nseg, 1, m->heading, times, m->heading_coef,
                                                  why, sizeof why) == 0;
        if (!m->heading_coef)
            snprintf(why, sizeof why, "headings: out of memory for the polynomials of %d "
                     "segments", nseg);
    }
    free(times);
    if (!ok && errmsg && errlen > 0)
        snprintf(errmsg, (size_t)errlen, "%s", why);
    return ok;
}

/* Keep m's headings h (deg) in rad: none, or one per waypoint; 0 with
 * errmsg for another count or when memory runs out. */
static int take_headings(mq_mission *m, mq_value h, char *errmsg, int errlen)
{
    if (h.n == 0)
        return 1;
    if (h.n != m->n) {
        if (errmsg && errlen > 0)
            snprintf(errmsg, (size_t)errlen, "headings: expected one angle (deg) per waypoint, "
                     "%d, got %d", m->n, h.n);
        return 0;
    }
    if (!(m->heading = malloc(sizeof(double) * (size_t)m->n))) {
        refuse(errmsg, errlen, "headings: out of memory for %s angles", m->n);
        return 0;
    }
    for (int i = 0; i < m->n; i++)
        m->heading[i] = h.v[i] * MQ_PI / 180;
    return 1;
}

/* The mission of the checked and complete parameter set p, which it takes
 * (freed when refused). */
static mq_mission *make(mq_params *p, char *errmsg, int errlen)
{
    mq_value points = mq_params_get(p, MQ_MISSION_WAYPOINTS);
    int n = points.n / 3;
    if (n < 2) {
        mq_params_free(p);
        return refuse(errmsg, errlen,
                      "waypoints: expected at least two points (a start and a waypoint), got %s",
                      n);
    }
    mq_mission *m = calloc(1, sizeof *m);
    if (m) {
        m->params = p;
        m->s = malloc(sizeof(double) * (size_t)n);
    }
    if (!m || !m->s) {
        if (!m)
            mq_params_free(p);
        mq_mission_free(m);
        return refuse(errmsg, errlen, "waypoints: out of memory for %s points", n);
    }
    m->n = n;
    m->p = points.v;
    m->speed = mq_params_get(p, MQ_MISSION_SPEED).v[0];
    m->s[0] = 0;
    for (int i = 1; i < n; i++) {
        const double *a = m->p + 3 * (i - 1), *b = m->p + 3 * i;
        m->s[i] = m->s[i - 1] + hypot(hypot(b[0] - a[0], b[1] - a[1]), b[2] - a[2]);
    }
    if (!(m->s[n - 1] > 0)) {
        mq_mission_free(m);
        return refuse(errmsg, errlen, "waypoints: expected a path of positive length, got %s m",
                      0);
    }
    if (!take_headings(m, mq_params_get(p, MQ_MISSION_HEADINGS), errmsg, errlen)) {
        mq_mission_free(m);
        return NULL;
    }
    m->path = (mq_path)mq_params_get(p, MQ_MISSION_PATH).v[0];
    if (m->path == MQ_PATH_MINIMUM_SNAP && !plan_min_snap(m, errmsg, errlen)) {
        mq_mission_free(m);
        return NULL;
    }
    return m;
}

mq_mission *mq_mission_from_params(const mq_params *p, char *errmsg, int errlen)
{
    mq_error err;
    if (mq_params_schema(p) != &mission_schema)
        mq_error_set(&err, MQ_ERR_INVALID, "mission: expected the parameters of the mission's "
                     "schema (mq_mission_schema), got another parameter set");
    else if (mq_params_check_complete(p, &err) == MQ_OK) {
        mq_params *copy = mq_params_copy(p);
        if (copy)
            return make(copy, errmsg, errlen);
        mq_error_set(&err, MQ_ERR_NOMEM, "mission: out of memory");
    }
    if (errmsg && errlen > 0)
        snprintf(errmsg, (size_t)errlen, "%s", err.msg);
    return NULL;
}

mq_mission *mq_mission_new_headings(const double *points, int npoints, double speed,
                                    mq_path path, const double *headings, int nheadings,
                                    char *errmsg, int errlen)
{
    mq_params *p = mq_params_new(&mission_schema);
    mq_error err;
    double choice = path;
    if (!p)
        mq_error_set(&err, MQ_ERR_NOMEM, "mission: out of memory");
    else if (mq_params_set(p, MQ_MISSION_WAYPOINTS, points, npoints > 0 ? 3 * npoints : 0,
                           &err) == MQ_OK &&
             mq_params_set(p, MQ_MISSION_SPEED, &speed, 1, &err) == MQ_OK &&
             mq_params_set(p, MQ_MISSION_PATH, &choice, 1, &err) == MQ_OK &&
             mq_params_set(p, MQ_MISSION_HEADINGS, headings, nheadings > 0 ? nheadings : 0,
                           &err) == MQ_OK)
        return make(p, errmsg, errlen);
    mq_params_free(p);
    if (errmsg && errlen > 0)
        snprintf(errmsg, (size_t)errlen, "%s", err.msg);
    return NULL;
}

mq_mission *mq_mission_new_path(const double *points, int npoints, double speed, mq_path path,
                                char *errmsg, int errlen)
{
    return mq_mission_new_headings(points, npoints, speed, path, NULL, 0, errmsg, errlen);
}

mq_mission *mq_mission_new(const double *points, int npoints, double speed, char *errmsg,
                           int errlen)
{
    return mq_mission_new_path(points, npoints, speed, MQ_PATH_SEGMENTS, errmsg, errlen);
}

void mq_mission_free(mq_mission *m)
{
    if (!m)
        return;
    mq_params_free(m->params);
    free(m->s);
    free(m->coef);
    free(m->heading);
    free(m->heading_coef);
    free(m);
}

const mq_params *mq_mission_params(const mq_mission *m)
{
    return m->params;
}

/* The segment lo of distance d along the path, 0 <= d < length: s[lo] <= d
 * < s[lo + 1]. */
static int segment_at(const mq_mission *m, double d)
{
    int lo = 0, hi = m->n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (m->s[mid] <= d)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

void mq_mission_derivatives(const mq_mission *m, double t, int n, double (*d)[3])
{
    double dist = m->speed * t, len = m->s[m->n - 1];
    memset(d, 0, sizeof(double) * 3 * (size_t)n);
    if (m->path == MQ_PATH_SEGMENTS || dist < 0 || dist >= len) {
        double v[3];
        mq_mission_reference(m, t, d[0], n > 1 ? d[1] : v);
        return;
    }
    int lo = segment_at(m, dist);
    double seg = m->s[lo + 1] - m->s[lo], f = (dist - m->s[lo]) / seg, di[8];
    for (int a = 0; a < 3; a++) {
        mq_min_snap_eval(m->coef + (3 * lo + a) * MQ_MIN_SNAP_COEFS, seg / m->speed, f, n, di);
        for (int j = 0; j < n; j++)
            d[j][a] = di[j];
    }
}

void mq_mission_reference(const mq_mission *m, double t, double r[3], double v[3])
{
    double d = m->speed * t, len = m->s[m->n - 1];
    const double *end = d < 0 ? m->p : m->p + 3 * (m->n - 1);
    if (d < 0 || d >= len) {
        memcpy(r, end, 3 * sizeof(double));
        v[0] = v[1] = v[2] = 0;
        return;
    }
    if (m->path == MQ_PATH_MINIMUM_SNAP) {
        double rv[2][3];
        mq_mission_derivatives(m, t, 2, rv);
        memcpy(r, rv[0], sizeof rv[0]);
        memcpy(v, rv[1], sizeof rv[1]);
        return;
    }
    int lo = segment_at(m, d), hi = lo + 1;
    const double *a = m->p + 3 * lo, *b = m->p + 3 * hi;
    double seg = m->s[hi] - m->s[lo], f = (d - m->s[lo]) / seg;
    for (int i = 0; i < 3; i++) {
        r[i] = a[i] + f * (b[i] - a[i]);
        v[i] = m->speed * (b[i] - a[i]) / seg;
    }
}

int mq_mission_has_headings(const mq_mission *m)
{
    return m->heading != NULL;
}

void mq_mission_heading_derivatives(const mq_mission *m, double t, int n, double *d)
{
    double dist = m->speed * t, len = m->s[m->n - 1];
    memset(d, 0, sizeof(double) * (size_t)n);
    if (!m->heading)
        return;
    if (dist < 0 || dist >= len) {
        d[0] = m->heading[dist < 0 ? 0 : m->n - 1];
        return;
    }
    int lo = segment_at(m, dist);
    double seg = m->s[lo + 1] - m->s[lo], f = (dist - m->s[lo]) / seg;
    if (m->path == MQ_PATH_MINIMUM_SNAP) {
        mq_min_snap_eval(m->heading_coef + lo * MQ_MIN_SNAP_COEFS, seg / m->speed, f, n, d);
        return;
    }
    double turn = m->heading[lo + 1] - m->heading[lo];
    d[0] = m->heading[lo] + f * turn;
    if (n > 1)
        d[1] = turn * m->speed / seg;
}

void mq_mission_heading(const mq_mission *m, double t, double *psi, double *rate)
{
    double d[2];
    mq_mission_heading_derivatives(m, t, 2, d);
    *psi = d[0];
    *rate = d[1];
}

double mq_mission_length(const mq_mission *m)
{
    return m->s[m->n - 1];
}

double mq_mission_default_duration(const mq_mission *m)
{
    return m->s[m->n - 1] / m->speed + 3;
}

int mq_mission_points(const mq_mission *m)
{
    return m->n;
}

const double *mq_mission_point(const mq_mission *m, int i)
{
    return m->p + 3 * i;
}

double mq_mission_speed(const mq_mission *m)
{
    return m->speed;
}

mq_path mq_mission_path(const mq_mission *m)
{
    return m->path;
}
