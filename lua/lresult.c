/*
 * lresult.c - the result of an ensemble: the outputs at every design point
 * (a study), read as Monte Carlo samples or through a surrogate fitted to
 * them. Queries take an output name (a recorded channel, a metric, or "y"
 * for a Lua function) and, for a series, an optional time t (the nearest
 * output time; without it the answer is an array over time). The
 * statistics are the core's: this file binds mq_result.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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

/* What a query is about: the outputs it covers (one, or a series over
 * time) and whether it is a series. */
typedef struct {
    int first, count, series;
} target;

/* The output(s) named by the argument at name_idx, at the time of the one
 * at t_idx if given (0: none). */
static target target_at(lua_State *L, const mq_result *r, const char *fn, int name_idx,
                        int t_idx)
{
    mq_error err;
    int series, index;
    const mq_study *s = mq_result_study(r);
    if (mq_study_find(s, lbind_text(L, name_idx, fn, "name"), &series, &index, &err) != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    int nt = mq_study_times(s);
    target t = { series ? index * nt : mq_study_series(s) * nt + index, series ? nt : 1, series };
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

/* The output(s) named by argument 2, at the time of argument 3 if given. */
static target get_target(lua_State *L, const mq_result *r, const char *fn)
{
    lbind_check_args(L, 1, 2, fn, "(name [, t])");
    return target_at(L, r, fn, 2, 3);
}

/* A statistic of output o of a result into *v, its standard error into
 * *se (may be NULL), or an error. */
typedef mq_errcode (*statistic)(mq_result *r, int o, double *v, double *se, mq_error *err);

/* The statistic f of output o of r, or an error naming fn. */
static double value_of(lua_State *L, mq_result *r, int o, statistic f, double *se,
                       const char *fn)
{
    double v;
    mq_error err;
    if (f(r, o, &v, se, &err) != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    return v;
}

/* Push the values f(r, output, ...) for the target: a number, or an array;
 * with want_se also their standard errors; an error naming fn when one is
 * refused. */
static void push_values(lua_State *L, mq_result *r, target t, statistic f, int want_se,
                        const char *fn)
{
    if (!t.series) {
        double e = 0, v = value_of(L, r, t.first, f, &e, fn);
        lua_pushnumber(L, v);
        if (want_se)
            lua_pushnumber(L, e);
        return;
    }
    lua_createtable(L, t.count, 0);
    if (want_se)
        lua_createtable(L, t.count, 0);
    for (int k = 0; k < t.count; k++) {
        double e = 0, v = value_of(L, r, t.first + k, f, &e, fn);
        lua_pushnumber(L, v);
        lua_rawseti(L, want_se ? -3 : -2, k + 1);
        if (want_se) {
            lua_pushnumber(L, e);
            lua_rawseti(L, -2, k + 1);
        }
    }
}

/* The index of an options table ending the arguments, when there are
 * between `fewest` and `most` of them (r included) and the last is a
 * table; else 0. */
static int trailing_options(lua_State *L, int fewest, int most)
{
    int n = lua_gettop(L);
    return n >= fewest && n <= most && lua_istable(L, n) ? n : 0;
}

/* The bootstrap options { bootstrap = replicates, ci = level, seed = } of
 * the table at idx into *n, *level and *seed. */
static void bootstrap_options(lua_State *L, int idx, const char *fn, int *n, double *level,
                              uint64_t *seed)
{
    static const char *const known[] = { "bootstrap", "ci", "seed", NULL };
    lbind_check_keys(L, idx, fn, known);
    *n = 200;
    *level = 0.95;
    *seed = 1;
    if (lua_getfield(L, idx, "bootstrap") != LUA_TNIL) {
        lua_Integer b = lbind_check_integer(L, -1, fn, "bootstrap");
        if (b < 2 || b > 100000)
            luaL_error(L, "%s: bootstrap: expected an integer in [2, 100000], got %I", fn, b);
        *n = (int)b;
    }
    if (lua_getfield(L, idx, "ci") != LUA_TNIL) {
        *level = lbind_check_number(L, -1, fn, "ci");
        if (!(*level > 0 && *level < 1))
            luaL_error(L, "%s: ci: expected a level in (0, 1), got %f", fn, *level);
    }
    if (lua_getfield(L, idx, "seed") != LUA_TNIL)
        *seed = (uint64_t)lbind_check_integer(L, -1, fn, "seed");
    lua_pop(L, 3);
}

/* The bootstrap bounds (lo, hi: 2 + 2d values) of the surrogate output of
 * target t, asked with the options at idx; an error for a series without a
 * time or a Monte Carlo result. */
static void bootstrap_of(lua_State *L, mq_result *r, target t, int idx, const char *fn,
                         double *lo, double *hi)
{
    if (!mq_result_surrogate(r))
        luaL_error(L, "%s: bootstrap: a Monte Carlo result gives standard errors of its own "
                      "(the second value)", fn);
    if (t.count != 1)
        luaL_error(L, "%s: bootstrap: refits one output at a time: give a time t", fn);
    int n;
    double level;
    uint64_t seed;
    bootstrap_options(L, idx, fn, &n, &level, &seed);
    mq_error err;
    if (mq_surrogate_bootstrap(mq_result_surrogate(r), t.first, n, level, seed, lo, hi, &err) !=
        MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
}

/* r:mean(name [, t] [, { bootstrap =, ci = }]), r:var, r:std -> value
 * (and its standard error for Monte Carlo, or a surrogate's bootstrap
 * interval), or arrays over time. */
static int moment(lua_State *L, statistic f, const char *fn, int which)
{
    mq_result *r = lbind_check_result(L, 1);
    int opts = trailing_options(L, 3, 4);
    if (!opts) {
        target t = get_target(L, r, fn);
        int mc = mq_result_surrogate(r) == NULL;
        push_values(L, r, t, f, mc, fn);
        return mc ? 2 : 1;
    }
    lua_insert(L, 1); /* the options below r, out of the target's arguments */
    lbind_check_args(L, 2, 2, fn, "(name [, t] [, { bootstrap =, ci = }])");
    target t = target_at(L, r, fn, 3, 4);
    int d = mq_study_dim(mq_result_study(r));
    double *b = lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)(2 + 2 * d), 0);
    bootstrap_of(L, r, t, 1, fn, b, b + 2 + 2 * d);
    double v = value_of(L, r, t.first, f, NULL, fn), var_lo = b[1], var_hi = b[2 + 2 * d + 1];
    lua_pushnumber(L, v);
    if (which == 0) {
        lua_pushnumber(L, b[0]);
        lua_pushnumber(L, b[2 + 2 * d]);
    } else {
        lua_pushnumber(L, which == 1 ? var_lo : sqrt(var_lo));
        lua_pushnumber(L, which == 1 ? var_hi : sqrt(var_hi));
    }
    return 3;
}

static int result_mean(lua_State *L)
{
    return moment(L, mq_result_mean, "mean", 0);
}

static int result_var(lua_State *L)
{
    return moment(L, mq_result_var, "var", 1);
}

static int result_std(lua_State *L)
{
    return moment(L, mq_result_std, "std", 2);
}

/* The least (which 0) or greatest value of output o over the done samples
 * (NAN with none). */
static double extreme(mq_result *r, int o, int which)
{
    mq_moments m;
    mq_study_moments(mq_result_study(r), o, &m);
    return m.n < 1 ? NAN : which ? m.max : m.min;
}

static mq_errcode sample_min(mq_result *r, int o, double *v, double *se, mq_error *err)
{
    (void)se, (void)err;
    *v = extreme(r, o, 0);
    return MQ_OK;
}

static mq_errcode sample_max(mq_result *r, int o, double *v, double *se, mq_error *err)
{
    (void)se, (void)err;
    *v = extreme(r, o, 1);
    return MQ_OK;
}

/* r:min(name [, t]), r:max(name [, t]): the extremes of a Monte Carlo
 * result's done samples (also of one that keeps moments only). */
static int range_end(lua_State *L, statistic f, const char *fn)
{
    mq_result *r = lbind_check_result(L, 1);
    if (mq_result_surrogate(r))
        return luaL_error(L, "%s: expected a Monte Carlo result, got a surrogate (its "
                             "r:quantile(name, 0) and 1 are its draws' extremes)", fn);
    push_values(L, r, get_target(L, r, fn), f, 0, fn);
    return 1;
}

static int result_min(lua_State *L)
{
    return range_end(L, sample_min, "min");
}

static int result_max(lua_State *L)
{
    return range_end(L, sample_max, "max");
}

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
    target t = get_target(L, r, "loo");
    push_values(L, r, t, validation_of, 0, "loo");
    return 1;
}

/* A single output (no series without t) for quantile and sample. */
static int single_output(lua_State *L, const mq_result *r, const char *fn)
{
    target t = get_target(L, r, fn);
    if (t.series)
        luaL_error(L, "%s: '%s' is a series: give a time t", fn, lua_tostring(L, 2));
    return t.first;
}

/* The options table of r:quantile: draws (a surrogate's) and ci (the
 * level of Monte Carlo's interval). */
static void quantile_options_of(lua_State *L, int idx, int *draws, double *ci, const char *fn)
{
    static const char *const known[] = { "draws", "ci", NULL };
    lbind_check_keys(L, idx, fn, known);
    if (lua_getfield(L, idx, "draws") != LUA_TNIL) {
        lua_Integer n = lbind_check_integer(L, -1, fn, "draws");
        if (n < 1 || n > MQ_MAX_DRAWS)
            luaL_error(L, "%s: draws: expected an integer in [1, %d], got %I", fn,
                       MQ_MAX_DRAWS, n);
        *draws = (int)n;
    }
    if (lua_getfield(L, idx, "ci") != LUA_TNIL) {
        *ci = lbind_check_number(L, -1, fn, "ci");
        if (!(*ci > 0 && *ci < 1))
            luaL_error(L, "%s: ci: expected a level in (0, 1), got %f", fn, *ci);
    }
    lua_pop(L, 2);
}

/* Push value v[k * stride] for k < count: a number (count 1 and no
 * series) or an array over time. */
static void push_band(lua_State *L, const double *v, int count, int stride, int series)
{
    if (!series) {
        lua_pushnumber(L, v[0]);
        return;
    }
    lua_createtable(L, count, 0);
    for (int k = 0; k < count; k++) {
        lua_pushnumber(L, v[(size_t)k * (size_t)stride]);
        lua_rawseti(L, -2, k + 1);
    }
}

/* r:quantile(name, q [, t] [, { draws =, ci = }]) -> the q-quantile (q a
 * number, or an array of them: then an array, one per q), an array over
 * time for a series without t; for Monte Carlo also the bounds of its
 * distribution-free interval at level ci (0.95), by order statistics. */
static int result_quantile(lua_State *L)
{
    const char *fn = "quantile";
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, fn);
    int draws = 0;
    double ci = 0.95;
    if (trailing_options(L, 4, 5)) {
        quantile_options_of(L, lua_gettop(L), &draws, &ci, "quantile");
        lua_pop(L, 1);
    }
    lbind_check_args(L, 1, 3, fn, "(name, q [, t] [, { draws =, ci = }])");
    if (lua_isnone(L, 3))
        return luaL_error(L, "%s: q: expected a number or an array of numbers, got no value",
                          fn);
    lua_settop(L, 4);
    target t = target_at(L, r, fn, 2, 4);
    int many = lua_istable(L, 3);
    int nq = many ? (int)luaL_len(L, 3) : 1;
    if (many && (nq < 1 || nq > 1000))
        return luaL_error(L, "%s: q: expected an array of 1 to 1000 numbers, got %d", fn, nq);
    int mc = mq_result_surrogate(r) == NULL;
    size_t cells = (size_t)nq * (size_t)t.count;
    double *q = lua_newuserdatauv(L, sizeof(double) * ((size_t)nq + cells * 3), 0);
    double *v = q + nq, *lo = v + cells, *hi = lo + cells;
    for (int m = 0; m < nq; m++) {
        char what[32];
        snprintf(what, sizeof what, "q[%d]", m + 1);
        if (many)
            lua_rawgeti(L, 3, m + 1);
        q[m] = lbind_check_number(L, many ? -1 : 3, fn, many ? what : "q");
        if (many)
            lua_pop(L, 1);
    }
    mq_error err;
    if (mq_result_quantiles(r, t.first, t.count, nq, q, draws, v, &err) != MQ_OK)
        return luaL_error(L, "%s: %s", fn, err.msg);
    if (mc) {
        double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)mq_study_samples(
                                                             mq_result_study(r)), 0);
        for (int k = 0; k < t.count; k++) {
            int n = mq_study_column(mq_result_study(r), t.first + k, y);
            for (int m = 0; m < nq; m++)
                mq_sample_quantile_interval(y, n, q[m], ci, lo + (size_t)k * nq + m,
                                            hi + (size_t)k * nq + m);
        }
        lua_pop(L, 1);
    }
    for (int which = 0; which < (mc ? 3 : 1); which++) {
        const double *base = which == 0 ? v : which == 1 ? lo : hi;
        if (!many) {
            push_band(L, base, t.count, nq, t.series);
            continue;
        }
        lua_createtable(L, nq, 0);
        for (int m = 0; m < nq; m++) {
            push_band(L, base + m, t.count, nq, t.series);
            lua_rawseti(L, -2, m + 1);
        }
    }
    return mc ? 3 : 1;
}

/* r:probability(name, "<" or ">", threshold [, t] [, { draws =, ci = }])
 * -> p, lo, hi, { method =, draws =, beta =, validation =, design_point = }:
 * the probability that one output lies beyond the threshold, its interval
 * at level ci (0.95), and how it was found. */
static int result_probability(lua_State *L)
{
    const char *fn = "probability";
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, fn);
    long draws = 0;
    double ci = 0.95;
    if (trailing_options(L, 5, 6)) {
        int draws_i = 0;
        quantile_options_of(L, lua_gettop(L), &draws_i, &ci, "probability");
        draws = draws_i;
        lua_pop(L, 1);
    }
    lbind_check_args(L, 1, 4, fn, "(name, \"<\" or \">\", threshold [, t] [, { draws =, ci = }])");
    const char *op = lbind_text(L, 3, fn, "comparison");
    if (strcmp(op, "<") != 0 && strcmp(op, ">") != 0)
        return luaL_error(L, "%s: comparison: expected \"<\" or \">\", got \"%s\"", fn, op);
    double threshold = lbind_check_number(L, 4, fn, "threshold");
    lua_settop(L, 5);
    target t = target_at(L, r, fn, 2, 5);
    if (t.series)
        return luaL_error(L, "%s: '%s' is a series: give a time t", fn, lua_tostring(L, 2));
    mq_probability pr;
    mq_error err;
    if (mq_result_probability(r, t.first, op[0] == '>', threshold, ci, draws, &pr, &err) !=
        MQ_OK)
        return luaL_error(L, "%s: %s", fn, err.msg);
    static const char *const methods[] = { "samples", "draws", "importance sampling" };
    lua_pushnumber(L, pr.p);
    lua_pushnumber(L, pr.lo);
    lua_pushnumber(L, pr.hi);
    lua_createtable(L, 0, 5);
    lua_pushstring(L, methods[pr.method]);
    lua_setfield(L, -2, "method");
    lua_pushinteger(L, pr.draws);
    lua_setfield(L, -2, "draws");
    if (!isnan(pr.validation)) {
        lua_pushnumber(L, pr.validation);
        lua_setfield(L, -2, "validation");
    }
    if (pr.method == MQ_PROBABILITY_IMPORTANCE) {
        const mq_space *sp = mq_study_space(mq_result_study(r));
        lua_pushnumber(L, pr.beta);
        lua_setfield(L, -2, "beta");
        if (mq_space_dim(sp) <= MQ_MAX_DESIGN_POINT) {
            double x[MQ_MAX_DESIGN_POINT];
            mq_space_values(sp, pr.design_point, x);
            lua_newtable(L);
            for (int k = 0; k < mq_space_dim(sp); k++) {
                lua_pushnumber(L, x[k]);
                lua_setfield(L, -2, mq_space_name(sp, k));
            }
            lua_setfield(L, -2, "design_point");
        }
    }
    return 4;
}

/* r:pdf(name [, t] [, { points = 200, bandwidth =, at = {...} }]) -> { x =
 * {...}, density = {...}, bandwidth = h }: a Gaussian kernel density
 * estimate of one output from r:sample's values, by Silverman's rule of
 * thumb unless a bandwidth is given, on a grid over the values' range
 * widened by 3 h, or at the points `at`. */
static int result_pdf(lua_State *L)
{
    const char *fn = "pdf";
    static const char *const known[] = { "points", "bandwidth", "at", NULL };
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, fn);
    int opts = trailing_options(L, 3, 4);
    if (opts) {
        lbind_check_keys(L, opts, fn, known);
        lua_insert(L, 1); /* the options below r, out of the target's arguments */
    }
    int base = opts ? 1 : 0;
    lbind_check_args(L, 1 + base, 2, fn, "(name [, t] [, { points =, bandwidth =, at = }])");
    target t = target_at(L, r, fn, 2 + base, 3 + base);
    if (t.count != 1)
        return luaL_error(L, "%s: '%s' is a series: give a time t", fn,
                          lua_tostring(L, 2 + base));
    int room = mq_result_sample_room(r), m = 200;
    double h = 0;
    if (opts && lua_getfield(L, 1, "points") != LUA_TNIL) {
        lua_Integer k = lbind_check_integer(L, -1, fn, "points");
        if (k < 2 || k > 100000)
            return luaL_error(L, "%s: points: expected an integer in [2, 100000], got %I", fn, k);
        m = (int)k;
    }
    if (opts && lua_getfield(L, 1, "bandwidth") != LUA_TNIL) {
        h = lbind_check_number(L, -1, fn, "bandwidth");
        if (!(h > 0 && isfinite(h)))
            return luaL_error(L, "%s: bandwidth: expected a number > 0, got %f", fn, h);
    }
    int given = opts && lua_getfield(L, 1, "at") != LUA_TNIL;
    if (given) {
        lbind_check_table(L, -1, fn, "at");
        m = (int)luaL_len(L, -1);
        if (m < 1 || m > 100000)
            return luaL_error(L, "%s: at: expected 1 to 100000 points, got %d", fn, m);
    }
    int at_idx = lua_gettop(L);
    double *y = lua_newuserdatauv(L, sizeof(double) * (2 * (size_t)room + 2 * (size_t)m), 0);
    double *work = y + room, *x = work + room, *dens = x + m;
    mq_error err;
    int n = mq_result_sample(r, t.first, y, &err);
    if (n < 0)
        return luaL_error(L, "%s: %s", fn, err.msg);
    if (n < 2)
        return luaL_error(L, "%s: samples: expected at least 2 values, got %d", fn, n);
    if (h == 0)
        h = mq_kde_bandwidth(y, n, work);
    double lo = y[0], hi = y[0];
    for (int i = 1; i < n; i++) {
        lo = fmin(lo, y[i]);
        hi = fmax(hi, y[i]);
    }
    for (int j = 0; j < m; j++) {
        if (given) {
            char what[32];
            snprintf(what, sizeof what, "at[%d]", j + 1);
            lua_rawgeti(L, at_idx, j + 1);
            x[j] = lbind_check_number(L, -1, fn, what);
            lua_pop(L, 1);
        } else {
            x[j] = lo - 3 * h + (hi - lo + 6 * h) * j / (m - 1);
        }
    }
    mq_kde(y, n, h, x, m, dens);
    lua_createtable(L, 0, 3);
    for (int which = 0; which < 2; which++) {
        lua_createtable(L, m, 0);
        for (int j = 0; j < m; j++) {
            lua_pushnumber(L, which ? dens[j] : x[j]);
            lua_rawseti(L, -2, j + 1);
        }
        lua_setfield(L, -2, which ? "density" : "x");
    }
    lua_pushnumber(L, h);
    lua_setfield(L, -2, "bandwidth");
    return 1;
}

/* r:sample(name [, t]) -> the samples of an output (surrogate draws for a
 * surrogate), for histograms, densities and higher moments. */
static int result_sample(lua_State *L)
{
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, "sample");
    int o = single_output(L, r, "sample");
    int room = mq_result_sample_room(r);
    double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)(room + 1), 0);
    mq_error err;
    int n = mq_result_sample(r, o, y, &err);
    if (n < 0)
        return luaL_error(L, "sample: %s", err.msg);
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        lua_pushnumber(L, y[i]);
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

/* Push { a = { b = S_ab, ... }, ... } (symmetric; arrays over time for a
 * series), the expansion's second-order indices, or nil without one. */
static void push_second_order(lua_State *L, mq_surrogate *sur, target t, const mq_space *sp,
                              int d)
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
static void push_groups(lua_State *L, mq_surrogate *sur, target t, const mq_space *sp, int d)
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

/* r:sobol(name [, t] [, { bootstrap =, ci = }]) -> { first = { input = S },
 * total = { input = ST }, second =, groups =, lo =, hi = }, each value an
 * array over time for a series without t. */
static int result_sobol(lua_State *L)
{
    mq_result *r = lbind_check_result(L, 1);
    mq_surrogate *sur = need_surrogate(L, r, "sobol");
    int opts = trailing_options(L, 3, 4) != 0;
    if (opts)
        lua_insert(L, 1); /* the options below r, out of the target's arguments */
    target t = opts ? target_at(L, r, "sobol", 3, 4) : get_target(L, r, "sobol");
    if (opts)
        lbind_check_args(L, 2, 2, "sobol", "(name [, t] [, { bootstrap =, ci = }])");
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
        bootstrap_of(L, r, t, 1, "sobol", b, b + 2 + 2 * d);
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
    int o = single_output(L, r, "coefficients");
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
    int o = lua_isnoneornil(L, 2) ? 0 : single_output(L, r, "terms");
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

/* The outputs wanted by the options at opts (0: none), pushed as a
 * userdata; returns how many. */
static int eval_outputs(lua_State *L, const mq_study *s, int opts, wanted **out)
{
    int ns = mq_study_series(s), nm = mq_study_scalars(s), nt = mq_study_times(s);
    int listed = opts && lua_getfield(L, opts, "outputs") != LUA_TNIL;
    if (opts && !listed)
        lua_pop(L, 1); /* the nil */
    if (listed)
        lbind_check_table(L, -1, "eval", "outputs");
    int n = listed ? (int)luaL_len(L, -1) : ns + nm;
    wanted *w = lua_newuserdatauv(L, sizeof(wanted) * (size_t)(n > 0 ? n : 1), 0);
    int k = -1;
    if (opts) {
        if (lua_getfield(L, opts, "t") != LUA_TNIL) {
            mq_error err;
            if (mq_study_time_index(s, lbind_check_number(L, -1, "eval", "t"), &k, &err) !=
                MQ_OK)
                luaL_error(L, "eval: %s", err.msg);
        }
        lua_pop(L, 1);
    }
    for (int i = 0; i < n; i++) {
        int series, index;
        if (listed) {
            char what[32];
            snprintf(what, sizeof what, "outputs[%d]", i + 1);
            lua_geti(L, -2, i + 1);
            mq_error err;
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
    if (listed)
        lua_remove(L, -2);
    *out = w;
    return n;
}

/* r:eval(x [, { outputs = {...}, t = }]) -> { output = value or array over
 * time }: the surrogate at a point x, an array of d germ values or the
 * inputs' physical values by name ({ mass = 0.45 }), or at each point of
 * an array of them (then an array of such tables); the options limit the
 * outputs, and a time picks one value of a series. */
static int result_eval(lua_State *L)
{
    lbind_check_args(L, 1, 2, "eval", "(x or points [, { outputs =, t = }])");
    mq_result *r = lbind_check_result(L, 1);
    mq_surrogate *sur = need_surrogate(L, r, "eval");
    lbind_check_table(L, 2, "eval", "x");
    static const char *const known[] = { "outputs", "t", NULL };
    int opts = lbind_opt_table(L, 3, "eval", "options") ? 3 : 0;
    if (opts)
        lbind_check_keys(L, opts, "eval", known);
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
    int most = 1;
    for (int i = 0; i < nw; i++)
        most = w[i].count > most ? w[i].count : most;
    double *xi = lua_newuserdatauv(L, sizeof(double) * (size_t)n * (size_t)(d + most), 0);
    double *y = xi + (size_t)n * (size_t)d;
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
    lua_createtable(L, batch ? n : 0, batch ? 0 : nw);
    int result = lua_gettop(L);
    for (int i = 0; batch && i < n; i++) {
        lua_createtable(L, 0, nw);
        lua_rawseti(L, result, i + 1);
    }
    for (int o = 0; o < nw; o++) {
        mq_error err;
        if (mq_surrogate_eval(sur, n, xi, w[o].first, w[o].count, y, &err) != MQ_OK)
            return luaL_error(L, "eval: %s", err.msg);
        for (int i = 0; i < n; i++) {
            if (batch)
                lua_rawgeti(L, result, i + 1);
            if (w[o].series) {
                lua_createtable(L, w[o].count, 0);
                for (int k = 0; k < w[o].count; k++) {
                    lua_pushnumber(L, y[(size_t)k * (size_t)n + (size_t)i]);
                    lua_rawseti(L, -2, k + 1);
                }
            } else {
                lua_pushnumber(L, y[i]);
            }
            lua_setfield(L, -2, w[o].name);
            if (batch)
                lua_pop(L, 1);
        }
    }
    return 1;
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

/* r:write_csv(path [, {series names} [, { units = true }]]) -> path:
 * moments over time (see mq_result_write_moments). */
static int result_write_csv(lua_State *L)
{
    lbind_check_args(L, 1, 3, "write_csv", "(path [, names [, options]])");
    mq_result *r = lbind_check_result(L, 1);
    const char *path = lbind_text(L, 2, "write_csv", "path");
    const mq_study *s = mq_result_study(r);
    unsigned flags = 0;
    if (!lua_isnoneornil(L, 4)) {
        lbind_check_table(L, 4, "write_csv", "options");
        flags = lbind_csv_flags(L, 4, "write_csv");
    }
    int wanted = lua_istable(L, 3) ? (int)luaL_len(L, 3) : 0;
    int *pick = lua_newuserdatauv(L, sizeof(int) * (size_t)(wanted + 1), 0);
    for (int k = 1; k <= wanted; k++) {
        lua_geti(L, 3, k);
        int series, index;
        mq_error err;
        char what[32];
        snprintf(what, sizeof what, "names[%d]", k);
        const char *name = lbind_text(L, -1, "write_csv", what);
        if (mq_study_find(s, name, &series, &index, &err) != MQ_OK)
            return luaL_error(L, "write_csv: %s: %s", what, err.msg);
        if (!series)
            return luaL_error(L, "write_csv: %s: expected the name of a series, got the scalar "
                                 "'%s'", what, name);
        lua_pop(L, 1);
        pick[k - 1] = index;
    }
    mq_error err;
    if (mq_result_write_moments(r, path, lua_istable(L, 3) ? pick : NULL, wanted, flags, &err) !=
        MQ_OK)
        return luaL_error(L, "write_csv: %s", err.msg);
    lua_pushvalue(L, 2);
    return 1;
}

/* r:write_samples(path) -> path (see mq_result_write_samples). */
static int result_write_samples(lua_State *L)
{
    lbind_check_args(L, 1, 1, "write_samples", "(path)");
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, "write_samples");
    const char *path = lbind_text(L, 2, "write_samples", "path");
    mq_error err;
    if (mq_result_write_samples(r, path, &err) != MQ_OK)
        return luaL_error(L, "write_samples: %s", err.msg);
    lua_pushvalue(L, 2);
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
 * count - 1; a series of count times, or a scalar). */
static void add_fit_line(luaL_Buffer *b, mq_result *r, const char *name, int first, int count,
                         int series)
{
    mq_fit_summary f;
    mq_result_summary(r, first, count, &f);
    char line[256];
    int at = snprintf(line, sizeof line, "\n  %s:", name);
    if (f.modes > 0)
        at += snprintf(line + at, sizeof line - (size_t)at, " %d modes,", f.modes);
    if (f.terms_max >= 0 && f.terms_min < f.terms_max)
        at += snprintf(line + at, sizeof line - (size_t)at, " %d..%d terms, degree %d",
                       f.terms_min, f.terms_max, f.degree);
    else if (f.terms_max >= 0)
        at += snprintf(line + at, sizeof line - (size_t)at, " %d term%s, degree %d",
                       f.terms_max, f.terms_max == 1 ? "" : "s", f.degree);
    if (!isnan(f.validation) && f.validation > 0 && f.validation < ROUNDING)
        snprintf(line + at, sizeof line - (size_t)at, ", LOO < %g", ROUNDING);
    else if (!isnan(f.validation) && series)
        snprintf(line + at, sizeof line - (size_t)at, ", LOO <= %.3g (t = %g)", f.validation,
                 mq_study_time(mq_result_study(r), f.worst - first));
    else if (!isnan(f.validation))
        snprintf(line + at, sizeof line - (size_t)at, ", LOO %.3g", f.validation);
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
    int n = mq_study_samples(s), done = mq_study_done(s), pending = mq_study_pending(s);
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
                    n - done - pending);
    luaL_addvalue(&b);
    if (pending > 0) {
        lua_pushfstring(L, ", %d not run (interrupted)", pending);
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
    { "mean", result_mean },         { "var", result_var },
    { "std", result_std },           { "quantile", result_quantile },
    { "min", result_min },           { "max", result_max },
    { "probability", result_probability }, { "pdf", result_pdf },
    { "sample", result_sample },     { "sobol", result_sobol },
    { "loo", result_loo },           { "eval", result_eval },
    { "coefficients", result_coefficients }, { "terms", result_terms },
    { "times", result_times },       { "outputs", result_outputs },
    { "metrics", result_metrics },   { "inputs", result_inputs },
    { "points", result_points },
    { "failures", result_failures }, { "write_csv", result_write_csv },
    { "write_samples", result_write_samples }, { NULL, NULL },
};

/* Methods (upvalue 1), and the fields kind, method, status, samples, store, done,
 * nterms, cond, warning, description. */
static int result_index(lua_State *L)
{
    mq_result *r = lbind_check_result(L, 1);
    const char *key = lbind_text(L, 2, "result", "field");
    const mq_surrogate *sur = mq_result_surrogate(r);
    const mq_study *s = mq_result_study(r);
    if (strcmp(key, "kind") == 0)
        lua_pushstring(L, sur ? mq_surrogate_method(sur)->ops.surrogate->family : "montecarlo");
    else if (strcmp(key, "method") == 0 && sur)
        lua_pushstring(L, mq_surrogate_method(sur)->name);
    else if (strcmp(key, "status") == 0)
        lua_pushstring(L, mq_study_pending(s) > 0 ? "interrupted" : "completed");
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
    else if (strcmp(key, "warning") == 0 && sur && mq_surrogate_report(sur)->warning[0])
        lua_pushstring(L, mq_surrogate_report(sur)->warning);
    else if (strcmp(key, "warning") == 0 && !sur && mq_study_done(s) < 2)
        lua_pushfstring(L, "%d of %d samples done: %s", mq_study_done(s), mq_study_samples(s),
                        mq_study_done(s) == 0
                            ? "no statistic is defined (NaN)"
                            : "the mean is one sample's; spreads and standard errors need 2 "
                              "(NaN)");
    else if (strcmp(key, "warning") == 0 && !sur && mq_study_pending(s) > 0)
        lua_pushfstring(L, "interrupted: %d of %d samples done; the statistics are theirs",
                        mq_study_done(s), mq_study_samples(s));
    else if (strcmp(key, "description") == 0 && lbind_push_origin(L, 1) == LUA_TTABLE)
        lua_getfield(L, -1, "description"); /* a loaded result's, nil for the others */
    else if (strcmp(key, "method") == 0 || strcmp(key, "nterms") == 0 ||
             strcmp(key, "cond") == 0 || strcmp(key, "warning") == 0 ||
             strcmp(key, "description") == 0)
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
                                          "warning", "description", NULL };
    lbind_push_completion(L, RESULT_T, fields, NULL, 0);
    return 1;
}

void lbind_result_method(lua_State *L, const char *name, lua_CFunction fn)
{
    lbind_add_method(L, RESULT_T, name, fn);
}

void lbind_result_metatable(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__gc", result_gc }, { "__close", result_gc }, { "__tostring", result_tostring },
        { "__complete", result_complete }, { NULL, NULL },
    };
    luaL_newmetatable(L, RESULT_T);
    luaL_setfuncs(L, meta, 0);
    luaL_newlib(L, methods);
    lua_pushcclosure(L, result_index, 1);
    lua_setfield(L, -2, "__index");
    lbind_read_only(L, "result", "r:refit{...} and r:enrich{...} make new ones");
    lua_pop(L, 1);
}
