/*
 * lmodel.c - models: a component with its parameter values, read and set
 * from Lua with every value checked against the component's schema. A
 * number parameter, or an element of a vector parameter, may be a random
 * input: the model then holds the input's nominal value (at its germ's
 * origin: mu, the middle of [a, b], exp(mu_log), through the affine map of
 * a derived input) and remembers the input in its bindings, uservalue 2:
 * bindings[param] = { [element] = input }.
 * Uservalue 1 is the registry (kept alive; nil for option sets).
 */
#include <stdio.h>
#include <string.h>

#include "lmodel.h"
#include "lrandom.h"
#include "lutil.h"

enum { UV_REGISTRY = 1, UV_BINDINGS, UV_COUNT = UV_BINDINGS };

model *lbind_check_model(lua_State *L, int idx)
{
    return lbind_check_self(L, idx, MODEL_T, "model");
}

/* Raise "<owner>: <msg>" at the caller's position. */
static int model_error(lua_State *L, const model *m, const char *msg)
{
    return luaL_error(L, "%s: %s", m->label, msg);
}

/* Push bindings[i + 1] of the model at midx (nil when it has none). */
static int push_binding(lua_State *L, int midx, int i)
{
    lua_getiuservalue(L, midx, UV_BINDINGS);
    int t = lua_rawgeti(L, -1, i + 1);
    lua_remove(L, -2);
    return t;
}

/* Push the value of parameter i of the model at midx as a Lua value; bound
 * elements show their random input. */
static void push_param(lua_State *L, int midx, int i)
{
    model *m = lua_touserdata(L, midx);
    const mq_param *s = &mq_params_schema(m->p)->params[i];
    mq_value v = mq_params_get(m->p, i);
    int bound = push_binding(L, midx, i) == LUA_TTABLE, bt = lua_gettop(L);
    if (s->type == MQ_CHOICE) {
        const char *c = s->choices;
        for (int k = (int)v.v[0]; k > 0; c++)
            k -= *c == '|';
        lua_pushlstring(L, c, strcspn(c, "|"));
    } else if (s->type == MQ_NUMBER) {
        if (!bound || lua_rawgeti(L, bt, 1) == LUA_TNIL) {
            lua_settop(L, bt);
            lua_pushnumber(L, v.v[0]);
        }
    } else if (s->type == MQ_INTEGER) {
        lua_pushinteger(L, (lua_Integer)v.v[0]);
    } else {
        int cols = s->type == MQ_TABLE ? s->size : v.n, rows = v.n / (cols > 0 ? cols : 1);
        lua_createtable(L, rows, 0);
        for (int r = 0; r < rows; r++) {
            if (s->type == MQ_TABLE)
                lua_createtable(L, cols, 0);
            for (int k = 0; k < cols; k++) {
                if (!bound || lua_rawgeti(L, bt, k + 1) == LUA_TNIL) {
                    if (bound)
                        lua_pop(L, 1);
                    lua_pushnumber(L, v.v[r * cols + k]);
                }
                lua_rawseti(L, -2, k + 1);
            }
            if (s->type == MQ_TABLE)
                lua_rawseti(L, -2, r + 1);
        }
    }
    lua_remove(L, bt);
}

/* Read the sequence of n numbers at idx into out, or raise an error naming
 * field and what it holds instead. With bind (a stack index, or 0) random
 * inputs are accepted too: their nominal value goes to out and the input to
 * bind[k]. */
static void read_row(lua_State *L, const model *m, int idx, const char *field, int n, double *out,
                     int bind)
{
    lua_Integer len = lbind_array_len(L, idx, m->label, field);
    if (len != n)
        luaL_error(L, "%s: %s: expected a table of %d numbers, got %d", m->label, field, n,
                   (int)len);
    for (int k = 1; k <= n; k++) {
        int t = lua_geti(L, idx, k);
        random_input *r = lbind_test_random(L, -1);
        if (r && bind) {
            out[k - 1] = lbind_random_nominal(r);
            lua_rawseti(L, bind, k);
            continue;
        }
        if (t != LUA_TNUMBER)
            luaL_error(L, "%s: %s[%d]: expected a number, got %s", m->label, field, k,
                       r ? "a random input (only real-valued parameters take one)"
                         : luaL_typename(L, -1));
        out[k - 1] = lua_tonumber(L, -1);
        lua_pop(L, 1);
    }
}

/* Read the value at idx for parameter s into a new userdata buffer (left on
 * the stack) and its count; random inputs go to the table at bind. */
static double *read_value(lua_State *L, const model *m, const mq_param *s, int idx, int bind,
                          int *count)
{
    int t = lua_type(L, idx);
    random_input *r = lbind_test_random(L, idx);
    double *v;
    if (s->type == MQ_NUMBER || s->type == MQ_INTEGER) {
        if (r && s->type == MQ_INTEGER)
            luaL_error(L, "%s: %s: expected a whole number, got a random input (only "
                          "real-valued parameters take one)", m->label, s->name);
        if (t != LUA_TNUMBER && !r)
            luaL_error(L, "%s: %s: expected a number, got %s", m->label, s->name,
                       luaL_typename(L, idx));
        v = lua_newuserdatauv(L, sizeof(double), 0);
        v[0] = r ? lbind_random_nominal(r) : lua_tonumber(L, idx);
        if (r) {
            lua_pushvalue(L, idx);
            lua_rawseti(L, bind, 1);
        }
        *count = 1;
        return v;
    }
    if (t != LUA_TTABLE)
        luaL_error(L, "%s: %s: expected a table of %s%d numbers, got %s", m->label, s->name,
                   s->type == MQ_TABLE ? "rows of " : "", s->size,
                   r ? "a random input (only real-valued parameters take one)"
                     : luaL_typename(L, idx));
    int cols = s->size,
        rows = s->type == MQ_TABLE ? (int)lbind_array_len(L, idx, m->label, s->name) : 1;
    v = lua_newuserdatauv(L, sizeof(double) * (size_t)(rows * cols + 1), 0);
    if (s->type == MQ_VECTOR && (s->flags & MQ_LEADING)) {
        int given = (int)luaL_len(L, idx);
        if (given > cols)
            luaL_error(L, "%s: %s: expected a table of at most %d numbers, got %d", m->label,
                       s->name, cols, given);
        for (int k = given + 1; k <= cols; k++) {
            if (lua_rawgeti(L, idx, k) != LUA_TNIL)
                luaL_error(L, "%s: %s[%d]: expected the leading elements without a gap, got "
                           "element %d after %d", m->label, s->name, k, k, given);
            lua_pop(L, 1);
        }
        lbind_array_len(L, idx, m->label, s->name); /* nor a key beyond them */
        for (int k = given; k < cols; k++)
            v[k] = s->defs ? s->defs[k] : s->def;
        read_row(L, m, idx, s->name, given, v, bind);
    } else if (s->type == MQ_VECTOR) {
        read_row(L, m, idx, s->name, cols, v, bind);
    }
    for (int row = 1; s->type == MQ_TABLE && row <= rows; row++) {
        char field[96];
        snprintf(field, sizeof field, "%s[%d]", s->name, row);
        if (lua_geti(L, idx, row) != LUA_TTABLE)
            luaL_error(L, "%s: %s: expected a row of %d numbers, got %s", m->label, field, cols,
                       luaL_typename(L, -1));
        read_row(L, m, lua_gettop(L), field, cols, v + (row - 1) * cols, 0);
        lua_pop(L, 1);
    }
    *count = rows * cols;
    return v;
}

/* Set parameter i of the model at midx from the Lua value at idx, or raise
 * an error naming the field, what was expected and what was given. Its
 * random inputs replace the former ones. */
static void set_param(lua_State *L, int midx, int i, int idx)
{
    model *m = lua_touserdata(L, midx);
    const mq_param *s = &mq_params_schema(m->p)->params[i];
    mq_error err;
    mq_errcode rc;
    idx = lua_absindex(L, idx);
    lua_newtable(L); /* the parameter's random inputs, by element */
    int bind = lua_gettop(L);
    if (s->type == MQ_CHOICE) {
        if (lua_type(L, idx) != LUA_TSTRING)
            luaL_error(L, "%s: %s: expected a string (one of '%s'), got %s", m->label, s->name,
                       s->choices, lbind_test_random(L, idx) ? "a random input"
                                                             : luaL_typename(L, idx));
        rc = mq_params_set_choice(m->p, i, lbind_text(L, idx, m->label, s->name), &err);
    } else {
        int n;
        double *v = read_value(L, m, s, idx, bind, &n);
        rc = mq_params_set(m->p, i, v, n, &err);
        lua_pop(L, 1);
    }
    if (rc != MQ_OK)
        model_error(L, m, err.msg);
    lua_getiuservalue(L, midx, UV_BINDINGS);
    lua_pushnil(L);
    if (lua_next(L, bind)) {
        lua_pop(L, 2);
        lua_pushvalue(L, bind);
    } else {
        lua_pushnil(L);
    }
    lua_rawseti(L, -2, i + 1);
    lua_pop(L, 2);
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

void lbind_set_params(lua_State *L, int midx, int idx, const char *const *skip)
{
    model *m = lua_touserdata(L, midx);
    idx = lua_absindex(L, idx);
    if (lua_getfield(L, idx, "preset") != LUA_TNIL) {
        mq_error err;
        if (!lua_isstring(L, -1))
            luaL_error(L, "%s: preset: expected a string, got %s", m->label,
                       luaL_typename(L, -1));
        if (mq_params_apply_preset(m->p, lbind_text(L, -1, m->label, "preset"), &err) != MQ_OK)
            model_error(L, m, err.msg);
    }
    lua_pop(L, 1);
    lua_pushnil(L);
    while (lua_next(L, idx)) {
        if (lua_type(L, -2) != LUA_TSTRING)
            luaL_error(L, "%s: parameters are named by strings, got the %s key [%s]", m->label,
                       luaL_typename(L, -2), luaL_tolstring(L, -2, NULL));
        const char *key = lbind_text(L, -2, m->label, "parameter name");
        int skipped = strcmp(key, "preset") == 0;
        for (const char *const *s = skip; s && *s && !skipped; s++)
            skipped = strcmp(key, *s) == 0;
        if (!skipped)
            set_param(L, midx, param_index(L, m, key), -1);
        lua_pop(L, 1);
    }
}

void lbind_set_named(lua_State *L, int midx, const char *name, int idx)
{
    set_param(L, midx, param_index(L, lua_touserdata(L, midx), name), idx);
}

model *lbind_push_model(lua_State *L, const mq_component *c, const mq_schema *schema,
                        const char *label, int reg_idx)
{
    reg_idx = reg_idx ? lua_absindex(L, reg_idx) : 0;
    model *m = lua_newuserdatauv(L, sizeof *m, UV_COUNT);
    m->c = c;
    m->label = c ? c->name : label;
    m->p = NULL;
    luaL_setmetatable(L, MODEL_T);
    if (reg_idx) {
        lua_pushvalue(L, reg_idx);
        lua_setiuservalue(L, -2, UV_REGISTRY);
    }
    lua_newtable(L);
    lua_setiuservalue(L, -2, UV_BINDINGS);
    m->p = mq_params_new(c ? &c->schema : schema);
    if (!m->p)
        luaL_error(L, "%s: out of memory", m->label);
    return m;
}

void lbind_model_bindings(lua_State *L, int midx)
{
    lua_getiuservalue(L, midx, UV_BINDINGS);
}

int lbind_model_new(lua_State *L)
{
    const mq_component *c = lua_touserdata(L, lua_upvalueindex(2));
    lbind_check_args(L, 0, 1, c->name, "{ parameters }");
    lbind_opt_table(L, 1, c->name, "parameters");
    lbind_push_model(L, c, NULL, NULL, lua_upvalueindex(1));
    if (lua_istable(L, 1))
        lbind_set_params(L, lua_gettop(L), 1, NULL);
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
    push_param(L, 1, param_index(L, m, lbind_text(L, 2, m->label, "parameter name")));
    return 1;
}

static int model_newindex(lua_State *L)
{
    model *m = lbind_check_model(L, 1);
    lbind_set_named(L, 1, lbind_text(L, 2, m->label, "parameter name"), 3);
    return 0;
}

/* Append text to the parts list at idx (its length in *n). */
static void append(lua_State *L, int idx, int *n, const char *text)
{
    lua_pushstring(L, text);
    lua_rawseti(L, idx, ++*n);
}

/* Append the Lua value at v (number, random input, string or table of
 * those) to the parts list at idx as text. */
static void append_value(lua_State *L, int idx, int *n, int v)
{
    random_input *r = lbind_test_random(L, v);
    if (r) {
        lbind_push_random_string(L, r);
        lua_rawseti(L, idx, ++*n);
    } else if (lua_istable(L, v)) {
        int len = (int)luaL_len(L, v);
        append(L, idx, n, "{");
        for (int k = 1; k <= len; k++) {
            if (k > 1)
                append(L, idx, n, ", ");
            lua_rawgeti(L, v, k);
            append_value(L, idx, n, lua_gettop(L));
            lua_pop(L, 1);
        }
        append(L, idx, n, "}");
    } else if (lua_type(L, v) == LUA_TNUMBER) {
        char num[32];
        snprintf(num, sizeof num, "%.6g", lua_tonumber(L, v));
        append(L, idx, n, num);
    } else {
        append(L, idx, n, luaL_tolstring(L, v, NULL));
        lua_pop(L, 1);
    }
}

/* "quadrotor plant {mass = 0.429, ...}" */
static int model_tostring(lua_State *L)
{
    model *m = lbind_check_model(L, 1);
    const mq_schema *s = mq_params_schema(m->p);
    lua_newtable(L);
    int parts = lua_gettop(L), n = 0;
    lua_pushfstring(L, "%s %s {", m->label, m->c ? mq_kind_name(m->c->kind) : "settings");
    lua_rawseti(L, parts, ++n);
    for (int i = 0; i < s->nparams; i++) {
        lua_pushfstring(L, "%s%s = ", i ? ", " : "", s->params[i].name);
        lua_rawseti(L, parts, ++n);
        push_param(L, 1, i);
        append_value(L, parts, &n, lua_gettop(L));
        lua_pop(L, 1);
    }
    append(L, parts, &n, "}");
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int k = 1; k <= n; k++) {
        lua_rawgeti(L, parts, k);
        luaL_addvalue(&b);
    }
    luaL_pushresult(&b);
    return 1;
}

/* __complete: the parameter names, for TAB completion. */
static int model_complete(lua_State *L)
{
    const mq_schema *s = mq_params_schema(lbind_check_model(L, 1)->p);
    lua_newtable(L);
    for (int i = 0; i < s->nparams; i++) {
        lua_pushstring(L, s->params[i].name);
        lua_rawseti(L, -2, i + 1);
    }
    return 1;
}

void lbind_model_metatable(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__gc", model_gc },
        { "__index", model_index },   { "__newindex", model_newindex },
        { "__tostring", model_tostring }, { "__complete", model_complete }, { NULL, NULL },
    };
    luaL_newmetatable(L, MODEL_T);
    luaL_setfuncs(L, meta, 0);
    lua_pop(L, 1);
}
