/*
 * sparse_pce.c - sparse polynomial chaos expansions (DESIGN section 6):
 * terms chosen from a candidate basis by the host's sparse regression
 * (LARS, OMP, or all of them by least squares), the degree adaptive, whole
 * trajectories compressed. This file holds the methods' options, their
 * plan and fit, the design matrix and the ops; the fitted surrogate, its
 * candidates and their transform are in sparse_surrogate.c, the fit of one
 * target (its degree and error) in sparse_target.c, the groups (an output
 * by itself, a series by its modes) in sparse_groups.c, the saved bytes in
 * sparse_save.c.
 *
 * Candidates: the basis of degree max_order with the hyperbolic truncation
 * q and at most `interaction` inputs in a term; the candidates of degree p
 * are its terms of q-norm at most p, the design matrix's columns 1 ..
 * ncand[p].
 *
 * The series and the scalars are fitted as tasks on the host's worker
 * threads (parallel_for), each writing only its own group.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "sparse_pce.h"

const mq_param sparse_options[SP_OPTIONS] = {
    { "min_order", MQ_INTEGER, 1, 1, NULL, 0, 0, 30, 0, "", NULL,
      "lowest degree of the candidate basis tried" },
    { "max_order", MQ_INTEGER, 1, 5, NULL, 0, 1, 30, 0, "", NULL,
      "highest degree tried: the degree rises while the corrected leave-one-out error falls" },
    { "q", MQ_NUMBER, 1, 1, NULL, 0, 0, 1, MQ_MIN_OPEN, "", NULL,
      "q of the hyperbolic truncation of the candidates (1: total degree)" },
    { "interaction", MQ_INTEGER, 1, 0, NULL, 0, 0, 1000, 0, "", NULL,
      "the most inputs in one candidate term (0: no limit)" },
    { "series", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "modes|times",
      "a channel over time: fitted by the SVD modes of its samples (modes) or time by time" },
    { "compression", MQ_NUMBER, 1, 1e-8, NULL, 0, 0, 1, MQ_MAX_OPEN, "", NULL,
      "share of a channel's variance the modes left out may hold (0: keep every mode)" },
    { "transform", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "none|uniform",
      "polynomials of each input's own germ (none), or Legendre polynomials of u = 2 F(xi) - 1, "
      "each germ with a density mapped to a uniform one by its CDF F (uniform)" },
};

/* ---- the design matrix ----------------------------------------------------- */

/* The q-norm degree of each term of basis b: the least p whose basis
 * holds it (the basis's own test, sum_k alpha_k^q <= (p + 1e-12)^q). */
static void term_orders(const mq_host *host, const mq_basis *b, int P, int d, double q,
                        int top, int *order)
{
    for (int j = 0; j < P; j++) {
        const int *alpha = host->basis_term(b, j);
        double cost = 0;
        for (int k = 0; k < d; k++)
            cost += pow(alpha[k], q);
        int p = 0;
        while (p < top && cost > pow(p + 1e-12, q))
            p++;
        order[j] = p;
    }
}

/* The columns of f in order of their terms' q-norm degree (basis order
 * within a degree), and how many candidates each degree has. */
static int order_columns(fitter *f, const mq_basis *b, int d, double q)
{
    int *order = malloc(sizeof(int) * (size_t)f->P);
    f->term = malloc(sizeof(int) * (size_t)f->P);
    f->ncand = calloc((size_t)f->max_order + 1, sizeof(int));
    if (!order || !f->term || !f->ncand) {
        free(order);
        return -1;
    }
    term_orders(f->host, b, f->P, d, q, f->max_order, order);
    int at = 0;
    for (int p = 0; p <= f->max_order; p++) {
        for (int j = 0; j < f->P; j++)
            if (order[j] == p)
                f->term[at++] = j;
        f->ncand[p] = at - 1; /* every column but the constant's */
    }
    free(order);
    return 0;
}

void fitter_free(fitter *f)
{
    free(f->term);
    free(f->ncand);
    free(f->A);
    if (f->design)
        f->host->sparse_free(f->design);
    f->term = NULL;
    f->ncand = NULL;
    f->A = NULL;
    f->design = NULL;
}

/* The number of groups of a fit: one per scalar, and per series one (modes)
 * or one per time. */
int count_groups(const mq_fit_data *data, int by_modes)
{
    int series = MQ_HAS(mq_fit_data, data, ntimes) ? data->nseries : 0;
    int T = series > 0 ? data->ntimes : 0;
    return by_modes ? data->nout - series * T + series : data->nout;
}

sparse *sparse_prepare(const mq_fit_data *data, const fitter *how, int transform, double q,
                       int interaction, int by_modes, fitter *f)
{
    const mq_host *host = data->host;
    int n = data->n, d = data->d;
    *f = *how;
    f->n = n;
    sparse *s = calloc(1, sizeof *s);
    if (!s) {
        host->error(f->err, f->errlen, "out of memory");
        return NULL;
    }
    s->host = host;
    s->d = d;
    s->nout = data->nout;
    s->transform = transform;
    double *psi = NULL;
    if (set_germs(s, data->germs) != 0) {
        host->error(f->err, f->errlen, "out of memory");
        goto fail;
    }
    s->basis = candidates(host, s->germs + d, d, f->max_order, "max_order", q, interaction,
                          f->err, f->errlen);
    if (!s->basis)
        goto fail;
    s->P = f->P = host->basis_size(s->basis);
    s->ngroups = count_groups(data, by_modes);
    s->groups = calloc((size_t)s->ngroups, sizeof(group));
    s->group_of = malloc(sizeof(int) * (size_t)data->nout);
    s->loo = malloc(sizeof(double) * (size_t)data->nout);
    f->A = malloc(sizeof(double) * (size_t)n * (size_t)s->P);
    psi = malloc(sizeof(double) * (size_t)(s->P + d));
    if (!s->groups || !s->group_of || !s->loo || !f->A || !psi ||
        order_columns(f, s->basis, d, q) != 0) {
        host->error(f->err, f->errlen, "out of memory for %d outputs of %d candidate terms",
                    data->nout, s->P);
        goto fail;
    }
    for (int k = 0; k < data->nout; k++)
        s->group_of[k] = -1;
    for (int i = 0; i < n; i++) {
        candidates_at(s, data->xi + (size_t)i * (size_t)d, psi + s->P, psi);
        for (int j = 0; j < s->P; j++)
            f->A[(size_t)j * (size_t)n + (size_t)i] = psi[f->term[j]];
    }
    free(psi);
    psi = NULL;
    if (!(f->design = host->sparse_new(n, s->P, f->A, f->err, f->errlen)))
        goto fail;
    return s;
fail:
    free(psi);
    fitter_free(f);
    sparse_destroy(s);
    return NULL;
}

/* ---- the fits as tasks ---------------------------------------------------------- */

/* The fit's tasks, one per group: a series by its modes (the first
 * `series` groups), or an output by itself, run by the host's
 * parallel_for. Each writes its own group and outputs, so the fit is the
 * same on any number of threads; the error kept is that of the first task
 * that fails, in task order. */
typedef struct {
    const fitter *f;
    sparse *s;
    const mq_fit_data *data;
    int series, T;
    double compression;
} work;

/* Task t of the work ctx, with a fitter of its own whose errors go to err. */
static int do_task(void *ctx, int t, char *err, size_t errlen)
{
    const work *w = ctx;
    fitter f = *w->f;
    f.err = err;
    f.errlen = errlen;
    int *pos = malloc(sizeof(int) * (size_t)f.P), n = w->data->n, rc;
    if (!pos)
        return f.host->error(err, errlen, "out of memory for a fit of %d terms", f.P);
    if (t < w->series)
        rc = fit_modes(&f, w->s, w->data->y + (size_t)t * (size_t)w->T * (size_t)n, t * w->T,
                       w->T, w->compression, &w->s->groups[t], pos);
    else /* the output of a group of its own */
        rc = fit_output(&f, w->s, w->data->y, w->series * w->T + (t - w->series), t, pos);
    free(pos);
    return rc;
}

/* ---- plan, fit and load ------------------------------------------------------ */

/* The options' orders, checked: min_order <= max_order. */
static int read_orders(const mq_host *host, const mq_value *options, int *lo, int *hi, char *err,
                       size_t errlen)
{
    *lo = (int)options[SP_MIN_ORDER].v[0];
    *hi = (int)options[SP_MAX_ORDER].v[0];
    if (*lo > *hi)
        return host->error(err, errlen, "min_order: expected at most max_order = %d, got %d",
                           *hi, *lo);
    return 0;
}

/* How the method chooses its terms: the selector its descriptor carries. */
static mq_selector selector_of(const mq_component *component)
{
    return *(const mq_selector *)component->data;
}

/* The least number of samples for the options. */
static int sparse_plan(const mq_component *component, const mq_value *options,
                       const mq_fit_data *data, mq_fit_plan *out, char *err, size_t errlen)
{
    mq_selector how = selector_of(component);
    const mq_host *host = data->host;
    int lo, hi;
    if (read_orders(host, options, &lo, &hi, err, errlen) != 0)
        return -1;
    mq_basis *b = candidates(host, data->germs, data->d, how == MQ_SELECT_ALL ? lo : hi,
                             how == MQ_SELECT_ALL ? "min_order" : "max_order",
                             options[SP_Q].v[0], (int)options[SP_INTERACTION].v[0], err,
                             errlen);
    if (!b)
        return -1;
    int P = host->basis_size(b);
    host->basis_free(b);
    if (how == MQ_SELECT_ALL) {
        out->min_samples = P + 1;
        snprintf(out->what, sizeof out->what, "%d terms of order %d in %d inputs, and one more",
                 P, lo, data->d);
    } else {
        out->min_samples = 2 * (data->d + 1) > 10 ? 2 * (data->d + 1) : 10;
        snprintf(out->what, sizeof out->what, "sparse choice among %d candidates of order "
                 "%d in %d inputs", P, hi, data->d);
    }
    return 0;
}

static void *sparse_fit(const mq_component *component, const mq_value *options,
                        const mq_fit_data *data, mq_fit_report *report, char *err,
                        size_t errlen)
{
    (void)report;
    const mq_host *host = data->host;
    int series = MQ_HAS(mq_fit_data, data, ntimes) ? data->nseries : 0;
    int T = series > 0 ? data->ntimes : 0;
    int by_modes = options[SP_SERIES].v[0] == 0 && series > 0;
    fitter how = { .host = host, .how = selector_of(component), .err = err, .errlen = errlen };
    if (read_orders(host, options, &how.min_order, &how.max_order, err, errlen) != 0)
        return NULL;
    if (data->n < 3) {
        host->error(err, errlen, "samples: expected at least 3 for a sparse fit, got %d",
                    data->n);
        return NULL;
    }
    fitter f;
    sparse *s = sparse_prepare(data, &how, options[SP_TRANSFORM].v[0] == 1, options[SP_Q].v[0],
                               (int)options[SP_INTERACTION].v[0], by_modes, &f);
    if (!s)
        return NULL;
    work w = { &f, s, data, by_modes ? series : 0, T, options[SP_COMPRESSION].v[0] };
    int rc = host->parallel_for(s->ngroups, do_task, &w, err, errlen);
    fitter_free(&f);
    if (rc != 0) {
        sparse_destroy(s);
        return NULL;
    }
    return s;
}

static void *sparse_load(const mq_component *component, const mq_value *options,
                         const mq_fit_data *data, const void *buf, size_t len, char *err,
                         size_t errlen)
{
    (void)component;
    return sparse_from_bytes(data, options[SP_TRANSFORM].v[0] == 1, options[SP_Q].v[0],
                             (int)options[SP_MAX_ORDER].v[0],
                             (int)options[SP_INTERACTION].v[0], 1, buf, len, err, errlen);
}

const mq_surrogate_ops sparse_ops = {
    .size = sizeof sparse_ops,
    .family = "pce",
    .plan = sparse_plan,
    .fit = sparse_fit,
    .destroy = sparse_destroy,
    .eval = sparse_eval,
    .validation = sparse_validation,
    .expansion = sparse_expansion,
    .save = sparse_save,
    .load = sparse_load,
    .modes = sparse_modes,
};
