/*
 * study.c - the outputs of every sample of a design, stored by sample
 * index and marked done or failed, with the stochastic space the design
 * lives in. Results and surrogates share a study by reference counting.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "message.h"
#include "mavuq/engine.h"
#include "space_struct.h"
#include "study_row.h"
#include "suggest.h"

struct mq_study {
    int refs;
    mq_design design;          /* a copy */
    char design_name[16];
    mq_space space;
    int ntimes, nseries, nscalars, nout;
    double *times;
    char **names;              /* nseries + nscalars */
    char **units;              /* nseries + nscalars */
    double *Y;                 /* n rows of nout outputs: each sample's outputs together,
                                  so that workers writing neighbouring samples do not
                                  share cache lines; NULL when it keeps moments only */
    mq_moments *moments;       /* nout, of the samples folded so far, or NULL */
    int folded;                /* the samples folded so far: 0 .. folded - 1 */
    signed char *state;        /* 0 pending, 1 done, -1 failed */
    char **reason;             /* per failed sample */
    char *fingerprint;         /* of what made the samples (engine.h), or NULL */
    mq_provenance provenance;  /* how they were made (engine.h) */
};

/* ---- the study ------------------------------------------------------------ */

/* A malloc'd copy of s, or NULL. */
static char *copy_string(const char *s)
{
    size_t len = strlen(s) + 1;
    char *c = malloc(len);
    if (c)
        memcpy(c, s, len);
    return c;
}

/* Copy n strings (NULL list: "" each) into the array `out` of n pointers;
 * 0, or -1 when out of memory. */
static int copy_strings(char **out, const char *const *list, int n)
{
    for (int j = 0; j < n; j++) {
        if (!(out[j] = copy_string(list ? list[j] : "")))
            return -1;
    }
    return 0;
}

/* n pointers, zeroed, or NULL (room for one at least). */
static char **string_array(int n)
{
    return calloc((size_t)(n > 0 ? n : 1), sizeof(char *));
}

static void free_strings(char **list, int n)
{
    for (int j = 0; list && j < n; j++)
        free(list[j]);
    free(list);
}

/* MQ_OK when the d input names (NULL: x1, x2, ... which differ) differ;
 * otherwise an error naming both positions. */
static mq_errcode check_input_names(const char *const *names, int d, mq_error *err)
{
    for (int j = 1; names && j < d; j++)
        for (int i = 0; i < j; i++)
            if (strcmp(names[i], names[j]) == 0)
                return mq_error_set(err, MQ_ERR_INVALID, "inputs: expected distinct names, got "
                                    "'%s' for inputs %d and %d (their Sobol indices would be "
                                    "one); name them apart", names[i], i + 1, j + 1);
    return MQ_OK;
}

/* A study of the design's points, every sample pending, keeping each
 * sample's outputs (rows) or their moments only. */
static mq_study *make_study(const mq_design *design, const mq_study_shape *shape, int rows,
                            double max_bytes, mq_error *err)
{
    int n = design->n, d = design->d;
    if (check_input_names(shape->input_names, d, err) != MQ_OK)
        return NULL;
    int nout = shape->nseries * shape->ntimes + shape->nscalars;
    if (mq_study_check_size(rows ? n : 1, shape, max_bytes, err) != MQ_OK)
        return NULL;
    mq_study *s = calloc(1, sizeof *s);
    int nnames = shape->nseries + shape->nscalars;
    size_t dd = (size_t)(d > 0 ? d : 1);
    if (s) {
        s->refs = 1;
        s->design.n = n;
        s->design.d = d;
        s->ntimes = shape->ntimes;
        s->nseries = shape->nseries;
        s->nscalars = shape->nscalars;
        s->nout = nout;
        /* a study of moments may keep no points */
        s->design.xi = rows || design->xi ? malloc(sizeof(double) * (size_t)n * dd) : NULL;
        s->design.w = design->w ? malloc(sizeof(double) * (size_t)n) : NULL;
        s->times = malloc(sizeof(double) * (size_t)(shape->ntimes > 0 ? shape->ntimes : 1));
        s->names = string_array(nnames);
        s->units = string_array(nnames);
        if (rows)
            s->Y = malloc(sizeof(double) * (size_t)n * (size_t)(nout > 0 ? nout : 1));
        else
            s->moments = malloc(sizeof(mq_moments) * (size_t)(nout > 0 ? nout : 1));
        s->state = calloc((size_t)(n > 0 ? n : 1), 1);
        /* samples fail from any worker: their reasons' room is made now; a
         * study of moments, folded by one thread, makes it at its first */
        s->reason = rows ? calloc((size_t)(n > 0 ? n : 1), sizeof(char *)) : NULL;
    }
    int ok = s && (s->design.xi || !(rows || design->xi)) && (!design->w || s->design.w) &&
             s->times && s->names && s->units && (s->Y || s->moments) && s->state && (s->reason || !rows);
    ok = ok && copy_strings(s->names, shape->series_names, shape->nseries) == 0;
    ok = ok && copy_strings(s->names + shape->nseries, shape->scalar_names, shape->nscalars) == 0;
    ok = ok && copy_strings(s->units, shape->series_units, shape->nseries) == 0;
    ok = ok && copy_strings(s->units + shape->nseries, shape->scalar_units, shape->nscalars) == 0;
    if (!ok) {
        mq_study_free(s);
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %d samples of %d outputs", n, nout);
        return NULL;
    }
    if (s->design.xi)
        memcpy(s->design.xi, design->xi, sizeof(double) * (size_t)n * (size_t)d);
    if (design->w)
        memcpy(s->design.w, design->w, sizeof(double) * (size_t)n);
    if (space_init(&s->space, d, shape->inputs, shape->input_names, shape->correlation, err) !=
        MQ_OK) {
        mq_study_free(s);
        return NULL;
    }
    if (shape->ntimes > 0)
        memcpy(s->times, shape->times, sizeof(double) * (size_t)shape->ntimes);
    for (int o = 0; s->moments && o < nout; o++)
        s->moments[o] = (mq_moments){ 0, 0, 0, 0, 0, INFINITY, -INFINITY };
    return s;
}

mq_errcode mq_study_check_size(int n, const mq_study_shape *shape, double max_bytes,
                               mq_error *err)
{
    int nout = shape->nseries * shape->ntimes + shape->nscalars;
    double bytes = (double)n * nout * sizeof(double);
    if (bytes > max_bytes)
        return mq_error_set(err, MQ_ERR_NOMEM,
                            "samples: the outputs would take %.3g GiB (%d samples of %d "
                            "outputs), more than the %.3g GiB limit; use fewer samples or "
                            "record fewer channels", bytes / (1 << 30), n, nout,
                            max_bytes / (1 << 30));
    return MQ_OK;
}

mq_study *mq_study_new(const mq_design *design, const mq_study_shape *shape, double max_bytes,
                       mq_error *err)
{
    return make_study(design, shape, 1, max_bytes, err);
}

mq_study *mq_study_new_moments(const mq_design *design, const mq_study_shape *shape,
                               mq_error *err)
{
    return make_study(design, shape, 0, MQ_STUDY_MAX_BYTES, err);
}

mq_study *mq_study_retain(mq_study *s)
{
    s->refs++;
    return s;
}

void mq_study_free(mq_study *s)
{
    if (!s || --s->refs > 0)
        return;
    int nnames = s->nseries + s->nscalars;
    free_strings(s->names, nnames);
    free_strings(s->units, nnames);
    for (int i = 0; s->reason && i < s->design.n; i++)
        free(s->reason[i]);
    mq_design_free(&s->design);
    space_clear(&s->space);
    free(s->times);
    free(s->Y);
    free(s->moments);
    free(s->state);
    free(s->reason);
    free(s->fingerprint);
    free(s);
}

void mq_study_set(mq_study *s, int i, const double *outputs)
{
    memcpy(s->Y + (size_t)i * (size_t)s->nout, outputs, sizeof(double) * (size_t)s->nout);
    s->state[i] = 1;
}

void mq_study_fail(mq_study *s, int i, const char *reason)
{
    if (!s->reason) /* a study of moments, at its first failure */
        s->reason = calloc((size_t)s->design.n, sizeof(char *));
    if (s->reason) {
        free(s->reason[i]);
        s->reason[i] = copy_string(reason && reason[0] ? reason : "failed (no reason given)");
        if (s->reason[i]) /* a model's text, shown and saved: UTF-8 without controls */
            mq_text_clean(s->reason[i]);
    }
    s->state[i] = -1;
}

int mq_study_samples(const mq_study *s)
{
    return s->design.n;
}

int mq_study_dim(const mq_study *s)
{
    return s->design.d;
}

const mq_space *mq_study_space(const mq_study *s)
{
    return &s->space;
}

const double *mq_study_point(const mq_study *s, int i)
{
    return s->design.xi ? s->design.xi + (size_t)i * (size_t)s->design.d : NULL;
}

int mq_study_times(const mq_study *s)
{
    return s->ntimes;
}

double mq_study_time(const mq_study *s, int k)
{
    return s->times[k];
}

void mq_study_format_time(const mq_study *s, double t, char *buf, size_t len)
{
    double step = 0;
    for (int k = 1; k < s->ntimes; k++)
        if (step == 0 || s->times[k] - s->times[k - 1] < step)
            step = s->times[k] - s->times[k - 1];
    mq_format_time(t, step, buf, len);
}

int mq_study_series(const mq_study *s)
{
    return s->nseries;
}

const char *mq_study_series_name(const mq_study *s, int j)
{
    return s->names[j];
}

int mq_study_scalars(const mq_study *s)
{
    return s->nscalars;
}

const char *mq_study_scalar_name(const mq_study *s, int j)
{
    return s->names[s->nseries + j];
}

const char *mq_study_unit(const mq_study *s, const char *name)
{
    for (int j = 0; j < s->nseries + s->nscalars; j++)
        if (strcmp(s->names[j], name) == 0)
            return s->units[j];
    return "";
}

int mq_study_outputs(const mq_study *s)
{
    return s->nout;
}

static const char *name_at(const void *list, int i)
{
    return ((const mq_study *)list)->names[i];
}

mq_errcode mq_study_find(const mq_study *s, const char *name, int *series, int *index,
                         mq_error *err)
{
    for (int j = 0; j < s->nseries + s->nscalars; j++)
        if (strcmp(s->names[j], name) == 0) {
            *series = j < s->nseries;
            *index = j < s->nseries ? j : j - s->nseries;
            return MQ_OK;
        }
    char hint[96];
    mq_suggest_phrase(hint, sizeof hint, name, name_at, s, s->nseries + s->nscalars);
    return mq_error_set(err, MQ_ERR_NOTFOUND, "no output '%s'%s", name, hint);
}

mq_errcode mq_study_time_index(const mq_study *s, double t, int *k, mq_error *err)
{
    int n = s->ntimes;
    double first = s->times[0], last = s->times[n - 1];
    double period = n > 1 ? (last - first) / (n - 1) : 0;
    if (!(t >= first - period && t <= last + period)) {
        char from[32], to[32], given[32];
        mq_study_format_time(s, first, from, sizeof from);
        mq_study_format_time(s, last, to, sizeof to);
        mq_format_number(t, given, sizeof given);
        return mq_error_set(err, MQ_ERR_INVALID, "t: expected a time in [%s, %s], got %s", from,
                            to, given);
    }
    int lo = 0, hi = n - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (s->times[mid] <= t)
            lo = mid;
        else
            hi = mid;
    }
    *k = fabs(s->times[hi] - t) < fabs(t - s->times[lo]) ? hi : lo;
    return MQ_OK;
}

/* Whether a and b are one distribution: the same kind and parameters, and
 * for a table the same values (each process makes its own families). */
static int same_dist(const mq_dist *a, const mq_dist *b)
{
    const double *ta, *tb;
    int na = mq_dist_table(a, &ta), nb = mq_dist_table(b, &tb);
    return a->kind == b->kind && a->p1 == b->p1 && a->p2 == b->p2 && a->p3 == b->p3 &&
           a->p4 == b->p4 && na == nb && (na == 0 || memcmp(ta, tb, sizeof(double) * (size_t)na) == 0);
}

/* Why b's samples cannot stand beside a's in one study, its outputs and
 * inputs not being the same (a message into why), or 0. */
static int differ_in_shape(const mq_study *a, const mq_study *b, char *why, size_t len)
{
    if (a->design.d != b->design.d || a->nseries != b->nseries ||
        a->nscalars != b->nscalars || a->ntimes != b->ntimes)
        return snprintf(why, len, "expected %d inputs, %d series x %d times and %d scalars, "
                        "got %d, %d x %d and %d", a->design.d, a->nseries, a->ntimes,
                        a->nscalars, b->design.d, b->nseries, b->ntimes, b->nscalars);
    for (int k = 0; k < a->ntimes; k++)
        if (a->times[k] != b->times[k]) {
            char want[32], got[32]; /* every digit: the two differ */
            mq_format_number(a->times[k], want, sizeof want);
            mq_format_number(b->times[k], got, sizeof got);
            return snprintf(why, len, "time %d: expected %s, got %s", k + 1, want, got);
        }
    for (int j = 0; j < a->nseries + a->nscalars; j++)
        if (strcmp(a->names[j], b->names[j]) != 0)
            return snprintf(why, len, "output %d: expected '%s', got '%s'", j + 1, a->names[j],
                            b->names[j]);
    for (int k = 0; k < a->design.d; k++)
        if (!same_dist(&a->space.dists[k], &b->space.dists[k]) ||
            strcmp(a->space.names[k], b->space.names[k]) != 0)
            return snprintf(why, len, "input %d: expected '%s' with the same distribution, got "
                            "'%s'", k + 1, a->space.names[k], b->space.names[k]);
    size_t dd = (size_t)a->design.d * (size_t)a->design.d;
    if (!a->space.R != !b->space.R ||
        (a->space.R && memcmp(a->space.R, b->space.R, sizeof(double) * dd) != 0))
        return snprintf(why, len, "expected the inputs' correlation of the first, got %s",
                        b->space.R ? "another" : "independent inputs");
    return 0;
}

/* As differ_in_shape, and why not when either keeps moments only or when
 * other ensembles made them (their fingerprints differ). */
static int differ(const mq_study *a, const mq_study *b, char *why, size_t len)
{
    if (a->moments || b->moments)
        return snprintf(why, len, "expected studies that keep their samples, got one that "
                        "keeps moments only (store = \"moments\")");
    if (!a->fingerprint != !b->fingerprint ||
        (a->fingerprint && strcmp(a->fingerprint, b->fingerprint) != 0)) {
        char here[120], there[120];
        mq_text_first_difference(a->fingerprint ? a->fingerprint : "",
                                 b->fingerprint ? b->fingerprint : "", here, there, sizeof here);
        return snprintf(why, len, "made by another ensemble: '%s' against '%s'", here, there);
    }
    return differ_in_shape(a, b, why, len);
}

/* Give t the design name, fingerprint and provenance of s: a study made
 * of the samples of s (a join, a merge, a part of its design). */
static mq_errcode copy_origin(mq_study *t, const mq_study *s, mq_error *err)
{
    mq_study_set_design_name(t, s->design_name);
    t->provenance = s->provenance;
    return mq_study_set_fingerprint(t, s->fingerprint, err);
}

/* The shape of study a (pointing into it). */
static mq_study_shape shape_of(const mq_study *a)
{
    return (mq_study_shape){ a->ntimes, a->times, a->nseries, (const char *const *)a->names,
                             (const char *const *)a->units, a->nscalars,
                             (const char *const *)a->names + a->nseries,
                             (const char *const *)a->units + a->nseries, a->space.dists,
                             (const char *const *)a->space.names, a->space.R };
}

/* Copy sample j of from into sample i of to (done or failed; pending
 * stays pending). */
static void copy_sample(mq_study *to, int i, const mq_study *from, int j)
{
    if (from->state[j] == 1)
        mq_study_set(to, i, from->Y + (size_t)j * (size_t)from->nout);
    else if (from->state[j] < 0)
        mq_study_fail(to, i, mq_study_reason(from, j));
}

/* Whether points i of a and j of b are the same, bit for bit (any point,
 * when a keeps none). */
static int same_point(const mq_study *a, int i, const mq_study *b, int j)
{
    size_t d = (size_t)a->design.d;
    if (!a->design.xi)
        return 1;
    return memcmp(a->design.xi + (size_t)i * d, b->design.xi + (size_t)j * d,
                  sizeof(double) * d) == 0 &&
           !a->design.w == !b->design.w && (!a->design.w || a->design.w[i] == b->design.w[j]);
}

mq_study *mq_study_join(const mq_study *a, const mq_study *b, double max_bytes, mq_error *err)
{
    char why[256];
    if (a->design.w || b->design.w)
        snprintf(why, sizeof why, "expected sampling designs, got a quadrature");
    if (a->design.w || b->design.w || differ(a, b, why, sizeof why)) {
        mq_error_set(err, MQ_ERR_INVALID, "samples: the studies do not match: %s", why);
        return NULL;
    }
    int n = a->design.n + b->design.n, d = a->design.d;
    mq_design joined = { n, d, malloc(sizeof(double) * (size_t)n * (size_t)(d > 0 ? d : 1)),
                         NULL, NULL };
    if (!joined.xi) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %d samples", n);
        return NULL;
    }
    memcpy(joined.xi, a->design.xi, sizeof(double) * (size_t)a->design.n * (size_t)d);
    memcpy(joined.xi + (size_t)a->design.n * (size_t)d, b->design.xi,
           sizeof(double) * (size_t)b->design.n * (size_t)d);
    mq_study_shape shape = shape_of(a);
    mq_study *s = mq_study_new(&joined, &shape, max_bytes, err);
    free(joined.xi);
    if (!s)
        return NULL;
    const mq_study *part[2] = { a, b };
    for (int p = 0, i = 0; p < 2; p++)
        for (int j = 0; j < part[p]->design.n; j++, i++)
            copy_sample(s, i, part[p], j);
    if (copy_origin(s, a, err) != MQ_OK) {
        mq_study_free(s);
        return NULL;
    }
    return s;
}

mq_errcode mq_study_copy_samples(mq_study *to, int lo, const mq_study *part, mq_error *err)
{
    char why[256] = "";
    if (lo < 0 || lo + part->design.n > to->design.n)
        snprintf(why, sizeof why, "%d samples do not fit at %d in a design of %d",
                 part->design.n, lo + 1, to->design.n);
    else if (!differ(to, part, why, sizeof why))
        for (int j = 0; j < part->design.n && !why[0]; j++)
            if (!same_point(to, lo + j, part, j))
                snprintf(why, sizeof why, "point %d is not the design's point %d", j + 1,
                         lo + j + 1);
    if (why[0])
        return mq_error_set(err, MQ_ERR_INVALID, "samples: %s", why);
    for (int j = 0; j < part->design.n; j++)
        copy_sample(to, lo + j, part, j);
    return MQ_OK;
}

/* A study of design (pending) with the outputs, inputs and design name of
 * s, keeping samples (rows) or moments, of at most max_bytes of outputs. */
static mq_study *study_like(const mq_study *s, const mq_design *design, int rows,
                            double max_bytes, mq_error *err)
{
    if (design->d != s->design.d) {
        mq_error_set(err, MQ_ERR_INVALID, "samples: expected points of %d inputs, got %d",
                     design->d, s->design.d);
        return NULL;
    }
    mq_study_shape shape = shape_of(s);
    mq_study *t = make_study(design, &shape, rows, max_bytes, err);
    if (t && copy_origin(t, s, err) != MQ_OK) {
        mq_study_free(t);
        return NULL;
    }
    return t;
}

mq_study *mq_study_like(const mq_study *s, const mq_design *design, int samples,
                        mq_error *err)
{
    return study_like(s, design, samples, MQ_STUDY_MAX_BYTES, err);
}

mq_study *mq_study_place(const mq_study *part, const mq_design *design, int lo,
                         double max_bytes, mq_error *err)
{
    mq_study *s = study_like(part, design, 1, max_bytes, err);
    if (s && mq_study_copy_samples(s, lo, part, err) != MQ_OK) {
        mq_study_free(s);
        return NULL;
    }
    return s;
}

mq_study *mq_study_merge(const mq_study *a, const mq_study *b, double max_bytes, mq_error *err)
{
    char why[256] = "";
    int n = a->design.n;
    if (b->design.n != n || !a->design.w != !b->design.w)
        snprintf(why, sizeof why, "expected a design of %d %s, got %d %s", n,
                 a->design.w ? "nodes" : "points", b->design.n, b->design.w ? "nodes" : "points");
    else if (strcmp(a->design_name, b->design_name) != 0)
        snprintf(why, sizeof why, "expected the design '%s', got '%s'", a->design_name,
                 b->design_name);
    else if (!differ(a, b, why, sizeof why))
        for (int i = 0; i < n && !why[0]; i++)
            if (!same_point(a, i, b, i))
                snprintf(why, sizeof why, "point %d of the designs differs", i + 1);
    if (b->design.n != n || !a->design.w != !b->design.w || why[0]) {
        mq_error_set(err, MQ_ERR_INVALID, "samples: the studies are not of one design: %s", why);
        return NULL;
    }
    mq_study_shape shape = shape_of(a);
    mq_study *s = mq_study_new(&a->design, &shape, max_bytes, err);
    for (int i = 0; s && i < n; i++) {
        int both = a->state[i] == 1 && b->state[i] == 1;
        if (both && memcmp(a->Y + (size_t)i * (size_t)a->nout, b->Y + (size_t)i * (size_t)b->nout,
                           sizeof(double) * (size_t)a->nout) != 0) {
            mq_error_set(err, MQ_ERR_INVALID, "samples: sample %d is done in both with other "
                         "outputs", i + 1);
            mq_study_free(s);
            return NULL;
        }
        copy_sample(s, i, a->state[i] != 0 ? a : b, i);
    }
    if (s && copy_origin(s, a, err) != MQ_OK) {
        mq_study_free(s);
        return NULL;
    }
    return s;
}

const char *mq_study_fingerprint(const mq_study *s)
{
    return s->fingerprint;
}

mq_errcode mq_study_set_fingerprint(mq_study *s, const char *text, mq_error *err)
{
    char *copy = text ? copy_string(text) : NULL;
    if (text && !copy)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    free(s->fingerprint);
    s->fingerprint = copy;
    return MQ_OK;
}

const mq_provenance *mq_study_provenance(const mq_study *s)
{
    return &s->provenance;
}

void mq_study_set_provenance(mq_study *s, const mq_provenance *p)
{
    s->provenance = *p;
}

void mq_study_set_design_name(mq_study *s, const char *name)
{
    snprintf(s->design_name, sizeof s->design_name, "%s", name);
}

const char *mq_study_design_name(const mq_study *s)
{
    return s->design_name;
}

const double *mq_study_weights(const mq_study *s)
{
    return s->design.w;
}

int mq_study_state(const mq_study *s, int i)
{
    return s->state[i];
}

const char *mq_study_reason(const mq_study *s, int i)
{
    return s->state[i] < 0 && s->reason && s->reason[i] ? s->reason[i] : "";
}

/* How many samples are in state. */
static int count_state(const mq_study *s, int state)
{
    int n = 0;
    for (int i = 0; i < s->design.n; i++)
        n += s->state[i] == state;
    return n;
}

int mq_study_done(const mq_study *s)
{
    return count_state(s, 1);
}

int mq_study_pending(const mq_study *s)
{
    return count_state(s, 0);
}

int mq_study_column(const mq_study *s, int o, double *y)
{
    int m = 0;
    for (int i = 0; s->Y && i < s->design.n; i++)
        if (s->state[i] == 1)
            y[m++] = s->Y[(size_t)i * (size_t)s->nout + (size_t)o];
    return m;
}

double mq_study_value(const mq_study *s, int i, int o)
{
    return s->Y ? s->Y[(size_t)i * (size_t)s->nout + (size_t)o] : NAN;
}

int mq_study_none_beyond(const mq_study *s, int o, int above, double threshold)
{
    for (int i = 0; s->Y && i < s->design.n; i++)
        if (s->state[i] == 1) {
            double y = s->Y[(size_t)i * (size_t)s->nout + (size_t)o];
            if (above ? y > threshold : y < threshold)
                return 0;
        }
    return 1;
}

double *mq_study_row(mq_study *s, int i)
{
    return s->Y + (size_t)i * (size_t)s->nout;
}

const double *mq_study_rows(const mq_study *s)
{
    return s->Y;
}

void mq_study_row_done(mq_study *s, int i)
{
    s->state[i] = 1;
}

/* ---- moments ------------------------------------------------------------ */

int mq_study_keeps_samples(const mq_study *s)
{
    return s->moments == NULL;
}

mq_errcode mq_study_need_samples(const mq_study *s, const char *what, mq_error *err)
{
    if (!s->moments)
        return MQ_OK;
    return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a result that keeps its samples, got "
                        "one that keeps moments only (store = \"moments\"); run the ensemble "
                        "without it", what);
}

/* The moments of output o over the done samples among lo .. lo +
 * MQ_MOMENTS_BLOCK - 1 of s (which keeps its samples). */
static void block_moments(const mq_study *s, int o, int lo, mq_moments *out)
{
    double y[MQ_MOMENTS_BLOCK];
    int m = 0, hi = lo + MQ_MOMENTS_BLOCK < s->design.n ? lo + MQ_MOMENTS_BLOCK : s->design.n;
    for (int i = lo; i < hi; i++)
        if (s->state[i] == 1)
            y[m++] = s->Y[(size_t)i * (size_t)s->nout + (size_t)o];
    mq_moments_block(y, m, out);
}

void mq_study_moments(const mq_study *s, int o, mq_moments *out)
{
    if (s->moments) {
        *out = s->moments[o];
        return;
    }
    *out = (mq_moments){ 0, 0, 0, 0, 0, INFINITY, -INFINITY };
    for (int lo = 0; lo < s->design.n; lo += MQ_MOMENTS_BLOCK) {
        mq_moments b;
        block_moments(s, o, lo, &b);
        mq_moments_merge(out, &b);
    }
}

void mq_study_set_moments(mq_study *s, int folded, const mq_moments *m)
{
    memcpy(s->moments, m, sizeof(mq_moments) * (size_t)s->nout);
    s->folded = folded;
}

int mq_study_folded(const mq_study *s)
{
    return s->moments ? s->folded : s->design.n;
}

mq_errcode mq_study_fold(mq_study *s, int lo, const mq_study *piece, mq_error *err)
{
    char why[256] = "";
    int n = piece->design.n;
    if (!s->moments || piece->moments)
        snprintf(why, sizeof why, "expected samples folded into a study of moments");
    else if (lo != s->folded || lo % MQ_MOMENTS_BLOCK != 0 || lo + n > s->design.n ||
             (n % MQ_MOMENTS_BLOCK != 0 && lo + n != s->design.n))
        snprintf(why, sizeof why, "expected whole blocks of %d from sample %d, got %d samples "
                 "at %d", MQ_MOMENTS_BLOCK, s->folded + 1, n, lo + 1);
    else if (!differ_in_shape(s, piece, why, sizeof why))
        for (int j = 0; j < n && !why[0]; j++)
            if (!same_point(s, lo + j, piece, j))
                snprintf(why, sizeof why, "point %d is not the design's point %d", j + 1,
                         lo + j + 1);
    if (why[0])
        return mq_error_set(err, MQ_ERR_INVALID, "samples: %s", why);
    for (int b = 0; b < n; b += MQ_MOMENTS_BLOCK)
        for (int o = 0; o < s->nout; o++) {
            mq_moments m;
            block_moments(piece, o, b, &m);
            mq_moments_merge(&s->moments[o], &m);
        }
    for (int j = 0; j < n; j++) {
        if (piece->state[j] == 1)
            s->state[lo + j] = 1;
        else if (piece->state[j] < 0)
            mq_study_fail(s, lo + j, mq_study_reason(piece, j));
    }
    s->folded = lo + n;
    return MQ_OK;
}
