/*
 * main.c - the mavuq program: a Lua 5.4 shell for uncertainty quantification
 * of multirotor flight.
 *
 *   mavuq [options] [script [args]]
 *
 * It behaves like lua(1): it opens the standard libraries and the mavuq
 * module (as `require "mavuq"` and as the global `uq`), builds the global
 * `arg` table, runs -e statements, -l libraries and the script in order, and
 * then, when asked with -i or when there is nothing else to do and stdin is
 * a terminal, enters a read-eval-print loop on GNU readline. Before the
 * options it runs MAVUQ_INIT (a chunk, or "@file"), unless -E is given.
 *
 * The loop keeps its history in ~/.mavuq_history (or $MAVUQ_HISTORY),
 * completes names, fields and methods with TAB, shows tables as bounded
 * constructors (pretty.c) and takes its prompts from _PROMPT and _PROMPT2.
 *
 * Every chunk runs in protected mode with a traceback message handler. While
 * a chunk runs, Ctrl-C makes Lua raise "interrupted!" at its next
 * instruction, and a running simulation or ensemble stop and return what
 * they did, the chunk then stopping at its next line (lmavuq_interrupt); a
 * second Ctrl-C kills the program. At the prompt, Ctrl-C discards the input
 * typed so far (including an unfinished multi-line chunk) and prompts again.
 */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200809L
#endif

#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <unistd.h>

#include <readline/readline.h>
#include <readline/history.h>

#include <lua.h>
#include <lauxlib.h>
#include <lualib.h>

#include "lmavuq.h"
#include "lshard.h"
#include "mavuq/mavuq.h"
#include "mavuq/uq.h"
#include "pretty.h"

#define PROGNAME "mavuq"
#define VERSION_LINE PROGNAME " " MQ_VERSION_STRING " (" LUA_RELEASE ")"
#define HINT_LINE "help() lists what there is; Ctrl-D exits."
#define PROMPT_FIRST "mavuq> "
#define PROMPT_MORE "   >> "
#define EOF_MARK "<eof>"   /* how the parser ends an incomplete chunk's error */
#define HISTORY_NAME ".mavuq_history"   /* in $HOME */
#define HISTORY_LINES 1000
#define INDEX_CHAIN 8      /* how many __index tables completion follows */
/* What ends the name TAB completes: anything but letters, digits and '_'. */
#define WORD_BREAKS " \t\n\"\\'`@$><=;|&{}()[]+-*/%^#~,.:!?"

/* Option flags found by collect_args. */
enum { HAS_ERROR = 1, HAS_I = 2, HAS_V = 4, HAS_E = 8, HAS_H = 16, HAS_NOENV = 32,
       HAS_SHARD = 64, HAS_MERGE = 128 };

/* Outcomes of reading input, besides the LUA_* status of a compiled chunk. */
enum { READ_EOF = -1, READ_INTR = -2 };

static const char *progname = PROGNAME;   /* error prefix; NULL in the REPL */
static lua_State *running_L = NULL;       /* the state the SIGINT hook targets */
static volatile sig_atomic_t prompt_interrupted = 0;
static char *accepted_line = NULL;        /* set by on_line */
static int line_done = 0;                 /* set by on_line */
static char history_path[4096];           /* "" when there is no history file */
static lua_State *completion_L = NULL;    /* the state TAB completion looks in */
static int completion_list = 0;           /* stack index of the matches */
static lua_Integer completion_next = 0;   /* the last match returned */

/* ---- messages --------------------------------------------------------- */

/* Print msg on stderr, prefixed with "name: " when name is not NULL. */
static void print_message(const char *name, const char *msg)
{
    if (name != NULL)
        fprintf(stderr, "%s: ", name);
    fprintf(stderr, "%s\n", msg);
    fflush(stderr);
}

/* If status is an error, print and pop the error message on top of the
 * stack. Returns status unchanged. */
static int report(lua_State *L, int status)
{
    if (status != LUA_OK) {
        const char *msg = lua_tostring(L, -1);
        print_message(progname, msg != NULL ? msg : "(error object is not a string)");
        lua_pop(L, 1);
    }
    return status;
}

/* Write the usage text to out; bad (may be NULL) is the offending option. */
static void print_usage(FILE *out, const char *bad)
{
    if (bad != NULL && (((bad[1] == 'e' || bad[1] == 'l') && bad[2] == '\0') ||
                        strcmp(bad, "--shard") == 0))
        fprintf(out, "%s: '%s' needs argument\n", PROGNAME, bad);
    else if (bad != NULL)
        fprintf(out, "%s: unrecognized option '%s'\n", PROGNAME, bad);
    fprintf(out,
            "usage: %s [options] [script [args]]\n"
            "Available options are:\n"
            "  -e stat    execute string 'stat'\n"
            "  -E         ignore environment variables\n"
            "  -i         enter interactive mode after executing 'script'\n"
            "  -l mod     require library 'mod' into global 'mod'\n"
            "  -l g=mod   require library 'mod' into global 'g'\n"
            "  -v         show version information\n"
            "  --shard i/n  run shard i of n of every ensemble, each saved to\n"
            "             shard<i>of<n>.<k>.h5 (k: the ensemble's number in the script)\n"
            "  --merge out files...  merge shard files into the study file out\n"
            "  -h, --help show this help\n"
            "  --         stop handling options\n"
            "  -          stop handling options and execute stdin\n",
            PROGNAME);
    fflush(out);
}

/* ---- protected calls and Ctrl-C --------------------------------------- */

/* Set the disposition of SIGINT, and of SIGTERM (what mpirun and batch
 * systems send to stop a job), to handler (no SA_RESTART). */
static void set_sigint(void (*handler)(int))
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
    lmavuq_interrupt(running_L);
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

/* lua_pcall with msgh as message handler (0: none) while Ctrl-C stops
 * the call; SIGINT is back to its default afterwards. Returns status. */
static int interruptible_pcall(lua_State *L, int narg, int nres, int msgh)
{
    int status;
    running_L = L;
    set_sigint(on_chunk_sigint);
    status = lua_pcall(L, narg, nres, msgh);
    set_sigint(SIG_DFL);
    lmavuq_interrupt_clear(L); /* Ctrl-C arrived as the call ended */
    return status;
}

/* Call the function below narg arguments, interruptibly and with the
 * traceback handler; leaves nres results or the message. Returns status. */
static int docall(lua_State *L, int narg, int nres)
{
    int base = lua_gettop(L) - narg;
    int status;
    lua_pushcfunction(L, msghandler);
    lua_insert(L, base);
    status = interruptible_pcall(L, narg, nres, base);
    lua_remove(L, base);
    return status;
}

/* Run string s named chunkname; reports errors. Returns status. */
static int dostring(lua_State *L, const char *s, const char *chunkname)
{
    int status = luaL_loadbuffer(L, s, strlen(s), chunkname);
    if (status == LUA_OK)
        status = docall(L, 0, 0);
    return report(L, status);
}

/* Handle "-l spec": global = require(mod), where spec is "mod" or "g=mod". */
static int dolibrary(lua_State *L, const char *spec)
{
    const char *eq = strchr(spec, '=');
    const char *modname = eq != NULL ? eq + 1 : spec;
    size_t globlen = eq != NULL ? (size_t)(eq - spec) : strlen(spec);
    int status;
    lua_getglobal(L, "require");
    lua_pushstring(L, modname);
    status = docall(L, 1, 1);
    if (status == LUA_OK) {   /* _G[global] = module; the name stays alive */
        lua_pushlstring(L, spec, globlen);
        lua_insert(L, -2);
        lua_setglobal(L, lua_tostring(L, -2));
        lua_pop(L, 1);
    }
    return report(L, status);
}

/* ---- command line ----------------------------------------------------- */

/* Scan argv for options. Sets *script to the index of the script name (argc
 * when there is none; after --merge, of its output file) or, on a bad
 * option, to that option's index; *shard to the argument of --shard.
 * Returns the HAS_* flags. */
static int collect_args(char **argv, int argc, int *script, const char **shard)
{
    int flags = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        *script = i;
        if (a[0] != '-' || a[1] == '\0')      /* script name, or "-": stdin */
            return flags;
        if (strcmp(a, "--") == 0) {            /* script (if any) follows */
            *script = i + 1;
            return flags;
        }
        if (strcmp(a, "--merge") == 0) {       /* its output and files follow */
            *script = i + 1;
            return flags | HAS_MERGE;
        }
        if (strcmp(a, "--shard") == 0) {
            if (++i >= argc)
                return flags | HAS_ERROR;
            *shard = argv[i];
            flags |= HAS_SHARD;
        } else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0)
            flags |= HAS_H;
        else if (strcmp(a, "-i") == 0)
            flags |= HAS_I;
        else if (strcmp(a, "-v") == 0)
            flags |= HAS_V;
        else if (strcmp(a, "-E") == 0)
            flags |= HAS_NOENV;
        else if (a[1] == 'e' || a[1] == 'l') {
            if (a[1] == 'e')
                flags |= HAS_E;
            if (a[2] == '\0' && (++i >= argc || argv[i][0] == '-'))
                return flags | HAS_ERROR;      /* *script still names it */
        } else
            return flags | HAS_ERROR;
    }
    *script = argc;
    return flags;
}

/* Set the global `arg`: argv[script] at index 0, what follows at 1..n and
 * the program and its options at negative indices. */
static void create_arg_table(lua_State *L, char **argv, int argc, int script)
{
    if (script == argc)
        script = 0;                            /* no script: program at 0 */
    lua_createtable(L, argc - script - 1, script + 1);
    for (int i = 0; i < argc; i++) {
        lua_pushstring(L, argv[i]);
        lua_rawseti(L, -2, i - script);
    }
    lua_setglobal(L, "arg");
}

/* Run the -e and -l options found before argv[script] in order.
 * Returns 1 when all of them succeeded, 0 after the first error. */
static int run_options(lua_State *L, char **argv, int script)
{
    for (int i = 1; i < script; i++) {
        char opt = argv[i][1];
        if (opt != 'e' && opt != 'l')
            continue;
        const char *extra = argv[i][2] != '\0' ? argv[i] + 2 : argv[++i];
        if (opt == 'e' ? dostring(L, extra, "=(command line)") != LUA_OK
                       : dolibrary(L, extra) != LUA_OK)
            return 0;
    }
    return 1;
}

/* Push arg[1..#arg] and return how many were pushed. */
static int push_script_args(lua_State *L)
{
    int i, n;
    if (lua_getglobal(L, "arg") != LUA_TTABLE)
        luaL_error(L, "'arg' is not a table");
    n = (int)luaL_len(L, -1);
    luaL_checkstack(L, n + 3, "too many arguments to script");
    for (i = 1; i <= n; i++)
        lua_rawgeti(L, -i, i);
    lua_remove(L, -i);
    return n;
}

/* Load and run file fname (NULL: stdin), passing arg[1..#arg] as `...`
 * when with_args; reports errors. Returns status. */
static int run_file(lua_State *L, const char *fname, int with_args)
{
    int status = luaL_loadfile(L, fname);
    if (status == LUA_OK)
        status = docall(L, with_args ? push_script_args(L) : 0, LUA_MULTRET);
    return report(L, status);
}

/* The file of the script argv[script]: NULL (stdin) for "-" not after "--". */
static const char *script_file(char **argv, int script)
{
    const char *s = argv[script];
    return strcmp(s, "-") == 0 && strcmp(argv[script - 1], "--") != 0 ? NULL : s;
}

/* ---- history ---------------------------------------------------------- */

/* Find the history file: $MAVUQ_HISTORY, else ~/.mavuq_history; none when
 * stdin is not a terminal, MAVUQ_HISTORY is empty, HOME is unset or the
 * name is too long. Then load it, if it can be read. */
static void open_history(void)
{
    const char *env = getenv("MAVUQ_HISTORY"), *home = getenv("HOME");
    int n = -1, tty = isatty(STDIN_FILENO);
    if (tty && env != NULL)
        n = snprintf(history_path, sizeof history_path, "%s", env);
    else if (tty && home != NULL && home[0] != '\0')
        n = snprintf(history_path, sizeof history_path, "%s/%s", home, HISTORY_NAME);
    if (n < 0 || (size_t)n >= sizeof history_path)
        history_path[0] = '\0';
    using_history();
    if (history_path[0] != '\0')
        read_history(history_path);
}

/* Add line to the history and to the end of the history file (writing the
 * whole file when appending fails, as when it does not exist yet). Errors
 * are ignored. */
static void remember_line(const char *line)
{
    add_history(line);
    if (history_path[0] != '\0' && append_history(1, history_path) != 0)
        write_history(history_path);
}

/* Keep the last HISTORY_LINES lines of the history file. */
static void close_history(void)
{
    if (history_path[0] != '\0')
        history_truncate_file(history_path, HISTORY_LINES);
}

/* ---- TAB completion --------------------------------------------------- */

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

/* ---- line input ------------------------------------------------------- */

/* SIGINT at the prompt: only note it; read_line discards the line. */
static void on_prompt_sigint(int sig)
{
    (void)sig;
    prompt_interrupted = 1;
}

/* readline's line handler: keep the line (NULL at EOF), stop reading. */
static void on_line(char *line)
{
    accepted_line = line;
    line_done = 1;
    rl_callback_handler_remove();
}

/* Restore the terminal as readline does, minus the newline readline 8.2
 * writes once it has seen EOF (a flag the callback interface never clears);
 * read_line writes its own. */
static void deprep_terminal(void)
{
#if RL_READLINE_VERSION >= 0x0802
    rl_eof_found = 0;
#endif
    rl_deprep_terminal();
}

/* After Ctrl-C at the prompt: show "^C" after the line, reset readline. */
static void abandon_line(void)
{
    rl_point = rl_end;
    rl_redisplay();
    fputs("^C", stdout);
    fflush(stdout);
    rl_free_line_state();
    rl_callback_sigcleanup();
    rl_cleanup_after_signal();
    rl_callback_handler_remove();
}

/* Read a line with prompt using readline's callback interface, waiting in
 * pselect so that Ctrl-C is seen at once. Non-empty lines go to history
 * (remember_line).
 * Returns LUA_OK with a malloc'd *line, READ_EOF or READ_INTR. */
static int read_line(const char *prompt, char **line)
{
    sigset_t block, saved, waitmask;
    int fd, interrupted;
    sigemptyset(&block);
    sigaddset(&block, SIGINT);
    sigprocmask(SIG_BLOCK, &block, &saved);
    waitmask = saved;
    sigdelset(&waitmask, SIGINT);
    set_sigint(on_prompt_sigint);
    prompt_interrupted = 0;
    line_done = 0;
    accepted_line = NULL;
    rl_callback_handler_install(prompt, on_line);
    fd = fileno(rl_instream != NULL ? rl_instream : stdin);
    while (!line_done && !prompt_interrupted) {
        fd_set fds;
        int n;
        FD_ZERO(&fds);
        FD_SET(fd, &fds);
        n = pselect(fd + 1, &fds, NULL, NULL, NULL, &waitmask);
        if (n > 0)
            rl_callback_read_char();
        else if (n < 0 && errno != EINTR)
            break;                             /* unreadable input: EOF */
    }
    interrupted = !line_done && prompt_interrupted;
    if (interrupted)
        abandon_line();
    else if (!line_done)
        rl_callback_handler_remove();
    sigprocmask(SIG_SETMASK, &saved, NULL);    /* a pending ^C hits our flag */
    set_sigint(SIG_DFL);
    if (accepted_line == NULL) {               /* ^C or EOF: end the line */
        fputs("\n", stdout);
        fflush(stdout);
        return interrupted ? READ_INTR : READ_EOF;
    }
    if (accepted_line[0] != '\0')
        remember_line(accepted_line);
    *line = accepted_line;
    return LUA_OK;
}

/* ---- the REPL --------------------------------------------------------- */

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

/* The read-eval-print loop, with the history file and TAB completion;
 * returns at EOF. Clears the stack. */
static void repl(lua_State *L)
{
    const char *saved = progname;
    int status;
    progname = NULL;
    completion_L = L;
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
    completion_L = NULL;
    progname = saved;
}

/* ---- main ------------------------------------------------------------- */

/* Open the standard libraries (which ignore LUA_PATH and LUA_CPATH when
 * noenv) and mavuq (package.loaded.mavuq and _G.uq; _G.help = uq.help when
 * there is one). */
static void open_libraries(lua_State *L, int noenv)
{
    if (noenv) {
        lua_pushboolean(L, 1);
        lua_setfield(L, LUA_REGISTRYINDEX, "LUA_NOENV");
    }
    luaL_openlibs(L);
    luaL_requiref(L, "mavuq", luaopen_mavuq, 0);
    if (lua_getfield(L, -1, "help") != LUA_TNIL)
        lua_setglobal(L, "help");
    else
        lua_pop(L, 1);
    lua_setglobal(L, "uq");
}

/* Run $MAVUQ_INIT when it is set: "@name" runs the file name, anything
 * else runs as the chunk "=MAVUQ_INIT"; reports errors. Returns status. */
static int run_init(lua_State *L)
{
    const char *init = getenv("MAVUQ_INIT");
    if (init == NULL)
        return LUA_OK;
    if (init[0] == '@')
        return run_file(L, init + 1, 0);
    return dostring(L, init, "=MAVUQ_INIT");
}

/* The whole program, in protected mode: argc (integer) and argv (light
 * userdata) are the arguments. Returns a boolean: whether all went well. */
static int pmain(lua_State *L)
{
    int argc = (int)lua_tointeger(L, 1), script;
    char **argv = (char **)lua_touserdata(L, 2);
    const char *shard_text = NULL;
    int flags = collect_args(argv, argc, &script, &shard_text), shard, shards;
    if (flags & (HAS_ERROR | HAS_H)) {
        print_usage(flags & HAS_ERROR ? stderr : stdout,
                    flags & HAS_ERROR ? argv[script] : NULL);
        lua_pushboolean(L, !(flags & HAS_ERROR));
        return 1;
    }
    if ((flags & HAS_V) && !(flags & HAS_I)) {
        printf("%s\n", VERSION_LINE);
        fflush(stdout);
    }
    open_libraries(L, flags & HAS_NOENV);
    lua_gc(L, LUA_GCGEN, 0, 0);                /* as lua(1) does */
    if (flags & HAS_MERGE) {
        if (script >= argc)
            return luaL_error(L, "--merge: expected the output file and the shards' files");
        lbind_merge_command(L, argv[script], argv + script + 1, argc - script - 1);
        lua_pushboolean(L, 1);
        return 1;
    }
    if (flags & HAS_SHARD) {
        if (!lbind_parse_shard(shard_text, &shard, &shards))
            return luaL_error(L, "--shard: expected i/n with 1 <= i <= n, got '%s'", shard_text);
        if (mq_cluster_size() > 1)
            return luaL_error(L, "--shard: expected one process, got an MPI job of %d: the "
                                 "ranks already share every ensemble", mq_cluster_size());
        lbind_set_shard(L, shard, shards);
    }
    create_arg_table(L, argv, argc, script);
    if ((!(flags & HAS_NOENV) && run_init(L) != LUA_OK)
        || !run_options(L, argv, script)
        || (script < argc && run_file(L, script_file(argv, script), 1) != LUA_OK))
        return 0;                              /* lua_toboolean(nil) is 0 */
    if (flags & HAS_I)
        repl(L);
    else if (script == argc && !(flags & (HAS_E | HAS_V))) {
        if (isatty(STDIN_FILENO))
            repl(L);
        else if (run_file(L, NULL, 0) != LUA_OK)
            return 0;
    }
    lua_pushboolean(L, 1);
    return 1;
}

/* Set up readline (SIGINT, completion), run pmain protected, and turn its
 * result into the exit status. */
int main(int argc, char **argv)
{
    mq_cluster_start(&argc, &argv);
    if (mq_cluster_rank() > 0) { /* rank 0 of an MPI job prints and writes for the job */
        if (!freopen("/dev/null", "w", stdout) || !freopen("/dev/null", "w", stderr))
            mq_cluster_abort(EXIT_FAILURE);
        mq_atomic_discard(1);
    }
    lua_State *L = luaL_newstate();
    int status, ok;
    if (L == NULL) {
        print_message(PROGNAME, "cannot create state: not enough memory");
        return EXIT_FAILURE;
    }
    rl_readline_name = "mavuq";
    rl_catch_signals = 0;                      /* read_line handles SIGINT */
    rl_deprep_term_function = deprep_terminal;
    rl_attempted_completion_function = complete;
    rl_completer_word_break_characters = WORD_BREAKS;
    lua_pushcfunction(L, pmain);
    lua_pushinteger(L, argc);
    lua_pushlightuserdata(L, argv);
    status = lua_pcall(L, 2, 1, 0);
    ok = lua_toboolean(L, -1);
    report(L, status);
    lua_close(L);
    if (!(status == LUA_OK && ok) && mq_cluster_size() > 1)
        mq_cluster_abort(EXIT_FAILURE); /* the other ranks may wait for this one */
    mq_cluster_stop();
    return (status == LUA_OK && ok) ? EXIT_SUCCESS : EXIT_FAILURE;
}
