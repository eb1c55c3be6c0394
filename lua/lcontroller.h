/* lcontroller.h - controllers written in Lua (private to lua/). */
#ifndef LCONTROLLER_H
#define LCONTROLLER_H

#include <lua.h>

#include "loptions.h"

/* The options of uq.controller.define. */
extern const lbind_options lbind_controller_define_options;

/* Set uq.controller.define in the module table on top (registry at
 * reg_idx). */
void lbind_controller_define(lua_State *L, int reg_idx);

#endif
