/*
 * lworkers.c - the Lua states of an ensemble's worker threads (see
 * lworkers.h), and a model that hands them to the samples of another.
 * Every worker of an ensemble of more than one gets a state of its own,
 * the calling thread's worker too: no two threads ever run in one Lua
 * state, and every sample runs the same copied code.
 */
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "linterrupt.h"
#include "lworkers.h"

_Thread_local lua_State *lbind_worker_state;

mq_errcode lbind_workers_open(lbind_workers *w, lua_State *from, const lbind_root *roots,
                              int nroots, int workers, mq_error *err)
{
    w->n = 0;
    w->states = NULL;
    if (workers <= 1)
        return MQ_OK;
    if (!(w->states = calloc((size_t)workers, sizeof *w->states)))
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    for (; w->n < workers; w->n++) {
        char why[MQ_ERRMSG_SIZE];
        if (!(w->states[w->n] = lbind_copy_state(from, roots, nroots, why, sizeof why))) {
            lbind_workers_close(w);
            return mq_error_set(err, MQ_ERR_MODEL, "%s", why);
        }
        lbind_interrupt_watch(w->states[w->n], 1);
    }
    return MQ_OK;
}

void lbind_workers_close(lbind_workers *w)
{
    for (int k = 0; k < w->n; k++) {
        lbind_interrupt_watch(w->states[k], 0);
        lua_close(w->states[k]);
    }
    free(w->states);
    w->n = 0;
    w->states = NULL;
}

int lbind_workers_check(lua_State *from, const lbind_root *roots, int nroots, char *why,
                        size_t len)
{
    lua_State *L = lbind_copy_state(from, roots, nroots, why, len);
    if (!L)
        return -1;
    lua_close(L);
    why[0] = '\0'; /* what the globals refused is the copies' to raise */
    return 0;
}

/* ---- the model that hands the states to another's samples -------------- */

typedef struct {
    mq_model model;
    mq_model *inner;
    lua_State *from;
    lbind_root *roots;
    int nroots;
    lbind_workers workers; /* a state per thread */
    int batch;             /* the slots of a thread (model_batch) */
} workers_model;

static int model_batch(void *self);

/* The engine works on `workers` slots, `batch` in a row on each thread:
 * the Lua layer's plans leave mq_plan.batch at 0, so the engine takes the
 * model's batch. A state per thread, as none runs two samples at once;
 * one thread runs on the original state. */
static mq_errcode model_open(void *self, int workers, const double *xi0, const double *x0,
                             mq_study_shape *shape, mq_error *err)
{
    workers_model *m = self;
    m->batch = model_batch(m);
    int threads = (workers + m->batch - 1) / m->batch;
    mq_errcode rc = lbind_workers_open(&m->workers, m->from, m->roots, m->nroots, threads, err);
    if (rc == MQ_OK)
        rc = m->inner->ops->open(m->inner->self, workers, xi0, x0, shape, err);
    return rc;
}

/* The state of the thread that runs slot `worker`, NULL for the original. */
static lua_State *thread_state(const workers_model *m, int worker)
{
    return m->workers.n ? m->workers.states[worker / m->batch] : NULL;
}

static mq_sample_status model_run(void *self, const mq_sample *s)
{
    workers_model *m = self;
    lbind_worker_state = thread_state(m, s->worker);
    mq_sample_status st = m->inner->ops->run(m->inner->self, s);
    lbind_worker_state = NULL;
    /* a run that failed under Ctrl-C was stopped (in its Lua code, say) */
    return st == MQ_SAMPLE_FAILED && lbind_interrupt ? MQ_SAMPLE_INTERRUPTED : st;
}

/* The samples of a batch run on one thread, step by step in turn: their
 * instances are made on its state, each with its own data, as its samples
 * one after the other are. */
static void model_run_batch(void *self, const mq_sample *s, int n, mq_sample_status *st)
{
    workers_model *m = self;
    lbind_worker_state = thread_state(m, s[0].worker);
    m->inner->ops->run_batch(m->inner->self, s, n, st);
    lbind_worker_state = NULL;
    for (int l = 0; l < n; l++)
        if (st[l] == MQ_SAMPLE_FAILED && lbind_interrupt)
            st[l] = MQ_SAMPLE_INTERRUPTED;
}

/* The inner model's batch, when it runs batches. */
static int model_batch(void *self)
{
    workers_model *m = self;
    return MQ_OPTIONAL(mq_model_ops, m->inner->ops, run_batch) &&
                   MQ_OPTIONAL(mq_model_ops, m->inner->ops, batch)
               ? m->inner->ops->batch(m->inner->self)
               : 1;
}

static void model_close(void *self)
{
    workers_model *m = self;
    if (MQ_OPTIONAL(mq_model_ops, m->inner->ops, close))
        m->inner->ops->close(m->inner->self);
    lbind_workers_close(&m->workers);
}

static const char *model_fingerprint(void *self)
{
    workers_model *m = self;
    return MQ_OPTIONAL(mq_model_ops, m->inner->ops, fingerprint)
               ? m->inner->ops->fingerprint(m->inner->self) : NULL;
}

static int model_concurrency(void *self)
{
    workers_model *m = self;
    return MQ_OPTIONAL(mq_model_ops, m->inner->ops, concurrency)
               ? m->inner->ops->concurrency(m->inner->self) : 0;
}

static void model_destroy(void *self)
{
    workers_model *m = self;
    mq_model_free(m->inner);
    free(m->roots);
    free(m);
}

static const mq_model_ops workers_ops = {
    .size = sizeof(mq_model_ops), .open = model_open, .run = model_run, .close = model_close,
    .fingerprint = model_fingerprint, .concurrency = model_concurrency,
    .destroy = model_destroy, .run_batch = model_run_batch, .batch = model_batch,
};

mq_model *lbind_workers_model_new(mq_model *inner, lua_State *from, const lbind_root *roots,
                                  int nroots)
{
    workers_model *m = calloc(1, sizeof *m);
    lbind_root *copy = malloc(sizeof *copy * (size_t)(nroots + 1));
    if (!m || !copy) {
        free(m);
        free(copy);
        mq_model_free(inner);
        return NULL;
    }
    memcpy(copy, roots, sizeof *copy * (size_t)nroots);
    *m = (workers_model){ { &workers_ops, m }, inner, from, copy, nroots, { 0, NULL }, 1 };
    return &m->model;
}
