/*
 * lutil.h - what every file of the Lua binding may use (private to lua/):
 * strings for C, name lists for completion, and checked arguments.
 */
#ifndef LUTIL_H
#define LUTIL_H

#include <lauxlib.h>
#include <lua.h>

#include "mavuq/uq.h"

/* Push an array of the names in list (NULL-terminated), then of the n
 * strings at names (may be NULL): what __complete returns for TAB. */
void lbind_push_names(lua_State *L, const char *const *list, const char *const *names, int n);

/* The string at idx (a number is taken as its text) for C, which would
 * cut it at an embedded NUL byte: such a string, or anything else, is a
 * raised error "fn: what: expected ..., got ...". */
const char *lbind_text(lua_State *L, int idx, const char *fn, const char *what);

/* The path of a file at idx: lbind_text's string, refusing an empty one
 * ("fn: what: expected a file's path, got an empty string"). */
const char *lbind_path(lua_State *L, int idx, const char *fn, const char *what);

/* The name at idx (a string, or a number as its text) that becomes an
 * input, output, parameter or series name: mq_name_check's rule of 1 to
 * max bytes of UTF-8 without control characters, else a raised error
 * "fn: what: expected a name ..., got ...". */
const char *lbind_name(lua_State *L, int idx, const char *fn, const char *what, size_t max);

/* The length n of the array at idx (a table), refusing one that is no
 * sequence: every key an integer 1 to n, so that no value is silently
 * left out ({ 1, 2, [5] = 3 }, { 1, x = 2 }): "fn: what: expected an array
 * (keys 1 to n) ..., got key [5] after a hole at [3]". A table with a
 * metatable is taken at its length (__len, __index) unchecked. */
lua_Integer lbind_array_len(lua_State *L, int idx, const char *fn, const char *what);

/* Refuse more than `most` arguments, after `self` (1 for a method, whose
 * object is argument 1; else 0): "fn: expected usage, got n arguments". */
void lbind_check_args(lua_State *L, int self, int most, const char *fn, const char *usage);

/* Give the metatable on the top a __newindex that refuses every
 * assignment: "what: cannot set 'key': a what is read-only (why)". */
void lbind_read_only(lua_State *L, const char *what, const char *why);

/* The text of the error object at idx into buf: a string as it is, else
 * what its __tostring gives (called protected), else "a <type> error". */
void lbind_error_text(lua_State *L, int idx, char *buf, size_t len);

/* The userdata of metatable `type` at idx, the object a method of a
 * `what` (such as "result") works on; anything else is an error that
 * names the method and says how to call it ("result:mean: ... x:mean(...)",
 * with a colon), not luaL's "bad argument #1 to '?'". */
void *lbind_check_self(lua_State *L, int idx, const char *type, const char *what);

/* Raise the error that the running method of a `what` of metatable type
 * was called on one already closed: "result:mean: this result is closed". */
int lbind_closed(lua_State *L, const char *type, const char *what);

/* Arguments checked with errors "fn: what: expected <kind>, got <given>"
 * (luaL's name the function '?' when it is called through a variable):
 * a table at idx; an optional one (returns 1 when there is one); a number;
 * an integer (a float with an integer value is one). */
void lbind_check_table(lua_State *L, int idx, const char *fn, const char *what);
int lbind_opt_table(lua_State *L, int idx, const char *fn, const char *what);
double lbind_check_number(lua_State *L, int idx, const char *fn, const char *what);
lua_Integer lbind_check_integer(lua_State *L, int idx, const char *fn, const char *what);

/* Push a new methods table of the metatable `type` (a type's __index
 * holds it as upvalue 1) with the functions of list (may be NULL). Every
 * method refuses anything but an object of the type as argument 1, with
 * the same words for every method of every type: "result:mean: expected a
 * result as argument 1 (call its methods with a colon, x:mean(...)), got
 * table" ("got no value" for a call without arguments); the functions
 * read no upvalues. */
void lbind_push_methods(lua_State *L, const char *type, const luaL_Reg *list);
/* Add function fn as method `name` of the methods table of the metatable
 * `type`, checked as lbind_push_methods's are. */
void lbind_add_method(lua_State *L, const char *type, const char *name, lua_CFunction fn);

/* Push what __complete returns for an object of the metatable `type`: the
 * names in fields (NULL-terminated), the n strings at names (may be NULL),
 * then the methods of its methods table. */
void lbind_push_completion(lua_State *L, const char *type, const char *const *fields,
                           const char *const *names, int n);

/* Push a userdata of size bytes, zeroed, of metatable `type` (made at its
 * first use) whose __gc is gc: C memory it holds is freed by the collector,
 * also when an error ends the function that pushed it. */
void *lbind_push_collected(lua_State *L, size_t size, const char *type, lua_CFunction gc);

#endif
