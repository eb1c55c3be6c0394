/* lprogress.h - the progress bar of long runs (private to lua/). */
#ifndef LPROGRESS_H
#define LPROGRESS_H

#include <lua.h>

typedef struct {
    int active, drawn;
    int ranks; /* of the MPI job (1: none); rank 0 draws its share */
    double start, last;
} lbind_progress;

void lbind_progress_start(lbind_progress *p);
/* An mq_progress_fn; ctx is an lbind_progress. */
void lbind_progress_update(void *ctx, int finished, int total);
void lbind_progress_end(lbind_progress *p);
/* Seconds on a monotonic wall clock. */
double lbind_clock(void);
/* uq.quiet([flag]) */
int lbind_quiet(lua_State *L);

#endif
