/*
 * lmodel.h - models (private to lua/): a component with its parameter
 * values, or a set of options of a schema, read and set from Lua with
 * every value checked against the schema; random inputs stand for real
 * numbers and are remembered as the model's bindings.
 */
#ifndef LMODEL_H
#define LMODEL_H

#include <lua.h>

#include "mavuq/mavuq.h"

#define MODEL_T "mavuq.model"

/* A component with its parameters; for option sets c is NULL and label
 * names the owner in messages. */
typedef struct {
    const mq_component *c;
    const char *label;
    mq_params *p;
} model;

/* Push a new model of component c holding its defaults, or a set of
 * options of schema when c is NULL (label names it in messages); reg_idx
 * (0 for none) is a registry kept alive by it. */
model *lbind_push_model(lua_State *L, const mq_component *c, const mq_schema *schema,
                        const char *label, int reg_idx);
/* The model at idx, or a raised error. */
model *lbind_check_model(lua_State *L, int idx);
/* Set every parameter of the model at midx named in the table at idx,
 * "preset" first; keys in skip (NULL-terminated, may be NULL) are left to
 * the caller. */
void lbind_set_params(lua_State *L, int midx, int idx, const char *const *skip);
/* Set parameter `name` of the model at midx from the Lua value at idx. */
void lbind_set_named(lua_State *L, int midx, const char *name, int idx);
/* Push the random-input bindings of the model at midx:
 * { [param index + 1] = { [element] = random input } }. */
void lbind_model_bindings(lua_State *L, int midx);
/* uq.<kind>.<name>{...}: upvalues are the registry and the component. */
int lbind_model_new(lua_State *L);
void lbind_model_metatable(lua_State *L);

#endif
