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

/* Ask the code running on L to stop (Ctrl-C). Async-signal-safe: the
 * program's SIGINT handler calls it. A simulation stops at its next step
 * and an ensemble after the samples under way; each returns what it did
 * (a run with status "interrupted", a result of the done samples), and
 * the Lua code that called it stops at its next line. Other Lua code
 * stops at its next instruction with the error "interrupted!". */
void lmavuq_interrupt(lua_State *L);
/* Forget an interrupt nothing has acted on: call it with the same L when
 * the chunk it was meant for has returned. */
void lmavuq_interrupt_clear(lua_State *L);

#endif
