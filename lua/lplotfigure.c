/*
 * lplotfigure.c - what every figure of uq.plot reads from its one table of
 * options: the fields it takes (any other is refused by name), the plot
 * file (.svg or .png; none draws on the terminal), the CSV and the title;
 * the results it draws and their outputs; and how a legend or an axis
 * names them: the kind of a result, an output's symbol and unit.
 */
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include <lauxlib.h>

#include "lplotfigure.h"
#include "lresult.h"
#include "lutil.h"

void lbind_plot_begin(lua_State *L, figure *f, const char *fn, const char *const *fields)
{
    memset(f, 0, sizeof *f);
    f->fn = fn;
    if (!lua_istable(L, 1))
        luaL_error(L, "%s: expected a table of options { result = ..., ... }, got %s", fn,
                   luaL_typename(L, 1));
    lua_settop(L, 1);
    lua_pushnil(L);
    while (lua_next(L, 1)) {
        const char *const *k = fields;
        while (*k && !(lua_type(L, -2) == LUA_TSTRING && strcmp(*k, lua_tostring(L, -2)) == 0))
            k++;
        if (!*k) {
            luaL_Buffer b;
            luaL_buffinit(L, &b);
            for (k = fields; *k; k++) {
                luaL_addstring(&b, k == fields ? "" : ", ");
                luaL_addstring(&b, *k);
            }
            luaL_pushresult(&b);
            const char *key = luaL_tolstring(L, -3, NULL);
            luaL_error(L, "%s: no field '%s' (fields: %s)", fn, key, lua_tostring(L, -2));
        }
        lua_pop(L, 1);
    }
    if ((f->file = lbind_plot_string(L, f, "file"))) {
        const char *ext = strrchr(f->file, '.');
        if (ext && strchr(ext, '/'))
            ext = NULL;
        if (!ext || (strcasecmp(ext, ".svg") != 0 && strcasecmp(ext, ".png") != 0))
            luaL_error(L, "%s: file: expected a name ending in .svg or .png, got '%s'", fn,
                       f->file);
        f->png = strcasecmp(ext, ".png") == 0;
    }
    if (!(f->csv = lbind_plot_string(L, f, "csv")) && f->file) {
        lua_pushlstring(L, f->file, (size_t)(strrchr(f->file, '.') - f->file));
        lua_pushliteral(L, ".plot.csv"); /* not the name of a CSV the user writes */
        lua_concat(L, 2);
        f->csv = lua_tostring(L, -1);
    }
    f->title = lbind_plot_string(L, f, "title");
}

int lbind_plot_field(lua_State *L, const figure *f, const char *key, int type,
                     const char *what)
{
    int t = lua_getfield(L, 1, key);
    if (t != type && t != LUA_TNIL)
        luaL_error(L, "%s: %s: expected %s, got %s", f->fn, key, what, luaL_typename(L, -1));
    return t;
}

const char *lbind_plot_string(lua_State *L, const figure *f, const char *key)
{
    return lbind_plot_field(L, f, key, LUA_TSTRING, "a string") == LUA_TNIL
               ? NULL
               : lbind_text(L, -1, f->fn, key);
}

mq_result *lbind_plot_result(lua_State *L, const figure *f, const char *key, int required)
{
    lua_getfield(L, 1, key);
    result_box *b = luaL_testudata(L, -1, RESULT_T);
    if (!b && (required || !lua_isnil(L, -1)))
        luaL_error(L, "%s: %s: expected a result of s:pce or s:montecarlo, got %s", f->fn, key,
                   luaL_typename(L, -1));
    if (b && !b->r)
        luaL_error(L, "%s: %s: the result is closed", f->fn, key);
    if (b && mq_study_done(mq_result_study(b->r)) == 0)
        luaL_error(L, "%s: %s: expected a result with samples done, got none of its %d (see "
                      ":failures())", f->fn, key, mq_study_samples(mq_result_study(b->r)));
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
