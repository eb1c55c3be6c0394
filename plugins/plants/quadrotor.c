/*
 * quadrotor.c - the quadrotor of the seed's section 2 (DESIGN section 4),
 * in the seed's "x" layout or the "+" layout, with the dynamics of
 * rotorcraft.c. Defaults: AR Drone 2, seed Table 1, with k_w = 1.
 *
 * State: r (3), v (3), alpha = (phi, theta, psi) (3), Omega (3), omega (4).
 * Commands: rotor speed commands, saturated to [0, w_max].
 *
 * Layouts (body frame X forward, Y left, Z up; rotors numbered clockwise
 * seen from above, 1 and 3 turning clockwise): x, rotor 1 front left,
 * 45 deg between X_B and its arm (the seed's mixer, Eqs. 4-6); plus,
 * rotor 1 on X_B, rotor 2 on -Y_B.
 *
 * Variants: `gyroscopic = "off"` drops the rotors' gyroscopic term;
 * `rotors = "ideal"` makes the rotor speeds follow k_w times the command at
 * once (the limit tau_rotor -> 0): thrust, torques and the gyroscopic term
 * then use the commanded speeds, and the rotor-speed states keep their
 * initial values. Aerodynamics and rotor faults: see rotorcraft.c.
 */
#include <math.h>

#include "rotorcraft.h"

enum { LAYOUT_X, LAYOUT_PLUS };

static const double ardrone2_inertia[3] = { 2.238e-3, 2.986e-3, 4.804e-3 };

static const mq_param params[RC_PARAMS] = {
    RC_PARAM_ENTRIES(4, 0.429, 0.1785, ardrone2_inertia, 2.030e-5, 8.050e-6, 2.423e-7, 4.718e-3,
                     1047, "x|plus", 1,
                     "rotor layout: x, rotors at 45 deg from X_B (the seed's); plus, rotor 1 on "
                     "X_B"),
};

/* Assumed values for a 0.4 kg quadrotor (not measured on the AR Drone 2):
 * c T / m = c g = 0.49 1/s, a linear drag rate in the range reported for
 * small quadrotors; rotors 5 cm above the centre of mass; c_b for
 * rho = 1.225 kg/m^3, C_D = 1, A = 0.05 m^2. */
static const double aero_rotor_drag = 0.05, aero_height = 0.05, aero_body_drag = 0.03;
static const mq_preset_value aero_values[] = {
    { "rotor_drag", &aero_rotor_drag, 1 },
    { "flapping_height", &aero_height, 1 },
    { "body_drag", &aero_body_drag, 1 },
};

/* RotorS (ethz-asl/rotors_simulator, its urdf xacro files): the hummingbird and
 * the pelican, "+" quadrotors; the rotor inertia that of a box of the
 * rotor's mass, its radius by 0.015 m, as RotorS models it. The Crazyflie
 * 2.0 of CrazyS (Silano et al. 2018, crazyflie2.xacro), its motor
 * constants from Foerster's identification (ETH Zurich, 2015), "x". */
static const double plus = LAYOUT_PLUS, x_layout = LAYOUT_X, rotors_tau = 0.0125;
static const double hb_mass = 0.68, hb_arm = 0.17, hb_J[3] = { 0.007, 0.007, 0.012 },
                    hb_kf = 8.54858e-6, hb_ktau = 0.016 * 8.54858e-6, rotors_wmax = 838,
                    hb_Ir = 0.009 / 12 * (0.1 * 0.1 + 0.015 * 0.015);
static const mq_preset_value hummingbird_values[] = {
    { "layout", &plus, 1 },     { "mass", &hb_mass, 1 },         { "arm_length", &hb_arm, 1 },
    { "inertia", hb_J, 3 },     { "rotor_inertia", &hb_Ir, 1 },  { "k_f", &hb_kf, 1 },
    { "k_tau", &hb_ktau, 1 },   { "tau_rotor", &rotors_tau, 1 }, { "w_max", &rotors_wmax, 1 },
};
static const double pe_mass = 1.0, pe_arm = 0.21, pe_J[3] = { 0.01, 0.01, 0.02 },
                    pe_kf = 9.9865e-6, pe_ktau = 0.016 * 9.9865e-6,
                    pe_Ir = 0.01 / 12 * (0.128 * 0.128 + 0.015 * 0.015);
static const mq_preset_value pelican_values[] = {
    { "layout", &plus, 1 },     { "mass", &pe_mass, 1 },         { "arm_length", &pe_arm, 1 },
    { "inertia", pe_J, 3 },     { "rotor_inertia", &pe_Ir, 1 },  { "k_f", &pe_kf, 1 },
    { "k_tau", &pe_ktau, 1 },   { "tau_rotor", &rotors_tau, 1 }, { "w_max", &rotors_wmax, 1 },
};
static const double cf_mass = 0.025, cf_arm = 0.046,
                    cf_J[3] = { 1.657171e-5, 1.657171e-5, 2.9261652e-5 }, cf_kf = 1.28192e-8,
                    cf_ktau = 5.964552e-3 * 1.28192e-8, cf_wmax = 2618,
                    cf_Ir = 0.0005 / 12 * (0.0225 * 0.0225 + 0.015 * 0.015);
static const mq_preset_value crazyflie_values[] = {
    { "layout", &x_layout, 1 }, { "mass", &cf_mass, 1 },         { "arm_length", &cf_arm, 1 },
    { "inertia", cf_J, 3 },     { "rotor_inertia", &cf_Ir, 1 },  { "k_f", &cf_kf, 1 },
    { "k_tau", &cf_ktau, 1 },   { "tau_rotor", &rotors_tau, 1 }, { "w_max", &cf_wmax, 1 },
};

static const mq_preset presets[] = {
    { "ardrone2", "Parrot AR Drone 2 (seed Table 1); the defaults", NULL, 0 },
    { "ardrone2_aero", "the AR Drone 2 with assumed rotor drag, flapping height and body drag",
      aero_values, 3 },
    { "hummingbird", "AscTec Hummingbird, plus layout (RotorS hummingbird.xacro)",
      hummingbird_values, 9 },
    { "pelican", "AscTec Pelican, plus layout (RotorS pelican.xacro)", pelican_values, 9 },
    { "crazyflie", "Bitcraze Crazyflie 2.0, x layout (CrazyS crazyflie2.xacro, Silano et al. "
      "2018; motor constants of Foerster 2015)", crazyflie_values, 9 },
};

static void layout(int which, double arm, const mq_value *p, mq_rotor *rotors)
{
    (void)p;
    static const int spins[4] = { -1, 1, -1, 1 };
    if (which == LAYOUT_PLUS) {
        rc_ring(4, arm, 0, -90, spins, rotors);
        return;
    }
    /* the seed's: a = l / sqrt(2) from both axes */
    double a = arm / sqrt(2.0);
    static const double sx[4] = { 1, 1, -1, -1 }, sy[4] = { 1, -1, -1, 1 };
    rc_ring(4, 0, 0, 0, spins, rotors);
    for (int i = 0; i < 4; i++) {
        rotors[i].position[0] = sx[i] * a;
        rotors[i].position[1] = sy[i] * a;
    }
}

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    return rc_create(4, p, layout, p[RC_LAYOUT].v[0] == LAYOUT_X, env, err, errlen);
}

static const mq_plant_ops ops = RC_OPS(4, create);

static const mq_component quadrotor_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_PLANT, "quadrotor", "1.1",
    "quadrotor (x or plus layout) with rotor dynamics and gyroscopic effect (seed section 2), "
    "optional rotor drag, blade flapping, body drag and a rotor fault",
    { params, RC_PARAMS, presets, 5 },
    { .plant = &ops }, NULL,
};

MQ_PLUGIN(quadrotor)
{
    return &quadrotor_component;
}
