/*
 * lfunction.c - a Lua function of random inputs as a model of the engine
 * (<mavuq/engine.h>): f(x1, ..., xd), called with the inputs' physical
 * values (or f{ a = x1, ... } by their names, as a calibration calls it),
 * returns a number (the scalar "y") or an array of numbers (the
 * series "y" over the indices 1 .. k), the same shape at every sample as
 * at the nominal point, where the engine calls it first.
 *
 * f runs under lua_pcall: no Lua error crosses the engine. On one worker
 * it runs on the calling thread; on several, each worker calls a copy of
 * f (and of the names) on a Lua state of its own (lworkers.h), unless f
 * cannot be copied, which keeps the model on one worker. An error in f, an answer of another shape and a number that is
 * not finite stop the ensemble, naming the sample; Ctrl-C in f leaves its
 * sample pending. Its fingerprint is the digest of f's bytecode (not of
 * its upvalues), or for a C function its address: what only this process
 * knows.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "lfunction.h"
#include "linterrupt.h"
#include "lutil.h"
#include "lworkers.h"

#define FUNCTION_MODEL_T "mavuq.functionmodel"

typedef struct {
    mq_model model;
    lua_State *L;
    int fidx, d, names;       /* names: the stack index of the inputs' names, or 0 */
    int series, width;        /* the shape of f's answer at the nominal point */
    double *times;            /* a series' "times": 1 .. width */
    lbind_root roots[2];      /* f and the names (when given), to copy */
    int nroots, concurrency;  /* concurrency: 1 when f cannot be copied */
    lbind_workers workers;    /* on several workers: each one's state, f at 1, names at 2 */
    char fingerprint[64];
} lua_function;

/* One call of f: at x, its answer into out (NULL: the nominal call, which
 * fixes the shape), for sample `index` (messages say index + 1). */
typedef struct {
    lua_function *fn;
    const double *x;
    double *out;
    int index;
} call;

/* Where a call is, in messages: "sample 4", with its inputs by name when
 * f takes them so ("sample 4 (a = 0.5, b = 2)", the names at stack index
 * 3), or "the nominal point". */
static const char *where(lua_State *L, const call *c)
{
    if (!c->out)
        return "the nominal point";
    if (!c->fn->names)
        return lua_pushfstring(L, "sample %d", c->index + 1);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    lua_pushfstring(L, "sample %d (", c->index + 1);
    luaL_addvalue(&b);
    for (int k = 0; k < c->fn->d; k++) {
        lua_rawgeti(L, 3, k + 1);
        lua_pushfstring(L, "%s%s = %f", k ? ", " : "", lua_tostring(L, -1), c->x[k]);
        lua_remove(L, -2);
        luaL_addvalue(&b);
    }
    luaL_addchar(&b, ')');
    luaL_pushresult(&b);
    return lua_tostring(L, -1);
}

/* The number at the top as output k of the call's answer. */
static double answer_number(lua_State *L, const call *c, int k)
{
    if (lua_type(L, -1) != LUA_TNUMBER)
        luaL_error(L, "f returned a non-number at index %d of %s", k + 1, where(L, c));
    double v = lua_tonumber(L, -1);
    if (!isfinite(v))
        luaL_error(L, "f returned %s at index %d of %s; expected finite numbers",
                   isnan(v) ? "nan" : "inf", k + 1, where(L, c));
    return v;
}

/* lua_CFunction(call, f): call f at c->x and check its answer (raising
 * the message the ensemble stops with). */
static int protected_call(lua_State *L)
{
    call *c = lua_touserdata(L, 1);
    lua_function *fn = c->fn;
    luaL_checkstack(L, fn->d + 4, "too many inputs");
    lua_pushvalue(L, 2);
    if (fn->names) { /* by name: the names are at 3 */
        lua_createtable(L, 0, fn->d);
        for (int k = 0; k < fn->d; k++) {
            lua_rawgeti(L, 3, k + 1);
            lua_pushnumber(L, c->x[k]);
            lua_rawset(L, -3);
        }
    } else {
        for (int k = 0; k < fn->d; k++)
            lua_pushnumber(L, c->x[k]);
    }
    if (lua_pcall(L, fn->names ? 1 : fn->d, 1, 0) != LUA_OK) {
        char text[MQ_ERRMSG_SIZE];
        lbind_error_text(L, -1, text, sizeof text);
        return luaL_error(L, "f failed at %s: %s", where(L, c), text);
    }
    int t = lua_type(L, -1), res = lua_gettop(L);
    if (!c->out) { /* the nominal call: its shape */
        if (t != LUA_TNUMBER && t != LUA_TTABLE)
            return luaL_error(L, "f: expected it to return a number or an array of numbers, "
                                 "got %s", luaL_typename(L, -1));
        fn->series = t == LUA_TTABLE;
        fn->width = fn->series ? (int)lbind_array_len(L, res, "f", "its answer") : 1;
        if (fn->width < 1)
            return luaL_error(L, "f returned an empty array");
        return 0;
    }
    if (fn->series != (t == LUA_TTABLE) ||
        (fn->series && lbind_array_len(L, res, "f", "its answer") != fn->width))
        return luaL_error(L, "f returned %s at %s, but %s at the nominal point",
                          fn->series && t == LUA_TTABLE ? "another length" : luaL_typename(L, res),
                          where(L, c), fn->series ? lua_pushfstring(L, "an array of %d numbers",
                                                                   fn->width)
                                                  : "a number");
    for (int k = 0; k < fn->width; k++) {
        if (fn->series)
            lua_rawgeti(L, res, k + 1);
        c->out[k] = answer_number(L, c, k);
        if (fn->series)
            lua_pop(L, 1);
    }
    return 0;
}

/* Call f (at fidx of L, the names at `names` or 0) as c says:
 * MQ_SAMPLE_DONE, MQ_SAMPLE_INTERRUPTED (Ctrl-C stopped it), or
 * MQ_SAMPLE_ERROR with the message in why. */
static mq_sample_status call_f(lua_State *L, int fidx, int names, call *c, char *why,
                               size_t len)
{
    if (lbind_interrupt)
        return MQ_SAMPLE_INTERRUPTED;
    unsigned stops = lbind_interrupt_stops();
    lua_pushcfunction(L, protected_call);
    lua_pushlightuserdata(L, c);
    lua_pushvalue(L, fidx);
    if (names)
        lua_pushvalue(L, names);
    int failed = lua_pcall(L, names ? 3 : 2, 0, 0) != LUA_OK;
    if (failed)
        lbind_error_text(L, -1, why, len);
    lua_settop(L, lua_gettop(L) - failed);
    if (lbind_interrupt || lbind_interrupt_stops() != stops)
        return MQ_SAMPLE_INTERRUPTED;
    return failed ? MQ_SAMPLE_ERROR : MQ_SAMPLE_DONE;
}

static mq_errcode function_open(void *self, int workers, const double *xi0, const double *x0,
                                mq_study_shape *shape, mq_error *err)
{
    lua_function *fn = self;
    (void)xi0;
    mq_errcode rc = lbind_workers_open(&fn->workers, fn->L, fn->roots, fn->nroots, workers, err);
    if (rc != MQ_OK)
        return rc;
    for (int k = 0; k < fn->workers.n; k++) /* f at 1, the names at 2 */
        for (int r = 0; r < fn->nroots; r++)
            lbind_push_ref(fn->workers.states[k], fn->roots[r].ref);
    char why[MQ_ERRMSG_SIZE];
    call c = { fn, x0, NULL, -1 };
    mq_sample_status st = call_f(fn->L, fn->fidx, fn->names, &c, why, sizeof why);
    if (st == MQ_SAMPLE_INTERRUPTED)
        return mq_error_set(err, MQ_ERR_MODEL, "interrupted before the first sample was done");
    if (st != MQ_SAMPLE_DONE)
        return mq_error_set(err, MQ_ERR_MODEL, "%s", why);
    if (fn->series && !(fn->times = malloc(sizeof(double) * (size_t)fn->width)))
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    for (int k = 0; fn->series && k < fn->width; k++)
        fn->times[k] = k + 1;
    static const char *const y[] = { "y" };
    memset(shape, 0, sizeof *shape);
    shape->ntimes = fn->series ? fn->width : 0;
    shape->times = fn->times;
    shape->nseries = fn->series;
    shape->series_names = y;
    shape->nscalars = !fn->series;
    shape->scalar_names = y;
    return MQ_OK;
}

static mq_sample_status function_run(void *self, const mq_sample *s)
{
    lua_function *fn = self;
    call c = { fn, s->x, s->outputs, s->index };
    if (fn->workers.n)
        return call_f(fn->workers.states[s->worker], 1, fn->names ? 2 : 0, &c, s->reason,
                      s->reason_size);
    return call_f(fn->L, fn->fidx, fn->names, &c, s->reason, s->reason_size);
}

static void function_close(void *self)
{
    lua_function *fn = self;
    free(fn->times);
    fn->times = NULL;
    lbind_workers_close(&fn->workers);
}

static const char *function_fingerprint(void *self)
{
    return ((lua_function *)self)->fingerprint;
}

static int function_concurrency(void *self)
{
    return ((lua_function *)self)->concurrency;
}

static const mq_model_ops function_ops = {
    .size = sizeof(mq_model_ops), .open = function_open, .run = function_run,
    .close = function_close, .fingerprint = function_fingerprint,
    .concurrency = function_concurrency,
};

/* string.dump as a lua_Writer: fold the chunk into the digest. */
static int add_chunk(lua_State *L, const void *p, size_t n, void *ud)
{
    (void)L;
    *(uint64_t *)ud = mq_digest(*(uint64_t *)ud, p, n);
    return 0;
}

int lbind_bytecode_digest(lua_State *L, int idx, uint64_t *digest)
{
    *digest = MQ_DIGEST_START;
    lua_pushvalue(L, idx);
    int dumped = !lua_iscfunction(L, -1) && lua_dump(L, add_chunk, digest, 1) == 0;
    lua_pop(L, 1);
    return dumped;
}

/* __gc of the model's userdata */
static int function_gc(lua_State *L)
{
    lua_function *fn = lua_touserdata(L, 1);
    function_close(fn);
    for (int r = 0; r < fn->nroots; r++)
        luaL_unref(L, LUA_REGISTRYINDEX, fn->roots[r].ref);
    fn->nroots = 0;
    return 0;
}

/* Keep f and the names of fn as the roots its workers copy, and say how
 * many workers it may run on: 1 when they cannot be copied (why into
 * refusal, len bytes; "" otherwise). */
static void keep_roots(lua_State *L, lua_function *fn, char *refusal, size_t len)
{
    int at[2] = { fn->fidx, fn->names };
    static const char *const labels[2] = { "f", "the inputs' names" };
    for (int r = 0; r < 2 && at[r]; r++) {
        lua_pushvalue(L, at[r]);
        fn->roots[r].ref = luaL_ref(L, LUA_REGISTRYINDEX);
        snprintf(fn->roots[r].label, sizeof fn->roots[r].label, "%s", labels[r]);
        fn->nroots++;
    }
    refusal[0] = '\0';
    fn->concurrency = lbind_workers_check(L, fn->roots, fn->nroots, refusal, len) == 0 ? 1024 : 1;
}

mq_model *lbind_push_function_model(lua_State *L, int fidx, int d, int names, char *refusal,
                                    size_t len)
{
    fidx = lua_absindex(L, fidx);
    names = names ? lua_absindex(L, names) : 0;
    lua_function *fn = lbind_push_collected(L, sizeof *fn, FUNCTION_MODEL_T, function_gc);
    fn->model = (mq_model){ &function_ops, fn };
    fn->L = L;
    fn->fidx = fidx;
    fn->d = d;
    fn->names = names;
    uint64_t h;
    if (lbind_bytecode_digest(L, fidx, &h))
        snprintf(fn->fingerprint, sizeof fn->fingerprint, "function: bytecode %016llx\n",
                 (unsigned long long)h);
    else /* a C function: only this process knows it */
        snprintf(fn->fingerprint, sizeof fn->fingerprint, "function: %p\n",
                 lua_topointer(L, fidx));
    keep_roots(L, fn, refusal, len);
    return &fn->model;
}
