/*
 * engine.c - the ensemble engine (engine.h): a model run at every point of
 * a design.
 *
 * An ensemble runs in pieces: one piece of every sample to run, or, with a
 * checkpoint, pieces of a few times the workers' count between which the
 * checkpoint is saved when its period has passed, or, storing moments,
 * pieces of MQ_MOMENTS_BLOCK samples per rank that are run, gathered,
 * folded into the moments and dropped. Within a piece the workers take
 * sample indices from a shared counter, a batch of them at a time when the
 * model runs batches (each sample of a batch on a worker slot of its own),
 * and the model writes each sample's outputs straight into its row of the
 * study. Nothing depends on which
 * worker ran which sample, so the study is the same for any number of
 * threads; each sample runs with its own random stream, at its number,
 * so it is the same in any piece, shard or rank.
 */
#define _DEFAULT_SOURCE /* madvise */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include "blas_threads.h"
#include "checkpoint.h"
#include "cluster_agree.h"
#include "mavuq/engine.h"
#include "space_struct.h"
#include "study_row.h"

/* Samples between two looks at a checkpoint's clock, per worker, and at
 * least. */
#define CHECKPOINT_PIECE_PER_WORKER 16
#define CHECKPOINT_PIECE_MIN 64
/* The most samples a worker runs at once, whatever a model asks. */
#define MAX_BATCH 64

void mq_plan_defaults(mq_plan *plan)
{
    memset(plan, 0, sizeof *plan);
    plan->seed = 1;
    plan->kind = MQ_DESIGN_MC;
    plan->design_seed = 1;
    plan->scramble = 1;
    plan->checkpoint_every = 5;
}

void mq_model_free(mq_model *m)
{
    if (m && MQ_OPTIONAL(mq_model_ops, m->ops, destroy))
        m->ops->destroy(m->self);
}

/* Seconds on a monotonic clock. */
static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* A digest of the design's points, or of how the engine makes them. */
static uint64_t points_digest(const mq_design *design, const mq_plan *plan)
{
    int64_t head[5] = { design->n, design->d, plan->first, design->xi ? -1 : (int64_t)plan->kind,
                        design->xi ? -1 : plan->scramble };
    uint64_t h = mq_digest(MQ_DIGEST_START, head, sizeof head);
    if (!design->xi)
        return mq_digest(h, &plan->design_seed, sizeof plan->design_seed);
    return mq_digest(h, design->xi, sizeof(double) * (size_t)design->n * (size_t)design->d);
}

/* One ensemble in progress: an open model and its workers. */
struct mq_engine {
    const mq_model *model;
    const mq_space *space;
    mq_plan plan_copy;
    const mq_plan *plan;
    int workers, first;       /* first: the number of the design's first point */
    int batch;                /* samples a worker runs at once: the model's batch, or 1 */
    char *fingerprint;
    mq_study_shape shape;     /* the model's, valid while it is open */
    int opened;
    struct worker *ws;
    /* the piece running: samples next .. end - 1 (skipping those not
       pending), their rows in target at i - offset, their points at
       points + (i - offset) d and the probabilities they were drawn at
       (or NULL) at probabilities + (i - offset) d */
    mq_study *target;
    int offset;
    const double *points, *probabilities;
    double *drawn;             /* the probabilities of the points the engine made, or NULL */
    pthread_mutex_t lock;      /* guards what follows */
    int next, end;
    int finished, total;       /* for progress */
    int runs, interrupted, failed;
    char error[MQ_ERRMSG_SIZE];
};
typedef struct mq_engine engine;

/* One worker slot's buffers: the inputs' physical values and a reason. A
 * thread works on `batch` slots in a row, each running one sample of its
 * batch. */
typedef struct worker {
    engine *e;
    int id;
    double *x;
    char reason[MQ_ERRMSG_SIZE];
} worker;

/* The sample of row i of the piece for slot w. */
static mq_sample sample_of(worker *w, int i)
{
    engine *e = w->e;
    int d = e->space->d, row = i - e->offset;
    const double *xi = e->points + (size_t)row * (size_t)d;
    space_values_drawn(e->space, xi,
                       e->probabilities ? e->probabilities + (size_t)row * (size_t)d : NULL,
                       w->x);
    w->reason[0] = '\0';
    return (mq_sample){ e->first + i, w->id, xi, w->x,
                        mq_random_word(e->plan->seed, (uint64_t)e->first + (uint64_t)i),
                        e->plan->interrupt, mq_study_row(e->target, row), w->reason,
                        sizeof w->reason };
}

/* Keep how sample i of the piece, run on slot w, ended. */
static void finish_sample(worker *w, int i, mq_sample_status st)
{
    engine *e = w->e;
    int row = i - e->offset;
    pthread_mutex_lock(&e->lock);
    e->runs++;
    if (st == MQ_SAMPLE_DONE) {
        mq_study_row_done(e->target, row);
    } else if (st == MQ_SAMPLE_FAILED) {
        mq_study_fail(e->target, row, w->reason);
    } else if (st == MQ_SAMPLE_INTERRUPTED) {
        e->interrupted = 1; /* the sample stays pending */
    } else if (!e->failed) {
        e->failed = 1;
        snprintf(e->error, sizeof e->error, "%s", w->reason[0] ? w->reason : "the model "
                 "stopped the ensemble without a reason");
    }
    if (st == MQ_SAMPLE_DONE || st == MQ_SAMPLE_FAILED) {
        e->finished++;
        if (e->plan->progress)
            e->plan->progress(e->plan->progress_ctx, e->finished, e->total);
    }
    pthread_mutex_unlock(&e->lock);
}

/* Run samples rows[0 .. n - 1] of the piece on slots w[0 .. n - 1]. */
static void run_samples(worker *w, const int *rows, int n)
{
    engine *e = w->e;
    mq_sample s[n];
    mq_sample_status st[n];
    for (int l = 0; l < n; l++)
        s[l] = sample_of(&w[l], rows[l]);
    if (n == 1)
        st[0] = e->model->ops->run(e->model->self, &s[0]);
    else
        e->model->ops->run_batch(e->model->self, s, n, st);
    for (int l = 0; l < n; l++)
        finish_sample(&w[l], rows[l], st[l]);
}

static void *work(void *arg)
{
    worker *w = arg;
    engine *e = w->e;
    for (;;) {
        int rows[e->batch], n = 0;
        pthread_mutex_lock(&e->lock);
        int stop = e->interrupted || e->failed || (e->plan->interrupt && *e->plan->interrupt);
        int i = e->next;
        for (; !stop && n < e->batch && i < e->end; i++)
            if (mq_study_state(e->target, i - e->offset) == 0) /* else done already: resumed
                                                                  from a checkpoint */
                rows[n++] = i;
        e->next = i;
        if (stop && !e->failed)
            e->interrupted = 1;
        pthread_mutex_unlock(&e->lock);
        if (n == 0)
            return NULL;
        run_samples(w, rows, n);
    }
}

/* Run samples lo .. hi - 1 that are pending in target (rows at i - offset,
 * points and the probabilities they were drawn at, or NULL, there) on the
 * workers. */
static void run_piece(engine *e, worker *ws, mq_study *target, int offset,
                      const double *points, const double *probabilities, int lo, int hi)
{
    e->target = target;
    e->offset = offset;
    e->points = points;
    e->probabilities = probabilities;
    e->next = lo;
    e->end = hi;
    int threads = e->workers < hi - lo ? e->workers : hi - lo > 0 ? hi - lo : 1;
    pthread_t tid[threads];
    int started = 0;
    int blas = mq_blas_threads_set(1); /* the workers are the parallelism */
    for (int t = 1; t < threads; t++)
        if (pthread_create(&tid[t], NULL, work, &ws[t * e->batch]) == 0)
            started = t;
        else
            break;
    work(&ws[0]); /* the calling thread works too */
    for (int t = 1; t <= started; t++)
        pthread_join(tid[t], NULL);
    if (blas > 0)
        mq_blas_threads_set(blas);
}

/* ---- setting up ---------------------------------------------------------- */

/* MQ_OK when the arguments make an ensemble; else an error naming the
 * field. */
static mq_errcode check_plan(const mq_model *model, const mq_space *space, const mq_plan *plan,
                             mq_error *err)
{
    if (!model || !model->ops || model->ops->size < offsetof(mq_model_ops, close) ||
        !model->ops->open || !model->ops->run)
        return mq_error_set(err, MQ_ERR_INVALID, "model: expected an ops table with open and "
                            "run, got %s", model && model->ops ? "one without them" : "none");
    if (!space || !plan)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected one, got NULL",
                            !space ? "space" : "plan");
    if (plan->batch < 0 || plan->batch > 1024)
        return mq_error_set(err, MQ_ERR_INVALID, "batch: expected a number in [0, 1024] (0: "
                            "the model's batches, 1: one sample at a time), got %d",
                            plan->batch);
    if (plan->threads < 0 || plan->threads > 1024)
        return mq_error_set(err, MQ_ERR_INVALID, "threads: expected a number in [0, 1024] "
                            "(0: every core), got %d", plan->threads);
    if (plan->shards < 0 || plan->shard < (plan->shards > 0) || plan->shard > plan->shards)
        return mq_error_set(err, MQ_ERR_INVALID, "shard: expected shard i of n with 1 <= i <= "
                            "n, got %d of %d", plan->shard, plan->shards);
    if (plan->store == MQ_STORE_MOMENTS && (plan->checkpoint || plan->shards > 0))
        return mq_error_set(err, MQ_ERR_INVALID, "store: \"moments\" runs in one process or "
                            "under MPI: expected no %s; run with store = \"samples\" for it",
                            plan->checkpoint ? "checkpoint" : "--shard");
    if (plan->checkpoint && (plan->shards > 0 || mq_cluster_size() > 1))
        return mq_error_set(err, MQ_ERR_INVALID, "checkpoint: expected a whole ensemble in one "
                            "process, got a shard or an MPI rank");
    if (plan->checkpoint && !(plan->checkpoint_every >= 0 && plan->checkpoint_every <= 1e6))
        return mq_error_set(err, MQ_ERR_INVALID, "checkpoint_every: expected seconds in [0, "
                            "1e6], got %g", plan->checkpoint_every);
    if (plan->checkpoint && !(MQ_OPTIONAL(mq_model_ops, model->ops, fingerprint) &&
                              model->ops->fingerprint(model->self)))
        return mq_error_set(err, MQ_ERR_INVALID, "checkpoint: expected a model with a "
                            "fingerprint, to know its samples again; this one has none");
    return MQ_OK;
}

/* MQ_OK when design's points (numbered from first) are of the space. */
static mq_errcode check_design(const mq_space *space, const mq_design *design, int first,
                               mq_error *err)
{
    if (!design)
        return mq_error_set(err, MQ_ERR_INVALID, "design: expected one, got NULL");
    if (design->d != space->d)
        return mq_error_set(err, MQ_ERR_INVALID, "design: expected %d dimensions (one per "
                            "random input), got %d", space->d, design->d);
    if (design->n < 0 || first < 0 || design->n > INT32_MAX - first)
        return mq_error_set(err, MQ_ERR_INVALID, "design: expected 0 .. %d points after the "
                            "first %d, got %d", INT32_MAX - first, first, design->n);
    return MQ_OK;
}

/* The workers an ensemble of n samples runs on. */
static int worker_count(const mq_model *model, const mq_plan *plan, int n)
{
    int threads = plan->threads;
    if (threads == 0) {
        long cores = sysconf(_SC_NPROCESSORS_ONLN);
        threads = cores > 0 ? (int)cores : 1;
    }
    int most = MQ_OPTIONAL(mq_model_ops, model->ops, concurrency)
                   ? model->ops->concurrency(model->self) : threads;
    if (most >= 1 && threads > most)
        threads = most;
    return threads < n ? threads : n > 0 ? n : 1;
}

/* The samples a worker runs at once: the model's batch, at most the
 * plan's, or 1. */
static int model_batch(const mq_model *model, const mq_plan *plan)
{
    if (!MQ_OPTIONAL(mq_model_ops, model->ops, run_batch) ||
        !MQ_OPTIONAL(mq_model_ops, model->ops, batch))
        return 1;
    int n = model->ops->batch(model->self), most = plan->batch > 0 ? plan->batch : MAX_BATCH;
    return n < 1 ? 1 : n > most ? most : n;
}

/* The text the samples of the ensemble depend on besides their points:
 * the model's and the random streams' seed, in a new string (NULL when
 * out of memory). */
static char *ensemble_fingerprint(const mq_model *model, const mq_plan *plan)
{
    const char *text = MQ_OPTIONAL(mq_model_ops, model->ops, fingerprint)
                           ? model->ops->fingerprint(model->self) : NULL;
    if (!text)
        text = "model: without a fingerprint\n";
    size_t len = strlen(text) + 64;
    char *all = malloc(len);
    if (all)
        snprintf(all, len, "%sstreams: seed %llu\n", text, (unsigned long long)plan->seed);
    return all;
}

/* The points of every sample of a design given without them, made as the
 * plan says into *made. */
static mq_errcode make_points(const mq_space *space, const mq_design *design,
                              const mq_plan *plan, mq_design *made, mq_error *err)
{
    mq_germ *germs = mq_space_germs(space, 1);
    if (!germs)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    mq_errcode rc = plan->kind == MQ_DESIGN_SOBOL
                        ? mq_design_sobol(germs, space->d, 0, design->n, plan->design_seed,
                                          plan->scramble, made, err)
                        : mq_design_sample(plan->kind, germs, space->d, design->n,
                                           plan->design_seed, made, err);
    free(germs);
    return rc;
}

/* Ask for huge pages under the n rows of study s: the workers that first
 * write them (or the gathering of the ranks' shares) then fault in 2 MiB
 * at a time rather than 4 KiB (Linux; elsewhere nothing). */
static void advise_huge_pages(mq_study *s, int n)
{
#ifdef MADV_HUGEPAGE
    const uintptr_t huge = (uintptr_t)2 << 20;
    uintptr_t lo = (uintptr_t)mq_study_row(s, 0), hi = (uintptr_t)mq_study_row(s, n);
    lo = (lo + huge - 1) & ~(huge - 1);
    hi &= ~(huge - 1);
    if (hi > lo)
        madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#else
    (void)s, (void)n;
#endif
}

/* ---- the ways an ensemble runs ----------------------------------------- */

/* The samples of study (every one kept) that this process runs, lo .. hi -
 * 1: its shard, its rank's share (*ranked set: to be gathered), or all. */
static void own_range(const mq_plan *plan, int n, int *lo, int *hi, int *ranked)
{
    *lo = 0;
    *hi = n;
    *ranked = 0;
    if (plan->shards > 0) {
        mq_cluster_range(n, plan->shard - 1, plan->shards, lo, hi);
    } else if (mq_cluster_size() > 1 && n >= mq_cluster_size()) {
        /* fewer samples than ranks: each runs them all */
        mq_cluster_range(n, mq_cluster_rank(), mq_cluster_size(), lo, hi);
        *ranked = 1;
    }
}

/* Run the samples of study (which keeps them) that this process owns, its
 * points drawn at probabilities (NULL: not known); with a checkpoint, in
 * pieces between which it is saved. */
static mq_errcode run_kept(engine *e, worker *ws, mq_study *study, const double *probabilities,
                           const char *fingerprint, mq_engine_report *report, mq_error *err)
{
    int lo, hi, ranked, n = mq_study_samples(study);
    own_range(e->plan, n, &lo, &hi, &ranked);
    report->lo = lo;
    report->hi = hi;
    for (int i = lo; i < hi; i++)
        e->total += mq_study_state(study, i) == 0;
    const double *points = mq_study_point(study, 0);
    int piece = hi - lo;
    if (e->plan->checkpoint) {
        piece = CHECKPOINT_PIECE_PER_WORKER * e->workers;
        piece = piece > CHECKPOINT_PIECE_MIN ? piece : CHECKPOINT_PIECE_MIN;
    }
    double last = now();
    for (int i = lo; i < hi && !e->interrupted && !e->failed; i += piece) {
        run_piece(e, ws, study, 0, points, probabilities, i, i + piece < hi ? i + piece : hi);
        if (e->plan->checkpoint && !e->failed &&
            (e->interrupted || now() - last >= e->plan->checkpoint_every)) {
            if (checkpoint_save(e->plan->checkpoint, study, fingerprint, err) != MQ_OK)
                return err->code;
            last = now();
        }
    }
    if (e->failed)
        return mq_error_set(err, MQ_ERR_MODEL, "%s", e->error);
    if (e->plan->checkpoint && checkpoint_save(e->plan->checkpoint, study, fingerprint, err) !=
                                   MQ_OK)
        return err->code;
    if (ranked) { /* every rank's share on every rank */
        mq_errcode rc = mq_cluster_gather(study, err);
        e->interrupted = mq_cluster_any(e->interrupted);
        if (rc != MQ_OK)
            return rc;
    }
    return MQ_OK;
}

/* The samples plo .. phi - 1 of a streamed piece of n that this rank of
 * size runs: 1 when the piece is split over the ranks (fewer samples than
 * ranks: each runs them all). */
static int piece_share(int n, int size, int *plo, int *phi)
{
    *plo = 0;
    *phi = n;
    if (size == 1 || n < size)
        return 0;
    mq_cluster_range(n, mq_cluster_rank(), size, plo, phi);
    return 1;
}

/* Run every sample of design into the moments study m, a piece at a time:
 * each piece split over the ranks, gathered, folded and dropped. */
static mq_errcode run_streamed(engine *e, worker *ws, mq_study *m, const mq_design *design,
                               const mq_study_shape *shape, mq_engine_report *report,
                               mq_error *err)
{
    int d = e->space->d, size = mq_cluster_size(), step = MQ_MOMENTS_BLOCK * size, plo, phi;
    mq_germ *germs = design->xi ? NULL : mq_space_germs(e->space, 1);
    if (!design->xi && !germs)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    e->total = 0; /* this rank's samples, for progress */
    for (int lo = 0; lo < design->n; lo += step) {
        piece_share(design->n - lo < step ? design->n - lo : step, size, &plo, &phi);
        e->total += phi - plo;
    }
    report->lo = 0;
    report->hi = design->n;
    mq_errcode rc = MQ_OK;
    for (int lo = 0; lo < design->n && rc == MQ_OK && !e->interrupted; lo += step) {
        int n = design->n - lo < step ? design->n - lo : step;
        size_t at = (size_t)lo * (size_t)d;
        mq_design part = { n, d, design->xi ? design->xi + at : NULL, NULL,
                           design->u ? design->u + at : NULL };
        if (!design->xi)
            rc = mq_design_range(e->plan->kind, germs, d, lo, n, e->plan->design_seed,
                                 e->plan->scramble, &part, err);
        mq_study *piece = rc == MQ_OK ? mq_study_new(&part, shape, MQ_STUDY_MAX_BYTES, err)
                                      : NULL;
        if (!piece && rc == MQ_OK)
            rc = err->code;
        if (piece) {
            int ranked = piece_share(n, size, &plo, &phi);
            run_piece(e, ws, piece, lo, mq_study_point(piece, 0), part.u, lo + plo, lo + phi);
            if (e->failed)
                rc = mq_error_set(err, MQ_ERR_MODEL, "%s", e->error);
            if (rc == MQ_OK && ranked) {
                rc = mq_cluster_gather(piece, err);
                e->interrupted = mq_cluster_any(e->interrupted);
            }
            if (rc == MQ_OK) {
                mq_study_set_design_name(piece, mq_study_design_name(m));
                rc = mq_study_fold(m, lo, piece, err);
            }
            mq_study_free(piece);
        }
        if (!design->xi)
            mq_design_free(&part);
    }
    free(germs);
    return rc;
}

/* ---- the engine -------------------------------------------------------- */

/* Give study s what made its samples: the plan's design name, the
 * fingerprint, and the provenance (made: the engine made the points). */
static mq_errcode label(mq_study *s, const mq_plan *plan, const char *fingerprint, int made,
                        mq_error *err)
{
    if (plan->design_name)
        mq_study_set_design_name(s, plan->design_name);
    mq_provenance p = { 1, plan->seed, made, made ? plan->design_seed : 0,
                        made && plan->kind == MQ_DESIGN_SOBOL ? plan->scramble : 0 };
    mq_study_set_provenance(s, &p);
    return mq_study_set_fingerprint(s, fingerprint, err);
}

/* The study the ensemble fills: of design's points (made when it has
 * none, or when made says the engine made them), the model's outputs and
 * the space's inputs, with what a checkpoint holds already (told to the
 * plan's resumed). */
static mq_study *make_study(engine *e, const mq_design *design, int made,
                            const mq_study_shape *shape, const char *fingerprint, int *resumed,
                            mq_error *err)
{
    const mq_plan *plan = e->plan;
    made = made || !design->xi;
    if (plan->store == MQ_STORE_MOMENTS) {
        mq_study *m = mq_study_new_moments(design, shape, err);
        if (m && label(m, plan, fingerprint, made, err) != MQ_OK) {
            mq_study_free(m);
            return NULL;
        }
        return m;
    }
    if (mq_study_check_size(design->n, shape, MQ_STUDY_MAX_BYTES, err) != MQ_OK)
        return NULL;
    mq_design points = { 0, 0, NULL, NULL, NULL };
    if (!design->xi && make_points(e->space, design, plan, &points, err) != MQ_OK)
        return NULL;
    mq_study *s = mq_study_new(design->xi ? design : &points, shape, MQ_STUDY_MAX_BYTES, err);
    free(e->drawn);
    e->drawn = points.u; /* the samples' inputs are taken at them */
    points.u = NULL;
    mq_design_free(&points);
    if (s && label(s, plan, fingerprint, made, err) != MQ_OK) {
        mq_study_free(s);
        return NULL;
    }
    if (s && plan->checkpoint &&
        checkpoint_resume(plan->checkpoint, s, fingerprint, resumed, err) != MQ_OK) {
        mq_study_free(s);
        return NULL;
    }
    if (s && plan->resumed && *resumed > 0)
        plan->resumed(plan->resumed_ctx, *resumed, design->n);
    if (s)
        advise_huge_pages(s, design->n);
    return s;
}

/* Workers' buffers for e; NULL when out of memory. */
static worker *make_workers(engine *e)
{
    worker *ws = calloc((size_t)(e->workers * e->batch), sizeof *ws);
    for (int t = 0; ws && t < e->workers * e->batch; t++) {
        ws[t].e = e;
        ws[t].id = t;
        if (!(ws[t].x = malloc(sizeof(double) * (size_t)(e->space->d + 1)))) {
            for (int k = 0; k < t; k++)
                free(ws[k].x);
            free(ws);
            return NULL;
        }
    }
    return ws;
}

static void free_workers(worker *ws, int n)
{
    for (int t = 0; ws && t < n; t++)
        free(ws[t].x);
    free(ws);
}

/* Open the model at the nominal point (every germ at its origin): the
 * outputs' shape into e->shape, with the space's inputs. */
static mq_errcode open_model(engine *e, mq_error *err)
{
    int d = e->space->d;
    double *xi0 = calloc((size_t)(2 * d + 1), sizeof(double));
    if (!xi0)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    double *x0 = xi0 + d;
    mq_space_values(e->space, xi0, x0);
    memset(&e->shape, 0, sizeof e->shape);
    mq_errcode rc = e->model->ops->open(e->model->self, e->workers * e->batch, xi0, x0,
                                        &e->shape, err);
    free(xi0);
    e->opened = 1;
    e->runs = rc == MQ_OK; /* the nominal run */
    e->shape.inputs = e->space->dists;
    e->shape.input_names = (const char *const *)e->space->names;
    e->shape.correlation = e->space->R;
    return rc;
}

/* An engine for designs of up to n points (the workers' count). */
static engine *engine_open(const mq_model *model, const mq_space *space, const mq_plan *plan,
                           int n, mq_error *err)
{
    if (check_plan(model, space, plan, err) != MQ_OK)
        return NULL;
    engine *e = calloc(1, sizeof *e);
    if (!e) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        return NULL;
    }
    e->model = model;
    e->space = space;
    e->plan_copy = *plan;
    e->plan = &e->plan_copy;
    e->first = plan->first;
    e->workers = worker_count(model, plan, n);
    e->batch = model_batch(model, plan);
    pthread_mutex_init(&e->lock, NULL);
    mq_errcode rc = (e->fingerprint = ensemble_fingerprint(model, plan))
                        ? open_model(e, err)
                        : mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    if (rc == MQ_OK && !(e->ws = make_workers(e)))
        rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory for the workers");
    if (rc != MQ_OK) {
        mq_engine_close(e);
        return NULL;
    }
    return e;
}

void mq_engine_close(mq_engine *e)
{
    if (!e)
        return;
    free_workers(e->ws, e->workers * e->batch);
    if (e->opened && MQ_OPTIONAL(mq_model_ops, e->model->ops, close))
        e->model->ops->close(e->model->self);
    free(e->fingerprint);
    free(e->drawn);
    pthread_mutex_destroy(&e->lock);
    free(e);
}

/* Ready e for another ensemble of its model. */
static void engine_reset(engine *e, int first)
{
    e->first = first;
    e->next = e->end = e->finished = e->total = 0;
    e->interrupted = e->failed = 0;
    e->error[0] = '\0';
}

/* The report of e's ensemble, runs made since `before`. */
static void engine_report(const engine *e, int before, mq_engine_report *report)
{
    report->runs = e->runs - before;
    report->status = e->interrupted ? MQ_ENSEMBLE_INTERRUPTED : MQ_ENSEMBLE_COMPLETED;
}

mq_engine *mq_engine_open(const mq_model *model, const mq_space *space, const mq_plan *plan,
                          mq_error *err)
{
    if (plan && (plan->checkpoint || plan->shards > 0 || plan->store == MQ_STORE_MOMENTS)) {
        mq_error_set(err, MQ_ERR_INVALID, "plan: expected no checkpoint, shard or stored "
                     "moments for an open model (they are of one ensemble: mq_engine_run)");
        return NULL;
    }
    return engine_open(model, space, plan, INT32_MAX, err);
}

mq_errcode mq_engine_points(mq_engine *e, const mq_design *design, int first, mq_study **out,
                            mq_engine_report *report, mq_error *err)
{
    *out = NULL;
    mq_engine_report own;
    report = report ? report : &own;
    memset(report, 0, sizeof *report);
    mq_errcode rc = check_design(e->space, design, first, err);
    if (rc != MQ_OK)
        return rc;
    int before = e->runs;
    engine_reset(e, first);
    mq_plan plan = *e->plan;
    plan.first = first;
    if ((rc = mq_cluster_agree(e->fingerprint, points_digest(design, &plan), err)) != MQ_OK)
        return rc;
    mq_study *study = make_study(e, design, 0, &e->shape, e->fingerprint, &report->resumed, err);
    rc = study ? run_kept(e, e->ws, study, design->u, e->fingerprint, report, err) : err->code;
    engine_report(e, before, report);
    if (rc != MQ_OK) {
        mq_study_free(study);
        return rc;
    }
    *out = study;
    return MQ_OK;
}

const mq_study_shape *mq_engine_shape(const mq_engine *e)
{
    return &e->shape;
}

mq_errcode mq_engine_run(const mq_model *model, const mq_space *space,
                         const mq_design *design, const mq_plan *plan, mq_study **out,
                         mq_engine_report *report, mq_error *err)
{
    *out = NULL;
    mq_engine_report own;
    report = report ? report : &own;
    memset(report, 0, sizeof *report);
    mq_errcode rc = check_plan(model, space, plan, err);
    if (rc == MQ_OK)
        rc = check_design(space, design, plan->first, err);
    if (rc == MQ_OK && plan->shards == 0) { /* before any run: the ranks run the same */
        char *fingerprint = ensemble_fingerprint(model, plan);
        rc = fingerprint ? mq_cluster_agree(fingerprint, points_digest(design, plan), err)
                         : mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        free(fingerprint);
    }
    if (rc != MQ_OK)
        return rc;
    mq_design made = { 0, 0, NULL, NULL, NULL }; /* the points of a Latin hypercube streamed */
    if (plan->store == MQ_STORE_MOMENTS && !design->xi && plan->kind == MQ_DESIGN_LHS) {
        if ((rc = make_points(space, design, plan, &made, err)) != MQ_OK)
            return rc;
        design = &made;
    }
    engine *e = engine_open(model, space, plan, design->n, err);
    mq_study *study = e ? make_study(e, design, made.xi != NULL, &e->shape, e->fingerprint,
                                     &report->resumed, err)
                        : NULL;
    if (!study)
        rc = err->code;
    else if (plan->store == MQ_STORE_MOMENTS)
        rc = run_streamed(e, e->ws, study, design, &e->shape, report, err);
    else
        rc = run_kept(e, e->ws, study, design->xi ? design->u : e->drawn, e->fingerprint,
                      report, err);
    if (e)
        engine_report(e, 0, report);
    mq_engine_close(e);
    mq_design_free(&made);
    if (rc != MQ_OK) {
        mq_study_free(study);
        return rc;
    }
    *out = study;
    return MQ_OK;
}

mq_errcode mq_engine_enrich(const mq_model *model, const mq_study *study, int n,
                            const mq_plan *plan, mq_study **out, mq_engine_report *report,
                            mq_error *err)
{
    *out = NULL;
    if (mq_study_need_samples(study, "enrich", err) != MQ_OK)
        return err->code;
    if (n < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "samples: expected at least 1 point to add, "
                            "got %d", n);
    if (mq_study_pending(study) > 0)
        return mq_error_set(err, MQ_ERR_INVALID, "this result was interrupted (%d of its %d "
                            "samples not run): its design has holes; run the ensemble again "
                            "to complete it", mq_study_pending(study), mq_study_samples(study));
    const mq_provenance *made = mq_study_provenance(study);
    mq_design_kind kind;
    if (!made->made || mq_design_lookup(mq_study_design_name(study), &kind, NULL) != MQ_OK)
        return mq_error_set(err, MQ_ERR_INVALID, "this result's design cannot be continued: "
                            "expected points the ensemble made (its design, seed and "
                            "scrambling kept), got %s '%s'",
                            made->made ? "a design" : "the points of", mq_study_design_name(study));
    const mq_space *space = mq_study_space(study);
    int old_n = mq_study_samples(study), d = mq_study_dim(study);
    mq_design old = { old_n, d, (double *)mq_study_point(study, 0), NULL, NULL }, next = { 0 };
    mq_germ *germs = mq_space_germs(space, 1);
    if (!germs)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    mq_errcode rc = kind == MQ_DESIGN_SOBOL && !made->scramble
                        ? mq_design_sobol(germs, d, old_n, n, made->design_seed, 0, &next, err)
                        : mq_design_enrich(kind, germs, d, &old, n, made->design_seed, &next,
                                           err);
    free(germs);
    mq_study *part = NULL;
    mq_plan more = *plan;
    more.first = plan->first + old_n; /* the new points go on numbering the old */
    more.design_name = mq_study_design_name(study);
    more.seed = made->seed;
    if (rc == MQ_OK)
        rc = mq_engine_run(model, space, &next, &more, &part, report, err);
    mq_design_free(&next);
    if (rc != MQ_OK)
        return rc;
    *out = mq_study_join(study, part, MQ_STUDY_MAX_BYTES, err);
    mq_study_free(part);
    return *out ? MQ_OK : err->code;
}
