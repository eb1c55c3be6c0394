/*
 * lcomponents.c - the registry seen from Lua: its userdata, the tables
 * uq.<kind> of constructors (an unknown name is an error with a
 * suggestion), and uq.components().
 */
#include <string.h>

#include <lauxlib.h>

#include "lcomponents.h"
#include "lmodel.h"
#include "lreserved.h"
#include "lutil.h"

#define REGISTRY_KEY "mavuq.registry.box" /* the module's registry, in the Lua registry */

const mq_kind lbind_kinds[] = { MQ_KIND_PLANT, MQ_KIND_CONTROLLER, MQ_KIND_DISTURBANCE,
                                MQ_KIND_SURROGATE, MQ_KIND_SENSOR };
const int lbind_nkinds = (int)(sizeof lbind_kinds / sizeof *lbind_kinds);

static int registry_gc(lua_State *L)
{
    registry_box *rb = luaL_checkudata(L, 1, REGISTRY_T);
    mq_registry_free(rb->reg);
    rb->reg = NULL;
    return 0;
}

registry_box *lbind_push_registry(lua_State *L)
{
    if (luaL_newmetatable(L, REGISTRY_T)) {
        lua_pushcfunction(L, registry_gc);
        lua_setfield(L, -2, "__gc");
    }
    lua_pop(L, 1);
    registry_box *rb = lua_newuserdatauv(L, sizeof *rb, 0);
    rb->reg = NULL;
    luaL_setmetatable(L, REGISTRY_T);
    mq_error err;
    if (!(rb->reg = mq_registry_new(&err)))
        luaL_error(L, "mavuq: %s", err.msg);
    mq_registry_set_check(rb->reg, lbind_check_names, NULL);
    for (int i = 0; i < mq_registry_count(rb->reg); i++) /* the built-ins, registered before */
        if (lbind_check_names(NULL, mq_registry_at(rb->reg, i), &err) != MQ_OK)
            luaL_error(L, "mavuq: %s", err.msg);
    lua_pushvalue(L, -1);
    lua_setfield(L, LUA_REGISTRYINDEX, REGISTRY_KEY);
    return rb;
}

mq_registry *lbind_registry(lua_State *L)
{
    lua_getfield(L, LUA_REGISTRYINDEX, REGISTRY_KEY);
    registry_box *rb = luaL_checkudata(L, -1, REGISTRY_T);
    lua_pop(L, 1); /* the Lua registry keeps it */
    return rb->reg;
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

int lbind_components(lua_State *L)
{
    lbind_check_args(L, 0, 0, "uq.components", "()");
    registry_box *rb = lua_touserdata(L, lua_upvalueindex(1));
    int n = mq_registry_count(rb->reg);
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        lbind_push_info(L, rb->reg, i);
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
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
    char fn[32];
    snprintf(fn, sizeof fn, "uq.%s", mq_kind_name(kind));
    mq_registry_find(rb->reg, kind, lbind_text(L, 2, fn, "name"), &err);
    return luaL_error(L, "%s: %s", fn, err.msg);
}

void lbind_add_constructors(lua_State *L, int reg_idx)
{
    registry_box *rb = lua_touserdata(L, reg_idx);
    for (int i = 0; i < lbind_nkinds; i++) {
        lua_newtable(L);
        lua_createtable(L, 0, 1);
        lua_pushvalue(L, reg_idx);
        lua_pushinteger(L, lbind_kinds[i]);
        lua_pushcclosure(L, unknown_component, 2);
        lua_setfield(L, -2, "__index");
        lua_setmetatable(L, -2);
        lua_setfield(L, -2, mq_kind_name(lbind_kinds[i]));
    }
    lua_pushvalue(L, -1);
    lua_setfield(L, LUA_REGISTRYINDEX, MODULE_KEY);
    for (int i = 0; i < mq_registry_count(rb->reg); i++)
        lbind_add_constructor(L, reg_idx, mq_registry_at(rb->reg, i));
}
