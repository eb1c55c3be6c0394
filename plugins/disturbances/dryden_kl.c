/*
 * dryden_kl.c - realisation "kl" of the Dryden turbulence (the default):
 * the truncated Karhunen-Loeve expansion of each gust component over the
 * run's window [0, D], D = the run's duration:
 *   gust_a(t) = sigma_a sum_k sqrt(lambda_k) xi[3k + a] phi_k(t)
 * (C indices, mode k < modes and axis a from 0), where lambda_k, phi_k are
 * the largest eigenvalues and their orthonormal eigenfunctions on [0, D] of
 * the correlation operator (C phi)(t) = int_0^D rho_a(t - s) phi(s) ds,
 * rho_a = R_a / sigma_a^2 (see dryden.c), with phi_k(0) > 0. With
 * standard-normal germs the gust has the covariance sigma^2 sum_k lambda_k
 * phi_k(t) phi_k(s), and its mean-square error over the window,
 * E int_0^D (gust - exact)^2 dt = sigma^2 (D - sum_k lambda_k), is the
 * smallest of all expansions in `modes` terms. Why it is the default: one
 * germ per mode and axis (3 per mode, "sines" needs 6); optimal over the
 * window the run actually covers; and so the statistics of the vehicle's
 * response converge quickly with modes ("sines" fits its frequencies to
 * the whole of [0, inf) rather than to the window: its top band's single
 * frequency stands for a wide band and poorly represents R(s) over the
 * mission; mavuq(7) has the measured comparison). The price: its variance
 * at a given t, sigma^2 sum_k lambda_k phi_k(t)^2, is below sigma^2 (by the
 * variance of the neglected modes: the fast part of the gusts), and a
 * window much longer than tau needs many modes: the share of the variance
 * captured, sum_k lambda_k / D, is at most 2 modes tau_u / D for u and 9/8
 * modes tau / D for v, w (lambda_k is below the largest value of the
 * two-sided spectrum pi S(omega) / sigma^2); use "noise" then.
 *
 * Numerics. Nystrom's method on M = max(256, 2 D / tau + 1) equally spaced
 * nodes t_j = j h over [0, D] (h <= tau / 2), with the end-corrected
 * trapezoid rule w = h (3/8, 7/6, 23/24, 1, ..., 1, 23/24, 7/6, 3/8) (exact
 * for cubics, weights positive) and singularity subtraction:
 *   int_0^D rho(t_i - s) phi(s) ds
 *     ~ sum_j w_j rho(t_i - t_j) (phi(t_j) - phi(t_i)) + I(t_i) phi(t_i),
 * I(t) = int_0^D rho(t - s) ds in closed form. Why: rho has a kink at zero
 * lag, which in row i lies at node t_i. Any rule applied across the kink
 * loses its order (to O(h^2)), and Gauss-Legendre nodes, spectrally
 * accurate for a smooth kernel, would have the kink between nodes at a
 * different place in every row; subtracting phi(t_i) leaves an integrand
 * with a continuous first derivative there, so the rule keeps O(h^4)
 * (tests/test_dryden.c checks the eigenvalues against the analytic ones).
 * The subtraction adds to the diagonal only, so the matrix stays
 * symmetric: W^(1/2) K W^(1/2) + diag(I(t_i) - sum_j w_j K_ij), W =
 * diag(w), K_ij = rho(t_i - t_j), with eigenvectors W^(1/2) phi. Its
 * DRYDEN_MAX_MODES largest eigenpairs come from the host's eigensolver
 * (LAPACK's dsyevr). The eigenfunctions at any t by the Nystrom extension
 * of that rule,
 *   phi_k(t) = sum_j w_j rho(t - t_j) phi_k(t_j) / (lambda_k - c(t)),
 *   c(t) = I(t) - sum_j w_j rho(t - t_j)
 * (at a node it gives the node's value back), tabulated on P points of
 * step D / (P - 1), P = D / min(0.01 s, tau / 20) + 1 (rounded up), kept
 * within [1025, 8193] (mode k has about k / 2 periods over the window or,
 * in a window much longer than tau, periods near 2 pi sqrt(3) tau, the peak
 * of S_v: over 125 points a period either way), and interpolated linearly
 * at eval, which so does O(1) work; outside [0, D] the gust holds its end
 * value. A window longer than MAX_WINDOW_TAUS tau (M would exceed
 * KL_MAX_NODES) is refused.
 *
 * Memoisation. A basis costs a decomposition per axis and kernel (O(M^3):
 * 4/3 M^3 flops for the tridiagonalisation) and the tabulation
 * (P M DRYDEN_MAX_MODES), far more than a create may take when an ensemble
 * makes an instance for every run. The basis (lambda_k and sqrt(lambda_k)
 * phi_k on the table, for DRYDEN_MAX_MODES modes and unit sigma) depends
 * only on (kernel kind, tau, D) - M, P and the modes computed follow from
 * them, and a run with fewer modes uses the leading ones - so it is
 * memoised in a fixed array of KL_CACHE_SLOTS entries, the least recently
 * used replaced when all are taken. The look-up, the replacement and the
 * instance summing its modes with its germs into its own table hold one
 * mutex, so no entry is freed while read; the computation runs without it,
 * so that the runs of an ensemble whose tau varies compute their bases at
 * once (two threads that need the same new basis may both compute it: the
 * first memoised is kept). The memo holds at most KL_CACHE_SLOTS x 8193 x
 * 16 numbers (8 MB); an entry is immutable once made and freed only when
 * replaced, under the mutex; the last ones stay for the process's life.
 * The wind of an instance is a pure function of (parameters, D): a memoised
 * basis holds the very numbers a fresh one would.
 */
#include <math.h>
#include <pthread.h>
#include <stdlib.h>

#include "dryden.h"

enum {
    MAX_MODES = DRYDEN_MAX_MODES,
    KL_MIN_NODES = 256,   /* Nystrom nodes over the window, at least */
    KL_MAX_NODES = 1024,  /* and at most: windows up to MAX_WINDOW_TAUS tau */
    KL_MIN_POINTS = 1025, /* points of the table of the modes over the window */
    KL_MAX_POINTS = 8193,
    KL_CACHE_SLOTS = 8    /* memoised bases */
};
/* Modes whose eigenvalue is below this share of the largest carry no
 * variance worth the name and are left out (rounding would make them
 * noise, or their eigenvalue negative, for a window far shorter than tau) */
#define KL_LAMBDA_FLOOR 1e-12
#define MAX_WINDOW_TAUS (0.5 * (KL_MAX_NODES - 1)) /* D / tau at most */

/* The correlation rho(s) = R(s) / sigma^2 at lag s >= 0 of an axis (u, or
 * transverse: v, w) with tau, from e = exp(-s / tau). */
static double kl_rho(int transverse, double s, double tau, double e)
{
    return transverse ? (1 - 0.5 * s / tau) * e : e;
}

/* int_0^x rho(s) ds for x >= 0 (see the header: tau (1 - e^-u) for u,
 * (tau / 2) (1 - e^-u + u e^-u) for v, w, with u = x / tau). */
static double kl_rho_integral0(int transverse, double x, double tau)
{
    double u = x / tau;
    return transverse ? 0.5 * tau * (-expm1(-u) + u * exp(-u)) : tau * -expm1(-u);
}

/* I(t) = int_0^D rho(t - s) ds for t in [0, D]. */
static double kl_rho_integral(int transverse, double t, double window, double tau)
{
    return kl_rho_integral0(transverse, t, tau) + kl_rho_integral0(transverse, window - t, tau);
}

/* Nystrom nodes over a window of D s for tau: M = max(KL_MIN_NODES, 2 D /
 * tau + 1), or 0 when that exceeds KL_MAX_NODES. */
static int kl_nodes(double window, double tau)
{
    double m = ceil(2 * window / tau) + 1;
    if (!(m <= KL_MAX_NODES))
        return 0;
    return m < KL_MIN_NODES ? KL_MIN_NODES : (int)m;
}

/* Table points over a window of D s for tau (see the header). */
static int kl_points(double window, double tau)
{
    double p = ceil(window / fmin(DRYDEN_MAX_STEP, tau / DRYDEN_STEPS_PER_TAU) - 1e-9) + 1;
    return p < KL_MIN_POINTS ? KL_MIN_POINTS : p > KL_MAX_POINTS ? KL_MAX_POINTS : (int)p;
}

/* A memoised basis: the key (kernel kind, tau, window) and, at unit sigma,
 * the eigenvalues and sqrt(lambda_k) phi_k on the table. */
typedef struct {
    int transverse;           /* key: 0 for u, 1 for v, w */
    double tau, window;       /* key, s */
    int nodes;                /* M */
    int points;               /* P */
    double step;              /* of the table, D / (P - 1), s */
    double lambda[MAX_MODES]; /* s */
    double *shape;            /* P x MAX_MODES: sqrt(lambda_k) phi_k(t_i), row i */
    unsigned long long used;  /* when last used, for the replacement */
} kl_basis;

static void kl_basis_free(kl_basis *b)
{
    if (b)
        free(b->shape);
    free(b);
}

/* The basis for (transverse, tau, window), or NULL when out of memory
 * (the window was checked by kl_nodes); host gives the eigensolver. */
static kl_basis *kl_basis_compute(const mq_host *host, int transverse, double tau, double window)
{
    const int n = kl_nodes(window, tau), nev = MAX_MODES;
    const double h = window / (n - 1);
    static const double end_weights[3] = { 3.0 / 8, 7.0 / 6, 23.0 / 24 };
    kl_basis *b = calloc(1, sizeof *b);
    double *a = malloc(sizeof(double) * (size_t)n * n);
    double *work = malloc(sizeof(double) * (size_t)n * (3 + 2 * nev));
    if (!b || !a || !work)
        goto fail;
    double *w = work, *sw = w + n, *rho = sw + n, *vec = rho + n, *wphi = vec + (size_t)nev * n;
    double lam[MAX_MODES];
    b->transverse = transverse, b->tau = tau, b->window = window, b->nodes = n;
    b->points = kl_points(window, tau);
    b->step = window / (b->points - 1);
    b->shape = malloc(sizeof(double) * (size_t)b->points * nev);
    if (!b->shape)
        goto fail;

    /* weights, the kernel by lag (Toeplitz), the matrix (lower triangle) */
    for (int j = 0; j < n; j++)
        w[j] = h;
    for (int j = 0; j < 3; j++)
        w[j] = w[n - 1 - j] = h * end_weights[j];
    for (int j = 0; j < n; j++) {
        sw[j] = sqrt(w[j]);
        rho[j] = kl_rho(transverse, j * h, tau, exp(-j * h / tau));
    }
    for (int i = 0; i < n; i++) {
        double sum = 0;
        for (int j = 0; j < n; j++)
            sum += w[j] * rho[abs(i - j)];
        for (int j = 0; j <= i; j++)
            a[(size_t)i * n + j] = sw[i] * rho[i - j] * sw[j];
        a[(size_t)i * n + i] += kl_rho_integral(transverse, i * h, window, tau) - sum;
    }
    char msg[MQ_ERRMSG_SIZE];
    if (host->eigen_largest(n, a, nev, lam, vec, msg, sizeof msg) != 0)
        goto fail;
    for (int k = 0; k < nev; k++) {
        /* too small a mode is left out */
        b->lambda[k] = lam[k] > KL_LAMBDA_FLOOR * lam[0] ? lam[k] : 0;
        /* phi = W^-1/2 y with phi(0) > 0 (or the first clear value) */
        const double *y = vec + (size_t)k * n;
        double big = 0, sign = 1;
        for (int i = 0; i < n; i++)
            big = fmax(big, fabs(y[i]));
        for (int i = 0; i < n; i++)
            if (fabs(y[i]) > 1e-6 * big) {
                sign = y[i] < 0 ? -1 : 1;
                break;
            }
        for (int j = 0; j < n; j++)
            wphi[(size_t)k * n + j] = sign * y[j] * sw[j]; /* w_j phi(t_j) */
    }

    /* the extension on the table; rho(t - t_j) by powers of exp(-h / tau) */
    const double ratio = exp(-h / tau);
    for (int i = 0; i < b->points; i++) {
        double t = i == b->points - 1 ? window : i * b->step;
        int j0 = (int)(t / h);
        if (j0 > n - 1)
            j0 = n - 1;
        double el = exp(-(t - j0 * h) / tau), sum = 0;
        for (int j = j0; j >= 0; j--, el *= ratio) {
            rho[j] = kl_rho(transverse, t - j * h, tau, el);
            sum += w[j] * rho[j];
        }
        double er = exp(-((j0 + 1) * h - t) / tau);
        for (int j = j0 + 1; j < n; j++, er *= ratio) {
            rho[j] = kl_rho(transverse, j * h - t, tau, er);
            sum += w[j] * rho[j];
        }
        double c = kl_rho_integral(transverse, t, window, tau) - sum;
        for (int k = 0; k < nev; k++) {
            const double *wp = wphi + (size_t)k * n;
            double s = 0;
            for (int j = 0; j < n; j++)
                s += wp[j] * rho[j];
            b->shape[(size_t)i * nev + k] =
                b->lambda[k] > 0 ? sqrt(b->lambda[k]) * s / (b->lambda[k] - c) : 0;
        }
    }
    free(a);
    free(work);
    return b;
fail:
    kl_basis_free(b);
    free(a);
    free(work);
    return NULL;
}

/* The memo of bases, every access under kl_lock. */
static pthread_mutex_t kl_lock = PTHREAD_MUTEX_INITIALIZER;
static kl_basis *kl_cache[KL_CACHE_SLOTS];
static unsigned long long kl_clock;

/* The memoised basis for (transverse, tau, window), or NULL. Call with
 * kl_lock held: the basis stays valid while it is held. */
static kl_basis *kl_basis_find(int transverse, double tau, double window)
{
    for (int i = 0; i < KL_CACHE_SLOTS; i++) {
        kl_basis *b = kl_cache[i];
        if (b && b->transverse == transverse && b->tau == tau && b->window == window) {
            b->used = ++kl_clock;
            return b;
        }
    }
    return NULL;
}

/* Memoise b in an empty slot, else in place of the least recently used,
 * unless another thread memoised the same basis meanwhile: then b is freed.
 * Returns the memoised one. Call with kl_lock held. */
static kl_basis *kl_basis_keep(kl_basis *b)
{
    kl_basis *same = kl_basis_find(b->transverse, b->tau, b->window);
    if (same) {
        kl_basis_free(b);
        return same;
    }
    int slot = 0;
    for (int i = 0; i < KL_CACHE_SLOTS; i++)
        if (!kl_cache[i] || (kl_cache[slot] && kl_cache[i]->used < kl_cache[slot]->used))
            slot = i;
    kl_basis_free(kl_cache[slot]);
    kl_cache[slot] = b;
    b->used = ++kl_clock;
    return b;
}

/* The basis for (transverse, tau, window), from the memo or computed (with
 * the lock released, so that threads needing different bases compute them
 * at once) and memoised; NULL when out of memory. Call with kl_lock held;
 * it is held again on return, and the basis stays valid while it is. */
static kl_basis *kl_basis_get(const mq_host *host, int transverse, double tau, double window)
{
    kl_basis *b = kl_basis_find(transverse, tau, window);
    if (b)
        return b;
    pthread_mutex_unlock(&kl_lock);
    b = kl_basis_compute(host, transverse, tau, window);
    pthread_mutex_lock(&kl_lock);
    return b ? kl_basis_keep(b) : NULL;
}

int dryden_kl_init(dryden_kl *k, const mq_host *host, const double sigma[3],
                   const double tau[3], const double length[3], double speed, int modes,
                   const double *xi, double window, char *err, size_t errlen)
{
    k->gust[0] = k->gust[1] = k->gust[2] = NULL;
    if (!(window > 0 && window < HUGE_VAL))
        return host->error(err, errlen, "realisation: 'kl' expands the gusts over the run, "
                           "expected a run of positive finite duration, got %g s", window);
    size_t total = 0;
    for (int a = 0; a < 3; a++) {
        char axis = dryden_axis_name[a];
        if (!(tau[a] < HUGE_VAL))
            return host->error(err, errlen, "speed: expected a speed that makes tau = length / "
                               "speed finite, got tau_%c = %g m / %g m/s", axis, length[a],
                               speed);
        if (!kl_nodes(window, tau[a])) {
            double share = 100 * modes * (a ? 9.0 / 8 : 2.0) * tau[a] / window;
            return host->error(err, errlen, "length: realisation 'kl' expects a run of at most "
                               "%g tau, got %g s = %.4g tau_%c (tau_%c = length / speed = %g m "
                               "/ %g m/s = %g s), over which %d modes would capture at most "
                               "%.2g %% of the variance: use realisation = 'noise'",
                               MAX_WINDOW_TAUS, window, window / tau[a], axis, axis, length[a],
                               speed, tau[a], modes, share);
        }
        k->points[a] = kl_points(window, tau[a]);
        total += (size_t)k->points[a];
    }
    double *table = malloc(sizeof(double) * total);
    if (!table)
        return host->error(err, errlen, "out of memory");
    pthread_mutex_lock(&kl_lock);
    for (int a = 0; a < 3; a++) {
        const kl_basis *b = kl_basis_get(host, a > 0, tau[a], window);
        if (!b) {
            pthread_mutex_unlock(&kl_lock);
            free(table);
            k->gust[0] = k->gust[1] = k->gust[2] = NULL;
            return host->error(err, errlen, "out of memory");
        }
        double *g = table + (a > 0) * k->points[0] + (a > 1) * k->points[1];
        k->gust[a] = g;
        k->step[a] = b->step;
        for (int i = 0; i < b->points; i++) {
            const double *shape = b->shape + (size_t)i * MAX_MODES;
            double sum = 0;
            for (int m = 0; m < modes; m++)
                sum += xi[DRYDEN_KL_GERMS * m + a] * shape[m];
            g[i] = sigma[a] * sum;
        }
    }
    pthread_mutex_unlock(&kl_lock);
    return 0;
}

void dryden_kl_free(dryden_kl *k)
{
    free(k->gust[0]);
    k->gust[0] = k->gust[1] = k->gust[2] = NULL;
}

void dryden_kl_wind(const dryden_kl *k, const double mean[3], double t, double wind[3])
{
    for (int a = 0; a < 3; a++) {
        int last = k->points[a] - 1;
        double pos = t > 0 ? t / k->step[a] : 0;
        if (!(pos < last)) /* also NaN */
            pos = last;
        int i = (int)pos;
        if (i > last - 1)
            i = last - 1;
        const double *g = k->gust[a];
        wind[a] = mean[a] + g[i] + (pos - i) * (g[i + 1] - g[i]);
    }
}
