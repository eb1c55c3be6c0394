/*
 * complete.c - TAB completion in the mavuq shell's REPL: the word before
 * the cursor is completed as a global, or, after "a.b." or "a.b:", as a
 * field or method of the value of a.b: the string keys of a table, the
 * names its metatable's __complete returns, and those of its __index
 * tables. It looks into the Lua state in protected mode, without the
 * Ctrl-C hook; it never completes file names and appends nothing.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <readline/readline.h>

#include <lauxlib.h>
#include <lua.h>

#include "complete.h"
#include "pretty.h"

#define INDEX_CHAIN 8      /* how many __index tables completion follows */
/* What ends the name TAB completes: anything but letters, digits and '_'. */
#define WORD_BREAKS " \t\n\"\\'`@$><=;|&{}()[]+-*/%^#~,.:!?"

static lua_State *completion_L = NULL;    /* the state TAB completion looks in */
static int completion_list = 0;           /* stack index of the matches */
static lua_Integer completion_next = 0;   /* the last match returned */

/* Add the string at idx to the matches (stack index 1; the set of those
 * already there at 2) when it is a Lua name that starts with text. */
static void add_match(lua_State *L, int idx, const char *text)
{
    size_t len, n = strlen(text);
    const char *s;
    idx = lua_absindex(L, idx);
    if (lua_type(L, idx) != LUA_TSTRING)
        return;
    s = lua_tolstring(L, idx, &len);
    if (len < n || memcmp(s, text, n) != 0 || !pretty_isname(s, len))
        return;
    lua_pushvalue(L, idx);
    if (lua_rawget(L, 2) == LUA_TNIL) {
        lua_pushvalue(L, idx);
        lua_pushboolean(L, 1);
        lua_rawset(L, 2);
        lua_pushvalue(L, idx);
        lua_rawseti(L, 1, (lua_Integer)lua_rawlen(L, 1) + 1);
    }
    lua_pop(L, 1);
}

/* Add the matches of text among the names of the value at idx: the string
 * keys of a table, the names its metatable's __complete returns (called
 * protected, with the value), and those of its metatable's __index when
 * that is a table (followed up to INDEX_CHAIN - depth levels). */
static void add_names(lua_State *L, int idx, const char *text, int depth)
{
    int type;
    idx = lua_absindex(L, idx);
    luaL_checkstack(L, 4, NULL);
    if (lua_type(L, idx) == LUA_TTABLE)
        for (lua_pushnil(L); lua_next(L, idx); lua_pop(L, 1))
            add_match(L, -2, text);
    type = luaL_getmetafield(L, idx, "__complete");
    if (type == LUA_TFUNCTION) {
        lua_pushvalue(L, idx);
        if (lua_pcall(L, 1, 1, 0) == LUA_OK && lua_type(L, -1) == LUA_TTABLE)
            for (lua_Integer i = 1; lua_rawgeti(L, -1, i) != LUA_TNIL; i++, lua_pop(L, 1))
                add_match(L, -1, text);
        else
            lua_pushnil(L);            /* as the end of the list */
        lua_pop(L, 2);
    } else if (type != LUA_TNIL)
        lua_pop(L, 1);
    if (depth < INDEX_CHAIN && luaL_getmetafield(L, idx, "__index") != LUA_TNIL) {
        if (lua_type(L, -1) == LUA_TTABLE)
            add_names(L, -1, text, depth + 1);
        lua_pop(L, 1);
    }
}

/* Can c be part of a Lua name? */
static int is_name_char(char c)
{
    return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z')
        || (c >= '0' && c <= '9');
}

/* Push the value in whose names the word at line[start] is completed: the
 * global table, or, when "a.b." or "a.b:" precedes the word, the value of
 * a.b (indexed with metamethods). Returns 0, pushing nothing, when what
 * precedes the separator is not such a chain of names. */
static int push_owner(lua_State *L, const char *line, int start)
{
    int sep = start - 1, begin = sep, from;
    lua_pushglobaltable(L);
    if (start == 0 || (line[sep] != '.' && line[sep] != ':'))
        return 1;
    while (begin > 0 && (is_name_char(line[begin - 1]) || line[begin - 1] == '.'))
        begin--;
    if (begin > 0 && strchr(")]}\"':", line[begin - 1]) != NULL) {
        lua_pop(L, 1);
        return 0;
    }
    for (from = begin; from <= sep; from++) {
        int to = from;
        while (to < sep && line[to] != '.')
            to++;
        if (!pretty_isname(line + from, (size_t)(to - from))) {
            lua_pop(L, 1);
            return 0;
        }
        lua_pushlstring(L, line + from, (size_t)(to - from));
        lua_gettable(L, -2);
        lua_remove(L, -2);
        from = to;
    }
    return 1;
}

/* Lua function (line and text as light userdata, start): push the array
 * of the completions of text, the word at line[start]. */
static int find_matches(lua_State *L)
{
    const char *line = lua_touserdata(L, 1), *text = lua_touserdata(L, 3);
    int start = (int)lua_tointeger(L, 2);
    lua_settop(L, 0);
    lua_newtable(L);                           /* 1: the matches */
    lua_newtable(L);                           /* 2: the set of them */
    if (push_owner(L, line, start))
        add_names(L, -1, text, 0);
    lua_settop(L, 1);
    return 1;
}

/* rl_completion_matches' generator: the matches at completion_list one by
 * one (from the first when state is 0) as malloc'd strings, then NULL. */
static char *next_match(const char *text, int state)
{
    lua_State *L = completion_L;
    char *match = NULL;
    (void)text;
    if (state == 0)
        completion_next = 0;
    if (lua_rawgeti(L, completion_list, ++completion_next) == LUA_TSTRING)
        match = strdup(lua_tostring(L, -1));
    lua_pop(L, 1);
    return match;
}

/* rl_attempted_completion_function: complete text, the word that starts at
 * rl_line_buffer[start], as a global, a field or a method (find_matches,
 * run protected and without the Ctrl-C hook). No file names, and nothing
 * appended. Returns the matches, or NULL for none. */
static char **complete(const char *text, int start, int end)
{
    lua_State *L = completion_L;
    char **matches = NULL;
    int top;
    (void)end;
    rl_attempted_completion_over = 1;
    rl_completion_append_character = '\0';
    if (L == NULL || !lua_checkstack(L, 4))
        return NULL;
    top = lua_gettop(L);
    lua_pushcfunction(L, find_matches);
    lua_pushlightuserdata(L, rl_line_buffer);
    lua_pushinteger(L, start);
    lua_pushlightuserdata(L, (void *)text);
    if (lua_pcall(L, 3, 1, 0) == LUA_OK) {
        completion_list = lua_gettop(L);
        matches = rl_completion_matches(text, next_match);
    }
    lua_settop(L, top);
    return matches;
}

void setup_completion(void)
{
    rl_attempted_completion_function = complete;
    rl_completer_word_break_characters = WORD_BREAKS;
}

void set_completion_state(lua_State *L)
{
    completion_L = L;
}
