/*
 * lplotfigure.c - what every figure of uq.plot reads from its one table of
 * options (by its schema): the plot file (.svg or .png; none draws on the
 * terminal), the CSV and the title;
 * the results it draws and their outputs; and how a legend or an axis
 * names them: the kind of a result, an output's symbol and unit.
 */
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
    int files = f->opt + s->n - 3; /* file, csv, title */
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

const char *lbind_plot_kind(const mq_result *r)
{
    const mq_surrogate *s = mq_result_surrogate(r);
    if (!s)
        return "MC";
    const char *family = mq_surrogate_method(s)->ops.surrogate->family;
    return strcmp(family, "pce") == 0 ? "PCE" : family;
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
