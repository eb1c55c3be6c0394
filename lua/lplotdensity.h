/*
 * lplotdensity.h - uq.plot.histogram and uq.plot.pdf (private to lua/).
 */
#ifndef LPLOTDENSITY_H
#define LPLOTDENSITY_H

#include <lua.h>

#include "loptions.h"

/* The options of uq.plot.histogram and uq.plot.pdf. */
extern const lbind_options lbind_histogram_options;
extern const lbind_options lbind_plot_pdf_options;

/* uq.plot.histogram{ result=, output=, t=, bins=30, file=, csv=, title= }
 * -> file, csv: the density of the samples of one output (a scalar, or a
 * series at time t): r:sample's values, the surrogate's draws for a PCE. */
int lbind_plot_histogram(lua_State *L);
/* uq.plot.pdf{ result=, output=, t=, compare=, file=, csv=, title= } ->
 * file, csv: the kernel density estimate of one output (r:pdf: Gaussian
 * kernel, Silverman's bandwidth), compare's on the same points dashed. */
int lbind_plot_pdf(lua_State *L);

#endif
