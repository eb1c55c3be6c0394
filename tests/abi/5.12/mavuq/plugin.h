/*
 * plugin.h - everything a mavuq component needs, and nothing else: the ABI
 * version, the component descriptor, parameter schemas, recorded channels,
 * the environment a run hands an instance, the table of host services, and
 * the ops tables of each kind of component.
 *
 * A component is a const descriptor (kind, name, doc, parameter schema,
 * ops) returned by one entry function. The core validates parameters
 * against the schema, so create() receives plain, checked numbers and
 * never parses. Instances are made per run and must not share mutable
 * state, so that many of them run in parallel.
 *
 *     static const mq_disturbance_ops ops = { .size = sizeof ops,
 *         .create = create, .destroy = destroy, .eval = eval };
 *     static const mq_component my_gust = { MQ_ABI_MAJOR, MQ_ABI_MINOR,
 *         MQ_KIND_DISTURBANCE, "my_gust", "1.0", "one-line doc",
 *         { params, 2, NULL, 0 }, { .disturbance = &ops }, NULL };
 *     MQ_PLUGIN(my_gust) { return &my_gust; }
 *
 * A plugin needs this header alone and links nothing of libmavuq: what it
 * would call (missions, the QP solver, the eigensolver, the multirotor
 * helpers, random numbers, parallel loops, error messages) comes through
 * the host services table, env->host, handed to every create.
 *
 * Versions. The descriptor records MQ_ABI_MAJOR and MQ_ABI_MINOR of the
 * header it was built with; the loader takes a plugin of its own major
 * and a minor not above its own. A minor only appends: an optional op at
 * the end of an ops table, a field at the end of mq_env, of a service
 * table or of the descriptor, a new kind, a parameter type, a flag or a
 * channel role. Every ops table starts with its size (.size = sizeof ops),
 * and every struct the host hands a plugin starts with its size too, so
 * each side reads only what the other has (MQ_HAS). Anything else - a
 * change to a field, an op's signature or the meaning of a value, and any
 * change to a struct that does not start with its size (mq_param,
 * mq_preset, mq_schema, mq_value, mq_channel: arrays or embedded;
 * mq_wrench, mq_vehicle, mq_attitude_gains, mq_thrust_limits,
 * mq_qp_settings: embedded in instances or passed by value) - is a new
 * major, with one exception: mq_vehicle grew at its end in minor 11 (the
 * host zeroes it before a plant fills it in, and a plugin of an earlier
 * minor copies and reads a prefix). mavuq-plugin(3) has the rules.
 */
#ifndef MAVUQ_PLUGIN_H
#define MAVUQ_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define MQ_ABI_MAJOR 5
#define MQ_ABI_MINOR 12
/* Name of the entry symbol of a plugin shared object. */
#define MQ_PLUGIN_ENTRY "mavuq_plugin"
/* pi, which strict C11 does not define */
#define MQ_PI 3.14159265358979323846
/* Size of the error buffers handed to the ops. */
#define MQ_ERRMSG_SIZE 512

#if defined(__GNUC__)
#define MQ_EXPORT __attribute__((visibility("default")))
#else
#define MQ_EXPORT
#endif
/* Marks the functions libmavuq exports to programs (it is built with
 * hidden visibility: nothing else is exported). */
#define MQ_API MQ_EXPORT

/* True when the size-prefixed struct *ptr of type `type` holds `member`:
 * what a plugin checks before it uses a field or op of a later minor, and
 * the host before it calls an optional op. */
#define MQ_HAS(type, ptr, member) \
    ((ptr)->size >= offsetof(type, member) + sizeof(((const type *)0)->member))
/* The op `member` of the size-prefixed ops table *ops of type `type`, or
 * NULL when the table is too short to hold it (built before it existed). */
#define MQ_OPTIONAL(type, ops, member) (MQ_HAS(type, ops, member) ? (ops)->member : NULL)

typedef enum {
    MQ_KIND_PLANT = 0,
    MQ_KIND_CONTROLLER,
    MQ_KIND_DISTURBANCE,
    MQ_KIND_THRUST_CONTROLLER, /* a controller of the thrust vector: the host wraps it in
                                  the shared attitude loop and registers a controller */
    MQ_KIND_SURROGATE,         /* minor 1: a surrogate method fitted to an ensemble */
    MQ_KIND_SENSOR,            /* minor 11: what the controller sees of the state */
    MQ_KIND_COUNT              /* the host's number of kinds */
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
                           elements and the others keep their defaults */
#define MQ_GERMS 16u    /* NUMBER or VECTOR: standard-normal germs, the
                           coordinates of a model driven by finitely many
                           standard variables (see MQ_CAP_GERMS): a random
                           input bound to one must be uq.normal(0, 1) */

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
    unsigned flags;       /* MQ_MIN_OPEN, MQ_MAX_OPEN, MQ_REQUIRED, MQ_LEADING, MQ_GERMS */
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

/* ---- recorded channels ------------------------------------------------ */

/* What a channel is, so that metrics, plots and help find and label it by
 * meaning rather than by name. An axis says which: x, y, z (0, 1, 2) of a
 * vector in the ground frame, roll, pitch, yaw of an attitude, or the
 * number of a rotor. */
typedef enum {
    MQ_ROLE_NONE = 0,
    MQ_ROLE_POSITION,         /* r, ground frame, Z up, m */
    MQ_ROLE_VELOCITY,         /* v, ground frame, m/s */
    MQ_ROLE_ATTITUDE,         /* Euler angles, rad */
    MQ_ROLE_BODY_RATE,        /* body angular velocity, rad/s */
    MQ_ROLE_ROTOR_SPEED,      /* rad/s */
    MQ_ROLE_ROTOR_COMMAND,    /* rad/s */
    MQ_ROLE_THRUST_COMMAND,   /* the total thrust command, N */
    MQ_ROLE_ATTITUDE_COMMAND, /* rad */
    MQ_ROLE_THRUST_VECTOR,    /* the commanded thrust vector, ground frame, N */
    MQ_ROLE_ACTIVE_LIMITS,    /* limits binding at the last update */
    MQ_ROLE_LIMITED_UPDATES,  /* updates so far with a limit binding */
    MQ_ROLE_REFERENCE,        /* the mission's reference position (the host's) */
    MQ_ROLE_FORCE,            /* the disturbances' force, ground frame (the host's) */
    MQ_ROLE_TORQUE,           /* the disturbances' torque, body frame (the host's) */
    MQ_ROLE_WIND,             /* the disturbances' wind, ground frame (the host's) */
    /* minor 10: a minimum-snap mission's reference derivatives (the host's;
     * plugins' channels take the roles above) */
    MQ_ROLE_REFERENCE_VELOCITY,     /* m/s */
    MQ_ROLE_REFERENCE_ACCELERATION, /* m/s^2 */
    MQ_ROLE_REFERENCE_JERK,         /* m/s^3 */
    MQ_ROLE_REFERENCE_SNAP,         /* m/s^4 */
    /* minor 11: a mission's heading reference and its rate (the host's) */
    MQ_ROLE_REFERENCE_HEADING,      /* rad */
    MQ_ROLE_REFERENCE_HEADING_RATE  /* rad/s */
} mq_role;

/* A recorded channel: its name (an identifier), unit ("" for none) and
 * what it is. */
typedef struct {
    const char *name;
    const char *unit;
    mq_role role;
    int axis;
} mq_channel;

/* ---- types the ops share --------------------------------------------- */

/* The descriptor of a component, defined below. */
typedef struct mq_component mq_component;
/* A waypoint mission (env->mission): query it through the host services. */
typedef struct mq_mission mq_mission;
/* A dense QP solver made through the host services. */
typedef struct mq_qp mq_qp;
/* A vehicle's wrench allocation (host service allocation_new). */
typedef struct mq_allocation mq_allocation;
/* The host services, below. */
typedef struct mq_host mq_host;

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

/* Batches (minor 12). An ensemble may integrate several samples of one
 * loop together, MQ_BATCH lanes at a time: a plant or a disturbance that
 * offers the batched ops gets the lanes' values as structures of arrays,
 * value i of lane l at [i * MQ_BATCH + l] (lanes the batch does not fill
 * hold values it may compute on and ignore). What a batched op gives a
 * lane is what its one-sample op gives that lane's instance, bit for bit:
 * the same operations in the same order. */
#define MQ_BATCH 4

/* The wrenches of a batch's lanes, each member's lane l at [.][l]. */
typedef struct {
    double force[3][MQ_BATCH];
    double torque[3][MQ_BATCH];
    double wind[3][MQ_BATCH];
} mq_wrench_batch;

/* Offsets in a multirotor's state: position, velocity (ground frame), Euler
 * 1-2-3 angles, body rates, then the rotor speeds. */
enum { MQ_X_R = 0, MQ_X_V = 3, MQ_X_ALPHA = 6, MQ_X_OMEGA = 9, MQ_X_ROTORS = 12 };

/* The largest number of rotors a vehicle describes. */
#define MQ_ROTORS_MAX 8

/* One rotor (minor 11): where it is, where it pushes and how it turns. Its
 * thrust is f = k_f w^2 along axis; its reaction torque on the body is
 * -spin k_tau w^2 along axis (spin +1: the rotor turns counterclockwise
 * about axis), beside the moment position x f axis of its thrust. */
typedef struct {
    double position[3];  /* hub, body frame (X forward, Y left, Z up), m */
    double axis[3];      /* unit thrust direction, body frame */
    int spin;            /* +1 or -1 */
    double k_f;          /* thrust coefficient, N/(rad/s)^2 */
    double k_tau;        /* drag-torque coefficient, N m/(rad/s)^2 */
    double tau;          /* time constant, s */
    double w_max;        /* largest speed command, rad/s */
} mq_rotor;

/* A multirotor's physical description, in SI units, as a plant exposes it to
 * controllers (a controller designs itself on these numbers). nrotors == 0
 * (a plant built before minor 11) means the seed's "x" quadrotor of the
 * fields before it; the host fills its rotors in before a controller sees
 * it, so a controller always finds nrotors >= 1. */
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
    /* minor 11: the rotors, commanded in this order (k_w above applies to
     * all) */
    int nrotors;
    mq_rotor rotor[MQ_ROTORS_MAX];
} mq_vehicle;

/* Gains of the attitude loop: T = Omega x (J Omega) + J (kp (att_cmd - alpha)
 * - kd Omega), element-wise; kp in 1/s^2, kd in 1/s. */
typedef struct {
    double kp[3], kd[3];
} mq_attitude_gains;

/* Limits on a thrust vector f: tilt from the vertical at most tilt_max,
 * f_z within [f_min, f_max cos(tilt_max)]. */
typedef struct {
    double tilt_max;      /* rad */
    double f_min, f_max;  /* N */
} mq_thrust_limits;

/* How a QP solve ended; errors (bad sizes, H not positive definite) are
 * reported by qp_new instead. */
typedef enum {
    MQ_QP_SOLVED = 0,
    MQ_QP_INFEASIBLE,     /* no x satisfies Cx <= d */
    MQ_QP_ITERATION_LIMIT /* max_iterations reached; x is the last iterate */
} mq_qp_status;

/* Settings of the QP solver, with their defaults from qp_settings_default. */
typedef struct {
    int max_iterations;  /* active-set changes per solve; default 10 (n + m) */
    double tolerance;    /* a constraint counts as violated when Cx - d exceeds
                            tolerance * |row| * (1 + |x|inf); default 1e-12 */
    int warm_start;      /* start from the previous active set; default 1 */
} mq_qp_settings;

/* The standard variable a random input is written in, and the family of
 * orthonormal polynomials of its measure (minor 1). From minor 4 a germ
 * may also be MQ_GERM_FAMILY or above: a distribution of the host with its
 * own polynomials (Jacobi, Laguerre, or built from its measure), its germ
 * the standardized variable (x - mean) / std. Such germs go wherever a
 * germ goes (poly, basis_new, basis_new_limited); germ_quantile and germ_cdf
 * sample and rank them, and germ_continuous (minor 6) says whether the CDF
 * maps one to a uniform variable. */
typedef enum {
    MQ_GERM_NORMAL = 0,  /* standard normal; orthonormal Hermite He_n / sqrt(n!) */
    MQ_GERM_UNIFORM,     /* uniform on [-1, 1]; orthonormal Legendre sqrt(2n+1) P_n */
    MQ_GERM_FAMILY       /* minor 4: the first germ value of the host's families */
} mq_germ;

/* The stochastic space of an ensemble: its random inputs, their
 * distributions and germs (minor 1). Query it through the host services. */
typedef struct mq_space mq_space;
/* An orthonormal polynomial basis and a polynomial chaos expansion on it,
 * made through the host services (minor 1). */
typedef struct mq_basis mq_basis;
typedef struct mq_pce mq_pce;

/* How sparse regression chooses terms from a candidate basis (minor 2). */
typedef enum {
    MQ_SELECT_LARS = 0,  /* least angle regression, every step refitted by least squares */
    MQ_SELECT_OMP,       /* orthogonal matching pursuit */
    MQ_SELECT_ALL        /* every candidate, in order: ordinary least squares */
} mq_selector;
/* A candidate basis's design matrix ready for sparse selections (minor 2). */
typedef struct mq_sparse mq_sparse;
/* What a sparse selection may do beyond keeping the step of the smallest
 * corrected leave-one-out error (minor 7), for cross-validation along its
 * path: every field zero asks nothing. */
typedef struct {
    int keep;             /* K >= 1: keep the step of K terms (the path's last when it
                             ends sooner), the path going on to K whatever its error */
    int nheld;            /* samples held out of the design, predicted at every step */
    const double *held;   /* nheld x P: their rows of the design matrix, column-major */
    int room;             /* steps of held_pred */
    double *held_pred;    /* nheld x room: column k the predictions of the step of k + 1
                             terms; the columns past the path's last step repeat it */
} mq_path_request;

/* What a run hands every instance it makes. Fields a kind has no use for
 * are zero (a plant is made before there is a vehicle). */
typedef struct {
    size_t size;                /* sizeof(mq_env) of the host */
    const mq_host *host;        /* the host's services */
    double dt;                  /* integration step, s */
    double duration;            /* the run covers [0, duration], s */
    uint64_t stream;            /* the run's random stream: 0 for a single run, its own
                                   for every run of an ensemble (see random_units) */
    const mq_mission *mission;  /* the reference to follow, NULL if none; outlives the run */
    const mq_vehicle *vehicle;  /* controllers: the plant's description, NULL if none */
    const mq_vehicle *nominal;  /* controllers: the vehicle to design for: in an ensemble
                                   the nominal one (the sampled plant is unknown to its
                                   controller), else the same as vehicle */
    int nx, nu;                 /* controllers: the plant's state and command sizes */
    void *context;              /* what the program running the loop hands the components
                                   it makes at run time (models written in Lua); NULL for
                                   plugins */
} mq_env;

/* ---- host services ------------------------------------------------------
 * Every pointer is set. A plugin built against a lower minor sees a prefix
 * of the table; one that uses a later member checks MQ_HAS(mq_host, host,
 * member) first.
 */
struct mq_host {
    size_t size;                /* sizeof(mq_host) of the host */
    int abi_major, abi_minor;   /* the host's ABI */

    /* Format a message into err (errlen bytes, always terminated) and
     * return -1: `return host->error(err, errlen, "period: expected ...,
     * got %g", p);` */
    int (*error)(char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
        __attribute__((format(printf, 3, 4)))
#endif
        ;

    /* Two independent uniform numbers in (0, 1), a pure function of
     * (seed, stream, key, index): a counter-based generator, the same on
     * any thread and in any order of calls. A model that draws its own
     * noise passes its seed parameter, env->stream, a key of its own (an
     * axis, say) and the draw's index. */
    void (*random_units)(uint64_t seed, uint64_t stream, uint64_t key, uint64_t index,
                         double u[2]);

    /* The mission: reference position r and velocity v at time t (v is
     * zero before t = 0 and after the end), its points and speed. */
    void (*mission_reference)(const mq_mission *m, double t, double r[3], double v[3]);
    int (*mission_points)(const mq_mission *m);
    const double *(*mission_point)(const mq_mission *m, int i);
    double (*mission_speed)(const mq_mission *m);
    double (*mission_length)(const mq_mission *m);

    /* The dense QP solver: min 1/2 x'Hx + g'x subject to Cx <= d, H
     * positive definite, solved exactly by Goldfarb and Idnani's dual active
     * set, warm-started across problems that share H and C. qp_new copies H
     * (n x n) and C (m x n), row-major; NULL with errmsg when H is not
     * positive definite, the sizes are bad or memory runs out; settings may
     * be NULL. qp_solve gives x (n) and, unless NULL, the multipliers
     * lambda (m). */
    mq_qp_settings (*qp_settings_default)(int n, int m);
    mq_qp *(*qp_new)(int n, int m, const double *H, const double *C,
                     const mq_qp_settings *settings, char *errmsg, int errlen);
    void (*qp_free)(mq_qp *qp);
    mq_qp_status (*qp_solve)(mq_qp *qp, const double *g, const double *d, double *x,
                             double *lambda);
    void (*qp_reset)(mq_qp *qp);
    int (*qp_iterations)(const mq_qp *qp);
    int (*qp_active_count)(const mq_qp *qp);

    /* The k largest eigenvalues of the symmetric n x n matrix a (row-major;
     * its lower triangle is read and a is overwritten), decreasing, into
     * values, and their orthonormal eigenvectors as the rows of vectors
     * (k x n): LAPACK's dsyevr. 0, or -1 with msg set. */
    int (*eigen_largest)(int n, double *a, int k, double *values, double *vectors, char *msg,
                         size_t len);

    /* The "x" quadrotor's mixer: total thrust and torques FT = Gamma f of
     * rotor thrusts f, and f = Gamma^-1 FT (not clamped); for the x
     * quadrotor only (any number of rotors: rotor_wrench and allocate). */
    void (*mixer_forward)(const mq_vehicle *v, const double f[4], double FT[4]);
    void (*mixer_inverse)(const mq_vehicle *v, const double FT[4], double f[4]);
    /* A thrust vector f (ground frame, N) to the thrust command |f| and the
     * attitude command: theta = asin(f_x/|f|), phi = atan2(-f_y, f_z),
     * psi = yaw (rad). */
    void (*thrust_to_attitude)(const double f[3], double yaw, double *thrust, double att[3]);
    /* Rotor speed commands that realise a thrust and attitude command at
     * state x (multirotor layout): the attitude loop, the inverse mixer,
     * each rotor thrust clamped to [0, k_f w_max^2]; for the x quadrotor
     * only (any number of rotors: attitude_control_rotors). */
    void (*attitude_control)(const mq_vehicle *v, const mq_attitude_gains *k, const double *x,
                             double thrust, const double att_cmd[3], double wbar[4]);
    /* Clip f into the limits: f_z into [f_min, f_max cos(tilt_max)], then
     * the horizontal part to |f_xy| <= tan(tilt_max) f_z. Returns how many
     * of the two limits acted. */
    int (*thrust_clip)(const mq_thrust_limits *lim, double f[3]);

    /* ---- minor 1: stochastic spaces and polynomial chaos ---------------- */

    /* Input k of a space: its germ, its physical value at germ value xi
     * (for an input in a Gaussian copula, at normal score xi: the point's
     * values come from space_values), and its name. */
    mq_germ (*space_germ)(const mq_space *s, int k);
    double (*space_value)(const mq_space *s, int k, double xi);
    const char *(*space_name)(const mq_space *s, int k);
    /* The orthonormal polynomial of degree n of germ g at x. */
    double (*poly)(mq_germ g, int n, double x);
    /* The basis of products of orthonormal polynomials in d germs whose
     * degree vectors alpha satisfy (sum_k alpha_k^q)^(1/q) <= order (q = 1:
     * total degree), term 0 the constant, ordered by total degree, then
     * lexicographically descending; NULL with err on bad arguments or more
     * than 200000 terms. Its size, the d degrees of term j, and every term
     * at a point xi (d values) into psi. */
    mq_basis *(*basis_new)(const mq_germ *germs, int d, int order, double q, char *err,
                           size_t errlen);
    void (*basis_free)(mq_basis *b);
    int (*basis_size)(const mq_basis *b);
    const int *(*basis_term)(const mq_basis *b, int j);
    void (*basis_eval)(const mq_basis *b, const double *xi, double *psi);
    /* PCE of nout outputs on b (which outlives it): by least squares on n
     * samples xi (n x d, row-major), Y column-major n x nout, one QR for
     * every output, *cond its condition number; or by projection with
     * quadrature weights w (n). NULL with err. */
    mq_pce *(*pce_regression)(const mq_basis *b, int n, const double *xi, int nout,
                              const double *Y, double *cond, char *err, size_t errlen);
    mq_pce *(*pce_projection)(const mq_basis *b, int n, const double *xi, const double *w,
                              int nout, const double *Y, char *err, size_t errlen);
    /* An expansion on b with the given coefficients (P per output, output
     * after output) and leave-one-out errors (NULL: none), as saved. */
    mq_pce *(*pce_from_coefficients)(const mq_basis *b, int nout, const double *coef,
                                     const double *loo, char *err, size_t errlen);
    void (*pce_free)(mq_pce *p);
    /* Output k of an expansion: its coefficients (basis order), mean c_0,
     * variance sum_{j>0} c_j^2, first and total Sobol indices (d each),
     * leave-one-out error relative to the variance (NAN for projection),
     * and its value at xi. */
    const double *(*pce_coefficients)(const mq_pce *p, int k);
    double (*pce_mean)(const mq_pce *p, int k);
    double (*pce_variance)(const mq_pce *p, int k);
    void (*pce_sobol)(const mq_pce *p, int k, double *first, double *total);
    double (*pce_loo)(const mq_pce *p, int k);
    double (*pce_eval)(const mq_pce *p, int k, const double *xi);

    /* ---- minor 2: sparse regression and compression --------------------- */

    /* basis_new with at most `interaction` germs of nonzero degree in a
     * term (0: no limit). */
    mq_basis *(*basis_new_limited)(const mq_germ *germs, int d, int order, double q,
                                   int interaction, char *err, size_t errlen);
    /* The n x P design matrix A (column-major, column 0 the constant 1) of
     * a candidate basis, copied and prepared for selections, which may run
     * on many threads at once; NULL with err. */
    mq_sparse *(*sparse_new)(int n, int P, const double *A, char *err, size_t errlen);
    void (*sparse_free)(mq_sparse *s);
    /* Choose terms for y (n values) among the ncand candidate columns cand
     * (in [1, P); NULL: 1 .. ncand; a step costs O(n c), c the largest
     * candidate column), the constant always in, by selector `how`:
     * each step of its path fitted by least squares, the step of the
     * smallest corrected leave-one-out error kept (MQ_SELECT_ALL: every
     * candidate). Its columns into terms and their coefficients into coef
     * (room for P each), the leave-one-out residuals, scaled so that their
     * mean square over the variance of y is the error, into residuals
     * (room for n, or NULL), the corrected error into *loo. Returns the
     * number of terms, or -1 with err. */
    int (*sparse_select)(const mq_sparse *s, mq_selector how, int ncand, const int *cand,
                         const double *y, int *terms, double *coef, double *residuals,
                         double *loo, char *err, size_t errlen);
    /* The thin SVD a = U diag(s) V' of the m x n matrix a (column-major,
     * overwritten), r = min(m, n): s (r, decreasing), U (m x r), V' (r x
     * n), column-major. 0, or -1 with msg set. */
    int (*svd)(int m, int n, double *a, double *s, double *u, double *vt, char *msg,
               size_t len);

    /* ---- minor 3: dense products ----------------------------------------- */

    /* c = a b with a m x k, b k x n and c m x n, all column-major, by the
     * host's BLAS: what evaluating a surrogate at many points for many
     * outputs at once comes to. */
    void (*matmul)(int m, int n, int k, const double *a, const double *b, double *c);

    /* ---- minor 4: germ families and dependent inputs -------------------- */

    /* The value of germ g whose CDF is u in (0, 1), and g's CDF at xi: for
     * every germ, the families included. */
    double (*germ_quantile)(mq_germ g, double u);
    double (*germ_cdf)(mq_germ g, double xi);
    /* Every input's physical value at the germ point xi (d values) into x
     * (d values). */
    void (*space_values)(const mq_space *s, const double *xi, double *x);

    /* ---- minor 5: parallel loops ------------------------------------------ */

    /* body(ctx, i, err, errlen) for every i in [0, n), on the host's worker
     * threads (the caller's among them), several at once and in any order,
     * returning when every body has: the results are the same on any
     * number of threads when body i writes only what is i's own. Indices
     * are handed out in increasing order; a body that returns non-zero,
     * its reason in err (errlen bytes), stops the handing, and so does an
     * interrupt of the host (Ctrl-C in the shell); the bodies under way
     * end. 0 when every body ran and returned 0; else -1 with err holding
     * the reason of the least i that failed (every index below it ran, as
     * in a serial loop) or saying that the loop was interrupted. A loop
     * started within a body of a loop of more than one index runs serially
     * on that body's thread (one of a single index leaves it the threads). */
    int (*parallel_for)(int n, int (*body)(void *ctx, int i, char *err, size_t errlen),
                        void *ctx, char *err, size_t errlen);

    /* ---- minor 6: germs with a density ------------------------------------ */

    /* 1 when germ g has a density (no value of a probability of its own),
     * so that u = 2 germ_cdf(g, xi) - 1 is uniform on [-1, 1]: the normal
     * and uniform germs and every family but the empirical and tabulated
     * ones (whose values, or ends, hold atoms); 0 for those and for a
     * value that is no germ. */
    int (*germ_continuous)(mq_germ g);

    /* ---- minor 7: cross-validation along a sparse path ------------------ */

    /* sparse_select asked more by req (NULL: nothing): the step it keeps,
     * and the predictions of held-out samples at every step of the path
     * (mq_path_request). */
    int (*sparse_select_path)(const mq_sparse *s, mq_selector how, int ncand, const int *cand,
                              const double *y, const mq_path_request *req, int *terms,
                              double *coef, double *residuals, double *loo, char *err,
                              size_t errlen);

    /* ---- minor 9: Cholesky factors ---------------------------------------- */

    /* The Cholesky factor L (a = L L') of the symmetric positive definite
     * n x n matrix a (column-major; its lower triangle read and overwritten
     * by L): LAPACK's dpotrf. 0; k > 0 when the leading minor of order k
     * is not positive definite (add a jitter to the diagonal and retry, or
     * refuse); -1 with msg on bad sizes. */
    int (*cholesky)(int n, double *a, char *msg, size_t len);
    /* Solve a x = b for nrhs right-hand sides (b n x nrhs, column-major,
     * overwritten by x), l a's factor by cholesky: LAPACK's dpotrs. */
    void (*cholesky_solve)(int n, const double *l, int nrhs, double *b);

    /* ---- minor 10: the inverse from a Cholesky factor ---------------------- */

    /* a^-1 into inv (n x n, column-major, both triangles), l a's factor by
     * cholesky (its lower triangle read): LAPACK's dpotri. 0, or -1 with msg
     * on bad sizes or a singular factor. */
    int (*cholesky_inverse)(int n, const double *l, double *inv, char *msg, size_t len);

    /* ---- minor 11: any number of rotors ------------------------------------ */

    /* The body wrench w = [force; torque] (body frame) of rotor thrusts f
     * (v's nrotors, or 4 for nrotors == 0): w = A f with A's column i
     * [a_i; p_i x a_i - spin_i (k_tau_i / k_f_i) a_i]. */
    void (*rotor_wrench)(const mq_vehicle *v, const double *f, double w[6]);
    /* The allocation of v: A's pseudo-inverse, made once; NULL with err
     * naming `rotors` when the rotors cannot give the collective thrust and
     * the three torques independently, or cannot hover within [0, k_f
     * w_max^2] each. */
    mq_allocation *(*allocation_new)(const mq_vehicle *v, char *err, size_t errlen);
    void (*allocation_free)(mq_allocation *a);
    /* Rotor thrusts f (nrotors) for a body wrench w = [0, 0, F, Tx, Ty, Tz]
     * (w[0], w[1] are read as 0): f = A^+ w when every f_i is within
     * [0, k_f_i w_max_i^2]; otherwise the yaw torque is scaled down first,
     * then the collective thrust moved to the nearest feasible value, then
     * the roll and pitch torques scaled, then each thrust clamped. Returns
     * the last of those stages that acted, 1 to 4 (0 unsaturated). */
    int (*allocate)(const mq_allocation *a, const double w[6], double *f);
    /* attitude_control for any number of rotors: the attitude loop's
     * torques, allocate, the speed commands sqrt(f_i / k_f_i) / k_w into
     * wbar (nrotors). Returns what allocate returned. */
    int (*attitude_control_rotors)(const mq_allocation *a, const mq_attitude_gains *k,
                                   const double *x, double thrust, const double att_cmd[3],
                                   double *wbar);
    /* The mission's heading reference psi (rad) and its rate (rad/s) at t:
     * 0 and 0 for a mission without headings (mavuq(7) MISSIONS). */
    void (*mission_heading)(const mq_mission *m, double t, double *psi, double *psi_rate);
};

/* ---- plants ------------------------------------------------------------ */

/* A state-space model dx/dt = f(t, x, u, disturbance). The first six
 * states are the position r and velocity v in the ground frame (Z up),
 * with those roles: a mission sets r to its start point, and disturbances
 * may read both. */
typedef struct {
    size_t size;                /* sizeof(mq_plant_ops) */
    int nx;                     /* state size, >= 6 */
    int nu;                     /* command size */
    const mq_channel *states;   /* nx channels, recorded */
    const mq_channel *inputs;   /* nu channels, recorded */
    /* Required: an instance of component for env (host, dt, duration), or
     * NULL with err set. */
    void *(*create)(const mq_component *component, const mq_value *params, const mq_env *env,
                    char *err, size_t errlen);
    /* Optional: free an instance (default: nothing to free). */
    void (*destroy)(void *self);
    /* Optional: the initial state (default: all zeros). */
    void (*initial_state)(void *self, double *x);
    /* Required: the state derivative dx at (t, x) under commands u. */
    void (*deriv)(void *self, double t, const double *x, const double *u,
                  const mq_wrench *d, double *dx);
    /* Optional: the vehicle description, for controllers that need one
     * (default: none). */
    void (*vehicle)(void *self, mq_vehicle *out);
    /* ---- minor 12: batches (MQ_BATCH above) ------------------------------ */
    /* Optional: what deriv_batch needs of the instances selves[0 .. lanes -
     * 1] (lanes <= MQ_BATCH), made once for a batch of runs; NULL when they
     * cannot share a batch (different layouts, say) or out of memory: the
     * host then integrates them one at a time. deriv_batch and batch_free
     * are required with it. */
    void *(*batch_new)(void *const *selves, int lanes);
    void (*batch_free)(void *batch);
    /* The derivative of every lane at time t, each lane's exactly as deriv
     * of its instance: x, u and dx structures of arrays of nx, nu and nx
     * values, d the lanes' wrenches. */
    void (*deriv_batch)(void *batch, double t, const double *x, const double *u,
                        const mq_wrench_batch *d, double *dx);
} mq_plant_ops;

/* ---- controllers -------------------------------------------------------- */

/* Called once per integration step of length dt; a controller that runs
 * slower keeps its own schedule. */
typedef struct {
    size_t size;                 /* sizeof(mq_controller_ops) */
    int nsignals;                /* extra recorded channels */
    const mq_channel *signals;   /* nsignals channels */
    /* Required: an instance of component for env, or NULL with err set. */
    void *(*create)(const mq_component *component, const mq_value *params, const mq_env *env,
                    char *err, size_t errlen);
    /* Optional: free an instance. */
    void (*destroy)(void *self);
    /* Required: commands u (nu) and signals (nsignals) for time t and state
     * x; held over the step. Returns 0, or non-zero with err set to why the
     * run must stop. */
    int (*update)(void *self, double t, const double *x, double *u, double *signals, char *err,
                  size_t errlen);
    /* ---- minor 12: batches (MQ_BATCH above) ------------------------------ */
    /* Optional: a batch of the instances selves[0 .. lanes - 1], as a
     * plant's batch_new; update_batch and batch_free are required with it.
     * For the runs of a batch the host calls update_batch in place of
     * update, at every step. */
    void *(*batch_new)(void *const *selves, int lanes);
    void (*batch_free)(void *batch);
    /* update of every lane l whose running[l] is set, each exactly as
     * update of its instance: x, u and signals structures of arrays of nx,
     * nu and nsignals values. A lane whose update fails gets failed[l] set
     * and why in err + l * errlen (MQ_BATCH buffers of errlen bytes). */
    void (*update_batch)(void *batch, double t, const double *x, const int *running, double *u,
                         double *signals, int *failed, char *err, size_t errlen);
} mq_controller_ops;

/* ---- thrust-vector controllers ------------------------------------------
 * A position controller that commands the thrust vector f (ground frame,
 * N) of a multirotor every `period`. The host adapts it into a controller:
 * its schema gets the shared parameters first (period, phi_max,
 * f_max_ratio, f_min_ratio, yaw, kp_attitude, kd_attitude), and between
 * updates the host holds f and runs the attitude loop and the allocation at
 * every step, recording the signals thrust_cmd, phi_cmd, theta_cmd,
 * psi_cmd, fx_cmd, fy_cmd, fz_cmd, active_limits, limited_updates and
 * (minor 11) allocation_stage. The
 * adapter refuses a plant that is not a multirotor, a run without a
 * mission, a period that is not a whole number of steps and limits that
 * exclude hover; it starts at hover, f = m g e3. Its presets may set the
 * shared parameters as well as its own.
 */

/* What a thrust-vector controller is made for. */
typedef struct {
    size_t size;                /* sizeof(mq_thrust_env) of the host */
    const mq_env *env;          /* the run (host, mission, dt, ...) */
    const mq_vehicle *vehicle;  /* the vehicle to design for (env->nominal) */
    mq_thrust_limits limits;    /* from phi_max, f_max_ratio and f_min_ratio */
    double period;              /* s, a whole number of steps */
} mq_thrust_env;

typedef struct {
    size_t size;                /* sizeof(mq_thrust_ops) */
    double default_period;      /* the default of the shared parameter period, s (> 0) */
    /* Required: an instance from the component's own parameters (the
     * shared ones are the host's), or NULL with err set. */
    void *(*create)(const mq_component *component, const mq_value *params,
                    const mq_thrust_env *env, char *err, size_t errlen);
    /* Optional: free an instance. */
    void (*destroy)(void *self);
    /* Required: at an update time t and state x, the thrust vector f and
     * how many limits bind on it (*active, 0 before the call). Returns 0,
     * or non-zero with err set to why the run must stop. */
    int (*update)(void *self, double t, const double *x, double f[3], int *active, char *err,
                  size_t errlen);
} mq_thrust_ops;

/* ---- disturbances --------------------------------------------------------- */

/* Capabilities of a disturbance (or, from minor 11, a sensor) for given parameter values. */
#define MQ_CAP_OWN_NOISE 1u  /* draws its own random numbers from the run's stream: not a
                                function of its parameters, so a surrogate fit refuses it */
#define MQ_CAP_GERMS 2u      /* a function of finitely many standard germs, its MQ_GERMS
                                parameters (a Karhunen-Loeve expansion, say) */

/* A wrench and wind evaluated at every RK4 stage, at times that never
 * decrease within a run. */
typedef struct {
    size_t size;                /* sizeof(mq_disturbance_ops) */
    /* Required: an instance of component for env, or NULL with err set. */
    void *(*create)(const mq_component *component, const mq_value *params, const mq_env *env,
                    char *err, size_t errlen);
    /* Optional: free an instance. */
    void (*destroy)(void *self);
    /* Required: the disturbance at time t and plant state x into out, which
     * the core zeroes first (set only what the model produces). Returns 0,
     * or non-zero with err set to why the run must stop. */
    int (*eval)(void *self, double t, const double *x, mq_wrench *out, char *err,
                size_t errlen);
    /* Optional: what the model does for these parameter values, MQ_CAP_*
     * (default: 0, a function of its parameters alone); it may say in why
     * (whylen bytes) which parameters make it so, for messages. */
    unsigned (*capabilities)(const mq_component *component, const mq_value *params, char *why,
                             size_t whylen);
    /* ---- minor 12: batches (MQ_BATCH above) ------------------------------ */
    /* Optional: a batch of the instances selves[0 .. lanes - 1], as a
     * plant's batch_new; eval_batch and batch_free are required with it.
     * For the runs of a batch the host calls eval_batch in place of eval,
     * at the times and in the order it would call eval. */
    void *(*batch_new)(void *const *selves, int lanes);
    void (*batch_free)(void *batch);
    /* The disturbance of every lane at time t and states x (a structure of
     * arrays of the plant's nx values) into out, which the core zeroes
     * first. It cannot fail: a model whose eval may fail offers no batch. */
    void (*eval_batch)(void *batch, double t, const double *x, mq_wrench_batch *out);
} mq_disturbance_ops;

/* ---- sensors (minor 11) ------------------------------------------------------
 * What the controller sees of the state: a measurement model, a state
 * estimator. At every integration step, before the controller's update,
 * the host hands the sensor the true state, and the controller gets the
 * state the sensor gives instead. A loop has at most one sensor; without
 * one the controller sees the true state. The record, the disturbances
 * and the metrics keep the true state. A sensor that draws noise draws it
 * from the run's stream (host->random_units with a seed parameter and
 * env->stream) and says so by its capabilities (MQ_CAP_OWN_NOISE), as a
 * disturbance does.
 */
typedef struct {
    size_t size;                /* sizeof(mq_sensor_ops) */
    int nsignals;               /* recorded channels: an estimate, its covariance */
    const mq_channel *signals;  /* nsignals channels */
    /* Required: an instance of component for env (host, dt, duration,
     * stream, mission, the plant's nx and nu, its vehicle when it has
     * one), or NULL with err set. */
    void *(*create)(const mq_component *component, const mq_value *params, const mq_env *env,
                    char *err, size_t errlen);
    /* Optional: free an instance. */
    void (*destroy)(void *self);
    /* Required: at step time t (every step, t increasing), from the true
     * state x (nx) and the commands u_prev (nu) held over the step that
     * ended at t (zeros at t = 0), the state the controller sees into seen
     * (nx; the host copies x there first, so that a state the sensor does
     * not model passes through unchanged) and the signals (nsignals).
     * Returns 0, or non-zero with err set to why the run must stop. */
    int (*measure)(void *self, double t, const double *x, const double *u_prev, double *seen,
                   double *signals, char *err, size_t errlen);
    /* Optional: what the model does for these parameter values, MQ_CAP_*,
     * as a disturbance's capabilities (default: 0). */
    unsigned (*capabilities)(const mq_component *component, const mq_value *params, char *why,
                             size_t whylen);
} mq_sensor_ops;

/* ---- surrogates (minor 1) ----------------------------------------------------
 * A surrogate method fits the outputs of an ensemble, in germ space, and
 * answers for them: values at new points, moments, Sobol indices, a
 * validation error. Its schema holds its options (the order of a PCE,
 * say); the host's own options (samples, design, seed, threads, outputs)
 * are apart. A fitted surrogate is immutable: every op after fit only
 * reads it, so that many threads may query it at once.
 */

/* What a fit receives: the germ points of the done samples, their weights
 * when the design is a quadrature, and the outputs. */
typedef struct {
    size_t size;             /* sizeof(mq_fit_data) of the host */
    const mq_host *host;
    const mq_space *space;   /* the d random inputs (host->space_germ, ...) */
    int d;                   /* germ dimensions */
    const mq_germ *germs;    /* d germs */
    int n;                   /* samples (0 for plan and load) */
    const double *xi;        /* n x d germ points, row-major */
    const double *w;         /* n quadrature weights summing to 1, or NULL: a sampling design */
    int nout;                /* outputs */
    const double *y;         /* n x nout outputs, column-major: y[k n + i] */
    /* minor 2: outputs 0 .. nseries ntimes - 1 are nseries series (channels)
     * of ntimes values, series j at time t being output j ntimes + t; the
     * others are scalars */
    int nseries, ntimes;
    int threads;             /* minor 2: the threads a fit may run (>= 1; more than 1 only for
                                a method flagged MQ_SURROGATE_THREADS; from minor 5 a method
                                runs its parallel parts by host->parallel_for instead) */
    int drawn;               /* minor 7: 1 when the points are draws of the inputs' law (a
                                sampling design the engine made, or a resampling of one), so
                                that the samples' moments estimate the outputs'; 0 for points
                                from elsewhere or chosen (a refinement's) */
} mq_fit_data;

/* How a fit went, apart from its errors: what the host shows beside the
 * result. The host zeroes it, condition NAN, before the fit. */
typedef struct {
    size_t size;                    /* sizeof(mq_fit_report) of the host */
    double condition;               /* the condition number of a regression, or NAN */
    char warning[MQ_ERRMSG_SIZE];   /* a caution about the fit, "" for none */
} mq_fit_report;

/* What a fit of some options needs, for the host to plan the design. */
typedef struct {
    size_t size;             /* sizeof(mq_fit_plan) of the host */
    int min_samples;         /* the least number of samples (0: no least) */
    int level;               /* the default level of a quadrature design (0: none) */
    char what[160];          /* what the least number is for: "84 terms of order 3 in 6
                                inputs" */
} mq_fit_plan;

/* flags of mq_surrogate_ops */
#define MQ_SURROGATE_QUADRATURE 1u  /* fits by quadrature: needs the weights of a tensor or
                                       Smolyak design */
#define MQ_SURROGATE_THREADS 2u     /* minor 2: fits on data->threads threads of its own (one
                                       per core); the host runs the BLAS on one thread in
                                       every fit (for every method), so that they do not spin
                                       against its own */

typedef struct {
    size_t size;             /* sizeof(mq_surrogate_ops) */
    const char *family;      /* what kind of surrogate it is: "pce", "response surface", ...;
                                a result shows it as its kind */
    unsigned flags;          /* MQ_SURROGATE_* */
    /* Optional: what a fit of options needs in a space of the shape of
     * data (n = 0) (default: nothing the host can plan: samples must be
     * given). 0, or -1 with err naming the option at fault. */
    int (*plan)(const mq_component *component, const mq_value *options,
                const mq_fit_data *data, mq_fit_plan *out, char *err, size_t errlen);
    /* Required: a fitted surrogate of data, or NULL with err naming the
     * option or the data at fault; report says how it went. */
    void *(*fit)(const mq_component *component, const mq_value *options,
                 const mq_fit_data *data, mq_fit_report *report, char *err, size_t errlen);
    /* Optional: free a fitted surrogate. */
    void (*destroy)(void *self);
    /* Required: outputs k0 .. k0 + nk - 1 at the n points xi (n x d,
     * row-major) into out, column-major n x nk: out[j n + i]. */
    void (*eval)(void *self, int n, const double *xi, int k0, int nk, double *out);
    /* Optional: mean and variance of output k (default: from the
     * coefficients of its expansion when the method gives one, else from
     * draws of eval). */
    void (*moments)(void *self, int k, double *mean, double *var);
    /* Optional: first-order and total Sobol indices of output k, d each,
     * zeros when it does not vary (default: from the coefficients of its
     * expansion when the method gives one, else pick-freeze estimates from
     * draws of eval). */
    void (*sobol)(void *self, int k, double *first, double *total);
    /* Optional: a validation error of output k, relative to its variance
     * (default: 10-fold cross-validation by refits). */
    double (*validation)(void *self, int k);
    /* Optional: output k as an expansion on an orthonormal polynomial
     * basis (products of the germs' orthonormal polynomials, each term
     * once): its number of terms, with their degrees (d per term, term
     * after term) and coefficients (default: none, -1). */
    int (*expansion)(void *self, int k, const int **degrees, const double **coefficients);
    /* Optional: the bytes of the fitted surrogate into buf (cap bytes; NULL
     * and 0 to ask): returns how many it takes (default: it cannot be
     * saved). */
    size_t (*save)(void *self, void *buf, size_t cap);
    /* Optional, with save: the surrogate those bytes hold, fitted with
     * options to a space of the shape of data (n = 0), or NULL with err. */
    void *(*load)(const mq_component *component, const mq_value *options,
                  const mq_fit_data *data, const void *buf, size_t len, char *err,
                  size_t errlen);
    /* Optional (minor 2): how many compressed modes (of an SVD of a series'
     * samples, say) output k was recombined from; 0 when it was fitted by
     * itself (default: 0). */
    int (*modes)(void *self, int k);
    /* Optional (minor 8): a refit of output k of self to data (one output,
     * a resampling of the samples self was fitted to, for the refits of a
     * bootstrap), made the way self's fit was made for output k: what
     * that fit chose among its options (a basis, a selector, a number of
     * terms) kept, the rest fitted anew, so that a method whose fit is a
     * costly choice refits at the cost of one fit of its choice. It may
     * not change self. As fit: NULL with err (default: fit with the
     * options). */
    void *(*refit)(void *self, int k, const mq_fit_data *data, mq_fit_report *report,
                   char *err, size_t errlen);
    /* Optional (minor 9): the values of outputs k0 .. k0 + nk - 1 at the n
     * points xi, as eval, into out, and the variances of the surrogate's
     * prediction there (of a Gaussian process: its posterior variance
     * given the samples, the trend's included, the noise of a nugget
     * not) into var, both column-major n x nk (default: none, the host
     * refuses to give a variance). What an active learning asks to find
     * where the surrogate is unsure. */
    void (*eval_variance)(void *self, int n, const double *xi, int k0, int nk, double *out,
                          double *var);
} mq_surrogate_ops;

/* ---- the descriptor ------------------------------------------------------ */

struct mq_component {
    int abi_major;     /* MQ_ABI_MAJOR when built: read first, before anything else */
    int abi_minor;     /* MQ_ABI_MINOR when built */
    mq_kind kind;
    const char *name;  /* a Lua identifier, unique within its kind */
    const char *version;
    const char *doc;   /* one line */
    mq_schema schema;
    union {
        const mq_plant_ops *plant;
        const mq_controller_ops *controller;
        const mq_thrust_ops *thrust;
        const mq_disturbance_ops *disturbance;
        const mq_surrogate_ops *surrogate; /* minor 1 */
        const mq_sensor_ops *sensor;       /* minor 11 */
    } ops;
    const void *data;  /* minor 5: the component's own data, which its ops read from
                          the descriptor they receive (create, capabilities, plan, fit,
                          load); the host never reads it. One ops table may so serve
                          several components. Components made at run time keep theirs
                          there too; before minor 5, NULL in plugins */
};

/* The entry function of a component: MQ_PLUGIN(id) { return &descriptor; }.
 * In a plugin it is the exported function MQ_PLUGIN_ENTRY; the built-in
 * components are compiled with MQ_BUILTIN and get distinct names. */
#ifdef MQ_BUILTIN
#define MQ_PLUGIN(id) const mq_component *mq_builtin_##id(void)
#else
#define MQ_PLUGIN(id) \
    MQ_EXPORT const mq_component *mavuq_plugin(void); \
    MQ_EXPORT const mq_component *mavuq_plugin(void)
#endif

#ifdef __cplusplus
}
#endif

#endif
