/* ldefine.h - components written in Lua (private to lua/). */
#ifndef LDEFINE_H
#define LDEFINE_H

#include <lua.h>

#include "mavuq/mavuq.h"

/* Set uq.disturbance.define in the module table on top (registry at
 * reg_idx). */
void lbind_define_functions(lua_State *L, int reg_idx);
/* True when component c was defined in Lua (then it runs on one thread). */
int lbind_is_lua_model(lua_State *L, const mq_component *c);
/* Push a new Lua thread for a run or an ensemble to hand its models in
 * loop.context: the models written in Lua run on it. Keep it on the stack
 * while the run lasts. */
lua_State *lbind_push_run_state(lua_State *L);

#endif
