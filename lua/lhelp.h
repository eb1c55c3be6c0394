/* lhelp.h - uq.help([x]), the shell's help (private to lua/). */
#ifndef LHELP_H
#define LHELP_H

#include <lua.h>

/* uq.help([x]) (upvalue 1: the registry) */
int lbind_help(lua_State *L);

#endif
