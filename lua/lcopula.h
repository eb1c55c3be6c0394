/*
 * lcopula.h - dependent inputs (private to lua/): uq.correlate, and the
 * correlation of the inputs a stochastic space holds.
 */
#ifndef LCOPULA_H
#define LCOPULA_H

#include <lua.h>

/* Whether the random input at idx (its base) is in a copula. */
int lbind_random_correlated(lua_State *L, int idx);
/* The correlation of the d inputs of a space (seen at `seen`: base input
 * -> index from 0) from their copulas, pushed as a d x d userdata and
 * returned; nil pushed and NULL returned when none of them is correlated
 * with another of them. */
double *lbind_push_correlation(lua_State *L, int seen, int d);
/* Set uq.correlate in the module table on top. */
void lbind_copula_functions(lua_State *L);

#endif
