/*
 * sim.c - the closed-loop simulation: plant, controller, disturbance and
 * sensor instances made from their parameter sets, fixed-step RK4 with the
 * controller's commands held over each step and the disturbances evaluated
 * and summed at every stage, the sensor's state given to the controller in
 * place of the true one at every step, the record at the output rate, how
 * the run ended, and its metrics.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "instance.h"
#include "mavuq/mission.h"
#include "message.h"
#include "sim_loop.h"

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

/* Whether every value of d is finite; if not, says which one in msg. A
 * value that is not makes their sum not finite either, so the sum is
 * looked at first. */
static int wrench_is_finite(const mq_wrench *d, char *msg, size_t len)
{
    double all = 0;
    for (int i = 0; i < 3; i++)
        all += d->force[i] + d->torque[i] + d->wind[i];
    if (isfinite(all))
        return 1;
    static const char *const parts[] = { "force", "torque", "wind" };
    const double *v[] = { d->force, d->torque, d->wind };
    for (int p = 0; p < 3; p++)
        for (int i = 0; i < 3; i++)
            if (!isfinite(v[p][i])) {
                char given[32];
                mq_format_number(v[p][i], given, sizeof given);
                snprintf(msg, len, "gave a non-finite %s (%s[%d] = %s)", parts[p], parts[p],
                         i + 1, given);
                return 0;
            }
    return 1; /* the sum overflowed */
}

void sim_disturbance_add(sim_instances *s, int j, const mq_wrench *d, mq_wrench *sum)
{
    if (!wrench_is_finite(d, s->dist_msg, sizeof s->dist_msg))
        s->dist_failed = j + 1;
    for (int i = 0; i < 3; i++) {
        sum->force[i] += d->force[i];
        sum->torque[i] += d->torque[i];
        sum->wind[i] += d->wind[i];
    }
}

void sim_disturbance_eval(sim_instances *s, int j, double t, const double *x, mq_wrench *sum)
{
    mq_wrench d = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    s->dist_msg[0] = '\0';
    if (s->dist[j]->eval(s->dist_self[j], t, x, &d, s->dist_msg, sizeof s->dist_msg) == 0) {
        sim_disturbance_add(s, j, &d, sum);
        return;
    }
    s->dist_failed = j + 1;
    s->dist_msg[sizeof s->dist_msg - 1] = '\0'; /* a message left unterminated */
    for (int i = 0; i < 3; i++) {
        sum->force[i] += d.force[i];
        sum->torque[i] += d.torque[i];
        sum->wind[i] += d.wind[i];
    }
}

void sim_disturbance_sum(sim_instances *s, double t, const double *x, mq_wrench *sum)
{
    *sum = (mq_wrench){ { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    for (int j = 0; j < s->ndist && !s->dist_failed; j++)
        sim_disturbance_eval(s, j, t, x, sum);
}

/* dx at (t, x): the disturbances at this stage time, then the plant. */
static void loop_deriv(void *ctx, double t, const double *x, double *dx)
{
    sim_instances *s = ctx;
    mq_wrench d;
    sim_disturbance_sum(s, t, x, &d);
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

static void destroy_instances(const mq_loop *loop, sim_instances *s)
{
    for (int j = 0; j < s->ndist; j++)
        mq_component_destroy(loop->disturbance[j], s->dist_self[j]);
    if (loop->sensor)
        mq_component_destroy(loop->sensor, s->sensor_self);
    mq_component_destroy(loop->controller, s->ctrl_self);
    mq_component_destroy(loop->plant, s->plant_self);
}

/* The vehicle of the plant made from params into out; 0, or -1 with msg
 * when the plant refuses them or describes no vehicle. */
static int plant_vehicle(const mq_loop *loop, const mq_params *params, const mq_env *env,
                         mq_vehicle *out, char *msg, size_t len)
{
    mq_instance in = { loop->plant, NULL };
    in.self = mq_component_create(loop->plant, mq_params_values(params), env, msg, len);
    if (!in.self)
        return -1;
    int rc = mq_plant_vehicle(&in, out);
    mq_component_destroy(loop->plant, in.self);
    return rc;
}

int mq_loop_noise_source(const mq_loop *loop, char *why, size_t whylen)
{
    for (int j = 0; j < loop->ndisturbances; j++)
        if (mq_disturbance_capabilities(loop->disturbance[j], loop->disturbance_params[j], why,
                                        whylen) & MQ_CAP_OWN_NOISE)
            return j;
    if (loop->sensor && mq_disturbance_capabilities(loop->sensor, loop->sensor_params, why,
                                                    whylen) & MQ_CAP_OWN_NOISE)
        return MQ_MAX_DISTURBANCES;
    return -1;
}

/* MQ_OK unless the loop must be pure and a disturbance draws its own noise. */
static mq_errcode check_pure(const mq_loop *loop, mq_error *err)
{
    char why[256];
    int j = loop->pure ? mq_loop_noise_source(loop, why, sizeof why) : -1;
    if (j < 0)
        return MQ_OK;
    return mq_error_set(err, MQ_ERR_MODEL, "%s: draws its own random numbers%s%s%s, so it is "
                        "no function of the random inputs and a surrogate (a PCE) cannot "
                        "represent it: use Monte Carlo",
                        j == MQ_MAX_DISTURBANCES ? loop->sensor->name : loop->disturbance[j]->name,
                        why[0] ? " (" : "", why, why[0] ? ")" : "");
}

/* Make the instances; on error none is left. */
static mq_errcode create_instances(const mq_loop *loop, const sim_plan *pl, sim_instances *s,
                                   mq_error *err)
{
    char msg[MQ_ERRMSG_SIZE] = "";
    memset(s, 0, sizeof *s);
    s->plant = loop->plant->ops.plant;
    s->ctrl = loop->controller->ops.controller;
    s->ctrl_name = loop->controller->name;
    s->sensor = loop->sensor ? loop->sensor->ops.sensor : NULL;
    s->sensor_name = loop->sensor ? loop->sensor->name : NULL;
    s->ndist = loop->ndisturbances;
    for (int j = 0; j < s->ndist; j++) {
        s->dist[j] = loop->disturbance[j]->ops.disturbance;
        s->dist_name[j] = loop->disturbance[j]->name;
    }
    s->mission = loop->mission;
    mq_env env = { .dt = pl->dt, .duration = (double)pl->steps * pl->dt, .stream = loop->stream,
                   .mission = loop->mission, .context = loop->context };
    const mq_component *failed = loop->plant;
    s->plant_self = mq_component_create(loop->plant, mq_params_values(loop->plant_params), &env,
                                        msg, sizeof msg);
    if (s->plant_self) {
        mq_instance plant = { loop->plant, s->plant_self };
        mq_vehicle veh, nom;
        mq_env cenv = env;
        int ok = 1;
        cenv.nx = s->plant->nx;
        cenv.nu = s->plant->nu;
        if (mq_plant_vehicle(&plant, &veh) == 0) {
            cenv.vehicle = cenv.nominal = &veh;
            if (loop->nominal_plant_params) {
                ok = plant_vehicle(loop, loop->nominal_plant_params, &env, &nom, msg,
                                   sizeof msg) == 0;
                cenv.nominal = &nom;
            }
        }
        if (ok) {
            failed = loop->controller;
            s->ctrl_self = mq_component_create(loop->controller,
                                               mq_params_values(loop->controller_params), &cenv,
                                               msg, sizeof msg);
        }
        if (s->ctrl_self && loop->sensor) {
            failed = loop->sensor;
            s->sensor_self = mq_component_create(loop->sensor,
                                                 mq_params_values(loop->sensor_params), &cenv,
                                                 msg, sizeof msg);
        }
    }
    int sensed = !loop->sensor || s->sensor_self, made = 0;
    while (s->ctrl_self && sensed && made < s->ndist) {
        failed = loop->disturbance[made];
        s->dist_self[made] = mq_component_create(
            failed, mq_params_values(loop->disturbance_params[made]), &env, msg, sizeof msg);
        if (!s->dist_self[made])
            break;
        made++;
    }
    if (s->plant_self && s->ctrl_self && sensed && made == s->ndist)
        return MQ_OK;
    destroy_instances(loop, s);
    return mq_error_set(err, MQ_ERR_MODEL, "%s: %.400s", failed->name,
                        msg[0] ? msg : "refused its parameters");
}

mq_errcode sim_read_settings(const mq_params *settings, sim_plan *pl, mq_error *err)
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
    int finite = 1; /* x - x is 0 when x is finite, NaN when not */
    for (int i = 0; i < n; i++)
        finite &= x[i] - x[i] == 0;
    for (int i = 0; !finite && i < n; i++)
        if (!isfinite(x[i]))
            return i;
    return -1;
}

/* Mark the run failed at time t with a reason. */
static void fail(mq_run *run, double t, const char *what, const char *detail)
{
    char at[32];
    mq_format_time(t, run->dt, at, sizeof at);
    run->status = MQ_RUN_FAILED;
    run->t_end = t;
    snprintf(run->reason, sizeof run->reason, "%.80s%.400s at t = %.20s s", what, detail, at);
}

/* Stop run at t as failed by the component `name` of kind `kind`, for the
 * reason in msg (its own words; "failed" when it gave none). */
static void fail_in(mq_run *run, double t, const char *kind, const char *name, const char *msg)
{
    char what[96];
    snprintf(what, sizeof what, "%s '%.60s': ", kind, name);
    fail(run, t, what, msg[0] ? msg : "failed (it gave no reason)");
}

/* A minimum-snap mission's record has its reference's derivatives 0 to 4. */
enum { MIN_SNAP_ORDERS = 5 };

/* How many of the reference's derivatives a record holds for mission m (3
 * channels each): the position alone for segments, none without a mission. */
static int reference_orders(const mq_mission *m)
{
    return !m ? 0 : mq_mission_path(m) == MQ_PATH_MINIMUM_SNAP ? MIN_SNAP_ORDERS : 1;
}

/* The heading channels recorded for mission m: none without headings, the
 * heading on segments, and its rate too on minimum-snap polynomials. */
static int heading_channels(const mq_mission *m)
{
    return !m || !mq_mission_has_headings(m) ? 0
           : mq_mission_path(m) == MQ_PATH_MINIMUM_SNAP ? 2 : 1;
}

/* What the controller sees at step time t into seen: the sensor's state
 * from the true state x and the commands u held over the step that ended
 * at t (without a sensor nothing: the controller reads x). 0, or -1 with
 * the run failed. */
static int sense(sim_instances *s, mq_run *run, double t, const double *x, const double *u,
                 double *sensor_sig, double *seen)
{
    if (!s->sensor)
        return 0;
    int nx = s->plant->nx;
    char msg[MQ_ERRMSG_SIZE];
    msg[0] = '\0';
    memcpy(seen, x, sizeof(double) * (size_t)nx);
    if (s->sensor->measure(s->sensor_self, t, x, u, seen, sensor_sig, msg, sizeof msg) != 0) {
        msg[sizeof msg - 1] = '\0'; /* a message left unterminated */
        fail_in(run, t, "sensor", s->sensor_name, msg);
        return -1;
    }
    int bad = first_non_finite(nx, seen);
    if (bad < 0)
        return 0;
    char given[32];
    mq_format_number(seen[bad], given, sizeof given);
    snprintf(msg, sizeof msg, "gave a non-finite state (%s = %s)", s->plant->states[bad].name,
             given);
    fail_in(run, t, "sensor", s->sensor_name, msg);
    return -1;
}

/* The parts of the lane's row. */
static sim_row parts_of(const sim_lane *lane)
{
    const sim_instances *s = &lane->s;
    sim_row r;
    r.nref = reference_orders(s->mission);
    r.nhead = heading_channels(s->mission);
    r.x = lane->row;
    r.u = r.x + s->plant->nx;
    r.sig = r.u + s->plant->nu;
    r.ref = r.sig + s->ctrl->nsignals;
    r.heading = r.ref + 3 * r.nref;
    r.dist = r.heading + r.nhead;
    r.sensor_sig = r.dist + (s->ndist > 0 ? 9 : 0);
    return r;
}

int sim_records_at(const sim_plan *pl, long long k)
{
    return k % pl->stride == 0 || k == pl->steps;
}

/* Record the sample of step time t, with the disturbances' sum dist (NULL:
 * evaluated here). 1, or 0 with the run failed. */
static int record(sim_lane *lane, double t, const mq_wrench *dist)
{
    sim_instances *s = &lane->s;
    sim_row r = lane->parts;
    double vref[3], heading_rate;
    if (r.nref == 1)
        mq_mission_reference(s->mission, t, r.ref, vref);
    else if (r.nref > 1)
        mq_mission_derivatives(s->mission, t, r.nref, (double (*)[3])r.ref);
    if (r.nhead > 0)
        mq_mission_heading(s->mission, t, r.heading, r.nhead > 1 ? r.heading + 1 : &heading_rate);
    if (s->ndist > 0) {
        mq_wrench d;
        if (dist)
            d = *dist;
        else
            sim_disturbance_sum(s, t, r.x, &d);
        if (s->dist_failed) {
            fail_in(lane->run, t, "disturbance", s->dist_name[s->dist_failed - 1], s->dist_msg);
            return 0;
        }
        memcpy(r.dist, d.force, 3 * sizeof(double));
        memcpy(r.dist + 3, d.torque, 3 * sizeof(double));
        memcpy(r.dist + 6, d.wind, 3 * sizeof(double));
    }
    mq_run_record(lane->run, t, lane->row);
    return 1;
}

int sim_step_sense(sim_lane *lane, const sim_plan *pl, long long k)
{
    sim_instances *s = &lane->s;
    sim_row r = lane->parts;
    double t = (double)k * pl->dt;
    lane->run->t_end = t;
    return sense(s, lane->run, t, r.x, r.u, r.sensor_sig, lane->seen) == 0;
}

const double *sim_controller_state(const sim_lane *lane)
{
    return lane->s.sensor ? lane->seen : lane->row;
}

void sim_controller_failed(sim_lane *lane, const sim_plan *pl, long long k, char *msg,
                           size_t len)
{
    msg[len - 1] = '\0'; /* a message left unterminated */
    fail_in(lane->run, (double)k * pl->dt, "controller", lane->s.ctrl_name, msg);
}

int sim_step_begin(sim_lane *lane, const sim_plan *pl, long long k, const mq_wrench *dist,
                   const volatile sig_atomic_t *interrupt)
{
    if (!sim_step_sense(lane, pl, k))
        return 0;
    sim_instances *s = &lane->s;
    sim_row r = lane->parts;
    char msg[MQ_ERRMSG_SIZE];
    msg[0] = '\0'; /* not the whole buffer zeroed at every step */
    if (s->ctrl->update(s->ctrl_self, (double)k * pl->dt, sim_controller_state(lane), r.u, r.sig,
                        msg, sizeof msg) != 0) {
        sim_controller_failed(lane, pl, k, msg, sizeof msg);
        return 0;
    }
    return sim_step_commanded(lane, pl, k, dist, interrupt);
}

int sim_step_commands_finite(sim_lane *lane, const sim_plan *pl, long long k)
{
    sim_instances *s = &lane->s;
    const double *u = lane->parts.u;
    int bad = first_non_finite(s->plant->nu, u);
    if (bad < 0)
        return 1;
    char msg[MQ_ERRMSG_SIZE], given[32];
    mq_format_number(u[bad], given, sizeof given);
    snprintf(msg, sizeof msg, "gave a non-finite command (%s = %s)", s->plant->inputs[bad].name,
             given);
    fail_in(lane->run, (double)k * pl->dt, "controller", s->ctrl_name, msg);
    return 0;
}

/* The signals' metrics of step k: they count the commands that act (the
 * update at t = duration is recorded, but no step follows it). */
static void signal_metrics(sim_lane *lane, const sim_plan *pl, long long k)
{
    mq_run *run = lane->run;
    const double *sig = lane->parts.sig;
    double *iadu = run->signal_iadu, *most = run->signal_max, *prev = lane->prev;
    for (int i = 0; i < lane->s.ctrl->nsignals && k < pl->steps; i++) {
        if (k > 0) {
            iadu[i] += fabs(sig[i] - prev[i]);
            if (sig[i] > most[i])
                most[i] = sig[i];
        } else {
            most[i] = sig[i];
        }
        prev[i] = sig[i];
    }
}

int sim_step_close(sim_lane *lane, const sim_plan *pl, long long k, const mq_wrench *dist,
                   const volatile sig_atomic_t *interrupt)
{
    mq_run *run = lane->run;
    double t = (double)k * pl->dt;
    if (sim_records_at(pl, k) && !record(lane, t, dist))
        return 0;
    if (k == pl->steps)
        return 0;
    if (interrupt && *interrupt) {
        char at[32];
        mq_format_time(t, pl->dt, at, sizeof at);
        run->status = MQ_RUN_INTERRUPTED;
        snprintf(run->reason, sizeof run->reason, "interrupted at t = %s s", at);
        return 0;
    }
    return 1;
}

int sim_step_commanded(sim_lane *lane, const sim_plan *pl, long long k, const mq_wrench *dist,
                       const volatile sig_atomic_t *interrupt)
{
    if (!sim_step_commands_finite(lane, pl, k))
        return 0;
    signal_metrics(lane, pl, k);
    return sim_step_close(lane, pl, k, dist, interrupt);
}

int sim_step_end(sim_lane *lane, const sim_plan *pl, long long k)
{
    sim_instances *s = &lane->s;
    mq_run *run = lane->run;
    const double *x = lane->row;
    double t = (double)k * pl->dt;
    char msg[MQ_ERRMSG_SIZE];
    if (s->dist_failed) {
        fail_in(run, t, "disturbance", s->dist_name[s->dist_failed - 1], s->dist_msg);
        return 0;
    }
    int i = first_non_finite(s->plant->nx, x);
    if (i >= 0) {
        char given[32];
        mq_format_number(x[i], given, sizeof given);
        snprintf(msg, sizeof msg, "(%s = %s)", s->plant->states[i].name, given);
        fail(run, t + pl->dt, "non-finite state ", msg);
        return 0;
    }
    if (x[MQ_X_R + 2] < pl->floor) {
        char z[32], floor[32];
        mq_format_apart(x[MQ_X_R + 2], pl->floor, z, floor, sizeof z);
        snprintf(msg, sizeof msg, "(r_z = %s m < floor = %s m)", z, floor);
        fail(run, t + pl->dt, "below the floor ", msg);
        return 0;
    }
    return 1;
}

/* Check the loop's parts against their components. */
static mq_errcode check_loop(const mq_loop *loop, mq_error *err)
{
    mq_errcode rc = check_part("plant", MQ_KIND_PLANT, loop->plant, loop->plant_params, err);
    if (rc == MQ_OK)
        rc = check_part("controller", MQ_KIND_CONTROLLER, loop->controller,
                        loop->controller_params, err);
    if (rc == MQ_OK && (loop->ndisturbances < 0 || loop->ndisturbances > MQ_MAX_DISTURBANCES))
        rc = mq_error_set(err, MQ_ERR_INVALID, "disturbance: expected 0 to %d disturbances, got %d",
                          MQ_MAX_DISTURBANCES, loop->ndisturbances);
    for (int j = 0; rc == MQ_OK && j < loop->ndisturbances; j++)
        rc = check_part("disturbance", MQ_KIND_DISTURBANCE, loop->disturbance[j],
                        loop->disturbance_params[j], err);
    if (rc == MQ_OK && loop->sensor)
        rc = check_part("sensor", MQ_KIND_SENSOR, loop->sensor, loop->sensor_params, err);
    if (rc == MQ_OK)
        rc = check_pure(loop, err);
    return rc;
}

mq_errcode sim_lane_open(const mq_loop *loop, const sim_plan *pl, const mq_record_place *place,
                         sim_lane *lane, mq_error *err)
{
    memset(lane, 0, sizeof *lane);
    lane->loop = loop;
    mq_errcode rc = check_loop(loop, err);
    if (rc != MQ_OK)
        return rc;
    sim_instances *s = &lane->s;
    rc = create_instances(loop, pl, s, err);
    if (rc != MQ_OK)
        return rc;
    static const mq_channel ref[3 * MIN_SNAP_ORDERS] = {
        { "ref_x", "m", MQ_ROLE_REFERENCE, 0 },
        { "ref_y", "m", MQ_ROLE_REFERENCE, 1 },
        { "ref_z", "m", MQ_ROLE_REFERENCE, 2 },
        { "ref_vx", "m/s", MQ_ROLE_REFERENCE_VELOCITY, 0 },
        { "ref_vy", "m/s", MQ_ROLE_REFERENCE_VELOCITY, 1 },
        { "ref_vz", "m/s", MQ_ROLE_REFERENCE_VELOCITY, 2 },
        { "ref_ax", "m/s^2", MQ_ROLE_REFERENCE_ACCELERATION, 0 },
        { "ref_ay", "m/s^2", MQ_ROLE_REFERENCE_ACCELERATION, 1 },
        { "ref_az", "m/s^2", MQ_ROLE_REFERENCE_ACCELERATION, 2 },
        { "ref_jx", "m/s^3", MQ_ROLE_REFERENCE_JERK, 0 },
        { "ref_jy", "m/s^3", MQ_ROLE_REFERENCE_JERK, 1 },
        { "ref_jz", "m/s^3", MQ_ROLE_REFERENCE_JERK, 2 },
        { "ref_sx", "m/s^4", MQ_ROLE_REFERENCE_SNAP, 0 },
        { "ref_sy", "m/s^4", MQ_ROLE_REFERENCE_SNAP, 1 },
        { "ref_sz", "m/s^4", MQ_ROLE_REFERENCE_SNAP, 2 },
    };
    static const mq_channel heading[2] = {
        { "ref_psi", "rad", MQ_ROLE_REFERENCE_HEADING, 2 },
        { "ref_psi_rate", "rad/s", MQ_ROLE_REFERENCE_HEADING_RATE, 2 },
    };
    static const mq_channel dist[9] = {
        { "dist_fx", "N", MQ_ROLE_FORCE, 0 },    { "dist_fy", "N", MQ_ROLE_FORCE, 1 },
        { "dist_fz", "N", MQ_ROLE_FORCE, 2 },    { "dist_tx", "N m", MQ_ROLE_TORQUE, 0 },
        { "dist_ty", "N m", MQ_ROLE_TORQUE, 1 }, { "dist_tz", "N m", MQ_ROLE_TORQUE, 2 },
        { "wind_x", "m/s", MQ_ROLE_WIND, 0 },    { "wind_y", "m/s", MQ_ROLE_WIND, 1 },
        { "wind_z", "m/s", MQ_ROLE_WIND, 2 },
    };
    const mq_channel *lists[7] = { s->plant->states, s->plant->inputs, s->ctrl->signals, ref,
                                   heading, dist, s->sensor ? s->sensor->signals : NULL };
    int nx = s->plant->nx, counts[7] = { nx, s->plant->nu, s->ctrl->nsignals,
                                         3 * reference_orders(s->mission),
                                         heading_channels(s->mission), s->ndist > 0 ? 9 : 0,
                                         s->sensor ? s->sensor->nsignals : 0 };
    long long cap = pl->steps / pl->stride + 1 + (pl->steps % pl->stride != 0);
    int nch = 0;
    for (int i = 0; i < 7; i++)
        nch += counts[i];
    if (place && (place->nch != nch || place->cap != cap)) {
        destroy_instances(loop, s);
        return mq_error_set(err, MQ_ERR_INVALID, "the record has %d channels of %lld samples, "
                            "the place given for it %d of %lld", nch, cap, place->nch,
                            place->cap);
    }
    mq_run *run = mq_run_alloc(7, lists, counts, 2, cap, place, err);
    int nrow = run ? run->nch : 0;
    double *buf = run ? calloc((size_t)(nrow + counts[2] + 6 * nx + 1), sizeof(double)) : NULL;
    if (!buf) {
        if (run)
            mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        mq_run_free(run);
        destroy_instances(loop, s);
        return err ? err->code : MQ_ERR_NOMEM;
    }
    run->dt = pl->dt;
    run->status = MQ_RUN_COMPLETED;
    lane->run = run;
    lane->buf = lane->row = buf;
    lane->prev = buf + nrow;
    lane->seen = lane->prev + counts[2];
    lane->work = lane->seen + nx;
    s->u = lane->row + nx;
    lane->parts = parts_of(lane);
    mq_plant_initial_state(&(mq_instance){ loop->plant, s->plant_self }, lane->row);
    if (s->mission)
        memcpy(lane->row + MQ_X_R, mq_mission_point(s->mission, 0), 3 * sizeof(double));
    return MQ_OK;
}

void sim_lane_close(sim_lane *lane, mq_run **out)
{
    mq_run_compute_metrics(lane->run);
    free(lane->buf);
    destroy_instances(lane->loop, &lane->s);
    *out = lane->run;
}

void sim_lane_simulate(sim_lane *lane, const sim_plan *pl, const volatile sig_atomic_t *interrupt)
{
    int nx = lane->s.plant->nx;
    for (long long k = 0; sim_step_begin(lane, pl, k, NULL, interrupt); k++) {
        mq_rk4_step(loop_deriv, &lane->s, (double)k * pl->dt, (double)(k + 1) * pl->dt, nx,
                    lane->row, lane->work);
        if (!sim_step_end(lane, pl, k))
            return;
    }
}

mq_errcode mq_sim_run(const mq_loop *loop, const mq_params *settings,
                      const volatile sig_atomic_t *interrupt, mq_run **out, mq_error *err)
{
    return mq_sim_record(loop, settings, interrupt, NULL, out, err);
}

mq_errcode mq_sim_record(const mq_loop *loop, const mq_params *settings,
                         const volatile sig_atomic_t *interrupt, const mq_record_place *place,
                         mq_run **out, mq_error *err)
{
    *out = NULL;
    sim_plan pl = { 0 };
    sim_lane lane;
    mq_errcode rc = sim_read_settings(settings, &pl, err);
    if (rc == MQ_OK)
        rc = sim_lane_open(loop, &pl, place, &lane, err);
    if (rc != MQ_OK)
        return rc;
    sim_lane_simulate(&lane, &pl, interrupt);
    sim_lane_close(&lane, out);
    return MQ_OK;
}
