/*
 * lresult.h - results (private to lua/): a study read as Monte Carlo
 * samples or through a fitted surrogate; the statistics are the core's
 * (mq_result), the binding's files add their methods to this type.
 */
#ifndef LRESULT_H
#define LRESULT_H

#include <lauxlib.h>
#include <lua.h>

#include "lquery.h"

#include "mavuq/uq.h"

#define RESULT_T "mavuq.result"

typedef struct {
    mq_result *r;
    int fit_warned;    /* a flagged output's warning was printed (once per result) */
    int shard, shards; /* the result of shard `shard` (from 1) of `shards` alone, its
                          other samples in the other shards; 0 0: a whole ensemble's */
    int shard_noted;   /* a query said the numbers are the shard's (once per result) */
} result_box;

/* Push an empty result box: whatever is stored in its r is freed with it,
 * also when an error interrupts the construction. */
result_box *lbind_push_result(lua_State *L);
/* Pop the table on the top and keep it as the origin of the result at idx:
 * what made its samples (the scenario or function, the design and its
 * seed, ...), for r:enrich. */
void lbind_set_origin(lua_State *L, int idx);
/* Push the origin of the result at idx (nil for none); returns its type. */
int lbind_push_origin(lua_State *L, int idx);
/* The result at idx (open), or a raised error. */
mq_result *lbind_check_result(lua_State *L, int idx);
/* Print the notes of query fn of the output t of the result at idx, each
 * once per result and not once the script read its r.warning: that its
 * numbers are a shard's alone (lbind_note_shard), and the warning about
 * the first output of t that the fit check flagged. */
void lbind_query_notes(lua_State *L, int idx, query_target t, const char *fn);
/* Print, once per result, that the numbers of query fn of the result at
 * idx are those of its shard alone, when it is a shard's. */
void lbind_note_shard(lua_State *L, int idx, const char *fn);
/* Raise fn's error unless r keeps its samples (not moments only). */
void lbind_need_samples(lua_State *L, const mq_result *r, const char *fn);
/* Add a method r:<name>() of results (refit, from lfit.c). */
void lbind_result_method(lua_State *L, const char *name, lua_CFunction fn);
/* Add the methods of list (ended by { NULL, NULL }) to results. */
void lbind_result_methods(lua_State *L, const luaL_Reg *list);
/* Make the metatable of results, with the methods that describe one
 * (outputs, metrics, times, inputs, points, failures); the others are
 * added to it afterwards. */
void lbind_result_metatable(lua_State *L);

#endif
