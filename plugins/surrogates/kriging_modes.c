/*
 * kriging_modes.c - a series (a channel over time) of the Kriging
 * surrogate by the SVD modes of its samples, as the sparse PCE makes them:
 * centred and scaled by their mean and standard deviation over the
 * samples at each time, the leading modes that leave at most
 * `compression` of the sum of the squared singular values out. The
 * series at t is mu(t) + sd(t) sum_i V_ti z_i(xi), one process z_i per
 * mode, independent, so that the prediction variance at t is sd(t)^2
 * sum_i V_ti^2 var z_i.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kriging_surrogate.h"

/* Values that agree to within this share of their largest magnitude do
 * not vary (the host's rule). */
static const double ROUNDING = 1e-12;

int kriging_is_constant(int n, const double *y)
{
    double big = 0, lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        big = fmax(big, fabs(y[i]));
        lo = fmin(lo, y[i]);
        hi = fmax(hi, y[i]);
    }
    return hi - lo <= ROUNDING * big;
}

void kriging_modes_free(modes *md)
{
    free(md->mu);
    free(md->sd);
    free(md->Yc);
    free(md->sv);
    free(md->Z);
    free(md->Vt);
}

int kriging_modes_of(const mq_host *host, int n, const double *Y, int T, double eps, modes *md,
                     char *err, size_t errlen)
{
    int r = n < T ? n : T;
    memset(md, 0, sizeof *md);
    md->T = T;
    md->r = r;
    md->mu = malloc(sizeof(double) * (size_t)T);
    md->sd = malloc(sizeof(double) * (size_t)T);
    md->Yc = malloc(sizeof(double) * (size_t)n * (size_t)T);
    md->sv = malloc(sizeof(double) * (size_t)r);
    md->Z = malloc(sizeof(double) * (size_t)n * (size_t)r);
    md->Vt = malloc(sizeof(double) * (size_t)r * (size_t)T);
    double *work = malloc(sizeof(double) * (size_t)n * (size_t)T);
    if (!md->mu || !md->sd || !md->Yc || !md->sv || !md->Z || !md->Vt || !work) {
        free(work);
        return host->error(err, errlen, "kriging: out of memory for the modes of %d x %d "
                           "outputs", n, T);
    }
    for (int k = 0; k < T; k++) {
        const double *y = Y + (size_t)k * n;
        double *yc = md->Yc + (size_t)k * n, mean = 0, sq = 0;
        for (int i = 0; i < n; i++)
            mean += y[i];
        md->mu[k] = mean / n;
        for (int i = 0; i < n; i++) {
            yc[i] = y[i] - md->mu[k];
            sq += yc[i] * yc[i];
        }
        md->sd[k] = kriging_is_constant(n, y) ? 0 : sqrt(sq / n);
        for (int i = 0; i < n; i++)
            yc[i] = md->sd[k] > 0 ? yc[i] / md->sd[k] : 0;
    }
    memcpy(work, md->Yc, sizeof(double) * (size_t)n * (size_t)T);
    int rc = host->svd(n, T, work, md->sv, md->Z, md->Vt, err, errlen);
    free(work);
    if (rc != 0)
        return -1;
    double total = 0, rest = 0;
    for (int i = 0; i < r; i++)
        total += md->sv[i] * md->sv[i];
    md->m = total > 0 ? r : 0;
    for (; md->m > 0; md->m--) {
        rest += md->sv[md->m - 1] * md->sv[md->m - 1];
        if (rest > eps * total)
            break;
    }
    for (int i = 0; i < md->m; i++)
        for (int l = 0; l < n; l++)
            md->Z[(size_t)i * n + l] *= md->sv[i];
    return 0;
}
