/*
 * sim_batch.c - up to MQ_BATCH runs of one loop stepped together: each
 * run's sensor, controller and record at every step as alone (sim_loop.h),
 * then one RK4 step of every lane's state at once, structures of arrays,
 * through the plant's batched derivative and the disturbances' batched
 * evaluation where they have them (one lane at a time where a disturbance
 * has none). RK4's combinations are elementwise, so each lane's state
 * goes through the very operations of its run alone: the runs are those
 * of mq_sim_record bit for bit. A plant without batched ops, or lanes it
 * refuses to batch, run one after the other.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "instance.h"
#include "lanes.h"
#include "sim_loop.h"

/* The batch in flight: its lanes, which of them still run, and the
 * states and commands as structures of arrays. */
typedef struct {
    sim_lane *lane[MQ_BATCH];
    int n, active[MQ_BATCH];
    int nx, nu, ndist;
    const mq_plant_ops *plant;
    void *plant_batch;
    const mq_disturbance_ops *dist[MQ_MAX_DISTURBANCES];
    void *dist_batch[MQ_MAX_DISTURBANCES]; /* NULL: that disturbance one lane at a time */
    const mq_controller_ops *ctrl;
    void *ctrl_batch;                      /* NULL: the controllers one lane at a time */
    int ns;                                /* their signals */
    double *X, *U, *work;                  /* nx, nu and 5 nx values per lane */
    double *xl;                            /* one lane's state, for a disturbance alone */
    double *seen, *sig;                    /* the sensors' states (nx), the signals (ns) */
    double *iadu, *most, *prev;            /* the signals' metrics (ns), with a batched
                                              controller: the runs' own, kept here */
    char ctrl_msg[MQ_BATCH][MQ_ERRMSG_SIZE];
} batch;

/* A batch's wrenches on the stack, aligned as a whole lane vector is:
 * their values are stored and loaded again as vectors within each
 * derivative, and a vector that straddles two cache lines is not forwarded
 * from its store to its load. */
#define WRENCH_ALIGNED __attribute__((aligned(MQ_BATCH * sizeof(double))))

/* Lane l's copy of the n values of the structure of arrays v into out. */
static void lane_values(const double *v, int n, int l, double *out)
{
    for (int i = 0; i < n; i++)
        out[i] = v[i * MQ_BATCH + l];
}

/* Lane l of the batched wrench w. */
static mq_wrench lane_wrench(const mq_wrench_batch *w, int l)
{
    mq_wrench d;
    for (int i = 0; i < 3; i++) {
        d.force[i] = w->force[i][l];
        d.torque[i] = w->torque[i][l];
        d.wind[i] = w->wind[i][l];
    }
    return d;
}

/* Lane l of sum as the wrench its run alone sums into. */
static void lane_into(mq_wrench_batch *sum, int l, const mq_wrench *d)
{
    for (int i = 0; i < 3; i++) {
        sum->force[i][l] = d->force[i];
        sum->torque[i][l] = d->torque[i];
        sum->wind[i][l] = d->wind[i];
    }
}

/* w zeroed by vector stores (a memset of it would be a string
 * instruction, slow to start). */
static void zero_wrench(mq_wrench_batch *w)
{
    lanes_v *v = (lanes_v *)&w->force[0][0], z = { 0 };
    v[0] = z, v[1] = z, v[2] = z, v[3] = z, v[4] = z, v[5] = z, v[6] = z, v[7] = z, v[8] = z;
}

/* The disturbances of every running lane at (t, X), summed into sum as
 * each lane's run alone sums them (a lane that has ended, or whose
 * disturbance failed during the step, is not recorded from this step on:
 * its sum is any). */
__attribute__((target_clones("avx2", "default")))
static void batch_disturbances(batch *b, double t, const double *X, mq_wrench_batch *sum)
{
    int fresh = 1; /* sum not yet written: each member 0 */
    for (int j = 0; j < b->ndist; j++) {
        mq_wrench_batch out WRENCH_ALIGNED;
        int whole = b->dist_batch[j] != NULL; /* every lane that counts finite: added at once */
        if (whole) {
            zero_wrench(&out);
            b->dist[j]->eval_batch(b->dist_batch[j], t, X, &out);
        }
        for (int l = 0; l < b->n && whole; l++)
            whole = b->active[l] && !b->lane[l]->s.dist_failed;
        whole = whole && lanes_every_finite(&out.force[0][0], 9);
        if (whole) { /* each lane's 0 + d, then its sum + d */
            lanes_v *to = (lanes_v *)&sum->force[0][0], zero = { 0 };
            const lanes_v *from = (const lanes_v *)&out.force[0][0];
            if (fresh)
                for (int i = 0; i < 9; i++)
                    to[i] = zero + from[i];
            else
                for (int i = 0; i < 9; i++)
                    to[i] += from[i];
            fresh = 0;
            continue;
        }
        if (fresh)
            zero_wrench(sum);
        fresh = 0;
        for (int l = 0; l < b->n; l++) {
            sim_instances *s = &b->lane[l]->s;
            if (!b->active[l] || s->dist_failed)
                continue;
            mq_wrench acc = lane_wrench(sum, l);
            if (b->dist_batch[j]) {
                mq_wrench d = lane_wrench(&out, l);
                sim_disturbance_add(s, j, &d, &acc);
            } else {
                lane_values(X, b->nx, l, b->xl);
                sim_disturbance_eval(s, j, t, b->xl, &acc);
            }
            lane_into(sum, l, &acc);
        }
    }
    if (fresh)
        zero_wrench(sum);
}

/* RK4's right-hand side on the structure of arrays X. */
static void batch_deriv(batch *b, double t, const double *X, double *DX)
{
    mq_wrench_batch d WRENCH_ALIGNED;
    batch_disturbances(b, t, X, &d);
    b->plant->deriv_batch(b->plant_batch, t, X, b->U, &d, DX);
}

/* mq_rk4_step on the structure of arrays X (nx values of every lane):
 * its operations, element by element, lane after lane of a value. */
__attribute__((target_clones("avx2", "default")))
static void batch_rk4_step(batch *b, double t, double t_end)
{
    int n = b->nx;
    lanes_v *X = (lanes_v *)b->X, *k1 = (lanes_v *)b->work, *k2 = k1 + n, *k3 = k2 + n;
    lanes_v *k4 = k3 + n, *xs = k4 + n;
    double h = t_end - t, h2 = 0.5 * h, h6 = h / 6.0;
    batch_deriv(b, t, b->X, b->work);
    for (int i = 0; i < n; i++)
        xs[i] = X[i] + h2 * k1[i];
    batch_deriv(b, t + h2, (double *)xs, (double *)k2);
    for (int i = 0; i < n; i++)
        xs[i] = X[i] + h2 * k2[i];
    batch_deriv(b, t + h2, (double *)xs, (double *)k3);
    for (int i = 0; i < n; i++)
        xs[i] = X[i] + h * k3[i];
    batch_deriv(b, t_end, (double *)xs, (double *)k4);
    for (int i = 0; i < n; i++)
        X[i] += h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}

/* Lane l's state (when `state`) and commands into X and U. */
static void gather(batch *b, int l, const sim_lane *from, int state)
{
    const double *x = from->row, *u = from->row + b->nx;
    for (int i = 0; state && i < b->nx; i++)
        b->X[i * MQ_BATCH + l] = x[i];
    for (int i = 0; i < b->nu; i++)
        b->U[i * MQ_BATCH + l] = u[i];
}

/* Lane `from`'s state and commands into lane `to`'s place. */
static void copy_lane(batch *b, int to, int from)
{
    for (int i = 0; i < b->nx; i++)
        b->X[i * MQ_BATCH + to] = b->X[i * MQ_BATCH + from];
    for (int i = 0; i < b->nu; i++)
        b->U[i * MQ_BATCH + to] = b->U[i * MQ_BATCH + from];
}

/* The sensors and the controllers of the running lanes at step k, the
 * controllers' update at once: the commands into U and the lanes' rows. */
static void batch_update(batch *b, const sim_plan *pl, long long k)
{
    int failed[MQ_BATCH] = { 0 }, sensed = b->lane[0]->s.sensor != NULL;
    for (int l = 0; l < b->n; l++)
        if (b->active[l] && (b->active[l] = sim_step_sense(b->lane[l], pl, k)) && sensed)
            for (int i = 0; i < b->nx; i++)
                b->seen[i * MQ_BATCH + l] = b->lane[l]->seen[i];
    b->ctrl->update_batch(b->ctrl_batch, (double)k * pl->dt, sensed ? b->seen : b->X, b->active,
                          b->U, b->sig, failed, &b->ctrl_msg[0][0], MQ_ERRMSG_SIZE);
    for (int l = 0; l < b->n; l++)
        if (b->active[l] && failed[l]) {
            sim_controller_failed(b->lane[l], pl, k, b->ctrl_msg[l], MQ_ERRMSG_SIZE);
            b->active[l] = 0;
        }
}


/* The mask of the lanes `on` of the batch: all ones where on[l]. */
__attribute__((always_inline))
static inline void lanes_on(const batch *b, const int *on, lanes_mask *m)
{
    *m = (lanes_mask){ 0 };
    for (int l = 0; l < b->n; l++)
        (*m)[l] = on[l] ? -1 : 0;
}

/* signal_metrics of sim.c for the lanes `on`, in lane vectors. */
__attribute__((always_inline))
static inline void batch_metrics(batch *b, const sim_plan *pl, long long k, const int *on)
{
    if (k >= pl->steps)
        return;
    lanes_mask m, magnitude = ~(lanes_mask)(-(lanes_v){ 0 }); /* all but the sign */
    lanes_on(b, on, &m);
    lanes_v *sig = (lanes_v *)b->sig, *iadu = (lanes_v *)b->iadu, *most = (lanes_v *)b->most;
    lanes_v *prev = (lanes_v *)b->prev;
    for (int i = 0; i < b->ns; i++) {
        if (k > 0) {
            lanes_v change = (lanes_v)((lanes_mask)(sig[i] - prev[i]) & magnitude);
            iadu[i] = LANES_PICK(m, iadu[i] + change, iadu[i]);
            most[i] = LANES_PICK(m & (sig[i] > most[i]), sig[i], most[i]);
        } else {
            most[i] = LANES_PICK(m, sig[i], most[i]);
        }
        prev[i] = LANES_PICK(m, sig[i], prev[i]);
    }
}

/* Lane l's metrics between the batch and its run: into the batch (`in`)
 * or back. */
static void lane_metrics(batch *b, int l, int in)
{
    mq_run *run = b->lane[l]->run;
    double *prev = b->lane[l]->prev;
    for (int i = 0; i < b->ns; i++) {
        double *batch_side[3] = { &b->iadu[i * MQ_BATCH + l], &b->most[i * MQ_BATCH + l],
                                  &b->prev[i * MQ_BATCH + l] };
        double *run_side[3] = { &run->signal_iadu[i], &run->signal_max[i], &prev[i] };
        for (int j = 0; j < 3; j++)
            *(in ? batch_side[j] : run_side[j]) = *(in ? run_side[j] : batch_side[j]);
    }
}

/* Lane l's row from the batch: the state, and the commands and signals
 * when the controllers updated together. */
static void fill_row(batch *b, int l)
{
    double *x = b->lane[l]->row, *u = x + b->nx, *sig = u + b->nu;
    lane_values(b->X, b->nx, l, x);
    if (!b->ctrl_batch)
        return;
    lane_values(b->U, b->nu, l, u);
    lane_values(b->sig, b->ns, l, sig);
}

/* What follows the controllers' update at step k for the lanes whose
 * controllers updated together: the commands checked, the metrics, the
 * record, the end. A row is filled only where something reads it: a
 * recorded sample, a failure's message. 1 when a lane runs on. */
__attribute__((target_clones("avx2", "default")))
static int batch_commanded(batch *b, const sim_plan *pl, long long k,
                           const mq_wrench_batch *at, const volatile sig_atomic_t *interrupt)
{
    int finite[MQ_BATCH], records = sim_records_at(pl, k), any = 0;
    lanes_all_finite(b->U, b->nu, finite);
    for (int l = 0; l < b->n; l++)
        if (b->active[l] && !finite[l]) {
            fill_row(b, l);
            b->active[l] = sim_step_commands_finite(b->lane[l], pl, k);
        }
    batch_metrics(b, pl, k, b->active);
    for (int l = 0; l < b->n; l++) {
        if (!b->active[l])
            continue;
        mq_wrench d;
        if (at)
            d = lane_wrench(at, l);
        if (records)
            fill_row(b, l);
        b->active[l] = sim_step_close(b->lane[l], pl, k, at ? &d : NULL, interrupt);
        any |= b->active[l];
    }
    return any;
}

/* What follows the integration of step k, as sim_step_end, the states
 * checked in lane vectors first. */
__attribute__((target_clones("avx2", "default")))
static void batch_step_end(batch *b, const sim_plan *pl, long long k)
{
    int finite[MQ_BATCH];
    lanes_all_finite(b->X, b->nx, finite);
    const double *z = b->X + (MQ_X_R + 2) * MQ_BATCH;
    for (int l = 0; l < b->n; l++) {
        if (!b->active[l])
            continue;
        int sensed = b->lane[l]->s.sensor != NULL;
        if (!b->ctrl_batch || sensed || b->lane[l]->s.dist_failed || !finite[l] ||
            z[l] < pl->floor) {
            fill_row(b, l);
            b->active[l] = sim_step_end(b->lane[l], pl, k);
        }
    }
}

/* Step the lanes until each run has ended. X keeps the running lanes'
 * states from step to step (a step changes no state but by its
 * integration); their rows get them when something reads them. */
static void batch_simulate(batch *b, const sim_plan *pl, const volatile sig_atomic_t *interrupt)
{
    for (int l = 0; l < MQ_BATCH; l++)
        gather(b, l, b->lane[l < b->n ? l : 0], 1);
    for (int l = 0; l < b->n && b->ctrl_batch; l++)
        lane_metrics(b, l, 1);
    for (long long k = 0;; k++) {
        double t = (double)k * pl->dt;
        mq_wrench_batch at WRENCH_ALIGNED;
        int records = sim_records_at(pl, k) && b->ndist > 0, first = -1;
        if (records)
            batch_disturbances(b, t, b->X, &at);
        if (b->ctrl_batch) {
            batch_update(b, pl, k);
            if (!batch_commanded(b, pl, k, records ? &at : NULL, interrupt))
                break;
        }
        for (int l = 0; l < b->n; l++) {
            if (b->active[l] && !b->ctrl_batch) {
                mq_wrench d;
                if (records)
                    d = lane_wrench(&at, l);
                b->active[l] = sim_step_begin(b->lane[l], pl, k, records ? &d : NULL, interrupt);
                if (b->active[l])
                    gather(b, l, b->lane[l], 0);
            }
            if (b->active[l] && first < 0)
                first = l;
        }
        if (first < 0)
            break;
        /* a lane that has ended computes on a running lane's values, ignored */
        for (int l = 0; l < MQ_BATCH; l++)
            if (l >= b->n || !b->active[l])
                copy_lane(b, l, first);
        batch_rk4_step(b, t, (double)(k + 1) * pl->dt);
        batch_step_end(b, pl, k);
    }
    for (int l = 0; l < b->n && b->ctrl_batch; l++)
        lane_metrics(b, l, 0);
}

/* Make the batch objects of the n open lanes; 0, or -1 when the plant
 * offers none or refuses these lanes (then nothing is left made). */
static int batch_open(batch *b, sim_lane *const *lanes, int n)
{
    memset(b, 0, sizeof *b);
    const sim_instances *s0 = &lanes[0]->s;
    const mq_plant_ops *plant = s0->plant;
    if (!MQ_OPTIONAL(mq_plant_ops, plant, batch_new) || !plant->batch_free ||
        !plant->deriv_batch)
        return -1;
    for (int l = 1; l < n; l++) { /* the lanes of one loop, parameters aside */
        const sim_instances *s = &lanes[l]->s;
        int same = s->plant == plant && s->ctrl == s0->ctrl && s->ndist == s0->ndist;
        for (int j = 0; same && j < s->ndist; j++)
            same = s->dist[j] == s0->dist[j];
        if (!same)
            return -1;
    }
    void *selves[MQ_BATCH];
    for (int l = 0; l < n; l++) {
        b->lane[l] = lanes[l];
        b->active[l] = 1;
        selves[l] = lanes[l]->s.plant_self;
    }
    b->n = n;
    b->plant = plant;
    b->nx = plant->nx;
    b->nu = plant->nu;
    b->ndist = s0->ndist;
    b->ns = s0->ctrl->nsignals;
    size_t room = (size_t)MQ_BATCH * (size_t)(8 * b->nx + b->nu + 4 * b->ns) + (size_t)b->nx;
    b->X = malloc(sizeof(double) * room);
    if (!b->X || !(b->plant_batch = plant->batch_new(selves, n))) {
        free(b->X);
        return -1;
    }
    b->U = b->X + MQ_BATCH * b->nx;
    b->work = b->U + MQ_BATCH * b->nu;
    b->xl = b->work + 5 * MQ_BATCH * b->nx;
    b->seen = b->xl + b->nx;
    b->sig = b->seen + MQ_BATCH * b->nx;
    b->iadu = b->sig + MQ_BATCH * b->ns;
    b->most = b->iadu + MQ_BATCH * b->ns;
    b->prev = b->most + MQ_BATCH * b->ns;
    b->ctrl = s0->ctrl;
    if (MQ_OPTIONAL(mq_controller_ops, b->ctrl, batch_new) && b->ctrl->batch_free &&
        b->ctrl->update_batch) {
        for (int l = 0; l < n; l++)
            selves[l] = lanes[l]->s.ctrl_self;
        b->ctrl_batch = b->ctrl->batch_new(selves, n);
    }
    for (int j = 0; j < b->ndist; j++) {
        const mq_disturbance_ops *d = b->dist[j] = s0->dist[j];
        if (!MQ_OPTIONAL(mq_disturbance_ops, d, batch_new) || !d->batch_free || !d->eval_batch)
            continue;
        for (int l = 0; l < n; l++)
            selves[l] = lanes[l]->s.dist_self[j];
        b->dist_batch[j] = d->batch_new(selves, n);
    }
    return 0;
}

static void batch_close(batch *b)
{
    if (b->ctrl_batch)
        b->ctrl->batch_free(b->ctrl_batch);
    for (int j = 0; j < b->ndist; j++)
        if (b->dist_batch[j])
            b->dist[j]->batch_free(b->dist_batch[j]);
    b->plant->batch_free(b->plant_batch);
    free(b->X);
}

void mq_sim_record_batch(const mq_loop *const *loops, int n, const mq_params *settings,
                         const volatile sig_atomic_t *interrupt, const mq_record_place *places,
                         mq_run **out, mq_errcode *rc, mq_error *err)
{
    sim_plan pl = { 0 };
    sim_lane lanes[MQ_BATCH], *open[MQ_BATCH];
    int nopen = 0;
    mq_errcode plan_rc = sim_read_settings(settings, &pl, &err[0]);
    for (int l = 0; l < n; l++) {
        out[l] = NULL;
        if (plan_rc != MQ_OK)
            err[l] = err[0];
        rc[l] = plan_rc != MQ_OK ? plan_rc
                                 : sim_lane_open(loops[l], &pl, &places[l], &lanes[l], &err[l]);
        if (rc[l] == MQ_OK)
            open[nopen++] = &lanes[l];
    }
    batch b;
    if (nopen > 0 && batch_open(&b, open, nopen) == 0) {
        batch_simulate(&b, &pl, interrupt);
        batch_close(&b);
    } else {
        for (int l = 0; l < nopen; l++)
            sim_lane_simulate(open[l], &pl, interrupt);
    }
    for (int l = 0; l < n; l++)
        if (rc[l] == MQ_OK)
            sim_lane_close(&lanes[l], &out[l]);
}
