/*
 * kriging_fit.c - the fit of the Kriging surrogate: every target is one
 * process on the germs (kriging.h), a scalar output itself, each mode of
 * a series one (kriging_modes.c); an output whose samples do not vary is
 * that constant. The targets are fitted on the host's worker threads.
 *
 * The validation error of an output: the mean square of its leave-one-out
 * residuals (closed form, the hyperparameters fixed at the fit's; for a
 * series recombined from the modes', plus the part of the modes left
 * out) over the variance of its samples.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "kriging_surrogate.h"

/* One process to fit: its values z at the samples, where it goes, its
 * leave-one-out residuals. */
typedef struct {
    const double *z;
    process *out;
    double *res;
} target;

/* Fit target t's process: its trend's terms, its hyperparameters (found,
 * or the fixed ones, or those of sh->like with its trend) and
 * leave-one-out residuals. */
static int fit_target(const shared *sh, const target *t, char *err, size_t errlen)
{
    const mq_fit_data *data = sh->data;
    const mq_host *host = data->host;
    int n = data->n, d = data->d, p;
    if (sh->like) {
        p = sh->like->gp.p;
        t->out->degrees = malloc(sizeof(int) * (size_t)p * (size_t)d + 1);
        if (!t->out->degrees)
            return host->error(err, errlen, "kriging: out of memory for a trend of %d terms", p);
        memcpy(t->out->degrees, sh->like->degrees, sizeof(int) * (size_t)p * (size_t)d);
    } else {
        p = kriging_trend_terms(sh, t->z, &t->out->degrees, err, errlen);
    }
    if (p < 0)
        return -1;
    double *F = malloc(sizeof(double) * (size_t)n * (size_t)p);
    if (!F)
        return host->error(err, errlen, "kriging: out of memory for a trend of %d terms", p);
    kriging view = { host, (mq_germ *)data->germs, d, 0, 0, 0, NULL, NULL, NULL, 0,
                     sh->trend_in_u };
    kriging_trend_rows(&view, p, t->out->degrees, n, data->xi, F);
    kr_data kd = { host, n, d, p, sh->kernel, data->xi, F, t->z };
    int rc = sh->like   ? kr_process_make(&kd, sh->like->gp.theta, sh->like->gp.eta,
                                          &t->out->gp, err, errlen)
             : sh->scales ? kr_process_make(&kd, sh->scales, sh->search.nugget, &t->out->gp, err,
                                            errlen)
                          : kr_process_search(&kd, &sh->search, &t->out->gp, err, errlen);
    free(F);
    if (rc == 0 && kr_loo(host, &t->out->gp, t->res) != 0)
        rc = host->error(err, errlen, "kriging: out of memory for the leave-one-out errors");
    return rc;
}

/* The fit's targets on the host's worker threads. */
typedef struct {
    const shared *sh;
    const target *t;
} tasks;

static int do_target(void *ctx, int i, char *err, size_t errlen)
{
    const tasks *w = ctx;
    return fit_target(w->sh, &w->t[i], err, errlen);
}

static int count_groups(const mq_fit_data *data)
{
    return data->nseries + (data->nout - data->nseries * data->ntimes);
}

/* The validation errors of group g's outputs, block Y (n x g->count) at
 * the samples, from its processes' values z and leave-one-out residuals
 * res (n each, process after process): the mean square of y less its
 * recombined leave-one-out prediction over the variance of y. */
static void group_errors(kriging *s, const group *g, int n, const double *Y, const double *z,
                         const double *res)
{
    for (int k = 0; k < g->count; k++) {
        const double *y = Y + (size_t)k * n;
        double mean = 0, sq = 0, var = 0;
        if (!(g->sd[k] > 0)) {
            s->loo[g->first + k] = 0;
            continue;
        }
        for (int l = 0; l < n; l++)
            mean += y[l] / n;
        for (int l = 0; l < n; l++) {
            double e = (y[l] - g->mu[k]) / g->sd[k];
            for (int i = 0; i < g->m; i++)
                e -= g->phi[(size_t)k * g->m + i] *
                     (z[(size_t)i * n + l] - res[(size_t)i * n + l]);
            sq += e * e;
            var += (y[l] - mean) * (y[l] - mean) / (g->sd[k] * g->sd[k]);
        }
        s->loo[g->first + k] = sq / var;
    }
}

/* Group j of data, its outputs from first (a series of T times when
 * series, else a scalar), its targets appended to t from *nt, their
 * values copied into z (n each) and residuals into res. 0, or -1. */
static int group_make(const shared *sh, kriging *s, int j, int first, int T, int series,
                      target *t, int *nt, double *z, double *res, char *err, size_t errlen)
{
    const mq_fit_data *data = sh->data;
    const mq_host *host = data->host;
    int n = data->n;
    group *g = &s->groups[j];
    const double *Y = data->y + (size_t)first * n;
    modes md;
    memset(&md, 0, sizeof md);
    if (series && kriging_modes_of(host, n, Y, T, sh->compression, &md, err, errlen) != 0) {
        kriging_modes_free(&md);
        return -1;
    }
    int m = series ? md.m : !kriging_is_constant(n, Y);
    if (kriging_group_init(g, first, T, m) != 0) {
        kriging_modes_free(&md);
        return host->error(err, errlen, "kriging: out of memory for %d outputs", T);
    }
    for (int k = 0; k < T; k++) {
        s->group_of[first + k] = j;
        const double *y = Y + (size_t)k * n;
        g->mu[k] = series ? md.mu[k] : 0;
        g->sd[k] = series ? md.sd[k] : m > 0;
        if (kriging_is_constant(n, y)) { /* exactly that constant */
            g->mu[k] = y[0];
            g->sd[k] = 0;
        }
        for (int i = 0; i < m; i++)
            g->phi[(size_t)k * m + i] = series ? md.Vt[(size_t)k * md.r + i] : 1;
    }
    for (int i = 0; i < m; i++) {
        double *zi = z + (size_t)*nt * n;
        memcpy(zi, series ? md.Z + (size_t)i * n : Y, sizeof(double) * (size_t)n);
        t[*nt].z = zi;
        t[*nt].out = &g->proc[i];
        t[*nt].res = res + (size_t)*nt * n;
        ++*nt;
    }
    kriging_modes_free(&md);
    return 0;
}

void *kriging_fit_all(const shared *sh, const mq_fit_data *data, mq_fit_report *report,
                      char *err, size_t errlen)
{
    const mq_host *host = data->host;
    int n = data->n, ns = data->nseries, T = data->ntimes, ng = count_groups(data);
    kriging *s = kriging_new(data, ng, err, errlen);
    if (!s)
        return NULL;
    s->trend_in_u = sh->trend_in_u;
    size_t most = (size_t)ns * (size_t)(n < T ? n : T) + (size_t)(ng - ns) + 1;
    target *t = calloc(most, sizeof(target));
    double *z = malloc(sizeof(double) * (size_t)n * most);
    double *res = malloc(sizeof(double) * (size_t)n * most);
    int *from = malloc(sizeof(int) * (size_t)(ng + 1));
    int nt = 0;
    if (!t || !z || !res || !from) {
        host->error(err, errlen, "kriging: out of memory for %d outputs", data->nout);
        goto fail;
    }
    for (int j = 0; j < ng; j++) {
        int series = j < ns, first = series ? j * T : ns * T + (j - ns);
        from[j] = nt;
        if (group_make(sh, s, j, first, series ? T : 1, series, t, &nt, z, res, err,
                       errlen) != 0)
            goto fail;
    }
    from[ng] = nt;
    tasks w = { sh, t };
    if (nt > 0 && host->parallel_for(nt, do_target, &w, err, errlen) != 0)
        goto fail;
    for (int j = 0; j < ng; j++) {
        const group *g = &s->groups[j];
        group_errors(s, g, n, data->y + (size_t)g->first * n, z + (size_t)from[j] * n,
                     res + (size_t)from[j] * n);
    }
    for (int i = 0; i < nt; i++)
        s->jittered += t[i].out->gp.jitter > 0;
    if (s->jittered > 0)
        snprintf(report->warning, sizeof report->warning, "%d of the %d processes needed a "
                 "jitter on the diagonal of their correlation matrix to be factored (samples "
                 "nearly at one point, or long length-scales): their predictions are "
                 "slightly smoothed", s->jittered, nt);
    free(t);
    free(z);
    free(res);
    free(from);
    return s;
fail:
    free(t);
    free(z);
    free(res);
    free(from);
    kriging_destroy(s);
    return NULL;
}
