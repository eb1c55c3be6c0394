/*
 * kriging_surrogate.h - the insides of the Kriging surrogate (private to
 * plugins/surrogates/kriging*.c but kriging_gp.c, which holds one process
 * behind kriging.h). Every file builds on <mavuq/plugin.h> alone, so a copy
 * builds out of tree as any plugin does.
 *
 * A fitted surrogate is a list of groups of outputs: a series (a channel
 * over time) by the SVD modes of its samples, one process per mode
 * (kriging_modes.c), or a scalar output, one process or none (a constant).
 */
#ifndef KRIGING_SURROGATE_H
#define KRIGING_SURROGATE_H

#include <stdatomic.h>
#include <stddef.h>

#include "kriging.h"

enum { TREND_CONSTANT, TREND_LINEAR, TREND_POLYNOMIAL, TREND_PCE };

/* One process and its trend's terms (p x d degrees). */
typedef struct {
    kr_process gp;
    int *degrees;
} process;

/* What the moments or the Sobol indices of a group's outputs are made of
 * (kriging_moments.c). */
typedef struct draw_sums draw_sums;

/* Outputs first .. first + count - 1: mu(t) + sd(t) sum_i phi[t m + i] z_i
 * over the m processes (a scalar: mu 0, sd 1, phi 1; a constant: m = 0);
 * the sums of its moments and indices once made (kriging_moments.c). */
typedef struct {
    int first, count, m;
    double *mu, *sd, *phi;
    process *proc;
    _Atomic(draw_sums *) moments, indices;
} group;

typedef struct {
    const mq_host *host;
    mq_germ *germs;
    int d, nout, ngroups, nseries;  /* groups 0 .. nseries - 1 are series by modes */
    group *groups;
    int *group_of;  /* nout */
    double *loo;    /* nout */
    int jittered;   /* processes factored with a jitter */
    int trend_in_u; /* a pce trend: its polynomials of u (kriging_trend.c) */
} kriging;

/* What every target's fit shares: the options read, the samples, and for
 * a polynomial or pce trend its candidate basis, design matrix (n x P)
 * and for pce its prepared selection. */
typedef struct {
    const mq_fit_data *data;
    int trend, degree, kernel;
    kr_search search;
    double compression;
    const double *scales;    /* d fixed length-scales, or NULL */
    const process *like;     /* a refit: the hyperparameters and trend of this one */
    mq_basis *basis;
    int P;
    double *A;
    mq_sparse *sparse;
    int *ncand;              /* degree + 1: candidates of total degree <= p */
    int trend_in_u;          /* a pce trend: its polynomials of u (kriging_trend.c) */
} shared;

/* ---- the surrogate (kriging_surrogate.c) */

/* An empty surrogate for data's outputs in ngroups groups (the germs
 * copied, the groups zeroed), or NULL with err when out of memory. */
kriging *kriging_new(const mq_fit_data *data, int ngroups, char *err, size_t errlen);
/* Group g with room for T outputs and m processes; 0, or -1. */
int kriging_group_init(group *g, int first, int T, int m);
/* s (a kriging *, or NULL) freed with its groups, processes and sums. */
void kriging_destroy(void *self);

/* ---- trends (kriging_trend.c) */

/* The trend rows of a term list (p x d degrees) at the m points xi (m x
 * d) into F (m x p, column-major; NaN when out of memory, which the host
 * refuses), in s's germs (s->host, germs, d and trend_in_u read). */
void kriging_trend_rows(const kriging *s, int p, const int *degrees, int m, const double *xi,
                        double *F);
/* The candidate basis of sh's polynomial or pce trend (its data, degree
 * and trend_in_u read), and for pce its design matrix at the samples and
 * its prepared selection. 0, or -1 with err. */
int kriging_trend_candidates(shared *sh, char *err, size_t errlen);
/* The terms of one target's trend into *degrees (p x d, allocated):
 * constant, every candidate, or those LARS keeps for z. p, or -1 with err. */
int kriging_trend_terms(const shared *sh, const double *z, int **degrees, char *err,
                        size_t errlen);
/* What kriging_trend_candidates made in sh freed (sh zeroed, or given its
 * data, before). */
void kriging_trend_free(shared *sh);

/* ---- series by modes (kriging_modes.c) */

/* The SVD modes of a series block Y (n x T): mu, sd, the scaled centred
 * block Yc, U (n x r) scaled by the singular values (the modes' values at
 * the samples), Vt (r x T), and the number kept. */
typedef struct {
    int T, r, m;
    double *mu, *sd, *Yc, *sv, *Z, *Vt;
} modes;

/* Whether the n values y do not vary: they agree to within a share of
 * their largest magnitude, the host's rule. */
int kriging_is_constant(int n, const double *y);
/* The modes of Y (n x T, column after column) into md, those that leave
 * at most eps of the sum of the squared singular values out kept. 0, or
 * -1 with err (md then holds what was allocated: kriging_modes_free it). */
int kriging_modes_of(const mq_host *host, int n, const double *Y, int T, double eps, modes *md,
                     char *err, size_t errlen);
void kriging_modes_free(modes *md);

/* ---- the fit (kriging_fit.c) */

/* The kriging of data's outputs as sh says: the groups and their targets
 * made (the series' modes), the targets fitted on the host's threads, the
 * validation errors recombined, a warning in report when processes
 * needed a jitter. The surrogate, or NULL with err. */
void *kriging_fit_all(const shared *sh, const mq_fit_data *data, mq_fit_report *report,
                      char *err, size_t errlen);

/* ---- predictions (kriging_predict.c) */

/* Process pr's prediction at the n points xi: its mean into z and, unless
 * v is NULL, its variance into v (n each); F room for its n x p trend rows. */
void kriging_process_predict(const kriging *s, const process *pr, int n, const double *xi,
                             double *F, double *z, double *v);
/* Outputs k0 .. k0 + nk - 1 of s at the n points xi into out (n each,
 * output after output), and their variances into var when not NULL; NaN
 * when out of memory. */
void kriging_predict(const kriging *s, int n, const double *xi, int k0, int nk, double *out,
                     double *var);

/* ---- moments and Sobol indices (kriging_moments.c), the ops' */

/* Output k's mean and variance over the germs' distribution. */
void kriging_moments(void *self, int k, double *mean, double *var);
/* Output k's first and total Sobol indices, one per input. */
void kriging_sobol(void *self, int k, double *first, double *total);

/* ---- saved bytes (kriging_save.c), the ops' */

/* The bytes of self into buf when cap holds them; their length (0 when
 * out of memory). */
size_t kriging_save(void *self, void *buf, size_t cap);
/* The surrogate saved in buf (len bytes) for data's inputs and outputs,
 * or NULL with err when the bytes are not a kriging surrogate's, do not
 * fit data or are cut short. */
void *kriging_load(const mq_component *component, const mq_value *opt,
                   const mq_fit_data *data, const void *buf, size_t len, char *err,
                   size_t errlen);

#endif
