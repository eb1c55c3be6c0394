/*
 * lcsv.c - reading a CSV file of numbers (see lcsv.h).
 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <lauxlib.h>

#include "lcsv.h"

/* The fields of line (modified in place) into field (at most max); returns
 * how many, -1 for more than max. Blanks around a field are cut. */
static int split(char *line, char **field, int max)
{
    int n = 0;
    for (char *p = line;;) {
        char *end = strchr(p, ',');
        if (end)
            *end = '\0';
        while (*p == ' ' || *p == '\t')
            p++;
        size_t len = strlen(p);
        while (len > 0 && strchr(" \t\r\n", p[len - 1]))
            p[--len] = '\0';
        if (n == max)
            return -1;
        field[n++] = p;
        if (!end)
            return n;
        p = end + 1;
    }
}

/* Whether line holds nothing but blanks. */
static int blank(const char *line)
{
    return line[strspn(line, " \t\r\n")] == '\0';
}

/* The regular file at path opened for reading; NULL with errno set, EINVAL
 * and *kind saying what it is for anything else (opened without blocking:
 * a FIFO without a writer would hold the open until a signal). */
static FILE *open_regular(const char *path, const char **kind)
{
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY);
    struct stat st;
    *kind = NULL;
    if (fd >= 0 && fstat(fd, &st) == 0 && !S_ISREG(st.st_mode)) {
        *kind = S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO"
                : "a device or a socket";
        close(fd);
        errno = EINVAL;
        return NULL;
    }
    FILE *f = fd >= 0 && fcntl(fd, F_SETFL, 0) == 0 ? fdopen(fd, "r") : NULL;
    if (!f && fd >= 0) {
        int e = errno;
        close(fd);
        errno = e;
    }
    return f;
}

int lbind_read_csv(lua_State *L, const char *path, const char *fn, const char *field)
{
    enum { MAX_COLUMNS = 4096, MAX_LINE = 1 << 16 };
    if (!path[0])
        return luaL_error(L, "%s: %s: expected a file's path, got an empty string", fn, field);
    const char *kind;
    FILE *f = open_regular(path, &kind);
    if (!f && kind)
        return luaL_error(L, "%s: %s: expected a regular file, got '%s', %s", fn, field, path,
                          kind);
    if (!f)
        return luaL_error(L, "%s: %s: cannot read '%s': %s", fn, field, path, strerror(errno));
    char *line = malloc(MAX_LINE);
    char **cell = malloc(sizeof(char *) * MAX_COLUMNS);
    if (!line || !cell) {
        fclose(f);
        free(line);
        free(cell);
        return luaL_error(L, "%s: out of memory", fn);
    }
    int ncol = -1, rows = 0, lineno = 0;
    const char *why = NULL;
    char detail[200] = "";
    lua_newtable(L);
    int columns = lua_gettop(L);
    lua_newtable(L); /* the names in order */
    int names = lua_gettop(L);
    while (!why && fgets(line, MAX_LINE, f)) {
        lineno++;
        if (!strchr(line, '\n') && !feof(f)) {
            why = "a line longer than 65535 bytes";
            break;
        }
        if (blank(line))
            continue;
        int n = split(line, cell, MAX_COLUMNS);
        if (n < 0) {
            why = "more than 4096 columns";
        } else if (ncol < 0) {
            ncol = n;
            for (int k = 0; k < n; k++) {
                if (!cell[k][0]) {
                    snprintf(detail, sizeof detail, "column %d has no name", k + 1);
                    why = detail;
                    break;
                }
                lua_pushstring(L, cell[k]);
                lua_rawseti(L, names, k + 1);
                lua_newtable(L);
                lua_setfield(L, columns, cell[k]);
            }
        } else if (n != ncol) {
            snprintf(detail, sizeof detail, "expected %d fields as in the header, got %d", ncol,
                     n);
            why = detail;
        } else {
            rows++;
            for (int k = 0; k < n && !why; k++) {
                char *end;
                double v = strtod(cell[k], &end);
                if (end == cell[k] || *end) {
                    lua_rawgeti(L, names, k + 1);
                    snprintf(detail, sizeof detail, "column '%.40s': expected a number, got "
                             "'%.40s'", lua_tostring(L, -1), cell[k]);
                    lua_pop(L, 1);
                    why = detail;
                    break;
                }
                lua_rawgeti(L, names, k + 1);
                lua_gettable(L, columns);
                lua_pushnumber(L, v);
                lua_rawseti(L, -2, rows);
                lua_pop(L, 1);
            }
        }
    }
    int failed = ferror(f);
    fclose(f);
    free(line);
    free(cell);
    if (why)
        return luaL_error(L, "%s: %s: '%s' line %d: %s", fn, field, path, lineno, why);
    if (failed)
        return luaL_error(L, "%s: %s: error reading '%s'", fn, field, path);
    if (ncol < 0)
        return luaL_error(L, "%s: %s: '%s' has no header line", fn, field, path);
    return rows;
}
