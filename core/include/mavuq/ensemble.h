/*
 * ensemble.h - ensembles: a scenario run at every point of a design. Part of
 * <mavuq/uq.h>.
 */
#ifndef MAVUQ_ENSEMBLE_H
#define MAVUQ_ENSEMBLE_H

#include <signal.h>
#include <stdint.h>

#include "mavuq/design.h"
#include "mavuq/dist.h"
#include "mavuq/mavuq.h"
#include "mavuq/study.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The parts of a loop: disturbance j is part MQ_PART_DISTURBANCE + j; the
 * mission (its parameters of mq_mission_schema(): speed and waypoints),
 * after every disturbance, is MQ_PART_MISSION; the sensor follows it. */
enum { MQ_PART_PLANT = 0, MQ_PART_CONTROLLER, MQ_PART_DISTURBANCE,
       MQ_PART_MISSION = MQ_PART_DISTURBANCE + MQ_MAX_DISTURBANCES,
       MQ_PART_SENSOR,
       MQ_PARTS };

/* A random input bound to one number of a scenario's parameters: element
 * `element` of parameter `param` of part `part` takes the value offset +
 * scale X, X the value of input `input` of the stochastic space: scale 1
 * (or 0, an unset scale, taken as 1) and offset 0 bind X itself; another
 * affine map lets one input drive several terms with their own
 * coefficients. */
typedef struct {
    int part, param, element, input;
    double scale, offset;
} mq_binding;

/* What an ensemble runs: the loop with its nominal parameters (set
 * loop.pure for a surrogate fit; loop.mission, the nominal mission, has
 * the parameters of part MQ_PART_MISSION), settings, the stochastic space
 * and its bindings, the outputs kept (channels: names of recorded channels
 * and of metrics; NULL for every channel; every metric when it names
 * none), and the seed of the runs' own random streams: sample i runs with
 * loop.stream = mq_random_word(seed, first + i), first the number of the
 * design's first point in a design it continues (0 for a design of its
 * own). The controller of each sample is designed for the nominal plant
 * (loop.nominal_plant_params, or loop.plant_params: its controller does
 * not know the sampled plant), or with design_per_sample for the sample's
 * own (a calibration's candidate vehicle, whose controller was designed
 * for it). */
typedef struct {
    mq_loop loop;
    uint64_t seed;
    const mq_params *settings;
    int ninputs;
    const mq_dist *inputs;
    const char *const *input_names; /* ninputs names, or NULL: x1, x2, ... */
    const double *correlation;      /* of the inputs' copula (mq_study_shape), or NULL */
    int nbindings;
    const mq_binding *bindings;
    int nchannels;
    const char *const *channels;
    int first;
    int design_per_sample;
} mq_ensemble_spec;

/* Called after each finished sample with how many are finished. */
typedef void (*mq_progress_fn)(void *ctx, int finished, int total);

/* How an ensemble ended. */
typedef enum { MQ_ENSEMBLE_COMPLETED = 0, MQ_ENSEMBLE_INTERRUPTED } mq_ensemble_status;

/* The thread count of the BLAS: OpenBLAS's openblas_get_num_threads(), or
 * 0 for a BLAS without thread control. The policy of ensembles: while
 * their workers run, the BLAS runs on one thread (the workers are the
 * parallelism; a model calling LAPACK in every run, dryden's eigensolver
 * say, would otherwise start the BLAS's own threads from every worker,
 * which then spin against each other); the former count is restored before
 * mq_ensemble_run returns, whatever happened. So does every surrogate fit
 * (mq_surrogate_fit, the refits of the cross-validation and the
 * bootstrap): its parallelism is the host's own threads (parallel_for),
 * and its sums are those of one thread in any process, where OpenBLAS
 * would take a thread per core the process may use (2 alone, 1 under
 * mpirun binding it to a core) and round them differently. */
MQ_API int mq_blas_threads(void);
/* The flag that interrupts the host's parallel loops (the host service
 * parallel_for): the program's Ctrl-C flag, or NULL (the default) for
 * none. Once it is raised, a loop starts no further index and fails. */
MQ_API void mq_parallel_interrupt(const volatile sig_atomic_t *flag);

/* Run spec at every point of design (germ values; the inputs' values are
 * mq_inputs_values of them) on `threads` threads (0: every core): the
 * scenario as a model of the engine (<mavuq/engine.h>, which gives
 * checkpoints, shards, streamed moments and MPI ranks), its samples'
 * streams numbered from spec->first. A nominal run first fixes the output
 * shape and checks the scenario (its failure is an error). Samples are
 * stored by index, so the study is the same for any thread count. A sample
 * whose parameters are refused (a sampled speed <= 0 among them) or whose
 * run fails is marked failed with the reason; the settings, the duration
 * among them, are the same for every sample, so that every sample has the
 * nominal run's output times. progress (may be NULL) is called serially.
 * interrupt (may be NULL) stops the ensemble; finished samples are kept.
 * *status says how it ended. */
MQ_API mq_errcode mq_ensemble_run(const mq_ensemble_spec *spec, const mq_design *design, int threads,
                           mq_progress_fn progress, void *ctx,
                           const volatile sig_atomic_t *interrupt, mq_ensemble_status *status,
                           mq_study **out, mq_error *err);

#ifdef __cplusplus
}
#endif

#endif
