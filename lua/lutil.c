/*
 * lutil.c - helpers of the Lua binding: strings for C (no embedded NUL),
 * name lists for TAB completion, checked arguments, and methods added to a
 * type's metatable by another file (so that arrows between the files run
 * one way).
 */
#include <stdio.h>
#include <string.h>

#include "lutil.h"

const char *lbind_text(lua_State *L, int idx, const char *fn, const char *what)
{
    size_t len;
    const char *s = lua_type(L, idx) == LUA_TSTRING || lua_type(L, idx) == LUA_TNUMBER
                        ? lua_tolstring(L, idx, &len)
                        : NULL;
    if (!s)
        luaL_error(L, "%s: %s: expected a string, got %s", fn, what, luaL_typename(L, idx));
    if (strlen(s) != len)
        luaL_error(L, "%s: %s: expected a string without NUL bytes, got \"%s\\0...\" (%d bytes, "
                   "a NUL at byte %d)", fn, what, s, (int)len, (int)strlen(s) + 1);
    return s;
}

const char *lbind_path(lua_State *L, int idx, const char *fn, const char *what)
{
    const char *s = lbind_text(L, idx, fn, what);
    if (!s[0])
        luaL_error(L, "%s: %s: expected a file's path, got an empty string", fn, what);
    return s;
}

const char *lbind_name(lua_State *L, int idx, const char *fn, const char *what, size_t max)
{
    const char *s = lbind_text(L, idx, fn, what);
    char field[128];
    mq_error err;
    snprintf(field, sizeof field, "%s: %s", fn, what);
    if (mq_name_check(field, s, max, &err) != MQ_OK)
        luaL_error(L, "%s", err.msg);
    return s;
}

lua_Integer lbind_array_len(lua_State *L, int idx, const char *fn, const char *what)
{
    idx = lua_absindex(L, idx);
    if (!lua_istable(L, idx))
        return luaL_len(L, idx);
    if (lua_getmetatable(L, idx)) {
        lua_pop(L, 1);
        return luaL_len(L, idx);
    }
    lua_Integer n = (lua_Integer)lua_rawlen(L, idx), key = 0;
    int bad = 0, other = 0; /* the smallest integer key out of 1..n; a key of another type */
    lua_pushnil(L);
    while (lua_next(L, idx)) {
        lua_pop(L, 1);
        if (lua_isinteger(L, -1)) {
            lua_Integer k = lua_tointeger(L, -1);
            if ((k < 1 || k > n) && (!bad || k < key)) {
                bad = 1;
                key = k;
            }
        } else if (!other) {
            lua_pushvalue(L, -1); /* kept below the key lua_next goes on from */
            lua_insert(L, -2);
            other = lua_gettop(L) - 1;
        }
    }
    if (bad && key > n)
        luaL_error(L, "%s: %s: expected an array (keys 1 to n, no holes), got key [%I] after "
                   "a hole at [%I]", fn, what, key, n + 1);
    if (bad)
        luaL_error(L, "%s: %s: expected an array (keys 1 to n), got key [%I]", fn, what, key);
    if (other && lua_type(L, other) == LUA_TSTRING)
        luaL_error(L, "%s: %s: expected an array (keys 1 to n), got key '%s'", fn, what,
                   lua_tostring(L, other));
    if (other)
        luaL_error(L, "%s: %s: expected an array (keys 1 to n), got a %s key%s", fn, what,
                   luaL_typename(L, other),
                   lua_type(L, other) == LUA_TNUMBER ? " that is no integer" : "");
    return n;
}

void lbind_check_args(lua_State *L, int self, int most, const char *fn, const char *usage)
{
    int n = lua_gettop(L) - self;
    if (n > most)
        luaL_error(L, "%s: expected %s, got %d argument%s", fn, usage, n, n == 1 ? "" : "s");
}

/* __newindex of a read-only type: upvalues what and why. */
static int refuse_assignment(lua_State *L)
{
    return luaL_error(L, "%s: cannot set '%s': a %s is read-only (%s)",
                      lua_tostring(L, lua_upvalueindex(1)), luaL_tolstring(L, 2, NULL),
                      lua_tostring(L, lua_upvalueindex(1)), lua_tostring(L, lua_upvalueindex(2)));
}

void lbind_read_only(lua_State *L, const char *what, const char *why)
{
    lua_pushstring(L, what);
    lua_pushstring(L, why);
    lua_pushcclosure(L, refuse_assignment, 2);
    lua_setfield(L, -2, "__newindex");
}

void lbind_error_text(lua_State *L, int idx, char *buf, size_t len)
{
    idx = lua_absindex(L, idx);
    if (lua_type(L, idx) == LUA_TSTRING || lua_type(L, idx) == LUA_TNUMBER) {
        snprintf(buf, len, "%s", lua_tostring(L, idx));
        return;
    }
    snprintf(buf, len, "a %s error", luaL_typename(L, idx));
    if (luaL_getmetafield(L, idx, "__tostring") == LUA_TNIL)
        return;
    lua_pushvalue(L, idx);
    if (lua_pcall(L, 1, 1, 0) == LUA_OK && lua_type(L, -1) == LUA_TSTRING)
        snprintf(buf, len, "%s", lua_tostring(L, -1));
    lua_pop(L, 1);
}

/* Push the name of the running C function among the methods (or the
 * metamethods) of metatable type, or "?" when it is neither. */
static void push_method_name(lua_State *L, const char *type)
{
    lua_Debug ar;
    int top = lua_gettop(L);
    if (lua_getstack(L, 0, &ar) && lua_getinfo(L, "f", &ar)) {
        int fn = lua_gettop(L);
        luaL_getmetatable(L, type);
        int mt = lua_gettop(L);
        if (lua_istable(L, mt) && lua_getfield(L, mt, "__index") == LUA_TFUNCTION &&
            lua_getupvalue(L, -1, 1) && lua_istable(L, -1)) {
            for (lua_pushnil(L); lua_next(L, -2); lua_pop(L, 1))
                if (lua_rawequal(L, -1, fn) && lua_type(L, -2) == LUA_TSTRING) {
                    lua_pushvalue(L, -2);
                    lua_replace(L, top + 1);
                    lua_settop(L, top + 1);
                    return;
                }
        }
        for (lua_pushnil(L); lua_istable(L, mt) && lua_next(L, mt); lua_pop(L, 1))
            if (lua_rawequal(L, -1, fn) && lua_type(L, -2) == LUA_TSTRING) {
                lua_pushvalue(L, -2);
                lua_replace(L, top + 1);
                lua_settop(L, top + 1);
                return;
            }
    }
    lua_settop(L, top);
    lua_pushliteral(L, "?");
}

/* The type of the value at idx as messages give it ("no value" when none). */
static const char *given_type(lua_State *L, int idx)
{
    return lua_isnone(L, idx) ? "no value" : luaL_typename(L, idx);
}

/* Raise "what:name: expected a <what> as argument idx (call its methods
 * with a colon, x:name(...)), got <given>". */
static int refuse_self(lua_State *L, int idx, const char *what, const char *name,
                       const char *given)
{
    return luaL_error(L, "%s:%s: expected a %s as argument %d (call its methods with a colon, "
                      "x:%s(...)), got %s", what, name, what, idx, name, given);
}

void *lbind_check_self(lua_State *L, int idx, const char *type, const char *what)
{
    void *p = luaL_testudata(L, idx, type);
    if (!p) {
        const char *given = given_type(L, idx); /* before a name goes on the stack */
        push_method_name(L, type);
        refuse_self(L, idx, what, lua_tostring(L, -1), given);
    }
    return p;
}

/* A method of a userdata type: it refuses anything but an object of the
 * type as its first argument, then runs the C function (upvalues: the
 * metatable's name, the type's name in messages, the method's name and
 * the function, which reads no upvalue of its own). */
static int checked_method(lua_State *L)
{
    if (!luaL_testudata(L, 1, lua_tostring(L, lua_upvalueindex(1))))
        refuse_self(L, 1, lua_tostring(L, lua_upvalueindex(2)),
                    lua_tostring(L, lua_upvalueindex(3)), given_type(L, 1));
    return lua_tocfunction(L, lua_upvalueindex(4))(L);
}

/* Push method `name` of metatable type as a checked_method of fn. */
static void push_method(lua_State *L, const char *type, const char *name, lua_CFunction fn)
{
    const char *dot = strrchr(type, '.');
    lua_pushstring(L, type);
    lua_pushstring(L, dot ? dot + 1 : type);
    lua_pushstring(L, name);
    lua_pushcfunction(L, fn);
    lua_pushcclosure(L, checked_method, 4);
}

void lbind_push_methods(lua_State *L, const char *type, const luaL_Reg *list)
{
    lua_newtable(L);
    for (; list && list->name; list++) {
        push_method(L, type, list->name, list->func);
        lua_setfield(L, -2, list->name);
    }
}

int lbind_closed(lua_State *L, const char *type, const char *what)
{
    push_method_name(L, type);
    return luaL_error(L, "%s:%s: this %s is closed (a <close> variable went out of scope)", what,
                      lua_tostring(L, -1), what);
}

/* Raise "fn: what: expected <want>, got <the type at idx>". */
static int refuse_type(lua_State *L, int idx, const char *fn, const char *what, const char *want)
{
    return luaL_error(L, "%s: %s: expected %s, got %s", fn, what, want,
                      lua_isnone(L, idx) ? "no value" : luaL_typename(L, idx));
}

void lbind_check_table(lua_State *L, int idx, const char *fn, const char *what)
{
    if (!lua_istable(L, idx))
        refuse_type(L, idx, fn, what, "a table");
}

int lbind_opt_table(lua_State *L, int idx, const char *fn, const char *what)
{
    if (lua_isnoneornil(L, idx))
        return 0;
    lbind_check_table(L, idx, fn, what);
    return 1;
}

double lbind_check_number(lua_State *L, int idx, const char *fn, const char *what)
{
    if (lua_type(L, idx) != LUA_TNUMBER)
        refuse_type(L, idx, fn, what, "a number");
    return lua_tonumber(L, idx);
}

lua_Integer lbind_check_integer(lua_State *L, int idx, const char *fn, const char *what)
{
    int exact;
    lua_Integer i = lua_tointegerx(L, idx, &exact);
    if (lua_type(L, idx) != LUA_TNUMBER)
        refuse_type(L, idx, fn, what, "an integer");
    if (!exact) {
        char given[32];
        mq_format_number(lua_tonumber(L, idx), given, sizeof given);
        luaL_error(L, "%s: %s: expected an integer, got %s", fn, what, given);
    }
    return i;
}

void lbind_push_names(lua_State *L, const char *const *list, const char *const *names, int n)
{
    lua_newtable(L);
    int k = 0;
    for (; list && *list; list++) {
        lua_pushstring(L, *list);
        lua_rawseti(L, -2, ++k);
    }
    for (int i = 0; i < n; i++) {
        lua_pushstring(L, names[i]);
        lua_rawseti(L, -2, ++k);
    }
}

void lbind_push_completion(lua_State *L, const char *type, const char *const *fields,
                           const char *const *names, int n)
{
    lbind_push_names(L, fields, names, n);
    int list = lua_gettop(L), k = (int)lua_rawlen(L, list);
    luaL_getmetatable(L, type);
    lua_getfield(L, -1, "__index");
    lua_getupvalue(L, -1, 1);
    lua_pushnil(L);
    while (lua_next(L, -2)) {
        lua_pop(L, 1);
        lua_pushvalue(L, -1);
        lua_rawseti(L, list, ++k);
    }
    lua_settop(L, list);
}

void lbind_add_method(lua_State *L, const char *type, const char *name, lua_CFunction fn)
{
    luaL_getmetatable(L, type);
    lua_getfield(L, -1, "__index");
    lua_getupvalue(L, -1, 1);
    push_method(L, type, name, fn);
    lua_setfield(L, -2, name);
    lua_pop(L, 3);
}

void *lbind_push_collected(lua_State *L, size_t size, const char *type, lua_CFunction gc)
{
    void *p = lua_newuserdatauv(L, size, 0);
    memset(p, 0, size);
    if (luaL_newmetatable(L, type)) {
        lua_pushcfunction(L, gc);
        lua_setfield(L, -2, "__gc");
    }
    lua_setmetatable(L, -2);
    return p;
}
