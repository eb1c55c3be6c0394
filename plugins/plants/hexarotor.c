/*
 * hexarotor.c - a six-rotor multirotor with the dynamics of rotorcraft.c:
 * rotors on a ring, 60 deg apart, numbered counterclockwise seen from
 * above, rotor 1 turning counterclockwise and the others alternating
 * (body frame X forward, Y left, Z up). Layouts: x, rotor 1 at 30 deg from
 * X_B; plus, rotor 1 on X_B. Spins: alternating (PNPNPN), or PPNNPN.
 * rotor_tilt tilts each rotor about its own arm, rotor 1 by +rotor_tilt
 * (right-handed about the arm's outward direction), rotor 2 by -rotor_tilt
 * and so on, as in the tilted hexarotors
 * that reach a full wrench (Rajappa, Ryll, Buelthoff and Franchi, ICRA
 * 2015). Defaults: the AscTec Firefly of RotorS (firefly.xacro).
 *
 * State: r (3), v (3), alpha (3), Omega (3), omega (6); commands: the six
 * rotor speed commands.
 */
#include <math.h>

#include "rotorcraft.h"

enum { P_ROTOR_TILT = RC_PARAMS, P_SPINS, P_COUNT };

static const double firefly_inertia[3] = { 0.0347563, 0.0458929, 0.0977 };

static const mq_param params[P_COUNT] = {
    RC_PARAM_ENTRIES(6, 1.5, 0.215, firefly_inertia, 0.005 / 12 * (0.1 * 0.1 + 0.015 * 0.015),
                     8.54858e-6, 0.016 * 8.54858e-6, 0.0125, 838, "x|plus", 1,
                     "rotor layout: x, rotor 1 at 30 deg from X_B (the Firefly's); plus, rotor 1 "
                     "on X_B"),
    { "rotor_tilt", MQ_NUMBER, 1, 0, NULL, 0, -60, 60, 0, "deg", NULL,
      "tilt of each rotor about its arm, alternating in sign from rotor to rotor; 0: all "
      "thrusts along Z_B" },
    { "spins", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "alternating|ppnnpn",
      "rotor spins from rotor 1: alternating (PNPNPN, the Firefly's), or PPNNPN (Du, Quan, Yang "
      "and Cai 2015), which keeps hover with every torque in reach when rotor 1, 2, 3 or 4 "
      "dies" },
};

static const mq_preset presets[] = {
    { "firefly", "AscTec Firefly, x layout (RotorS firefly.xacro); the defaults", NULL, 0 },
};

static void layout(int which, double arm, const mq_value *p, mq_rotor *rotors)
{
    static const int spins[2][6] = { { 1, -1, 1, -1, 1, -1 }, { 1, 1, -1, -1, 1, -1 } };
    double first = which == 0 ? 30 : 0, tilt = p[P_ROTOR_TILT].v[0] * MQ_PI / 180;
    rc_ring(6, arm, first, 60, spins[(int)p[P_SPINS].v[0]], rotors);
    if (tilt == 0)
        return;
    for (int i = 0; i < 6; i++) {
        /* e3 turned by +-tilt about the arm d = (c, s, 0): e3 cos + (d x e3) sin */
        double g = i % 2 ? -tilt : tilt, c = rotors[i].position[0] / arm,
               s = rotors[i].position[1] / arm;
        rotors[i].axis[0] = s * sin(g);
        rotors[i].axis[1] = -c * sin(g);
        rotors[i].axis[2] = cos(g);
    }
}

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    return rc_create(6, p, layout, 0, env, err, errlen);
}

static const mq_plant_ops ops = RC_OPS(6, create);

static const mq_component hexarotor_component = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_PLANT, "hexarotor", "1.0",
    "hexarotor (x or plus layout, rotors optionally tilted about their arms) with the "
    "quadrotor's dynamics, aerodynamics and rotor fault",
    { params, P_COUNT, presets, 1 },
    { .plant = &ops }, NULL,
};

MQ_PLUGIN(hexarotor)
{
    return &hexarotor_component;
}
