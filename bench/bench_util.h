/* bench_util.h - what the benchmarks share: a clock, medians, the plant
 * alone as an RK4 right-hand side, and the seed's mission as an ensemble. */
#ifndef MQ_BENCH_UTIL_H
#define MQ_BENCH_UTIL_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "mavuq/mavuq.h"
#include "mavuq/uq.h"

/* Seconds on the monotonic clock. */
static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Seconds of CPU time the process has used, every thread's. */
static inline double bench_cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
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

/* The seed's mission (v = 1 m/s, phi_max = 30 deg by the MPC's default)
 * under Eq. 27's gust of six standard-normal germs: amplitudes 0.2 + 0.1
 * xi_1..3, frequencies pi + 0.3 xi_4..6; spec is ready for an ensemble. */
typedef struct {
    mq_mission *mission;
    mq_params *plant, *controller, *gust, *settings;
    mq_dist inputs[6];
    mq_binding bindings[6];
    mq_germ germs[6];
    double duration;
    mq_ensemble_spec spec;
} bench_seed;

static inline void bench_seed_init(bench_seed *b, const mq_registry *reg)
{
    static const double wp[] = { 1, 1, 0, 1, 1, 1, 2, 1, 1, 2, 2, 1, 1, 2, 1, 1, 1, 1 };
    const mq_component *quad = bench_find(reg, MQ_KIND_PLANT, "quadrotor");
    const mq_component *mpc = bench_find(reg, MQ_KIND_CONTROLLER, "mpc");
    const mq_component *gust = bench_find(reg, MQ_KIND_DISTURBANCE, "sine_gust");
    b->mission = mq_mission_new(wp, 6, 1.0, NULL, 0);
    b->plant = mq_params_new(&quad->schema);
    b->controller = mq_params_new(&mpc->schema);
    b->gust = mq_params_new(&gust->schema);
    b->settings = mq_params_new(mq_sim_schema());
    b->duration = mq_mission_default_duration(b->mission);
    mq_params_set(b->settings, MQ_SIM_DURATION, &b->duration, 1, NULL);
    int amp = mq_params_index(b->gust, "amplitude", NULL);
    int freq = mq_params_index(b->gust, "frequency", NULL);
    for (int k = 0; k < 6; k++) {
        b->inputs[k] = (mq_dist){ .kind = MQ_DIST_NORMAL, .p1 = 0, .p2 = 1 };
        b->germs[k] = MQ_GERM_NORMAL;
        b->bindings[k] = k < 3 ? (mq_binding){ MQ_PART_DISTURBANCE, amp, k, k, 0.1, 0.2 }
                               : (mq_binding){ MQ_PART_DISTURBANCE, freq, k - 3, k, 0.3, MQ_PI };
    }
    b->spec = (mq_ensemble_spec){
        .loop = { .plant = quad, .plant_params = b->plant, .controller = mpc,
                  .controller_params = b->controller, .ndisturbances = 1,
                  .disturbance = { gust }, .disturbance_params = { b->gust },
                  .mission = b->mission },
        .settings = b->settings, .ninputs = 6, .inputs = b->inputs, .nbindings = 6,
        .bindings = b->bindings };
}

static inline void bench_seed_free(bench_seed *b)
{
    mq_params_free(b->plant);
    mq_params_free(b->controller);
    mq_params_free(b->gust);
    mq_params_free(b->settings);
    mq_mission_free(b->mission);
}

#endif
