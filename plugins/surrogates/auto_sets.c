/*
 * auto_sets.c - the candidate sets of the auto method (auto.h), each with
 * its folds: the training samples' design and the held-out rows of the
 * design matrix of each.
 *
 * Candidate sets: the inputs' own germ polynomials and, when some input
 * has a density and is not uniform, Legendre polynomials of u = 2 F(xi) - 1
 * (transform = "uniform" of lars and omp); each with q = 0.5, 0.75 and 1,
 * of degree up to max_order or the highest whose candidates stay within
 * max(CAP_LEAST, CAP_PER_SAMPLE N) (auto.c). Selectors: LARS and OMP,
 * their paths up to N/2 terms of the folds' samples, and MOST_STEPS
 * (auto_cv.c).
 */
#include <stdlib.h>
#include <string.h>

#include "auto.h"

void cset_free(cset *c)
{
    for (int k = 0; c->train && k < c->folds; k++)
        if (c->train[k])
            c->f.host->sparse_free(c->train[k]);
    for (int k = 0; c->held && k < c->folds; k++)
        free(c->held[k]);
    free(c->train);
    free(c->held);
    free(c->nheld);
    fitter_free(&c->f);
    if (c->s)
        sparse_destroy(c->s);
    memset(c, 0, sizeof *c);
}

/* The highest degree up to `most` whose basis of q-norm q stays within
 * cap candidates (at least 1). */
int capped_degree(const mq_host *host, const mq_germ *germs, int d, double q, int most,
                         int cap)
{
    int p = 1;
    while (p < most) {
        char why[MQ_ERRMSG_SIZE];
        mq_basis *b = host->basis_new_limited(germs, d, p + 1, q, 0, why, sizeof why);
        int size = b ? host->basis_size(b) : cap + 1;
        if (b)
            host->basis_free(b);
        if (size > cap)
            break;
        p++;
    }
    return p;
}

/* Candidate set c: the candidates of the germs (own, or transform) at q
 * with its folds. 0, or -1 with how->err. */
int cset_init(cset *c, const mq_fit_data *data, const fitter *how, int transform,
                     double q, int by_modes, int folds)
{
    const mq_host *host = data->host;
    int n = data->n;
    memset(c, 0, sizeof *c);
    c->s = sparse_prepare(data, how, transform, q, 0, by_modes, &c->f);
    if (!c->s)
        return -1;
    c->transform = transform;
    c->q = q;
    int P = c->f.P;
    c->drawn = MQ_HAS(mq_fit_data, data, drawn) && data->drawn;
    c->folds = folds;
    c->train = calloc((size_t)folds, sizeof *c->train);
    c->held = calloc((size_t)folds, sizeof *c->held);
    c->nheld = calloc((size_t)folds, sizeof *c->nheld);
    double *rows = malloc(sizeof(double) * (size_t)n * (size_t)P);
    if (!c->train || !c->held || !c->nheld || !rows) {
        free(rows);
        return host->error(how->err, how->errlen, "out of memory for %d folds of %d x %d",
                           folds, n, P);
    }
    for (int k = 0; k < folds; k++) {
        int m = 0, h = 0;
        for (int i = 0; i < n; i++)
            h += i % folds == k;
        m = n - h;
        c->nheld[k] = h;
        c->held[k] = malloc(sizeof(double) * (size_t)h * (size_t)P);
        if (!c->held[k])
            break;
        for (int j = 0; j < P; j++) {
            const double *a = c->f.A + (size_t)j * (size_t)n;
            for (int i = 0, r = 0, s = 0; i < n; i++)
                if (i % folds == k)
                    c->held[k][(size_t)j * (size_t)h + (size_t)s++] = a[i];
                else
                    rows[(size_t)j * (size_t)m + (size_t)r++] = a[i];
        }
        c->train[k] = host->sparse_new(m, P, rows, how->err, how->errlen);
        if (!c->train[k]) {
            free(rows);
            return -1;
        }
    }
    free(rows);
    for (int k = 0; k < folds; k++)
        if (!c->held[k])
            return host->error(how->err, how->errlen, "out of memory for the folds");
    return 0;
}
