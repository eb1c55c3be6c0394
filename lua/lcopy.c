/*
 * lcopy.c - Lua values copied into a new Lua state (see lcopy.h), as Lua
 * Lanes copies a function into a lane: a Lua function by its bytecode
 * (lua_dump, then lua_load), each upvalue copied in turn (upvalues two
 * closures share stay shared); nil, booleans, numbers, strings; tables
 * without a metatable, key by key, a table met twice (a cycle, a shared
 * part) copied once. The standard libraries' tables and C functions (and
 * the table of globals) become the new state's own. Anything else - a
 * userdata (a file handle), another C function (the mavuq module's among
 * them, and the module itself), a coroutine, a table with a metatable - is
 * refused, naming its path: "upvalue 'log' of force of disturbance 'gust':
 * a file handle cannot be copied to another thread"; a refused value
 * leaves no trace of its attempt in the copy.
 *
 * The globals the copied code may read (each global whose name appears in
 * the bytecode of a copied function) are copied too; one that cannot be
 * copied, or that the code does not name, raises its refusal when the
 * copy reads it, instead of reading nil.
 */
#define _GNU_SOURCE /* memmem */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>
#include <lualib.h>

#include "lcopy.h"

#define COPIES_KEY "mavuq.copies" /* in a copy's registry: reference -> value */

enum { MAX_DEPTH = 200 };

/* The standard libraries whose values map to the new state's own. */
static const char *const std_libs[] = { LUA_GNAME, LUA_COLIBNAME, LUA_TABLIBNAME,
                                        LUA_IOLIBNAME, LUA_OSLIBNAME, LUA_STRLIBNAME,
                                        LUA_MATHLIBNAME, LUA_UTF8LIBNAME, LUA_DBLIBNAME,
                                        LUA_LOADLIBNAME, NULL };

/* One copy under way: the source's stack holds at `std` its standard
 * values by value (-> "lib.name"), at `seen` the tables and functions
 * copied (-> their id), at `upvalues` the upvalues copied (-> id * 256 +
 * index); the new state's holds at `std` its standard values by name and
 * at `made` the copies by id. `code` gathers the copied bytecode. */
typedef struct {
    lua_State *from, *to;
    int from_std, seen, upvalues, to_std, made, ids;
    char *code;
    size_t code_len, code_cap;
    int failed; /* 1: refused (why), 2: out of memory, 3: another error (why) */
    char *why;
    size_t len;
} copier;

/* Map the standard libraries of L into the new table on top: each value
 * to its name (by_value) or each name to its value. */
static void map_std(lua_State *L, int by_value)
{
    lua_newtable(L);
    int map = lua_gettop(L);
    luaL_getsubtable(L, LUA_REGISTRYINDEX, LUA_LOADED_TABLE);
    for (int k = 0; std_libs[k]; k++) {
        if (lua_getfield(L, -1, std_libs[k]) != LUA_TTABLE) {
            lua_pop(L, 1);
            continue;
        }
        int lib = lua_gettop(L);
        lua_pushnil(L);
        while (lua_next(L, lib)) {
            if (lua_type(L, -2) == LUA_TSTRING && lua_iscfunction(L, -1)) {
                lua_pushfstring(L, "%s.%s", std_libs[k], lua_tostring(L, -2));
                if (!by_value)
                    lua_rotate(L, -2, 1);
                lua_rawset(L, map);
            } else {
                lua_pop(L, 1);
            }
        }
        lua_pushstring(L, std_libs[k]);
        if (!by_value)
            lua_rotate(L, -2, 1);
        lua_rawset(L, map);
    }
    lua_pop(L, 1);
}

static void refuse(copier *c, const char *path, const char *what)
{
    if (!c->failed)
        snprintf(c->why, c->len, "%s: %s cannot be copied to another thread", path, what);
    c->failed = 1;
}

/* lua_dump's writer: append to c->code. */
static int add_code(lua_State *L, const void *p, size_t n, void *ud)
{
    (void)L;
    copier *c = ud;
    if (c->code_len + n > c->code_cap) {
        size_t cap = 2 * (c->code_len + n);
        char *code = realloc(c->code, cap);
        if (!code)
            return 1;
        c->code = code;
        c->code_cap = cap;
    }
    memcpy(c->code + c->code_len, p, n);
    c->code_len += n;
    return 0;
}

static int copy_value(copier *c, int idx, const char *path, int depth);

/* Remember the table or function at idx of the source as copied to the
 * value on top of the new state. */
static void remember(copier *c, int idx)
{
    lua_pushvalue(c->from, idx);
    lua_pushinteger(c->from, ++c->ids);
    lua_rawset(c->from, c->seen);
    lua_pushvalue(c->to, -1);
    lua_rawseti(c->to, c->made, c->ids);
}

/* Copy upvalue i of the Lua function at fidx of the source into the
 * function on top of the new state (id fid). */
static int copy_upvalue(copier *c, int fidx, int fid, int i, const char *of, int depth)
{
    lua_State *from = c->from, *to = c->to;
    lua_pushlightuserdata(from, lua_upvalueid(from, fidx, i));
    if (lua_rawget(from, c->upvalues) == LUA_TNUMBER) { /* shared with one copied before */
        lua_Integer at = lua_tointeger(from, -1);
        lua_pop(from, 1);
        lua_rawgeti(to, c->made, at / 256);
        lua_upvaluejoin(to, -2, i, -1, (int)(at % 256));
        lua_pop(to, 1);
        return 0;
    }
    lua_pop(from, 1);
    const char *name = lua_getupvalue(from, fidx, i);
    char path[256];
    snprintf(path, sizeof path, "upvalue '%s' of %s", *name ? name : "?", of);
    int rc = copy_value(c, lua_gettop(from), path, depth + 1);
    lua_pop(from, 1);
    if (rc != 0)
        return -1;
    lua_setupvalue(to, -2, i);
    lua_pushlightuserdata(from, lua_upvalueid(from, fidx, i));
    lua_pushinteger(from, (lua_Integer)fid * 256 + i);
    lua_rawset(from, c->upvalues);
    return 0;
}

/* Copy the Lua function at idx of the source: its bytecode, then its
 * upvalues. */
static int copy_function(copier *c, int idx, const char *path, int depth)
{
    size_t start = c->code_len;
    lua_pushvalue(c->from, idx);
    int dumped = lua_dump(c->from, add_code, c, 0);
    lua_pop(c->from, 1);
    if (dumped != 0 || luaL_loadbufferx(c->to, c->code + start, c->code_len - start, "=copy",
                                        "b") != LUA_OK) {
        c->failed = 2;
        return -1;
    }
    remember(c, idx);
    int fid = c->ids;
    lua_Debug ar;
    lua_pushvalue(c->from, idx);
    lua_getinfo(c->from, ">u", &ar);
    for (int i = 1; i <= ar.nups; i++)
        if (copy_upvalue(c, idx, fid, i, path, depth) != 0)
            return -1;
    return 0;
}

/* Copy the table at idx of the source, key by key. */
static int copy_table(copier *c, int idx, const char *path, int depth)
{
    lua_State *from = c->from, *to = c->to;
    luaL_getsubtable(from, LUA_REGISTRYINDEX, LUA_LOADED_TABLE);
    lua_getfield(from, -1, "mavuq");
    int is_module = lua_rawequal(from, -1, idx);
    lua_pop(from, 2);
    if (is_module) { /* named as a whole, not by whichever C function comes first */
        refuse(c, path, "the mavuq module");
        return -1;
    }
    if (lua_getmetatable(from, idx)) {
        lua_pop(from, 1);
        refuse(c, path, "a table with a metatable");
        return -1;
    }
    lua_newtable(to);
    remember(c, idx);
    lua_pushnil(from);
    while (lua_next(from, idx)) {
        char field[256];
        int key = lua_gettop(from) - 1;
        if (lua_type(from, key) == LUA_TSTRING) {
            snprintf(field, sizeof field, "field '%s' of %s", lua_tostring(from, key), path);
        } else if (lua_type(from, key) == LUA_TNUMBER) { /* lua_tostring would change the key */
            lua_pushvalue(from, key);
            snprintf(field, sizeof field, "[%s] of %s", lua_tostring(from, -1), path);
            lua_pop(from, 1);
        } else {
            snprintf(field, sizeof field, "a %s key of %s", luaL_typename(from, key), path);
        }
        if (copy_value(c, key, field, depth + 1) != 0 ||
            copy_value(c, key + 1, field, depth + 1) != 0)
            return -1;
        lua_rawset(to, -3);
        lua_pop(from, 1);
    }
    return 0;
}

/* Clear the entries of the table at t of L whose integer value v has v /
 * per above `above` (Lua lets a traversal clear the fields it visits). */
static void forget_above(lua_State *L, int t, lua_Integer per, lua_Integer above)
{
    lua_pushnil(L);
    while (lua_next(L, t)) {
        if (lua_tointeger(L, -1) / per > above) {
            lua_pushvalue(L, -2);
            lua_pushnil(L);
            lua_rawset(L, t);
        }
        lua_pop(L, 1);
    }
}

static int copy_any(copier *c, int idx, const char *path, int depth);

/* Push onto the new state the copy of the value at idx of the source;
 * -1 (c->failed set) when it cannot be copied, both stacks then as they
 * were and what the attempt copied forgotten, so that a value met again
 * (through another global, say) is refused again, not taken half made. */
static int copy_value(copier *c, int idx, const char *path, int depth)
{
    int from_top = lua_gettop(c->from), to_top = lua_gettop(c->to), ids = c->ids;
    if (copy_any(c, idx, path, depth) == 0)
        return 0;
    lua_settop(c->from, from_top);
    lua_settop(c->to, to_top);
    forget_above(c->from, c->seen, 1, ids);
    forget_above(c->from, c->upvalues, 256, ids);
    for (lua_Integer id = ids + 1; id <= c->ids; id++) {
        lua_pushnil(c->to);
        lua_rawseti(c->to, c->made, id);
    }
    c->ids = ids;
    return -1;
}

/* copy_value's work, which may leave either stack as it stood when it
 * failed. */
static int copy_any(copier *c, int idx, const char *path, int depth)
{
    lua_State *from = c->from, *to = c->to;
    idx = lua_absindex(from, idx);
    if (depth > MAX_DEPTH) {
        refuse(c, path, "a value nested more than 200 deep");
        return -1;
    }
    luaL_checkstack(from, 8, "copying a value to another thread");
    luaL_checkstack(to, 8, "copying a value to another thread");
    int t = lua_type(from, idx);
    if (t == LUA_TTABLE || t == LUA_TFUNCTION) {
        lua_pushvalue(from, idx);
        if (lua_rawget(from, c->from_std) == LUA_TSTRING) { /* a standard one */
            lua_getfield(to, c->to_std, lua_tostring(from, -1));
            lua_pop(from, 1);
            return 0;
        }
        lua_pop(from, 1);
        lua_pushvalue(from, idx);
        if (lua_rawget(from, c->seen) == LUA_TNUMBER) { /* met before */
            lua_rawgeti(to, c->made, lua_tointeger(from, -1));
            lua_pop(from, 1);
            return 0;
        }
        lua_pop(from, 1);
    }
    switch (t) {
    case LUA_TNIL:
        lua_pushnil(to);
        return 0;
    case LUA_TBOOLEAN:
        lua_pushboolean(to, lua_toboolean(from, idx));
        return 0;
    case LUA_TNUMBER:
        if (lua_isinteger(from, idx))
            lua_pushinteger(to, lua_tointeger(from, idx));
        else
            lua_pushnumber(to, lua_tonumber(from, idx));
        return 0;
    case LUA_TSTRING: {
        size_t n;
        const char *s = lua_tolstring(from, idx, &n);
        lua_pushlstring(to, s, n);
        return 0;
    }
    case LUA_TTABLE:
        return copy_table(c, idx, path, depth);
    case LUA_TFUNCTION:
        if (lua_iscfunction(from, idx)) {
            refuse(c, path, "a C function (other than the standard libraries')");
            return -1;
        }
        return copy_function(c, idx, path, depth);
    case LUA_TUSERDATA:
        refuse(c, path, luaL_testudata(from, idx, LUA_FILEHANDLE) ? "a file handle"
                                                                   : "a userdata");
        return -1;
    case LUA_TTHREAD:
        refuse(c, path, "a coroutine");
        return -1;
    default:
        refuse(c, path, "a light userdata");
        return -1;
    }
}

/* __index of a copy's globals: the refusal of a global not copied (the
 * table of refusals is upvalue 1), else nil. */
static int refused_global(lua_State *L)
{
    lua_pushvalue(L, 2);
    if (lua_rawget(L, lua_upvalueindex(1)) == LUA_TSTRING)
        return lua_error(L);
    return 0;
}

/* Copy the globals of the source that the copied code names, until no
 * copy adds code; every other global of the source gets its refusal in
 * the table at `refused` of the new state. */
static void copy_globals(copier *c, int refused)
{
    lua_State *from = c->from, *to = c->to;
    lua_pushglobaltable(from);
    int g = lua_gettop(from);
    lua_newtable(from); /* the names done */
    int done = g + 1;
    lua_pushglobaltable(to);
    int tg = lua_gettop(to);
    for (size_t scanned = (size_t)-1; scanned != c->code_len;) {
        scanned = c->code_len;
        lua_pushnil(from);
        while (lua_next(from, g)) {
            size_t n;
            const char *name = lua_type(from, -2) == LUA_TSTRING ? lua_tolstring(from, -2, &n)
                                                                  : NULL;
            lua_pushvalue(from, -2);
            int is_done = !name || lua_rawget(from, done) != LUA_TNIL;
            lua_pop(from, 1);
            lua_pushvalue(from, -1);
            int is_std = lua_rawget(from, c->from_std) != LUA_TNIL;
            lua_pop(from, 1);
            if (is_done || is_std || !memmem(c->code, c->code_len, name, n)) {
                lua_pop(from, 1);
                continue;
            }
            lua_pushvalue(from, -2);
            lua_pushboolean(from, 1);
            lua_rawset(from, done);
            char path[128];
            snprintf(path, sizeof path, "global '%s'", name);
            c->failed = 0;
            if (copy_value(c, lua_gettop(from), path, 0) == 0) {
                lua_setfield(to, tg, name);
            } else {
                lua_pushstring(to, c->failed == 1 ? c->why : "out of memory");
                lua_setfield(to, refused, name);
            }
            lua_settop(to, tg);
            lua_pop(from, 1);
        }
    }
    lua_pushnil(from);
    while (lua_next(from, g)) { /* those the code does not name */
        lua_pushvalue(from, -2);
        int is_done = lua_type(from, -3) != LUA_TSTRING || lua_rawget(from, done) != LUA_TNIL;
        lua_pop(from, 1);
        int is_std = lua_rawget(from, c->from_std) != LUA_TNIL;
        lua_pop(from, 1);
        if (!is_done && !is_std) {
            lua_pushfstring(to, "global '%s': not copied to another thread (the code copied "
                            "there does not name it)", lua_tostring(from, -1));
            lua_setfield(to, refused, lua_tostring(from, -1));
        }
    }
    lua_pop(from, 2);
    lua_settop(to, tg - 1);
}

/* What copy_roots is handed. */
typedef struct {
    copier *c;
    const lbind_root *roots;
    int n;
} roots_call;

/* lua_CFunction (on the new state): open its standard libraries and copy
 * the roots (of the roots_call at 1) and the globals they name, the
 * bookkeeping on both stacks; a refusal sets c->failed and returns. */
static int copy_roots(lua_State *to)
{
    roots_call *rc = lua_touserdata(to, 1);
    copier *c = rc->c;
    lua_State *from = c->from;
    luaL_openlibs(to);
    map_std(to, 0);
    c->to_std = lua_gettop(to);
    lua_newtable(to);
    c->made = lua_gettop(to);
    lua_newtable(to);
    int copies = lua_gettop(to);
    int top = lua_gettop(from);
    map_std(from, 1);
    c->from_std = lua_gettop(from);
    lua_newtable(from);
    c->seen = lua_gettop(from);
    lua_newtable(from);
    c->upvalues = lua_gettop(from);
    for (int k = 0; k < rc->n && !c->failed; k++) {
        lua_rawgeti(from, LUA_REGISTRYINDEX, rc->roots[k].ref);
        if (copy_value(c, -1, rc->roots[k].label, 0) == 0)
            lua_rawseti(to, copies, rc->roots[k].ref);
        lua_pop(from, 1);
    }
    if (!c->failed) {
        lua_pushvalue(to, copies);
        lua_setfield(to, LUA_REGISTRYINDEX, COPIES_KEY);
        lua_newtable(to);
        int refused = lua_gettop(to);
        copy_globals(c, refused);
        c->failed = 0; /* a global refused raises when read */
        lua_pushglobaltable(to);
        lua_createtable(to, 0, 1);
        lua_pushvalue(to, refused);
        lua_pushcclosure(to, refused_global, 1);
        lua_setfield(to, -2, "__index");
        lua_setmetatable(to, -2);
    }
    lua_settop(from, top);
    return 0;
}

/* The failure of a protected call on L that ended with status, its
 * message (on top of L, popped) into c->why unless memory ran out. */
static void call_failed(copier *c, lua_State *L, int status)
{
    c->failed = status == LUA_ERRMEM ? 2 : 3;
    if (c->failed == 3)
        snprintf(c->why, c->len, "copying a model written in Lua to another thread: %s",
                 lua_isstring(L, -1) ? lua_tostring(L, -1) : "an error without a message");
    lua_pop(L, 1);
}

/* lua_CFunction (on the source): run copy_roots on the new state at 2
 * (its roots_call at 1), so that an error on either side (memory running
 * out, say) fails the copy instead of unwinding the caller. */
static int copy_protected(lua_State *from)
{
    roots_call *rc = lua_touserdata(from, 1);
    lua_State *to = rc->c->to;
    lua_pushcfunction(to, copy_roots);
    lua_pushlightuserdata(to, rc);
    int status = lua_pcall(to, 1, 0, 0);
    if (status != LUA_OK)
        call_failed(rc->c, to, status);
    return 0;
}

lua_State *lbind_copy_state(lua_State *from, const lbind_root *roots, int n, char *why,
                            size_t len)
{
    copier c = { .from = from, .why = why, .len = len };
    lua_State *to = c.to = luaL_newstate();
    roots_call rc = { &c, roots, n };
    if (to) {
        lua_pushcfunction(from, copy_protected);
        lua_pushlightuserdata(from, &rc);
        int status = lua_pcall(from, 1, 0, 0);
        if (status != LUA_OK)
            call_failed(&c, from, status);
    }
    free(c.code);
    if (!to || c.failed) {
        if (!to || c.failed == 2)
            snprintf(why, len, "out of memory copying a model written in Lua to another thread");
        if (to)
            lua_close(to);
        return NULL;
    }
    return to;
}

void lbind_push_ref(lua_State *L, int ref)
{
    if (lua_getfield(L, LUA_REGISTRYINDEX, COPIES_KEY) == LUA_TTABLE) {
        lua_rawgeti(L, -1, ref);
        lua_remove(L, -2);
    } else {
        lua_pop(L, 1);
        lua_rawgeti(L, LUA_REGISTRYINDEX, ref);
    }
}
