/*
 * lcheckpoint.h - ensembles saved as they run and resumed (private to
 * lua/): the option checkpoint = "run.h5" of s:montecarlo, s:pce,
 * s:surrogate, uq.pce and uq.montecarlo.
 */
#ifndef LCHECKPOINT_H
#define LCHECKPOINT_H

#include <lua.h>

#include "lresult.h"
#include "mavuq/uq.h"

/* Push the fingerprint of spec's ensemble: its models and their
 * parameters, bindings, settings, channels and streams' seed, a line each. */
void lbind_push_spec_fingerprint(lua_State *L, const mq_ensemble_spec *spec);
/* Push the fingerprint of the Lua function at fidx: a digest of its
 * bytecode. */
void lbind_push_function_fingerprint(lua_State *L, int fidx);
/* Load into out the checkpoint at path for the ensemble of design d and
 * that fingerprint: 1, or 0 when there is no file. Raises, naming the
 * difference, for a checkpoint of another ensemble or design. */
int lbind_checkpoint_load(lua_State *L, const char *path, const char *fingerprint,
                          const mq_design *d, const char *fn, result_box *out);
/* Save the result in b as the checkpoint at path. */
void lbind_checkpoint_save(lua_State *L, const char *path, const result_box *b,
                           const char *fingerprint, const char *fn);
/* The options checkpoint (a path, NULL when absent) and checkpoint_every
 * (*every, seconds between saves: 5 by default) of the table at idx. */
const char *lbind_read_checkpoint(lua_State *L, int idx, double *every, const char *fn);

#endif
