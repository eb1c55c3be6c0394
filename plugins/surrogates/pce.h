/*
 * pce.h - what the two built-in polynomial chaos surrogates share (private
 * to plugins/surrogates/pce*.c): the options, the fitted expansion and its
 * ops. The expansions themselves are the host's PCE engine (host->pce_*),
 * so both give exactly what the engine computes.
 */
#ifndef PCE_H
#define PCE_H

#include "mavuq/plugin.h"

enum { PCE_ORDER, PCE_TRUNCATION, PCE_OPTIONS };

/* The options: order and truncation. */
extern const mq_param pce_options[PCE_OPTIONS];

/* A fitted expansion: its basis, the engine's expansion, and the degrees
 * of every term, term after term. */
typedef struct {
    const mq_host *host;
    mq_basis *basis;
    mq_pce *pce;
    int d, nout, nterms;
    int *degrees;
} pce_fit;

/* A new fit with the basis of options over data's germs, no expansion yet;
 * NULL with err. */
pce_fit *pce_fit_new(const mq_value *options, const mq_fit_data *data, char *err,
                     size_t errlen);
/* The number of terms of the basis of options in d germs, or -1 with err. */
int pce_terms(const mq_host *host, const mq_value *options, int d, const mq_germ *germs,
              char *err, size_t errlen);

/* The ops both share. */
void pce_destroy(void *self);
void pce_eval(void *self, int n, const double *xi, int k0, int nk, double *out);
double pce_validation(void *self, int k);
int pce_expansion(void *self, int k, const int **degrees, const double **coefficients);
size_t pce_save(void *self, void *buf, size_t cap);
void *pce_load(const mq_component *component, const mq_value *options, const mq_fit_data *data,
               const void *buf, size_t len, char *err, size_t errlen);

#endif
