/*
 * scenario_model.c - a scenario as a model of the engine (engine.h).
 *
 * Each worker has its own copies of the parameter sets, the mission's
 * among them; a sample resolves its random inputs into plain parameter
 * values on them (and, when the mission has random inputs, makes the
 * worker's mission of its resolved speed and waypoints) and runs the
 * closed loop, which records the kept channels straight into the sample's
 * row (the worker is the first to touch that memory); the kept metrics
 * follow them. The settings are the spec's for every sample: the duration made
 * from the nominal mission gives every sample the same output times. Its
 * fingerprint is the text of the loop's components, their parameters, the
 * mission's, the sensor's (when the loop has one), the settings, the
 * bindings, the outputs named and which plant the controller is designed
 * for.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/engine.h"
#include "run.h"
#include "suggest.h"

/* One worker's parameter copies and where its run records. */
typedef struct {
    mq_params *part[MQ_PARTS];
    mq_mission *mission;     /* of part[MQ_PART_MISSION] when it has random inputs */
    double **series;         /* per run channel: where the sample's run records it */
    double *spare;           /* the samples of the channels the study leaves out */
} worker;

typedef struct {
    mq_model model;
    const mq_ensemble_spec *spec;
    char *fingerprint;
    int mission_bound;       /* some binding is the mission's */
    /* made by open */
    mq_run *nominal;
    int nch, ntimes, nmetrics, nkept;
    int *channel;            /* run channel of each recorded series */
    int *metric;             /* run metric of each kept scalar (nkept of them) */
    int nrun, nspare;        /* the run's channels, and those the study leaves out */
    int *slot;               /* per run channel: its series in a row (the first), or -1 */
    const char **names, **units;
    double *times;
    int nworkers;
    worker *ws;
} scenario;

/* The parameters of part MQ_PART_* of the spec's loop (NULL when absent). */
static const mq_params *spec_part(const mq_ensemble_spec *spec, int part)
{
    int j = part - MQ_PART_DISTURBANCE;
    if (part == MQ_PART_MISSION)
        return spec->loop.mission ? mq_mission_params(spec->loop.mission) : NULL;
    if (part == MQ_PART_SENSOR)
        return spec->loop.sensor ? spec->loop.sensor_params : NULL;
    return part == MQ_PART_PLANT           ? spec->loop.plant_params
           : part == MQ_PART_CONTROLLER    ? spec->loop.controller_params
           : j < spec->loop.ndisturbances ? spec->loop.disturbance_params[j]
                                           : NULL;
}

/* What part MQ_PART_* is called in a sample's failure: its component's
 * name, or "mission". */
static const char *part_name(const mq_ensemble_spec *spec, int part)
{
    return part == MQ_PART_PLANT        ? spec->loop.plant->name
           : part == MQ_PART_CONTROLLER ? spec->loop.controller->name
           : part == MQ_PART_MISSION    ? "mission"
           : part == MQ_PART_SENSOR     ? spec->loop.sensor->name
                                        : spec->loop.disturbance[part - MQ_PART_DISTURBANCE]->name;
}

/* ---- the fingerprint ---------------------------------------------------- */

/* A growing text. */
typedef struct {
    char *s;
    size_t len, cap;
    int failed;
} text;

static void add(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void add(text *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (t->failed || n < 0)
        return;
    if (t->len + (size_t)n + 1 > t->cap) {
        size_t cap = 2 * (t->len + (size_t)n + 1);
        char *s = realloc(t->s, cap);
        if (!s) {
            t->failed = 1;
            return;
        }
        t->s = s;
        t->cap = cap;
    }
    va_start(ap, fmt);
    vsnprintf(t->s + t->len, t->cap - t->len, fmt, ap);
    va_end(ap);
    t->len += (size_t)n;
}

/* "label: name = values" lines for every parameter of p but the mission's
 * headings when it has none (so that a mission without them keeps the text
 * it had before they existed). */
static void add_params(text *t, const char *label, const mq_params *p)
{
    if (!p)
        return;
    const mq_schema *schema = mq_params_schema(p);
    for (int i = 0; i < schema->nparams; i++) {
        mq_value v = mq_params_get(p, i);
        if (schema == mq_mission_schema() && i == MQ_MISSION_HEADINGS && v.n == 0)
            continue;
        add(t, "%s: %s =", label, schema->params[i].name);
        for (int k = 0; k < v.n; k++)
            add(t, " %.17g", v.v[k]);
        add(t, "\n");
    }
}

/* The text of what spec runs, and extra; NULL when out of memory. */
static char *spec_fingerprint(const mq_ensemble_spec *spec, const char *extra)
{
    text t = { NULL, 0, 0, 0 };
    char label[96];
    snprintf(label, sizeof label, "plant %s", spec->loop.plant->name);
    add_params(&t, label, spec->loop.plant_params);
    snprintf(label, sizeof label, "controller %s", spec->loop.controller->name);
    add_params(&t, label, spec->loop.controller_params);
    for (int j = 0; j < spec->loop.ndisturbances; j++) {
        snprintf(label, sizeof label, "disturbance %d %s", j + 1, spec->loop.disturbance[j]->name);
        add_params(&t, label, spec->loop.disturbance_params[j]);
    }
    add_params(&t, "mission", spec_part(spec, MQ_PART_MISSION));
    if (spec->loop.sensor) { /* a loop without one keeps the text it always had */
        snprintf(label, sizeof label, "sensor %s", spec->loop.sensor->name);
        add_params(&t, label, spec->loop.sensor_params);
    }
    add_params(&t, "settings", spec->settings);
    for (int k = 0; k < spec->nbindings; k++) {
        const mq_binding *bd = &spec->bindings[k];
        add(&t, "binding: part %d parameter %d [%d] = input %d * %.17g + %.17g\n", bd->part,
            bd->param + 1, bd->element + 1, bd->input + 1, bd->scale, bd->offset);
    }
    add(&t, "channels:");
    for (int c = 0; spec->channels && c < spec->nchannels; c++)
        add(&t, " %s", spec->channels[c]);
    add(&t, spec->channels ? "\n" : " all\n");
    if (spec->design_per_sample)
        add(&t, "the controller designed for each sample's plant\n");
    add(&t, "%s", extra ? extra : "");
    if (t.failed) {
        free(t.s);
        return NULL;
    }
    return t.s;
}

/* ---- samples --------------------------------------------------------- */

/* Give every bound parameter of w its value at the inputs' values x. */
static mq_errcode resolve(const scenario *sc, worker *w, const double *x, mq_error *err)
{
    const mq_ensemble_spec *spec = sc->spec;
    for (int b = 0; b < spec->nbindings; b++) {
        const mq_binding *bd = &spec->bindings[b];
        mq_params *p = w->part[bd->part];
        mq_value cur = mq_params_get(p, bd->param);
        double buf[64], *v = cur.n <= 64 ? buf : malloc(sizeof(double) * (size_t)cur.n);
        if (!v)
            return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        memcpy(v, cur.v, sizeof(double) * (size_t)cur.n);
        v[bd->element] = bd->offset + (bd->scale == 0 ? 1 : bd->scale) * x[bd->input];
        mq_error inner;
        mq_errcode rc = mq_params_set(p, bd->param, v, cur.n, &inner);
        if (v != buf)
            free(v);
        if (rc != MQ_OK)
            return mq_error_set(err, rc, "%s: %s", part_name(spec, bd->part), inner.msg);
    }
    return MQ_OK;
}

/* With random inputs in the mission, make w's mission of its resolved
 * parameters and fly it in loop (the spec's nominal mission otherwise). */
static mq_errcode resolve_mission(const scenario *sc, worker *w, mq_loop *loop, mq_error *err)
{
    if (!sc->mission_bound)
        return MQ_OK;
    char why[MQ_ERRMSG_SIZE];
    mq_mission_free(w->mission);
    if (!(w->mission = mq_mission_from_params(w->part[MQ_PART_MISSION], why, sizeof why)))
        return mq_error_set(err, MQ_ERR_INVALID, "mission: %s", why);
    loop->mission = w->mission;
    return MQ_OK;
}

/* The loop of worker w for a sample of random stream `stream`: the spec's
 * loop with w's parameter copies. */
static mq_loop worker_loop(const scenario *sc, const worker *w, uint64_t stream)
{
    mq_loop loop = sc->spec->loop;
    if (sc->spec->design_per_sample) /* the controller is designed for the sample's plant */
        loop.nominal_plant_params = NULL;
    else if (!loop.nominal_plant_params) /* or for the nominal one */
        loop.nominal_plant_params = loop.plant_params;
    loop.plant_params = w->part[MQ_PART_PLANT];
    loop.controller_params = w->part[MQ_PART_CONTROLLER];
    for (int j = 0; j < loop.ndisturbances; j++)
        loop.disturbance_params[j] = w->part[MQ_PART_DISTURBANCE + j];
    loop.sensor_params = w->part[MQ_PART_SENSOR];
    loop.stream = stream;
    return loop;
}

/* The place of row's series for the run: each kept channel in the row,
 * the others in w's spare memory. */
static mq_record_place row_place(const scenario *sc, worker *w, double *row)
{
    size_t nt = (size_t)sc->ntimes;
    for (int c = 0, spare = 0; c < sc->nrun; c++)
        w->series[c] = sc->slot[c] >= 0 ? row + (size_t)sc->slot[c] * nt
                                        : w->spare + (size_t)spare++ * nt;
    return (mq_record_place){ sc->nrun, sc->ntimes, w->series };
}

/* Ready sample s on its worker: its parameters resolved, its loop and the
 * place of its record. MQ_OK, or an error with the reason in s. */
static mq_errcode prepare(scenario *sc, const mq_sample *s, mq_loop *loop,
                          mq_record_place *place)
{
    worker *w = &sc->ws[s->worker];
    mq_error err;
    *loop = worker_loop(sc, w, s->stream);
    *place = row_place(sc, w, s->outputs);
    mq_errcode rc = resolve(sc, w, s->x, &err);
    if (rc == MQ_OK)
        rc = resolve_mission(sc, w, loop, &err);
    if (rc != MQ_OK)
        snprintf(s->reason, s->reason_size, "%s", err.msg);
    return rc;
}

/* How sample s ended with run (freed here): its kept metrics after the
 * series the run recorded into its row. */
static mq_sample_status finish(const scenario *sc, const mq_sample *s, mq_run *run)
{
    mq_sample_status st = MQ_SAMPLE_DONE;
    if (mq_run_get_status(run) == MQ_RUN_INTERRUPTED) {
        st = MQ_SAMPLE_INTERRUPTED;
    } else if (mq_run_get_status(run) != MQ_RUN_COMPLETED) {
        snprintf(s->reason, s->reason_size, "%s", mq_run_reason(run));
        st = MQ_SAMPLE_FAILED;
    } else if (mq_run_samples(run) != sc->ntimes || mq_run_metric_count(run) != sc->nmetrics) {
        snprintf(s->reason, s->reason_size, "the run recorded %d samples and %d metrics, "
                 "expected %d and %d as the nominal run", mq_run_samples(run),
                 mq_run_metric_count(run), sc->ntimes, sc->nmetrics);
        st = MQ_SAMPLE_FAILED;
    } else {
        size_t nt = (size_t)sc->ntimes;
        for (int c = 0; c < sc->nch; c++) /* a channel kept twice: the series recorded */
            if (sc->slot[sc->channel[c]] != c)
                memcpy(s->outputs + c * nt, s->outputs + (size_t)sc->slot[sc->channel[c]] * nt,
                       sizeof(double) * nt);
        for (int m = 0; m < sc->nkept; m++)
            s->outputs[(size_t)sc->nch * nt + (size_t)m] =
                mq_run_metric_value(run, sc->metric[m]);
    }
    mq_run_free(run);
    return st;
}

static mq_sample_status scenario_run(void *self, const mq_sample *s)
{
    scenario *sc = self;
    mq_error err;
    mq_run *run = NULL;
    mq_loop loop;
    mq_record_place place;
    if (prepare(sc, s, &loop, &place) != MQ_OK)
        return MQ_SAMPLE_FAILED;
    if (mq_sim_record(&loop, sc->spec->settings, s->interrupt, &place, &run, &err) != MQ_OK) {
        snprintf(s->reason, s->reason_size, "%s", err.msg);
        return MQ_SAMPLE_FAILED;
    }
    return finish(sc, s, run);
}

static void scenario_run_batch(void *self, const mq_sample *s, int n, mq_sample_status *st)
{
    scenario *sc = self;
    mq_loop loop[MQ_BATCH];
    const mq_loop *loops[MQ_BATCH];
    mq_record_place place[MQ_BATCH];
    mq_run *run[MQ_BATCH];
    mq_errcode rc[MQ_BATCH];
    mq_error err[MQ_BATCH];
    int lane[MQ_BATCH], m = 0;
    for (int l = 0; l < n; l++) {
        st[l] = MQ_SAMPLE_FAILED;
        if (prepare(sc, &s[l], &loop[m], &place[m]) == MQ_OK) {
            loops[m] = &loop[m];
            lane[m++] = l;
        }
    }
    if (m == 0)
        return;
    mq_sim_record_batch(loops, m, sc->spec->settings, s[0].interrupt, place, run, rc, err);
    for (int k = 0; k < m; k++) {
        const mq_sample *one = &s[lane[k]];
        if (rc[k] != MQ_OK)
            snprintf(one->reason, one->reason_size, "%s", err[k].msg);
        else
            st[lane[k]] = finish(sc, one, run[k]);
    }
}

/* Batches of MQ_BATCH samples when the plant integrates them together. */
static int scenario_batch(void *self)
{
    const mq_plant_ops *plant = ((scenario *)self)->spec->loop.plant->ops.plant;
    return MQ_OPTIONAL(mq_plant_ops, plant, batch_new) ? MQ_BATCH : 1;
}

/* ---- open and close ---------------------------------------------------- */

/* The nominal run: it fixes the shape of the outputs. */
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

/* The i-th name of the nominal run's channels, then of its metrics. */
static const char *output_at(const void *list, int i)
{
    const mq_run *run = list;
    int nch = mq_run_channels(run);
    return i < nch ? mq_run_channel_name(run, i) : mq_run_metric_name(run, i - nch);
}

/* The index of the nominal run's metric called name, or -1. */
static int metric_index(const mq_run *run, const char *name)
{
    for (int m = 0; m < mq_run_metric_count(run); m++)
        if (strcmp(mq_run_metric_name(run, m), name) == 0)
            return m;
    return -1;
}

/* Resolve the spec's outputs in the nominal run: each name a channel
 * (kept as a series) or else a metric (kept as a scalar); every channel
 * without names, every metric when they name none. */
static mq_errcode pick_outputs(scenario *sc, mq_error *err)
{
    const mq_ensemble_spec *spec = sc->spec;
    const mq_run *run = sc->nominal;
    sc->nch = spec->channels ? 0 : sc->nrun;
    for (int c = 0; c < sc->nch; c++)
        sc->channel[c] = c;
    sc->nkept = 0;
    for (int s = 0; spec->channels && s < spec->nchannels; s++) {
        const char *name = spec->channels[s];
        mq_error inner;
        int c = mq_run_channel_index(run, name, &inner), m = c < 0 ? metric_index(run, name) : -1;
        if (c >= 0) {
            sc->channel[sc->nch++] = c;
        } else if (m >= 0) {
            sc->metric[sc->nkept++] = m;
        } else {
            char hint[96];
            mq_suggest_phrase(hint, sizeof hint, name, output_at, run,
                              sc->nrun + sc->nmetrics);
            return mq_error_set(err, MQ_ERR_NOTFOUND, "outputs[%d]: no channel or metric '%s'%s",
                                s + 1, name, hint);
        }
    }
    if (sc->nkept == 0)
        for (; sc->nkept < sc->nmetrics; sc->nkept++)
            sc->metric[sc->nkept] = sc->nkept;
    for (int s = 0; s < sc->nch; s++) {
        sc->names[s] = mq_run_channel_name(run, sc->channel[s]);
        sc->units[s] = mq_run_channel(run, sc->channel[s])->unit;
    }
    for (int m = 0; m < sc->nkept; m++) {
        sc->names[sc->nch + m] = mq_run_metric_name(run, sc->metric[m]);
        sc->units[sc->nch + m] = mq_run_metric_unit(run, sc->metric[m]);
    }
    sc->nspare = 0;
    for (int c = 0; c < sc->nrun; c++)
        sc->slot[c] = -1;
    for (int s = sc->nch - 1; s >= 0; s--)
        sc->slot[sc->channel[s]] = s;
    for (int c = 0; c < sc->nrun; c++)
        sc->nspare += sc->slot[c] < 0;
    return MQ_OK;
}

static void scenario_close(void *self)
{
    scenario *sc = self;
    for (int t = 0; sc->ws && t < sc->nworkers; t++) {
        for (int part = 0; part < MQ_PARTS; part++)
            mq_params_free(sc->ws[t].part[part]);
        mq_mission_free(sc->ws[t].mission);
        free(sc->ws[t].series);
        free(sc->ws[t].spare);
    }
    free(sc->ws);
    mq_run_free(sc->nominal);
    free(sc->channel);
    free(sc->names);
    free(sc->times);
    sc->ws = NULL;
    sc->nominal = NULL;
    sc->channel = sc->slot = sc->metric = NULL;
    sc->names = NULL;
    sc->times = NULL;
}

/* Copies of the parameter sets and the record's places for each worker. */
static mq_errcode make_workers(scenario *sc, mq_error *err)
{
    if (!(sc->ws = calloc((size_t)sc->nworkers, sizeof *sc->ws)))
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the workers");
    for (int t = 0; t < sc->nworkers; t++) {
        worker *w = &sc->ws[t];
        w->series = malloc(sizeof(double *) * (size_t)(sc->nrun + 1));
        w->spare = malloc(sizeof(double) * ((size_t)sc->nspare * (size_t)sc->ntimes + 1));
        int ok = w->series && w->spare;
        for (int part = 0; part < MQ_PARTS; part++) {
            const mq_params *p = spec_part(sc->spec, part);
            w->part[part] = p ? mq_params_copy(p) : NULL;
            ok &= !p || w->part[part];
        }
        if (!ok)
            return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the workers");
    }
    return MQ_OK;
}

static mq_errcode scenario_open(void *self, int workers, const double *xi0, const double *x0,
                                mq_study_shape *shape, mq_error *err)
{
    scenario *sc = self;
    const mq_ensemble_spec *spec = sc->spec;
    (void)xi0, (void)x0; /* the nominal run is the loop's nominal parameters */
    mq_errcode rc = nominal_run(spec, &sc->nominal, err);
    if (rc != MQ_OK)
        return rc;
    sc->nworkers = workers;
    sc->nrun = mq_run_channels(sc->nominal);
    sc->ntimes = mq_run_samples(sc->nominal);
    sc->nmetrics = mq_run_metric_count(sc->nominal);
    /* room for every output named or, without names, every channel and metric */
    size_t room = (size_t)(spec->channels ? spec->nchannels : 0) + (size_t)sc->nrun
                  + (size_t)sc->nmetrics + 1;
    sc->channel = malloc(sizeof(int) * 3 * room);
    sc->slot = sc->channel ? sc->channel + room : NULL;
    sc->metric = sc->channel ? sc->channel + 2 * room : NULL;
    sc->names = malloc(sizeof(char *) * 2 * room);
    sc->units = sc->names ? sc->names + room : NULL;
    sc->times = malloc(sizeof(double) * (size_t)(sc->ntimes + 1));
    if (!sc->channel || !sc->names || !sc->times)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    if ((rc = pick_outputs(sc, err)) != MQ_OK)
        return rc;
    for (int k = 0; k < sc->ntimes; k++)
        sc->times[k] = mq_run_time(sc->nominal, k);
    *shape = (mq_study_shape){ sc->ntimes, sc->times, sc->nch, sc->names, sc->units,
                               sc->nkept, sc->names + sc->nch, sc->units + sc->nch,
                               NULL, NULL, NULL };
    return make_workers(sc, err);
}

static const char *scenario_fingerprint(void *self)
{
    return ((scenario *)self)->fingerprint;
}

static void scenario_destroy(void *self)
{
    scenario *sc = self;
    free(sc->fingerprint);
    free(sc);
}

static const mq_model_ops scenario_ops = {
    .size = sizeof(mq_model_ops), .open = scenario_open, .run = scenario_run,
    .close = scenario_close, .fingerprint = scenario_fingerprint, .destroy = scenario_destroy,
    .run_batch = scenario_run_batch, .batch = scenario_batch,
};

/* MQ_OK when every binding of spec names a number of its loop and an input
 * of its space: a binding to a part the loop lacks (a mission, say, in a
 * loop without one) is refused here rather than met by a sample. */
static mq_errcode check_bindings(const mq_ensemble_spec *spec, mq_error *err)
{
    for (int b = 0; b < spec->nbindings; b++) {
        const mq_binding *bd = &spec->bindings[b];
        const mq_params *p = bd->part >= 0 && bd->part < MQ_PARTS ? spec_part(spec, bd->part)
                                                                   : NULL;
        if (!p)
            return mq_error_set(err, MQ_ERR_INVALID, "bindings[%d]: expected a part of the "
                                "loop, got part %d, which it has not", b + 1, bd->part);
        if (bd->param < 0 || bd->param >= mq_params_schema(p)->nparams ||
            bd->element < 0 || bd->element >= mq_params_get(p, bd->param).n)
            return mq_error_set(err, MQ_ERR_INVALID, "bindings[%d]: expected a number of %s's "
                                "parameters, got parameter %d, element %d", b + 1,
                                part_name(spec, bd->part), bd->param + 1, bd->element + 1);
        if (bd->input < 0 || bd->input >= spec->ninputs)
            return mq_error_set(err, MQ_ERR_INVALID, "bindings[%d]: expected an input in 1 .. "
                                "%d, got %d", b + 1, spec->ninputs, bd->input + 1);
    }
    return MQ_OK;
}

mq_model *mq_scenario_model_new(const mq_ensemble_spec *spec, const char *extra, mq_error *err)
{
    if (check_bindings(spec, err) != MQ_OK)
        return NULL;
    scenario *sc = calloc(1, sizeof *sc);
    if (sc)
        sc->fingerprint = spec_fingerprint(spec, extra);
    if (!sc || !sc->fingerprint) {
        free(sc);
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        return NULL;
    }
    sc->spec = spec;
    for (int b = 0; b < spec->nbindings; b++)
        sc->mission_bound |= spec->bindings[b].part == MQ_PART_MISSION;
    sc->model = (mq_model){ &scenario_ops, sc };
    return &sc->model;
}
