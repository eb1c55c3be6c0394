/*
 * lplotfigure.c - what every figure of uq.plot reads from its one table of
 * options (by its schema): the plot file (.svg or .png; none draws on the
 * terminal), the CSV, the title and the size;
 * the results it draws and their outputs; and how a legend, a title or an
 * axis names them: a result's method, where it comes from (its runs and
 * their design), an output's symbol and unit.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include <lauxlib.h>

#include "lplotfigure.h"
#include "lutil.h"

void lbind_plot_begin(lua_State *L, figure *f, const lbind_options *s)
{
    memset(f, 0, sizeof *f);
    f->fn = s->fn;
    if (!lua_istable(L, 1))
        luaL_error(L, "%s: expected a table of options { result = ..., ... }, got %s", f->fn,
                   luaL_typename(L, 1));
    lua_settop(L, 1);
    f->opt = lbind_options_read(L, 1, s);
    int files = f->opt + s->n - 4; /* file, csv, title, size */
    if ((f->file = lua_tostring(L, files))) {
        const char *ext = strrchr(f->file, '.');
        if (ext && strchr(ext, '/'))
            ext = NULL;
        if (!ext || (strcasecmp(ext, ".svg") != 0 && strcasecmp(ext, ".png") != 0))
            luaL_error(L, "%s: file: expected a name ending in .svg or .png, got '%s'", f->fn,
                       f->file);
        f->png = strcasecmp(ext, ".png") == 0;
    }
    if (!lua_isnil(L, files + 1))
        lbind_path(L, files + 1, f->fn, "csv");
    if (!(f->csv = lua_tostring(L, files + 1)) && f->file) {
        lua_pushlstring(L, f->file, (size_t)(strrchr(f->file, '.') - f->file));
        lua_pushliteral(L, ".plot.csv"); /* not the name of a CSV the user writes */
        lua_concat(L, 2);
        f->csv = lua_tostring(L, -1);
    }
    f->title = lua_tostring(L, files + 2);
    int given = lua_getfield(L, 1, "size") != LUA_TNIL;
    lua_pop(L, 1);
    if (given && !f->file)
        luaL_error(L, "%s: size: expected a plot file to size (file = ...), got none (the "
                      "terminal draws 100 x 30 characters)", f->fn);
    if (luaL_len(L, files + 3) != 2)
        luaL_error(L, "%s: size: expected { width, height } in pixels, got 1 number", f->fn);
    lua_geti(L, files + 3, 1);
    lua_geti(L, files + 3, 2);
    f->width = (int)lround(lua_tonumber(L, -2));
    f->height = (int)lround(lua_tonumber(L, -1));
    lua_pop(L, 2);
}

mq_result *lbind_plot_result(lua_State *L, const figure *f, int idx, const char *what)
{
    result_box *b = luaL_testudata(L, idx, RESULT_T);
    if (b && !b->r)
        luaL_error(L, "%s: %s: the result is closed", f->fn, what);
    if (b && mq_study_done(mq_result_study(b->r)) == 0)
        luaL_error(L, "%s: %s: expected a result with samples done, got none of its %d (see "
                      ":failures())", f->fn, what, mq_study_samples(mq_result_study(b->r)));
    return b ? b->r : NULL;
}

int lbind_plot_output(lua_State *L, const figure *f, const mq_result *b, int idx,
                      const char *what, int *series)
{
    int index;
    mq_error err;
    if (lua_type(L, idx) != LUA_TSTRING)
        luaL_error(L, "%s: %s: expected an output name, got %s", f->fn, what,
                   luaL_typename(L, idx));
    if (mq_study_find(mq_result_study(b), lbind_text(L, idx, f->fn, "output"), series, &index,
                      &err) != MQ_OK)
        luaL_error(L, "%s: %s: %s", f->fn, what, err.msg);
    return index;
}

int lbind_plot_series(lua_State *L, const figure *f, const mq_result *b, int idx,
                      const char *what)
{
    int series, j = lbind_plot_output(L, f, b, idx, what, &series);
    if (!series)
        luaL_error(L, "%s: %s: expected a series over time, got the scalar '%s'", f->fn, what,
                   lua_tostring(L, idx));
    return j;
}

const char *lbind_plot_method(const mq_result *r)
{
    const mq_surrogate *s = mq_result_surrogate(r);
    return s ? mq_surrogate_method(s)->name : "Monte Carlo";
}

const char *lbind_plot_compare_name(const mq_result *r, const mq_result *c)
{
    const char *name = lbind_plot_method(c);
    return strcmp(name, lbind_plot_method(r)) == 0 ? "compare" : name;
}

/* r's origin into buf (size bytes): its method, "auto (PCE)", then its
 * done runs (of all, when some failed or were not run) and their design,
 * "300 LHS runs". */
static void origin(char *buf, size_t size, const mq_result *r)
{
    static const char *const designs[][3] = { /* the name, the words before and after runs */
        { "mc", "random ", "" },
        { "lhs", "LHS ", "" },
        { "halton", "Halton ", "" },
        { "sobol", "Sobol' ", "" },
        { "tensor", "", " on a tensor quadrature grid" },
        { "smolyak", "", " on a Smolyak quadrature grid" },
        { "data", "", " at given points" },
    };
    const mq_study *st = mq_result_study(r);
    const char *design = mq_study_design_name(st);
    char before[64] = "", after[64] = "", of[32] = "";
    if (design[0]) /* a design of another name: said as it is */
        snprintf(after, sizeof after, " (%s)", design);
    for (size_t k = 0; k < sizeof designs / sizeof designs[0]; k++)
        if (strcmp(design, designs[k][0]) == 0) {
            snprintf(before, sizeof before, "%s", designs[k][1]);
            snprintf(after, sizeof after, "%s", designs[k][2]);
        }
    if (mq_study_done(st) < mq_study_samples(st))
        snprintf(of, sizeof of, " of %d", mq_study_samples(st));
    const mq_surrogate *s = mq_result_surrogate(r);
    const char *family = s ? mq_surrogate_method(s)->ops.surrogate->family : NULL;
    snprintf(buf, size, "%s%s%s%s, %d%s %sruns%s", lbind_plot_method(r), family ? " (" : "",
             !family ? "" : strcmp(family, "pce") == 0 ? "PCE" : family, family ? ")" : "",
             mq_study_done(st), of, before, after);
}

void lbind_plot_provenance(char *buf, size_t size, const mq_result *r, const mq_result *c)
{
    char first[PROVENANCE_LEN / 2], second[PROVENANCE_LEN / 2] = "";
    origin(first, sizeof first, r);
    if (c)
        origin(second, sizeof second, c);
    snprintf(buf, size, "%s%s%s%s", first, c ? " vs " : "",
             c && strcmp(lbind_plot_compare_name(r, c), "compare") == 0 ? "compare: " : "",
             second);
}

const char *lbind_plot_unit(const mq_result *r, const char *name)
{
    const char *u = mq_study_unit(mq_result_study(r), name);
    return u[0] ? u : NULL;
}

void lbind_plot_label(char *buf, size_t size, const mq_result *r, const char *name,
                      int with_unit)
{
    const char *u = with_unit ? lbind_plot_unit(r, name) : NULL;
    if (strlen(name) == 2 && strchr("rv", name[0]) && strchr("xyz", name[1]))
        snprintf(buf, size, "%c_%c%s%s%s", name[0], name[1], u ? " [" : "", u ? u : "",
                 u ? "]" : "");
    else
        snprintf(buf, size, "%s%s%s%s", name, u ? " [" : "", u ? u : "", u ? "]" : "");
}

void lbind_plot_mean_std(lua_State *L, figure *f, FILE *csv, mq_result *r, int o,
                         double *mean, double *std)
{
    mq_sample_stats st;
    mq_error err;
    if (mq_result_stats(r, o, &st, &err) != MQ_OK)
        lbind_gnuplot_give_up(L, f, csv, &err);
    *mean = st.mean;
    *std = st.std;
}
