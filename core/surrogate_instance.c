/*
 * surrogate_instance.c - an instance of a surrogate method, the `self` its
 * ops take, below the surrogate that keeps one: the done samples of a
 * study as a fit takes them, the fit (or refit) of the method to them,
 * and the instance's exact moments and Sobol indices, by its own ops or
 * from its expansion. The surrogate's fit (surrogate.c), its refits
 * (surrogate_refits.c) and the departures of its fit
 * (surrogate_departures.c) go through here.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include "blas_threads.h"
#include "expansion.h"
#include "mavuq/engine.h" /* mq_study_provenance: whether the engine drew the points */
#include "message.h"
#include "parallel.h"
#include "surrogate_struct.h"

/* The mean and variance of output k of self, a fitted instance of s's
 * method whose expansion of that output is e (NULL: none): by the
 * method's own op, else from e's coefficients. 0, or -1 when neither gives
 * them (nothing written). Unchecked. */
int mq_surrogate_exact_moments(const mq_surrogate *s, void *self, int k, const mq_expansion *e,
                               double *mean, double *var)
{
    void (*moments)(void *, int, double *, double *) = OP(s, moments);
    if (moments)
        moments(self, k, mean, var);
    else if (e)
        mq_expansion_moments(e, mean, var);
    return moments || e ? 0 : -1;
}

/* The same for the first and total Sobol indices (d each). */
int mq_surrogate_exact_sobol(const mq_surrogate *s, void *self, int k, const mq_expansion *e,
                             double *first, double *total)
{
    void (*sobol)(void *, int, double *, double *) = OP(s, sobol);
    if (sobol)
        sobol(self, k, first, total);
    else if (e)
        mq_expansion_sobol(e, &(mq_sobol_shares){ .first = first, .total = total });
    return sobol || e ? 0 : -1;
}

void mq_fit_input_free(fit_input *in)
{
    free(in->xi);
    free(in->y);
}

mq_errcode mq_fit_input_make(const mq_study *study, const unsigned char *keep, fit_input *in,
                             mq_error *err)
{
    const mq_space *sp = mq_study_space(study);
    int n = mq_study_samples(study), d = mq_study_dim(study), nout = mq_study_outputs(study);
    int m = 0;
    for (int i = 0; i < n; i++)
        m += mq_study_state(study, i) == 1 && (!keep || keep[i]);
    size_t rows = (size_t)(m > 0 ? m : 1);
    memset(in, 0, sizeof *in);
    in->xi = malloc(sizeof(double) * rows * (size_t)(d > 0 ? d : 1));
    in->y = malloc(sizeof(double) * rows * (size_t)(nout > 0 ? nout : 1));
    if (!in->xi || !in->y) {
        mq_fit_input_free(in);
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the fit of %d samples", m);
    }
    size_t r = 0;
    for (int i = 0; i < n; i++) {
        if (mq_study_state(study, i) != 1 || (keep && !keep[i]))
            continue;
        memcpy(in->xi + r * (size_t)d, mq_study_point(study, i), sizeof(double) * (size_t)d);
        for (int o = 0; o < nout; o++)
            in->y[(size_t)o * rows + r] = mq_study_value(study, i, o);
        r++;
    }
    in->data = (mq_fit_data){ sizeof(mq_fit_data), mq_host_services(), sp, d, NULL, m, in->xi,
                              keep ? NULL : mq_study_weights(study), nout, in->y,
                              mq_study_series(study), mq_study_times(study), 1,
                              mq_study_provenance(study)->made && !mq_study_weights(study) };
    return MQ_OK;
}

/* Fit s's method to in, or with like >= 0 refit output `like` of s to in
 * the way s's fit made it (the method's refit op, when it has one); the
 * fitted instance, or NULL with err. Every fit goes through here (the
 * first, the refits of r:refit, of the cross-validation and of the
 * bootstrap), with the BLAS on one thread. */
void *mq_surrogate_fit_with(const mq_surrogate *s, int like, fit_input *in, mq_fit_report *report,
                            mq_error *err)
{
    mq_germ *germs = mq_space_germs(mq_study_space(s->study), 1);
    if (!germs) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        return NULL;
    }
    in->data.germs = germs;
    char msg[MQ_ERRMSG_SIZE] = "";
    if ((s->ops->flags & MQ_SURROGATE_THREADS) && !mq_parallel_inside()) {
        long cores = sysconf(_SC_NPROCESSORS_ONLN); /* threads of its own, one per core */
        in->data.threads = cores > 1 ? (int)cores : 1;
    }
    mq_blas_serial_begin(); /* every fit's policy: see mq_blas_threads */
    void *(*refit)(void *, int, const mq_fit_data *, mq_fit_report *, char *, size_t) =
        like >= 0 ? OP(s, refit) : NULL;
    void *self = refit ? refit(s->self, like, &in->data, report, msg, sizeof msg)
                       : s->ops->fit(s->method, mq_params_values(s->options), &in->data,
                                     report, msg, sizeof msg);
    mq_blas_serial_end();
    msg[sizeof msg - 1] = '\0'; /* a message left unterminated */
    report->warning[sizeof report->warning - 1] = '\0'; /* and a warning, */
    mq_text_clean(report->warning); /* shown and saved as text */
    if (!self)
        mq_error_set(err, MQ_ERR_INVALID, "%s: %s", s->method->name,
                     msg[0] ? msg : "refused the samples");
    else if (!(isnan(report->condition) || report->condition >= 1)) {
        mq_error_set(err, MQ_ERR_MODEL, "%s: gave the condition number %g; expected one >= 1 "
                     "(or nan: none)", s->method->name, report->condition);
        void (*destroy)(void *) = OP(s, destroy);
        if (destroy)
            destroy(self);
        self = NULL;
    }
    free(germs);
    return self;
}
