/*
 * lprogress.c - the progress bar of long runs, on stderr when it is a
 * terminal and uq.quiet() has not silenced it:
 *
 *   [##########..........]  150/300   61.2 runs/s  ETA 2 s
 *
 * redrawn at most ten times a second. The callback is called serially by
 * the ensemble's workers and touches no Lua state.
 *
 * In an MPI job rank 0 alone draws it, for the samples it runs (its share,
 * the others running theirs at about its pace):
 *
 *   [##########..........]  150/300 on rank 0 of 4   61.2 runs/s  ETA 2 s
 *
 * when the job's stderr is a terminal: rank 0's own stderr is then a pipe
 * to the launcher (mpirun, its parent), which copies what comes through
 * to its own stderr, so that is the one asked (on Linux, through /proc).
 */
#include <fcntl.h>
#include <stdio.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "lprogress.h"
#include "lutil.h"

static int quiet;

/* Whether this process is rank 0 of an MPI job whose launcher, its
 * parent, copies the pipe of its stderr to a terminal. */
static int launcher_on_terminal(void)
{
    struct stat own, parent;
    char path[64];
    snprintf(path, sizeof path, "/proc/%ld/fd/2", (long)getppid());
    if (!mq_cluster_launched() || mq_cluster_rank() != 0 || fstat(STDERR_FILENO, &own) != 0 ||
        !S_ISFIFO(own.st_mode) || stat(path, &parent) != 0 || !S_ISCHR(parent.st_mode))
        return 0;
    int fd = open(path, O_RDONLY | O_NOCTTY | O_NONBLOCK), terminal = fd >= 0 && isatty(fd);
    if (fd >= 0)
        close(fd);
    return terminal;
}

double lbind_clock(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void lbind_progress_start(lbind_progress *p)
{
    p->active = !quiet && (isatty(STDERR_FILENO) || launcher_on_terminal());
    p->ranks = mq_cluster_size();
    p->start = p->last = lbind_clock();
    p->drawn = 0;
}

void lbind_progress_update(void *ctx, int finished, int total)
{
    lbind_progress *p = ctx;
    if (!p->active)
        return;
    double t = lbind_clock();
    if (finished < total && t - p->last < 0.1)
        return;
    p->last = t;
    enum { WIDTH = 20 };
    char bar[WIDTH + 1];
    int full = total > 0 ? (int)((long long)WIDTH * finished / total) : WIDTH;
    for (int k = 0; k < WIDTH; k++)
        bar[k] = k < full ? '#' : '.';
    bar[WIDTH] = '\0';
    double rate = finished / (t - p->start > 1e-9 ? t - p->start : 1e-9);
    double eta = rate > 0 ? (total - finished) / rate : 0;
    char share[32] = "";
    if (p->ranks > 1)
        snprintf(share, sizeof share, " on rank 0 of %d", p->ranks);
    fprintf(stderr, "\r[%s] %6d/%d%s %8.1f runs/s  ETA %.0f s   ", bar, finished, total, share,
            rate, eta);
    fflush(stderr);
    p->drawn = 1;
}

void lbind_progress_end(lbind_progress *p)
{
    if (p->active && p->drawn) {
        fputc('\n', stderr);
        fflush(stderr);
    }
}

/* uq.quiet([flag]) -> whether progress was silenced before; with a flag,
 * silence (true) or show (false) the progress bar. */
int lbind_quiet(lua_State *L)
{
    int before = quiet;
    lbind_check_args(L, 0, 1, "uq.quiet", "([flag])");
    if (!lua_isnoneornil(L, 1) && !lua_isboolean(L, 1))
        return luaL_error(L, "uq.quiet: flag: expected a boolean, got %s", luaL_typename(L, 1));
    if (!lua_isnoneornil(L, 1))
        quiet = lua_toboolean(L, 1);
    lua_pushboolean(L, before);
    return 1;
}
