/*
 * metrics.c - the scalar performance indexes of a run (seed Table 2 and
 * DESIGN section 5), each present when the run has channels of the roles
 * it needs (found by role, so that a plant or controller may name its
 * channels as it likes):
 *   rmse_x, rmse_y, rmse_z  [m]    sqrt(mean over output times of (r - r_ref)^2),
 *                                  every output time from 0 to the duration
 *   iadu_phi                [deg]  sum over controller updates of |phi_cmd change|
 *   iadu_thrust             [N]    the same for thrust_cmd
 *   max_tilt                [deg]  largest acos(cos phi cos theta) at an output time
 *   max_thrust              [N]    largest thrust_cmd at any step
 *   limited_count           []     controller updates with a limit active (the last
 *                                  value of the channel limited_updates)
 * r is the position (MQ_ROLE_POSITION), r_ref the reference
 * (MQ_ROLE_REFERENCE), phi_cmd the roll command (MQ_ROLE_ATTITUDE_COMMAND,
 * axis 0), thrust_cmd MQ_ROLE_THRUST_COMMAND, phi and theta the attitude
 * (MQ_ROLE_ATTITUDE, axes 0 and 1). IADU sums every integration step's
 * change; a command held between updates changes only at updates, so this
 * is the sum over updates. The metrics of commands (IADU, max_thrust,
 * limited_count) count the updates that act, those at t < duration: the
 * update at t = duration is recorded, but no step follows it.
 *
 * Metrics and channels share one namespace (an ensemble's outputs name
 * either), so no channel may take a metric's name: the registry refuses a
 * component that records one (mq_metric_name lists them).
 */
#include <math.h>

#include "run.h"

/* Every metric a run may have, in the order a run lists them. */
enum { RMSE_X, RMSE_Y, RMSE_Z, IADU_PHI, IADU_THRUST, MAX_TILT, MAX_THRUST, LIMITED_COUNT,
       METRICS };
static const struct {
    const char *name, *unit;
} metric_info[METRICS] = {
    { "rmse_x", "m" },   { "rmse_y", "m" },      { "rmse_z", "m" },     { "iadu_phi", "deg" },
    { "iadu_thrust", "N" }, { "max_tilt", "deg" }, { "max_thrust", "N" }, { "limited_count", "" },
};

const char *mq_metric_name(int i)
{
    return i >= 0 && i < METRICS ? metric_info[i].name : NULL;
}

/* The first channel of role and axis among [first, first + n), or -1. */
static int find(const mq_run *run, int first, int n, mq_role role, int axis)
{
    for (int c = first; c < first + n; c++)
        if (run->channels[c].role == role && run->channels[c].axis == axis)
            return c;
    return -1;
}

/* A channel of role and axis among all of them. */
static int channel(const mq_run *run, mq_role role, int axis)
{
    return find(run, 0, run->nch, role, axis);
}

/* The index among the controller's signals of role and axis, or -1. */
static int signal_index(const mq_run *run, mq_role role, int axis)
{
    int c = find(run, run->signal0, run->nsignals, role, axis);
    return c < 0 ? -1 : c - run->signal0;
}

static void add(mq_run *run, int metric, double value)
{
    if (run->nmetrics < MQ_MAX_METRICS)
        run->metrics[run->nmetrics++] =
            (mq_metric){ metric_info[metric].name, metric_info[metric].unit, value };
}

static double value(const mq_run *run, int k, int c)
{
    return run->series[c][k];
}

/* RMS of channel a minus channel b over the output samples. */
static double rms_difference(const mq_run *run, int a, int b)
{
    double s = 0;
    for (int k = 0; k < run->nsamples; k++) {
        double e = value(run, k, a) - value(run, k, b);
        s += e * e;
    }
    return run->nsamples ? sqrt(s / run->nsamples) : 0;
}

void mq_run_compute_metrics(mq_run *run)
{
    const double deg = 180 / MQ_PI;
    run->nmetrics = 0;
    for (int a = 0; a < 3; a++) {
        int r = channel(run, MQ_ROLE_POSITION, a), ref = channel(run, MQ_ROLE_REFERENCE, a);
        if (r >= 0 && ref >= 0)
            add(run, RMSE_X + a, rms_difference(run, r, ref));
    }
    int phi = signal_index(run, MQ_ROLE_ATTITUDE_COMMAND, 0);
    int thrust = signal_index(run, MQ_ROLE_THRUST_COMMAND, 0);
    if (phi >= 0)
        add(run, IADU_PHI, run->signal_iadu[phi] * deg);
    if (thrust >= 0)
        add(run, IADU_THRUST, run->signal_iadu[thrust]);
    int roll = channel(run, MQ_ROLE_ATTITUDE, 0), pitch = channel(run, MQ_ROLE_ATTITUDE, 1);
    if (roll >= 0 && pitch >= 0) {
        double tilt = 0;
        for (int k = 0; k < run->nsamples; k++) {
            double c = cos(value(run, k, roll)) * cos(value(run, k, pitch));
            tilt = fmax(tilt, acos(fmin(1, fmax(-1, c))));
        }
        add(run, MAX_TILT, tilt * deg);
    }
    if (thrust >= 0)
        add(run, MAX_THRUST, run->signal_max[thrust]);
    int limited = signal_index(run, MQ_ROLE_LIMITED_UPDATES, 0);
    if (limited >= 0) /* a count that only grows: its largest is its last */
        add(run, LIMITED_COUNT, run->signal_max[limited]);
}
