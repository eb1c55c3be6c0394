/*
 * linterrupt.c - Ctrl-C: the flag simulations poll, and the hook that
 * stops Lua code (see linterrupt.h).
 */
#include <lauxlib.h>

#include "linterrupt.h"

volatile sig_atomic_t lbind_interrupt;

static lua_State *volatile hooked; /* the state the last interrupt hooked */
static unsigned stops;

/* The hook: remove itself, lower the flag, raise "interrupted!". */
static void stop_hook(lua_State *L, lua_Debug *ar)
{
    (void)ar;
    lua_sethook(L, NULL, 0, 0);
    lbind_interrupt = 0;
    stops++;
    luaL_error(L, "interrupted!");
}

void lbind_interrupt_raise(lua_State *L)
{
    hooked = L;
    lbind_interrupt = 1;
    lua_sethook(L, stop_hook, LUA_MASKCALL | LUA_MASKRET | LUA_MASKLINE | LUA_MASKCOUNT, 1);
}

void lbind_interrupt_clear(void)
{
    lbind_interrupt = 0;
    if (hooked && lua_gethook(hooked) == stop_hook)
        lua_sethook(hooked, NULL, 0, 0);
}

unsigned lbind_interrupt_stops(void)
{
    return stops;
}

void lbind_interrupt_consume(void)
{
    lbind_interrupt = 0;
    if (hooked)
        lua_sethook(hooked, stop_hook, LUA_MASKLINE, 0);
}
