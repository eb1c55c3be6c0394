/*
 * lscenario.c - scenarios: a plant, a controller, no disturbance, one, or a
 * list of them (their forces, torques and winds add), an optional sensor
 * (what the controller sees), an optional waypoint mission and the
 * simulation settings; s:run() flies it. uq.simulate{...}
 * is uq.scenario{...}:run().
 *
 * A scenario refers to its models (it does not copy them): changing a
 * model's parameter changes the next run.
 *
 * The mission is a part too, its parameters those of mq_mission_schema():
 * its speed and each coordinate of its waypoints is a number or a random
 * input. The scenario keeps the nominal mission (random inputs at their
 * nominal values), which a run flies and which sets the default duration,
 * and the random inputs as a model keeps them (lmodel.c), uservalue
 * UV_MISSION: bindings[MQ_MISSION_SPEED + 1] = { [1] = input },
 * bindings[MQ_MISSION_WAYPOINTS + 1] = { [3 (i - 1) + k] = input } for
 * coordinate k of point i, bindings[MQ_MISSION_HEADINGS + 1] = { [i] =
 * input } for the heading of point i.
 */
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "ldefine.h"
#include "linterrupt.h"
#include "lrandom.h"
#include "lrun.h"
#include "lscenario.h"
#include "lutil.h"

/* Uservalues of a scenario userdata. */
enum { UV_PLANT = 1, UV_CONTROLLER, UV_DISTURBANCE, UV_SETTINGS, UV_MISSION, UV_SENSOR,
       UV_COUNT = UV_SENSOR };

typedef struct {
    mq_mission *mission;
} scenario;

static const char *const own_keys[] = { "plant", "controller", "disturbance", "sensor",
                                        "waypoints", "speed", "path", "headings", NULL };

static scenario *check_scenario(lua_State *L, int idx)
{
    return lbind_check_self(L, idx, SCENARIO_T, "scenario");
}

/* Raise an error unless the value at idx is a model of kind k; role names
 * the field. */
static void check_model(lua_State *L, const char *label, int idx, const char *role, mq_kind k)
{
    model *m = luaL_testudata(L, idx, MODEL_T);
    if (!m || !m->c || m->c->kind != k)
        luaL_error(L, "%s: %s: expected a %s model (uq.%s.<name>{...}), got %s", label, role,
                   mq_kind_name(k), mq_kind_name(k),
                   m && m->c ? mq_kind_name(m->c->kind) : luaL_typename(L, idx));
}

/* Store the model of kind k at field `role` of the table at idx as uservalue
 * uv of the scenario on top. */
static void take_part(lua_State *L, const char *label, int idx, const char *role, mq_kind k,
                      int uv)
{
    lua_getfield(L, idx, role);
    check_model(L, label, -1, role, k);
    lua_setiuservalue(L, -2, uv);
}

/* Store field disturbance of the table at idx (nil, a disturbance model or
 * a list of them) as uservalue UV_DISTURBANCE of the scenario on top. */
static void take_disturbances(lua_State *L, const char *label, int idx)
{
    int t = lua_getfield(L, idx, "disturbance");
    if (t == LUA_TTABLE) {
        int n = (int)lbind_array_len(L, -1, label, "disturbance");
        if (n < 1 || n > MQ_MAX_DISTURBANCES)
            luaL_error(L, "%s: disturbance: expected a list of 1 to %d disturbance models, got "
                       "%d entries", label, MQ_MAX_DISTURBANCES, n);
        lua_createtable(L, n, 0); /* a copy: later changes to the list do not reach here */
        for (int j = 1; j <= n; j++) {
            char role[32];
            snprintf(role, sizeof role, "disturbance[%d]", j);
            lua_geti(L, -2, j);
            check_model(L, label, -1, role, MQ_KIND_DISTURBANCE);
            lua_rawseti(L, -2, j);
        }
        lua_remove(L, -2);
    } else if (t != LUA_TNIL) {
        check_model(L, label, -1, "disturbance", MQ_KIND_DISTURBANCE);
    }
    lua_setiuservalue(L, -2, UV_DISTURBANCE);
}

/* The number or random input on top of the stack (popped) as element e of
 * mission parameter param: its value, or the random input's nominal value
 * with the input kept in bindings[param + 1][e + 1] of the table at bind.
 * False, nothing popped, for any other value. */
static int take_number(lua_State *L, int bind, int param, int e, double *x)
{
    random_input *r = lbind_test_random(L, -1);
    if (!r && lua_type(L, -1) != LUA_TNUMBER)
        return 0;
    *x = r ? lbind_random_nominal(r) : lua_tonumber(L, -1);
    if (!r) {
        lua_pop(L, 1);
        return 1;
    }
    if (lua_rawgeti(L, bind, param + 1) == LUA_TNIL) {
        lua_pop(L, 1);
        lua_newtable(L);
        lua_pushvalue(L, -1);
        lua_rawseti(L, bind, param + 1);
    }
    lua_rotate(L, -2, 1); /* the input on top of its parameter's table */
    lua_rawseti(L, -2, e + 1);
    lua_pop(L, 1);
    return 1;
}

/* The mission's path named by field path of the table at idx (segments
 * when nil). */
static mq_path read_path(lua_State *L, const char *label, int idx)
{
    int type = lua_getfield(L, idx, "path");
    if (type == LUA_TNIL) {
        lua_pop(L, 1);
        return MQ_PATH_SEGMENTS;
    }
    if (type != LUA_TSTRING)
        luaL_error(L, "%s: path: expected a string ('segments' or 'minimum_snap'), got %s",
                   label, lua_typename(L, type));
    mq_params *p = mq_params_new(mq_mission_schema());
    mq_error err = { 0 };
    if (!p || mq_params_set_choice(p, MQ_MISSION_PATH, lua_tostring(L, -1), &err) != MQ_OK) {
        mq_params_free(p);
        luaL_error(L, "%s: %s", label, p ? err.msg : "path: out of memory");
    }
    mq_path path = (mq_path)mq_params_get(p, MQ_MISSION_PATH).v[0];
    mq_params_free(p);
    lua_pop(L, 1);
    return path;
}

/* The headings of field headings of the table at idx, their random inputs
 * kept in the table at bind: a new userdata of their numbers pushed (deg),
 * their count in *n, 0 when the field is nil. */
static const double *read_headings(lua_State *L, const char *label, int idx, int bind, int *n)
{
    int type = lua_getfield(L, idx, "headings");
    *n = 0;
    if (type == LUA_TNIL) {
        lua_pop(L, 1);
        return NULL;
    }
    if (type != LUA_TTABLE)
        luaL_error(L, "%s: headings: expected a list of angles (deg), one per waypoint, got %s",
                   label, lua_typename(L, type));
    int list = lua_gettop(L);
    *n = (int)lbind_array_len(L, list, label, "headings");
    double *h = lua_newuserdatauv(L, sizeof(double) * (size_t)(*n > 0 ? *n : 1), 0);
    for (int i = 1; i <= *n; i++) {
        lua_geti(L, list, i);
        if (!take_number(L, bind, MQ_MISSION_HEADINGS, i - 1, &h[i - 1]))
            luaL_error(L, "%s: headings[%d]: expected a number (deg) or a random input, got %s",
                       label, i, luaL_typename(L, -1));
    }
    lua_remove(L, list);
    return h;
}

/* The nominal mission from fields waypoints, speed, path and headings of
 * the table at idx, its random inputs' table pushed; NULL, nil pushed, when
 * there are no waypoints. */
static mq_mission *read_mission(lua_State *L, const char *label, int idx)
{
    int tw = lua_getfield(L, idx, "waypoints"), ts = lua_getfield(L, idx, "speed");
    if (tw == LUA_TNIL) {
        if (ts != LUA_TNIL)
            luaL_error(L, "%s: speed: given without waypoints", label);
        static const char *const others[] = { "path", "headings" };
        for (int i = 0; i < 2; i++)
            if (lua_getfield(L, idx, others[i]) != LUA_TNIL)
                luaL_error(L, "%s: %s: given without waypoints", label, others[i]);
        lua_pop(L, 4);
        lua_pushnil(L);
        return NULL;
    }
    mq_path path = read_path(L, label, idx);
    if (tw != LUA_TTABLE)
        luaL_error(L, "%s: waypoints: expected a table of points {x, y, z}, got %s", label,
                   lua_typename(L, tw));
    int wp = lua_absindex(L, -2), n = (int)lbind_array_len(L, wp, label, "waypoints");
    double *pts = lua_newuserdatauv(L, sizeof(double) * 3 * (size_t)(n > 0 ? n : 1), 0), speed;
    lua_newtable(L);
    int bind = lua_gettop(L);
    lua_pushvalue(L, wp + 1);
    if (!take_number(L, bind, MQ_MISSION_SPEED, 0, &speed))
        luaL_error(L, "%s: speed: expected a number > 0 m/s or a random input, got %s", label,
                   luaL_typename(L, -1));
    for (int i = 1; i <= n; i++) {
        int t = lua_geti(L, wp, i);
        if (t != LUA_TTABLE)
            luaL_error(L, "%s: waypoints[%d]: expected a point {x, y, z}, got %s", label, i,
                       lua_typename(L, t));
        char what[32];
        snprintf(what, sizeof what, "waypoints[%d]", i);
        if (lbind_array_len(L, -1, label, what) != 3)
            luaL_error(L, "%s: waypoints[%d]: expected a point {x, y, z}, got a table of %d "
                          "values", label, i, (int)luaL_len(L, -1));
        for (int a = 0; a < 3; a++) {
            int e = 3 * (i - 1) + a;
            lua_geti(L, -1, a + 1);
            if (!take_number(L, bind, MQ_MISSION_WAYPOINTS, e, &pts[e]))
                luaL_error(L, "%s: waypoints[%d][%d]: expected a number or a random input, got "
                           "%s", label, i, a + 1, luaL_typename(L, -1));
        }
        lua_pop(L, 1);
    }
    int nh;
    const double *h = read_headings(L, label, idx, bind, &nh);
    char msg[256];
    mq_mission *m = mq_mission_new_headings(pts, n, speed, path, h, nh, msg, sizeof msg);
    lua_pushnil(L);
    int random = lua_next(L, bind);
    lua_settop(L, bind);
    if (!m)
        luaL_error(L, "%s: %s%s", label, msg,
                   random ? " (its random inputs at their nominal values)" : "");
    lua_replace(L, wp); /* the random inputs, in place of the waypoints */
    lua_settop(L, wp);
    return m;
}

/* Push a scenario made from the table at index 1; label prefixes errors. */
static void push_scenario(lua_State *L, const char *label)
{
    lbind_check_table(L, 1, label, "settings");
    scenario *s = lua_newuserdatauv(L, sizeof *s, UV_COUNT);
    s->mission = NULL;
    luaL_setmetatable(L, SCENARIO_T);
    take_part(L, label, 1, "plant", MQ_KIND_PLANT, UV_PLANT);
    take_part(L, label, 1, "controller", MQ_KIND_CONTROLLER, UV_CONTROLLER);
    take_disturbances(L, label, 1);
    if (lua_getfield(L, 1, "sensor") != LUA_TNIL)
        check_model(L, label, -1, "sensor", MQ_KIND_SENSOR);
    lua_setiuservalue(L, -2, UV_SENSOR);
    s->mission = read_mission(L, label, 1);
    lua_setiuservalue(L, -2, UV_MISSION);
    lbind_push_model(L, NULL, mq_sim_schema(), label, lua_upvalueindex(1));
    int settings = lua_gettop(L);
    lbind_set_params(L, settings, 1, own_keys);
    if (s->mission && lua_getfield(L, 1, "duration") == LUA_TNIL) {
        double duration = mq_mission_default_duration(s->mission);
        const mq_param *limit = &mq_sim_schema()->params[MQ_SIM_DURATION];
        if (!(duration <= limit->max)) /* the user gave a speed, not this duration */
            luaL_error(L, "%s: speed: expected at least %f m/s for the %f m of the mission "
                       "(a run lasts at most %f s, and the mission takes length / speed + 3 "
                       "s), got %f m/s", label, mq_mission_length(s->mission) / (limit->max - 3),
                       mq_mission_length(s->mission), limit->max, mq_mission_speed(s->mission));
        lua_pushnumber(L, duration);
        lbind_set_named(L, settings, "duration", -1);
        lua_pop(L, 1);
    }
    if (s->mission)
        lua_pop(L, 1);
    lbind_model_bindings(L, settings);
    lua_pushnil(L);
    if (lua_next(L, -2)) {
        const mq_schema *sc = mq_sim_schema();
        int i = (int)lua_tointeger(L, -2) - 1;
        luaL_error(L, "%s: %s: expected a number, got a random input (settings take none)", label,
                   i >= 0 && i < sc->nparams ? sc->params[i].name : "setting");
    }
    lua_pop(L, 1);
    mq_error err;
    if (mq_params_check_complete(((model *)lua_touserdata(L, settings))->p, &err) != MQ_OK)
        luaL_error(L, "%s: %s (or give waypoints and speed)", label, err.msg);
    lua_setiuservalue(L, -2, UV_SETTINGS);
}

/* The model stored as uservalue uv of the scenario at idx (NULL for nil),
 * left on the stack. */
static model *part(lua_State *L, int idx, int uv)
{
    lua_getiuservalue(L, idx, uv);
    return luaL_testudata(L, -1, MODEL_T);
}

model *lbind_scenario_part(lua_State *L, int sidx, int which)
{
    check_scenario(L, sidx);
    if (which < MQ_PART_DISTURBANCE)
        return part(L, sidx, UV_PLANT + which);
    if (which == MQ_PART_SENSOR)
        return part(L, sidx, UV_SENSOR);
    int j = which - MQ_PART_DISTURBANCE;
    if (lua_getiuservalue(L, sidx, UV_DISTURBANCE) == LUA_TTABLE) {
        lua_rawgeti(L, -1, j + 1);
        lua_remove(L, -2);
    } else if (j > 0) {
        lua_pop(L, 1);
        lua_pushnil(L);
    }
    return luaL_testudata(L, -1, MODEL_T);
}

const mq_params *lbind_scenario_loop(lua_State *L, int sidx, mq_loop *loop)
{
    scenario *s = check_scenario(L, sidx);
    model *plant = part(L, sidx, UV_PLANT), *ctrl = part(L, sidx, UV_CONTROLLER);
    model *settings = part(L, sidx, UV_SETTINGS), *sensor = part(L, sidx, UV_SENSOR);
    lua_pop(L, 4); /* the scenario keeps them */
    *loop = (mq_loop){ .plant = plant->c, .plant_params = plant->p, .controller = ctrl->c,
                       .controller_params = ctrl->p, .mission = s->mission,
                       .sensor = sensor ? sensor->c : NULL,
                       .sensor_params = sensor ? sensor->p : NULL };
    for (int j = 0; j < MQ_MAX_DISTURBANCES; j++) {
        model *d = lbind_scenario_part(L, sidx, MQ_PART_DISTURBANCE + j);
        lua_pop(L, 1);
        if (!d)
            break;
        loop->disturbance[j] = d->c;
        loop->disturbance_params[j] = d->p;
        loop->ndisturbances = j + 1;
    }
    return settings->p;
}

/* Fly the scenario at idx; pushes the run (interrupted by Ctrl-C, it
 * holds what it recorded) or raises an error. */
static int run_scenario(lua_State *L, int idx, const char *label)
{
    mq_loop loop;
    const mq_params *settings = lbind_scenario_loop(L, idx, &loop);
    mq_run **slot = lbind_push_run(L);
    mq_error err;
    loop.context = lbind_push_run_state(L); /* the run's Lua models run on it */
    mq_errcode rc = mq_sim_run(&loop, settings, &lbind_interrupt, slot, &err);
    lua_pop(L, 1);
    if (rc != MQ_OK)
        return luaL_error(L, "%s: %s", label, err.msg);
    if (mq_run_get_status(*slot) == MQ_RUN_INTERRUPTED) {
        lbind_interrupt_consume(L);
        fprintf(stderr, "%s: %s; the run holds what it recorded\n", label,
                mq_run_reason(*slot));
    }
    return 1;
}

/* s:run() -> run */
static int scenario_run(lua_State *L)
{
    lbind_check_args(L, 1, 0, "scenario:run", "()");
    return run_scenario(L, 1, "scenario:run");
}

int lbind_scenario_new(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.scenario", "{ settings }");
    push_scenario(L, "scenario");
    return 1;
}

int lbind_simulate(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.simulate", "{ settings }");
    push_scenario(L, "simulate");
    return run_scenario(L, lua_gettop(L), "simulate");
}

static int scenario_gc(lua_State *L)
{
    scenario *s = check_scenario(L, 1);
    mq_mission_free(s->mission);
    s->mission = NULL;
    return 0;
}

/* Push element e of mission parameter param of the scenario at idx as
 * given: its random input, or the number x. */
static void push_mission_number(lua_State *L, int idx, int param, int e, double x)
{
    lua_getiuservalue(L, idx, UV_MISSION);
    int top = lua_gettop(L);
    if (lua_rawgeti(L, top, param + 1) == LUA_TTABLE && lua_rawgeti(L, -1, e + 1) != LUA_TNIL) {
        lua_replace(L, top);
        lua_settop(L, top);
        return;
    }
    lua_settop(L, top - 1);
    lua_pushnumber(L, x);
}

/* Push the mission's points as given, { {x, y, z}, ... }: a new table. */
static void push_waypoints(lua_State *L, int idx, const mq_mission *m)
{
    int n = mq_mission_points(m);
    lua_createtable(L, n, 0);
    for (int i = 0; i < n; i++) {
        const double *p = mq_mission_point(m, i);
        lua_createtable(L, 3, 0);
        for (int a = 0; a < 3; a++) {
            push_mission_number(L, idx, MQ_MISSION_WAYPOINTS, 3 * i + a, p[a]);
            lua_rawseti(L, -2, a + 1);
        }
        lua_rawseti(L, -2, i + 1);
    }
}

/* Push the mission's headings as given, { psi, ... } (deg): a new table,
 * or nil when it has none. */
static void push_headings(lua_State *L, int idx, const mq_mission *m)
{
    mq_value h = mq_params_get(mq_mission_params(m), MQ_MISSION_HEADINGS);
    if (h.n == 0) {
        lua_pushnil(L);
        return;
    }
    lua_createtable(L, h.n, 0);
    for (int i = 0; i < h.n; i++) {
        push_mission_number(L, idx, MQ_MISSION_HEADINGS, i, h.v[i]);
        lua_rawseti(L, -2, i + 1);
    }
}

const mq_params *lbind_scenario_mission(lua_State *L, int sidx)
{
    scenario *s = check_scenario(L, sidx);
    lua_getiuservalue(L, sidx, UV_MISSION);
    return s->mission ? mq_mission_params(s->mission) : NULL;
}

/* The name of m's path. */
static const char *path_name(const mq_mission *m)
{
    return mq_mission_path(m) == MQ_PATH_MINIMUM_SNAP ? "minimum_snap" : "segments";
}

/* s.plant, s.controller, s.disturbance, s.sensor, s.waypoints, s.speed,
 * s.headings (as given: random inputs as themselves) and s.path, a setting
 * (s.duration, s.dt, ...), or a method (upvalue 1): s:run and the
 * ensembles lensemble.c and lsobol.c add. */
static int scenario_index(lua_State *L)
{
    scenario *s = check_scenario(L, 1);
    const char *key = lbind_text(L, 2, "scenario", "field");
    static const char *const parts[] = { "plant", "controller", "disturbance" };
    for (int i = 0; i < 3; i++)
        if (strcmp(key, parts[i]) == 0) {
            if (lua_getiuservalue(L, 1, UV_PLANT + i) == LUA_TTABLE) {
                /* a list of disturbances: a copy, so that the scenario's stays checked */
                int n = (int)lua_rawlen(L, -1);
                lua_createtable(L, n, 0);
                for (int j = 1; j <= n; j++) {
                    lua_rawgeti(L, -2, j);
                    lua_rawseti(L, -2, j);
                }
            }
            return 1;
        }
    if (strcmp(key, "sensor") == 0) {
        lua_getiuservalue(L, 1, UV_SENSOR);
        return 1;
    }
    if (lua_getfield(L, lua_upvalueindex(1), key) != LUA_TNIL)
        return 1; /* a method */
    lua_pop(L, 1);
    if (strcmp(key, "waypoints") == 0 && s->mission)
        push_waypoints(L, 1, s->mission);
    else if (strcmp(key, "speed") == 0 && s->mission)
        push_mission_number(L, 1, MQ_MISSION_SPEED, 0, mq_mission_speed(s->mission));
    else if (strcmp(key, "path") == 0 && s->mission)
        lua_pushstring(L, path_name(s->mission));
    else if (strcmp(key, "headings") == 0 && s->mission)
        push_headings(L, 1, s->mission);
    else if (strcmp(key, "waypoints") == 0 || strcmp(key, "speed") == 0 ||
             strcmp(key, "path") == 0 || strcmp(key, "headings") == 0)
        lua_pushnil(L);
    else {
        model *settings = part(L, 1, UV_SETTINGS);
        mq_error err;
        if (mq_params_index(settings->p, key, &err) < 0)
            return luaL_error(L, "scenario: no field '%s' (fields: plant, controller, "
                                 "disturbance, sensor, waypoints, speed, path, headings "
                                 "and the settings; %s)", key,
                              err.msg);
        lua_getfield(L, -1, key);
    }
    return 1;
}

static int scenario_tostring(lua_State *L)
{
    scenario *s = check_scenario(L, 1);
    mq_loop loop;
    double duration = mq_params_get(lbind_scenario_loop(L, 1, &loop), MQ_SIM_DURATION).v[0];
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    lua_pushfstring(L, "scenario: plant %s, controller %s, disturbance ", loop.plant->name,
                    loop.controller->name);
    luaL_addvalue(&b);
    for (int j = 0; j < loop.ndisturbances; j++) {
        lua_pushfstring(L, "%s%s", j ? " + " : "", loop.disturbance[j]->name);
        luaL_addvalue(&b);
    }
    if (loop.ndisturbances == 0)
        luaL_addstring(&b, "none");
    if (loop.sensor) {
        lua_pushfstring(L, ", sensor %s", loop.sensor->name);
        luaL_addvalue(&b);
    }
    if (s->mission) {
        push_mission_number(L, 1, MQ_MISSION_SPEED, 0, mq_mission_speed(s->mission));
        lua_pushfstring(L, ", %d waypoints at %s m/s (path %f m%s)",
                        mq_mission_points(s->mission), luaL_tolstring(L, -1, NULL),
                        mq_mission_length(s->mission),
                        mq_mission_path(s->mission) == MQ_PATH_MINIMUM_SNAP
                            ? ", minimum_snap" : "");
        lua_replace(L, -3);
        lua_pop(L, 1);
        luaL_addvalue(&b);
    }
    lua_pushfstring(L, ", duration %f s", duration);
    luaL_addvalue(&b);
    luaL_pushresult(&b);
    return 1;
}

/* __complete: fields, settings and methods, for TAB completion. */
static int scenario_complete(lua_State *L)
{
    static const char *const names[] = { "plant", "controller", "disturbance", "sensor",
                                         "waypoints", "speed", "headings", NULL };
    const mq_schema *s = mq_sim_schema();
    const char *settings[16];
    int n = 0;
    for (int i = 0; i < s->nparams && n < 16; i++)
        settings[n++] = s->params[i].name;
    lbind_push_completion(L, SCENARIO_T, names, settings, n);
    return 1;
}

void lbind_scenario_method(lua_State *L, const char *name, lua_CFunction fn)
{
    lbind_add_method(L, SCENARIO_T, name, fn);
}

void lbind_scenario_metatable(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__gc", scenario_gc }, { "__tostring", scenario_tostring },
        { "__complete", scenario_complete }, { NULL, NULL },
    };
    luaL_newmetatable(L, SCENARIO_T);
    luaL_setfuncs(L, meta, 0);
    static const luaL_Reg methods[] = { { "run", scenario_run }, { NULL, NULL } };
    lbind_push_methods(L, SCENARIO_T, methods); /* the ensembles' are added to them */
    lua_pushcclosure(L, scenario_index, 1);
    lua_setfield(L, -2, "__index");
    lbind_read_only(L, "scenario", "set its models' parameters, or make another scenario");
    lua_pop(L, 1);
}
