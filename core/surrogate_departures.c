/*
 * surrogate_departures.c - the departures of a fit: how the mean and the
 * variance of each output's surrogate, by the method's own moments,
 * depart from those of the samples it was fitted to, measured after the
 * fit (and warned about in its report) or anew after a load, and the
 * warning of one output; with the name of an output that messages give.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "rounding.h"
#include "surrogate_struct.h"

/* A surrogate's mean or variance this many standard errors of its
 * samples' mean or variance away from theirs is warned about: a correct
 * fit's moments follow its samples' far closer (they are fitted to them),
 * and a few standard errors on many outputs happen by chance. */
static const double MOMENT_SE = 4;

/* The name of output o of study, with its time for a series. */
void mq_surrogate_output_name(const mq_study *study, int o, char *buf, size_t len)
{
    int T = mq_study_times(study), S = mq_study_series(study);
    if (o < S * T) {
        char at[32];
        mq_study_format_time(study, mq_study_time(study, o % T), at, sizeof at);
        snprintf(buf, len, "%s at t = %s", mq_study_series_name(study, o / T), at);
    } else
        snprintf(buf, len, "%s", mq_study_scalar_name(study, o - S * T));
}

/* The kinds of departure the fit check tells apart, each with what it
 * means and what to do. */
enum { VARIANCE_ABOVE, VARIANCE_BELOW, MEAN_AWAY, DEPARTURE_KINDS };
static const struct {
    const char *moment, *how, *why;
} KINDS[DEPARTURE_KINDS] = {
    { "variance", "exceeds", "it comes from where no sample is, terms of high degree swinging "
      "in the tails; lower the degree or add samples" },
    { "variance", "falls short of", "the fit misses part of the response; raise the degree or "
      "add samples" },
    { "mean", "departs from", "the fit misses part of the response; raise the degree or add "
      "samples" },
};

/* The kind of departure of d, the first of the variance's and the mean's
 * beyond MOMENT_SE standard errors (its z and ratio into *z, *ratio), or
 * -1 for none. */
static int departure_kind(const departure *d, double *z, double *ratio)
{
    if (d->var_z > MOMENT_SE) {
        *z = d->var_z;
        *ratio = d->var_ratio;
        return d->var_ratio > 1 ? VARIANCE_ABOVE : VARIANCE_BELOW;
    }
    *z = d->mean_z;
    *ratio = d->mean_ratio;
    return d->mean_z > MOMENT_SE ? MEAN_AWAY : -1;
}

/* Measure into s->departures how the moments of each output's surrogate
 * (by the method's own moments) depart from those of its samples in;
 * nothing when the method gives no moments, the samples are too few, or
 * are no draws of the inputs' law (chosen points, a quadrature's): their
 * moments then estimate nothing. */
static void measure_departures(mq_surrogate *s, const fit_input *in)
{
    int n = in->data.n;
    double mean, var;
    if (mq_surrogate_exact_moments(s, s->self, 0, mq_surrogate_kept_expansion(s, 0), &mean,
                                   &var) != 0 || n < 10 || in->data.w || !in->data.drawn)
        return;
    for (int o = 0; o < s->nout; o++) {
        mq_sample_stats st;
        mq_sample_stats_compute(in->y + (size_t)o * (size_t)n, n, &st);
        mq_surrogate_exact_moments(s, s->self, o, mq_surrogate_kept_expansion(s, o), &mean,
                                   &var);
        if (mq_values_agree(n, in->y + (size_t)o * (size_t)n))
            continue; /* a constant up to rounding: nothing to check */
        departure *d = &s->departures[o];
        if (st.se_var > 0) {
            d->var_z = fabs(var - st.var) / st.se_var;
            d->var_ratio = var / st.var;
        }
        if (st.se_mean > 0) {
            d->mean_z = fabs(mean - st.mean) / st.se_mean;
            d->mean_ratio = st.mean != 0 ? mean / st.mean : NAN;
        }
    }
}

/* Warn in s's report, unless the method did, when the mean or the
 * variance of an output's surrogate departs from its samples' by more
 * than MOMENT_SE standard errors of theirs: one clause per kind, with how
 * many outputs and the one that departs most. A variance above comes from
 * where no sample is (terms of high degree in normal germs swinging in
 * the tails), which an error measured at the samples cannot see; a
 * variance below or a mean away, from a fit that misses part of the
 * response. A method's own warning covers every output. */
void mq_surrogate_check_moments_fit(mq_surrogate *s, const fit_input *in)
{
    if (s->report.warning[0]) {
        s->method_warned = 1;
        return;
    }
    measure_departures(s, in);
    char *w = s->report.warning;
    size_t len = sizeof s->report.warning;
    for (int kind = 0; kind < DEPARTURE_KINDS; kind++) {
        int count = 0, worst = 0;
        double worst_z = 0, worst_ratio = 0, z, ratio;
        for (int o = 0; o < s->nout; o++) {
            if (departure_kind(&s->departures[o], &z, &ratio) != kind)
                continue;
            if (count++ == 0 || z > worst_z) {
                worst = o;
                worst_z = z;
                worst_ratio = ratio;
            }
        }
        if (count == 0)
            continue;
        char name[96];
        mq_surrogate_output_name(s->study, worst, name, sizeof name);
        size_t at = strlen(w);
        snprintf(w + at, len - at, "%sthe %s of %d of %d outputs %s their samples' by more "
                 "than %g standard errors (most: %s, %.3g times): %s", at ? "; " : "",
                 KINDS[kind].moment, count, s->nout, KINDS[kind].how, MOMENT_SE, name,
                 worst_ratio, KINDS[kind].why);
    }
}

/* The departures of loaded s measured anew from its study's samples (none
 * when it keeps moments only); a saved warning with no output departing
 * was the method's own. */
void mq_surrogate_remeasure_departures(mq_surrogate *s)
{
    fit_input in;
    mq_error ignored;
    if (mq_study_keeps_samples(s->study) &&
        mq_fit_input_make(s->study, NULL, &in, &ignored) == MQ_OK) {
        if (!(s->ops->flags & MQ_SURROGATE_QUADRATURE))
            in.data.w = NULL; /* as the fit took them */
        measure_departures(s, &in);
        mq_fit_input_free(&in);
    }
    double z, ratio;
    int departs = 0;
    for (int o = 0; o < s->nout && !departs; o++)
        departs = departure_kind(&s->departures[o], &z, &ratio) >= 0;
    s->method_warned = s->report.warning[0] && !departs;
}

int mq_surrogate_output_warning(const mq_surrogate *s, int o, char *buf, size_t len)
{
    double z, ratio;
    int kind = o >= 0 && o < s->nout ? departure_kind(&s->departures[o], &z, &ratio) : -1;
    if (kind < 0 && !s->method_warned)
        return 0;
    char name[96];
    mq_surrogate_output_name(s->study, o, name, sizeof name);
    if (kind < 0)
        snprintf(buf, len, "the fit of %s: %s", name, s->report.warning);
    else
        snprintf(buf, len, "the %s of %s %s its samples' by more than %g standard errors (%.3g "
                 "times): %s", KINDS[kind].moment, name, KINDS[kind].how, MOMENT_SE, ratio,
                 KINDS[kind].why);
    return 1;
}
