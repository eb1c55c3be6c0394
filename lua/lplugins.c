/*
 * lplugins.c - plugins from Lua: uq.load_plugin(path or name) and
 * uq.plugins(). A name (no '/') is looked up as <name>.so in the plugin
 * directory of the libmavuq that runs (mavuq/plugins beside it, so that an
 * installed tree moved elsewhere still finds its plugins), then in the
 * directory it was configured to install them to, then in each directory
 * of MAVUQ_PLUGIN_PATH (colon-separated). A loaded component appears
 * under uq.<kind> like a built-in one.
 */
#define _GNU_SOURCE /* dladdr */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lauxlib.h>

#include "lcomponents.h"
#include "lplugins.h"
#include "lutil.h"

#ifndef MAVUQ_PLUGIN_DIR
#define MAVUQ_PLUGIN_DIR ""
#endif

/* The plugin directory beside the running libmavuq into dir ("" when it
 * cannot be told). */
static void beside_library(char *dir, size_t len)
{
    Dl_info info;
    dir[0] = '\0';
    if (!dladdr((const void *)mq_registry_new, &info) || !info.dli_fname)
        return;
    const char *slash = strrchr(info.dli_fname, '/');
    if (slash)
        snprintf(dir, len, "%.*s/mavuq/plugins", (int)(slash - info.dli_fname),
                 info.dli_fname);
}

/* Push the path of plugin `name`, searching the plugin directories, or
 * raise an error listing where it looked. */
static void find_plugin(lua_State *L, const char *name)
{
    const char *env = getenv("MAVUQ_PLUGIN_PATH");
    char here[4096];
    beside_library(here, sizeof here);
    const char *dirs = lua_pushfstring(L, "%s%s%s:%s", here, here[0] ? ":" : "",
                                       MAVUQ_PLUGIN_DIR, env ? env : "");
    for (const char *d = dirs; *d;) {
        size_t len = strcspn(d, ":");
        if (len > 0) {
            const char *path = lua_pushfstring(L, "%s/%s.so", lua_pushlstring(L, d, len), name);
            if (access(path, R_OK) == 0) {
                lua_insert(L, -3);
                lua_pop(L, 2); /* the directories and this one */
                return;
            }
            lua_pop(L, 2);
        }
        d += len + (d[len] == ':');
    }
    size_t len = strlen(name);
    int suffixed = len > 3 && strcmp(name + len - 3, ".so") == 0;
    luaL_error(L, "uq.load_plugin: no plugin '%s.so' in the plugin directories (%s); give a "
                  "path or set MAVUQ_PLUGIN_PATH%s", name, dirs,
               suffixed ? " (a name comes without .so: give a file by its path, ./name.so)" : "");
}

/* uq.load_plugin(path or name) -> { kind, name, version, doc, origin } */
int lbind_load_plugin(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.load_plugin", "(path or name)");
    registry_box *rb = lua_touserdata(L, lua_upvalueindex(1));
    const char *what = lbind_text(L, 1, "uq.load_plugin", "path_or_name");
    if (!what[0])
        return luaL_error(L, "uq.load_plugin: path_or_name: expected the path of a shared object "
                             "(with a '/') or a plugin's name (looked for as <name>.so in the "
                             "plugin directories), got an empty string");
    if (strchr(what, '/'))
        lua_pushvalue(L, 1);
    else
        find_plugin(L, what);
    mq_error err;
    const mq_component *c = mq_registry_load(rb->reg, lua_tostring(L, -1), &err);
    if (!c)
        return luaL_error(L, "uq.load_plugin: %s", err.msg);
    lbind_add_constructor(L, lua_upvalueindex(1), c);
    lbind_push_info(L, rb->reg, mq_registry_count(rb->reg) - 1);
    return 1;
}

/* uq.plugins() -> the loaded components: { {kind, name, version, doc, origin}, ... } */
int lbind_plugins(lua_State *L)
{
    lbind_check_args(L, 0, 0, "uq.plugins", "()");
    registry_box *rb = lua_touserdata(L, lua_upvalueindex(1));
    lua_newtable(L);
    int n = 0;
    for (int i = 0; i < mq_registry_count(rb->reg); i++) {
        const char *origin = mq_registry_origin(rb->reg, i);
        if (!origin || strncmp(origin, "lua:", 4) == 0)
            continue;
        lbind_push_info(L, rb->reg, i);
        lua_rawseti(L, -2, ++n);
    }
    return 1;
}
