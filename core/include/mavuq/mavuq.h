/*
 * mavuq.h - the public C API of libmavuq: version, errors, the component
 * registry, parameter sets and the closed-loop simulation.
 *
 * Plugin authors include <mavuq/plugin.h> instead; this header is for
 * programs that drive simulations (the mavuq shell, tests, benchmarks),
 * and brings the helpers' headers: <mavuq/mission.h>, <mavuq/multirotor.h>,
 * <mavuq/qp.h>, <mavuq/eigen.h>.
 */
#ifndef MAVUQ_H
#define MAVUQ_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "mavuq/eigen.h"
#include "mavuq/mission.h"
#include "mavuq/multirotor.h"
#include "mavuq/plugin.h"
#include "mavuq/qp.h"

#ifdef __cplusplus
extern "C" {
#endif

#define MQ_VERSION_MAJOR 0
#define MQ_VERSION_MINOR 1
#define MQ_VERSION_PATCH 0
#define MQ_VERSION_STRING "0.1.0"

/* ---- errors ---------------------------------------------------------- */

/* What went wrong, apart from how a simulation ended (see mq_run_status). */
typedef enum {
    MQ_OK = 0,
    MQ_ERR_INVALID,   /* bad argument or parameter value */
    MQ_ERR_NOTFOUND,  /* unknown component, parameter or channel */
    MQ_ERR_PLUGIN,    /* a shared object is not a loadable mavuq plugin */
    MQ_ERR_NOMEM,     /* allocation failed or a request is too large */
    MQ_ERR_MODEL      /* a component refused its parameters */
} mq_errcode;

/* An error code with a human-readable message that names the field at fault,
 * what was expected and what was given. */
typedef struct {
    mq_errcode code;
    char msg[MQ_ERRMSG_SIZE];
} mq_error;

/* Set err (which may be NULL) to code and a printf-style message; returns code. */
MQ_API mq_errcode mq_error_set(mq_error *err, mq_errcode code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
/* x as an error message gives a value: in as few digits as tell it apart
 * (100000001 is not 1e+08, the limit it exceeds), NaN as "nan". */
MQ_API void mq_format_number(double x, char *buf, size_t len);
/* A time t (s) on a grid of step `resolution` (an integration step, the
 * spacing of output times) as messages give it: in the fewest significant
 * digits that stay within resolution / 2 of t, so that two times of the
 * grid never print alike (0.001 and 0.002, 1234.567 and 1234.568; 0.3 for
 * 3 * 0.1), and as mq_format_number does without a resolution (<= 0). */
MQ_API void mq_format_time(double t, double resolution, char *buf, size_t len);
/* MQ_OK when name is a name a user may give (an input, an output, a
 * parameter): 1 to max bytes of valid UTF-8 without control characters;
 * else err, naming what, says which rule it breaks (without echoing it). */
MQ_API mq_errcode mq_name_check(const char *what, const char *name, size_t max, mq_error *err);
/* MQ_OK when text is text a user gives (a description, a failure's
 * reason): at most max bytes of valid UTF-8 whose only control characters
 * are tabs and newlines; else err, naming what, says which rule it breaks. */
MQ_API mq_errcode mq_text_check(const char *what, const char *text, size_t max, mq_error *err);
/* The index of the name among the n names that word most likely
 * misspells (case-insensitive edit distance, a swap of two neighbouring
 * letters one edit), or -1 when none is close enough to be a plausible
 * typo: the "did you mean 'x'?" of every unknown name. */
MQ_API int mq_suggest_name(const char *word, const char *const *names, int n);

/* The 64-bit FNV-1a digest of n bytes, continuing h (start with
 * MQ_DIGEST_START): the one digest of libmavuq, of study files' contents
 * and of models' code in fingerprints. */
#define MQ_DIGEST_START 14695981039346656037ULL
MQ_API uint64_t mq_digest(uint64_t h, const void *bytes, size_t n);

/* ---- registry -------------------------------------------------------- */

/* The set of known components: the built-in ones, then any loaded plugins. */
typedef struct mq_registry mq_registry;

/* A registry holding every built-in component, each checked as a loaded
 * plugin would be; NULL with err set when one fails or memory runs out. */
MQ_API mq_registry *mq_registry_new(mq_error *err);
/* Unload the plugins and free the registry. Components found in it must not
 * be used afterwards. NULL is allowed. */
MQ_API void mq_registry_free(mq_registry *reg);
/* Load the plugin at path (dlopen), check its ABI version and descriptor, and
 * add its component. Returns the component, or NULL with err set. */
MQ_API const mq_component *mq_registry_load(mq_registry *reg, const char *path, mq_error *err);
/* Add a component made at run time (e.g. a model written in Lua) through the
 * same checks as a plugin; origin says where it comes from. The caller keeps
 * c alive as long as the registry. */
MQ_API mq_errcode mq_registry_add(mq_registry *reg, const mq_component *c, const char *origin,
                           mq_error *err);
/* A program's own check of a component about to be registered (after the
 * registry's, which checks identifiers, ops and schemas): MQ_OK, or an
 * error (its message says why) that refuses the component. */
typedef mq_errcode (*mq_registry_check_fn)(void *ctx, const mq_component *c, mq_error *err);
/* Check every component added from now on (loaded or added) with check
 * (NULL: none), before it is registered: a program that reads names of its
 * own beside a component's parameters (the Lua binding: a constructor's
 * preset, a fit's samples) refuses one that takes them. The components
 * already there are the program's to check. */
MQ_API void mq_registry_set_check(mq_registry *reg, mq_registry_check_fn check, void *ctx);
/* Number of components, and the i-th one (0 <= i < count), in load order. */
MQ_API int mq_registry_count(const mq_registry *reg);
MQ_API const mq_component *mq_registry_at(const mq_registry *reg, int i);
/* The file a component was loaded from, or NULL for a built-in one. */
MQ_API const char *mq_registry_origin(const mq_registry *reg, int i);
/* The component of this kind and name, or NULL with err set (with the
 * closest known name as a suggestion). */
MQ_API const mq_component *mq_registry_find(const mq_registry *reg, mq_kind kind,
                                     const char *name, mq_error *err);
/* "plant", "controller", "disturbance", "thrust_controller" (a kind a
 * plugin may bring: the registry holds it as a controller), "surrogate" or
 * "sensor". */
MQ_API const char *mq_kind_name(mq_kind kind);

/* ---- parameter sets -------------------------------------------------- */

/* Values for every parameter of a schema, starting at their defaults. */
typedef struct mq_params mq_params;

/* A parameter set for schema (which must outlive it) holding the defaults;
 * NULL when out of memory. */
MQ_API mq_params *mq_params_new(const mq_schema *schema);
/* An independent copy (an ensemble's workers each get one); NULL when out of
 * memory. */
MQ_API mq_params *mq_params_copy(const mq_params *p);
MQ_API void mq_params_free(mq_params *p);
MQ_API const mq_schema *mq_params_schema(const mq_params *p);
/* What one number of parameter s must be, e.g. "a number in (0, 10000] kg",
 * as error messages and help say it. */
MQ_API void mq_param_expectation(const mq_param *s, char *buf, size_t len);
/* Index of the named parameter, or -1 with err set ("did you mean ...?"). */
MQ_API int mq_params_index(const mq_params *p, const char *name, mq_error *err);
/* Set parameter i to the n numbers in v after checking the count and every
 * value against its spec. On error nothing changes. */
MQ_API mq_errcode mq_params_set(mq_params *p, int i, const double *v, int n, mq_error *err);
/* Set a choice parameter by the name of one of its choices. */
MQ_API mq_errcode mq_params_set_choice(mq_params *p, int i, const char *choice, mq_error *err);
/* Apply a preset of the schema by name (its values, over the current ones). */
MQ_API mq_errcode mq_params_apply_preset(mq_params *p, const char *preset, mq_error *err);
/* The current value of parameter i: pointer and number of doubles. */
MQ_API mq_value mq_params_get(const mq_params *p, int i);
/* The resolved values, indexed like the schema, as a component's create op
 * receives them. Valid until the next change to p. */
MQ_API const mq_value *mq_params_values(const mq_params *p);
/* MQ_OK when every MQ_REQUIRED parameter has been given a value; otherwise
 * an error naming the first missing one. */
MQ_API mq_errcode mq_params_check_complete(const mq_params *p, mq_error *err);

/* ---- components and their instances ------------------------------------ */

/* The host services every instance receives in env->host. */
MQ_API const mq_host *mq_host_services(void);

/* The channels component c records: a plant its states, then its
 * commands; a controller or a sensor its signals; others none. Their number, and the
 * i-th (NULL outside [0, count)). */
MQ_API int mq_component_channel_count(const mq_component *c);
MQ_API const mq_channel *mq_component_channel(const mq_component *c, int i);

/* An instance of component c, as a run makes them: the component's create
 * called through the generic wrappers below, which supply the defaults of
 * the optional ops. */
typedef struct mq_instance mq_instance;

/* An instance of c from its complete parameter set p, made for env (its
 * size and host are filled in; the other fields as the kind needs them),
 * or NULL with err naming the component and why. */
MQ_API mq_instance *mq_instance_new(const mq_component *c, const mq_params *p,
                                    const mq_env *env, mq_error *err);
/* Destroy an instance (NULL is allowed). */
MQ_API void mq_instance_free(mq_instance *in);
/* Plants: the initial state (zeros by default), the derivative, and the
 * vehicle description (0, or -1 when the plant has none). */
MQ_API void mq_plant_initial_state(const mq_instance *in, double *x);
MQ_API void mq_plant_deriv(const mq_instance *in, double t, const double *x, const double *u,
                           const mq_wrench *d, double *dx);
MQ_API int mq_plant_vehicle(const mq_instance *in, mq_vehicle *out);
/* Controllers: commands and signals at (t, x); 0, or non-zero with err. */
MQ_API int mq_controller_update(const mq_instance *in, double t, const double *x, double *u,
                                double *signals, char *err, size_t errlen);
/* Disturbances: out zeroed, then the model's wrench at (t, x); 0, or
 * non-zero with err. */
MQ_API int mq_disturbance_eval(const mq_instance *in, double t, const double *x,
                               mq_wrench *out, char *err, size_t errlen);
/* What disturbance or sensor c does for the parameter set p: MQ_CAP_* (0
 * when it does not say, and for other kinds), and in why (whylen bytes;
 * may be NULL) which parameters make it so ("" when it does not say). */
MQ_API unsigned mq_disturbance_capabilities(const mq_component *c, const mq_params *p, char *why,
                                            size_t whylen);

/* ---- simulation ------------------------------------------------------ */

/* Simulation settings, set by name through mq_sim_schema(): dt (integration
 * step, default 1 ms), duration (simulated time, no default), output_rate
 * (recording rate, default 100 Hz), floor (the run fails when r_z drops
 * below it, default -100 m). */
MQ_API const mq_schema *mq_sim_schema(void);
enum { MQ_SIM_DT, MQ_SIM_DURATION, MQ_SIM_OUTPUT_RATE, MQ_SIM_FLOOR };

/* dx = f(t, x) for a system of n states; ctx is passed through. */
typedef void (*mq_deriv_fn)(void *ctx, double t, const double *x, double *dx);

/* The classic fixed-step fourth-order Runge-Kutta step the simulation
 * takes: advance x (n states) from t to t_end in place, h = t_end - t; the
 * last stage is evaluated at t_end itself, so that a caller stepping
 * through times t_k never has f see a time after one it sees next. work
 * holds 5n doubles. */
MQ_API void mq_rk4_step(mq_deriv_fn f, void *ctx, double t, double t_end, int n, double *x,
                        double *work);

/* How a run ended; an ended run keeps what it recorded until then. */
typedef enum {
    MQ_RUN_COMPLETED = 0,
    MQ_RUN_FAILED,       /* non-finite state or a component reported failure */
    MQ_RUN_INTERRUPTED   /* the interrupt flag was raised */
} mq_run_status;

/* A finished simulation: status, the recorded channels at the output times
 * (plant state, commands, controller signals, then the mission's reference
 * ref_x, ref_y, ref_z when there is one) and the metrics. */
typedef struct mq_run mq_run;

/* The most disturbances one loop sums. */
#define MQ_MAX_DISTURBANCES 8

/* What a run simulates: a plant, a controller, and up to
 * MQ_MAX_DISTURBANCES disturbances (their forces, torques and winds add),
 * each a parameter set of its component, optionally a sensor (the
 * controller sees the state it gives instead of the true one) and a
 * mission (its start point becomes the initial position). */
typedef struct {
    const mq_component *plant;
    const mq_params *plant_params;
    const mq_component *controller;
    const mq_params *controller_params;
    int ndisturbances;                     /* 0 for none */
    const mq_component *disturbance[MQ_MAX_DISTURBANCES];
    const mq_params *disturbance_params[MQ_MAX_DISTURBANCES];
    const mq_mission *mission;             /* may be NULL */
    const mq_params *nominal_plant_params; /* the plant the controller is designed
                                              for; NULL: plant_params */
    uint64_t stream;                       /* the run's random stream (env->stream) */
    int pure;                              /* the run must be a function of its
                                              parameters alone (a sample of a
                                              surrogate fit): a disturbance that
                                              draws its own noise is refused */
    void *context;                         /* handed to every instance as env->context */
    const mq_component *sensor;            /* what the controller sees of the state;
                                              NULL: the true state */
    const mq_params *sensor_params;
} mq_loop;

/* Simulate loop with fixed-step RK4 under settings (from mq_sim_schema), the
 * controller's commands held over each step and the disturbance evaluated at
 * every RK4 stage. interrupt (may be NULL) is polled every step; when it
 * becomes non-zero the run ends with MQ_RUN_INTERRUPTED. On success *out
 * holds the run (whatever its status) and MQ_OK is returned; an error means
 * no run was made (bad settings, a component refused its parameters, or the
 * record would not fit in memory). */
MQ_API mq_errcode mq_sim_run(const mq_loop *loop, const mq_params *settings,
                      const volatile sig_atomic_t *interrupt, mq_run **out,
                      mq_error *err);
/* The index of loop's first disturbance that draws its own random numbers
 * (MQ_CAP_OWN_NOISE), with its reason in why (may be NULL): its sensor's,
 * when it draws them, is MQ_MAX_DISTURBANCES; -1 for none. */
MQ_API int mq_loop_noise_source(const mq_loop *loop, char *why, size_t whylen);
MQ_API void mq_run_free(mq_run *run);
MQ_API mq_run_status mq_run_get_status(const mq_run *run);
/* Why a run did not complete ("" when it did), and the time it stopped. */
MQ_API const char *mq_run_reason(const mq_run *run);
MQ_API double mq_run_end_time(const mq_run *run);
/* The integration step the run was flown with (s): the resolution its
 * times print at (mq_format_time). */
MQ_API double mq_run_step(const mq_run *run);
/* Recorded samples (output times) and channels. */
MQ_API int mq_run_samples(const mq_run *run);
MQ_API int mq_run_channels(const mq_run *run);
MQ_API const char *mq_run_channel_name(const mq_run *run, int c);
/* Channel c: its name, unit and role (NULL outside [0, channels)). */
MQ_API const mq_channel *mq_run_channel(const mq_run *run, int c);
/* Index of the named channel, or -1 with err set ("did you mean ...?"). */
MQ_API int mq_run_channel_index(const mq_run *run, const char *name, mq_error *err);
/* Output time of sample k, and channel c at sample k. */
MQ_API double mq_run_time(const mq_run *run, int k);
MQ_API double mq_run_value(const mq_run *run, int k, int c);
/* Metrics of the run (rmse_x, rmse_y, rmse_z, iadu_phi, iadu_thrust,
 * max_tilt, max_thrust, limited_count, each when the run has channels of
 * the roles it needs; see core/metrics.c): count, name, unit and value of
 * the i-th. */
MQ_API int mq_run_metric_count(const mq_run *run);
MQ_API const char *mq_run_metric_name(const mq_run *run, int i);
MQ_API const char *mq_run_metric_unit(const mq_run *run, int i);
MQ_API double mq_run_metric_value(const mq_run *run, int i);
/* The name of the i-th metric a run may have (from 0, in the order above;
 * NULL past the last). Metrics and channels share one namespace: no
 * channel may take one of these names (the registry refuses a component
 * whose channel does). */
MQ_API const char *mq_metric_name(int i);
/* Flags of the CSV writers. */
/* ---- files written whole or not at all ---------------------------------- */

/* A file being written: f takes the bytes; path is the target (NULL once
 * a is committed or given up). */
typedef struct {
    FILE *f;
    const char *path;
    char *temp;  /* the temporary file beside path, or NULL when path is written in place */
    char *real;  /* path with its symbolic links resolved, when it is one (else NULL) */
} mq_atomic_file;

/* Start writing path (which must outlive a): into a temporary file in its
 * directory, or in place when path exists and is not a regular file (a
 * device or a pipe, opened without blocking: a pipe no process reads is
 * an error at once). A symbolic link is followed, dangling or not: the
 * file it names is replaced or created, in its own directory, and the link
 * stays; a loop of links is an error. The new file gets the permissions of
 * the one it replaces (of a new file under the umask otherwise). From here
 * until a is committed or given up, SIGXFSZ is ignored (a file-size limit
 * is then a write error). An error names path and why. */
MQ_API mq_errcode mq_atomic_open(mq_atomic_file *a, const char *path, mq_error *err);
/* From now on, with discard non-zero, every atomic file this process opens
 * is written to /dev/null and replaces nothing (0, the default: written as
 * above). For a program whose processes would write the same files (the
 * ranks of an MPI job but one); libmavuq never sets it itself. */
MQ_API void mq_atomic_discard(int discard);
/* Flush, sync and close what was written (a->temp, when not NULL, then
 * holds it whole, for another program to read); on failure the temporary
 * file is removed, a is given up and the error says why. */
MQ_API mq_errcode mq_atomic_close(mq_atomic_file *a, mq_error *err);
/* Close a if it is open, then put what was written in place of path
 * (rename); on any failure path is as it was, the temporary file is
 * removed, and the error says why. */
MQ_API mq_errcode mq_atomic_commit(mq_atomic_file *a, mq_error *err);
/* Give up: close a and remove its temporary file; path is untouched. */
MQ_API void mq_atomic_abort(mq_atomic_file *a);

#define MQ_CSV_UNITS 1u  /* the header names each column with its unit: "rx [m]" */

/* Write the record as CSV to path: a header "t,<columns>", then one line
 * per sample. columns (ncolumns names) may be NULL for every channel. */
MQ_API mq_errcode mq_run_write_csv(const mq_run *run, const char *path,
                                   const char *const *columns, int ncolumns, unsigned flags,
                                   mq_error *err);

#ifdef __cplusplus
}
#endif

#endif
