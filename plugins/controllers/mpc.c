/*
 * mpc.c - the linear MPC of the seed's section 3 (Prado and Santos 2014
 * style), with the defaults of DESIGN section 5.
 *
 * Every `period` it predicts the position over `horizon` steps with a double
 * integrator per axis (ZOH), input the thrust vector u (N, ground frame):
 *   x = [r; v],  x+ = A x + B (u/m) + B g_vec,
 * and minimises sum_k |x_k - x_ref,k|^2_Q + sum_k |u_k - u_ref,k|^2_R subject
 * to the thrust vector staying in the pyramid inscribed in the tilt cone,
 * below the cap f_max cos(phi_max) and above the floor f_min; u_ref,k is
 * hover, m g e3, or with input_reference = "trajectory" the thrust that
 * carries the model along the reference's velocity over period k (a
 * minimum-snap mission accelerates almost everywhere, and a pull towards
 * hover makes the loop lag it). In the
 * deviation du = u - m g e3 gravity cancels, the problem is a dense QP whose
 * H and constraints never change, and du = 0 (hover) is always feasible; it
 * is solved exactly by the dual active-set method, warm-started. It is a
 * thrust-vector controller: the host's adapter adds the shared parameters
 * (period, phi_max, the thrust ratios, yaw, attitude gains), holds the
 * first thrust vector over the period and runs the attitude loop.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/plugin.h"

enum { P_HORIZON, P_QPOS, P_QVEL, P_R, P_FACES, P_PREVIEW, P_INPUT_REFERENCE, P_COUNT };

/* What the horizon aims at (parameter preview). */
enum { PREVIEW_TRAJECTORY, PREVIEW_HOLD, PREVIEW_HOLD_VELOCITY };

/* What R's term pulls each input towards (parameter input_reference). */
enum { INPUT_HOVER, INPUT_TRAJECTORY };

static const double q_pos_def[3] = { 10, 10, 10 }, q_vel_def[3] = { 1, 1, 1 };
static const double r_def[3] = { 2, 2, 2 };

static const mq_param params[P_COUNT] = {
    { "horizon", MQ_INTEGER, 1, 20, NULL, 0, 1, 200, 0, "", NULL,
      "prediction horizon N, in periods" },
    { "q_position", MQ_VECTOR, 3, 0, q_pos_def, 0, 0, 1e9, MQ_MIN_OPEN, "1/m^2", NULL,
      "state weight Q on the position error, per axis" },
    { "q_velocity", MQ_VECTOR, 3, 0, q_vel_def, 0, 0, 1e9, MQ_MIN_OPEN, "s^2/m^2", NULL,
      "state weight Q on the velocity error, per axis" },
    { "r_thrust", MQ_VECTOR, 3, 0, r_def, 0, 0, 1e9, MQ_MIN_OPEN, "1/N^2", NULL,
      "input weight R on the thrust vector's deviation from hover, per axis" },
    { "faces", MQ_INTEGER, 1, 4, NULL, 0, 3, 64, 0, "", NULL,
      "faces of the pyramid inscribed in the tilt cone" },
    { "preview", MQ_CHOICE, 1, 0, NULL, 0, 0, 2, 0, "", "trajectory|hold|hold_velocity",
      "the reference over the horizon: the mission's at t + k Ts (trajectory), or the point "
      "at t held with zero velocity (hold, a setpoint MPC) or with its velocity at t "
      "(hold_velocity)" },
    { "input_reference", MQ_CHOICE, 1, INPUT_HOVER, NULL, 0, 0, 1, 0, "", "hover|trajectory",
      "what R weighs the thrust vector's deviation from: hover, m g e3, or the thrust that "
      "carries the prediction model along the reference's velocity over each period, "
      "m (g e3 + (v_ref(t + (k + 1) Ts) - v_ref(t + k Ts)) / Ts) (trajectory; with preview "
      "trajectory)" },
};

/* The tuning scenarios/seed_calibrated.lua fits to the seed's Table 2 (the
 * values it prints; r_thrust stays at its default). */
static const double seed_q_position[3] = { 5.501, 3.374, 68.26 };
static const double seed_q_velocity[3] = { 0.4905, 0.4372, 0.001 };
static const double seed_kp[3] = { 52.26, 52.26, 25 }, seed_kd[3] = { 20.68, 20.68, 8 };
static const double seed_horizon = 10, seed_preview = PREVIEW_HOLD_VELOCITY;
static const mq_preset_value seed_values[] = {
    { "q_position", seed_q_position, 3 }, { "q_velocity", seed_q_velocity, 3 },
    { "kp_attitude", seed_kp, 3 },        { "kd_attitude", seed_kd, 3 },
    { "horizon", &seed_horizon, 1 },      { "preview", &seed_preview, 1 },
};
static const mq_preset presets[] = {
    { "seed_table2", "fitted to the seed's Table 2 by scenarios/seed_calibrated.lua",
      seed_values, 6 },
};

typedef struct {
    const mq_host *host;
    const mq_mission *mission;
    mq_qp *qp;
    int N, rows;          /* horizon; constraint rows per step */
    int preview;          /* PREVIEW_* */
    int input_reference;  /* INPUT_* */
    double Ts, mass, g;
    double qpos[3], qvel[3], rweight[3];
    double *P;            /* P[d] = Ts^2 (d + 1/2) / m: position effect of an input d steps back */
    double *C, *d;        /* constraints on du, rows x 3 per step, time-major */
    double *grad, *du, *epos, *evel;
} mpc;

static void destroy(void *self)
{
    mpc *c = self;
    if (c->qp)
        c->host->qp_free(c->qp);
    free(c->P);
    free(c->C);
    free(c->d);
    free(c->grad);
    free(c->du);
    free(c->epos);
    free(c->evel);
    free(c);
}

/* H = 2 (S'QS + R): S maps inputs to predicted states; axes decouple. */
static void build_hessian(const mpc *c, const double *r, double *H)
{
    int N = c->N, n = 3 * N;
    double V = c->Ts / c->mass;
    memset(H, 0, sizeof(double) * (size_t)n * (size_t)n);
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++)
            for (int a = 0; a < 3; a++) {
                double s = 0;
                for (int k = (i > j ? i : j) + 1; k <= N; k++)
                    s += c->qpos[a] * c->P[k - 1 - i] * c->P[k - 1 - j] + c->qvel[a] * V * V;
                if (i == j)
                    s += r[a];
                H[(size_t)(3 * i + a) * (size_t)n + (size_t)(3 * j + a)] = 2 * s;
            }
}

/* The pyramid's faces, the cap and the floor, on every du_k. */
static void build_constraints(mpc *c, int faces, const mq_thrust_limits *lim)
{
    int n = 3 * c->N;
    double weight = c->mass * c->g;
    double kappa = tan(lim->tilt_max) * cos(MQ_PI / faces);
    memset(c->C, 0, sizeof(double) * (size_t)(c->rows * c->N) * (size_t)n);
    for (int k = 0; k < c->N; k++) {
        double *row = c->C + (size_t)(k * c->rows) * (size_t)n + 3 * k;
        double *d = c->d + k * c->rows;
        for (int j = 0; j < faces; j++, row += n) {
            double beta = 2 * MQ_PI * j / faces;
            row[0] = cos(beta);
            row[1] = sin(beta);
            row[2] = -kappa;
            d[j] = kappa * weight;
        }
        row[2] = 1; /* cap */
        d[faces] = lim->f_max * cos(lim->tilt_max) - weight;
        row += n;
        row[2] = -1; /* floor */
        d[faces + 1] = weight - lim->f_min;
    }
}

static void *create(const mq_component *component, const mq_value *p, const mq_thrust_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    const mq_host *host = env->env->host;
    mpc *c = calloc(1, sizeof *c);
    if (!c) {
        host->error(err, errlen, "out of memory");
        return NULL;
    }
    const mq_vehicle *v = env->vehicle; /* the nominal one it is designed for */
    int faces = (int)p[P_FACES].v[0];
    c->host = host;
    c->mission = env->env->mission;
    c->N = (int)p[P_HORIZON].v[0];
    c->preview = (int)p[P_PREVIEW].v[0];
    c->input_reference = (int)p[P_INPUT_REFERENCE].v[0];
    if (c->input_reference == INPUT_TRAJECTORY && c->preview != PREVIEW_TRAJECTORY) {
        host->error(err, errlen, "input_reference: expected 'hover' with preview '%s' (a held "
                    "reference does not accelerate), got 'trajectory'",
                    c->preview == PREVIEW_HOLD ? "hold" : "hold_velocity");
        free(c);
        return NULL;
    }
    c->rows = faces + 2;
    c->Ts = env->period;
    c->mass = v->mass;
    c->g = v->g;
    memcpy(c->qpos, p[P_QPOS].v, sizeof c->qpos);
    memcpy(c->qvel, p[P_QVEL].v, sizeof c->qvel);
    memcpy(c->rweight, p[P_R].v, sizeof c->rweight);
    int n = 3 * c->N, m = c->rows * c->N;
    c->P = malloc(sizeof(double) * (size_t)c->N);
    c->C = malloc(sizeof(double) * (size_t)m * (size_t)n);
    c->d = malloc(sizeof(double) * (size_t)m);
    c->grad = malloc(sizeof(double) * (size_t)n);
    c->du = malloc(sizeof(double) * (size_t)n);
    c->epos = malloc(sizeof(double) * (size_t)n);
    c->evel = malloc(sizeof(double) * (size_t)n);
    double *H = malloc(sizeof(double) * (size_t)n * (size_t)n);
    if (!c->P || !c->C || !c->d || !c->grad || !c->du || !c->epos || !c->evel || !H) {
        free(H);
        destroy(c);
        host->error(err, errlen, "out of memory for a horizon of %d", (int)p[P_HORIZON].v[0]);
        return NULL;
    }
    for (int k = 0; k < c->N; k++)
        c->P[k] = c->Ts * c->Ts * (k + 0.5) / c->mass;
    build_hessian(c, p[P_R].v, H);
    build_constraints(c, faces, &env->limits);
    char msg[128];
    c->qp = host->qp_new(n, m, H, c->C, NULL, msg, sizeof msg);
    free(H);
    if (!c->qp) {
        host->error(err, errlen, "%s", msg);
        destroy(c);
        return NULL;
    }
    return c;
}

/* Add to the QP's linear term -2 R du_ref,k, du_ref,k = m (v_ref(t + (k +
 * 1) Ts) - v_ref(t + k Ts)) / Ts the input (beyond hover) by which the
 * prediction model's velocity follows the reference's over period k. */
static void add_input_reference(mpc *c, double t)
{
    double r[3], v0[3], v1[3];
    c->host->mission_reference(c->mission, t, r, v0);
    for (int k = 0; k < c->N; k++) {
        c->host->mission_reference(c->mission, t + (k + 1) * c->Ts, r, v1);
        for (int a = 0; a < 3; a++) {
            c->grad[3 * k + a] -= 2 * c->rweight[a] * c->mass * (v1[a] - v0[a]) / c->Ts;
            v0[a] = v1[a];
        }
    }
}

/* The QP's linear term 2 S'Q e for the free response's error e over the
 * horizon: e_k = A^k x0 - x_ref,k, the reference x_ref,k that of t + k Ts,
 * or that of t held (its velocity 0 for PREVIEW_HOLD). */
static void gradient(mpc *c, double t, const double *x)
{
    int N = c->N;
    double V = c->Ts / c->mass, r[3], v[3];
    if (c->preview != PREVIEW_TRAJECTORY) {
        c->host->mission_reference(c->mission, t, r, v);
        if (c->preview == PREVIEW_HOLD)
            v[0] = v[1] = v[2] = 0;
    }
    for (int k = 1; k <= N; k++) {
        if (c->preview == PREVIEW_TRAJECTORY)
            c->host->mission_reference(c->mission, t + k * c->Ts, r, v);
        for (int a = 0; a < 3; a++) {
            c->epos[3 * (k - 1) + a] = x[MQ_X_R + a] + k * c->Ts * x[MQ_X_V + a] - r[a];
            c->evel[3 * (k - 1) + a] = x[MQ_X_V + a] - v[a];
        }
    }
    for (int i = 0; i < N; i++)
        for (int a = 0; a < 3; a++) {
            double sp = 0, sv = 0;
            for (int k = i + 1; k <= N; k++) {
                sp += c->P[k - 1 - i] * c->epos[3 * (k - 1) + a];
                sv += c->evel[3 * (k - 1) + a];
            }
            c->grad[3 * i + a] = 2 * (c->qpos[a] * sp + c->qvel[a] * V * sv);
        }
    if (c->input_reference == INPUT_TRAJECTORY)
        add_input_reference(c, t);
}

/* Constraints of du_0 that hold with equality. */
static int active_on_first(const mpc *c)
{
    int n = 3 * c->N, active = 0;
    for (int j = 0; j < c->rows; j++) {
        const double *row = c->C + (size_t)j * (size_t)n;
        double s = row[0] * c->du[0] + row[1] * c->du[1] + row[2] * c->du[2];
        active += s >= c->d[j] - 1e-9 * (1 + fabs(c->d[j]));
    }
    return active;
}

/* Solve the QP at t and x; its first input is the thrust vector. */
static int update(void *self, double t, const double *x, double f[3], int *active, char *err,
                  size_t errlen)
{
    mpc *c = self;
    gradient(c, t, x);
    mq_qp_status st = c->host->qp_solve(c->qp, c->grad, c->d, c->du, NULL);
    if (st != MQ_QP_SOLVED)
        return c->host->error(err, errlen, "QP %s",
                              st == MQ_QP_INFEASIBLE ? "infeasible" : "iteration limit reached");
    f[0] = c->du[0];
    f[1] = c->du[1];
    f[2] = c->du[2] + c->mass * c->g;
    *active = active_on_first(c);
    return 0;
}

/* ---- batches ------------------------------------------------------------ */

/* A value of every lane as one GCC vector (aligned as a double is,
 * aliasing doubles): a batch's arithmetic is each lane's, element by
 * element. */
typedef double lanes_v __attribute__((vector_size(MQ_BATCH * sizeof(double)), aligned(8),
                                      may_alias));

/* A batch of MPCs that share their horizon, period, preview and mission
 * and whose QPs are one problem: the gradients of every lane at once, the
 * QPs through the host's batched solve. Lanes past n are the first's. */
typedef struct {
    mpc *lane[MQ_BATCH];
    int n;
    mq_qp_batch *qp;
    lanes_v qpos[3], qvel_v[3], rweight[3], mass; /* qvel_v: q_velocity Ts / m */
    lanes_v *P, *epos, *evel, *grad, *du;         /* N, 3N, 3N, 3N, 3N */
} mpc_batch;

static void batch_free(void *batch)
{
    mpc_batch *b = batch;
    if (!b)
        return;
    if (b->qp)
        b->lane[0]->host->qp_batch_free(b->qp);
    free(b->P);
    free(b);
}

static void *batch_new(void *const *selves, int lanes)
{
    mpc *first = selves[0];
    mq_qp *qps[MQ_BATCH];
    for (int l = 0; l < lanes; l++) {
        const mpc *c = selves[l];
        if (c->N != first->N || c->preview != first->preview || c->Ts != first->Ts ||
            c->input_reference != first->input_reference || c->mission != first->mission)
            return NULL;
        qps[l] = c->qp;
    }
    mpc_batch *b = calloc(1, sizeof *b);
    int N = first->N;
    if (!b || !(b->P = malloc(sizeof(lanes_v) * (size_t)(13 * N)))) {
        free(b);
        return NULL;
    }
    b->epos = b->P + N;
    b->evel = b->epos + 3 * N;
    b->grad = b->evel + 3 * N;
    b->du = b->grad + 3 * N;
    b->n = lanes;
    for (int l = 0; l < MQ_BATCH; l++) {
        const mpc *c = b->lane[l] = selves[l < lanes ? l : 0];
        double V = c->Ts / c->mass;
        for (int a = 0; a < 3; a++) {
            b->qpos[a][l] = c->qpos[a];
            b->qvel_v[a][l] = c->qvel[a] * V;
            b->rweight[a][l] = c->rweight[a];
        }
        b->mass[l] = c->mass;
        for (int k = 0; k < N; k++)
            b->P[k][l] = c->P[k];
    }
    if (!(b->qp = first->host->qp_batch_new(qps, lanes))) {
        batch_free(b);
        return NULL;
    }
    return b;
}

/* gradient and add_input_reference of every lane, x the structure of
 * arrays of the states: each lane's operations in their order. */
__attribute__((target_clones("avx2", "default")))
static void batch_gradient(mpc_batch *b, double t, const double *x)
{
    const mpc *c = b->lane[0];
    const lanes_v *X = (const lanes_v *)x;
    int N = c->N;
    double r[3], v[3];
    if (c->preview != PREVIEW_TRAJECTORY) {
        c->host->mission_reference(c->mission, t, r, v);
        if (c->preview == PREVIEW_HOLD)
            v[0] = v[1] = v[2] = 0;
    }
    for (int k = 1; k <= N; k++) {
        if (c->preview == PREVIEW_TRAJECTORY)
            c->host->mission_reference(c->mission, t + k * c->Ts, r, v);
        for (int a = 0; a < 3; a++) {
            b->epos[3 * (k - 1) + a] = X[MQ_X_R + a] + k * c->Ts * X[MQ_X_V + a] - r[a];
            b->evel[3 * (k - 1) + a] = X[MQ_X_V + a] - v[a];
        }
    }
    for (int i = 0; i < N; i++)
        for (int a = 0; a < 3; a++) {
            lanes_v sp = { 0 }, sv = { 0 };
            for (int k = i + 1; k <= N; k++) {
                sp += b->P[k - 1 - i] * b->epos[3 * (k - 1) + a];
                sv += b->evel[3 * (k - 1) + a];
            }
            b->grad[3 * i + a] = 2 * (b->qpos[a] * sp + b->qvel_v[a] * sv);
        }
    if (c->input_reference != INPUT_TRAJECTORY)
        return;
    double v0[3], v1[3];
    c->host->mission_reference(c->mission, t, r, v0);
    for (int k = 0; k < N; k++) {
        c->host->mission_reference(c->mission, t + (k + 1) * c->Ts, r, v1);
        for (int a = 0; a < 3; a++) {
            b->grad[3 * k + a] -= 2 * b->rweight[a] * b->mass * (v1[a] - v0[a]) / c->Ts;
            v0[a] = v1[a];
        }
    }
}

/* update of the due lanes: the gradients together, then the QPs. */
static void update_batch(void *batch, double t, const double *x, const int *due, double *f,
                         int *active, int *failed, char *err, size_t errlen)
{
    mpc_batch *b = batch;
    const double *d[MQ_BATCH];
    mq_qp_status st[MQ_BATCH];
    int n = 3 * b->lane[0]->N;
    batch_gradient(b, t, x);
    for (int l = 0; l < MQ_BATCH; l++)
        d[l] = b->lane[l]->d;
    b->lane[0]->host->qp_batch_solve(b->qp, due, (const double *)b->grad, d, (double *)b->du,
                                     st);
    for (int l = 0; l < b->n; l++) {
        mpc *c = b->lane[l];
        if (!due[l])
            continue;
        if (st[l] != MQ_QP_SOLVED) {
            c->host->error(err + (size_t)l * errlen, errlen, "QP %s",
                           st[l] == MQ_QP_INFEASIBLE ? "infeasible" : "iteration limit reached");
            failed[l] = 1;
            continue;
        }
        for (int i = 0; i < n; i++)
            c->du[i] = b->du[i][l];
        f[l] = c->du[0];
        f[MQ_BATCH + l] = c->du[1];
        f[2 * MQ_BATCH + l] = c->du[2] + c->mass * c->g;
        active[l] = active_on_first(c);
    }
}

static const mq_thrust_ops ops = {
    .size = sizeof ops,
    .default_period = 0.05,
    .create = create,
    .destroy = destroy,
    .update = update,
    .batch_new = batch_new,
    .batch_free = batch_free,
    .update_batch = update_batch,
};

static const mq_component mpc_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_THRUST_CONTROLLER, "mpc", "1.0",
    "linear MPC of the thrust vector with inscribed-pyramid constraints, and attitude loop",
    { params, P_COUNT, presets, 1 },
    { .thrust = &ops }, NULL,
};

MQ_PLUGIN(mpc)
{
    return &mpc_component;
}
