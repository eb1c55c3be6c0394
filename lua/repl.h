/*
 * repl.h - the read-eval-print loop of the mavuq shell (private to lua/).
 */
#ifndef REPL_H
#define REPL_H

#include <lua.h>

#include "docall.h"
#include "mavuq/mavuq.h"

/* What mavuq -v prints, and the first line of the REPL. */
#define VERSION_LINE PROGNAME " " MQ_VERSION_STRING " (" LUA_RELEASE ")"

/* The read-eval-print loop, with the history file and TAB completion;
 * returns at EOF. Clears the stack. */
void repl(lua_State *L);

#endif
