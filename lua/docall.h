/*
 * docall.h - how the mavuq shell runs a chunk (private to lua/): in
 * protected mode with a traceback, Ctrl-C stopping it, and its error
 * reported on standard error.
 */
#ifndef DOCALL_H
#define DOCALL_H

#include <lua.h>

#define PROGNAME "mavuq"

/* The prefix of error messages: PROGNAME; NULL in the REPL. */
extern const char *progname;

/* Print msg on stderr, prefixed with "name: " when name is not NULL. */
void print_message(const char *name, const char *msg);
/* If status is an error, print and pop the error message on top of the
 * stack. Returns status unchanged. */
int report(lua_State *L, int status);

/* Set the disposition of SIGINT, and of SIGTERM (what mpirun and batch
 * systems send to stop a job), to handler (no SA_RESTART). */
void set_sigint(void (*handler)(int));
/* lua_pcall with msgh as message handler (0: none) while Ctrl-C stops
 * the call: a first Ctrl-C makes Lua stop at its next instruction and
 * simulations at their next step (lmavuq_interrupt), a second kills the
 * program; SIGINT is back to its default afterwards. Returns status. */
int interruptible_pcall(lua_State *L, int narg, int nres, int msgh);
/* Whether a SIGINT or SIGTERM ever stopped a chunk of this process. */
int stopped_by_signal(void);
/* Call the function below narg arguments, interruptibly and with the
 * traceback handler; leaves nres results or the message. Returns status. */
int docall(lua_State *L, int narg, int nres);

#endif
