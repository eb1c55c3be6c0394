/*
 * lplottunnel.c - uq.plot.tunnel: the mean of a series over time inside
 * bands, mean +- k std for each k of sigmas or between pairs of quantiles,
 * and the mean and bands of a second result (compare) as dashed lines on
 * top, over white halos that keep them visible on the bands. The heading
 * names where both come from; t runs over the output times, no further.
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

/* Start element *n of the plot command (after a separator from the
 * previous one): its data source. */
static void element(FILE *gp, const figure *f, int *n)
{
    if ((*n)++)
        fputs(", \\\n  ", gp);
    lbind_gnuplot_data(gp, f);
}

/* Write `title "<a><b>"` for a plot element, or notitle when a is NULL. */
static void element_title(FILE *gp, const char *a, const char *b)
{
    if (!a) {
        fputs(" notitle", gp);
        return;
    }
    char text[160];
    snprintf(text, sizeof text, "%s%s", a, b);
    fputs(" title ", gp);
    lbind_gnuplot_string(gp, text);
    fputs(" noenhanced", gp);
}

/* Write r's band between the columns `using` ("1:lo:hi"), the b-th of nb
 * from the widest (the lightest), named name + what. */
static void result_band(FILE *gp, const figure *f, int *n, const char *using, int b, int nb,
                        const char *name, const char *what)
{
    element(gp, f, n);
    fprintf(gp, " using %s with filledcurves fs transparent solid %.2f noborder lc rgb '%s'",
            using, 0.12 + 0.18 * b / (nb > 1 ? nb - 1 : 1), COLOR_RESULT);
    element_title(gp, name, what);
}

/* Write a line at column expression `using`: r's solid, or compare's
 * dashed (pattern `dashes`, wide enough to show over r's bands); named
 * name + what (name NULL: no title). With halo, the white line a file
 * draws beneath a line of compare instead, which keeps it visible on the
 * darkest band (the terminal, which draws in characters, draws none). */
static void line(FILE *gp, const figure *f, int *n, const char *using, const char *dashes,
                 int halo, const char *name, const char *what)
{
    if (halo && !f->file)
        return;
    element(gp, f, n);
    if (halo)
        fprintf(gp, " using %s with lines lw 5 lc rgb 'white' notitle", using);
    else if (!dashes)
        fprintf(gp, " using %s with lines lw 2 lc rgb '%s'", using, COLOR_RESULT);
    else
        fprintf(gp, " using %s with lines dt %s lw 2.5 lc rgb '%s'", using, dashes,
                COLOR_COMPARE);
    if (!halo)
        element_title(gp, name, what);
}

/* The dash pattern of compare's band lines, by band (cycled), and its mean's. */
static const char *band_dashes(int b)
{
    static const char *const dashes[] = { "(2,3)", "(12,4,2,4)", "(12,4,2,4,2,4)" };
    return dashes[b % 3];
}
#define MEAN_DASHES "(10,6)"

/* Write the heading and axes of a tunnel of output name of r: def, or the
 * caller's title, over the provenance of r and c; t over the output times. */
static void tunnel_axes(FILE *gp, const figure *f, const mq_result *r, const mq_result *c,
                        const char *name, const char *def)
{
    char prov[PROVENANCE_LEN], text[256];
    lbind_plot_provenance(prov, sizeof prov, r, c);
    lbind_gnuplot_title(gp, f, def, prov);
    lbind_gnuplot_xlabel(gp, name);
    const mq_study *s = mq_result_study(r);
    lbind_gnuplot_xrange(gp, mq_study_time(s, 0), mq_study_time(s, mq_study_times(s) - 1));
    lbind_plot_label(text, sizeof text, r, name, 1);
    lbind_gnuplot_ylabel(gp, f, text, 0);
}

/* Write compare's lines mean +- k std for the ns k of sigmas (its columns
 * 4 and 5), named ck, or their halos. */
static void sigma_lines(FILE *gp, const figure *f, int *n, int ns, const double *sigmas,
                        const char *ck, int halo)
{
    for (int k = 0; k < ns; k++)
        for (int side = 0; side < 2; side++) {
            char using[64], text[32];
            snprintf(using, sizeof using, "1:($4%c%.17g*$5)", side ? '-' : '+', sigmas[k]);
            snprintf(text, sizeof text, " ±%gσ", sigmas[k]);
            line(gp, f, n, using, band_dashes(k), halo, side ? NULL : ck, text);
        }
}

/* Write compare's nq quantile lines (its columns after its mean, the
 * third), named ck, or their halos. */
static void quantile_lines(FILE *gp, const figure *f, int *n, int nq, const double *q,
                           const char *ck, int halo)
{
    for (int m = 0; m < nq; m++) {
        char using[32], text[32];
        snprintf(using, sizeof using, "1:%d", 4 + nq + m);
        snprintf(text, sizeof text, " q%g", q[m]);
        line(gp, f, n, using, band_dashes(m < nq - 1 - m ? m : nq - 1 - m), halo, ck, text);
    }
}

/* The tunnel of uq.plot.tunnel in quantiles: r's bands between q[b] and
 * q[nq - 1 - b], its mean, compare's quantiles and mean dashed on top. */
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
    const char *rk = lbind_plot_method(r), *ck = c ? lbind_plot_compare_name(r, c) : NULL;
    FILE *gp = lbind_gnuplot_start(L, f, csv);
    char text[256], sym[128], using[64];
    lbind_plot_label(sym, sizeof sym, r, name, 0);
    snprintf(text, sizeof text, "%s: mean and quantiles", sym);
    tunnel_axes(gp, f, r, c, name, text);
    fputs("plot ", gp);
    int n = 0;
    for (int b = 0; b < nq / 2; b++) {
        snprintf(using, sizeof using, "1:%d:%d", 3 + b, 3 + nq - 1 - b);
        snprintf(text, sizeof text, " %g..%g", q[b], q[nq - 1 - b]);
        result_band(gp, f, &n, using, b, nq / 2, rk, text);
    }
    if (c)
        quantile_lines(gp, f, &n, nq, q, ck, 1);
    if (nq % 2) {
        snprintf(using, sizeof using, "1:%d", 3 + nq / 2);
        snprintf(text, sizeof text, " q%g", q[nq / 2]);
        line(gp, f, &n, using, NULL, 0, rk, text);
    }
    line(gp, f, &n, "1:2", NULL, 0, rk, " mean");
    if (c) {
        snprintf(using, sizeof using, "1:%d", 3 + nq);
        line(gp, f, &n, using, MEAN_DASHES, 0, ck, " mean");
        quantile_lines(gp, f, &n, nq, q, ck, 0);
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
    const char *rk = lbind_plot_method(r), *ck = c ? lbind_plot_compare_name(r, c) : NULL;
    FILE *gp = lbind_gnuplot_start(L, &f, csv);
    char text[256], sym[128], using[128];
    lbind_plot_label(sym, sizeof sym, r, name, 0);
    size_t at = (size_t)snprintf(text, sizeof text, "%s: mean", sym);
    for (int k = 0; k < ns && at < sizeof text; k++)
        at += (size_t)snprintf(text + at, sizeof text - at, "%s ±%gσ", k ? "," : "", sigmas[k]);
    tunnel_axes(gp, &f, r, c, name, text);
    fputs("plot ", gp);
    int n = 0;
    for (int k = 0; k < ns; k++) {
        int wider = 0; /* the widest band is the lightest */
        for (int i = 0; i < ns; i++)
            wider += sigmas[i] > sigmas[k];
        snprintf(using, sizeof using, "1:($2-%.17g*$3):($2+%.17g*$3)", sigmas[k], sigmas[k]);
        snprintf(text, sizeof text, " ±%gσ", sigmas[k]);
        result_band(gp, &f, &n, using, wider, ns, rk, text);
    }
    if (c)
        sigma_lines(gp, &f, &n, ns, sigmas, ck, 1);
    line(gp, &f, &n, "1:2", NULL, 0, rk, " mean");
    if (c) {
        line(gp, &f, &n, "1:4", MEAN_DASHES, 0, ck, " mean");
        sigma_lines(gp, &f, &n, ns, sigmas, ck, 0);
    }
    fputc('\n', gp);
    return lbind_gnuplot_finish(L, &f, gp);
}
