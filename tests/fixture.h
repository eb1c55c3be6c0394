/* fixture.h - building parameter sets and runs in the C tests. */
#ifndef MQ_FIXTURE_H
#define MQ_FIXTURE_H

#include <stdlib.h>

#include "check.h"
#include "mavuq/mavuq.h"

/* Set parameter `name` of p to n numbers, failing the test on error. */
static inline void set_param(mq_params *p, const char *name, int n, const double *v)
{
    mq_error err;
    int i = mq_params_index(p, name, &err);
    if (i < 0 || mq_params_set(p, i, v, n, &err) != MQ_OK) {
        fprintf(stderr, "set_param %s: %s\n", name, err.msg);
        exit(2);
    }
}

static inline void set_number(mq_params *p, const char *name, double x)
{
    set_param(p, name, 1, &x);
}

/* The component of this kind and name, failing the test when absent. */
static inline const mq_component *component(const mq_registry *reg, mq_kind kind,
                                            const char *name)
{
    mq_error err;
    const mq_component *c = mq_registry_find(reg, kind, name, &err);
    if (!c) {
        fprintf(stderr, "component: %s\n", err.msg);
        exit(2);
    }
    return c;
}

/* Simulation settings. */
static inline mq_params *sim_settings(double dt, double duration, double output_rate)
{
    mq_params *s = mq_params_new(mq_sim_schema());
    set_number(s, "dt", dt);
    set_number(s, "duration", duration);
    set_number(s, "output_rate", output_rate);
    return s;
}

/* Run loop under settings, failing the test on an error. */
static inline mq_run *run_loop(const mq_loop *loop, const mq_params *settings)
{
    mq_error err;
    mq_run *run;
    if (mq_sim_run(loop, settings, NULL, &run, &err) != MQ_OK) {
        fprintf(stderr, "run_loop: %s\n", err.msg);
        exit(2);
    }
    return run;
}

/* The value of channel `name` at sample k. */
static inline double channel(const mq_run *run, int k, const char *name)
{
    mq_error err;
    int c = mq_run_channel_index(run, name, &err);
    if (c < 0) {
        fprintf(stderr, "channel: %s\n", err.msg);
        exit(2);
    }
    return mq_run_value(run, k, c);
}

/* An instance of disturbance c with parameters p, made for a run of
 * `duration` s at step dt with random stream `stream`, or NULL with the
 * reason in err. */
static inline mq_instance *try_disturbance(const mq_component *c, const mq_params *p, double dt,
                                           double duration, uint64_t stream, mq_error *err)
{
    mq_env env = { .dt = dt, .duration = duration, .stream = stream };
    return mq_instance_new(c, p, &env, err);
}

/* The same, failing the test when c refuses. */
static inline mq_instance *make_disturbance(const mq_component *c, const mq_params *p, double dt,
                                            double duration, uint64_t stream)
{
    mq_error err;
    mq_instance *in = try_disturbance(c, p, dt, duration, stream, &err);
    if (!in) {
        fprintf(stderr, "make_disturbance %s: %s\n", c->name, err.msg);
        exit(2);
    }
    return in;
}

/* What instance `in` of disturbance c gives at (t, x); fails the test when
 * it stops the run. */
static inline mq_wrench eval_disturbance(const mq_component *c, const mq_instance *in, double t,
                                         const double *x)
{
    char msg[MQ_ERRMSG_SIZE] = "";
    mq_wrench w;
    if (mq_disturbance_eval(in, t, x, &w, msg, sizeof msg) != 0) {
        fprintf(stderr, "eval_disturbance %s at t = %g: %s\n", c->name, t, msg);
        exit(2);
    }
    return w;
}

#endif
