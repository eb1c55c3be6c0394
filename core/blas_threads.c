/*
 * blas_threads.c - the thread count of the BLAS in the process, and the
 * scopes that run it on one thread. OpenBLAS has one
 * (openblas_get_num_threads, openblas_set_num_threads); others have none
 * here. The functions are looked up in the very library that
 * gives libmavuq its cblas_dgemm (found with dladdr), not in the global
 * scope, which does not hold it when mavuq is loaded by `require
 * "mavuq"` (a Lua C module is opened with RTLD_LOCAL).
 */
#define _GNU_SOURCE /* dladdr */
#include <cblas.h>
#include <dlfcn.h>
#include <pthread.h>
#include <string.h>

#include "blas_threads.h"
#include "mavuq/uq.h"

static int (*get_threads)(void);
static void (*set_threads)(int);
static pthread_once_t found = PTHREAD_ONCE_INIT;
/* The serial scopes open, and the count before the first. */
static int serial_depth, serial_former;
static pthread_mutex_t serial_lock = PTHREAD_MUTEX_INITIALIZER;

/* Look the two functions up once. */
static void find(void)
{
    Dl_info info;
    void *dgemm;
    void (*fn)(void) = (void (*)(void))cblas_dgemm;
    memcpy(&dgemm, &fn, sizeof dgemm);
    if (!dladdr(dgemm, &info) || !info.dli_fname)
        return;
    void *lib = dlopen(info.dli_fname, RTLD_LAZY | RTLD_NOLOAD);
    if (!lib)
        return;
    void *get = dlsym(lib, "openblas_get_num_threads");
    void *set = dlsym(lib, "openblas_set_num_threads");
    if (get && set) {
        /* POSIX guarantees that a function pointer survives this round trip */
        memcpy(&get_threads, &get, sizeof get);
        memcpy(&set_threads, &set, sizeof set);
    }
    dlclose(lib); /* libmavuq keeps it loaded */
}

int mq_blas_threads(void)
{
    pthread_once(&found, find);
    return get_threads ? get_threads() : 0;
}

int mq_blas_threads_set(int n)
{
    pthread_once(&found, find);
    if (!get_threads || n < 1)
        return 0;
    int former = get_threads();
    set_threads(n);
    return former;
}

void mq_blas_serial_begin(void)
{
    pthread_mutex_lock(&serial_lock);
    if (serial_depth++ == 0)
        serial_former = mq_blas_threads_set(1);
    pthread_mutex_unlock(&serial_lock);
}

void mq_blas_serial_end(void)
{
    pthread_mutex_lock(&serial_lock);
    if (--serial_depth == 0 && serial_former > 0)
        mq_blas_threads_set(serial_former);
    pthread_mutex_unlock(&serial_lock);
}
