/*
 * linterrupt.c - Ctrl-C: the flag simulations poll, and the hook that
 * stops Lua code (see linterrupt.h).
 */
#include <lauxlib.h>

#include "linterrupt.h"

volatile sig_atomic_t lbind_interrupt;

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
    lbind_interrupt = 1;
    lua_sethook(L, stop_hook, LUA_MASKCALL | LUA_MASKRET | LUA_MASKLINE | LUA_MASKCOUNT, 1);
}

void lbind_interrupt_clear(lua_State *L)
{
    lbind_interrupt = 0;
    if (lua_gethook(L) == stop_hook)
        lua_sethook(L, NULL, 0, 0);
}

unsigned lbind_interrupt_stops(void)
{
    return stops;
}

void lbind_interrupt_consume(lua_State *L)
{
    lbind_interrupt = 0;
    lua_rawgeti(L, LUA_REGISTRYINDEX, LUA_RIDX_MAINTHREAD);
    lua_State *main = lua_tothread(L, -1);
    lua_pop(L, 1);
    lua_sethook(main, stop_hook, LUA_MASKLINE, 0);
}
