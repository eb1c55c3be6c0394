/* run.c - the record of a simulation: allocation, samples, queries. */
#include <stdlib.h>
#include <string.h>

#include "run.h"
#include "suggest.h"

/* The largest record one run may allocate. */
#define MAX_RECORD_BYTES (1ull << 30)

/* A copy of s at dst; returns the end of the copy. */
static char *copy_to(char *dst, const char *s, const char **out)
{
    size_t len = strlen(s) + 1;
    memcpy(dst, s, len);
    *out = dst;
    return dst + len;
}

/* Copy every list's channels, names and units into one allocation. */
static mq_errcode alloc_channels(mq_run *run, int nlists, const mq_channel *const *lists,
                                 const int *counts)
{
    size_t bytes = 0;
    for (int l = 0; l < nlists; l++)
        for (int i = 0; i < counts[l]; i++)
            bytes += strlen(lists[l][i].name) + strlen(lists[l][i].unit) + 2;
    run->channels = malloc(sizeof(mq_channel) * (size_t)run->nch + bytes);
    if (!run->channels)
        return MQ_ERR_NOMEM;
    char *dst = (char *)(run->channels + run->nch);
    int c = 0;
    for (int l = 0; l < nlists; l++)
        for (int i = 0; i < counts[l]; i++, c++) {
            run->channels[c] = lists[l][i];
            dst = copy_to(dst, lists[l][i].name, &run->channels[c].name);
            dst = copy_to(dst, lists[l][i].unit, &run->channels[c].unit);
        }
    return MQ_OK;
}

mq_run *mq_run_alloc(int nlists, const mq_channel *const *lists, const int *counts,
                     int signal_list, long long cap, const mq_record_place *place,
                     mq_error *err)
{
    int nch = 0, signal0 = 0;
    for (int l = 0; l < nlists; l++) {
        if (l == signal_list)
            signal0 = nch;
        nch += counts[l];
    }
    double bytes = (double)cap * (nch + 1) * sizeof(double);
    if (bytes > (double)MAX_RECORD_BYTES) {
        mq_error_set(err, MQ_ERR_NOMEM,
                     "duration: the record would take %.3g GiB (%lld samples of %d channels), "
                     "more than the %.3g GiB limit; shorten the duration or lower output_rate",
                     bytes / (1 << 30), cap, nch, (double)MAX_RECORD_BYTES / (1 << 30));
        return NULL;
    }
    mq_run *run = calloc(1, sizeof *run);
    int ns = counts[signal_list];
    if (run) {
        run->cap = (int)cap;
        run->nch = nch;
        run->signal0 = signal0;
        run->nsignals = ns;
        run->times = malloc(sizeof(double) * (size_t)cap);
        run->series = malloc(sizeof(double *) * (size_t)(nch > 0 ? nch : 1));
        if (!place)
            run->data = malloc(sizeof(double) * (size_t)cap * (size_t)(nch > 0 ? nch : 1));
        run->signal_iadu = calloc((size_t)(ns > 0 ? ns : 1), sizeof(double));
        run->signal_max = calloc((size_t)(ns > 0 ? ns : 1), sizeof(double));
    }
    if (!run || !run->times || !run->series || (!place && !run->data) || !run->signal_iadu ||
        !run->signal_max || alloc_channels(run, nlists, lists, counts) != MQ_OK) {
        mq_run_free(run);
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the record of %lld samples", cap);
        return NULL;
    }
    for (int c = 0; c < nch; c++)
        run->series[c] = place ? place->series[c] : run->data + (size_t)c * (size_t)cap;
    return run;
}

void mq_run_record(mq_run *run, double t, const double *row)
{
    for (int c = 0; c < run->nch; c++)
        run->series[c][run->nsamples] = row[c];
    run->times[run->nsamples++] = t;
}

void mq_run_free(mq_run *run)
{
    if (!run)
        return;
    free(run->channels);
    free(run->times);
    free(run->series);
    free(run->data);
    free(run->signal_iadu);
    free(run->signal_max);
    free(run);
}

mq_run_status mq_run_get_status(const mq_run *run)
{
    return run->status;
}

const char *mq_run_reason(const mq_run *run)
{
    return run->reason;
}

double mq_run_end_time(const mq_run *run)
{
    return run->t_end;
}

double mq_run_step(const mq_run *run)
{
    return run->dt;
}

int mq_run_samples(const mq_run *run)
{
    return run->nsamples;
}

int mq_run_channels(const mq_run *run)
{
    return run->nch;
}

const char *mq_run_channel_name(const mq_run *run, int c)
{
    return c >= 0 && c < run->nch ? run->channels[c].name : NULL;
}

const mq_channel *mq_run_channel(const mq_run *run, int c)
{
    return c >= 0 && c < run->nch ? &run->channels[c] : NULL;
}

static const char *channel_at(const void *list, int i)
{
    return ((const mq_run *)list)->channels[i].name;
}

int mq_run_channel_index(const mq_run *run, const char *name, mq_error *err)
{
    for (int c = 0; c < run->nch; c++)
        if (strcmp(run->channels[c].name, name) == 0)
            return c;
    char hint[96];
    mq_suggest_phrase(hint, sizeof hint, name, channel_at, run, run->nch);
    mq_error_set(err, MQ_ERR_NOTFOUND, "no channel '%s'%s", name, hint);
    return -1;
}

double mq_run_time(const mq_run *run, int k)
{
    return run->times[k];
}

double mq_run_value(const mq_run *run, int k, int c)
{
    return run->series[c][k];
}

int mq_run_metric_count(const mq_run *run)
{
    return run->nmetrics;
}

const char *mq_run_metric_name(const mq_run *run, int i)
{
    return i >= 0 && i < run->nmetrics ? run->metrics[i].name : NULL;
}

const char *mq_run_metric_unit(const mq_run *run, int i)
{
    return i >= 0 && i < run->nmetrics ? run->metrics[i].unit : NULL;
}

double mq_run_metric_value(const mq_run *run, int i)
{
    return i >= 0 && i < run->nmetrics ? run->metrics[i].value : 0;
}
