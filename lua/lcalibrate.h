/* lcalibrate.h - uq.calibrate (private to lua/). */
#ifndef LCALIBRATE_H
#define LCALIBRATE_H

#include <lua.h>

#include "loptions.h"

/* The options of uq.calibrate. */
extern const lbind_options lbind_calibrate_options;

/* Set uq.calibrate in the module table on top. */
void lbind_calibrate_functions(lua_State *L);

#endif
