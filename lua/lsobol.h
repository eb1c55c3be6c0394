/* lsobol.h - Sobol indices by pick-freeze (private to lua/). */
#ifndef LSOBOL_H
#define LSOBOL_H

#include <lua.h>

/* Set uq.sobol in the module table on top and add the scenario method sobol. */
void lbind_sobol_functions(lua_State *L);

#endif
