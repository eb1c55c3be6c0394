/*
 * lplottunnel.c - uq.plot.tunnel: the mean of a series over time inside
 * bands, mean +- k std for each k of sigmas or between pairs of quantiles,
 * and the mean and bands of a second result (compare) as lines on top.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "lplotfigure.h"
#include "lplottunnel.h"
#include "lutil.h"

enum { MAX_SIGMAS = 8 };

static const lbind_option tunnel_options[] = {
    LBIND_PLOT_RESULT,
    { .name = "output", .kind = OPT_STRING, .flags = OPT_REQUIRED,
      .doc = "the series drawn over time" },
    { .name = "sigmas", .kind = OPT_NUMBERS, .def = "{1, 3}", .min = 0, .max = HUGE_VAL,
      .flags = OPT_MIN_OPEN, .most = MAX_SIGMAS, .doc = "the bands mean +- k std, a k each" },
    { .name = "quantiles", .kind = OPT_NUMBERS, .min = 0, .max = 1,
      .flags = OPT_MIN_OPEN | OPT_MAX_OPEN, .most = MAX_SIGMAS,
      .doc = "bands between quantiles instead, the sorted list's ends pairwise inwards" },
    { .name = "compare", .kind = OPT_OBJECT, .type = RESULT_T,
      .doc = "a second result over the same times, its mean and bands as lines on top" },
    LBIND_PLOT_FILES,
};
enum { T_RESULT, T_OUTPUT, T_SIGMAS, T_QUANTILES, T_COMPARE };
const lbind_options lbind_tunnel_options = {
    "uq.plot.tunnel", "uq.plot.tunnel{...}",
    "mean +- k sigma (or quantile bands) of a series over time, another result's on top",
    tunnel_options, LBIND_COUNT(tunnel_options)
};

/* The numbers of the array at idx (at most MAX_SIGMAS) into v, sorted;
 * returns how many. */
static int sorted_numbers(lua_State *L, int idx, double *v)
{
    int n = (int)luaL_len(L, idx);
    for (int k = 0; k < n; k++) {
        lua_geti(L, idx, k + 1);
        double x = lua_tonumber(L, -1);
        lua_pop(L, 1);
        int at = k; /* insertion in increasing order */
        while (at > 0 && v[at - 1] > x) {
            v[at] = v[at - 1];
            at--;
        }
        v[at] = x;
    }
    return n;
}

/* The nq quantiles q of series j of r at each of its nt times (nt x nq);
 * pushed as a userdata, freed with the stack. */
static double *band_of(lua_State *L, const figure *f, mq_result *r, int j, int nq,
                       const double *q)
{
    int nt = mq_study_times(mq_result_study(r));
    double *v = lua_newuserdatauv(L, sizeof(double) * (size_t)nt * (size_t)nq, 0);
    mq_error err;
    if (mq_result_quantiles(r, j * nt, nt, nq, q, 0, v, &err) != MQ_OK)
        luaL_error(L, "%s: %s", f->fn, err.msg);
    return v;
}

/* The tunnel of uq.plot.tunnel in quantiles: r's bands between q[b] and
 * q[nq - 1 - b], its mean, compare's quantiles and mean dashed. */
static int quantile_tunnel(lua_State *L, figure *f, mq_result *r, mq_result *c,
                           const char *name, int j, int jc, int nq, const double *q)
{
    int nt = mq_study_times(mq_result_study(r));
    double *band = band_of(L, f, r, j, nq, q), *cband = c ? band_of(L, f, c, jc, nq, q) : NULL;
    FILE *csv = lbind_gnuplot_open_csv(L, f);
    fprintf(csv, "t,%s_mean", name);
    for (int m = 0; m < nq; m++)
        fprintf(csv, ",%s_q%g", name, q[m]);
    if (c) {
        fputs(",compare_mean", csv);
        for (int m = 0; m < nq; m++)
            fprintf(csv, ",compare_q%g", q[m]);
    }
    fputc('\n', csv);
    for (int k = 0; k < nt; k++) {
        double mean, sd;
        lbind_plot_mean_std(L, f, csv, r, j * nt + k, &mean, &sd);
        fprintf(csv, "%.10g,%.17g", mq_study_time(mq_result_study(r), k), mean);
        for (int m = 0; m < nq; m++)
            fprintf(csv, ",%.17g", band[(size_t)k * nq + m]);
        if (c) {
            lbind_plot_mean_std(L, f, csv, c, jc * nt + k, &mean, &sd);
            fprintf(csv, ",%.17g", mean);
            for (int m = 0; m < nq; m++)
                fprintf(csv, ",%.17g", cband[(size_t)k * nq + m]);
        }
        fputc('\n', csv);
    }
    const char *rk = lbind_plot_kind(r);
    const char *ck = !c ? NULL
                     : strcmp(lbind_plot_kind(c), lbind_plot_kind(r)) == 0 ? "compare"
                     : lbind_plot_kind(c);
    FILE *gp = lbind_gnuplot_start(L, f, csv);
    char text[256], sym[128];
    lbind_plot_label(sym, sizeof sym, r, name, 0);
    snprintf(text, sizeof text, "%s: %s, quantiles", sym, rk);
    lbind_gnuplot_title(gp, f, text);
    lbind_gnuplot_xlabel(gp, name);
    lbind_plot_label(text, sizeof text, r, name, 1);
    lbind_gnuplot_ylabel(gp, f, text, 0);
    fputs("plot ", gp);
    for (int b = 0; b < nq / 2; b++) {
        lbind_gnuplot_data(gp, f);
        fprintf(gp, " using 1:%d:%d with filledcurves fs transparent solid %.2f noborder "
                    "lc rgb '%s' title '%s %g..%g' noenhanced, \\\n  ", 3 + b, 3 + nq - 1 - b,
                0.12 + 0.18 * b / (nq / 2 > 1 ? nq / 2 - 1 : 1), COLOR_RESULT, rk, q[b],
                q[nq - 1 - b]);
    }
    if (nq % 2) {
        lbind_gnuplot_data(gp, f);
        fprintf(gp, " using 1:%d with lines lw 1.5 lc rgb '%s' title '%s q%g' noenhanced, "
                    "\\\n  ", 3 + nq / 2, COLOR_RESULT, rk, q[nq / 2]);
    }
    lbind_gnuplot_data(gp, f);
    fprintf(gp, " using 1:2 with lines lw 2 lc rgb '%s' title '%s mean' noenhanced",
            COLOR_RESULT, rk);
    for (int m = 0; c && m <= nq; m++) {
        fputs(", \\\n  ", gp);
        lbind_gnuplot_data(gp, f);
        if (m == 0)
            fprintf(gp, " using 1:%d with lines dt 2 lw 2 lc rgb '%s' title '%s mean' "
                        "noenhanced", 3 + nq, COLOR_COMPARE, ck);
        else
            fprintf(gp, " using 1:%d with lines dt 3 lw 1.5 lc rgb '%s' title '%s q%g' "
                        "noenhanced", 3 + nq + m, COLOR_COMPARE, ck, q[m - 1]);
    }
    fputc('\n', gp);
    return lbind_gnuplot_finish(L, f, gp);
}

int lbind_plot_tunnel(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.tunnel", "{ options }");
    figure f;
    lbind_plot_begin(L, &f, &lbind_tunnel_options);
    mq_result *r = lbind_plot_result(L, &f, f.opt + T_RESULT, "result");
    mq_result *c = lbind_plot_result(L, &f, f.opt + T_COMPARE, "compare");
    const char *name = lua_tostring(L, f.opt + T_OUTPUT);
    int j = lbind_plot_series(L, &f, r, f.opt + T_OUTPUT, "output"), jc = 0;
    int nt = mq_study_times(mq_result_study(r));
    if (c) {
        jc = lbind_plot_series(L, &f, c, f.opt + T_OUTPUT, "compare");
        int ok = mq_study_times(mq_result_study(c)) == nt;
        for (int k = 0; ok && k < nt; k++)
            ok = fabs(mq_study_time(mq_result_study(c), k) -
                      mq_study_time(mq_result_study(r), k)) <=
                 1e-9 * (1 + fabs(mq_study_time(mq_result_study(r), k)));
        if (!ok) {
            const mq_study *a = mq_result_study(r), *b = mq_result_study(c);
            char msg[160];
            snprintf(msg, sizeof msg, "(%d from %g to %g), got %d from %g to %g", nt,
                     mq_study_time(a, 0), mq_study_time(a, nt - 1), mq_study_times(b),
                     mq_study_time(b, 0), mq_study_time(b, mq_study_times(b) - 1));
            luaL_error(L, "%s: compare: expected a result over the output times of result %s",
                       f.fn, msg);
        }
    }
    if (!lua_isnil(L, f.opt + T_QUANTILES)) {
        if (lua_getfield(L, 1, "sigmas") != LUA_TNIL) /* given, not its default */
            luaL_error(L, "%s: sigmas and quantiles: expected one kind of band, got both",
                       f.fn);
        double q[MAX_SIGMAS];
        int nq = sorted_numbers(L, f.opt + T_QUANTILES, q);
        return quantile_tunnel(L, &f, r, c, name, j, jc, nq, q);
    }
    double sigmas[MAX_SIGMAS];
    int ns = (int)luaL_len(L, f.opt + T_SIGMAS);
    for (int k = 0; k < ns; k++) {
        lua_geti(L, f.opt + T_SIGMAS, k + 1);
        sigmas[k] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
    FILE *csv = lbind_gnuplot_open_csv(L, &f);
    fprintf(csv, "t,%s_mean,%s_std%s\n", name, name, c ? ",compare_mean,compare_std" : "");
    for (int k = 0; k < nt; k++) {
        double m, s;
        lbind_plot_mean_std(L, &f, csv, r, j * nt + k, &m, &s);
        fprintf(csv, "%.10g,%.17g,%.17g", mq_study_time(mq_result_study(r), k), m, s);
        if (c) {
            lbind_plot_mean_std(L, &f, csv, c, jc * nt + k, &m, &s);
            fprintf(csv, ",%.17g,%.17g", m, s);
        }
        fputc('\n', csv);
    }
    /* the legend names the results by kind; two of a kind: the second "compare" */
    const char *rk = lbind_plot_kind(r);
    const char *ck = !c ? NULL
                     : strcmp(lbind_plot_kind(c), lbind_plot_kind(r)) == 0 ? "compare"
                     : lbind_plot_kind(c);
    FILE *gp = lbind_gnuplot_start(L, &f, csv);
    char text[256], sym[128];
    lbind_plot_label(sym, sizeof sym, r, name, 0);
    if (c)
        snprintf(text, sizeof text, "%s: %s (%d samples) and %s (%d samples)", sym,
                 lbind_plot_kind(r), mq_study_done(mq_result_study(r)), lbind_plot_kind(c),
                 mq_study_done(mq_result_study(c)));
    else
        snprintf(text, sizeof text, "%s: %s (%d samples)", sym, lbind_plot_kind(r),
                 mq_study_done(mq_result_study(r)));
    lbind_gnuplot_title(gp, &f, text);
    lbind_gnuplot_xlabel(gp, name);
    lbind_plot_label(text, sizeof text, r, name, 1);
    lbind_gnuplot_ylabel(gp, &f, text, 0);
    fputs("plot ", gp);
    for (int k = 0; k < ns; k++) {
        int wider = 0; /* the widest band is the lightest */
        for (int i = 0; i < ns; i++)
            wider += sigmas[i] > sigmas[k];
        lbind_gnuplot_data(gp, &f);
        fprintf(gp, " using 1:($2-%.17g*$3):($2+%.17g*$3) with filledcurves "
                    "fs transparent solid %.2f noborder lc rgb '%s' title '%s ±%gσ' "
                    "noenhanced, \\\n  ", sigmas[k], sigmas[k],
                0.12 + 0.18 * wider / (ns > 1 ? ns - 1 : 1), COLOR_RESULT, rk, sigmas[k]);
    }
    lbind_gnuplot_data(gp, &f);
    fprintf(gp, " using 1:2 with lines lw 2 lc rgb '%s' title '%s mean' noenhanced",
            COLOR_RESULT, rk);
    if (c) {
        fputs(", \\\n  ", gp);
        lbind_gnuplot_data(gp, &f);
        fprintf(gp, " using 1:4 with lines dt 2 lw 2 lc rgb '%s' title '%s mean' noenhanced",
                COLOR_COMPARE, ck);
        for (int k = 0; k < ns; k++)
            for (int side = 0; side < 2; side++) {
                fputs(", \\\n  ", gp);
                lbind_gnuplot_data(gp, &f);
                fprintf(gp, " using 1:($4%c%.17g*$5) with lines dt %d lw 1.5 lc rgb '%s' ",
                        side ? '-' : '+', sigmas[k], 3 + k % 3, COLOR_COMPARE);
                if (side)
                    fputs("notitle", gp);
                else
                    fprintf(gp, "title '%s ±%gσ' noenhanced", ck, sigmas[k]);
            }
    }
    fputc('\n', gp);
    return lbind_gnuplot_finish(L, &f, gp);
}
