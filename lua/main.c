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
 * --shard i/n runs a shard of every ensemble, --merge joins shard files.
 *
 * This file is the command line and the script runner. Every chunk runs
 * in protected mode with a traceback, Ctrl-C stopping it (docall.c); the
 * loop is repl.c, with its lines and history (input.c), TAB completion
 * (complete.c) and its printer (pretty.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <lua.h>
#include <lauxlib.h>
#include <lualib.h>

#include "complete.h"
#include "docall.h"
#include "input.h"
#include "lmavuq.h"
#include "lshard.h"
#include "mavuq/mavuq.h"
#include "mavuq/uq.h"
#include "repl.h"

/* Option flags found by collect_args. */
enum { HAS_ERROR = 1, HAS_I = 2, HAS_V = 4, HAS_E = 8, HAS_H = 16, HAS_NOENV = 32,
       HAS_SHARD = 64, HAS_MERGE = 128 };

/* ---- command line ----------------------------------------------------- */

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
    setup_line_input();
    setup_completion();
    lua_pushcfunction(L, pmain);
    lua_pushinteger(L, argc);
    lua_pushlightuserdata(L, argv);
    status = lua_pcall(L, 2, 1, 0);
    ok = lua_toboolean(L, -1);
    report(L, status);
    lua_close(L);
    if (!(status == LUA_OK && ok) && mq_cluster_size() > 1) {
        /* a signal stops a job's every rank: rank 0, which prints for the
         * job, gets the time to say so before this rank's abort ends it */
        if (mq_cluster_rank() > 0 && stopped_by_signal())
            sleep(2);
        mq_cluster_abort(EXIT_FAILURE); /* the other ranks may wait for this one */
    }
    mq_cluster_stop();
    return (status == LUA_OK && ok) ? EXIT_SUCCESS : EXIT_FAILURE;
}
