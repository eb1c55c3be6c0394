/*
 * engine.h - libmavuq's ensemble engine: any model run at every point of a
 * design, in parallel, on MPI ranks or in shards, resumed from a
 * checkpoint, its outputs kept or streamed into their moments.
 *
 * A model is an ops table (mq_model_ops) and its instance: a scenario
 * (mq_scenario_model), a C function (mq_function_model) and a function
 * written in Lua (the binding's) are three. The engine knows nothing of
 * what is inside: it runs the model once at the nominal point, which
 * gives the outputs' shape, then once per sample not yet done, each with
 * its own random stream (mq_random_word(seed, first + i)), so that the
 * study is the same for any number of threads, ranks and shards, and a
 * resumed ensemble ends bit for bit where an uninterrupted one ends.
 *
 * What the engine decides, and no caller: how the samples are cut into
 * pieces (for checkpoint saves and streamed moments), which samples a
 * shard or a rank runs, when a checkpoint is saved, how the ranks'
 * shares are gathered, and that the ranks run the same ensemble (their
 * fingerprints are compared before any sample runs). A study it makes
 * keeps the fingerprint of what made its samples (mq_study_fingerprint):
 * a checkpoint is resumed, and shards are merged, only by the same one.
 */
#ifndef MAVUQ_ENGINE_H
#define MAVUQ_ENGINE_H

#include <signal.h>
#include <stdint.h>

#include "mavuq/uq.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- models -------------------------------------------------------------- */

/* How one run of a model ended. */
typedef enum {
    MQ_SAMPLE_DONE = 0,    /* its outputs are written */
    MQ_SAMPLE_FAILED,      /* it is kept as failed, with the reason: the ensemble goes on */
    MQ_SAMPLE_INTERRUPTED, /* the interrupt stopped it: it stays pending */
    MQ_SAMPLE_ERROR        /* the ensemble stops, with the reason as its error */
} mq_sample_status;

/* One sample for a model to run. */
typedef struct {
    int index;            /* its number in the ensemble, from 0 (messages say index + 1) */
    int worker;           /* which of the workers that open prepared runs it */
    const double *xi;     /* its germ point (d values) */
    const double *x;      /* the inputs' physical values there */
    uint64_t stream;      /* its own random stream: mq_random_word(seed, index) */
    const volatile sig_atomic_t *interrupt; /* set: stop soon (may be NULL) */
    double *outputs;      /* where its outputs go, as many as the shape says */
    char *reason;         /* where a failure or an error says why */
    size_t reason_size;
} mq_sample;

/* What a model does for the engine; size-prefixed, later members
 * optional (MQ_HAS). */
typedef struct {
    size_t size; /* sizeof(mq_model_ops) */
    /* Required. Get ready to run samples on `workers` workers at once and
     * say the shape of the outputs (the output fields of *shape: times,
     * series, scalars, names and units, valid until close) from the run at
     * the nominal point (germ point xi0, physical values x0): the one run
     * that is not a sample. An error (that run failed, out of memory)
     * stops the ensemble before any sample runs. */
    mq_errcode (*open)(void *self, int workers, const double *xi0, const double *x0,
                       mq_study_shape *shape, mq_error *err);
    /* Required. Run sample s; concurrent calls have distinct workers. */
    mq_sample_status (*run)(void *self, const mq_sample *s);
    /* Optional. Release what open made (called once after every open). */
    void (*close)(void *self);
    /* Optional. The text of what the model is (its code, parameters and
     * settings), valid while the model lives: compared, with the seed,
     * when a checkpoint is resumed, shards are merged and ranks start an
     * ensemble. Without it a model cannot be checkpointed. */
    const char *(*fingerprint)(void *self);
    /* Optional. The most workers it may run on at once (default: any). */
    int (*concurrency)(void *self);
    /* Optional. Free the model (mq_model_free calls it). */
    void (*destroy)(void *self);
    /* Optional, with batch. Run the samples s[0 .. n - 1] together (n at
     * most what batch says; their workers distinct, as are those of
     * concurrent calls), how each ended into st[i]: for each exactly what
     * run gives it. */
    void (*run_batch)(void *self, const mq_sample *s, int n, mq_sample_status *st);
    /* Optional, with run_batch. The most samples run_batch takes (1: the
     * engine calls run alone), asked before open: open's `workers` then
     * counts every sample that may run at once, threads times this. */
    int (*batch)(void *self);
} mq_model_ops;

/* A model: its ops and its instance. */
typedef struct {
    const mq_model_ops *ops;
    void *self;
} mq_model;

/* ---- the plan of an ensemble ------------------------------------------- */

/* What an ensemble keeps: every sample's outputs, or their moments alone
 * (memory that does not grow with the samples). */
typedef enum { MQ_STORE_SAMPLES = 0, MQ_STORE_MOMENTS } mq_store;

/* How an ensemble runs. mq_plan_defaults gives the defaults each field
 * names. */
typedef struct {
    uint64_t seed;           /* of the runs' random streams (1) */
    int first;               /* the number of the design's first point when it continues
                                another design (0) */
    int threads;             /* workers, 0: every core (0); the model's concurrency caps it */
    mq_store store;          /* (MQ_STORE_SAMPLES) */
    const char *design_name; /* kept in the study: "lhs", "sobol", ... (NULL: none) */
    /* The points of a design given without them (design->xi NULL): made
     * by the engine from the space's germs, a piece at a time for a
     * streamed sequence (mc, halton, sobol: point i depends on the seed
     * and i alone), whole otherwise. */
    mq_design_kind kind;     /* (MQ_DESIGN_MC) */
    uint64_t design_seed;    /* (1) */
    int scramble;            /* Owen's scrambling of a Sobol' design (1) */
    const char *checkpoint;  /* a study file the ensemble saves its samples to and resumes
                                from (NULL: none) */
    double checkpoint_every; /* seconds between its saves (5) */
    int shard, shards;       /* run shard `shard` (from 1) of `shards` only, the other samples
                                pending; 0 0: every sample (0, 0) */
    mq_progress_fn progress; /* called serially after each finished sample (NULL) */
    void *progress_ctx;
    const volatile sig_atomic_t *interrupt; /* set: the ensemble stops, its finished samples
                                               kept (NULL) */
    /* Called once, before any sample runs, when the checkpoint held
     * samples (done or failed): how many of the design's n (NULL). */
    void (*resumed)(void *ctx, int samples, int n);
    void *resumed_ctx;
    /* The most samples a worker runs at once (0): 0, as many as the model
     * batches (a scenario whose plant integrates batches: MQ_BATCH); 1, one
     * at a time. The samples are the same either way, bit for bit. */
    int batch;
} mq_plan;

/* The defaults of every field of *plan. */
MQ_API void mq_plan_defaults(mq_plan *plan);

/* How an ensemble went. */
typedef struct {
    mq_ensemble_status status; /* completed, or interrupted (samples pending) */
    int runs;                  /* the model's runs: the nominal one and the samples' */
    int resumed;               /* samples taken from the checkpoint */
    int lo, hi;                /* the samples this process ran (its shard or, under MPI
                                  before the gather, its rank's share): lo .. hi - 1 */
} mq_engine_report;

/* Run model at every point of design (germ values of space's inputs) as
 * plan says, into *out, a study of the design with the model's outputs
 * and the fingerprint of what made them; how it went into *report (may be
 * NULL). Under MPI (mq_cluster_size() > 1) every rank runs its share and
 * holds the whole study after; the ranks must run the same ensemble.
 * Errors, naming the field: bad arguments, a checkpoint of another
 * ensemble or design, a checkpoint with shards or ranks, the nominal run
 * failing, a sample's MQ_SAMPLE_ERROR (its reason), ranks that disagree. A
 * failed sample and an interrupt are statuses, not errors. */
MQ_API mq_errcode mq_engine_run(const mq_model *model, const mq_space *space,
                                const mq_design *design, const mq_plan *plan, mq_study **out,
                                mq_engine_report *report, mq_error *err);

/* An ensemble's model kept open for several designs: the nominal run
 * made once, at mq_engine_open (the outputs' shape: mq_engine_shape),
 * then mq_engine_points runs the points of each design it is given as
 * mq_engine_run would (threads, MPI ranks, random streams numbered from
 * first), into a new study each time: what a calibration's Jacobians, an
 * adaptive design or any method that asks for points as it goes needs.
 * The plan's checkpoint, shards and stored moments are refused here: they
 * are of one ensemble (mq_engine_run). */
typedef struct mq_engine mq_engine;
MQ_API mq_engine *mq_engine_open(const mq_model *model, const mq_space *space,
                                 const mq_plan *plan, mq_error *err);
MQ_API mq_errcode mq_engine_points(mq_engine *e, const mq_design *design, int first,
                                   mq_study **out, mq_engine_report *report, mq_error *err);
/* The shape of the open model's outputs (and the space's inputs). */
MQ_API const mq_study_shape *mq_engine_shape(const mq_engine *e);
/* Close the model (NULL is allowed). */
MQ_API void mq_engine_close(mq_engine *e);

/* The study of `study` with n more points that continue its design (the
 * next points of its sequence, or an extended Latin hypercube), only they
 * run, by model: the design's kind, seeds and scrambling, and the runs'
 * stream seed, are the study's provenance (an error when the engine did
 * not make its points); plan gives the threads, progress, interrupt and
 * first; the points are numbered on from the study's. Into *out. */
MQ_API mq_errcode mq_engine_enrich(const mq_model *model, const mq_study *study, int n,
                                   const mq_plan *plan, mq_study **out,
                                   mq_engine_report *report, mq_error *err);

/* The fingerprint of what made the samples of s (NULL: none known, a study
 * not made by the engine), and setting it (copied; NULL clears it). */
MQ_API const char *mq_study_fingerprint(const mq_study *s);
MQ_API mq_errcode mq_study_set_fingerprint(mq_study *s, const char *text, mq_error *err);

/* How the samples of a study were made: the seed of the runs' random
 * streams and, when the engine made the design's points, the rule it made
 * them by (the design's kind is its name, mq_study_design_name; its seed;
 * Owen's scrambling of a Sobol' design). mq_engine_enrich continues that
 * rule. A study the engine did not run has runs 0. */
typedef struct {
    int runs;             /* 1: the engine ran the samples (seed is theirs) */
    uint64_t seed;        /* of the runs' random streams */
    int made;             /* 1: the engine made the points (design_seed, scramble) */
    uint64_t design_seed;
    int scramble;
} mq_provenance;
MQ_API const mq_provenance *mq_study_provenance(const mq_study *s);
MQ_API void mq_study_set_provenance(mq_study *s, const mq_provenance *p);

/* ---- models of libmavuq ----------------------------------------------- */

/* A scenario as a model: spec's loop at each sample, its random inputs
 * bound as spec says (spec->inputs, seed, first and range are the engine's
 * business here and are not read), keeping the outputs spec names; they
 * are the channels kept over time and the metrics kept. extra (may be NULL)
 * is added to its fingerprint: what spec does not say, such as the code of
 * a model written in another language. spec and what it points to must
 * outlive the model. NULL with err when a binding names a number the
 * loop does not have (a part it lacks, a parameter or element beyond its
 * own) or an input beyond spec's, or when out of memory. */
MQ_API mq_model *mq_scenario_model_new(const mq_ensemble_spec *spec, const char *extra,
                                       mq_error *err);

/* A function of the inputs' physical values x into its outputs y: 0 on
 * success, otherwise a failure of that sample with why (room for len
 * bytes). Called from several threads at once unless the model says it
 * is not threadsafe. */
typedef int (*mq_function_fn)(void *ctx, const double *x, double *y, char *why, size_t len);
/* A C function as a model: nout scalar outputs named names (NULL: y1,
 * y2, ...); its fingerprint is `fingerprint` (NULL: none, no checkpoint).
 * What the pointers point to must outlive the model. */
MQ_API mq_model *mq_function_model_new(mq_function_fn f, void *ctx, int nout,
                                       const char *const *names, int threadsafe,
                                       const char *fingerprint, mq_error *err);

/* Free model m by its destroy op (NULL is allowed). */
MQ_API void mq_model_free(mq_model *m);

#ifdef __cplusplus
}
#endif

#endif
