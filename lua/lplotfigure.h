/*
 * lplotfigure.h - the options of a figure of uq.plot (private to lua/):
 * the table every plot function takes, the results and outputs it names,
 * and their names in legends and on axes.
 */
#ifndef LPLOTFIGURE_H
#define LPLOTFIGURE_H

#include <stddef.h>
#include <stdio.h>

#include <lua.h>

#include "lgnuplot.h"
#include "mavuq/uq.h"

/* The colours of the result drawn and of the one it is compared with. */
#define COLOR_RESULT "#1f77b4"
#define COLOR_COMPARE "#d62728"

/* Start figure f of function fn (its messages' name) from the options
 * table, argument 1: refuse a key not in fields (NULL-terminated), read
 * its file (.svg or .png), csv (by default the file's name with .plot.csv)
 * and title. The stack keeps what f points to. */
void lbind_plot_begin(lua_State *L, figure *f, const char *fn, const char *const *fields);
/* Push field `key` of the options (argument 1); its type, or an error
 * naming it when it is neither `type` (`what` in the message) nor nil. */
int lbind_plot_field(lua_State *L, const figure *f, const char *key, int type,
                     const char *what);
/* The string field key (left on the stack), or NULL when absent. */
const char *lbind_plot_string(lua_State *L, const figure *f, const char *key);

/* The result in field key (left on the stack), open and with samples
 * done; NULL when absent and not required, else a raised error. */
mq_result *lbind_plot_result(lua_State *L, const figure *f, const char *key, int required);
/* The output of b named by the string at idx (field `what` in messages):
 * its index among the series (*series 1) or the scalars (*series 0). */
int lbind_plot_output(lua_State *L, const figure *f, const mq_result *b, int idx,
                      const char *what, int *series);
/* The series of b named by the string at idx, or an error for a scalar. */
int lbind_plot_series(lua_State *L, const figure *f, const mq_result *b, int idx,
                      const char *what);

/* The kind of a result in legends: "MC", "PCE", or the surrogate's family. */
const char *lbind_plot_kind(const mq_result *r);
/* The unit of output name of r, or NULL when it has none. */
const char *lbind_plot_unit(const mq_result *r, const char *name);
/* The symbol of output name into buf: r_x for rx, v_y for vy, else the
 * name; with " [unit]" appended when with_unit and it has one. */
void lbind_plot_label(char *buf, size_t size, const mq_result *r, const char *name,
                      int with_unit);

/* Mean and standard deviation of output o of r, for the CSV of f being
 * written to csv (given up on an error). */
void lbind_plot_mean_std(lua_State *L, figure *f, FILE *csv, mq_result *r, int o,
                         double *mean, double *std);

#endif
