/*
 * sim.c - the closed-loop simulation: plant, controller and disturbance
 * instances made from their parameter sets, fixed-step RK4 with the
 * controller's commands held over each step and the disturbances evaluated
 * and summed at every stage, the record at the output rate, how the run
 * ended, and its metrics.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rk4.h"
#include "run.h"

static const mq_param sim_params[] = {
    { "dt", MQ_NUMBER, 1, 1e-3, NULL, 0, 0, 1, MQ_MIN_OPEN, "s", NULL,
      "integration step of the fixed-step RK4" },
    { "duration", MQ_NUMBER, 1, 0, NULL, 0, 0, 1e6, MQ_MIN_OPEN | MQ_REQUIRED, "s", NULL,
      "simulated time, rounded up to a whole number of steps" },
    { "output_rate", MQ_NUMBER, 1, 100, NULL, 0, 0, 1e6, MQ_MIN_OPEN, "Hz", NULL,
      "rate at which the channels are recorded; 1/output_rate must be a whole number of steps" },
    { "floor", MQ_NUMBER, 1, -100, NULL, 0, -1e6, 1e6, 0, "m", NULL,
      "a run stops as failed when the vehicle's r_z drops below this height" },
};
static const mq_schema sim_schema = { sim_params, 4, NULL, 0 };

const mq_schema *mq_sim_schema(void)
{
    return &sim_schema;
}

/* The instances of one run and the commands held over the current step. */
typedef struct {
    const mq_plant_ops *plant;
    void *plant_self;
    const mq_controller_ops *ctrl;
    void *ctrl_self;
    int ndist;
    const mq_disturbance_ops *dist[MQ_MAX_DISTURBANCES];
    void *dist_self[MQ_MAX_DISTURBANCES];
    const mq_mission *mission;
    const double *u;
    int dist_failed;                  /* a disturbance reported failure ... */
    char dist_msg[MQ_ERRMSG_SIZE];    /* ... for this reason */
} loop_state;

/* What the settings ask for. */
typedef struct {
    double dt, floor;
    long long steps, stride; /* steps in all, steps between recorded samples */
} plan;

/* The disturbances summed at (t, x); a failure is kept in s. */
static mq_wrench disturbance_sum(loop_state *s, double t, const double *x)
{
    mq_wrench sum = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    for (int j = 0; j < s->ndist && !s->dist_failed; j++) {
        mq_wrench d = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
        if (s->dist[j]->eval(s->dist_self[j], t, x, &d, s->dist_msg, sizeof s->dist_msg) != 0)
            s->dist_failed = 1;
        for (int i = 0; i < 3; i++) {
            sum.force[i] += d.force[i];
            sum.torque[i] += d.torque[i];
            sum.wind[i] += d.wind[i];
        }
    }
    return sum;
}

/* dx at (t, x): the disturbances at this stage time, then the plant. */
static void loop_deriv(void *ctx, double t, const double *x, double *dx)
{
    loop_state *s = ctx;
    mq_wrench d = disturbance_sum(s, t, x);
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
    for (int j = 0; j < s->ndist; j++)
        if (s->dist_self[j] && s->dist[j]->destroy)
            s->dist[j]->destroy(s->dist_self[j]);
    if (s->ctrl_self && s->ctrl->destroy)
        s->ctrl->destroy(s->ctrl_self);
    if (s->plant_self && s->plant->destroy)
        s->plant->destroy(s->plant_self);
}

/* The vehicle of the loop's nominal plant parameters into out; 0, or -1
 * with msg when the plant refuses them. */
static int nominal_vehicle(const mq_loop *loop, mq_vehicle *out, char *msg, size_t len)
{
    const mq_plant_ops *ops = loop->plant->ops.plant;
    void *self = ops->create(loop->plant, mq_params_values(loop->nominal_plant_params), msg, len);
    if (!self)
        return -1;
    ops->vehicle(self, out);
    if (ops->destroy)
        ops->destroy(self);
    return 0;
}

/* Make the instances; on error none is left. */
static mq_errcode create_instances(const mq_loop *loop, const plan *pl, loop_state *s,
                                   mq_error *err)
{
    char msg[MQ_ERRMSG_SIZE] = "";
    double dt = pl->dt;
    memset(s, 0, sizeof *s);
    s->plant = loop->plant->ops.plant;
    s->ctrl = loop->controller->ops.controller;
    s->ndist = loop->ndisturbances;
    for (int j = 0; j < s->ndist; j++)
        s->dist[j] = loop->disturbance[j]->ops.disturbance;
    s->mission = loop->mission;
    const mq_component *failed = loop->plant;
    s->plant_self = s->plant->create(loop->plant, mq_params_values(loop->plant_params), msg,
                                     sizeof msg);
    if (s->plant_self) {
        mq_vehicle veh, nom;
        mq_controller_env env = { NULL, NULL, s->plant->nx, s->plant->nu, dt, loop->mission };
        int ok = 1;
        if (s->plant->vehicle) {
            s->plant->vehicle(s->plant_self, &veh);
            env.vehicle = env.nominal = &veh;
            if (loop->nominal_plant_params) {
                ok = nominal_vehicle(loop, &nom, msg, sizeof msg) == 0;
                env.nominal = &nom;
            }
        }
        if (ok) {
            failed = loop->controller;
            s->ctrl_self = s->ctrl->create(loop->controller,
                                           mq_params_values(loop->controller_params), &env, msg,
                                           sizeof msg);
        }
    }
    mq_disturbance_env denv = { dt, (double)pl->steps * dt, loop->stream, loop->germs_only };
    int made = 0;
    while (s->ctrl_self && made < s->ndist) {
        failed = loop->disturbance[made];
        s->dist_self[made] = s->dist[made]->create(
            failed, mq_params_values(loop->disturbance_params[made]), &denv, msg, sizeof msg);
        if (!s->dist_self[made])
            break;
        made++;
    }
    if (s->plant_self && s->ctrl_self && made == s->ndist)
        return MQ_OK;
    destroy_instances(s);
    return mq_error_set(err, MQ_ERR_MODEL, "%s: %.400s", failed->name,
                        msg[0] ? msg : "refused its parameters");
}

/* Read the settings into a plan. */
static mq_errcode read_settings(const mq_params *settings, plan *pl, mq_error *err)
{
    if (!settings || mq_params_schema(settings) != &sim_schema)
        return mq_error_set(err, MQ_ERR_INVALID, "settings: expected the simulation settings");
    mq_errcode rc = mq_params_check_complete(settings, err);
    if (rc != MQ_OK)
        return rc;
    double dt = mq_params_get(settings, MQ_SIM_DT).v[0];
    double duration = mq_params_get(settings, MQ_SIM_DURATION).v[0];
    double rate = mq_params_get(settings, MQ_SIM_OUTPUT_RATE).v[0];
    double per = 1.0 / (rate * dt);
    if (per < 1 - 1e-9)
        return mq_error_set(err, MQ_ERR_INVALID,
                            "output_rate: expected at most 1/dt = %g Hz, got %g Hz", 1 / dt, rate);
    pl->stride = llround(per);
    if (fabs(per - (double)pl->stride) > 1e-9 * per)
        return mq_error_set(err, MQ_ERR_INVALID,
                            "output_rate: expected a rate whose period is a whole number of "
                            "steps of dt = %g s, got %g Hz (%g steps)", dt, rate, per);
    double n = ceil(duration / dt - 1e-9);
    if (n > 1e12)
        return mq_error_set(err, MQ_ERR_INVALID, "duration: %g s is %g steps of dt = %g s, "
                            "expected at most 1e12", duration, n, dt);
    pl->steps = n < 1 ? 1 : (long long)n;
    pl->dt = dt;
    pl->floor = mq_params_get(settings, MQ_SIM_FLOOR).v[0];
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

/* Mark the run failed at time t with a reason. */
static void fail(mq_run *run, double t, const char *what, const char *detail)
{
    run->status = MQ_RUN_FAILED;
    run->t_end = t;
    snprintf(run->reason, sizeof run->reason, "%s%.400s at t = %g s", what, detail, t);
}

/* Step the loop and record until the end, a failure or an interrupt. row
 * holds a record row: state, commands, signals, reference, then the
 * disturbances' sum (force, torque, wind) when there are any. */
static void simulate(loop_state *s, mq_run *run, const plan *pl,
                     const volatile sig_atomic_t *interrupt, double *row, double *prev,
                     double *work)
{
    int nx = s->plant->nx, nu = s->plant->nu, ns = s->ctrl->nsignals;
    double *x = row, *u = row + nx, *sig = u + nu, *ref = sig + ns, vref[3];
    double *dist = ref + (s->mission ? 3 : 0);
    char msg[MQ_ERRMSG_SIZE] = "";
    s->u = u;
    run->status = MQ_RUN_COMPLETED;
    for (long long k = 0;; k++) {
        double t = (double)k * pl->dt;
        run->t_end = t;
        if (s->ctrl->update(s->ctrl_self, t, x, u, sig, msg, sizeof msg) != 0) {
            fail(run, t, "controller: ", msg[0] ? msg : "failed");
            return;
        }
        for (int i = 0; i < ns; i++) {
            if (k > 0) {
                run->signal_iadu[i] += fabs(sig[i] - prev[i]);
                if (sig[i] > run->signal_max[i])
                    run->signal_max[i] = sig[i];
            } else {
                run->signal_max[i] = sig[i];
            }
            prev[i] = sig[i];
        }
        if (k % pl->stride == 0 || k == pl->steps) {
            if (s->mission)
                mq_mission_reference(s->mission, t, ref, vref);
            if (s->ndist > 0) {
                mq_wrench d = disturbance_sum(s, t, x);
                if (s->dist_failed) {
                    fail(run, t, "disturbance: ", s->dist_msg[0] ? s->dist_msg : "failed");
                    return;
                }
                memcpy(dist, d.force, 3 * sizeof(double));
                memcpy(dist + 3, d.torque, 3 * sizeof(double));
                memcpy(dist + 6, d.wind, 3 * sizeof(double));
            }
            mq_run_record(run, t, row);
        }
        if (k == pl->steps)
            return;
        if (interrupt && *interrupt) {
            run->status = MQ_RUN_INTERRUPTED;
            snprintf(run->reason, sizeof run->reason, "interrupted at t = %g s", t);
            return;
        }
        mq_rk4_step(loop_deriv, s, t, (double)(k + 1) * pl->dt, nx, x, work);
        if (s->dist_failed) {
            fail(run, t, "disturbance: ", s->dist_msg[0] ? s->dist_msg : "failed");
            return;
        }
        int i = first_non_finite(nx, x);
        if (i >= 0) {
            snprintf(msg, sizeof msg, "(%s = %g)", s->plant->state_names[i], x[i]);
            fail(run, t + pl->dt, "non-finite state ", msg);
            return;
        }
        if (x[MQ_X_R + 2] < pl->floor) {
            snprintf(msg, sizeof msg, "(r_z = %g m < floor = %g m)", x[MQ_X_R + 2], pl->floor);
            fail(run, t + pl->dt, "below the floor ", msg);
            return;
        }
    }
}

mq_errcode mq_sim_run(const mq_loop *loop, const mq_params *settings,
                      const volatile sig_atomic_t *interrupt, mq_run **out, mq_error *err)
{
    *out = NULL;
    plan pl = { 0 };
    mq_errcode rc = read_settings(settings, &pl, err);
    if (rc == MQ_OK)
        rc = check_part("plant", MQ_KIND_PLANT, loop->plant, loop->plant_params, err);
    if (rc == MQ_OK)
        rc = check_part("controller", MQ_KIND_CONTROLLER, loop->controller,
                        loop->controller_params, err);
    if (rc == MQ_OK && (loop->ndisturbances < 0 || loop->ndisturbances > MQ_MAX_DISTURBANCES))
        rc = mq_error_set(err, MQ_ERR_INVALID, "disturbance: expected 0 to %d disturbances, got %d",
                          MQ_MAX_DISTURBANCES, loop->ndisturbances);
    for (int j = 0; rc == MQ_OK && j < loop->ndisturbances; j++)
        rc = check_part("disturbance", MQ_KIND_DISTURBANCE, loop->disturbance[j],
                        loop->disturbance_params[j], err);
    if (rc != MQ_OK)
        return rc;

    loop_state s;
    rc = create_instances(loop, &pl, &s, err);
    if (rc != MQ_OK)
        return rc;
    static const char *const ref_names[3] = { "ref_x", "ref_y", "ref_z" };
    static const char *const dist_names[9] = { "dist_fx", "dist_fy", "dist_fz",
                                               "dist_tx", "dist_ty", "dist_tz",
                                               "wind_x",  "wind_y",  "wind_z" };
    const char *const *lists[5] = { s.plant->state_names, s.plant->input_names,
                                    s.ctrl->signal_names, ref_names, dist_names };
    int nx = s.plant->nx, counts[5] = { nx, s.plant->nu, s.ctrl->nsignals, s.mission ? 3 : 0,
                                        s.ndist > 0 ? 9 : 0 };
    long long cap = pl.steps / pl.stride + 1 + (pl.steps % pl.stride != 0);
    mq_run *run = mq_run_alloc(5, lists, counts, 2, cap, err);
    int nrow = run ? run->nch : 0;
    double *buf = run ? calloc((size_t)(nrow + counts[2] + 5 * nx + 1), sizeof(double)) : NULL;
    if (!buf) {
        if (run)
            mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        mq_run_free(run);
        destroy_instances(&s);
        return err ? err->code : MQ_ERR_NOMEM;
    }
    double *row = buf, *prev = row + nrow, *work = prev + counts[2];
    if (s.plant->initial_state)
        s.plant->initial_state(s.plant_self, row);
    if (s.mission)
        memcpy(row + MQ_X_R, mq_mission_point(s.mission, 0), 3 * sizeof(double));
    simulate(&s, run, &pl, interrupt, row, prev, work);
    mq_run_compute_metrics(run);
    free(buf);
    destroy_instances(&s);
    *out = run;
    return MQ_OK;
}
