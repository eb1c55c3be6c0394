/* lrun.h - runs (private to lua/): a finished simulation. */
#ifndef LRUN_H
#define LRUN_H

#include <lua.h>

#include "loptions.h"

#include "mavuq/mavuq.h"

#define RUN_T "mavuq.run"

/* The options of the CSV writers, { units = }; those of run:write_csv. */
extern const lbind_option lbind_csv_options[1];
extern const lbind_options lbind_run_csv_options;

/* Push an empty run box; *slot receives the run to own. */
mq_run **lbind_push_run(lua_State *L);
void lbind_run_metatable(lua_State *L);

#endif
