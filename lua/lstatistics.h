/*
 * lstatistics.h - the statistics of a result's outputs (private to lua/):
 * r:mean, r:var, r:std, r:min, r:max, r:quantile, r:probability, r:pdf and
 * r:sample.
 */
#ifndef LSTATISTICS_H
#define LSTATISTICS_H

#include <lua.h>

#include "loptions.h"

/* The options of r:mean, r:var and r:std (in this order), r:quantile,
 * r:probability and r:pdf. */
extern const lbind_options lbind_moment_options[3];
extern const lbind_options lbind_quantile_options;
extern const lbind_options lbind_probability_options;
extern const lbind_options lbind_pdf_options;

/* Add the statistics' methods to results (their metatable made first). */
void lbind_statistics_methods(lua_State *L);

#endif
