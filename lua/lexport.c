/*
 * lexport.c - a result's numbers written out for other tools, each file
 * written atomically by the core: r:write_csv, the moments of series over
 * time (mq_result_write_moments), and r:write_samples, every sample's
 * inputs and outputs (mq_result_write_samples). r:save, a study file that
 * uq.load reads back, is lstudy.c's.
 */
#include <stdio.h>

#include <lauxlib.h>

#include "lexport.h"
#include "lresult.h"
#include "lrun.h"
#include "lutil.h"

const lbind_options lbind_write_csv_options = {
    "write_csv", "r:write_csv(path [, names [, {...}]])",
    "moments over time as CSV: t, then each series' mean and std (and its validation "
    "error or standard errors)", lbind_csv_options, 1
};

/* r:write_csv(path [, {series names} [, { units = true }]]) -> path:
 * moments over time (see mq_result_write_moments). */
static int result_write_csv(lua_State *L)
{
    lbind_check_args(L, 1, 3, "write_csv", "(path [, names [, options]])");
    mq_result *r = lbind_check_result(L, 1);
    const char *path = lbind_path(L, 2, "write_csv", "path");
    const mq_study *s = mq_result_study(r);
    lua_settop(L, 4);
    unsigned flags = lua_toboolean(L, lbind_options_read(L, 4, &lbind_write_csv_options))
                         ? MQ_CSV_UNITS : 0;
    lua_pop(L, 1);
    int wanted = lua_istable(L, 3) ? (int)luaL_len(L, 3) : 0;
    int *pick = lua_newuserdatauv(L, sizeof(int) * (size_t)(wanted + 1), 0);
    for (int k = 1; k <= wanted; k++) {
        lua_geti(L, 3, k);
        int series, index;
        mq_error err;
        char what[32];
        snprintf(what, sizeof what, "names[%d]", k);
        const char *name = lbind_text(L, -1, "write_csv", what);
        if (mq_study_find(s, name, &series, &index, &err) != MQ_OK)
            return luaL_error(L, "write_csv: %s: %s", what, err.msg);
        if (!series)
            return luaL_error(L, "write_csv: %s: expected the name of a series, got the scalar "
                                 "'%s'", what, name);
        lua_pop(L, 1);
        pick[k - 1] = index;
    }
    mq_error err;
    if (mq_result_write_moments(r, path, lua_istable(L, 3) ? pick : NULL, wanted, flags, &err) !=
        MQ_OK)
        return luaL_error(L, "write_csv: %s", err.msg);
    lbind_note_shard(L, 1, "write_csv");
    lua_pushvalue(L, 2);
    return 1;
}

/* r:write_samples(path) -> path (see mq_result_write_samples). */
static int result_write_samples(lua_State *L)
{
    lbind_check_args(L, 1, 1, "write_samples", "(path)");
    mq_result *r = lbind_check_result(L, 1);
    lbind_need_samples(L, r, "write_samples");
    const char *path = lbind_path(L, 2, "write_samples", "path");
    mq_error err;
    if (mq_result_write_samples(r, path, &err) != MQ_OK)
        return luaL_error(L, "write_samples: %s", err.msg);
    lua_pushvalue(L, 2);
    return 1;
}

void lbind_export_methods(lua_State *L)
{
    static const luaL_Reg methods[] = {
        { "write_csv", result_write_csv },
        { "write_samples", result_write_samples },
        { NULL, NULL },
    };
    lbind_result_methods(L, methods);
}
