/*
 * test_params.c - parameter sets: defaults, every kind of bad value refused
 * with a message naming the field, what was expected and what was given,
 * suggestions for unknown names, presets, required values, malformed
 * schemas (refused by the registry's gate, as a plugin's would be), and the
 * simulation settings.
 */
#include <math.h>

#include "check.h"
#include "fixture.h"

static const double two[2] = { 1, 2 };
static const double rows[3] = { 0, 1, 2 };
static const double heavy[1] = { 5 };
static const mq_preset_value heavy_values[] = { { "mass", heavy, 1 } };
static const mq_preset presets[] = { { "heavy", "a heavier one", heavy_values, 1 } };

static const mq_param params[] = {
    { "mass", MQ_NUMBER, 1, 1.5, NULL, 0, 0, 10, MQ_MIN_OPEN, "kg", NULL, "mass" },
    { "count", MQ_INTEGER, 1, 3, NULL, 0, 1, 8, 0, "", NULL, "a count" },
    { "pair", MQ_VECTOR, 2, 0, two, 0, -5, 5, 0, "m", NULL, "two numbers" },
    { "rows", MQ_TABLE, 3, 0, rows, 3, 0, 100, 0, "", NULL, "rows of three" },
    { "variant", MQ_CHOICE, 1, 1, NULL, 0, 0, 1, 0, "", "corrected|seed", "which variant" },
    { "needed", MQ_NUMBER, 1, 0, NULL, 0, -1, 1, MQ_REQUIRED, "s", NULL, "must be given" },
};
static const mq_schema schema = { params, 6, presets, 1 };

static void *no_instance(const mq_component *c, const mq_value *p, const mq_env *env, char *err,
                         size_t errlen)
{
    (void)c, (void)p, (void)env, (void)err, (void)errlen;
    return NULL;
}

static int no_wrench(void *self, double t, const double *x, mq_wrench *out, char *err,
                     size_t errlen)
{
    (void)self, (void)t, (void)x, (void)out, (void)err, (void)errlen;
    return 0;
}

/* What the registry says of a disturbance with this schema. */
static mq_errcode validate(const mq_schema *s, mq_error *err)
{
    static const mq_disturbance_ops ops = { .size = sizeof ops, .create = no_instance,
                                            .eval = no_wrench };
    mq_component c = { MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_DISTURBANCE, "schema_test", "0",
                       "a schema under test", *s, { .disturbance = &ops }, NULL };
    mq_registry *reg = mq_registry_new(NULL);
    mq_errcode rc = mq_registry_add(reg, &c, "test", err);
    mq_registry_free(reg);
    return rc;
}

static void expect_error(mq_errcode rc, const mq_error *err, const char *a, const char *b,
                         const char *c)
{
    CHECK(rc != MQ_OK, "accepted (wanted an error with '%s')", a);
    if (rc == MQ_OK)
        return;
    CHECK_CONTAINS(err->msg, a);
    if (b)
        CHECK_CONTAINS(err->msg, b);
    if (c)
        CHECK_CONTAINS(err->msg, c);
}

static void test_defaults_and_values(void)
{
    mq_error err;
    CHECK(validate(&schema, &err) == MQ_OK, "%s", err.msg);
    mq_params *p = mq_params_new(&schema);
    CHECK(mq_params_get(p, 0).v[0] == 1.5, "mass default");
    CHECK(mq_params_get(p, 2).n == 2 && mq_params_get(p, 2).v[1] == 2, "pair default");
    CHECK(mq_params_get(p, 3).n == 3, "rows default");
    CHECK(mq_params_get(p, 4).v[0] == 1, "variant default");

    double x = 0;
    expect_error(mq_params_set(p, 0, &x, 1, &err), &err, "mass", "in (0, 10] kg", "got 0");
    x = -1;
    expect_error(mq_params_set(p, 0, &x, 1, &err), &err, "mass", "got -1", NULL);
    x = NAN;
    expect_error(mq_params_set(p, 0, &x, 1, &err), &err, "mass", "got nan", NULL);
    x = INFINITY;
    expect_error(mq_params_set(p, 0, &x, 1, &err), &err, "mass", "got inf", NULL);
    x = 10;
    CHECK(mq_params_set(p, 0, &x, 1, &err) == MQ_OK, "mass = 10 is in (0, 10]");
    x = 2.5;
    expect_error(mq_params_set(p, 1, &x, 1, &err), &err, "count", "whole number in [1, 8]",
                 "got 2.5");
    double three[3] = { 1, 2, 3 };
    expect_error(mq_params_set(p, 2, three, 3, &err), &err, "pair", "expected 2 numbers",
                 "got 3");
    double bad[2] = { 1, 7 };
    expect_error(mq_params_set(p, 2, bad, 2, &err), &err, "pair[2]", "in [-5, 5] m", "got 7");
    CHECK(mq_params_get(p, 2).v[1] == 2, "a refused value changed the parameter");
    expect_error(mq_params_set(p, 3, three, 2, &err), &err, "rows", "rows of 3", NULL);
    double six[6] = { 0, 1, 2, 3, 4, 5 };
    CHECK(mq_params_set(p, 3, six, 6, &err) == MQ_OK, "two rows");
    CHECK(mq_params_set(p, 3, NULL, 0, &err) == MQ_OK, "no rows");
    expect_error(mq_params_set_choice(p, 4, "corected", &err), &err, "variant",
                 "'corrected', 'seed'", "did you mean 'corrected'");
    CHECK(mq_params_set_choice(p, 4, "corrected", &err) == MQ_OK && mq_params_get(p, 4).v[0] == 0,
          "choice by name");
    expect_error(mq_params_index(p, "mas", &err) < 0 ? MQ_ERR_NOTFOUND : MQ_OK, &err,
                 "no parameter 'mas'", "did you mean 'mass'", NULL);
    expect_error(mq_params_index(p, "zzzzzz", &err) < 0 ? MQ_ERR_NOTFOUND : MQ_OK, &err,
                 "no parameter 'zzzzzz'", NULL, NULL);
    CHECK(strstr(err.msg, "did you mean") == NULL, "a far name got a suggestion: %s", err.msg);

    expect_error(mq_params_check_complete(p, &err), &err, "needed", "required", NULL);
    x = 0.5;
    CHECK(mq_params_set(p, 5, &x, 1, &err) == MQ_OK, "needed");
    CHECK(mq_params_check_complete(p, &err) == MQ_OK, "%s", err.msg);

    CHECK(mq_params_apply_preset(p, "heavy", &err) == MQ_OK && mq_params_get(p, 0).v[0] == 5,
          "preset");
    expect_error(mq_params_apply_preset(p, "hevy", &err), &err, "preset", "did you mean 'heavy'",
                 NULL);
    mq_params_free(p);
}

/* mq_suggest_name: a typo of one of the names gives its index; a word
 * far from every name, none. */
static void test_suggest_name(void)
{
    static const char *const names[] = { "points", "bandwidth", "at", "max_evaluations" };
    CHECK(mq_suggest_name("pionts", names, 4) == 0, "a swap of two letters is one edit");
    CHECK(mq_suggest_name("BANDWITH", names, 4) == 1, "case is ignored, one letter missing");
    CHECK(mq_suggest_name("ta", names, 4) == 2, "a short word: one edit");
    CHECK(mq_suggest_name("max_evalutions", names, 4) == 3, "a long word: a few edits");
    CHECK(mq_suggest_name("colour", names, 4) == -1, "nothing near colour");
    CHECK(mq_suggest_name("xy", names, 4) == -1, "two edits are too many in a short word");
    CHECK(mq_suggest_name("points", names, 0) == -1, "no names, no suggestion");
}

static void test_bad_schemas(void)
{
    mq_error err;
    mq_param dup[2] = { params[0], params[0] };
    mq_schema s1 = { dup, 2, NULL, 0 };
    expect_error(validate(&s1, &err), &err, "listed twice", NULL, NULL);
    mq_param baddef = params[0];
    baddef.def = -1;
    mq_schema s2 = { &baddef, 1, NULL, 0 };
    expect_error(validate(&s2, &err), &err, "bad default", "mass", NULL);
    mq_param badname = params[0];
    badname.name = "2fast";
    mq_schema s3 = { &badname, 1, NULL, 0 };
    expect_error(validate(&s3, &err), &err, "not an identifier", NULL, NULL);
    /* sizes a descriptor could ask for are capped before anything is allocated */
    mq_param huge = { "v", MQ_VECTOR, 100000000, 0, NULL, 0, -1, 1, 0, "", NULL, "huge" };
    mq_schema s4 = { &huge, 1, NULL, 0 };
    expect_error(validate(&s4, &err), &err, "has size 100000000", "expected 1 to", NULL);
    mq_schema s5 = { params, 100000, NULL, 0 };
    expect_error(validate(&s5, &err), &err, "100000 parameters", "at most", NULL);
}

static void test_sim_settings(void)
{
    mq_error err;
    mq_params *s = mq_params_new(mq_sim_schema());
    double x = 0;
    expect_error(mq_params_set(s, MQ_SIM_DT, &x, 1, &err), &err, "dt", "in (0, 1] s", "got 0");
    x = -1;
    expect_error(mq_params_set(s, MQ_SIM_DURATION, &x, 1, &err), &err, "duration", "got -1",
                 NULL);
    x = 1e9;
    expect_error(mq_params_set(s, MQ_SIM_DURATION, &x, 1, &err), &err, "duration", "1e+06",
                 NULL);

    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *quad = component(reg, MQ_KIND_PLANT, "quadrotor");
    const mq_component *ol = component(reg, MQ_KIND_CONTROLLER, "openloop");
    mq_params *pp = mq_params_new(&quad->schema), *cp = mq_params_new(&ol->schema);
    mq_loop loop = { .plant = quad, .plant_params = pp, .controller = ol, .controller_params = cp };
    mq_run *run;
    expect_error(mq_sim_run(&loop, s, NULL, &run, &err), &err, "duration", "required", NULL);
    CHECK(run == NULL, "a run despite an error");
    set_number(s, "duration", 1);
    set_number(s, "output_rate", 300);
    expect_error(mq_sim_run(&loop, s, NULL, &run, &err), &err, "output_rate", "whole number",
                 "300");
    set_number(s, "output_rate", 5000);
    expect_error(mq_sim_run(&loop, s, NULL, &run, &err), &err, "output_rate", "at most", NULL);
    set_number(s, "output_rate", 1000);
    set_number(s, "duration", 9e5);
    expect_error(mq_sim_run(&loop, s, NULL, &run, &err), &err, "duration", "GiB", "limit");
    set_number(s, "duration", 0.0105);
    CHECK(mq_sim_run(&loop, s, NULL, &run, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_run_samples(run) == 12, "samples %d (t = 0 .. 0.011 by 1 ms)", mq_run_samples(run));
    CHECK_NEAR(mq_run_time(run, 11), 0.011, 1e-15);
    mq_run_free(run);

    /* a raised interrupt flag ends the run at once, keeping what it recorded */
    volatile sig_atomic_t stop = 1;
    CHECK(mq_sim_run(&loop, s, &stop, &run, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_run_get_status(run) == MQ_RUN_INTERRUPTED, "status %d", mq_run_get_status(run));
    CHECK(mq_run_samples(run) == 1, "samples %d", mq_run_samples(run));
    CHECK_CONTAINS(mq_run_reason(run), "interrupted at t = 0");
    mq_run_free(run);

    /* a plant parameter the plant itself refuses */
    double att[3] = { 0, 90, 0 };
    set_param(pp, "attitude", 3, att);
    expect_error(mq_sim_run(&loop, s, NULL, &run, &err), &err, "quadrotor", "attitude[2]",
                 "got 90");
    /* parameters of the wrong component */
    mq_loop swapped = { .plant = quad, .plant_params = cp, .controller = ol,
                        .controller_params = cp };
    expect_error(mq_sim_run(&swapped, s, NULL, &run, &err), &err, "plant", "not those", NULL);
    mq_params_free(pp);
    mq_params_free(cp);
    mq_params_free(s);
    mq_registry_free(reg);
}

int main(void)
{
    test_defaults_and_values();
    test_suggest_name();
    test_bad_schemas();
    test_sim_settings();
    return check_report("test_params");
}
