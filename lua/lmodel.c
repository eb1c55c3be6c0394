/*
 * lmodel.c - models: a component with its parameter values, read and set
 * from Lua with every value checked against the component's schema.
 */
#include <stdio.h>
#include <string.h>

#include "lbind.h"

model *lbind_check_model(lua_State *L, int idx)
{
    return luaL_checkudata(L, idx, MODEL_T);
}

/* Push the value of parameter i as a Lua value. */
static void push_param(lua_State *L, const model *m, int i)
{
    const mq_param *s = &mq_params_schema(m->p)->params[i];
    mq_value v = mq_params_get(m->p, i);
    if (s->type == MQ_CHOICE) {
        const char *c = s->choices;
        for (int k = (int)v.v[0]; k > 0; c++)
            k -= *c == '|';
        lua_pushlstring(L, c, strcspn(c, "|"));
    } else if (s->type == MQ_NUMBER) {
        lua_pushnumber(L, v.v[0]);
    } else if (s->type == MQ_INTEGER) {
        lua_pushinteger(L, (lua_Integer)v.v[0]);
    } else if (s->type == MQ_VECTOR) {
        lua_createtable(L, v.n, 0);
        for (int k = 0; k < v.n; k++) {
            lua_pushnumber(L, v.v[k]);
            lua_rawseti(L, -2, k + 1);
        }
    } else {
        int rows = v.n / s->size;
        lua_createtable(L, rows, 0);
        for (int r = 0; r < rows; r++) {
            lua_createtable(L, s->size, 0);
            for (int k = 0; k < s->size; k++) {
                lua_pushnumber(L, v.v[r * s->size + k]);
                lua_rawseti(L, -2, k + 1);
            }
            lua_rawseti(L, -2, r + 1);
        }
    }
}

/* Raise "<owner>: <msg>" at the caller's position. */
static int model_error(lua_State *L, const model *m, const char *msg)
{
    return luaL_error(L, "%s: %s", m->label, msg);
}

/* Read the sequence of n numbers at idx into out, or raise an error naming
 * field and what it holds instead. */
static void read_row(lua_State *L, const model *m, int idx, const char *field, int n, double *out)
{
    lua_Integer len = luaL_len(L, idx);
    if (len != n)
        luaL_error(L, "%s: %s: expected a table of %d numbers, got %d", m->label, field, n,
                   (int)len);
    for (int k = 1; k <= n; k++) {
        if (lua_geti(L, idx, k) != LUA_TNUMBER)
            luaL_error(L, "%s: %s[%d]: expected a number, got %s", m->label, field, k,
                       luaL_typename(L, -1));
        out[k - 1] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
}

/* Set parameter i of m from the Lua value at idx, or raise an error naming
 * the field, what was expected and what was given. */
static void set_param(lua_State *L, model *m, int i, int idx)
{
    const mq_param *s = &mq_params_schema(m->p)->params[i];
    mq_error err;
    mq_errcode rc;
    idx = lua_absindex(L, idx);
    int t = lua_type(L, idx);
    if (s->type == MQ_CHOICE) {
        if (t != LUA_TSTRING)
            luaL_error(L, "%s: %s: expected a string (one of '%s'), got %s", m->label,
                       s->name, s->choices, luaL_typename(L, idx));
        rc = mq_params_set_choice(m->p, i, lua_tostring(L, idx), &err);
    } else if (s->type == MQ_NUMBER || s->type == MQ_INTEGER) {
        if (t != LUA_TNUMBER)
            luaL_error(L, "%s: %s: expected a number, got %s", m->label, s->name,
                       luaL_typename(L, idx));
        double x = lua_tonumber(L, idx);
        rc = mq_params_set(m->p, i, &x, 1, &err);
    } else {
        if (t != LUA_TTABLE)
            luaL_error(L, "%s: %s: expected a table of %s%d numbers, got %s", m->label,
                       s->name, s->type == MQ_TABLE ? "rows of " : "", s->size,
                       luaL_typename(L, idx));
        int cols = s->size, rows = s->type == MQ_TABLE ? (int)luaL_len(L, idx) : 1;
        double *v = lua_newuserdatauv(L, sizeof(double) * (size_t)(rows * cols + 1), 0);
        if (s->type == MQ_VECTOR)
            read_row(L, m, idx, s->name, cols, v);
        for (int r = 1; s->type == MQ_TABLE && r <= rows; r++) {
            char field[96];
            snprintf(field, sizeof field, "%s[%d]", s->name, r);
            if (lua_geti(L, idx, r) != LUA_TTABLE)
                luaL_error(L, "%s: %s: expected a row of %d numbers, got %s", m->label,
                           field, cols, luaL_typename(L, -1));
            read_row(L, m, lua_gettop(L), field, cols, v + (r - 1) * cols);
            lua_pop(L, 1);
        }
        rc = mq_params_set(m->p, i, v, rows * cols, &err);
        lua_pop(L, 1);
    }
    if (rc != MQ_OK)
        model_error(L, m, err.msg);
}

/* Index of parameter `name` of m, or raise an error with a suggestion. */
static int param_index(lua_State *L, const model *m, const char *name)
{
    mq_error err;
    int i = mq_params_index(m->p, name, &err);
    if (i < 0)
        model_error(L, m, err.msg);
    return i;
}

void lbind_set_params(lua_State *L, model *m, int idx, const char *const *skip)
{
    idx = lua_absindex(L, idx);
    if (lua_getfield(L, idx, "preset") != LUA_TNIL) {
        mq_error err;
        if (!lua_isstring(L, -1))
            luaL_error(L, "%s: preset: expected a string, got %s", m->label,
                       luaL_typename(L, -1));
        if (mq_params_apply_preset(m->p, lua_tostring(L, -1), &err) != MQ_OK)
            model_error(L, m, err.msg);
    }
    lua_pop(L, 1);
    lua_pushnil(L);
    while (lua_next(L, idx)) {
        if (lua_type(L, -2) != LUA_TSTRING)
            luaL_error(L, "%s: parameters are named by strings, got a %s key", m->label,
                       luaL_typename(L, -2));
        const char *key = lua_tostring(L, -2);
        int skipped = strcmp(key, "preset") == 0;
        for (const char *const *s = skip; s && *s && !skipped; s++)
            skipped = strcmp(key, *s) == 0;
        if (!skipped)
            set_param(L, m, param_index(L, m, key), -1);
        lua_pop(L, 1);
    }
}

model *lbind_push_model(lua_State *L, const mq_component *c, const char *label, int reg_idx)
{
    model *m = lua_newuserdatauv(L, sizeof *m, 1);
    m->c = c;
    m->label = c ? c->name : label;
    m->p = NULL;
    luaL_setmetatable(L, MODEL_T);
    lua_pushvalue(L, reg_idx);
    lua_setiuservalue(L, -2, 1);
    m->p = mq_params_new(c ? &c->schema : mq_sim_schema());
    if (!m->p)
        luaL_error(L, "%s: out of memory", m->label);
    return m;
}

int lbind_model_new(lua_State *L)
{
    const mq_component *c = lua_touserdata(L, lua_upvalueindex(2));
    if (!lua_isnoneornil(L, 1))
        luaL_checktype(L, 1, LUA_TTABLE);
    model *m = lbind_push_model(L, c, NULL, lua_upvalueindex(1));
    if (lua_istable(L, 1))
        lbind_set_params(L, m, 1, NULL);
    return 1;
}

static int model_gc(lua_State *L)
{
    model *m = lbind_check_model(L, 1);
    mq_params_free(m->p);
    m->p = NULL;
    return 0;
}

static int model_index(lua_State *L)
{
    model *m = lbind_check_model(L, 1);
    push_param(L, m, param_index(L, m, luaL_checkstring(L, 2)));
    return 1;
}

void lbind_set_named(lua_State *L, model *m, const char *name, int idx)
{
    set_param(L, m, param_index(L, m, name), idx);
}

static int model_newindex(lua_State *L)
{
    model *m = lbind_check_model(L, 1);
    lbind_set_named(L, m, luaL_checkstring(L, 2), 3);
    return 0;
}

/* "quadrotor plant {mass = 0.429, ...}" */
static int model_tostring(lua_State *L)
{
    model *m = lbind_check_model(L, 1);
    const mq_schema *s = mq_params_schema(m->p);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    lua_pushfstring(L, "%s %s {", m->label, m->c ? mq_kind_name(m->c->kind) : "settings");
    luaL_addvalue(&b);
    for (int i = 0; i < s->nparams; i++) {
        mq_value v = mq_params_get(m->p, i);
        lua_pushfstring(L, "%s%s = ", i ? ", " : "", s->params[i].name);
        luaL_addvalue(&b);
        if (s->params[i].type == MQ_CHOICE) {
            push_param(L, m, i);
            luaL_addvalue(&b);
            continue;
        }
        if (s->params[i].type == MQ_VECTOR || s->params[i].type == MQ_TABLE)
            luaL_addchar(&b, '{');
        for (int k = 0; k < v.n; k++) {
            char num[32];
            snprintf(num, sizeof num, "%s%.6g", k ? ", " : "", v.v[k]);
            luaL_addstring(&b, num);
        }
        if (s->params[i].type == MQ_VECTOR || s->params[i].type == MQ_TABLE)
            luaL_addchar(&b, '}');
    }
    luaL_addchar(&b, '}');
    luaL_pushresult(&b);
    return 1;
}

void lbind_model_metatable(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__gc", model_gc },         { "__close", model_gc },
        { "__index", model_index },   { "__newindex", model_newindex },
        { "__tostring", model_tostring }, { NULL, NULL },
    };
    luaL_newmetatable(L, MODEL_T);
    luaL_setfuncs(L, meta, 0);
    lua_pop(L, 1);
}
