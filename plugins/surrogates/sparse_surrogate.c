/*
 * sparse_surrogate.c - the fitted sparse polynomial chaos surrogate
 * (sparse_pce.h): its candidates, the variables its basis takes at a germ
 * point, and what the host asks of it: values, validation errors, modes
 * and expansions.
 *
 * Candidates: the basis of degree max_order with the hyperbolic truncation
 * q and at most `interaction` inputs in a term (their columns by degree:
 * sparse_pce.c).
 *
 * Transform (transform = "uniform"): every germ xi with a density enters
 * the basis as u = 2 F(xi) - 1, F its own CDF (erf(xi / sqrt 2) for a
 * normal one), uniform on [-1, 1] under xi's law, through Legendre
 * polynomials: bounded where no sample is, where Hermite polynomials of
 * high degree swing, and orthonormal under the inputs' own measure, so
 * that the moments and Sobol indices from the coefficients stay exact.
 * A uniform germ is its own u; an empirical or tabulated one, whose
 * values (or ends) are atoms that no CDF spreads uniformly, keeps its own
 * polynomials, bounded already.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sparse_pce.h"

void sparse_destroy(void *self)
{
    sparse *s = self;
    for (int g = 0; g < s->ngroups; g++) {
        free(s->groups[g].col);
        free(s->groups[g].alpha);
        free(s->groups[g].coef);
    }
    free(s->groups);
    free(s->group_of);
    free(s->loo);
    free(s->germs);
    if (s->basis)
        s->host->basis_free(s->basis);
    free(s);
}

/* Whether input k enters the basis mapped: a germ other than the uniform
 * one whose basis germ is uniform. */
int mapped(const sparse *s, int k)
{
    return s->germs[s->d + k] == MQ_GERM_UNIFORM && s->germs[k] != MQ_GERM_UNIFORM;
}

/* The basis's variables at germ point xi into u (d values): xi itself, or
 * for a mapped germ 2 F(xi) - 1, uniform on [-1, 1] under xi's law (the
 * normal's in closed form, erf(xi / sqrt 2)). */
static void basis_point(const sparse *s, const double *xi, double *u)
{
    for (int k = 0; k < s->d; k++) {
        mq_germ g = s->germs[k];
        u[k] = !mapped(s, k)          ? xi[k]
               : g == MQ_GERM_NORMAL ? erf(xi[k] / sqrt(2.0))
                                     : 2 * s->host->germ_cdf(g, xi[k]) - 1;
    }
}

/* The germ of the basis for an input of germ g: g itself, or with
 * transform the uniform germ when g has a density (a host before
 * germ_continuous maps the normal germ alone). */
static mq_germ basis_germ(const mq_host *host, int transform, mq_germ g)
{
    if (!transform || g == MQ_GERM_UNIFORM)
        return g;
    if (g == MQ_GERM_NORMAL)
        return MQ_GERM_UNIFORM;
    int density = MQ_HAS(mq_host, host, germ_continuous) && host->germ_continuous(g);
    return density ? MQ_GERM_UNIFORM : g;
}

/* The germs of s (d set, transform read) for inputs of the given germs:
 * theirs, then the basis's. 0, or -1 when out of memory. */
int set_germs(sparse *s, const mq_germ *germs)
{
    s->germs = malloc(sizeof(mq_germ) * (size_t)(2 * s->d));
    if (!s->germs)
        return -1;
    for (int k = 0; k < s->d; k++) {
        s->germs[k] = germs[k];
        s->germs[s->d + k] = basis_germ(s->host, s->transform, germs[k]);
    }
    return 0;
}

/* Every candidate at germ point xi into psi; u holds d values of room. */
void candidates_at(const sparse *s, const double *xi, double *u, double *psi)
{
    basis_point(s, xi, u);
    s->host->basis_eval(s->basis, u, psi);
}

void sparse_eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    const sparse *s = self;
    double *psi = malloc(sizeof(double) * (size_t)(s->P + s->d));
    for (int i = 0; i < n; i++) {
        if (psi)
            candidates_at(s, xi + (size_t)i * (size_t)s->d, psi + s->P, psi);
        for (int j = 0; j < nk; j++) {
            int k = k0 + j;
            const group *g = &s->groups[s->group_of[k]];
            const double *c = g->coef + (size_t)(k - g->first) * (size_t)g->nterms;
            double v = psi ? 0 : NAN;
            for (int u = 0; psi && u < g->nterms; u++)
                v += c[u] * psi[g->col[u]];
            out[(size_t)j * (size_t)n + (size_t)i] = v;
        }
    }
    free(psi);
}

/* Output k's group and coefficients. */
static const group *output(const sparse *s, int k, const double **c)
{
    const group *g = &s->groups[s->group_of[k]];
    *c = g->coef + (size_t)(k - g->first) * (size_t)g->nterms;
    return g;
}

double sparse_validation(void *self, int k)
{
    const sparse *s = self;
    return s->loo[k];
}

int sparse_modes(void *self, int k)
{
    const double *c;
    return output(self, k, &c)->modes;
}

int sparse_expansion(void *self, int k, const int **degrees, const double **coefficients)
{
    const group *g = output(self, k, coefficients);
    *degrees = g->alpha;
    return g->nterms;
}

/* The candidates of degree at most `order` (the option `field`), q-norm q
 * and at most `interaction` inputs in a term: the host's basis, whose
 * errors name the option as the user gave it rather than the engine's
 * "order". */
mq_basis *candidates(const mq_host *host, const mq_germ *germs, int d, int order,
                     const char *field, double q, int interaction, char *err, size_t errlen)
{
    mq_basis *b = host->basis_new_limited(germs, d, order, q, interaction, err, errlen);
    if (!b && strncmp(err, "order: ", 7) == 0) {
        char why[MQ_ERRMSG_SIZE];
        snprintf(why, sizeof why, "%s", err + 7);
        snprintf(err, errlen, "%s: %s", field, why);
    }
    return b;
}
