/*
 * lstatistics.c - the statistics of a result's outputs, from its Monte
 * Carlo samples or its surrogate (the core's mq_result): r:mean, r:var and
 * r:std with their standard errors or a bootstrap interval, r:min and
 * r:max, r:quantile with its interval, r:probability of an output beyond a
 * threshold, r:pdf (a kernel density estimate) and r:sample.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "lenrich.h"
#include "lquery.h"
#include "lresult.h"
#include "lstatistics.h"
#include "lutil.h"

const lbind_options lbind_moment_options[3] = {
    { "mean", "r:mean(name [, t] [, {...}])",
      "the mean of an output, with its standard error (Monte Carlo) or, given options, the "
      "bootstrap interval of a surrogate's", lbind_bootstrap_options, LBIND_BOOTSTRAP_OPTIONS },
    { "var", "r:var(name [, t] [, {...}])",
      "the variance of an output, with its standard error (Monte Carlo) or, given options, the "
      "bootstrap interval of a surrogate's", lbind_bootstrap_options, LBIND_BOOTSTRAP_OPTIONS },
    { "std", "r:std(name [, t] [, {...}])",
      "the standard deviation of an output, with its standard error (Monte Carlo) or, given "
      "options, the bootstrap interval of a surrogate's", lbind_bootstrap_options,
      LBIND_BOOTSTRAP_OPTIONS },
};

/* r:mean(name [, t] [, { bootstrap =, ci = }]), r:var, r:std -> value
 * (and its standard error for Monte Carlo, or a surrogate's bootstrap
 * interval), or arrays over time. */
static int moment(lua_State *L, query_statistic f, int which)
{
    const char *fn = lbind_moment_options[which].fn;
    mq_result *r = lbind_check_result(L, 1);
    int opts = lbind_trailing_options(L, 3, 4);
    if (!opts) {
        query_target t = lbind_get_target(L, r, fn);
        lbind_query_notes(L, 1, t, fn);
        int mc = mq_result_surrogate(r) == NULL;
        lbind_push_statistic(L, r, t, f, mc, fn);
        return mc ? 2 : 1;
    }
    lua_insert(L, 1); /* the options below r, out of the target's arguments */
    lbind_check_args(L, 2, 2, fn, "(name [, t] [, options])");
    query_target t = lbind_target_at(L, r, fn, 3, 4);
    lbind_query_notes(L, 2, t, fn);
    int d = mq_study_dim(mq_result_study(r));
    double *b = lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)(2 + 2 * d), 0);
    lbind_bootstrap_of(L, r, t, 1, &lbind_moment_options[which], b, b + 2 + 2 * d);
    double v = lbind_statistic_of(L, r, t.first, f, NULL, fn), var_lo = b[1],
           var_hi = b[2 + 2 * d + 1];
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
    return moment(L, mq_result_mean, 0);
}

static int result_var(lua_State *L)
{
    return moment(L, mq_result_var, 1);
}

static int result_std(lua_State *L)
{
    return moment(L, mq_result_std, 2);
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
static int range_end(lua_State *L, query_statistic f, const char *fn)
{
    mq_result *r = lbind_check_result(L, 1);
    if (mq_result_surrogate(r))
        return luaL_error(L, "%s: expected a Monte Carlo result, got a surrogate (its "
                             "r:quantile(name, 0) and 1 are its draws' extremes)", fn);
    lbind_push_statistic(L, r, lbind_get_target(L, r, fn), f, 0, fn);
    lbind_note_shard(L, 1, fn);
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

/* The options of r:quantile. */
static const lbind_option draw_options[] = {
    { .name = "draws", .kind = OPT_INTEGER, .min = 1, .max = MQ_MAX_DRAWS,
      .doc = "a surrogate's random draws (by default 20000, or 100 beyond the most extreme "
             "quantile)" },
    { .name = "ci", .kind = OPT_NUMBER, .def = "0.95", .min = 0, .max = 1,
      .flags = OPT_MIN_OPEN | OPT_MAX_OPEN, .doc = "the level of the interval" },
    { .name = "bootstrap", .kind = OPT_INTEGER, .min = 0, .max = 100000,
      .doc = "a surrogate's refits to resamplings of its samples, whose spread joins its "
             "interval (by default 200 for one q of one output, else no interval; 0: the "
             "draws' noise alone)" },
    { .name = "seed", .kind = OPT_INTEGER, .def = "1", .doc = "seed of the resamplings" },
    { .name = "refine", .kind = OPT_INTEGER, .min = 0, .max = 100000,
      .doc = "the most model runs one quantile of one output may add where the surrogate "
             "cannot tell the side of it (active learning; by default the result's samples "
             "when its model is at hand; 0: none)" },
    { .name = "batch", .kind = OPT_INTEGER, .def = "20", .min = 1, .max = 10000,
      .doc = "the runs a refinement adds per step" },
};
enum { D_DRAWS, D_CI, D_BOOTSTRAP, D_SEED, D_REFINE, D_BATCH };
/* A surrogate quantile's refits by default, as a probability's. */
enum { DEFAULT_REFITS = 200 };
const lbind_options lbind_quantile_options = {
    "quantile", "r:quantile(name, q or {q...} [, t] [, {...}])",
    "the q-quantile of an output, with Monte Carlo's distribution-free interval, or for a "
    "surrogate's one q of one output an interval with its own error, refined by running "
    "its model where it cannot tell",
    draw_options, LBIND_COUNT(draw_options)
};
static const lbind_option probability_options[] = {
    { .name = "draws", .kind = OPT_INTEGER, .min = 1, .max = MQ_MAX_DRAWS,
      .doc = "a surrogate's random draws (by default 10^5)" },
    { .name = "ci", .kind = OPT_NUMBER, .def = "0.95", .min = 0, .max = 1,
      .flags = OPT_MIN_OPEN | OPT_MAX_OPEN, .doc = "the level of the interval" },
    { .name = "bootstrap", .kind = OPT_INTEGER, .def = "200", .min = 0, .max = 100000,
      .doc = "a surrogate's refits to resamplings of its samples, whose spread joins the "
             "interval (0: the draws' noise alone)" },
    { .name = "seed", .kind = OPT_INTEGER,
      .doc = "seed of a surrogate's draws and resamplings (by default the run's)" },
    { .name = "refine", .kind = OPT_INTEGER, .min = 0, .max = 100000,
      .doc = "the most model runs a surrogate's probability may add where the surrogate "
             "cannot tell the side of the threshold (active learning; by default the "
             "result's samples when its model is at hand; 0: none)" },
    { .name = "batch", .kind = OPT_INTEGER, .def = "20", .min = 1, .max = 10000,
      .doc = "the runs a refinement adds per step" },
};
enum { PR_DRAWS, PR_CI, PR_BOOTSTRAP, PR_SEED, PR_REFINE, PR_BATCH };
const lbind_options lbind_probability_options = {
    "probability", "r:probability(name, \"<\" or \">\", threshold [, t] [, {...}])",
    "the probability that an output lies beyond the threshold, its interval (a surrogate's "
    "with its own error) and how it was found", probability_options,
    LBIND_COUNT(probability_options)
};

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

/* Say on stderr how a refinement ended (fn's note, what to do). */
static void note_refined(const mq_refine_report *rep, int budget, const char *fn)
{
    if (rep->status == MQ_REFINE_SETTLED && rep->runs == 0)
        return; /* the surrogate was already trustworthy there: nothing to say */
    if (rep->status == MQ_REFINE_SETTLED && rep->variance)
        fprintf(stderr, "%s: refined by %d model runs: the prediction variance leaves no "
                "draw's side of the threshold uncertain (U >= %g)\n", fn, rep->runs,
                MQ_REFINE_CERTAIN_U);
    else if (rep->status == MQ_REFINE_SETTLED)
        fprintf(stderr, "%s: refined by %d model runs: the surrogate's error no longer widens "
                "the interval\n", fn, rep->runs);
    else if (rep->status == MQ_REFINE_BUDGET)
        fprintf(stderr, "%s: refined by %d model runs, the budget: the surrogate still cannot "
                "tell the side of the threshold everywhere; its interval includes that (a "
                "larger refine = goes on)\n", fn, rep->runs);
    else
        fprintf(stderr, "%s: refinement interrupted after %d model runs of at most %d\n", fn,
                rep->runs, budget);
}

/* For an unrefined surrogate answer beyond every run (mq_study_none_beyond):
 * say so on stderr and set beyond = true in the table on top. */
static void caution_beyond(lua_State *L, const char *fn)
{
    fprintf(stderr, "%s: caution: beyond every run's value, where the surrogate's tail is its "
            "extrapolation and its interval may not hold the answer; refine = n runs the "
            "model there\n", fn);
    lua_pushboolean(L, 1);
    lua_setfield(L, -2, "beyond");
}

/* The option refine (n, or -1 when not given) read at idx. */
static int refine_option(lua_State *L, int idx)
{
    return lua_isnil(L, idx) ? -1 : (int)lua_tointeger(L, idx);
}

/* The budget of a refinement: the option n, or when not given (-1) the
 * result's samples when its model is at hand and `one` (one answer of one
 * output of a surrogate) is true, else 0. */
static int refine_budget(lua_State *L, int n, int ridx, int one, const char *fn)
{
    if (n >= 0) {
        if (n > 0 && !one)
            luaL_error(L, "%s: refine: refines one answer of one output of a surrogate: give "
                          "one q in (0, 1) and, for a series, a time t", fn);
        return n;
    }
    if (!one || !lbind_can_refine(L, ridx))
        return 0;
    return mq_study_samples(mq_result_study(lbind_check_result(L, ridx)));
}

/* Refine the answer (a probability beyond threshold, or the quantile at
 * level > 0) of output o of the result at ridx within budget, if any:
 * pushes the result that answers (the refined one, or the result itself)
 * and notes on stderr how it ended. */
static void refine_answer(lua_State *L, int ridx, int o, int above, double threshold,
                          double level, const mq_draw_options *opt, int budget, int batch,
                          mq_refine_report *rep, const char *fn)
{
    mq_refine_options ref = { budget, batch, 0 };
    *rep = (mq_refine_report){ MQ_REFINE_SETTLED, 0, 0, 0, NAN };
    if (budget <= 0) {
        lua_pushvalue(L, ridx);
        return;
    }
    lbind_refine(L, ridx, o, above, threshold, level, opt, &ref, rep, fn);
    note_refined(rep, budget, fn);
}

/* Into the table on top: the refined result at `at`, its runs added and
 * how the refinement ended. */
static void set_refined(lua_State *L, int at, const mq_refine_report *rep)
{
    static const char *const statuses[] = { "settled", "budget", "interrupted" };
    lua_pushvalue(L, at);
    lua_setfield(L, -2, "refined");
    lua_pushinteger(L, rep->runs);
    lua_setfield(L, -2, "runs");
    lua_pushstring(L, statuses[rep->status]);
    lua_setfield(L, -2, "refine");
    lua_pushstring(L, rep->variance ? "variance" : "bootstrap");
    lua_setfield(L, -2, "judge");
    if (!isnan(rep->min_u)) {
        lua_pushnumber(L, rep->min_u);
        lua_setfield(L, -2, "min_u");
    }
}

/* r:quantile(name, q [, t] [, { draws =, ci =, bootstrap =, seed =,
 * refine =, batch = }]) -> the q-quantile (q a number, or an array of
 * them: then an array, one per q), an array over time for a series
 * without t; for Monte Carlo also the bounds of its distribution-free
 * interval at level ci (0.95), by order statistics; for a surrogate, of
 * one q of one output, the bounds of the interval of its draws and
 * refits, and a table of its bootstrap and refinement (refined =, runs =,
 * refine =); of more, those bounds given a bootstrap. */
static int result_quantile(lua_State *L)
{
    const char *fn = "quantile";
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, fn);
    int given = lbind_trailing_options(L, 4, 5);
    int o = lbind_options_read(L, given, &lbind_quantile_options);
    int draws = (int)lua_tointeger(L, o + D_DRAWS), batch = (int)lua_tointeger(L, o + D_BATCH);
    double ci = lua_tonumber(L, o + D_CI);
    int bootstrap = lua_isnil(L, o + D_BOOTSTRAP) ? -1 : (int)lua_tointeger(L, o + D_BOOTSTRAP);
    uint64_t seed = (uint64_t)lua_tointeger(L, o + D_SEED);
    int refine = refine_option(L, o + D_REFINE);
    lua_settop(L, given ? given - 1 : o - 1);
    lbind_check_args(L, 1, 3, fn, "(name, q [, t] [, options])");
    if (lua_isnoneornil(L, 3))
        return luaL_error(L, "%s: q: expected a number or an array of numbers, got no value",
                          fn);
    lua_settop(L, 4);
    query_target t = lbind_target_at(L, r, fn, 2, 4);
    lbind_query_notes(L, 1, t, fn);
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
    /* one answer of one output of a surrogate, within the draws' extremes */
    int one = !mc && !many && t.count == 1 && q[0] > 0 && q[0] < 1;
    int budget = refine_budget(L, refine, 1, one, fn);
    if (one && bootstrap < 0)
        bootstrap = DEFAULT_REFITS;
    int bands = mc || bootstrap >= 0; /* the interval's bounds too */
    mq_refine_report rep;
    mq_draw_options opt = { .level = ci, .draws = draws, .bootstrap = bootstrap, .seed = seed };
    refine_answer(L, 1, t.first, 0, 0, q[0], &opt, budget, batch, &rep, fn);
    r = lbind_check_result(L, -1);
    int at = lua_gettop(L);
    if (!mc && bootstrap >= 0) {
        if (t.count != 1)
            return luaL_error(L, "%s: bootstrap: refits one output at a time: give a time t", fn);
        if (mq_result_quantile_interval(r, t.first, nq, q, &opt, v, lo, hi, &err) != MQ_OK)
            return luaL_error(L, "%s: %s", fn, err.msg);
    } else if (mq_result_quantiles(r, t.first, t.count, nq, q, draws, v, &err) != MQ_OK) {
        return luaL_error(L, "%s: %s", fn, err.msg);
    }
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
    for (int which = 0; which < (bands ? 3 : 1); which++) {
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
    if (!one)
        return bands ? 3 : 1;
    lua_createtable(L, 0, 5);
    lua_pushinteger(L, bootstrap);
    lua_setfield(L, -2, "bootstrap");
    if (budget > 0)
        set_refined(L, at, &rep);
    else if (mq_study_none_beyond(mq_result_study(r), t.first, q[0] > 0.5, v[0]))
        caution_beyond(L, fn);
    return 4;
}

/* r:probability(name, "<" or ">", threshold [, t] [, { draws =, ci =,
 * bootstrap =, seed =, refine =, batch = }]) -> p, lo, hi, { method =,
 * draws =, beta =, validation =, bootstrap =, draws_lo =, draws_hi =,
 * local_error =, design_point =, refined =, runs =, refine = }: the
 * probability that one output lies beyond the threshold, its interval at
 * level ci (0.95), and how it was found; for a surrogate, of it refined by
 * at most `refine` model runs (by default its samples when its model is at
 * hand; the refined result kept as refined). */
static int result_probability(lua_State *L)
{
    const char *fn = "probability";
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, fn);
    int given = lbind_trailing_options(L, 5, 6);
    int o = lbind_options_read(L, given, &lbind_probability_options);
    mq_draw_options opt = {
        .level = lua_tonumber(L, o + PR_CI), .draws = (long)lua_tointeger(L, o + PR_DRAWS),
        .bootstrap = (int)lua_tointeger(L, o + PR_BOOTSTRAP),
        .seed = lua_isnil(L, o + PR_SEED) ? mq_result_draw_seed(r)
                                          : (uint64_t)lua_tointeger(L, o + PR_SEED) };
    int batch = (int)lua_tointeger(L, o + PR_BATCH), refine = refine_option(L, o + PR_REFINE);
    lua_settop(L, given ? given - 1 : o - 1);
    lbind_check_args(L, 1, 4, fn, "(name, \"<\" or \">\", threshold [, t] [, options])");
    const char *op = lbind_text(L, 3, fn, "comparison");
    if (strcmp(op, "<") != 0 && strcmp(op, ">") != 0)
        return luaL_error(L, "%s: comparison: expected \"<\" or \">\", got \"%s\"", fn, op);
    double threshold = lbind_check_number(L, 4, fn, "threshold");
    lua_settop(L, 5);
    query_target t = lbind_target_at(L, r, fn, 2, 5);
    if (t.series)
        return luaL_error(L, "%s: '%s' is a series: give a time t", fn, lua_tostring(L, 2));
    lbind_query_notes(L, 1, t, fn);
    int budget = refine_budget(L, refine, 1, 1, fn);
    mq_refine_report refined; /* the refined result answers, and is kept in the table */
    refine_answer(L, 1, t.first, op[0] == '>', threshold, 0, &opt, budget, batch, &refined, fn);
    r = lbind_check_result(L, -1);
    int at = lua_gettop(L);
    mq_probability pr;
    mq_error err;
    if (mq_result_probability(r, t.first, op[0] == '>', threshold, &opt, &pr, &err) != MQ_OK)
        return luaL_error(L, "%s: %s", fn, err.msg);
    static const char *const methods[] = { "samples", "draws", "importance sampling" };
    lua_pushnumber(L, pr.p);
    lua_pushnumber(L, pr.lo);
    lua_pushnumber(L, pr.hi);
    lua_createtable(L, 0, 8);
    lua_pushstring(L, methods[pr.method]);
    lua_setfield(L, -2, "method");
    lua_pushinteger(L, pr.draws);
    lua_setfield(L, -2, "draws");
    if (!isnan(pr.validation)) {
        lua_pushnumber(L, pr.validation);
        lua_setfield(L, -2, "validation");
    }
    if (pr.method != MQ_PROBABILITY_SAMPLES) {
        lua_pushinteger(L, pr.bootstrap);
        lua_setfield(L, -2, "bootstrap");
        lua_pushnumber(L, pr.draws_lo);
        lua_setfield(L, -2, "draws_lo");
        lua_pushnumber(L, pr.draws_hi);
        lua_setfield(L, -2, "draws_hi");
        if (!isnan(pr.local_error)) {
            lua_pushnumber(L, pr.local_error);
            lua_setfield(L, -2, "local_error");
        }
        if (!isnan(pr.uncertain)) {
            lua_pushnumber(L, pr.uncertain);
            lua_setfield(L, -2, "uncertain");
        }
    }
    if (budget > 0)
        set_refined(L, at, &refined);
    else if (mq_result_surrogate(r) &&
             mq_study_none_beyond(mq_result_study(r), t.first, op[0] == '>', threshold))
        caution_beyond(L, fn);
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

static const lbind_option pdf_options[] = {
    { .name = "points", .kind = OPT_INTEGER, .def = "200", .min = 2, .max = 100000,
      .doc = "the grid's points, over the values' range widened by 3 h" },
    { .name = "bandwidth", .kind = OPT_NUMBER, .min = 0, .max = HUGE_VAL,
      .flags = OPT_MIN_OPEN, .doc = "the kernel's bandwidth h (default: Silverman's rule)" },
    { .name = "at", .kind = OPT_NUMBERS, .most = 100000,
      .doc = "the points of the estimate, instead of the grid" },
};
enum { P_POINTS, P_BANDWIDTH, P_AT };
const lbind_options lbind_pdf_options = {
    "pdf", "r:pdf(name [, t] [, {...}])",
    "a Gaussian kernel density estimate of one output from r:sample's values: { x =, "
    "density =, bandwidth = }", pdf_options, LBIND_COUNT(pdf_options)
};

/* r:pdf(name [, t] [, { points = 200, bandwidth =, at = {...} }]) -> { x =
 * {...}, density = {...}, bandwidth = h }: a Gaussian kernel density
 * estimate of one output from r:sample's values, by Silverman's rule of
 * thumb unless a bandwidth is given, on a grid over the values' range
 * widened by 3 h, or at the points `at`. */
static int result_pdf(lua_State *L)
{
    const char *fn = lbind_pdf_options.fn;
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, fn);
    int opts = lbind_trailing_options(L, 3, 4);
    if (opts)
        lua_insert(L, 1); /* the options below r, out of the target's arguments */
    int base = opts ? 1 : 0;
    lbind_check_args(L, 1 + base, 2, fn, "(name [, t] [, options])");
    lua_settop(L, 3 + base);
    int o = lbind_options_read(L, opts ? 1 : 0, &lbind_pdf_options);
    query_target t = lbind_target_at(L, r, fn, 2 + base, 3 + base);
    if (t.count != 1)
        return luaL_error(L, "%s: '%s' is a series: give a time t", fn,
                          lua_tostring(L, 2 + base));
    lbind_query_notes(L, 1 + base, t, fn);
    int room = mq_result_sample_room(r), m = (int)lua_tointeger(L, o + P_POINTS);
    double h = lua_tonumber(L, o + P_BANDWIDTH); /* 0: Silverman's */
    int given = !lua_isnil(L, o + P_AT);
    if (given)
        m = (int)luaL_len(L, o + P_AT);
    int at_idx = o + P_AT;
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
            lua_rawgeti(L, at_idx, j + 1);
            x[j] = lua_tonumber(L, -1);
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
    int o = lbind_single_output(L, r, "sample");
    int room = mq_result_sample_room(r);
    double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)(room + 1), 0);
    mq_error err;
    int n = mq_result_sample(r, o, y, &err);
    if (n < 0)
        return luaL_error(L, "sample: %s", err.msg);
    lbind_note_shard(L, 1, "sample");
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        lua_pushnumber(L, y[i]);
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

void lbind_statistics_methods(lua_State *L)
{
    static const luaL_Reg methods[] = {
        { "mean", result_mean },         { "var", result_var },
        { "std", result_std },           { "quantile", result_quantile },
        { "min", result_min },           { "max", result_max },
        { "probability", result_probability }, { "pdf", result_pdf },
        { "sample", result_sample },     { NULL, NULL },
    };
    lbind_result_methods(L, methods);
}
