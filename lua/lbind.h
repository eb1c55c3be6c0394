/*
 * lbind.h - what the files of the Lua binding share (private to lua/).
 *
 * Userdata types, each with one metatable made when the module opens:
 *   mavuq.registry  the component registry; kept alive by every model
 *   mavuq.model     a component and its parameter values (also the
 *                   settings of a scenario)
 *   mavuq.scenario  plant, controller, disturbance, mission and settings
 *   mavuq.run       a finished simulation: status, channels, metrics
 */
#ifndef LBIND_H
#define LBIND_H

#include <signal.h>

#include <lauxlib.h>
#include <lua.h>

#include "mavuq/mavuq.h"

#define REGISTRY_T "mavuq.registry"
#define MODEL_T "mavuq.model"
#define SCENARIO_T "mavuq.scenario"
#define RUN_T "mavuq.run"

typedef struct {
    mq_registry *reg;
} registry_box;

/* A component with its parameters; for scenario settings c is NULL and
 * label names the owner in messages. */
typedef struct {
    const mq_component *c;
    const char *label;
    mq_params *p;
} model;

/* Raised by the program's SIGINT handler, polled by running simulations. */
extern volatile sig_atomic_t lbind_interrupt;

/* ---- models (lmodel.c) */
/* Push a new model of component c holding its defaults, or of the
 * simulation settings when c is NULL (label names it in messages); the
 * registry at reg_idx is kept alive by it. */
model *lbind_push_model(lua_State *L, const mq_component *c, const char *label, int reg_idx);
/* The model at idx, or a raised error. */
model *lbind_check_model(lua_State *L, int idx);
/* Set every parameter named in the table at idx, "preset" first; keys in
 * skip (NULL-terminated, may be NULL) are left to the caller. */
void lbind_set_params(lua_State *L, model *m, int idx, const char *const *skip);
/* Set parameter `name` of m from the Lua value at idx. */
void lbind_set_named(lua_State *L, model *m, const char *name, int idx);
/* uq.<kind>.<name>{...}: upvalues are the registry and the component. */
int lbind_model_new(lua_State *L);
void lbind_model_metatable(lua_State *L);

/* ---- runs (lrun.c) */
/* Push an empty run box; *slot receives the run to own. */
mq_run **lbind_push_run(lua_State *L);
void lbind_run_metatable(lua_State *L);

/* ---- scenarios (lscenario.c) */
int lbind_scenario_new(lua_State *L);
int lbind_simulate(lua_State *L);
void lbind_scenario_metatable(lua_State *L);

#endif
