/*
 * luq.h - ensembles from Lua (private to lua/): uq.pce and uq.montecarlo
 * of Lua functions, and the scenario methods s:inputs, s:pce, s:surrogate
 * and s:montecarlo.
 */
#ifndef LUQ_H
#define LUQ_H

#include <lua.h>

#include "lspace.h"

/* Set uq.pce and uq.montecarlo in the module table on top, and add the
 * scenario methods. */
void lbind_uq_functions(lua_State *L);
/* The ensemble spec of the scenario at sidx over the space sp (names at
 * names_idx), recording channels (NULL: all); pushes what it points to
 * (its input names and the run state its Lua models run on: pop 2). */
mq_ensemble_spec lbind_scenario_spec(lua_State *L, int sidx, const lbind_space *sp,
                                     int names_idx, uint64_t seed, int surrogate,
                                     const char **channels, int nchannels);
/* The threads an ensemble of spec runs on: one when a model is written in
 * Lua, which runs on one thread. Warns (fn's) when every run would be the
 * same. */
int lbind_ensemble_threads(lua_State *L, const mq_ensemble_spec *spec, const lbind_space *sp,
                           int surrogate, int threads, const char *fn);

#endif
