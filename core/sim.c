/*
 * sim.c - the closed-loop simulation: plant, controller and disturbance
 * instances made from their parameter sets, fixed-step RK4 with the
 * controller's commands held over each step and the disturbance evaluated at
 * every stage, the record at the output rate, and how the run ended.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/mavuq.h"
#include "rk4.h"
#include "suggest.h"

/* The largest record one run may allocate. */
#define MAX_RECORD_BYTES (1ull << 30)

static const mq_param sim_params[] = {
    { "dt", MQ_NUMBER, 1, 1e-3, NULL, 0, 0, 1, MQ_MIN_OPEN, "s", NULL,
      "integration step of the fixed-step RK4" },
    { "duration", MQ_NUMBER, 1, 0, NULL, 0, 0, 1e6, MQ_MIN_OPEN | MQ_REQUIRED, "s", NULL,
      "simulated time, rounded up to a whole number of steps" },
    { "output_rate", MQ_NUMBER, 1, 100, NULL, 0, 0, 1e6, MQ_MIN_OPEN, "Hz", NULL,
      "rate at which the channels are recorded; 1/output_rate must be a whole number of steps" },
};
static const mq_schema sim_schema = { sim_params, 3, NULL, 0 };

const mq_schema *mq_sim_schema(void)
{
    return &sim_schema;
}

struct mq_run {
    mq_run_status status;
    char reason[MQ_ERRMSG_SIZE];
    double t_end;
    int nsamples, cap, nch;
    char **names;   /* nch channel names, in one block with the strings */
    double *times;  /* cap output times */
    double *data;   /* cap rows of nch values */
};

/* The instances of one run and the commands held over the current step. */
typedef struct {
    const mq_plant_ops *plant;
    void *plant_self;
    const mq_controller_ops *ctrl;
    void *ctrl_self;
    const mq_disturbance_ops *dist;
    void *dist_self;
    const double *u;
} loop_state;

/* dx at (t, x): the disturbance at this stage time, then the plant. */
static void loop_deriv(void *ctx, double t, const double *x, double *dx)
{
    loop_state *s = ctx;
    mq_wrench d = { { 0, 0, 0 }, { 0, 0, 0 } };
    if (s->dist)
        s->dist->eval(s->dist_self, t, x, &d);
    s->plant->deriv(s->plant_self, t, x, s->u, &d, dx);
}

/* MQ_OK when params is a complete parameter set of component c of kind k. */
static mq_errcode check_part(const char *role, mq_kind k, const mq_component *c,
                             const mq_params *params, mq_error *err)
{
    if (!c || c->kind != k)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a %s component, got %s", role,
                            mq_kind_name(k), c ? mq_kind_name(c->kind) : "none");
    if (!params || mq_params_schema(params) != &c->schema)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: the parameters are not those of '%s'",
                            role, c->name);
    mq_error inner;
    if (mq_params_check_complete(params, &inner) != MQ_OK)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: %s", c->name, inner.msg);
    return MQ_OK;
}

static void destroy_instances(loop_state *s)
{
    if (s->dist_self && s->dist->destroy)
        s->dist->destroy(s->dist_self);
    if (s->ctrl_self && s->ctrl->destroy)
        s->ctrl->destroy(s->ctrl_self);
    if (s->plant_self && s->plant->destroy)
        s->plant->destroy(s->plant_self);
}

/* Make the three instances; on error none is left. */
static mq_errcode create_instances(const mq_loop *loop, double dt, loop_state *s, mq_error *err)
{
    char msg[MQ_ERRMSG_SIZE] = "";
    memset(s, 0, sizeof *s);
    s->plant = loop->plant->ops.plant;
    s->ctrl = loop->controller->ops.controller;
    s->dist = loop->disturbance ? loop->disturbance->ops.disturbance : NULL;
    const mq_component *failed = loop->plant;
    s->plant_self = s->plant->create(mq_params_values(loop->plant_params), msg, sizeof msg);
    if (s->plant_self) {
        mq_vehicle veh, *vp = NULL;
        if (s->plant->vehicle) {
            s->plant->vehicle(s->plant_self, &veh);
            vp = &veh;
        }
        failed = loop->controller;
        s->ctrl_self = s->ctrl->create(mq_params_values(loop->controller_params), vp,
                                       s->plant->nx, s->plant->nu, dt, msg, sizeof msg);
    }
    if (s->ctrl_self && s->dist) {
        failed = loop->disturbance;
        s->dist_self = s->dist->create(mq_params_values(loop->disturbance_params), msg, sizeof msg);
    }
    if (s->plant_self && s->ctrl_self && (!s->dist || s->dist_self))
        return MQ_OK;
    destroy_instances(s);
    return mq_error_set(err, MQ_ERR_MODEL, "%s: %.400s", failed->name,
                        msg[0] ? msg : "refused its parameters");
}

/* Copy the n names of each list into one allocation of the run. */
static mq_errcode alloc_names(mq_run *run, const char *const *lists[3], const int counts[3])
{
    size_t bytes = 0;
    for (int l = 0; l < 3; l++)
        for (int i = 0; i < counts[l]; i++)
            bytes += strlen(lists[l][i]) + 1;
    run->names = malloc(sizeof(char *) * (size_t)run->nch + bytes);
    if (!run->names)
        return MQ_ERR_NOMEM;
    char *dst = (char *)(run->names + run->nch);
    int c = 0;
    for (int l = 0; l < 3; l++)
        for (int i = 0; i < counts[l]; i++) {
            size_t len = strlen(lists[l][i]) + 1;
            memcpy(dst, lists[l][i], len);
            run->names[c++] = dst;
            dst += len;
        }
    return MQ_OK;
}

/* A run able to hold cap samples of the loop's channels, or an error with
 * the size that did not fit. */
static mq_run *alloc_run(const loop_state *s, long long cap, mq_error *err)
{
    int counts[3] = { s->plant->nx, s->plant->nu, s->ctrl->nsignals };
    const char *const *lists[3] = { s->plant->state_names, s->plant->input_names,
                                    s->ctrl->signal_names };
    int nch = counts[0] + counts[1] + counts[2];
    double bytes = (double)cap * (nch + 1) * sizeof(double);
    if (bytes > (double)MAX_RECORD_BYTES) {
        mq_error_set(err, MQ_ERR_NOMEM,
                     "duration: the record would take %.3g GiB (%lld samples of %d channels), "
                     "more than the %.3g GiB limit; shorten the duration or lower output_rate",
                     bytes / (1 << 30), cap, nch, (double)MAX_RECORD_BYTES / (1 << 30));
        return NULL;
    }
    mq_run *run = calloc(1, sizeof *run);
    if (run) {
        run->cap = (int)cap;
        run->nch = nch;
        run->times = malloc(sizeof(double) * (size_t)cap);
        run->data = malloc(sizeof(double) * (size_t)cap * (size_t)(nch > 0 ? nch : 1));
    }
    if (!run || !run->times || !run->data || alloc_names(run, lists, counts) != MQ_OK) {
        mq_run_free(run);
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the record of %lld samples", cap);
        return NULL;
    }
    return run;
}

/* Append one sample: state, commands, signals. */
static void record(mq_run *run, double t, int nx, const double *x, int nu, const double *u,
                   int ns, const double *sig)
{
    double *row = run->data + (size_t)run->nsamples * (size_t)run->nch;
    memcpy(row, x, sizeof(double) * (size_t)nx);
    memcpy(row + nx, u, sizeof(double) * (size_t)nu);
    memcpy(row + nx + nu, sig, sizeof(double) * (size_t)ns);
    run->times[run->nsamples++] = t;
}

/* Read the settings; steps and stride are the step count and the steps
 * between recorded samples. */
static mq_errcode read_settings(const mq_params *settings, double *dt, long long *steps,
                                long long *stride, mq_error *err)
{
    if (!settings || mq_params_schema(settings) != &sim_schema)
        return mq_error_set(err, MQ_ERR_INVALID, "settings: expected the simulation settings");
    mq_errcode rc = mq_params_check_complete(settings, err);
    if (rc != MQ_OK)
        return rc;
    *dt = mq_params_get(settings, MQ_SIM_DT).v[0];
    double duration = mq_params_get(settings, MQ_SIM_DURATION).v[0];
    double rate = mq_params_get(settings, MQ_SIM_OUTPUT_RATE).v[0];
    double per = 1.0 / (rate * *dt);
    if (per < 1 - 1e-9)
        return mq_error_set(err, MQ_ERR_INVALID,
                            "output_rate: expected at most 1/dt = %g Hz, got %g Hz", 1 / *dt, rate);
    *stride = llround(per);
    if (fabs(per - (double)*stride) > 1e-9 * per)
        return mq_error_set(err, MQ_ERR_INVALID,
                            "output_rate: expected a rate whose period is a whole number of "
                            "steps of dt = %g s, got %g Hz (%g steps)", *dt, rate, per);
    double n = ceil(duration / *dt - 1e-9);
    if (n > 1e12)
        return mq_error_set(err, MQ_ERR_INVALID, "duration: %g s is %g steps of dt = %g s, "
                            "expected at most 1e12", duration, n, *dt);
    *steps = n < 1 ? 1 : (long long)n;
    return MQ_OK;
}

/* Index of the first non-finite element of x, or -1 when all are finite. */
static int first_non_finite(int n, const double *x)
{
    for (int i = 0; i < n; i++)
        if (!isfinite(x[i]))
            return i;
    return -1;
}

/* Step the loop and record until the end, a failure or an interrupt. */
static void simulate(loop_state *s, mq_run *run, double dt, long long steps, long long stride,
                     const volatile sig_atomic_t *interrupt, double *x, double *u, double *sig,
                     double *work)
{
    int nx = s->plant->nx, nu = s->plant->nu, ns = s->ctrl->nsignals;
    char msg[MQ_ERRMSG_SIZE] = "";
    s->u = u;
    run->status = MQ_RUN_COMPLETED;
    for (long long k = 0;; k++) {
        double t = (double)k * dt;
        run->t_end = t;
        if (s->ctrl->update(s->ctrl_self, t, x, u, sig, msg, sizeof msg) != 0) {
            run->status = MQ_RUN_FAILED;
            snprintf(run->reason, sizeof run->reason, "controller: %.400s at t = %g s",
                     msg[0] ? msg : "failed", t);
            return;
        }
        if (k % stride == 0 || k == steps)
            record(run, t, nx, x, nu, u, ns, sig);
        if (k == steps)
            return;
        if (interrupt && *interrupt) {
            run->status = MQ_RUN_INTERRUPTED;
            snprintf(run->reason, sizeof run->reason, "interrupted at t = %g s", t);
            return;
        }
        mq_rk4_step(loop_deriv, s, t, dt, nx, x, work);
        int i = first_non_finite(nx, x);
        if (i >= 0) {
            run->status = MQ_RUN_FAILED;
            run->t_end = t + dt;
            snprintf(run->reason, sizeof run->reason, "non-finite state (%s = %g) at t = %g s",
                     s->plant->state_names[i], x[i], t + dt);
            return;
        }
    }
}

mq_errcode mq_sim_run(const mq_loop *loop, const mq_params *settings,
                      const volatile sig_atomic_t *interrupt, mq_run **out, mq_error *err)
{
    *out = NULL;
    double dt = 0;
    long long steps = 0, stride = 1;
    mq_errcode rc = read_settings(settings, &dt, &steps, &stride, err);
    if (rc == MQ_OK)
        rc = check_part("plant", MQ_KIND_PLANT, loop->plant, loop->plant_params, err);
    if (rc == MQ_OK)
        rc = check_part("controller", MQ_KIND_CONTROLLER, loop->controller,
                        loop->controller_params, err);
    if (rc == MQ_OK && loop->disturbance)
        rc = check_part("disturbance", MQ_KIND_DISTURBANCE, loop->disturbance,
                        loop->disturbance_params, err);
    if (rc != MQ_OK)
        return rc;

    loop_state s;
    rc = create_instances(loop, dt, &s, err);
    if (rc != MQ_OK)
        return rc;
    long long cap = steps / stride + 1 + (steps % stride != 0);
    mq_run *run = alloc_run(&s, cap, err);
    int nx = s.plant->nx;
    double *buf = run ? calloc((size_t)(7 * nx + s.plant->nu + s.ctrl->nsignals + 1),
                               sizeof(double))
                      : NULL;
    if (!buf) {
        if (run)
            mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        mq_run_free(run);
        destroy_instances(&s);
        return err ? err->code : MQ_ERR_NOMEM;
    }
    double *x = buf, *u = x + nx, *sig = u + s.plant->nu, *work = sig + s.ctrl->nsignals;
    if (s.plant->initial_state)
        s.plant->initial_state(s.plant_self, x);
    simulate(&s, run, dt, steps, stride, interrupt, x, u, sig, work);
    free(buf);
    destroy_instances(&s);
    *out = run;
    return MQ_OK;
}

void mq_run_free(mq_run *run)
{
    if (!run)
        return;
    free(run->names);
    free(run->times);
    free(run->data);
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
    return c >= 0 && c < run->nch ? run->names[c] : NULL;
}

static const char *channel_at(const void *list, int i)
{
    return ((const mq_run *)list)->names[i];
}

int mq_run_channel_index(const mq_run *run, const char *name, mq_error *err)
{
    for (int c = 0; c < run->nch; c++)
        if (strcmp(run->names[c], name) == 0)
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
    return run->data[(size_t)k * (size_t)run->nch + (size_t)c];
}
