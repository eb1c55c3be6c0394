/*
 * auto_save.c - the saved bytes of a fit of the auto method (auto.h): what
 * each output picked and the bytes of each set's sparse surrogate.
 */
#include <stdlib.h>
#include <string.h>

#include "auto.h"

static const char auto_tag[16] = "mavuq-auto 1\n";

/* Doubles per output in the saved bytes: owner, transform, how, max_order,
 * folds, q. */
enum { PICK_VALUES = 6 };

/* The bytes of a fit: the tag, then doubles: nout, nsets; per output its
 * set and pick; per set the length of its sparse surrogate's bytes, then
 * those bytes (sparse_save: a whole number of doubles). A set's
 * candidates are remade on load from the pick of an output it holds. */
size_t auto_save(void *self, void *buf, size_t cap)
{
    const chosen *c = self;
    size_t len = sizeof auto_tag + sizeof(double) * (2 + (size_t)PICK_VALUES * c->nout);
    size_t sub[MAX_SETS];
    for (int j = 0; j < c->nsets; j++) {
        sub[j] = sparse_save(c->sub[j], NULL, 0);
        if (sub[j] == 0)
            return 0;
        len += sizeof(double) + sub[j];
    }
    if (!buf || cap < len)
        return len;
    char *at = buf;
    memcpy(at, auto_tag, sizeof auto_tag);
    at += sizeof auto_tag;
    double head[2] = { c->nout, c->nsets };
    memcpy(at, head, sizeof head);
    at += sizeof head;
    for (int k = 0; k < c->nout; k++) {
        const pick *pk = &c->picks[k];
        double v[PICK_VALUES] = { c->owner[k], pk->transform, pk->how, pk->max_order,
                                  pk->folds, pk->q };
        memcpy(at, v, sizeof v);
        at += sizeof v;
    }
    for (int j = 0; j < c->nsets; j++) {
        double n = (double)sub[j];
        memcpy(at, &n, sizeof n);
        at += sizeof n;
        if (sparse_save(c->sub[j], at, sub[j]) != sub[j])
            return 0;
        at += sub[j];
    }
    return len;
}

void *auto_load(const mq_component *component, const mq_value *options,
                       const mq_fit_data *data, const void *buf, size_t len, char *err,
                       size_t errlen)
{
    (void)component;
    (void)options;
    const mq_host *host = data->host;
    size_t head = sizeof auto_tag, count = len > head ? (len - head) / sizeof(double) : 0;
    if (len < head || (len - head) % sizeof(double) != 0 || memcmp(buf, auto_tag, head) != 0) {
        host->error(err, errlen, "bytes: expected a saved auto fit (tag \"mavuq-auto 1\"), got "
                    "%zu bytes of something else", len);
        return NULL;
    }
    double *v = malloc(sizeof(double) * (count > 0 ? count : 1));
    chosen *c = calloc(1, sizeof *c);
    if (v)
        memcpy(v, (const char *)buf + head, sizeof(double) * count);
    reader r = { v, 0, v ? count : 0, 0 };
    int nout = read_int(&r, 1, 1e9), nsets = read_int(&r, 1, MAX_SETS);
    if (c && v && nout == data->nout && !r.bad) {
        c->owner = malloc(sizeof(int) * (size_t)nout);
        c->picks = malloc(sizeof(pick) * (size_t)nout);
    }
    if (!c || !v || r.bad || nout != data->nout || !c->owner || !c->picks) {
        host->error(err, errlen, !c || !v || (!r.bad && nout == data->nout)
                    ? "out of memory" : "bytes: expected an auto fit of %d outputs, got %d "
                    "outputs in %d sets", data->nout, nout, nsets);
        free(v);
        if (c)
            auto_destroy(c);
        return NULL;
    }
    c->host = host;
    c->nout = nout;
    for (int k = 0; k < nout && !r.bad; k++) {
        pick *pk = &c->picks[k];
        c->owner[k] = read_int(&r, 0, nsets - 1);
        pk->transform = read_int(&r, 0, 1);
        pk->how = read_int(&r, 0, NSELECTORS - 1);
        pk->max_order = read_int(&r, 1, 30);
        pk->folds = read_int(&r, 2, 20);
        pk->q = read_real(&r);
        r.bad |= !(pk->q > 0 && pk->q <= 1);
    }
    for (int j = 0; j < nsets && !r.bad; j++) {
        size_t n = (size_t)read_int(&r, 1, 1e9); /* bytes: a whole number of doubles */
        int owner = -1;
        for (int k = 0; k < nout && owner < 0; k++)
            owner = c->owner[k] == j ? k : -1;
        if (r.bad || n % sizeof(double) != 0 || n / sizeof(double) > r.count - r.at ||
            owner < 0) {
            r.bad = 1;
            break;
        }
        const pick *pk = &c->picks[owner];
        c->sub[j] = sparse_from_bytes(data, pk->transform, pk->q, pk->max_order, 0, 0,
                                      r.v + r.at, n, err, errlen);
        if (!c->sub[j]) {
            free(v);
            auto_destroy(c);
            return NULL;
        }
        c->nsets = j + 1;
        r.at += n / sizeof(double);
    }
    for (int k = 0; k < nout && !r.bad; k++)
        r.bad = c->sub[c->owner[k]]->group_of[k] < 0;
    free(v);
    if (r.bad || r.at != r.count) {
        host->error(err, errlen, "bytes: the saved auto fit is damaged or cut (%zu bytes)", len);
        auto_destroy(c);
        return NULL;
    }
    return c;
}
