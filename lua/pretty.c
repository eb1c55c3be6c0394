/*
 * pretty.c - how the mavuq shell shows the values of an expression: tables
 * as bounded Lua constructors, everything else as tostring does.
 *
 * The text is gathered as parts in a Lua table (so that an error raised by
 * a __tostring half-way leaks nothing) and concatenated at the end.
 */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "pretty.h"

/* Where the text goes: the table of parts at stack index parts (n so far)
 * and the set of the tables being shown, at stack index seen. */
typedef struct {
    int parts, seen;
    lua_Integer n;
} out;

/* A key of a table being shown, with the text it sorts by. */
typedef struct {
    const char *name;
    size_t len;
    lua_Integer slot;   /* where the key is in the table of keys */
} sortkey;

static const char *const reserved[] = {
    "and", "break", "do", "else", "elseif", "end", "false", "for", "function",
    "goto", "if", "in", "local", "nil", "not", "or", "repeat", "return", "then",
    "true", "until", "while", NULL,
};

int pretty_isname(const char *s, size_t len)
{
    if (len == 0 || (s[0] >= '0' && s[0] <= '9'))
        return 0;
    for (size_t i = 0; i < len; i++) {
        char c = s[i];
        if (!(c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')
              || (c >= '0' && c <= '9')))
            return 0;
    }
    for (const char *const *r = reserved; *r != NULL; r++)
        if (strlen(*r) == len && memcmp(*r, s, len) == 0)
            return 0;
    return 1;
}

/* Append the string on top of the stack to the text (pops it). */
static void put_top(lua_State *L, out *o)
{
    lua_rawseti(L, o->parts, ++o->n);
}

/* Append s to the text. */
static void put(lua_State *L, out *o, const char *s)
{
    lua_pushstring(L, s);
    put_top(L, o);
}

/* Append the string at absolute index idx quoted as string.format's %q
 * quotes it. */
static void put_quoted(lua_State *L, out *o, int idx)
{
    size_t len;
    const char *s = lua_tolstring(L, idx, &len);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    luaL_addchar(&b, '"');
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c == '"' || c == '\\' || c == '\n') {
            luaL_addchar(&b, '\\');
            luaL_addchar(&b, (char)c);
        } else if (iscntrl(c)) {
            char esc[8];
            int digit_next = i + 1 < len && isdigit((unsigned char)s[i + 1]);
            snprintf(esc, sizeof esc, digit_next ? "\\%03d" : "\\%d", c);
            luaL_addstring(&b, esc);
        } else
            luaL_addchar(&b, (char)c);
    }
    luaL_addchar(&b, '"');
    luaL_pushresult(&b);
    put_top(L, o);
}

/* Does the value at idx have a __tostring metamethod? */
static int has_tostring(lua_State *L, int idx)
{
    if (luaL_getmetafield(L, idx, "__tostring") == LUA_TNIL)
        return 0;
    lua_pop(L, 1);
    return 1;
}

static void put_value(lua_State *L, out *o, int idx, int depth);

/* Append the key at absolute index idx as a field of a constructor:
 * "name = " or "[key] = ". */
static void put_key(lua_State *L, out *o, int idx, int depth)
{
    size_t len = 0;
    const char *s = lua_type(L, idx) == LUA_TSTRING ? lua_tolstring(L, idx, &len) : NULL;
    if (s != NULL && pretty_isname(s, len)) {
        lua_pushvalue(L, idx);
        put_top(L, o);
    } else {
        put(L, o, "[");
        put_value(L, o, idx, depth);
        put(L, o, "]");
    }
    put(L, o, " = ");
}

/* qsort's order of sortkeys: bytewise on their names. */
static int compare_keys(const void *a, const void *b)
{
    const sortkey *x = a, *y = b;
    int c = memcmp(x->name, y->name, x->len < y->len ? x->len : y->len);
    return c != 0 ? c : (x->len > y->len) - (x->len < y->len);
}

/* Push a table of the keys of the table at t other than 1..narray, and a
 * userdata holding them as sortkeys sorted by their tostring (whose strings
 * it pushes between the two, in a table). Sets *nkeys. */
static sortkey *push_sorted_keys(lua_State *L, int t, lua_Integer narray, lua_Integer *nkeys)
{
    int keys, names;
    lua_Integer n = 0;
    sortkey *sk;
    lua_newtable(L);
    keys = lua_gettop(L);
    for (lua_pushnil(L); lua_next(L, t); ) {
        lua_pop(L, 1);
        if (!lua_isinteger(L, -1) || lua_tointeger(L, -1) < 1
            || lua_tointeger(L, -1) > narray) {
            lua_pushvalue(L, -1);
            lua_rawseti(L, keys, ++n);
        }
    }
    lua_newtable(L);
    names = lua_gettop(L);
    sk = lua_newuserdatauv(L, sizeof(sortkey) * (size_t)(n > 0 ? n : 1), 0);
    for (lua_Integer i = 1; i <= n; i++) {
        lua_rawgeti(L, keys, i);
        sk[i - 1].name = luaL_tolstring(L, -1, &sk[i - 1].len);
        sk[i - 1].slot = i;
        lua_rawseti(L, names, i);   /* keeps the name alive */
        lua_pop(L, 1);
    }
    qsort(sk, (size_t)n, sizeof(sortkey), compare_keys);
    *nkeys = n;
    return sk;
}

/* Append the table at absolute index t as a constructor, the table being
 * depth levels down: its array part, then its other keys sorted, at most
 * PRETTY_ENTRIES entries in all. */
static void put_table(lua_State *L, out *o, int t, int depth)
{
    lua_Integer narray = 0, nkeys, shown = 0;
    int top = lua_gettop(L);
    sortkey *sk;
    luaL_checkstack(L, 8, "table too deep to show");
    lua_pushvalue(L, t);
    if (lua_rawget(L, o->seen) != LUA_TNIL) {
        lua_pop(L, 1);
        put(L, o, "<cycle>");
        return;
    }
    lua_pop(L, 1);
    if (depth > PRETTY_DEPTH) {
        put(L, o, "{...}");
        return;
    }
    lua_pushvalue(L, t);
    lua_pushboolean(L, 1);
    lua_rawset(L, o->seen);
    put(L, o, "{");
    for (; lua_rawgeti(L, t, narray + 1) != LUA_TNIL; narray++, lua_pop(L, 1))
        if (shown < PRETTY_ENTRIES) {
            if (shown++ > 0)
                put(L, o, ", ");
            put_value(L, o, lua_gettop(L), depth + 1);
        }
    lua_pop(L, 1);
    sk = push_sorted_keys(L, t, narray, &nkeys);
    for (lua_Integer i = 0; i < nkeys && shown < PRETTY_ENTRIES; i++, shown++) {
        if (shown > 0)
            put(L, o, ", ");
        lua_rawgeti(L, top + 1, sk[i].slot);
        put_key(L, o, lua_gettop(L), depth + 1);
        lua_rawget(L, t);
        put_value(L, o, lua_gettop(L), depth + 1);
        lua_pop(L, 1);
    }
    if (narray + nkeys > shown) {
        lua_pushfstring(L, "%s... (%I more)", shown > 0 ? ", " : "",
                        (LUAI_UACINT)(narray + nkeys - shown));
        put_top(L, o);
    }
    put(L, o, "}");
    lua_pushvalue(L, t);
    lua_pushnil(L);
    lua_rawset(L, o->seen);
    lua_settop(L, top);
}

/* Append the value at idx, depth levels down: strings quoted, tables
 * without __tostring as constructors, the rest as tostring shows it. */
static void put_value(lua_State *L, out *o, int idx, int depth)
{
    idx = lua_absindex(L, idx);
    if (lua_type(L, idx) == LUA_TSTRING)
        put_quoted(L, o, idx);
    else if (lua_type(L, idx) == LUA_TTABLE && !has_tostring(L, idx))
        put_table(L, o, idx, depth);
    else {
        luaL_tolstring(L, idx, NULL);
        put_top(L, o);
    }
}

const char *pretty_push(lua_State *L, int idx, size_t *len)
{
    out o;
    luaL_Buffer b;
    idx = lua_absindex(L, idx);
    if (lua_type(L, idx) != LUA_TTABLE || has_tostring(L, idx))
        return luaL_tolstring(L, idx, len);
    luaL_checkstack(L, 4, "no room to show a table");
    lua_newtable(L);
    o.parts = lua_gettop(L);
    lua_newtable(L);
    o.seen = lua_gettop(L);
    o.n = 0;
    put_table(L, &o, idx, 1);
    luaL_buffinit(L, &b);
    for (lua_Integer i = 1; i <= o.n; i++) {
        lua_rawgeti(L, o.parts, i);
        luaL_addvalue(&b);
    }
    luaL_pushresult(&b);
    lua_replace(L, o.parts);
    lua_settop(L, o.parts);
    return lua_tolstring(L, -1, len);
}
