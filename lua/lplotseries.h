/*
 * lplotseries.h - uq.plot.moments and uq.plot.sobol (private to lua/).
 */
#ifndef LPLOTSERIES_H
#define LPLOTSERIES_H

#include <lua.h>

#include "loptions.h"

/* The options of uq.plot.moments and uq.plot.sobol. */
extern const lbind_options lbind_moments_options;
extern const lbind_options lbind_plot_sobol_options;

/* uq.plot.moments{ result=, outputs={...}, file=, csv=, title= } -> file,
 * csv: the mean (top panel) and std (bottom) of several series over time. */
int lbind_plot_moments(lua_State *L);
/* uq.plot.sobol{ result=, output=, index="first", file=, csv=, title= }
 * -> file, csv: the first-order or total Sobol indices of a series over
 * time, one band per input, stacked (PCE results only). */
int lbind_plot_sobol(lua_State *L);

#endif
