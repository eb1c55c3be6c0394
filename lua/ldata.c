/*
 * ldata.c - uq.fit{ inputs =, x =, y =, method = }: a surrogate fitted to
 * samples the user brings (rows of values, or the columns of a CSV file)
 * instead of an ensemble's.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "lcsv.h"
#include "lensemble.h"
#include "ldata.h"
#include "lfit.h"
#include "lmodel.h"
#include "lresult.h"
#include "lspace.h"
#include "lutil.h"

/* Sample i's physical value of input k from the data at xidx: a row
 * x[i] (an array in the inputs' order, or values by name), or the CSV
 * column of the input's name (columns at cidx); where it was found into
 * what (len chars). */
static double data_value(lua_State *L, int xidx, int cidx, int names, int i, int k,
                         char *what, size_t len, const char *fn)
{
    lua_rawgeti(L, names, k + 1);
    const char *name = lua_tostring(L, -1);
    if (cidx) {
        snprintf(what, len, "x: column '%s' row %d", name, i + 1);
        if (lua_getfield(L, cidx, name) != LUA_TTABLE)
            luaL_error(L, "%s: x: no column '%s' (the inputs' names are the columns)", fn, name);
        lua_rawgeti(L, -1, i + 1);
    } else {
        snprintf(what, len, "x[%d]", i + 1);
        if (lua_rawgeti(L, xidx, i + 1) != LUA_TTABLE)
            luaL_error(L, "%s: %s: expected a row (values in the inputs' order, or by name), "
                          "got %s", fn, what, luaL_typename(L, -1));
        if (lua_getfield(L, -1, name) != LUA_TNIL) {
            snprintf(what, len, "x[%d].%s", i + 1, name);
        } else {
            lua_pop(L, 1);
            lua_rawgeti(L, -1, k + 1);
            snprintf(what, len, "x[%d][%d]", i + 1, k + 1);
        }
    }
    double x = lbind_check_number(L, -1, fn, what);
    lua_pop(L, 3);
    return x;
}

/* Refuse a key of the row x[i] (the table at row) that is neither a place
 * 1 to d nor an input's name (the array at names): no value is left out. */
static void check_row(lua_State *L, int row, int names, int d, int i, const char *fn)
{
    lua_pushnil(L);
    while (lua_next(L, row)) {
        lua_pop(L, 1);
        int known = lua_isinteger(L, -1) && lua_tointeger(L, -1) >= 1 &&
                    lua_tointeger(L, -1) <= d;
        for (int k = 0; k < d && !known && lua_type(L, -1) == LUA_TSTRING; k++) {
            lua_rawgeti(L, names, k + 1);
            known = lua_rawequal(L, -1, -2);
            lua_pop(L, 1);
        }
        if (known)
            continue;
        if (lua_isinteger(L, -1))
            luaL_error(L, "%s: x[%d]: expected a row of %d value%s (one per input), got one at "
                          "[%I]", fn, i + 1, d, d == 1 ? "" : "s", lua_tointeger(L, -1));
        if (lua_type(L, -1) == LUA_TSTRING)
            luaL_error(L, "%s: x[%d]: expected values by the inputs' names, got '%s', no "
                          "input's", fn, i + 1, lua_tostring(L, -1));
        luaL_error(L, "%s: x[%d]: expected keys 1 to %d or the inputs' names, got a %s key", fn,
                   i + 1, d, luaL_typename(L, -1));
    }
}

/* The germ point of sample i of the data (see data_value) into xi, its
 * physical values into x. */
static void data_point(lua_State *L, int xidx, int cidx, const lbind_space *sp, int names, int i,
                       double *x, double *xi, const char *fn)
{
    char what[96];
    if (!cidx && lua_rawgeti(L, xidx, i + 1) == LUA_TTABLE)
        check_row(L, lua_gettop(L), names, sp->ninputs, i, fn);
    if (!cidx)
        lua_pop(L, 1);
    for (int k = 0; k < sp->ninputs; k++)
        x[k] = data_value(L, xidx, cidx, names, i, k, what, sizeof what, fn);
    int bad;
    mq_error err;
    if (mq_inputs_germs_of(sp->dists, sp->factor, sp->ninputs, x, xi, &bad, &err) != MQ_OK) {
        data_value(L, xidx, cidx, names, i, bad, what, sizeof what, fn);
        lua_rawgeti(L, names, bad + 1);
        luaL_error(L, "%s: %s (input '%s'): %s", fn, what, lua_tostring(L, -1), err.msg);
    }
}

/* uq.fit{ inputs = {...}, x = rows or "file.csv", y = values or column
 * names, method =, <its options> } -> result: a surrogate fitted to
 * samples the user brings. Rows x[i] give the inputs' physical values (in
 * their order, or by name), y[i] a number (the scalar "y") or an array (the
 * series "y"); from a CSV, the columns named as the inputs are x, and y
 * names the output columns (by default every other one). */
static int data_fit(lua_State *L)
{
    const char *fn = "uq.fit";
    static const char *const skip[] = { "inputs", "x", "y", "method", NULL };
    static const mq_schema none = { NULL, 0, NULL, 0 };
    lbind_check_args(L, 0, 1, fn, "{ inputs =, x =, y =, method =, options }");
    lbind_check_table(L, 1, fn, "settings");
    lua_settop(L, 1);
    if (lua_getfield(L, 1, "method") == LUA_TNIL) {
        lua_pop(L, 1);
        lua_pushstring(L, lbind_default_method(L, 1, 0));
    }
    model *method = lbind_push_method(L, -1, fn);
    int midx = lua_gettop(L);
    lbind_push_model(L, NULL, &none, fn, 0);
    lbind_split_options(L, 1, midx, lua_gettop(L), skip, fn);
    if (lua_getfield(L, 1, "inputs") != LUA_TTABLE)
        return luaL_error(L, "%s: inputs: expected an array of random inputs, got %s", fn,
                          luaL_typename(L, -1));
    lbind_space sp;
    lbind_function_space(L, lua_gettop(L), &sp, fn);
    int names = lua_gettop(L), d = sp.ninputs;
    if (d == 0)
        return luaL_error(L, "%s: inputs: expected at least one random input, got none", fn);
    int xt = lua_getfield(L, 1, "x"), xidx = lua_gettop(L), cidx = 0, n;
    int outs = 0; /* CSV output columns, as an array at outs */
    if (xt == LUA_TSTRING) {
        n = lbind_read_csv(L, lbind_text(L, xidx, fn, "x"), fn, "x");
        cidx = lua_gettop(L) - 1;
        int header = lua_gettop(L);
        lua_newtable(L);
        outs = lua_gettop(L);
        int yt = lua_getfield(L, 1, "y"), m = 0;
        if (yt == LUA_TNIL) { /* every column that is no input */
            for (int k = 1; k <= (int)luaL_len(L, header); k++) {
                lua_rawgeti(L, header, k);
                int input = 0;
                for (int j = 1; j <= d && !input; j++) {
                    lua_rawgeti(L, names, j);
                    input = lua_rawequal(L, -1, -2);
                    lua_pop(L, 1);
                }
                if (!input)
                    lua_rawseti(L, outs, ++m);
                else
                    lua_pop(L, 1);
            }
        } else if (yt == LUA_TSTRING || yt == LUA_TTABLE) {
            int many = yt == LUA_TTABLE;
            int count = many ? (int)luaL_len(L, -1) : 1;
            for (int k = 1; k <= count; k++) {
                if (many)
                    lua_rawgeti(L, -1, k);
                else
                    lua_pushvalue(L, -1);
                const char *col = lbind_text(L, -1, fn, "y");
                lua_getfield(L, cidx, col);
                if (!lua_istable(L, -1))
                    return luaL_error(L, "%s: y: no column '%s' in '%s'", fn, col,
                                      lua_tostring(L, xidx));
                lua_pop(L, 1);
                lua_rawseti(L, outs, ++m);
            }
        } else {
            return luaL_error(L, "%s: y: expected a column name or an array of them, got %s",
                              fn, luaL_typename(L, -1));
        }
        lua_pop(L, 1);
        if (m == 0)
            return luaL_error(L, "%s: y: '%s' has no column besides the inputs'", fn,
                              lua_tostring(L, xidx));
    } else if (xt == LUA_TTABLE) {
        n = (int)lbind_array_len(L, xidx, fn, "x");
        if (lua_getfield(L, 1, "y") != LUA_TTABLE)
            return luaL_error(L, "%s: y: expected an array of the samples' outputs, got %s", fn,
                              luaL_typename(L, -1));
        if ((int)lbind_array_len(L, -1, fn, "y") != n)
            return luaL_error(L, "%s: y: expected %d values (one per row of x), got %d", fn, n,
                              (int)luaL_len(L, -1));
    } else {
        return luaL_error(L, "%s: x: expected the rows of the inputs' values or a CSV file, "
                             "got %s", fn, luaL_typename(L, xidx));
    }
    int yidx = cidx ? 0 : lua_gettop(L);
    if (n < 1)
        return luaL_error(L, "%s: x: expected at least one sample, got none", fn);
    mq_design *des = lbind_push_design(L);
    des->xi = malloc(sizeof(double) * (size_t)n * (size_t)d);
    if (!des->xi)
        return luaL_error(L, "%s: out of memory for %d samples", fn, n);
    des->n = n;
    des->d = d;
    double *row = lua_newuserdatauv(L, sizeof(double) * (size_t)d, 0);
    for (int i = 0; i < n; i++)
        data_point(L, xidx, cidx, &sp, names, i, row, des->xi + (size_t)i * (size_t)d, fn);
    lua_pop(L, 1);
    /* the outputs: CSV columns (scalars), or y's numbers or arrays */
    int nout, series = 0;
    if (cidx) {
        nout = (int)luaL_len(L, outs);
    } else {
        lua_rawgeti(L, yidx, 1);
        series = lua_istable(L, -1);
        nout = series ? (int)lbind_array_len(L, -1, fn, "y[1]") : 1;
        lua_pop(L, 1);
        if (nout < 1)
            return luaL_error(L, "%s: y[1]: expected a number or a non-empty array, got an "
                                 "empty table", fn);
    }
    const char **onames = lua_newuserdatauv(L, sizeof(char *) * (size_t)(nout + 1), 0);
    const char *yname = "y";
    for (int k = 0; cidx && k < nout; k++) {
        lua_rawgeti(L, outs, k + 1);
        onames[k] = lbind_name(L, -1, fn, "y: a column's name", 63); /* kept by the array */
        lua_pop(L, 1);
    }
    double *times = lua_newuserdatauv(L, sizeof(double) * (size_t)nout, 0);
    for (int k = 0; k < nout; k++)
        times[k] = k + 1;
    mq_study_shape shape = { series ? nout : 0, times, series, &yname, NULL,
                             series ? 0 : nout, cidx ? onames : &yname, NULL, sp.dists,
                             mq_space_names(sp.space), sp.correlation };
    mq_error err;
    result_box *b = lbind_push_result(L);
    int result = lua_gettop(L);
    mq_study *study = mq_study_new(des, &shape, MQ_STUDY_MAX_BYTES, &err);
    if (!study)
        return luaL_error(L, "%s: %s", fn, err.msg);
    b->r = mq_result_new(study, NULL, &err);
    mq_study_free(study); /* the result holds it */
    if (!b->r)
        return luaL_error(L, "%s: %s", fn, err.msg);
    double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)nout, 0);
    for (int i = 0; i < n; i++) {
        for (int k = 0; k < nout; k++) {
            char what[96];
            if (cidx) {
                snprintf(what, sizeof what, "y: column '%s' row %d", onames[k], i + 1);
                lua_getfield(L, cidx, onames[k]);
                lua_rawgeti(L, -1, i + 1);
            } else if (series) {
                snprintf(what, sizeof what, "y[%d]", i + 1);
                if (lua_rawgeti(L, yidx, i + 1) != LUA_TTABLE ||
                    (k == 0 && lbind_array_len(L, -1, fn, what) != nout))
                    return luaL_error(L, "%s: y[%d]: expected an array of %d numbers as y[1], "
                                         "got %s", fn, i + 1, nout,
                                      lua_istable(L, -1) ? "another length" : luaL_typename(L, -1));
                lua_rawgeti(L, -1, k + 1);
                snprintf(what, sizeof what, "y[%d][%d]", i + 1, k + 1);
            } else {
                snprintf(what, sizeof what, "y[%d]", i + 1);
                lua_pushnil(L);
                lua_rawgeti(L, yidx, i + 1);
            }
            y[k] = lbind_check_number(L, -1, fn, what);
            if (!isfinite(y[k]))
                return luaL_error(L, "%s: %s: expected a finite number, got %s", fn, what,
                                  isnan(y[k]) ? "nan" : "inf");
            lua_pop(L, 2);
        }
        mq_study_set(mq_result_study(b->r), i, y);
    }
    mq_study_set_design_name(mq_result_study(b->r), "data");
    lbind_fit(L, b, method, fn);
    lua_pushvalue(L, result);
    return 1;
}

void lbind_data_functions(lua_State *L)
{
    lua_pushcfunction(L, data_fit);
    lua_setfield(L, -2, "fit");
}
