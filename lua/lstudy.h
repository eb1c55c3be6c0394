/*
 * lstudy.h - study files from Lua (private to lua/): r:save and uq.load.
 */
#ifndef LSTUDY_H
#define LSTUDY_H

#include <lua.h>

#include "loptions.h"

/* The options of r:save. */
extern const lbind_options lbind_save_options;

/* Push the description of the result at idx: its origin's (a loaded
 * one's), or what made its samples, the scenario's tostring or "a Lua
 * function of its inputs" ("" when it is not known). */
void lbind_push_description(lua_State *L, int idx);
/* Set uq.load in the module table on top, and add the method r:save. */
void lbind_study_functions(lua_State *L);

#endif
