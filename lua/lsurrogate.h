/*
 * lsurrogate.h - the queries of a result's surrogate (private to lua/):
 * r:eval, r:sobol, r:coefficients, r:terms and r:loo.
 */
#ifndef LSURROGATE_H
#define LSURROGATE_H

#include <lua.h>

#include "loptions.h"

/* The options of r:sobol and r:eval. */
extern const lbind_options lbind_sobol_options;
extern const lbind_options lbind_eval_options;

/* Add the surrogate's methods to results (their metatable made first). */
void lbind_surrogate_methods(lua_State *L);

#endif
