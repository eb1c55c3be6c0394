/*
 * lbind.h - what the files of the Lua binding share (private to lua/).
 *
 * Userdata types, each with one metatable made when the module opens:
 *   mavuq.registry  the component registry; kept alive by every model
 *   mavuq.model     a component and its parameter values (also the
 *                   settings of a scenario)
 *   mavuq.scenario  plant, controller, disturbance, mission and settings
 *   mavuq.run       a finished simulation: status, channels, metrics
 *   mavuq.random    a random input (distribution and optional name)
 *   mavuq.study     the result of an ensemble: PCE or Monte Carlo moments
 */
#ifndef LBIND_H
#define LBIND_H

#include <signal.h>

#include <lauxlib.h>
#include <lua.h>

#include "mavuq/mavuq.h"
#include "mavuq/uq.h"

#define REGISTRY_T "mavuq.registry"
#define MODEL_T "mavuq.model"
#define SCENARIO_T "mavuq.scenario"
#define RUN_T "mavuq.run"
#define RANDOM_T "mavuq.random"
#define STUDY_T "mavuq.study"
#define MODULE_KEY "mavuq.module" /* the module table, in the Lua registry */

typedef struct {
    mq_registry *reg;
} registry_box;

/* A component with its parameters; for scenario settings c is NULL and
 * label names the owner in messages. */
typedef struct {
    const mq_component *c;
    const char *label;
    mq_params *p;
} model;

typedef struct {
    mq_dist dist;
    char name[64];
} random_input;

/* Raised by the program's SIGINT handler, polled by running simulations. */
extern volatile sig_atomic_t lbind_interrupt;

/* ---- completion (lmavuq.c) */
/* Push an array of the names in list (NULL-terminated), then of the n
 * strings at names (may be NULL): what __complete returns for TAB. */
void lbind_push_names(lua_State *L, const char *const *list, const char *const *names, int n);

/* The CSV writers' flags from the options table at idx ({ units = true }),
 * or a raised error naming fn and the unknown option. */
unsigned lbind_csv_flags(lua_State *L, int idx, const char *fn);

/* ---- the module (lmavuq.c) */
/* Push { kind, name, version, doc, origin } of the i-th component of reg. */
void lbind_push_info(lua_State *L, const mq_registry *reg, int i);
/* Make uq.<kind>.<name> the constructor of component c (registry at reg_idx). */
void lbind_add_constructor(lua_State *L, int reg_idx, const mq_component *c);

/* ---- progress of long runs (lprogress.c) */
typedef struct {
    int active, drawn;
    double start, last;
} lbind_progress;
void lbind_progress_start(lbind_progress *p);
/* An mq_progress_fn; ctx is an lbind_progress. */
void lbind_progress_update(void *ctx, int finished, int total);
void lbind_progress_end(lbind_progress *p);
int lbind_quiet(lua_State *L);

/* ---- help (lhelp.c) */
int lbind_help(lua_State *L);

/* ---- plugins (lplugins.c) */
int lbind_load_plugin(lua_State *L);
int lbind_plugins(lua_State *L);

/* ---- models written in Lua (ldefine.c) */
/* Set uq.disturbance.define in the module table on top (registry at reg_idx). */
void lbind_define_functions(lua_State *L, int reg_idx);
/* True when component c was defined in Lua (then it runs on one thread). */
int lbind_is_lua_model(lua_State *L, const mq_component *c);
/* Push a new Lua thread for a run or an ensemble to hand its models in
 * loop.context: the models written in Lua run on it. Keep it on the stack
 * while the run lasts. */
lua_State *lbind_push_run_state(lua_State *L);

/* ---- models (lmodel.c) */
/* Push a new model of component c holding its defaults, or a set of
 * options of schema when c is NULL (label names it in messages); reg_idx
 * (0 for none) is a registry kept alive by it. */
model *lbind_push_model(lua_State *L, const mq_component *c, const mq_schema *schema,
                        const char *label, int reg_idx);
/* The model at idx, or a raised error. */
model *lbind_check_model(lua_State *L, int idx);
/* Set every parameter of the model at midx named in the table at idx,
 * "preset" first; keys in skip (NULL-terminated, may be NULL) are left to
 * the caller. */
void lbind_set_params(lua_State *L, int midx, int idx, const char *const *skip);
/* Set parameter `name` of the model at midx from the Lua value at idx. */
void lbind_set_named(lua_State *L, int midx, const char *name, int idx);
/* Push the random-input bindings of the model at midx:
 * { [param index + 1] = { [element] = random input } }. */
void lbind_model_bindings(lua_State *L, int midx);
/* uq.<kind>.<name>{...}: upvalues are the registry and the component. */
int lbind_model_new(lua_State *L);
void lbind_model_metatable(lua_State *L);

/* ---- random inputs (lrandom.c) */
/* The random input at idx, or NULL. */
random_input *lbind_test_random(lua_State *L, int idx);
void lbind_push_random_string(lua_State *L, const random_input *r);
void lbind_random_metatable(lua_State *L);
/* Set uq.normal, uq.uniform, uq.lognormal in the table on top. */
void lbind_random_functions(lua_State *L);

/* ---- results of ensembles (lstudy.c) */
/* A result under construction owns what is attached to it (freed with it,
 * also when an error interrupts the construction). */
typedef struct {
    mq_study *study;
    int borrowed;      /* the study belongs to the result in uservalue 2 */
    mq_pce *pce;       /* NULL for Monte Carlo */
    mq_basis *basis;   /* NULL for Monte Carlo */
    double cond;       /* condition number of the regression */
    char design[16];
    double *work;      /* scratch for Monte Carlo moments */
    int ninputs;
    mq_dist dists[];   /* the stochastic space */
} study_box;
/* Push an empty result over the stochastic space (names: the input names'
 * list at names_idx); attach the study, basis and PCE to it as they come. */
study_box *lbind_push_study(lua_State *L, const char *design, int ninputs, const mq_dist *dists,
                            int names_idx);
void lbind_study_metatable(lua_State *L);

/* ---- uncertainty (luq.c) */
int lbind_scenario_inputs(lua_State *L);
int lbind_scenario_pce(lua_State *L);
int lbind_scenario_montecarlo(lua_State *L);
int lbind_pce(lua_State *L);
int lbind_montecarlo(lua_State *L);
/* r:refit{ order=, truncation= }: a PCE of another order on r's samples. */
int lbind_refit(lua_State *L);

/* ---- runs (lrun.c) */
/* Push an empty run box; *slot receives the run to own. */
mq_run **lbind_push_run(lua_State *L);
void lbind_run_metatable(lua_State *L);

/* ---- scenarios (lscenario.c) */
int lbind_scenario_new(lua_State *L);
int lbind_simulate(lua_State *L);
void lbind_scenario_metatable(lua_State *L);
/* Push the model of part MQ_PART_* of the scenario at sidx and return it
 * (NULL, nil pushed, for an absent disturbance). */
model *lbind_scenario_part(lua_State *L, int sidx, int part);
/* Fill loop from the scenario at sidx (its models stay referenced by it)
 * and return its settings. */
const mq_params *lbind_scenario_loop(lua_State *L, int sidx, mq_loop *loop);

/* ---- plots (lplot.c) */
/* Set uq.plot (tunnel, moments, sobol, histogram) in the module table on top. */
void lbind_plot_functions(lua_State *L);

#endif
