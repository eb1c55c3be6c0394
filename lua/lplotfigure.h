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
#include "loptions.h"
#include "lresult.h"
#include "mavuq/uq.h"

/* The colours of the result drawn and of the one it is compared with. */
#define COLOR_RESULT "#1f77b4"
#define COLOR_COMPARE "#d62728"

/* Room for the line naming the results drawn (lbind_plot_provenance). */
enum { PROVENANCE_LEN = 400 };

/* The options every plot takes: the result drawn, first in its schema, and
 * the files and title, last. */
#define LBIND_PLOT_RESULT                                                                    \
    { .name = "result", .kind = OPT_OBJECT, .type = RESULT_T, .flags = OPT_REQUIRED,        \
      .doc = "the result drawn (of s:pce, s:montecarlo, ...), with samples done" }
#define LBIND_PLOT_FILES                                                                     \
    { .name = "file", .kind = OPT_STRING,                                                    \
      .doc = "the plot file, .svg or .png (default: text on the terminal)" },                \
    { .name = "csv", .kind = OPT_STRING,                                                     \
      .doc = "the file of the plotted data (default: the plot file's name with .plot.csv)" }, \
    { .name = "title", .kind = OPT_STRING,                                                   \
      .doc = "the title, above the line naming the results drawn (default: the plot's own)" }, \
    { .name = "size", .kind = OPT_NUMBERS, .def = "{1000, 600}", .min = 100, .max = 10000,   \
      .most = 2, .doc = "the plot file's width and height in pixels" }

/* Start figure f from the options table, argument 1, of the schema s (its
 * result first, LBIND_PLOT_FILES last): read the options (their values
 * from f->opt on), the file (.svg or .png), csv (by default the file's
 * name with .plot.csv), title and size (of a file only). The stack keeps
 * what f points to. */
void lbind_plot_begin(lua_State *L, figure *f, const lbind_options *s);

/* The result at idx (an option's value), open and with samples done; NULL
 * for nil; `what` names the option in messages. */
mq_result *lbind_plot_result(lua_State *L, const figure *f, int idx, const char *what);
/* The output of b named by the string at idx (field `what` in messages):
 * its index among the series (*series 1) or the scalars (*series 0). */
int lbind_plot_output(lua_State *L, const figure *f, const mq_result *b, int idx,
                      const char *what, int *series);
/* The series of b named by the string at idx, or an error for a scalar. */
int lbind_plot_series(lua_State *L, const figure *f, const mq_result *b, int idx,
                      const char *what);

/* The name of a result in legends: "Monte Carlo", or its surrogate
 * method's ("auto", "pce_regression", ...). */
const char *lbind_plot_method(const mq_result *r);
/* The legend's name of c, compared with r: its method's, or "compare"
 * when that is r's too. */
const char *lbind_plot_compare_name(const mq_result *r, const mq_result *c);
/* Where the results drawn come from, into buf (PROVENANCE_LEN): r's
 * method (a surrogate's with its family), its done runs and their design,
 * "auto (PCE), 300 LHS runs", and with c (NULL: none) " vs " c's,
 * "Monte Carlo, 1000 random runs" (after "compare: " when the methods
 * are the same). */
void lbind_plot_provenance(char *buf, size_t size, const mq_result *r, const mq_result *c);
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
