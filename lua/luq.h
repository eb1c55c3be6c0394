/*
 * luq.h - ensembles from Lua (private to lua/): uq.pce and uq.montecarlo
 * of Lua functions, and the scenario methods s:inputs, s:pce, s:surrogate
 * and s:montecarlo.
 */
#ifndef LUQ_H
#define LUQ_H

#include <lua.h>

/* Set uq.pce and uq.montecarlo in the module table on top, and add the
 * scenario methods. */
void lbind_uq_functions(lua_State *L);

#endif
