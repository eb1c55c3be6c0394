/*
 * test_mission.c - the waypoint reference: positions and velocities worked
 * out by hand along the seed's square, the hold at the end, zero-length
 * segments, the default duration, refused missions, and the mission as a
 * parameter set of its schema.
 */
#include <string.h>

#include "check.h"
#include "mavuq/mavuq.h"

static const double square[] = { 1, 1, 0, 1, 1, 1, 2, 1, 1, 2, 2, 1, 1, 2, 1, 1, 1, 1 };

static void expect_ref(const mq_mission *m, double t, double x, double y, double z, double vx,
                       double vy, double vz)
{
    double r[3], v[3];
    mq_mission_reference(m, t, r, v);
    CHECK_NEAR(r[0], x, 1e-12);
    CHECK_NEAR(r[1], y, 1e-12);
    CHECK_NEAR(r[2], z, 1e-12);
    CHECK_NEAR(v[0], vx, 1e-12);
    CHECK_NEAR(v[1], vy, 1e-12);
    CHECK_NEAR(v[2], vz, 1e-12);
}

static void test_square(void)
{
    char msg[128];
    mq_mission *m = mq_mission_new(square, 6, 0.5, msg, sizeof msg);
    CHECK(m != NULL, "%s", msg);
    CHECK_NEAR(mq_mission_length(m), 5, 1e-12);
    CHECK_NEAR(mq_mission_default_duration(m), 5 / 0.5 + 3, 1e-12);
    expect_ref(m, -1, 1, 1, 0, 0, 0, 0);          /* before the start */
    expect_ref(m, 0, 1, 1, 0, 0, 0, 0.5);         /* leaving the start upwards */
    expect_ref(m, 1, 1, 1, 0.5, 0, 0, 0.5);       /* half-way up */
    expect_ref(m, 3, 1.5, 1, 1, 0.5, 0, 0);       /* 1.5 m along: on the x leg */
    expect_ref(m, 5, 2, 1.5, 1, 0, 0.5, 0);       /* 2.5 m: on the y leg */
    expect_ref(m, 7, 1.5, 2, 1, -0.5, 0, 0);      /* 3.5 m: back along x */
    expect_ref(m, 9, 1, 1.5, 1, 0, -0.5, 0);      /* 4.5 m: back along y */
    expect_ref(m, 10, 1, 1, 1, 0, 0, 0);          /* the end: hold */
    expect_ref(m, 100, 1, 1, 1, 0, 0, 0);
    mq_mission_free(m);
}

static void test_repeated_point(void)
{
    const double pts[] = { 0, 0, 0, 3, 4, 0, 3, 4, 0, 3, 4, 12 };
    mq_mission *m = mq_mission_new(pts, 4, 1, NULL, 0);
    CHECK_NEAR(mq_mission_length(m), 17, 1e-12);
    expect_ref(m, 2.5, 1.5, 2, 0, 0.6, 0.8, 0);
    expect_ref(m, 5, 3, 4, 0, 0, 0, 1); /* the repeated point is passed through */
    expect_ref(m, 11, 3, 4, 6, 0, 0, 1);
    mq_mission_free(m);
}

static void test_refusals(void)
{
    char msg[160];
    const double one[] = { 1, 1, 0 }, same[] = { 1, 1, 0, 1, 1, 0 };
    const double bad[] = { 1, 1, 0, 1, 0.0 / 0.0, 1 };
    CHECK(mq_mission_new(one, 1, 1, msg, sizeof msg) == NULL, "one point accepted");
    CHECK_CONTAINS(msg, "waypoints: expected at least two points");
    CHECK(mq_mission_new(same, 2, 1, msg, sizeof msg) == NULL, "zero length accepted");
    CHECK_CONTAINS(msg, "positive length");
    CHECK(mq_mission_new(bad, 2, 1, msg, sizeof msg) == NULL, "NaN accepted");
    CHECK_CONTAINS(msg, "finite");
    CHECK(mq_mission_new(square, 6, 0, msg, sizeof msg) == NULL, "zero speed accepted");
    CHECK_CONTAINS(msg, "speed: expected a number > 0 m/s, got 0");
    CHECK(mq_mission_new(square, 6, -1, msg, sizeof msg) == NULL, "negative speed accepted");
    CHECK_CONTAINS(msg, "got -1");
}

/* The mission as a parameter set: made from one, it flies its numbers and
 * gives them back; what the schema refuses and what it cannot say (the
 * count of points, a zero length, another schema, a missing speed). */
static void test_params(void)
{
    char msg[160];
    const mq_schema *schema = mq_mission_schema();
    CHECK(schema->nparams == 4 && strcmp(schema->params[MQ_MISSION_SPEED].name, "speed") == 0 &&
              strcmp(schema->params[MQ_MISSION_WAYPOINTS].name, "waypoints") == 0 &&
              strcmp(schema->params[MQ_MISSION_PATH].name, "path") == 0 &&
              strcmp(schema->params[MQ_MISSION_HEADINGS].name, "headings") == 0,
          "the mission's schema");
    mq_params *p = mq_params_new(schema);
    mq_error err;
    double speed = 0.5;
    CHECK(mq_params_set(p, MQ_MISSION_WAYPOINTS, square, 18, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_mission_from_params(p, msg, sizeof msg) == NULL, "a mission without a speed");
    CHECK_CONTAINS(msg, "speed: required");
    CHECK(mq_params_set(p, MQ_MISSION_SPEED, &speed, 1, &err) == MQ_OK, "%s", err.msg);
    mq_mission *m = mq_mission_from_params(p, msg, sizeof msg);
    CHECK(m != NULL, "%s", msg);
    speed = 2; /* the mission keeps its own copy */
    mq_params_set(p, MQ_MISSION_SPEED, &speed, 1, &err);
    CHECK_NEAR(mq_mission_speed(m), 0.5, 0);
    expect_ref(m, 3, 1.5, 1, 1, 0.5, 0, 0); /* as test_square, 1.5 m along */
    mq_value w = mq_params_get(mq_mission_params(m), MQ_MISSION_WAYPOINTS);
    CHECK(w.n == 18 && memcmp(w.v, square, sizeof square) == 0, "the points given back");
    mq_mission_free(m);
    speed = 0;
    CHECK(mq_params_set(p, MQ_MISSION_SPEED, &speed, 1, &err) != MQ_OK, "speed 0 accepted");
    CHECK_CONTAINS(err.msg, "speed: expected a number > 0 m/s, got 0");
    const double bad[] = { 0, 0, 0, 1, 1.0 / 0.0, 0 };
    CHECK(mq_params_set(p, MQ_MISSION_WAYPOINTS, bad, 6, &err) != MQ_OK, "infinity accepted");
    CHECK_CONTAINS(err.msg, "waypoints[2][2]: expected a finite number m, got inf");
    CHECK(mq_params_set(p, MQ_MISSION_WAYPOINTS, square, 3, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_mission_from_params(p, msg, sizeof msg) == NULL, "one point accepted");
    CHECK_CONTAINS(msg, "waypoints: expected at least two points (a start and a waypoint), got 1");
    const double same[] = { 1, 1, 0, 1, 1, 0 };
    CHECK(mq_params_set(p, MQ_MISSION_WAYPOINTS, same, 6, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_mission_from_params(p, msg, sizeof msg) == NULL, "zero length accepted");
    CHECK_CONTAINS(msg, "positive length");
    mq_params_free(p);
    mq_params *other = mq_params_new(mq_sim_schema());
    CHECK(mq_mission_from_params(other, msg, sizeof msg) == NULL, "the settings as a mission");
    CHECK_CONTAINS(msg, "expected the parameters of the mission's schema");
    mq_params_free(other);
}

int main(void)
{
    test_square();
    test_repeated_point();
    test_refusals();
    test_params();
    return check_report("test_mission");
}
