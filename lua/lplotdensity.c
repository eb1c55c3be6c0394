/*
 * lplotdensity.c - figures of the distribution of one output (a scalar,
 * or a series at a time t): uq.plot.histogram of its samples, and
 * uq.plot.pdf, its kernel density estimate, a second result's on the same
 * points.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "lplotdensity.h"
#include "lplotfigure.h"
#include "lresult.h"
#include "lutil.h"

enum { MAX_BINS = 10000 };

/* The options of a plot of one output (a scalar, or a series at a time t). */
#define OUTPUT_OPTIONS                                                                   \
    { .name = "output", .kind = OPT_STRING, .flags = OPT_REQUIRED,                       \
      .doc = "the output whose distribution is drawn" },                                 \
    { .name = "t", .kind = OPT_NUMBER, .doc = "the time of a series (the output time nearest it)" }
enum { D_RESULT, D_OUTPUT, D_T, D_OWN };

static const lbind_option histogram_options[] = {
    LBIND_PLOT_RESULT,
    OUTPUT_OPTIONS,
    { .name = "bins", .kind = OPT_INTEGER, .def = "30", .min = 1, .max = MAX_BINS,
      .doc = "the bins, of equal width over the values' range" },
    LBIND_PLOT_FILES,
};
const lbind_options lbind_histogram_options = {
    "uq.plot.histogram", "uq.plot.histogram{...}",
    "the density of one output, from the samples or 20000 surrogate draws", histogram_options,
    LBIND_COUNT(histogram_options)
};

static const lbind_option pdf_options[] = {
    LBIND_PLOT_RESULT,
    OUTPUT_OPTIONS,
    { .name = "compare", .kind = OPT_OBJECT, .type = RESULT_T,
      .doc = "a second result, its density on the same points dashed" },
    LBIND_PLOT_FILES,
};
const lbind_options lbind_plot_pdf_options = {
    "uq.plot.pdf", "uq.plot.pdf{...}", "the kernel density of one output, another result's on top",
    pdf_options, LBIND_COUNT(pdf_options)
};

/* The output time nearest the option t, for a series (an error without
 * one, or outside the record); 0 for a scalar. */
static double time_of(lua_State *L, const figure *f, mq_result *r, const char *name, int series)
{
    double t = 0;
    if (!lua_isnil(L, f->opt + D_T) && series) {
        int k;
        mq_error err;
        if (mq_study_time_index(mq_result_study(r), lua_tonumber(L, f->opt + D_T), &k, &err) !=
            MQ_OK)
            luaL_error(L, "%s: %s", f->fn, err.msg);
        t = mq_study_time(mq_result_study(r), k);
    } else if (series) {
        luaL_error(L, "%s: t: '%s' is a series: expected a time t, got nil", f->fn, name);
    }
    return t;
}

/* " at t = <t> s" for a series into buf, "" for a scalar. */
static void time_label(mq_result *r, int series, double t, char *buf, size_t len)
{
    char time[32];
    buf[0] = '\0';
    mq_study_format_time(mq_result_study(r), t, time, sizeof time);
    if (series)
        snprintf(buf, len, " at t = %s s", time);
}

int lbind_plot_histogram(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.histogram", "{ options }");
    figure f;
    lbind_plot_begin(L, &f, &lbind_histogram_options);
    mq_result *r = lbind_plot_result(L, &f, f.opt + D_RESULT, "result");
    lbind_need_samples(L, r, f.fn);
    int ridx = f.opt + D_RESULT, oidx = f.opt + D_OUTPUT, series;
    const char *name = lua_tostring(L, oidx);
    lbind_plot_output(L, &f, r, oidx, "output", &series);
    double t = time_of(L, &f, r, name, series);
    int bins = (int)lua_tointeger(L, f.opt + D_OWN);
    lua_getfield(L, ridx, "sample");
    lua_pushvalue(L, ridx);
    lua_pushvalue(L, oidx);
    if (series)
        lua_pushnumber(L, t);
    lua_call(L, 2 + series, 1);
    int n = (int)luaL_len(L, -1);
    if (n < 1)
        luaL_error(L, "%s: result: no done sample of '%s'", f.fn, name);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)n, 0);
    int *count = lua_newuserdatauv(L, sizeof(int) * (size_t)bins, 0);
    for (int i = 0; i < n; i++) {
        lua_rawgeti(L, -3, i + 1);
        y[i] = lua_tonumber(L, -1);
        lua_pop(L, 1);
        if (!isfinite(y[i]))
            luaL_error(L, "%s: output: sample %d of '%s' is not a finite number", f.fn, i + 1,
                       name);
        lo = fmin(lo, y[i]);
        hi = fmax(hi, y[i]);
    }
    if (!(hi > lo)) { /* every sample equal: one bin around it */
        lo -= 0.5;
        hi += 0.5;
    }
    double w = (hi - lo) / bins;
    memset(count, 0, sizeof(int) * (size_t)bins);
    for (int i = 0; i < n; i++) {
        int b = (int)((y[i] - lo) / w);
        count[b < 0 ? 0 : b < bins ? b : bins - 1]++;
    }
    FILE *csv = lbind_gnuplot_open_csv(L, &f);
    fputs("bin_center,density\n", csv);
    for (int b = 0; b < bins; b++)
        fprintf(csv, "%.17g,%.17g\n", lo + (b + 0.5) * w, count[b] / (n * w));
    FILE *gp = lbind_gnuplot_start(L, &f, csv);
    char text[256], sym[128], at[64], prov[PROVENANCE_LEN];
    lbind_plot_label(sym, sizeof sym, r, name, 0);
    time_label(r, series, t, at, sizeof at);
    snprintf(text, sizeof text, "%s%s: histogram of %d %s", sym, at, n,
             mq_result_surrogate(r) ? "surrogate draws" : "samples");
    lbind_plot_provenance(prov, sizeof prov, r, NULL);
    lbind_gnuplot_title(gp, &f, text, prov);
    lbind_plot_label(text, sizeof text, r, name, 1);
    lbind_gnuplot_set(gp, "xlabel", text);
    const char *unit = lbind_plot_unit(r, name);
    snprintf(text, sizeof text, "density%s%s%s", unit ? " [1/" : "", unit ? unit : "",
             unit ? "]" : "");
    lbind_gnuplot_ylabel(gp, &f, text, 0);
    fprintf(gp, "set xrange [%.17g:%.17g]\nset yrange [0:*]\nset boxwidth %.17g absolute\n"
                "plot ", lo, hi, w);
    lbind_gnuplot_data(gp, &f);
    fprintf(gp, " using 1:2 with boxes lc rgb '%s' fs solid 0.5 border title '%s %s' "
                "noenhanced\n",
            COLOR_RESULT, lbind_plot_method(r),
            mq_result_surrogate(r) ? "surrogate draws" : "samples");
    return lbind_gnuplot_finish(L, &f, gp);
}

/* The kernel density estimate of output `name` (at time t for a series)
 * of the result at ridx by r:pdf, at `points` points or at the array
 * at_idx (0: none); pushes its table. */
static void push_pdf(lua_State *L, int ridx, const char *name, int series, double t, int at_idx)
{
    lua_getfield(L, ridx, "pdf");
    lua_pushvalue(L, ridx);
    lua_pushstring(L, name);
    if (series)
        lua_pushnumber(L, t);
    lua_createtable(L, 0, 1);
    if (at_idx) {
        lua_pushvalue(L, at_idx);
        lua_setfield(L, -2, "at");
    }
    lua_call(L, 3 + series, 1);
}

int lbind_plot_pdf(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.pdf", "{ options }");
    figure f;
    lbind_plot_begin(L, &f, &lbind_plot_pdf_options);
    mq_result *r = lbind_plot_result(L, &f, f.opt + D_RESULT, "result");
    lbind_need_samples(L, r, f.fn);
    int ridx = f.opt + D_RESULT, cidx = f.opt + D_OWN, oidx = f.opt + D_OUTPUT, series;
    mq_result *c = lbind_plot_result(L, &f, cidx, "compare");
    const char *name = lua_tostring(L, oidx);
    lbind_plot_output(L, &f, r, oidx, "output", &series);
    double t = time_of(L, &f, r, name, series);
    push_pdf(L, ridx, name, series, t, 0);
    int pidx = lua_gettop(L);
    lua_getfield(L, pidx, "x");
    int xidx = lua_gettop(L), m = (int)luaL_len(L, xidx);
    lua_getfield(L, pidx, "density");
    int didx = lua_gettop(L), cd = 0;
    if (c) {
        int cs;
        lbind_plot_output(L, &f, c, oidx, "output", &cs);
        push_pdf(L, cidx, name, cs, t, xidx);
        lua_getfield(L, -1, "density");
        cd = lua_gettop(L);
    }
    FILE *csv = lbind_gnuplot_open_csv(L, &f);
    fprintf(csv, "%s,density%s\n", name, c ? ",compare_density" : "");
    for (int j = 1; j <= m; j++) {
        lua_rawgeti(L, xidx, j);
        lua_rawgeti(L, didx, j);
        fprintf(csv, "%.17g,%.17g", lua_tonumber(L, -2), lua_tonumber(L, -1));
        lua_pop(L, 2);
        if (c) {
            lua_rawgeti(L, cd, j);
            fprintf(csv, ",%.17g", lua_tonumber(L, -1));
            lua_pop(L, 1);
        }
        fputc('\n', csv);
    }
    FILE *gp = lbind_gnuplot_start(L, &f, csv);
    char text[256], sym[128], at[64], prov[PROVENANCE_LEN];
    lbind_plot_label(sym, sizeof sym, r, name, 0);
    time_label(r, series, t, at, sizeof at);
    lua_getfield(L, pidx, "bandwidth");
    snprintf(text, sizeof text, "%s%s: kernel density (h = %.3g)", sym, at, lua_tonumber(L, -1));
    lua_pop(L, 1);
    lbind_plot_provenance(prov, sizeof prov, r, c);
    lbind_gnuplot_title(gp, &f, text, prov);
    lbind_plot_label(text, sizeof text, r, name, 1);
    lbind_gnuplot_set(gp, "xlabel", text);
    const char *unit = lbind_plot_unit(r, name);
    snprintf(text, sizeof text, "density%s%s%s", unit ? " [1/" : "", unit ? unit : "",
             unit ? "]" : "");
    lbind_gnuplot_ylabel(gp, &f, text, 0);
    lua_rawgeti(L, xidx, 1);
    lua_rawgeti(L, xidx, m);
    lbind_gnuplot_xrange(gp, lua_tonumber(L, -2), lua_tonumber(L, -1));
    lua_pop(L, 2);
    fputs("set yrange [0:*]\nplot ", gp);
    lbind_gnuplot_data(gp, &f);
    fputs(" using 1:2 with lines lw 2 lc rgb '" COLOR_RESULT "' title ", gp);
    lbind_gnuplot_string(gp, lbind_plot_method(r));
    fputs(" noenhanced", gp);
    if (c) {
        fputs(", \\\n  ", gp);
        lbind_gnuplot_data(gp, &f);
        fputs(" using 1:3 with lines dt (10,6) lw 2.5 lc rgb '" COLOR_COMPARE "' title ", gp);
        lbind_gnuplot_string(gp, lbind_plot_compare_name(r, c));
        fputs(" noenhanced", gp);
    }
    fputc('\n', gp);
    return lbind_gnuplot_finish(L, &f, gp);
}
