/*
 * surrogate_struct.h - a fitted surrogate's insides and the pieces its
 * files share (private to core/): surrogate.c fits, keeps and queries
 * it; surrogate_instance.c fits the method's instance it holds;
 * surrogate_checks.c checks what the method answers;
 * surrogate_departures.c measures how its moments depart from its
 * samples'; surrogate_refits.c refits it, to resamplings (the bootstrap)
 * and without folds of its samples (held-out residuals).
 */
#ifndef MQ_SURROGATE_STRUCT_H
#define MQ_SURROGATE_STRUCT_H

#include "expansion.h"
#include "mavuq/plugin.h"
#include "mavuq/uq.h"

/* How the moments of one output's surrogate depart from its samples':
 * each moment's distance in standard errors of the samples' and its
 * ratio to theirs (z 0: none or not checked). */
typedef struct {
    double var_z, var_ratio, mean_z, mean_ratio;
} departure;

struct mq_surrogate {
    const mq_component *method;
    const mq_surrogate_ops *ops;
    mq_params *options;
    mq_study *study;
    void *self;
    int d, nout;
    mq_fit_report report;
    double *draws;      /* MQ_SURROGATE_DRAWS x d germ points, for the default moments */
    double *pairs;      /* MQ_SURROGATE_DRAWS / 2 points of 2d germs, for the default Sobol */
    double *validation; /* nout errors: the method's own, checked, or the default
                           cross-validation's */
    mq_expansion *terms; /* nout expansions as the method gave them, checked (NULL: the
                            method has none) */
    departure *departures; /* nout: how each output's moments depart from its samples' */
    int method_warned;     /* the report's warning is the method's own, about every output */
};

/* The op `member` of the method's table, or NULL. */
#define OP(s, member) MQ_OPTIONAL(mq_surrogate_ops, (s)->ops, member)

/* Rounding a method's answers may carry: a Sobol index within this of
 * [0, 1], a first-order index this far above its total, a variance down
 * to -MQ_SURROGATE_ROUNDING (1 + mean^2) are clipped into their range;
 * beyond, they are refused. */
#define MQ_SURROGATE_ROUNDING 1e-12

/* Output k's kept expansion, or NULL when the method gives none. */
static inline const mq_expansion *mq_surrogate_kept_expansion(const mq_surrogate *s, int k)
{
    return s->terms ? &s->terms[k] : NULL;
}

/* The done samples of study, as a fit takes them: the points (n x d), the
 * outputs column-major, the weights; `keep` (may be NULL) keeps sample i
 * when keep[i] is set. Arrays owned by the caller. */
typedef struct {
    mq_fit_data data;
    double *xi, *y;
} fit_input;

/* The done samples of study into *in (keep: as above); MQ_OK, or an error
 * when out of memory. */
mq_errcode mq_fit_input_make(const mq_study *study, const unsigned char *keep, fit_input *in,
                             mq_error *err);
/* Free the arrays of in (made by mq_fit_input_make). */
void mq_fit_input_free(fit_input *in);
/* s's method fitted to in, or (like >= 0) output `like` refitted the way
 * s's fit made it; NULL with err. With the BLAS on one thread
 * (surrogate_instance.c, as the two above and the exact moments below). */
void *mq_surrogate_fit_with(const mq_surrogate *s, int like, fit_input *in,
                            mq_fit_report *report, mq_error *err);
/* The checks of a method's answers (surrogate_checks.c): MQ_OK, or
 * MQ_ERR_MODEL naming the output and what was expected. */
mq_errcode mq_surrogate_refuse(const mq_surrogate *s, int o, const char *gave,
                               const char *expected, mq_error *err);
mq_errcode mq_surrogate_check_values(const mq_surrogate *s, int n, const double *xi, int k0,
                                     int nk, const double *out, mq_error *err);
mq_errcode mq_surrogate_check_moments(const mq_surrogate *s, int k, double *mean, double *var,
                                      mq_error *err);
mq_errcode mq_surrogate_check_indices(const mq_surrogate *s, int k, double *first,
                                      double *total, mq_error *err);
mq_errcode mq_surrogate_check_expansion(const mq_surrogate *s, int k, int P, const int *deg,
                                        const double *c, mq_error *err);
/* The moments (and first and total Sobol indices) of output k of self, an
 * instance of s's method with expansion e (NULL: none): by the method's
 * op, else from e; 0, or -1 when neither gives them. Unchecked. */
int mq_surrogate_exact_moments(const mq_surrogate *s, void *self, int k, const mq_expansion *e,
                               double *mean, double *var);
int mq_surrogate_exact_sobol(const mq_surrogate *s, void *self, int k, const mq_expansion *e,
                             double *first, double *total);

/* The departures of a fit (surrogate_departures.c). The name of output o
 * of study, with its time for a series, into buf (len bytes). */
void mq_surrogate_output_name(const mq_study *study, int o, char *buf, size_t len);
/* Measure how each output's moments depart from those of the samples in
 * s was just fitted to, and warn of them in s's report unless the method
 * warned. */
void mq_surrogate_check_moments_fit(mq_surrogate *s, const fit_input *in);
/* The departures of loaded s measured anew from its study's samples. */
void mq_surrogate_remeasure_departures(mq_surrogate *s);

#endif
