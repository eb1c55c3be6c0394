/*
 * kriging_predict.c - the predictions of the Kriging surrogate: a
 * process's at points (its trend rows there, then the process's mean and
 * variance), and outputs recombined from their groups' processes.
 */
#include <math.h>
#include <stdlib.h>

#include "kriging_surrogate.h"

void kriging_process_predict(const kriging *s, const process *pr, int n, const double *xi,
                             double *F, double *z, double *v)
{
    kriging_trend_rows(s, pr->gp.p, pr->degrees, n, xi, F);
    kr_predict(s->host, &pr->gp, n, xi, F, z, v);
}

void kriging_predict(const kriging *s, int n, const double *xi, int k0, int nk, double *out,
                     double *var)
{
    int most = 1;
    for (int g = 0; g < s->ngroups; g++)
        most = s->groups[g].m > most ? s->groups[g].m : most;
    int pmost = 1;
    for (int g = 0; g < s->ngroups; g++)
        for (int i = 0; i < s->groups[g].m; i++)
            pmost = s->groups[g].proc[i].gp.p > pmost ? s->groups[g].proc[i].gp.p : pmost;
    double *z = malloc(sizeof(double) * (size_t)n * (size_t)most * 2);
    double *F = malloc(sizeof(double) * (size_t)n * (size_t)pmost);
    if (!z || !F) {
        for (size_t j = 0; j < (size_t)n * (size_t)nk; j++) {
            out[j] = NAN;
            if (var)
                var[j] = NAN;
        }
        free(z);
        free(F);
        return;
    }
    double *v = z + (size_t)n * most;
    for (int k = k0; k < k0 + nk;) {
        const group *g = &s->groups[s->group_of[k]];
        for (int i = 0; i < g->m; i++)
            kriging_process_predict(s, &g->proc[i], n, xi, F, z + (size_t)i * n,
                                    var ? v + (size_t)i * n : NULL);
        int end = g->first + g->count < k0 + nk ? g->first + g->count : k0 + nk;
        for (; k < end; k++) {
            int t = k - g->first;
            const double *phi = g->phi + (size_t)t * g->m;
            double *o = out + (size_t)(k - k0) * n, *ov = var ? var + (size_t)(k - k0) * n : NULL;
            for (int a = 0; a < n; a++) {
                double y = 0, w = 0;
                for (int i = 0; i < g->m; i++) {
                    y += phi[i] * z[(size_t)i * n + a];
                    if (ov)
                        w += phi[i] * phi[i] * v[(size_t)i * n + a];
                }
                o[a] = g->mu[t] + g->sd[t] * y;
                if (ov)
                    ov[a] = g->sd[t] * g->sd[t] * w;
            }
        }
    }
    free(z);
    free(F);
}
