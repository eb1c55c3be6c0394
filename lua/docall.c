/*
 * docall.c - running a chunk of the mavuq shell as lua(1) does: in
 * protected mode through docall, whose message handler (msghandler) adds a
 * traceback. While a chunk runs, Ctrl-C makes Lua raise "interrupted!" at
 * its next instruction, and a running simulation or ensemble stop and
 * return what they did, the chunk then stopping at its next line
 * (lmavuq_interrupt); a second Ctrl-C kills the program. Errors are
 * reported on standard error, prefixed with the program's name.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif

#include <signal.h>
#include <stdio.h>

#include <lauxlib.h>
#include <lua.h>

#include "docall.h"
#include "lmavuq.h"

const char *progname = PROGNAME;          /* error prefix; NULL in the REPL */
static lua_State *running_L = NULL;       /* the state the SIGINT hook targets */
static volatile sig_atomic_t signalled;   /* a chunk was ever stopped by a signal */

void print_message(const char *name, const char *msg)
{
    if (name != NULL)
        fprintf(stderr, "%s: ", name);
    fprintf(stderr, "%s\n", msg);
    fflush(stderr);
}

int report(lua_State *L, int status)
{
    if (status != LUA_OK) {
        const char *msg = lua_tostring(L, -1);
        print_message(progname, msg != NULL ? msg : "(error object is not a string)");
        lua_pop(L, 1);
    }
    return status;
}

void set_sigint(void (*handler)(int))
{
    struct sigaction sa;
    sa.sa_handler = handler;
    sa.sa_flags = 0;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* SIGINT while a chunk runs: let a second Ctrl-C kill the program, make Lua
 * stop at its next instruction and simulations at their next step. */
static void on_chunk_sigint(int sig)
{
    (void)sig;
    set_sigint(SIG_DFL);
    signalled = 1;
    lmavuq_interrupt(running_L);
}

int stopped_by_signal(void)
{
    return signalled;
}

/* Message handler: turn the error object into a string with a traceback. */
static int msghandler(lua_State *L)
{
    const char *msg = lua_tostring(L, 1);
    if (msg == NULL) {
        if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING)
            return 1;   /* the object describes itself; keep that */
        msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
    }
    luaL_traceback(L, L, msg, 1);
    return 1;
}

int interruptible_pcall(lua_State *L, int narg, int nres, int msgh)
{
    int status;
    running_L = L;
    set_sigint(on_chunk_sigint);
    status = lua_pcall(L, narg, nres, msgh);
    set_sigint(SIG_DFL);
    lmavuq_interrupt_clear(L); /* Ctrl-C arrived as the call ended */
    return status;
}

int docall(lua_State *L, int narg, int nres)
{
    int base = lua_gettop(L) - narg;
    int status;
    lua_pushcfunction(L, msghandler);
    lua_insert(L, base);
    status = interruptible_pcall(L, narg, nres, base);
    lua_remove(L, base);
    return status;
}
