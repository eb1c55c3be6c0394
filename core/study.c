/*
 * study.c - the outputs of every sample of a design: stored by sample
 * index, marked done or failed, and fitted by a PCE on the done samples.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/uq.h"
#include "suggest.h"

struct mq_study {
    mq_design design;          /* a copy */
    int ntimes, nseries, nscalars, nout;
    double *times;
    char **names;              /* nseries + nscalars */
    double *Y;                 /* n rows of nout outputs: each sample's outputs together,
                                  so that workers writing neighbouring samples do not
                                  share cache lines */
    signed char *state;        /* 0 pending, 1 done, -1 failed */
    char **reason;             /* per failed sample */
};

/* A malloc'd copy of s, or NULL. */
static char *copy_string(const char *s)
{
    size_t len = strlen(s) + 1;
    char *c = malloc(len);
    if (c)
        memcpy(c, s, len);
    return c;
}

mq_study *mq_study_new(const mq_design *design, int ntimes, const double *times, int nseries,
                       const char *const *series_names, int nscalars,
                       const char *const *scalar_names, double max_bytes, mq_error *err)
{
    int n = design->n, d = design->d, nout = nseries * ntimes + nscalars;
    double bytes = (double)n * nout * sizeof(double);
    if (bytes > max_bytes) {
        mq_error_set(err, MQ_ERR_NOMEM,
                     "samples: the outputs would take %.3g GiB (%d samples of %d outputs), more "
                     "than the %.3g GiB limit; use fewer samples or record fewer channels",
                     bytes / (1 << 30), n, nout, max_bytes / (1 << 30));
        return NULL;
    }
    mq_study *s = calloc(1, sizeof *s);
    int nnames = nseries + nscalars;
    if (s) {
        s->design.n = n;
        s->design.d = d;
        s->ntimes = ntimes;
        s->nseries = nseries;
        s->nscalars = nscalars;
        s->nout = nout;
        s->design.xi = malloc(sizeof(double) * (size_t)n * (size_t)(d > 0 ? d : 1));
        s->design.w = design->w ? malloc(sizeof(double) * (size_t)n) : NULL;
        s->times = malloc(sizeof(double) * (size_t)(ntimes > 0 ? ntimes : 1));
        s->names = calloc((size_t)(nnames > 0 ? nnames : 1), sizeof(char *));
        s->Y = malloc(sizeof(double) * (size_t)n * (size_t)(nout > 0 ? nout : 1));
        s->state = calloc((size_t)(n > 0 ? n : 1), 1);
        s->reason = calloc((size_t)(n > 0 ? n : 1), sizeof(char *));
    }
    int ok = s && s->design.xi && (!design->w || s->design.w) && s->times && s->names && s->Y &&
             s->state && s->reason;
    for (int j = 0; ok && j < nnames; j++)
        ok = (s->names[j] = copy_string(j < nseries ? series_names[j]
                                                    : scalar_names[j - nseries])) != NULL;
    if (!ok) {
        mq_study_free(s);
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %d samples of %d outputs", n, nout);
        return NULL;
    }
    memcpy(s->design.xi, design->xi, sizeof(double) * (size_t)n * (size_t)d);
    if (design->w)
        memcpy(s->design.w, design->w, sizeof(double) * (size_t)n);
    if (ntimes > 0)
        memcpy(s->times, times, sizeof(double) * (size_t)ntimes);
    return s;
}

void mq_study_free(mq_study *s)
{
    if (!s)
        return;
    for (int j = 0; s->names && j < s->nseries + s->nscalars; j++)
        free(s->names[j]);
    for (int i = 0; s->reason && i < s->design.n; i++)
        free(s->reason[i]);
    mq_design_free(&s->design);
    free(s->times);
    free(s->names);
    free(s->Y);
    free(s->state);
    free(s->reason);
    free(s);
}

void mq_study_set(mq_study *s, int i, const double *outputs)
{
    memcpy(s->Y + (size_t)i * (size_t)s->nout, outputs, sizeof(double) * (size_t)s->nout);
    s->state[i] = 1;
}

void mq_study_fail(mq_study *s, int i, const char *reason)
{
    free(s->reason[i]);
    s->reason[i] = copy_string(reason);
    s->state[i] = -1;
}

int mq_study_samples(const mq_study *s)
{
    return s->design.n;
}

int mq_study_dim(const mq_study *s)
{
    return s->design.d;
}

const double *mq_study_point(const mq_study *s, int i)
{
    return s->design.xi + (size_t)i * (size_t)s->design.d;
}

int mq_study_times(const mq_study *s)
{
    return s->ntimes;
}

double mq_study_time(const mq_study *s, int k)
{
    return s->times[k];
}

int mq_study_series(const mq_study *s)
{
    return s->nseries;
}

const char *mq_study_series_name(const mq_study *s, int j)
{
    return s->names[j];
}

int mq_study_scalars(const mq_study *s)
{
    return s->nscalars;
}

const char *mq_study_scalar_name(const mq_study *s, int j)
{
    return s->names[s->nseries + j];
}

int mq_study_outputs(const mq_study *s)
{
    return s->nout;
}

static const char *name_at(const void *list, int i)
{
    return ((const mq_study *)list)->names[i];
}

mq_errcode mq_study_find(const mq_study *s, const char *name, int *series, int *index,
                         mq_error *err)
{
    for (int j = 0; j < s->nseries + s->nscalars; j++)
        if (strcmp(s->names[j], name) == 0) {
            *series = j < s->nseries;
            *index = j < s->nseries ? j : j - s->nseries;
            return MQ_OK;
        }
    char hint[96];
    mq_suggest_phrase(hint, sizeof hint, name, name_at, s, s->nseries + s->nscalars);
    return mq_error_set(err, MQ_ERR_NOTFOUND, "no output '%s'%s", name, hint);
}

mq_errcode mq_study_time_index(const mq_study *s, double t, int *k, mq_error *err)
{
    int n = s->ntimes;
    double first = s->times[0], last = s->times[n - 1];
    double period = n > 1 ? (last - first) / (n - 1) : 0;
    if (!(t >= first - period && t <= last + period))
        return mq_error_set(err, MQ_ERR_INVALID, "t: expected a time in [%g, %g], got %g", first,
                            last, t);
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (s->times[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    *k = fabs(s->times[hi] - t) < fabs(t - s->times[lo]) ? hi : lo;
    return MQ_OK;
}

const double *mq_study_weights(const mq_study *s)
{
    return s->design.w;
}

int mq_study_state(const mq_study *s, int i)
{
    return s->state[i];
}

const char *mq_study_reason(const mq_study *s, int i)
{
    return s->state[i] < 0 && s->reason[i] ? s->reason[i] : "";
}

int mq_study_done(const mq_study *s)
{
    int done = 0;
    for (int i = 0; i < s->design.n; i++)
        done += s->state[i] == 1;
    return done;
}

int mq_study_column(const mq_study *s, int o, double *y)
{
    int m = 0;
    for (int i = 0; i < s->design.n; i++)
        if (s->state[i] == 1)
            y[m++] = s->Y[(size_t)i * (size_t)s->nout + (size_t)o];
    return m;
}

mq_pce *mq_study_fit(const mq_study *s, const mq_basis *b, double *cond, mq_error *err)
{
    int n = s->design.n, d = s->design.d, done = mq_study_done(s);
    if (s->design.w && done < n) {
        mq_error_set(err, MQ_ERR_INVALID,
                     "samples: projection needs every quadrature point, but %d of %d failed or "
                     "did not run", n - done, n);
        return NULL;
    }
    /* the done samples, outputs column-major as the fits take them */
    size_t m = (size_t)(done > 0 ? done : 1), nout = (size_t)s->nout;
    double *xi = malloc(sizeof(double) * m * (size_t)(d > 0 ? d : 1));
    double *Y = malloc(sizeof(double) * m * nout);
    mq_pce *p = NULL;
    if (xi && Y) {
        size_t r = 0;
        for (int i = 0; i < n; i++) {
            if (s->state[i] != 1)
                continue;
            memcpy(xi + r * (size_t)d, mq_study_point(s, i), sizeof(double) * (size_t)d);
            const double *row = s->Y + (size_t)i * nout;
            for (size_t o = 0; o < nout; o++)
                Y[o * m + r] = row[o];
            r++;
        }
        if (s->design.w) {
            if (cond)
                *cond = 1;
            p = mq_pce_projection(b, &s->design, s->nout, Y, err);
        } else {
            p = mq_pce_regression(b, done, xi, s->nout, Y, cond, err);
        }
    } else {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the fit");
    }
    free(xi);
    free(Y);
    return p;
}
