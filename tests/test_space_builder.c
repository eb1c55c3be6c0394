/*
 * test_space_builder.c - the space of a study built from its inputs'
 * places, through the public API alone: inputs in the order first given,
 * one per key; default names by the rule of places (a number, a vector's
 * element, a table's cell, the mission's, a disturbance listed beside
 * another of its component, none), a name given winning; bindings as
 * given; copulas assembled into a block-diagonal correlation (the factor
 * times its transpose gives it back) with normal germs for the inputs
 * correlated; and the refusals, each naming the field, what was expected
 * and what was given, after which the builder is as it was.
 */
#include <stdlib.h>

#include "check.h"
#include "mavuq/engine.h"
#include "mavuq/uq.h"

static const mq_dist normal01 = { MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL };
static const mq_dist normal_mass = { MQ_DIST_NORMAL, 0.429, 0.02, 0, 0, MQ_GERM_NORMAL };
static const mq_dist uniform = { MQ_DIST_UNIFORM, 1, 3, 0, 0, MQ_GERM_UNIFORM };
static const mq_dist lognormal = { MQ_DIST_LOGNORMAL, 0, 0.5, 0, 0, MQ_GERM_NORMAL };

/* The parameter sets of a loop and the loop itself. */
typedef struct {
    mq_registry *reg;
    mq_params *plant, *controller, *disturbance[3];
    mq_mission *mission;
    mq_loop loop;
} fixture;

static const mq_component *find(const fixture *f, mq_kind kind, const char *name)
{
    mq_error err;
    const mq_component *c = mq_registry_find(f->reg, kind, name, &err);
    CHECK(c != NULL, "%s", err.msg);
    return c;
}

/* quadrotor, openloop, the disturbances named (n of them; the same name
 * twice: two entries of one component) and a mission of three points. */
static void fixture_open(fixture *f, int n, const char *const *disturbances)
{
    memset(f, 0, sizeof *f);
    f->reg = mq_registry_new(NULL);
    const mq_component *plant = find(f, MQ_KIND_PLANT, "quadrotor"),
                       *controller = find(f, MQ_KIND_CONTROLLER, "openloop");
    f->plant = mq_params_new(&plant->schema);
    f->controller = mq_params_new(&controller->schema);
    const double points[] = { 0, 0, 1, 1, 0, 1, 1, 1, 1 };
    f->mission = mq_mission_new(points, 3, 1, NULL, 0);
    f->loop = (mq_loop){ .plant = plant, .plant_params = f->plant, .controller = controller,
                         .controller_params = f->controller, .ndisturbances = n,
                         .mission = f->mission };
    for (int j = 0; j < n; j++) {
        const mq_component *c = find(f, MQ_KIND_DISTURBANCE, disturbances[j]);
        f->disturbance[j] = mq_params_new(&c->schema);
        f->loop.disturbance[j] = c;
        f->loop.disturbance_params[j] = f->disturbance[j];
    }
}

static void fixture_close(fixture *f)
{
    mq_params_free(f->plant);
    mq_params_free(f->controller);
    for (int j = 0; j < f->loop.ndisturbances; j++)
        mq_params_free(f->disturbance[j]);
    mq_mission_free(f->mission);
    mq_registry_free(f->reg);
}

/* The index of parameter `name` of part p's parameters. */
static int param(const mq_params *p, const char *name)
{
    mq_error err;
    int i = mq_params_index(p, name, &err);
    CHECK(i >= 0, "%s", err.msg);
    return i;
}

static void check_names(const mq_space *s, int d, const char *const *want)
{
    CHECK(mq_space_dim(s) == d, "got %d inputs, want %d", mq_space_dim(s), d);
    for (int k = 0; k < d && k < mq_space_dim(s); k++)
        CHECK(strcmp(mq_space_name(s, k), want[k]) == 0, "input %d: got '%s', want '%s'", k + 1,
              mq_space_name(s, k), want[k]);
}

/* Order of first appearance, one input per key, the names of each kind of
 * place, a given name, the bindings, and a space an ensemble takes. */
static void test_places(void)
{
    static const char *const one[] = { "sine_gust" };
    fixture f;
    fixture_open(&f, 1, one);
    mq_error err;
    mq_space_builder *b = mq_space_builder_new(&f.loop, &err);
    int mass, amp, wind, speed, point, again;
    int mass_i = param(f.plant, "mass"), amp_i = param(f.disturbance[0], "amplitude");
    int freq_i = param(f.disturbance[0], "frequency"), ctrl_i = param(f.controller, "speed");
    CHECK(mq_space_builder_bind(b, &mass, &normal_mass, NULL, MQ_PART_PLANT, mass_i, 0, 1, 0,
                                &err) == 0, "%s", err.msg);
    CHECK(mq_space_builder_bind(b, &amp, &uniform, "", MQ_PART_DISTURBANCE, amp_i, 1, 1, 0,
                                &err) == 1, "%s", err.msg);
    /* the mass again, through 0.2 + 0.1 X, in the controller: still input 0 */
    CHECK(mq_space_builder_bind(b, &mass, &normal_mass, NULL, MQ_PART_CONTROLLER, ctrl_i, 2,
                                0.1, 0.2, &err) == 0, "%s", err.msg);
    CHECK(mq_space_builder_bind(b, &wind, &lognormal, "wind", MQ_PART_DISTURBANCE, freq_i, 0, 1,
                                0, &err) == 2, "%s", err.msg);
    CHECK(mq_space_builder_bind(b, &speed, &uniform, NULL, MQ_PART_MISSION, MQ_MISSION_SPEED, 0,
                                1, 0, &err) == 3, "%s", err.msg);
    /* element 5 of the waypoints' table of 3 columns: row 2, column 3 */
    CHECK(mq_space_builder_bind(b, &point, &normal01, NULL, MQ_PART_MISSION,
                                MQ_MISSION_WAYPOINTS, 5, 1, 0, &err) == 4, "%s", err.msg);
    /* an input of no place, after the others: x6 */
    CHECK(mq_space_builder_input(b, &again, &uniform, NULL, &err) == 5, "%s", err.msg);
    CHECK(mq_space_builder_input(b, &amp, &normal01, "other", &err) == 1, "a key again");
    mq_binding *bindings = NULL;
    int n = -1;
    mq_space *s = mq_space_builder_finish(b, &bindings, &n, &err);
    CHECK(s != NULL, "%s", err.msg);
    static const char *const want[] = { "quadrotor.mass", "sine_gust.amplitude[2]", "wind",
                                        "mission.speed", "mission.waypoints[2][3]", "x6" };
    check_names(s, 6, want);
    CHECK(mq_space_dist(s, 1)->kind == MQ_DIST_UNIFORM, "input 2 keeps its first distribution");
    CHECK(mq_space_dists(s)[0].p1 == 0.429 && mq_space_dists(s)[2].kind == MQ_DIST_LOGNORMAL,
          "the distributions in order");
    CHECK(strcmp(mq_space_names(s)[2], "wind") == 0, "names array");
    CHECK(mq_space_correlation(s) == NULL, "independent inputs have no correlation");
    CHECK(mq_space_germ(s, 1) == MQ_GERM_UNIFORM && mq_space_germ(s, 0) == MQ_GERM_NORMAL,
          "own germs");
    const mq_binding expect[] = {
        { MQ_PART_PLANT, mass_i, 0, 0, 1, 0 },
        { MQ_PART_DISTURBANCE, amp_i, 1, 1, 1, 0 },
        { MQ_PART_CONTROLLER, ctrl_i, 2, 0, 0.1, 0.2 },
        { MQ_PART_DISTURBANCE, freq_i, 0, 2, 1, 0 },
        { MQ_PART_MISSION, MQ_MISSION_SPEED, 0, 3, 1, 0 },
        { MQ_PART_MISSION, MQ_MISSION_WAYPOINTS, 5, 4, 1, 0 },
    };
    CHECK(n == 6, "got %d bindings, want 6", n);
    for (int k = 0; bindings && k < n && k < 6; k++)
        CHECK(bindings[k].part == expect[k].part && bindings[k].param == expect[k].param &&
              bindings[k].element == expect[k].element && bindings[k].input == expect[k].input &&
              bindings[k].scale == expect[k].scale && bindings[k].offset == expect[k].offset,
              "binding %d: part %d param %d element %d input %d %g %g", k + 1,
              bindings[k].part, bindings[k].param, bindings[k].element, bindings[k].input,
              bindings[k].scale, bindings[k].offset);
    /* what an ensemble of the loop takes: its model accepts these bindings */
    mq_ensemble_spec spec = { .loop = f.loop, .ninputs = mq_space_dim(s),
                              .inputs = mq_space_dists(s), .input_names = mq_space_names(s),
                              .correlation = mq_space_correlation(s), .nbindings = n,
                              .bindings = bindings };
    mq_model *m = mq_scenario_model_new(&spec, NULL, &err);
    CHECK(m != NULL, "%s", err.msg);
    mq_model_free(m);
    free(bindings);
    mq_space_free(s);
    mq_space_builder_free(b);
    fixture_close(&f);
}

/* Two disturbances of one component are told apart by their entry; one
 * of another component and one entry listed twice are not. */
static void test_disturbance_entries(void)
{
    static const char *const three[] = { "sine_gust", "dryden", "sine_gust" };
    fixture f;
    fixture_open(&f, 3, three);
    mq_error err;
    mq_space_builder *b = mq_space_builder_new(&f.loop, &err);
    int keys[3];
    int amp = param(f.disturbance[0], "amplitude"), xi = param(f.disturbance[1], "xi");
    CHECK(mq_space_builder_bind(b, &keys[0], &uniform, NULL, MQ_PART_DISTURBANCE, amp, 0, 1, 0,
                                &err) == 0, "%s", err.msg);
    CHECK(mq_space_builder_bind(b, &keys[1], &normal01, NULL, MQ_PART_DISTURBANCE + 1, xi, 3, 1,
                                0, &err) == 1, "%s", err.msg);
    CHECK(mq_space_builder_bind(b, &keys[2], &uniform, NULL, MQ_PART_DISTURBANCE + 2, amp, 2, 1,
                                0, &err) == 2, "%s", err.msg);
    mq_space *s = mq_space_builder_finish(b, NULL, NULL, &err);
    static const char *const want[] = { "disturbance[1].sine_gust.amplitude[1]", "dryden.xi[4]",
                                        "disturbance[3].sine_gust.amplitude[3]" };
    CHECK(s != NULL, "%s", err.msg);
    if (s)
        check_names(s, 3, want);
    mq_space_free(s);
    mq_space_builder_free(b);
    /* the same entry twice (one parameter set): no entry number */
    f.loop.disturbance_params[2] = f.disturbance[0];
    b = mq_space_builder_new(&f.loop, &err);
    CHECK(mq_space_builder_bind(b, &keys[0], &uniform, NULL, MQ_PART_DISTURBANCE + 2, amp, 0, 1,
                                0, &err) == 0, "%s", err.msg);
    s = mq_space_builder_finish(b, NULL, NULL, &err);
    static const char *const same[] = { "sine_gust.amplitude[1]" };
    if (s)
        check_names(s, 1, same);
    mq_space_free(s);
    mq_space_builder_free(b);
    f.loop.disturbance_params[2] = f.disturbance[2];
    fixture_close(&f);
}

/* The factor L of s's correlation R: L L' = R, L lower triangular. */
static void check_factor(const mq_space *s)
{
    int d = mq_space_dim(s);
    const double *R = mq_space_correlation(s), *L = mq_space_factor(s);
    CHECK(R && L, "no correlation");
    for (int i = 0; R && L && i < d; i++)
        for (int j = 0; j < d; j++) {
            double sum = 0;
            for (int k = 0; k < d; k++)
                sum += L[i * d + k] * L[j * d + k];
            CHECK_NEAR(sum, R[i * d + j], 1e-15);
            CHECK(j <= i || L[i * d + j] == 0, "L[%d][%d] above the diagonal", i, j);
        }
}

/* Two copulas make a block-diagonal correlation of their blocks, the
 * inputs of a copula take its submatrix, the correlated inputs normal
 * germs, and the order of the calls does not matter. */
static void test_copulas(void)
{
    int a, b, c, x, y, absent, lone;
    /* {a, c} at 0.5; {b, absent, x, y}: of it the space holds b, x, y */
    const void *first[] = { &a, &c }, *second[] = { &b, &absent, &x, &y };
    const double R1[] = { 1, 0.5, 0.5, 1 };
    const double R2[] = {
        1,   0.3, 0.2,  -0.4,
        0.3, 1,   0.1,  0.25,
        0.2, 0.1, 1,    0,
        -0.4, 0.25, 0, 1,
    };
    mq_error err;
    for (int late = 0; late < 2; late++) {
        mq_space_builder *sb = mq_space_builder_new(NULL, &err);
        if (!late) {
            CHECK(mq_space_builder_correlate(sb, 2, first, R1, &err) == MQ_OK, "%s", err.msg);
            CHECK(mq_space_builder_correlate(sb, 4, second, R2, &err) == MQ_OK, "%s", err.msg);
        }
        const void *order[] = { &a, &b, &lone, &c, &x, &y };
        const mq_dist *dists[] = { &normal01, &uniform, &uniform, &lognormal, &uniform,
                                   &normal_mass };
        for (int k = 0; k < 6; k++)
            CHECK(mq_space_builder_input(sb, order[k], dists[k], NULL, &err) == k, "%s",
                  err.msg);
        if (late) {
            CHECK(mq_space_builder_correlate(sb, 4, second, R2, &err) == MQ_OK, "%s", err.msg);
            CHECK(mq_space_builder_correlate(sb, 2, first, R1, &err) == MQ_OK, "%s", err.msg);
        }
        mq_space *s = mq_space_builder_finish(sb, NULL, NULL, &err);
        CHECK(s != NULL, "%s", err.msg);
        if (!s) {
            mq_space_builder_free(sb);
            continue;
        }
        /* inputs a b lone c x y: blocks {a, c} and {b, x, y} of the given R */
        const double want[36] = {
            1,   0,    0, 0.5, 0,   0,
            0,   1,    0, 0,   0.2, -0.4,
            0,   0,    1, 0,   0,   0,
            0.5, 0,    0, 1,   0,   0,
            0,   0.2,  0, 0,   1,   0,
            0,   -0.4, 0, 0,   0,   1,
        };
        const double *R = mq_space_correlation(s);
        for (int i = 0; R && i < 36; i++)
            CHECK(R[i] == want[i], "R[%d][%d] = %g, want %g", i / 6 + 1, i % 6 + 1, R[i],
                  want[i]);
        check_factor(s);
        /* correlated: normal germs; lone, of no copula: its own */
        CHECK(mq_space_germ(s, 1) == MQ_GERM_NORMAL && mq_space_germ(s, 4) == MQ_GERM_NORMAL,
              "uniform inputs in a copula take normal germs");
        CHECK(mq_space_germ(s, 2) == MQ_GERM_UNIFORM, "an input of no copula keeps its germ");
        static const char *const names[] = { "x1", "x2", "x3", "x4", "x5", "x6" };
        check_names(s, 6, names);
        mq_space_free(s);
        mq_space_builder_free(sb);
    }
    /* a copula of which the space holds one input: independent inputs */
    mq_space_builder *sb = mq_space_builder_new(NULL, &err);
    CHECK(mq_space_builder_correlate(sb, 2, first, R1, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_space_builder_input(sb, &a, &uniform, NULL, &err) == 0, "%s", err.msg);
    mq_space *s = mq_space_builder_finish(sb, NULL, NULL, &err);
    CHECK(s && mq_space_correlation(s) == NULL && mq_space_germ(s, 0) == MQ_GERM_UNIFORM,
          "one input of a copula alone is independent");
    mq_space_free(s);
    mq_space_builder_free(sb);
}

/* err holds each of the needles (NULL ends them). */
static void check_message(const mq_error *err, const char *const *needles)
{
    for (int k = 0; needles[k]; k++)
        CHECK_CONTAINS(err->msg, needles[k]);
}

/* The call refused (refused: its result's test) with a message holding
 * each of the strings after it. */
#define REFUSED_AS(refused, call, ...)                                        \
    do {                                                                      \
        static const char *const needles[] = { __VA_ARGS__, NULL };           \
        err.msg[0] = 0;                                                       \
        CHECK(refused(call), "accepted: %s", #call);                          \
        check_message(&err, needles);                                         \
    } while (0)
#define NO_INDEX(i) ((i) < 0)
#define NOT_OK(rc) ((rc) != MQ_OK)
#define REFUSED(call, ...) REFUSED_AS(NO_INDEX, call, __VA_ARGS__)
#define REFUSED_RC(call, ...) REFUSED_AS(NOT_OK, call, __VA_ARGS__)

/* Refusals name the field, what was expected and what was given, and
 * leave the builder as it was. */
static void test_refusals(void)
{
    static const char *const one[] = { "dryden" };
    fixture f;
    fixture_open(&f, 1, one);
    mq_error err;
    mq_space_builder *b = mq_space_builder_new(&f.loop, &err);
    int g1, g2, g3, k1, k2;
    int xi = param(f.disturbance[0], "xi"), mass = param(f.plant, "mass");
    const mq_dist wide = { MQ_DIST_NORMAL, 0, 2, 0, 0, MQ_GERM_NORMAL };
    const mq_dist bad = { MQ_DIST_NORMAL, 0, -1, 0, 0, MQ_GERM_NORMAL };
    /* parameters of germs take a standard normal itself, independent */
    REFUSED(mq_space_builder_bind(b, &g1, &wide, NULL, MQ_PART_DISTURBANCE, xi, 0, 1, 0, &err),
            "dryden.xi[1]", "expected a standard-normal germ", "got normal(0, 2)");
    REFUSED(mq_space_builder_bind(b, &g1, &normal01, NULL, MQ_PART_DISTURBANCE, xi, 1, 2, 0,
                                  &err), "dryden.xi[2]", "got 2 * normal(0, 1)");
    REFUSED(mq_space_builder_bind(b, &g1, &uniform, NULL, MQ_PART_DISTURBANCE, xi, 1, 1, 0.5,
                                  &err), "got 0.5 + uniform(1, 3)");
    CHECK(mq_space_builder_bind(b, &g1, &normal01, NULL, MQ_PART_DISTURBANCE, xi, 0, 0, 0,
                                &err) == 0, "a standard normal (scale 0 is 1): %s", err.msg);
    const void *with_g1[] = { &k1, &g1 }, *with_g2[] = { &g2, &k2 };
    const double R[] = { 1, 0.3, 0.3, 1 };
    REFUSED_RC(mq_space_builder_correlate(b, 2, with_g1, R, &err), "copula 1: keys[2]",
            "dryden.xi[1]", "expected an input of no parameter of germs");
    CHECK(mq_space_builder_correlate(b, 2, with_g2, R, &err) == MQ_OK, "%s", err.msg);
    REFUSED(mq_space_builder_bind(b, &g2, &normal01, NULL, MQ_PART_DISTURBANCE, xi, 1, 1, 0,
                                  &err), "dryden.xi[2]", "expected independent standard-normal "
            "germs", "got one in a copula (copula 1)");
    /* copulas: a correlation matrix, keys of no other copula, each once */
    const double not_one[] = { 1, 1.5, 1.5, 1 }, asymmetric[] = { 1, 0.2, 0.1, 1 };
    const void *fresh[] = { &g3, &k1 }, *twice[] = { &g3, &g3 }, *none[] = { &g3, NULL };
    REFUSED_RC(mq_space_builder_correlate(b, 2, fresh, not_one, &err), "copula 2", "R[1][2]",
            "expected a correlation strictly between -1 and 1, got 1.5");
    REFUSED_RC(mq_space_builder_correlate(b, 2, fresh, asymmetric, &err), "copula 2",
            "expected a symmetric matrix");
    REFUSED_RC(mq_space_builder_correlate(b, 2, with_g2, R, &err), "copula 2: keys[1]",
            "got one of copula 1");
    REFUSED_RC(mq_space_builder_correlate(b, 2, twice, R, &err), "copula 2: keys[2]",
            "got the same");
    REFUSED_RC(mq_space_builder_correlate(b, 2, none, R, &err), "copula 2: keys[2]", "got NULL");
    REFUSED_RC(mq_space_builder_correlate(b, 0, none, R, &err), "copula 2: m",
            "expected at least 1 input, got 0");
    REFUSED_RC(mq_space_builder_correlate(b, 2, fresh, NULL, &err),
               "copula 2: R: expected an array, got NULL");
    /* places of the loop */
    REFUSED(mq_space_builder_bind(b, &k1, &uniform, NULL, MQ_PART_DISTURBANCE + 1, 0, 0, 1, 0,
                                  &err), "part: expected a part of the loop", "got part 3");
    REFUSED(mq_space_builder_bind(b, &k1, &uniform, NULL, MQ_PART_PLANT, 999, 0, 1, 0, &err),
            "param: expected a parameter of part 0", "got 999");
    REFUSED(mq_space_builder_bind(b, &k1, &uniform, NULL, MQ_PART_PLANT, mass, 1, 1, 0, &err),
            "element: expected an element of parameter 'mass'", "0 to 0, got 1");
    REFUSED(mq_space_builder_bind(b, NULL, &uniform, NULL, MQ_PART_PLANT, mass, 0, 1, 0, &err),
            "key: expected an input's identity, got NULL");
    REFUSED(mq_space_builder_bind(b, &k1, &bad, NULL, MQ_PART_PLANT, mass, 0, 1, 0, &err),
            "quadrotor.mass: sigma");
    REFUSED(mq_space_builder_bind(b, &k1, NULL, NULL, MQ_PART_PLANT, mass, 0, 1, 0, &err),
            "quadrotor.mass: dist: expected the distribution of a new input, got NULL");
    REFUSED(mq_space_builder_input(b, &k1, &bad, "named", &err), "named: sigma");
    /* the builder is as it was: one input, one binding, copula 1 */
    mq_binding *bindings = NULL;
    int n = -1;
    mq_space *s = mq_space_builder_finish(b, &bindings, &n, &err);
    CHECK(s && mq_space_dim(s) == 1 && n == 1 && mq_space_correlation(s) == NULL,
          "after the refusals: %d inputs, %d bindings", s ? mq_space_dim(s) : -1, n);
    free(bindings);
    mq_space_free(s);
    mq_space_builder_free(b);
    /* a builder of no loop binds nothing */
    b = mq_space_builder_new(NULL, &err);
    REFUSED(mq_space_builder_bind(b, &k1, &uniform, NULL, MQ_PART_PLANT, 0, 0, 1, 0, &err),
            "part: expected a builder of a loop's inputs");
    REFUSED(mq_space_builder_input(b, NULL, &uniform, NULL, &err),
            "key: expected an input's identity, got NULL");
    mq_space_builder_free(b);
    mq_space_builder_free(NULL);
    fixture_close(&f);
}

int main(void)
{
    test_places();
    test_disturbance_entries();
    test_copulas();
    test_refusals();
    return check_report("test_space_builder");
}
