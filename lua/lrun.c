/*
 * lrun.c - runs: how a simulation ended, its recorded channels, metrics and
 * CSV export.
 */
#include <string.h>

#include "lrun.h"
#include "lutil.h"

typedef struct {
    mq_run *run;
} run_box;

static const char *const status_names[] = { "completed", "failed", "interrupted" };

static mq_run *check_run(lua_State *L, int idx)
{
    run_box *rb = lbind_check_self(L, idx, RUN_T, "run");
    if (!rb->run)
        lbind_closed(L, RUN_T, "run");
    return rb->run;
}

static int run_gc(lua_State *L)
{
    run_box *rb = lbind_check_self(L, 1, RUN_T, "run");
    mq_run_free(rb->run);
    rb->run = NULL;
    return 0;
}

static int run_len(lua_State *L)
{
    lua_pushinteger(L, mq_run_samples(check_run(L, 1)));
    return 1;
}

static int run_tostring(lua_State *L)
{
    run_box *rb = lbind_check_self(L, 1, RUN_T, "run");
    if (!rb->run) {
        lua_pushliteral(L, "run (closed)");
        return 1;
    }
    mq_run *r = rb->run;
    int n = mq_run_samples(r);
    char last[32]; /* in the digits of the reason's time */
    mq_format_time(n ? mq_run_time(r, n - 1) : 0, mq_run_step(r), last, sizeof last);
    lua_pushfstring(L, "run %s: %d samples of %d channels, t = 0 .. %s s%s%s",
                    status_names[mq_run_get_status(r)], n, mq_run_channels(r), last,
                    mq_run_reason(r)[0] ? "; " : "", mq_run_reason(r));
    return 1;
}

/* run:times() -> { t1, t2, ... } */
static int run_times(lua_State *L)
{
    lbind_check_args(L, 1, 0, "run:times", "()");
    mq_run *r = check_run(L, 1);
    int n = mq_run_samples(r);
    lua_createtable(L, n, 0);
    for (int k = 0; k < n; k++) {
        lua_pushnumber(L, mq_run_time(r, k));
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

/* run:series(name) -> { values of channel name } */
static int run_series(lua_State *L)
{
    lbind_check_args(L, 1, 1, "run:series", "(name)");
    mq_run *r = check_run(L, 1);
    mq_error err;
    int c = mq_run_channel_index(r, lbind_text(L, 2, "run:series", "name"), &err);
    if (c < 0)
        return luaL_error(L, "run:series: %s", err.msg);
    int n = mq_run_samples(r);
    lua_createtable(L, n, 0);
    for (int k = 0; k < n; k++) {
        lua_pushnumber(L, mq_run_value(r, k, c));
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

/* Push { t = ..., <channel> = ... } for sample k (0-based). */
static void push_sample(lua_State *L, mq_run *r, int k)
{
    int nch = mq_run_channels(r);
    lua_createtable(L, 0, nch + 1);
    lua_pushnumber(L, mq_run_time(r, k));
    lua_setfield(L, -2, "t");
    for (int c = 0; c < nch; c++) {
        lua_pushnumber(L, mq_run_value(r, k, c));
        lua_setfield(L, -2, mq_run_channel_name(r, c));
    }
}

/* run:sample(i) -> the channels at sample i (1 .. #run) */
static int run_sample(lua_State *L)
{
    lbind_check_args(L, 1, 1, "run:sample", "(i)");
    mq_run *r = check_run(L, 1);
    lua_Integer i = lbind_check_integer(L, 2, "run:sample", "index"), n = mq_run_samples(r);
    if (i < 1 || i > n)
        return luaL_error(L, "run:sample: index: expected an integer in [1, %d], got %I", (int)n,
                          i);
    push_sample(L, r, (int)i - 1);
    return 1;
}

/* run:final() -> the channels at the last recorded sample */
static int run_final(lua_State *L)
{
    lbind_check_args(L, 1, 0, "run:final", "()");
    mq_run *r = check_run(L, 1);
    if (mq_run_samples(r) == 0)
        return luaL_error(L, "run:final: the run recorded no sample");
    push_sample(L, r, mq_run_samples(r) - 1);
    return 1;
}

/* run:channels() -> { names } */
static int run_channels(lua_State *L)
{
    lbind_check_args(L, 1, 0, "run:channels", "()");
    mq_run *r = check_run(L, 1);
    int nch = mq_run_channels(r);
    lua_createtable(L, nch, 0);
    for (int c = 0; c < nch; c++) {
        lua_pushstring(L, mq_run_channel_name(r, c));
        lua_rawseti(L, -2, c + 1);
    }
    return 1;
}

/* run:metrics() -> { name = value } */
static int run_metrics(lua_State *L)
{
    lbind_check_args(L, 1, 0, "run:metrics", "()");
    mq_run *r = check_run(L, 1);
    int n = mq_run_metric_count(r);
    lua_createtable(L, 0, n);
    for (int i = 0; i < n; i++) {
        lua_pushnumber(L, mq_run_metric_value(r, i));
        lua_setfield(L, -2, mq_run_metric_name(r, i));
    }
    return 1;
}

const lbind_option lbind_csv_options[1] = {
    { .name = "units", .kind = OPT_BOOLEAN, .def = "false",
      .doc = "the header names each column with its unit: \"rx [m]\"" },
};
const lbind_options lbind_run_csv_options = {
    "run:write_csv", "run:write_csv(path [, columns [, {...}]])",
    "the record as CSV: t, then the columns (default every channel), a line per sample",
    lbind_csv_options, 1
};

/* run:write_csv(path [, { columns } [, { units = true }]]) -> path */
static int run_write_csv(lua_State *L)
{
    lbind_check_args(L, 1, 3, "run:write_csv", "(path [, columns [, options]])");
    mq_run *r = check_run(L, 1);
    const char *path = lbind_path(L, 2, "run:write_csv", "path");
    lua_settop(L, 4);
    unsigned flags = lua_toboolean(L, lbind_options_read(L, 4, &lbind_run_csv_options))
                         ? MQ_CSV_UNITS : 0;
    const char *cols[256];
    int n = 0;
    if (!lua_isnoneornil(L, 3)) {
        lbind_check_table(L, 3, "run:write_csv", "columns");
        n = (int)luaL_len(L, 3);
        if (n > 256)
            return luaL_error(L, "run:write_csv: columns: expected at most 256 names, got %d", n);
        for (int i = 0; i < n; i++) {
            if (lua_geti(L, 3, i + 1) != LUA_TSTRING)
                return luaL_error(L, "run:write_csv: columns[%d]: expected a channel name, got %s",
                                  i + 1, luaL_typename(L, -1));
            cols[i] = lbind_text(L, -1, "run:write_csv", "columns"); /* the table keeps it */
            lua_pop(L, 1);
        }
    }
    mq_error err;
    if (mq_run_write_csv(r, path, lua_isnoneornil(L, 3) ? NULL : cols, n, flags, &err) != MQ_OK)
        return luaL_error(L, "run:write_csv: %s", err.msg);
    lua_pushvalue(L, 2);
    return 1;
}

static const luaL_Reg run_methods[] = {
    { "times", run_times },       { "series", run_series },     { "sample", run_sample },
    { "final", run_final },       { "channels", run_channels }, { "metrics", run_metrics },
    { "write_csv", run_write_csv }, { NULL, NULL },
};

/* run.status, run.reason, run.t_end, or a method. */
static int run_index(lua_State *L)
{
    mq_run *r = check_run(L, 1);
    const char *key = lbind_text(L, 2, "run", "field");
    if (strcmp(key, "status") == 0)
        lua_pushstring(L, status_names[mq_run_get_status(r)]);
    else if (strcmp(key, "reason") == 0)
        lua_pushstring(L, mq_run_reason(r));
    else if (strcmp(key, "t_end") == 0)
        lua_pushnumber(L, mq_run_end_time(r));
    else if (lua_getfield(L, lua_upvalueindex(1), key) == LUA_TNIL)
        return luaL_error(L, "run: no field or method '%s' (fields: status, reason, t_end; "
                             "methods: times, series, sample, final, channels, metrics, "
                             "write_csv)", key);
    return 1;
}

mq_run **lbind_push_run(lua_State *L)
{
    run_box *rb = lua_newuserdatauv(L, sizeof *rb, 0);
    rb->run = NULL;
    luaL_setmetatable(L, RUN_T);
    return &rb->run;
}

/* __complete: fields and methods, for TAB completion. */
static int run_complete(lua_State *L)
{
    static const char *const fields[] = { "status", "reason", "t_end", NULL };
    const char *methods[16];
    int n = 0;
    for (const luaL_Reg *r = run_methods; r->name && n < 16; r++)
        methods[n++] = r->name;
    lbind_push_names(L, fields, methods, n);
    return 1;
}

void lbind_run_metatable(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__gc", run_gc }, { "__close", run_gc }, { "__len", run_len },
        { "__tostring", run_tostring }, { "__complete", run_complete }, { NULL, NULL },
    };
    luaL_newmetatable(L, RUN_T);
    luaL_setfuncs(L, meta, 0);
    lbind_push_methods(L, RUN_T, run_methods);
    lua_pushcclosure(L, run_index, 1);
    lua_setfield(L, -2, "__index");
    lbind_read_only(L, "run", "it records what was flown");
    lua_pop(L, 1);
}
