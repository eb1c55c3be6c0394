/* lplugins.h - plugins from Lua (private to lua/). */
#ifndef LPLUGINS_H
#define LPLUGINS_H

#include <lua.h>

/* uq.load_plugin(path or name), uq.plugins() (upvalue 1: the registry) */
int lbind_load_plugin(lua_State *L);
int lbind_plugins(lua_State *L);

#endif
