/*
 * metrics.c - the scalar performance indexes of a run (seed Table 2 and
 * DESIGN section 5), each present when the channels it needs are:
 *   rmse_x, rmse_y, rmse_z  [m]    sqrt(mean over output times of (r - r_ref)^2)
 *   iadu_phi                [deg]  sum over controller updates of |phi_cmd change|
 *   iadu_thrust             [N]    the same for thrust_cmd
 *   max_tilt                [deg]  largest acos(cos phi cos theta) at an output time
 *   max_thrust              [N]    largest thrust_cmd at any step
 *   limited_updates         []     controller updates with a limit active
 * IADU sums every integration step's change; a command held between updates
 * changes only at updates, so this is the sum over updates.
 */
#include <math.h>
#include <string.h>

#include "run.h"

static int channel(const mq_run *run, const char *name)
{
    for (int c = 0; c < run->nch; c++)
        if (strcmp(run->names[c], name) == 0)
            return c;
    return -1;
}

static int signal_index(const mq_run *run, const char *name)
{
    int c = channel(run, name);
    return c >= run->signal0 && c < run->signal0 + run->nsignals ? c - run->signal0 : -1;
}

static void add(mq_run *run, const char *name, const char *unit, double value)
{
    if (run->nmetrics < MQ_MAX_METRICS)
        run->metrics[run->nmetrics++] = (mq_metric){ name, unit, value };
}

static double value(const mq_run *run, int k, int c)
{
    return run->data[(size_t)k * (size_t)run->nch + (size_t)c];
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
    static const char *const axes[3][3] = {
        { "rmse_x", "rx", "ref_x" }, { "rmse_y", "ry", "ref_y" }, { "rmse_z", "rz", "ref_z" }
    };
    const double deg = 180 / 3.14159265358979323846;
    run->nmetrics = 0;
    for (int a = 0; a < 3; a++) {
        int r = channel(run, axes[a][1]), ref = channel(run, axes[a][2]);
        if (r >= 0 && ref >= 0)
            add(run, axes[a][0], "m", rms_difference(run, r, ref));
    }
    int phi = signal_index(run, "phi_cmd"), thrust = signal_index(run, "thrust_cmd");
    if (phi >= 0)
        add(run, "iadu_phi", "deg", run->signal_iadu[phi] * deg);
    if (thrust >= 0)
        add(run, "iadu_thrust", "N", run->signal_iadu[thrust]);
    int roll = channel(run, "phi"), pitch = channel(run, "theta");
    if (roll >= 0 && pitch >= 0) {
        double tilt = 0;
        for (int k = 0; k < run->nsamples; k++) {
            double c = cos(value(run, k, roll)) * cos(value(run, k, pitch));
            tilt = fmax(tilt, acos(fmin(1, fmax(-1, c))));
        }
        add(run, "max_tilt", "deg", tilt * deg);
    }
    if (thrust >= 0)
        add(run, "max_thrust", "N", run->signal_max[thrust]);
    int limited = channel(run, "limited_updates");
    if (limited >= 0 && run->nsamples > 0)
        add(run, "limited_updates", "", value(run, run->nsamples - 1, limited));
}
