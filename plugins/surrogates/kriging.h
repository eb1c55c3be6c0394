/*
 * kriging.h - one Gaussian process of the Kriging surrogate (private to
 * the plugin's files, plugins/surrogates/kriging*.c; kriging_gp.c holds
 * it; all build on <mavuq/plugin.h> alone, so a copy builds out of tree
 * as any plugin does).
 *
 * The model of one target y (n samples at germ points x): y = F beta + Z,
 * Z a centred Gaussian process of variance sigma2 and correlation
 * R(x, x') = prod_j r(|x_j - x'_j| / theta_j) (the kernel r, one
 * length-scale theta_j per input), observed with a noise of variance
 * sigma2 eta (the nugget ratio eta): its covariance matrix is sigma2 C,
 * C = R + (eta + jitter) I, the jitter added only when C cannot be
 * factored without it. beta by generalised least squares, sigma2 in closed
 * form (the maximum of the likelihood for given theta and eta): what is
 * left is the concentrated likelihood of theta and eta.
 */
#ifndef KRIGING_H
#define KRIGING_H

#include "mavuq/plugin.h"

enum { KR_SQUARED_EXPONENTIAL, KR_MATERN32, KR_MATERN52, KR_KERNELS };

/* One target's data: n samples of d germs (x, n x d row-major), its trend
 * matrix F (n x p, column-major: term j at sample i in F[j n + i]) and
 * values y (n). Borrowed. */
typedef struct {
    const mq_host *host;
    int n, d, p, kernel;
    const double *x, *F, *y;
} kr_data;

/* How the hyperparameters are found: the length-scales within [lo, hi]
 * times each input's range over the samples; the likelihood evaluated at
 * `starts` starting points of a Halton design in that box of
 * log-length-scales, a descent from each of the `descents` most likely,
 * each by at most max_evaluations evaluations of the likelihood and its
 * gradient; the nugget ratio fixed, or (fit_nugget) found within
 * [NUGGET_LO, NUGGET_HI] too. */
typedef struct {
    double lo, hi;
    int starts, descents, max_evaluations;
    int fit_nugget;
    double nugget;
} kr_search;

/* A fitted process. */
typedef struct {
    int n, d, p, kernel;
    double *theta;   /* d length-scales */
    double eta;      /* nugget ratio */
    double jitter;   /* added to the diagonal of C to factor it (0: none needed) */
    double sigma2;   /* process variance */
    double loglik;   /* the log-likelihood at the maximum, with every constant:
                        -n/2 log(2 pi sigma2) - n/2 - 1/2 log det C */
    int evaluations; /* evaluations of the likelihood its search took */
    double *x;       /* n x d: its samples (a copy) */
    double *L;       /* n x n: the Cholesky factor of C (lower triangle; the
                        upper holds C) */
    double *alpha;   /* n: C^-1 (y - F beta) */
    double *beta;    /* p: trend coefficients */
    double *CiF;     /* n x p: C^-1 F */
    double *G;       /* p x p: the Cholesky factor of F' C^-1 F */
} kr_process;

/* The process of data with length-scales theta and nugget ratio eta: C
 * factored (with the least jitter it needs), beta, sigma2, the
 * likelihood. 0, or -1 with err naming the option at fault (a matrix no
 * jitter makes positive definite: `nugget`; a trend its samples cannot
 * determine: `trend`). */
int kr_process_make(const kr_data *data, const double *theta, double eta, kr_process *out,
                    char *err, size_t errlen);
/* The process out as saved: out->n, d, p, kernel, theta, eta, jitter,
 * sigma2, loglik, x, alpha and beta set (allocated), the rest made from
 * them and data (its n, d, p, x and F; y unused): C factored with
 * out->jitter, C^-1 F and G. 0, or -1 with err. */
int kr_process_restore(const kr_data *data, kr_process *out, char *err, size_t errlen);
/* The process of data whose length-scales (and nugget ratio) maximise the
 * concentrated likelihood, searched as search says; as kr_process_make. */
int kr_process_search(const kr_data *data, const kr_search *search, kr_process *out,
                      char *err, size_t errlen);
void kr_process_free(kr_process *p);
/* The log-likelihood of data at log-length-scales u (d) and, with
 * fit_nugget, log nugget ratio u[d]; the fixed ratio eta otherwise; its
 * gradient in u into grad (d or d + 1) unless NULL. -INFINITY when C
 * cannot be factored. */
double kr_loglik(const kr_data *data, const double *u, int fit_nugget, double eta,
                 double *grad);
/* The mean and (var not NULL) the variance of p's prediction at the m
 * points xi (m x d, row-major) whose trend rows are f (m x p, column-major)
 * into mean and var (m each). */
void kr_predict(const mq_host *host, const kr_process *p, int m, const double *xi,
                const double *f, double *mean, double *var);
/* The leave-one-out residuals y_i - (the prediction at x_i of the process
 * of the other samples, with the same hyperparameters) into res (n): in
 * closed form, Dubrule's alpha_i / Q_ii, Q = C^-1 - C^-1 F (F' C^-1 F)^-1
 * F' C^-1. 0, or -1 when out of memory or the factor is singular. */
int kr_loo(const mq_host *host, const kr_process *p, double *res);

#endif
