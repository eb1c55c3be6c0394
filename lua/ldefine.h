/* ldefine.h - components written in Lua (private to lua/): disturbances
 * here, controllers in lcontroller.c, and what they share. */
#ifndef LDEFINE_H
#define LDEFINE_H

#include <stddef.h>

#include <lua.h>

#include "mavuq/plugin.h"

enum { LBIND_MAX_PARAMS = 32, LBIND_NAME_SIZE = 64, LBIND_DOC_SIZE = 256 };

/* The schema of a model written in Lua, with the strings it points to. */
typedef struct {
    mq_param params[LBIND_MAX_PARAMS];
    char name[LBIND_MAX_PARAMS][64], unit[LBIND_MAX_PARAMS][32], doc[LBIND_MAX_PARAMS][160];
    double defs[LBIND_MAX_PARAMS][16];
} lbind_model_params;

/* Set uq.disturbance.define in the module table on top (registry at
 * reg_idx). */
void lbind_define_functions(lua_State *L, int reg_idx);
/* True when component c was defined in Lua (then it runs on one thread). */
int lbind_is_lua_model(lua_State *L, const mq_component *c);
/* Push the text of the code of component c when it was defined in Lua (a
 * line with the digest of each of its functions' bytecode), else "": what
 * a fingerprint adds to the component's name and parameters. */
void lbind_push_model_code(lua_State *L, const mq_component *c);
/* Push a new Lua thread for a run or an ensemble to hand its models in
 * loop.context: the models written in Lua run on it. Keep it on the stack
 * while the run lasts. */
lua_State *lbind_push_run_state(lua_State *L);

/* The string field `key` of the table at idx (def when absent; NULL: it
 * is required), at most cap - 1 bytes; errors say fn and where (a prefix
 * of the field's name such as "params[2]."). */
const char *lbind_string_field(lua_State *L, int idx, const char *key, const char *def,
                               size_t cap, const char *where, const char *fn);
/* The number field `key` of the table at idx, or def. */
double lbind_number_field(lua_State *L, int idx, const char *key, double def,
                          const char *where, const char *fn);
/* The name and doc line of the definition at index 1 (a table, checked;
 * doc default_doc when absent), into name and doc. */
void lbind_read_name(lua_State *L, char name[LBIND_NAME_SIZE], char doc[LBIND_DOC_SIZE],
                     const char *default_doc, const char *fn);
/* The Lua thread a run hands its models written in Lua (env->context), or
 * NULL with err saying they run only in runs started from Lua. */
lua_State *lbind_model_thread(const mq_env *env, char *err, size_t errlen);
/* Read the definition's params (the table at def_idx) into m from entry
 * first on: { name=, default = number or {numbers}, unit=, min=, max=,
 * doc= } each; returns first plus their number. */
int lbind_read_params(lua_State *L, int def_idx, int first, lbind_model_params *m,
                      const char *fn);
/* Register c (made in Lua, its userdata at ud_idx, which then lives as
 * long as the state) in the registry at reg_idx, mark it as written in Lua
 * and add its constructor; returns the registered component (a thrust
 * controller's adapter). Raises fn's error when the registry refuses it. */
const mq_component *lbind_register_model(lua_State *L, int reg_idx, mq_component *c,
                                         int ud_idx, const char *fn);
/* Refill the table at idx's field `key` (made anew when the model replaced
 * it) with the n numbers v. */
void lbind_fill_vector(lua_State *L, int idx, const char *key, const double *v, int n);
/* Push the parameter values p of the np params as a table by name. */
void lbind_push_values(lua_State *L, const mq_param *params, int np, const mq_value *p);
/* Call f(ud) protected on L, for a model's `what` (its function's name):
 * 0, or -1 with err "<name>: <what>: <message>". Bounds how deep such calls
 * nest (a run inside a model inside a run...). */
int lbind_call_model(lua_State *L, lua_CFunction f, void *ud, const char *name,
                     const char *what, char *err, size_t errlen);

#endif
