/*
 * expansion.c - the moments and Sobol indices of an output from the
 * coefficients of its expansion on an orthonormal polynomial basis: the
 * mean is the constant term's coefficient, the variance the sum of the
 * others' squares, and a Sobol index the share of it of the terms in the
 * germs it is about (Sudret 2008).
 */
#include <string.h>

#include "expansion.h"

/* The number of germs of nonzero degree in term alpha (d degrees), the
 * first two of them into *a and *b (-1 when fewer), and of those in and out
 * of the group member (NULL: none) into *in and *out. */
static int germs_of(const int *alpha, int d, const unsigned char *member, int *a, int *b,
                    int *in, int *out)
{
    int used = 0;
    *a = *b = -1;
    *in = *out = 0;
    for (int i = 0; i < d; i++) {
        if (alpha[i] <= 0)
            continue;
        if (used == 0)
            *a = i;
        else if (used == 1)
            *b = i;
        used++;
        if (member && member[i])
            ++*in;
        else
            ++*out;
    }
    return used;
}

void mq_expansion_moments(const mq_expansion *e, double *mean, double *var)
{
    int a, b, in, out;
    *mean = *var = 0;
    for (int j = 0; j < e->P; j++) {
        const double c = e->coefficients[j];
        if (germs_of(e->degrees + (size_t)j * (size_t)e->d, e->d, NULL, &a, &b, &in, &out) > 0)
            *var += c * c;
        else
            *mean = c;
    }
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
    for (int j = 0; j < e->P; j++) {
        const int *alpha = e->degrees + (size_t)j * d;
        int a, b, in, rest;
        int used = germs_of(alpha, e->d, out->member, &a, &b, &in, &rest);
        if (used == 0)
            continue;
        double share = e->coefficients[j] * e->coefficients[j] / var;
        if (out->first && used == 1)
            out->first[a] += share;
        for (size_t i = 0; out->total && i < d; i++)
            if (alpha[i] > 0)
                out->total[i] += share;
        if (out->second && used == 2) {
            out->second[(size_t)a * d + (size_t)b] += share;
            out->second[(size_t)b * d + (size_t)a] += share;
        }
        if (out->member && out->closed && rest == 0)
            *out->closed += share;
        if (out->member && out->touching && in > 0)
            *out->touching += share;
    }
}
