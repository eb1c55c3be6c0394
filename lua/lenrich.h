/* lenrich.h - designs continued (private to lua/). */
#ifndef LENRICH_H
#define LENRICH_H

#include <lua.h>

/* Add the result method enrich. */
void lbind_enrich_functions(lua_State *L);

#endif
