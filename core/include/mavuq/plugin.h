/*
 * plugin.h - everything a mavuq component needs: the ABI version, the
 * component descriptor, parameter schemas, the ops tables of each component
 * kind, the multirotor vehicle description and the mixer.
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
 * Build it as a shared object and load it by path; see mavuq-plugin(3).
 */
#ifndef MAVUQ_PLUGIN_H
#define MAVUQ_PLUGIN_H

#include <stddef.h>

/* Bumped whenever a struct in this header changes layout or meaning. */
#define MQ_ABI_VERSION 1
/* Name of the entry symbol of a plugin shared object. */
#define MQ_PLUGIN_ENTRY "mavuq_plugin"
/* pi, which strict C11 does not define */
#define MQ_PI 3.14159265358979323846
/* Size of the error buffers handed to create() and update(). */
#define MQ_ERRMSG_SIZE 512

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
    unsigned flags;       /* MQ_MIN_OPEN, MQ_MAX_OPEN, MQ_REQUIRED */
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

/* A multirotor's physical description, in SI units, as a plant exposes it to
 * controllers (a controller designs itself on these numbers). */
typedef struct {
    double mass;           /* kg */
    double g;              /* gravitational acceleration, m/s^2 */
    double arm;            /* arm length l, m */
    double J[3];           /* principal inertias Jx, Jy, Jz, kg m^2 */
    double rotor_inertia;  /* I_r, kg m^2 */
    double k_f;            /* thrust coefficient, N/(rad/s)^2 */
    double k_tau;          /* drag-torque coefficient, N m/(rad/s)^2 */
    double tau;            /* rotor time constant, s */
    double k_w;            /* rotor speed gain */
    double w_max;          /* maximum rotor speed command, rad/s */
} mq_vehicle;

/* External force (ground frame, N) and torque (body frame, N m). */
typedef struct {
    double force[3];
    double torque[3];
} mq_wrench;

/* Ops of a plant: a state-space model dx/dt = f(t, x, u, disturbance). */
typedef struct {
    int nx;                         /* state size */
    int nu;                         /* command size */
    const char *const *state_names; /* nx names, recorded as channels */
    const char *const *input_names; /* nu names, recorded as channels */
    /* Required: an instance from resolved parameters, or NULL with err set. */
    void *(*create)(const mq_value *params, char *err, size_t errlen);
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

/* Ops of a controller, called once per integration step of length dt; a
 * controller that runs slower keeps its own schedule. */
typedef struct {
    int nsignals;                    /* extra recorded channels */
    const char *const *signal_names; /* nsignals names */
    /* Required: an instance for a plant of state size nx and command size nu
     * (vehicle is NULL when the plant has none), or NULL with err set. */
    void *(*create)(const mq_value *params, const mq_vehicle *vehicle, int nx,
                    int nu, double dt, char *err, size_t errlen);
    /* Optional: free an instance. */
    void (*destroy)(void *self);
    /* Required: commands u (nu) and signals (nsignals) for time t and state
     * x; held over the step. Returns 0, or non-zero with err set to why the
     * run must stop. */
    int (*update)(void *self, double t, const double *x, double *u,
                  double *signals, char *err, size_t errlen);
} mq_controller_ops;

/* Ops of a disturbance: an external wrench evaluated at every RK4 stage. */
typedef struct {
    /* Required: an instance, or NULL with err set. */
    void *(*create)(const mq_value *params, char *err, size_t errlen);
    /* Optional: free an instance. */
    void (*destroy)(void *self);
    /* Required: the wrench at time t and plant state x. */
    void (*eval)(void *self, double t, const double *x, mq_wrench *out);
} mq_disturbance_ops;

/* The descriptor of a component. */
typedef struct {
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
} mq_component;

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

/* ---- the mixer (seed Eqs. 4-6), "x" configuration -------------------- */

/* Total thrust and torques FT = [F, Tx, Ty, Tz] = Gamma f of rotor thrusts f. */
void mq_mixer_forward(const mq_vehicle *v, const double f[4], double FT[4]);
/* Rotor thrusts f = Gamma^-1 FT (not clamped). */
void mq_mixer_inverse(const mq_vehicle *v, const double FT[4], double f[4]);

#endif
