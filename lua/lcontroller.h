/* lcontroller.h - controllers written in Lua (private to lua/). */
#ifndef LCONTROLLER_H
#define LCONTROLLER_H

#include <lua.h>

/* Set uq.controller.define in the module table on top (registry at
 * reg_idx). */
void lbind_controller_define(lua_State *L, int reg_idx);

#endif
