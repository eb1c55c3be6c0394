/*
 * ldefine.c - disturbances written in Lua:
 *
 *   uq.disturbance.define { name = "wind", doc = "...",
 *     params = { { name = "force", default = { 0, 0, 0 }, unit = "N", min = -100, max = 100,
 *                  doc = "..." }, ... },
 *     force = function(t, state, p) return fx, fy, fz [, tx, ty, tz [, wx, wy, wz]] end }
 *
 * makes a component at run time: its schema comes from `params` (a number
 * default makes a number parameter, a table default a vector), it passes
 * the registry's checks like a plugin, and uq.disturbance.<name> builds its
 * models, random inputs included. At every RK4 stage the core calls
 * `force` with the time, the state ({ t, r, v }: position and velocity in
 * the ground frame, the first six states of every plant) and the parameter
 * values by name; it must return 3, 6 or 9 finite numbers
 * (force in the ground frame, N; torque in the body frame, N m; wind in the
 * ground frame, m/s), or the run fails naming the model. Lua runs on one thread: an ensemble with a model
 * written in Lua runs on the calling thread only.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "lbind.h"

#define LUAMODEL_T "mavuq.luamodel"
#define LUAMODELS_KEY "mavuq.luamodels" /* component pointer -> its userdata */

enum { MAX_PARAMS = 32 };

/* A component made in Lua: its descriptor, schema and strings, and the Lua
 * function it calls. */
typedef struct {
    mq_component component;
    mq_param params[MAX_PARAMS];
    int force_ref;
    char name[64], doc[256];
    char pname[MAX_PARAMS][64], punit[MAX_PARAMS][32], pdoc[MAX_PARAMS][160];
    double pdefs[MAX_PARAMS][16];
} lua_model;

/* An instance: the parameter values as a Lua table, and the state table
 * handed to force, both kept in the Lua registry. */
typedef struct {
    const lua_model *model;
    lua_State *L;
    int params_ref, state_ref;
} lua_instance;

/* The Lua state of the run in progress: the one that started it (not the
 * one that defined the model, which may be a finished coroutine). */
static lua_State *running;

void lbind_lua_models_run_on(lua_State *L)
{
    running = L;
}

static void *create(const mq_component *component, const mq_value *p,
                    const mq_disturbance_env *env, char *err, size_t errlen)
{
    (void)env;
    const lua_model *m = component->data;
    lua_State *L = running;
    lua_instance *in = malloc(sizeof *in);
    if (!in) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    in->model = m;
    lua_createtable(L, 0, component->schema.nparams);
    for (int i = 0; i < component->schema.nparams; i++) {
        if (m->params[i].type == MQ_NUMBER) {
            lua_pushnumber(L, p[i].v[0]);
        } else {
            lua_createtable(L, p[i].n, 0);
            for (int k = 0; k < p[i].n; k++) {
                lua_pushnumber(L, p[i].v[k]);
                lua_rawseti(L, -2, k + 1);
            }
        }
        lua_setfield(L, -2, m->params[i].name);
    }
    in->params_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    lua_createtable(L, 0, 3);
    lua_createtable(L, 3, 0);
    lua_setfield(L, -2, "r");
    lua_createtable(L, 3, 0);
    lua_setfield(L, -2, "v");
    in->state_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    in->L = L;
    return in;
}

static void destroy(void *self)
{
    lua_instance *in = self;
    luaL_unref(in->L, LUA_REGISTRYINDEX, in->params_ref);
    luaL_unref(in->L, LUA_REGISTRYINDEX, in->state_ref);
    free(in);
}

/* Fill the state table on top from x: position and velocity. */
static void fill_state(lua_State *L, double t, const double *x)
{
    static const char *const parts[] = { "r", "v" };
    lua_pushnumber(L, t);
    lua_setfield(L, -2, "t");
    for (int k = 0; k < 2; k++) {
        if (lua_getfield(L, -1, parts[k]) != LUA_TTABLE) { /* the model replaced it */
            lua_pop(L, 1);
            lua_createtable(L, 3, 0);
            lua_pushvalue(L, -1);
            lua_setfield(L, -3, parts[k]);
        }
        for (int a = 0; a < 3; a++) {
            lua_pushnumber(L, x[3 * k + a]);
            lua_rawseti(L, -2, a + 1);
        }
        lua_pop(L, 1);
    }
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    const lua_instance *in = self;
    const lua_model *m = in->model;
    lua_State *L = in->L;
    int top = lua_gettop(L);
    lua_rawgeti(L, LUA_REGISTRYINDEX, m->force_ref);
    lua_pushnumber(L, t);
    lua_rawgeti(L, LUA_REGISTRYINDEX, in->state_ref);
    fill_state(L, t, x);
    lua_rawgeti(L, LUA_REGISTRYINDEX, in->params_ref);
    if (lua_pcall(L, 3, LUA_MULTRET, 0) != LUA_OK) {
        snprintf(err, errlen, "%s: force: %s", m->name,
                 lua_isstring(L, -1) ? lua_tostring(L, -1) : "error");
        lua_settop(L, top);
        return -1;
    }
    int n = lua_gettop(L) - top;
    if (n != 3 && n != 6 && n != 9) {
        snprintf(err, errlen, "%s: force: expected 3, 6 or 9 numbers (fx, fy, fz [, tx, ty, tz "
                              "[, wx, wy, wz]]), got %d values", m->name, n);
        lua_settop(L, top);
        return -1;
    }
    double v[9] = { 0 };
    for (int k = 0; k < n; k++) {
        int isnum;
        v[k] = lua_tonumberx(L, top + 1 + k, &isnum);
        if (!isnum || !isfinite(v[k])) {
            snprintf(err, errlen, "%s: force: value %d: expected a finite number, got %s",
                     m->name, k + 1,
                     isnum ? (isnan(v[k]) ? "nan" : "inf") : luaL_typename(L, top + 1 + k));
            lua_settop(L, top);
            return -1;
        }
    }
    lua_settop(L, top);
    for (int a = 0; a < 3; a++) {
        out->force[a] = v[a];
        out->torque[a] = v[3 + a];
        out->wind[a] = v[6 + a];
    }
    return 0;
}

static const mq_disturbance_ops ops = { create, destroy, eval };

/* The string field `key` of the table at idx, or def; raises an error when
 * it is not a string or longer than cap - 1. */
static const char *string_field(lua_State *L, int idx, const char *key, const char *def,
                                size_t cap, const char *where)
{
    int t = lua_getfield(L, idx, key);
    const char *s = def;
    if (t != LUA_TNIL) {
        if (t != LUA_TSTRING)
            luaL_error(L, "uq.disturbance.define: %s%s: expected a string, got %s", where, key,
                       lua_typename(L, t));
        s = lua_tostring(L, -1);
    }
    if (!s)
        luaL_error(L, "uq.disturbance.define: %s%s: expected a string, got nil", where, key);
    if (strlen(s) >= cap)
        luaL_error(L, "uq.disturbance.define: %s%s: expected at most %d characters", where, key,
                   (int)cap - 1);
    lua_pop(L, 1);
    return s;
}

/* The number field `key` of the table at idx, or def. */
static double number_field(lua_State *L, int idx, const char *key, double def, const char *where)
{
    int t = lua_getfield(L, idx, key);
    double x = def;
    if (t == LUA_TNUMBER)
        x = lua_tonumber(L, -1);
    else if (t != LUA_TNIL)
        luaL_error(L, "uq.disturbance.define: %s%s: expected a number, got %s", where, key,
                   lua_typename(L, t));
    lua_pop(L, 1);
    return x;
}

/* Read params[i] (a table at idx) into the model's schema entry i. */
static void read_param(lua_State *L, lua_model *m, int i, int idx)
{
    char where[32];
    snprintf(where, sizeof where, "params[%d].", i + 1);
    mq_param *p = &m->params[i];
    strcpy(m->pname[i], string_field(L, idx, "name", NULL, sizeof m->pname[i], where));
    strcpy(m->punit[i], string_field(L, idx, "unit", "", sizeof m->punit[i], where));
    strcpy(m->pdoc[i], string_field(L, idx, "doc", "", sizeof m->pdoc[i], where));
    *p = (mq_param){ m->pname[i], MQ_NUMBER, 1, 0, NULL, 0,
                     number_field(L, idx, "min", -HUGE_VAL, where),
                     number_field(L, idx, "max", HUGE_VAL, where), 0, m->punit[i], NULL,
                     m->pdoc[i] };
    int t = lua_getfield(L, idx, "default");
    if (t == LUA_TNUMBER) {
        p->def = lua_tonumber(L, -1);
    } else if (t == LUA_TTABLE) {
        int n = (int)luaL_len(L, -1);
        if (n < 1 || n > 16)
            luaL_error(L, "uq.disturbance.define: %sdefault: expected 1 to 16 numbers, got %d",
                       where, n);
        for (int k = 0; k < n; k++) {
            if (lua_geti(L, -1, k + 1) != LUA_TNUMBER)
                luaL_error(L, "uq.disturbance.define: %sdefault[%d]: expected a number, got %s",
                           where, k + 1, luaL_typename(L, -1));
            m->pdefs[i][k] = lua_tonumber(L, -1);
            lua_pop(L, 1);
        }
        p->type = MQ_VECTOR;
        p->size = n;
        p->defs = m->pdefs[i];
    } else {
        luaL_error(L, "uq.disturbance.define: %sdefault: expected a number or a table of "
                      "numbers, got %s", where, lua_typename(L, t));
    }
    lua_pop(L, 1);
}

/* uq.disturbance.define{ name=, doc=, params=, force= } -> the constructor */
static int define(lua_State *L)
{
    luaL_checktype(L, 1, LUA_TTABLE);
    lua_model *m = lua_newuserdatauv(L, sizeof *m, 0);
    memset(m, 0, sizeof *m);
    int ud = lua_gettop(L);
    strcpy(m->name, string_field(L, 1, "name", NULL, sizeof m->name, ""));
    if (strcmp(m->name, "define") == 0)
        return luaL_error(L, "uq.disturbance.define: name: expected another name than 'define'");
    strcpy(m->doc, string_field(L, 1, "doc", "a disturbance written in Lua", sizeof m->doc, ""));
    if (lua_getfield(L, 1, "force") != LUA_TFUNCTION)
        return luaL_error(L, "uq.disturbance.define: force: expected a function(t, state, p), "
                             "got %s", luaL_typename(L, -1));
    int np = 0;
    if (lua_getfield(L, 1, "params") == LUA_TTABLE) {
        np = (int)luaL_len(L, -1);
        if (np > MAX_PARAMS)
            return luaL_error(L, "uq.disturbance.define: params: expected at most %d, got %d",
                              MAX_PARAMS, np);
        for (int i = 0; i < np; i++) {
            if (lua_geti(L, -1, i + 1) != LUA_TTABLE)
                return luaL_error(L, "uq.disturbance.define: params[%d]: expected a table, got %s",
                                  i + 1, luaL_typename(L, -1));
            read_param(L, m, i, lua_gettop(L));
            lua_pop(L, 1);
        }
    } else if (!lua_isnil(L, -1)) {
        return luaL_error(L, "uq.disturbance.define: params: expected a table, got %s",
                          luaL_typename(L, -1));
    }
    lua_pop(L, 1);
    m->component = (mq_component){ MQ_ABI_VERSION, MQ_KIND_DISTURBANCE, m->name, "lua", m->doc,
                                   { m->params, np, NULL, 0 }, { .disturbance = &ops }, m };
    registry_box *rb = lua_touserdata(L, lua_upvalueindex(1));
    mq_error err;
    char origin[80];
    snprintf(origin, sizeof origin, "lua:%s", m->name);
    if (mq_registry_add(rb->reg, &m->component, origin, &err) != MQ_OK)
        return luaL_error(L, "uq.disturbance.define: %s", err.msg);
    /* registered: from here on the model lives as long as the state */
    m->force_ref = luaL_ref(L, LUA_REGISTRYINDEX); /* pops force */
    luaL_getsubtable(L, LUA_REGISTRYINDEX, LUAMODELS_KEY);
    lua_pushlightuserdata(L, &m->component);
    lua_pushvalue(L, ud);
    lua_rawset(L, -3);
    lbind_add_constructor(L, lua_upvalueindex(1), &m->component);
    lua_getfield(L, LUA_REGISTRYINDEX, MODULE_KEY);
    lua_getfield(L, -1, "disturbance");
    lua_getfield(L, -1, m->name);
    return 1;
}

int lbind_is_lua_model(lua_State *L, const mq_component *c)
{
    if (!c)
        return 0;
    if (lua_getfield(L, LUA_REGISTRYINDEX, LUAMODELS_KEY) != LUA_TTABLE) {
        lua_pop(L, 1);
        return 0;
    }
    lua_pushlightuserdata(L, (void *)c);
    int found = lua_rawget(L, -2) != LUA_TNIL;
    lua_pop(L, 2);
    return found;
}

void lbind_define_functions(lua_State *L, int reg_idx)
{
    lua_getfield(L, -1, "disturbance");
    lua_pushvalue(L, reg_idx);
    lua_pushcclosure(L, define, 1);
    lua_setfield(L, -2, "define");
    lua_pop(L, 1);
}
