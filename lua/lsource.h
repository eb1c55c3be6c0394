/*
 * lsource.h - what an ensemble runs (private to lua/): a scenario or a Lua
 * function of random inputs, as a model of the engine over its stochastic
 * space.
 */
#ifndef LSOURCE_H
#define LSOURCE_H

#include <lua.h>

#include "lspace.h"
#include "mavuq/engine.h"

/* A model and its space, kept on the Lua stack (a userdata: its model and
 * space are freed by the collector), with what they point to below it. */
typedef struct {
    lbind_space sp;           /* the random inputs (buffers on the stack) */
    int names;                /* stack index of the inputs' names */
    int function;             /* a Lua function's, not a scenario's */
    int threads;              /* the most threads: 1 when a model is written in Lua */
    mq_ensemble_spec spec;    /* a scenario's loop, bindings and channels */
    mq_model *model;
    mq_space *space;
} lbind_source;

/* Push the source of the scenario at sidx (runs for a surrogate: models
 * that are functions of their parameters alone), recording channels (NULL:
 * all). Warns (fn's) when every run would be the same. */
lbind_source *lbind_push_scenario_source(lua_State *L, int sidx, int surrogate,
                                         const char **channels, int nchannels, const char *fn);
/* Push the source of the Lua function at fidx of the random inputs listed
 * at inputs. */
lbind_source *lbind_push_function_source(lua_State *L, int fidx, int inputs, const char *fn);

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
