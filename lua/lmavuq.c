/*
 * lmavuq.c - the "mavuq" Lua module: the component registry as constructor
 * tables (uq.plant, uq.controller, uq.disturbance), models (a component with
 * its parameter values), simulations and their recorded runs.
 *
 * Userdata types, each with one metatable made at open time:
 *   mavuq.registry  the registry; kept alive by every model made from it
 *   mavuq.model     a component and its parameters; fields read and set
 *                   parameters with validation
 *   mavuq.run       a finished simulation: status, channels, samples
 */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>
#include <lua.h>

#include "lmavuq.h"
#include "mavuq/mavuq.h"

#define REGISTRY_T "mavuq.registry"
#define MODEL_T "mavuq.model"
#define RUN_T "mavuq.run"

static volatile sig_atomic_t interrupt_flag;

void lmavuq_interrupt(void)
{
    interrupt_flag = 1;
}

typedef struct {
    mq_registry *reg;
} registry_box;

/* A model: c is NULL for the simulation settings. */
typedef struct {
    const mq_component *c;
    mq_params *p;
} model;

typedef struct {
    mq_run *run;
} run_box;

static const char *const status_names[] = { "completed", "failed", "interrupted" };

/* ---- models: Lua values <-> parameter values ------------------------- */

/* The owner's name in messages: the component, or "simulate". */
static const char *model_name(const model *m)
{
    return m->c ? m->c->name : "simulate";
}

static model *check_model(lua_State *L, int idx)
{
    return luaL_checkudata(L, idx, MODEL_T);
}

/* Push the value of parameter i as a Lua value. */
static void push_param(lua_State *L, const model *m, int i)
{
    const mq_param *s = &mq_params_schema(m->p)->params[i];
    mq_value v = mq_params_get(m->p, i);
    if (s->type == MQ_CHOICE) {
        const char *c = s->choices;
        for (int k = (int)v.v[0]; k > 0; c++)
            k -= *c == '|';
        lua_pushlstring(L, c, strcspn(c, "|"));
    } else if (s->type == MQ_NUMBER) {
        lua_pushnumber(L, v.v[0]);
    } else if (s->type == MQ_INTEGER) {
        lua_pushinteger(L, (lua_Integer)v.v[0]);
    } else if (s->type == MQ_VECTOR) {
        lua_createtable(L, v.n, 0);
        for (int k = 0; k < v.n; k++) {
            lua_pushnumber(L, v.v[k]);
            lua_rawseti(L, -2, k + 1);
        }
    } else {
        int rows = v.n / s->size;
        lua_createtable(L, rows, 0);
        for (int r = 0; r < rows; r++) {
            lua_createtable(L, s->size, 0);
            for (int k = 0; k < s->size; k++) {
                lua_pushnumber(L, v.v[r * s->size + k]);
                lua_rawseti(L, -2, k + 1);
            }
            lua_rawseti(L, -2, r + 1);
        }
    }
}

/* Raise "<owner>: <msg>" at the caller's position. */
static int model_error(lua_State *L, const model *m, const char *msg)
{
    return luaL_error(L, "%s: %s", model_name(m), msg);
}

/* Read the sequence of n numbers at idx into out, or raise an error naming
 * field and what it holds instead. */
static void read_row(lua_State *L, const model *m, int idx, const char *field, int n, double *out)
{
    lua_Integer len = luaL_len(L, idx);
    if (len != n)
        luaL_error(L, "%s: %s: expected a table of %d numbers, got %d", model_name(m), field, n,
                   (int)len);
    for (int k = 1; k <= n; k++) {
        if (lua_geti(L, idx, k) != LUA_TNUMBER)
            luaL_error(L, "%s: %s[%d]: expected a number, got %s", model_name(m), field, k,
                       luaL_typename(L, -1));
        out[k - 1] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
}

/* Set parameter i of m from the Lua value at idx, or raise an error naming
 * the field, what was expected and what was given. */
static void set_param(lua_State *L, model *m, int i, int idx)
{
    const mq_param *s = &mq_params_schema(m->p)->params[i];
    mq_error err;
    mq_errcode rc;
    idx = lua_absindex(L, idx);
    int t = lua_type(L, idx);
    if (s->type == MQ_CHOICE) {
        if (t != LUA_TSTRING)
            luaL_error(L, "%s: %s: expected a string (one of '%s'), got %s", model_name(m),
                       s->name, s->choices, luaL_typename(L, idx));
        rc = mq_params_set_choice(m->p, i, lua_tostring(L, idx), &err);
    } else if (s->type == MQ_NUMBER || s->type == MQ_INTEGER) {
        if (t != LUA_TNUMBER)
            luaL_error(L, "%s: %s: expected a number, got %s", model_name(m), s->name,
                       luaL_typename(L, idx));
        double x = lua_tonumber(L, idx);
        rc = mq_params_set(m->p, i, &x, 1, &err);
    } else {
        if (t != LUA_TTABLE)
            luaL_error(L, "%s: %s: expected a table of %s%d numbers, got %s", model_name(m),
                       s->name, s->type == MQ_TABLE ? "rows of " : "", s->size,
                       luaL_typename(L, idx));
        int cols = s->size, rows = s->type == MQ_TABLE ? (int)luaL_len(L, idx) : 1;
        double *v = lua_newuserdatauv(L, sizeof(double) * (size_t)(rows * cols + 1), 0);
        if (s->type == MQ_VECTOR)
            read_row(L, m, idx, s->name, cols, v);
        for (int r = 1; s->type == MQ_TABLE && r <= rows; r++) {
            char field[96];
            snprintf(field, sizeof field, "%s[%d]", s->name, r);
            if (lua_geti(L, idx, r) != LUA_TTABLE)
                luaL_error(L, "%s: %s: expected a row of %d numbers, got %s", model_name(m),
                           field, cols, luaL_typename(L, -1));
            read_row(L, m, lua_gettop(L), field, cols, v + (r - 1) * cols);
            lua_pop(L, 1);
        }
        rc = mq_params_set(m->p, i, v, rows * cols, &err);
        lua_pop(L, 1);
    }
    if (rc != MQ_OK)
        model_error(L, m, err.msg);
}

/* Index of parameter `name` of m, or raise an error with a suggestion. */
static int param_index(lua_State *L, const model *m, const char *name)
{
    mq_error err;
    int i = mq_params_index(m->p, name, &err);
    if (i < 0)
        model_error(L, m, err.msg);
    return i;
}

/* Set every parameter named in the table at idx; `skip` names keys that the
 * caller handles itself (NULL-terminated), and "preset" is applied first. */
static void set_params_from_table(lua_State *L, model *m, int idx, const char *const *skip)
{
    idx = lua_absindex(L, idx);
    if (lua_getfield(L, idx, "preset") != LUA_TNIL) {
        mq_error err;
        if (!lua_isstring(L, -1))
            luaL_error(L, "%s: preset: expected a string, got %s", model_name(m),
                       luaL_typename(L, -1));
        if (mq_params_apply_preset(m->p, lua_tostring(L, -1), &err) != MQ_OK)
            model_error(L, m, err.msg);
    }
    lua_pop(L, 1);
    lua_pushnil(L);
    while (lua_next(L, idx)) {
        if (lua_type(L, -2) != LUA_TSTRING)
            luaL_error(L, "%s: parameters are named by strings, got a %s key", model_name(m),
                       luaL_typename(L, -2));
        const char *key = lua_tostring(L, -2);
        int skipped = strcmp(key, "preset") == 0;
        for (const char *const *s = skip; s && *s && !skipped; s++)
            skipped = strcmp(key, *s) == 0;
        if (!skipped)
            set_param(L, m, param_index(L, m, key), -1);
        lua_pop(L, 1);
    }
}

/* Push a new model of component c (NULL: simulation settings) holding the
 * defaults; the registry at reg_idx is kept alive by it. */
static model *push_model(lua_State *L, const mq_component *c, int reg_idx)
{
    model *m = lua_newuserdatauv(L, sizeof *m, 1);
    m->c = c;
    m->p = NULL;
    luaL_setmetatable(L, MODEL_T);
    lua_pushvalue(L, reg_idx);
    lua_setiuservalue(L, -2, 1);
    m->p = mq_params_new(c ? &c->schema : mq_sim_schema());
    if (!m->p)
        luaL_error(L, "%s: out of memory", c ? c->name : "simulate");
    return m;
}

/* uq.<kind>.<name>{ params } : a model of the component in upvalue 2. */
static int model_new(lua_State *L)
{
    const mq_component *c = lua_touserdata(L, lua_upvalueindex(2));
    if (!lua_isnoneornil(L, 1))
        luaL_checktype(L, 1, LUA_TTABLE);
    model *m = push_model(L, c, lua_upvalueindex(1));
    if (lua_istable(L, 1))
        set_params_from_table(L, m, 1, NULL);
    return 1;
}

static int model_gc(lua_State *L)
{
    model *m = check_model(L, 1);
    mq_params_free(m->p);
    m->p = NULL;
    return 0;
}

static int model_index(lua_State *L)
{
    model *m = check_model(L, 1);
    push_param(L, m, param_index(L, m, luaL_checkstring(L, 2)));
    return 1;
}

static int model_newindex(lua_State *L)
{
    model *m = check_model(L, 1);
    set_param(L, m, param_index(L, m, luaL_checkstring(L, 2)), 3);
    return 0;
}

/* "quadrotor plant {mass = 0.429, ...}" */
static int model_tostring(lua_State *L)
{
    model *m = check_model(L, 1);
    const mq_schema *s = mq_params_schema(m->p);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    lua_pushfstring(L, "%s %s {", model_name(m), m->c ? mq_kind_name(m->c->kind) : "settings");
    luaL_addvalue(&b);
    for (int i = 0; i < s->nparams; i++) {
        mq_value v = mq_params_get(m->p, i);
        lua_pushfstring(L, "%s%s = ", i ? ", " : "", s->params[i].name);
        luaL_addvalue(&b);
        if (s->params[i].type == MQ_CHOICE) {
            push_param(L, m, i);
            luaL_addvalue(&b);
            continue;
        }
        if (s->params[i].type == MQ_VECTOR || s->params[i].type == MQ_TABLE)
            luaL_addchar(&b, '{');
        for (int k = 0; k < v.n; k++) {
            char num[32];
            snprintf(num, sizeof num, "%s%.6g", k ? ", " : "", v.v[k]);
            luaL_addstring(&b, num);
        }
        if (s->params[i].type == MQ_VECTOR || s->params[i].type == MQ_TABLE)
            luaL_addchar(&b, '}');
    }
    luaL_addchar(&b, '}');
    luaL_pushresult(&b);
    return 1;
}

/* ---- runs ------------------------------------------------------------ */

static mq_run *check_run(lua_State *L, int idx)
{
    run_box *rb = luaL_checkudata(L, idx, RUN_T);
    if (!rb->run)
        luaL_error(L, "run: already closed");
    return rb->run;
}

static int run_gc(lua_State *L)
{
    run_box *rb = luaL_checkudata(L, 1, RUN_T);
    mq_run_free(rb->run);
    rb->run = NULL;
    return 0;
}

static int run_len(lua_State *L)
{
    lua_pushinteger(L, mq_run_samples(check_run(L, 1)));
    return 1;
}

static int run_tostring(lua_State *L)
{
    run_box *rb = luaL_checkudata(L, 1, RUN_T);
    if (!rb->run) {
        lua_pushliteral(L, "run (closed)");
        return 1;
    }
    mq_run *r = rb->run;
    int n = mq_run_samples(r);
    lua_pushfstring(L, "run %s: %d samples of %d channels, t = 0 .. %f s%s%s",
                    status_names[mq_run_get_status(r)], n, mq_run_channels(r),
                    n ? mq_run_time(r, n - 1) : 0.0, mq_run_reason(r)[0] ? "; " : "",
                    mq_run_reason(r));
    return 1;
}

/* run:times() -> { t1, t2, ... } */
static int run_times(lua_State *L)
{
    mq_run *r = check_run(L, 1);
    int n = mq_run_samples(r);
    lua_createtable(L, n, 0);
    for (int k = 0; k < n; k++) {
        lua_pushnumber(L, mq_run_time(r, k));
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

/* run:series(name) -> { values of channel name } */
static int run_series(lua_State *L)
{
    mq_run *r = check_run(L, 1);
    mq_error err;
    int c = mq_run_channel_index(r, luaL_checkstring(L, 2), &err);
    if (c < 0)
        return luaL_error(L, "run:series: %s", err.msg);
    int n = mq_run_samples(r);
    lua_createtable(L, n, 0);
    for (int k = 0; k < n; k++) {
        lua_pushnumber(L, mq_run_value(r, k, c));
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

/* Push { t = ..., <channel> = ... } for sample k (0-based). */
static void push_sample(lua_State *L, mq_run *r, int k)
{
    int nch = mq_run_channels(r);
    lua_createtable(L, 0, nch + 1);
    lua_pushnumber(L, mq_run_time(r, k));
    lua_setfield(L, -2, "t");
    for (int c = 0; c < nch; c++) {
        lua_pushnumber(L, mq_run_value(r, k, c));
        lua_setfield(L, -2, mq_run_channel_name(r, c));
    }
}

/* run:sample(i) -> the channels at sample i (1 .. #run) */
static int run_sample(lua_State *L)
{
    mq_run *r = check_run(L, 1);
    lua_Integer i = luaL_checkinteger(L, 2), n = mq_run_samples(r);
    if (i < 1 || i > n)
        return luaL_error(L, "run:sample: index: expected an integer in [1, %d], got %d", (int)n,
                          (int)i);
    push_sample(L, r, (int)i - 1);
    return 1;
}

/* run:final() -> the channels at the last recorded sample */
static int run_final(lua_State *L)
{
    mq_run *r = check_run(L, 1);
    if (mq_run_samples(r) == 0)
        return luaL_error(L, "run:final: the run recorded no sample");
    push_sample(L, r, mq_run_samples(r) - 1);
    return 1;
}

/* run:channels() -> { names } */
static int run_channels(lua_State *L)
{
    mq_run *r = check_run(L, 1);
    int nch = mq_run_channels(r);
    lua_createtable(L, nch, 0);
    for (int c = 0; c < nch; c++) {
        lua_pushstring(L, mq_run_channel_name(r, c));
        lua_rawseti(L, -2, c + 1);
    }
    return 1;
}

static const luaL_Reg run_methods[] = {
    { "times", run_times },   { "series", run_series },     { "sample", run_sample },
    { "final", run_final },   { "channels", run_channels }, { NULL, NULL },
};

/* run.status, run.reason, run.t_end, or a method. */
static int run_index(lua_State *L)
{
    mq_run *r = check_run(L, 1);
    const char *key = luaL_checkstring(L, 2);
    if (strcmp(key, "status") == 0)
        lua_pushstring(L, status_names[mq_run_get_status(r)]);
    else if (strcmp(key, "reason") == 0)
        lua_pushstring(L, mq_run_reason(r));
    else if (strcmp(key, "t_end") == 0)
        lua_pushnumber(L, mq_run_end_time(r));
    else if (lua_getfield(L, lua_upvalueindex(1), key) == LUA_TNIL)
        return luaL_error(L, "run: no field or method '%s' (fields: status, reason, t_end; "
                             "methods: times, series, sample, final, channels)", key);
    return 1;
}

/* ---- simulate -------------------------------------------------------- */

/* The model of kind k at field `role` of the table at idx, or NULL when the
 * field is absent and optional. */
static model *get_part(lua_State *L, int idx, const char *role, mq_kind k, int optional)
{
    int t = lua_getfield(L, idx, role);
    model *m = luaL_testudata(L, -1, MODEL_T);
    lua_pop(L, 1); /* the table still references it */
    if (t == LUA_TNIL && optional)
        return NULL;
    if (!m || !m->c || m->c->kind != k)
        luaL_error(L, "simulate: %s: expected a %s model (uq.%s.<name>{...}), got %s", role,
                   mq_kind_name(k), mq_kind_name(k),
                   m && m->c ? mq_kind_name(m->c->kind) : lua_typename(L, t));
    return m;
}

/* uq.simulate{ plant=, controller=, [disturbance=,] duration=, [dt=,]
 * [output_rate=] } -> run */
static int simulate(lua_State *L)
{
    static const char *const parts[] = { "plant", "controller", "disturbance", NULL };
    luaL_checktype(L, 1, LUA_TTABLE);
    model *plant = get_part(L, 1, "plant", MQ_KIND_PLANT, 0);
    model *ctrl = get_part(L, 1, "controller", MQ_KIND_CONTROLLER, 0);
    model *dist = get_part(L, 1, "disturbance", MQ_KIND_DISTURBANCE, 1);
    model *settings = push_model(L, NULL, lua_upvalueindex(1));
    set_params_from_table(L, settings, 1, parts);
    mq_loop loop = { plant->c, plant->p, ctrl->c, ctrl->p, dist ? dist->c : NULL,
                     dist ? dist->p : NULL };
    run_box *rb = lua_newuserdatauv(L, sizeof *rb, 0);
    rb->run = NULL;
    luaL_setmetatable(L, RUN_T);
    mq_error err;
    interrupt_flag = 0;
    if (mq_sim_run(&loop, settings->p, &interrupt_flag, &rb->run, &err) != MQ_OK)
        return luaL_error(L, "simulate: %s", err.msg);
    return 1;
}

/* ---- the module ------------------------------------------------------ */

/* uq.components() -> { {kind=, name=, version=, doc=, origin=}, ... } */
static int components(lua_State *L)
{
    registry_box *rb = lua_touserdata(L, lua_upvalueindex(1));
    int n = mq_registry_count(rb->reg);
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        const mq_component *c = mq_registry_at(rb->reg, i);
        const char *origin = mq_registry_origin(rb->reg, i);
        lua_createtable(L, 0, 5);
        lua_pushstring(L, mq_kind_name(c->kind));
        lua_setfield(L, -2, "kind");
        lua_pushstring(L, c->name);
        lua_setfield(L, -2, "name");
        lua_pushstring(L, c->version);
        lua_setfield(L, -2, "version");
        lua_pushstring(L, c->doc);
        lua_setfield(L, -2, "doc");
        lua_pushstring(L, origin ? origin : "built-in");
        lua_setfield(L, -2, "origin");
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

static int registry_gc(lua_State *L)
{
    registry_box *rb = luaL_checkudata(L, 1, REGISTRY_T);
    mq_registry_free(rb->reg);
    rb->reg = NULL;
    return 0;
}

/* Create the metatables of the userdata types. */
static void make_metatables(lua_State *L)
{
    luaL_newmetatable(L, REGISTRY_T);
    lua_pushcfunction(L, registry_gc);
    lua_setfield(L, -2, "__gc");
    lua_pop(L, 1);

    static const luaL_Reg model_meta[] = {
        { "__gc", model_gc },         { "__close", model_gc },
        { "__index", model_index },   { "__newindex", model_newindex },
        { "__tostring", model_tostring }, { NULL, NULL },
    };
    luaL_newmetatable(L, MODEL_T);
    luaL_setfuncs(L, model_meta, 0);
    lua_pop(L, 1);

    static const luaL_Reg run_meta[] = {
        { "__gc", run_gc }, { "__close", run_gc }, { "__len", run_len },
        { "__tostring", run_tostring }, { NULL, NULL },
    };
    luaL_newmetatable(L, RUN_T);
    luaL_setfuncs(L, run_meta, 0);
    luaL_newlib(L, run_methods);
    lua_pushcclosure(L, run_index, 1);
    lua_setfield(L, -2, "__index");
    lua_pop(L, 1);
}

/* Fill uq.plant, uq.controller, uq.disturbance with a constructor per
 * component; the module table is at the top, the registry at reg_idx. */
static void add_constructors(lua_State *L, int reg_idx)
{
    registry_box *rb = lua_touserdata(L, reg_idx);
    for (int k = 0; k < MQ_KIND_COUNT; k++) {
        lua_newtable(L);
        lua_setfield(L, -2, mq_kind_name((mq_kind)k));
    }
    for (int i = 0; i < mq_registry_count(rb->reg); i++) {
        const mq_component *c = mq_registry_at(rb->reg, i);
        lua_getfield(L, -1, mq_kind_name(c->kind));
        lua_pushvalue(L, reg_idx);
        lua_pushlightuserdata(L, (void *)c);
        lua_pushcclosure(L, model_new, 2);
        lua_setfield(L, -2, c->name);
        lua_pop(L, 1);
    }
}

int luaopen_mavuq(lua_State *L)
{
    make_metatables(L);
    registry_box *rb = lua_newuserdatauv(L, sizeof *rb, 0);
    rb->reg = NULL;
    luaL_setmetatable(L, REGISTRY_T);
    mq_error err;
    rb->reg = mq_registry_new(&err);
    if (!rb->reg)
        return luaL_error(L, "mavuq: %s", err.msg);
    int reg_idx = lua_gettop(L);

    static const luaL_Reg funcs[] = {
        { "components", components }, { "simulate", simulate }, { NULL, NULL },
    };
    luaL_newlibtable(L, funcs);
    lua_pushvalue(L, reg_idx);
    luaL_setfuncs(L, funcs, 1);
    lua_pushliteral(L, MQ_VERSION_STRING);
    lua_setfield(L, -2, "version");
    add_constructors(L, reg_idx);
    return 1;
}
