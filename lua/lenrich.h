/* lenrich.h - more runs of a result's model: designs continued and
 * probabilities refined (private to lua/). */
#ifndef LENRICH_H
#define LENRICH_H

#include <lua.h>

#include "mavuq/refine.h"

/* Whether the result at ridx could be refined: a surrogate of a sampling
 * design whose origin has its model, outside a shard. */
int lbind_can_refine(lua_State *L, int ridx);
/* The probability of output o of the surrogate result at ridx beyond the
 * threshold (level 0), or its quantile at level (in (0, 1)), refined by
 * running its model (mq_result_refine or mq_result_refine_quantile, with
 * the origin's threads, a progress bar and Ctrl-C); pushes the refined
 * result (its origin r's), or the result itself when it settled without a
 * run; raises fn's error. */
void lbind_refine(lua_State *L, int ridx, int o, int above, double threshold, double level,
                  const mq_draw_options *opt, const mq_refine_options *ref,
                  mq_refine_report *report, const char *fn);
/* Add the result method enrich. */
void lbind_enrich_functions(lua_State *L);

#endif
