/*
 * test_batch.c - batched runs against their runs alone, bit for bit.
 *
 * The multirotor plants' batched derivative: for every layout, preset,
 * rotor model, aerodynamics and fault of the built-in plants, MQ_BATCH
 * instances whose numbers (mass, inertia, rotor constants, drags, fault
 * onset ...) all differ, and, where the plant batches them, whose
 * gyroscopic term, layout or spins differ too; deriv_batch on 1 to
 * MQ_BATCH lanes at random states (attitudes within and beyond pi/4 and
 * on it), commands (below 0, above w_max), wrenches and times (before,
 * at and after the fault's onset), each lane's dx compared with deriv of
 * its own instance by memcmp (-0.0 and +0.0 differ); batch_new refusing
 * lanes that differ in the seed's arithmetic or the general one, tilt,
 * ideal rotors, aerodynamics, the fault's kind or its rotor.
 *
 * Ensembles through the engine: each run one sample at a time on one
 * thread, in batches on one thread and in batches on two, every sample's
 * state, failure reason and outputs (a failed one's series up to its end)
 * the same: the seed's mission
 * (a partial last batch), rotor losses on the hexarotor and the
 * octorotor, a dead rotor whose runs fall below the floor at different
 * times while the other lanes fly on, every built-in disturbance, two and
 * three at once (the order of their sum shows in three), samples whose
 * parameters are refused beside samples that run, the sensors, and
 * open-loop commands beyond the rotors' range.
 * That each ensemble did run batches is checked by the plant's batch_new
 * accepting the parameters of its first samples, and the disturbances'
 * where they offer batches.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "mavuq/engine.h"
#include "test_random.h"

/* ---- parameter sets ------------------------------------------------------ */

/* A parameter set to a choice by name (choice) or else to a number. */
typedef struct {
    const char *name, *choice;
    double value;
} setting;

enum { SETTINGS = 3 };

static int param_index(const mq_params *p, const char *name)
{
    mq_error err;
    int k = mq_params_index(p, name, &err);
    if (k < 0) {
        fprintf(stderr, "%s\n", err.msg);
        exit(2);
    }
    return k;
}

/* The settings s (up to SETTINGS, ending at one without a name) into p. */
static void apply(mq_params *p, const setting *s)
{
    for (int i = 0; i < SETTINGS && s[i].name; i++) {
        mq_error err;
        int k = param_index(p, s[i].name);
        mq_errcode rc = s[i].choice ? mq_params_set_choice(p, k, s[i].choice, &err)
                                    : mq_params_set(p, k, &s[i].value, 1, &err);
        if (rc != MQ_OK) {
            fprintf(stderr, "%s: %s\n", s[i].name, err.msg);
            exit(2);
        }
    }
}

/* Every element of parameter `name` multiplied by its own draw in [lo, hi]. */
static void scale(mq_params *p, const char *name, double lo, double hi)
{
    mq_value cur = mq_params_get(p, param_index(p, name));
    double v[3];
    for (int i = 0; i < cur.n; i++)
        v[i] = cur.v[i] * (lo + (hi - lo) * unit());
    set_param(p, name, cur.n, v);
}

/* Parameter `name` drawn uniformly in [lo, hi]. */
static void draw(mq_params *p, const char *name, double lo, double hi)
{
    set_number(p, name, lo + (hi - lo) * unit());
}

/* The parameters of component c with its preset (NULL: the defaults). */
static mq_params *params_of(const mq_component *c, const char *preset)
{
    mq_params *p = mq_params_new(&c->schema);
    mq_error err;
    if (preset && mq_params_apply_preset(p, preset, &err) != MQ_OK) {
        fprintf(stderr, "%s: %s\n", preset, err.msg);
        exit(2);
    }
    return p;
}

/* An instance of plant or disturbance c for parameters p in env, as a run
 * makes it (the host's services in env). */
static void *instance_new(const mq_component *c, const mq_params *p, mq_env env)
{
    env.size = sizeof env;
    env.host = mq_host_services();
    char err[MQ_ERRMSG_SIZE] = "";
    void *self = c->kind == MQ_KIND_PLANT
                     ? c->ops.plant->create(c, mq_params_values(p), &env, err, sizeof err)
                     : c->ops.disturbance->create(c, mq_params_values(p), &env, err, sizeof err);
    if (!self) {
        fprintf(stderr, "%s: %s\n", c->name, err);
        exit(2);
    }
    return self;
}

/* An instance of plant c for parameters p in a run of 10 s at dt = 1e-3. */
static void *plant_new(const mq_component *c, const mq_params *p)
{
    return instance_new(c, p, (mq_env){ .dt = 1e-3, .duration = 10, .nx = c->ops.plant->nx,
                                        .nu = c->ops.plant->nu });
}

/* ---- the plants' batched derivative ---------------------------------------- */

/* What a variant's lanes have of their own beyond the numbers every lane
 * draws (mass, g, arm, inertia, rotor inertia, k_f, k_tau, tau, k_w,
 * w_max). */
enum {
    OWN_AERO = 1,    /* rotor drag, flapping height, body drag (one drag may be 0) */
    OWN_FAULT = 2,   /* fault severity and onset */
    OWN_TILT = 4,    /* rotor_tilt in 10 .. 30 deg, either sign */
    OWN_GYRO = 8,    /* the gyroscopic term on or off */
    OWN_LAYOUT = 16, /* any layout of the general arithmetic (hexarotor, octorotor) */
    OWN_SPINS = 32   /* the hexarotor's spins */
};

/* A plant variant: its component, preset (NULL: the defaults), settings
 * over them, and what its lanes have of their own. */
typedef struct {
    const char *label, *plant, *preset;
    setting set[SETTINGS];
    unsigned own;
} variant;

static const variant variants[] = {
    { "quadrotor x", "quadrotor", NULL, { { 0 } }, 0 },
    { "quadrotor plus", "quadrotor", NULL, { { "layout", "plus", 0 } }, 0 },
    { "quadrotor x, gyroscopic off", "quadrotor", NULL, { { "gyroscopic", "off", 0 } }, 0 },
    { "quadrotor x, gyroscopic per lane", "quadrotor", NULL, { { 0 } }, OWN_GYRO },
    { "quadrotor plus, gyroscopic per lane", "quadrotor", NULL, { { "layout", "plus", 0 } },
      OWN_GYRO },
    { "quadrotor x, ideal rotors", "quadrotor", NULL, { { "rotors", "ideal", 0 } }, 0 },
    { "quadrotor plus, ideal rotors", "quadrotor", NULL,
      { { "layout", "plus", 0 }, { "rotors", "ideal", 0 } }, 0 },
    { "quadrotor ardrone2_aero", "quadrotor", "ardrone2_aero", { { 0 } }, 0 },
    { "quadrotor ardrone2_aero, drags per lane", "quadrotor", "ardrone2_aero", { { 0 } },
      OWN_AERO },
    { "quadrotor plus, aerodynamics", "quadrotor", "ardrone2_aero", { { "layout", "plus", 0 } },
      OWN_AERO | OWN_GYRO },
    { "quadrotor hummingbird", "quadrotor", "hummingbird", { { 0 } }, 0 },
    { "quadrotor pelican", "quadrotor", "pelican", { { 0 } }, 0 },
    { "quadrotor crazyflie", "quadrotor", "crazyflie", { { 0 } }, 0 },
    { "quadrotor x, rotor 2 loss", "quadrotor", NULL,
      { { "fault", "loss", 0 }, { "fault_rotor", NULL, 2 } }, OWN_FAULT },
    { "quadrotor x, rotor 3 stuck", "quadrotor", NULL,
      { { "fault", "stuck", 0 }, { "fault_rotor", NULL, 3 } }, OWN_FAULT },
    { "quadrotor plus, rotor 1 loss", "quadrotor", NULL,
      { { "layout", "plus", 0 }, { "fault", "loss", 0 }, { "fault_rotor", NULL, 1 } },
      OWN_FAULT | OWN_GYRO },
    { "quadrotor plus, rotor 4 stuck", "quadrotor", NULL,
      { { "layout", "plus", 0 }, { "fault", "stuck", 0 }, { "fault_rotor", NULL, 4 } },
      OWN_FAULT },
    { "quadrotor x, ideal rotors, rotor 4 loss", "quadrotor", NULL,
      { { "rotors", "ideal", 0 }, { "fault", "loss", 0 }, { "fault_rotor", NULL, 4 } },
      OWN_FAULT },
    { "quadrotor ardrone2_aero, rotor 1 loss", "quadrotor", "ardrone2_aero",
      { { "fault", "loss", 0 }, { "fault_rotor", NULL, 1 } }, OWN_FAULT | OWN_AERO },
    { "hexarotor x", "hexarotor", NULL, { { 0 } }, 0 },
    { "hexarotor plus", "hexarotor", NULL, { { "layout", "plus", 0 } }, 0 },
    { "hexarotor rotor_tilt 20", "hexarotor", NULL, { { "rotor_tilt", NULL, 20 } }, 0 },
    { "hexarotor tilts per lane", "hexarotor", NULL, { { "rotor_tilt", NULL, 20 } },
      OWN_TILT | OWN_GYRO },
    { "hexarotor spins ppnnpn", "hexarotor", NULL, { { "spins", "ppnnpn", 0 } }, 0 },
    { "hexarotor layouts and spins per lane", "hexarotor", NULL, { { 0 } },
      OWN_LAYOUT | OWN_SPINS | OWN_GYRO },
    { "hexarotor ideal rotors", "hexarotor", NULL, { { "rotors", "ideal", 0 } }, OWN_LAYOUT },
    { "hexarotor tilted, aerodynamics", "hexarotor", NULL, { { "rotor_tilt", NULL, -20 } },
      OWN_AERO | OWN_TILT },
    { "hexarotor rotor 1 loss", "hexarotor", NULL,
      { { "fault", "loss", 0 }, { "fault_rotor", NULL, 1 } }, OWN_FAULT | OWN_SPINS },
    { "hexarotor ppnnpn, rotor 6 stuck", "hexarotor", NULL,
      { { "spins", "ppnnpn", 0 }, { "fault", "stuck", 0 }, { "fault_rotor", NULL, 6 } },
      OWN_FAULT },
    { "octorotor x", "octorotor", NULL, { { 0 } }, 0 },
    { "octorotor plus", "octorotor", NULL, { { "layout", "plus", 0 } }, 0 },
    { "octorotor coaxial_x8", "octorotor", NULL, { { "layout", "coaxial_x8", 0 } }, 0 },
    { "octorotor layouts per lane", "octorotor", NULL, { { 0 } }, OWN_LAYOUT | OWN_GYRO },
    { "octorotor aerodynamics", "octorotor", NULL, { { 0 } }, OWN_AERO | OWN_LAYOUT },
    { "octorotor coaxial_x8, rotor 8 loss", "octorotor", NULL,
      { { "layout", "coaxial_x8", 0 }, { "fault", "loss", 0 }, { "fault_rotor", NULL, 8 } },
      OWN_FAULT },
    { "octorotor x, rotor 5 stuck", "octorotor", NULL,
      { { "fault", "stuck", 0 }, { "fault_rotor", NULL, 5 } }, OWN_FAULT | OWN_GYRO },
};

/* The layouts of the general arithmetic of a plant of n rotors. */
static const char *general_layout(int n)
{
    static const char *const hexa[] = { "x", "plus" }, *const octo[] = { "x", "plus",
                                                                         "coaxial_x8" };
    return n == 6 ? hexa[(int)(2 * unit())] : octo[(int)(3 * unit())];
}

/* The parameters of one lane of variant v on plant c: preset, settings,
 * then the numbers it has of its own; its fault's onset into *onset. */
static mq_params *lane_params(const mq_component *c, const variant *v, double *onset)
{
    mq_params *p = params_of(c, v->preset);
    apply(p, v->set);
    static const char *const numbers[] = { "mass", "g", "arm_length", "inertia",
                                           "rotor_inertia", "k_f", "k_tau", "tau_rotor",
                                           "k_w", "w_max" };
    for (size_t i = 0; i < sizeof numbers / sizeof *numbers; i++)
        scale(p, numbers[i], 0.85, 1.15);
    int n = c->ops.plant->nu;
    if (v->own & OWN_AERO) {
        double r = unit();
        draw(p, "rotor_drag", r < 0.25 ? 0 : 0.01, 0.1);
        draw(p, "body_drag", r >= 0.75 ? 0 : 0.005, 0.06);
        draw(p, "flapping_height", -0.1, 0.1);
    }
    if (v->own & OWN_FAULT) {
        draw(p, "fault_severity", 0, 1);
        draw(p, "fault_time", 0, 2);
    }
    if (v->own & OWN_TILT)
        set_number(p, "rotor_tilt", (unit() < 0.5 ? -1 : 1) * (10 + 20 * unit()));
    if (v->own & OWN_GYRO)
        apply(p, (setting[SETTINGS]){ { "gyroscopic", unit() < 0.5 ? "on" : "off", 0 } });
    if (v->own & OWN_LAYOUT)
        apply(p, (setting[SETTINGS]){ { "layout", general_layout(n), 0 } });
    if (v->own & OWN_SPINS)
        apply(p, (setting[SETTINGS]){ { "spins", unit() < 0.5 ? "alternating" : "ppnnpn", 0 } });
    *onset = mq_params_get(p, param_index(p, "fault_time")).v[0];
    return p;
}

/* An attitude angle: within pi/4 (the polynomials), on it, just beyond,
 * or far beyond (libm), |pitch| below 1.5 rad. */
static double angle(int pitch)
{
    double r = unit(), sign = unit() < 0.5 ? -1 : 1;
    if (r < 0.1)
        return sign * (MQ_PI / 4);
    if (r < 0.15)
        return sign * nextafter(MQ_PI / 4, 1);
    if (r < 0.55)
        return sign * unit() * (MQ_PI / 4);
    return sign * unit() * (pitch ? 1.5 : 3.3);
}

/* A number of a command: mostly within [-0.3, 1.3] w_max, sometimes 0, -0,
 * w_max exactly. */
static double command(double w_max)
{
    double r = unit();
    return r < 0.05 ? 0 : r < 0.1 ? -0.0 : r < 0.15 ? w_max : (1.6 * unit() - 0.3) * w_max;
}

/* One lane's point: state x (nx; rotor speeds zero at times), commands u
 * (nu) for a vehicle of w_max, and a wrench (zero at times, with negative
 * zeros). */
static void random_point(double w_max, int nx, int nu, double *x, double *u, mq_wrench *d)
{
    for (int i = 0; i < 3; i++) {
        x[MQ_X_R + i] = 5 * gauss();
        x[MQ_X_V + i] = 3 * gauss();
        x[MQ_X_ALPHA + i] = angle(i == 1);
        x[MQ_X_OMEGA + i] = 4 * gauss();
    }
    for (int i = MQ_X_ROTORS; i < nx; i++)
        x[i] = unit() < 0.05 ? -50 * unit() : unit() < 0.05 ? 0 : 1.1 * w_max * unit();
    for (int i = 0; i < nu; i++)
        u[i] = command(w_max);
    double r = unit();
    for (int i = 0; i < 3; i++) {
        d->force[i] = r < 0.1 ? 0 : r < 0.2 ? -0.0 : 2 * gauss();
        d->torque[i] = r < 0.1 ? 0 : r < 0.2 ? -0.0 : 0.05 * gauss();
        d->wind[i] = r < 0.1 ? 0 : 4 * gauss();
    }
}

/* A time before or after the lanes' fault onsets, or on one of them. */
static double random_time(const double *onset, int lanes)
{
    double r = unit();
    return r < 0.05 ? 0 : r < 0.3 ? onset[(int)(lanes * unit())] : 2.5 * unit();
}

/* The lanes compared with deriv so far, each at one point. */
static long long compared;

/* Random points at which each number of lanes is compared. */
enum { POINTS = 400 };

/* deriv_batch of `lanes` lanes of the instances self against deriv of each
 * at POINTS random points; 0, or -1 after reporting the first mismatch. */
static int compare_derivs(const variant *v, const mq_plant_ops *ops, void *const *self,
                          const mq_vehicle *veh, const double *onset, int lanes)
{
    enum { NX = 12 + MQ_ROTORS_MAX };
    int nx = ops->nx, nu = ops->nu;
    void *b = ops->batch_new(self, lanes);
    CHECK(b != NULL, "%s: batch_new refused %d lanes of one variant", v->label, lanes);
    if (!b)
        return -1;
    int rc = 0;
    for (int k = 0; k < POINTS && rc == 0; k++) {
        double x[MQ_BATCH][NX], u[MQ_BATCH][MQ_ROTORS_MAX];
        double X[NX * MQ_BATCH], U[MQ_ROTORS_MAX * MQ_BATCH], DX[NX * MQ_BATCH];
        mq_wrench d[MQ_BATCH];
        mq_wrench_batch D;
        for (int l = 0; l < MQ_BATCH; l++) { /* lanes past `lanes` hold values to ignore */
            random_point(veh[l < lanes ? l : 0].w_max, nx, nu, x[l], u[l], &d[l]);
            for (int i = 0; i < nx; i++)
                X[i * MQ_BATCH + l] = x[l][i];
            for (int i = 0; i < nu; i++)
                U[i * MQ_BATCH + l] = u[l][i];
            for (int i = 0; i < 3; i++) {
                D.force[i][l] = d[l].force[i];
                D.torque[i][l] = d[l].torque[i];
                D.wind[i][l] = d[l].wind[i];
            }
        }
        double t = random_time(onset, lanes);
        memset(DX, 0x5a, sizeof DX); /* what it leaves unwritten differs from deriv's */
        ops->deriv_batch(b, t, X, U, &D, DX);
        for (int l = 0; l < lanes && rc == 0; l++) {
            double dx[NX];
            memset(dx, 0xa5, sizeof dx);
            ops->deriv(self[l], t, x[l], u[l], &d[l], dx);
            for (int i = 0; i < nx && rc == 0; i++)
                if (memcmp(&dx[i], &DX[i * MQ_BATCH + l], sizeof dx[i]) != 0) {
                    CHECK(0, "%s: lane %d of %d, state %d (d %s/dt) at t = %.17g: batched "
                          "%a, alone %a", v->label, l, lanes, i, ops->states[i].name, t,
                          DX[i * MQ_BATCH + l], dx[i]);
                    rc = -1;
                }
            compared++;
        }
    }
    ops->batch_free(b);
    return rc;
}

/* Every variant: its lanes' batched derivative on 1 to MQ_BATCH lanes. */
static void test_variants(const mq_registry *reg)
{
    for (size_t k = 0; k < sizeof variants / sizeof *variants; k++) {
        const variant *v = &variants[k];
        const mq_component *c = component(reg, MQ_KIND_PLANT, v->plant);
        const mq_plant_ops *ops = c->ops.plant;
        CHECK(MQ_OPTIONAL(mq_plant_ops, ops, batch_new) && ops->batch_free && ops->deriv_batch,
              "%s: no batched ops", v->plant);
        if (!MQ_OPTIONAL(mq_plant_ops, ops, batch_new))
            continue;
        void *self[MQ_BATCH];
        mq_vehicle veh[MQ_BATCH];
        double onset[MQ_BATCH];
        for (int l = 0; l < MQ_BATCH; l++) {
            mq_params *p = lane_params(c, v, &onset[l]);
            self[l] = plant_new(c, p);
            ops->vehicle(self[l], &veh[l]);
            mq_params_free(p);
        }
        for (int lanes = MQ_BATCH; lanes >= 1; lanes--)
            if (compare_derivs(v, ops, self, veh, onset, lanes) != 0)
                break;
        for (int l = 0; l < MQ_BATCH; l++)
            ops->destroy(self[l]);
    }
    printf("deriv_batch: %zu variants, %lld lanes compared with deriv\n",
           sizeof variants / sizeof *variants, compared);
}

/* Two parameter sets of one plant whose lanes cannot share a batch. */
typedef struct {
    const char *label, *plant;
    setting a[SETTINGS], b[SETTINGS];
} difference;

static const difference differences[] = {
    { "quadrotor layouts x and plus", "quadrotor", { { 0 } }, { { "layout", "plus", 0 } } },
    { "quadrotor rotors first_order and ideal", "quadrotor", { { 0 } },
      { { "rotors", "ideal", 0 } } },
    { "hexarotor rotors first_order and ideal", "hexarotor", { { 0 } },
      { { "rotors", "ideal", 0 } } },
    { "quadrotor aerodynamics off and rotor drag", "quadrotor", { { 0 } },
      { { "rotor_drag", NULL, 0.05 } } },
    { "hexarotor aerodynamics off and body drag", "hexarotor", { { 0 } },
      { { "body_drag", NULL, 0.03 } } },
    { "octorotor aerodynamics off and both drags", "octorotor", { { 0 } },
      { { "rotor_drag", NULL, 0.05 }, { "body_drag", NULL, 0.03 } } },
    { "hexarotor rotor_tilt 0 and 20", "hexarotor", { { 0 } },
      { { "rotor_tilt", NULL, 20 } } },
    { "quadrotor faults none and loss", "quadrotor", { { 0 } }, { { "fault", "loss", 0 } } },
    { "quadrotor faults none and stuck", "quadrotor", { { 0 } },
      { { "fault", "stuck", 0 } } },
    { "hexarotor faults loss and stuck", "hexarotor", { { "fault", "loss", 0 } },
      { { "fault", "stuck", 0 } } },
    { "octorotor loss of rotor 1 and of rotor 2", "octorotor",
      { { "fault", "loss", 0 }, { "fault_rotor", NULL, 1 } },
      { { "fault", "loss", 0 }, { "fault_rotor", NULL, 2 } } },
};

/* batch_new of the instances of parameters a (na lanes first) then b. */
static int batches(const mq_component *c, const mq_params *a, int na, const mq_params *b,
                   int nb)
{
    void *self[MQ_BATCH];
    for (int l = 0; l < na + nb; l++)
        self[l] = plant_new(c, l < na ? a : b);
    void *batch = c->ops.plant->batch_new(self, na + nb);
    if (batch)
        c->ops.plant->batch_free(batch);
    for (int l = 0; l < na + nb; l++)
        c->ops.plant->destroy(self[l]);
    return batch != NULL;
}

/* Each difference: lanes alike batch, lanes unlike (the odd one first,
 * last, or one of two) do not. */
static void test_refusals(const mq_registry *reg)
{
    for (size_t k = 0; k < sizeof differences / sizeof *differences; k++) {
        const difference *f = &differences[k];
        const mq_component *c = component(reg, MQ_KIND_PLANT, f->plant);
        mq_params *a = mq_params_new(&c->schema), *b = mq_params_new(&c->schema);
        apply(a, f->a);
        apply(b, f->b);
        CHECK(batches(c, a, MQ_BATCH, b, 0) && batches(c, b, MQ_BATCH, a, 0),
              "%s: lanes alike refused", f->label);
        CHECK(!batches(c, a, 1, b, 1), "%s: two lanes batched", f->label);
        CHECK(!batches(c, b, 1, a, MQ_BATCH - 1), "%s: the first lane unlike the others "
              "batched", f->label);
        CHECK(!batches(c, a, MQ_BATCH - 1, b, 1), "%s: the last lane unlike the others "
              "batched", f->label);
        mq_params_free(a);
        mq_params_free(b);
    }
}

/* ---- ensembles: batches against one sample at a time ------------------------ */

/* The study of n Monte Carlo samples of model m on space, `batch` samples
 * a worker at once (0: the model's batches) on `threads` threads. */
static mq_study *ensemble(const mq_model *m, const mq_space *space, int n, int batch,
                          int threads)
{
    mq_plan plan;
    mq_plan_defaults(&plan);
    plan.kind = MQ_DESIGN_MC;
    plan.design_seed = 5;
    plan.seed = 3;
    plan.threads = threads;
    plan.batch = batch;
    mq_design d = { n, mq_space_dim(space), NULL, NULL, NULL };
    mq_study *s = NULL;
    mq_error err;
    if (mq_engine_run(m, space, &d, &plan, &s, NULL, &err) != MQ_OK) {
        fprintf(stderr, "engine: %s\n", err.msg);
        exit(2);
    }
    return s;
}

/* Output o of s as a message names it. */
static void output_name(const mq_study *s, int o, char *buf, size_t len)
{
    int nt = mq_study_times(s), series = mq_study_series(s) * nt;
    if (o < series)
        snprintf(buf, len, "%s at t = %g s", mq_study_series_name(s, o / nt),
                 mq_study_time(s, o % nt));
    else
        snprintf(buf, len, "%s", mq_study_scalar_name(s, o - series));
}

/* Whether texts a and b are alike, NULL read as "". */
static int same_text(const char *a, const char *b)
{
    return strcmp(a ? a : "", b ? b : "") == 0;
}

/* When the run of a failed sample ended, by its reason ("... at t = T s"). */
static double failure_time(const char *why)
{
    const char *at = strstr(why, "at t = "), *next;
    while (at && (next = strstr(at + 1, "at t = ")))
        at = next;
    return at ? strtod(at + strlen("at t = "), NULL) : -INFINITY;
}

/* Sample by sample, study b (run `how`) as study `alone`: states, reasons
 * and the bits of every output a sample has: all of a done one's, the
 * series a failed one recorded before it ended. */
static void compare_studies(const char *label, const char *how, const mq_study *alone,
                            const mq_study *b)
{
    int n = mq_study_samples(alone), no = mq_study_outputs(alone);
    CHECK(mq_study_samples(b) == n && mq_study_outputs(b) == no &&
          mq_study_times(b) == mq_study_times(alone),
          "%s, %s: %d samples of %d outputs, alone %d of %d", label, how, mq_study_samples(b),
          mq_study_outputs(b), n, no);
    if (mq_study_samples(b) != n || mq_study_outputs(b) != no)
        return;
    for (int i = 0; i < n; i++) {
        CHECK(mq_study_state(b, i) == mq_study_state(alone, i),
              "%s, %s: sample %d (lane %d of its batch): state %d, alone %d", label, how, i,
              i % MQ_BATCH, mq_study_state(b, i), mq_study_state(alone, i));
        CHECK(same_text(mq_study_reason(b, i), mq_study_reason(alone, i)),
              "%s, %s: sample %d (lane %d): reason '%s', alone '%s'", label, how, i,
              i % MQ_BATCH, mq_study_reason(b, i), mq_study_reason(alone, i));
        int failed = mq_study_state(alone, i) == -1, nt = mq_study_times(alone);
        double end = failed ? failure_time(mq_study_reason(alone, i)) : INFINITY;
        for (int o = 0; o < (failed ? mq_study_series(alone) * nt : no); o++) {
            if (!(mq_study_time(alone, o % nt) < end))
                continue;
            double y = mq_study_value(b, i, o), want = mq_study_value(alone, i, o);
            if (memcmp(&y, &want, sizeof y) != 0) {
                char name[128];
                output_name(alone, o, name, sizeof name);
                CHECK(0, "%s, %s: sample %d (lane %d), output %d (%s): %a, alone %a", label,
                      how, i, i % MQ_BATCH, o, name, y, want);
                break;
            }
        }
    }
}

/* Whether the plant (part MQ_PART_PLANT) or disturbance of spec's loop
 * batches the first samples of study s: their parameters resolved as the
 * bindings say, their instances handed to batch_new. 1 when it batches
 * them, 0 when it refuses, -1 when it offers no batches. */
static int part_batches(const mq_ensemble_spec *spec, const mq_study *s, int part)
{
    const mq_loop *loop = &spec->loop;
    int plant = part == MQ_PART_PLANT, j = part - MQ_PART_DISTURBANCE;
    const mq_component *c = plant ? loop->plant : loop->disturbance[j];
    const mq_params *nominal = plant ? loop->plant_params : loop->disturbance_params[j];
    void *(*batch_new)(void *const *, int) =
        plant ? MQ_OPTIONAL(mq_plant_ops, c->ops.plant, batch_new)
              : MQ_OPTIONAL(mq_disturbance_ops, c->ops.disturbance, batch_new);
    void (*batch_free)(void *) = plant ? c->ops.plant->batch_free : c->ops.disturbance->batch_free;
    void (*destroy)(void *) = plant ? c->ops.plant->destroy
                                    : MQ_OPTIONAL(mq_disturbance_ops, c->ops.disturbance, destroy);
    if (!batch_new)
        return -1;
    const mq_plant_ops *p = loop->plant->ops.plant;
    mq_env env = { .dt = mq_params_get(spec->settings, MQ_SIM_DT).v[0],
                   .duration = mq_params_get(spec->settings, MQ_SIM_DURATION).v[0],
                   .mission = loop->mission, .nx = p->nx, .nu = p->nu };
    int lanes = mq_study_samples(s) < MQ_BATCH ? mq_study_samples(s) : MQ_BATCH;
    void *self[MQ_BATCH];
    double x[mq_study_dim(s)];
    for (int l = 0; l < lanes; l++) {
        mq_params *own = mq_params_copy(nominal);
        mq_space_values(mq_study_space(s), mq_study_point(s, l), x);
        for (int k = 0; k < spec->nbindings; k++) {
            const mq_binding *bd = &spec->bindings[k];
            if (bd->part != part)
                continue;
            mq_value cur = mq_params_get(own, bd->param);
            double v[cur.n];
            memcpy(v, cur.v, sizeof(double) * (size_t)cur.n);
            v[bd->element] = bd->offset + (bd->scale == 0 ? 1 : bd->scale) * x[bd->input];
            mq_error err;
            CHECK(mq_params_set(own, bd->param, v, cur.n, &err) == MQ_OK, "%s", err.msg);
        }
        self[l] = instance_new(c, own, env);
        mq_params_free(own);
    }
    void *batch = batch_new(self, lanes);
    if (batch)
        batch_free(batch);
    for (int l = 0; destroy && l < lanes; l++)
        destroy(self[l]);
    return batch != NULL;
}

/* spec's n samples one at a time on one thread, in batches on one thread
 * and in batches on two: the same, bit for bit. Returns how many failed. */
static int check_ensemble(const char *label, const mq_ensemble_spec *spec, int n)
{
    mq_error err;
    mq_space *space = mq_space_new(spec->ninputs, spec->inputs, NULL, NULL, &err);
    mq_model *m = space ? mq_scenario_model_new(spec, NULL, &err) : NULL;
    if (!m) {
        fprintf(stderr, "%s: %s\n", label, err.msg);
        exit(2);
    }
    mq_study *alone = ensemble(m, space, n, 1, 1), *batched = ensemble(m, space, n, 0, 1),
             *two = ensemble(m, space, n, 0, 2);
    compare_studies(label, "in batches", alone, batched);
    compare_studies(label, "in batches on 2 threads", alone, two);
    CHECK(part_batches(spec, alone, MQ_PART_PLANT) == 1,
          "%s: the plant does not batch the first samples", label);
    char batched_parts[128] = "plant";
    for (int j = 0; j < spec->loop.ndisturbances; j++) {
        int batches = part_batches(spec, alone, MQ_PART_DISTURBANCE + j);
        CHECK(batches != 0, "%s: %s refuses to batch the first samples", label,
              spec->loop.disturbance[j]->name);
        if (batches == 1)
            snprintf(batched_parts + strlen(batched_parts),
                     sizeof batched_parts - strlen(batched_parts), ", %s",
                     spec->loop.disturbance[j]->name);
    }
    int failed = 0;
    for (int i = 0; i < n; i++)
        failed += mq_study_state(alone, i) == -1;
    printf("%-40s %2d samples: %2d done, %d failed; batched: %s\n", label, n,
           mq_study_done(alone), failed, batched_parts);
    mq_study_free(alone);
    mq_study_free(batched);
    mq_study_free(two);
    mq_model_free(m);
    mq_space_free(space);
    return failed;
}

/* The loop of an ensemble case and what it owns. Its random inputs are
 * uniform on [0, 1] unless a germ needs a standard normal, each bound to
 * one number as offset + scale X. */
enum { MAX_INPUTS = 16 };
typedef struct {
    mq_params *plant, *controller, *dist[MQ_MAX_DISTURBANCES], *sensor, *settings;
    mq_mission *mission;
    mq_dist inputs[MAX_INPUTS];
    mq_binding bindings[MAX_INPUTS];
    mq_ensemble_spec spec;
} scenario;

static const mq_registry *registry;

/* A scenario of plant `plant` (preset may be NULL) under controller
 * `controller` along a square at 1 m for `seconds` (dt = 1e-3), every
 * channel kept. */
static void scenario_init(scenario *sc, const char *plant, const char *preset,
                          const char *controller, double seconds)
{
    static const double wp[] = { 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 };
    memset(sc, 0, sizeof *sc);
    const mq_component *p = component(registry, MQ_KIND_PLANT, plant),
                       *c = component(registry, MQ_KIND_CONTROLLER, controller);
    sc->plant = params_of(p, preset);
    sc->controller = mq_params_new(&c->schema);
    sc->mission = mq_mission_new(wp, 4, 1.0, NULL, 0);
    sc->settings = sim_settings(1e-3, seconds, 100);
    sc->spec = (mq_ensemble_spec){
        .loop = { .plant = p, .plant_params = sc->plant, .controller = c,
                  .controller_params = sc->controller, .mission = sc->mission },
        .settings = sc->settings, .inputs = sc->inputs, .bindings = sc->bindings };
}

/* Disturbance `name` as the loop's next one. */
static mq_params *scenario_disturbance(scenario *sc, const char *name)
{
    int j = sc->spec.loop.ndisturbances++;
    const mq_component *d = component(registry, MQ_KIND_DISTURBANCE, name);
    sc->spec.loop.disturbance[j] = d;
    sc->dist[j] = mq_params_new(&d->schema);
    sc->spec.loop.disturbance_params[j] = sc->dist[j];
    return sc->dist[j];
}

static mq_params *scenario_sensor(scenario *sc, const char *name)
{
    const mq_component *s = component(registry, MQ_KIND_SENSOR, name);
    sc->spec.loop.sensor = s;
    sc->sensor = mq_params_new(&s->schema);
    sc->spec.loop.sensor_params = sc->sensor;
    return sc->sensor;
}

/* The parameters of part `part` of the scenario. */
static mq_params *part_params(const scenario *sc, int part)
{
    return part == MQ_PART_PLANT        ? sc->plant
           : part == MQ_PART_CONTROLLER ? sc->controller
           : part == MQ_PART_SENSOR     ? sc->sensor
                                        : sc->dist[part - MQ_PART_DISTURBANCE];
}

/* A new random input (uniform on [0, 1], or standard normal) bound to
 * element `element` of parameter `name` of part `part`: offset + scale X;
 * the nominal value, the engine's nominal run's, is its mean. */
static void bind(scenario *sc, int part, const char *name, int element, double offset,
                 double scale, int normal)
{
    if (sc->spec.ninputs == MAX_INPUTS) {
        fprintf(stderr, "bind %s: more than %d inputs\n", name, MAX_INPUTS);
        exit(2);
    }
    int k = sc->spec.ninputs++;
    mq_params *p = part_params(sc, part);
    int i = param_index(p, name);
    sc->inputs[k] = normal ? (mq_dist){ MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL }
                           : (mq_dist){ MQ_DIST_UNIFORM, 0, 1, 0, 0, MQ_GERM_UNIFORM };
    sc->bindings[k] = (mq_binding){ part, i, element, k, scale, offset };
    sc->spec.nbindings = sc->spec.ninputs;
    mq_value cur = mq_params_get(p, i);
    double v[cur.n];
    memcpy(v, cur.v, sizeof(double) * (size_t)cur.n);
    v[element] = offset + scale * (normal ? 0 : 0.5);
    set_param(p, name, cur.n, v);
}

/* The plant's mass and inertias a lane's own, within 10 %. */
static void bind_airframe(scenario *sc)
{
    double mass = mq_params_get(sc->plant, param_index(sc->plant, "mass")).v[0];
    double J[3];
    memcpy(J, mq_params_get(sc->plant, param_index(sc->plant, "inertia")).v, sizeof J);
    bind(sc, MQ_PART_PLANT, "mass", 0, 0.9 * mass, 0.2 * mass, 0);
    for (int i = 0; i < 3; i++)
        bind(sc, MQ_PART_PLANT, "inertia", i, 0.9 * J[i], 0.2 * J[i], 0);
}

static void scenario_free(scenario *sc)
{
    mq_params_free(sc->plant);
    mq_params_free(sc->controller);
    for (int j = 0; j < sc->spec.loop.ndisturbances; j++)
        mq_params_free(sc->dist[j]);
    mq_params_free(sc->sensor);
    mq_params_free(sc->settings);
    mq_mission_free(sc->mission);
}

/* The seed's mission: the MPC on the quadrotor under Eq. 27's gust, its
 * amplitudes and frequencies random; ten samples, the last batch of two. */
static void test_seed(void)
{
    scenario sc;
    scenario_init(&sc, "quadrotor", NULL, "mpc", 3);
    scenario_disturbance(&sc, "sine_gust");
    for (int k = 0; k < 3; k++) {
        bind(&sc, MQ_PART_DISTURBANCE, "amplitude", k, 0.2, 0.1, 1);
        bind(&sc, MQ_PART_DISTURBANCE, "frequency", k, MQ_PI, 0.3, 1);
    }
    bind_airframe(&sc);
    check_ensemble("seed: mpc, sine_gust", &sc.spec, 10);
    scenario_free(&sc);
}

/* Rotor losses of random severity and onset under the PID. */
static void test_rotor_loss(const char *plant, const char *layout, int rotor)
{
    scenario sc;
    scenario_init(&sc, plant, NULL, "pid", 3);
    apply(sc.plant, (setting[SETTINGS]){ { "layout", layout, 0 }, { "fault", "loss", 0 },
                                         { "fault_rotor", NULL, rotor } });
    bind(&sc, MQ_PART_PLANT, "fault_severity", 0, 0, 1, 0);
    bind(&sc, MQ_PART_PLANT, "fault_time", 0, 0.3, 2.2, 0);
    bind_airframe(&sc);
    char label[64];
    snprintf(label, sizeof label, "pid, %s %s, rotor %d loss", plant, layout, rotor);
    check_ensemble(label, &sc.spec, 9);
    scenario_free(&sc);
}

/* A dead rotor from a random onset, the floor 0.3 m below the mission:
 * runs that fail at different times beside runs whose rotor dies after
 * the end. */
static void test_dead_rotor(void)
{
    scenario sc;
    scenario_init(&sc, "quadrotor", NULL, "pid", 3);
    apply(sc.plant, (setting[SETTINGS]){ { "fault", "loss", 0 }, { "fault_rotor", NULL, 2 } });
    set_number(sc.settings, "floor", 0.7);
    double duration = mq_params_get(sc.settings, param_index(sc.settings, "duration")).v[0];
    bind(&sc, MQ_PART_PLANT, "fault_time", 0, 0.1, 1.6 * duration, 0);
    set_number(sc.plant, "fault_time", 1e3); /* the nominal run, which must complete */
    bind_airframe(&sc);
    mq_error err;
    mq_space *space = mq_space_new(sc.spec.ninputs, sc.inputs, NULL, NULL, &err);
    mq_model *m = mq_scenario_model_new(&sc.spec, NULL, &err);
    int n = 12;
    mq_study *s = ensemble(m, space, n, 1, 1);
    int below = 0, times = 0, mixed = 0;
    char first[MQ_ERRMSG_SIZE] = "";
    for (int i = 0; i < n; i += MQ_BATCH) { /* a batch whose lanes end apart */
        int done = 0, failed = 0;
        for (int l = i; l < n && l < i + MQ_BATCH; l++) {
            done += mq_study_state(s, l) == 1;
            failed += mq_study_state(s, l) == -1;
        }
        mixed += done > 0 && failed > 0;
    }
    for (int i = 0; i < n; i++) {
        const char *why = mq_study_reason(s, i);
        if (mq_study_state(s, i) != -1)
            continue;
        below += strstr(why, "below the floor") != NULL;
        if (!first[0])
            snprintf(first, sizeof first, "%s", why);
        times += strcmp(first, why) != 0;
    }
    CHECK(below >= 2 && times >= 1 && mixed >= 1,
          "a dead rotor: %d runs below the floor, %d done of %d, %d other reasons than the "
          "first failure's, %d batches of done and failed runs", below, mq_study_done(s), n,
          times, mixed);
    mq_study_free(s);
    mq_model_free(m);
    mq_space_free(space);
    check_ensemble("pid, quadrotor x, rotor 2 dead", &sc.spec, n);
    scenario_free(&sc);
}

/* Every built-in disturbance, on the quadrotor with aerodynamics (winds
 * act), and two at once. */
static void test_disturbances(void)
{
    static const char *const realisations[] = { "kl", "sines", "noise" };
    for (int k = 0; k < 2; k++) {
        scenario sc;
        scenario_init(&sc, "quadrotor", "ardrone2_aero", "pid", 2);
        mq_params *g = scenario_disturbance(&sc, "sine_gust");
        apply(g, (setting[SETTINGS]){ { "acts_on", k ? "torque" : "force", 0 } });
        for (int i = 0; i < 3; i++) {
            bind(&sc, MQ_PART_DISTURBANCE, "amplitude", i, -0.3 / (1 + 20 * k),
                 0.6 / (1 + 20 * k), 0);
            bind(&sc, MQ_PART_DISTURBANCE, "frequency", i, 1, 6, 0);
        }
        check_ensemble(k ? "sine_gust on the torque" : "sine_gust on the force", &sc.spec, 6);
        scenario_free(&sc);
    }
    static const char *const shapes[] = { "bump", "ramp" };
    for (int k = 0; k < 2; k++) {
        scenario sc;
        scenario_init(&sc, "quadrotor", "ardrone2_aero", "pid", 2);
        mq_params *c = scenario_disturbance(&sc, "one_cosine");
        apply(c, (setting[SETTINGS]){ { "shape", shapes[k], 0 } });
        bind(&sc, MQ_PART_DISTURBANCE, "amplitude", 0, 1, 4, 0);
        bind(&sc, MQ_PART_DISTURBANCE, "direction", 1, -1, 2, 0);
        bind(&sc, MQ_PART_DISTURBANCE, "start", 0, 0.1, 0.8, 0);
        bind(&sc, MQ_PART_DISTURBANCE, "duration", 0, 0.2, 1, 0);
        bind_airframe(&sc);
        char label[32];
        snprintf(label, sizeof label, "one_cosine %s", shapes[k]);
        check_ensemble(label, &sc.spec, 6);
        scenario_free(&sc);
    }
    {
        scenario sc;
        scenario_init(&sc, "quadrotor", "ardrone2_aero", "pid", 2);
        scenario_disturbance(&sc, "wind");
        for (int i = 0; i < 3; i++)
            bind(&sc, MQ_PART_DISTURBANCE, "velocity", i, -3, 6, 0);
        /* a start after the run's 2 s is refused: lanes that never run */
        bind(&sc, MQ_PART_DISTURBANCE, "start", 0, 0, 3, 0);
        CHECK(check_ensemble("wind, some starts refused", &sc.spec, 8) > 0,
              "no start refused");
        scenario_free(&sc);
    }
    for (int r = 0; r < 3; r++) {
        scenario sc;
        scenario_init(&sc, "quadrotor", "ardrone2_aero", "pid", 2);
        mq_params *d = scenario_disturbance(&sc, "dryden");
        apply(d, (setting[SETTINGS]){ { "realisation", realisations[r], 0 },
                                      { "modes", NULL, 2 } });
        for (int i = 0; r < 2 && i < (r == 0 ? 6 : 12); i++) /* 2 modes of 3 or 6 germs */
            bind(&sc, MQ_PART_DISTURBANCE, "xi", i, 0, 1, 1);
        for (int i = 0; i < 3; i++)
            bind(&sc, MQ_PART_DISTURBANCE, "sigma", i, 0.5, 1.5, 0);
        char label[32];
        snprintf(label, sizeof label, "dryden %s", realisations[r]);
        check_ensemble(label, &sc.spec, 6);
        scenario_free(&sc);
    }
    {
        scenario sc;
        scenario_init(&sc, "quadrotor", "ardrone2_aero", "pid", 2);
        scenario_disturbance(&sc, "sine_gust");
        mq_params *d = scenario_disturbance(&sc, "dryden");
        apply(d, (setting[SETTINGS]){ { "modes", NULL, 2 } });
        for (int i = 0; i < 3; i++)
            bind(&sc, MQ_PART_DISTURBANCE, "amplitude", i, -0.3, 0.6, 0);
        for (int i = 0; i < 6; i++)
            bind(&sc, MQ_PART_DISTURBANCE + 1, "xi", i, 0, 1, 1);
        check_ensemble("sine_gust and dryden kl", &sc.spec, 6);
        scenario_free(&sc);
    }
    { /* three winds: (a + b) + c is not (a + c) + b */
        scenario sc;
        scenario_init(&sc, "quadrotor", "ardrone2_aero", "pid", 2);
        mq_params *d = scenario_disturbance(&sc, "dryden");
        apply(d, (setting[SETTINGS]){ { "modes", NULL, 1 } });
        scenario_disturbance(&sc, "wind");
        scenario_disturbance(&sc, "one_cosine");
        for (int i = 0; i < 3; i++) {
            bind(&sc, MQ_PART_DISTURBANCE, "xi", i, 0, 1, 1);
            bind(&sc, MQ_PART_DISTURBANCE + 1, "velocity", i, -2, 4, 0);
        }
        bind(&sc, MQ_PART_DISTURBANCE + 2, "amplitude", 0, 1, 3, 0);
        check_ensemble("dryden kl, wind and one_cosine", &sc.spec, 6);
        scenario_free(&sc);
    }
    {
        scenario sc;
        scenario_init(&sc, "hexarotor", NULL, "pid", 2);
        apply(sc.plant, (setting[SETTINGS]){ { "rotor_drag", NULL, 0.03 },
                                             { "body_drag", NULL, 0.05 } });
        scenario_disturbance(&sc, "wind");
        scenario_disturbance(&sc, "one_cosine");
        for (int i = 0; i < 3; i++)
            bind(&sc, MQ_PART_DISTURBANCE, "velocity", i, -2, 4, 0);
        bind(&sc, MQ_PART_DISTURBANCE + 1, "amplitude", 0, 1, 3, 0);
        bind(&sc, MQ_PART_DISTURBANCE + 1, "start", 0, 0.2, 0.6, 0);
        bind_airframe(&sc);
        check_ensemble("wind and one_cosine, hexarotor", &sc.spec, 6);
        scenario_free(&sc);
    }
}

/* The sensors in the loop: their noise and the filter's. */
static void test_sensors(void)
{
    static const char *const sensors[] = { "noisy", "kalman" };
    for (int k = 0; k < 2; k++) {
        scenario sc;
        scenario_init(&sc, "quadrotor", NULL, "pid", 2);
        mq_params *s = scenario_sensor(&sc, sensors[k]);
        set_number(s, "rate", 100);
        for (int i = 0; i < 3; i++) {
            bind(&sc, MQ_PART_SENSOR, "position_std", i, 0.001, 0.02, 0);
            bind(&sc, MQ_PART_SENSOR, k ? "acceleration_std" : "attitude_std", i, 0.001, 0.01,
                 0);
        }
        bind(&sc, MQ_PART_SENSOR, "velocity_bias", 0, -0.05, 0.1, 0);
        bind_airframe(&sc);
        char label[32];
        snprintf(label, sizeof label, "pid seeing through %s", sensors[k]);
        check_ensemble(label, &sc.spec, 6);
        scenario_free(&sc);
    }
}

/* Open-loop speeds about hover and beyond w_max, on the quadrotor with
 * ideal rotors (openloop commands four rotors). */
static void test_openloop(void)
{
    scenario sc;
    scenario_init(&sc, "quadrotor", NULL, "openloop", 1);
    apply(sc.plant, (setting[SETTINGS]){ { "layout", "plus", 0 }, { "rotors", "ideal", 0 } });
    for (int i = 0; i < 4; i++)
        bind(&sc, MQ_PART_CONTROLLER, "speed", i, 300, 900, 0);
    bind_airframe(&sc);
    check_ensemble("openloop, quadrotor plus, ideal rotors", &sc.spec, 7);
    scenario_free(&sc);
}

int main(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    registry = reg;
    test_variants(reg);
    test_refusals(reg);
    test_seed();
    test_rotor_loss("hexarotor", "x", 1);
    test_rotor_loss("octorotor", "coaxial_x8", 3);
    test_dead_rotor();
    test_disturbances();
    test_sensors();
    test_openloop();
    mq_registry_free(reg);
    return check_report("test_batch");
}
