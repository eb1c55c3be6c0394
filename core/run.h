/* run.h - the record of a simulation (core-private). */
#ifndef MQ_RUN_H
#define MQ_RUN_H

#include "mavuq/mavuq.h"

enum { MQ_MAX_METRICS = 16 };

typedef struct {
    const char *name, *unit;
    double value;
} mq_metric;

struct mq_run {
    mq_run_status status;
    char reason[MQ_ERRMSG_SIZE];
    double t_end;
    int nsamples, cap, nch;
    mq_channel *channels;  /* nch channels, in one block with their names and units */
    double *times;     /* cap output times */
    double *data;      /* cap rows of nch values */
    int signal0, nsignals;       /* the controller's signals among the channels */
    double *signal_iadu;         /* per signal: sum of |change| over every step */
    double *signal_max;          /* per signal: largest value at any step */
    int nmetrics;
    mq_metric metrics[MQ_MAX_METRICS];
};

/* A run with room for cap samples of the channels of nlists lists
 * (counts[l] channels each, copied); the signals are list `signal_list`.
 * NULL with err set, saying how large the record would be when it is too
 * large. */
mq_run *mq_run_alloc(int nlists, const mq_channel *const *lists, const int *counts,
                     int signal_list, long long cap, mq_error *err);
/* Append one sample: time t and nch values. */
void mq_run_record(mq_run *run, double t, const double *row);
/* Fill run->metrics from the record and the signal accumulators. */
void mq_run_compute_metrics(mq_run *run);

#endif
