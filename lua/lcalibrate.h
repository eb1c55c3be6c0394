/* lcalibrate.h - uq.calibrate (private to lua/). */
#ifndef LCALIBRATE_H
#define LCALIBRATE_H

#include <lua.h>

/* Set uq.calibrate in the module table on top. */
void lbind_calibrate_functions(lua_State *L);

#endif
