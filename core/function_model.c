/*
 * function_model.c - a C function of the inputs' physical values as a
 * model of the engine (engine.h): nout scalar outputs.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mavuq/engine.h"

typedef struct {
    mq_model model;
    mq_function_fn f;
    void *ctx;
    int nout, threadsafe;
    const char *fingerprint;
    char **names;
    const char **list;
} function;

static mq_errcode function_open(void *self, int workers, const double *xi0, const double *x0,
                                mq_study_shape *shape, mq_error *err)
{
    function *fn = self;
    (void)workers, (void)xi0;
    double *y = malloc(sizeof(double) * (size_t)fn->nout);
    char why[MQ_ERRMSG_SIZE] = "";
    if (!y)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    int failed = fn->f(fn->ctx, x0, y, why, sizeof why);
    free(y);
    if (failed)
        return mq_error_set(err, MQ_ERR_MODEL, "the nominal run (every input at its germ's "
                            "origin) failed: %s", why[0] ? why : "no reason given");
    memset(shape, 0, sizeof *shape);
    shape->nscalars = fn->nout;
    shape->scalar_names = fn->list;
    return MQ_OK;
}

static mq_sample_status function_run(void *self, const mq_sample *s)
{
    function *fn = self;
    return fn->f(fn->ctx, s->x, s->outputs, s->reason, s->reason_size)
               ? MQ_SAMPLE_FAILED : MQ_SAMPLE_DONE;
}

static const char *function_fingerprint(void *self)
{
    return ((function *)self)->fingerprint;
}

static int function_concurrency(void *self)
{
    return ((function *)self)->threadsafe ? 1024 : 1;
}

static void function_destroy(void *self)
{
    function *fn = self;
    for (int k = 0; fn->names && k < fn->nout; k++)
        free(fn->names[k]);
    free(fn->names);
    free(fn);
}

static const mq_model_ops function_ops = {
    .size = sizeof(mq_model_ops), .open = function_open, .run = function_run,
    .fingerprint = function_fingerprint, .concurrency = function_concurrency,
    .destroy = function_destroy,
};

mq_model *mq_function_model_new(mq_function_fn f, void *ctx, int nout,
                                const char *const *names, int threadsafe,
                                const char *fingerprint, mq_error *err)
{
    if (!f || nout < 1) {
        mq_error_set(err, MQ_ERR_INVALID, "%s", !f ? "f: expected a function, got NULL"
                                                   : "nout: expected at least one output");
        return NULL;
    }
    function *fn = calloc(1, sizeof *fn);
    if (fn)
        fn->names = calloc((size_t)nout, sizeof(char *));
    for (int k = 0; fn && fn->names && k < nout; k++) {
        char numbered[24];
        snprintf(numbered, sizeof numbered, "y%d", k + 1);
        const char *name = names ? names[k] : numbered;
        if ((fn->names[k] = malloc(strlen(name) + 1)))
            strcpy(fn->names[k], name);
        else
            break;
    }
    if (!fn || !fn->names || !fn->names[nout - 1]) {
        if (fn) {
            fn->nout = nout;
            function_destroy(fn);
        }
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        return NULL;
    }
    *fn = (function){ { &function_ops, fn }, f, ctx, nout, threadsafe, fingerprint, fn->names,
                      (const char **)fn->names };
    return &fn->model;
}
