/*
 * lsurrogate.c - what only a result's surrogate answers: r:eval at any
 * point of the inputs, r:sobol (first-order, total, second-order and
 * grouped indices, with a bootstrap interval), r:coefficients and r:terms
 * of a polynomial expansion, and r:loo, its validation error. A Monte
 * Carlo result refuses them.
 */
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "lquery.h"
#include "lresult.h"
#include "lsurrogate.h"
#include "lutil.h"

/* The surrogate of the result at 1, or an error: fn needs one. */
static mq_surrogate *need_surrogate(lua_State *L, const mq_result *r, const char *fn)
{
    mq_surrogate *s = mq_result_surrogate(r);
    if (!s)
        luaL_error(L, "%s: a Monte Carlo result has no surrogate (use a PCE result)", fn);
    return s;
}

static mq_errcode validation_of(mq_result *r, int o, double *v, double *se, mq_error *err)
{
    (void)se, (void)err;
    *v = mq_surrogate_validation(mq_result_surrogate(r), o);
    return MQ_OK;
}

/* r:loo(name [, t]): the surrogate's validation error */
static int result_loo(lua_State *L)
{
    mq_result *r = lbind_check_result(L, 1);
    need_surrogate(L, r, "loo");
    query_target t = lbind_get_target(L, r, "loo");
    lbind_push_statistic(L, r, t, validation_of, 0, "loo");
    return 1;
}

/* Push { a = { b = S_ab, ... }, ... } (symmetric; arrays over time for a
 * series), the expansion's second-order indices, or nil without one. */
static void push_second_order(lua_State *L, mq_surrogate *sur, query_target t,
                              const mq_space *sp, int d)
{
    double *S2 = lua_newuserdatauv(L, sizeof(double) * (size_t)d * (size_t)(d > 0 ? d : 1), 0);
    if (d < 2 || mq_surrogate_sobol2(sur, t.first, S2) != 0) {
        lua_pop(L, 1);
        lua_pushnil(L);
        return;
    }
    lua_newtable(L);
    int top = lua_gettop(L);
    for (int k = 0; k < t.count; k++) {
        mq_surrogate_sobol2(sur, t.first + k, S2);
        for (int a = 0; a < d; a++)
            for (int b = 0; b < d; b++) {
                if (a == b)
                    continue;
                if (lua_getfield(L, top, mq_space_name(sp, a)) == LUA_TNIL) {
                    lua_pop(L, 1);
                    lua_newtable(L);
                    lua_pushvalue(L, -1);
                    lua_setfield(L, top, mq_space_name(sp, a));
                }
                double v = S2[(size_t)a * (size_t)d + (size_t)b];
                if (!t.series) {
                    lua_pushnumber(L, v);
                    lua_setfield(L, -2, mq_space_name(sp, b));
                } else {
                    if (lua_getfield(L, -1, mq_space_name(sp, b)) == LUA_TNIL) {
                        lua_pop(L, 1);
                        lua_createtable(L, t.count, 0);
                        lua_pushvalue(L, -1);
                        lua_setfield(L, -3, mq_space_name(sp, b));
                    }
                    lua_pushnumber(L, v);
                    lua_rawseti(L, -2, k + 1);
                    lua_pop(L, 1);
                }
                lua_pop(L, 1);
            }
    }
    lua_remove(L, top - 1); /* the work space */
}

/* Push { { inputs = { names }, closed =, total = }, ... }: the indices of
 * each group of inputs correlated together (arrays over time for a
 * series), or nil for independent inputs or without an expansion. */
static void push_groups(lua_State *L, mq_surrogate *sur, query_target t, const mq_space *sp,
                        int d)
{
    const double *R = mq_space_correlation(sp);
    unsigned char *member = lua_newuserdatauv(L, (size_t)d + 1, 0);
    int *group = lua_newuserdatauv(L, sizeof(int) * ((size_t)d + 1), 0);
    double closed, total;
    if (!R || mq_surrogate_sobol_group(sur, t.first, member, &closed, &total) != 0) {
        lua_pop(L, 2);
        lua_pushnil(L);
        return;
    }
    for (int k = 0; k < d; k++)
        group[k] = -1;
    int ngroups = 0;
    for (int k = 0; k < d; k++) { /* the components of R's graph, by flooding */
        if (group[k] >= 0 || !mq_inputs_coupled(mq_space_factor(sp), d, k))
            continue;
        group[k] = ngroups;
        for (int grew = 1; grew;) {
            grew = 0;
            for (int i = 0; i < d; i++)
                for (int j = 0; group[i] == ngroups && j < d; j++)
                    if (group[j] < 0 && R[(size_t)i * (size_t)d + (size_t)j] != 0)
                        group[j] = ngroups, grew = 1;
        }
        ngroups++;
    }
    lua_createtable(L, ngroups, 0);
    for (int g = 0; g < ngroups; g++) {
        lua_createtable(L, 0, 3);
        lua_newtable(L);
        for (int k = 0, n = 0; k < d; k++) {
            member[k] = group[k] == g;
            if (member[k]) {
                lua_pushstring(L, mq_space_name(sp, k));
                lua_rawseti(L, -2, ++n);
            }
        }
        lua_setfield(L, -2, "inputs");
        if (t.series) {
            lua_createtable(L, t.count, 0);
            lua_createtable(L, t.count, 0);
        }
        for (int k = 0; k < t.count; k++) {
            mq_surrogate_sobol_group(sur, t.first + k, member, &closed, &total);
            lua_pushnumber(L, closed);
            if (t.series)
                lua_rawseti(L, -3, k + 1);
            lua_pushnumber(L, total);
            if (t.series)
                lua_rawseti(L, -2, k + 1);
        }
        lua_setfield(L, -3, "total");
        lua_setfield(L, -2, "closed");
        lua_rawseti(L, -2, g + 1);
    }
    lua_replace(L, -3); /* over the work space */
    lua_pop(L, 1);
}

const lbind_options lbind_sobol_options = {
    "sobol", "r:sobol(name [, t] [, {...}])",
    "a surrogate's Sobol indices (first, total, second, groups), with bootstrap intervals "
    "(lo, hi) given options", lbind_bootstrap_options, LBIND_BOOTSTRAP_OPTIONS
};

/* r:sobol(name [, t] [, { bootstrap =, ci = }]) -> { first = { input = S },
 * total = { input = ST }, second =, groups =, lo =, hi = }, each value an
 * array over time for a series without t. */
static int result_sobol(lua_State *L)
{
    mq_result *r = lbind_check_result(L, 1);
    mq_surrogate *sur = need_surrogate(L, r, "sobol");
    int opts = lbind_trailing_options(L, 3, 4) != 0;
    if (opts)
        lua_insert(L, 1); /* the options below r, out of the target's arguments */
    query_target t =
        opts ? lbind_target_at(L, r, "sobol", 3, 4) : lbind_get_target(L, r, "sobol");
    if (opts)
        lbind_check_args(L, 2, 2, "sobol", "(name [, t] [, options])");
    lbind_query_notes(L, 1 + opts, t, "sobol");
    const mq_space *sp = mq_study_space(mq_result_study(r));
    int d = mq_space_dim(sp);
    double *S = lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)(d + 1), 0), *ST = S + d;
    lua_createtable(L, 0, 2);
    lua_newtable(L);
    lua_newtable(L);
    int first = lua_gettop(L) - 1, total = first + 1;
    for (int k = 0; k < t.count; k++) {
        mq_error err;
        if (mq_surrogate_sobol(sur, t.first + k, S, ST, &err) != MQ_OK)
            return luaL_error(L, "sobol: %s", err.msg);
        for (int j = 0; j < d; j++) {
            const char *nm = mq_space_name(sp, j);
            for (int which = 0; which < 2; which++) {
                int tab = which ? total : first;
                double v = which ? ST[j] : S[j];
                if (!t.series) {
                    lua_pushnumber(L, v);
                    lua_setfield(L, tab, nm);
                    continue;
                }
                if (lua_getfield(L, tab, nm) == LUA_TNIL) {
                    lua_pop(L, 1);
                    lua_createtable(L, t.count, 0);
                    lua_pushvalue(L, -1);
                    lua_setfield(L, tab, nm);
                }
                lua_pushnumber(L, v);
                lua_rawseti(L, -2, k + 1);
                lua_pop(L, 1);
            }
        }
    }
    lua_setfield(L, first - 1, "total");
    lua_setfield(L, first - 1, "first");
    push_second_order(L, sur, t, sp, d);
    if (!lua_isnil(L, -1))
        lua_setfield(L, -2, "second");
    else
        lua_pop(L, 1);
    push_groups(L, sur, t, sp, d);
    if (!lua_isnil(L, -1))
        lua_setfield(L, -2, "groups");
    else
        lua_pop(L, 1);
    if (opts) { /* lo = { first =, total = }, hi = { ... }: the bootstrap's */
        double *b = lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)(2 + 2 * d), 0);
        lbind_bootstrap_of(L, r, t, 1, &lbind_sobol_options, b, b + 2 + 2 * d);
        lua_insert(L, -2); /* b stays, below the table */
        for (int side = 0; side < 2; side++) {
            const double *v = b + (size_t)side * (size_t)(2 + 2 * d);
            lua_createtable(L, 0, 2);
            for (int which = 0; which < 2; which++) {
                lua_createtable(L, 0, d);
                for (int j = 0; j < d; j++) {
                    lua_pushnumber(L, v[2 + which * d + j]);
                    lua_setfield(L, -2, mq_space_name(sp, j));
                }
                lua_setfield(L, -2, which ? "total" : "first");
            }
            lua_setfield(L, -2, side ? "hi" : "lo");
        }
    }
    return 1;
}

/* The expansion of output o of r, or an error naming fn. */
static int expansion(lua_State *L, const mq_result *r, int o, const char *fn, const int **deg,
                     const double **coef)
{
    mq_surrogate *s = need_surrogate(L, r, fn);
    int P = mq_surrogate_expansion(s, o, deg, coef);
    if (P < 0)
        luaL_error(L, "%s: method '%s' gives no polynomial expansion", fn,
                   mq_surrogate_method(s)->name);
    return P;
}

/* r:coefficients(name [, t]) -> the expansion's coefficients (one output). */
static int result_coefficients(lua_State *L)
{
    lbind_check_args(L, 1, 2, "coefficients", "(name [, t])");
    mq_result *r = lbind_check_result(L, 1);
    int o = lbind_single_output(L, r, "coefficients");
    const int *deg;
    const double *c;
    int P = expansion(L, r, o, "coefficients", &deg, &c);
    lua_createtable(L, P, 0);
    for (int j = 0; j < P; j++) {
        lua_pushnumber(L, c[j]);
        lua_rawseti(L, -2, j + 1);
    }
    return 1;
}

/* r:terms([name [, t]]) -> { {degrees of term 1}, ... } in the order of
 * coefficients (of the first output when no name is given). */
static int result_terms(lua_State *L)
{
    lbind_check_args(L, 1, 2, "terms", "([name [, t]])");
    mq_result *r = lbind_check_result(L, 1);
    int o = lua_isnoneornil(L, 2) ? 0 : lbind_single_output(L, r, "terms");
    const int *deg;
    const double *c;
    int P = expansion(L, r, o, "terms", &deg, &c);
    int d = mq_study_dim(mq_result_study(r));
    lua_createtable(L, P, 0);
    for (int j = 0; j < P; j++) {
        lua_createtable(L, d, 0);
        for (int k = 0; k < d; k++) {
            lua_pushinteger(L, deg[(size_t)j * (size_t)d + (size_t)k]);
            lua_rawseti(L, -2, k + 1);
        }
        lua_rawseti(L, -2, j + 1);
    }
    return 1;
}

/* The germ point of the table at idx into xi (d values): an array of d
 * germ values, or physical values by input name. `where` names it. */
static void point_of(lua_State *L, int idx, const mq_space *sp, double *xi, const char *where)
{
    int d = mq_space_dim(sp), named = 0;
    for (lua_pushnil(L); lua_next(L, idx); lua_pop(L, 1))
        if (lua_type(L, -2) == LUA_TSTRING)
            named = 1;
    if (!named) {
        if (luaL_len(L, idx) != d)
            luaL_error(L, "eval: %s: expected %d germ value%s or the inputs by name, got a "
                          "table of %d", where, d, d == 1 ? "" : "s", (int)luaL_len(L, idx));
        for (int k = 0; k < d; k++) {
            char what[64];
            snprintf(what, sizeof what, "%s[%d]", where, k + 1);
            lua_geti(L, idx, k + 1);
            xi[k] = lbind_check_number(L, -1, "eval", what);
            lua_pop(L, 1);
        }
        return;
    }
    for (lua_pushnil(L); lua_next(L, idx); lua_pop(L, 1)) {
        const char *key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : NULL;
        int k = 0;
        while (key && k < d && strcmp(mq_space_name(sp, k), key) != 0)
            k++;
        if (!key || k == d)
            luaL_error(L, "eval: %s: no input '%s' (inputs: see r:inputs())", where,
                       luaL_tolstring(L, -2, NULL));
    }
    double *x = lua_newuserdatauv(L, sizeof(double) * (size_t)d, 0);
    for (int k = 0; k < d; k++) {
        const char *name = mq_space_name(sp, k);
        char what[96];
        snprintf(what, sizeof what, "%s.%s", where, name);
        if (lua_getfield(L, idx, name) == LUA_TNIL)
            luaL_error(L, "eval: %s: expected a value, got nil (every input needs one)", what);
        x[k] = lbind_check_number(L, -1, "eval", what);
        lua_pop(L, 1);
    }
    mq_error err;
    if (mq_space_germs_of(sp, x, xi, &err) != MQ_OK)
        luaL_error(L, "eval: %s.%s", where, err.msg);
    lua_pop(L, 1);
}

/* The outputs r:eval returns: all, or those of the option `outputs`, each
 * a series (at every time, or at the option t alone) or a scalar. */
typedef struct {
    int first, count, series;
    const char *name;
} wanted;

static const lbind_option eval_options[] = {
    { .name = "outputs", .kind = OPT_TABLE,
      .doc = "the names of the outputs returned (default: every output)" },
    { .name = "t", .kind = OPT_NUMBER, .doc = "a time: each series at the output time nearest it" },
    { .name = "variance", .kind = OPT_BOOLEAN, .def = "false",
      .doc = "also return the variances of the predictions, a second table of the same shape "
             "(a method with a prediction variance: kriging)" },
};
enum { E_OUTPUTS, E_T, E_VARIANCE };
const lbind_options lbind_eval_options = {
    "eval", "r:eval(x or points [, {...}])",
    "the surrogate at a point (an array of germ values, or the inputs' values by name) or at "
    "each of an array of points", eval_options, LBIND_COUNT(eval_options)
};

/* The outputs wanted by the options read at o, pushed as a userdata;
 * returns how many. */
static int eval_outputs(lua_State *L, const mq_study *s, int o, wanted **out)
{
    int ns = mq_study_series(s), nm = mq_study_scalars(s), nt = mq_study_times(s);
    int listed = !lua_isnil(L, o + E_OUTPUTS);
    int n = listed ? (int)luaL_len(L, o + E_OUTPUTS) : ns + nm;
    wanted *w = lua_newuserdatauv(L, sizeof(wanted) * (size_t)(n > 0 ? n : 1), 0);
    int k = -1;
    mq_error err;
    if (!lua_isnil(L, o + E_T) &&
        mq_study_time_index(s, lua_tonumber(L, o + E_T), &k, &err) != MQ_OK)
        luaL_error(L, "eval: %s", err.msg);
    for (int i = 0; i < n; i++) {
        int series, index;
        if (listed) {
            char what[32];
            snprintf(what, sizeof what, "outputs[%d]", i + 1);
            lua_geti(L, o + E_OUTPUTS, i + 1);
            if (mq_study_find(s, lbind_text(L, -1, "eval", what), &series, &index, &err) != MQ_OK)
                luaL_error(L, "eval: %s: %s", what, err.msg);
            lua_pop(L, 1);
        } else {
            series = i < ns;
            index = series ? i : i - ns;
        }
        w[i].name = series ? mq_study_series_name(s, index) : mq_study_scalar_name(s, index);
        w[i].series = series && k < 0;
        w[i].first = series ? index * nt + (k < 0 ? 0 : k) : ns * nt + index;
        w[i].count = w[i].series ? nt : 1;
    }
    *out = w;
    return n;
}

/* A table of the shape r:eval returns for n points (batch: an array of n
 * tables), pushed; its index. */
static int push_result(lua_State *L, int nw, int n, int batch)
{
    lua_createtable(L, batch ? n : 0, batch ? 0 : nw);
    int result = lua_gettop(L);
    for (int i = 0; batch && i < n; i++) {
        lua_createtable(L, 0, nw);
        lua_rawseti(L, result, i + 1);
    }
    return result;
}

/* Output w's values y (n x w->count, column-major) at the n points into
 * the result table at index result. */
static void set_values(lua_State *L, int result, const wanted *w, int n, int batch,
                       const double *y)
{
    for (int i = 0; i < n; i++) {
        if (batch)
            lua_rawgeti(L, result, i + 1);
        if (w->series) {
            lua_createtable(L, w->count, 0);
            for (int k = 0; k < w->count; k++) {
                lua_pushnumber(L, y[(size_t)k * (size_t)n + (size_t)i]);
                lua_rawseti(L, -2, k + 1);
            }
        } else {
            lua_pushnumber(L, y[i]);
        }
        lua_setfield(L, batch ? -2 : result, w->name);
        if (batch)
            lua_pop(L, 1);
    }
}

/* r:eval(x [, { outputs = {...}, t =, variance = }]) -> { output = value
 * or array over time } [, variances of the same shape]: the surrogate at a
 * point x, an array of d germ values or the inputs' physical values by
 * name ({ mass = 0.45 }), or at each point of an array of them (then an
 * array of such tables); the options limit the outputs, a time picks one
 * value of a series, and variance = true returns the prediction variances
 * beside the values. */
static int result_eval(lua_State *L)
{
    lbind_check_args(L, 1, 2, "eval", "(x or points [, options])");
    mq_result *r = lbind_check_result(L, 1);
    mq_surrogate *sur = need_surrogate(L, r, "eval");
    lbind_check_table(L, 2, "eval", "x");
    lua_settop(L, 3);
    int opts = lbind_options_read(L, 3, &lbind_eval_options);
    const mq_study *s = mq_result_study(r);
    const mq_space *sp = mq_study_space(s);
    int d = mq_space_dim(sp);
    lua_rawgeti(L, 2, 1);
    int batch = lua_istable(L, -1);
    lua_pop(L, 1);
    int n = batch ? (int)luaL_len(L, 2) : 1;
    if (batch && n > 10000000)
        return luaL_error(L, "eval: points: expected at most 10000000, got %d", n);
    wanted *w;
    int nw = eval_outputs(L, s, opts, &w);
    int variance = lua_toboolean(L, opts + E_VARIANCE);
    if (variance && !mq_surrogate_has_variance(sur))
        return luaL_error(L, "eval: variance: the method %s gives no prediction variance "
                          "(kriging does)", mq_surrogate_method(sur)->name);
    int most = 1;
    for (int i = 0; i < nw; i++)
        most = w[i].count > most ? w[i].count : most;
    size_t room = (size_t)n * ((size_t)d + (variance ? 2 : 1) * (size_t)most);
    double *xi = lua_newuserdatauv(L, sizeof(double) * room, 0);
    double *y = xi + (size_t)n * (size_t)d, *var = y + (size_t)n * (size_t)most;
    for (int i = 0; i < n; i++) {
        char where[32] = "x";
        if (batch) {
            snprintf(where, sizeof where, "points[%d]", i + 1);
            lua_rawgeti(L, 2, i + 1);
            lbind_check_table(L, -1, "eval", where);
        }
        point_of(L, batch ? lua_gettop(L) : 2, sp, xi + (size_t)i * (size_t)d, where);
        if (batch)
            lua_pop(L, 1);
    }
    int result = push_result(L, nw, n, batch);
    int variances = variance ? push_result(L, nw, n, batch) : 0;
    for (int o = 0; o < nw; o++) {
        mq_error err;
        mq_errcode rc = variance
            ? mq_surrogate_eval_variance(sur, n, xi, w[o].first, w[o].count, y, var, &err)
            : mq_surrogate_eval(sur, n, xi, w[o].first, w[o].count, y, &err);
        if (rc != MQ_OK)
            return luaL_error(L, "eval: %s", err.msg);
        set_values(L, result, &w[o], n, batch, y);
        if (variance)
            set_values(L, variances, &w[o], n, batch, var);
    }
    return variance ? 2 : 1;
}

void lbind_surrogate_methods(lua_State *L)
{
    static const luaL_Reg methods[] = {
        { "sobol", result_sobol },       { "loo", result_loo },
        { "eval", result_eval },         { "coefficients", result_coefficients },
        { "terms", result_terms },       { NULL, NULL },
    };
    lbind_result_methods(L, methods);
}
