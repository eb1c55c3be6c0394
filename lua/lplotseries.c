/*
 * lplotseries.c - figures of several series over time: uq.plot.moments,
 * the mean and std of outputs in two panels, and uq.plot.sobol, the Sobol
 * indices of each input of a surrogate, stacked.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "lplotfigure.h"
#include "lplotseries.h"
#include "lutil.h"

static const lbind_option moments_options[] = {
    LBIND_PLOT_RESULT,
    { .name = "outputs", .kind = OPT_TABLE, .flags = OPT_REQUIRED,
      .doc = "the names of the series drawn" },
    LBIND_PLOT_FILES,
};
const lbind_options lbind_moments_options = {
    "uq.plot.moments", "uq.plot.moments{...}", "the means and stds of several series over time",
    moments_options, LBIND_COUNT(moments_options)
};

int lbind_plot_moments(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.moments", "{ options }");
    figure f;
    lbind_plot_begin(L, &f, &lbind_moments_options);
    mq_result *r = lbind_plot_result(L, &f, f.opt, "result");
    int tab = f.opt + 1, n = (int)luaL_len(L, tab);
    if (n < 1)
        luaL_error(L, "%s: outputs: expected at least one series name, got an empty table",
                   f.fn);
    int *pick = lua_newuserdatauv(L, sizeof(int) * (size_t)n, 0);
    for (int k = 0; k < n; k++) {
        char what[32];
        snprintf(what, sizeof what, "outputs[%d]", k + 1);
        lua_geti(L, tab, k + 1);
        pick[k] = lbind_plot_series(L, &f, r, -1, what);
        lua_pop(L, 1);
    }
    const mq_study *s = mq_result_study(r);
    int nt = mq_study_times(s);
    FILE *csv = lbind_gnuplot_open_csv(L, &f);
    fputs("t", csv);
    for (int k = 0; k < n; k++)
        fprintf(csv, ",%s_mean,%s_std", mq_study_series_name(s, pick[k]),
                mq_study_series_name(s, pick[k]));
    fputc('\n', csv);
    for (int i = 0; i < nt; i++) {
        fprintf(csv, "%.10g", mq_study_time(s, i));
        for (int k = 0; k < n; k++) {
            double m, sd;
            lbind_plot_mean_std(L, &f, csv, r, pick[k] * nt + i, &m, &sd);
            fprintf(csv, ",%.17g,%.17g", m, sd);
        }
        fputc('\n', csv);
    }
    /* one unit for all: on the axes; else each output's in the legend */
    const char *unit = lbind_plot_unit(r, mq_study_series_name(s, pick[0]));
    int same = 1;
    for (int k = 1; k < n; k++) {
        const char *u = lbind_plot_unit(r, mq_study_series_name(s, pick[k]));
        same = same && (u == unit || (u && unit && strcmp(u, unit) == 0));
    }
    FILE *gp = lbind_gnuplot_start(L, &f, csv);
    char text[256], prov[PROVENANCE_LEN];
    lbind_plot_provenance(prov, sizeof prov, r, NULL);
    fputs("set multiplot layout 2,1 title ", gp);
    lbind_gnuplot_heading(gp, &f, "mean and standard deviation", prov);
    fputs(" noenhanced\n", gp);
    lbind_gnuplot_xlabel(gp, mq_study_series_name(s, pick[0]));
    lbind_gnuplot_xrange(gp, mq_study_time(s, 0), mq_study_time(s, nt - 1));
    for (int panel = 0, margin = 0; panel < 2; panel++) {
        snprintf(text, sizeof text, "%s%s%s%s", panel ? "std" : "mean", same && unit ? " [" : "",
                 same && unit ? unit : "", same && unit ? "]" : "");
        if (panel == 0) /* both panels aligned, whatever their tick labels */
            margin = f.file ? 12 : (int)strlen(text) + 12;
        lbind_gnuplot_ylabel(gp, &f, text, margin);
        fputs("plot ", gp);
        for (int k = 0; k < n; k++) {
            lbind_plot_label(text, sizeof text, r, mq_study_series_name(s, pick[k]), !same);
            lbind_gnuplot_data(gp, &f);
            fprintf(gp, " using 1:%d with lines lw 2 lt %d title ", 2 + 2 * k + panel, k + 1);
            lbind_gnuplot_string(gp, text);
            fputs(k + 1 < n ? " noenhanced, \\\n  " : " noenhanced\n", gp);
        }
    }
    fputs("unset multiplot\n", gp);
    return lbind_gnuplot_finish(L, &f, gp);
}

/* Write s as one CSV field (quoted when it holds a comma, quote or line
 * break). */
static void put_csv_field(FILE *csv, const char *s)
{
    if (!s[strcspn(s, ",\"\r\n")]) {
        fputs(s, csv);
        return;
    }
    fputc('"', csv);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', csv);
        fputc(*s, csv);
    }
    fputc('"', csv);
}

static const lbind_option sobol_options[] = {
    LBIND_PLOT_RESULT,
    { .name = "output", .kind = OPT_STRING, .flags = OPT_REQUIRED,
      .doc = "the series whose indices are drawn" },
    { .name = "index", .kind = OPT_CHOICE, .def = "first",
      .choices = (const char *const[]){ "first", "total", NULL },
      .doc = "first-order or total indices" },
    LBIND_PLOT_FILES,
};
enum { S_RESULT, S_OUTPUT, S_INDEX };
const lbind_options lbind_plot_sobol_options = {
    "uq.plot.sobol", "uq.plot.sobol{...}",
    "a surrogate's Sobol indices of a series over time, stacked", sobol_options,
    LBIND_COUNT(sobol_options)
};

int lbind_plot_sobol(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.sobol", "{ options }");
    figure f;
    lbind_plot_begin(L, &f, &lbind_plot_sobol_options);
    mq_result *r = lbind_plot_result(L, &f, f.opt + S_RESULT, "result");
    if (!mq_result_surrogate(r))
        luaL_error(L, "%s: result: expected a PCE result or another surrogate (Sobol indices "
                      "come from it), got a Monte Carlo result", f.fn);
    const char *name = lua_tostring(L, f.opt + S_OUTPUT);
    int j = lbind_plot_series(L, &f, r, f.opt + S_OUTPUT, "output");
    int total = lua_tointeger(L, f.opt + S_INDEX) == 1;
    const mq_space *sp = mq_study_space(mq_result_study(r));
    int d = mq_space_dim(sp), nt = mq_study_times(mq_result_study(r));
    double *S = lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)d, 0), *ST = S + d;
    FILE *csv = lbind_gnuplot_open_csv(L, &f);
    fputs("t", csv);
    for (int k = 0; k < d; k++) {
        fputc(',', csv);
        put_csv_field(csv, mq_space_name(sp, k));
    }
    fputc('\n', csv);
    double top = 1;
    for (int i = 0; i < nt; i++) {
        mq_error err;
        if (mq_surrogate_sobol(mq_result_surrogate(r), j * nt + i, S, ST, &err) != MQ_OK)
            lbind_gnuplot_give_up(L, &f, csv, &err);
        fprintf(csv, "%.10g", mq_study_time(mq_result_study(r), i));
        double sum = 0;
        for (int k = 0; k < d; k++) {
            fprintf(csv, ",%.17g", total ? ST[k] : S[k]);
            sum += total ? ST[k] : S[k];
        }
        top = fmax(top, sum);
        fputc('\n', csv);
    }
    FILE *gp = lbind_gnuplot_start(L, &f, csv);
    char text[256], sym[128], prov[PROVENANCE_LEN];
    lbind_plot_label(sym, sizeof sym, r, name, 0);
    snprintf(text, sizeof text, "%s: %s Sobol indices, stacked", sym,
             total ? "total" : "first-order");
    lbind_plot_provenance(prov, sizeof prov, r, NULL);
    lbind_gnuplot_title(gp, &f, text, prov);
    lbind_gnuplot_xlabel(gp, name);
    lbind_gnuplot_xrange(gp, mq_study_time(mq_result_study(r), 0),
                         mq_study_time(mq_result_study(r), nt - 1));
    lbind_gnuplot_ylabel(gp, &f, "Sobol index", 0);
    fprintf(gp, "set yrange [0:%.17g]\nplot ", top);
    for (int k = 0; k < d; k++) {
        lbind_gnuplot_data(gp, &f);
        fprintf(gp, " using 1:(sum [i=2:%d] column(i)):(sum [i=2:%d] column(i)) with "
                    "filledcurves fs solid 0.85 noborder lt %d title ", k + 1, k + 2, k + 1);
        lbind_gnuplot_string(gp, mq_space_name(sp, k));
        fputs(k + 1 < d ? " noenhanced, \\\n  " : " noenhanced\n", gp);
    }
    return lbind_gnuplot_finish(L, &f, gp);
}
