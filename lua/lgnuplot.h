/*
 * lgnuplot.h - a figure of uq.plot drawn by gnuplot (private to lua/): its
 * files (the plot, the CSV of its data) and the gnuplot it pipes a script
 * to. A plot checks its options and computes what it can first, then
 * opens its CSV, writes it, starts gnuplot, writes the script and
 * finishes: while its files are open, only these functions raise, having
 * given the files up.
 */
#ifndef LGNUPLOT_H
#define LGNUPLOT_H

#include <stdio.h>

#include <lua.h>

#include "mavuq/uq.h"

/* What every plot shares: its function name, output, CSV, title and size. */
typedef struct {
    const char *fn;        /* "uq.plot.tunnel", for messages */
    int opt;               /* the stack index of the first of its options' values */
    const char *file;      /* the plot file; NULL draws on the terminal */
    int png;               /* file is a PNG (else an SVG) */
    const char *csv;       /* the data file */
    int temp;              /* csv is a temporary file, removed at the end */
    char temp_path[1024];
    char log_path[1024];   /* gnuplot's standard error, summarised afterwards */
    mq_atomic_file data;   /* csv being written, when it is not temporary */
    mq_atomic_file plot;   /* the plot file gnuplot writes: its temporary file */
    const char *title;     /* NULL: the plot's own */
    int width, height;     /* of the plot file, in pixels */
    void (*sigpipe)(int);  /* SIGPIPE's handler while gnuplot runs */
} figure;

/* Check that gnuplot can run and the plot file be written, then open the
 * CSV (a temporary file when none is named), refusing a CSV that is the
 * plot file under another name; raises naming f->fn. */
FILE *lbind_gnuplot_open_csv(lua_State *L, figure *f);
/* Give up the figure whose CSV is being written to csv, and raise err. */
void lbind_gnuplot_give_up(lua_State *L, figure *f, FILE *csv, const mq_error *err);
/* Close the CSV and start gnuplot with the terminal, output and data
 * settings written; raises (removing a temporary CSV) on failure. */
FILE *lbind_gnuplot_start(lua_State *L, figure *f, FILE *csv);
/* Wait for gnuplot to finish the script and push the plot file (or nil)
 * and the CSV (nil when temporary, then removed): returns 2; raises when
 * gnuplot failed. */
int lbind_gnuplot_finish(lua_State *L, figure *f, FILE *gp);

/* Write s as a gnuplot string (single quotes doubled, control characters
 * as spaces). */
void lbind_gnuplot_string(FILE *gp, const char *s);
/* Write the data source of a plot element: the CSV (while it is being
 * written, its temporary file), past its header. */
void lbind_gnuplot_data(FILE *gp, const figure *f);
/* Write `set <what> '<text>' noenhanced` (a label taken literally). */
void lbind_gnuplot_set(FILE *gp, const char *what, const char *text);
/* Write the x label of series name over time: the output times, or the
 * indices 1..k of a function's array output "y". */
void lbind_gnuplot_xlabel(FILE *gp, const char *name);
/* Write the y label and a left margin of `margin` characters (0: gnuplot's
 * for a file, room for the label on the text terminal, which draws it
 * only horizontally). */
void lbind_gnuplot_ylabel(FILE *gp, const figure *f, const char *text, int margin);
/* Write the heading of a plot as a gnuplot string expression: the
 * caller's title (f->title), else def, over the line provenance that names
 * the results drawn. */
void lbind_gnuplot_heading(FILE *gp, const figure *f, const char *def, const char *provenance);
/* Write the title: the heading of def and provenance. */
void lbind_gnuplot_title(FILE *gp, const figure *f, const char *def, const char *provenance);
/* Write the x range from lo to hi, the ends of the data, when hi > lo
 * (else gnuplot's autoscale, which widens a single point). */
void lbind_gnuplot_xrange(FILE *gp, double lo, double hi);

#endif
