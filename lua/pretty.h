/*
 * pretty.h - how the mavuq shell shows the values of an expression.
 */
#ifndef PRETTY_H
#define PRETTY_H

#include <stddef.h>

#include <lua.h>

/* Push the text that shows the value at idx and return it (its length in
 * *len when len is not NULL). A table without __tostring is shown as a
 * constructor, {1, 2, x = {y = "z"}}: its array part first, then its other
 * keys sorted by their tostring, at most PRETTY_ENTRIES entries each and
 * PRETTY_DEPTH levels deep ({...} below), strings quoted as by %q. Any other
 * value is shown as tostring shows it. Raises the errors of __tostring and
 * of memory; call it in protected mode. */
const char *pretty_push(lua_State *L, int idx, size_t *len);

/* Is s[0..len) a Lua name: an identifier that is not a reserved word? */
int pretty_isname(const char *s, size_t len);

#define PRETTY_DEPTH 3
#define PRETTY_ENTRIES 30

#endif
