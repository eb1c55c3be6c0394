/*
 * kriging_save.c - the Kriging surrogate's saved bytes: a tag, then
 * doubles (save_values), and a surrogate loaded from them, its processes
 * restored from their saved hyperparameters and coefficients.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kriging_surrogate.h"

static const char save_tag[16] = "mavuq-kriging 2"; /* 2: trends in u for such germs */

/* The samples of s (every process holds a copy of them): the first
 * process's, or NULL when every output is a constant. */
static const kr_process *first_process(const kriging *s)
{
    for (int g = 0; g < s->ngroups; g++)
        if (s->groups[g].m > 0)
            return &s->groups[g].proc[0].gp;
    return NULL;
}

/* The doubles of s's bytes after the tag, into v when not NULL; returns
 * how many. Layout: n, d, nout, ngroups, nseries; the n x d samples; the
 * nout validation errors; per group: first, count, m, mu (count), sd
 * (count), phi (count x m), then per process: kernel, p, its p x d
 * degrees, theta (d), eta, jitter, sigma2, loglik, beta (p), alpha (n). */
static size_t save_values(const kriging *s, double *v)
{
    size_t at = 0;
    const kr_process *first = first_process(s);
    int n = first ? first->n : 0;
#define PUT(x) (v ? (void)(v[at] = (double)(x)) : (void)0, at++)
    PUT(n);
    PUT(s->d);
    PUT(s->nout);
    PUT(s->ngroups);
    PUT(s->nseries);
    PUT(s->trend_in_u);
    for (size_t i = 0; i < (size_t)n * (size_t)s->d; i++)
        PUT(first->x[i]);
    for (int k = 0; k < s->nout; k++)
        PUT(s->loo[k]);
    for (int g = 0; g < s->ngroups; g++) {
        const group *gr = &s->groups[g];
        PUT(gr->first);
        PUT(gr->count);
        PUT(gr->m);
        for (int k = 0; k < gr->count; k++)
            PUT(gr->mu[k]);
        for (int k = 0; k < gr->count; k++)
            PUT(gr->sd[k]);
        for (size_t c = 0; c < (size_t)gr->count * (size_t)gr->m; c++)
            PUT(gr->phi[c]);
        for (int i = 0; i < gr->m; i++) {
            const process *pr = &gr->proc[i];
            PUT(pr->gp.kernel);
            PUT(pr->gp.p);
            for (int c = 0; c < pr->gp.p * s->d; c++)
                PUT(pr->degrees[c]);
            for (int j = 0; j < s->d; j++)
                PUT(pr->gp.theta[j]);
            PUT(pr->gp.eta);
            PUT(pr->gp.jitter);
            PUT(pr->gp.sigma2);
            PUT(pr->gp.loglik);
            for (int c = 0; c < pr->gp.p; c++)
                PUT(pr->gp.beta[c]);
            for (int l = 0; l < n; l++)
                PUT(pr->gp.alpha[l]);
        }
    }
#undef PUT
    return at;
}

size_t kriging_save(void *self, void *buf, size_t cap)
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

/* Saved doubles read in turn; bad is set by a read past the end or a
 * value out of its range. */
typedef struct {
    const unsigned char *at;
    size_t left;
    int bad;
} reader;

static double read_real(reader *r)
{
    double x = 0;
    if (r->left < sizeof x) {
        r->bad = 1;
        return 0;
    }
    memcpy(&x, r->at, sizeof x);
    r->at += sizeof x;
    r->left -= sizeof x;
    if (!isfinite(x))
        r->bad = 1;
    return x;
}

static int read_int(reader *r, double lo, double hi)
{
    double x = read_real(r);
    if (!(x >= lo && x <= hi) || x != floor(x))
        r->bad = 1;
    return r->bad ? (int)lo : (int)x;
}

/* Process pr of a group as saved, on the samples x (n x d). 0, or -1. */
static int load_process(kriging *s, reader *r, int n, const double *x, process *pr, char *err,
                        size_t errlen)
{
    int d = s->d;
    kr_process *gp = &pr->gp;
    gp->n = n;
    gp->d = d;
    gp->kernel = read_int(r, 0, KR_KERNELS - 1);
    gp->p = read_int(r, 0, n);
    pr->degrees = malloc(sizeof(int) * ((size_t)gp->p * (size_t)d + 1));
    gp->theta = malloc(sizeof(double) * (size_t)d);
    gp->x = malloc(sizeof(double) * (size_t)n * (size_t)d);
    gp->alpha = malloc(sizeof(double) * (size_t)n);
    gp->beta = malloc(sizeof(double) * (size_t)(gp->p + 1));
    double *F = malloc(sizeof(double) * (size_t)n * (size_t)(gp->p + 1));
    if (!pr->degrees || !gp->theta || !gp->x || !gp->alpha || !gp->beta || !F) {
        free(F);
        return s->host->error(err, errlen, "kriging: out of memory for a saved process");
    }
    memcpy(gp->x, x, sizeof(double) * (size_t)n * (size_t)d);
    for (int c = 0; c < gp->p * d; c++)
        pr->degrees[c] = read_int(r, 0, 1000);
    for (int j = 0; j < d; j++) {
        gp->theta[j] = read_real(r);
        r->bad |= !(gp->theta[j] > 0);
    }
    gp->eta = read_real(r);
    gp->jitter = read_real(r);
    gp->sigma2 = read_real(r);
    gp->loglik = read_real(r);
    r->bad |= !(gp->eta >= 0 && gp->jitter >= 0 && gp->sigma2 > 0);
    for (int c = 0; c < gp->p; c++)
        gp->beta[c] = read_real(r);
    for (int l = 0; l < n; l++)
        gp->alpha[l] = read_real(r);
    int rc = 0;
    if (r->bad) {
        rc = s->host->error(err, errlen, "kriging: the saved bytes hold a process out of "
                            "range or are cut short");
    } else {
        kriging_trend_rows(s, gp->p, pr->degrees, n, x, F);
        kr_data kd = { s->host, n, d, gp->p, gp->kernel, x, F, NULL };
        rc = kr_process_restore(&kd, gp, err, errlen);
    }
    free(F);
    return rc;
}

void *kriging_load(const mq_component *component, const mq_value *opt,
                   const mq_fit_data *data, const void *buf, size_t len, char *err,
                   size_t errlen)
{
    (void)component;
    (void)opt;
    const mq_host *host = data->host;
    if (len < sizeof save_tag || memcmp(buf, save_tag, sizeof save_tag) != 0)
        return (void)host->error(err, errlen, "kriging: the saved bytes are not a kriging "
                                 "surrogate's"), NULL;
    reader r = { (const unsigned char *)buf + sizeof save_tag, len - sizeof save_tag, 0 };
    int n = read_int(&r, 0, 1e8), d = read_int(&r, data->d, data->d),
        nout = read_int(&r, data->nout, data->nout), ng = read_int(&r, 0, data->nout),
        nseries = read_int(&r, 0, ng), in_u = read_int(&r, 0, 1);
    if (r.bad || (size_t)n * (size_t)(d > 0 ? d : 1) > r.left / sizeof(double))
        return (void)host->error(err, errlen, "kriging: the saved bytes are for %d inputs "
                                 "and %d outputs, or cut short; expected %d and %d", d, nout,
                                 data->d, data->nout), NULL;
    mq_fit_data shape = *data;
    kriging *s = kriging_new(&shape, ng, err, errlen);
    double *x = malloc(sizeof(double) * ((size_t)n * (size_t)d + 1));
    if (!s || !x) {
        free(x);
        kriging_destroy(s);
        return (void)host->error(err, errlen, "kriging: out of memory for a saved surrogate"),
               NULL;
    }
    s->nseries = nseries;
    s->trend_in_u = in_u;
    for (size_t i = 0; i < (size_t)n * (size_t)d; i++)
        x[i] = read_real(&r);
    for (int k = 0; k < nout; k++)
        s->loo[k] = read_real(&r);
    int next = 0, rc = 0;
    for (int g = 0; g < ng && rc == 0 && !r.bad; g++) {
        group *gr = &s->groups[g];
        int first = read_int(&r, next, next), count = read_int(&r, 1, nout - next),
            m = read_int(&r, 0, n);
        if (r.bad || kriging_group_init(gr, first, count, m) != 0)
            break;
        next += count;
        for (int k = 0; k < count; k++) {
            gr->mu[k] = read_real(&r);
            s->group_of[first + k] = g;
        }
        for (int k = 0; k < count; k++)
            gr->sd[k] = read_real(&r);
        for (size_t c = 0; c < (size_t)count * (size_t)m; c++)
            gr->phi[c] = read_real(&r);
        for (int i = 0; i < m && rc == 0 && !r.bad; i++)
            rc = load_process(s, &r, n, x, &gr->proc[i], err, errlen);
    }
    free(x);
    if (rc == 0 && (r.bad || next != nout || r.left != 0))
        rc = host->error(err, errlen, "kriging: the saved bytes are out of range, cut short "
                         "or too long");
    if (rc != 0) {
        kriging_destroy(s);
        return NULL;
    }
    return s;
}
