/*
 * lplot.c - uq.plot: figures of results drawn by gnuplot. Each function
 * takes one table of options, writes its data to a CSV file, then pipes a
 * script reading that file to gnuplot (a child process), which draws to an
 * SVG or PNG file or, without a file, as text on standard output:
 *   uq.plot.tunnel     mean over time with mean +- k std bands, and the
 *                      moments of a second result as lines on top
 *   uq.plot.moments    mean and std over time of several outputs
 *   uq.plot.sobol      Sobol indices of each input over time, stacked
 *   uq.plot.histogram  density of the samples of one output
 * Each returns the plot file (nil for the terminal) and the CSV file (nil
 * when it was a temporary one). Everything is validated, the data computed
 * and the CSV opened before gnuplot starts: nothing raises while gnuplot or
 * the CSV is open.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <lauxlib.h>

#include "lplot.h"
#include "lresult.h"
#include "lutil.h"
#include "mavuq/uq.h"

enum { MAX_SIGMAS = 8, MAX_BINS = 10000 };
static const char *const COLOR_RESULT = "#1f77b4", *const COLOR_COMPARE = "#d62728";

/* The unit of output name of r, or NULL when it has none. */
static const char *unit_of(const mq_result *r, const char *name)
{
    const char *u = mq_study_unit(mq_result_study(r), name);
    return u[0] ? u : NULL;
}

/* The symbol of output name into buf: r_x for rx, v_y for vy, else the
 * name; with " [unit]" appended when with_unit and it has one. */
static void label_of(char *buf, size_t size, const mq_result *r, const char *name,
                     int with_unit)
{
    const char *u = with_unit ? unit_of(r, name) : NULL;
    if (strlen(name) == 2 && strchr("rv", name[0]) && strchr("xyz", name[1]))
        snprintf(buf, size, "%c_%c%s%s%s", name[0], name[1], u ? " [" : "", u ? u : "",
                 u ? "]" : "");
    else
        snprintf(buf, size, "%s%s%s%s", name, u ? " [" : "", u ? u : "", u ? "]" : "");
}

/* What every plot shares: its function name, output, CSV and title. */
typedef struct {
    const char *fn;        /* "uq.plot.tunnel", for messages */
    const char *file;      /* the plot file; NULL draws on the terminal */
    int png;               /* file is a PNG (else an SVG) */
    const char *csv;       /* the data file */
    int temp;              /* csv is a temporary file, removed at the end */
    char temp_path[1024];
    char log_path[1024];   /* gnuplot's standard error, summarised afterwards */
    mq_atomic_file data;   /* csv being written, when it is not temporary */
    mq_atomic_file plot;   /* the plot file gnuplot writes: its temporary file */
    const char *title;     /* NULL: the plot's own */
    void (*sigpipe)(int);  /* SIGPIPE's handler while gnuplot runs */
} figure;

/* Push field `key` of the options (argument 1); its type, or an error
 * naming it when it is neither `type` nor nil. */
static int get_field(lua_State *L, const figure *f, const char *key, int type, const char *what)
{
    int t = lua_getfield(L, 1, key);
    if (t != type && t != LUA_TNIL)
        luaL_error(L, "%s: %s: expected %s, got %s", f->fn, key, what, luaL_typename(L, -1));
    return t;
}

/* The string field key (left on the stack), or NULL when absent. */
static const char *get_string(lua_State *L, const figure *f, const char *key)
{
    return get_field(L, f, key, LUA_TSTRING, "a string") == LUA_TNIL
               ? NULL
               : lbind_text(L, -1, f->fn, key);
}

/* Check the options table and read its file, csv and title; fields lists
 * the keys the function takes (NULL-terminated). */
static void begin(lua_State *L, figure *f, const char *fn, const char *const *fields)
{
    memset(f, 0, sizeof *f);
    f->fn = fn;
    if (!lua_istable(L, 1))
        luaL_error(L, "%s: expected a table of options { result = ..., ... }, got %s", fn,
                   luaL_typename(L, 1));
    lua_settop(L, 1);
    lua_pushnil(L);
    while (lua_next(L, 1)) {
        const char *const *k = fields;
        while (*k && !(lua_type(L, -2) == LUA_TSTRING && strcmp(*k, lua_tostring(L, -2)) == 0))
            k++;
        if (!*k) {
            luaL_Buffer b;
            luaL_buffinit(L, &b);
            for (k = fields; *k; k++) {
                luaL_addstring(&b, k == fields ? "" : ", ");
                luaL_addstring(&b, *k);
            }
            luaL_pushresult(&b);
            const char *key = luaL_tolstring(L, -3, NULL);
            luaL_error(L, "%s: no field '%s' (fields: %s)", fn, key, lua_tostring(L, -2));
        }
        lua_pop(L, 1);
    }
    if ((f->file = get_string(L, f, "file"))) {
        const char *ext = strrchr(f->file, '.');
        if (ext && strchr(ext, '/'))
            ext = NULL;
        if (!ext || (strcasecmp(ext, ".svg") != 0 && strcasecmp(ext, ".png") != 0))
            luaL_error(L, "%s: file: expected a name ending in .svg or .png, got '%s'", fn,
                       f->file);
        f->png = strcasecmp(ext, ".png") == 0;
    }
    if (!(f->csv = get_string(L, f, "csv")) && f->file) {
        lua_pushlstring(L, f->file, (size_t)(strrchr(f->file, '.') - f->file));
        lua_pushliteral(L, ".plot.csv"); /* not the name of a CSV the user writes */
        lua_concat(L, 2);
        f->csv = lua_tostring(L, -1);
    }
    f->title = get_string(L, f, "title");
}

/* The result in field key (left on the stack); NULL when absent and not
 * required. */
static mq_result *get_result(lua_State *L, const figure *f, const char *key, int required)
{
    lua_getfield(L, 1, key);
    result_box *b = luaL_testudata(L, -1, RESULT_T);
    if (!b && (required || !lua_isnil(L, -1)))
        luaL_error(L, "%s: %s: expected a result of s:pce or s:montecarlo, got %s", f->fn, key,
                   luaL_typename(L, -1));
    if (b && !b->r)
        luaL_error(L, "%s: %s: the result is closed", f->fn, key);
    if (b && mq_study_done(mq_result_study(b->r)) == 0)
        luaL_error(L, "%s: %s: expected a result with samples done, got none of its %d (see "
                      ":failures())", f->fn, key, mq_study_samples(mq_result_study(b->r)));
    return b ? b->r : NULL;
}

/* The output named by the string at idx (field `what` in messages): its
 * index among the series (*series 1) or the scalars (*series 0). */
static int find_output(lua_State *L, const figure *f, const mq_result *b, int idx,
                       const char *what, int *series)
{
    int index;
    mq_error err;
    if (lua_type(L, idx) != LUA_TSTRING)
        luaL_error(L, "%s: %s: expected an output name, got %s", f->fn, what,
                   luaL_typename(L, idx));
    if (mq_study_find(mq_result_study(b), lbind_text(L, idx, f->fn, "output"), series, &index,
                      &err) != MQ_OK)
        luaL_error(L, "%s: %s: %s", f->fn, what, err.msg);
    return index;
}

/* The series named by the string at idx, or an error for a scalar. */
static int find_series(lua_State *L, const figure *f, const mq_result *b, int idx,
                       const char *what)
{
    int series, j = find_output(L, f, b, idx, what, &series);
    if (!series)
        luaL_error(L, "%s: %s: expected a series over time, got the scalar '%s'", f->fn, what,
                   lua_tostring(L, idx));
    return j;
}

/* The kind of a result in legends: "MC", "PCE", or the surrogate's family. */
static const char *kind_of(const mq_result *r)
{
    const mq_surrogate *s = mq_result_surrogate(r);
    if (!s)
        return "MC";
    const char *family = mq_surrogate_method(s)->ops.surrogate->family;
    return strcmp(family, "pce") == 0 ? "PCE" : family;
}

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

/* Check that gnuplot can run and the plot file be written, then open the
 * CSV (a temporary file when none is named), refusing a CSV that is the
 * plot file under another name. */
static FILE *open_csv(lua_State *L, figure *f)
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

/* Write s as a gnuplot string (single quotes doubled, control characters
 * as spaces). */
static void put_string(FILE *gp, const char *s)
{
    fputc('\'', gp);
    for (; *s; s++) {
        if (*s == '\'')
            fputc('\'', gp);
        fputc((unsigned char)*s < ' ' ? ' ' : *s, gp);
    }
    fputc('\'', gp);
}

/* Write the data source of a plot element: the CSV (while it is being
 * written, its temporary file), past its header. */
static void put_data(FILE *gp, const figure *f)
{
    put_string(gp, f->data.temp ? f->data.temp : f->csv);
    fputs(" skip 1", gp);
}

/* Give up the figure whose CSV is being written to csv, and raise err. */
static void give_up(lua_State *L, figure *f, FILE *csv, const mq_error *err)
{
    if (csv != f->data.f)
        fclose(csv);
    abandon(f);
    luaL_error(L, "%s: %s", f->fn, err->msg);
}

/* Mean and standard deviation of output o of r, for the CSV of f being
 * written to csv (given up on an error). */
static void moments_of(lua_State *L, figure *f, FILE *csv, mq_result *r, int o, double *mean,
                       double *std)
{
    mq_sample_stats st;
    mq_error err;
    if (mq_result_stats(r, o, &st, &err) != MQ_OK)
        give_up(L, f, csv, &err);
    *mean = st.mean;
    *std = st.std;
}

/* Write `set <what> '<text>' noenhanced` (a label taken literally). */
static void put_set(FILE *gp, const char *what, const char *text)
{
    fprintf(gp, "set %s ", what);
    put_string(gp, text);
    fputs(" noenhanced\n", gp);
}

/* Write the y label and a left margin of `margin` characters (0: gnuplot's
 * for a file, room for the label on the text terminal, which draws it
 * only horizontally). */
static void put_ylabel(FILE *gp, const figure *f, const char *text, int margin)
{
    fputs("set ylabel ", gp);
    put_string(gp, text);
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

/* Close the CSV and start gnuplot with the terminal, output and data
 * settings written; raises (removing a temporary CSV) on failure. */
static FILE *start_gnuplot(lua_State *L, figure *f, FILE *csv)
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
        fputs("set terminal pngcairo size 1000,600 enhanced font \"Sans,11\"\n", gp);
    else
        fputs("set terminal svg size 1000,600 dynamic enhanced font \"Sans,12\"\n", gp);
    if (f->file) {
        fputs("set output ", gp);
        put_string(gp, f->plot.temp ? f->plot.temp : f->file);
        fputc('\n', gp);
    }
    fputs("set datafile separator ','\nset key outside right top\nset grid\n", gp);
    return gp;
}

/* Wait for gnuplot to finish the script and push the plot file (or nil)
 * and the CSV (nil when temporary, then removed); raises when gnuplot
 * failed. */
static int finish_gnuplot(lua_State *L, figure *f, FILE *gp)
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

/* Write the x label of series name over time: the output times, or the
 * indices 1..k of a function's array output "y". */
static void put_xlabel(FILE *gp, const char *name)
{
    put_set(gp, "xlabel", strcmp(name, "y") == 0 ? "index k" : "t [s]");
}

/* The title: the caller's, else def. */
static void put_title(FILE *gp, const figure *f, const char *def)
{
    put_set(gp, "title", f->title ? f->title : def);
}

/* The quantiles option of uq.plot.tunnel into q (sorted, at most
 * MAX_SIGMAS): probabilities in (0, 1); returns how many (0: not given). */
static int read_quantiles(lua_State *L, const figure *f, double *q)
{
    if (get_field(L, f, "quantiles", LUA_TTABLE, "an array of probabilities") != LUA_TTABLE) {
        lua_pop(L, 1);
        return 0;
    }
    int nq = (int)luaL_len(L, -1);
    if (nq < 1 || nq > MAX_SIGMAS)
        luaL_error(L, "%s: quantiles: expected 1 to %d probabilities, got %d", f->fn,
                   MAX_SIGMAS, nq);
    for (int k = 0; k < nq; k++) {
        int isnum = lua_geti(L, -1, k + 1) == LUA_TNUMBER;
        double v = lua_tonumber(L, -1);
        if (!isnum || !(v > 0 && v < 1))
            luaL_error(L, "%s: quantiles[%d]: expected a probability in (0, 1), got %s", f->fn,
                       k + 1, luaL_tolstring(L, -1, NULL));
        int at = k; /* insertion in increasing order */
        while (at > 0 && q[at - 1] > v) {
            q[at] = q[at - 1];
            at--;
        }
        q[at] = v;
        lua_pop(L, 1);
    }
    lua_pop(L, 1);
    return nq;
}

/* The nq quantiles q of series j of r at each of its nt times (nt x nq);
 * pushed as a userdata, freed with the stack. */
static double *band_of(lua_State *L, const figure *f, mq_result *r, int j, int nq,
                       const double *q)
{
    int nt = mq_study_times(mq_result_study(r));
    double *v = lua_newuserdatauv(L, sizeof(double) * (size_t)nt * (size_t)nq, 0);
    mq_error err;
    if (mq_result_quantiles(r, j * nt, nt, nq, q, 0, v, &err) != MQ_OK)
        luaL_error(L, "%s: %s", f->fn, err.msg);
    return v;
}

/* The tunnel of uq.plot.tunnel in quantiles: r's bands between q[b] and
 * q[nq - 1 - b], its mean, compare's quantiles and mean dashed. */
static int quantile_tunnel(lua_State *L, figure *f, mq_result *r, mq_result *c,
                           const char *name, int j, int jc, int nq, const double *q)
{
    int nt = mq_study_times(mq_result_study(r));
    double *band = band_of(L, f, r, j, nq, q), *cband = c ? band_of(L, f, c, jc, nq, q) : NULL;
    FILE *csv = open_csv(L, f);
    fprintf(csv, "t,%s_mean", name);
    for (int m = 0; m < nq; m++)
        fprintf(csv, ",%s_q%g", name, q[m]);
    if (c) {
        fputs(",compare_mean", csv);
        for (int m = 0; m < nq; m++)
            fprintf(csv, ",compare_q%g", q[m]);
    }
    fputc('\n', csv);
    for (int k = 0; k < nt; k++) {
        double mean, sd;
        moments_of(L, f, csv, r, j * nt + k, &mean, &sd);
        fprintf(csv, "%.10g,%.17g", mq_study_time(mq_result_study(r), k), mean);
        for (int m = 0; m < nq; m++)
            fprintf(csv, ",%.17g", band[(size_t)k * nq + m]);
        if (c) {
            moments_of(L, f, csv, c, jc * nt + k, &mean, &sd);
            fprintf(csv, ",%.17g", mean);
            for (int m = 0; m < nq; m++)
                fprintf(csv, ",%.17g", cband[(size_t)k * nq + m]);
        }
        fputc('\n', csv);
    }
    const char *rk = kind_of(r);
    const char *ck = !c                                   ? NULL
                     : strcmp(kind_of(c), kind_of(r)) == 0 ? "compare"
                                                           : kind_of(c);
    FILE *gp = start_gnuplot(L, f, csv);
    char text[256], sym[128];
    label_of(sym, sizeof sym, r, name, 0);
    snprintf(text, sizeof text, "%s: %s, quantiles", sym, rk);
    put_title(gp, f, text);
    put_xlabel(gp, name);
    label_of(text, sizeof text, r, name, 1);
    put_ylabel(gp, f, text, 0);
    fputs("plot ", gp);
    for (int b = 0; b < nq / 2; b++) {
        put_data(gp, f);
        fprintf(gp, " using 1:%d:%d with filledcurves fs transparent solid %.2f noborder "
                    "lc rgb '%s' title '%s %g..%g' noenhanced, \\\n  ", 3 + b, 3 + nq - 1 - b,
                0.12 + 0.18 * b / (nq / 2 > 1 ? nq / 2 - 1 : 1), COLOR_RESULT, rk, q[b],
                q[nq - 1 - b]);
    }
    if (nq % 2) {
        put_data(gp, f);
        fprintf(gp, " using 1:%d with lines lw 1.5 lc rgb '%s' title '%s q%g' noenhanced, "
                    "\\\n  ", 3 + nq / 2, COLOR_RESULT, rk, q[nq / 2]);
    }
    put_data(gp, f);
    fprintf(gp, " using 1:2 with lines lw 2 lc rgb '%s' title '%s mean' noenhanced",
            COLOR_RESULT, rk);
    for (int m = 0; c && m <= nq; m++) {
        fputs(", \\\n  ", gp);
        put_data(gp, f);
        if (m == 0)
            fprintf(gp, " using 1:%d with lines dt 2 lw 2 lc rgb '%s' title '%s mean' "
                        "noenhanced", 3 + nq, COLOR_COMPARE, ck);
        else
            fprintf(gp, " using 1:%d with lines dt 3 lw 1.5 lc rgb '%s' title '%s q%g' "
                        "noenhanced", 3 + nq + m, COLOR_COMPARE, ck, q[m - 1]);
    }
    fputc('\n', gp);
    return finish_gnuplot(L, f, gp);
}

/* uq.plot.tunnel{ result=, output=, sigmas={1, 3} or quantiles={...},
 * compare=, file=, csv=, title= } -> file, csv: the mean of a series over
 * time in bands of mean +- k std for each k of sigmas, or between the
 * quantiles q and 1 - q (the sorted list's ends, pairwise inwards; a
 * middle one left over is a line); compare's as dashed lines on top. */
static int plot_tunnel(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.tunnel", "{ options }");
    static const char *const fields[] = { "result", "output", "sigmas",    "compare", "file",
                                          "csv",    "title",  "quantiles", NULL };
    figure f;
    begin(L, &f, "uq.plot.tunnel", fields);
    mq_result *r = get_result(L, &f, "result", 1);
    mq_result *c = get_result(L, &f, "compare", 0);
    lua_getfield(L, 1, "output");
    const char *name = lua_tostring(L, -1);
    int j = find_series(L, &f, r, -1, "output"), jc = 0;
    int nt = mq_study_times(mq_result_study(r));
    if (c) {
        jc = find_series(L, &f, c, -1, "compare");
        int ok = mq_study_times(mq_result_study(c)) == nt;
        for (int k = 0; ok && k < nt; k++)
            ok = fabs(mq_study_time(mq_result_study(c), k) - mq_study_time(mq_result_study(r), k)) <=
                 1e-9 * (1 + fabs(mq_study_time(mq_result_study(r), k)));
        if (!ok) {
            const mq_study *a = mq_result_study(r), *b = mq_result_study(c);
            char msg[160];
            snprintf(msg, sizeof msg, "(%d from %g to %g), got %d from %g to %g", nt,
                     mq_study_time(a, 0), mq_study_time(a, nt - 1), mq_study_times(b),
                     mq_study_time(b, 0), mq_study_time(b, mq_study_times(b) - 1));
            luaL_error(L, "%s: compare: expected a result over the output times of result %s",
                       f.fn, msg);
        }
    }
    double q[MAX_SIGMAS];
    int nq = read_quantiles(L, &f, q);
    if (nq > 0) {
        lua_getfield(L, 1, "sigmas");
        if (!lua_isnil(L, -1))
            luaL_error(L, "%s: sigmas and quantiles: expected one kind of band, got both",
                       f.fn);
        lua_pop(L, 1);
        return quantile_tunnel(L, &f, r, c, name, j, jc, nq, q);
    }
    double sigmas[MAX_SIGMAS] = { 1, 3 };
    int ns = 2;
    if (get_field(L, &f, "sigmas", LUA_TTABLE, "a table of positive numbers") == LUA_TTABLE) {
        ns = (int)luaL_len(L, -1);
        if (ns < 1 || ns > MAX_SIGMAS)
            luaL_error(L, "%s: sigmas: expected 1 to %d numbers, got %d", f.fn, MAX_SIGMAS, ns);
        for (int k = 0; k < ns; k++) {
            int isnum = lua_geti(L, -1, k + 1) == LUA_TNUMBER;
            sigmas[k] = lua_tonumber(L, -1);
            if (!isnum || !(sigmas[k] > 0 && isfinite(sigmas[k])))
                luaL_error(L, "%s: sigmas[%d]: expected a positive number, got %s", f.fn, k + 1,
                           luaL_tolstring(L, -1, NULL));
            lua_pop(L, 1);
        }
    }
    FILE *csv = open_csv(L, &f);
    fprintf(csv, "t,%s_mean,%s_std%s\n", name, name, c ? ",compare_mean,compare_std" : "");
    for (int k = 0; k < nt; k++) {
        double m, s;
        moments_of(L, &f, csv, r, j * nt + k, &m, &s);
        fprintf(csv, "%.10g,%.17g,%.17g", mq_study_time(mq_result_study(r), k), m, s);
        if (c) {
            moments_of(L, &f, csv, c, jc * nt + k, &m, &s);
            fprintf(csv, ",%.17g,%.17g", m, s);
        }
        fputc('\n', csv);
    }
    /* the legend names the results by kind; two of a kind: the second "compare" */
    const char *rk = kind_of(r);
    const char *ck = !c                                   ? NULL
                     : strcmp(kind_of(c), kind_of(r)) == 0 ? "compare"
                                                           : kind_of(c);
    FILE *gp = start_gnuplot(L, &f, csv);
    char text[256], sym[128];
    label_of(sym, sizeof sym, r, name, 0);
    if (c)
        snprintf(text, sizeof text, "%s: %s (%d samples) and %s (%d samples)", sym,
                 kind_of(r), mq_study_done(mq_result_study(r)), kind_of(c), mq_study_done(mq_result_study(c)));
    else
        snprintf(text, sizeof text, "%s: %s (%d samples)", sym, kind_of(r),
                 mq_study_done(mq_result_study(r)));
    put_title(gp, &f, text);
    put_xlabel(gp, name);
    label_of(text, sizeof text, r, name, 1);
    put_ylabel(gp, &f, text, 0);
    fputs("plot ", gp);
    for (int k = 0; k < ns; k++) {
        int wider = 0; /* the widest band is the lightest */
        for (int i = 0; i < ns; i++)
            wider += sigmas[i] > sigmas[k];
        put_data(gp, &f);
        fprintf(gp, " using 1:($2-%.17g*$3):($2+%.17g*$3) with filledcurves "
                    "fs transparent solid %.2f noborder lc rgb '%s' title '%s ±%gσ' "
                    "noenhanced, \\\n  ", sigmas[k], sigmas[k],
                0.12 + 0.18 * wider / (ns > 1 ? ns - 1 : 1), COLOR_RESULT, rk, sigmas[k]);
    }
    put_data(gp, &f);
    fprintf(gp, " using 1:2 with lines lw 2 lc rgb '%s' title '%s mean' noenhanced",
            COLOR_RESULT, rk);
    if (c) {
        fputs(", \\\n  ", gp);
        put_data(gp, &f);
        fprintf(gp, " using 1:4 with lines dt 2 lw 2 lc rgb '%s' title '%s mean' noenhanced",
                COLOR_COMPARE, ck);
        for (int k = 0; k < ns; k++)
            for (int side = 0; side < 2; side++) {
                fputs(", \\\n  ", gp);
                put_data(gp, &f);
                fprintf(gp, " using 1:($4%c%.17g*$5) with lines dt %d lw 1.5 lc rgb '%s' ",
                        side ? '-' : '+', sigmas[k], 3 + k % 3, COLOR_COMPARE);
                if (side)
                    fputs("notitle", gp);
                else
                    fprintf(gp, "title '%s ±%gσ' noenhanced", ck, sigmas[k]);
            }
    }
    fputc('\n', gp);
    return finish_gnuplot(L, &f, gp);
}

/* uq.plot.moments{ result=, outputs={...}, file=, csv=, title= } -> file,
 * csv: the mean (top panel) and std (bottom) of several series over time. */
static int plot_moments(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.moments", "{ options }");
    static const char *const fields[] = { "result", "outputs", "file", "csv", "title", NULL };
    figure f;
    begin(L, &f, "uq.plot.moments", fields);
    mq_result *r = get_result(L, &f, "result", 1);
    if (get_field(L, &f, "outputs", LUA_TTABLE, "a table of series names") != LUA_TTABLE)
        luaL_error(L, "%s: outputs: expected a table of series names, got nil", f.fn);
    int tab = lua_gettop(L), n = (int)luaL_len(L, tab);
    if (n < 1)
        luaL_error(L, "%s: outputs: expected at least one series name, got an empty table",
                   f.fn);
    int *pick = lua_newuserdatauv(L, sizeof(int) * (size_t)n, 0);
    for (int k = 0; k < n; k++) {
        char what[32];
        snprintf(what, sizeof what, "outputs[%d]", k + 1);
        lua_geti(L, tab, k + 1);
        pick[k] = find_series(L, &f, r, -1, what);
        lua_pop(L, 1);
    }
    const mq_study *s = mq_result_study(r);
    int nt = mq_study_times(s);
    FILE *csv = open_csv(L, &f);
    fputs("t", csv);
    for (int k = 0; k < n; k++)
        fprintf(csv, ",%s_mean,%s_std", mq_study_series_name(s, pick[k]),
                mq_study_series_name(s, pick[k]));
    fputc('\n', csv);
    for (int i = 0; i < nt; i++) {
        fprintf(csv, "%.10g", mq_study_time(s, i));
        for (int k = 0; k < n; k++) {
            double m, sd;
            moments_of(L, &f, csv, r, pick[k] * nt + i, &m, &sd);
            fprintf(csv, ",%.17g,%.17g", m, sd);
        }
        fputc('\n', csv);
    }
    /* one unit for all: on the axes; else each output's in the legend */
    const char *unit = unit_of(r, mq_study_series_name(s, pick[0]));
    int same = 1;
    for (int k = 1; k < n; k++) {
        const char *u = unit_of(r, mq_study_series_name(s, pick[k]));
        same = same && (u == unit || (u && unit && strcmp(u, unit) == 0));
    }
    FILE *gp = start_gnuplot(L, &f, csv);
    char text[256];
    snprintf(text, sizeof text, "mean and standard deviation: %s (%d samples)", kind_of(r),
             mq_study_done(s));
    fputs("set multiplot layout 2,1 title ", gp);
    put_string(gp, f.title ? f.title : text);
    fputs(" noenhanced\n", gp);
    put_xlabel(gp, mq_study_series_name(s, pick[0]));
    for (int panel = 0, margin = 0; panel < 2; panel++) {
        snprintf(text, sizeof text, "%s%s%s%s", panel ? "std" : "mean", same && unit ? " [" : "",
                 same && unit ? unit : "", same && unit ? "]" : "");
        if (panel == 0) /* both panels aligned, whatever their tick labels */
            margin = f.file ? 12 : (int)strlen(text) + 12;
        put_ylabel(gp, &f, text, margin);
        fputs("plot ", gp);
        for (int k = 0; k < n; k++) {
            label_of(text, sizeof text, r, mq_study_series_name(s, pick[k]), !same);
            put_data(gp, &f);
            fprintf(gp, " using 1:%d with lines lw 2 lt %d title ", 2 + 2 * k + panel, k + 1);
            put_string(gp, text);
            fputs(k + 1 < n ? " noenhanced, \\\n  " : " noenhanced\n", gp);
        }
    }
    fputs("unset multiplot\n", gp);
    return finish_gnuplot(L, &f, gp);
}

/* Write s as one CSV field (quoted when it holds a comma, quote or line
 * break). */
static void put_csv_field(FILE *csv, const char *s)
{
    if (!s[strcspn(s, ",\"\r\n")]) {
        fputs(s, csv);
        return;
    }
    fputc('"', csv);
    for (; *s; s++) {
        if (*s == '"')
            fputc('"', csv);
        fputc(*s, csv);
    }
    fputc('"', csv);
}

/* uq.plot.sobol{ result=, output=, index="first", file=, csv=, title= }
 * -> file, csv: the first-order or total Sobol indices of a series over
 * time, one band per input, stacked (PCE results only). */
static int plot_sobol(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.sobol", "{ options }");
    static const char *const fields[] = { "result", "output", "index", "file",
                                          "csv",    "title",  NULL };
    figure f;
    begin(L, &f, "uq.plot.sobol", fields);
    mq_result *r = get_result(L, &f, "result", 1);
    if (!mq_result_surrogate(r))
        luaL_error(L, "%s: result: expected a PCE result or another surrogate (Sobol indices "
                      "come from it), got a Monte Carlo result", f.fn);
    lua_getfield(L, 1, "output");
    const char *name = lua_tostring(L, -1);
    int j = find_series(L, &f, r, -1, "output");
    const char *index = get_string(L, &f, "index");
    int total = index && strcmp(index, "total") == 0;
    if (index && !total && strcmp(index, "first") != 0)
        luaL_error(L, "%s: index: expected \"first\" or \"total\", got '%s'", f.fn, index);
    const mq_space *sp = mq_study_space(mq_result_study(r));
    int d = mq_space_dim(sp), nt = mq_study_times(mq_result_study(r));
    double *S = lua_newuserdatauv(L, sizeof(double) * 2 * (size_t)d, 0), *ST = S + d;
    FILE *csv = open_csv(L, &f);
    fputs("t", csv);
    for (int k = 0; k < d; k++) {
        fputc(',', csv);
        put_csv_field(csv, mq_space_name(sp, k));
    }
    fputc('\n', csv);
    double top = 1;
    for (int i = 0; i < nt; i++) {
        mq_error err;
        if (mq_surrogate_sobol(mq_result_surrogate(r), j * nt + i, S, ST, &err) != MQ_OK)
            give_up(L, &f, csv, &err);
        fprintf(csv, "%.10g", mq_study_time(mq_result_study(r), i));
        double sum = 0;
        for (int k = 0; k < d; k++) {
            fprintf(csv, ",%.17g", total ? ST[k] : S[k]);
            sum += total ? ST[k] : S[k];
        }
        top = fmax(top, sum);
        fputc('\n', csv);
    }
    FILE *gp = start_gnuplot(L, &f, csv);
    char text[256], sym[128];
    label_of(sym, sizeof sym, r, name, 0);
    snprintf(text, sizeof text, "%s: %s Sobol indices, stacked (%s, %d samples)", sym,
             total ? "total" : "first-order", kind_of(r), mq_study_done(mq_result_study(r)));
    put_title(gp, &f, text);
    put_xlabel(gp, name);
    put_ylabel(gp, &f, "Sobol index", 0);
    fprintf(gp, "set yrange [0:%.17g]\nplot ", top);
    for (int k = 0; k < d; k++) {
        put_data(gp, &f);
        fprintf(gp, " using 1:(sum [i=2:%d] column(i)):(sum [i=2:%d] column(i)) with "
                    "filledcurves fs solid 0.85 noborder lt %d title ", k + 1, k + 2, k + 1);
        put_string(gp, mq_space_name(sp, k));
        fputs(k + 1 < d ? " noenhanced, \\\n  " : " noenhanced\n", gp);
    }
    return finish_gnuplot(L, &f, gp);
}

/* The output time nearest the field t of the options, for a series (an
 * error without one, or outside the record); 0 for a scalar. */
static double time_of(lua_State *L, const figure *f, mq_result *r, const char *name, int series)
{
    int given = get_field(L, f, "t", LUA_TNUMBER, "a number") == LUA_TNUMBER;
    double t = 0;
    if (given && series) {
        int k;
        mq_error err;
        if (mq_study_time_index(mq_result_study(r), lua_tonumber(L, -1), &k, &err) != MQ_OK)
            luaL_error(L, "%s: %s", f->fn, err.msg);
        t = mq_study_time(mq_result_study(r), k);
    } else if (series) {
        luaL_error(L, "%s: t: '%s' is a series: expected a time t, got nil", f->fn, name);
    }
    lua_pop(L, 1);
    return t;
}

/* uq.plot.histogram{ result=, output=, t=, bins=30, file=, csv=, title= }
 * -> file, csv: the density of the samples of one output (a scalar, or a
 * series at time t): r:sample's values, the surrogate's draws for a PCE. */
static int plot_histogram(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.histogram", "{ options }");
    static const char *const fields[] = { "result", "output", "t",     "bins",
                                          "file",   "csv",    "title", NULL };
    figure f;
    begin(L, &f, "uq.plot.histogram", fields);
    mq_result *r = get_result(L, &f, "result", 1);
    lbind_need_samples(L, r, f.fn);
    int ridx = lua_gettop(L), series;
    lua_getfield(L, 1, "output");
    int oidx = lua_gettop(L);
    const char *name = lua_tostring(L, oidx);
    find_output(L, &f, r, oidx, "output", &series);
    double t = time_of(L, &f, r, name, series);
    int bins = 30;
    if (get_field(L, &f, "bins", LUA_TNUMBER, "an integer") == LUA_TNUMBER) {
        lua_Number v = lua_tonumber(L, -1);
        if (!(v >= 1 && v <= MAX_BINS && v == floor(v)))
            luaL_error(L, "%s: bins: expected an integer in [1, %d], got %s", f.fn, MAX_BINS,
                       luaL_tolstring(L, -1, NULL));
        bins = (int)v;
    }
    lua_getfield(L, ridx, "sample");
    lua_pushvalue(L, ridx);
    lua_pushvalue(L, oidx);
    if (series)
        lua_pushnumber(L, t);
    lua_call(L, 2 + series, 1);
    int n = (int)luaL_len(L, -1);
    if (n < 1)
        luaL_error(L, "%s: result: no done sample of '%s'", f.fn, name);
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    double *y = lua_newuserdatauv(L, sizeof(double) * (size_t)n, 0);
    int *count = lua_newuserdatauv(L, sizeof(int) * (size_t)bins, 0);
    for (int i = 0; i < n; i++) {
        lua_rawgeti(L, -3, i + 1);
        y[i] = lua_tonumber(L, -1);
        lua_pop(L, 1);
        if (!isfinite(y[i]))
            luaL_error(L, "%s: output: sample %d of '%s' is not a finite number", f.fn, i + 1,
                       name);
        lo = fmin(lo, y[i]);
        hi = fmax(hi, y[i]);
    }
    if (!(hi > lo)) { /* every sample equal: one bin around it */
        lo -= 0.5;
        hi += 0.5;
    }
    double w = (hi - lo) / bins;
    memset(count, 0, sizeof(int) * (size_t)bins);
    for (int i = 0; i < n; i++) {
        int b = (int)((y[i] - lo) / w);
        count[b < 0 ? 0 : b < bins ? b : bins - 1]++;
    }
    FILE *csv = open_csv(L, &f);
    fputs("bin_center,density\n", csv);
    for (int b = 0; b < bins; b++)
        fprintf(csv, "%.17g,%.17g\n", lo + (b + 0.5) * w, count[b] / (n * w));
    FILE *gp = start_gnuplot(L, &f, csv);
    char text[256], sym[128], at[64] = "";
    label_of(sym, sizeof sym, r, name, 0);
    if (series)
        snprintf(at, sizeof at, " at t = %g s", t);
    if (mq_result_surrogate(r))
        snprintf(text, sizeof text, "%s%s: %s, %d surrogate draws", sym, at, kind_of(r), n);
    else
        snprintf(text, sizeof text, "%s%s: MC, %d samples", sym, at, n);
    put_title(gp, &f, text);
    label_of(text, sizeof text, r, name, 1);
    put_set(gp, "xlabel", text);
    const char *unit = unit_of(r, name);
    snprintf(text, sizeof text, "density%s%s%s", unit ? " [1/" : "", unit ? unit : "",
             unit ? "]" : "");
    put_ylabel(gp, &f, text, 0);
    fprintf(gp, "set xrange [%.17g:%.17g]\nset yrange [0:*]\nset boxwidth %.17g absolute\n"
                "plot ", lo, hi, w);
    put_data(gp, &f);
    fprintf(gp, " using 1:2 with boxes lc rgb '%s' fs solid 0.5 border title '%s %s' "
                "noenhanced\n",
            COLOR_RESULT, mq_result_surrogate(r) ? kind_of(r) : "MC",
            mq_result_surrogate(r) ? "surrogate draws" : "samples");
    return finish_gnuplot(L, &f, gp);
}

/* The kernel density estimate of output `name` (at time t for a series)
 * of the result at ridx by r:pdf, at `points` points or at the array
 * at_idx (0: none); pushes its table. */
static void push_pdf(lua_State *L, int ridx, const char *name, int series, double t, int at_idx)
{
    lua_getfield(L, ridx, "pdf");
    lua_pushvalue(L, ridx);
    lua_pushstring(L, name);
    if (series)
        lua_pushnumber(L, t);
    lua_createtable(L, 0, 1);
    if (at_idx) {
        lua_pushvalue(L, at_idx);
        lua_setfield(L, -2, "at");
    }
    lua_call(L, 3 + series, 1);
}

/* uq.plot.pdf{ result=, output=, t=, compare=, file=, csv=, title= } ->
 * file, csv: the kernel density estimate of one output (r:pdf: Gaussian
 * kernel, Silverman's bandwidth), compare's on the same points dashed. */
static int plot_pdf(lua_State *L)
{
    lbind_check_args(L, 0, 1, "uq.plot.pdf", "{ options }");
    static const char *const fields[] = { "result", "output", "t",     "compare",
                                          "file",   "csv",    "title", NULL };
    figure f;
    begin(L, &f, "uq.plot.pdf", fields);
    mq_result *r = get_result(L, &f, "result", 1);
    lbind_need_samples(L, r, f.fn);
    int ridx = lua_gettop(L), series;
    mq_result *c = get_result(L, &f, "compare", 0);
    int cidx = lua_gettop(L);
    lua_getfield(L, 1, "output");
    int oidx = lua_gettop(L);
    const char *name = lua_tostring(L, oidx);
    find_output(L, &f, r, oidx, "output", &series);
    double t = time_of(L, &f, r, name, series);
    push_pdf(L, ridx, name, series, t, 0);
    int pidx = lua_gettop(L);
    lua_getfield(L, pidx, "x");
    int xidx = lua_gettop(L), m = (int)luaL_len(L, xidx);
    lua_getfield(L, pidx, "density");
    int didx = lua_gettop(L), cd = 0;
    if (c) {
        int cs;
        find_output(L, &f, c, oidx, "output", &cs);
        push_pdf(L, cidx, name, cs, t, xidx);
        lua_getfield(L, -1, "density");
        cd = lua_gettop(L);
    }
    FILE *csv = open_csv(L, &f);
    fprintf(csv, "%s,density%s\n", name, c ? ",compare_density" : "");
    for (int j = 1; j <= m; j++) {
        lua_rawgeti(L, xidx, j);
        lua_rawgeti(L, didx, j);
        fprintf(csv, "%.17g,%.17g", lua_tonumber(L, -2), lua_tonumber(L, -1));
        lua_pop(L, 2);
        if (c) {
            lua_rawgeti(L, cd, j);
            fprintf(csv, ",%.17g", lua_tonumber(L, -1));
            lua_pop(L, 1);
        }
        fputc('\n', csv);
    }
    FILE *gp = start_gnuplot(L, &f, csv);
    char text[256], sym[128], at[64] = "";
    label_of(sym, sizeof sym, r, name, 0);
    if (series)
        snprintf(at, sizeof at, " at t = %g s", t);
    lua_getfield(L, pidx, "bandwidth");
    snprintf(text, sizeof text, "%s%s: %s, kernel density (h = %.3g)", sym, at, kind_of(r),
             lua_tonumber(L, -1));
    lua_pop(L, 1);
    put_title(gp, &f, text);
    label_of(text, sizeof text, r, name, 1);
    put_set(gp, "xlabel", text);
    const char *unit = unit_of(r, name);
    snprintf(text, sizeof text, "density%s%s%s", unit ? " [1/" : "", unit ? unit : "",
             unit ? "]" : "");
    put_ylabel(gp, &f, text, 0);
    fputs("set yrange [0:*]\nplot ", gp);
    put_data(gp, &f);
    fprintf(gp, " using 1:2 with lines lw 2 lc rgb '%s' title '%s' noenhanced", COLOR_RESULT,
            kind_of(r));
    if (c) {
        fputs(", \\\n  ", gp);
        put_data(gp, &f);
        fprintf(gp, " using 1:3 with lines dt 2 lw 2 lc rgb '%s' title '%s' noenhanced",
                COLOR_COMPARE, strcmp(kind_of(c), kind_of(r)) == 0 ? "compare" : kind_of(c));
    }
    fputc('\n', gp);
    return finish_gnuplot(L, &f, gp);
}

/* A plot in an MPI job (upvalue 1: the plot function): rank 0 draws it;
 * the other ranks return what it returns, the names of its files, and
 * draw nothing. */
static int on_rank0(lua_State *L)
{
    if (mq_cluster_rank() == 0) {
        lua_pushvalue(L, lua_upvalueindex(1));
        lua_insert(L, 1);
        lua_call(L, lua_gettop(L) - 1, LUA_MULTRET);
        return lua_gettop(L);
    }
    if (!lua_istable(L, 1))
        return 0;
    lua_getfield(L, 1, "file");
    lua_getfield(L, 1, "csv");
    return 2;
}

void lbind_plot_functions(lua_State *L)
{
    static const luaL_Reg funcs[] = {
        { "tunnel", plot_tunnel },
        { "moments", plot_moments },
        { "sobol", plot_sobol },
        { "histogram", plot_histogram },
        { "pdf", plot_pdf },
        { NULL, NULL },
    };
    lua_createtable(L, 0, 5);
    for (const luaL_Reg *f = funcs; f->name; f++) {
        lua_pushcfunction(L, f->func);
        lua_pushcclosure(L, on_rank0, 1);
        lua_setfield(L, -2, f->name);
    }
    lua_setfield(L, -2, "plot");
}
