/* bench_util.h - what the benchmarks share: a clock, medians, and the plant
 * alone as an RK4 right-hand side. */
#ifndef MQ_BENCH_UTIL_H
#define MQ_BENCH_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "mavuq/mavuq.h"

/* Seconds on the monotonic clock. */
static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static inline int bench_by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of v (n values, reordered). */
static inline double bench_median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, bench_by_value);
    return v[n / 2];
}

/* A plant instance under commands u and disturbance d (NULL: none). */
typedef struct {
    const mq_instance *plant;
    const double *u;
    const mq_wrench *d;
} bench_plant;

/* RK4 right-hand side of a bench_plant. */
static inline void bench_plant_deriv(void *ctx, double t, const double *x, double *dx)
{
    const bench_plant *p = ctx;
    static const mq_wrench none = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    mq_plant_deriv(p->plant, t, x, p->u, p->d ? p->d : &none, dx);
}

/* An instance of c from p for a run at step dt on mission (may be NULL),
 * seeing vehicle (may be NULL); exits when c refuses. */
static inline mq_instance *bench_instance(const mq_component *c, const mq_params *p, double dt,
                                          const mq_mission *mission, const mq_vehicle *vehicle)
{
    mq_error err;
    mq_env env = { .dt = dt, .duration = 1e3, .mission = mission, .vehicle = vehicle,
                   .nominal = vehicle, .nx = 16, .nu = 4 };
    mq_instance *in = mq_instance_new(c, p, &env, &err);
    if (!in) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    return in;
}

/* The component of kind k named name; exits when there is none. */
static inline const mq_component *bench_find(const mq_registry *reg, mq_kind k, const char *name)
{
    mq_error err;
    const mq_component *c = mq_registry_find(reg, k, name, &err);
    if (!c) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    return c;
}

#endif
