/*
 * lstatistics.h - the statistics of a result's outputs (private to lua/):
 * r:mean, r:var, r:std, r:min, r:max, r:quantile, r:probability, r:pdf and
 * r:sample.
 */
#ifndef LSTATISTICS_H
#define LSTATISTICS_H

#include <lua.h>

/* Add the statistics' methods to results (their metatable made first). */
void lbind_statistics_methods(lua_State *L);

#endif
