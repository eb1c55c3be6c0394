/*
 * lmavuq.c - the "mavuq" Lua module: the registry's components as
 * constructors (uq.plant, uq.controller, uq.disturbance), uq.components(),
 * uq.scenario, uq.simulate, random inputs (uq.normal, uq.uniform,
 * uq.lognormal) and uq.pce / uq.montecarlo on Lua functions. See lbind.h
 * for the userdata types.
 */
#include <string.h>
#include <time.h>

#include "lbind.h"
#include "lmavuq.h"

volatile sig_atomic_t lbind_interrupt;

void lmavuq_interrupt(void)
{
    lbind_interrupt = 1;
}

/* ---- the module ------------------------------------------------------ */

void lbind_push_names(lua_State *L, const char *const *list, const char *const *names, int n)
{
    lua_newtable(L);
    int k = 0;
    for (; list && *list; list++) {
        lua_pushstring(L, *list);
        lua_rawseti(L, -2, ++k);
    }
    for (int i = 0; i < n; i++) {
        lua_pushstring(L, names[i]);
        lua_rawseti(L, -2, ++k);
    }
}

unsigned lbind_csv_flags(lua_State *L, int idx, const char *fn)
{
    unsigned flags = 0;
    lua_pushnil(L);
    while (lua_next(L, idx)) {
        if (lua_type(L, -2) != LUA_TSTRING || strcmp(lua_tostring(L, -2), "units") != 0)
            luaL_error(L, "%s: options: no option '%s' (options: units)", fn,
                       luaL_tolstring(L, -2, NULL));
        if (!lua_isboolean(L, -1))
            luaL_error(L, "%s: units: expected a boolean, got %s", fn, luaL_typename(L, -1));
        flags = lua_toboolean(L, -1) ? flags | MQ_CSV_UNITS : flags & ~MQ_CSV_UNITS;
        lua_pop(L, 1);
    }
    return flags;
}

void lbind_push_info(lua_State *L, const mq_registry *reg, int i)
{
    const mq_component *c = mq_registry_at(reg, i);
    const char *origin = mq_registry_origin(reg, i);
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
    if (origin && strncmp(origin, "lua:", 4) != 0) {
        lua_pushstring(L, origin);
        lua_setfield(L, -2, "file");
    }
}

/* uq.clock() -> seconds of a monotonic wall clock, to time long runs */
static int wall_clock(lua_State *L)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    lua_pushnumber(L, (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec);
    return 1;
}

/* uq.components() -> { {kind=, name=, version=, doc=, origin=}, ... } */
static int components(lua_State *L)
{
    registry_box *rb = lua_touserdata(L, lua_upvalueindex(1));
    int n = mq_registry_count(rb->reg);
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        lbind_push_info(L, rb->reg, i);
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

    lbind_model_metatable(L);
    lbind_run_metatable(L);
    lbind_scenario_metatable(L);
    lbind_random_metatable(L);
    lbind_study_metatable(L);
}

void lbind_add_constructor(lua_State *L, int reg_idx, const mq_component *c)
{
    reg_idx = lua_absindex(L, reg_idx);
    lua_getfield(L, LUA_REGISTRYINDEX, MODULE_KEY);
    lua_getfield(L, -1, mq_kind_name(c->kind));
    lua_pushvalue(L, reg_idx);
    lua_pushlightuserdata(L, (void *)c);
    lua_pushcclosure(L, lbind_model_new, 2);
    lua_setfield(L, -2, c->name);
    lua_pop(L, 2);
}

/* __index of uq.<kind>: an unknown name is an error with a suggestion
 * (upvalues: the registry and the kind). */
static int unknown_component(lua_State *L)
{
    registry_box *rb = lua_touserdata(L, lua_upvalueindex(1));
    mq_kind kind = (mq_kind)lua_tointeger(L, lua_upvalueindex(2));
    mq_error err;
    if (lua_type(L, 2) != LUA_TSTRING)
        return luaL_error(L, "uq.%s: components are named by strings, got %s",
                          mq_kind_name(kind), luaL_typename(L, 2));
    mq_registry_find(rb->reg, kind, lua_tostring(L, 2), &err);
    return luaL_error(L, "uq.%s: %s", mq_kind_name(kind), err.msg);
}

/* Fill uq.plant, uq.controller, uq.disturbance with a constructor per
 * component; the module table is at the top, the registry at reg_idx. */
static void add_constructors(lua_State *L, int reg_idx)
{
    registry_box *rb = lua_touserdata(L, reg_idx);
    static const mq_kind kinds[] = { MQ_KIND_PLANT, MQ_KIND_CONTROLLER, MQ_KIND_DISTURBANCE };
    for (size_t i = 0; i < sizeof kinds / sizeof *kinds; i++) {
        mq_kind k = kinds[i];
        lua_newtable(L);
        lua_createtable(L, 0, 1);
        lua_pushvalue(L, reg_idx);
        lua_pushinteger(L, k);
        lua_pushcclosure(L, unknown_component, 2);
        lua_setfield(L, -2, "__index");
        lua_setmetatable(L, -2);
        lua_setfield(L, -2, mq_kind_name(k));
    }
    lua_pushvalue(L, -1);
    lua_setfield(L, LUA_REGISTRYINDEX, MODULE_KEY);
    for (int i = 0; i < mq_registry_count(rb->reg); i++)
        lbind_add_constructor(L, reg_idx, mq_registry_at(rb->reg, i));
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
        { "components", components },
        { "scenario", lbind_scenario_new },
        { "simulate", lbind_simulate },
        { "pce", lbind_pce },
        { "montecarlo", lbind_montecarlo },
        { "load_plugin", lbind_load_plugin },
        { "plugins", lbind_plugins },
        { "quiet", lbind_quiet },
        { "clock", wall_clock },
        { "help", lbind_help },
        { NULL, NULL },
    };
    luaL_newlibtable(L, funcs);
    lua_pushvalue(L, reg_idx);
    luaL_setfuncs(L, funcs, 1);
    lua_pushliteral(L, MQ_VERSION_STRING);
    lua_setfield(L, -2, "version");
    lua_pushinteger(L, MQ_ABI_MAJOR);
    lua_setfield(L, -2, "abi_version");
    lua_pushinteger(L, MQ_ABI_MINOR);
    lua_setfield(L, -2, "abi_minor");
    lbind_random_functions(L);
    lbind_plot_functions(L);
    add_constructors(L, reg_idx);
    lbind_define_functions(L, reg_idx);
    return 1;
}
