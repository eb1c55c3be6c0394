/*
 * kriging_surrogate.c - the fitted Kriging surrogate's insides
 * (kriging_surrogate.h): made empty for a fit or a load, a group given
 * room for its outputs and processes, freed.
 */
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "kriging_surrogate.h"

void kriging_destroy(void *self)
{
    kriging *s = self;
    if (!s)
        return;
    for (int g = 0; s->groups && g < s->ngroups; g++) {
        group *gr = &s->groups[g];
        for (int i = 0; gr->proc && i < gr->m; i++) {
            kr_process_free(&gr->proc[i].gp);
            free(gr->proc[i].degrees);
        }
        free(gr->proc);
        free(atomic_load(&gr->moments));
        free(atomic_load(&gr->indices));
        free(gr->mu);
        free(gr->sd);
        free(gr->phi);
    }
    free(s->groups);
    free(s->group_of);
    free(s->loo);
    free(s->germs);
    free(s);
}

kriging *kriging_new(const mq_fit_data *data, int ngroups, char *err, size_t errlen)
{
    kriging *s = calloc(1, sizeof *s);
    if (s) {
        s->host = data->host;
        s->d = data->d;
        s->nout = data->nout;
        s->ngroups = ngroups;
        s->nseries = data->nseries;
        s->germs = malloc(sizeof(mq_germ) * (size_t)(data->d > 0 ? data->d : 1));
        s->groups = calloc((size_t)(ngroups > 0 ? ngroups : 1), sizeof(group));
        s->group_of = malloc(sizeof(int) * (size_t)(data->nout > 0 ? data->nout : 1));
        s->loo = calloc((size_t)(data->nout > 0 ? data->nout : 1), sizeof(double));
    }
    if (!s || !s->germs || !s->groups || !s->group_of || !s->loo) {
        kriging_destroy(s);
        data->host->error(err, errlen, "kriging: out of memory for %d outputs", data->nout);
        return NULL;
    }
    memcpy(s->germs, data->germs, sizeof(mq_germ) * (size_t)data->d);
    return s;
}

int kriging_group_init(group *g, int first, int T, int m)
{
    g->first = first;
    g->count = T;
    g->m = m;
    g->mu = calloc((size_t)T, sizeof(double));
    g->sd = calloc((size_t)T, sizeof(double));
    g->phi = calloc((size_t)T * (size_t)(m > 0 ? m : 1), sizeof(double));
    g->proc = calloc((size_t)(m > 0 ? m : 1), sizeof(process));
    atomic_init(&g->moments, NULL);
    atomic_init(&g->indices, NULL);
    return g->mu && g->sd && g->phi && g->proc ? 0 : -1;
}

