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
#include <stdlib.h>
#include <string.h>

#include "instance.h"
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
    double *X, *U, *work;                  /* nx, nu and 5 nx values per lane */
    double *xl;                            /* one lane's state, for a disturbance alone */
} batch;

/* Lane l's copy of the n values of the structure of arrays v into out. */
static void lane_values(const double *v, int n, int l, double *out)
{
    for (int i = 0; i < n; i++)
        out[i] = v[i * MQ_BATCH + l];
}

/* The disturbances of every running lane at (t, X), summed into sum as
 * each lane's run alone sums them. */
static void batch_disturbances(batch *b, double t, const double *X, mq_wrench_batch *sum)
{
    memset(sum, 0, sizeof *sum);
    mq_wrench each[MQ_BATCH];
    for (int l = 0; l < b->n; l++)
        each[l] = (mq_wrench){ { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    for (int j = 0; j < b->ndist; j++) {
        mq_wrench_batch out;
        if (b->dist_batch[j]) {
            memset(&out, 0, sizeof out);
            b->dist[j]->eval_batch(b->dist_batch[j], t, X, &out);
        }
        for (int l = 0; l < b->n; l++) {
            sim_instances *s = &b->lane[l]->s;
            if (!b->active[l] || s->dist_failed)
                continue;
            if (!b->dist_batch[j]) {
                lane_values(X, b->nx, l, b->xl);
                sim_disturbance_eval(s, j, t, b->xl, &each[l]);
                continue;
            }
            mq_wrench d;
            for (int i = 0; i < 3; i++) {
                d.force[i] = out.force[i][l];
                d.torque[i] = out.torque[i][l];
                d.wind[i] = out.wind[i][l];
            }
            sim_disturbance_add(s, j, &d, &each[l]);
        }
    }
    for (int l = 0; l < b->n; l++)
        for (int i = 0; i < 3; i++) {
            sum->force[i][l] = each[l].force[i];
            sum->torque[i][l] = each[l].torque[i];
            sum->wind[i][l] = each[l].wind[i];
        }
}

/* RK4's right-hand side on the structure of arrays X. */
static void batch_deriv(void *ctx, double t, const double *X, double *DX)
{
    batch *b = ctx;
    mq_wrench_batch d;
    batch_disturbances(b, t, X, &d);
    b->plant->deriv_batch(b->plant_batch, t, X, b->U, &d, DX);
}

/* Lane l's state and commands into X and U. */
static void gather(batch *b, int l, const sim_lane *from)
{
    const double *x = from->row, *u = from->row + b->nx;
    for (int i = 0; i < b->nx; i++)
        b->X[i * MQ_BATCH + l] = x[i];
    for (int i = 0; i < b->nu; i++)
        b->U[i * MQ_BATCH + l] = u[i];
}

/* Step the lanes until each run has ended. */
static void batch_simulate(batch *b, const sim_plan *pl, const volatile sig_atomic_t *interrupt)
{
    for (long long k = 0;; k++) {
        double t = (double)k * pl->dt;
        mq_wrench_batch at;
        int records = sim_records_at(pl, k) && b->ndist > 0;
        if (records) {
            for (int l = 0; l < b->n; l++)
                if (b->active[l])
                    gather(b, l, b->lane[l]);
            batch_disturbances(b, t, b->X, &at);
        }
        int first = -1;
        for (int l = 0; l < b->n; l++) {
            if (!b->active[l])
                continue;
            mq_wrench d;
            for (int i = 0; records && i < 3; i++) {
                d.force[i] = at.force[i][l];
                d.torque[i] = at.torque[i][l];
                d.wind[i] = at.wind[i][l];
            }
            b->active[l] = sim_step_begin(b->lane[l], pl, k, records ? &d : NULL, interrupt);
            if (b->active[l] && first < 0)
                first = l;
        }
        if (first < 0)
            return;
        /* a lane that has ended computes on a running lane's values, ignored */
        for (int l = 0; l < MQ_BATCH; l++)
            gather(b, l, b->lane[l < b->n && b->active[l] ? l : first]);
        mq_rk4_step(batch_deriv, b, t, (double)(k + 1) * pl->dt, b->nx * MQ_BATCH, b->X, b->work);
        for (int l = 0; l < b->n; l++) {
            if (!b->active[l])
                continue;
            lane_values(b->X, b->nx, l, b->lane[l]->row);
            b->active[l] = sim_step_end(b->lane[l], pl, k);
        }
    }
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
        int same = s->plant == plant && s->ndist == s0->ndist;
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
    size_t room = (size_t)MQ_BATCH * (size_t)(7 * b->nx + b->nu) + (size_t)b->nx;
    b->X = malloc(sizeof(double) * room);
    if (!b->X || !(b->plant_batch = plant->batch_new(selves, n))) {
        free(b->X);
        return -1;
    }
    b->U = b->X + MQ_BATCH * b->nx;
    b->work = b->U + MQ_BATCH * b->nu;
    b->xl = b->work + 5 * MQ_BATCH * b->nx;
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
