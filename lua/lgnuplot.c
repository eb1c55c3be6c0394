/*
 * lgnuplot.c - drawing a figure of uq.plot with gnuplot: its files and the
 * child process. The plot file and a named CSV are written atomically
 * (mq_atomic_*: the old files stay until all went well), a CSV without a
 * name is a temporary file removed at the end; gnuplot reads a script on
 * a pipe, draws into the plot's temporary file (or as text on standard
 * output), and what it says on standard error is summarised in the error
 * when it fails. The helpers write the script's labels and data sources.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <lauxlib.h>

#include "lgnuplot.h"

/* True when an executable named gnuplot is in a directory of PATH. */
static int gnuplot_on_path(void)
{
    const char *p = getenv("PATH");
    while (p && *p) {
        size_t n = strcspn(p, ":");
        char exe[4096];
        snprintf(exe, sizeof exe, "%.*s%sgnuplot", (int)n, p, n ? "/" : "");
        if (access(exe, X_OK) == 0)
            return 1;
        p += n + (p[n] == ':');
    }
    return 0;
}

/* A new temporary file mavuq-<what>-XXXXXX in TMPDIR (or /tmp, *dir the
 * one taken), its name into path (len bytes): its descriptor, or -1. */
static int temp_file(char *path, size_t len, const char *what, const char **dir)
{
    *dir = getenv("TMPDIR");
    if (!*dir || !**dir || strlen(*dir) > len - 32)
        *dir = "/tmp";
    snprintf(path, len, "%s/mavuq-%s-XXXXXX", *dir, what);
    return mkstemp(path);
}

/* What an atomic write's error says, without its field ("path: "): the
 * plot's messages name their own (file, csv). */
static const char *write_error(const mq_error *err)
{
    return strncmp(err->msg, "path: ", 6) == 0 ? err->msg + 6 : err->msg;
}

/* Give up the plot and data files being written (the old ones stay), and
 * remove a temporary CSV. */
static void abandon(figure *f)
{
    mq_atomic_abort(&f->plot);
    mq_atomic_abort(&f->data);
    if (f->temp)
        remove(f->csv);
}

/* Give up the plot's files and raise when a, being written in place, is
 * a pipe: gnuplot opens the plot's files by name, and would wait on one. */
static void refuse_pipe(lua_State *L, figure *f, const mq_atomic_file *a, const char *field)
{
    struct stat st;
    if (!a->f || a->temp || fstat(fileno(a->f), &st) != 0 || !S_ISFIFO(st.st_mode))
        return;
    const char *path = a->path;
    abandon(f);
    luaL_error(L, "%s: %s: expected a regular file or a device, got the pipe '%s' (gnuplot "
                  "opens the plot's files by name)", f->fn, field, path);
}

/* The file that target names, its directory's links resolved, into buf
 * (len bytes): 0, or -1 when its directory cannot be resolved. */
static int resolved_name(const char *target, char *buf, size_t len)
{
    const char *slash = strrchr(target, '/');
    char dir[4096];
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - target) + (slash == target) : 1,
             slash ? target : ".");
    char *real = realpath(dir, NULL);
    if (!real)
        return -1;
    snprintf(buf, len, "%s/%s", real, slash ? slash + 1 : target);
    free(real);
    return 0;
}

/* True when the targets of a and b (their links followed) are one file:
 * the same device and inode when both exist, the same resolved name when
 * neither does. */
static int same_target(const mq_atomic_file *a, const mq_atomic_file *b)
{
    const char *ta = a->real ? a->real : a->path, *tb = b->real ? b->real : b->path;
    struct stat sa, sb;
    int ea = stat(ta, &sa) == 0, eb = stat(tb, &sb) == 0;
    if (ea || eb)
        return ea && eb && sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    char na[8192], nb[8192];
    return resolved_name(ta, na, sizeof na) == 0 && resolved_name(tb, nb, sizeof nb) == 0 &&
           strcmp(na, nb) == 0;
}

FILE *lbind_gnuplot_open_csv(lua_State *L, figure *f)
{
    if (!gnuplot_on_path())
        luaL_error(L, "uq.plot: gnuplot not found on PATH (install it: apt-get install "
                      "gnuplot-nox)");
    FILE *out;
    mq_error err;
    /* gnuplot draws into a temporary file beside the plot's (on standard
     * output when it cannot write it): it replaces the plot when all went well */
    if (f->file && mq_atomic_open(&f->plot, f->file, &err) != MQ_OK)
        luaL_error(L, "%s: file: %s", f->fn, write_error(&err));
    refuse_pipe(L, f, &f->plot, "file");
    if (f->file && mq_atomic_close(&f->plot, &err) != MQ_OK)
        luaL_error(L, "%s: file: %s", f->fn, write_error(&err));
    if (f->csv) {
        if (mq_atomic_open(&f->data, f->csv, &err) != MQ_OK) {
            mq_atomic_abort(&f->plot);
            luaL_error(L, "%s: csv: %s", f->fn, write_error(&err));
        }
        refuse_pipe(L, f, &f->data, "csv");
        if (f->file && same_target(&f->plot, &f->data)) {
            abandon(f);
            if (strcmp(f->csv, f->file) == 0)
                luaL_error(L, "%s: csv: expected a file other than the plot's, got '%s' for "
                              "both", f->fn, f->csv);
            luaL_error(L, "%s: csv: expected a file other than the plot's, got '%s', which "
                          "names the plot file '%s'", f->fn, f->csv, f->file);
        }
        return f->data.f;
    }
    const char *dir;
    int fd = temp_file(f->temp_path, sizeof f->temp_path, "plot", &dir);
    out = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!out) {
        if (fd >= 0) {
            close(fd);
            remove(f->temp_path);
        }
        luaL_error(L, "%s: cannot create a temporary file in '%s'", f->fn, dir);
    }
    f->csv = f->temp_path;
    f->temp = 1;
    return out;
}

void lbind_gnuplot_string(FILE *gp, const char *s)
{
    fputc('\'', gp);
    for (; *s; s++) {
        if (*s == '\'')
            fputc('\'', gp);
        fputc((unsigned char)*s < ' ' ? ' ' : *s, gp);
    }
    fputc('\'', gp);
}

void lbind_gnuplot_data(FILE *gp, const figure *f)
{
    lbind_gnuplot_string(gp, f->data.temp ? f->data.temp : f->csv);
    fputs(" skip 1", gp);
}

void lbind_gnuplot_give_up(lua_State *L, figure *f, FILE *csv, const mq_error *err)
{
    if (csv != f->data.f)
        fclose(csv);
    abandon(f);
    luaL_error(L, "%s: %s", f->fn, err->msg);
}

void lbind_gnuplot_set(FILE *gp, const char *what, const char *text)
{
    fprintf(gp, "set %s ", what);
    lbind_gnuplot_string(gp, text);
    fputs(" noenhanced\n", gp);
}

void lbind_gnuplot_ylabel(FILE *gp, const figure *f, const char *text, int margin)
{
    fputs("set ylabel ", gp);
    lbind_gnuplot_string(gp, text);
    fputs(f->file ? " noenhanced\n" : " noenhanced norotate\n", gp);
    if (margin || !f->file)
        fprintf(gp, "set lmargin %d\n", margin ? margin : (int)strlen(text) + 12);
}

/* Make the file gnuplot's standard error goes to and the command that
 * runs it so, into command (len bytes); 0, or -1. */
static int open_log(figure *f, char *command, size_t len)
{
    const char *dir;
    int fd = temp_file(f->log_path, sizeof f->log_path, "gnuplot", &dir);
    if (fd < 0)
        return -1;
    close(fd);
    /* the path in single quotes, each of its quotes as '\'' */
    size_t at = (size_t)snprintf(command, len, "gnuplot 2>'");
    for (const char *c = f->log_path; *c && at + 5 < len; c++)
        at += (size_t)snprintf(command + at, len - at, *c == '\'' ? "'\\''" : "%c", *c);
    snprintf(command + at, len - at, "'");
    return 0;
}

/* What gnuplot said, summarised: its located messages ("line 12: ...",
 * the script lines it echoes dropped), the warnings on stderr, the last
 * error into why (len bytes, "" for none); the log is removed. */
static void read_log(figure *f, char *why, size_t len)
{
    why[0] = '\0';
    FILE *log = fopen(f->log_path, "r");
    char line[512];
    while (log && fgets(line, sizeof line, log)) {
        line[strcspn(line, "\n")] = '\0';
        const char *at = strstr(line, "line ");
        if (line[0] != '"' || !at)
            continue; /* an echoed script line or a caret */
        if (strstr(at, "warning:"))
            fprintf(stderr, "%s: gnuplot: %s\n", f->fn, at);
        else
            snprintf(why, len, "%s", at);
    }
    if (log)
        fclose(log);
    remove(f->log_path);
}

FILE *lbind_gnuplot_start(lua_State *L, figure *f, FILE *csv)
{
    mq_error err;
    int bad = 0;
    if (f->data.f == csv) {
        bad = mq_atomic_close(&f->data, &err) != MQ_OK;
    } else {
        errno = 0;
        bad = ferror(csv);
        bad = (fclose(csv) != 0) | bad;
        snprintf(err.msg, sizeof err.msg, "error writing '%s': %s", f->csv,
                 strerror(errno ? errno : EIO));
    }
    if (bad) {
        abandon(f);
        luaL_error(L, "%s: csv: %s", f->fn, write_error(&err));
    }
    fflush(stdout); /* the text terminal draws after what was printed */
    char command[2200];
    if (open_log(f, command, sizeof command) != 0) {
        abandon(f);
        luaL_error(L, "%s: cannot create a temporary file for gnuplot's messages", f->fn);
    }
    f->sigpipe = signal(SIGPIPE, SIG_IGN); /* a gnuplot that died is reported, not fatal */
    FILE *gp = popen(command, "w");
    if (!gp) {
        signal(SIGPIPE, f->sigpipe);
        abandon(f);
        remove(f->log_path);
        luaL_error(L, "uq.plot: cannot run gnuplot");
    }
    fputs("set encoding utf8\n", gp);
    if (!f->file)
        fputs("set terminal dumb 100,30\n", gp);
    else if (f->png)
        fprintf(gp, "set terminal pngcairo size %d,%d enhanced font \"Sans,11\"\n", f->width,
                f->height);
    else
        fprintf(gp, "set terminal svg size %d,%d dynamic enhanced font \"Sans,12\"\n",
                f->width, f->height);
    if (f->file) {
        fputs("set output ", gp);
        lbind_gnuplot_string(gp, f->plot.temp ? f->plot.temp : f->file);
        fputc('\n', gp);
    }
    fputs("set datafile separator ','\nset key outside below center horizontal\nset grid\n", gp);
    return gp;
}

int lbind_gnuplot_finish(lua_State *L, figure *f, FILE *gp)
{
    fputs("unset output\n", gp);
    int status = pclose(gp);
    signal(SIGPIPE, f->sigpipe);
    char why[400];
    read_log(f, why, sizeof why);
    if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        abandon(f);
    if (status == -1)
        return luaL_error(L, "%s: lost track of gnuplot", f->fn);
    if (!WIFEXITED(status))
        return luaL_error(L, "%s: gnuplot was killed (signal %d)", f->fn, WTERMSIG(status));
    if (WEXITSTATUS(status) != 0)
        return luaL_error(L, "%s: gnuplot failed (exit status %d)%s%s", f->fn,
                          WEXITSTATUS(status), why[0] ? ": " : "", why);
    mq_error err;
    if (mq_atomic_commit(&f->data, &err) != MQ_OK) {
        abandon(f);
        return luaL_error(L, "%s: csv: %s", f->fn, err.msg);
    }
    if (mq_atomic_commit(&f->plot, &err) != MQ_OK)
        return luaL_error(L, "%s: file: %s", f->fn, err.msg);
    if (f->temp)
        remove(f->csv);
    if (f->file)
        lua_pushstring(L, f->file);
    else
        lua_pushnil(L);
    if (f->temp)
        lua_pushnil(L);
    else
        lua_pushstring(L, f->csv);
    return 2;
}

void lbind_gnuplot_xlabel(FILE *gp, const char *name)
{
    lbind_gnuplot_set(gp, "xlabel", strcmp(name, "y") == 0 ? "index k" : "t [s]");
}

void lbind_gnuplot_heading(FILE *gp, const figure *f, const char *def, const char *provenance)
{
    lbind_gnuplot_string(gp, f->title ? f->title : def);
    fputs(".\"\\n\".", gp);
    lbind_gnuplot_string(gp, provenance);
}

void lbind_gnuplot_title(FILE *gp, const figure *f, const char *def, const char *provenance)
{
    fputs("set title ", gp);
    lbind_gnuplot_heading(gp, f, def, provenance);
    fputs(" noenhanced\n", gp);
}

void lbind_gnuplot_xrange(FILE *gp, double lo, double hi)
{
    if (hi > lo)
        fprintf(gp, "set xrange [%.17g:%.17g]\n", lo, hi);
}

