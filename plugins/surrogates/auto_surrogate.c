/*
 * auto_surrogate.c - the fitted surrogate of the auto method (auto.h):
 * one surrogate of sparse_pce.c per candidate set that some output chose,
 * each output evaluated and queried through its own.
 */
#include <stdlib.h>

#include "auto.h"

void auto_destroy(void *self)
{
    chosen *c = self;
    for (int j = 0; j < c->nsets; j++)
        if (c->sub[j])
            sparse_destroy(c->sub[j]);
    free(c->owner);
    free(c->picks);
    free(c);
}

void auto_eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    const chosen *c = self;
    for (int j = 0; j < nk;) {
        int run = 1, owner = c->owner[k0 + j];
        while (j + run < nk && c->owner[k0 + j + run] == owner)
            run++;
        sparse_eval(c->sub[owner], n, xi, k0 + j, run, out + (size_t)j * (size_t)n);
        j += run;
    }
}

double auto_validation(void *self, int k)
{
    const chosen *c = self;
    return sparse_validation(c->sub[c->owner[k]], k);
}

int auto_modes(void *self, int k)
{
    const chosen *c = self;
    return sparse_modes(c->sub[c->owner[k]], k);
}

int auto_expansion(void *self, int k, const int **degrees, const double **coefficients)
{
    const chosen *c = self;
    return sparse_expansion(c->sub[c->owner[k]], k, degrees, coefficients);
}
