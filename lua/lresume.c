/*
 * lresume.c - what an ensemble with a checkpoint tells on stderr: that it
 * resumed from the file, with how many samples, and, stopped by Ctrl-C
 * (or SIGTERM), that the file keeps its samples and the call that resumes
 * it: the same call again (the engine resumes an ensemble whose design,
 * models and seed are those of the file), written out with its options.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "lresume.h"

void lbind_note_resumed(void *ctx, int samples, int n)
{
    const lbind_resume_note *note = ctx;
    fprintf(stderr, "%s: resumed from %s: %d of %d samples done, %d to run\n", note->fn,
            note->checkpoint, samples, n, n - samples);
    fflush(stderr);
}

/* Push s (len bytes) as a Lua string literal. */
static void push_quoted(lua_State *L, const char *s, size_t len)
{
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    luaL_addchar(&b, '"');
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)s[i];
        char escape[8];
        if (c == '"' || c == '\\') {
            luaL_addchar(&b, '\\');
            luaL_addchar(&b, (char)c);
        } else if (c < 32 || c == 127) {
            snprintf(escape, sizeof escape, "\\%03d", c);
            luaL_addstring(&b, escape);
        } else {
            luaL_addchar(&b, (char)c);
        }
    }
    luaL_addchar(&b, '"');
    luaL_pushresult(&b);
}

/* Push the value at idx as Lua source: a string quoted, a table (outer
 * only) as the constructor of its array, anything else as tostring
 * writes it (numbers and booleans are their source). */
static void push_value(lua_State *L, int idx, int outer)
{
    idx = lua_absindex(L, idx);
    if (lua_type(L, idx) == LUA_TSTRING) {
        size_t len;
        const char *s = lua_tolstring(L, idx, &len);
        push_quoted(L, s, len);
    } else if (lua_type(L, idx) == LUA_TTABLE && outer) {
        lua_Integer n = (lua_Integer)lua_rawlen(L, idx);
        lua_pushliteral(L, "{");
        for (lua_Integer k = 1; k <= n; k++) {
            lua_pushstring(L, k > 1 ? ", " : " ");
            lua_rawgeti(L, idx, k);
            push_value(L, -1, 0);
            lua_remove(L, -2);
            lua_concat(L, 3);
        }
        lua_pushstring(L, n > 0 ? " }" : "}");
        lua_concat(L, 2);
    } else {
        luaL_tolstring(L, idx, NULL);
    }
}

static int compare_names(const void *a, const void *b)
{
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* Push the options table at opts as a constructor, its fields in the
 * order of their names. */
static void push_options(lua_State *L, int opts)
{
    int n = 0;
    for (lua_pushnil(L); lua_next(L, opts); lua_pop(L, 1))
        n += lua_type(L, -2) == LUA_TSTRING;
    const char **names = lua_newuserdatauv(L, sizeof(char *) * (size_t)(n + 1), 0);
    int k = 0;
    for (lua_pushnil(L); lua_next(L, opts); lua_pop(L, 1))
        if (lua_type(L, -2) == LUA_TSTRING)
            names[k++] = lua_tostring(L, -2); /* the table keeps the key */
    qsort(names, (size_t)n, sizeof *names, compare_names);
    lua_pushliteral(L, "{");
    for (k = 0; k < n; k++) {
        lua_pushfstring(L, "%s %s = ", k > 0 ? "," : "", names[k]);
        lua_pushstring(L, names[k]);
        lua_rawget(L, opts);
        push_value(L, -1, 1);
        lua_remove(L, -2);
        lua_concat(L, 3);
    }
    lua_pushstring(L, n > 0 ? " }" : "}");
    lua_concat(L, 2);
    lua_remove(L, -2); /* the names */
}

const char *lbind_push_call(lua_State *L, const char *fn, int function, int opts)
{
    opts = lua_absindex(L, opts);
    const char *method = strchr(fn, ':');
    if (function)
        lua_pushfstring(L, "%s(f, inputs, ", fn);
    else
        lua_pushfstring(L, "s%s ", method ? method : fn);
    push_options(L, opts);
    lua_pushstring(L, function ? ")" : "");
    lua_concat(L, 3);
    return lua_tostring(L, -1);
}

void lbind_note_checkpointed(const char *fn, const char *checkpoint, const char *call)
{
    fprintf(stderr, "%s: saved in the checkpoint %s; the same call resumes from there: %s\n",
            fn, checkpoint, call);
    fflush(stderr);
}
