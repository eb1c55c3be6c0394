/*
 * sine_gust.c - the sinusoidal gust of the seed's Eq. 27, a force in the
 * ground frame:
 *   F_i = amplitude_i sin(frequency_i t),   i = x, y, z,
 * with the seed's nominal values 0.2 N and pi rad/s on every axis. The
 * seed makes each amplitude and frequency random: with inputs
 *   amplitude = { uq.normal(0.2, 0.1), uq.normal(0.2, 0.1), uq.normal(0.2, 0.1) },
 *   frequency = { uq.normal(math.pi, 0.3), uq.normal(math.pi, 0.3), uq.normal(math.pi, 0.3) }
 * it is Eq. 27 with six independent germs (the corrected form). As printed,
 * Eq. 27 lets xi_3 drive both the z amplitude and the x frequency (and
 * leaves xi_5 out): bind 0.2 + 0.1 * xi3 and math.pi + 0.3 * xi3 of one
 * input xi3 = uq.normal(0, 1). scenarios/seed.lua builds both forms; the
 * model itself only sees numbers.
 *
 * acts_on = "torque" applies the same law to the body-frame torque T^d
 * instead (the disturbance torque the seed leaves to future work), the
 * amplitudes then in N m; a scenario that lists two sine gusts, one on
 * each, has both.
 */
#include <math.h>
#include <stdlib.h>

#include "mavuq/plugin.h"

enum { P_AMP, P_FREQ, P_ACTS_ON, P_COUNT };

static const double amplitude_default[3] = { 0.2, 0.2, 0.2 };
static const double frequency_default[3] = { MQ_PI, MQ_PI, MQ_PI };

static const mq_param params[P_COUNT] = {
    { "amplitude", MQ_VECTOR, 3, 0, amplitude_default, 0, -1e4, 1e4, 0, "N", NULL,
      "amplitude of the gust on x, y, z (N m when acts_on = 'torque')" },
    { "frequency", MQ_VECTOR, 3, 0, frequency_default, 0, 0, 1e4, 0, "rad/s", NULL,
      "angular frequency of the gust on x, y, z" },
    { "acts_on", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "force|torque",
      "what the law drives: the force (ground frame) or the torque T^d (body frame)" },
};

/* Every RK4 stage of a run falls on the grid of half steps, t = m dt/2 (to
 * rounding), and each axis's sin(w t) is carried along that grid by angle
 * addition: one half step turns (sin, cos) by the angle w dt/2, in the form
 *   s' = s - (a s - b c),  c' = c - (a c + b s),  a = 2 sin^2(w dt/4), b = sin(w dt/2),
 * whose small increments keep the rounding of a step below an ulp. A real
 * sin and cos re-anchor the pair every ANCHOR half steps, so the error stays
 * at rounding level (within 1e-14 of the amplitude over a mission). The
 * value at m is always the anchor at m - m % ANCHOR turned m % ANCHOR times,
 * whatever was asked before, so eval stays a function of t. Times off the
 * grid get sin(). */
enum { ANCHOR = 16 };

typedef struct {
    double amp[3], freq[3];
    int on_torque;
    double half, inv_half;    /* dt/2 and its inverse; half = 0: no grid */
    double fmax;              /* the largest frequency */
    double a[3], b[3];        /* one half step's turn: 2 sin^2(w half/2), sin(w half) */
    long long m;              /* the grid point of s and c; -1: none yet */
    double s[3], c[3];        /* sin and cos of w m half on every axis */
} sine_gust;

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    sine_gust *s = malloc(sizeof *s);
    if (!s) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    s->on_torque = p[P_ACTS_ON].v[0] == 1;
    s->half = env->dt > 0 ? env->dt / 2 : 0;
    s->inv_half = s->half > 0 ? 1 / s->half : 0;
    s->fmax = 0;
    s->m = -1;
    for (int i = 0; i < 3; i++) {
        s->amp[i] = p[P_AMP].v[i];
        s->freq[i] = p[P_FREQ].v[i];
        s->fmax = fmax(s->fmax, s->freq[i]);
        double q = sin(s->freq[i] * s->half / 2);
        s->a[i] = 2 * q * q;
        s->b[i] = sin(s->freq[i] * s->half);
    }
    return s;
}

/* s and c of every axis at grid point m >= 0. */
static void move_to(sine_gust *g, long long m)
{
    long long anchor = m - m % ANCHOR;
    if (g->m < anchor || g->m > m) {
        for (int i = 0; i < 3; i++) {
            double angle = g->freq[i] * ((double)anchor * g->half);
            g->s[i] = sin(angle);
            g->c[i] = cos(angle);
        }
        g->m = anchor;
    }
    for (; g->m < m; g->m++)
        for (int i = 0; i < 3; i++) {
            double s = g->s[i], c = g->c[i];
            g->s[i] = s - (g->a[i] * s - g->b[i] * c);
            g->c[i] = c - (g->a[i] * c + g->b[i] * s);
        }
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    (void)x, (void)err, (void)errlen;
    sine_gust *g = self;
    double *target = g->on_torque ? out->torque : out->force;
    double q = t * g->inv_half;
    long long m = q >= 0 && q < 0x1p52 ? (long long)(q + 0.5) : -1;
    /* t = (m + d / half) half: sin(w t) = s cos(w d) + c sin(w d) = s + c w d to
     * rounding while |w d| < 1e-8 */
    double d = t - (double)m * g->half;
    if (g->half == 0 || m < 0 || fabs(d) * g->fmax >= 1e-8) {
        for (int i = 0; i < 3; i++)
            target[i] = g->amp[i] * sin(g->freq[i] * t);
        return 0;
    }
    move_to(g, m);
    for (int i = 0; i < 3; i++)
        target[i] = g->amp[i] * (g->s[i] + g->c[i] * (g->freq[i] * d));
    return 0;
}

/* A value of every lane as one GCC vector (aligned as a double is,
 * aliasing doubles): a batch's arithmetic is each lane's, element by
 * element. */
typedef double lanes_v __attribute__((vector_size(MQ_BATCH * sizeof(double)), aligned(8),
                                      may_alias));
typedef long long lanes_mask __attribute__((vector_size(MQ_BATCH * sizeof(long long)),
                                            aligned(8), may_alias));

/* A batch: the lanes' gusts side by side, a vector of lanes per axis, on
 * one grid point m, so that eval_batch turns them all at once. */
typedef struct {
    int on_torque;
    double half, inv_half;
    long long m;
    lanes_v fmax;
    lanes_v amp[3], freq[3], a[3], b[3], s[3], c[3];
} sine_gust_batch;

/* Lanes batch when they act on the same part with the same step. */
static void *batch_new(void *const *selves, int lanes)
{
    const sine_gust *first = selves[0];
    sine_gust_batch *b = malloc(sizeof *b);
    if (!b)
        return NULL;
    b->on_torque = first->on_torque;
    b->half = first->half;
    b->inv_half = first->inv_half;
    b->m = -1;
    for (int l = 0; l < MQ_BATCH; l++) {
        const sine_gust *g = selves[l < lanes ? l : 0]; /* lanes past n: the first's */
        if (g->on_torque != b->on_torque || g->half != b->half) {
            free(b);
            return NULL;
        }
        b->fmax[l] = g->fmax;
        for (int i = 0; i < 3; i++) {
            b->amp[i][l] = g->amp[i];
            b->freq[i][l] = g->freq[i];
            b->a[i][l] = g->a[i];
            b->b[i][l] = g->b[i];
        }
    }
    return b;
}

/* move_to for every lane. */
__attribute__((always_inline))
static inline void batch_move_to(sine_gust_batch *g, long long m)
{
    long long anchor = m - m % ANCHOR;
    if (g->m < anchor || g->m > m) {
        for (int i = 0; i < 3; i++)
            for (int l = 0; l < MQ_BATCH; l++) {
                double angle = g->freq[i][l] * ((double)anchor * g->half);
                g->s[i][l] = sin(angle);
                g->c[i][l] = cos(angle);
            }
        g->m = anchor;
    }
    for (; g->m < m; g->m++)
        for (int i = 0; i < 3; i++) {
            lanes_v s = g->s[i], c = g->c[i];
            g->s[i] = s - (g->a[i] * s - g->b[i] * c);
            g->c[i] = c - (g->a[i] * c + g->b[i] * s);
        }
}

/* eval for every lane: each lane's grid test with its own frequencies. */
__attribute__((target_clones("avx2", "default")))
static void eval_batch(void *batch, double t, const double *x, mq_wrench_batch *out)
{
    (void)x;
    sine_gust_batch *g = batch;
    double (*target)[MQ_BATCH] = g->on_torque ? out->torque : out->force;
    double q = t * g->inv_half;
    long long m = q >= 0 && q < 0x1p52 ? (long long)(q + 0.5) : -1;
    double d = t - (double)m * g->half;
    int on = g->half != 0 && m >= 0, grid[MQ_BATCH], all = on;
    lanes_mask far = fabs(d) * g->fmax >= 1e-8;
    for (int l = 0; l < MQ_BATCH; l++) {
        grid[l] = on && !far[l];
        all &= grid[l];
    }
    if (all) { /* the common case: every lane on the grid */
        batch_move_to(g, m);
        lanes_v *to = (lanes_v *)target;
        for (int i = 0; i < 3; i++)
            to[i] = g->amp[i] * (g->s[i] + g->c[i] * (g->freq[i] * d));
        return;
    }
    for (int l = 0; l < MQ_BATCH; l++) {
        if (!grid[l]) {
            for (int i = 0; i < 3; i++)
                target[i][l] = g->amp[i][l] * sin(g->freq[i][l] * t);
            continue;
        }
        batch_move_to(g, m);
        for (int i = 0; i < 3; i++)
            target[i][l] = g->amp[i][l] * (g->s[i][l] + g->c[i][l] * (g->freq[i][l] * d));
    }
}

static const mq_disturbance_ops ops = {
    .size = sizeof ops, .create = create, .destroy = free, .eval = eval,
    .batch_new = batch_new, .batch_free = free, .eval_batch = eval_batch,
};

static const mq_component sine_gust_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "sine_gust", "2.0",
    "the seed's sinusoidal gust force (Eq. 27), amplitude_i sin(frequency_i t) per axis; or the "
    "same law on the torque",
    { params, P_COUNT, NULL, 0 },
    { .disturbance = &ops }, NULL,
};

MQ_PLUGIN(sine_gust)
{
    return &sine_gust_component;
}
