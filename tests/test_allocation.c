/*
 * test_allocation.c - the multirotors' wrench and its allocation against
 * facts worked out here: the x quadrotor's wrench is the seed's mixer; an
 * unsaturated allocation is the pseudo-inverse solution (normal equations
 * on A's nonzero rows, not the library's SVD); a tilted-rotor hexarotor's
 * allocation solves the A written here from its geometry; saturation keeps
 * the roll and pitch torques when it cuts the yaw torque, then the
 * direction of the torque when it must cut that; geometries without yaw
 * authority or hover are refused; every plant, layout and preset starts in
 * an exact hover trim.
 */
#include <math.h>
#include <string.h>

#include "check.h"
#include "fixture.h"
#include "linsolve.h"
#include "mavuq/multirotor.h"

static mq_registry *reg;

/* A vehicle of firefly-like numbers with n rotors of arm l on a ring: rotor
 * i at azimuth first + i * 360 / n deg, spins given, each tilted about its
 * arm by (-1)^i tilt (rad): axis (sin(az) sin(g), -cos(az) sin(g), cos(g)). */
static mq_vehicle ring(int n, double first_deg, const int *spins, double tilt)
{
    mq_vehicle v = { .mass = 1.5, .g = 9.81, .arm = 0.215, .J = { 0.035, 0.046, 0.098 },
                     .k_f = 8.54858e-6, .k_tau = 1.3677728e-7, .tau = 0.0125, .k_w = 1,
                     .w_max = 838, .nrotors = n };
    for (int i = 0; i < n; i++) {
        double az = (first_deg + 360.0 * i / n) * MQ_PI / 180, g = i % 2 ? -tilt : tilt;
        mq_rotor r = { { v.arm * cos(az), v.arm * sin(az), 0 },
                       { sin(az) * sin(g), -cos(az) * sin(g), cos(g) },
                       spins[i], v.k_f, v.k_tau, v.tau, v.w_max };
        v.rotor[i] = r;
    }
    return v;
}

/* Column i of A, written out: [a; p x a - spin (k_tau / k_f) a]. */
static void column_by_hand(const mq_rotor *r, double col[6])
{
    const double *p = r->position, *a = r->axis;
    double c = r->spin * r->k_tau / r->k_f;
    col[0] = a[0];
    col[1] = a[1];
    col[2] = a[2];
    col[3] = p[1] * a[2] - p[2] * a[1] - c * a[0];
    col[4] = p[2] * a[0] - p[0] * a[2] - c * a[1];
    col[5] = p[0] * a[1] - p[1] * a[0] - c * a[2];
}

/* The minimum-norm f with A f = w on A's rows `rows` (nrows of them, A of
 * rank nrows there): f = A_r' (A_r A_r')^-1 w_r. */
static void min_norm(const mq_vehicle *v, const int *rows, int nrows, const double w[6],
                     double *f)
{
    double A[6][MQ_ROTORS_MAX], M[36], y[6];
    for (int i = 0; i < v->nrotors; i++) {
        double col[6];
        column_by_hand(&v->rotor[i], col);
        for (int k = 0; k < 6; k++)
            A[k][i] = col[k];
    }
    for (int r = 0; r < nrows; r++) {
        y[r] = w[rows[r]];
        for (int s = 0; s < nrows; s++) {
            double sum = 0;
            for (int i = 0; i < v->nrotors; i++)
                sum += A[rows[r]][i] * A[rows[s]][i];
            M[r * nrows + s] = sum;
        }
    }
    linsolve(nrows, M, y);
    for (int i = 0; i < v->nrotors; i++) {
        f[i] = 0;
        for (int r = 0; r < nrows; r++)
            f[i] += A[rows[r]][i] * y[r];
    }
}

static const int alternating[8] = { 1, -1, 1, -1, 1, -1, 1, -1 };
static const int ppnnpn[6] = { 1, 1, -1, -1, 1, -1 };

/* The seed's x quadrotor (rotors filled in from its fields): its wrench's
 * F, Tx, Ty, Tz are the mixer's, the sign convention of both the same. */
static void test_x_wrench_is_the_mixer(void)
{
    mq_vehicle v = { .mass = 0.429, .g = 9.80665, .arm = 0.1785, .k_f = 8.05e-6,
                     .k_tau = 2.423e-7, .tau = 4.718e-3, .k_w = 1, .w_max = 1047 };
    double f[4] = { 0.9, 1.3, 1.1, 0.7 }, FT[4], w[6];
    mq_mixer_forward(&v, f, FT);
    mq_rotor_wrench(&v, f, w);
    CHECK(fabs(w[0]) < 1e-15 && fabs(w[1]) < 1e-15, "planar rotors give no side force");
    for (int k = 0; k < 4; k++)
        CHECK_NEAR(w[2 + k], FT[k], 1e-15);
    mq_vehicle_rotors(&v);
    CHECK(mq_vehicle_is_x_quadrotor(&v), "the filled-in rotors are the x quadrotor's");
    v.rotor[0].spin = 1;
    CHECK(!mq_vehicle_is_x_quadrotor(&v), "another spin is not the x quadrotor");
}

/* Unsaturated: the allocation equals the minimum-norm solution on the
 * nonzero rows (F_z and the torques of planar rotors, all six of tilted
 * ones) to 1e-12, and its wrench is the commanded one. */
static void check_unsaturated(const char *what, const mq_vehicle *v, const int *rows, int nrows)
{
    char err[256];
    mq_allocation *a = mq_allocation_new(v, err, sizeof err);
    CHECK(a != NULL, "%s: %s", what, err);
    if (!a)
        return;
    double weight = v->mass * v->g;
    const double cmds[3][6] = { { 0, 0, weight, 0, 0, 0 },
                                { 0, 0, 1.1 * weight, 0.2, -0.1, 0.01 },
                                { 0, 0, 0.9 * weight, -0.1, 0.15, -0.02 } };
    for (int c = 0; c < 3; c++) {
        double f[MQ_ROTORS_MAX], ref[MQ_ROTORS_MAX], back[6];
        CHECK(mq_allocate(a, cmds[c], f) == 0, "%s: command %d saturates", what, c);
        min_norm(v, rows, nrows, cmds[c], ref);
        for (int i = 0; i < v->nrotors; i++)
            CHECK(fabs(f[i] - ref[i]) <= 1e-12 * weight, "%s: command %d rotor %d: %.17g vs "
                  "%.17g", what, c, i + 1, f[i], ref[i]);
        mq_rotor_wrench(v, f, back);
        for (int k = 0; k < 6; k++)
            CHECK(fabs(back[k] - cmds[c][k]) <= 1e-12 * weight, "%s: command %d: wrench[%d] "
                  "%.17g vs %.17g", what, c, k, back[k], cmds[c][k]);
    }
    mq_allocation_free(a);
}

static void test_unsaturated(void)
{
    static const int planar[4] = { 2, 3, 4, 5 }, all[6] = { 0, 1, 2, 3, 4, 5 };
    mq_vehicle quad_plus = ring(4, 0, alternating, 0), hex = ring(6, 30, alternating, 0),
               hex_ppnnpn = ring(6, 30, ppnnpn, 0), octo = ring(8, 22.5, alternating, 0);
    quad_plus.mass = 0.7;
    octo.mass = 2;
    check_unsaturated("quadrotor plus", &quad_plus, planar, 4);
    check_unsaturated("hexarotor x", &hex, planar, 4);
    check_unsaturated("hexarotor ppnnpn", &hex_ppnnpn, planar, 4);
    check_unsaturated("octorotor x", &octo, planar, 4);
    /* tilted: A is 6 x 6 and of full rank, A^+ = A^-1 */
    mq_vehicle tilted = ring(6, 30, alternating, 20 * MQ_PI / 180);
    check_unsaturated("hexarotor tilted 20 deg", &tilted, all, 6);
}

/* An instance of plant c with parameters p, failing the test when refused. */
static mq_instance *plant_instance(const mq_component *c, const mq_params *p)
{
    mq_error e;
    mq_env env = { .dt = 1e-3, .duration = 1 };
    mq_instance *in = mq_instance_new(c, p, &env, &e);
    if (!in) {
        fprintf(stderr, "%s: %s\n", c->name, e.msg);
        exit(2);
    }
    return in;
}

/* The tilted hexarotor of the hexarotor plant (rotor_tilt = 20, its own
 * geometry) against A written here from that geometry and solved for a
 * wrench with side forces zero. */
static void test_tilted_plant(void)
{
    const mq_component *hex = component(reg, MQ_KIND_PLANT, "hexarotor");
    mq_params *p = mq_params_new(&hex->schema);
    set_number(p, "rotor_tilt", 20);
    mq_instance *in = plant_instance(hex, p);
    mq_vehicle v;
    CHECK(mq_plant_vehicle(in, &v) == 0 && v.nrotors == 6, "the hexarotor's rotors");
    /* its geometry is the one worked out here: rotor i at 30 + 60 i deg,
     * alternating spins from +1, tilt +20, -20, ... deg about the arm */
    mq_vehicle want = ring(6, 30, alternating, 20 * MQ_PI / 180);
    for (int i = 0; i < 6; i++) {
        CHECK(v.rotor[i].spin == want.rotor[i].spin, "rotor %d spin", i + 1);
        for (int k = 0; k < 3; k++) {
            CHECK_NEAR(v.rotor[i].position[k], want.rotor[i].position[k], 1e-15);
            CHECK_NEAR(v.rotor[i].axis[k], want.rotor[i].axis[k], 1e-15);
        }
    }
    double M[36], w[6] = { 0, 0, 15, 0.2, -0.1, 0.03 }, f[6];
    for (int i = 0; i < 6; i++) {
        double col[6];
        column_by_hand(&want.rotor[i], col);
        for (int k = 0; k < 6; k++)
            M[k * 6 + i] = col[k];
    }
    double b[6];
    memcpy(b, w, sizeof b);
    CHECK(linsolve(6, M, b), "the tilted hexarotor's A is regular");
    char err[256];
    mq_allocation *a = mq_allocation_new(&v, err, sizeof err);
    CHECK(a && mq_allocate(a, w, f) == 0, "tilted allocation: %s", a ? "saturated" : err);
    for (int i = 0; a && i < 6; i++)
        CHECK(fabs(f[i] - b[i]) <= 1e-12 * 15, "rotor %d: %.17g vs %.17g by hand", i + 1, f[i],
              b[i]);
    mq_allocation_free(a);
    mq_instance_free(in);
    mq_params_free(p);
}

/* Saturation on the hexarotor: a yaw torque beyond reach is cut (stage 1)
 * with F and the roll and pitch torques kept; a thrust beyond reach is
 * lowered (stage 2) with the roll and pitch torques kept; roll and pitch
 * torques beyond reach are scaled down together (stage 3), their ratio
 * kept. Every thrust stays in [0, f_max]. */
static void test_saturation(void)
{
    mq_vehicle v = ring(6, 30, alternating, 0);
    double fmax = v.k_f * v.w_max * v.w_max, weight = v.mass * v.g;
    char err[256];
    mq_allocation *a = mq_allocation_new(&v, err, sizeof err);
    CHECK(a != NULL, "%s", err);
    if (!a)
        return;
    double f[6], back[6];
    const double yaw[6] = { 0, 0, weight, 0.5, -0.4, 3 };
    CHECK(mq_allocate(a, yaw, f) == 1, "a yaw torque of 3 N m cut first");
    mq_rotor_wrench(&v, f, back);
    for (int k = 2; k < 5; k++)
        CHECK_NEAR(back[k], yaw[k], 1e-9);
    CHECK(back[5] > 0 && back[5] < yaw[5], "yaw torque %g kept in (0, 3)", back[5]);
    const double heavy[6] = { 0, 0, 6.5 * fmax, 0.5, -0.4, 0 };
    CHECK(mq_allocate(a, heavy, f) == 2, "a thrust beyond the rotors' lowered");
    mq_rotor_wrench(&v, f, back);
    CHECK(back[2] < heavy[2] && back[2] > 5 * fmax, "thrust %g lowered, most of it kept",
          back[2]);
    CHECK_NEAR(back[3], heavy[3], 1e-9);
    CHECK_NEAR(back[4], heavy[4], 1e-9);
    const double tilt[6] = { 0, 0, weight, 30, -20, 0 };
    CHECK(mq_allocate(a, tilt, f) == 3, "roll and pitch torques beyond reach scaled");
    mq_rotor_wrench(&v, f, back);
    CHECK(back[3] > 0 && back[3] < 30, "roll torque %g scaled down", back[3]);
    CHECK_NEAR(back[4] / back[3], tilt[4] / tilt[3], 1e-9);
    for (int i = 0; i < 6; i++)
        CHECK(f[i] >= 0 && f[i] <= fmax, "rotor %d thrust %g in [0, %g]", i + 1, f[i], fmax);
    mq_allocation_free(a);
}

/* Refused: four rotors turning one way (no yaw authority), and a vehicle
 * too heavy to hover, each with a message naming rotors and what fails. */
static void test_refusals(void)
{
    static const int same[4] = { 1, 1, 1, 1 };
    mq_vehicle one_way = ring(4, 45, same, 0);
    char err[256] = "";
    CHECK(mq_allocation_new(&one_way, err, sizeof err) == NULL, "one-way rotors refused");
    CHECK_CONTAINS(err, "rotors: expected a layout whose 4 rotors give");
    CHECK_CONTAINS(err, "got rank 3");
    CHECK_CONTAINS(err, "yaw torque");
    mq_vehicle heavy = ring(6, 30, alternating, 0);
    heavy.mass = 6 * heavy.k_f * heavy.w_max * heavy.w_max / heavy.g * 1.01;
    CHECK(mq_allocation_new(&heavy, err, sizeof err) == NULL, "a vehicle too heavy refused");
    CHECK_CONTAINS(err, "rotors: expected hover thrusts");
    CHECK_CONTAINS(err, "for rotor 1");
}

/* Plant c with parameters p starts in hover: with the commands equal to
 * the initial rotor speeds, a_z and the angular accelerations below 1e-9,
 * the horizontal accelerations too. */
static void check_trim_of(const char *what, const mq_component *c, const mq_params *p)
{
    mq_instance *in = plant_instance(c, p);
    double x[12 + MQ_ROTORS_MAX], dx[12 + MQ_ROTORS_MAX];
    int nu = c->ops.plant->nu;
    mq_wrench none = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
    mq_plant_initial_state(in, x);
    mq_plant_deriv(in, 0, x, x + 12, &none, dx);
    for (int i = 3; i < 12 + nu; i++)
        if (i < 6 || i >= 9)
            CHECK(fabs(dx[i]) < 1e-9, "%s: d%s/dt = %g", what, c->ops.plant->states[i].name,
                  dx[i]);
    mq_instance_free(in);
}

/* Every plant, layout and preset starts in hover; param "preset" applies
 * a preset, another one sets a choice, "" keeps the defaults. */
static void check_trim(const char *plant, const char *param, const char *value)
{
    const mq_component *c = component(reg, MQ_KIND_PLANT, plant);
    mq_params *p = mq_params_new(&c->schema);
    mq_error e;
    if (strcmp(param, "preset") == 0)
        CHECK(mq_params_apply_preset(p, value, &e) == MQ_OK, "%s", e.msg);
    else if (param[0])
        CHECK(mq_params_set_choice(p, mq_params_index(p, param, &e), value, &e) == MQ_OK, "%s",
              e.msg);
    char what[128];
    snprintf(what, sizeof what, "%s %s %s", plant, param, value);
    check_trim_of(what, c, p);
    mq_params_free(p);
}

static void test_trim(void)
{
    static const char *const cases[][3] = {
        { "quadrotor", "", "" },          { "quadrotor", "preset", "ardrone2_aero" },
        { "quadrotor", "layout", "plus" },
        { "quadrotor", "preset", "hummingbird" }, { "quadrotor", "preset", "pelican" },
        { "quadrotor", "preset", "crazyflie" },   { "hexarotor", "", "" },
        { "hexarotor", "layout", "plus" },        { "hexarotor", "spins", "ppnnpn" },
        { "hexarotor", "preset", "firefly" },     { "octorotor", "", "" },
        { "octorotor", "layout", "plus" },        { "octorotor", "layout", "coaxial_x8" },
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
        check_trim(cases[i][0], cases[i][1], cases[i][2]);
    /* tilted rotors: their side forces cancel in the trim too */
    const mq_component *c = component(reg, MQ_KIND_PLANT, "hexarotor");
    mq_params *p = mq_params_new(&c->schema);
    set_number(p, "rotor_tilt", 25);
    check_trim_of("hexarotor rotor_tilt 25", c, p);
    mq_params_free(p);
}

int main(void)
{
    reg = mq_registry_new(NULL);
    test_x_wrench_is_the_mixer();
    test_unsaturated();
    test_tilted_plant();
    test_saturation();
    test_refusals();
    test_trim();
    mq_registry_free(reg);
    return check_report("test_allocation");
}
