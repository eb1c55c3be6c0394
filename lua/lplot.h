/* lplot.h - uq.plot: figures of results through gnuplot (private to lua/). */
#ifndef LPLOT_H
#define LPLOT_H

#include <lua.h>

/* Set uq.plot (tunnel, moments, sobol, histogram, pdf) in the module table
 * on top. */
void lbind_plot_functions(lua_State *L);

#endif
