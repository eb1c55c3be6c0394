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
/* The number of inputs of the copula the random input at idx (or its
 * base, for a derived one) is in; 0 when it is in none. */
int lbind_copula_size(lua_State *L, int idx);
/* Push the correlations of the random input at idx with the other inputs
 * of its copula, { name = r } (an unnamed one by its place in the list
 * given to uq.correlate, [k] = r; negated for a derived input of negative
 * scale, whose normal score is its base's negated), or nil outside one. */
void lbind_push_correlation(lua_State *L, int idx);
/* Set uq.correlate in the module table on top. */
void lbind_copula_functions(lua_State *L);

#endif
