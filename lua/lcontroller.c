/*
 * lcontroller.c - controllers written in Lua:
 *
 *   uq.controller.define { name = "pd", doc = "...", period = 0.01,
 *     commands = "thrust" (default) or "rotors",
 *     params = { { name = "kp", default = { 2, 2, 3 }, unit = "1/s^2" }, ... },
 *     init = function(p, vehicle) return { integral = { 0, 0, 0 } } end,  -- optional
 *     update = function(t, state, reference, p, vehicle, data) return fx, fy, fz end }
 *
 * makes a component at run time, as uq.disturbance.define does (schema,
 * help, random inputs bound to its parameters, the registry's checks).
 * Every `period` the core calls update with the time, the state ({ t, r,
 * v, x }: position and velocity in the ground frame, and every state of
 * the plant in its order), the mission's reference at t ({ r, v }, and
 * psi, psi_rate when the mission has headings; nil without a mission), the
 * parameter values by name (with the update
 * period, also for a thrust-vector controller whose shared parameters the
 * host reads itself) and the vehicle the
 * controller is designed for ({ mass, g, arm, J, k_f, k_tau, tau, k_w,
 * w_max }, the nominal one in an ensemble; nil for a plant without one),
 * and the run's own data: what init(p, vehicle) returned when the run made
 * its instance (each run, each sample of an ensemble, has its own, so that
 * an integrator starts at zero in every run). Instances are made per run,
 * on the worker's own Lua state in an ensemble of several threads (as for
 * a disturbance, ldefine.c), so no two runs share the data.
 *
 * commands = "thrust": a thrust-vector controller. update returns the
 * thrust vector f (N, ground frame); the host clips it to the shared
 * limits (the tilt cone, f_min, f_max cos phi_max) as pid does, holds it
 * over the period and runs the shared attitude loop and mixer; the shared
 * parameters (period, phi_max, ..., kp_attitude) come first in its schema,
 * period's default the definition's.
 *
 * commands = "rotors": update returns the plant's commands (for the
 * quadrotor its four rotor speeds, rad/s), held over the period; a
 * parameter period comes first in its schema.
 *
 * A Lua error, or results that are not that many finite numbers, stops the
 * run as failed, naming the model.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "lcomponents.h"
#include "lcopy.h"
#include "ldefine.h"
#include "lutil.h"

/* A controller made in Lua: its descriptor, schema, ops, and update. */
typedef struct {
    mq_component component;
    lbind_model_params schema;
    mq_thrust_ops thrust_ops;
    mq_controller_ops rotor_ops;
    int thrust;            /* 1: a thrust vector, 0: the plant's commands */
    int update_ref, init_ref; /* init_ref LUA_NOREF without init */
    double period;         /* the default period, s */
    char name[LBIND_NAME_SIZE], doc[LBIND_DOC_SIZE];
} lua_controller;

/* An instance: its tables in the Lua registry (parameters, state,
 * reference, vehicle) and the run's own data (init's), on the run's own
 * Lua thread L; for a controller of commands, its schedule and the
 * commands it holds. */
typedef struct {
    const lua_controller *model;
    lua_State *L;
    const mq_host *host;
    const mq_mission *mission;
    int headed;         /* the mission has headings */
    mq_thrust_limits limits;
    int nx, nu;
    int params_ref, state_ref, reference_ref, vehicle_ref, data_ref;
    long long every, step;  /* commands: an update every `every` steps; steps so far */
    double held[16];        /* commands: what the last update gave */
} lua_instance;

static void destroy(void *self)
{
    lua_instance *in = self;
    int refs[5] = { in->params_ref, in->state_ref, in->reference_ref, in->vehicle_ref,
                    in->data_ref };
    for (int i = 0; i < 5; i++)
        luaL_unref(in->L, LUA_REGISTRYINDEX, refs[i]);
    free(in);
}

/* Push a vector of n numbers. */
static void push_vector(lua_State *L, const double *v, int n)
{
    lua_createtable(L, n, 0);
    for (int k = 0; k < n; k++) {
        lua_pushnumber(L, v[k]);
        lua_rawseti(L, -2, k + 1);
    }
}

/* What make_tables builds from. */
typedef struct {
    lua_instance *in;
    const mq_value *p;
    int np;
    double period;
    const mq_vehicle *vehicle;
} table_source;

/* Make the instance's tables (from the table_source at 1); run under
 * lua_pcall, so that running out of memory fails the create. */
static int make_tables(lua_State *L)
{
    table_source *src = lua_touserdata(L, 1);
    lua_instance *in = src->in;
    lbind_push_values(L, in->model->schema.params + (in->model->thrust ? 0 : 1), src->np,
                      src->p);
    lua_pushnumber(L, src->period); /* the first parameter of both kinds, kept apart */
    lua_setfield(L, -2, "period");
    in->params_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    lua_createtable(L, 0, 4);
    in->state_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    lua_createtable(L, 0, 2);
    in->reference_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    const mq_vehicle *v = src->vehicle;
    if (v) {
        lua_createtable(L, 0, 9);
        double scalars[8] = { v->mass, v->g, v->arm, v->k_f, v->k_tau, v->tau, v->k_w, v->w_max };
        static const char *const names[8] = { "mass", "g", "arm", "k_f", "k_tau", "tau", "k_w",
                                              "w_max" };
        for (int i = 0; i < 8; i++) {
            lua_pushnumber(L, scalars[i]);
            lua_setfield(L, -2, names[i]);
        }
        push_vector(L, v->J, 3);
        lua_setfield(L, -2, "J");
        in->vehicle_ref = luaL_ref(L, LUA_REGISTRYINDEX);
    }
    return 0;
}

/* A new instance on the run's Lua thread, its tables made; NULL with err. */
static lua_instance *make_instance(const lua_controller *m, const mq_env *env,
                                   const mq_value *p, int np, double period,
                                   const mq_vehicle *vehicle, char *err, size_t errlen)
{
    lua_State *L = lbind_model_thread(env, err, errlen);
    if (!L)
        return NULL;
    if (env->nu > 16) {
        env->host->error(err, errlen, "expected a plant of at most 16 commands, got %d",
                         env->nu);
        return NULL;
    }
    lua_instance *in = calloc(1, sizeof *in);
    if (!in) {
        env->host->error(err, errlen, "out of memory");
        return NULL;
    }
    *in = (lua_instance){ .model = m, .L = L, .host = env->host, .mission = env->mission,
                          .headed = env->mission && mq_mission_has_headings(env->mission),
                          .nx = env->nx, .nu = env->nu, .params_ref = LUA_NOREF,
                          .state_ref = LUA_NOREF, .reference_ref = LUA_NOREF,
                          .vehicle_ref = LUA_NOREF, .data_ref = LUA_NOREF };
    table_source src = { in, p, np, period, vehicle };
    if (lbind_call_model(L, make_tables, &src, m->name, "create", err, errlen) != 0 ||
        lbind_call_init(L, m->init_ref, in->params_ref, in->vehicle_ref, m->name, &in->data_ref,
                        err, errlen) != 0) {
        destroy(in);
        return NULL;
    }
    return in;
}

static void *create_thrust(const mq_component *component, const mq_value *p,
                           const mq_thrust_env *env, char *err, size_t errlen)
{
    const lua_controller *m = component->data;
    lua_instance *in = make_instance(m, env->env, p, component->schema.nparams, env->period,
                                     env->vehicle, err, errlen);
    if (in)
        in->limits = env->limits;
    return in;
}

static void *create_rotors(const mq_component *component, const mq_value *p, const mq_env *env,
                           char *err, size_t errlen)
{
    const lua_controller *m = component->data;
    double period = p[0].v[0], steps = period / env->dt;
    long long every = llround(steps);
    if (every < 1 || fabs(steps - (double)every) > 1e-9 * steps) {
        env->host->error(err, errlen, "period: expected a whole number of integration steps "
                         "of dt = %g s, got %g s", env->dt, period);
        return NULL;
    }
    const mq_vehicle *v = env->nominal ? env->nominal : env->vehicle;
    lua_instance *in = make_instance(m, env, p + 1, component->schema.nparams - 1, period, v,
                                     err, errlen);
    if (in)
        in->every = every;
    return in;
}

/* What an update hands call_update, and the numbers it reads back. */
typedef struct {
    const lua_instance *in;
    double t;
    const double *x;
    int want;          /* numbers to return */
    double v[16];
} update_call;

/* Call update(t, state, reference, p, vehicle, data) for the update_call
 * (light userdata at 1) and read its numbers; run under lua_pcall. */
static int call_update(lua_State *L)
{
    update_call *uc = lua_touserdata(L, 1);
    const lua_instance *in = uc->in;
    lua_settop(L, 0);
    lbind_push_ref(L, in->model->update_ref);
    lua_pushnumber(L, uc->t);
    lua_rawgeti(L, LUA_REGISTRYINDEX, in->state_ref);
    lua_pushnumber(L, uc->t);
    lua_setfield(L, 3, "t");
    lbind_fill_vector(L, 3, "r", uc->x + MQ_X_R, 3);
    lbind_fill_vector(L, 3, "v", uc->x + MQ_X_V, 3);
    lbind_fill_vector(L, 3, "x", uc->x, in->nx);
    if (in->mission) {
        double r[3], v[3];
        in->host->mission_reference(in->mission, uc->t, r, v);
        lua_rawgeti(L, LUA_REGISTRYINDEX, in->reference_ref);
        lbind_fill_vector(L, 4, "r", r, 3);
        lbind_fill_vector(L, 4, "v", v, 3);
        if (in->headed) {
            double psi, rate;
            in->host->mission_heading(in->mission, uc->t, &psi, &rate);
            lua_pushnumber(L, psi);
            lua_setfield(L, 4, "psi");
            lua_pushnumber(L, rate);
            lua_setfield(L, 4, "psi_rate");
        }
    } else {
        lua_pushnil(L);
    }
    lua_rawgeti(L, LUA_REGISTRYINDEX, in->params_ref);
    lua_rawgeti(L, LUA_REGISTRYINDEX, in->vehicle_ref); /* nil without a vehicle */
    lua_rawgeti(L, LUA_REGISTRYINDEX, in->data_ref);    /* nil without init */
    lua_call(L, 6, LUA_MULTRET);
    int n = lua_gettop(L);
    if (n != uc->want)
        return luaL_error(L, "expected %d numbers (%s), got %d values", uc->want,
                          in->model->thrust ? "fx, fy, fz: the thrust vector in N"
                                            : "the plant's commands", n);
    for (int k = 0; k < n; k++) {
        int isnum;
        uc->v[k] = lua_tonumberx(L, k + 1, &isnum);
        if (!isnum || !isfinite(uc->v[k]))
            return luaL_error(L, "value %d: expected a finite number, got %s", k + 1,
                              isnum ? (isnan(uc->v[k]) ? "nan" : "inf")
                                    : luaL_typename(L, k + 1));
    }
    return 0;
}

static int update_thrust(void *self, double t, const double *x, double f[3], int *active,
                         char *err, size_t errlen)
{
    lua_instance *in = self;
    update_call uc = { in, t, x, 3, { 0 } };
    if (lbind_call_model(in->L, call_update, &uc, in->model->name, "update", err, errlen) != 0)
        return -1;
    memcpy(f, uc.v, 3 * sizeof(double));
    *active = in->host->thrust_clip(&in->limits, f);
    return 0;
}

static int update_rotors(void *self, double t, const double *x, double *u, double *signals,
                         char *err, size_t errlen)
{
    (void)signals;
    lua_instance *in = self;
    if (in->step++ % in->every == 0) {
        update_call uc = { in, t, x, in->nu, { 0 } };
        if (lbind_call_model(in->L, call_update, &uc, in->model->name, "update", err,
                             errlen) != 0)
            return -1;
        memcpy(in->held, uc.v, sizeof(double) * (size_t)in->nu);
    }
    memcpy(u, in->held, sizeof(double) * (size_t)in->nu);
    return 0;
}

static const lbind_option define_options[] = {
    LBIND_DEFINE_NAME("a controller written in Lua"),
    { .name = "period", .kind = OPT_NUMBER, .def = "0.01", .min = 0, .max = 10,
      .flags = OPT_MIN_OPEN, .doc = "the update period in seconds" },
    { .name = "commands", .kind = OPT_CHOICE, .def = "thrust",
      .choices = (const char *const[]){ "thrust", "rotors", NULL },
      .doc = "what update returns: a thrust vector (through the shared attitude loop), or "
             "the plant's commands" },
    { .name = "params", .kind = OPT_TABLE, .entries = &lbind_param_options,
      .doc = "its parameters, an array" },
    LBIND_DEFINE_INIT("p, vehicle"),
    { .name = "update", .kind = OPT_FUNCTION, .flags = OPT_REQUIRED,
      .doc = "update(t, state, reference, p, vehicle, data) -> the commands" },
};
enum { C_NAME, C_DOC, C_PERIOD, C_COMMANDS, C_PARAMS, C_INIT, C_UPDATE };
const lbind_options lbind_controller_define_options = {
    "uq.controller.define", "uq.controller.define{...}",
    "a controller written in Lua: a thrust vector (through the shared attitude loop) or the "
    "plant's commands", define_options, LBIND_COUNT(define_options)
};

/* uq.controller.define{ name=, doc=, period=, commands=, params=, init=,
 * update= } -> the constructor */
static int define(lua_State *L)
{
    const char *fn = lbind_controller_define_options.fn;
    lbind_check_table(L, 1, fn, "definition");
    lua_settop(L, 1);
    lua_controller *m = lua_newuserdatauv(L, sizeof *m, 0);
    memset(m, 0, sizeof *m);
    int ud = lua_gettop(L);
    int o = lbind_options_read(L, 1, &lbind_controller_define_options);
    lbind_read_name(L, o + C_NAME, m->name, m->doc);
    m->thrust = lua_tointeger(L, o + C_COMMANDS) == 0;
    m->period = lua_tonumber(L, o + C_PERIOD);
    int first = 0;
    if (!m->thrust) { /* its own period first, as the thrust controllers' comes first */
        strcpy(m->schema.name[0], "period");
        strcpy(m->schema.unit[0], "s");
        strcpy(m->schema.doc[0], "update period (a whole number of integration steps)");
        m->schema.params[0] = (mq_param){ m->schema.name[0], MQ_NUMBER, 1, m->period, NULL, 0,
                                          0, 10, MQ_MIN_OPEN, m->schema.unit[0], NULL,
                                          m->schema.doc[0] };
        first = 1;
    }
    int np = lbind_read_params(L, o + C_PARAMS, first, &m->schema, fn);
    m->thrust_ops = (mq_thrust_ops){ .size = sizeof m->thrust_ops, .default_period = m->period,
                                     .create = create_thrust, .destroy = destroy,
                                     .update = update_thrust };
    m->rotor_ops = (mq_controller_ops){ .size = sizeof m->rotor_ops, .create = create_rotors,
                                        .destroy = destroy, .update = update_rotors };
    mq_component c = { MQ_ABI_MAJOR, MQ_ABI_MINOR,
                       m->thrust ? MQ_KIND_THRUST_CONTROLLER : MQ_KIND_CONTROLLER, m->name,
                       "lua", m->doc, { m->schema.params, np, NULL, 0 }, { 0 }, m };
    if (m->thrust)
        c.ops.thrust = &m->thrust_ops;
    else
        c.ops.controller = &m->rotor_ops;
    m->component = c;
    const mq_component *held = lbind_register_model(L, lua_upvalueindex(1), &m->component, ud,
                                                    fn);
    /* registered: from here on the model lives as long as the state */
    lua_pushvalue(L, o + C_UPDATE);
    m->update_ref = luaL_ref(L, LUA_REGISTRYINDEX); /* pops update */
    m->init_ref = lbind_ref_optional(L, o + C_INIT);
    lbind_keep_ref(L, held, "update", m->update_ref);
    lbind_keep_ref(L, held, "init", m->init_ref);
    lua_getfield(L, LUA_REGISTRYINDEX, MODULE_KEY);
    lua_getfield(L, -1, "controller");
    lua_getfield(L, -1, held->name);
    return 1;
}

void lbind_controller_define(lua_State *L, int reg_idx)
{
    lua_getfield(L, -1, "controller");
    lua_pushvalue(L, reg_idx);
    lua_pushcclosure(L, define, 1);
    lua_setfield(L, -2, "define");
    lua_pop(L, 1);
}
