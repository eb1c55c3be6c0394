/*
 * lstudy.c - results that last: r:save(path [, { description =,
 * compression = }]) writes
 * a result into an HDF5 study file, and uq.load(path) gives it back, every
 * query of it giving the same numbers (core/study_save.c, core/study_load.c).
 *
 * A saved result is described by what made its samples: the scenario's
 * tostring, or the inputs of a Lua function, unless the call gives its
 * own description. A loaded result has the field `description`; it keeps
 * no scenario or function, so r:enrich cannot continue it.
 */
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "lcomponents.h"
#include "lresult.h"
#include "lstudy.h"
#include "lutil.h"

void lbind_push_description(lua_State *L, int idx)
{
    if (lbind_push_origin(L, idx) != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_pushliteral(L, "");
        return;
    }
    int origin = lua_gettop(L);
    if (lua_getfield(L, origin, "description") == LUA_TSTRING) {
        lua_remove(L, origin);
        return;
    }
    lua_pop(L, 1);
    int t = lua_getfield(L, origin, "source");
    if (t == LUA_TFUNCTION) {
        lua_pop(L, 1);
        lua_pushliteral(L, "a Lua function of its inputs");
    } else if (t != LUA_TNIL) {
        luaL_tolstring(L, -1, NULL);
        lua_remove(L, -2);
    } else {
        lua_pop(L, 1);
        lua_pushliteral(L, "");
    }
    lua_remove(L, origin);
}

/* The default level as help and the option's default write it. */
#define LEVEL_TEXT(level) #level
#define DEFAULT_LEVEL(level) LEVEL_TEXT(level)

static const lbind_option save_option[] = {
    { .name = "description", .kind = OPT_STRING,
      .doc = "what the file says made its samples (default: the scenario, or the function's "
             "inputs)" },
    { .name = "compression", .kind = OPT_INTEGER, .def = DEFAULT_LEVEL(MQ_STUDY_COMPRESSION),
      .min = 0, .max = 9,
      .doc = "the deflate level of the datasets: 0 (none) to 9 (smallest, slowest)" },
    { .name = "precision", .kind = OPT_INTEGER, .def = "52", .min = 1, .max = 52,
      .doc = "the mantissa bits each sample's value keeps: 52 (every one, the values as they "
             "are) down to 1, each rounded to the nearest, within 2^-(precision+1) of itself, "
             "for a smaller file" },
};
const lbind_options lbind_save_options = {
    "save", "r:save(path [, {...}])",
    "r in an HDF5 study file, every query the same after uq.load(path)", save_option,
    LBIND_COUNT(save_option)
};

/* r:save(path [, { description =, compression =, precision = }]) -> path */
static int result_save(lua_State *L)
{
    lbind_check_args(L, 1, 2, "save", "(path [, options])");
    mq_result *r = lbind_check_result(L, 1);
    const char *path = lbind_path(L, 2, "save", "path");
    int o = lbind_options_read(L, 3, &lbind_save_options);
    int compression = (int)lua_tointeger(L, o + 1), precision = (int)lua_tointeger(L, o + 2);
    /* a loaded result's values keep no more bits than its file said */
    if (lbind_push_origin(L, 1) == LUA_TTABLE &&
        lua_getfield(L, -1, "precision") == LUA_TNUMBER && lua_tointeger(L, -1) < precision)
        precision = (int)lua_tointeger(L, -1);
    lua_settop(L, o + LBIND_COUNT(save_option) - 1);
    if (lua_isnil(L, o))
        lbind_push_description(L, 1);
    else
        lua_pushvalue(L, o);
    mq_study_info info = { lua_tostring(L, -1), NULL, NULL, 0, 0, NULL, compression, precision };
    mq_error err;
    if (mq_result_save(r, path, &info, &err) != MQ_OK)
        return luaL_error(L, "save: %s", err.msg);
    lua_pushvalue(L, 2);
    return 1;
}

/* uq.load(path) -> result */
static int study_load(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.load", "(path)");
    const char *path = lbind_path(L, 1, "uq.load", "path");
    result_box *b = lbind_push_result(L);
    mq_study_info info;
    mq_error err;
    if (!(b->r = mq_result_load(path, lbind_registry(L), &info, &err)))
        return luaL_error(L, "uq.load: %s", err.msg);
    b->shard = info.shard;
    b->shards = info.shards;
    lua_createtable(L, 0, 2);
    lua_pushstring(L, info.description ? info.description : "");
    lua_setfield(L, -2, "description");
    lua_pushinteger(L, info.precision > 0 ? info.precision : 52);
    lua_setfield(L, -2, "precision");
    mq_study_info_free(&info);
    lbind_set_origin(L, -2);
    return 1;
}

void lbind_study_functions(lua_State *L)
{
    lua_pushcfunction(L, study_load);
    lua_setfield(L, -2, "load");
    lbind_result_method(L, "save", result_save);
}
