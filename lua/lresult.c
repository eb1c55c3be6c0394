/*
 * lresult.c - the result of an ensemble as a Lua userdata: the outputs at
 * every design point (a study), read as Monte Carlo samples or through a
 * surrogate fitted to them. This file makes its type: the box, its
 * origin, its metatable (__index with the fields kind, method, status, ...,
 * __tostring, __complete, __gc), and what describes it (r:outputs,
 * r:metrics, r:times, r:inputs, r:points, r:failures). Its queries are
 * added by lstatistics.c, lsurrogate.c, lexport.c and the others.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "lresult.h"
#include "lutil.h"

mq_result *lbind_check_result(lua_State *L, int idx)
{
    result_box *b = lbind_check_self(L, idx, RESULT_T, "result");
    if (!b->r)
        lbind_closed(L, RESULT_T, "result");
    return b->r;
}

void lbind_need_samples(lua_State *L, const mq_result *r, const char *fn)
{
    mq_error err;
    if (mq_study_need_samples(mq_result_study(r), fn, &err) != MQ_OK)
        luaL_error(L, "%s", err.msg);
}

/* The pending samples of the result in b: those of its shard (all of
 * them for a whole ensemble's) into *own, the other shards' into *others. */
static void count_pending(const result_box *b, int *own, int *others)
{
    const mq_study *s = mq_result_study(b->r);
    int n = mq_study_samples(s), lo = 0, hi = n;
    *own = mq_study_pending(s);
    *others = 0;
    if (b->shards == 0)
        return;
    mq_cluster_range(n, b->shard - 1, b->shards, &lo, &hi);
    for (int i = 0; i < n; i++)
        if (mq_study_state(s, i) == 0 && (i < lo || i >= hi))
            ++*others;
    *own -= *others;
}

/* The pending samples of the result in b within its shard (all of them
 * for a whole ensemble's). */
static int own_pending(const result_box *b)
{
    int own, others;
    count_pending(b, &own, &others);
    return own;
}

/* Push the caution that the statistics of the shard result in b are its
 * samples' alone. */
static void push_shard_caution(lua_State *L, const result_box *b)
{
    const mq_study *s = mq_result_study(b->r);
    lua_pushfstring(L, "shard %d of %d (partial): the numbers are of its %d done samples alone, "
                       "not of the ensemble's %d; uq.merge of the shards' files gives the whole",
                    b->shard, b->shards, mq_study_done(s), mq_study_samples(s));
}

void lbind_note_shard(lua_State *L, int idx, const char *fn)
{
    result_box *b = lbind_check_self(L, idx, RESULT_T, "result");
    if (!b->r || b->shards == 0 || b->shard_noted)
        return;
    push_shard_caution(L, b);
    fprintf(stderr, "%s: %s\n", fn, lua_tostring(L, -1));
    lua_pop(L, 1);
    b->shard_noted = 1;
}

void lbind_query_notes(lua_State *L, int idx, query_target t, const char *fn)
{
    lbind_note_shard(L, idx, fn);
    result_box *b = lbind_check_self(L, idx, RESULT_T, "result");
    const mq_surrogate *s = b->r ? mq_result_surrogate(b->r) : NULL;
    char why[2 * MQ_ERRMSG_SIZE];
    for (int o = t.first; s && !b->fit_warned && o < t.first + t.count; o++)
        if (mq_surrogate_output_warning(s, o, why, sizeof why)) {
            fprintf(stderr, "%s: warning: %s\n", fn, why);
            b->fit_warned = 1;
        }
}

static int result_gc(lua_State *L)
{
    result_box *b = lbind_check_self(L, 1, RESULT_T, "result");
    mq_result_free(b->r);
    b->r = NULL;
    return 0;
}

result_box *lbind_push_result(lua_State *L)
{
    result_box *b = lua_newuserdatauv(L, sizeof *b, 1);
    b->r = NULL;
    b->fit_warned = 0;
    b->shard = b->shards = 0;
    b->shard_noted = 0;
    luaL_setmetatable(L, RESULT_T);
    return b;
}

void lbind_set_origin(lua_State *L, int idx)
{
    idx = lua_absindex(L, idx);
    lua_setiuservalue(L, idx, 1);
}

int lbind_push_origin(lua_State *L, int idx)
{
    return lua_getiuservalue(L, idx, 1);
}

/* Push the names of the series (which 0), scalars (1) or both (2). */
static void push_names(lua_State *L, const mq_study *s, int which)
{
    int ns = mq_study_series(s), nm = mq_study_scalars(s), n = 0;
    lua_newtable(L);
    for (int j = 0; which != 1 && j < ns; j++) {
        lua_pushstring(L, mq_study_series_name(s, j));
        lua_rawseti(L, -2, ++n);
    }
    for (int m = 0; which != 0 && m < nm; m++) {
        lua_pushstring(L, mq_study_scalar_name(s, m));
        lua_rawseti(L, -2, ++n);
    }
}

static int result_outputs(lua_State *L)
{
    lbind_check_args(L, 1, 0, "outputs", "()");
    push_names(L, mq_result_study(lbind_check_result(L, 1)), 2);
    return 1;
}

static int result_metrics(lua_State *L)
{
    lbind_check_args(L, 1, 0, "metrics", "()");
    push_names(L, mq_result_study(lbind_check_result(L, 1)), 1);
    return 1;
}

static int result_times(lua_State *L)
{
    lbind_check_args(L, 1, 0, "times", "()");
    const mq_study *s = mq_result_study(lbind_check_result(L, 1));
    int nt = mq_study_times(s);
    lua_createtable(L, nt, 0);
    for (int k = 0; k < nt; k++) {
        lua_pushnumber(L, mq_study_time(s, k));
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

static int result_inputs(lua_State *L)
{
    lbind_check_args(L, 1, 0, "inputs", "()");
    const mq_space *sp = mq_study_space(mq_result_study(lbind_check_result(L, 1)));
    int n = mq_space_dim(sp);
    lua_createtable(L, n, 0);
    for (int k = 0; k < n; k++) {
        lua_pushstring(L, mq_space_name(sp, k));
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

/* r:points() -> { {xi_1, ..., xi_d}, ... }: the germ points of the done
 * samples, in the order of r:sample. */
static int result_points(lua_State *L)
{
    lbind_check_args(L, 1, 0, "points", "()");
    lbind_need_samples(L, lbind_check_result(L, 1), "points");
    const mq_study *s = mq_result_study(lbind_check_result(L, 1));
    int d = mq_study_dim(s), m = 0;
    lua_createtable(L, mq_study_done(s), 0);
    for (int i = 0; i < mq_study_samples(s); i++) {
        if (mq_study_state(s, i) != 1)
            continue;
        const double *xi = mq_study_point(s, i);
        lua_createtable(L, d, 0);
        for (int k = 0; k < d; k++) {
            lua_pushnumber(L, xi[k]);
            lua_rawseti(L, -2, k + 1);
        }
        lua_rawseti(L, -2, ++m);
    }
    return 1;
}

/* r:failures() -> { {sample = i, reason = "..."}, ... } */
static int result_failures(lua_State *L)
{
    lbind_check_args(L, 1, 0, "failures", "()");
    const mq_study *s = mq_result_study(lbind_check_result(L, 1));
    lua_newtable(L);
    int n = 0;
    for (int i = 0; i < mq_study_samples(s); i++)
        if (mq_study_state(s, i) < 0) {
            lua_createtable(L, 0, 2);
            lua_pushinteger(L, i + 1);
            lua_setfield(L, -2, "sample");
            lua_pushstring(L, mq_study_reason(s, i));
            lua_setfield(L, -2, "reason");
            lua_rawseti(L, -2, ++n);
        }
    return 1;
}

/* The most terms of an output's expansion, or -1 (no expansion). */
static int most_terms(mq_result *r)
{
    mq_fit_summary f;
    mq_result_summary(r, 0, mq_study_outputs(mq_result_study(r)), &f);
    return mq_result_surrogate(r) ? f.terms_max : -1;
}

/* Validation errors below this are rounding: shown as "< 1e-12". */
static const double ROUNDING = 1e-12;

/* Add to b one line on the fit of the outputs of name (first .. first +
 * count - 1; a series of count times, or a scalar): what the method says
 * of it (modes, terms, degree, its own validation error, as r:loo gives
 * it: "error", whatever way the method makes it); none when it says
 * nothing. */
static void add_fit_line(luaL_Buffer *b, mq_result *r, const char *name, int first, int count,
                         int series)
{
    mq_fit_summary f;
    mq_result_summary(r, first, count, &f);
    if (f.modes == 0 && f.terms_max < 0 && isnan(f.validation))
        return;
    char line[256];
    int at = snprintf(line, sizeof line, "\n  %s:", name);
    const char *sep = " ";
    if (f.modes > 0) {
        at += snprintf(line + at, sizeof line - (size_t)at, " %d modes", f.modes);
        sep = ", ";
    }
    if (f.terms_max >= 0) {
        if (f.terms_min < f.terms_max)
            at += snprintf(line + at, sizeof line - (size_t)at, "%s%d..%d terms", sep,
                           f.terms_min, f.terms_max);
        else
            at += snprintf(line + at, sizeof line - (size_t)at, "%s%d term%s", sep, f.terms_max,
                           f.terms_max == 1 ? "" : "s");
        at += snprintf(line + at, sizeof line - (size_t)at, ", degree %d", f.degree);
        sep = ", ";
    }
    if (!isnan(f.validation) && f.validation > 0 && f.validation < ROUNDING) {
        snprintf(line + at, sizeof line - (size_t)at, "%serror < %g", sep, ROUNDING);
    } else if (!isnan(f.validation) && series) {
        const mq_study *s = mq_result_study(r);
        char time[32];
        mq_study_format_time(s, mq_study_time(s, f.worst - first), time, sizeof time);
        snprintf(line + at, sizeof line - (size_t)at, "%serror <= %.3g (t = %s)", sep,
                 f.validation, time);
    } else if (!isnan(f.validation)) {
        snprintf(line + at, sizeof line - (size_t)at, "%serror %.3g", sep, f.validation);
    }
    luaL_addstring(b, line);
}

/* What a result is: its kind and method, its samples and outputs, and for
 * a surrogate a line per output on its fit. */
static int result_tostring(lua_State *L)
{
    result_box *box = lbind_check_self(L, 1, RESULT_T, "result");
    if (!box->r) {
        lua_pushliteral(L, "result (closed)");
        return 1;
    }
    const mq_study *s = mq_result_study(box->r);
    const mq_surrogate *sur = mq_result_surrogate(box->r);
    int n = mq_study_samples(s), done = mq_study_done(s), pending, others;
    count_pending(box, &pending, &others);
    char head[160];
    if (!sur)
        snprintf(head, sizeof head, "montecarlo");
    else
        snprintf(head, sizeof head, "%s (%s)", mq_surrogate_method(sur)->ops.surrogate->family,
                 mq_surrogate_method(sur)->name);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    lua_pushfstring(L, "%s, %d samples (%s), %d inputs, %d series x %d times + %d scalars; "
                       "%d done, %d failed", head, n, mq_study_design_name(s), mq_study_dim(s),
                    mq_study_series(s), mq_study_times(s), mq_study_scalars(s), done,
                    n - done - pending - others);
    luaL_addvalue(&b);
    if (pending > 0) {
        lua_pushfstring(L, ", %d not run (interrupted)", pending);
        luaL_addvalue(&b);
    }
    if (box->shards > 0) {
        lua_pushfstring(L, ", %d in other shards; shard %d of %d (partial)", others, box->shard,
                        box->shards);
        luaL_addvalue(&b);
    }
    if (!mq_study_keeps_samples(s))
        luaL_addstring(&b, "; moments only (store = \"moments\")");
    int T = mq_study_times(s), S = mq_study_series(s);
    for (int j = 0; sur && j < S; j++)
        add_fit_line(&b, box->r, mq_study_series_name(s, j), j * T, T, 1);
    for (int j = 0; sur && j < mq_study_scalars(s); j++)
        add_fit_line(&b, box->r, mq_study_scalar_name(s, j), S * T + j, 1, 0);
    luaL_pushresult(&b);
    return 1;
}

static const luaL_Reg methods[] = {
    { "times", result_times },       { "outputs", result_outputs },
    { "metrics", result_metrics },   { "inputs", result_inputs },
    { "points", result_points },     { "failures", result_failures },
    { NULL, NULL },
};

/* Methods (upvalue 1), and the fields kind, method, status, samples, store, done,
 * nterms, cond, warning, description. */
static int result_index(lua_State *L)
{
    mq_result *r = lbind_check_result(L, 1);
    result_box *box = lua_touserdata(L, 1);
    const char *key = lbind_text(L, 2, "result", "field");
    const mq_surrogate *sur = mq_result_surrogate(r);
    const mq_study *s = mq_result_study(r);
    if (strcmp(key, "kind") == 0)
        lua_pushstring(L, sur ? mq_surrogate_method(sur)->ops.surrogate->family : "montecarlo");
    else if (strcmp(key, "method") == 0 && sur)
        lua_pushstring(L, mq_surrogate_method(sur)->name);
    else if (strcmp(key, "status") == 0)
        lua_pushstring(L, own_pending(box) > 0 ? "interrupted" : "completed");
    else if (strcmp(key, "samples") == 0)
        lua_pushinteger(L, mq_study_samples(s));
    else if (strcmp(key, "store") == 0)
        lua_pushstring(L, mq_study_keeps_samples(s) ? "samples" : "moments");
    else if (strcmp(key, "done") == 0)
        lua_pushinteger(L, mq_study_done(s));
    else if (strcmp(key, "nterms") == 0 && most_terms(r) >= 0)
        lua_pushinteger(L, most_terms(r));
    else if (strcmp(key, "cond") == 0 && sur && !isnan(mq_surrogate_report(sur)->condition))
        lua_pushnumber(L, mq_surrogate_report(sur)->condition);
    else if (strcmp(key, "warning") == 0 && sur && mq_surrogate_report(sur)->warning[0]) {
        lua_pushstring(L, mq_surrogate_report(sur)->warning);
        /* the script has the caution: no query need repeat it */
        ((result_box *)lua_touserdata(L, 1))->fit_warned = 1;
    }
    else if (strcmp(key, "warning") == 0 && !sur && mq_study_done(s) < 2)
        lua_pushfstring(L, "%d of %d samples done: %s", mq_study_done(s), mq_study_samples(s),
                        mq_study_done(s) == 0
                            ? "no statistic is defined (NaN)"
                            : "the mean is one sample's; spreads and standard errors need 2 "
                              "(NaN)");
    else if (strcmp(key, "warning") == 0 && box->shards > 0) {
        push_shard_caution(L, box);
        box->shard_noted = 1; /* the script has it */
    }
    else if (strcmp(key, "warning") == 0 && !sur && own_pending(box) > 0)
        lua_pushfstring(L, "interrupted: %d of %d samples done; the statistics are theirs",
                        mq_study_done(s), mq_study_samples(s));
    else if ((strcmp(key, "description") == 0 || strcmp(key, "precision") == 0) &&
             lbind_push_origin(L, 1) == LUA_TTABLE)
        lua_getfield(L, -1, key); /* a loaded result's, nil for the others */
    else if (strcmp(key, "method") == 0 || strcmp(key, "nterms") == 0 ||
             strcmp(key, "cond") == 0 || strcmp(key, "warning") == 0 ||
             strcmp(key, "description") == 0 || strcmp(key, "precision") == 0)
        lua_pushnil(L); /* Monte Carlo, or a surrogate without an expansion or a regression */
    else if (lua_getfield(L, lua_upvalueindex(1), key) == LUA_TNIL)
        return luaL_error(L, "result: no field or method '%s'", key);
    return 1;
}

/* __complete: fields and methods, for TAB completion. */
static int result_complete(lua_State *L)
{
    static const char *const fields[] = { "kind",  "method",  "status",  "samples",
                                          "store", "done",    "nterms",  "cond",
                                          "warning", "description", "precision", NULL };
    lbind_push_completion(L, RESULT_T, fields, NULL, 0);
    return 1;
}

void lbind_result_method(lua_State *L, const char *name, lua_CFunction fn)
{
    lbind_add_method(L, RESULT_T, name, fn);
}

void lbind_result_methods(lua_State *L, const luaL_Reg *list)
{
    for (; list->name; list++)
        lbind_add_method(L, RESULT_T, list->name, list->func);
}

void lbind_result_metatable(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__gc", result_gc }, { "__close", result_gc }, { "__tostring", result_tostring },
        { "__complete", result_complete }, { NULL, NULL },
    };
    luaL_newmetatable(L, RESULT_T);
    luaL_setfuncs(L, meta, 0);
    lbind_push_methods(L, RESULT_T, methods);
    lua_pushcclosure(L, result_index, 1);
    lua_setfield(L, -2, "__index");
    lbind_read_only(L, "result", "r:refit{...} and r:enrich{...} make new ones");
    lua_pop(L, 1);
}
