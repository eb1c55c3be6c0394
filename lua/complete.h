/*
 * complete.h - TAB completion in the mavuq shell's REPL (private to lua/):
 * globals, fields and methods.
 */
#ifndef COMPLETE_H
#define COMPLETE_H

#include <lua.h>

/* Make readline complete with complete.c: Lua names, the word ending at
 * anything but letters, digits and '_', no file names. */
void setup_completion(void);
/* Complete in the values of L from now on (NULL: complete nothing). */
void set_completion_state(lua_State *L);

#endif
