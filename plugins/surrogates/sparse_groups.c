/*
 * sparse_groups.c - the groups of a sparse fit (sparse_pce.h): outputs on
 * one set of terms, a scalar (metric) fitted by itself or a series by the
 * SVD modes of its samples.
 *
 * Series (series = "modes"): the n x T matrix of a channel's samples over
 * its T times, centred by its mean over the samples mu(t) and scaled by
 * their standard deviation sd(t) (so that the quiet start of a mission
 * counts as much as its lively end: its modes are then simple and fitted
 * well, instead of being the small remainder of the late ones), is
 * factored by its SVD, Yc = U S V'. The leading modes that leave at most
 * `compression` of the total sum(S^2) out are kept; the scores z_i = S_i
 * U_i of each are fitted, and the series at time t is mu(t) + sd(t)
 * sum_i V_ti z_i(xi), so its coefficients are mu(t) e_0 + sd(t) sum_i V_ti
 * c_i on the union of the modes' terms: means, variances (with every cross
 * term between modes: var(t) = sd(t)^2 sum_ij V_ti V_tj sum_k c_ik c_jk)
 * and Sobol indices follow from them exactly (the host's, from the
 * expansion). The leave-one-out error at t
 * is the mean square of the recombined residuals, sum_i V_ti r_i (r_i mode
 * i's leave-one-out residuals, corrected) plus the part of the modes left
 * out, over the variance of the samples at t. A time at which every sample
 * is the same (but for rounding: is_constant) is that constant. series =
 * "times" fits every time
 * by itself; scalars (metrics) are always fitted by themselves.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sparse_pce.h"

/* Give group g the union of the terms of the fits t (m of them, in
 * candidate columns, the constant always among them), with room for
 * count x nterms coefficients, zeroed; pos (P ints) maps a column to its
 * place. 0, or -1 when out of memory. */
int group_terms(const sparse *s, group *g, const target *t, int m, int count, int *pos)
{
    for (int j = 0; j < s->P; j++)
        pos[j] = -1;
    pos[0] = 0;
    for (int i = 0; i < m; i++)
        for (int u = 0; u < t[i].nterms; u++)
            pos[t[i].terms[u]] = 0;
    g->nterms = 0;
    for (int j = 0; j < s->P; j++)
        if (pos[j] >= 0)
            pos[j] = g->nterms++;
    g->count = count;
    g->col = malloc(sizeof(int) * (size_t)g->nterms);
    g->alpha = malloc(sizeof(int) * (size_t)g->nterms * (size_t)s->d);
    g->coef = calloc((size_t)count * (size_t)g->nterms, sizeof(double));
    if (!g->col || !g->alpha || !g->coef)
        return -1;
    for (int j = 0; j < s->P; j++)
        if (pos[j] >= 0) {
            g->col[pos[j]] = j;
            memcpy(g->alpha + (size_t)pos[j] * (size_t)s->d, s->host->basis_term(s->basis, j),
                   sizeof(int) * (size_t)s->d);
        }
    for (int i = 0; i < m; i++)
        if (t[i].degree > g->degree)
            g->degree = t[i].degree;
    return 0;
}

/* Output k (column k of y) fitted by itself into group g of s; pos has
 * room for s->P. 0, or -1 with f->err. */
int fit_output(const fitter *f, sparse *s, const double *y, int k, int g, int *pos)
{
    target t;
    if (target_init(&t, f->n, f->P) != 0)
        return f->host->error(f->err, f->errlen, "out of memory for a fit of %d terms", f->P);
    group *gr = &s->groups[g];
    gr->first = k;
    int rc = fit_target(f, y + (size_t)k * (size_t)f->n, &t);
    if (rc == 0 && group_terms(s, gr, &t, 1, 1, pos) != 0)
        rc = f->host->error(f->err, f->errlen, "out of memory for output %d", k + 1);
    if (rc == 0) {
        for (int u = 0; u < t.nterms; u++)
            gr->coef[pos[t.terms[u]]] = t.coef[u];
        s->group_of[k] = g;
        s->loo[k] = t.loo;
    }
    target_free(&t);
    return rc;
}

/* The number of leading modes, of the r singular values sv, that leave at
 * most eps of their total square out. */
static int modes_kept(int r, const double *sv, double eps)
{
    double total = 0, rest = 0;
    for (int i = 0; i < r; i++)
        total += sv[i] * sv[i];
    if (!(total > 0))
        return 0;
    int m = r;
    for (; m > 0; m--) {
        rest += sv[m - 1] * sv[m - 1];
        if (rest > eps * total)
            break;
    }
    return m;
}

void modes_free(modes *md)
{
    free(md->mu);
    free(md->sd);
    free(md->Yc);
    free(md->sv);
    free(md->U);
    free(md->Vt);
    memset(md, 0, sizeof *md);
}

int modes_of(const fitter *f, const double *Y, int T, double eps, modes *md)
{
    const mq_host *host = f->host;
    int n = f->n, r = n < T ? n : T;
    memset(md, 0, sizeof *md);
    md->T = T;
    md->r = r;
    md->mu = malloc(sizeof(double) * (size_t)T);
    md->sd = malloc(sizeof(double) * (size_t)T);
    md->Yc = malloc(sizeof(double) * (size_t)n * (size_t)T);
    double *work = malloc(sizeof(double) * (size_t)n * (size_t)T);
    md->sv = malloc(sizeof(double) * (size_t)r);
    md->U = malloc(sizeof(double) * (size_t)n * (size_t)r);
    md->Vt = malloc(sizeof(double) * (size_t)r * (size_t)T);
    if (!md->mu || !md->sd || !md->Yc || !work || !md->sv || !md->U || !md->Vt) {
        free(work);
        modes_free(md);
        return host->error(f->err, f->errlen, "out of memory for the modes of %d x %d outputs",
                           n, T);
    }
    for (int k = 0; k < T; k++) {
        const double *y = Y + (size_t)k * (size_t)n;
        double *yc = md->Yc + (size_t)k * (size_t)n, mean = 0, sq = 0;
        for (int i = 0; i < n; i++)
            mean += y[i];
        md->mu[k] = mean / n;
        for (int i = 0; i < n; i++) {
            yc[i] = y[i] - md->mu[k];
            sq += yc[i] * yc[i];
        }
        md->sd[k] = is_constant(n, y) ? 0 : sqrt(sq / n);
        for (int i = 0; i < n; i++)
            yc[i] = md->sd[k] > 0 ? yc[i] / md->sd[k] : 0;
    }
    memcpy(work, md->Yc, sizeof(double) * (size_t)n * (size_t)T);
    int rc = host->svd(n, T, work, md->sv, md->U, md->Vt, f->err, f->errlen);
    free(work);
    if (rc != 0) {
        modes_free(md);
        return -1;
    }
    md->m = modes_kept(r, md->sv, eps);
    return 0;
}

void mode_values(const modes *md, int n, int i, double *z)
{
    for (int l = 0; l < n; l++)
        z[l] = md->sv[i] * md->U[(size_t)i * (size_t)n + (size_t)l];
}

int modes_group(const fitter *f, sparse *s, const double *Y, int first, const modes *md,
                const target *t, group *g, int *pos)
{
    int n = f->n, T = md->T, r = md->r, m = md->m;
    g->first = first;
    g->modes = m;
    if (group_terms(s, g, t, m, T, pos) != 0)
        return f->host->error(f->err, f->errlen, "out of memory for %d outputs", T);
    for (int k = 0; k < T; k++) {
        double *c = g->coef + (size_t)k * (size_t)g->nterms;
        const double *y = Y + (size_t)k * (size_t)n, *yc = md->Yc + (size_t)k * (size_t)n;
        s->group_of[first + k] = (int)(g - s->groups);
        if (is_constant(n, y)) { /* exactly that constant, without rounding */
            c[0] = y[0];
            s->loo[first + k] = 0;
            continue;
        }
        c[0] = md->mu[k];
        for (int i = 0; i < m; i++) {
            double phi = md->sd[k] * md->Vt[(size_t)k * r + i];
            for (int u = 0; u < t[i].nterms; u++)
                c[pos[t[i].terms[u]]] += phi * t[i].coef[u];
        }
        /* residual of sample l: Yc - sum_i V_ki (S_i U_li - r_li) */
        double sq = 0, var = 0;
        for (int l = 0; l < n; l++) {
            double e = yc[l];
            for (int i = 0; i < m; i++)
                e -= md->Vt[(size_t)k * r + i] * (md->sv[i] * md->U[(size_t)i * n + l] - t[i].res[l]);
            sq += e * e;
            var += yc[l] * yc[l];
        }
        s->loo[first + k] = sq / var;
    }
    return 0;
}

/* Series block Y (n x T, column-major) of outputs first.. fitted by its
 * SVD modes, leaving at most eps of its variance out, into group g of s;
 * pos has room for s->P. 0, or -1 with f->err. */
int fit_modes(const fitter *f, sparse *s, const double *Y, int first, int T, double eps,
              group *g, int *pos)
{
    modes md;
    if (modes_of(f, Y, T, eps, &md) != 0)
        return -1;
    int n = f->n, rc = -1;
    double *z = malloc(sizeof(double) * (size_t)n);
    target *t = calloc((size_t)(md.m > 0 ? md.m : 1), sizeof(target));
    if (!z || !t) {
        f->host->error(f->err, f->errlen, "out of memory for the modes of %d x %d outputs", n, T);
        goto done;
    }
    for (int i = 0; i < md.m; i++) {
        mode_values(&md, n, i, z);
        if (target_init(&t[i], n, f->P) != 0) {
            f->host->error(f->err, f->errlen, "out of memory for mode %d", i + 1);
            goto done;
        }
        if (fit_target(f, z, &t[i]) != 0)
            goto done;
    }
    rc = modes_group(f, s, Y, first, &md, t, g, pos);
done:
    for (int i = 0; t && i < md.m; i++)
        target_free(&t[i]);
    free(t);
    free(z);
    modes_free(&md);
    return rc;
}
