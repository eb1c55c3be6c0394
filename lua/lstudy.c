/*
 * lstudy.c - the result of an ensemble: a study (the outputs at every design
 * point) with a PCE fitted to it, or read as Monte Carlo samples. Queries
 * take an output name (a recorded channel, a metric, or "y" for a Lua
 * function) and, for a series, an optional time t (the nearest output time;
 * without it the answer is an array over time).
 *
 * Uservalue 1 holds the input names, in the order of the stochastic space;
 * uservalue 2 the result whose study a refit borrows.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lbind.h"

/* Surrogate samples drawn for quantiles and sample(): count and seed. */
enum { SURROGATE_SAMPLES = 20000 };
static const uint64_t SURROGATE_SEED = 0x5eed5eedu;

static study_box *check_study(lua_State *L, int idx)
{
    study_box *b = luaL_checkudata(L, idx, STUDY_T);
    if (!b->study)
        luaL_error(L, "result: already closed");
    return b;
}

static int study_gc(lua_State *L)
{
    study_box *b = luaL_checkudata(L, 1, STUDY_T);
    mq_pce_free(b->pce);
    mq_basis_free(b->basis);
    if (!b->borrowed)
        mq_study_free(b->study);
    free(b->work);
    b->work = NULL;
    b->pce = NULL;
    b->basis = NULL;
    b->study = NULL;
    return 0;
}

study_box *lbind_push_study(lua_State *L, const char *design, int ninputs, const mq_dist *dists,
                            int names_idx)
{
    names_idx = lua_absindex(L, names_idx);
    study_box *b = lua_newuserdatauv(L, sizeof *b + sizeof(mq_dist) * (size_t)ninputs, 2);
    memset(b, 0, sizeof *b);
    snprintf(b->design, sizeof b->design, "%s", design);
    b->ninputs = ninputs;
    memcpy(b->dists, dists, sizeof(mq_dist) * (size_t)ninputs);
    luaL_setmetatable(L, STUDY_T);
    lua_pushvalue(L, names_idx);
    lua_setiuservalue(L, -2, 1);
    return b;
}

/* What a query is about: the outputs it covers (one, or a series over
 * time) and whether it is a series. */
typedef struct {
    int first, count, series;
} target;

/* The output(s) named by argument 2, at the time of argument 3 if given. */
static target get_target(lua_State *L, const study_box *b, const char *fn)
{
    mq_error err;
    int series, index;
    if (mq_study_find(b->study, luaL_checkstring(L, 2), &series, &index, &err) != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    int nt = mq_study_times(b->study);
    target t = { series ? index * nt : mq_study_series(b->study) * nt + index, series ? nt : 1,
                 series };
    if (series && !lua_isnoneornil(L, 3)) {
        int k;
        if (mq_study_time_index(b->study, luaL_checknumber(L, 3), &k, &err) != MQ_OK)
            luaL_error(L, "%s: %s", fn, err.msg);
        t.first += k;
        t.count = 1;
        t.series = 0;
    }
    return t;
}

/* Push the values f(b, output) for the target: a number, or an array. */
static void push_values(lua_State *L, study_box *b, target t,
                        double (*f)(study_box *, int, double *), int want_se)
{
    if (!t.series) {
        double e = 0, v = f(b, t.first, &e);
        lua_pushnumber(L, v);
        if (want_se)
            lua_pushnumber(L, e);
        return;
    }
    lua_createtable(L, t.count, 0);
    if (want_se)
        lua_createtable(L, t.count, 0);
    for (int k = 0; k < t.count; k++) {
        double e = 0, v = f(b, t.first + k, &e);
        lua_pushnumber(L, v);
        lua_rawseti(L, want_se ? -3 : -2, k + 1);
        if (want_se) {
            lua_pushnumber(L, e);
            lua_rawseti(L, -2, k + 1);
        }
    }
}

/* Monte Carlo moments of output o over the done samples; which picks the
 * mean (0), variance (1) or standard deviation (2). */
static double mc_moment(study_box *b, int o, double *se, int which)
{
    if (!b->work && !(b->work = malloc(sizeof(double) * (size_t)mq_study_samples(b->study)))) {
        *se = NAN;
        return NAN;
    }
    int m = mq_study_column(b->study, o, b->work);
    mq_sample_stats st;
    mq_sample_stats_compute(b->work, m, &st);
    *se = which == 0 ? st.se_mean : which == 1 ? st.se_var : st.se_std;
    return which == 0 ? st.mean : which == 1 ? st.var : st.std;
}

static double mean_of(study_box *b, int o, double *se)
{
    return b->pce ? mq_pce_mean(b->pce, o) : mc_moment(b, o, se, 0);
}

static double var_of(study_box *b, int o, double *se)
{
    return b->pce ? mq_pce_variance(b->pce, o) : mc_moment(b, o, se, 1);
}

static double std_of(study_box *b, int o, double *se)
{
    return b->pce ? sqrt(mq_pce_variance(b->pce, o)) : mc_moment(b, o, se, 2);
}

static double loo_of(study_box *b, int o, double *se)
{
    (void)se;
    return mq_pce_loo(b->pce, o);
}

/* r:mean(name [, t]), r:var, r:std -> value (and its standard error for
 * Monte Carlo), or arrays over time. */
static int moment(lua_State *L, double (*f)(study_box *, int, double *), const char *fn)
{
    study_box *b = check_study(L, 1);
    target t = get_target(L, b, fn);
    push_values(L, b, t, f, b->pce == NULL);
    return b->pce ? 1 : 2;
}

static int study_mean(lua_State *L)
{
    return moment(L, mean_of, "mean");
}

static int study_var(lua_State *L)
{
    return moment(L, var_of, "var");
}

static int study_std(lua_State *L)
{
    return moment(L, std_of, "std");
}

static void need_pce(lua_State *L, const study_box *b, const char *fn)
{
    if (!b->pce)
        luaL_error(L, "%s: a Monte Carlo result has no surrogate (use a PCE result)", fn);
}

static int study_loo(lua_State *L)
{
    study_box *b = check_study(L, 1);
    need_pce(L, b, "loo");
    target t = get_target(L, b, "loo");
    push_values(L, b, t, loo_of, 0);
    return 1;
}

/* Samples of output o into y (room for SURROGATE_SAMPLES or the study's
 * samples): surrogate draws for a PCE, the done samples for Monte Carlo. */
static int draw(lua_State *L, study_box *b, int o, int n, double *y)
{
    if (!b->pce)
        return mq_study_column(b->study, o, y);
    mq_germ *germs = lua_newuserdatauv(L, sizeof(mq_germ) * (size_t)(b->ninputs + 1), 0);
    for (int k = 0; k < b->ninputs; k++)
        germs[k] = mq_dist_germ(&b->dists[k]);
    mq_design d;
    mq_error err;
    if (mq_design_sample(MQ_DESIGN_MC, germs, b->ninputs, n, SURROGATE_SEED, &d, &err) != MQ_OK)
        luaL_error(L, "%s", err.msg);
    for (int i = 0; i < n; i++)
        y[i] = mq_pce_eval(b->pce, o, d.xi + (size_t)i * (size_t)b->ninputs);
    mq_design_free(&d);
    lua_pop(L, 1);
    return n;
}

/* A single output (no series without t) for quantile and sample. */
static int single_output(lua_State *L, study_box *b, const char *fn)
{
    target t = get_target(L, b, fn);
    if (t.series)
        luaL_error(L, "%s: '%s' is a series: give a time t", fn, lua_tostring(L, 2));
    return t.first;
}

/* r:quantile(name, q [, t]) */
static int study_quantile(lua_State *L)
{
    study_box *b = check_study(L, 1);
    double q = luaL_checknumber(L, 3);
    if (!(q >= 0 && q <= 1))
        return luaL_error(L, "quantile: q: expected a number in [0, 1], got %f", q);
    lua_remove(L, 3); /* name, then t */
    int o = single_output(L, b, "quantile");
    int cap = b->pce ? SURROGATE_SAMPLES : mq_study_samples(b->study);
    double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)(2 * cap + 1), 0);
    int n = draw(L, b, o, cap, y);
    if (n < 1)
        return luaL_error(L, "quantile: no done sample");
    lua_pushnumber(L, mq_sample_quantile(y, n, q, y + cap));
    return 1;
}

/* r:sample(name [, t]) -> the samples of an output (surrogate draws for a
 * PCE), for histograms, densities and higher moments. */
static int study_sample(lua_State *L)
{
    study_box *b = check_study(L, 1);
    int o = single_output(L, b, "sample");
    int cap = b->pce ? SURROGATE_SAMPLES : mq_study_samples(b->study);
    double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)(cap + 1), 0);
    int n = draw(L, b, o, cap, y);
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        lua_pushnumber(L, y[i]);
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

/* r:sobol(name [, t]) -> { first = { input = S }, total = { input = ST } },
 * each value an array over time for a series without t. */
static int study_sobol(lua_State *L)
{
    study_box *b = check_study(L, 1);
    need_pce(L, b, "sobol");
    target t = get_target(L, b, "sobol");
    int d = b->ninputs;
    double *S = lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)d, 0), *ST = S + d;
    lua_getiuservalue(L, 1, 1);
    int names = lua_gettop(L);
    lua_createtable(L, 0, 2);
    lua_newtable(L);
    lua_newtable(L);
    int first = lua_gettop(L) - 1, total = first + 1;
    for (int k = 0; k < t.count; k++) {
        mq_pce_sobol(b->pce, t.first + k, S, ST);
        for (int j = 0; j < d; j++) {
            lua_rawgeti(L, names, j + 1);
            const char *nm = lua_tostring(L, -1);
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
            lua_pop(L, 1);
        }
    }
    lua_setfield(L, first - 1, "total");
    lua_setfield(L, first - 1, "first");
    return 1;
}

/* r:coefficients(name [, t]) -> the PCE coefficients (one output). */
static int study_coefficients(lua_State *L)
{
    study_box *b = check_study(L, 1);
    need_pce(L, b, "coefficients");
    int o = single_output(L, b, "coefficients");
    int P = mq_basis_size(b->basis);
    const double *c = mq_pce_coefficients(b->pce, o);
    lua_createtable(L, P, 0);
    for (int j = 0; j < P; j++) {
        lua_pushnumber(L, c[j]);
        lua_rawseti(L, -2, j + 1);
    }
    return 1;
}

/* r:terms() -> { {degrees of term 1}, ... } in the order of coefficients */
static int study_terms(lua_State *L)
{
    study_box *b = check_study(L, 1);
    need_pce(L, b, "terms");
    int P = mq_basis_size(b->basis), d = mq_basis_dim(b->basis);
    lua_createtable(L, P, 0);
    for (int j = 0; j < P; j++) {
        const int *a = mq_basis_term(b->basis, j);
        lua_createtable(L, d, 0);
        for (int k = 0; k < d; k++) {
            lua_pushinteger(L, a[k]);
            lua_rawseti(L, -2, k + 1);
        }
        lua_rawseti(L, -2, j + 1);
    }
    return 1;
}

/* r:eval(xi) -> { output = value or array over time } at germ point xi */
static int study_eval(lua_State *L)
{
    study_box *b = check_study(L, 1);
    need_pce(L, b, "eval");
    luaL_checktype(L, 2, LUA_TTABLE);
    int d = b->ninputs;
    if (luaL_len(L, 2) != d)
        return luaL_error(L, "eval: xi: expected a table of %d germ values, got %d", d,
                          (int)luaL_len(L, 2));
    double *xi = lua_newuserdatauv(L, sizeof(double) * (size_t)d, 0);
    for (int k = 0; k < d; k++) {
        if (lua_geti(L, 2, k + 1) != LUA_TNUMBER)
            return luaL_error(L, "eval: xi[%d]: expected a number, got %s", k + 1,
                              luaL_typename(L, -1));
        xi[k] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
    const mq_study *s = b->study;
    int nt = mq_study_times(s), ns = mq_study_series(s), nm = mq_study_scalars(s);
    lua_createtable(L, 0, ns + nm);
    for (int j = 0; j < ns; j++) {
        lua_createtable(L, nt, 0);
        for (int k = 0; k < nt; k++) {
            lua_pushnumber(L, mq_pce_eval(b->pce, j * nt + k, xi));
            lua_rawseti(L, -2, k + 1);
        }
        lua_setfield(L, -2, mq_study_series_name(s, j));
    }
    for (int m = 0; m < nm; m++) {
        lua_pushnumber(L, mq_pce_eval(b->pce, ns * nt + m, xi));
        lua_setfield(L, -2, mq_study_scalar_name(s, m));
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

static int study_outputs(lua_State *L)
{
    push_names(L, check_study(L, 1)->study, 2);
    return 1;
}

static int study_metrics(lua_State *L)
{
    push_names(L, check_study(L, 1)->study, 1);
    return 1;
}

static int study_times(lua_State *L)
{
    const mq_study *s = check_study(L, 1)->study;
    int nt = mq_study_times(s);
    lua_createtable(L, nt, 0);
    for (int k = 0; k < nt; k++) {
        lua_pushnumber(L, mq_study_time(s, k));
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

static int study_inputs(lua_State *L)
{
    check_study(L, 1);
    lua_getiuservalue(L, 1, 1);
    int n = (int)luaL_len(L, -1);
    lua_createtable(L, n, 0);
    for (int k = 1; k <= n; k++) {
        lua_rawgeti(L, -2, k);
        lua_rawseti(L, -2, k);
    }
    return 1;
}

/* r:failures() -> { {sample = i, reason = "..."}, ... } */
static int study_failures(lua_State *L)
{
    const mq_study *s = check_study(L, 1)->study;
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

/* Open path for writing or raise an error naming it. */
static FILE *open_out(lua_State *L, const char *fn, const char *path)
{
    FILE *f = fopen(path, "w");
    if (!f)
        luaL_error(L, "%s: path: cannot write '%s'", fn, path);
    return f;
}

/* r:write_csv(path [, {series names}]) -> path: moments over time, columns
 * t, <name>_mean, <name>_std, then <name>_loo (PCE) or <name>_mean_se,
 * <name>_std_se (Monte Carlo). */
static int study_write_csv(lua_State *L)
{
    study_box *b = check_study(L, 1);
    const char *path = luaL_checkstring(L, 2);
    const mq_study *s = b->study;
    int ns = mq_study_series(s), nt = mq_study_times(s), n = 0;
    int wanted = lua_istable(L, 3) ? (int)luaL_len(L, 3) : ns;
    int *pick = lua_newuserdatauv(L, sizeof(int) * (size_t)(wanted + 1), 0);
    if (lua_istable(L, 3)) {
        for (int k = 1; k <= wanted; k++) {
            lua_geti(L, 3, k);
            int series, index;
            mq_error err;
            if (!lua_isstring(L, -1) ||
                mq_study_find(s, lua_tostring(L, -1), &series, &index, &err) != MQ_OK || !series)
                return luaL_error(L, "write_csv: names[%d]: expected the name of a series, got %s",
                                  k, lua_isstring(L, -1) ? lua_tostring(L, -1)
                                                         : luaL_typename(L, -1));
            lua_pop(L, 1);
            pick[n++] = index;
        }
    } else {
        for (int j = 0; j < ns; j++)
            pick[n++] = j;
    }
    FILE *f = open_out(L, "write_csv", path);
    fputs("t", f);
    for (int j = 0; j < n; j++) {
        const char *nm = mq_study_series_name(s, pick[j]);
        if (b->pce)
            fprintf(f, ",%s_mean,%s_std,%s_loo", nm, nm, nm);
        else
            fprintf(f, ",%s_mean,%s_std,%s_mean_se,%s_std_se", nm, nm, nm, nm);
    }
    fputc('\n', f);
    for (int k = 0; k < nt; k++) {
        fprintf(f, "%.10g", mq_study_time(s, k));
        for (int j = 0; j < n; j++) {
            int o = pick[j] * nt + k;
            double se_m = 0, se_s = 0, m = mean_of(b, o, &se_m), sd = std_of(b, o, &se_s);
            if (b->pce)
                fprintf(f, ",%.12g,%.12g,%.6g", m, sd, mq_pce_loo(b->pce, o));
            else
                fprintf(f, ",%.12g,%.12g,%.6g,%.6g", m, sd, se_m, se_s);
        }
        fputc('\n', f);
    }
    if (fclose(f) != 0)
        return luaL_error(L, "write_csv: path: error writing '%s'", path);
    lua_pushvalue(L, 2);
    return 1;
}

/* r:write_samples(path) -> path: one line per sample: its number, state,
 * germ values, physical input values, metrics, then every series value as
 * <name>@<t>. */
static int study_write_samples(lua_State *L)
{
    study_box *b = check_study(L, 1);
    const char *path = luaL_checkstring(L, 2);
    const mq_study *s = b->study;
    int d = b->ninputs, ns = mq_study_series(s), nt = mq_study_times(s);
    int nm = mq_study_scalars(s), n = mq_study_samples(s), nout = mq_study_outputs(s);
    double *col = lua_newuserdatauv(L, sizeof(double) * (size_t)n * (size_t)(nout + 1), 0);
    for (int o = 0; o < nout; o++) /* every sample of every output, done or not */
        for (int i = 0; i < n; i++)
            col[(size_t)o * (size_t)n + (size_t)i] = NAN;
    lua_getiuservalue(L, 1, 1);
    int names = lua_gettop(L);
    FILE *f = open_out(L, "write_samples", path);
    fputs("sample,state", f);
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; k < d; k++) {
            lua_rawgeti(L, names, k + 1);
            fprintf(f, pass ? ",%s" : ",xi:%s", lua_tostring(L, -1));
            lua_pop(L, 1);
        }
    for (int m = 0; m < nm; m++)
        fprintf(f, ",%s", mq_study_scalar_name(s, m));
    for (int j = 0; j < ns; j++)
        for (int k = 0; k < nt; k++)
            fprintf(f, ",%s@%.10g", mq_study_series_name(s, j), mq_study_time(s, k));
    fputc('\n', f);
    double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)(n + 1), 0);
    for (int o = 0; o < nout; o++) {
        int m = mq_study_column(s, o, y);
        for (int i = 0, r = 0; i < n && r < m; i++)
            if (mq_study_state(s, i) == 1)
                col[(size_t)o * (size_t)n + (size_t)i] = y[r++];
    }
    for (int i = 0; i < n; i++) {
        int st = mq_study_state(s, i);
        const double *xi = mq_study_point(s, i);
        fprintf(f, "%d,%s", i + 1, st == 1 ? "done" : st < 0 ? "failed" : "pending");
        for (int k = 0; k < d; k++)
            fprintf(f, ",%.17g", xi[k]);
        for (int k = 0; k < d; k++)
            fprintf(f, ",%.17g", mq_dist_value(&b->dists[k], xi[k]));
        for (int m = 0; m < nm; m++)
            fprintf(f, ",%.15g", col[(size_t)(ns * nt + m) * (size_t)n + (size_t)i]);
        for (int o = 0; o < ns * nt; o++)
            fprintf(f, ",%.15g", col[(size_t)o * (size_t)n + (size_t)i]);
        fputc('\n', f);
    }
    if (fclose(f) != 0)
        return luaL_error(L, "write_samples: path: error writing '%s'", path);
    lua_pushvalue(L, 2);
    return 1;
}

static int study_tostring(lua_State *L)
{
    study_box *b = luaL_checkudata(L, 1, STUDY_T);
    if (!b->study) {
        lua_pushliteral(L, "study (closed)");
        return 1;
    }
    const mq_study *s = b->study;
    int n = mq_study_samples(s), done = mq_study_done(s);
    char head[96];
    if (b->pce)
        snprintf(head, sizeof head, "pce: %d terms", mq_basis_size(b->basis));
    else
        snprintf(head, sizeof head, "montecarlo");
    lua_pushfstring(L, "%s, %d samples (%s), %d inputs, %d series x %d times + %d scalars; "
                       "%d done, %d failed", head, n, b->design, b->ninputs, mq_study_series(s),
                    mq_study_times(s), mq_study_scalars(s), done, n - done);
    return 1;
}

static const luaL_Reg methods[] = {
    { "mean", study_mean },         { "var", study_var },
    { "std", study_std },           { "quantile", study_quantile },
    { "sample", study_sample },     { "sobol", study_sobol },
    { "loo", study_loo },           { "eval", study_eval },
    { "coefficients", study_coefficients }, { "terms", study_terms },
    { "times", study_times },       { "outputs", study_outputs },
    { "metrics", study_metrics },   { "inputs", study_inputs },
    { "failures", study_failures }, { "write_csv", study_write_csv },
    { "write_samples", study_write_samples }, { "refit", lbind_refit }, { NULL, NULL },
};

/* Methods, and the fields kind, samples, done, nterms, cond. */
static int study_index(lua_State *L)
{
    study_box *b = check_study(L, 1);
    const char *key = luaL_checkstring(L, 2);
    if (strcmp(key, "kind") == 0)
        lua_pushstring(L, b->pce ? "pce" : "montecarlo");
    else if (strcmp(key, "samples") == 0)
        lua_pushinteger(L, mq_study_samples(b->study));
    else if (strcmp(key, "done") == 0)
        lua_pushinteger(L, mq_study_done(b->study));
    else if (strcmp(key, "nterms") == 0 || strcmp(key, "cond") == 0) {
        if (!b->pce)
            lua_pushnil(L); /* a Monte Carlo result has no expansion */
        else if (key[0] == 'n')
            lua_pushinteger(L, mq_basis_size(b->basis));
        else
            lua_pushnumber(L, b->cond);
    } else if (lua_getfield(L, lua_upvalueindex(1), key) == LUA_TNIL)
        return luaL_error(L, "result: no field or method '%s'", key);
    return 1;
}

/* __complete: fields and methods, for TAB completion. */
static int study_complete(lua_State *L)
{
    static const char *const fields[] = { "kind", "samples", "done", "nterms", "cond", NULL };
    const char *names[32];
    int n = 0;
    for (const luaL_Reg *r = methods; r->name && n < 32; r++)
        names[n++] = r->name;
    lbind_push_names(L, fields, names, n);
    return 1;
}

void lbind_study_metatable(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__gc", study_gc }, { "__tostring", study_tostring },
        { "__complete", study_complete }, { NULL, NULL },
    };
    luaL_newmetatable(L, STUDY_T);
    luaL_setfuncs(L, meta, 0);
    luaL_newlib(L, methods);
    lua_pushcclosure(L, study_index, 1);
    lua_setfield(L, -2, "__index");
    lua_pop(L, 1);
}
