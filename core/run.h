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
    double dt;             /* the integration step */
    int nsamples, cap, nch;
    mq_channel *channels;  /* nch channels, in one block with their names and units */
    double *times;     /* cap output times */
    double **series;   /* per channel: its cap samples, in data or where the caller said */
    double *data;      /* the samples the run keeps itself, channel after channel, or NULL */
    int signal0, nsignals;       /* the controller's signals among the channels */
    double *signal_iadu;         /* per signal: sum of |change| over every step */
    double *signal_max;          /* per signal: largest value at any step */
    int nmetrics;
    mq_metric metrics[MQ_MAX_METRICS];
};

/* Where a caller has a run record its channels: nch channels of cap
 * samples, channel c's at series[c] (memory that outlives the run). */
typedef struct {
    int nch;
    long long cap;
    double *const *series;
} mq_record_place;

/* A run with room for cap samples of the channels of nlists lists
 * (counts[l] channels each, copied); the signals are list `signal_list`.
 * The samples go to place (of as many channels and samples) or, when
 * place is NULL, to the run's own memory. NULL with err set, saying how
 * large the record would be when it is too large. */
mq_run *mq_run_alloc(int nlists, const mq_channel *const *lists, const int *counts,
                     int signal_list, long long cap, const mq_record_place *place,
                     mq_error *err);
/* Append one sample: time t and nch values. */
void mq_run_record(mq_run *run, double t, const double *row);
/* Fill run->metrics from the record and the signal accumulators. */
void mq_run_compute_metrics(mq_run *run);
/* mq_sim_run recording into place (NULL: the run's own memory); a place
 * whose size is not the record's is refused (MQ_ERR_INVALID). */
mq_errcode mq_sim_record(const mq_loop *loop, const mq_params *settings,
                         const volatile sig_atomic_t *interrupt, const mq_record_place *place,
                         mq_run **out, mq_error *err);
/* mq_sim_record of loops[0 .. n - 1] (n <= MQ_BATCH, loops of the same
 * components, their parameters free), each recording into places[l]: the
 * runs are integrated together when the plant has batched ops, and are
 * bit for bit those mq_sim_record makes. Lane l's outcome: rc[l], and
 * out[l] (a run) or err[l]. */
void mq_sim_record_batch(const mq_loop *const *loops, int n, const mq_params *settings,
                         const volatile sig_atomic_t *interrupt, const mq_record_place *places,
                         mq_run **out, mq_errcode *rc, mq_error *err);

#endif
