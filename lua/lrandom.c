/*
 * lrandom.c - random inputs: uq.normal(mu, sigma [, name]),
 * uq.uniform(a, b [, name]), uq.lognormal(mu_log, sigma_log [, name]).
 * A random input stands wherever a model takes a real number (a number
 * parameter or one element of a vector parameter); the same input used in
 * two places is one random variable.
 */
#include <string.h>

#include "lbind.h"

static const char *const kind_names[] = { "normal", "uniform", "lognormal" };
static const char *const param_names[][2] = { { "mu", "sigma" }, { "a", "b" },
                                              { "mu_log", "sigma_log" } };

random_input *lbind_test_random(lua_State *L, int idx)
{
    return luaL_testudata(L, idx, RANDOM_T);
}

/* uq.normal / uq.uniform / uq.lognormal: the kind is upvalue 1. */
static int random_new(lua_State *L)
{
    mq_dist_kind kind = (mq_dist_kind)lua_tointeger(L, lua_upvalueindex(1));
    const char *fn = kind_names[kind];
    for (int a = 1; a <= 2; a++)
        if (lua_type(L, a) != LUA_TNUMBER)
            return luaL_error(L, "uq.%s: %s: expected a number, got %s", fn,
                              param_names[kind][a - 1], luaL_typename(L, a));
    const char *name = luaL_optstring(L, 3, "");
    if (strlen(name) >= sizeof(((random_input *)0)->name))
        return luaL_error(L, "uq.%s: name: expected at most %d characters, got %d", fn,
                          (int)sizeof(((random_input *)0)->name) - 1, (int)strlen(name));
    mq_dist d = { kind, lua_tonumber(L, 1), lua_tonumber(L, 2) };
    mq_error err;
    if (mq_dist_check(&d, &err) != MQ_OK)
        return luaL_error(L, "uq.%s: %s", fn, err.msg);
    random_input *r = lua_newuserdatauv(L, sizeof *r, 0);
    r->dist = d;
    strcpy(r->name, name);
    luaL_setmetatable(L, RANDOM_T);
    return 1;
}

/* Push "normal(0.2, 0.1)", with " 'name'" when named. */
void lbind_push_random_string(lua_State *L, const random_input *r)
{
    char buf[160];
    snprintf(buf, sizeof buf, "%s(%.6g, %.6g)%s%s%s", kind_names[r->dist.kind], r->dist.p1,
             r->dist.p2, r->name[0] ? " '" : "", r->name, r->name[0] ? "'" : "");
    lua_pushstring(L, buf);
}

static int random_tostring(lua_State *L)
{
    lbind_push_random_string(L, luaL_checkudata(L, 1, RANDOM_T));
    return 1;
}

/* r.kind, r.name, r.germ, and the two parameters by name. */
static int random_index(lua_State *L)
{
    random_input *r = luaL_checkudata(L, 1, RANDOM_T);
    const char *key = luaL_checkstring(L, 2);
    if (strcmp(key, "kind") == 0)
        lua_pushstring(L, kind_names[r->dist.kind]);
    else if (strcmp(key, "name") == 0)
        lua_pushstring(L, r->name);
    else if (strcmp(key, "germ") == 0)
        lua_pushstring(L, mq_dist_germ(&r->dist) == MQ_GERM_NORMAL ? "normal" : "uniform");
    else if (strcmp(key, param_names[r->dist.kind][0]) == 0)
        lua_pushnumber(L, r->dist.p1);
    else if (strcmp(key, param_names[r->dist.kind][1]) == 0)
        lua_pushnumber(L, r->dist.p2);
    else
        return luaL_error(L, "%s: no field '%s' (fields: kind, name, germ, %s, %s)",
                          kind_names[r->dist.kind], key, param_names[r->dist.kind][0],
                          param_names[r->dist.kind][1]);
    return 1;
}

/* __complete: the fields, for TAB completion. */
static int random_complete(lua_State *L)
{
    random_input *r = luaL_checkudata(L, 1, RANDOM_T);
    const char *const fields[] = { "kind", "name", "germ", param_names[r->dist.kind][0],
                                   param_names[r->dist.kind][1], NULL };
    lbind_push_names(L, fields, NULL, 0);
    return 1;
}

void lbind_random_metatable(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__tostring", random_tostring }, { "__index", random_index },
        { "__complete", random_complete }, { NULL, NULL },
    };
    luaL_newmetatable(L, RANDOM_T);
    luaL_setfuncs(L, meta, 0);
    lua_pop(L, 1);
}

void lbind_random_functions(lua_State *L)
{
    for (int k = 0; k < 3; k++) {
        lua_pushinteger(L, k);
        lua_pushcclosure(L, random_new, 1);
        lua_setfield(L, -2, kind_names[k]);
    }
}
