/* mission.c - waypoints to a reference moving at constant speed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/mavuq.h"
#include "mavuq/mission.h"

struct mq_mission {
    int n;
    double *p;     /* n x 3 */
    double *s;     /* arc length at each point */
    double speed;
};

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

mq_mission *mq_mission_new(const double *points, int npoints, double speed, char *errmsg,
                           int errlen)
{
    if (npoints < 2)
        return refuse(errmsg, errlen,
                      "waypoints: expected at least two points (a start and a waypoint), got %s",
                      npoints);
    for (int i = 0; i < 3 * npoints; i++)
        if (!isfinite(points[i])) {
            char fmt[96];
            snprintf(fmt, sizeof fmt, "waypoints[%d][%d]: expected a finite number, got %%s",
                     i / 3 + 1, i % 3 + 1);
            return refuse(errmsg, errlen, fmt, points[i]);
        }
    if (!(speed > 0 && isfinite(speed)))
        return refuse(errmsg, errlen, "speed: expected a number > 0 m/s, got %s", speed);
    mq_mission *m = calloc(1, sizeof *m);
    if (m) {
        m->p = malloc(sizeof(double) * 3 * (size_t)npoints);
        m->s = malloc(sizeof(double) * (size_t)npoints);
    }
    if (!m || !m->p || !m->s) {
        mq_mission_free(m);
        return refuse(errmsg, errlen, "waypoints: out of memory for %g points", npoints);
    }
    m->n = npoints;
    m->speed = speed;
    memcpy(m->p, points, sizeof(double) * 3 * (size_t)npoints);
    m->s[0] = 0;
    for (int i = 1; i < npoints; i++) {
        const double *a = m->p + 3 * (i - 1), *b = m->p + 3 * i;
        m->s[i] = m->s[i - 1] + hypot(hypot(b[0] - a[0], b[1] - a[1]), b[2] - a[2]);
    }
    if (!(m->s[npoints - 1] > 0)) {
        mq_mission_free(m);
        return refuse(errmsg, errlen, "waypoints: expected a path of positive length, got %s m",
                      0);
    }
    return m;
}

void mq_mission_free(mq_mission *m)
{
    if (!m)
        return;
    free(m->p);
    free(m->s);
    free(m);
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
    int lo = 0, hi = m->n - 1; /* s[lo] <= d < s[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (m->s[mid] <= d)
            lo = mid;
        else
            hi = mid;
    }
    const double *a = m->p + 3 * lo, *b = m->p + 3 * hi;
    double seg = m->s[hi] - m->s[lo], f = (d - m->s[lo]) / seg;
    for (int i = 0; i < 3; i++) {
        r[i] = a[i] + f * (b[i] - a[i]);
        v[i] = m->speed * (b[i] - a[i]) / seg;
    }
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
