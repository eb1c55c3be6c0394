/*
 * luq.c - uncertainty from Lua: a scenario's stochastic space, its ensembles
 * fitted by PCE (s:pce{...}) or read as Monte Carlo (s:montecarlo{...}), and
 * the same on any Lua function of random inputs (uq.pce, uq.montecarlo).
 *
 * The stochastic space of a scenario lists its random inputs in a stable
 * order: the plant's, the controller's, then the disturbances' (in the
 * order listed), each in the order of its parameters and their elements; an
 * input used twice counts once, where it is first met. An unnamed input is called after that place,
 * "<component>.<parameter>" or "<component>.<parameter>[k]".
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "lbind.h"

/* The random inputs of a scenario or a function, and where they are bound. */
typedef struct {
    int ninputs, nbindings;
    mq_dist *dists;
    mq_binding *bindings;
    mq_germ *germs;
} space;

static const mq_param pce_options[] = {
    { "order", MQ_INTEGER, 1, 2, NULL, 0, 0, 30, 0, "", NULL, "total polynomial degree p" },
    { "samples", MQ_INTEGER, 1, 0, NULL, 0, 0, 1e8, 0, "", NULL,
      "regression samples (0: twice the number of terms)" },
    { "design", MQ_CHOICE, 1, 1, NULL, 0, 0, 4, 0, "", "mc|lhs|halton|tensor|smolyak",
      "design of experiments; tensor and smolyak fit by projection" },
    { "level", MQ_INTEGER, 1, 0, NULL, 0, 0, 30, 0, "", NULL,
      "quadrature level of tensor and smolyak designs (0: order + 1)" },
    { "seed", MQ_INTEGER, 1, 1, NULL, 0, 0, 9007199254740992.0, 0, "", NULL,
      "seed of the sampling design" },
    { "threads", MQ_INTEGER, 1, 0, NULL, 0, 0, 1024, 0, "", NULL,
      "simulation threads (0: every core)" },
    { "truncation", MQ_NUMBER, 1, 1, NULL, 0, 0, 1, MQ_MIN_OPEN, "", NULL,
      "q of the hyperbolic truncation (1: total degree)" },
};
static const mq_schema pce_schema = { pce_options, 7, NULL, 0 };
enum { O_ORDER, O_SAMPLES, O_DESIGN, O_LEVEL, O_SEED, O_THREADS, O_TRUNCATION };

static const mq_param mc_options[] = {
    { "samples", MQ_INTEGER, 1, 1000, NULL, 0, 2, 1e8, 0, "", NULL, "number of runs" },
    { "design", MQ_CHOICE, 1, 0, NULL, 0, 0, 2, 0, "", "mc|lhs|halton", "sampling design" },
    { "seed", MQ_INTEGER, 1, 1, NULL, 0, 0, 9007199254740992.0, 0, "", NULL,
      "seed of the sampling design" },
    { "threads", MQ_INTEGER, 1, 0, NULL, 0, 0, 1024, 0, "", NULL,
      "simulation threads (0: every core)" },
};
static const mq_schema mc_schema = { mc_options, 4, NULL, 0 };
enum { M_SAMPLES, M_DESIGN, M_SEED, M_THREADS };

static const char *const own_keys[] = { "outputs", NULL };

/* Read the options table at idx (may be absent) against schema; pushes the
 * options model and returns its parameters. */
static mq_params *read_options(lua_State *L, int idx, const mq_schema *schema, const char *fn)
{
    if (!lua_isnoneornil(L, idx))
        luaL_checktype(L, idx, LUA_TTABLE);
    model *m = lbind_push_model(L, NULL, schema, fn, 0);
    if (lua_istable(L, idx))
        lbind_set_params(L, lua_gettop(L), idx, own_keys);
    return m->p;
}

static double option(const mq_params *p, int i)
{
    return mq_params_get(p, i).v[0];
}

/* Add input r (at stack idx) to the space, or find it there; names and
 * seen are stack indices of the name list and the input -> index map.
 * Returns its index. */
static int add_input(lua_State *L, space *sp, int idx, const char *place, int names, int seen)
{
    lua_pushvalue(L, idx);
    if (lua_rawget(L, seen) == LUA_TNUMBER) {
        int k = (int)lua_tointeger(L, -1);
        lua_pop(L, 1);
        return k;
    }
    lua_pop(L, 1);
    random_input *r = lbind_test_random(L, idx);
    int k = sp->ninputs++;
    sp->dists[k] = r->dist;
    sp->germs[k] = mq_dist_germ(&r->dist);
    lua_pushstring(L, r->name[0] ? r->name : place);
    lua_rawseti(L, names, k + 1);
    lua_pushvalue(L, idx);
    lua_pushinteger(L, k);
    lua_rawset(L, seen);
    return k;
}

/* True when the scenario at sidx lists, besides m (its part `part`), another
 * disturbance model of the same component: their inputs' places then say
 * which entry they belong to. */
static int another_of_the_same(lua_State *L, int sidx, int part, const model *m)
{
    int found = 0;
    for (int j = MQ_PART_DISTURBANCE; j < MQ_PARTS && !found; j++) {
        model *other = lbind_scenario_part(L, sidx, j);
        found = j != part && other && other != m && other->c == m->c;
        lua_pop(L, 1);
    }
    return found;
}

/* The stochastic space of the scenario at sidx: pushes the list of input
 * names and fills sp (its buffers kept on the stack below the names). */
static void scenario_space(lua_State *L, int sidx, space *sp)
{
    enum { MAX = 512 };
    memset(sp, 0, sizeof *sp);
    sp->dists = lua_newuserdatauv(L, sizeof(mq_dist) * MAX, 0);
    sp->bindings = lua_newuserdatauv(L, sizeof(mq_binding) * MAX, 0);
    sp->germs = lua_newuserdatauv(L, sizeof(mq_germ) * MAX, 0);
    lua_newtable(L);
    int seen = lua_gettop(L);
    lua_newtable(L);
    int names = lua_gettop(L);
    for (int part = 0; part < MQ_PARTS; part++) {
        model *m = lbind_scenario_part(L, sidx, part);
        if (!m) {
            lua_pop(L, 1);
            continue;
        }
        int midx = lua_gettop(L);
        const mq_schema *schema = mq_params_schema(m->p);
        char who[96];
        snprintf(who, sizeof who, "%s", m->label);
        if (part >= MQ_PART_DISTURBANCE && another_of_the_same(L, sidx, part, m))
            snprintf(who, sizeof who, "disturbance[%d].%s", part - MQ_PART_DISTURBANCE + 1,
                     m->label);
        lbind_model_bindings(L, midx);
        for (int i = 0; i < schema->nparams; i++) {
            if (lua_rawgeti(L, -1, i + 1) != LUA_TTABLE) {
                lua_pop(L, 1);
                continue;
            }
            const mq_param *ps = &schema->params[i];
            for (int e = 1; e <= (ps->type == MQ_VECTOR ? ps->size : 1); e++) {
                if (lua_rawgeti(L, -1, e) == LUA_TNIL) {
                    lua_pop(L, 1);
                    continue;
                }
                if (sp->nbindings >= MAX)
                    luaL_error(L, "scenario: expected at most %d random bindings", MAX);
                char place[128];
                if (ps->type == MQ_VECTOR)
                    snprintf(place, sizeof place, "%s.%s[%d]", who, ps->name, e);
                else
                    snprintf(place, sizeof place, "%s.%s", who, ps->name);
                int k = add_input(L, sp, lua_gettop(L), place, names, seen);
                sp->bindings[sp->nbindings++] = (mq_binding){ part, i, e - 1, k };
                lua_pop(L, 1);
            }
            lua_pop(L, 1);
        }
        lua_pop(L, 2);
    }
    lua_remove(L, seen);
}

/* s:inputs() -> { {name=, distribution=, germ=}, ... } */
int lbind_scenario_inputs(lua_State *L)
{
    space sp;
    scenario_space(L, 1, &sp);
    int names = lua_gettop(L);
    lua_createtable(L, sp.ninputs, 0);
    for (int k = 0; k < sp.ninputs; k++) {
        lua_createtable(L, 0, 3);
        lua_rawgeti(L, names, k + 1);
        lua_setfield(L, -2, "name");
        random_input r = { sp.dists[k], "" };
        lbind_push_random_string(L, &r);
        lua_setfield(L, -2, "distribution");
        lua_pushstring(L, sp.germs[k] == MQ_GERM_NORMAL ? "normal" : "uniform");
        lua_setfield(L, -2, "germ");
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

static int design_gc(lua_State *L)
{
    mq_design_free(lua_touserdata(L, 1));
    return 0;
}

/* Push (as a userdata freed by the collector) the design an options set
 * asks for, in the space's germs. */
static mq_design *make_design(lua_State *L, const char *fn, mq_design_kind kind, const space *sp,
                              int samples, int level, uint64_t seed)
{
    mq_design *d = lua_newuserdatauv(L, sizeof *d, 0);
    memset(d, 0, sizeof *d);
    if (luaL_newmetatable(L, "mavuq.design")) {
        lua_pushcfunction(L, design_gc);
        lua_setfield(L, -2, "__gc");
    }
    lua_setmetatable(L, -2);
    mq_error err;
    mq_errcode rc = mq_design_is_quadrature(kind)
                        ? mq_design_quadrature(kind, sp->germs, sp->ninputs, level, d, &err)
                        : mq_design_sample(kind, sp->germs, sp->ninputs, samples, seed, d, &err);
    if (rc != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    return d;
}

/* The recorded channels of the options table at idx (field outputs), as a
 * Lua-owned array; NULL for every channel. */
static const char **read_outputs(lua_State *L, int idx, int *n, const char *fn)
{
    *n = 0;
    if (!lua_istable(L, idx) || lua_getfield(L, idx, "outputs") == LUA_TNIL) {
        if (lua_istable(L, idx))
            lua_pop(L, 1);
        return NULL;
    }
    if (!lua_istable(L, -1))
        luaL_error(L, "%s: outputs: expected a table of channel names, got %s", fn,
                   luaL_typename(L, -1));
    int tab = lua_gettop(L), len = (int)luaL_len(L, tab);
    const char **names = lua_newuserdatauv(L, sizeof(char *) * (size_t)(len + 1), 0);
    for (int k = 1; k <= len; k++) {
        if (lua_rawgeti(L, tab, k) != LUA_TSTRING)
            luaL_error(L, "%s: outputs[%d]: expected a channel name, got %s", fn, k,
                       luaL_typename(L, -1));
        names[k - 1] = lua_tostring(L, -1); /* kept alive by the table */
        lua_pop(L, 1);
    }
    *n = len;
    return names;
}

/* Run the ensemble of the scenario at sidx on design d into result r; seed
 * numbers the runs' own random streams, and a surrogate fit asks the models
 * to be functions of their parameters alone. */
static void scenario_ensemble(lua_State *L, int sidx, const space *sp, const mq_design *d,
                              int threads, uint64_t seed, int surrogate, const char **channels,
                              int nchannels, const char *fn, study_box *r)
{
    mq_ensemble_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.settings = lbind_scenario_loop(L, sidx, &spec.loop);
    spec.loop.pure = surrogate;
    spec.seed = seed;
    spec.ninputs = sp->ninputs;
    spec.inputs = sp->dists;
    spec.nbindings = sp->nbindings;
    spec.bindings = sp->bindings;
    spec.nchannels = nchannels;
    spec.channels = channels;
    /* Lua runs on one thread: a model written in Lua keeps the ensemble on it */
    if (lbind_is_lua_model(L, spec.loop.plant) || lbind_is_lua_model(L, spec.loop.controller))
        threads = 1;
    for (int j = 0; j < spec.loop.ndisturbances; j++)
        if (lbind_is_lua_model(L, spec.loop.disturbance[j]))
            threads = 1;
    mq_study *study;
    mq_ensemble_status status;
    mq_error err;
    lbind_interrupt = 0;
    spec.loop.context = lbind_push_run_state(L); /* the ensemble's Lua models run on it */
    lbind_progress progress;
    lbind_progress_start(&progress);
    mq_errcode rc = mq_ensemble_run(&spec, d, threads, lbind_progress_update, &progress,
                                    &lbind_interrupt, &status, &study, &err);
    lbind_progress_end(&progress);
    lua_pop(L, 1);
    if (rc != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    r->study = study;
    if (status == MQ_ENSEMBLE_INTERRUPTED)
        luaL_error(L, "%s: interrupted after %d of %d samples", fn, mq_study_done(study),
                   mq_study_samples(study));
}

/* Warn on stderr about failed samples (they are kept, with their reasons,
 * in the result's failures()). */
static void warn_failures(const char *fn, const mq_study *s)
{
    int n = mq_study_samples(s), failed = n - mq_study_done(s);
    for (int i = 0; failed > 0 && i < n; i++)
        if (mq_study_state(s, i) < 0) {
            fprintf(stderr, "%s: warning: %d of %d samples failed (sample %d: %s); see "
                            ":failures()\n", fn, failed, n, i + 1, mq_study_reason(s, i));
            return;
        }
}

/* Fit the PCE of the result r's basis to its study. */
static void fit(lua_State *L, const char *fn, study_box *r)
{
    mq_error err;
    warn_failures(fn, r->study);
    r->pce = mq_study_fit(r->study, r->basis, &r->cond, &err);
    if (!r->pce)
        luaL_error(L, "%s: %s", fn, err.msg);
    if (r->cond > 1e8)
        fprintf(stderr, "%s: warning: the design matrix is ill-conditioned (condition number "
                        "%.3g); use more samples or a lower order\n", fn, r->cond);
}

/* Push the empty result of the PCE options p for space sp (names at
 * names_idx), its basis attached, and make its design in d (Lua-owned). */
static study_box *pce_setup(lua_State *L, const char *fn, const mq_params *p, const space *sp,
                            int names_idx, mq_design **d)
{
    mq_error err;
    int order = (int)option(p, O_ORDER);
    mq_design_kind kind = (mq_design_kind)option(p, O_DESIGN);
    if (sp->ninputs == 0)
        luaL_error(L, "%s: no random inputs: give a parameter a random value, e.g. "
                      "mass = uq.normal(0.429, 0.02)", fn);
    study_box *r = lbind_push_study(L, mq_design_name(kind), sp->ninputs, sp->dists, names_idx);
    if (!(r->basis = mq_basis_new(sp->germs, sp->ninputs, order, option(p, O_TRUNCATION), &err)))
        luaL_error(L, "%s: %s", fn, err.msg);
    int P = mq_basis_size(r->basis), samples = (int)option(p, O_SAMPLES);
    int level = (int)option(p, O_LEVEL);
    if (!mq_design_is_quadrature(kind) && samples == 0)
        samples = 2 * P;
    if (!mq_design_is_quadrature(kind) && samples < P)
        luaL_error(L, "%s: samples: expected at least %d samples for the %d terms of order %d "
                      "in %d inputs, got %d", fn, P, P, order, sp->ninputs, samples);
    *d = make_design(L, fn, kind, sp, samples, level ? level : order + 1,
                     (uint64_t)option(p, O_SEED));
    lua_insert(L, -2); /* the design below the result */
    return r;
}

/* Push the empty result of the Monte Carlo options p for space sp (names
 * at names_idx), and make its design in d (Lua-owned, below the result). */
static study_box *mc_setup(lua_State *L, const char *fn, const mq_params *p, const space *sp,
                           int names_idx, mq_design **d)
{
    mq_design_kind kind = (mq_design_kind)option(p, M_DESIGN);
    *d = make_design(L, fn, kind, sp, (int)option(p, M_SAMPLES), 0, (uint64_t)option(p, M_SEED));
    return lbind_push_study(L, mq_design_name(kind), sp->ninputs, sp->dists, names_idx);
}

/* s:pce{ order=, samples=, design=, level=, seed=, threads=, truncation=,
 * outputs= } -> result */
int lbind_scenario_pce(lua_State *L)
{
    const char *fn = "scenario:pce";
    const mq_params *p = read_options(L, 2, &pce_schema, fn);
    space sp;
    scenario_space(L, 1, &sp);
    int names = lua_gettop(L), nch;
    const char **channels = read_outputs(L, 2, &nch, fn);
    mq_design *d;
    study_box *r = pce_setup(L, fn, p, &sp, names, &d);
    int result = lua_gettop(L);
    scenario_ensemble(L, 1, &sp, d, (int)option(p, O_THREADS), (uint64_t)option(p, O_SEED), 1,
                      channels, nch, fn, r);
    fit(L, fn, r);
    lua_pushvalue(L, result);
    return 1;
}

/* s:montecarlo{ samples=, design=, seed=, threads=, outputs= } -> result */
int lbind_scenario_montecarlo(lua_State *L)
{
    const char *fn = "scenario:montecarlo";
    const mq_params *p = read_options(L, 2, &mc_schema, fn);
    space sp;
    scenario_space(L, 1, &sp);
    int names = lua_gettop(L), nch;
    if (sp.ninputs == 0) /* legitimate with a noise realisation, a mistake otherwise */
        fprintf(stderr, "%s: no random inputs: every run is the same unless a model draws its "
                        "own noise (dryden with realisation = 'noise')\n", fn);
    const char **channels = read_outputs(L, 2, &nch, fn);
    mq_design *d;
    study_box *r = mc_setup(L, fn, p, &sp, names, &d);
    int result = lua_gettop(L);
    scenario_ensemble(L, 1, &sp, d, (int)option(p, M_THREADS), (uint64_t)option(p, M_SEED), 0,
                      channels, nch, fn, r);
    warn_failures(fn, r->study);
    lua_pushvalue(L, result);
    return 1;
}

/* The space of the inputs listed at idx (distinct random inputs). */
static void function_space(lua_State *L, int idx, space *sp, const char *fn)
{
    luaL_checktype(L, idx, LUA_TTABLE);
    int n = (int)luaL_len(L, idx);
    memset(sp, 0, sizeof *sp);
    sp->dists = lua_newuserdatauv(L, sizeof(mq_dist) * (size_t)(n + 1), 0);
    sp->germs = lua_newuserdatauv(L, sizeof(mq_germ) * (size_t)(n + 1), 0);
    lua_newtable(L);
    int seen = lua_gettop(L);
    lua_newtable(L);
    int names = lua_gettop(L);
    for (int k = 1; k <= n; k++) {
        lua_rawgeti(L, idx, k);
        if (!lbind_test_random(L, -1))
            luaL_error(L, "%s: inputs[%d]: expected a random input (uq.normal, uq.uniform, "
                          "uq.lognormal), got %s", fn, k, luaL_typename(L, -1));
        char place[32];
        snprintf(place, sizeof place, "x%d", k);
        int before = sp->ninputs;
        add_input(L, sp, lua_gettop(L), place, names, seen);
        if (sp->ninputs == before)
            luaL_error(L, "%s: inputs[%d]: the same random input is listed twice", fn, k);
        lua_pop(L, 1);
    }
    lua_remove(L, seen);
}

/* Call f (at idx 1) at every point of d with the physical input values;
 * the first result fixes the shape: a number (scalar "y") or an array
 * (series "y" over indices 1..k). */
static void function_study(lua_State *L, const space *sp, const mq_design *d, const char *fn,
                           study_box *r)
{
    mq_study *study = NULL;
    int width = 0, series = 0;
    double *out = NULL;
    lbind_progress progress;
    lbind_progress_start(&progress);
    luaL_checkstack(L, sp->ninputs + 4, "too many inputs");
    for (int i = 0; i < d->n; i++) {
        lua_pushvalue(L, 1);
        for (int k = 0; k < sp->ninputs; k++)
            lua_pushnumber(L, mq_dist_value(&sp->dists[k], d->xi[(size_t)i * (size_t)d->d + k]));
        if (lua_pcall(L, sp->ninputs, 1, 0) != LUA_OK && (lbind_progress_end(&progress), 1))
            luaL_error(L, "%s: f failed at sample %d: %s", fn, i + 1,
                       lua_isstring(L, -1) ? lua_tostring(L, -1) : luaL_typename(L, -1));
        int t = lua_type(L, -1);
        if (i == 0) {
            if (t != LUA_TNUMBER && t != LUA_TTABLE)
                luaL_error(L, "%s: f: expected it to return a number or an array of numbers, "
                              "got %s", fn, luaL_typename(L, -1));
            series = t == LUA_TTABLE;
            width = series ? (int)luaL_len(L, -1) : 1;
            if (width < 1)
                luaL_error(L, "%s: f returned an empty array", fn);
            double *times = lua_newuserdatauv(L, sizeof(double) * (size_t)width, 0);
            for (int k = 0; k < width; k++)
                times[k] = k + 1;
            const char *y = "y";
            mq_error err;
            study = r->study = mq_study_new(d, series ? width : 0, times, series, &y, !series,
                                            &y, 8.0e9, &err);
            if (!study)
                luaL_error(L, "%s: %s", fn, err.msg);
            out = lua_newuserdatauv(L, sizeof(double) * (size_t)width, 0);
            lua_rotate(L, -3, -1); /* both buffers below f's result */
        }
        if (series != (t == LUA_TTABLE) || (series && luaL_len(L, -1) != width)) {
            luaL_error(L, "%s: f returned %s at sample %d, but %s at sample 1", fn,
                       series ? "another shape" : luaL_typename(L, -1), i + 1,
                       series ? "an array" : "a number");
        }
        for (int k = 0; k < width; k++) {
            if (series && lua_rawgeti(L, -1, k + 1) != LUA_TNUMBER)
                luaL_error(L, "%s: f returned a non-number at index %d of sample %d", fn, k + 1,
                           i + 1);
            out[k] = lua_tonumber(L, -1);
            if (!isfinite(out[k]))
                luaL_error(L, "%s: f returned %s at index %d of sample %d; expected finite numbers",
                           fn, isnan(out[k]) ? "nan" : "inf", k + 1, i + 1);
            if (series)
                lua_pop(L, 1);
        }
        lua_pop(L, 1);
        mq_study_set(study, i, out);
        lbind_progress_update(&progress, i + 1, d->n);
    }
    lbind_progress_end(&progress);
}

/* r:refit{ order=, truncation= } -> a PCE of r's samples (a PCE or a
 * Monte Carlo result) on another basis; it shares r's study. */
int lbind_refit(lua_State *L)
{
    const char *fn = "refit";
    study_box *r = luaL_checkudata(L, 1, STUDY_T);
    if (!r->study)
        return luaL_error(L, "refit: the result is closed");
    if (mq_study_weights(r->study))
        return luaL_error(L, "refit: a quadrature design is fitted by projection at its own "
                             "level; run s:pce again with another level");
    const mq_params *p = read_options(L, 2, &pce_schema, fn);
    space sp = { r->ninputs, 0, r->dists, NULL,
                 lua_newuserdatauv(L, sizeof(mq_germ) * (size_t)(r->ninputs + 1), 0) };
    for (int k = 0; k < r->ninputs; k++)
        sp.germs[k] = mq_dist_germ(&r->dists[k]);
    lua_getiuservalue(L, 1, 1);
    study_box *n = lbind_push_study(L, r->design, r->ninputs, r->dists, lua_gettop(L));
    int result = lua_gettop(L);
    n->study = r->study;
    n->borrowed = 1;
    lua_pushvalue(L, 1);
    lua_setiuservalue(L, result, 2);
    mq_error err;
    int order = (int)option(p, O_ORDER);
    if (!(n->basis = mq_basis_new(sp.germs, sp.ninputs, order, option(p, O_TRUNCATION), &err)))
        return luaL_error(L, "%s: %s", fn, err.msg);
    fit(L, fn, n);
    lua_pushvalue(L, result);
    return 1;
}

/* uq.pce(f, inputs, opts) -> result */
int lbind_pce(lua_State *L)
{
    const char *fn = "uq.pce";
    luaL_checktype(L, 1, LUA_TFUNCTION);
    const mq_params *p = read_options(L, 3, &pce_schema, fn);
    space sp;
    function_space(L, 2, &sp, fn);
    int names = lua_gettop(L);
    mq_design *d;
    study_box *r = pce_setup(L, fn, p, &sp, names, &d);
    int result = lua_gettop(L);
    function_study(L, &sp, d, fn, r);
    fit(L, fn, r);
    lua_pushvalue(L, result);
    return 1;
}

/* uq.montecarlo(f, inputs, opts) -> result */
int lbind_montecarlo(lua_State *L)
{
    const char *fn = "uq.montecarlo";
    luaL_checktype(L, 1, LUA_TFUNCTION);
    const mq_params *p = read_options(L, 3, &mc_schema, fn);
    space sp;
    function_space(L, 2, &sp, fn);
    if (sp.ninputs == 0) /* a Lua function draws no noise of its own through mavuq */
        return luaL_error(L, "%s: inputs: expected at least one random input, got none", fn);
    int names = lua_gettop(L);
    mq_design *d;
    study_box *r = mc_setup(L, fn, p, &sp, names, &d);
    int result = lua_gettop(L);
    function_study(L, &sp, d, fn, r);
    lua_pushvalue(L, result);
    return 1;
}
