/*
 * lensemble.c - ensembles from Lua: a scenario or a Lua function run at
 * every point of a design by the engine (<mavuq/engine.h>), then fitted
 * by a surrogate method (s:surrogate{ method = ... }, s:pce{...},
 * uq.pce(f, inputs, {...})) or read as Monte Carlo (s:montecarlo{...},
 * uq.montecarlo(f, inputs, {...})). A scenario and a function take one
 * path: each is a source (lsource.c), and the options, designs,
 * checkpoints, shards and fits are the same for both.
 */
#include <stdio.h>

#include <lauxlib.h>

#include "lensemble.h"
#include "lfit.h"
#include "linterrupt.h"
#include "lmodel.h"
#include "lprogress.h"
#include "lreserved.h"
#include "lresume.h"
#include "lresult.h"
#include "lscenario.h"
#include "lshard.h"
#include "lsource.h"
#include "lutil.h"

static const mq_param mc_options[] = {
    { "samples", MQ_INTEGER, 1, 1000, NULL, 0, 2, 1e8, 0, "", NULL, "number of runs" },
    { "design", MQ_CHOICE, 1, 0, NULL, 0, 0, 3, 0, "", "mc|lhs|halton|sobol",
      "sampling design" },
    { "seed", MQ_INTEGER, 1, 1, NULL, 0, 0, 9007199254740992.0, 0, "", NULL,
      "seed of the sampling design" },
    { "threads", MQ_INTEGER, 1, 0, NULL, 0, 0, 1024, 0, "", NULL,
      "simulation threads (0: every core)" },
    { "store", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "samples|moments",
      "what the result keeps: every sample's outputs, or their moments alone (memory that "
      "does not grow with the samples; no quantiles, samples or fits)" },
};
static const mq_schema mc_schema = { mc_options, 5, NULL, 0 };
enum { M_SAMPLES, M_DESIGN, M_SEED, M_THREADS, M_STORE };
/* The design kinds of mc_options' choices. */
static const mq_design_kind mc_designs[] = { MQ_DESIGN_MC, MQ_DESIGN_LHS, MQ_DESIGN_HALTON,
                                             MQ_DESIGN_SOBOL };

/* The options of an ensemble read here rather than by a schema (a fit's,
 * with the method: lreserved.c). */
static const char *const own_keys[] = { "outputs", "scramble", "checkpoint", "checkpoint_every",
                                        NULL };

/* Where an ensemble's arguments are on the stack: the scenario or the
 * function, the function's inputs (0 for a scenario), the options table. */
typedef struct {
    int source, inputs, opts;
} ensemble_args;

mq_params *lbind_read_options(lua_State *L, int idx, const mq_schema *schema, const char *fn)
{
    lbind_opt_table(L, idx, fn, "options");
    model *m = lbind_push_model(L, NULL, schema, fn, 0);
    if (lua_istable(L, idx))
        lbind_set_params(L, lua_gettop(L), idx, own_keys);
    return m->p;
}

static double option(const mq_params *p, int i)
{
    return mq_params_get(p, i).v[0];
}

static int design_gc(lua_State *L)
{
    mq_design_free(lua_touserdata(L, 1));
    return 0;
}

mq_design *lbind_push_design(lua_State *L)
{
    return lbind_push_collected(L, sizeof(mq_design), "mavuq.design", design_gc);
}

/* The option scramble of the options table at idx for a design of kind:
 * true (Owen's scrambling) unless the table says false; only the Sobol'
 * sequence takes it. */
static int read_scramble(lua_State *L, int idx, mq_design_kind kind, const char *fn)
{
    if (!lua_istable(L, idx) || lua_getfield(L, idx, "scramble") == LUA_TNIL) {
        if (lua_istable(L, idx))
            lua_pop(L, 1);
        return 1;
    }
    if (!lua_isboolean(L, -1))
        luaL_error(L, "%s: scramble: expected a boolean, got %s", fn, luaL_typename(L, -1));
    if (kind != MQ_DESIGN_SOBOL)
        luaL_error(L, "%s: scramble: expected it only with design = 'sobol', got design '%s'",
                   fn, mq_design_name(kind));
    int on = lua_toboolean(L, -1);
    lua_pop(L, 1);
    return on;
}

const char **lbind_read_outputs(lua_State *L, int idx, int *n, const char *fn)
{
    *n = 0;
    if (!lua_istable(L, idx) || lua_getfield(L, idx, "outputs") == LUA_TNIL) {
        if (lua_istable(L, idx))
            lua_pop(L, 1);
        return NULL;
    }
    if (!lua_istable(L, -1))
        luaL_error(L, "%s: outputs: expected a table of channel and metric names, got %s", fn,
                   luaL_typename(L, -1));
    int tab = lua_gettop(L), len = (int)lbind_array_len(L, tab, fn, "outputs");
    const char **names = lua_newuserdatauv(L, sizeof(char *) * (size_t)(len + 1), 0);
    for (int k = 1; k <= len; k++) {
        if (lua_rawgeti(L, tab, k) != LUA_TSTRING)
            luaL_error(L, "%s: outputs[%d]: expected a channel or metric name, got %s", fn, k,
                       luaL_typename(L, -1));
        names[k - 1] = lbind_text(L, -1, fn, "outputs"); /* kept alive by the table */
        lua_pop(L, 1);
    }
    *n = len;
    return names;
}

/* The checkpoint options of the table at idx into plan: its path (none
 * without one) and its period (5 s). */
static void read_checkpoint(lua_State *L, int idx, mq_plan *plan, const char *fn)
{
    if (!lua_istable(L, idx))
        return;
    if (lua_getfield(L, idx, "checkpoint_every") != LUA_TNIL) {
        plan->checkpoint_every = lbind_check_number(L, -1, fn, "checkpoint_every");
        if (!(plan->checkpoint_every >= 0 && plan->checkpoint_every <= 1e6))
            luaL_error(L, "%s: checkpoint_every: expected seconds in [0, 1e6], got %s", fn,
                       lua_tostring(L, -1));
    }
    lua_pop(L, 1);
    if (lua_getfield(L, idx, "checkpoint") != LUA_TNIL) {
        /* the options table keeps a string; a number's text would live on
         * this stack slot alone, collected once it is popped */
        if (lua_type(L, -1) != LUA_TSTRING)
            luaL_error(L, "%s: checkpoint: expected a file's path (a string), got %s", fn,
                       luaL_typename(L, -1));
        plan->checkpoint = lbind_path(L, -1, fn, "checkpoint");
    }
    lua_pop(L, 1);
}

/* Push the source of the ensemble at a (a surrogate's runs or not). */
static lbind_source *push_source(lua_State *L, const ensemble_args *a, int surrogate,
                                 const char *fn)
{
    if (a->inputs) {
        if (lua_istable(L, a->opts) && lua_getfield(L, a->opts, "outputs") != LUA_TNIL)
            luaL_error(L, "%s: outputs: expected none for a function (its outputs are what it "
                          "returns), got %s", fn, luaL_typename(L, -1));
        if (lua_istable(L, a->opts))
            lua_pop(L, 1);
        return lbind_push_function_source(L, a->source, a->inputs, fn);
    }
    int nch;
    const char **channels = lbind_read_outputs(L, a->opts, &nch, fn);
    return lbind_push_scenario_source(L, a->source, surrogate, channels, nch, fn);
}

/* Keep, as the origin of the result at result, what runs its samples: the
 * ensemble's arguments a (its outputs), the threads, and whether the runs
 * were for a surrogate (the design's provenance is the study's). */
static void keep_origin(lua_State *L, int result, const ensemble_args *a, int threads,
                        int surrogate)
{
    lua_createtable(L, 0, 5);
    lua_pushvalue(L, a->source);
    lua_setfield(L, -2, "source");
    if (a->inputs) {
        lua_pushvalue(L, a->inputs);
        lua_setfield(L, -2, "inputs");
    }
    if (lua_istable(L, a->opts)) {
        lua_getfield(L, a->opts, "outputs");
        lua_setfield(L, -2, "outputs");
    }
    lua_pushinteger(L, threads);
    lua_setfield(L, -2, "threads");
    lua_pushboolean(L, surrogate);
    lua_setfield(L, -2, "surrogate");
    lbind_set_origin(L, result);
}

void lbind_note_interrupted(lua_State *L, const char *fn, const mq_study *study, int surrogate)
{
    lbind_interrupt_consume(L);
    int lo, hi, run = 0, shard, shards;
    lbind_shard_range(L, mq_study_samples(study), &lo, &hi);
    for (int i = lo; i < hi; i++)
        run += mq_study_state(study, i) != 0;
    char of_shard[64] = "";
    if (lbind_shard(L, &shard, &shards))
        snprintf(of_shard, sizeof of_shard, " of shard %d of %d", shard, shards);
    fprintf(stderr, "%s: interrupted after %d of %d samples%s; the result holds them%s\n", fn,
            run, hi - lo, of_shard,
            surrogate ? " (no surrogate was fitted: r:refit{} fits one to them)" : "");
}

int lbind_run_source(lua_State *L, const lbind_source *src, const mq_design *d, mq_plan *plan,
                     int surrogate, const char *fn, const char *call, result_box *b)
{
    plan->threads = lbind_source_threads(src, plan->threads);
    lbind_shard(L, &plan->shard, &plan->shards);
    lbind_progress bar;
    lbind_progress_start(&bar);
    plan->progress = lbind_progress_update;
    plan->progress_ctx = &bar;
    plan->interrupt = &lbind_interrupt;
    lbind_resume_note note = { fn, plan->checkpoint };
    plan->resumed = lbind_note_resumed;
    plan->resumed_ctx = &note;
    mq_study *study;
    mq_engine_report report;
    mq_error err;
    mq_errcode rc = mq_engine_run(src->model, src->space, d, plan, &study, &report, &err);
    lbind_progress_end(&bar);
    if (rc != MQ_OK)
        return luaL_error(L, "%s: %s", fn, err.msg);
    mq_result_free(b->r);
    b->r = mq_result_new(study, NULL, &err);
    mq_study_free(study); /* the result holds it */
    if (!b->r)
        return luaL_error(L, "%s: %s", fn, err.msg);
    if (report.status == MQ_ENSEMBLE_INTERRUPTED)
        lbind_note_interrupted(L, fn, study, surrogate);
    if (report.status == MQ_ENSEMBLE_INTERRUPTED && plan->checkpoint && call)
        lbind_note_checkpointed(fn, plan->checkpoint, call);
    return report.status == MQ_ENSEMBLE_INTERRUPTED;
}

/* What follows an ensemble's runs, the result at stack index result (its
 * origin kept): the fit by method (NULL: Monte Carlo; none when the
 * ensemble was interrupted), or, in a shard, marking it the shard's and
 * saving it with the fit for the merge to make. */
static void finish(lua_State *L, int result, const model *method, int interrupted,
                   const char *fn)
{
    result_box *b = lua_touserdata(L, result);
    int shard, shards;
    if (lbind_shard(L, &shard, &shards)) {
        b->shard = shard;
        b->shards = shards;
        lbind_warn_failures(fn, mq_result_study(b->r));
        lbind_shard_save(L, result, method, fn);
    } else if (method && !interrupted) {
        lbind_fit(L, b, method, fn);
    } else if (!interrupted) {
        lbind_warn_failures(fn, mq_result_study(b->r));
    }
}

/* Push the design of a fit by the method model at midx with the host
 * options p over the space sp: a quadrature's nodes, or a sampling
 * design the engine makes (plan says which). */
static mq_design *fit_design(lua_State *L, const char *fn, const mq_params *p, int midx,
                             const lbind_space *sp, mq_plan *plan)
{
    model *method = lua_touserdata(L, midx);
    mq_design_kind kind = (mq_design_kind)option(p, LBIND_FIT_DESIGN);
    int quadrature = mq_design_is_quadrature(kind);
    if (sp->ninputs == 0)
        luaL_error(L, "%s: no random inputs: give a parameter a random value, e.g. "
                      "mass = uq.normal(0.429, 0.02)", fn);
    if ((method->c->ops.surrogate->flags & MQ_SURROGATE_QUADRATURE) && !quadrature)
        luaL_error(L, "%s: design: method '%s' fits by quadrature: expected 'tensor' or "
                      "'smolyak', got '%s'", fn, method->c->name, mq_design_name(kind));
    mq_fit_plan fit = lbind_plan(L, method, sp->ninputs, sp->germs, fn);
    int samples = (int)option(p, LBIND_FIT_SAMPLES), level = (int)option(p, LBIND_FIT_LEVEL);
    if (!quadrature && samples == 0) {
        if (fit.min_samples < 1)
            luaL_error(L, "%s: samples: expected a number of runs (method '%s' has no "
                          "default), got 0", fn, method->c->name);
        samples = 2 * fit.min_samples;
    }
    if (!quadrature && samples < fit.min_samples)
        luaL_error(L, "%s: samples: expected at least %d samples for the %s, got %d", fn,
                   fit.min_samples, fit.what, samples);
    if (quadrature && level == 0 && (level = fit.level) == 0)
        luaL_error(L, "%s: level: expected the level of the quadrature (method '%s' has no "
                      "default), got 0", fn, method->c->name);
    mq_design *d = lbind_push_design(L);
    d->n = samples;
    d->d = sp->ninputs;
    mq_error err;
    if (quadrature && mq_design_quadrature(kind, sp->germs, sp->ninputs, level, d, &err) != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    plan->kind = kind;
    plan->design_name = mq_design_name(kind);
    return d;
}

/* The fit of the ensemble at a by the method model at midx (the method's
 * options in the table at a->opts go to it); pushes the result. */
static int ensemble_fit(lua_State *L, const ensemble_args *a, int midx, const char *fn)
{
    lbind_opt_table(L, a->opts, fn, "options");
    mq_params *p = lbind_push_model(L, NULL, &lbind_fit_schema, fn, 0)->p;
    if (lua_istable(L, a->opts))
        lbind_split_options(L, a->opts, midx, lua_gettop(L), lbind_fit_keys, fn);
    lbind_source *src = push_source(L, a, 1, fn);
    mq_plan plan;
    mq_plan_defaults(&plan);
    plan.seed = plan.design_seed = (uint64_t)option(p, LBIND_FIT_SEED);
    plan.threads = (int)option(p, LBIND_FIT_THREADS);
    mq_design_kind kind = (mq_design_kind)option(p, LBIND_FIT_DESIGN);
    plan.scramble = read_scramble(L, a->opts, kind, fn);
    read_checkpoint(L, a->opts, &plan, fn);
    mq_design *d = fit_design(L, fn, p, midx, &src->sp, &plan);
    const char *call = plan.checkpoint ? lbind_push_call(L, fn, a->inputs != 0, a->opts) : NULL;
    result_box *b = lbind_push_result(L);
    int result = lua_gettop(L);
    int interrupted = lbind_run_source(L, src, d, &plan, 1, fn, call, b);
    keep_origin(L, result, a, a->inputs ? 0 : plan.threads, 1);
    finish(L, result, lua_touserdata(L, midx), interrupted, fn);
    lua_pushvalue(L, result);
    return 1;
}

/* The Monte Carlo of the ensemble at a; pushes the result. */
static int ensemble_montecarlo(lua_State *L, const ensemble_args *a, const char *fn)
{
    const mq_params *p = lbind_read_options(L, a->opts, &mc_schema, fn);
    lbind_source *src = push_source(L, a, 0, fn);
    if (a->inputs && src->sp.ninputs == 0) /* a Lua function draws no noise through mavuq */
        return luaL_error(L, "%s: inputs: expected at least one random input, got none", fn);
    mq_plan plan;
    mq_plan_defaults(&plan);
    plan.kind = mc_designs[(int)option(p, M_DESIGN)];
    plan.seed = plan.design_seed = (uint64_t)option(p, M_SEED);
    plan.scramble = read_scramble(L, a->opts, plan.kind, fn);
    plan.threads = (int)option(p, M_THREADS);
    plan.store = (int)option(p, M_STORE) == 1 ? MQ_STORE_MOMENTS : MQ_STORE_SAMPLES;
    plan.design_name = mq_design_name(plan.kind);
    read_checkpoint(L, a->opts, &plan, fn);
    mq_design *d = lbind_push_design(L); /* made by the engine */
    d->n = (int)option(p, M_SAMPLES);
    d->d = src->sp.ninputs;
    const char *call = plan.checkpoint ? lbind_push_call(L, fn, a->inputs != 0, a->opts) : NULL;
    result_box *b = lbind_push_result(L);
    int result = lua_gettop(L);
    lbind_run_source(L, src, d, &plan, 0, fn, call, b);
    keep_origin(L, result, a, a->inputs ? 0 : plan.threads, 0);
    finish(L, result, NULL, 0, fn);
    lua_pushvalue(L, result);
    return 1;
}

/* The method of s:pce (classic) and of s:surrogate and uq.pce without
 * one: projection on a quadrature design (the option design of the table
 * at idx), else for s:pce regression, for the others
 * lbind_default_method's (auto unless the table sets an order); pushes it. */
static int pce_method(lua_State *L, int idx, int classic, const char *fn)
{
    int quadrature = 0;
    if (lua_istable(L, idx) && lua_getfield(L, idx, "design") == LUA_TSTRING) {
        mq_design_kind kind;
        quadrature = mq_design_lookup(lbind_text(L, -1, fn, "design"), &kind, NULL) == MQ_OK &&
                     mq_design_is_quadrature(kind);
    }
    if (lua_istable(L, idx))
        lua_pop(L, 1);
    lua_pushstring(L, quadrature ? "pce_projection"
                      : classic  ? "pce_regression"
                                 : lbind_default_method(L, idx, 0));
    lbind_push_method(L, -1, fn);
    return lua_gettop(L);
}

/* The method the options at idx name (field method), pushed; without
 * one the PCE's (pce_method: auto unless they set an order). */
static int method_of(lua_State *L, int idx, const char *fn)
{
    if (lua_istable(L, idx) && lua_getfield(L, idx, "method") != LUA_TNIL) {
        lbind_push_method(L, -1, fn);
        return lua_gettop(L);
    }
    if (lua_istable(L, idx))
        lua_pop(L, 1);
    return pce_method(L, idx, 0, fn);
}

/* s:pce{ order=, truncation=, samples=, design=, level=, seed=, threads=,
 * outputs= } -> result: s:surrogate with the method pce_regression, or
 * pce_projection on a quadrature design. */
static int scenario_pce(lua_State *L)
{
    const char *fn = "scenario:pce";
    lbind_check_args(L, 1, 1, fn, "({ options })");
    ensemble_args a = { 1, 0, 2 };
    return ensemble_fit(L, &a, pce_method(L, 2, 1, fn), fn);
}

/* s:surrogate{ method=, <its options>, samples=, design=, level=, seed=,
 * threads=, outputs= } -> result */
static int scenario_surrogate(lua_State *L)
{
    const char *fn = "scenario:surrogate";
    lbind_check_args(L, 1, 1, fn, "({ method=, options })");
    ensemble_args a = { 1, 0, 2 };
    return ensemble_fit(L, &a, method_of(L, 2, fn), fn);
}

/* s:montecarlo{ samples=, design=, seed=, threads=, outputs= } -> result */
static int scenario_montecarlo(lua_State *L)
{
    const char *fn = "scenario:montecarlo";
    lbind_check_args(L, 1, 1, fn, "({ options })");
    ensemble_args a = { 1, 0, 2 };
    return ensemble_montecarlo(L, &a, fn);
}

void lbind_check_function_args(lua_State *L, const char *fn)
{
    lbind_check_args(L, 0, 3, fn, "(f, inputs [, options])");
    if (!lua_isfunction(L, 1))
        luaL_error(L, "%s: f: expected a function, got %s", fn, luaL_typename(L, 1));
    if (!lua_isnoneornil(L, 3) && !lua_istable(L, 3))
        luaL_error(L, "%s: options: expected a table, got %s", fn, luaL_typename(L, 3));
    lua_settop(L, 3);
}

/* uq.pce(f, inputs, opts) -> result: a PCE of a Lua function, by the
 * method of opts, or by regression (projection on a quadrature design). */
static int function_pce(lua_State *L)
{
    const char *fn = "uq.pce";
    lbind_check_function_args(L, fn);
    ensemble_args a = { 1, 2, 3 };
    return ensemble_fit(L, &a, method_of(L, 3, fn), fn);
}

/* uq.montecarlo(f, inputs, opts) -> result */
static int function_montecarlo(lua_State *L)
{
    const char *fn = "uq.montecarlo";
    lbind_check_function_args(L, fn);
    ensemble_args a = { 1, 2, 3 };
    return ensemble_montecarlo(L, &a, fn);
}

void lbind_ensemble_functions(lua_State *L)
{
    lua_pushcfunction(L, function_pce);
    lua_setfield(L, -2, "pce");
    lua_pushcfunction(L, function_montecarlo);
    lua_setfield(L, -2, "montecarlo");
    lbind_scenario_method(L, "inputs", lbind_scenario_inputs);
    lbind_scenario_method(L, "pce", scenario_pce);
    lbind_scenario_method(L, "surrogate", scenario_surrogate);
    lbind_scenario_method(L, "montecarlo", scenario_montecarlo);
}
