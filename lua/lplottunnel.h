/*
 * lplottunnel.h - uq.plot.tunnel (private to lua/).
 */
#ifndef LPLOTTUNNEL_H
#define LPLOTTUNNEL_H

#include <lua.h>

#include "loptions.h"

/* The options of uq.plot.tunnel. */
extern const lbind_options lbind_tunnel_options;

/* uq.plot.tunnel{ result=, output=, sigmas={1, 3} or quantiles={...},
 * compare=, file=, csv=, title= } -> file, csv: the mean of a series over
 * time in bands of mean +- k std for each k of sigmas, or between the
 * quantiles q and 1 - q (the sorted list's ends, pairwise inwards; a
 * middle one left over is a line); compare's as dashed lines on top. */
int lbind_plot_tunnel(lua_State *L);

#endif
