/*
 * mavuq.h - the public C API of libmavuq: version, errors, the component
 * registry, parameter sets and the closed-loop simulation.
 *
 * Plugin authors include <mavuq/plugin.h> instead; this header is for
 * programs that drive simulations (the mavuq shell, tests, benchmarks).
 */
#ifndef MAVUQ_H
#define MAVUQ_H

#include <signal.h>
#include <stddef.h>

#include "mavuq/plugin.h"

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
mq_errcode mq_error_set(mq_error *err, mq_errcode code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* ---- registry -------------------------------------------------------- */

/* The set of known components: the built-in ones, then any loaded plugins. */
typedef struct mq_registry mq_registry;

/* A registry holding every built-in component, each checked as a loaded
 * plugin would be; NULL with err set when one fails or memory runs out. */
mq_registry *mq_registry_new(mq_error *err);
/* Unload the plugins and free the registry. Components found in it must not
 * be used afterwards. NULL is allowed. */
void mq_registry_free(mq_registry *reg);
/* Load the plugin at path (dlopen), check its ABI version and descriptor, and
 * add its component. Returns the component, or NULL with err set. */
const mq_component *mq_registry_load(mq_registry *reg, const char *path, mq_error *err);
/* Add a component made at run time (e.g. a model written in Lua) through the
 * same checks as a plugin; origin says where it comes from. The caller keeps
 * c alive as long as the registry. */
mq_errcode mq_registry_add(mq_registry *reg, const mq_component *c, const char *origin,
                           mq_error *err);
/* Number of components, and the i-th one (0 <= i < count), in load order. */
int mq_registry_count(const mq_registry *reg);
const mq_component *mq_registry_at(const mq_registry *reg, int i);
/* The file a component was loaded from, or NULL for a built-in one. */
const char *mq_registry_origin(const mq_registry *reg, int i);
/* The component of this kind and name, or NULL with err set (with the
 * closest known name as a suggestion). */
const mq_component *mq_registry_find(const mq_registry *reg, mq_kind kind,
                                     const char *name, mq_error *err);
/* "plant", "controller" or "disturbance". */
const char *mq_kind_name(mq_kind kind);

/* ---- parameter sets -------------------------------------------------- */

/* Values for every parameter of a schema, starting at their defaults. */
typedef struct mq_params mq_params;

/* A parameter set for schema (which must outlive it) holding the defaults;
 * NULL when out of memory. */
mq_params *mq_params_new(const mq_schema *schema);
/* An independent copy (an ensemble's workers each get one); NULL when out of
 * memory. */
mq_params *mq_params_copy(const mq_params *p);
void mq_params_free(mq_params *p);
const mq_schema *mq_params_schema(const mq_params *p);
/* What one number of parameter s must be, e.g. "a number in (0, 10000] kg",
 * as error messages and help say it. */
void mq_param_expectation(const mq_param *s, char *buf, size_t len);
/* Index of the named parameter, or -1 with err set ("did you mean ...?"). */
int mq_params_index(const mq_params *p, const char *name, mq_error *err);
/* Set parameter i to the n numbers in v after checking the count and every
 * value against its spec. On error nothing changes. */
mq_errcode mq_params_set(mq_params *p, int i, const double *v, int n, mq_error *err);
/* Set a choice parameter by the name of one of its choices. */
mq_errcode mq_params_set_choice(mq_params *p, int i, const char *choice, mq_error *err);
/* Apply a preset of the schema by name (its values, over the current ones). */
mq_errcode mq_params_apply_preset(mq_params *p, const char *preset, mq_error *err);
/* The current value of parameter i: pointer and number of doubles. */
mq_value mq_params_get(const mq_params *p, int i);
/* The resolved values, indexed like the schema, as a component's create op
 * receives them. Valid until the next change to p. */
const mq_value *mq_params_values(const mq_params *p);
/* MQ_OK when every MQ_REQUIRED parameter has been given a value; otherwise
 * an error naming the first missing one. */
mq_errcode mq_params_check_complete(const mq_params *p, mq_error *err);

/* ---- simulation ------------------------------------------------------ */

/* Simulation settings, set by name through mq_sim_schema(): dt (integration
 * step, default 1 ms), duration (simulated time, no default), output_rate
 * (recording rate, default 100 Hz), floor (the run fails when r_z drops
 * below it, default -100 m). */
const mq_schema *mq_sim_schema(void);
enum { MQ_SIM_DT, MQ_SIM_DURATION, MQ_SIM_OUTPUT_RATE, MQ_SIM_FLOOR };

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
 * each a parameter set of its component, and optionally a mission (its
 * start point becomes the initial position). */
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
    uint64_t stream;                       /* the run's number, handed to the
                                              disturbances (mq_disturbance_env) */
    int germs_only;                        /* the run is a sample of a surrogate fit */
} mq_loop;

/* Simulate loop with fixed-step RK4 under settings (from mq_sim_schema), the
 * controller's commands held over each step and the disturbance evaluated at
 * every RK4 stage. interrupt (may be NULL) is polled every step; when it
 * becomes non-zero the run ends with MQ_RUN_INTERRUPTED. On success *out
 * holds the run (whatever its status) and MQ_OK is returned; an error means
 * no run was made (bad settings, a component refused its parameters, or the
 * record would not fit in memory). */
mq_errcode mq_sim_run(const mq_loop *loop, const mq_params *settings,
                      const volatile sig_atomic_t *interrupt, mq_run **out,
                      mq_error *err);
void mq_run_free(mq_run *run);
mq_run_status mq_run_get_status(const mq_run *run);
/* Why a run did not complete ("" when it did), and the time it stopped. */
const char *mq_run_reason(const mq_run *run);
double mq_run_end_time(const mq_run *run);
/* Recorded samples (output times) and channels. */
int mq_run_samples(const mq_run *run);
int mq_run_channels(const mq_run *run);
const char *mq_run_channel_name(const mq_run *run, int c);
/* Index of the named channel, or -1 with err set ("did you mean ...?"). */
int mq_run_channel_index(const mq_run *run, const char *name, mq_error *err);
/* Output time of sample k, and channel c at sample k. */
double mq_run_time(const mq_run *run, int k);
double mq_run_value(const mq_run *run, int k, int c);
/* Metrics of the run (rmse_x, rmse_y, rmse_z, iadu_phi, iadu_thrust,
 * max_tilt, max_thrust, limited_updates, each when the run has the channels
 * it needs; see core/metrics.c): count, name, unit and value of the i-th. */
int mq_run_metric_count(const mq_run *run);
const char *mq_run_metric_name(const mq_run *run, int i);
const char *mq_run_metric_unit(const mq_run *run, int i);
double mq_run_metric_value(const mq_run *run, int i);
/* Write the record as CSV to path: a header "t,<columns>", then one line
 * per sample. columns (ncolumns names) may be NULL for every channel. */
mq_errcode mq_run_write_csv(const mq_run *run, const char *path, const char *const *columns,
                            int ncolumns, mq_error *err);

#endif
