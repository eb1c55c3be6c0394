/*
 * params.c - parameter sets: defaults from a schema, validation of every
 * value against its spec (type, count, range), presets, "did you mean".
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/mavuq.h"
#include "schema.h"
#include "suggest.h"

struct mq_params {
    const mq_schema *schema;
    double **data;          /* per parameter: its numbers */
    int *count;             /* per parameter: how many */
    unsigned char *given;   /* per parameter: set since creation */
    mq_value *values;       /* per parameter: view of data/count */
};


/* The most elements of a vector parameter (or columns of a table), and
 * the most parameters or presets of a schema: a descriptor asking for more
 * is malformed, refused at load before anything is allocated for it. */
enum { MAX_SIZE = 1024, MAX_PARAMS = 256 };
/* ---- describing specs in messages ------------------------------------ */

void mq_param_expectation(const mq_param *s, char *buf, size_t len)
{
    int whole = s->type == MQ_INTEGER || s->type == MQ_CHOICE;
    const char *what = whole ? "a whole number" : "a number";
    int lo = isfinite(s->min), hi = isfinite(s->max);
    const char *unit = s->unit[0] ? " " : "";
    char min[32], max[32]; /* exact: a limit of 2^53 reads 9007199254740992, not 9.0072e+15 */
    mq_format_number(s->min, min, sizeof min);
    mq_format_number(s->max, max, sizeof max);
    if (lo && hi)
        snprintf(buf, len, "%s in %c%s, %s%c%s%s", what, s->flags & MQ_MIN_OPEN ? '(' : '[', min,
                 max, s->flags & MQ_MAX_OPEN ? ')' : ']', unit, s->unit);
    else if (lo)
        snprintf(buf, len, "%s %s %s%s%s", what, s->flags & MQ_MIN_OPEN ? ">" : ">=", min, unit,
                 s->unit);
    else if (hi)
        snprintf(buf, len, "%s %s %s%s%s", what, s->flags & MQ_MAX_OPEN ? "<" : "<=", max, unit,
                 s->unit);
    else
        snprintf(buf, len, "a finite %s%s%s", whole ? "whole number" : "number", unit, s->unit);
}

/* MQ_OK when x is acceptable as one number of spec s; else an error naming
 * field (with the element index when elem > 0). */
static mq_errcode check_number(const mq_param *s, int elem, double x, mq_error *err)
{
    int ok = isfinite(x);
    if (ok && (x < s->min || x > s->max))
        ok = 0;
    if (ok && ((s->flags & MQ_MIN_OPEN) && x == s->min))
        ok = 0;
    if (ok && ((s->flags & MQ_MAX_OPEN) && x == s->max))
        ok = 0;
    if (ok && (s->type == MQ_INTEGER || s->type == MQ_CHOICE) && x != floor(x))
        ok = 0;
    if (ok)
        return MQ_OK;
    char expect[160], field[96];
    mq_param_expectation(s, expect, sizeof expect);
    if (elem > 0 && s->type == MQ_TABLE && s->size > 1)
        snprintf(field, sizeof field, "%s[%d][%d]", s->name, (elem - 1) / s->size + 1,
                 (elem - 1) % s->size + 1);
    else if (elem > 0)
        snprintf(field, sizeof field, "%s[%d]", s->name, elem);
    else
        snprintf(field, sizeof field, "%s", s->name);
    if (isnan(x))
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected %s, got nan", field, expect);
    char given[32];
    mq_format_number(x, given, sizeof given);
    return mq_error_set(err, MQ_ERR_INVALID, "%s: expected %s, got %s", field, expect, given);
}

/* ---- choices --------------------------------------------------------- */

/* Number of names in a '|'-separated list. */
static int choice_count(const char *choices)
{
    int n = 1;
    for (const char *c = choices; *c; c++)
        n += *c == '|';
    return n;
}

/* Copies the i-th name of a '|'-separated list into buf. */
void mq_choice_name(const char *choices, int i, char *buf, size_t len)
{
    const char *c = choices;
    for (; i > 0 && *c; c++)
        i -= *c == '|';
    size_t n = strcspn(c, "|");
    if (n >= len)
        n = len - 1;
    memcpy(buf, c, n);
    buf[n] = '\0';
}

/* A '|'-separated list as suggestion candidates, one name at a time. */
typedef struct {
    const char *choices;
    char buf[64];
} choice_list;

static const char *choice_at(const void *list, int i)
{
    choice_list *cl = (choice_list *)list;
    mq_choice_name(cl->choices, i, cl->buf, sizeof cl->buf);
    return cl->buf;
}

/* Index of name among choices, or -1. */
static int choice_index(const char *choices, const char *name)
{
    char buf[64];
    int n = choice_count(choices);
    for (int i = 0; i < n; i++) {
        mq_choice_name(choices, i, buf, sizeof buf);
        if (strcmp(buf, name) == 0)
            return i;
    }
    return -1;
}

/* ---- checking a whole value ------------------------------------------ */

/* MQ_OK when the n numbers v are a valid value of spec s. */
static mq_errcode check_value(const mq_param *s, const double *v, int n, mq_error *err)
{
    switch (s->type) {
    case MQ_NUMBER:
    case MQ_INTEGER:
    case MQ_CHOICE:
        if (n != 1)
            return mq_error_set(err, MQ_ERR_INVALID, "%s: expected one number, got %d",
                                s->name, n);
        break;
    case MQ_VECTOR:
        if (n != s->size)
            return mq_error_set(err, MQ_ERR_INVALID, "%s: expected %d numbers, got %d",
                                s->name, s->size, n);
        break;
    case MQ_TABLE:
        if (n % s->size != 0)
            return mq_error_set(err, MQ_ERR_INVALID,
                                "%s: expected rows of %d numbers, got %d numbers in all",
                                s->name, s->size, n);
        break;
    }
    if (s->type == MQ_CHOICE) {
        int k = choice_count(s->choices);
        if (v[0] >= 0 && v[0] < k && v[0] == floor(v[0]))
            return MQ_OK;
        char given[32];
        mq_format_number(v[0], given, sizeof given);
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a choice index in [0, %d), got %s",
                            s->name, k, given);
    }
    for (int i = 0; i < n; i++) {
        int elem = s->type == MQ_VECTOR || s->type == MQ_TABLE ? i + 1 : 0;
        if (check_number(s, elem, v[i], err) != MQ_OK)
            return err ? err->code : MQ_ERR_INVALID;
    }
    return MQ_OK;
}

/* ---- parameter sets -------------------------------------------------- */

/* Replace parameter i's numbers by a copy of v (n numbers); no checks. */
static mq_errcode store(mq_params *p, int i, const double *v, int n)
{
    double *copy = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
    if (!copy)
        return MQ_ERR_NOMEM;
    if (n > 0)
        memcpy(copy, v, sizeof(double) * (size_t)n);
    free(p->data[i]);
    p->data[i] = copy;
    p->count[i] = n;
    p->values[i].v = copy;
    p->values[i].n = n;
    return MQ_OK;
}

/* Store the default of parameter i (NaNs for a required one). */
static mq_errcode store_default(mq_params *p, int i)
{
    const mq_param *s = &p->schema->params[i];
    if (s->type == MQ_TABLE)
        return store(p, i, s->defs, s->ndefs);
    int n = s->type == MQ_VECTOR ? s->size : 1;
    double *v = malloc(sizeof(double) * (size_t)n);
    if (!v)
        return MQ_ERR_NOMEM;
    for (int k = 0; k < n; k++)
        v[k] = s->flags & MQ_REQUIRED            ? NAN
               : s->type == MQ_VECTOR && s->defs ? s->defs[k]
                                                 : s->def;
    mq_errcode rc = store(p, i, v, n);
    free(v);
    return rc;
}

/* A parameter set with room for every parameter, nothing stored yet. */
static mq_params *alloc_params(const mq_schema *schema)
{
    mq_params *p = calloc(1, sizeof *p);
    if (!p)
        return NULL;
    size_t n = (size_t)(schema->nparams > 0 ? schema->nparams : 1);
    p->schema = schema;
    p->data = calloc(n, sizeof *p->data);
    p->count = calloc(n, sizeof *p->count);
    p->given = calloc(n, sizeof *p->given);
    p->values = calloc(n, sizeof *p->values);
    if (!p->data || !p->count || !p->given || !p->values) {
        mq_params_free(p);
        return NULL;
    }
    return p;
}

mq_params *mq_params_new(const mq_schema *schema)
{
    mq_params *p = alloc_params(schema);
    if (!p)
        return NULL;
    for (int i = 0; i < schema->nparams; i++)
        if (store_default(p, i) != MQ_OK) {
            mq_params_free(p);
            return NULL;
        }
    return p;
}

mq_params *mq_params_copy(const mq_params *src)
{
    mq_params *p = alloc_params(src->schema);
    if (!p)
        return NULL;
    for (int i = 0; i < src->schema->nparams; i++) {
        if (store(p, i, src->data[i], src->count[i]) != MQ_OK) {
            mq_params_free(p);
            return NULL;
        }
        p->given[i] = src->given[i];
    }
    return p;
}

void mq_params_free(mq_params *p)
{
    if (!p)
        return;
    if (p->data)
        for (int i = 0; i < p->schema->nparams; i++)
            free(p->data[i]);
    free(p->data);
    free(p->count);
    free(p->given);
    free(p->values);
    free(p);
}

const mq_schema *mq_params_schema(const mq_params *p)
{
    return p->schema;
}

static const char *param_at(const void *list, int i)
{
    return ((const mq_schema *)list)->params[i].name;
}

int mq_params_index(const mq_params *p, const char *name, mq_error *err)
{
    for (int i = 0; i < p->schema->nparams; i++)
        if (strcmp(p->schema->params[i].name, name) == 0)
            return i;
    char hint[96];
    mq_suggest_phrase(hint, sizeof hint, name, param_at, p->schema, p->schema->nparams);
    mq_error_set(err, MQ_ERR_NOTFOUND, "no parameter '%s'%s", name, hint);
    return -1;
}

mq_errcode mq_params_set(mq_params *p, int i, const double *v, int n, mq_error *err)
{
    if (i < 0 || i >= p->schema->nparams)
        return mq_error_set(err, MQ_ERR_NOTFOUND, "no parameter number %d", i);
    mq_errcode rc = check_value(&p->schema->params[i], v, n, err);
    if (rc != MQ_OK)
        return rc;
    if (store(p, i, v, n) != MQ_OK)
        return mq_error_set(err, MQ_ERR_NOMEM, "%s: out of memory", p->schema->params[i].name);
    p->given[i] = 1;
    return MQ_OK;
}

mq_errcode mq_params_set_choice(mq_params *p, int i, const char *choice, mq_error *err)
{
    if (i < 0 || i >= p->schema->nparams)
        return mq_error_set(err, MQ_ERR_NOTFOUND, "no parameter number %d", i);
    const mq_param *s = &p->schema->params[i];
    if (s->type != MQ_CHOICE)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a number, got '%s'", s->name,
                            choice);
    int k = choice_index(s->choices, choice);
    if (k < 0) {
        choice_list cl = { s->choices, "" };
        char hint[96], names[256] = "", buf[64];
        int n = choice_count(s->choices);
        for (int j = 0; j < n; j++) {
            mq_choice_name(s->choices, j, buf, sizeof buf);
            size_t used = strlen(names);
            snprintf(names + used, sizeof names - used, "%s'%s'", j ? ", " : "", buf);
        }
        mq_suggest_phrase(hint, sizeof hint, choice, choice_at, &cl, n);
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected one of %s, got '%s'%s", s->name,
                            names, choice, hint);
    }
    double x = k;
    return mq_params_set(p, i, &x, 1, err);
}

static const char *preset_at(const void *list, int i)
{
    return ((const mq_schema *)list)->presets[i].name;
}

mq_errcode mq_params_apply_preset(mq_params *p, const char *name, mq_error *err)
{
    const mq_schema *sc = p->schema;
    for (int k = 0; k < sc->npresets; k++) {
        const mq_preset *pr = &sc->presets[k];
        if (strcmp(pr->name, name) != 0)
            continue;
        for (int j = 0; j < pr->nvalues; j++) {
            int i = mq_params_index(p, pr->values[j].param, err);
            if (i < 0 || mq_params_set(p, i, pr->values[j].v, pr->values[j].n, err) != MQ_OK)
                return err ? err->code : MQ_ERR_INVALID;
        }
        return MQ_OK;
    }
    char hint[96];
    mq_suggest_phrase(hint, sizeof hint, name, preset_at, sc, sc->npresets);
    if (sc->npresets == 0)
        return mq_error_set(err, MQ_ERR_NOTFOUND, "preset: expected no preset (none exist), got '%s'",
                            name);
    return mq_error_set(err, MQ_ERR_NOTFOUND, "preset: no preset '%s'%s", name, hint);
}

mq_value mq_params_get(const mq_params *p, int i)
{
    return p->values[i];
}

const mq_value *mq_params_values(const mq_params *p)
{
    return p->values;
}

mq_errcode mq_params_check_complete(const mq_params *p, mq_error *err)
{
    for (int i = 0; i < p->schema->nparams; i++) {
        const mq_param *s = &p->schema->params[i];
        if ((s->flags & MQ_REQUIRED) && !p->given[i])
            return mq_error_set(err, MQ_ERR_INVALID, "%s: required (%s), not given", s->name,
                                s->doc);
    }
    return MQ_OK;
}

/* ---- validating a schema --------------------------------------------- */

int mq_is_identifier(const char *s)
{
    if (!s || !(isalpha((unsigned char)*s) || *s == '_'))
        return 0;
    for (; *s; s++)
        if (!(isalnum((unsigned char)*s) || *s == '_'))
            return 0;
    return 1;
}

/* MQ_OK when spec s is well-formed and its default is valid. */
static mq_errcode validate_param(const mq_param *s, mq_error *err)
{
    if (!mq_is_identifier(s->name))
        return mq_error_set(err, MQ_ERR_PLUGIN, "parameter name '%s' is not an identifier",
                            s->name ? s->name : "(null)");
    if (!s->doc || !s->unit)
        return mq_error_set(err, MQ_ERR_PLUGIN, "parameter '%s' has no %s", s->name,
                            s->doc ? "unit (use \"\" for none)" : "doc line");
    if ((unsigned)s->type > MQ_CHOICE)
        return mq_error_set(err, MQ_ERR_PLUGIN, "parameter '%s' has an unknown type %d", s->name,
                            (int)s->type);
    if ((s->type == MQ_VECTOR || s->type == MQ_TABLE) && (s->size < 1 || s->size > MAX_SIZE))
        return mq_error_set(err, MQ_ERR_PLUGIN, "parameter '%s' has size %d, expected 1 to %d",
                            s->name, s->size, MAX_SIZE);
    if (s->type == MQ_TABLE && (s->ndefs < 0 || s->ndefs > MAX_SIZE * s->size))
        return mq_error_set(err, MQ_ERR_PLUGIN, "parameter '%s' has %d default numbers, "
                            "expected 0 to %d", s->name, s->ndefs, MAX_SIZE * s->size);
    if (s->type == MQ_CHOICE && (!s->choices || !s->choices[0]))
        return mq_error_set(err, MQ_ERR_PLUGIN, "choice parameter '%s' lists no choices", s->name);
    if (!(s->min <= s->max))
        return mq_error_set(err, MQ_ERR_PLUGIN, "parameter '%s' has an empty range", s->name);
    if (s->flags & MQ_REQUIRED)
        return MQ_OK;
    mq_error inner;
    mq_errcode rc;
    if (s->type == MQ_TABLE)
        rc = s->ndefs > 0 && !s->defs ? MQ_ERR_INVALID : check_value(s, s->defs, s->ndefs, &inner);
    else if (s->type == MQ_VECTOR && s->defs)
        rc = check_value(s, s->defs, s->size, &inner);
    else
        rc = check_number(s, 0, s->def, &inner);
    if (rc != MQ_OK)
        return mq_error_set(err, MQ_ERR_PLUGIN, "bad default of parameter '%s': %s", s->name,
                            rc == MQ_ERR_INVALID && s->type == MQ_TABLE && !s->defs ? "no rows"
                                                                                    : inner.msg);
    return MQ_OK;
}

mq_errcode mq_schema_validate(const mq_schema *schema, mq_error *err)
{
    if (schema->nparams < 0 || (schema->nparams > 0 && !schema->params))
        return mq_error_set(err, MQ_ERR_PLUGIN, "the schema lists no parameter array");
    if (schema->nparams > MAX_PARAMS || schema->npresets > MAX_PARAMS)
        return mq_error_set(err, MQ_ERR_PLUGIN, "the schema lists %d parameters and %d presets, "
                            "expected at most %d of each", schema->nparams, schema->npresets,
                            MAX_PARAMS);
    for (int i = 0; i < schema->nparams; i++) {
        mq_errcode rc = validate_param(&schema->params[i], err);
        if (rc != MQ_OK)
            return rc;
        for (int j = 0; j < i; j++)
            if (strcmp(schema->params[i].name, schema->params[j].name) == 0)
                return mq_error_set(err, MQ_ERR_PLUGIN, "parameter '%s' is listed twice",
                                    schema->params[i].name);
    }
    if (schema->npresets < 0 || (schema->npresets > 0 && !schema->presets))
        return mq_error_set(err, MQ_ERR_PLUGIN, "the schema lists no preset array");
    mq_params *p = mq_params_new(schema);
    if (!p)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    mq_errcode rc = MQ_OK;
    for (int k = 0; k < schema->npresets && rc == MQ_OK; k++) {
        mq_error inner;
        if (!mq_is_identifier(schema->presets[k].name))
            rc = mq_error_set(err, MQ_ERR_PLUGIN, "preset name is not an identifier");
        else if (mq_params_apply_preset(p, schema->presets[k].name, &inner) != MQ_OK)
            rc = mq_error_set(err, MQ_ERR_PLUGIN, "preset '%s': %s", schema->presets[k].name,
                              inner.msg);
    }
    mq_params_free(p);
    return rc;
}
