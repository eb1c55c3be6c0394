/*
 * lcomponents.h - the registry seen from Lua (private to lua/): uq.plant,
 * uq.controller, uq.disturbance and uq.surrogate hold a constructor per
 * component, and uq.components() lists them.
 */
#ifndef LCOMPONENTS_H
#define LCOMPONENTS_H

#include <lua.h>

#include "mavuq/mavuq.h"

#define REGISTRY_T "mavuq.registry"
#define MODULE_KEY "mavuq.module" /* the module table, in the Lua registry */

/* The registry userdata; kept alive by every model. */
typedef struct {
    mq_registry *reg;
} registry_box;

/* The kinds a user sees, each a table uq.<kind>. */
extern const mq_kind lbind_kinds[];
extern const int lbind_nkinds;

/* Push a registry box holding a new registry of the built-in components
 * (the module's, kept in the Lua registry), or raise the error. */
registry_box *lbind_push_registry(lua_State *L);
/* The module's registry. */
mq_registry *lbind_registry(lua_State *L);
/* Push { kind, name, version, doc, origin [, file] } of the i-th component. */
void lbind_push_info(lua_State *L, const mq_registry *reg, int i);
/* Make uq.<kind>.<name> the constructor of component c (registry at reg_idx). */
void lbind_add_constructor(lua_State *L, int reg_idx, const mq_component *c);
/* Fill the module table on top with uq.<kind> tables holding a
 * constructor per component of the registry at reg_idx, and keep the
 * module table in the Lua registry. */
void lbind_add_constructors(lua_State *L, int reg_idx);
/* uq.components() (upvalue 1: the registry) */
int lbind_components(lua_State *L);

#endif
