/*
 * test_min_snap.c - minimum-snap missions against facts the solver does
 * not impose:
 *   - one segment at rest at both ends is the unique degree-7 polynomial
 *     a + (b - a)(35 s^4 - 84 s^5 + 70 s^6 - 20 s^7), s = t / T, whose
 *     velocity is (b - a) 140 s^3 (1 - s)^3 / T;
 *   - on the seed's square the waypoints are passed exactly, the ends are at
 *     rest, and the left and right limits of the derivatives 0 to 4 agree
 *     at every interior waypoint (what the constraints ask), and so do those
 *     of the derivatives 5 and 6, which no constraint names: they are the
 *     natural conditions of the minimum (the variation of the snap integral
 *     integrated by parts leaves the jumps of p^(4), p^(5), p^(6) times free
 *     variations), while the 7th derivative does jump;
 *   - segment durations are length / speed: the path ends at length / speed;
 *   - a mission made from its parameter set has the path given there;
 *   - refused: a repeated waypoint, named.
 * The heading, a fourth flat output on the segments' times:
 *   - on the square it passes each heading at its waypoint, rests at both
 *     ends and its derivatives 0 to 4 agree from left and right at every
 *     interior waypoint to 1e-9; its rate is the time derivative of the
 *     heading (a central difference agrees);
 *   - headings equal to the x coordinates (in rad) give the x polynomial:
 *     the same minimisation on the same times;
 *   - on one segment it is the closed-form polynomial above;
 *   - on segments it goes linearly in time, held after the end;
 *   - without headings the heading is 0; a count other than one per
 *     waypoint is refused, named.
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "mavuq/mavuq.h"

static const double square[] = { 1, 1, 0, 1, 1, 1, 2, 1, 1, 2, 2, 1, 1, 2, 1, 1, 1, 1 };

static void test_one_segment(void)
{
    const double pts[] = { 1, -2, 0.5, 4, 2, 0.5 }; /* 5 m long */
    double speed = 2, T = 5 / speed, d[2][3];
    char msg[160];
    mq_mission *m = mq_mission_new_path(pts, 2, speed, MQ_PATH_MINIMUM_SNAP, msg, sizeof msg);
    CHECK(m != NULL, "%s", msg);
    for (int k = 0; k <= 10; k++) {
        double s = k / 10.0, t = s * T;
        double shape = s * s * s * s * (35 - 84 * s + 70 * s * s - 20 * s * s * s);
        double rate = 140 * pow(s * (1 - s), 3) / T;
        mq_mission_derivatives(m, t, 2, d);
        for (int a = 0; a < 3; a++) {
            CHECK_NEAR(d[0][a], pts[a] + (pts[3 + a] - pts[a]) * shape, 1e-12);
            CHECK_NEAR(d[1][a], (pts[3 + a] - pts[a]) * rate, 1e-12);
        }
    }
    mq_mission_free(m);
}

/* The largest |left - right| of derivative j over the axes at waypoint
 * time t of m (speed 1: t is the distance), relative to max(1, |right|). */
static double jump(const mq_mission *m, double t, int j)
{
    double left[8][3], right[8][3], before = nextafter(t, 0);
    mq_mission_derivatives(m, before, 8, left);
    mq_mission_derivatives(m, t, 8, right);
    double worst = 0;
    for (int a = 0; a < 3; a++) {
        double e = fabs(left[j][a] - right[j][a]) / fmax(1, fabs(right[j][a]));
        worst = fmax(worst, e);
    }
    return worst;
}

static void test_square(void)
{
    char msg[160];
    mq_mission *m = mq_mission_new_path(square, 6, 1, MQ_PATH_MINIMUM_SNAP, msg, sizeof msg);
    CHECK(m != NULL, "%s", msg);
    CHECK(mq_mission_path(m) == MQ_PATH_MINIMUM_SNAP, "path %d", (int)mq_mission_path(m));
    double d[8][3], seventh = 0;
    for (int i = 0; i < 6; i++) { /* unit segments at 1 m/s: waypoint i at t = i */
        mq_mission_derivatives(m, i, 8, d);
        for (int a = 0; a < 3; a++)
            CHECK_NEAR(d[0][a], square[3 * i + a], 1e-12);
        if (i == 0 || i == 5) {
            if (i == 5) /* the end: the last segment's left limit */
                mq_mission_derivatives(m, nextafter(5, 0), 8, d);
            for (int j = 1; j <= 3; j++)
                for (int a = 0; a < 3; a++)
                    CHECK(fabs(d[j][a]) < 1e-9, "end %d: derivative %d axis %d = %g", i + 1, j,
                          a, d[j][a]);
            continue;
        }
        for (int j = 0; j <= 4; j++)
            CHECK(jump(m, i, j) < 1e-9, "waypoint %d: derivative %d jumps by %g", i + 1, j,
                  jump(m, i, j));
        for (int j = 5; j <= 6; j++)
            CHECK(jump(m, i, j) < 1e-9, "waypoint %d: derivative %d (an optimality condition) "
                  "jumps by %g", i + 1, j, jump(m, i, j));
        seventh = fmax(seventh, jump(m, i, 7));
    }
    CHECK(seventh > 1, "the 7th derivative is free to jump, and does somewhere: %g", seventh);
    mq_mission_derivatives(m, 5, 2, d); /* the end at length / speed, held */
    CHECK(d[0][0] == 1 && d[0][1] == 1 && d[0][2] == 1 && d[1][0] == 0, "end %g %g %g", d[0][0],
          d[0][1], d[0][2]);
    CHECK_NEAR(mq_mission_default_duration(m), 5 + 3, 1e-12);
    mq_mission_free(m);
}

/* Made from a parameter set (as an ensemble's sample makes it), the path
 * comes along: the same polynomials as made directly. */
static void test_params(void)
{
    char msg[200];
    mq_params *p = mq_params_new(mq_mission_schema());
    mq_error err;
    double speed = 1;
    CHECK(mq_params_set(p, MQ_MISSION_WAYPOINTS, square, 18, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_params_set(p, MQ_MISSION_SPEED, &speed, 1, &err) == MQ_OK, "%s", err.msg);
    CHECK(mq_params_set_choice(p, MQ_MISSION_PATH, "spline", &err) != MQ_OK, "spline accepted");
    CHECK_CONTAINS(err.msg, "path: expected one of 'segments', 'minimum_snap', got 'spline'");
    CHECK(mq_params_set_choice(p, MQ_MISSION_PATH, "minimum_snap", &err) == MQ_OK, "%s",
          err.msg);
    mq_mission *a = mq_mission_from_params(p, msg, sizeof msg);
    mq_mission *b = mq_mission_new_path(square, 6, 1, MQ_PATH_MINIMUM_SNAP, msg, sizeof msg);
    CHECK(a && b && mq_mission_path(a) == MQ_PATH_MINIMUM_SNAP, "%s", msg);
    double da[5][3], db[5][3];
    mq_mission_derivatives(a, 2.7, 5, da);
    mq_mission_derivatives(b, 2.7, 5, db);
    CHECK(memcmp(da, db, sizeof da) == 0, "the same polynomials");
    mq_mission_free(a);
    mq_mission_free(b);
    mq_params_free(p);
}

static void test_refusals(void)
{
    char msg[200];
    const double pts[] = { 0, 0, 0, 3, 4, 0, 3, 4, 0, 3, 4, 12 };
    CHECK(mq_mission_new_path(pts, 4, 1, MQ_PATH_MINIMUM_SNAP, msg, sizeof msg) == NULL,
          "a repeated waypoint accepted");
    CHECK_CONTAINS(msg, "waypoints[2] and waypoints[3]: expected distinct points");
    CHECK(mq_mission_new_path(pts, 1, 1, MQ_PATH_MINIMUM_SNAP, msg, sizeof msg) == NULL,
          "one point accepted");
    CHECK_CONTAINS(msg, "waypoints: expected at least two points");
}

/* The mission along the square at 1 m/s with headings h (deg). */
static mq_mission *headed_square(mq_path path, const double *h, int nh, char *msg, int len)
{
    return mq_mission_new_headings(square, 6, 1, path, h, nh, msg, len);
}

/* |left - right| of the heading's derivative j at waypoint time t of m,
 * relative to max(1, |right|). */
static double heading_jump(const mq_mission *m, double t, int j)
{
    double left[8], right[8];
    mq_mission_heading_derivatives(m, nextafter(t, 0), 8, left);
    mq_mission_heading_derivatives(m, t, 8, right);
    return fabs(left[j] - right[j]) / fmax(1, fabs(right[j]));
}

static void test_heading_min_snap(void)
{
    const double deg[6] = { 0, 90, 180, 180, 270, 360 };
    char msg[200];
    mq_mission *m = headed_square(MQ_PATH_MINIMUM_SNAP, deg, 6, msg, sizeof msg);
    CHECK(m != NULL && mq_mission_has_headings(m), "%s", msg);
    for (int i = 0; i < 6; i++) { /* waypoint i at t = i */
        double d[8];
        mq_mission_heading_derivatives(m, i == 5 ? nextafter(5, 0) : i, 8, d);
        CHECK_NEAR(d[0], deg[i] * MQ_PI / 180, 1e-9);
        if (i == 0 || i == 5) {
            for (int j = 1; j <= 3; j++)
                CHECK(fabs(d[j]) < 1e-9, "end %d: heading derivative %d = %g", i + 1, j, d[j]);
            continue;
        }
        for (int j = 0; j <= 4; j++)
            CHECK(heading_jump(m, i, j) < 1e-9, "waypoint %d: heading derivative %d jumps by %g",
                  i + 1, j, heading_jump(m, i, j));
    }
    double psi, rate;
    mq_mission_heading(m, 7, &psi, &rate); /* held after the end */
    CHECK(psi == 2 * MQ_PI && rate == 0, "after the end: %g, %g", psi, rate);
    for (int k = 1; k < 50; k++) { /* the rate, a central difference of the heading */
        double t = k * 0.1 + 0.013, h = 1e-5, a, b, dummy;
        mq_mission_heading(m, t, &psi, &rate);
        mq_mission_heading(m, t - h, &a, &dummy);
        mq_mission_heading(m, t + h, &b, &dummy);
        CHECK_NEAR(rate, (b - a) / (2 * h), 1e-6);
    }
    mq_mission_free(m);

    /* headings of the square's x coordinates (as rad): the x polynomial */
    double x_deg[6];
    for (int i = 0; i < 6; i++)
        x_deg[i] = square[3 * i] * 180 / MQ_PI;
    m = headed_square(MQ_PATH_MINIMUM_SNAP, x_deg, 6, msg, sizeof msg);
    CHECK(m != NULL, "%s", msg);
    for (int k = 0; k <= 50; k++) {
        double d[5][3], hd[5];
        mq_mission_derivatives(m, k * 0.1, 5, d);
        mq_mission_heading_derivatives(m, k * 0.1, 5, hd);
        for (int j = 0; j < 5; j++)
            CHECK(fabs(hd[j] - d[j][0]) < 1e-9 * fmax(1, fabs(d[j][0])),
                  "t = %g: heading derivative %d %.17g, x's %.17g", k * 0.1, j, hd[j], d[j][0]);
    }
    mq_mission_free(m);

    /* one segment: the closed form of test_one_segment */
    const double pts[] = { 1, -2, 0.5, 4, 2, 0.5 }, ends[2] = { -30, 60 };
    double T = 5 / 2.0, a = -MQ_PI / 6, b = MQ_PI / 3;
    m = mq_mission_new_headings(pts, 2, 2, MQ_PATH_MINIMUM_SNAP, ends, 2, msg, sizeof msg);
    CHECK(m != NULL, "%s", msg);
    for (int k = 0; k <= 10; k++) {
        double s = k / 10.0, shape = s * s * s * s * (35 - 84 * s + 70 * s * s - 20 * s * s * s);
        mq_mission_heading(m, s * T, &psi, &rate);
        CHECK_NEAR(psi, a + (b - a) * shape, 1e-12);
        CHECK_NEAR(rate, (b - a) * 140 * pow(s * (1 - s), 3) / T, 1e-12);
    }
    mq_mission_free(m);
}

static void test_heading_segments(void)
{
    const double deg[6] = { 0, 90, 180, 180, 270, 360 };
    char msg[200];
    mq_mission *m = headed_square(MQ_PATH_SEGMENTS, deg, 6, msg, sizeof msg);
    CHECK(m != NULL, "%s", msg);
    double psi, rate;
    mq_mission_heading(m, 1.25, &psi, &rate); /* a quarter into the second segment */
    CHECK_NEAR(psi, (90 + 0.25 * 90) * MQ_PI / 180, 1e-12);
    CHECK_NEAR(rate, MQ_PI / 2, 1e-12);
    mq_mission_heading(m, 2.5, &psi, &rate); /* no turn on the third */
    CHECK(psi == MQ_PI && rate == 0, "third segment: %g, %g", psi, rate);
    mq_mission_heading(m, 9, &psi, &rate);
    CHECK(psi == 2 * MQ_PI && rate == 0, "after the end: %g, %g", psi, rate);
    mq_mission_heading(m, -1, &psi, &rate);
    CHECK(psi == 0 && rate == 0, "before the start: %g, %g", psi, rate);
    mq_mission_free(m);

    m = mq_mission_new_path(square, 6, 1, MQ_PATH_MINIMUM_SNAP, msg, sizeof msg);
    CHECK(m && !mq_mission_has_headings(m), "%s", msg);
    mq_mission_heading(m, 1.5, &psi, &rate);
    CHECK(psi == 0 && rate == 0, "without headings: %g, %g", psi, rate);
    mq_mission_free(m);

    CHECK(headed_square(MQ_PATH_SEGMENTS, deg, 4, msg, sizeof msg) == NULL, "4 headings accepted");
    CHECK_CONTAINS(msg, "headings: expected one angle (deg) per waypoint, 6, got 4");
    const double bad[6] = { 0, 90, NAN, 0, 0, 0 };
    CHECK(headed_square(MQ_PATH_SEGMENTS, bad, 6, msg, sizeof msg) == NULL, "nan accepted");
    CHECK_CONTAINS(msg, "headings[3]: expected");
}

int main(void)
{
    test_one_segment();
    test_square();
    test_params();
    test_refusals();
    test_heading_min_snap();
    test_heading_segments();
    return check_report("test_min_snap");
}
