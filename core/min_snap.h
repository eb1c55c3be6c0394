/*
 * min_snap.h - minimum-snap polynomials through waypoints (Mellinger and
 * Kumar 2011): per axis (a coordinate or the heading), one polynomial of degree 7 a segment, minimising
 * the integral of the squared snap over the whole path subject to the
 * waypoints, rest (zero velocity, acceleration and jerk) at both ends and
 * continuity of the derivatives 1 to 4 at the interior waypoints. The
 * quadratic programme with these equality constraints is solved in closed
 * form, as its linear KKT system.
 *
 * A segment's polynomial is in its normalised time s = tau / T in [0, 1]
 * (tau the time since the segment began, T its duration): coefficients
 * c[0..7] of s^0..s^7.
 */
#ifndef MQ_MIN_SNAP_H
#define MQ_MIN_SNAP_H

#include <stddef.h>

enum { MQ_MIN_SNAP_COEFS = 8 };

/* The coefficients of the nseg segments (nseg >= 1) through the nseg + 1
 * points of naxes (1 to 4) coordinates each (x, y, z, or a heading, row
 * after row), segment i lasting times[i] > 0 s: coef[(naxes i + a) * 8 + k]
 * for axis a, power k. 0, or -1 with msg (len bytes) when memory runs out
 * or the system is singular. */
int mq_min_snap_solve(int nseg, int naxes, const double *points, const double *times,
                      double *coef, char *msg, size_t len);

/* The derivatives 0 to n - 1 (n <= 8) with respect to time, d[j] the j-th,
 * of the polynomial c of a segment lasting T s, at its normalised time s. */
void mq_min_snap_eval(const double *c, double T, double s, int n, double *d);

#endif
