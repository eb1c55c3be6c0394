/*
 * lspace.h - the stochastic space of a scenario or a Lua function (private
 * to lua/): its random inputs, where they are bound, their germs and
 * their copulas' correlation.
 */
#ifndef LSPACE_H
#define LSPACE_H

#include <lua.h>

#include "mavuq/uq.h"

/* The random inputs of a scenario or a function (the space, made by
 * mq_space_builder_finish), where they are bound, their germs, and the
 * correlation of their normal scores and its Cholesky factor (NULL for
 * independent inputs). What it points to lives on the Lua stack. */
typedef struct {
    int ninputs, nbindings;
    const mq_dist *dists;
    const mq_binding *bindings;
    const mq_germ *germs;
    const double *correlation, *factor;
    mq_space *space;
} lbind_space;

/* The stochastic space of the scenario at sidx: pushes the list of input
 * names and fills sp (what it points to kept on the stack below the
 * names). */
void lbind_scenario_space(lua_State *L, int sidx, lbind_space *sp);
/* The space of the inputs listed at idx (distinct random inputs); pushes
 * the list of their names (what sp points to below). */
void lbind_function_space(lua_State *L, int idx, lbind_space *sp, const char *fn);
/* The space of d independent inputs of the distributions dists, called
 * by the names listed at names_idx; pushes the list of their names (what
 * sp points to below). */
void lbind_named_space(lua_State *L, int names_idx, int d, const mq_dist *dists,
                       lbind_space *sp, const char *fn);
/* s:inputs() */
int lbind_scenario_inputs(lua_State *L);

#endif
