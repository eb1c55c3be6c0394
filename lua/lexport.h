/*
 * lexport.h - a result written out (private to lua/): r:write_csv and
 * r:write_samples.
 */
#ifndef LEXPORT_H
#define LEXPORT_H

#include <lua.h>

#include "loptions.h"

/* The options of r:write_csv. */
extern const lbind_options lbind_write_csv_options;

/* Add the methods write_csv and write_samples to results (their metatable
 * made first). */
void lbind_export_methods(lua_State *L);

#endif
