/*
 * sparse_save.c - the saved bytes of a sparse polynomial chaos surrogate
 * (sparse_pce.h): its groups' terms and coefficients written as doubles
 * after a tag, and read back onto the candidates the options make.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sparse_pce.h"

/* The names of the saved transforms (saved_transform). */
static const char *const transform_names[3] = { "none", "uniform (normal germs)",
                                                "uniform (every germ with a density)" };

/* The transform as saved: 0 none, 1 the normal germs alone mapped (as
 * every saved surrogate before the others were), 2 a germ of a family
 * mapped too. */
static int saved_transform(const sparse *s)
{
    int families = 0;
    for (int k = 0; k < s->d; k++)
        families |= mapped(s, k) && s->germs[k] != MQ_GERM_NORMAL;
    return !s->transform ? 0 : families ? 2 : 1;
}

static const char save_tag[16] = "mavuq-sparse 1\n";

/* The doubles of s's bytes after the tag, into v when not NULL; returns
 * how many. Layout: d, nout, P, the number of groups fitted, transform
 * (saved_transform); the nout leave-one-out errors; per group fitted:
 * first, count, modes, degree, nterms, the nterms columns, the count x
 * nterms coefficients. A group without terms (of an output another
 * surrogate holds, in auto's sets) is left out. */
static size_t save_values(const sparse *s, double *v)
{
    size_t at = 0;
    int fitted = 0;
    for (int g = 0; g < s->ngroups; g++)
        fitted += s->groups[g].nterms > 0;
#define PUT(x) (v ? (void)(v[at] = (double)(x)) : (void)0, at++)
    PUT(s->d);
    PUT(s->nout);
    PUT(s->P);
    PUT(fitted);
    PUT(saved_transform(s));
    for (int k = 0; k < s->nout; k++)
        PUT(s->loo[k]);
    for (int g = 0; g < s->ngroups; g++) {
        const group *gr = &s->groups[g];
        if (gr->nterms == 0)
            continue;
        PUT(gr->first);
        PUT(gr->count);
        PUT(gr->modes);
        PUT(gr->degree);
        PUT(gr->nterms);
        for (int u = 0; u < gr->nterms; u++)
            PUT(gr->col[u]);
        for (size_t c = 0; c < (size_t)gr->count * (size_t)gr->nterms; c++)
            PUT(gr->coef[c]);
    }
#undef PUT
    return at;
}

size_t sparse_save(void *self, void *buf, size_t cap)
{
    size_t count = save_values(self, NULL), len = sizeof save_tag + count * sizeof(double);
    if (!buf || cap < len)
        return len;
    double *v = malloc(sizeof(double) * count);
    if (!v)
        return 0;
    save_values(self, v);
    memcpy(buf, save_tag, sizeof save_tag);
    memcpy((char *)buf + sizeof save_tag, v, sizeof(double) * count);
    free(v);
    return len;
}

double read_real(reader *r)
{
    if (r->at < r->count)
        return r->v[r->at++];
    r->bad = 1;
    return NAN;
}

int read_int(reader *r, double lo, double hi)
{
    double x = read_real(r);
    if (!(x >= lo && x <= hi && x == floor(x)))
        r->bad = 1;
    return r->bad ? 0 : (int)x;
}

/* Rebuild the groups of s (basis made) from r; 0, or -1. */
static int load_groups(sparse *s, reader *r)
{
    int d = s->d;
    for (int k = 0; k < s->nout && !r->bad; k++)
        s->loo[k] = read_real(r);
    for (int g = 0; g < s->ngroups && !r->bad; g++) {
        group *gr = &s->groups[g];
        gr->first = read_int(r, 0, s->nout - 1);
        gr->count = read_int(r, 1, s->nout - gr->first);
        gr->modes = read_int(r, 0, 1e9);
        gr->degree = read_int(r, 0, 30);
        gr->nterms = read_int(r, 1, s->P);
        if (r->bad || r->count - r->at < (size_t)gr->nterms * (size_t)(1 + gr->count))
            return -1;
        gr->col = malloc(sizeof(int) * (size_t)gr->nterms);
        gr->alpha = malloc(sizeof(int) * (size_t)gr->nterms * (size_t)d);
        gr->coef = malloc(sizeof(double) * (size_t)gr->count * (size_t)gr->nterms);
        if (!gr->col || !gr->alpha || !gr->coef)
            return -1;
        for (int u = 0; u < gr->nterms; u++) {
            gr->col[u] = read_int(r, 0, s->P - 1);
            memcpy(gr->alpha + (size_t)u * (size_t)d, s->host->basis_term(s->basis, gr->col[u]),
                   sizeof(int) * (size_t)d);
        }
        memcpy(gr->coef, r->v + r->at, sizeof(double) * (size_t)gr->count * (size_t)gr->nterms);
        r->at += (size_t)gr->count * (size_t)gr->nterms;
        for (int k = gr->first; k < gr->first + gr->count; k++)
            s->group_of[k] = g;
    }
    return r->bad || r->at != r->count ? -1 : 0;
}

sparse *sparse_from_bytes(const mq_fit_data *data, int transform, double q, int max_order,
                          int interaction, int every_output, const void *buf, size_t len,
                          char *err, size_t errlen)
{
    const mq_host *host = data->host;
    size_t head = sizeof save_tag, count = len > head ? (len - head) / sizeof(double) : 0;
    if (len < head + 5 * sizeof(double) || (len - head) % sizeof(double) != 0 ||
        memcmp(buf, save_tag, head) != 0) {
        host->error(err, errlen, "bytes: expected a saved sparse PCE (tag \"mavuq-sparse 1\"), "
                    "got %zu bytes of something else", len);
        return NULL;
    }
    double *v = malloc(sizeof(double) * count);
    sparse *s = calloc(1, sizeof *s);
    if (!v || !s) {
        free(v);
        free(s);
        host->error(err, errlen, "out of memory");
        return NULL;
    }
    memcpy(v, (const char *)buf + head, sizeof(double) * count);
    reader r = { v, 0, count, 0 };
    int d = read_int(&r, 1, 1e6), nout = read_int(&r, 1, 1e9), P = read_int(&r, 1, 1e9);
    int ngroups = read_int(&r, 1, 1e9), saved = read_int(&r, 0, 2);
    s->host = host;
    s->d = data->d;
    s->nout = nout;
    s->transform = transform;
    if (set_germs(s, data->germs) != 0) {
        host->error(err, errlen, "out of memory");
        goto fail;
    }
    int want_transform = saved_transform(s);
    if (r.bad || d != data->d || nout != data->nout || saved != want_transform) {
        host->error(err, errlen, "bytes: expected a sparse PCE of %d outputs in %d inputs with "
                    "transform %s, got %d outputs in %d inputs with transform %s", data->nout,
                    data->d, transform_names[want_transform], nout, d,
                    transform_names[saved]);
        goto fail;
    }
    s->groups = calloc((size_t)ngroups, sizeof(group));
    s->group_of = malloc(sizeof(int) * (size_t)nout);
    s->loo = malloc(sizeof(double) * (size_t)nout);
    if (!s->groups || !s->group_of || !s->loo) {
        host->error(err, errlen, "out of memory");
        goto fail;
    }
    s->ngroups = ngroups;
    s->basis = candidates(host, s->germs + d, d, max_order, "max_order", q, interaction, err,
                          errlen);
    if (!s->basis)
        goto fail;
    s->P = host->basis_size(s->basis);
    if (s->P != P) {
        host->error(err, errlen, "bytes: expected candidates of %d terms (the options'), got "
                    "%d", s->P, P);
        goto fail;
    }
    for (int k = 0; k < nout; k++)
        s->group_of[k] = -1;
    int rc = load_groups(s, &r);
    for (int k = 0; rc == 0 && every_output && k < nout; k++)
        rc = s->group_of[k] < 0 ? -1 : 0;
    if (rc != 0) {
        host->error(err, errlen, "bytes: the groups of the saved sparse PCE are damaged or cut "
                    "(%zu bytes)", len);
        goto fail;
    }
    free(v);
    return s;
fail:
    free(v);
    sparse_destroy(s);
    return NULL;
}
