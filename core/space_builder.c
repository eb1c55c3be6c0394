/*
 * space_builder.c - the stochastic space of a study built from the places
 * its random inputs are bound to: the inputs in the order first met, one
 * per identity, named after their place by one rule, the bindings of the
 * loop's numbers to them, and their copulas' correlation assembled into
 * the space's.
 *
 * A copula is kept as its keys and its matrix until the space is made, so
 * that the order of the calls does not matter: the space takes, of each
 * copula, the submatrix of the keys that are inputs by then.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/space_builder.h"
#include "mavuq/uq.h"

typedef struct {
    const void *key;
    mq_dist dist;       /* retained */
    char *name;
    int germs_binding;  /* its first binding to a parameter of germs, or -1 */
} input;

typedef struct {
    int m;
    const void **keys;
    double *R;
} copula;

struct mq_space_builder {
    mq_loop loop;
    int has_loop;
    input *inputs;
    int ninputs, inputs_room;
    mq_binding *bindings;
    int nbindings, bindings_room;
    copula *copulas;
    int ncopulas, copulas_room;
};

/* Room in *array (of *room elements of size bytes) for `need`: MQ_OK, or
 * MQ_ERR_NOMEM with the array as it was. */
static mq_errcode make_room(void **array, int *room, int need, size_t size, mq_error *err)
{
    if (need <= *room)
        return MQ_OK;
    int grown = *room ? 2 * *room : 8;
    while (grown < need)
        grown *= 2;
    void *more = realloc(*array, size * (size_t)grown);
    if (!more)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %d random inputs", need);
    *array = more;
    *room = grown;
    return MQ_OK;
}

mq_space_builder *mq_space_builder_new(const mq_loop *loop, mq_error *err)
{
    mq_space_builder *b = calloc(1, sizeof *b);
    if (!b) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for a stochastic space");
        return NULL;
    }
    if (loop)
        b->loop = *loop;
    b->has_loop = loop != NULL;
    return b;
}

void mq_space_builder_free(mq_space_builder *b)
{
    if (!b)
        return;
    for (int k = 0; k < b->ninputs; k++) {
        mq_dist_release(&b->inputs[k].dist);
        free(b->inputs[k].name);
    }
    for (int g = 0; g < b->ncopulas; g++) {
        free(b->copulas[g].keys);
        free(b->copulas[g].R);
    }
    free(b->inputs);
    free(b->bindings);
    free(b->copulas);
    free(b);
}

/* The index of the input of key, or -1. */
static int find_input(const mq_space_builder *b, const void *key)
{
    for (int k = 0; k < b->ninputs; k++)
        if (b->inputs[k].key == key)
            return k;
    return -1;
}

/* The copula (from 0) key is in, or -1. */
static int find_copula(const mq_space_builder *b, const void *key)
{
    for (int g = 0; g < b->ncopulas; g++)
        for (int q = 0; q < b->copulas[g].m; q++)
            if (b->copulas[g].keys[q] == key)
                return g;
    return -1;
}

/* -1 with err: an input given no identity. */
static int no_key(mq_error *err)
{
    mq_error_set(err, MQ_ERR_INVALID, "key: expected an input's identity, got NULL");
    return -1;
}

/* MQ_OK when dist may be the distribution of a new input, called `called`
 * in the error. */
static mq_errcode check_new(const mq_dist *dist, const char *called, mq_error *err)
{
    mq_error inner;
    if (!dist)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: dist: expected the distribution of a new "
                            "input, got NULL", called);
    if (mq_dist_check(dist, &inner) != MQ_OK)
        return mq_error_set(err, inner.code, "%s: %s", called, inner.msg);
    return MQ_OK;
}

/* The name an input is called by: name, or for name NULL or "", `place`. */
static const char *called(const char *name, const char *place)
{
    return name && name[0] ? name : place;
}

/* Add the input of key (not one yet) of distribution dist (checked),
 * called name. Its index, or -1 with err when out of memory. */
static int add_input(mq_space_builder *b, const void *key, const mq_dist *dist,
                     const char *name, mq_error *err)
{
    if (make_room((void **)&b->inputs, &b->inputs_room, b->ninputs + 1, sizeof(input), err) !=
        MQ_OK)
        return -1;
    size_t len = strlen(name) + 1;
    char *copy = malloc(len);
    if (!copy)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the name of %s", name), -1;
    memcpy(copy, name, len);
    input *in = &b->inputs[b->ninputs];
    *in = (input){ key, *dist, copy, -1 };
    mq_dist_retain(&in->dist);
    return b->ninputs++;
}

int mq_space_builder_input(mq_space_builder *b, const void *key, const mq_dist *dist,
                           const char *name, mq_error *err)
{
    if (!key)
        return no_key(err);
    int k = find_input(b, key);
    if (k >= 0)
        return k;
    char numbered[24];
    snprintf(numbered, sizeof numbered, "x%d", b->ninputs + 1);
    const char *as = called(name, numbered);
    return check_new(dist, as, err) == MQ_OK ? add_input(b, key, dist, as, err) : -1;
}

/* ---- places ------------------------------------------------------------- */

/* The parameters of part `part` of b's loop, or NULL when it has none. */
static const mq_params *part_params(const mq_space_builder *b, int part)
{
    const mq_loop *loop = &b->loop;
    int j = part - MQ_PART_DISTURBANCE;
    if (part == MQ_PART_MISSION)
        return loop->mission ? mq_mission_params(loop->mission) : NULL;
    if (part == MQ_PART_SENSOR)
        return loop->sensor ? loop->sensor_params : NULL;
    return part == MQ_PART_PLANT        ? loop->plant_params
           : part == MQ_PART_CONTROLLER ? loop->controller_params
           : j >= 0 && j < loop->ndisturbances ? loop->disturbance_params[j]
                                               : NULL;
}

/* What the numbers of part `part` (one of b's loop) are called after: its
 * component's name or "mission", and the prefix "disturbance[j]." of a
 * disturbance when the loop sums another of the same component. */
static const char *part_name(const mq_space_builder *b, int part, char *prefix, size_t len)
{
    const mq_loop *loop = &b->loop;
    int j = part - MQ_PART_DISTURBANCE;
    prefix[0] = 0;
    if (part == MQ_PART_PLANT)
        return loop->plant->name;
    if (part == MQ_PART_CONTROLLER)
        return loop->controller->name;
    if (part == MQ_PART_MISSION)
        return "mission";
    if (part == MQ_PART_SENSOR)
        return loop->sensor->name;
    for (int other = 0; other < loop->ndisturbances; other++)
        if (loop->disturbance[other] == loop->disturbance[j] &&
            loop->disturbance_params[other] != loop->disturbance_params[j])
            snprintf(prefix, len, "disturbance[%d].", j + 1);
    return loop->disturbance[j]->name;
}

/* The name of the place of binding bd (one of b's loop) into buf. */
static void place_name(const mq_space_builder *b, const mq_binding *bd, char *buf, size_t len)
{
    char prefix[32];
    const char *who = part_name(b, bd->part, prefix, sizeof prefix);
    const mq_param *ps = &mq_params_schema(part_params(b, bd->part))->params[bd->param];
    char index[48] = "";
    if (ps->type == MQ_TABLE && ps->size > 1)
        snprintf(index, sizeof index, "[%d][%d]", bd->element / ps->size + 1,
                 bd->element % ps->size + 1);
    else if (ps->type == MQ_VECTOR || ps->type == MQ_TABLE)
        snprintf(index, sizeof index, "[%d]", bd->element + 1);
    snprintf(buf, len, "%s%s.%s%s", prefix, who, ps->name, index);
}

/* MQ_OK when the binding bd names a number of b's loop. */
static mq_errcode check_place(const mq_space_builder *b, const mq_binding *bd, mq_error *err)
{
    if (!b->has_loop)
        return mq_error_set(err, MQ_ERR_INVALID, "part: expected a builder of a loop's inputs "
                            "(mq_space_builder_new of a loop), got one of inputs of no place");
    const mq_params *p = bd->part >= 0 && bd->part < MQ_PARTS ? part_params(b, bd->part) : NULL;
    if (!p)
        return mq_error_set(err, MQ_ERR_INVALID, "part: expected a part of the loop, got part "
                            "%d, which it has not", bd->part);
    const mq_schema *schema = mq_params_schema(p);
    if (bd->param < 0 || bd->param >= schema->nparams)
        return mq_error_set(err, MQ_ERR_INVALID, "param: expected a parameter of part %d, 0 to "
                            "%d, got %d", bd->part, schema->nparams - 1, bd->param);
    int n = mq_params_get(p, bd->param).n;
    if (bd->element < 0 || bd->element >= n)
        return mq_error_set(err, MQ_ERR_INVALID, "element: expected an element of parameter "
                            "'%s' of part %d, 0 to %d, got %d", schema->params[bd->param].name,
                            bd->part, n - 1, bd->element);
    return MQ_OK;
}

/* "normal(0, 2)", "0.2 + 0.1 * normal(0, 1)": offset + scale X, X of
 * distribution dist, into buf. */
static void describe(const mq_dist *dist, double scale, double offset, char *buf, size_t len)
{
    char a[32], s[32], p1[32], p2[32], affine[80] = "", law[96];
    mq_format_number(offset, a, sizeof a);
    mq_format_number(scale, s, sizeof s);
    if (offset != 0 || scale != 1)
        snprintf(affine, sizeof affine, "%s%s%s%s", offset != 0 ? a : "",
                 offset != 0 ? " + " : "", scale != 1 ? s : "", scale != 1 ? " * " : "");
    mq_format_number(dist->p1, p1, sizeof p1);
    mq_format_number(dist->p2, p2, sizeof p2);
    const char *kind = mq_dist_kind_name(dist->kind);
    if (kind && dist->kind <= MQ_DIST_LOGNORMAL)
        snprintf(law, sizeof law, "%s(%s, %s)", kind, p1, p2);
    else
        snprintf(law, sizeof law, "a %s distribution", kind ? kind : "unknown");
    snprintf(buf, len, "%s%s", affine, law);
}

int mq_space_builder_bind(mq_space_builder *b, const void *key, const mq_dist *dist,
                          const char *name, int part, int param, int element, double scale,
                          double offset, mq_error *err)
{
    mq_binding bd = { part, param, element, -1, scale, offset };
    if (check_place(b, &bd, err) != MQ_OK)
        return -1;
    if (!key)
        return no_key(err);
    char place[256];
    place_name(b, &bd, place, sizeof place);
    int k = find_input(b, key);
    if (k < 0 && check_new(dist, called(name, place), err) != MQ_OK)
        return -1;
    const mq_dist *x = k >= 0 ? &b->inputs[k].dist : dist;
    double unit = scale == 0 ? 1 : scale;
    int germs = (mq_params_schema(part_params(b, part))->params[param].flags & MQ_GERMS) != 0;
    if (germs && (x->kind != MQ_DIST_NORMAL || x->p1 != 0 || x->p2 != 1 || unit != 1 ||
                  offset != 0)) {
        char what[192];
        describe(x, unit, offset, what, sizeof what);
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a standard-normal germ, "
                            "normal(0, 1) itself, got %s", place, what), -1;
    }
    if (germs && find_copula(b, key) >= 0)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected independent standard-normal "
                            "germs, got one in a copula (copula %d)", place,
                            find_copula(b, key) + 1), -1;
    if (make_room((void **)&b->bindings, &b->bindings_room, b->nbindings + 1, sizeof bd, err) !=
        MQ_OK)
        return -1;
    if (k < 0 && (k = add_input(b, key, dist, called(name, place), err)) < 0)
        return -1;
    if (germs && b->inputs[k].germs_binding < 0)
        b->inputs[k].germs_binding = b->nbindings;
    bd.input = k;
    b->bindings[b->nbindings++] = bd;
    return k;
}

/* ---- copulas ------------------------------------------------------------ */

/* MQ_OK when copula g (from 0) of b may take the m keys: each given once,
 * none in another copula nor bound to a parameter of germs. */
static mq_errcode check_keys(const mq_space_builder *b, int g, int m, const void *const *keys,
                             mq_error *err)
{
    for (int q = 0; q < m; q++) {
        if (!keys[q])
            return mq_error_set(err, MQ_ERR_INVALID, "copula %d: keys[%d]: expected an input's "
                                "identity, got NULL", g + 1, q + 1);
        for (int p = 0; p < q; p++)
            if (keys[p] == keys[q])
                return mq_error_set(err, MQ_ERR_INVALID, "copula %d: keys[%d]: expected "
                                    "another input than keys[%d], got the same", g + 1, q + 1,
                                    p + 1);
        int k = find_input(b, keys[q]), other = find_copula(b, keys[q]);
        const char *name = k >= 0 ? b->inputs[k].name : "not an input yet";
        if (other >= 0)
            return mq_error_set(err, MQ_ERR_INVALID, "copula %d: keys[%d] (%s): expected an "
                                "input of no other copula, got one of copula %d: an input is "
                                "in one copula", g + 1, q + 1, name, other + 1);
        if (k >= 0 && b->inputs[k].germs_binding >= 0) {
            char place[256];
            place_name(b, &b->bindings[b->inputs[k].germs_binding], place, sizeof place);
            return mq_error_set(err, MQ_ERR_INVALID, "copula %d: keys[%d] (%s): expected an "
                                "input of no parameter of germs, got the standard-normal germ "
                                "of %s, which stays independent", g + 1, q + 1, name, place);
        }
    }
    return MQ_OK;
}

mq_errcode mq_space_builder_correlate(mq_space_builder *b, int m, const void *const *keys,
                                      const double *R, mq_error *err)
{
    int g = b->ncopulas;
    if (m < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "copula %d: m: expected at least 1 input, got "
                            "%d", g + 1, m);
    if (!keys || !R)
        return mq_error_set(err, MQ_ERR_INVALID, "copula %d: %s: expected an array, got NULL",
                            g + 1, keys ? "R" : "keys");
    mq_error inner;
    mq_errcode rc = check_keys(b, g, m, keys, err);
    if (rc == MQ_OK && (rc = mq_correlation_factor(R, m, NULL, &inner)) != MQ_OK)
        return mq_error_set(err, rc, "copula %d: %s", g + 1, inner.msg);
    if (rc == MQ_OK)
        rc = make_room((void **)&b->copulas, &b->copulas_room, g + 1, sizeof(copula), err);
    if (rc != MQ_OK)
        return rc;
    copula c = { m, malloc(sizeof(void *) * (size_t)m),
                 malloc(sizeof(double) * (size_t)m * (size_t)m) };
    if (!c.keys || !c.R) {
        free(c.keys);
        free(c.R);
        return mq_error_set(err, MQ_ERR_NOMEM, "copula %d: out of memory for %d inputs", g + 1,
                            m);
    }
    memcpy(c.keys, keys, sizeof(void *) * (size_t)m);
    memcpy(c.R, R, sizeof(double) * (size_t)m * (size_t)m);
    b->copulas[b->ncopulas++] = c;
    return MQ_OK;
}

/* The correlation of b's d inputs from their copulas into R (d x d): the
 * identity, with each copula's correlations between inputs of the space;
 * where has room for the inputs of the largest copula. */
static void assemble(const mq_space_builder *b, double *R, int *where)
{
    size_t d = (size_t)b->ninputs;
    for (size_t i = 0; i < d * d; i++)
        R[i] = i % (d + 1) == 0;
    for (int g = 0; g < b->ncopulas; g++) {
        const copula *c = &b->copulas[g];
        for (int q = 0; q < c->m; q++)
            where[q] = find_input(b, c->keys[q]);
        for (int p = 0; p < c->m; p++)
            for (int q = 0; q < c->m; q++)
                if (q != p && where[p] >= 0 && where[q] >= 0)
                    R[(size_t)where[p] * d + (size_t)where[q]] =
                        c->R[(size_t)p * (size_t)c->m + (size_t)q];
    }
}

mq_space *mq_space_builder_finish(const mq_space_builder *b, mq_binding **bindings,
                                  int *nbindings, mq_error *err)
{
    int d = b->ninputs, room = d > 0 ? d : 1, largest = 1;
    for (int g = 0; g < b->ncopulas; g++)
        largest = b->copulas[g].m > largest ? b->copulas[g].m : largest;
    mq_dist *dists = malloc(sizeof(mq_dist) * (size_t)room);
    const char **names = malloc(sizeof(char *) * (size_t)room);
    double *R = b->ncopulas ? malloc(sizeof(double) * (size_t)room * (size_t)room) : NULL;
    int *where = malloc(sizeof(int) * (size_t)largest);
    mq_binding *copy = bindings ? malloc(sizeof(mq_binding) * (size_t)(b->nbindings + 1)) : NULL;
    mq_space *space = NULL;
    if (!dists || !names || (b->ncopulas && !R) || !where || (bindings && !copy)) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %d random inputs", d);
    } else {
        for (int k = 0; k < d; k++) {
            dists[k] = b->inputs[k].dist;
            names[k] = b->inputs[k].name;
        }
        if (R)
            assemble(b, R, where);
        space = mq_space_new(d, dists, names, R, err);
    }
    free(dists);
    free(names);
    free(R);
    free(where);
    if (space && bindings) {
        if (b->nbindings > 0)
            memcpy(copy, b->bindings, sizeof(mq_binding) * (size_t)b->nbindings);
        *bindings = copy;
        *nbindings = b->nbindings;
    } else {
        free(copy);
    }
    return space;
}
