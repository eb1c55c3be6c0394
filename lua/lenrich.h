/* lenrich.h - more runs of a result's model: designs continued and
 * probabilities refined (private to lua/). */
#ifndef LENRICH_H
#define LENRICH_H

#include <lua.h>

#include "mavuq/refine.h"

/* The probability of output o of the surrogate result at ridx beyond the
 * threshold refined by running its model (mq_result_refine, with the
 * origin's threads, a progress bar and Ctrl-C); pushes the refined result
 * (its origin r's); raises fn's error. */
void lbind_refine_probability(lua_State *L, int ridx, int o, int above, double threshold,
                              const mq_draw_options *opt, const mq_refine_options *ref,
                              mq_refine_report *report, const char *fn);
/* Add the result method enrich. */
void lbind_enrich_functions(lua_State *L);

#endif
