/*
 * sparse_pce.h - what the sparse polynomial chaos surrogates share
 * (private to plugins/surrogates/): their options and their ops. lars,
 * omp and ols differ only in how terms are chosen from the candidate basis
 * (mq_selector), which each method's descriptor carries as its data. The
 * auto method (auto*.c) builds its surrogates of the same pieces.
 *
 * The pieces' files: sparse_pce.c (options, plan, fit, the design
 * matrix), sparse_surrogate.c (the fitted surrogate and its candidates),
 * sparse_target.c (one target's fit), sparse_groups.c (a scalar by
 * itself, a series by its modes), sparse_save.c (the saved bytes).
 */
#ifndef SPARSE_PCE_H
#define SPARSE_PCE_H

#include "mavuq/plugin.h"

enum { SP_MIN_ORDER, SP_MAX_ORDER, SP_Q, SP_INTERACTION, SP_SERIES, SP_COMPRESSION,
       SP_TRANSFORM, SP_OPTIONS };

/* The options of the three methods. */
extern const mq_param sparse_options[SP_OPTIONS];
/* Their ops. */
extern const mq_surrogate_ops sparse_ops;

/* ---- what the files share, and the auto method with them --------------- */

/* Outputs first .. first + count - 1 on one set of terms. */
typedef struct {
    int first, count;
    int modes;     /* SVD modes fitted; 0 when the outputs were fitted themselves */
    int degree;    /* the highest candidate degree of the fits kept */
    int nterms;
    int *col;      /* the terms' columns in the candidate basis, ascending */
    int *alpha;    /* nterms x d degrees */
    double *coef;  /* count x nterms, output after output */
} group;

typedef struct {
    const mq_host *host;
    mq_basis *basis;  /* the candidates */
    mq_germ *germs;   /* 2 d: the inputs' germs, then the basis's */
    int transform;    /* germs with a density mapped to uniform ones before the basis */
    int d, nout, P, ngroups;
    group *groups;
    int *group_of;    /* nout */
    double *loo;      /* nout */
} sparse;

/* What every target's fit shares: the data, and the design matrix with
 * its columns in the order of the q-norm of their terms, so that the
 * candidates of degree p are its columns 1 .. ncand[p]. */
typedef struct {
    const mq_host *host;
    mq_selector how;
    int n, P, min_order, max_order;
    mq_sparse *design;
    double *A;        /* n x P: the design matrix, column-major */
    int *term;        /* P: the term of the basis in each column */
    int *ncand;       /* max_order + 1 */
    char *err;
    size_t errlen;
} fitter;

/* One target's fit: its terms, coefficients, residuals, error, degree. */
typedef struct {
    int nterms, degree;
    int *terms;
    double *coef;
    double *res;
    double loo;
} target;

/* The SVD modes of a series block: its mean mu and std sd over the
 * samples at each of its T times, the centred and scaled block Yc (n x T),
 * its thin SVD (r = min(n, T): sv, U n x r, Vt r x T) and the m modes kept. */
typedef struct {
    int T, r, m;
    double *mu, *sd, *Yc, *sv, *U, *Vt;
} modes;

/* The surrogate of data's shape (by_modes: a series by its modes) whose
 * candidates are the basis of degree how->max_order, q-norm q and at most
 * `interaction` inputs a term, of the inputs' own germs or (transform)
 * their uniform maps; its fitter *f is how's with the design matrix of
 * data's samples. No output is fitted yet (group_of -1). NULL with
 * how->err. */
sparse *sparse_prepare(const mq_fit_data *data, const fitter *how, int transform, double q,
                       int interaction, int by_modes, fitter *f);
void fitter_free(fitter *f);
void sparse_destroy(void *self);
/* Whether input k of s enters the basis mapped: a germ other than the
 * uniform one whose basis germ is uniform. */
int mapped(const sparse *s, int k);
/* The germs of s (d set, transform read) for inputs of the given germs:
 * theirs, then the basis's. 0, or -1 when out of memory. */
int set_germs(sparse *s, const mq_germ *germs);
/* Every candidate of s at germ point xi into psi (s->P values); u holds
 * s->d values of room. */
void candidates_at(const sparse *s, const double *xi, double *u, double *psi);
/* The candidates of degree at most `order` (the option `field`), q-norm q
 * and at most `interaction` inputs in a term, of the d germs; NULL with
 * err, which names the option `field` rather than the engine's "order". */
mq_basis *candidates(const mq_host *host, const mq_germ *germs, int d, int order,
                     const char *field, double q, int interaction, char *err, size_t errlen);
void sparse_eval(void *self, int n, const double *xi, int k0, int nk, double *out);
double sparse_validation(void *self, int k);
int sparse_modes(void *self, int k);
int sparse_expansion(void *self, int k, const int **degrees, const double **coefficients);
/* Reads saved doubles in order, refusing to run past their end. */
typedef struct {
    const double *v;
    size_t at, count;
    int bad;
} reader;
/* The next value (NAN, and r bad, past the end). */
double read_real(reader *r);
/* The next value, which must be a whole number in [lo, hi] (0, and r
 * bad, when it is not). */
int read_int(reader *r, double lo, double hi);
/* The bytes of fitted surrogate self into buf (cap bytes; NULL and 0 to
 * ask): how many it takes (the save op). */
size_t sparse_save(void *self, void *buf, size_t cap);
/* The surrogate saved in buf (len bytes) for data's space, its candidates
 * made as a fit with transform, q, max_order and interaction makes them;
 * every output fitted in it when every_output, else only those the bytes
 * hold (the others' group_of -1). NULL with err when the bytes are of
 * something else, another space or other candidates, or damaged. */
sparse *sparse_from_bytes(const mq_fit_data *data, int transform, double q, int max_order,
                          int interaction, int every_output, const void *buf, size_t len,
                          char *err, size_t errlen);
/* The number of groups of a fit: one per scalar, and per series one
 * (by_modes) or one per time. */
int count_groups(const mq_fit_data *data, int by_modes);
/* A target with room for P terms and n residuals; 0, or -1. */
int target_init(target *t, int n, int P);
void target_free(target *t);
/* Fit z (f->n values) with the degree adaptive into out (target_init'd,
 * its terms then those of the basis); 0, or -1 with f->err. */
int fit_target(const fitter *f, const double *z, target *out);
/* Output k (column k of y) fitted by itself into group g of s; pos has
 * room for s->P. 0, or -1 with f->err. */
int fit_output(const fitter *f, sparse *s, const double *y, int k, int g, int *pos);
/* Series block Y (n x T) of outputs first .. first + T - 1 fitted by its
 * SVD modes, leaving at most eps of its variance out, into group g of s;
 * pos has room for s->P. 0, or -1 with f->err. */
int fit_modes(const fitter *f, sparse *s, const double *Y, int first, int T, double eps,
              group *g, int *pos);
/* True when the n values y do not vary: they agree to within ROUNDING of
 * the largest |y_i| (see sparse_target.c). */
int is_constant(int n, const double *y);
/* The population variance of the n values z; 0 when they do not vary. */
double variance_of(int n, const double *z);
/* The error reported for a selection whose corrected leave-one-out error
 * (of its terms, on the samples that chose them) is loo, when
 * cross-validation of the whole selection gave cv and its folds' own
 * corrected errors averaged fold_loo (see sparse_target.c). */
double corrected_error(double loo, double cv, double fold_loo);
/* The n held-out residuals res of a cross-validated error cv scaled to
 * the error reported instead. */
void scale_residuals(int n, double *res, double cv, double error);
/* The modes of series block Y (n x T, column-major), leaving at most eps
 * of its variance out; 0, or -1 with f->err. */
int modes_of(const fitter *f, const double *Y, int T, double eps, modes *md);
void modes_free(modes *md);
/* Mode i's values at the n samples (its singular value times U's column). */
void mode_values(const modes *md, int n, int i, double *z);
/* Group g of s: outputs first .. first + T - 1 of block Y recombined from
 * the fits t of the md->m modes (terms in candidate columns), with their
 * validation errors from the fits' residuals; pos has room for s->P. 0, or
 * -1 with f->err. */
int modes_group(const fitter *f, sparse *s, const double *Y, int first, const modes *md,
                const target *t, group *g, int *pos);
/* Give group g the union of the terms of the m fits t, room for count x
 * nterms coefficients; 0, or -1 when out of memory. */
int group_terms(const sparse *s, group *g, const target *t, int m, int count, int *pos);

#endif
