/*
 * expansion.c - the moments and Sobol indices of an output from the
 * coefficients of its expansion on an orthonormal polynomial basis: the
 * mean is the constant term's coefficient, the variance the sum of the
 * others' squares, and a Sobol index the share of it of the terms in the
 * germs it is about (Sudret 2008).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "expansion.h"

/* The germs of nonzero degree of term j of e, in increasing order: e's
 * list, or found in its degrees into buf (room for d); their count into *n. */
static const int *term_germs(const mq_expansion *e, int j, int *buf, int *n)
{
    if (e->uses) {
        *n = e->uses_start[j + 1] - e->uses_start[j];
        return e->uses + e->uses_start[j];
    }
    const int *alpha = e->degrees + (size_t)j * (size_t)e->d;
    *n = 0;
    for (int i = 0; i < e->d; i++)
        if (alpha[i] > 0)
            buf[(*n)++] = i;
    return buf;
}

/* Whether term j of e is the constant one (no germ of nonzero degree). */
static int constant_term(const mq_expansion *e, int j)
{
    if (e->uses)
        return e->uses_start[j + 1] == e->uses_start[j];
    const int *alpha = e->degrees + (size_t)j * (size_t)e->d;
    for (int i = 0; i < e->d; i++)
        if (alpha[i] > 0)
            return 0;
    return 1;
}

int mq_expansion_term_germs(int P, int d, const int *degrees, int **uses, int **uses_start)
{
    size_t nonzero = 0;
    for (size_t k = 0; k < (size_t)P * (size_t)d; k++)
        nonzero += degrees[k] > 0;
    *uses = malloc(sizeof(int) * (nonzero > 0 ? nonzero : 1));
    *uses_start = malloc(sizeof(int) * ((size_t)P + 1));
    if (!*uses || !*uses_start) {
        free(*uses);
        free(*uses_start);
        *uses = *uses_start = NULL;
        return -1;
    }
    int at = 0;
    for (int j = 0; j < P; j++) {
        (*uses_start)[j] = at;
        for (int i = 0; i < d; i++)
            if (degrees[(size_t)j * (size_t)d + (size_t)i] > 0)
                (*uses)[at++] = i;
    }
    (*uses_start)[P] = at;
    return 0;
}

void mq_expansion_moments(const mq_expansion *e, double *mean, double *var)
{
    const double *c = e->coefficients;
    const int *start = e->uses_start;
    double m = 0, v = 0; /* summed here, not through the pointers: no reload each term */
    for (int j = 0; j < e->P; j++) {
        if (start ? start[j + 1] == start[j] : constant_term(e, j))
            m = c[j];
        else
            v += c[j] * c[j];
    }
    *mean = m;
    *var = v;
}

/* Add the share of a term in the `used` germs listed to the second-order
 * index of its pair and to the shares of the group out->member says. */
static void add_group_shares(const mq_sobol_shares *out, size_t d, const int *germs, int used,
                             double share)
{
    if (out->second && used == 2) {
        out->second[(size_t)germs[0] * d + (size_t)germs[1]] += share;
        out->second[(size_t)germs[1] * d + (size_t)germs[0]] += share;
    }
    if (!out->member)
        return;
    int in = 0;
    for (int u = 0; u < used; u++)
        in += out->member[germs[u]] != 0;
    if (out->closed && in == used)
        *out->closed += share;
    if (out->touching && in > 0)
        *out->touching += share;
}

void mq_expansion_sobol(const mq_expansion *e, const mq_sobol_shares *out)
{
    size_t d = (size_t)e->d;
    if (out->first)
        memset(out->first, 0, sizeof(double) * d);
    if (out->total)
        memset(out->total, 0, sizeof(double) * d);
    if (out->second)
        memset(out->second, 0, sizeof(double) * d * d);
    if (out->closed)
        *out->closed = 0;
    if (out->touching)
        *out->touching = 0;
    double mean, var;
    mq_expansion_moments(e, &mean, &var);
    if (!(var > 0))
        return;
    enum { ON_STACK = 64 };
    int local[ON_STACK], *buf = e->uses || e->d <= ON_STACK ? local
                                                            : malloc(sizeof(int) * d);
    if (!buf) { /* no room to find the terms' germs: no index */
        for (size_t i = 0; i < d; i++) {
            if (out->first)
                out->first[i] = NAN;
            if (out->total)
                out->total[i] = NAN;
        }
        return;
    }
    int groups = out->second || out->member; /* shares beyond the first and total ones */
    for (int j = 0; j < e->P; j++) {
        int used;
        const int *germs = term_germs(e, j, buf, &used);
        if (used == 0)
            continue;
        double share = e->coefficients[j] * e->coefficients[j] / var;
        if (out->first && used == 1)
            out->first[germs[0]] += share;
        for (int u = 0; out->total && u < used; u++)
            out->total[germs[u]] += share;
        if (groups)
            add_group_shares(out, d, germs, used, share);
    }
    if (buf != local)
        free(buf);
}
