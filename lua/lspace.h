/*
 * lspace.h - the stochastic space of a scenario or a Lua function (private
 * to lua/): its random inputs, where they are bound, their germs and
 * their copulas' correlation.
 */
#ifndef LSPACE_H
#define LSPACE_H

#include <lua.h>

#include "mavuq/uq.h"

/* The random inputs of a scenario or a function, and where they are bound;
 * the correlation of their normal scores and its Cholesky factor (NULL
 * for independent inputs). Its buffers live on the Lua stack. */
typedef struct {
    int ninputs, nbindings;
    mq_dist *dists;
    mq_binding *bindings;
    mq_germ *germs;
    double *correlation, *factor;
} lbind_space;

/* The stochastic space of the scenario at sidx: pushes the list of input
 * names and fills sp (its buffers kept on the stack below the names). */
void lbind_scenario_space(lua_State *L, int sidx, lbind_space *sp);
/* The space of the inputs listed at idx (distinct random inputs); pushes
 * the list of their names (its buffers below). */
void lbind_function_space(lua_State *L, int idx, lbind_space *sp, const char *fn);
/* The input names of the list at names_idx (n of them) as a Lua-owned
 * array (left on the stack). */
const char **lbind_space_names(lua_State *L, int names_idx, int n);
/* s:inputs() */
int lbind_scenario_inputs(lua_State *L);

#endif
