/*
 * lcopula.h - dependent inputs (private to lua/): uq.correlate, and the
 * copulas of the inputs a stochastic space holds.
 */
#ifndef LCOPULA_H
#define LCOPULA_H

#include <lua.h>

#include "mavuq/uq.h"

/* Give the builder b the copula of the base input at idx when it is in
 * one not given yet (a key of the table at `given`, which records it);
 * fn names the call in errors. */
void lbind_copula_add(lua_State *L, int idx, mq_space_builder *b, int given, const char *fn);
/* Set uq.correlate in the module table on top, and add to the random
 * input's metatable (made before) the field correlation and the copula in
 * its text. */
void lbind_copula_functions(lua_State *L);

#endif
