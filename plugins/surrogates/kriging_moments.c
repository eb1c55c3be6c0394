/*
 * kriging_moments.c - the moments and Sobol indices of the Kriging
 * surrogate, from draws of the germs, as the host's defaults take them,
 * but once per group: the output at t is linear in the group's processes
 * z, so its mean and variance over the draws are mu(t) + sd(t) phi_t' E z
 * and sd(t)^2 phi_t' Cov z phi_t (phi_t = V_t.), and the pick-freeze sums
 * of its indices are quadratic forms in z too: their vectors and matrices
 * are made once for every time of a series. Quantiles and probabilities
 * are the host's defaults.
 */
#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "kriging_surrogate.h"

/* What the moments or the Sobol indices of a group's outputs are made of,
 * over draws of the germs, in its m processes z (matrices m x m,
 * column-major): for the moments, at MOMENT_DRAWS points, the mean of z
 * (m) and its covariance `cov`; for the indices, over SOBOL_PAIRS pairs
 * of points (A, B), `cov` the covariance of z over A and B, and for each
 * input j the matrices first + j m^2, mean((z(B) - zbar) (z(AB_j) -
 * z(A))'), and total + j m^2, mean((z(A) - z(AB_j)) (z(A) - z(AB_j))'),
 * AB_j A with input j from B (NULL: what the other kind has). */
struct draw_sums {
    double *mean, *cov, *first, *total;
    double v[];
};

/* The draws of a group's sums (draw_sums): as many as the host's defaults
 * take for one output (its MQ_SURROGATE_DRAWS, 20000 points for the
 * moments and half as many pairs for the indices; that constant is in a
 * core header, which a plugin does not see) and of the same kind, so that
 * nothing is less accurate: a scrambled Halton sequence, random draws
 * beyond its 100 dimensions; of a fixed seed, so that a loaded fit draws
 * the points its fit drew. */
enum { MOMENT_DRAWS = 20000, SOBOL_PAIRS = MOMENT_DRAWS / 2, HALTON_DIMENSIONS = 100 };
static const uint64_t DRAW_SEED = UINT64_C(0x5eed5eed);
/* The points one body of the draws' parallel loop predicts. */
enum { CHUNK = 1000 };

/* The least prime above b. */
static int next_prime(int b)
{
    for (int p = b + 1;; p++) {
        int q = 2;
        while (q * q <= p && p % q != 0)
            q++;
        if (q * q > p)
            return p;
    }
}

/* A uniformly drawn permutation of 0 .. b - 1 into perm (Fisher-Yates),
 * its draws random_units(DRAW_SEED, stream, key, step). */
static void draw_permutation(const mq_host *host, int b, uint64_t stream, uint64_t key,
                             int *perm)
{
    for (int i = 0; i < b; i++)
        perm[i] = i;
    for (int step = b - 1; step > 0; step--) {
        double u[2];
        host->random_units(DRAW_SEED, stream, key, (uint64_t)step, u);
        int j = (int)(u[0] * (step + 1)), kept = perm[step];
        j = j > step ? step : j; /* u (step + 1) may round up to step + 1 */
        perm[step] = perm[j];
        perm[j] = kept;
    }
}

/* n points of `dims` germ coordinates, coordinate k of germ germs[k mod
 * d] (n x dims, row-major), or NULL when out of memory: the host's kind,
 * a Halton sequence whose every digit position of every coordinate goes
 * through a random permutation of the digits (trailing zeros too, to
 * double precision), which breaks plain Halton's correlations between
 * coordinates of large bases and keeps each one's stratification; random
 * units beyond HALTON_DIMENSIONS coordinates. */
static double *draw_points(const kriging *s, int n, int dims)
{
    const mq_host *host = s->host;
    double *xi = malloc(sizeof(double) * (size_t)n * (size_t)dims);
    int *perm = NULL, base = 1;
    for (int k = 0; xi && k < dims; k++) {
        mq_germ g = s->germs[k % s->d];
        double u[2];
        if (dims > HALTON_DIMENSIONS) {
            for (int i = 0; i < n; i++) {
                host->random_units(DRAW_SEED, (uint64_t)k, 0, (uint64_t)i, u);
                xi[(size_t)i * dims + k] = host->germ_quantile(g, u[0]);
            }
            continue;
        }
        base = next_prime(base);
        int positions = 0;
        for (double scale = 1; scale < 0x1p53; scale *= base)
            positions++;
        int *room = realloc(perm, sizeof(int) * (size_t)base * (size_t)positions);
        if (!room) {
            free(xi);
            xi = NULL;
            break;
        }
        perm = room;
        for (int m = 0; m < positions; m++)
            draw_permutation(host, base, (uint64_t)k, (uint64_t)m, perm + m * base);
        for (int i = 0; i < n; i++) {
            unsigned rest = (unsigned)i + 1;
            double v = 0, scale = 1.0 / base;
            for (int m = 0; m < positions; m++, rest /= (unsigned)base, scale /= base)
                v += perm[m * base + (int)(rest % (unsigned)base)] * scale;
            v = fmin(fmax(v, 0x1p-53), 1 - 0x1p-53); /* inside (0, 1) */
            xi[(size_t)i * dims + k] = host->germ_quantile(g, v);
        }
    }
    free(perm);
    return xi;
}

/* The predictions of a group's processes at n points, a chunk of points of
 * one process per body of the host's parallel loop, into z (n x m,
 * column-major: process i's values from z + i n). */
typedef struct {
    const kriging *s;
    const group *g;
    int n, chunks;
    const double *xi;
    double *z;
} draw_work;

static int predict_chunk(void *ctx, int j, char *err, size_t errlen)
{
    const draw_work *w = ctx;
    int i = j / w->chunks, a0 = j % w->chunks * CHUNK;
    int na = w->n - a0 < CHUNK ? w->n - a0 : CHUNK, p = w->g->proc[i].gp.p;
    double *F = malloc(sizeof(double) * (size_t)na * (size_t)(p > 0 ? p : 1));
    if (!F)
        return w->s->host->error(err, errlen, "kriging: out of memory for the trend at %d "
                                 "draws", na);
    kriging_process_predict(w->s, &w->g->proc[i], na, w->xi + (size_t)a0 * w->s->d, F,
                            w->z + (size_t)i * w->n + a0, NULL);
    free(F);
    return 0;
}

/* Group g's processes at the n points xi (n x d): n x m values,
 * column-major, or NULL when out of memory or interrupted. */
static double *process_values(const kriging *s, const group *g, int n, const double *xi)
{
    draw_work w = { s, g, n, (n + CHUNK - 1) / CHUNK, xi,
                    malloc(sizeof(double) * (size_t)n * (size_t)g->m) };
    char err[MQ_ERRMSG_SIZE];
    if (w.z && s->host->parallel_for(g->m * w.chunks, predict_chunk, &w, err, sizeof err) != 0) {
        free(w.z);
        w.z = NULL;
    }
    return w.z;
}

/* The means of the columns of Z (n x m) over its n rows into mean (m),
 * and subtracted from them when centre is set. */
static void column_means(int n, int m, double *Z, int centre, double *mean)
{
    for (int i = 0; i < m; i++) {
        double *z = Z + (size_t)i * n, sum = 0;
        for (int r = 0; r < n; r++)
            sum += z[r];
        mean[i] = sum / n;
        for (int r = 0; centre && r < n; r++)
            z[r] -= mean[i];
    }
}

/* out += scale X' Y, X and Y n x m and out m x m (column-major), by the
 * host's BLAS; work room for m (n + m). */
static void add_cross(const mq_host *host, int n, int m, const double *X, const double *Y,
                      double scale, double *work, double *out)
{
    double *xt = work, *c = work + (size_t)m * n;
    for (int i = 0; i < m; i++)
        for (int r = 0; r < n; r++)
            xt[(size_t)r * m + i] = X[(size_t)i * n + r];
    host->matmul(m, m, n, xt, Y, c);
    for (size_t e = 0; e < (size_t)m * m; e++)
        out[e] += scale * c[e];
}

/* Zeroed sums of m processes in d inputs, for the indices or the
 * moments, or NULL when out of memory. */
static draw_sums *sums_new(int m, int d, int indices)
{
    size_t mm = (size_t)m * m, count = indices ? mm * (1 + 2 * (size_t)d) : m + mm;
    draw_sums *ds = calloc(1, sizeof *ds + sizeof(double) * count);
    if (!ds)
        return NULL;
    ds->cov = ds->v + (indices ? 0 : m);
    ds->mean = indices ? NULL : ds->v;
    ds->first = indices ? ds->cov + mm : NULL;
    ds->total = indices ? ds->first + mm * d : NULL;
    return ds;
}

/* The moments' sums of group g (m > 0), or NULL. The covariance over the
 * draws with the sample variance's n - 1, as the host's. */
static draw_sums *moment_sums(const kriging *s, const group *g)
{
    int m = g->m, n = MOMENT_DRAWS;
    draw_sums *ds = sums_new(m, s->d, 0);
    double *xi = draw_points(s, n, s->d);
    double *z = xi ? process_values(s, g, n, xi) : NULL;
    double *work = malloc(sizeof(double) * (size_t)m * (size_t)(n + m));
    if (ds && z && work) {
        column_means(n, m, z, 1, ds->mean);
        add_cross(s->host, n, m, z, z, 1.0 / (n - 1), work, ds->cov);
    } else {
        free(ds);
        ds = NULL;
    }
    free(xi);
    free(z);
    free(work);
    return ds;
}

/* The Sobol indices' sums of group g (m > 0), or NULL: A the first d
 * coordinates of SOBOL_PAIRS points of 2 d, B the rest, as the host's
 * pairs. */
static draw_sums *index_sums(const kriging *s, const group *g)
{
    int m = g->m, d = s->d, n = SOBOL_PAIRS;
    size_t nd = (size_t)n * (size_t)d, mm = (size_t)m * m;
    draw_sums *ds = sums_new(m, d, 1);
    double *pairs = draw_points(s, n, 2 * d), *A = malloc(sizeof(double) * 3 * nd);
    /* work: add_cross's, then z(A) centred (n x m), the means of z over A and B */
    double *work = malloc(sizeof(double) * ((size_t)m * (size_t)(n + m) + (size_t)n * m + 2 * m));
    double *za = NULL, *zb = NULL, *B = A ? A + nd : NULL, *AB = A ? B + nd : NULL;
    int ok = ds && pairs && A && work;
    for (int r = 0; ok && r < n; r++) {
        memcpy(A + (size_t)r * d, pairs + (size_t)r * 2 * d, sizeof(double) * (size_t)d);
        memcpy(B + (size_t)r * d, pairs + ((size_t)r * 2 + 1) * d, sizeof(double) * (size_t)d);
    }
    ok = ok && (za = process_values(s, g, n, A)) && (zb = process_values(s, g, n, B));
    if (ok) { /* centred on the mean over A and B: za into ac, zb in place */
        double *ac = work + (size_t)m * (size_t)(n + m), *ma = ac + (size_t)n * m, *mb = ma + m;
        column_means(n, m, za, 0, ma);
        column_means(n, m, zb, 0, mb);
        for (int i = 0; i < m; i++) {
            double zbar = (ma[i] + mb[i]) / 2;
            for (int r = 0; r < n; r++) {
                ac[(size_t)i * n + r] = za[(size_t)i * n + r] - zbar;
                zb[(size_t)i * n + r] -= zbar;
            }
        }
        add_cross(s->host, n, m, ac, ac, 1.0 / (2 * n - 1), work, ds->cov);
        add_cross(s->host, n, m, zb, zb, 1.0 / (2 * n - 1), work, ds->cov);
    }
    for (int j = 0; ok && j < d; j++) {
        memcpy(AB, A, sizeof(double) * nd);
        for (int r = 0; r < n; r++)
            AB[(size_t)r * d + j] = B[(size_t)r * d + j];
        double *diff = process_values(s, g, n, AB); /* z(AB_j), then z(A) - z(AB_j) */
        ok = diff != NULL;
        for (size_t e = 0; ok && e < (size_t)n * m; e++)
            diff[e] = za[e] - diff[e];
        if (ok) {
            add_cross(s->host, n, m, zb, diff, -1.0 / n, work, ds->first + j * mm);
            add_cross(s->host, n, m, diff, diff, 1.0 / n, work, ds->total + j * mm);
        }
        free(diff);
    }
    if (!ok) {
        free(ds);
        ds = NULL;
    }
    free(pairs);
    free(A);
    free(work);
    free(za);
    free(zb);
    return ds;
}

/* Group g's sums of the moments (indices 0) or of the Sobol indices (1),
 * made when first asked and kept; NULL when out of memory or interrupted.
 * The ops' contract lets many threads query a fitted surrogate at once
 * (plugin.h; the host itself queries from one thread at a time), so the
 * sums are published by a compare-and-swap: threads that make them
 * together make the same (the draws are fixed), the first to publish
 * keeps its own and the others free theirs. Made when asked rather than
 * by the fit, so that a refit whose moments are never asked (a fold of a
 * cross-validation, a bootstrap of a statistic of draws) draws nothing;
 * the host asks every output's moments after a fit or a load, so that a
 * series' are made there, once. */
static const draw_sums *group_sums(const kriging *s, group *g, int indices)
{
    _Atomic(draw_sums *) *slot = indices ? &g->indices : &g->moments;
    draw_sums *ds = atomic_load(slot), *none = NULL;
    if (ds)
        return ds;
    ds = indices ? index_sums(s, g) : moment_sums(s, g);
    if (ds && !atomic_compare_exchange_strong(slot, &none, ds)) {
        free(ds);
        ds = none;
    }
    return ds;
}

/* phi' A phi, A m x m. */
static double quadratic(int m, const double *A, const double *phi)
{
    double q = 0;
    for (int j = 0; j < m; j++) {
        double col = 0;
        for (int i = 0; i < m; i++)
            col += A[(size_t)j * m + i] * phi[i];
        q += phi[j] * col;
    }
    return q;
}

/* Output k's mean mu + sd phi' E z and variance sd^2 phi' Cov z phi. */
void kriging_moments(void *self, int k, double *mean, double *var)
{
    kriging *s = self;
    group *g = &s->groups[s->group_of[k]];
    int t = k - g->first, m = g->m;
    *mean = g->mu[t];
    *var = 0;
    if (m == 0 || !(g->sd[t] > 0))
        return;
    const draw_sums *ds = group_sums(s, g, 0);
    const double *phi = g->phi + (size_t)t * m;
    if (!ds) {
        *mean = *var = NAN; /* refused by the host */
        return;
    }
    double y = 0;
    for (int i = 0; i < m; i++)
        y += phi[i] * ds->mean[i];
    *mean += g->sd[t] * y;
    *var = g->sd[t] * g->sd[t] * quadratic(m, ds->cov, phi);
}

/* Output k's first and total indices, the host's pick-freeze estimators
 * (core/surrogate.c: Saltelli 2010 centred, Jansen 1999) on the group's
 * sums, sd^2 cancelled: S_j = phi' first_j phi / V, ST_j = phi' total_j
 * phi / (2 V), V = phi' cov phi; clipped into [0, 1], the first at most
 * the total, where the estimators' noise takes them out (an index of 0
 * estimated at -1e-4, say), which the host's checks would refuse. Zeros
 * for an output that does not vary. */
void kriging_sobol(void *self, int k, double *first, double *total)
{
    kriging *s = self;
    group *g = &s->groups[s->group_of[k]];
    int t = k - g->first, m = g->m;
    for (int j = 0; j < s->d; j++)
        first[j] = total[j] = 0;
    if (m == 0 || !(g->sd[t] > 0))
        return;
    const draw_sums *ds = group_sums(s, g, 1);
    const double *phi = g->phi + (size_t)t * m;
    if (!ds) {
        for (int j = 0; j < s->d; j++)
            first[j] = total[j] = NAN; /* refused by the host */
        return;
    }
    double V = quadratic(m, ds->cov, phi);
    for (int j = 0; j < s->d && V > 0; j++) {
        size_t at = (size_t)j * m * m;
        total[j] = fmin(fmax(quadratic(m, ds->total + at, phi) / (2 * V), 0), 1);
        first[j] = fmin(fmax(quadratic(m, ds->first + at, phi) / V, 0), total[j]);
    }
}
