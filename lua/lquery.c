/*
 * lquery.c - the arguments every query of a result reads: the output it
 * names (a recorded channel, a metric, or "y" for a Lua function) and, for
 * a series, the time t (the nearest output time; without it the answer is
 * an array over time); the options table that may end the arguments; and
 * the bootstrap interval of a surrogate's output. The queries are in
 * lstatistics.c and lsurrogate.c.
 */
#include <lauxlib.h>

#include "lquery.h"
#include "lutil.h"

query_target lbind_target_at(lua_State *L, const mq_result *r, const char *fn, int name_idx,
                             int t_idx)
{
    mq_error err;
    int series, index;
    const mq_study *s = mq_result_study(r);
    if (mq_study_find(s, lbind_text(L, name_idx, fn, "name"), &series, &index, &err) != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    int nt = mq_study_times(s);
    query_target t = { series ? index * nt : mq_study_series(s) * nt + index, series ? nt : 1,
                        series };
    if (series && t_idx > 0 && !lua_isnoneornil(L, t_idx)) {
        int k;
        if (mq_study_time_index(s, lbind_check_number(L, t_idx, fn, "t"), &k, &err) != MQ_OK)
            luaL_error(L, "%s: %s", fn, err.msg);
        t.first += k;
        t.count = 1;
        t.series = 0;
    }
    return t;
}

query_target lbind_get_target(lua_State *L, const mq_result *r, const char *fn)
{
    lbind_check_args(L, 1, 2, fn, "(name [, t])");
    return lbind_target_at(L, r, fn, 2, 3);
}

double lbind_statistic_of(lua_State *L, mq_result *r, int o, query_statistic f, double *se,
                          const char *fn)
{
    double v;
    mq_error err;
    if (f(r, o, &v, se, &err) != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    return v;
}

void lbind_push_statistic(lua_State *L, mq_result *r, query_target t, query_statistic f,
                          int want_se, const char *fn)
{
    if (!t.series) {
        double e = 0, v = lbind_statistic_of(L, r, t.first, f, &e, fn);
        lua_pushnumber(L, v);
        if (want_se)
            lua_pushnumber(L, e);
        return;
    }
    lua_createtable(L, t.count, 0);
    if (want_se)
        lua_createtable(L, t.count, 0);
    for (int k = 0; k < t.count; k++) {
        double e = 0, v = lbind_statistic_of(L, r, t.first + k, f, &e, fn);
        lua_pushnumber(L, v);
        lua_rawseti(L, want_se ? -3 : -2, k + 1);
        if (want_se) {
            lua_pushnumber(L, e);
            lua_rawseti(L, -2, k + 1);
        }
    }
}

int lbind_trailing_options(lua_State *L, int fewest, int most)
{
    int n = lua_gettop(L);
    return n >= fewest && n <= most && lua_istable(L, n) ? n : 0;
}

const lbind_option lbind_bootstrap_options[LBIND_BOOTSTRAP_OPTIONS] = {
    { .name = "bootstrap", .kind = OPT_INTEGER, .def = "200", .min = 2, .max = 100000,
      .doc = "replicates: the surrogate refitted to that many resamplings of its samples" },
    { .name = "ci", .kind = OPT_NUMBER, .def = "0.95", .min = 0, .max = 1,
      .flags = OPT_MIN_OPEN | OPT_MAX_OPEN, .doc = "the level of the interval" },
    { .name = "seed", .kind = OPT_INTEGER, .def = "1", .doc = "seed of the resamplings" },
};

void lbind_bootstrap_of(lua_State *L, mq_result *r, query_target t, int idx,
                        const lbind_options *s, double *lo, double *hi)
{
    int o = lbind_options_read(L, idx, s);
    if (!mq_result_surrogate(r))
        luaL_error(L, "%s: bootstrap: a Monte Carlo result gives standard errors of its own "
                      "(the second value)", s->fn);
    if (t.count != 1)
        luaL_error(L, "%s: bootstrap: refits one output at a time: give a time t", s->fn);
    mq_error err;
    if (mq_surrogate_bootstrap(mq_result_surrogate(r), t.first, (int)lua_tointeger(L, o),
                               lua_tonumber(L, o + 1), (uint64_t)lua_tointeger(L, o + 2), lo, hi,
                               &err) != MQ_OK)
        luaL_error(L, "%s: %s", s->fn, err.msg);
    lua_pop(L, LBIND_BOOTSTRAP_OPTIONS);
}

int lbind_single_output(lua_State *L, const mq_result *r, const char *fn)
{
    query_target t = lbind_get_target(L, r, fn);
    if (t.series)
        luaL_error(L, "%s: '%s' is a series: give a time t", fn, lua_tostring(L, 2));
    return t.first;
}
