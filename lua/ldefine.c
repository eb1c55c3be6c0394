/*
 * ldefine.c - disturbances written in Lua:
 *
 *   uq.disturbance.define { name = "wind", doc = "...",
 *     params = { { name = "force", default = { 0, 0, 0 }, unit = "N", min = -100, max = 100,
 *                  doc = "..." }, ... },
 *     force = function(t, state, p) return fx, fy, fz [, tx, ty, tz [, wx, wy, wz]] end }
 *
 * makes a component at run time: its schema comes from `params` (a number
 * default makes a number parameter, a table default a vector), it passes
 * the registry's checks like a plugin, and uq.disturbance.<name> builds its
 * models, random inputs included. At every RK4 stage the core calls
 * `force` with the time, the state ({ t, r, v }: position and velocity in
 * the ground frame, the first six states of every plant) and the parameter
 * values by name; it must return 3, 6 or 9 finite numbers
 * (force in the ground frame, N; torque in the body frame, N m; wind in the
 * ground frame, m/s), or the run fails naming the model. Lua runs on one
 * thread: an ensemble with a model written in Lua runs on the calling
 * thread only.
 *
 * No Lua error crosses the core: every Lua call an instance makes runs
 * under lua_pcall, on the Lua thread the run that made it owns
 * (env->context, from lbind_push_run_state), and an error becomes the
 * create's or the eval's failure, whose message names the model.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "lcomponents.h"
#include "ldefine.h"
#include "lfunction.h"
#include "lutil.h"

#define LUAMODEL_T "mavuq.luamodel"
#define LUAMODELS_KEY "mavuq.luamodels" /* component pointer -> its userdata */
#define LUACODE_KEY "mavuq.luacode"     /* component pointer -> the digest of its code */

/* A component made in Lua: its descriptor, schema and strings, and the Lua
 * function it calls. */
typedef struct {
    mq_component component;
    lbind_model_params schema;
    int force_ref;
    char name[LBIND_NAME_SIZE], doc[LBIND_DOC_SIZE];
} lua_model;

/* An instance: the parameter values as a Lua table, and the state table
 * handed to force, both kept in the Lua registry; L is the run's own Lua
 * thread (env->context), which outlives the instance. */
typedef struct {
    const lua_model *model;
    lua_State *L;
    int params_ref, state_ref;
} lua_instance;

lua_State *lbind_push_run_state(lua_State *L)
{
    return lua_newthread(L);
}

void lbind_push_values(lua_State *L, const mq_param *params, int np, const mq_value *p)
{
    lua_createtable(L, 0, np);
    for (int i = 0; i < np; i++) {
        if (params[i].type == MQ_NUMBER) {
            lua_pushnumber(L, p[i].v[0]);
        } else {
            lua_createtable(L, p[i].n, 0);
            for (int k = 0; k < p[i].n; k++) {
                lua_pushnumber(L, p[i].v[k]);
                lua_rawseti(L, -2, k + 1);
            }
        }
        lua_setfield(L, -2, params[i].name);
    }
}

/* Make the tables of the instance (light userdata at 1) from the values
 * (light userdata at 2); run under lua_pcall, so that an error (out of
 * memory) becomes the create's failure instead of unwinding the core. */
static int make_tables(lua_State *L)
{
    lua_instance *in = lua_touserdata(L, 1);
    const mq_value *p = lua_touserdata(L, 2);
    const lua_model *m = in->model;
    lbind_push_values(L, m->schema.params, m->component.schema.nparams, p);
    in->params_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    lua_createtable(L, 0, 3);
    lua_createtable(L, 3, 0);
    lua_setfield(L, -2, "r");
    lua_createtable(L, 3, 0);
    lua_setfield(L, -2, "v");
    in->state_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    return 0;
}

/* Release the instance's references. luaL_unref only moves existing
 * entries of the registry's array part: it neither allocates nor calls a
 * metamethod, so it cannot raise. */
static void destroy(void *self)
{
    lua_instance *in = self;
    luaL_unref(in->L, LUA_REGISTRYINDEX, in->params_ref);
    luaL_unref(in->L, LUA_REGISTRYINDEX, in->state_ref);
    free(in);
}

lua_State *lbind_model_thread(const mq_env *env, char *err, size_t errlen)
{
    if (!env->context)
        env->host->error(err, errlen, "a model written in Lua runs only in ensembles and runs "
                         "started from Lua");
    return env->context;
}

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    const lua_model *m = component->data;
    lua_State *L = lbind_model_thread(env, err, errlen);
    if (!L)
        return NULL;
    lua_instance *in = malloc(sizeof *in);
    if (!in) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    *in = (lua_instance){ m, L, LUA_NOREF, LUA_NOREF };
    lua_pushcfunction(L, make_tables);
    lua_pushlightuserdata(L, in);
    lua_pushlightuserdata(L, (void *)p);
    if (lua_pcall(L, 2, 0, 0) != LUA_OK) {
        char text[MQ_ERRMSG_SIZE];
        lbind_error_text(L, -1, text, sizeof text);
        env->host->error(err, errlen, "%s: %s", m->name, text);
        lua_pop(L, 1);
        destroy(in);
        return NULL;
    }
    return in;
}

void lbind_fill_vector(lua_State *L, int idx, const char *key, const double *v, int n)
{
    idx = lua_absindex(L, idx);
    if (lua_getfield(L, idx, key) != LUA_TTABLE) { /* the model replaced it */
        lua_pop(L, 1);
        lua_createtable(L, n, 0);
        lua_pushvalue(L, -1);
        lua_setfield(L, idx, key);
    }
    for (int a = 0; a < n; a++) {
        lua_pushnumber(L, v[a]);
        lua_rawseti(L, -2, a + 1);
    }
    lua_pop(L, 1);
}

/* Fill the state table on top from x: the time, position and velocity. */
static void fill_state(lua_State *L, double t, const double *x)
{
    lua_pushnumber(L, t);
    lua_setfield(L, -2, "t");
    lbind_fill_vector(L, -1, "r", x + MQ_X_R, 3);
    lbind_fill_vector(L, -1, "v", x + MQ_X_V, 3);
}

/* What eval hands call_force. */
typedef struct {
    const lua_instance *in;
    double t;
    const double *x;
    double v[9];
} force_call;

/* Call force(t, state, p) for the force_call (light userdata at 1) and
 * read its 3, 6 or 9 finite numbers; run under lua_pcall: any error, the
 * model's own or a bad result, becomes the message of the failure. */
static int call_force(lua_State *L)
{
    force_call *fc = lua_touserdata(L, 1);
    const lua_instance *in = fc->in;
    lua_settop(L, 0);
    lua_rawgeti(L, LUA_REGISTRYINDEX, in->model->force_ref);
    lua_pushnumber(L, fc->t);
    lua_rawgeti(L, LUA_REGISTRYINDEX, in->state_ref);
    fill_state(L, fc->t, fc->x);
    lua_rawgeti(L, LUA_REGISTRYINDEX, in->params_ref);
    lua_call(L, 3, LUA_MULTRET);
    int n = lua_gettop(L);
    if (n != 3 && n != 6 && n != 9) {
        lua_pushfstring(L, "expected 3, 6 or 9 numbers (fx, fy, fz [, tx, ty, tz [, wx, wy, "
                           "wz]]), got %d values", n);
        return lua_error(L);
    }
    memset(fc->v, 0, sizeof fc->v);
    for (int k = 0; k < n; k++) {
        int isnum;
        fc->v[k] = lua_tonumberx(L, k + 1, &isnum);
        if (!isnum || !isfinite(fc->v[k])) {
            lua_pushfstring(L, "value %d: expected a finite number, got %s", k + 1,
                            isnum ? (isnan(fc->v[k]) ? "nan" : "inf") : luaL_typename(L, k + 1));
            return lua_error(L);
        }
    }
    return 0;
}

/* How deep calls of models written in Lua nest: a force that runs a
 * scenario whose model runs one... Each run has a Lua thread of its own,
 * which Lua's own count of C calls does not follow, so without this bound
 * the recursion would overflow the C stack. */
enum { MAX_NESTING = 8 };
static int nesting;

int lbind_call_model(lua_State *L, lua_CFunction f, void *ud, const char *name,
                     const char *what, char *err, size_t errlen)
{
    if (nesting >= MAX_NESTING) {
        snprintf(err, errlen, "%s: %s: runs nested %d deep (a run inside a model's %s inside a "
                 "run ...): refused", name, what, nesting + 1, what);
        return -1;
    }
    lua_pushcfunction(L, f);
    lua_pushlightuserdata(L, ud);
    nesting++;
    int status = lua_pcall(L, 1, 0, 0);
    nesting--;
    if (status != LUA_OK) {
        char text[MQ_ERRMSG_SIZE];
        lbind_error_text(L, -1, text, sizeof text);
        snprintf(err, errlen, "%s: %s: %s", name, what, text);
        lua_pop(L, 1);
        return -1;
    }
    return 0;
}

static int eval(void *self, double t, const double *x, mq_wrench *out, char *err, size_t errlen)
{
    const lua_instance *in = self;
    force_call fc = { in, t, x, { 0 } };
    if (lbind_call_model(in->L, call_force, &fc, in->model->name, "force", err, errlen) != 0)
        return -1;
    for (int a = 0; a < 3; a++) {
        out->force[a] = fc.v[a];
        out->torque[a] = fc.v[3 + a];
        out->wind[a] = fc.v[6 + a];
    }
    return 0;
}

static const mq_disturbance_ops ops = {
    .size = sizeof ops, .create = create, .destroy = destroy, .eval = eval,
};

const char *lbind_string_field(lua_State *L, int idx, const char *key, const char *def,
                               size_t cap, const char *where, const char *fn)
{
    int t = lua_getfield(L, idx, key);
    const char *s = def;
    if (t != LUA_TNIL) {
        if (t != LUA_TSTRING)
            luaL_error(L, "%s: %s%s: expected a string, got %s", fn, where, key,
                       lua_typename(L, t));
        char what[64];
        snprintf(what, sizeof what, "%s%s", where, key);
        s = lbind_text(L, -1, fn, what);
    }
    if (!s)
        luaL_error(L, "%s: %s%s: expected a string, got nil", fn, where, key);
    if (strlen(s) >= cap)
        luaL_error(L, "%s: %s%s: expected at most %d characters", fn, where, key, (int)cap - 1);
    lua_pop(L, 1);
    return s;
}

double lbind_number_field(lua_State *L, int idx, const char *key, double def,
                          const char *where, const char *fn)
{
    int t = lua_getfield(L, idx, key);
    double x = def;
    if (t == LUA_TNUMBER)
        x = lua_tonumber(L, -1);
    else if (t != LUA_TNIL)
        luaL_error(L, "%s: %s%s: expected a number, got %s", fn, where, key, lua_typename(L, t));
    lua_pop(L, 1);
    return x;
}

void lbind_read_name(lua_State *L, char name[LBIND_NAME_SIZE], char doc[LBIND_DOC_SIZE],
                     const char *default_doc, const char *fn)
{
    strcpy(name, lbind_string_field(L, 1, "name", NULL, LBIND_NAME_SIZE, "", fn));
    strcpy(doc, lbind_string_field(L, 1, "doc", default_doc, LBIND_DOC_SIZE, "", fn));
}

/* Read params[i] (a table at idx) into entry i of the schema. */
static void read_param(lua_State *L, lbind_model_params *m, int i, int idx, const char *fn)
{
    char where[32];
    snprintf(where, sizeof where, "params[%d].", i + 1);
    mq_param *p = &m->params[i];
    strcpy(m->name[i], lbind_string_field(L, idx, "name", NULL, sizeof m->name[i], where, fn));
    char what[96];
    mq_error err;
    snprintf(what, sizeof what, "%s: %sname", fn, where);
    if (mq_name_check(what, m->name[i], sizeof m->name[i] - 1, &err) != MQ_OK)
        luaL_error(L, "%s", err.msg);
    strcpy(m->unit[i], lbind_string_field(L, idx, "unit", "", sizeof m->unit[i], where, fn));
    strcpy(m->doc[i], lbind_string_field(L, idx, "doc", "", sizeof m->doc[i], where, fn));
    *p = (mq_param){ m->name[i], MQ_NUMBER, 1, 0, NULL, 0,
                     lbind_number_field(L, idx, "min", -HUGE_VAL, where, fn),
                     lbind_number_field(L, idx, "max", HUGE_VAL, where, fn), 0, m->unit[i], NULL,
                     m->doc[i] };
    int t = lua_getfield(L, idx, "default");
    if (t == LUA_TNUMBER) {
        p->def = lua_tonumber(L, -1);
    } else if (t == LUA_TTABLE) {
        snprintf(what, sizeof what, "%sdefault", where);
        lua_Integer n = lbind_array_len(L, -1, fn, what);
        if (n < 1 || n > 16)
            luaL_error(L, "%s: %sdefault: expected 1 to 16 numbers, got %I", fn, where, n);
        for (int k = 0; k < (int)n; k++) {
            if (lua_geti(L, -1, k + 1) != LUA_TNUMBER)
                luaL_error(L, "%s: %sdefault[%d]: expected a number, got %s", fn, where, k + 1,
                           luaL_typename(L, -1));
            m->defs[i][k] = lua_tonumber(L, -1);
            lua_pop(L, 1);
        }
        p->type = MQ_VECTOR;
        p->size = (int)n;
        p->defs = m->defs[i];
    } else {
        luaL_error(L, "%s: %sdefault: expected a number or a table of numbers, got %s", fn,
                   where, lua_typename(L, t));
    }
    lua_pop(L, 1);
}

int lbind_read_params(lua_State *L, int def_idx, int first, lbind_model_params *m,
                      const char *fn)
{
    int np = 0;
    if (lua_getfield(L, def_idx, "params") == LUA_TTABLE) {
        lua_Integer len = lbind_array_len(L, -1, fn, "params");
        if (len > LBIND_MAX_PARAMS - first)
            luaL_error(L, "%s: params: expected at most %d, got %I", fn,
                       LBIND_MAX_PARAMS - first, len);
        np = (int)len;
        for (int i = 0; i < np; i++) {
            if (lua_geti(L, -1, i + 1) != LUA_TTABLE)
                luaL_error(L, "%s: params[%d]: expected a table, got %s", fn, i + 1,
                           luaL_typename(L, -1));
            read_param(L, m, first + i, lua_gettop(L), fn);
            lua_pop(L, 1);
        }
    } else if (!lua_isnil(L, -1)) {
        luaL_error(L, "%s: params: expected a table, got %s", fn, luaL_typename(L, -1));
    }
    lua_pop(L, 1);
    return first + np;
}

static void push_code(lua_State *L, const char *name);

const mq_component *lbind_register_model(lua_State *L, int reg_idx, mq_component *c,
                                         int ud_idx, const char *fn)
{
    registry_box *rb = lua_touserdata(L, reg_idx);
    mq_error err;
    char origin[80];
    snprintf(origin, sizeof origin, "lua:%s", c->name);
    if (mq_registry_add(rb->reg, c, origin, &err) != MQ_OK)
        luaL_error(L, "%s: %s", fn, err.msg);
    /* what the registry holds: c, or a thrust-vector controller's adapter */
    mq_kind kind = c->kind == MQ_KIND_THRUST_CONTROLLER ? MQ_KIND_CONTROLLER : c->kind;
    const mq_component *held = mq_registry_find(rb->reg, kind, c->name, &err);
    luaL_getsubtable(L, LUA_REGISTRYINDEX, LUAMODELS_KEY);
    lua_pushlightuserdata(L, (void *)held);
    lua_pushvalue(L, ud_idx);
    lua_rawset(L, -3);
    lua_pop(L, 1);
    push_code(L, c->name);
    luaL_getsubtable(L, LUA_REGISTRYINDEX, LUACODE_KEY);
    lua_pushlightuserdata(L, (void *)held);
    lua_pushvalue(L, -3);
    lua_rawset(L, -3);
    lua_pop(L, 2);
    lbind_add_constructor(L, reg_idx, held);
    return held;
}

static int compare_names(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Push the text of the code of the definition at index 1 (the model
 * `name`): a line with the digest of each of its functions' bytecode, in
 * the order of their keys. */
static void push_code(lua_State *L, const char *name)
{
    enum { MAX_FUNCTIONS = 32 };
    const char *keys[MAX_FUNCTIONS];
    int n = 0;
    lua_pushnil(L);
    while (lua_next(L, 1)) {
        if (lua_type(L, -2) == LUA_TSTRING && lua_isfunction(L, -1) && n < MAX_FUNCTIONS)
            keys[n++] = lua_tostring(L, -2); /* kept alive by the definition */
        lua_pop(L, 1);
    }
    qsort(keys, (size_t)n, sizeof *keys, compare_names);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int k = 0; k < n; k++) {
        lua_getfield(L, 1, keys[k]);
        uint64_t h;
        int dumped = lbind_bytecode_digest(L, -1, &h);
        lua_pop(L, 1);
        lua_pushfstring(L, "lua model %s: %s ", name, keys[k]);
        luaL_addvalue(&b);
        char line[48];
        if (dumped)
            snprintf(line, sizeof line, "bytecode %016llx\n", (unsigned long long)h);
        else
            snprintf(line, sizeof line, "a C function\n");
        luaL_addstring(&b, line);
    }
    luaL_pushresult(&b);
}

void lbind_push_model_code(lua_State *L, const mq_component *c)
{
    if (lua_getfield(L, LUA_REGISTRYINDEX, LUACODE_KEY) != LUA_TTABLE) {
        lua_pop(L, 1);
        lua_pushliteral(L, "");
        return;
    }
    lua_pushlightuserdata(L, (void *)c);
    if (lua_rawget(L, -2) != LUA_TSTRING) {
        lua_pop(L, 1);
        lua_pushliteral(L, "");
    }
    lua_remove(L, -2);
}

/* uq.disturbance.define{ name=, doc=, params=, force= } -> the constructor */
static int define(lua_State *L)
{
    const char *fn = "uq.disturbance.define";
    lbind_check_table(L, 1, fn, "definition");
    lua_model *m = lua_newuserdatauv(L, sizeof *m, 0);
    memset(m, 0, sizeof *m);
    int ud = lua_gettop(L);
    lbind_read_name(L, m->name, m->doc, "a disturbance written in Lua", fn);
    int np = lbind_read_params(L, 1, 0, &m->schema, fn);
    if (lua_getfield(L, 1, "force") != LUA_TFUNCTION)
        return luaL_error(L, "%s: force: expected a function(t, state, p), got %s", fn,
                          luaL_typename(L, -1));
    m->component = (mq_component){ MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, m->name,
                                   "lua", m->doc, { m->schema.params, np, NULL, 0 },
                                   { .disturbance = &ops }, m };
    lbind_register_model(L, lua_upvalueindex(1), &m->component, ud, fn);
    /* registered: from here on the model lives as long as the state */
    m->force_ref = luaL_ref(L, LUA_REGISTRYINDEX); /* pops force */
    lua_getfield(L, LUA_REGISTRYINDEX, MODULE_KEY);
    lua_getfield(L, -1, "disturbance");
    lua_getfield(L, -1, m->name);
    return 1;
}

int lbind_is_lua_model(lua_State *L, const mq_component *c)
{
    if (!c)
        return 0;
    if (lua_getfield(L, LUA_REGISTRYINDEX, LUAMODELS_KEY) != LUA_TTABLE) {
        lua_pop(L, 1);
        return 0;
    }
    lua_pushlightuserdata(L, (void *)c);
    int found = lua_rawget(L, -2) != LUA_TNIL;
    lua_pop(L, 2);
    return found;
}

void lbind_define_functions(lua_State *L, int reg_idx)
{
    lua_getfield(L, -1, "disturbance");
    lua_pushvalue(L, reg_idx);
    lua_pushcclosure(L, define, 1);
    lua_setfield(L, -2, "define");
    lua_pop(L, 1);
}
