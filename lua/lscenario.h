/*
 * lscenario.h - scenarios (private to lua/): a plant, a controller, up to
 * MQ_MAX_DISTURBANCES disturbances, an optional sensor, an optional mission
 * and the simulation settings.
 */
#ifndef LSCENARIO_H
#define LSCENARIO_H

#include <lua.h>

#include "mavuq/mavuq.h"
#include "lmodel.h"

#define SCENARIO_T "mavuq.scenario"

int lbind_scenario_new(lua_State *L);
int lbind_simulate(lua_State *L);
void lbind_scenario_metatable(lua_State *L);
/* Add a method s:<name>() of scenarios (the ensembles of luq.c). */
void lbind_scenario_method(lua_State *L, const char *name, lua_CFunction fn);
/* Push the model of part MQ_PART_* (below MQ_PART_MISSION, or
 * MQ_PART_SENSOR) of the scenario at sidx and return it (NULL, nil pushed,
 * for an absent disturbance or sensor). */
model *lbind_scenario_part(lua_State *L, int sidx, int part);
/* Push the random inputs of the mission of the scenario at sidx (by
 * parameter and element, as a model's bindings: lmodel.c) and return the
 * mission's nominal parameters (of mq_mission_schema()); NULL, nil pushed,
 * without a mission. */
const mq_params *lbind_scenario_mission(lua_State *L, int sidx);
/* Fill loop from the scenario at sidx (its models stay referenced by it)
 * and return its settings. */
const mq_params *lbind_scenario_loop(lua_State *L, int sidx, mq_loop *loop);

#endif
