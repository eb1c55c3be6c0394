/*
 * repl.c - the read-eval-print loop of the mavuq shell, as lua(1)'s: a
 * line is compiled as "return <line>" when it is an expression, else as
 * statements, reading more lines while the chunk is incomplete; the chunk
 * runs as every chunk does (docall), and the values it returns are shown
 * as pretty.c shows them. The prompts are the globals _PROMPT and
 * _PROMPT2 when they are strings. Lines come from input.c, TAB completion
 * from complete.c.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>
#include <lua.h>

#include "complete.h"
#include "docall.h"
#include "input.h"
#include "pretty.h"
#include "repl.h"

#define HINT_LINE "help() lists what there is; Ctrl-D exits."
#define PROMPT_FIRST "mavuq> "
#define PROMPT_MORE "   >> "
#define EOF_MARK "<eof>"   /* how the parser ends an incomplete chunk's error */

/* Push the prompt of the first line of a chunk (first) or of the others
 * and return it: the global _PROMPT or _PROMPT2 when it is a string (raw
 * access), else the default. */
static const char *push_prompt(lua_State *L, int first)
{
    lua_pushglobaltable(L);
    lua_pushstring(L, first ? "_PROMPT" : "_PROMPT2");
    if (lua_rawget(L, -2) != LUA_TSTRING) {
        lua_pop(L, 1);
        lua_pushstring(L, first ? PROMPT_FIRST : PROMPT_MORE);
    }
    lua_remove(L, -2);
    return lua_tostring(L, -1);
}

/* Is the error message on top of the stack that of an incomplete chunk? */
static int incomplete(lua_State *L)
{
    size_t len, mark = sizeof(EOF_MARK) - 1;
    const char *msg = lua_tolstring(L, -1, &len);
    return len >= mark && strcmp(msg + len - mark, EOF_MARK) == 0;
}

/* Compile "return " .. source (source on top). On success pushes the
 * function; on failure pushes nothing. Returns the load status. */
static int compile_return(lua_State *L)
{
    const char *src = lua_pushfstring(L, "return %s", lua_tostring(L, -1));
    int status = luaL_loadbuffer(L, src, strlen(src), "=stdin");
    lua_remove(L, -2);
    if (status != LUA_OK)
        lua_pop(L, 1);
    return status;
}

/* Compile the source on top as statements, reading continuation lines
 * while it is incomplete. Replaces the source by the function or the
 * error message and returns the load status, or READ_INTR (source popped). */
static int compile_statements(lua_State *L)
{
    for (;;) {
        size_t len;
        const char *src = lua_tolstring(L, -1, &len);
        char *line;
        int status = luaL_loadbuffer(L, src, len, "=stdin"), r = READ_EOF;
        if (status == LUA_ERRSYNTAX && incomplete(L)) {
            r = read_line(push_prompt(L, 0), &line);
            lua_pop(L, 1);
        }
        if (r == READ_EOF) {                   /* done, or EOF: "near <eof>" */
            lua_remove(L, -2);
            return status;
        }
        lua_pop(L, r == READ_INTR ? 2 : 1);
        if (r == READ_INTR)
            return READ_INTR;
        lua_pushliteral(L, "\n");
        lua_pushstring(L, line);
        free(line);
        lua_concat(L, 3);
    }
}

/* Read and compile one chunk. Pushes the function or a syntax error and
 * returns the load status; returns READ_EOF / READ_INTR pushing nothing. */
static int load_chunk(lua_State *L)
{
    char *line;
    int r = read_line(push_prompt(L, 1), &line);
    lua_pop(L, 1);
    if (r != LUA_OK)
        return r;
    lua_pushstring(L, line);
    free(line);
    if (compile_return(L) == LUA_OK) {
        lua_remove(L, -2);
        return LUA_OK;
    }
    return compile_statements(L);
}

/* Lua function: write its arguments on stdout as pretty_push shows them,
 * separated by tabs, on one line. */
static int write_results(lua_State *L)
{
    int n = lua_gettop(L);
    for (int i = 1; i <= n; i++) {
        size_t len;
        const char *s = pretty_push(L, i, &len);
        fwrite(s, 1, len, stdout);
        fputc(i < n ? '\t' : '\n', stdout);
        lua_pop(L, 1);
    }
    fflush(stdout);
    return 0;
}

/* Print every value on the stack (write_results, interruptibly). */
static void print_results(lua_State *L)
{
    int n = lua_gettop(L);
    if (n == 0)
        return;
    luaL_checkstack(L, LUA_MINSTACK, "too many results to print");
    lua_pushcfunction(L, write_results);
    lua_insert(L, 1);
    if (interruptible_pcall(L, n, 0, 0) != LUA_OK) {
        fflush(stdout);
        print_message(progname, lua_pushfstring(L, "error printing the results (%s)",
                                                lua_tostring(L, -1)));
    }
}

void repl(lua_State *L)
{
    const char *saved = progname;
    int status;
    progname = NULL;
    set_completion_state(L);
    open_history();
    printf("%s\n%s\n", VERSION_LINE, HINT_LINE);
    fflush(stdout);
    for (lua_settop(L, 0); (status = load_chunk(L)) != READ_EOF; lua_settop(L, 0)) {
        if (status == LUA_OK)
            status = docall(L, 0, LUA_MULTRET);
        if (status == LUA_OK)
            print_results(L);
        else if (status != READ_INTR)
            report(L, status);
    }
    close_history();
    set_completion_state(NULL);
    progname = saved;
}
