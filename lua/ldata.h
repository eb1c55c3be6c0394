/* ldata.h - surrogates of the user's data (private to lua/). */
#ifndef LDATA_H
#define LDATA_H

#include <lua.h>

/* Set uq.fit in the module table on top. */
void lbind_data_functions(lua_State *L);

#endif
