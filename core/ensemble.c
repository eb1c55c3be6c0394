/*
 * ensemble.c - a scenario run at every point of a design, in parallel.
 *
 * Workers take sample indices from a shared counter; each resolves the
 * random inputs of its sample into plain parameter values on its own copies
 * of the parameter sets and runs the simulation, which records the kept
 * channels straight into the sample's row of the study (the worker is the
 * first to touch that memory); the metrics follow them. Nothing depends on
 * which worker ran which sample, so the study is the same for any number of
 * threads.
 */
#define _DEFAULT_SOURCE /* madvise */
#include <math.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "blas_threads.h"
#include "mavuq/uq.h"
#include "run.h"
#include "study_row.h"

/* The largest study an ensemble may allocate. */

/* What every worker shares. */
typedef struct {
    const mq_ensemble_spec *spec;
    const mq_design *design;
    mq_study *study;
    int nch, ntimes, nmetrics;
    int *channel;            /* run channel of each recorded series */
    int nrun, nspare;        /* the run's channels, and those the study leaves out */
    int *slot;               /* per run channel: its series in a row (the first), or -1 */
    mq_progress_fn progress;
    void *ctx;
    const volatile sig_atomic_t *interrupt;
    pthread_mutex_t lock;    /* guards next, finished and progress calls */
    int start, next, end;    /* the samples start .. end - 1 to run, next the next one */
    int finished, interrupted;
} shared;

/* One worker's parameter copies, input values and where its run records. */
typedef struct {
    shared *sh;
    mq_params *part[MQ_PARTS];
    double *values;
    double **series;         /* per run channel: where the sample's run records it */
    double *spare;           /* the samples of the channels the study leaves out */
} worker;

/* The parameters of part MQ_PART_* of the spec's loop (NULL when absent). */
static const mq_params *spec_part(const mq_ensemble_spec *spec, int part)
{
    int j = part - MQ_PART_DISTURBANCE;
    return part == MQ_PART_PLANT           ? spec->loop.plant_params
           : part == MQ_PART_CONTROLLER    ? spec->loop.controller_params
           : j < spec->loop.ndisturbances ? spec->loop.disturbance_params[j]
                                           : NULL;
}

static const mq_component *spec_component(const mq_ensemble_spec *spec, int part)
{
    return part == MQ_PART_PLANT        ? spec->loop.plant
           : part == MQ_PART_CONTROLLER ? spec->loop.controller
                                        : spec->loop.disturbance[part - MQ_PART_DISTURBANCE];
}

/* Give every bound parameter of w its value at germ point xi. */
static mq_errcode resolve(worker *w, const double *xi, mq_error *err)
{
    const mq_ensemble_spec *spec = w->sh->spec;
    mq_space_values(mq_study_space(w->sh->study), xi, w->values);
    for (int b = 0; b < spec->nbindings; b++) {
        const mq_binding *bd = &spec->bindings[b];
        mq_params *p = w->part[bd->part];
        mq_value cur = mq_params_get(p, bd->param);
        double buf[64], *v = cur.n <= 64 ? buf : malloc(sizeof(double) * (size_t)cur.n);
        if (!v)
            return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        memcpy(v, cur.v, sizeof(double) * (size_t)cur.n);
        v[bd->element] = bd->offset + (bd->scale == 0 ? 1 : bd->scale) * w->values[bd->input];
        mq_error inner;
        mq_errcode rc = mq_params_set(p, bd->param, v, cur.n, &inner);
        if (v != buf)
            free(v);
        if (rc != MQ_OK)
            return mq_error_set(err, rc, "%s: %s", spec_component(spec, bd->part)->name,
                                inner.msg);
    }
    return MQ_OK;
}

/* The loop of worker w for sample i: the spec's loop with w's parameter
 * copies and the sample's own random stream. */
static mq_loop worker_loop(const worker *w, int i)
{
    mq_loop loop = w->sh->spec->loop;
    if (!loop.nominal_plant_params) /* the controller is designed for the nominal plant */
        loop.nominal_plant_params = loop.plant_params;
    loop.plant_params = w->part[MQ_PART_PLANT];
    loop.controller_params = w->part[MQ_PART_CONTROLLER];
    for (int j = 0; j < loop.ndisturbances; j++)
        loop.disturbance_params[j] = w->part[MQ_PART_DISTURBANCE + j];
    loop.stream = mq_random_word(w->sh->spec->seed, (uint64_t)w->sh->spec->first + (uint64_t)i);
    return loop;
}

/* The place of row's series for the run: each kept channel in the row,
 * the others in w's spare memory. */
static mq_record_place row_place(worker *w, double *row)
{
    const shared *sh = w->sh;
    size_t nt = (size_t)sh->ntimes;
    for (int c = 0, spare = 0; c < sh->nrun; c++)
        w->series[c] = sh->slot[c] >= 0 ? row + (size_t)sh->slot[c] * nt
                                        : w->spare + (size_t)spare++ * nt;
    return (mq_record_place){ sh->nrun, sh->ntimes, w->series };
}

/* Run sample i; store its outputs or why it failed. Returns 0, or 1 when
 * the run was interrupted (the sample stays pending). */
static int run_sample(worker *w, int i)
{
    shared *sh = w->sh;
    const double *xi = sh->design->xi + (size_t)i * (size_t)sh->design->d;
    mq_error err;
    mq_run *run = NULL;
    mq_loop loop = worker_loop(w, i);
    double *row = mq_study_row(sh->study, i);
    mq_record_place place = row_place(w, row);
    if (resolve(w, xi, &err) != MQ_OK ||
        mq_sim_record(&loop, sh->spec->settings, sh->interrupt, &place, &run, &err) != MQ_OK) {
        mq_study_fail(sh->study, i, err.msg);
        return 0;
    }
    int interrupted = mq_run_get_status(run) == MQ_RUN_INTERRUPTED;
    if (interrupted) {
        /* stays pending */
    } else if (mq_run_get_status(run) != MQ_RUN_COMPLETED) {
        mq_study_fail(sh->study, i, mq_run_reason(run));
    } else if (mq_run_samples(run) != sh->ntimes || mq_run_metric_count(run) != sh->nmetrics) {
        char why[160];
        snprintf(why, sizeof why, "the run recorded %d samples and %d metrics, expected %d and %d "
                 "as the nominal run", mq_run_samples(run), mq_run_metric_count(run), sh->ntimes,
                 sh->nmetrics);
        mq_study_fail(sh->study, i, why);
    } else {
        size_t nt = (size_t)sh->ntimes;
        for (int s = 0; s < sh->nch; s++) /* a channel kept twice: the series recorded */
            if (sh->slot[sh->channel[s]] != s)
                memcpy(row + s * nt, row + (size_t)sh->slot[sh->channel[s]] * nt,
                       sizeof(double) * nt);
        for (int m = 0; m < sh->nmetrics; m++)
            row[(size_t)sh->nch * nt + (size_t)m] = mq_run_metric_value(run, m);
        mq_study_row_done(sh->study, i);
    }
    mq_run_free(run);
    return interrupted;
}

static void *work(void *arg)
{
    worker *w = arg;
    shared *sh = w->sh;
    for (;;) {
        pthread_mutex_lock(&sh->lock);
        int stop = sh->interrupted || (sh->interrupt && *sh->interrupt);
        int i = stop ? sh->end : sh->next++;
        if (stop)
            sh->interrupted = 1;
        pthread_mutex_unlock(&sh->lock);
        if (i >= sh->end)
            return NULL;
        int interrupted = run_sample(w, i);
        pthread_mutex_lock(&sh->lock);
        if (interrupted)
            sh->interrupted = 1;
        else if (sh->progress)
            sh->progress(sh->ctx, ++sh->finished, sh->end - sh->start);
        else
            ++sh->finished;
        pthread_mutex_unlock(&sh->lock);
    }
}

/* The nominal run, at the germ origin: it fixes the shape of the outputs. */
static mq_errcode nominal_run(const mq_ensemble_spec *spec, mq_run **out, mq_error *err)
{
    mq_error inner;
    mq_errcode rc = mq_sim_run(&spec->loop, spec->settings, NULL, out, &inner);
    if (rc != MQ_OK)
        return mq_error_set(err, rc, "%s", inner.msg);
    if (mq_run_get_status(*out) != MQ_RUN_COMPLETED) {
        rc = mq_error_set(err, MQ_ERR_MODEL, "the nominal run (every input at its germ's origin) "
                          "failed: %s", mq_run_reason(*out));
        mq_run_free(*out);
        *out = NULL;
    }
    return rc;
}

mq_errcode mq_ensemble_check(const mq_ensemble_spec *spec, int n, mq_error *err)
{
    mq_run *nominal;
    mq_errcode rc = nominal_run(spec, &nominal, err);
    if (rc != MQ_OK)
        return rc;
    int nch = spec->channels ? spec->nchannels : mq_run_channels(nominal);
    double nout = (double)nch * mq_run_samples(nominal) + mq_run_metric_count(nominal);
    double bytes = (double)n * nout * sizeof(double);
    mq_run_free(nominal);
    if (bytes > MQ_STUDY_MAX_BYTES)
        return mq_error_set(err, MQ_ERR_NOMEM, "samples: the outputs would take %.3g GiB (%d "
                            "samples of %.0f outputs), more than the %.3g GiB limit; use fewer "
                            "samples or record fewer channels", bytes / (1 << 30), n, nout,
                            MQ_STUDY_MAX_BYTES / (1 << 30));
    return MQ_OK;
}

/* Resolve the recorded channels of the spec in run; names into names. */
static mq_errcode pick_channels(const mq_ensemble_spec *spec, const mq_run *run, int *channel,
                                const char **names, mq_error *err)
{
    int n = spec->channels ? spec->nchannels : mq_run_channels(run);
    for (int s = 0; s < n; s++) {
        mq_error inner;
        channel[s] = spec->channels ? mq_run_channel_index(run, spec->channels[s], &inner) : s;
        if (channel[s] < 0)
            return mq_error_set(err, MQ_ERR_NOTFOUND, "outputs[%d]: %s", s + 1, inner.msg);
        names[s] = mq_run_channel_name(run, channel[s]);
    }
    return MQ_OK;
}

/* Each run channel's series in a row (the first that keeps it, or -1)
 * into sh->slot, and how many the study leaves out. */
static void find_slots(shared *sh)
{
    sh->nspare = 0;
    for (int c = 0; c < sh->nrun; c++)
        sh->slot[c] = -1;
    for (int s = sh->nch - 1; s >= 0; s--)
        sh->slot[sh->channel[s]] = s;
    for (int c = 0; c < sh->nrun; c++)
        sh->nspare += sh->slot[c] < 0;
}

/* Ask for huge pages under the n rows of study s: the workers that first
 * write them (or the gathering of the ranks' shares) then fault in 2 MiB
 * at a time rather than 4 KiB (Linux; elsewhere nothing). */
static void advise_huge_pages(mq_study *s, int n)
{
#ifdef MADV_HUGEPAGE
    const uintptr_t huge = (uintptr_t)2 << 20;
    uintptr_t lo = (uintptr_t)mq_study_row(s, 0), hi = (uintptr_t)mq_study_row(s, n);
    lo = (lo + huge - 1) & ~(huge - 1);
    hi &= ~(huge - 1);
    if (hi > lo)
        madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#else
    (void)s, (void)n;
#endif
}

/* Start the workers (already holding their copies) and wait for them. */
static void run_workers(worker *ws, int threads)
{
    pthread_t *tid = malloc(sizeof(pthread_t) * (size_t)threads);
    int started = 0;
    for (int t = 1; tid && t < threads; t++)
        if (pthread_create(&tid[t], NULL, work, &ws[t]) == 0)
            started = t;
        else
            break;
    work(&ws[0]); /* the calling thread works too */
    for (int t = 1; t <= started; t++)
        pthread_join(tid[t], NULL);
    free(tid);
}

/* Copies of the parameter sets and the record's places for each worker. */
static mq_errcode make_workers(shared *sh, worker *ws, int threads, mq_error *err)
{
    for (int t = 0; t < threads; t++) {
        ws[t].sh = sh;
        ws[t].series = malloc(sizeof(double *) * (size_t)(sh->nrun + 1));
        ws[t].spare = malloc(sizeof(double) * ((size_t)sh->nspare * (size_t)sh->ntimes + 1));
        ws[t].values = malloc(sizeof(double) * (size_t)(sh->spec->ninputs + 1));
        int ok = ws[t].series && ws[t].spare && ws[t].values;
        for (int part = 0; part < MQ_PARTS; part++) {
            const mq_params *p = spec_part(sh->spec, part);
            ws[t].part[part] = p ? mq_params_copy(p) : NULL;
            ok &= !p || ws[t].part[part];
        }
        if (!ok)
            return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the workers");
    }
    return MQ_OK;
}

static void free_workers(worker *ws, int threads)
{
    for (int t = 0; t < threads; t++) {
        for (int part = 0; part < MQ_PARTS; part++)
            mq_params_free(ws[t].part[part]);
        free(ws[t].values);
        free(ws[t].series);
        free(ws[t].spare);
    }
    free(ws);
}

mq_errcode mq_ensemble_run(const mq_ensemble_spec *spec, const mq_design *design, int threads,
                           mq_progress_fn progress, void *ctx,
                           const volatile sig_atomic_t *interrupt, mq_ensemble_status *status,
                           mq_study **out, mq_error *err)
{
    *out = NULL;
    if (design->d != spec->ninputs)
        return mq_error_set(err, MQ_ERR_INVALID, "design: expected %d dimensions (one per "
                            "random input), got %d", spec->ninputs, design->d);
    if (threads < 0 || threads > 1024)
        return mq_error_set(err, MQ_ERR_INVALID, "threads: expected a number in [0, 1024] "
                            "(0: every core), got %d", threads);
    if (threads == 0) {
        long cores = sysconf(_SC_NPROCESSORS_ONLN);
        threads = cores > 0 ? (int)cores : 1;
    }
    int lo = spec->hi > 0 ? spec->lo : 0, hi = spec->hi > 0 ? spec->hi : design->n;
    if (lo < 0 || lo > hi || hi > design->n)
        return mq_error_set(err, MQ_ERR_INVALID, "samples: expected a range within the %d of "
                            "the design, got %d .. %d", design->n, lo + 1, hi);
    if (threads > hi - lo)
        threads = hi > lo ? hi - lo : 1;
    mq_run *nominal;
    mq_errcode rc = nominal_run(spec, &nominal, err);
    if (rc != MQ_OK)
        return rc;
    int nch = spec->channels ? spec->nchannels : mq_run_channels(nominal);
    int ntimes = mq_run_samples(nominal), nmetrics = mq_run_metric_count(nominal);
    int nrun = mq_run_channels(nominal);
    int *channel = malloc(sizeof(int) * (size_t)(nch + nrun + 1));
    const char **names = malloc(sizeof(char *) * 2 * (size_t)(nch + nmetrics + 1));
    const char **units = names + nch + nmetrics + 1;
    double *times = malloc(sizeof(double) * (size_t)(ntimes + 1));
    worker *ws = calloc((size_t)threads, sizeof *ws);
    shared sh = { spec, design, NULL, nch, ntimes, nmetrics, channel, nrun, 0, channel + nch,
                  progress, ctx, interrupt, PTHREAD_MUTEX_INITIALIZER, lo, lo, hi, 0, 0 };
    if (!channel || !names || !times || !ws)
        rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    if (rc == MQ_OK)
        rc = pick_channels(spec, nominal, channel, names, err);
    if (rc == MQ_OK) {
        find_slots(&sh);
        for (int k = 0; k < ntimes; k++)
            times[k] = mq_run_time(nominal, k);
        for (int c = 0; c < nch; c++)
            units[c] = mq_run_channel(nominal, channel[c])->unit;
        for (int m = 0; m < nmetrics; m++) {
            names[nch + m] = mq_run_metric_name(nominal, m);
            units[nch + m] = mq_run_metric_unit(nominal, m);
        }
        mq_study_shape shape = { ntimes, times, nch, names, units, nmetrics, names + nch,
                                 units + nch, spec->inputs, spec->input_names,
                                 spec->correlation };
        sh.study = mq_study_new(design, &shape, MQ_STUDY_MAX_BYTES, err);
        if (sh.study)
            advise_huge_pages(sh.study, design->n);
        rc = sh.study ? make_workers(&sh, ws, threads, err) : err->code;
    }
    if (rc == MQ_OK) {
        /* the workers are the parallelism: the BLAS runs on one thread meanwhile */
        int blas = mq_blas_threads_set(1);
        run_workers(ws, threads);
        if (blas > 0)
            mq_blas_threads_set(blas);
    }
    if (ws)
        free_workers(ws, threads);
    mq_run_free(nominal);
    free(channel);
    free(names);
    free(times);
    pthread_mutex_destroy(&sh.lock);
    if (rc != MQ_OK) {
        mq_study_free(sh.study);
        return rc;
    }
    *status = sh.interrupted ? MQ_ENSEMBLE_INTERRUPTED : MQ_ENSEMBLE_COMPLETED;
    *out = sh.study;
    return MQ_OK;
}
