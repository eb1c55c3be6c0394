/*
 * lquery.h - what the queries of a result read (private to lua/): the
 * output(s) named, at a time t or over time, the options table ending the
 * arguments, and a surrogate output's bootstrap interval.
 */
#ifndef LQUERY_H
#define LQUERY_H

#include <lua.h>

#include "loptions.h"

#include "mavuq/uq.h"

/* What a query is about: the outputs it covers (one, or a series over
 * time) and whether it is a series. */
typedef struct {
    int first, count, series;
} query_target;

/* A statistic of output o of a result into *v, its standard error into
 * *se (may be NULL), or an error. */
typedef mq_errcode (*query_statistic)(mq_result *r, int o, double *v, double *se,
                                      mq_error *err);

/* The output(s) of r named by the argument at name_idx, at the time of the
 * one at t_idx if given (0: none); a raised error naming fn. */
query_target lbind_target_at(lua_State *L, const mq_result *r, const char *fn, int name_idx,
                             int t_idx);
/* The output(s) named by argument 2, at the time of argument 3 if given,
 * refusing more arguments (self is argument 1). */
query_target lbind_get_target(lua_State *L, const mq_result *r, const char *fn);
/* A single output (no series without t) named by arguments 2 and 3: its
 * index, or a raised error naming fn. */
int lbind_single_output(lua_State *L, const mq_result *r, const char *fn);

/* The statistic f of output o of r (its standard error into se, may be
 * NULL), or an error naming fn. */
double lbind_statistic_of(lua_State *L, mq_result *r, int o, query_statistic f, double *se,
                          const char *fn);
/* Push the values f(r, output, ...) for the target: a number, or an array;
 * with want_se also their standard errors; an error naming fn when one is
 * refused. */
void lbind_push_statistic(lua_State *L, mq_result *r, query_target t, query_statistic f,
                          int want_se, const char *fn);

/* The index of an options table ending the arguments, when there are
 * between `fewest` and `most` of them (r included) and the last is a
 * table; else 0. */
int lbind_trailing_options(lua_State *L, int fewest, int most);
/* The options of a bootstrap interval, { bootstrap =, ci =, seed = }. */
#define LBIND_BOOTSTRAP_OPTIONS 3
extern const lbind_option lbind_bootstrap_options[LBIND_BOOTSTRAP_OPTIONS];
/* The bootstrap bounds (lo, hi: 2 + 2d values) of the surrogate output of
 * target t, asked with the options at idx (s: the schema of the calling
 * method, of lbind_bootstrap_options); an error naming s->fn for a series
 * without a time or a Monte Carlo result. */
void lbind_bootstrap_of(lua_State *L, mq_result *r, query_target t, int idx,
                        const lbind_options *s, double *lo, double *hi);

#endif
