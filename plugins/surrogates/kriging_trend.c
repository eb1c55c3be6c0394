/*
 * kriging_trend.c - the trends of the Kriging surrogate, in the germs'
 * orthonormal polynomials (the host's basis): constant, linear (degree 1),
 * polynomial (every term of total degree up to `degree`, 2 by default),
 * pce (the terms LARS keeps among those of total degree up to p, for p =
 * 1 .. degree, the p of the smallest corrected leave-one-out error of the
 * selection kept; by default degree is the highest whose terms stay
 * within the auto method's count of candidates, so that PC-Kriging needs
 * no degree from its user). The trend's coefficients are the process's,
 * by generalised least squares (kriging_gp.c).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kriging_surrogate.h"

/* Where a pce trend's polynomials live (in_u): a germ with a density
 * other than the uniform one (a normal germ, a family's) maps to u = 2
 * F(xi) - 1 on [-1, 1], its polynomials Legendre's, bounded; the others
 * stay, and so does every germ of a linear or polynomial trend (linear in
 * a normal germ is what a limit state in standard space is). Polynomials
 * of unbounded germs swing in the tails, where no run is: a sparse trend
 * of high degree there inflated the variance the process predicts
 * (PC-Kriging of degree 5 on the seed's mission: 1.3 times its samples'
 * variance). */
static mq_germ trend_germ(const mq_host *host, int in_u, mq_germ g)
{
    return in_u && g != MQ_GERM_UNIFORM && host->germ_continuous(g) ? MQ_GERM_UNIFORM : g;
}

/* The d coordinates of germ point xi where the trend's polynomials take
 * them, into u. */
static void trend_point(const mq_host *host, int in_u, const mq_germ *germs, int d,
                        const double *xi, double *u)
{
    for (int j = 0; j < d; j++)
        u[j] = trend_germ(host, in_u, germs[j]) == germs[j]
                   ? xi[j]
                   : 2 * host->germ_cdf(germs[j], xi[j]) - 1;
}

/* The trend rows of a term list (p x d degrees) at the m points xi (m x
 * d) into F (m x p, column-major; NaN when out of memory, which the host
 * refuses). At each point the polynomials of each coordinate are taken
 * once for every degree a term needs, and the terms are their products. */
void kriging_trend_rows(const kriging *s, int p, const int *degrees, int m, const double *xi,
                        double *F)
{
    int d = s->d, room = 0;
    int *off = malloc(sizeof(int) * (size_t)(d + 1)); /* coordinate j's degrees at off[j] */
    for (int j = 0; off && j < d; j++) {
        int top = 0;
        for (int c = 0; c < p; c++)
            top = degrees[(size_t)c * d + j] > top ? degrees[(size_t)c * d + j] : top;
        off[j] = room;
        room += top + 1;
    }
    double *u = off ? malloc(sizeof(double) * (size_t)(d + room + 1)) : NULL;
    double *at = u ? u + d : NULL;
    for (size_t a = 0; !u && a < (size_t)m * (size_t)p; a++)
        F[a] = NAN;
    for (int i = 0; u && i < m; i++) {
        trend_point(s->host, s->trend_in_u, s->germs, d, xi + (size_t)i * d, u);
        for (int j = 0; j < d; j++) {
            int top = (j + 1 < d ? off[j + 1] : room) - off[j] - 1;
            mq_germ g = trend_germ(s->host, s->trend_in_u, s->germs[j]);
            at[off[j]] = 1;
            for (int k = 1; k <= top; k++)
                at[off[j] + k] = s->host->poly(g, k, u[j]);
        }
        for (int c = 0; c < p; c++) {
            double v = 1;
            for (int j = 0; j < d; j++)
                v *= at[off[j] + degrees[(size_t)c * d + j]];
            F[(size_t)c * m + i] = v;
        }
    }
    free(u);
    free(off);
}

int kriging_trend_terms(const shared *sh, const double *z, int **degrees, char *err,
                        size_t errlen)
{
    const mq_host *host = sh->data->host;
    int d = sh->data->d, n = sh->data->n, P = sh->trend == TREND_CONSTANT ? 1 : sh->P;
    int *terms = malloc(sizeof(int) * (size_t)P), *best = malloc(sizeof(int) * (size_t)P);
    double *coef = malloc(sizeof(double) * (size_t)P);
    int p = -1;
    if (!terms || !best || !coef) {
        host->error(err, errlen, "kriging: out of memory for a trend of %d terms", P);
        goto done;
    }
    if (sh->trend != TREND_PCE) {
        for (int c = 0; c < P; c++)
            best[c] = c;
        p = P;
    } else {
        double least = INFINITY;
        for (int q = 1; q <= sh->degree; q++) {
            if (q > 1 && sh->ncand[q] == sh->ncand[q - 1])
                continue;
            double loo;
            int nt = host->sparse_select(sh->sparse, MQ_SELECT_LARS, sh->ncand[q], NULL, z,
                                         terms, coef, NULL, &loo, err, errlen);
            if (nt < 0) {
                p = -1;
                goto done;
            }
            if (p < 0 || loo < least) {
                least = loo;
                p = nt;
                memcpy(best, terms, sizeof(int) * (size_t)nt);
            }
        }
        int constant = 0;
        for (int u = 0; u < p; u++)
            constant |= best[u] == 0;
        if (!constant)
            best[p++] = 0;
    }
    if (p >= n) {
        host->error(err, errlen, "degree: the trend's %d terms need more than %d samples; "
                    "expected a lower degree or more samples", p, n);
        p = -1;
        goto done;
    }
    *degrees = calloc((size_t)p * (size_t)d, sizeof(int));
    if (!*degrees) {
        p = host->error(err, errlen, "kriging: out of memory for a trend of %d terms", p);
        goto done;
    }
    for (int u = 0; u < p && sh->trend != TREND_CONSTANT; u++)
        memcpy(*degrees + (size_t)u * d, host->basis_term(sh->basis, best[u]),
               sizeof(int) * (size_t)d);
done:
    free(terms);
    free(best);
    free(coef);
    return p;
}

int kriging_trend_candidates(shared *sh, char *err, size_t errlen)
{
    const mq_fit_data *data = sh->data;
    const mq_host *host = data->host;
    int d = data->d, n = data->n;
    mq_germ *tg = malloc(sizeof(mq_germ) * (size_t)d);
    for (int j = 0; tg && j < d; j++)
        tg[j] = trend_germ(host, sh->trend_in_u, data->germs[j]);
    sh->basis = tg ? host->basis_new(tg, d, sh->degree, 1, err, errlen) : NULL;
    free(tg);
    if (!sh->basis)
        return tg ? -1 : host->error(err, errlen, "kriging: out of memory for %d inputs", d);
    sh->P = host->basis_size(sh->basis);
    if (sh->trend != TREND_PCE || n == 0)
        return 0;
    sh->A = malloc(sizeof(double) * (size_t)n * (size_t)sh->P);
    double *psi = malloc(sizeof(double) * (size_t)sh->P), *u = malloc(sizeof(double) * (size_t)d);
    sh->ncand = calloc((size_t)sh->degree + 1, sizeof(int));
    if (!sh->A || !psi || !u || !sh->ncand) {
        free(psi);
        free(u);
        return host->error(err, errlen, "kriging: out of memory for %d x %d candidates", n,
                           sh->P);
    }
    for (int i = 0; i < n; i++) {
        trend_point(host, sh->trend_in_u, data->germs, d, data->xi + (size_t)i * d, u);
        host->basis_eval(sh->basis, u, psi);
        for (int c = 0; c < sh->P; c++)
            sh->A[(size_t)c * n + i] = psi[c];
    }
    free(psi);
    free(u);
    for (int c = 1; c < sh->P; c++) { /* ordered by total degree */
        const int *a = host->basis_term(sh->basis, c);
        int total = 0;
        for (int j = 0; j < d; j++)
            total += a[j];
        for (int q = total; q <= sh->degree; q++)
            sh->ncand[q] = c;
    }
    sh->sparse = host->sparse_new(n, sh->P, sh->A, err, errlen);
    return sh->sparse ? 0 : -1;
}

void kriging_trend_free(shared *sh)
{
    if (sh->sparse)
        sh->data->host->sparse_free(sh->sparse);
    if (sh->basis)
        sh->data->host->basis_free(sh->basis);
    free(sh->A);
    free(sh->ncand);
}
