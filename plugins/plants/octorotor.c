/*
 * octorotor.c - an eight-rotor multirotor with the dynamics of
 * rotorcraft.c (body frame X forward, Y left, Z up; rotors numbered
 * counterclockwise seen from above, rotor 1 turning counterclockwise).
 * Layouts: x, eight arms 45 deg apart, rotor 1 at 22.5 deg from X_B, spins
 * alternating; plus, the same with rotor 1 on X_B; coaxial_x8, four arms
 * at 45, 135, 225 and 315 deg each carrying an upper rotor (1, 3, 5, 7)
 * and a lower one (2, 4, 6, 8) turning the other way, the upper ones
 * alternating from arm to arm. The two rotors of an arm act at one point
 * and the lower one's loss of thrust in the upper one's wake is not
 * modelled. Defaults assumed, not measured: the Firefly's rotors (RotorS)
 * on a 2 kg frame of 0.3 m arms (the rotors' 0.1 m radius clears its
 * neighbours).
 *
 * State: r (3), v (3), alpha (3), Omega (3), omega (8); commands: the eight
 * rotor speed commands.
 */
#include "rotorcraft.h"

enum { LAYOUT_X, LAYOUT_PLUS, LAYOUT_COAXIAL };

static const double assumed_inertia[3] = { 0.05, 0.05, 0.09 };

static const mq_param params[RC_PARAMS] = {
    RC_PARAM_ENTRIES(8, 2.0, 0.3, assumed_inertia, 0.005 / 12 * (0.1 * 0.1 + 0.015 * 0.015),
                     8.54858e-6, 0.016 * 8.54858e-6, 0.0125, 838, "x|plus|coaxial_x8", 2,
                     "rotor layout: x, rotor 1 at 22.5 deg from X_B; plus, rotor 1 on X_B; "
                     "coaxial_x8, four arms of two coaxial rotors turning opposite ways"),
};

static void layout(int which, double arm, const mq_value *p, mq_rotor *rotors)
{
    (void)p;
    static const int alternating[8] = { 1, -1, 1, -1, 1, -1, 1, -1 };
    if (which != LAYOUT_COAXIAL) {
        rc_ring(8, arm, which == LAYOUT_X ? 22.5 : 0, 45, alternating, rotors);
        return;
    }
    mq_rotor upper[4];
    rc_ring(4, arm, 45, 90, alternating, upper);
    for (int k = 0; k < 4; k++) {
        rotors[2 * k] = rotors[2 * k + 1] = upper[k];
        rotors[2 * k + 1].spin = -upper[k].spin;
    }
}

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    return rc_create(8, p, layout, 0, env, err, errlen);
}

static const mq_plant_ops ops = RC_OPS(8, create);

static const mq_component octorotor_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_PLANT, "octorotor", "1.0",
    "octorotor (x, plus or coaxial X8 layout) with the quadrotor's dynamics, aerodynamics and "
    "rotor fault",
    { params, RC_PARAMS, NULL, 0 },
    { .plant = &ops }, NULL,
};

MQ_PLUGIN(octorotor)
{
    return &octorotor_component;
}
