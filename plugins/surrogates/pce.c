/*
 * pce.c - the ops the polynomial chaos surrogates share: bases of order
 * `order` with the hyperbolic truncation q, and the expansions,
 * leave-one-out errors and values of the host's expansions (their moments
 * and Sobol indices are the host's defaults from the expansion).
 *
 * Saved bytes: the tag "mavuq-pce 1\n" (16 bytes), then doubles in the
 * host's byte order: d, nout, the number of terms P, the P x nout
 * coefficients (output after output) and the nout leave-one-out errors.
 * The options (order, truncation) are the caller's, given back to load.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pce.h"

static const char save_tag[16] = "mavuq-pce 1\n";

const mq_param pce_options[PCE_OPTIONS] = {
    { "order", MQ_INTEGER, 1, 2, NULL, 0, 0, 30, 0, "", NULL, "total polynomial degree p" },
    { "truncation", MQ_NUMBER, 1, 1, NULL, 0, 0, 1, MQ_MIN_OPEN, "", NULL,
      "q of the hyperbolic truncation (1: total degree)" },
};

int pce_terms(const mq_host *host, const mq_value *options, int d, const mq_germ *germs,
              char *err, size_t errlen)
{
    mq_basis *b = host->basis_new(germs, d, (int)options[PCE_ORDER].v[0],
                                  options[PCE_TRUNCATION].v[0], err, errlen);
    if (!b)
        return -1;
    int P = host->basis_size(b);
    host->basis_free(b);
    return P;
}

/* A fit on basis b (owned) of d germs for nout outputs; NULL with err. */
static pce_fit *fit_on(const mq_host *host, mq_basis *b, int d, int nout, char *err,
                       size_t errlen)
{
    pce_fit *f = calloc(1, sizeof *f);
    int P = host->basis_size(b);
    if (f)
        f->degrees = malloc(sizeof(int) * (size_t)P * (size_t)(d > 0 ? d : 1));
    if (!f || !f->degrees) {
        free(f);
        host->basis_free(b);
        host->error(err, errlen, "out of memory for a basis of %d terms", P);
        return NULL;
    }
    f->host = host;
    f->basis = b;
    f->d = d;
    f->nout = nout;
    f->nterms = P;
    for (int j = 0; j < P; j++)
        memcpy(f->degrees + (size_t)j * (size_t)d, host->basis_term(b, j),
               sizeof(int) * (size_t)d);
    return f;
}

pce_fit *pce_fit_new(const mq_value *options, const mq_fit_data *data, char *err,
                     size_t errlen)
{
    const mq_host *host = data->host;
    mq_basis *b = host->basis_new(data->germs, data->d, (int)options[PCE_ORDER].v[0],
                                  options[PCE_TRUNCATION].v[0], err, errlen);
    return b ? fit_on(host, b, data->d, data->nout, err, errlen) : NULL;
}

void pce_destroy(void *self)
{
    pce_fit *f = self;
    if (f->pce)
        f->host->pce_free(f->pce);
    f->host->basis_free(f->basis);
    free(f->degrees);
    free(f);
}

/* Many points and outputs at once: the n x P basis values times the P x
 * nk coefficients, one product by the host's BLAS; 0, or -1 when out of
 * memory. */
static int eval_by_product(const pce_fit *f, int n, const double *xi, int k0, int nk,
                           double *out)
{
    int P = f->nterms;
    double *psi = malloc(sizeof(double) * (size_t)n * (size_t)P);
    double *c = malloc(sizeof(double) * (size_t)P * (size_t)nk), *row = malloc(sizeof(double) *
                                                                              (size_t)P);
    if (!psi || !c || !row) {
        free(psi);
        free(c);
        free(row);
        return -1;
    }
    for (int i = 0; i < n; i++) {
        f->host->basis_eval(f->basis, xi + (size_t)i * (size_t)f->d, row);
        for (int t = 0; t < P; t++)
            psi[(size_t)t * (size_t)n + (size_t)i] = row[t];
    }
    for (int j = 0; j < nk; j++)
        memcpy(c + (size_t)j * (size_t)P, f->host->pce_coefficients(f->pce, k0 + j),
               sizeof(double) * (size_t)P);
    f->host->matmul(n, nk, P, psi, c, out);
    free(psi);
    free(c);
    free(row);
    return 0;
}

/* The basis at each point once, then its dot product with every output's
 * coefficients: a band of many outputs costs little more than one. Many
 * points and outputs go through one matrix product (the sums are then the
 * BLAS's, equal to the engine's to rounding); a few, point by point, give
 * exactly the engine's values. */
void pce_eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    const pce_fit *f = self;
    int P = f->nterms;
    if (MQ_HAS(mq_host, f->host, matmul) && (double)n * nk >= 65536 &&
        (double)n * P <= 5e7 && eval_by_product(f, n, xi, k0, nk, out) == 0)
        return;
    double *psi = malloc(sizeof(double) * (size_t)P);
    const double **c = malloc(sizeof(double *) * (size_t)nk);
    if (!psi || !c) { /* one output at a time, as the engine does */
        for (int j = 0; j < nk; j++)
            for (int i = 0; i < n; i++)
                out[(size_t)j * (size_t)n + (size_t)i] =
                    f->host->pce_eval(f->pce, k0 + j, xi + (size_t)i * (size_t)f->d);
    } else {
        for (int j = 0; j < nk; j++)
            c[j] = f->host->pce_coefficients(f->pce, k0 + j);
        for (int i = 0; i < n; i++) {
            f->host->basis_eval(f->basis, xi + (size_t)i * (size_t)f->d, psi);
            for (int j = 0; j < nk; j++) {
                double y = 0;
                for (int t = 0; t < P; t++)
                    y += c[j][t] * psi[t];
                out[(size_t)j * (size_t)n + (size_t)i] = y;
            }
        }
    }
    free(psi);
    free(c);
}

double pce_validation(void *self, int k)
{
    const pce_fit *f = self;
    return f->host->pce_loo(f->pce, k);
}

int pce_expansion(void *self, int k, const int **degrees, const double **coefficients)
{
    const pce_fit *f = self;
    *degrees = f->degrees;
    *coefficients = f->host->pce_coefficients(f->pce, k);
    return f->nterms;
}

size_t pce_save(void *self, void *buf, size_t cap)
{
    const pce_fit *f = self;
    size_t head = sizeof save_tag, nc = (size_t)f->nterms * (size_t)f->nout;
    size_t len = head + (3 + nc + (size_t)f->nout) * sizeof(double);
    if (!buf || cap < len)
        return len;
    double shape[3] = { f->d, f->nout, f->nterms };
    char *at = buf;
    memcpy(at, save_tag, head);
    memcpy(at += head, shape, sizeof shape);
    at += sizeof shape;
    for (int k = 0; k < f->nout; k++, at += sizeof(double) * (size_t)f->nterms)
        memcpy(at, f->host->pce_coefficients(f->pce, k), sizeof(double) * (size_t)f->nterms);
    for (int k = 0; k < f->nout; k++, at += sizeof(double)) {
        double loo = f->host->pce_loo(f->pce, k);
        memcpy(at, &loo, sizeof loo);
    }
    return len;
}

void *pce_load(const mq_component *component, const mq_value *options, const mq_fit_data *data,
               const void *buf, size_t len, char *err, size_t errlen)
{
    (void)component;
    const mq_host *host = data->host;
    size_t head = sizeof save_tag;
    if (len < head + 3 * sizeof(double) || memcmp(buf, save_tag, head) != 0) {
        host->error(err, errlen, "bytes: expected a saved PCE (tag \"mavuq-pce 1\"), got %zu "
                    "bytes of something else", len);
        return NULL;
    }
    double shape[3];
    memcpy(shape, (const char *)buf + head, sizeof shape);
    pce_fit *f = pce_fit_new(options, data, err, errlen);
    if (!f)
        return NULL;
    size_t want = head + (3 + ((size_t)f->nterms + 1) * (size_t)data->nout) * sizeof(double);
    if (shape[0] != data->d || shape[1] != data->nout || shape[2] != f->nterms || len != want) {
        host->error(err, errlen, "bytes: expected an expansion of %d outputs in %d germs with "
                    "%d terms (%zu bytes), got %g outputs, %g germs, %g terms (%zu bytes)",
                    data->nout, data->d, f->nterms, want, shape[1], shape[0], shape[2], len);
        pce_destroy(f);
        return NULL;
    }
    size_t nc = (size_t)f->nterms * (size_t)data->nout;
    double *c = malloc(sizeof(double) * (nc + (size_t)data->nout));
    if (!c) {
        host->error(err, errlen, "out of memory");
        pce_destroy(f);
        return NULL;
    }
    memcpy(c, (const char *)buf + head + sizeof shape,
           sizeof(double) * (nc + (size_t)data->nout));
    f->pce = host->pce_from_coefficients(f->basis, data->nout, c, c + nc, err, errlen);
    free(c);
    if (!f->pce) {
        pce_destroy(f);
        return NULL;
    }
    return f;
}
