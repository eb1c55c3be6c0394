/*
 * test_disturbances.c - the steady wind and the discrete 1-cosine gust of
 * MIL-F-8785C against their definitions: the wind's step at start; the
 * bump's zeros, peak, length, symmetry, direction and area V_m d / 2 on a
 * fine scan; the ramp's rise to V_m and hold; and bad inputs refused, by the
 * schema or at create, with messages naming the field, what was expected and
 * what was given. (The seed's sine_gust is checked in test_thrust.c.)
 */
#include <float.h>
#include <math.h>

#include "check.h"
#include "fixture.h"

static const double state[16]; /* the disturbances here do not read the state */

/* Component i of the wind that instance self of c gives at t; the force and
 * torque must be zero. */
static double wind_at(const mq_component *c, void *self, double t, int i)
{
    mq_wrench w = eval_disturbance(c, self, t, state);
    for (int k = 0; k < 3; k++)
        CHECK(w.force[k] == 0 && w.torque[k] == 0, "%s at t = %g: force or torque %d set",
              c->name, t, k);
    return w.wind[i];
}

/* Setting parameter `name` of p to x is refused with a message holding a and b. */
static void expect_set_refused(mq_params *p, const char *name, double x, const char *a,
                               const char *b)
{
    mq_error err;
    mq_errcode rc = mq_params_set(p, mq_params_index(p, name, NULL), &x, 1, &err);
    CHECK(rc != MQ_OK, "%s = %g accepted", name, x);
    if (rc == MQ_OK)
        return;
    CHECK_CONTAINS(err.msg, a);
    CHECK_CONTAINS(err.msg, b);
}

/* c refuses parameters p at create for a run of `duration` s, with a
 * message holding a and b. */
static void expect_create_refused(const mq_component *c, const mq_params *p, double duration,
                                  const char *a, const char *b)
{
    mq_error err;
    mq_instance *self = try_disturbance(c, p, 1e-3, duration, 0, &err);
    CHECK(!self, "%s accepted for a %g s run (wanted an error with '%s')", c->name, duration, a);
    if (self) {
        mq_instance_free(self);
        return;
    }
    CHECK_CONTAINS(err.msg, a);
    CHECK_CONTAINS(err.msg, b);
}

/* Still air before start, exactly `velocity` from start on. */
static void test_wind(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *c = component(reg, MQ_KIND_DISTURBANCE, "wind");
    mq_params *p = mq_params_new(&c->schema);
    const double v[3] = { 2, -1, 0.5 };
    set_param(p, "velocity", 3, v);
    set_number(p, "start", 3);
    void *self = make_disturbance(c, p, 1e-3, 10, 0);
    const double before[] = { 0, 1.5, 2.999, nextafter(3, 0) }, after[] = { 3, 3.001, 7, 10 };
    for (int k = 0; k < 4; k++)
        for (int i = 0; i < 3; i++) {
            CHECK(wind_at(c, self, before[k], i) == 0, "wind[%d] at t = %.17g", i, before[k]);
            CHECK(wind_at(c, self, after[k], i) == v[i], "wind[%d] at t = %g", i, after[k]);
        }
    mq_instance_free(self);

    set_number(p, "start", 10); /* at the very end of the run: accepted */
    self = make_disturbance(c, p, 1e-3, 10, 0);
    CHECK(wind_at(c, self, 10, 0) == v[0], "wind at the end");
    mq_instance_free(self);
    set_number(p, "start", 20);
    expect_create_refused(c, p, 15, "start: expected a time within the run's 15 s", "got 20 s");
    expect_set_refused(p, "start", -1, "start", "got -1");
    mq_error err;
    const double too_fast[3] = { 0, 150, 0 };
    CHECK(mq_params_set(p, mq_params_index(p, "velocity", NULL), too_fast, 3, &err) != MQ_OK,
          "velocity of 150 m/s accepted");
    CHECK_CONTAINS(err.msg, "velocity[2]");
    mq_params_free(p);
    mq_registry_free(reg);
}

/* The bump (V_m / 2)(1 - cos(2 pi (t - start) / d)) for V_m = 3 m/s, start =
 * 1 s, d = 2 s (the defaults), on a scan of step h over a 5 s run. */
static void test_bump(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *c = component(reg, MQ_KIND_DISTURBANCE, "one_cosine");
    mq_params *p = mq_params_new(&c->schema);
    const double vm = 3, start = 1, d = 2, mid = start + d / 2, end = start + d;
    mq_value dir = mq_params_get(p, mq_params_index(p, "direction", NULL));
    CHECK(mq_params_get(p, mq_params_index(p, "amplitude", NULL)).v[0] == vm &&
              mq_params_get(p, mq_params_index(p, "start", NULL)).v[0] == start &&
              mq_params_get(p, mq_params_index(p, "duration", NULL)).v[0] == d &&
              mq_params_get(p, mq_params_index(p, "shape", NULL)).v[0] == 0 &&
              dir.v[0] == 1 && dir.v[1] == 0 && dir.v[2] == 0,
          "defaults: amplitude 3, start 1, duration 2, shape bump, direction {1, 0, 0}");
    void *self = make_disturbance(c, p, 1e-3, 5, 0);

    CHECK_NEAR(wind_at(c, self, mid, 0), vm, 1e-12);
    CHECK_NEAR(wind_at(c, self, start, 0), 0, 1e-12);
    CHECK_NEAR(wind_at(c, self, end, 0), 0, 1e-12);

    const double h = 1e-4;
    double peak = -1, t_peak = 0, first = NAN, last = NAN;
    for (int k = 0; k * h <= 5; k++) {
        double t = k * h, w = wind_at(c, self, t, 0);
        CHECK(wind_at(c, self, t, 1) == 0 && wind_at(c, self, t, 2) == 0, "off-axis at %g", t);
        if (t < start || t > end)
            CHECK(w == 0, "gust outside [start, start + d] at t = %.17g: %g", t, w);
        if (w > peak)
            peak = w, t_peak = t;
        if (w > 1e-12) {
            if (isnan(first))
                first = t;
            last = t;
        }
    }
    CHECK(peak <= vm + 1e-12, "the scan's maximum %.17g exceeds V_m", peak);
    CHECK(fabs(t_peak - mid) <= h, "maximum at t = %g, not mid-gust", t_peak);
    /* each sample above zero stands for one step of the gust's length */
    double measured = last - first + h;
    CHECK_NEAR(measured, d, h + 1e-9);

    double asym = 0;
    for (int k = 1; k * h <= d / 2; k++)
        asym = fmax(asym, fabs(wind_at(c, self, mid + k * h, 0) - wind_at(c, self, mid - k * h, 0)));
    CHECK(asym <= 1e-12, "asymmetry about mid-gust %.3g", asym);

    /* the trapezoid rule is exact for a whole period of a cosine: only
     * rounding remains, so a tight tolerance */
    const int n = 1000;
    double area = 0;
    for (int k = 0; k <= n; k++)
        area += (k == 0 || k == n ? 0.5 : 1) * wind_at(c, self, start + k * d / n, 0);
    area *= d / n;
    CHECK_NEAR(area, vm * d / 2, 1e-10 * vm * d);
    printf("one_cosine bump: max %.15g m/s at t = %.4f s, above 1e-12 m/s for %.4f s "
           "(scan step %g s), area %.12f m (V_m d / 2 = %.12f m)\n",
           peak, t_peak, measured, h, area, vm * d / 2);
    mq_instance_free(self);

    /* a direction {3, 4, 0} is normalised: a 5 m/s gust peaks at {3, 4, 0} */
    const double dir345[3] = { 3, 4, 0 }, want[3] = { 3, 4, 0 };
    set_param(p, "direction", 3, dir345);
    set_number(p, "amplitude", 5);
    self = make_disturbance(c, p, 1e-3, 5, 0);
    for (int i = 0; i < 3; i++)
        CHECK_NEAR(wind_at(c, self, mid, i), want[i], 1e-12);
    mq_instance_free(self);

    /* a function of its parameters alone: fit for a surrogate's sample */
    CHECK(mq_disturbance_capabilities(c, p, NULL, 0) == 0, "capabilities %#x of a function of its "
          "parameters", mq_disturbance_capabilities(c, p, NULL, 0));
    mq_params_free(p);
    mq_registry_free(reg);
}

/* The ramp (V_m / 2)(1 - cos(pi (t - start) / d)) up to start + d, V_m
 * after: monotone, V_m / 2 half-way, V_m at start + d and held. */
static void test_ramp(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *c = component(reg, MQ_KIND_DISTURBANCE, "one_cosine");
    mq_params *p = mq_params_new(&c->schema);
    mq_error err;
    CHECK(mq_params_set_choice(p, mq_params_index(p, "shape", NULL), "ramp", &err) == MQ_OK,
          "%s", err.msg);
    const double vm = 3, start = 1, d = 2, end = start + d, h = 1e-4;
    void *self = make_disturbance(c, p, 1e-3, 10, 0);
    CHECK_NEAR(wind_at(c, self, start + d / 2, 0), vm / 2, 1e-12);
    CHECK_NEAR(wind_at(c, self, end, 0), vm, 1e-12);
    double prev = 0;
    for (int k = 0; k * h <= 10; k++) {
        double t = k * h, w = wind_at(c, self, t, 0);
        if (t < start)
            CHECK(w == 0, "ramp before start at t = %.17g: %g", t, w);
        else if (t <= end)
            CHECK(w >= prev - 4 * DBL_EPSILON * vm, "ramp falls at t = %.17g: %.17g < %.17g", t,
                  w, prev);
        else
            CHECK(w == vm, "ramp not held at V_m at t = %.17g: %.17g", t, w);
        prev = w;
    }
    CHECK(wind_at(c, self, 1e3, 0) == vm, "ramp not held at V_m long after");
    mq_instance_free(self);
    mq_params_free(p);
    mq_registry_free(reg);
}

static void test_one_cosine_refusals(void)
{
    mq_registry *reg = mq_registry_new(NULL);
    const mq_component *c = component(reg, MQ_KIND_DISTURBANCE, "one_cosine");
    mq_params *p = mq_params_new(&c->schema);
    expect_set_refused(p, "amplitude", -1, "amplitude: expected a number in [0,", "got -1");
    expect_set_refused(p, "duration", 0, "duration: expected a number in (0,", "got 0");
    expect_set_refused(p, "duration", -2, "duration", "got -2");
    expect_set_refused(p, "start", -0.5, "start", "got -0.5");

    /* the default start of 1 s: after the end of a 0.5 s run, at the end of a 1 s one */
    expect_create_refused(c, p, 0.5, "start: expected a time before the end of the run at 0.5 s",
                          "got 1 s");
    expect_create_refused(c, p, 1, "start", "got 1 s");

    const double zero[3] = { 0, 0, 0 };
    set_param(p, "direction", 3, zero);
    expect_create_refused(c, p, 5, "direction: expected a non-zero vector", "got {0, 0, 0}");

    mq_error err;
    mq_errcode rc = mq_params_set_choice(p, mq_params_index(p, "shape", NULL), "bumpp", &err);
    CHECK(rc != MQ_OK, "shape 'bumpp' accepted");
    if (rc != MQ_OK) {
        CHECK_CONTAINS(err.msg, "shape: expected one of 'bump', 'ramp', got 'bumpp'");
        CHECK_CONTAINS(err.msg, "did you mean 'bump'");
    }
    mq_params_free(p);
    mq_registry_free(reg);
}

int main(void)
{
    test_wind();
    test_bump();
    test_ramp();
    test_one_cosine_refusals();
    return check_report("test_disturbances");
}
