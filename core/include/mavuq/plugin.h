/*
 * plugin.h - everything a mavuq component needs: the ABI version, the
 * component descriptor, parameter schemas and the ops tables of each
 * component kind.
 *
 * A component is a const descriptor (kind, name, doc, parameter schema, ops)
 * returned by one entry function. The core validates parameters against the
 * schema, so create() receives plain, checked numbers and never parses.
 * Instances are made per simulation and must not share mutable state, so that
 * many of them run in parallel.
 *
 *     static const mq_component my_gust = { MQ_ABI_VERSION, MQ_KIND_DISTURBANCE,
 *         "my_gust", "1.0", "one-line doc", { params, 2, NULL, 0 },
 *         { .disturbance = &ops } };
 *     MQ_PLUGIN(my_gust) { return &my_gust; }
 *
 * Build it as a shared object and load it by path. The helpers a model may
 * use (missions, the multirotor mixer and attitude loop, the QP solver, the
 * symmetric eigensolver) are declared in the headers included here and live
 * in libmavuq.
 *
 * State layout: a plant's first six states are its position r and velocity
 * v in the ground frame (Z up); a mission sets r to its start point, and
 * disturbances may read both.
 */
#ifndef MAVUQ_PLUGIN_H
#define MAVUQ_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#include "mavuq/eigen.h"
#include "mavuq/mission.h"
#include "mavuq/multirotor.h"
#include "mavuq/qp.h"

#define MQ_ABI_VERSION 4
/* Name of the entry symbol of a plugin shared object. */
#define MQ_PLUGIN_ENTRY "mavuq_plugin"
/* pi, which strict C11 does not define */
#define MQ_PI 3.14159265358979323846
/* Size of the error buffers handed to create() and update(). */
#define MQ_ERRMSG_SIZE 512
/* Bumped whenever a struct in plugin.h or the headers it includes changes. */

#if defined(__GNUC__)
#define MQ_EXPORT __attribute__((visibility("default")))
#else
#define MQ_EXPORT
#endif

typedef enum {
    MQ_KIND_PLANT = 0,
    MQ_KIND_CONTROLLER,
    MQ_KIND_DISTURBANCE,
    MQ_KIND_COUNT
} mq_kind;

/* ---- parameter schema ------------------------------------------------ */

typedef enum {
    MQ_NUMBER,   /* one real number */
    MQ_INTEGER,  /* one whole number */
    MQ_VECTOR,   /* exactly `size` numbers */
    MQ_TABLE,    /* any number of rows of `size` numbers (may be empty) */
    MQ_CHOICE    /* one of the names in `choices`; the value is its index */
} mq_param_type;

/* flags of mq_param */
#define MQ_MIN_OPEN 1u  /* the range excludes min */
#define MQ_MAX_OPEN 2u  /* the range excludes max */
#define MQ_REQUIRED 4u  /* no default: the user must give a value */
#define MQ_LEADING 8u   /* VECTOR: from Lua, a shorter table sets the leading
                           elements and the others keep their defaults (for
                           long germ vectors of which a model uses a part) */

/* One parameter: what it is, its default, unit and allowed range. */
typedef struct {
    const char *name;
    mq_param_type type;
    int size;             /* VECTOR: element count; TABLE: columns; else 1 */
    double def;           /* default (of every element of a VECTOR without defs;
                             for a CHOICE, the index of the default choice) */
    const double *defs;   /* VECTOR: per-element defaults, or NULL;
                             TABLE: default rows, ndefs numbers, or NULL */
    int ndefs;            /* TABLE: number of doubles in defs */
    double min, max;      /* range of every number (see flags) */
    unsigned flags;       /* MQ_MIN_OPEN, MQ_MAX_OPEN, MQ_REQUIRED, MQ_LEADING */
    const char *unit;     /* e.g. "kg", "rad/s", "deg"; "" when unitless */
    const char *choices;  /* CHOICE: names separated by '|' */
    const char *doc;      /* one line */
} mq_param;

/* A named set of parameter values applied over the defaults. */
typedef struct {
    const char *param;
    const double *v;
    int n;
} mq_preset_value;

typedef struct {
    const char *name;
    const char *doc;
    const mq_preset_value *values;
    int nvalues;
} mq_preset;

typedef struct {
    const mq_param *params;
    int nparams;
    const mq_preset *presets;  /* may be NULL */
    int npresets;
} mq_schema;

/* The resolved value of one parameter: n numbers (a CHOICE holds its index;
 * a TABLE holds rows * size numbers, row after row). */
typedef struct {
    const double *v;
    int n;
} mq_value;

/* ---- models ---------------------------------------------------------- */

/* The descriptor of a component, defined below. */
typedef struct mq_component mq_component;

/* What the disturbances do to the plant at one instant: an external force
 * (ground frame, N), an external torque (body frame, N m) and the wind, the
 * velocity of the air (ground frame, m/s) from which a plant with
 * aerodynamic terms takes its airspeed v - wind. The core sums them over
 * the scenario's disturbances. */
typedef struct {
    double force[3];
    double torque[3];
    double wind[3];
} mq_wrench;

/* Ops of a plant: a state-space model dx/dt = f(t, x, u, disturbance). */
typedef struct {
    int nx;                         /* state size */
    int nu;                         /* command size */
    const char *const *state_names; /* nx names, recorded as channels */
    const char *const *input_names; /* nu names, recorded as channels */
    /* Required: an instance of component from resolved parameters, or NULL
     * with err set. */
    void *(*create)(const mq_component *component, const mq_value *params, char *err,
                    size_t errlen);
    /* Optional: free an instance. */
    void (*destroy)(void *self);
    /* Optional: the initial state (default: all zeros). */
    void (*initial_state)(void *self, double *x);
    /* Required: the state derivative dx at (t, x) under commands u. */
    void (*deriv)(void *self, double t, const double *x, const double *u,
                  const mq_wrench *d, double *dx);
    /* Optional: the vehicle description, for controllers that need one. */
    void (*vehicle)(void *self, mq_vehicle *out);
} mq_plant_ops;

/* What a controller is made for. */
typedef struct mq_controller_env {
    const mq_vehicle *vehicle;  /* the plant's description, NULL if it has none */
    const mq_vehicle *nominal;  /* the vehicle to design for: in an ensemble the
                                   nominal one (the sampled plant is unknown to
                                   its controller), else the same as vehicle */
    int nx, nu;                 /* the plant's state and command sizes */
    double dt;                  /* integration step, s */
    const mq_mission *mission;  /* the reference to follow, NULL if none */
} mq_controller_env;

/* Ops of a controller, called once per integration step of length dt; a
 * controller that runs slower keeps its own schedule. */
typedef struct {
    int nsignals;                    /* extra recorded channels */
    const char *const *signal_names; /* nsignals names */
    /* Required: an instance of component for env, or NULL with err set. */
    void *(*create)(const mq_component *component, const mq_value *params,
                    const mq_controller_env *env, char *err, size_t errlen);
    /* Optional: free an instance. */
    void (*destroy)(void *self);
    /* Required: commands u (nu) and signals (nsignals) for time t and state
     * x; held over the step. Returns 0, or non-zero with err set to why the
     * run must stop. */
    int (*update)(void *self, double t, const double *x, double *u,
                  double *signals, char *err, size_t errlen);
} mq_controller_ops;

/* What a disturbance is made for. */
typedef struct mq_disturbance_env {
    double dt;        /* integration step, s */
    double duration;  /* simulated time, s: the run covers [0, duration] */
    uint64_t stream;  /* the run's number, for a model that draws its own
                         random numbers (a noise realisation): 0 for a single
                         run; every run of an ensemble has its own */
    int germs_only;   /* 1 when the run is one sample of a surrogate (PCE) fit:
                         the model must then be a function of its parameters
                         alone, so one drawing its own noise refuses */
} mq_disturbance_env;

/* Ops of a disturbance: a wrench and wind evaluated at every RK4 stage, at
 * times that never decrease within a run except across runs. */
typedef struct {
    /* Required: an instance of component for env, or NULL with err set. */
    void *(*create)(const mq_component *component, const mq_value *params,
                    const mq_disturbance_env *env, char *err, size_t errlen);
    /* Optional: free an instance. */
    void (*destroy)(void *self);
    /* Required: the disturbance at time t and plant state x into out, which
     * the core zeroes first (set only what the model produces). Returns 0,
     * or non-zero with err set to why the run must stop. */
    int (*eval)(void *self, double t, const double *x, mq_wrench *out, char *err,
                size_t errlen);
} mq_disturbance_ops;

/* ---- thrust-vector controllers ----------------------------------------
 * A position controller (mpc, pid) computes a thrust vector every period;
 * between its updates, the attitude loop runs at every integration step.
 */

/* Limits on the thrust vector f: tilt from the vertical at most tilt_max,
 * f_z within [f_min, f_max cos(tilt_max)]. */
typedef struct {
    double tilt_max;  /* rad */
    double f_min, f_max;  /* N */
} mq_thrust_limits;

/* Clip f into the cone of the limits: f_z into [f_min, f_max cos(tilt_max)],
 * then the horizontal part to |f_xy| <= tan(tilt_max) f_z. Returns how many
 * of the two limits acted. */
int mq_thrust_clip(const mq_thrust_limits *lim, double f[3]);

/* Recorded signals of thrust-vector controllers, in this order. */
enum {
    MQ_SIG_THRUST,       /* thrust command |f|, N */
    MQ_SIG_PHI,          /* attitude commands, rad */
    MQ_SIG_THETA,
    MQ_SIG_PSI,
    MQ_SIG_FX,           /* thrust vector, N, ground frame */
    MQ_SIG_FY,
    MQ_SIG_FZ,
    MQ_SIG_ACTIVE,       /* limits active at the last update */
    MQ_SIG_LIMITED,      /* updates so far with a limit active */
    MQ_THRUST_SIGNALS
};
extern const char *const mq_thrust_signal_names[MQ_THRUST_SIGNALS];

/* The parameters every thrust-vector controller has, first in its schema:
 * MQ_THRUST_LOOP_PARAMS(default period in s) expands to their specs. */
enum {
    MQ_TL_PERIOD, MQ_TL_PHI_MAX, MQ_TL_F_MAX_RATIO, MQ_TL_F_MIN_RATIO, MQ_TL_YAW,
    MQ_TL_KP_ATTITUDE, MQ_TL_KD_ATTITUDE, MQ_TL_PARAMS
};
extern const double mq_attitude_kp_default[3], mq_attitude_kd_default[3];
#define MQ_THRUST_LOOP_PARAMS(period)                                                          \
    { "period", MQ_NUMBER, 1, period, NULL, 0, 0, 10, MQ_MIN_OPEN, "s", NULL,                  \
      "update period of the position controller (a whole number of integration steps)" },      \
    { "phi_max", MQ_NUMBER, 1, 30, NULL, 0, 0, 90, MQ_MIN_OPEN | MQ_MAX_OPEN, "deg", NULL,     \
      "largest tilt of the thrust vector from the vertical" },                                 \
    { "f_max_ratio", MQ_NUMBER, 1, 0.8, NULL, 0, 0, 1, MQ_MIN_OPEN, "", NULL,                  \
      "f_max as a fraction of the rotors' full thrust 4 k_f w_max^2; f_z <= f_max cos(phi_max)" }, \
    { "f_min_ratio", MQ_NUMBER, 1, 0.1, NULL, 0, 0, 1, MQ_MAX_OPEN, "", NULL,                  \
      "f_min as a fraction of the weight m g; f_z >= f_min" },                                 \
    { "yaw", MQ_NUMBER, 1, 0, NULL, 0, -180, 180, 0, "deg", NULL, "yaw command psi" },         \
    { "kp_attitude", MQ_VECTOR, 3, 0, mq_attitude_kp_default, 0, 0, 1e6, 0, "1/s^2", NULL,     \
      "attitude loop proportional gains (phi, theta, psi)" },                                  \
    { "kd_attitude", MQ_VECTOR, 3, 0, mq_attitude_kd_default, 0, 0, 1e6, 0, "1/s", NULL,       \
      "attitude loop rate gains (phi, theta, psi)" }

/* The inner part every thrust-vector controller shares. */
typedef struct {
    mq_vehicle vehicle;
    mq_thrust_limits limits;
    mq_attitude_gains gains;
    double yaw;        /* rad */
    long period_steps; /* integration steps per update */
    long step;         /* steps taken */
    double f[3], thrust, att[3];
    int active;
    long limited;
} mq_thrust_loop;

/* Start a loop for env from the parameters p[0 .. MQ_TL_PARAMS) of the
 * controller; the first thrust vector is hover. Returns 0, or -1 with err
 * saying why: the plant is not a multirotor, there is no mission, period is
 * not a whole number of steps, f_min >= f_max cos(phi_max), or hover is
 * outside the limits (naming the parameter at fault). */
int mq_thrust_loop_init(mq_thrust_loop *tl, const mq_controller_env *env, const mq_value *p,
                        char *err, size_t errlen);
/* True when the position controller is due to update at this step. */
int mq_thrust_loop_due(const mq_thrust_loop *tl);
/* Take a new thrust vector; active is how many limits bind on it. */
void mq_thrust_loop_set(mq_thrust_loop *tl, const double f[3], int active);
/* At every step: rotor-speed commands u for state x, the signals, and the
 * step count advanced. */
void mq_thrust_loop_step(mq_thrust_loop *tl, const double *x, double *u, double *signals);


/* The descriptor of a component. */
struct mq_component {
    int abi_version;   /* MQ_ABI_VERSION when the component was built */
    mq_kind kind;
    const char *name;  /* a Lua identifier, unique within its kind */
    const char *version;
    const char *doc;   /* one line */
    mq_schema schema;
    union {
        const mq_plant_ops *plant;
        const mq_controller_ops *controller;
        const mq_disturbance_ops *disturbance;
    } ops;
    const void *data;  /* for components made at run time (their create reads
                          it from the descriptor); NULL in plugins */
};

/* The entry function of a component: MQ_PLUGIN(id) { return &descriptor; }.
 * In a plugin it is the exported symbol MQ_PLUGIN_ENTRY; the built-in
 * components are compiled with MQ_BUILTIN and get distinct names. */
#ifdef MQ_BUILTIN
#define MQ_PLUGIN(id) const mq_component *mq_builtin_##id(void)
#else
#define MQ_PLUGIN(id) \
    MQ_EXPORT const mq_component *mavuq_plugin(void); \
    MQ_EXPORT const mq_component *mavuq_plugin(void)
#endif

#endif
