/*
 * lensemble.h - ensembles from Lua (private to lua/): s:montecarlo,
 * s:pce, s:surrogate, uq.montecarlo, uq.pce, and what the other
 * estimators built on ensembles share (lsobol.c, lenrich.c).
 */
#ifndef LENSEMBLE_H
#define LENSEMBLE_H

#include <lua.h>

#include "lresult.h"
#include "lsource.h"

/* Set uq.pce and uq.montecarlo in the module table on top, and add the
 * scenario methods inputs, pce, surrogate and montecarlo. */
void lbind_ensemble_functions(lua_State *L);

/* Read the options table at idx (may be absent) against schema; pushes the
 * options model and returns its parameters. */
mq_params *lbind_read_options(lua_State *L, int idx, const mq_schema *schema, const char *fn);
/* Push a design the collector frees (empty). */
mq_design *lbind_push_design(lua_State *L);
/* The outputs to keep of the options table at idx (field outputs: names of
 * recorded channels and of metrics), as a Lua-owned array (pushed when
 * there is one); NULL for every channel and metric. */
const char **lbind_read_outputs(lua_State *L, int idx, int *n, const char *fn);
/* The arguments f, inputs[, opts] of the function estimators, checked. */
void lbind_check_function_args(lua_State *L, const char *fn);
/* Say on stderr that the ensemble fn was interrupted, with what its study
 * keeps (and that no surrogate was fitted to its runs); consume the
 * interrupt. */
void lbind_note_interrupted(lua_State *L, const char *fn, const mq_study *study, int surrogate);
/* Run src at the points of d (made by the engine when it has none) as
 * plan says (its shard, progress, interrupt and resume note set here)
 * into b; the runs are a surrogate's (for the note of an interrupt); call
 * is the text of the call that resumes it from plan's checkpoint (NULL:
 * none). Returns 1 when Ctrl-C stopped it: b then holds the samples done. */
int lbind_run_source(lua_State *L, const lbind_source *src, const mq_design *d, mq_plan *plan,
                     int surrogate, const char *fn, const char *call, result_box *b);

#endif
