/*
 * lmavuq.h - the Lua binding of libmavuq, as the mavuq program uses it.
 */
#ifndef LMAVUQ_H
#define LMAVUQ_H

#include <lua.h>

/* Open the "mavuq" module: pushes its table (also `require "mavuq"`); the
 * one symbol the module exports. */
#if defined(__GNUC__)
__attribute__((visibility("default")))
#endif
int luaopen_mavuq(lua_State *L);

/* Ask every running simulation to stop at its next step. Async-signal-safe:
 * the program's SIGINT handler calls it. */
void lmavuq_interrupt(void);

#endif
