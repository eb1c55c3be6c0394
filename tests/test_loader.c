/*
 * test_loader.c - plugins: a good one loads and flies (its cubic force
 * evaluated at every RK4 stage, so the velocity is exact); ones of another
 * major ABI (also the layout of ABI 4) or a newer minor, one without the
 * entry symbol, one whose entry is data, and a file that is no shared
 * object are refused with messages that say why; a second load of the same
 * name too; an ops table shorter than the host's loads and gets the
 * defaults of the ops it lacks. A negative minor version, and a descriptor
 * with any pointer the registry follows missing (in its parameters or
 * presets), are refused naming the component and the field. A channel
 * named as a metric is refused naming the channel and the metric.
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "mavuq/mission.h"

static void test_good_plugin(mq_registry *reg)
{
    mq_error err;
    const mq_component *push = mq_registry_load(reg, PUSH_PLUGIN, &err);
    CHECK(push != NULL, "%s", err.msg);
    if (!push)
        return;
    CHECK(push == mq_registry_find(reg, MQ_KIND_DISTURBANCE, "push", &err), "find");
    CHECK_CONTAINS(mq_registry_origin(reg, mq_registry_count(reg) - 1), "push");

    const mq_component *quad = component(reg, MQ_KIND_PLANT, "quadrotor");
    const mq_component *ol = component(reg, MQ_KIND_CONTROLLER, "openloop");
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&ol->schema);
    mq_params *dp = mq_params_new(&push->schema);
    double f[3] = { 0.3, -0.2, 1.0 }, c[3] = { 0, 0, 0.5 }, rest[4] = { 0, 0, 0, 0 };
    set_param(pp, "rotor_speeds", 4, rest); /* no thrust: the push and gravity alone */
    set_param(dp, "force", 3, f);
    set_param(dp, "cubic", 3, c);
    mq_params *s = sim_settings(1e-3, 2, 100);
    mq_loop loop = { .plant = quad, .plant_params = pp, .controller = ol, .controller_params = cp,
                     .ndisturbances = 1, .disturbance = { push }, .disturbance_params = { dp } };
    mq_run *run = run_loop(&loop, s);
    double m = 0.429, g = 9.80665;
    for (int k = 0; k < mq_run_samples(run); k++) {
        double t = mq_run_time(run, k);
        /* v = int a dt with a = F(t)/m + g: Simpson's rule is exact on cubics */
        CHECK_NEAR(channel(run, k, "vz"), (f[2] / m - g) * t + c[2] * pow(t, 4) / (4 * m), 1e-9);
        CHECK_NEAR(channel(run, k, "vx"), f[0] / m * t, 1e-9);
        CHECK_NEAR(channel(run, k, "rx"), f[0] / m * t * t / 2, 1e-9);
        CHECK_NEAR(channel(run, k, "rz"),
                   (f[2] / m - g) * t * t / 2 + c[2] * pow(t, 5) / (20 * m), 1e-7);
    }
    mq_run_free(run);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(dp);
    mq_params_free(s);

    CHECK(mq_registry_load(reg, PUSH_PLUGIN, &err) == NULL, "second load accepted");
    CHECK_CONTAINS(err.msg, "already registered");
}

/* want, formatted, is in msg. */
static void expect_text(const char *msg, const char *fmt, int a, int b)
{
    char want[96];
    snprintf(want, sizeof want, fmt, a, b);
    CHECK_CONTAINS(msg, want);
}

static void test_refusals(mq_registry *reg)
{
    mq_error err;
    int before = mq_registry_count(reg);

    /* another major, naming both versions and what to do */
    CHECK(mq_registry_load(reg, WRONG_ABI_PLUGIN, &err) == NULL, "wrong ABI accepted");
    CHECK(err.code == MQ_ERR_PLUGIN, "code %d", err.code);
    expect_text(err.msg, "ABI version %d.0", MQ_ABI_MAJOR + 41, 0);
    expect_text(err.msg, "ABI version %d.%d", MQ_ABI_MAJOR, MQ_ABI_MINOR);
    CHECK_CONTAINS(err.msg, "same major version");
    CHECK_CONTAINS(err.msg, "rebuild the plugin");
    /* a plugin of ABI 4, whose descriptor has one number first */
    CHECK(mq_registry_load(reg, OLD_ABI_PLUGIN, &err) == NULL, "ABI 4 accepted");
    expect_text(err.msg, "built for plugin ABI version %d,", 4, 0);
    expect_text(err.msg, "ABI version %d.%d", MQ_ABI_MAJOR, MQ_ABI_MINOR);
    /* the host's major with a newer minor */
    CHECK(mq_registry_load(reg, NEWER_MINOR_PLUGIN, &err) == NULL, "newer minor accepted");
    expect_text(err.msg, "ABI version %d.%d, newer", MQ_ABI_MAJOR, MQ_ABI_MINOR + 1);
    CHECK_CONTAINS(err.msg, "update mavuq");

    /* a minor no header has */
    CHECK(mq_registry_load(reg, NEGATIVE_MINOR_PLUGIN, &err) == NULL, "minor -1 accepted");
    expect_text(err.msg, "abi_minor: expected a minor version 0 to %d", MQ_ABI_MINOR, 0);
    CHECK_CONTAINS(err.msg, "got -1");
    CHECK(strstr(err.msg, "newer") == NULL, "minor -1 called newer: %s", err.msg);
    /* a thrust controller's preset value without its numbers */
    CHECK(mq_registry_load(reg, NULL_PRESET_PLUGIN, &err) == NULL, "a NULL preset value");
    CHECK_CONTAINS(err.msg, "thrust_controller 'null_preset': preset 1 ('stiff'): "
                            "values[1].v ('gain'): expected an array of n numbers, got NULL "
                            "with n = 1");

    CHECK(mq_registry_load(reg, NO_ENTRY_PLUGIN, &err) == NULL, "no entry accepted");
    CHECK_CONTAINS(err.msg, "no entry symbol 'mavuq_plugin'");
    CHECK(mq_registry_load(reg, ENTRY_DATA_PLUGIN, &err) == NULL, "data entry accepted");
    CHECK_CONTAINS(err.msg, "is not a function");


    CHECK(mq_registry_load(reg, __FILE__, &err) == NULL, "a C file accepted");
    CHECK_CONTAINS(err.msg, "not a loadable shared object");

    CHECK(mq_registry_load(reg, "/nonexistent/plugin.so", &err) == NULL, "missing accepted");
    CHECK_CONTAINS(err.msg, "/nonexistent/plugin.so");

    CHECK(mq_registry_count(reg) == before, "a refused plugin was registered");
}

/* An ops table that ends before an optional op loads, and the generic
 * wrappers give the defaults: no capabilities, nothing to destroy. */
static void test_short_table(mq_registry *reg)
{
    mq_error err;
    const mq_component *c = mq_registry_load(reg, SHORT_OPS_PLUGIN, &err);
    CHECK(c != NULL, "%s", err.msg);
    if (!c)
        return;
    CHECK(c->ops.disturbance->size < sizeof(mq_disturbance_ops), "the table is not short");
    mq_params *p = mq_params_new(&c->schema);
    CHECK(mq_disturbance_capabilities(c, p, NULL, 0) == 0, "capabilities of a table without them");
    mq_instance *in = make_disturbance(c, p, 1e-3, 1, 0);
    double x[16] = { 0 };
    CHECK(eval_disturbance(c, in, 0.5, x).force[2] == 0.25, "eval");
    mq_instance_free(in); /* no destroy op: the default frees nothing of the plugin's */
    mq_params_free(p);

    /* a size below the required part, or above the host's, is refused */
    mq_disturbance_ops tiny = *c->ops.disturbance, huge = *c->ops.disturbance;
    tiny.size = offsetof(mq_disturbance_ops, eval);
    huge.size = sizeof huge + 8;
    mq_component tc = *c, hc = *c;
    tc.name = "tiny";
    tc.ops.disturbance = &tiny;
    hc.name = "huge";
    hc.ops.disturbance = &huge;
    CHECK(mq_registry_add(reg, &tc, "test", &err) != MQ_OK, "a table without eval accepted");
    CHECK_CONTAINS(err.msg, "ops.disturbance.size");
    CHECK(mq_registry_add(reg, &hc, "test", &err) != MQ_OK, "a table above the host's accepted");
    CHECK_CONTAINS(err.msg, "ops.disturbance.size");
}

/* A plugin built against the header of ABI 5.0 loads into this host (a
 * later minor) and runs: its force along z gives r_z = (F/m - g) t^2/2. */
static void test_lower_minor(mq_registry *reg)
{
    mq_error err;
    const mq_component *c = mq_registry_load(reg, ABI50_PLUGIN, &err);
    CHECK(c != NULL, "%s", err.msg);
    if (!c)
        return;
    CHECK(c->abi_major == 5 && c->abi_minor == 0 && MQ_ABI_MINOR > 0,
          "built for %d.%d, host %d.%d", c->abi_major, c->abi_minor, MQ_ABI_MAJOR, MQ_ABI_MINOR);
    const mq_component *quad = component(reg, MQ_KIND_PLANT, "quadrotor");
    const mq_component *ol = component(reg, MQ_KIND_CONTROLLER, "openloop");
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&ol->schema);
    mq_params *dp = mq_params_new(&c->schema), *s = sim_settings(1e-3, 1, 100);
    double rest[4] = { 0, 0, 0, 0 };
    set_param(pp, "rotor_speeds", 4, rest); /* no thrust: the push and gravity alone */
    mq_loop loop = { .plant = quad, .plant_params = pp, .controller = ol, .controller_params = cp,
                     .ndisturbances = 1, .disturbance = { c }, .disturbance_params = { dp } };
    mq_run *run = run_loop(&loop, s);
    double t = mq_run_time(run, mq_run_samples(run) - 1);
    CHECK_NEAR(channel(run, mq_run_samples(run) - 1, "rz"), (0.5 / 0.429 - 9.80665) * t * t / 2,
               1e-9);
    mq_run_free(run);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(dp);
    mq_params_free(s);
}

/* A plant of ABI 5.10 describes no rotors: the host zeroes what lies past
 * its description, fills in the seed's x quadrotor from its fields, and
 * the MPC flies it, its rotors' thrusts k_f w^2 summing to its thrust
 * command. */
static void test_plant_before_rotors(mq_registry *reg)
{
    mq_error err;
    const mq_component *c = mq_registry_load(reg, PLANT510_PLUGIN, &err);
    CHECK(c != NULL, "%s", err.msg);
    if (!c)
        return;
    mq_params *pp = mq_params_new(&c->schema);
    mq_env env = { .dt = 1e-3, .duration = 1 };
    mq_instance *in = mq_instance_new(c, pp, &env, &err);
    mq_vehicle v;
    memset(&v, 0xff, sizeof v);
    CHECK(in && mq_plant_vehicle(in, &v) == 0, "plant510 describes its vehicle");
    CHECK(v.nrotors == 4, "nrotors %d, 4 filled in", v.nrotors);
    double a = 0.1785 / sqrt(2.0);
    CHECK_NEAR(v.rotor[0].position[0], a, 1e-15);
    CHECK_NEAR(v.rotor[0].position[1], a, 1e-15);
    CHECK(v.rotor[0].spin == -1 && v.rotor[1].spin == 1, "rotor 1 clockwise, 2 not");
    CHECK(v.rotor[4].k_f == 0, "past the rotors: zero, not what the buffer held");
    mq_instance_free(in);
    const mq_component *mpc = component(reg, MQ_KIND_CONTROLLER, "mpc");
    mq_params *cp = mq_params_new(&mpc->schema), *s = sim_settings(1e-3, 0.1, 100);
    char msg[256];
    mq_mission *m = mq_mission_new((const double[]){ 0, 0, 1, 0, 1, 1 }, 2, 1, msg, sizeof msg);
    CHECK(m != NULL, "%s", msg);
    mq_loop loop = { .plant = c, .plant_params = pp, .controller = mpc, .controller_params = cp,
                     .mission = m };
    mq_run *run = run_loop(&loop, s);
    CHECK(mq_run_get_status(run) == MQ_RUN_COMPLETED, "%s", mq_run_reason(run));
    double total = 0;
    for (int i = 1; i <= 4; i++) {
        char name[16];
        snprintf(name, sizeof name, "u%d", i);
        total += 8.050e-6 * pow(channel(run, 1, name), 2);
    }
    CHECK_NEAR(total, channel(run, 1, "thrust_cmd"), 1e-12);
    mq_run_free(run);
    mq_mission_free(m);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(s);
}

static void *no_create(const mq_component *c, const mq_value *p, const mq_env *env, char *err,
                       size_t errlen)
{
    (void)c, (void)p, (void)env, (void)err, (void)errlen;
    return NULL;
}

static int no_eval(void *self, double t, const double *x, mq_wrench *out, char *err,
                   size_t errlen)
{
    (void)self, (void)t, (void)x, (void)out, (void)err, (void)errlen;
    return 0;
}

static void *no_fit(const mq_component *c, const mq_value *o, const mq_fit_data *d,
                    mq_fit_report *r, char *err, size_t errlen)
{
    (void)c, (void)o, (void)d, (void)r, (void)err, (void)errlen;
    return NULL;
}

static void no_surrogate_eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    (void)self, (void)n, (void)xi, (void)k0, (void)nk, (void)out;
}

/* The registry checks identifiers, not the names a program reads itself:
 * a component called "define" and parameters called "preset" or "samples"
 * register; a program's own check (mq_registry_set_check) refuses them
 * before they are registered, with its message. */
static mq_errcode refuse_samples(void *ctx, const mq_component *c, mq_error *err)
{
    ++*(int *)ctx;
    for (int i = 0; i < c->schema.nparams; i++)
        if (strcmp(c->schema.params[i].name, "samples") == 0)
            return mq_error_set(err, MQ_ERR_PLUGIN, "'%s' takes 'samples', this program's",
                                c->name);
    return MQ_OK;
}

static void test_program_check(mq_registry *reg)
{
    static const mq_param preset[] = {
        { "preset", MQ_NUMBER, 1, 0, NULL, 0, 0, 1, 0, "", NULL, "shadowed" },
    };
    static const mq_param samples[] = {
        { "samples", MQ_NUMBER, 1, 0, NULL, 0, 0, 1, 0, "", NULL, "shadowed" },
    };
    static const mq_disturbance_ops dops = { .size = sizeof dops, .create = no_create,
                                             .eval = no_eval };
    static const mq_surrogate_ops sops = { .size = sizeof sops, .family = "none",
                                           .fit = no_fit, .eval = no_surrogate_eval };
    static const mq_component gust = {
        MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "gust_p", "1",
        "a disturbance with a parameter 'preset'", { preset, 1, NULL, 0 },
        { .disturbance = &dops }, NULL,
    };
    static const mq_component fit = {
        MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "fit_s", "1",
        "a method with an option 'samples'", { samples, 1, NULL, 0 }, { .surrogate = &sops },
        NULL,
    };
    static const mq_component gust_s = {
        MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "gust_s", "1",
        "a disturbance may have 'samples'", { samples, 1, NULL, 0 }, { .disturbance = &dops },
        NULL,
    };
    mq_error err;
    CHECK(mq_registry_add(reg, &gust, "test", &err) == MQ_OK, "a parameter named preset: %s",
          err.msg);
    CHECK(mq_registry_load(reg, SHADOW_PLUGIN, &err) != NULL, "a component named define: %s",
          err.msg);
    int asked = 0, count = mq_registry_count(reg);
    mq_registry_set_check(reg, refuse_samples, &asked);
    CHECK(mq_registry_add(reg, &fit, "test", &err) != MQ_OK, "an option named samples");
    CHECK_CONTAINS(err.msg, "'fit_s' takes 'samples', this program's");
    CHECK(mq_registry_count(reg) == count, "a refused component was registered");
    CHECK(mq_registry_add(reg, &gust_s, "test", &err) == MQ_ERR_PLUGIN, "gust_s refused too");
    mq_registry_set_check(reg, NULL, NULL);
    CHECK(mq_registry_add(reg, &gust_s, "test", &err) == MQ_OK, "%s", err.msg);
    CHECK(asked == 2, "the check was asked %d times", asked);
}

/* Every pointer of a schema the registry follows, missing in turn from
 * an otherwise good disturbance: each refused naming the component and the
 * field, for every kind alike; the good one registers (in a registry of
 * its own, which does not outlive it). */
static void test_descriptor_pointers(void)
{
    static const mq_disturbance_ops dops = { .size = sizeof dops, .create = no_create,
                                             .eval = no_eval };
    static const double two[1] = { 2 };
    enum { GOOD, PARAM_NAME, PARAM_UNIT, PARAM_DOC, CHOICES, PRESETS, PRESET_NAME, PRESET_DOC,
           VALUES, VALUE_PARAM, VALUE_V, VALUE_COUNT, NVALUES, CASES };
    static const char *const want[CASES] = {
        NULL,
        "parameter name '(null)' is not an identifier",
        "parameter 'k' has no unit",
        "parameter 'k' has no doc line",
        "choice parameter 'shape' lists no choices",
        "schema.presets: expected an array of npresets presets, got NULL with npresets = 1",
        "preset 1 ('(null)'): name: expected an identifier, got NULL",
        "preset 1 ('soft'): doc: expected a doc line, got NULL",
        "preset 1 ('soft'): values: expected an array of nvalues values, got NULL with "
        "nvalues = 1",
        "preset 1 ('soft'): values[1].param: expected a parameter name, got NULL",
        "preset 1 ('soft'): values[1].v ('k'): expected an array of n numbers, got NULL",
        "preset 1 ('soft'): values[1].v ('k'): expected an array of n numbers, got one with "
        "n = -1",
        "preset 1 ('soft'): values: expected an array of nvalues values, got one with "
        "nvalues = -2",
    };
    for (int c = 0; c < CASES; c++) {
        mq_param p[2] = {
            { "k", MQ_NUMBER, 1, 1, NULL, 0, 0, 10, 0, "N/m", NULL, "a stiffness" },
            { "shape", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "round|flat", "a shape" },
        };
        mq_preset_value v = { "k", two, 1 };
        mq_preset pr = { "soft", "a softer stiffness", &v, 1 };
        mq_schema schema = { p, 2, &pr, 1 };
        p[0].name = c == PARAM_NAME ? NULL : p[0].name;
        p[0].unit = c == PARAM_UNIT ? NULL : p[0].unit;
        p[0].doc = c == PARAM_DOC ? NULL : p[0].doc;
        p[1].choices = c == CHOICES ? NULL : p[1].choices;
        schema.presets = c == PRESETS ? NULL : schema.presets;
        pr.name = c == PRESET_NAME ? NULL : pr.name;
        pr.doc = c == PRESET_DOC ? NULL : pr.doc;
        pr.values = c == VALUES ? NULL : pr.values;
        pr.nvalues = c == NVALUES ? -2 : pr.nvalues;
        v.param = c == VALUE_PARAM ? NULL : v.param;
        v.v = c == VALUE_V ? NULL : v.v;
        v.n = c == VALUE_COUNT ? -1 : v.n;
        char name[32];
        snprintf(name, sizeof name, "pointers%d", c);
        mq_component d = { MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, name, "1",
                           "a disturbance missing a pointer", schema, { .disturbance = &dops },
                           NULL };
        mq_error err;
        mq_registry *reg = mq_registry_new(NULL);
        mq_errcode rc = mq_registry_add(reg, &d, "test", &err);
        mq_registry_free(reg);
        if (c == GOOD) {
            CHECK(rc == MQ_OK, "the good descriptor: %s", err.msg);
            continue;
        }
        CHECK(rc == MQ_ERR_PLUGIN, "case %d accepted", c);
        CHECK_CONTAINS(err.msg, name);
        CHECK_CONTAINS(err.msg, want[c]);
    }
}

/* A plant input and a controller signal named as metrics: each refused,
 * naming the component, the channel and the metric; the same descriptors
 * with other names register. */
static void test_metric_names(mq_registry *reg)
{
    mq_error err;
    const mq_component *quad = mq_registry_find(reg, MQ_KIND_PLANT, "quadrotor", &err);
    const mq_component *mpc = mq_registry_find(reg, MQ_KIND_CONTROLLER, "mpc", &err);
    CHECK(quad && mpc, "the built-ins: %s", err.msg);
    if (!quad || !mpc)
        return;
    const mq_plant_ops *qo = quad->ops.plant;
    const mq_controller_ops *co = mpc->ops.controller;
    CHECK(qo->nu >= 2 && co->nsignals >= 3, "the built-ins' channels");
    /* static: the registry keeps pointers to what it registers */
    static mq_channel inputs[16], signals[16];
    static mq_plant_ops po;
    static mq_controller_ops cops;
    static mq_component plant, ctrl;
    memcpy(inputs, qo->inputs, sizeof *inputs * (size_t)qo->nu);
    memcpy(signals, co->signals, sizeof *signals * (size_t)co->nsignals);
    inputs[1].name = "rmse_z";
    signals[2].name = "max_thrust";
    po = *qo;
    cops = *co;
    po.inputs = inputs;
    cops.signals = signals;
    plant = *quad;
    ctrl = *mpc;
    plant.name = "named_plant";
    plant.ops.plant = &po;
    ctrl.name = "named_controller";
    ctrl.ops.controller = &cops;
    CHECK(mq_registry_add(reg, &plant, "test", &err) == MQ_ERR_PLUGIN, "a plant input rmse_z");
    CHECK_CONTAINS(err.msg, "plant 'named_plant': inputs[2] ('rmse_z')");
    CHECK_CONTAINS(err.msg, "the metric 'rmse_z'");
    CHECK(mq_registry_add(reg, &ctrl, "test", &err) == MQ_ERR_PLUGIN, "a signal max_thrust");
    CHECK_CONTAINS(err.msg, "controller 'named_controller': signals[3] ('max_thrust')");
    CHECK_CONTAINS(err.msg, "the metric 'max_thrust'");
    inputs[1].name = "rotor_cmd2";
    signals[2].name = "thrust_peak";
    CHECK(mq_registry_add(reg, &plant, "test", &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_registry_add(reg, &ctrl, "test", &err) == MQ_OK, "%s", err.msg);
}

int main(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    CHECK(reg != NULL, "registry");
    mq_error err;
    CHECK(mq_registry_find(reg, MQ_KIND_PLANT, "quadrotr", &err) == NULL, "typo found");
    CHECK_CONTAINS(err.msg, "did you mean 'quadrotor'");
    test_good_plugin(reg);
    test_refusals(reg);
    test_short_table(reg);
    test_lower_minor(reg);
    test_plant_before_rotors(reg);
    test_program_check(reg);
    test_descriptor_pointers();
    test_metric_names(reg);
    mq_registry_free(reg);
    return check_report("test_loader");
}
