/*
 * lfit.c - fitting surrogates from Lua: the method (a name or a surrogate
 * model), its options apart from the host's, the fit of a study, and
 * r:refit{ method =, ... }, which fits the same runs with another method
 * or other options without simulating again.
 */
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "lcomponents.h"
#include "lfit.h"
#include "lutil.h"

model *lbind_push_method(lua_State *L, int idx, const char *fn)
{
    idx = lua_absindex(L, idx);
    model *given = luaL_testudata(L, idx, MODEL_T);
    const mq_component *c = NULL;
    if (given && given->c && given->c->kind == MQ_KIND_SURROGATE) {
        c = given->c;
    } else if (lua_type(L, idx) == LUA_TSTRING) {
        mq_error err;
        if (!(c = mq_registry_find(lbind_registry(L), MQ_KIND_SURROGATE,
                                   lbind_text(L, idx, fn, "method"), &err)))
            luaL_error(L, "%s: method: %s", fn, err.msg);
    } else {
        luaL_error(L, "%s: method: expected the name of a surrogate method or a model "
                   "uq.surrogate.<name>{...}, got %s", fn,
                   given && given->c ? mq_kind_name(given->c->kind) : luaL_typename(L, idx));
    }
    model *m = lbind_push_model(L, c, NULL, NULL, 0);
    m->label = fn; /* its options' errors name the call */
    if (given) {
        mq_params *copy = mq_params_copy(given->p);
        if (!copy)
            luaL_error(L, "%s: out of memory", fn);
        mq_params_free(m->p);
        m->p = copy;
    }
    return m;
}

const char *lbind_default_method(lua_State *L, int idx, int quadrature)
{
    if (quadrature)
        return "pce_projection";
    int classic = 0;
    if (lua_istable(L, idx)) {
        classic = lua_getfield(L, idx, "order") != LUA_TNIL;
        classic |= lua_getfield(L, idx, "truncation") != LUA_TNIL;
        lua_pop(L, 2);
    }
    return classic ? "pce_regression" : "auto";
}

/* True when key is among skip (NULL-terminated). */
static int skipped(const char *key, const char *const *skip)
{
    for (; skip && *skip; skip++)
        if (strcmp(key, *skip) == 0)
            return 1;
    return 0;
}

/* Add the names of the schema's parameters to b, comma-separated. */
static void add_names(luaL_Buffer *b, const mq_schema *s)
{
    for (int i = 0; i < s->nparams; i++) {
        if (i > 0)
            luaL_addstring(b, ", ");
        luaL_addstring(b, s->params[i].name);
    }
    if (s->nparams == 0)
        luaL_addstring(b, "none");
}

void lbind_split_options(lua_State *L, int idx, int midx, int hidx, const char *const *skip,
                         const char *fn)
{
    model *method = lua_touserdata(L, midx), *host = lua_touserdata(L, hidx);
    idx = lua_absindex(L, idx);
    lua_pushnil(L);
    while (lua_next(L, idx)) {
        if (lua_type(L, -2) != LUA_TSTRING)
            luaL_error(L, "%s: options are named by strings, got a %s key", fn,
                       luaL_typename(L, -2));
        const char *key = lbind_text(L, -2, fn, "option name");
        mq_error em, eh;
        if (skipped(key, skip)) {
            /* the caller's */
        } else if (mq_params_index(method->p, key, &em) >= 0) {
            lbind_set_named(L, midx, key, -1);
        } else if (mq_params_index(host->p, key, &eh) >= 0) {
            lbind_set_named(L, hidx, key, -1);
        } else {
            const char *hint = strstr(em.msg, "did you mean") ? strstr(em.msg, " (did")
                               : strstr(eh.msg, "did you mean") ? strstr(eh.msg, " (did")
                                                                : "";
            luaL_Buffer b;
            luaL_buffinit(L, &b);
            lua_pushfstring(L, "%s: no parameter '%s'%s (options of %s: ", fn, key, hint,
                            method->c->name);
            luaL_addvalue(&b);
            add_names(&b, mq_params_schema(method->p));
            if (mq_params_schema(host->p)->nparams > 0) {
                luaL_addstring(&b, "; of the ensemble: ");
                add_names(&b, mq_params_schema(host->p));
            }
            luaL_addstring(&b, ")");
            luaL_pushresult(&b);
            lua_error(L);
        }
        lua_pop(L, 1);
    }
}

mq_fit_plan lbind_plan(lua_State *L, const model *method, int d, const mq_germ *germs,
                       const char *fn)
{
    mq_fit_plan plan;
    mq_error err;
    if (mq_surrogate_plan(method->c, method->p, NULL, d, germs, &plan, &err) != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    return plan;
}

void lbind_warn_failures(const char *fn, const mq_study *s)
{
    int n = mq_study_samples(s), failed = n - mq_study_done(s) - mq_study_pending(s);
    for (int i = 0; failed > 0 && i < n; i++)
        if (mq_study_state(s, i) < 0) {
            fprintf(stderr, "%s: warning: %d of %d samples failed (sample %d: %s); see "
                            ":failures()\n", fn, failed, n, i + 1, mq_study_reason(s, i));
            return;
        }
}

void lbind_fit(lua_State *L, result_box *b, const model *method, const char *fn)
{
    mq_error err;
    mq_study *study = mq_result_study(b->r);
    lbind_warn_failures(fn, study);
    mq_surrogate *s = mq_surrogate_fit(method->c, method->p, study, &err);
    if (!s)
        luaL_error(L, "%s: %s", fn, err.msg);
    mq_result *r = mq_result_new(study, s, &err);
    if (!r) {
        mq_surrogate_free(s);
        luaL_error(L, "%s: %s", fn, err.msg);
    }
    mq_result_free(b->r);
    b->r = r;
    b->fit_warned = 0;
}

/* r:refit{ method =, <its options> } -> a surrogate of r's samples (of a
 * surrogate or a Monte Carlo result) fitted anew; it shares r's study.
 * The method defaults to r's own given other options, else to
 * lbind_default_method's (auto with no options at all). */
static int refit(lua_State *L)
{
    const char *fn = "refit";
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, fn);
    lbind_check_args(L, 1, 1, fn, "({ method=, options })");
    lbind_opt_table(L, 2, fn, "options");
    mq_study *study = mq_result_study(r);
    const mq_surrogate *own = mq_result_surrogate(r);
    int options = 0;
    if (lua_istable(L, 2)) {
        lua_pushnil(L);
        options = lua_next(L, 2) != 0;
        lua_settop(L, 2);
    }
    if (!lua_istable(L, 2) || lua_getfield(L, 2, "method") == LUA_TNIL)
        lua_pushstring(L, own && options ? mq_surrogate_method(own)->name
                                         : lbind_default_method(L, 2, mq_study_weights(study) != NULL));
    lbind_push_method(L, -1, fn);
    int midx = lua_gettop(L);
    model *method = lua_touserdata(L, midx);
    if (lua_istable(L, 2)) {
        static const char *const skip[] = { "method", NULL };
        /* no host options: the runs are made; an empty host model catches them */
        static const mq_schema none = { NULL, 0, NULL, 0 };
        lbind_push_model(L, NULL, &none, fn, 0);
        lbind_split_options(L, 2, midx, lua_gettop(L), skip, fn);
    }
    result_box *b = lbind_push_result(L);
    const result_box *from = lua_touserdata(L, 1);
    b->shard = from->shard; /* the same runs: a shard's alone */
    b->shards = from->shards;
    mq_error err;
    if (!(b->r = mq_result_new(study, NULL, &err)))
        return luaL_error(L, "%s: %s", fn, err.msg);
    lbind_fit(L, b, method, fn);
    lbind_push_origin(L, 1); /* the same runs: r:enrich continues them */
    lbind_set_origin(L, -2);
    return 1;
}

void lbind_fit_functions(lua_State *L)
{
    lbind_result_method(L, "refit", refit);
}
