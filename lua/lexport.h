/*
 * lexport.h - a result written out (private to lua/): r:write_csv and
 * r:write_samples.
 */
#ifndef LEXPORT_H
#define LEXPORT_H

#include <lua.h>

/* Add the methods write_csv and write_samples to results (their metatable
 * made first). */
void lbind_export_methods(lua_State *L);

#endif
