/*
 * test_mission.c - the waypoint reference: positions and velocities worked
 * out by hand along the seed's square, the hold at the end, zero-length
 * segments, the default duration, and refused missions.
 */
#include "check.h"
#include "mavuq/mission.h"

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

int main(void)
{
    test_square();
    test_repeated_point();
    test_refusals();
    return check_report("test_mission");
}
