/*
 * lstudy.h - study files from Lua (private to lua/): r:save and uq.load.
 */
#ifndef LSTUDY_H
#define LSTUDY_H

#include <lua.h>

/* Set uq.load in the module table on top, and add the method r:save. */
void lbind_study_functions(lua_State *L);

#endif
