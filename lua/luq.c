/*
 * luq.c - uncertainty from Lua: the ensembles of a scenario,
 * fitted by a surrogate method (s:surrogate{ method = ... }, s:pce{...} for
 * a PCE) or read as Monte Carlo (s:montecarlo{...}), the same on any Lua
 * function of random inputs (uq.pce, uq.montecarlo), surrogates of data
 * the user brings (uq.fit), and Sobol indices by pick-freeze (s:sobol,
 * uq.sobol), over the stochastic space lspace.c gathers.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "ldefine.h"
#include "lcheckpoint.h"
#include "lcsv.h"
#include "lfit.h"
#include "linterrupt.h"
#include "lmodel.h"
#include "lprogress.h"
#include "lrandom.h"
#include "lresult.h"
#include "lscenario.h"
#include "lshard.h"
#include "lspace.h"
#include "luq.h"
#include "lutil.h"

/* The ensemble's options of a fit; the method's own (order, ...) are in
 * its schema. */
static const mq_param fit_options[] = {
    { "samples", MQ_INTEGER, 1, 0, NULL, 0, 0, 1e8, 0, "", NULL,
      "regression samples (0: twice the least number the method needs)" },
    { "design", MQ_CHOICE, 1, 1, NULL, 0, 0, 5, 0, "", "mc|lhs|halton|tensor|smolyak|sobol",
      "design of experiments; tensor and smolyak are quadratures (s:pce fits them by "
      "projection)" },
    { "level", MQ_INTEGER, 1, 0, NULL, 0, 0, 30, 0, "", NULL,
      "quadrature level of tensor and smolyak designs (0: the method's, order + 1 for a PCE)" },
    { "seed", MQ_INTEGER, 1, 1, NULL, 0, 0, 9007199254740992.0, 0, "", NULL,
      "seed of the sampling design" },
    { "threads", MQ_INTEGER, 1, 0, NULL, 0, 0, 1024, 0, "", NULL,
      "simulation threads (0: every core)" },
};
static const mq_schema fit_schema = { fit_options, 5, NULL, 0 };
enum { O_SAMPLES, O_DESIGN, O_LEVEL, O_SEED, O_THREADS };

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

/* The options of a pick-freeze estimate (s:sobol, uq.sobol). */
static const mq_param sobol_options[] = {
    { "samples", MQ_INTEGER, 1, 1000, NULL, 0, 2, 1e7, 0, "", NULL,
      "rows n of each of the samples A and B: (inputs + 2) n runs" },
    { "design", MQ_CHOICE, 1, 0, NULL, 0, 0, 3, 0, "", "mc|lhs|halton|sobol",
      "sampling design of A and B (mc: independent rows, as the bootstrap assumes)" },
    { "seed", MQ_INTEGER, 1, 1, NULL, 0, 0, 9007199254740992.0, 0, "", NULL,
      "seed of the sampling design and of the bootstrap" },
    { "threads", MQ_INTEGER, 1, 0, NULL, 0, 0, 1024, 0, "", NULL,
      "simulation threads (0: every core)" },
    { "bootstrap", MQ_INTEGER, 1, 200, NULL, 0, 0, 100000, 0, "", NULL,
      "bootstrap replicates of the intervals (0: none)" },
    { "ci", MQ_NUMBER, 1, 0.95, NULL, 0, 0, 1, MQ_MIN_OPEN | MQ_MAX_OPEN, "", NULL,
      "level of the intervals" },
};
static const mq_schema sobol_schema = { sobol_options, 6, NULL, 0 };
enum { P_SAMPLES, P_DESIGN, P_SEED, P_THREADS, P_BOOTSTRAP, P_CI };

/* The options read here rather than by a schema. */
static const char *const own_keys[] = { "outputs", "scramble", "checkpoint", "checkpoint_every",
                                        NULL };

/* Read the options table at idx (may be absent) against schema; pushes the
 * options model and returns its parameters. */
static mq_params *read_options(lua_State *L, int idx, const mq_schema *schema, const char *fn)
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

/* Push a design for the collector to free. */
static mq_design *push_design(lua_State *L)
{
    mq_design *d = lua_newuserdatauv(L, sizeof *d, 0);
    memset(d, 0, sizeof *d);
    if (luaL_newmetatable(L, "mavuq.design")) {
        lua_pushcfunction(L, design_gc);
        lua_setfield(L, -2, "__gc");
    }
    lua_setmetatable(L, -2);
    return d;
}

/* Push (as a userdata freed by the collector) the design an options set
 * asks for, in the space's germs. */
static mq_design *make_design(lua_State *L, const char *fn, mq_design_kind kind, const lbind_space *sp,
                              int samples, int level, uint64_t seed, int scramble)
{
    mq_design *d = push_design(L);
    mq_error err;
    mq_errcode rc =
        mq_design_is_quadrature(kind)
            ? mq_design_quadrature(kind, sp->germs, sp->ninputs, level, d, &err)
        : kind == MQ_DESIGN_SOBOL
            ? mq_design_sobol(sp->germs, sp->ninputs, 0, samples, seed, scramble, d, &err)
            : mq_design_sample(kind, sp->germs, sp->ninputs, samples, seed, d, &err);
    if (rc != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    return d;
}

/* Keep, as the origin of the result at result, what made its samples: the
 * scenario or function at source (with the inputs at inputs, 0 for a
 * scenario), the options table at opts (its outputs), the design kind,
 * seed and scrambling, the threads, and whether the runs were for a
 * surrogate. */
static void keep_origin(lua_State *L, int result, int source, int inputs, int opts,
                        mq_design_kind kind, uint64_t seed, int scramble, int threads,
                        int surrogate)
{
    lua_createtable(L, 0, 8);
    lua_pushvalue(L, source);
    lua_setfield(L, -2, "source");
    if (inputs) {
        lua_pushvalue(L, inputs);
        lua_setfield(L, -2, "inputs");
    }
    if (lua_istable(L, opts)) {
        lua_getfield(L, opts, "outputs");
        lua_setfield(L, -2, "outputs");
    }
    lua_pushinteger(L, kind);
    lua_setfield(L, -2, "design");
    lua_pushinteger(L, (lua_Integer)seed);
    lua_setfield(L, -2, "seed");
    lua_pushboolean(L, scramble);
    lua_setfield(L, -2, "scramble");
    lua_pushinteger(L, threads);
    lua_setfield(L, -2, "threads");
    lua_pushboolean(L, surrogate);
    lua_setfield(L, -2, "surrogate");
    lbind_set_origin(L, result);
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
    int tab = lua_gettop(L), len = (int)lbind_array_len(L, tab, fn, "outputs");
    const char **names = lua_newuserdatauv(L, sizeof(char *) * (size_t)(len + 1), 0);
    for (int k = 1; k <= len; k++) {
        if (lua_rawgeti(L, tab, k) != LUA_TSTRING)
            luaL_error(L, "%s: outputs[%d]: expected a channel name, got %s", fn, k,
                       luaL_typename(L, -1));
        names[k - 1] = lbind_text(L, -1, fn, "outputs"); /* kept alive by the table */
        lua_pop(L, 1);
    }
    *n = len;
    return names;
}

/* Run the ensemble of the scenario at sidx on design d (named design) into
 * a Monte Carlo result in b; seed numbers the runs' own random streams, and
 * a surrogate fit asks the models to be functions of their parameters
 * alone. */
/* The ensemble spec of the scenario at sidx over the space sp (names at
 * names_idx), recording channels (NULL: all); pushes what it points to
 * (its input names and the run state its Lua models run on: pop 2). */
mq_ensemble_spec lbind_scenario_spec(lua_State *L, int sidx, const lbind_space *sp,
                                     int names_idx, uint64_t seed, int surrogate,
                                     const char **channels, int nchannels)
{
    mq_ensemble_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.settings = lbind_scenario_loop(L, sidx, &spec.loop);
    spec.loop.pure = surrogate;
    spec.seed = seed;
    spec.ninputs = sp->ninputs;
    spec.inputs = sp->dists;
    spec.correlation = sp->correlation;
    spec.input_names = lbind_space_names(L, names_idx, sp->ninputs);
    spec.nbindings = sp->nbindings;
    spec.bindings = sp->bindings;
    spec.nchannels = nchannels;
    spec.channels = channels;
    spec.loop.context = lbind_push_run_state(L); /* the ensemble's Lua models run on it */
    return spec;
}

/* Refuse an ensemble of n samples of the scenario at sidx whose outputs
 * would not fit, before its design is made. */
static void scenario_check(lua_State *L, int sidx, const lbind_space *sp, int names_idx,
                           int surrogate, const char **channels, int nchannels, int n,
                           const char *fn)
{
    mq_ensemble_spec spec = lbind_scenario_spec(L, sidx, sp, names_idx, 0, surrogate, channels,
                                          nchannels);
    mq_error err;
    mq_errcode rc = mq_ensemble_check(&spec, n, &err);
    lua_pop(L, 2);
    if (rc != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
}

/* Say on stderr that the ensemble fn was interrupted, with what it keeps;
 * consume the interrupt. */
static void note_interrupted(lua_State *L, const char *fn, const mq_study *study, int surrogate)
{
    lbind_interrupt_consume(L);
    int n = mq_study_samples(study);
    fprintf(stderr, "%s: interrupted after %d of %d samples; the result holds them%s\n", fn,
            n - mq_study_pending(study), n,
            surrogate ? " (no surrogate was fitted: r:refit{} fits one to them)" : "");
}

/* Where an ensemble keeps its checkpoint, and how often it saves it. */
typedef struct {
    const char *path;
    double every;
} checkpoint_plan;

/* The checkpoint options of the table at idx: NULL without one (cp holds
 * them otherwise). */
static const checkpoint_plan *read_plan(lua_State *L, int idx, checkpoint_plan *cp,
                                        const char *fn)
{
    cp->path = lbind_read_checkpoint(L, idx, &cp->every, fn);
    return cp->path ? cp : NULL;
}

/* Refuse a checkpoint in a shard or an MPI job: each part would need its
 * own file. */
static void checkpoint_alone(lua_State *L, const char *fn)
{
    int lo, hi;
    if (lbind_shard_range(L, 1, &lo, &hi) || mq_cluster_size() > 1)
        luaL_error(L, "%s: checkpoint: expected a whole ensemble in one process, got a shard or "
                      "an MPI rank", fn);
}

/* The progress of an ensemble run piece by piece: the pieces' counts
 * offset by what was done before them. */
typedef struct {
    lbind_progress bar;
    int base, total;
} piece_progress;

static void piece_update(void *ctx, int finished, int total)
{
    piece_progress *p = ctx;
    (void)total;
    lbind_progress_update(&p->bar, p->base + finished, p->total);
}

/* Replace b's result by one of study s (its reference given to the box). */
static void set_study(lua_State *L, result_box *b, mq_study *s, const char *fn)
{
    mq_error err;
    mq_result *r = mq_result_new(s, NULL, &err);
    mq_study_free(s); /* the result holds it */
    if (!r)
        luaL_error(L, "%s: %s", fn, err.msg);
    mq_result_free(b->r);
    b->r = r;
}

/* Run spec at the points of d its checkpoint does not hold, piece by
 * piece, into b (every sample run so far): saved every cp->every seconds,
 * when Ctrl-C stops it and at the end. Returns 1 when Ctrl-C stopped it. */
static int checkpointed_runs(lua_State *L, mq_ensemble_spec *spec, const mq_design *d,
                             int first, const char *design, int threads,
                             const checkpoint_plan *cp, const char *fn, result_box *b)
{
    checkpoint_alone(L, fn);
    lbind_push_spec_fingerprint(L, spec);
    const char *fingerprint = lua_tostring(L, -1);
    lbind_checkpoint_load(L, cp->path, fingerprint, d, fn, b);
    int piece = 16 * threads > 64 ? 16 * threads : 64, pending = 0;
    for (int i = 0; i < d->n; i++)
        pending += !b->r || mq_study_state(mq_result_study(b->r), i) == 0;
    piece_progress progress = { { 0 }, 0, pending };
    lbind_progress_start(&progress.bar);
    mq_ensemble_status status = MQ_ENSEMBLE_COMPLETED;
    double last = lbind_clock();
    for (int i = 0; i < d->n && status == MQ_ENSEMBLE_COMPLETED;) {
        const mq_study *have = b->r ? mq_result_study(b->r) : NULL;
        if (have && mq_study_state(have, i) != 0) {
            i++;
            continue;
        }
        int j = i + 1;
        while (j < d->n && j - i < piece && !(have && mq_study_state(have, j) != 0))
            j++;
        mq_design part = { j - i, d->d, d->xi + (size_t)i * (size_t)d->d, d->w ? d->w + i : NULL };
        spec->first = first + i; /* each sample keeps its random stream */
        mq_study *ran;
        mq_error err;
        mq_errcode rc = mq_ensemble_run(spec, &part, threads, piece_update, &progress,
                                        &lbind_interrupt, &status, &ran, &err);
        if (rc != MQ_OK) {
            lbind_progress_end(&progress.bar);
            luaL_error(L, "%s: %s", fn, err.msg);
        }
        mq_study_set_design_name(ran, design);
        mq_study *whole = have ? NULL : mq_study_place(ran, d, i, MQ_STUDY_MAX_BYTES, &err);
        if (have)
            rc = mq_study_copy_samples(mq_result_study(b->r), i, ran, &err);
        mq_study_free(ran);
        if (!have && whole)
            set_study(L, b, whole, fn);
        if ((have && rc != MQ_OK) || (!have && !whole)) {
            lbind_progress_end(&progress.bar);
            luaL_error(L, "%s: checkpoint '%s': %s", fn, cp->path, err.msg);
        }
        progress.base += j - i;
        i = j;
        if (status == MQ_ENSEMBLE_INTERRUPTED || lbind_clock() - last >= cp->every) {
            lbind_checkpoint_save(L, cp->path, b, fingerprint, fn);
            last = lbind_clock();
        }
    }
    lbind_progress_end(&progress.bar);
    lbind_checkpoint_save(L, cp->path, b, fingerprint, fn);
    lua_pop(L, 1);
    return status == MQ_ENSEMBLE_INTERRUPTED;
}

/* The threads an ensemble of spec runs on: one when a model is written in
 * Lua, which runs on one thread. Warns when every run would be the same. */
int lbind_ensemble_threads(lua_State *L, const mq_ensemble_spec *spec, const lbind_space *sp,
                           int surrogate, int threads, const char *fn)
{
    if (!surrogate && sp->ninputs == 0 && mq_loop_noise_source(&spec->loop, NULL, 0) < 0)
        fprintf(stderr, "%s: no random inputs, and no model draws its own noise: every run is "
                        "the same\n", fn);
    if (lbind_is_lua_model(L, spec->loop.plant) || lbind_is_lua_model(L, spec->loop.controller))
        threads = 1;
    for (int j = 0; j < spec->loop.ndisturbances; j++)
        if (lbind_is_lua_model(L, spec->loop.disturbance[j]))
            threads = 1;
    return threads;
}

/* Run the ensemble of the scenario at sidx on the points of d into b, with
 * its checkpoint cp (NULL: none). Returns 1 when Ctrl-C stopped it: b then
 * holds the samples done. */
static int scenario_ensemble(lua_State *L, int sidx, const lbind_space *sp, int names_idx,
                             const mq_design *d, int first, const char *design, int threads,
                             uint64_t seed, int surrogate, const char **channels,
                             int nchannels, const checkpoint_plan *cp, const char *fn,
                             result_box *b)
{
    mq_ensemble_spec spec = lbind_scenario_spec(L, sidx, sp, names_idx, seed, surrogate, channels,
                                          nchannels);
    int lo, hi, sharded = lbind_shard_range(L, d->n, &lo, &hi);
    int ranked = !sharded && lbind_rank_range(d->n, &lo, &hi);
    spec.first = first;
    threads = lbind_ensemble_threads(L, &spec, sp, surrogate, threads, fn);
    if (cp) {
        int stopped = checkpointed_runs(L, &spec, d, first, design, threads, cp, fn, b);
        lua_pop(L, 2);
        if (stopped)
            note_interrupted(L, fn, mq_result_study(b->r), surrogate);
        return stopped;
    }
    mq_study *study;
    mq_ensemble_status status;
    mq_error err;
    lbind_progress progress;
    lbind_progress_start(&progress);
    spec.lo = lo; /* a share: the others stay pending */
    spec.hi = hi;
    mq_errcode rc = mq_ensemble_run(&spec, d, threads, lbind_progress_update, &progress,
                                    &lbind_interrupt, &status, &study, &err);
    lbind_progress_end(&progress);
    lua_pop(L, 2);
    if (rc != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    if (ranked) { /* every rank's share on every rank: each holds the whole study */
        rc = mq_cluster_gather(study, &err);
        status = mq_cluster_any(status == MQ_ENSEMBLE_INTERRUPTED) ? MQ_ENSEMBLE_INTERRUPTED
                                                                    : MQ_ENSEMBLE_COMPLETED;
        if (rc != MQ_OK) {
            mq_study_free(study);
            luaL_error(L, "%s: %s", fn, err.msg);
        }
    }
    mq_study_set_design_name(study, design);
    b->r = mq_result_new(study, NULL, &err);
    mq_study_free(study); /* the result holds it */
    if (!b->r)
        luaL_error(L, "%s: %s", fn, err.msg);
    if (status == MQ_ENSEMBLE_INTERRUPTED)
        note_interrupted(L, fn, study, surrogate);
    return status == MQ_ENSEMBLE_INTERRUPTED;
}

/* ---- streamed Monte Carlo: moments alone (store = "moments") ---------- */

/* The samples of a piece of a streamed ensemble: a block for each rank. */
static int stream_piece(void)
{
    return MQ_MOMENTS_BLOCK * mq_cluster_size();
}

/* Where a streamed ensemble's points come from: the design's (d->xi), or
 * for a sequence (mc, halton, sobol: point i depends on (seed, i) alone)
 * made a piece at a time, so that no point is kept. */
typedef struct {
    mq_design_kind kind;
    uint64_t seed;
    int scramble;
} point_source;

/* The design of n samples the stream runs: points only for lhs, whose
 * strata need them all (pushed, as make_design does). */
static mq_design *stream_design(lua_State *L, const char *fn, const point_source *ps,
                                const lbind_space *sp, int n)
{
    if (ps->kind == MQ_DESIGN_LHS)
        return make_design(L, fn, ps->kind, sp, n, 0, ps->seed, ps->scramble);
    mq_design *d = push_design(L);
    d->n = n;
    d->d = sp->ninputs;
    return d;
}

/* The points of samples lo .. lo + n - 1: the design's, or made into buf
 * (room for a piece). */
static const double *piece_points(lua_State *L, const mq_design *d, const point_source *ps,
                                  const lbind_space *sp, int lo, int n, double *buf,
                                  const char *fn)
{
    if (d->xi)
        return d->xi + (size_t)lo * (size_t)d->d;
    mq_design made;
    mq_error err;
    if (mq_design_range(ps->kind, sp->germs, d->d, lo, n, ps->seed, ps->scramble, &made,
                        &err) != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    memcpy(buf, made.xi, sizeof(double) * (size_t)n * (size_t)d->d);
    mq_design_free(&made);
    return buf;
}

/* Refuse what a streamed ensemble cannot do: a checkpoint (cp) or a shard,
 * which would need the samples, or their blocks, saved. */
static void stream_alone(lua_State *L, const checkpoint_plan *cp, const char *fn)
{
    int lo, hi;
    if (cp || lbind_shard_range(L, 1, &lo, &hi))
        luaL_error(L, "%s: store: \"moments\" runs in one process or under MPI: expected no "
                      "%s; run with store = \"samples\" for it", fn,
                   cp ? "checkpoint" : "--shard");
}

/* Fold piece (a study of the samples lo .. of d; its reference taken) into
 * the moments study of b, made of the first piece's shape. */
static void fold_piece(lua_State *L, result_box *b, const mq_design *d, int lo, mq_study *piece,
                       const char *fn)
{
    mq_error err;
    if (!b->r) {
        mq_study *m = mq_study_like(piece, d, 0, &err);
        if (!m) {
            mq_study_free(piece);
            luaL_error(L, "%s: %s", fn, err.msg);
        }
        set_study(L, b, m, fn);
    }
    mq_errcode rc = mq_study_fold(mq_result_study(b->r), lo, piece, &err);
    mq_study_free(piece);
    if (rc != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
}

/* The ensemble of the scenario at sidx on the points of d, streamed into
 * b piece by piece: each piece split over the ranks, gathered, folded,
 * dropped. Returns 1 when Ctrl-C stopped it: b then holds the moments of
 * the samples done. */
static int scenario_moments(lua_State *L, int sidx, const lbind_space *sp, int names_idx,
                            const mq_design *d, const point_source *ps, int threads,
                            const char **channels, int nchannels, const char *fn, result_box *b)
{
    double *buf = lua_newuserdatauv(L, sizeof(double) * (size_t)stream_piece() *
                                           (size_t)(d->d > 0 ? d->d : 1), 0);
    mq_ensemble_spec spec = lbind_scenario_spec(L, sidx, sp, names_idx, ps->seed, 0, channels,
                                                nchannels);
    threads = lbind_ensemble_threads(L, &spec, sp, 0, threads, fn);
    piece_progress progress = { { 0 }, 0, d->n };
    lbind_progress_start(&progress.bar);
    mq_ensemble_status status = MQ_ENSEMBLE_COMPLETED;
    for (int lo = 0; lo < d->n && status == MQ_ENSEMBLE_COMPLETED; lo += stream_piece()) {
        int n = d->n - lo < stream_piece() ? d->n - lo : stream_piece();
        mq_design piece = { n, d->d, (double *)piece_points(L, d, ps, sp, lo, n, buf, fn), NULL };
        int ranked = lbind_rank_range(n, &spec.lo, &spec.hi);
        spec.first = lo; /* each sample keeps its random stream */
        mq_study *ran = NULL;
        mq_error err;
        mq_errcode rc = mq_ensemble_run(&spec, &piece, threads, piece_update, &progress,
                                        &lbind_interrupt, &status, &ran, &err);
        if (rc == MQ_OK && ranked) { /* the piece whole on every rank */
            rc = mq_cluster_gather(ran, &err);
            status = mq_cluster_any(status == MQ_ENSEMBLE_INTERRUPTED) ? MQ_ENSEMBLE_INTERRUPTED
                                                                        : MQ_ENSEMBLE_COMPLETED;
        }
        if (rc != MQ_OK) {
            mq_study_free(ran);
            lbind_progress_end(&progress.bar);
            luaL_error(L, "%s: %s", fn, err.msg);
        }
        mq_study_set_design_name(ran, mq_design_name(ps->kind));
        fold_piece(L, b, d, lo, ran, fn);
        progress.base += n;
    }
    lbind_progress_end(&progress.bar);
    lua_pop(L, 3);
    return status == MQ_ENSEMBLE_INTERRUPTED;
}

/* What follows an ensemble's runs, the result at stack index result (its
 * origin kept): the fit by method (NULL: Monte Carlo; none when the
 * ensemble was interrupted), or, in a shard, saving it with the fit for
 * the merge to make. */
static void finish(lua_State *L, int result, const model *method, int interrupted,
                   const char *fn)
{
    result_box *b = lua_touserdata(L, result);
    int lo, hi;
    if (lbind_shard_range(L, 1, &lo, &hi)) {
        lbind_warn_failures(fn, mq_result_study(b->r));
        lbind_shard_save(L, result, method, fn);
    } else if (method && !interrupted) {
        lbind_fit(L, b, method, fn);
    } else if (!interrupted) {
        lbind_warn_failures(fn, mq_result_study(b->r));
    }
}

/* Refuse a scenario's space without a random input: fn needs one. */
static void need_inputs(lua_State *L, const lbind_space *sp, const char *fn)
{
    if (sp->ninputs == 0)
        luaL_error(L, "%s: no random inputs: give a parameter a random value, e.g. "
                      "mass = uq.normal(0.429, 0.02)", fn);
}

/* The design of a fit: the host options p for the method model at midx
 * in space sp, scrambled when scramble is set; pushes it (Lua-owned) and
 * returns it. */
static mq_design *fit_design(lua_State *L, const char *fn, const mq_params *p, int midx,
                             const lbind_space *sp, int scramble)
{
    model *method = lua_touserdata(L, midx);
    mq_design_kind kind = (mq_design_kind)option(p, O_DESIGN);
    int quadrature = mq_design_is_quadrature(kind);
    need_inputs(L, sp, fn);
    if ((method->c->ops.surrogate->flags & MQ_SURROGATE_QUADRATURE) && !quadrature)
        luaL_error(L, "%s: design: method '%s' fits by quadrature: expected 'tensor' or "
                      "'smolyak', got '%s'", fn, method->c->name, mq_design_name(kind));
    mq_fit_plan plan = lbind_plan(L, method, sp->ninputs, sp->germs, fn);
    int samples = (int)option(p, O_SAMPLES), level = (int)option(p, O_LEVEL);
    if (!quadrature && samples == 0) {
        if (plan.min_samples < 1)
            luaL_error(L, "%s: samples: expected a number of runs (method '%s' has no "
                          "default), got 0", fn, method->c->name);
        samples = 2 * plan.min_samples;
    }
    if (!quadrature && samples < plan.min_samples)
        luaL_error(L, "%s: samples: expected at least %d samples for the %s, got %d", fn,
                   plan.min_samples, plan.what, samples);
    if (quadrature && level == 0 && (level = plan.level) == 0)
        luaL_error(L, "%s: level: expected the level of the quadrature (method '%s' has no "
                      "default), got 0", fn, method->c->name);
    return make_design(L, fn, kind, sp, samples, level, (uint64_t)option(p, O_SEED), scramble);
}

/* The fit of the scenario at 1 by the method model at midx, with the
 * options of the table at 2 (the method's go to it); pushes the result. */
static int scenario_fit(lua_State *L, int midx, const char *fn)
{
    static const char *const skip[] = { "method", "outputs", "scramble", "checkpoint",
                                        "checkpoint_every", NULL };
    lbind_opt_table(L, 2, fn, "options");
    model *method = lua_touserdata(L, midx);
    mq_params *p = lbind_push_model(L, NULL, &fit_schema, fn, 0)->p;
    if (lua_istable(L, 2))
        lbind_split_options(L, 2, midx, lua_gettop(L), skip, fn);
    lbind_space sp;
    lbind_scenario_space(L, 1, &sp);
    int names = lua_gettop(L), nch;
    const char **channels = read_outputs(L, 2, &nch, fn);
    mq_design_kind kind = (mq_design_kind)option(p, O_DESIGN);
    int scramble = read_scramble(L, 2, kind, fn);
    if (!mq_design_is_quadrature(kind) && option(p, O_SAMPLES) > 0)
        scenario_check(L, 1, &sp, names, 1, channels, nch, (int)option(p, O_SAMPLES), fn);
    mq_design *d = fit_design(L, fn, p, midx, &sp, scramble);
    result_box *b = lbind_push_result(L);
    int result = lua_gettop(L);
    checkpoint_plan plan;
    const checkpoint_plan *cp = read_plan(L, 2, &plan, fn);
    int interrupted = scenario_ensemble(L, 1, &sp, names, d, 0, mq_design_name(kind),
                                        (int)option(p, O_THREADS), (uint64_t)option(p, O_SEED),
                                        1, channels, nch, cp, fn, b);
    keep_origin(L, result, 1, 0, 2, kind, (uint64_t)option(p, O_SEED), scramble,
                (int)option(p, O_THREADS), 1);
    finish(L, result, method, interrupted, fn);
    lua_pushvalue(L, result);
    return 1;
}

/* The method of s:pce and uq.pce: projection on a quadrature design (the
 * option design of the table at idx), regression otherwise; pushes it. */
static int pce_method(lua_State *L, int idx, const char *fn)
{
    const char *name = "pce_regression";
    if (lua_istable(L, idx) && lua_getfield(L, idx, "design") == LUA_TSTRING) {
        mq_design_kind kind;
        if (mq_design_lookup(lbind_text(L, -1, fn, "design"), &kind, NULL) == MQ_OK &&
            mq_design_is_quadrature(kind))
            name = "pce_projection";
    }
    if (lua_istable(L, idx))
        lua_pop(L, 1);
    lua_pushstring(L, name);
    lbind_push_method(L, -1, fn);
    return lua_gettop(L);
}

/* s:pce{ order=, truncation=, samples=, design=, level=, seed=, threads=,
 * outputs= } -> result: s:surrogate with the method pce_regression, or
 * pce_projection on a quadrature design. */
static int scenario_pce(lua_State *L)
{
    lbind_check_args(L, 1, 1, "scenario:pce", "({ options })");
    return scenario_fit(L, pce_method(L, 2, "scenario:pce"), "scenario:pce");
}

/* s:surrogate{ method=, <its options>, samples=, design=, level=, seed=,
 * threads=, outputs= } -> result */
static int scenario_surrogate(lua_State *L)
{
    const char *fn = "scenario:surrogate";
    lbind_check_args(L, 1, 1, fn, "({ method=, options })");
    if (!lua_istable(L, 2) || lua_getfield(L, 2, "method") == LUA_TNIL)
        return luaL_error(L, "%s: method: expected the name of a surrogate method (see "
                             "uq.components()), got nil", fn);
    lbind_push_method(L, -1, fn);
    return scenario_fit(L, lua_gettop(L), fn);
}

/* s:montecarlo{ samples=, design=, seed=, threads=, outputs= } -> result */
static int scenario_montecarlo(lua_State *L)
{
    const char *fn = "scenario:montecarlo";
    lbind_check_args(L, 1, 1, fn, "({ options })");
    const mq_params *p = read_options(L, 2, &mc_schema, fn);
    lbind_space sp;
    lbind_scenario_space(L, 1, &sp);
    int names = lua_gettop(L), nch;
    const char **channels = read_outputs(L, 2, &nch, fn);
    mq_design_kind kind = mc_designs[(int)option(p, M_DESIGN)];
    int scramble = read_scramble(L, 2, kind, fn);
    int moments = (int)option(p, M_STORE) == 1; /* then a piece at a time is held */
    scenario_check(L, 1, &sp, names, 0, channels, nch,
                   moments ? stream_piece() : (int)option(p, M_SAMPLES), fn);
    point_source ps = { kind, (uint64_t)option(p, M_SEED), scramble };
    mq_design *d = moments ? stream_design(L, fn, &ps, &sp, (int)option(p, M_SAMPLES))
                           : make_design(L, fn, kind, &sp, (int)option(p, M_SAMPLES), 0,
                                         ps.seed, scramble);
    result_box *b = lbind_push_result(L);
    int result = lua_gettop(L);
    checkpoint_plan plan;
    const checkpoint_plan *cp = read_plan(L, 2, &plan, fn);
    if (moments) {
        stream_alone(L, cp, fn);
        if (scenario_moments(L, 1, &sp, names, d, &ps, (int)option(p, M_THREADS), channels,
                             nch, fn, b))
            note_interrupted(L, fn, mq_result_study(b->r), 0);
    } else {
        scenario_ensemble(L, 1, &sp, names, d, 0, mq_design_name(kind),
                          (int)option(p, M_THREADS), (uint64_t)option(p, M_SEED), 0, channels,
                          nch, cp, fn, b);
    }
    keep_origin(L, result, 1, 0, 2, kind, (uint64_t)option(p, M_SEED), scramble,
                (int)option(p, M_THREADS), 0);
    finish(L, result, NULL, 0, fn);
    lua_pushvalue(L, result);
    return 1;
}

/* The study of f's outputs at the n points of d (a design named design,
 * NULL: none yet): a number (scalar "y") or an array of width numbers
 * (series "y" over indices 1..width), made into a Monte Carlo result in b. */
static mq_study *function_shape(lua_State *L, const lbind_space *sp, int names_idx, const mq_design *d,
                                const char *design, int series, int width, const char *fn,
                                result_box *b)
{
    double *times = lua_newuserdatauv(L, sizeof(double) * (size_t)width, 0);
    for (int k = 0; k < width; k++)
        times[k] = k + 1;
    const char *y = "y";
    mq_study_shape shape = { series ? width : 0, times, series, &y, NULL, !series, &y, NULL,
                             sp->dists, lbind_space_names(L, names_idx, sp->ninputs),
                             sp->correlation };
    mq_error err;
    mq_study *study = mq_study_new(d, &shape, MQ_STUDY_MAX_BYTES, &err);
    lua_pop(L, 2);
    if (!study)
        luaL_error(L, "%s: %s", fn, err.msg);
    if (design) /* a checkpoint saves it before the ensemble ends */
        mq_study_set_design_name(study, design);
    b->r = mq_result_new(study, NULL, &err);
    mq_study_free(study); /* the result holds it */
    if (!b->r)
        luaL_error(L, "%s: %s", fn, err.msg);
    return study;
}

/* Call f (at fidx) at every point of d, samples first + 1, ... of the
 * ensemble (their numbers in messages), with the physical input values;
 * the first result fixes the shape, unless b already holds a study of d
 * (a piece of a streamed ensemble): a number (scalar "y") or an array
 * (series "y" over indices 1..k). The progress goes to bar, offset by
 * first (NULL: a bar of its own). Returns 1 when Ctrl-C stopped it: b then
 * holds the samples done (an error before the first). */
static int function_study(lua_State *L, int fidx, const lbind_space *sp, int names_idx,
                          const mq_design *d, const char *design, int first,
                          const checkpoint_plan *cp, piece_progress *bar, const char *fn,
                          result_box *b)
{
    mq_study *study = NULL;
    int width = 0, series = 0, shaped = -1; /* the sample whose outputs gave the shape */
    double *out = NULL;
    int top = lua_gettop(L);
    luaL_checkstack(L, sp->ninputs + 4, "too many inputs");
    double *x = lua_newuserdatauv(L, sizeof(double) * (size_t)(sp->ninputs + 1), 0);
    const char *fingerprint = NULL;
    double last = lbind_clock();
    if (cp) { /* resume: the checkpoint's samples, its shape */
        checkpoint_alone(L, fn);
        lbind_push_function_fingerprint(L, fidx);
        fingerprint = lua_tostring(L, -1);
        lbind_checkpoint_load(L, cp->path, fingerprint, d, fn, b);
    }
    if (b->r) { /* the shape of the checkpoint's samples, or of the stream's */
        study = mq_result_study(b->r);
        series = mq_study_series(study) > 0;
        width = series ? mq_study_times(study) : mq_study_scalars(study);
        out = lua_newuserdatauv(L, sizeof(double) * (size_t)width, 0);
    }
    piece_progress own = { { 0 }, 0, d->n };
    if (!bar)
        lbind_progress_start(&own.bar);
    piece_progress *progress = bar ? bar : &own;
    int lo, hi, interrupted = 0;
    if (lbind_shard_range(L, d->n, &lo, &hi) && lo == hi)
        luaL_error(L, "%s: this shard has no sample of the %d (too many shards): a function's "
                      "first sample gives the outputs' shape", fn, d->n);
    int ranked = lbind_rank_range(d->n, &lo, &hi);
    for (int i = lo; i < hi && !interrupted; i++) {
        if (study && mq_study_state(study, i) != 0) /* in the checkpoint */
            continue;
        unsigned stops = lbind_interrupt_stops();
        int failed = 0;
        if (!lbind_interrupt) {
            lua_pushvalue(L, fidx);
            mq_inputs_values(sp->dists, sp->factor, sp->ninputs,
                             d->xi + (size_t)i * (size_t)d->d, x);
            for (int k = 0; k < sp->ninputs; k++)
                lua_pushnumber(L, x[k]);
            failed = lua_pcall(L, sp->ninputs, 1, 0) != LUA_OK;
        }
        if (lbind_interrupt || lbind_interrupt_stops() != stops) {
            if (!study)
                luaL_error(L, "%s: interrupted before the first sample was done", fn);
            interrupted = 1;
            break;
        }
        if (failed) {
            char text[MQ_ERRMSG_SIZE];
            lbind_progress_end(&progress->bar);
            lbind_error_text(L, -1, text, sizeof text);
            luaL_error(L, "%s: f failed at sample %d: %s", fn, first + i + 1, text);
        }
        int t = lua_type(L, -1);
        if (!study) {
            if (t != LUA_TNUMBER && t != LUA_TTABLE)
                luaL_error(L, "%s: f: expected it to return a number or an array of numbers, "
                              "got %s", fn, luaL_typename(L, -1));
            series = t == LUA_TTABLE;
            width = series ? (int)luaL_len(L, -1) : 1;
            if (width < 1)
                luaL_error(L, "%s: f returned an empty array", fn);
            study = function_shape(L, sp, names_idx, d, design, series, width, fn, b);
            out = lua_newuserdatauv(L, sizeof(double) * (size_t)width, 0);
            lua_insert(L, -2); /* the buffer below f's result */
            shaped = i;
        }
        if (series != (t == LUA_TTABLE) || (series && luaL_len(L, -1) != width)) {
            luaL_error(L, "%s: f returned %s at sample %d, but %s %s", fn,
                       series ? "another shape" : luaL_typename(L, -1), first + i + 1,
                       series ? "an array" : "a number",
                       shaped >= 0 ? lua_pushfstring(L, "at sample %d", first + shaped + 1)
                       : cp        ? "in the checkpoint"
                                   : "at the samples before");
        }
        for (int k = 0; k < width; k++) {
            if (series && lua_rawgeti(L, -1, k + 1) != LUA_TNUMBER)
                luaL_error(L, "%s: f returned a non-number at index %d of sample %d", fn, k + 1,
                           first + i + 1);
            out[k] = lua_tonumber(L, -1);
            if (!isfinite(out[k]))
                luaL_error(L, "%s: f returned %s at index %d of sample %d; expected finite "
                              "numbers", fn, isnan(out[k]) ? "nan" : "inf", k + 1,
                           first + i + 1);
            if (series)
                lua_pop(L, 1);
        }
        lua_pop(L, 1);
        mq_study_set(study, i, out);
        lbind_progress_update(&progress->bar, progress->base + i + 1 - lo, progress->total);
        if (cp && lbind_clock() - last >= cp->every) {
            lbind_checkpoint_save(L, cp->path, b, fingerprint, fn);
            last = lbind_clock();
        }
    }
    if (cp)
        lbind_checkpoint_save(L, cp->path, b, fingerprint, fn);
    if (!bar)
        lbind_progress_end(&own.bar);
    if (ranked) { /* every rank's share on every rank */
        mq_error err;
        if (mq_cluster_gather(study, &err) != MQ_OK)
            luaL_error(L, "%s: %s", fn, err.msg);
        interrupted = mq_cluster_any(interrupted);
    }
    lua_settop(L, top);
    return interrupted;
}

/* f (at fidx) at the points of d, streamed into b piece by piece as
 * scenario_moments does. Returns 1 when Ctrl-C stopped it. */
static int function_moments(lua_State *L, int fidx, const lbind_space *sp, int names_idx,
                            const mq_design *d, const point_source *ps, const char *fn,
                            result_box *b)
{
    int stopped = 0;
    double *buf = lua_newuserdatauv(L, sizeof(double) * (size_t)stream_piece() *
                                           (size_t)(d->d > 0 ? d->d : 1), 0);
    piece_progress progress = { { 0 }, 0, d->n };
    lbind_progress_start(&progress.bar);
    for (int lo = 0; lo < d->n && !stopped; lo += stream_piece()) {
        int n = d->n - lo < stream_piece() ? d->n - lo : stream_piece();
        mq_design part = { n, d->d, (double *)piece_points(L, d, ps, sp, lo, n, buf, fn), NULL };
        result_box *pb = lbind_push_result(L);
        mq_error err;
        if (b->r) { /* the shape of the samples before */
            mq_study *like = mq_study_like(mq_result_study(b->r), &part, 1, &err);
            if (!like)
                luaL_error(L, "%s: %s", fn, err.msg);
            set_study(L, pb, like, fn);
        }
        stopped = function_study(L, fidx, sp, names_idx, &part, NULL, lo, NULL, &progress, fn,
                                 pb);
        mq_study *ran = mq_study_retain(mq_result_study(pb->r));
        mq_result_free(pb->r);
        pb->r = NULL;
        lua_pop(L, 1);
        fold_piece(L, b, d, lo, ran, fn);
        progress.base += n;
    }
    lbind_progress_end(&progress.bar);
    lua_pop(L, 1);
    return stopped;
}

/* The fit of the function at 1 of the inputs at 2 by the method model at
 * midx, with the options of the table at 3; pushes the result. */
static int function_fit(lua_State *L, int midx, const char *fn)
{
    static const char *const skip[] = { "method", "outputs", "scramble", "checkpoint",
                                        "checkpoint_every", NULL };
    model *method = lua_touserdata(L, midx);
    mq_params *p = lbind_push_model(L, NULL, &fit_schema, fn, 0)->p;
    if (lua_istable(L, 3))
        lbind_split_options(L, 3, midx, lua_gettop(L), skip, fn);
    lbind_space sp;
    lbind_function_space(L, 2, &sp, fn);
    int names = lua_gettop(L);
    mq_design_kind kind = (mq_design_kind)option(p, O_DESIGN);
    int scramble = read_scramble(L, 3, kind, fn);
    mq_design *d = fit_design(L, fn, p, midx, &sp, scramble);
    result_box *b = lbind_push_result(L);
    int result = lua_gettop(L);
    checkpoint_plan plan;
    const checkpoint_plan *cp = read_plan(L, 3, &plan, fn);
    int interrupted = function_study(L, 1, &sp, names, d, mq_design_name(kind), 0, cp, NULL,
                                     fn, b);
    if (interrupted)
        note_interrupted(L, fn, mq_result_study(b->r), 1);
    mq_study_set_design_name(mq_result_study(b->r), mq_design_name(kind));
    keep_origin(L, result, 1, 2, 3, kind, (uint64_t)option(p, O_SEED), scramble, 0, 1);
    finish(L, result, method, interrupted, fn);
    lua_pushvalue(L, result);
    return 1;
}

/* The arguments f, inputs[, opts] of the function fits, checked. */
static void check_function_args(lua_State *L, const char *fn)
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
    check_function_args(L, fn);
    if (lua_istable(L, 3) && lua_getfield(L, 3, "method") != LUA_TNIL) {
        lbind_push_method(L, -1, fn);
        return function_fit(L, lua_gettop(L), fn);
    }
    return function_fit(L, pce_method(L, 3, fn), fn);
}

/* uq.montecarlo(f, inputs, opts) -> result */
static int function_montecarlo(lua_State *L)
{
    const char *fn = "uq.montecarlo";
    check_function_args(L, fn);
    const mq_params *p = read_options(L, 3, &mc_schema, fn);
    lbind_space sp;
    lbind_function_space(L, 2, &sp, fn);
    if (sp.ninputs == 0) /* a Lua function draws no noise of its own through mavuq */
        return luaL_error(L, "%s: inputs: expected at least one random input, got none", fn);
    int names = lua_gettop(L);
    mq_design_kind kind = mc_designs[(int)option(p, M_DESIGN)];
    int scramble = read_scramble(L, 3, kind, fn);
    int moments = (int)option(p, M_STORE) == 1;
    point_source ps = { kind, (uint64_t)option(p, M_SEED), scramble };
    mq_design *d = moments ? stream_design(L, fn, &ps, &sp, (int)option(p, M_SAMPLES))
                           : make_design(L, fn, kind, &sp, (int)option(p, M_SAMPLES), 0,
                                         ps.seed, scramble);
    result_box *b = lbind_push_result(L);
    int result = lua_gettop(L);
    checkpoint_plan plan;
    const checkpoint_plan *cp = read_plan(L, 3, &plan, fn);
    if (moments)
        stream_alone(L, cp, fn);
    if (moments ? function_moments(L, 1, &sp, names, d, &ps, fn, b)
                : function_study(L, 1, &sp, names, d, mq_design_name(kind), 0, cp, NULL, fn, b))
        note_interrupted(L, fn, mq_result_study(b->r), 0);
    mq_study_set_design_name(mq_result_study(b->r), mq_design_name(kind));
    keep_origin(L, result, 1, 2, 3, kind, (uint64_t)option(p, M_SEED), scramble, 0, 0);
    finish(L, result, NULL, 0, fn);
    lua_pushvalue(L, result);
    return 1;
}

/* Sample i's physical value of input k from the data at xidx: a row
 * x[i] (an array in the inputs' order, or values by name), or the CSV
 * column of the input's name (columns at cidx); where it was found into
 * what (len chars). */
static double data_value(lua_State *L, int xidx, int cidx, int names, int i, int k,
                         char *what, size_t len, const char *fn)
{
    lua_rawgeti(L, names, k + 1);
    const char *name = lua_tostring(L, -1);
    if (cidx) {
        snprintf(what, len, "x: column '%s' row %d", name, i + 1);
        if (lua_getfield(L, cidx, name) != LUA_TTABLE)
            luaL_error(L, "%s: x: no column '%s' (the inputs' names are the columns)", fn, name);
        lua_rawgeti(L, -1, i + 1);
    } else {
        snprintf(what, len, "x[%d]", i + 1);
        if (lua_rawgeti(L, xidx, i + 1) != LUA_TTABLE)
            luaL_error(L, "%s: %s: expected a row (values in the inputs' order, or by name), "
                          "got %s", fn, what, luaL_typename(L, -1));
        if (lua_getfield(L, -1, name) != LUA_TNIL) {
            snprintf(what, len, "x[%d].%s", i + 1, name);
        } else {
            lua_pop(L, 1);
            lua_rawgeti(L, -1, k + 1);
            snprintf(what, len, "x[%d][%d]", i + 1, k + 1);
        }
    }
    double x = lbind_check_number(L, -1, fn, what);
    lua_pop(L, 3);
    return x;
}

/* Refuse a key of the row x[i] (the table at row) that is neither a place
 * 1 to d nor an input's name (the array at names): no value is left out. */
static void check_row(lua_State *L, int row, int names, int d, int i, const char *fn)
{
    lua_pushnil(L);
    while (lua_next(L, row)) {
        lua_pop(L, 1);
        int known = lua_isinteger(L, -1) && lua_tointeger(L, -1) >= 1 &&
                    lua_tointeger(L, -1) <= d;
        for (int k = 0; k < d && !known && lua_type(L, -1) == LUA_TSTRING; k++) {
            lua_rawgeti(L, names, k + 1);
            known = lua_rawequal(L, -1, -2);
            lua_pop(L, 1);
        }
        if (known)
            continue;
        if (lua_isinteger(L, -1))
            luaL_error(L, "%s: x[%d]: expected a row of %d value%s (one per input), got one at "
                          "[%I]", fn, i + 1, d, d == 1 ? "" : "s", lua_tointeger(L, -1));
        if (lua_type(L, -1) == LUA_TSTRING)
            luaL_error(L, "%s: x[%d]: expected values by the inputs' names, got '%s', no "
                          "input's", fn, i + 1, lua_tostring(L, -1));
        luaL_error(L, "%s: x[%d]: expected keys 1 to %d or the inputs' names, got a %s key", fn,
                   i + 1, d, luaL_typename(L, -1));
    }
}

/* The germ point of sample i of the data (see data_value) into xi, its
 * physical values into x. */
static void data_point(lua_State *L, int xidx, int cidx, const lbind_space *sp, int names, int i,
                       double *x, double *xi, const char *fn)
{
    char what[96];
    if (!cidx && lua_rawgeti(L, xidx, i + 1) == LUA_TTABLE)
        check_row(L, lua_gettop(L), names, sp->ninputs, i, fn);
    if (!cidx)
        lua_pop(L, 1);
    for (int k = 0; k < sp->ninputs; k++)
        x[k] = data_value(L, xidx, cidx, names, i, k, what, sizeof what, fn);
    int bad;
    mq_error err;
    if (mq_inputs_germs_of(sp->dists, sp->factor, sp->ninputs, x, xi, &bad, &err) != MQ_OK) {
        data_value(L, xidx, cidx, names, i, bad, what, sizeof what, fn);
        lua_rawgeti(L, names, bad + 1);
        luaL_error(L, "%s: %s (input '%s'): %s", fn, what, lua_tostring(L, -1), err.msg);
    }
}

/* uq.fit{ inputs = {...}, x = rows or "file.csv", y = values or column
 * names, method =, <its options> } -> result: a surrogate fitted to
 * samples the user brings. Rows x[i] give the inputs' physical values (in
 * their order, or by name), y[i] a number (the scalar "y") or an array (the
 * series "y"); from a CSV, the columns named as the inputs are x, and y
 * names the output columns (by default every other one). */
static int data_fit(lua_State *L)
{
    const char *fn = "uq.fit";
    static const char *const skip[] = { "inputs", "x", "y", "method", NULL };
    static const mq_schema none = { NULL, 0, NULL, 0 };
    lbind_check_args(L, 0, 1, fn, "{ inputs =, x =, y =, method =, options }");
    lbind_check_table(L, 1, fn, "settings");
    lua_settop(L, 1);
    if (lua_getfield(L, 1, "method") == LUA_TNIL) {
        lua_pop(L, 1);
        lua_pushliteral(L, "pce_regression");
    }
    model *method = lbind_push_method(L, -1, fn);
    int midx = lua_gettop(L);
    lbind_push_model(L, NULL, &none, fn, 0);
    lbind_split_options(L, 1, midx, lua_gettop(L), skip, fn);
    if (lua_getfield(L, 1, "inputs") != LUA_TTABLE)
        return luaL_error(L, "%s: inputs: expected an array of random inputs, got %s", fn,
                          luaL_typename(L, -1));
    lbind_space sp;
    lbind_function_space(L, lua_gettop(L), &sp, fn);
    int names = lua_gettop(L), d = sp.ninputs;
    if (d == 0)
        return luaL_error(L, "%s: inputs: expected at least one random input, got none", fn);
    int xt = lua_getfield(L, 1, "x"), xidx = lua_gettop(L), cidx = 0, n;
    int outs = 0; /* CSV output columns, as an array at outs */
    if (xt == LUA_TSTRING) {
        n = lbind_read_csv(L, lbind_text(L, xidx, fn, "x"), fn, "x");
        cidx = lua_gettop(L) - 1;
        int header = lua_gettop(L);
        lua_newtable(L);
        outs = lua_gettop(L);
        int yt = lua_getfield(L, 1, "y"), m = 0;
        if (yt == LUA_TNIL) { /* every column that is no input */
            for (int k = 1; k <= (int)luaL_len(L, header); k++) {
                lua_rawgeti(L, header, k);
                int input = 0;
                for (int j = 1; j <= d && !input; j++) {
                    lua_rawgeti(L, names, j);
                    input = lua_rawequal(L, -1, -2);
                    lua_pop(L, 1);
                }
                if (!input)
                    lua_rawseti(L, outs, ++m);
                else
                    lua_pop(L, 1);
            }
        } else if (yt == LUA_TSTRING || yt == LUA_TTABLE) {
            int many = yt == LUA_TTABLE;
            int count = many ? (int)luaL_len(L, -1) : 1;
            for (int k = 1; k <= count; k++) {
                if (many)
                    lua_rawgeti(L, -1, k);
                else
                    lua_pushvalue(L, -1);
                const char *col = lbind_text(L, -1, fn, "y");
                lua_getfield(L, cidx, col);
                if (!lua_istable(L, -1))
                    return luaL_error(L, "%s: y: no column '%s' in '%s'", fn, col,
                                      lua_tostring(L, xidx));
                lua_pop(L, 1);
                lua_rawseti(L, outs, ++m);
            }
        } else {
            return luaL_error(L, "%s: y: expected a column name or an array of them, got %s",
                              fn, luaL_typename(L, -1));
        }
        lua_pop(L, 1);
        if (m == 0)
            return luaL_error(L, "%s: y: '%s' has no column besides the inputs'", fn,
                              lua_tostring(L, xidx));
    } else if (xt == LUA_TTABLE) {
        n = (int)lbind_array_len(L, xidx, fn, "x");
        if (lua_getfield(L, 1, "y") != LUA_TTABLE)
            return luaL_error(L, "%s: y: expected an array of the samples' outputs, got %s", fn,
                              luaL_typename(L, -1));
        if ((int)lbind_array_len(L, -1, fn, "y") != n)
            return luaL_error(L, "%s: y: expected %d values (one per row of x), got %d", fn, n,
                              (int)luaL_len(L, -1));
    } else {
        return luaL_error(L, "%s: x: expected the rows of the inputs' values or a CSV file, "
                             "got %s", fn, luaL_typename(L, xidx));
    }
    int yidx = cidx ? 0 : lua_gettop(L);
    if (n < 1)
        return luaL_error(L, "%s: x: expected at least one sample, got none", fn);
    mq_design *des = push_design(L);
    des->xi = malloc(sizeof(double) * (size_t)n * (size_t)d);
    if (!des->xi)
        return luaL_error(L, "%s: out of memory for %d samples", fn, n);
    des->n = n;
    des->d = d;
    double *row = lua_newuserdatauv(L, sizeof(double) * (size_t)d, 0);
    for (int i = 0; i < n; i++)
        data_point(L, xidx, cidx, &sp, names, i, row, des->xi + (size_t)i * (size_t)d, fn);
    lua_pop(L, 1);
    /* the outputs: CSV columns (scalars), or y's numbers or arrays */
    int nout, series = 0;
    if (cidx) {
        nout = (int)luaL_len(L, outs);
    } else {
        lua_rawgeti(L, yidx, 1);
        series = lua_istable(L, -1);
        nout = series ? (int)lbind_array_len(L, -1, fn, "y[1]") : 1;
        lua_pop(L, 1);
        if (nout < 1)
            return luaL_error(L, "%s: y[1]: expected a number or a non-empty array, got an "
                                 "empty table", fn);
    }
    const char **onames = lua_newuserdatauv(L, sizeof(char *) * (size_t)(nout + 1), 0);
    const char *yname = "y";
    for (int k = 0; cidx && k < nout; k++) {
        lua_rawgeti(L, outs, k + 1);
        onames[k] = lbind_name(L, -1, fn, "y: a column's name", 63); /* kept by the array */
        lua_pop(L, 1);
    }
    double *times = lua_newuserdatauv(L, sizeof(double) * (size_t)nout, 0);
    for (int k = 0; k < nout; k++)
        times[k] = k + 1;
    mq_study_shape shape = { series ? nout : 0, times, series, &yname, NULL,
                             series ? 0 : nout, cidx ? onames : &yname, NULL, sp.dists,
                             lbind_space_names(L, names, d), sp.correlation };
    mq_error err;
    result_box *b = lbind_push_result(L);
    int result = lua_gettop(L);
    mq_study *study = mq_study_new(des, &shape, MQ_STUDY_MAX_BYTES, &err);
    if (!study)
        return luaL_error(L, "%s: %s", fn, err.msg);
    b->r = mq_result_new(study, NULL, &err);
    mq_study_free(study); /* the result holds it */
    if (!b->r)
        return luaL_error(L, "%s: %s", fn, err.msg);
    double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)nout, 0);
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < nout; k++) {
            char what[96];
            if (cidx) {
                snprintf(what, sizeof what, "y: column '%s' row %d", onames[k], i + 1);
                lua_getfield(L, cidx, onames[k]);
                lua_rawgeti(L, -1, i + 1);
            } else if (series) {
                snprintf(what, sizeof what, "y[%d]", i + 1);
                if (lua_rawgeti(L, yidx, i + 1) != LUA_TTABLE ||
                    (k == 0 && lbind_array_len(L, -1, fn, what) != nout))
                    return luaL_error(L, "%s: y[%d]: expected an array of %d numbers as y[1], "
                                         "got %s", fn, i + 1, nout,
                                      lua_istable(L, -1) ? "another length" : luaL_typename(L, -1));
                lua_rawgeti(L, -1, k + 1);
                snprintf(what, sizeof what, "y[%d][%d]", i + 1, k + 1);
            } else {
                snprintf(what, sizeof what, "y[%d]", i + 1);
                lua_pushnil(L);
                lua_rawgeti(L, yidx, i + 1);
            }
            y[k] = lbind_check_number(L, -1, fn, what);
            if (!isfinite(y[k]))
                return luaL_error(L, "%s: %s: expected a finite number, got %s", fn, what,
                                  isnan(y[k]) ? "nan" : "inf");
            lua_pop(L, 2);
        }
        mq_study_set(mq_result_study(b->r), i, y);
    }
    mq_study_set_design_name(mq_result_study(b->r), "data");
    lbind_fit(L, b, method, fn);
    lua_pushvalue(L, result);
    return 1;
}

/* Set field `key` of the table on the top to the d values v by input name
 * (names at names_idx), or, with k >= 0, set element k + 1 of the arrays
 * there (made when missing). */
static void set_by_input(lua_State *L, const char *key, const double *v, int d, int names_idx,
                         int k)
{
    if (lua_getfield(L, -1, key) == LUA_TNIL) {
        lua_pop(L, 1);
        lua_newtable(L);
        lua_pushvalue(L, -1);
        lua_setfield(L, -3, key);
    }
    for (int i = 0; i < d; i++) {
        lua_rawgeti(L, names_idx, i + 1);
        const char *name = lua_tostring(L, -1);
        lua_pop(L, 1);
        if (k < 0) {
            lua_pushnumber(L, v[i]);
            lua_setfield(L, -2, name);
            continue;
        }
        if (lua_getfield(L, -1, name) == LUA_TNIL) {
            lua_pop(L, 1);
            lua_newtable(L);
            lua_pushvalue(L, -1);
            lua_setfield(L, -3, name);
        }
        lua_pushnumber(L, v[i]);
        lua_rawseti(L, -2, k + 1);
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
}

/* Push the pick-freeze indices of every output of study (n rows of d
 * inputs, names at names_idx): { output = { first =, total =, lo = {
 * first =, total = }, hi = { ... } } }, arrays over time for a series. */
static void push_pick_freeze(lua_State *L, const mq_study *study, int n, int d, int names_idx,
                             const mq_params *p, const char *fn)
{
    int N = mq_study_samples(study), done = mq_study_done(study);
    for (int i = 0; done < N && i < N; i++)
        if (mq_study_state(study, i) < 0)
            luaL_error(L, "%s: samples: the estimate needs every run, but %d of %d failed "
                          "(run %d: %s)", fn, N - done, N, i + 1, mq_study_reason(study, i));
    int boot = (int)option(p, P_BOOTSTRAP), nt = mq_study_times(study);
    double level = option(p, P_CI);
    uint64_t seed = (uint64_t)option(p, P_SEED);
    double *y = lua_newuserdatauv(L, sizeof(double) * ((size_t)N + 6 * (size_t)d), 0);
    double *S = y + N, *ST = S + d, *flo = ST + d, *fhi = flo + d, *tlo = fhi + d, *thi = tlo + d;
    lua_newtable(L);
    int outputs = mq_study_outputs(study), ns = mq_study_series(study);
    for (int o = 0; o < outputs; o++) {
        int series = o < ns * nt, k = series ? o % nt : -1;
        const char *name = series ? mq_study_series_name(study, o / nt)
                                  : mq_study_scalar_name(study, o - ns * nt);
        mq_study_column(study, o, y);
        mq_sobol_pick_freeze(y, n, d, NULL, S, ST);
        if (lua_getfield(L, -1, name) == LUA_TNIL) {
            lua_pop(L, 1);
            lua_newtable(L);
            lua_pushvalue(L, -1);
            lua_setfield(L, -3, name);
        }
        set_by_input(L, "first", S, d, names_idx, k);
        set_by_input(L, "total", ST, d, names_idx, k);
        if (boot > 0) {
            mq_error err;
            if (mq_sobol_pick_freeze_ci(y, n, d, boot, level, seed, flo, fhi, tlo, thi, &err) !=
                MQ_OK)
                luaL_error(L, "%s: %s", fn, err.msg);
            for (int side = 0; side < 2; side++) {
                if (lua_getfield(L, -1, side ? "hi" : "lo") == LUA_TNIL) {
                    lua_pop(L, 1);
                    lua_newtable(L);
                    lua_pushvalue(L, -1);
                    lua_setfield(L, -3, side ? "hi" : "lo");
                }
                set_by_input(L, "first", side ? fhi : flo, d, names_idx, k);
                set_by_input(L, "total", side ? thi : tlo, d, names_idx, k);
                lua_pop(L, 1);
            }
        }
        lua_pushinteger(L, N);
        lua_setfield(L, -2, "evaluations");
        lua_pop(L, 1);
    }
    lua_remove(L, -2); /* the work space */
}

/* The pick-freeze design of the options p over the lbind_space sp; pushes it. */
static mq_design *pick_freeze_design(lua_State *L, const mq_params *p, const lbind_space *sp,
                                     const char *fn)
{
    mq_design *d = push_design(L);
    mq_error err;
    if (mq_design_pick_freeze(mc_designs[(int)option(p, P_DESIGN)], sp->germs, sp->ninputs,
                              (int)option(p, P_SAMPLES), (uint64_t)option(p, P_SEED), d, &err) !=
        MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    return d;
}

/* uq.sobol(f, inputs [, { samples=1000, design=, seed=, bootstrap=200,
 * ci=0.95 }]) -> { y = { first =, total =, lo =, hi =, evaluations = } }:
 * Sobol indices of a Lua function by pick-freeze, without a surrogate. */
static int function_sobol(lua_State *L)
{
    const char *fn = "uq.sobol";
    check_function_args(L, fn);
    lbind_shard_refuse(L, fn);
    const mq_params *p = read_options(L, 3, &sobol_schema, fn);
    lbind_space sp;
    lbind_function_space(L, 2, &sp, fn);
    if (sp.ninputs == 0)
        return luaL_error(L, "%s: inputs: expected at least one random input, got none", fn);
    int names = lua_gettop(L);
    mq_design *d = pick_freeze_design(L, p, &sp, fn);
    result_box *b = lbind_push_result(L);
    if (function_study(L, 1, &sp, names, d, NULL, 0, NULL, NULL, fn, b))
        return luaL_error(L, "%s: interrupted: the estimate needs every run", fn);
    push_pick_freeze(L, mq_result_study(b->r), (int)option(p, P_SAMPLES), sp.ninputs, names, p,
                     fn);
    return 1;
}

/* s:sobol{ samples=1000, design=, seed=, threads=, bootstrap=200, ci=0.95,
 * outputs= } -> { output = { first =, total =, lo =, hi =, evaluations = } }:
 * Sobol indices of the scenario's outputs by pick-freeze, from
 * (inputs + 2) samples runs. */
static int scenario_sobol(lua_State *L)
{
    const char *fn = "scenario:sobol";
    lbind_check_args(L, 1, 1, fn, "({ options })");
    lbind_shard_refuse(L, fn);
    const mq_params *p = read_options(L, 2, &sobol_schema, fn);
    lbind_space sp;
    lbind_scenario_space(L, 1, &sp);
    int names = lua_gettop(L), nch;
    need_inputs(L, &sp, fn);
    const char **channels = read_outputs(L, 2, &nch, fn);
    int n = (int)option(p, P_SAMPLES);
    scenario_check(L, 1, &sp, names, 1, channels, nch, n * (sp.ninputs + 2), fn);
    mq_design *d = pick_freeze_design(L, p, &sp, fn);
    result_box *b = lbind_push_result(L);
    if (scenario_ensemble(L, 1, &sp, names, d, 0, "pick-freeze", (int)option(p, P_THREADS),
                          (uint64_t)option(p, P_SEED), 1, channels, nch, NULL, fn, b))
        return luaL_error(L, "%s: interrupted: the estimate needs every run", fn);
    push_pick_freeze(L, mq_result_study(b->r), n, sp.ninputs, names, p, fn);
    return 1;
}

/* The integer field key of the table at idx. */
static lua_Integer int_field(lua_State *L, int idx, const char *key)
{
    lua_getfield(L, idx, key);
    lua_Integer v = lua_tointeger(L, -1);
    lua_pop(L, 1);
    return v;
}

/* The n points that continue the design of study (origin at oidx); pushes
 * them (Lua-owned). */
static mq_design *next_points(lua_State *L, int oidx, const lbind_space *sp, const mq_study *study,
                              int n, const char *fn)
{
    mq_design_kind kind = (mq_design_kind)int_field(L, oidx, "design");
    uint64_t seed = (uint64_t)int_field(L, oidx, "seed");
    lua_getfield(L, oidx, "scramble");
    int scramble = lua_toboolean(L, -1);
    lua_pop(L, 1);
    int old_n = mq_study_samples(study), dim = mq_study_dim(study);
    mq_design old = { old_n, dim, lua_newuserdatauv(L, sizeof(double) *
                                                       (size_t)old_n * (size_t)(dim > 0 ? dim : 1), 0),
                      NULL };
    for (int i = 0; i < old_n; i++)
        memcpy(old.xi + (size_t)i * (size_t)dim, mq_study_point(study, i),
               sizeof(double) * (size_t)dim);
    mq_design *d = push_design(L);
    lua_remove(L, -2); /* the old points */
    mq_error err;
    mq_errcode rc = kind == MQ_DESIGN_SOBOL && !scramble
                        ? mq_design_sobol(sp->germs, sp->ninputs, old_n, n, seed, 0, d, &err)
                        : mq_design_enrich(kind, sp->germs, sp->ninputs, &old, n, seed, d, &err);
    if (rc != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    return d;
}

/* r:enrich{ samples = n } -> result: r's study with n more points that
 * continue its design (the next points of a sequence, or an extended Latin
 * hypercube), only they run, then fitted as r was (or Monte Carlo). */
static int result_enrich(lua_State *L)
{
    const char *fn = "enrich";
    static const mq_param opts[] = {
        { "samples", MQ_INTEGER, 1, 0, NULL, 0, 1, 1e8, MQ_REQUIRED, "", NULL,
          "points to add to the design" },
    };
    static const mq_schema schema = { opts, 1, NULL, 0 };
    mq_result *r = lbind_check_result(L, 1);
    lbind_check_args(L, 1, 1, fn, "({ samples = n })");
    lbind_shard_refuse(L, fn);
    mq_error need;
    if (mq_study_need_samples(mq_result_study(r), fn, &need) != MQ_OK)
        return luaL_error(L, "%s", need.msg);
    const mq_params *p = read_options(L, 2, &schema, fn);
    mq_error err;
    if (mq_params_check_complete(p, &err) != MQ_OK)
        return luaL_error(L, "%s: %s", fn, err.msg);
    int n = (int)option(p, 0);
    int has_source = lbind_push_origin(L, 1) == LUA_TTABLE &&
                     lua_getfield(L, -1, "source") != LUA_TNIL;
    if (has_source)
        lua_pop(L, 1);
    if (!has_source)
        return luaL_error(L, "%s: this result has no design to continue (it was not made by "
                             "an ensemble of this session)", fn);
    int oidx = lua_gettop(L);
    mq_study *study = mq_result_study(r);
    if (mq_study_pending(study) > 0)
        return luaL_error(L, "%s: this result was interrupted (%d of its %d samples not run): "
                             "its design has holes; run the ensemble again to complete it",
                          fn, mq_study_pending(study), mq_study_samples(study));
    lua_getfield(L, oidx, "source");
    int source = lua_gettop(L);
    lua_getfield(L, oidx, "surrogate");
    int surrogate = lua_toboolean(L, -1);
    lua_pop(L, 1);
    lbind_space sp;
    int names, function = lua_isfunction(L, source);
    if (function) {
        lua_getfield(L, oidx, "inputs");
        lbind_function_space(L, lua_gettop(L), &sp, fn);
    } else {
        lbind_scenario_space(L, source, &sp);
    }
    names = lua_gettop(L);
    mq_design *d = next_points(L, oidx, &sp, study, n, fn);
    result_box *part = lbind_push_result(L);
    int interrupted;
    if (function) {
        interrupted = function_study(L, source, &sp, names, d, NULL, mq_study_samples(study),
                                     NULL, NULL, fn, part);
        if (interrupted)
            note_interrupted(L, fn, mq_result_study(part->r), surrogate);
    } else {
        int nch;
        const char **channels = read_outputs(L, oidx, &nch, fn);
        interrupted = scenario_ensemble(L, source, &sp, names, d, mq_study_samples(study),
                                        mq_study_design_name(study),
                                        (int)int_field(L, oidx, "threads"),
                                        (uint64_t)int_field(L, oidx, "seed"), surrogate,
                                        channels, nch, NULL, fn, part);
    }
    mq_study *joined =
        mq_study_join(study, mq_result_study(part->r), MQ_STUDY_MAX_BYTES, &err);
    if (!joined)
        return luaL_error(L, "%s: %s", fn, err.msg);
    result_box *b = lbind_push_result(L);
    b->r = mq_result_new(joined, NULL, &err);
    mq_study_free(joined); /* the result holds it */
    if (!b->r)
        return luaL_error(L, "%s: %s", fn, err.msg);
    const mq_surrogate *own = mq_result_surrogate(r);
    if (own && !interrupted) {
        model *method = lbind_push_model(L, mq_surrogate_method(own), NULL, NULL, 0);
        mq_params *copy = mq_params_copy(mq_surrogate_options(own));
        if (!copy)
            return luaL_error(L, "%s: out of memory", fn);
        mq_params_free(method->p);
        method->p = copy;
        lbind_fit(L, b, method, fn);
        lua_pop(L, 1);
    } else {
        lbind_warn_failures(fn, joined);
    }
    lua_pushvalue(L, oidx);
    lbind_set_origin(L, -2);
    return 1;
}

void lbind_uq_functions(lua_State *L)
{
    lua_pushcfunction(L, function_pce);
    lua_setfield(L, -2, "pce");
    lua_pushcfunction(L, function_montecarlo);
    lua_setfield(L, -2, "montecarlo");
    lua_pushcfunction(L, data_fit);
    lua_setfield(L, -2, "fit");
    lua_pushcfunction(L, function_sobol);
    lua_setfield(L, -2, "sobol");
    lbind_result_method(L, "enrich", result_enrich);
    lbind_scenario_method(L, "inputs", lbind_scenario_inputs);
    lbind_scenario_method(L, "pce", scenario_pce);
    lbind_scenario_method(L, "surrogate", scenario_surrogate);
    lbind_scenario_method(L, "montecarlo", scenario_montecarlo);
    lbind_scenario_method(L, "sobol", scenario_sobol);
}
