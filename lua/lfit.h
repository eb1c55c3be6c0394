/*
 * lfit.h - fitting surrogates to studies from Lua (private to lua/): the
 * method named or given, its options split from the host's, the fit, and
 * r:refit.
 */
#ifndef LFIT_H
#define LFIT_H

#include <lua.h>

#include "mavuq/uq.h"
#include "lmodel.h"
#include "lresult.h"

/* The surrogate method of the Lua value at idx: a name, or a surrogate
 * model (uq.surrogate.<name>{...}). Pushes the model of its options (a
 * copy of the given one; its errors name fn, which must be a constant)
 * and returns it; raises an error naming fn. */
model *lbind_push_method(lua_State *L, int idx, const char *fn);
/* The method of options that name none, at idx (a table, or nil): a
 * classic PCE where they set its order or truncation (pce_projection on a
 * quadrature design), else auto, which chooses. */
const char *lbind_default_method(lua_State *L, int idx, int quadrature);
/* Set the options in the table at idx: those of the method model at
 * midx go to it, those of the host model at hidx to that one; keys in
 * skip (NULL-terminated) are the caller's; another key is an error with
 * a suggestion. */
void lbind_split_options(lua_State *L, int idx, int midx, int hidx, const char *const *skip,
                         const char *fn);
/* What the method model at midx needs in the germs of a space of d
 * inputs (germs), or a raised error naming fn. */
mq_fit_plan lbind_plan(lua_State *L, const model *method, int d, const mq_germ *germs,
                       const char *fn);
/* Replace the Monte Carlo result in b by the surrogate of the method
 * model fitted to its study; warns about failed samples and the fit's
 * caution on stderr, raises the fit's error. */
void lbind_fit(lua_State *L, result_box *b, const model *method, const char *fn);
/* Warn on stderr about the failed samples of s (they are kept, with their
 * reasons, in the result's failures()). */
void lbind_warn_failures(const char *fn, const mq_study *s);
/* Add r:refit to the results. */
void lbind_fit_functions(lua_State *L);

#endif
