/*
 * auto.h - what the files of the auto surrogate method share (private to
 * plugins/surrogates/auto*.c, on the pieces of sparse_pce.h): its
 * candidate sets, what it picks for an output, the fitted surrogate, the
 * fit's work and one choice's trial. auto.c describes the method and
 * names its files.
 */
#ifndef AUTO_H
#define AUTO_H

#include "sparse_pce.h"

/* The q-norms tried (QS, auto.c), the number of candidate sets at most
 * (own germs and uniform maps, each q), the selectors tried (SELECTORS,
 * auto_cv.c: LARS and OMP). */
enum { NQ = 3, MAX_SETS = 2 * NQ, NSELECTORS = 2 };

/* A candidate set with its folds: the training samples' design and the
 * held-out rows of the design matrix of each. */
typedef struct {
    sparse *s;
    fitter f;
    int transform;     /* its polynomials: the germs' own (0) or of their uniform maps */
    double q;
    int drawn;         /* the samples are draws of the inputs' law: their moments count */
    int folds;
    mq_sparse **train; /* folds */
    double **held;     /* folds: nheld x P */
    int *nheld;        /* folds */
} cset;

/* What the fit chose for an output, which its refits keep: the
 * polynomials, q-norm and selector (with the highest degree its set
 * offered and the folds that chose). */
typedef struct {
    int transform, how, max_order, folds;
    double q;
} pick;

/* The fitted surrogate: the sets some output chose, and each output's,
 * with its pick. */
typedef struct {
    const mq_host *host;
    int nout, nsets;
    sparse *sub[MAX_SETS];
    int *owner; /* nout */
    pick *picks; /* nout */
} chosen;

/* What the fit shares with its tasks. */
typedef struct {
    const mq_fit_data *data;
    cset *sets;
    int nsets, series, T, folds;
    int P; /* the most candidates of a set */
    double compression;
    int *choice; /* per group: its set */
    pick *picks; /* per output */
} work;

/* One choice's fit of a target. */
typedef struct {
    int set, how, degree, K;
    double cv, gap, error;
    target t;           /* its terms fitted on every sample; t.res its held-out residuals */
} trial;

/* ---- the fitted surrogate (auto_surrogate.c) ----------------------------- */

/* Free the fit self. */
void auto_destroy(void *self);
/* The values of outputs k0 .. k0 + nk - 1 at the n germ points xi, each
 * output's by the set it chose (the eval op). */
void auto_eval(void *self, int n, const double *xi, int k0, int nk, double *out);
/* Output k's validation error, its set's. */
double auto_validation(void *self, int k);
/* The number of SVD modes output k was fitted by (0: by itself). */
int auto_modes(void *self, int k);
/* Output k's expansion in its set's terms: their number, their degrees
 * and coefficients into *degrees and *coefficients. */
int auto_expansion(void *self, int k, const int **degrees, const double **coefficients);

/* ---- candidate sets (auto_sets.c) ------------------------------------------ */

/* Free set c (as cset_init left it, even failed) and zero it. */
void cset_free(cset *c);
/* The highest degree up to `most` whose basis of q-norm q in the d germs
 * stays within cap candidates (at least 1). */
int capped_degree(const mq_host *host, const mq_germ *germs, int d, double q, int most,
                  int cap);
/* Candidate set c: the candidates of data's germs (own, or transform) at
 * q up to how's degree, a series by its modes when by_modes, with its
 * `folds` folds (samples i mod folds). 0, or -1 with how->err. */
int cset_init(cset *c, const mq_fit_data *data, const fitter *how, int transform, double q,
              int by_modes, int folds);

/* ---- one target (auto_cv.c) ------------------------------------------------- */

/* A trial with room for P terms and n residuals, its cv infinite; 0, or
 * -1 when out of memory. */
int trial_init(trial *t, int n, int P);
void trial_free(trial *t);
/* The best choice of selector SELECTORS[how] on set c (number `set`) for
 * target z (n values), fitted: its degree and number of terms by
 * cross-validation, its terms on every sample and its moment gap into t
 * (trial_init'd). 0, or -1 with err. */
int choose_on(const cset *c, int set, int how, const double *z, trial *t, char *err,
              size_t errlen);
/* Trial t's reported error for target z on set c (auto_cv.c), into t->error
 * and t->t.loo, its held-out residuals scaled to it. 0, or -1 with err. */
int report_error(const cset *c, const double *z, trial *t, char *err, size_t errlen);

/* ---- one group (auto_group.c) ----------------------------------------------- */

/* Output `first` of s, group g, the scalar fitted as fit: its terms and
 * coefficients, its error fit's; pos has room for s->P. 0, or -1 when out
 * of memory. */
int keep_scalar(sparse *s, int g, int first, const target *fit, int *pos);
/* Task g of the work ctx (the fit's parallel_for): group g's choice and
 * fit into its set's surrogate, its set into the work's choice, its
 * outputs' picks into its picks. 0, or -1 with err. */
int do_group(void *ctx, int g, char *err, size_t errlen);

/* ---- saved bytes (auto_save.c) ---------------------------------------------- */

/* The bytes of fit self into buf (cap bytes; NULL and 0 to ask): how many
 * it takes, 0 when it cannot be saved (the save op). */
size_t auto_save(void *self, void *buf, size_t cap);
/* The fit saved in buf (len bytes) for data's space; NULL with err when
 * the bytes are of something else or damaged (the load op). */
void *auto_load(const mq_component *component, const mq_value *options, const mq_fit_data *data,
                const void *buf, size_t len, char *err, size_t errlen);

#endif
