/* plant510.c - a test plant built against the frozen header of ABI 5.10
 * (tests/abi/5.10/mavuq/plugin.h), whose vehicle description ends before
 * the rotors: a multirotor state that stays where it starts, described as
 * the AR Drone 2. A later minor must fill its rotors in (the seed's x
 * quadrotor) and fly a thrust-vector controller on it. */
#include <string.h>

#include "mavuq/plugin.h"

#if MQ_ABI_MAJOR != 5 || MQ_ABI_MINOR != 10
#error "plant510.c must be built against the header of ABI 5.10"
#endif

/* States x0 .. x15 with the multirotor layout's roles, commands u1 .. u4,
 * filled in when the plugin is loaded. */
static mq_channel states[16], inputs[4];

static void name_channels(void)
{
    static const char *const names[20] = { "x0", "x1", "x2", "x3", "x4", "x5", "x6",
                                           "x7", "x8", "x9", "x10", "x11", "x12", "x13",
                                           "x14", "x15", "u1", "u2", "u3", "u4" };
    static const mq_role roles[5] = { MQ_ROLE_POSITION, MQ_ROLE_VELOCITY, MQ_ROLE_ATTITUDE,
                                      MQ_ROLE_BODY_RATE, MQ_ROLE_ROTOR_SPEED };
    for (int i = 0; i < 16; i++) {
        mq_channel c = { names[i], "", roles[i < 12 ? i / 3 : 4], i < 12 ? i % 3 : i - 12 };
        states[i] = c;
    }
    for (int i = 0; i < 4; i++) {
        mq_channel c = { names[16 + i], "", MQ_ROLE_ROTOR_COMMAND, i };
        inputs[i] = c;
    }
}

static void *create(const mq_component *component, const mq_value *p, const mq_env *env,
                    char *err, size_t errlen)
{
    (void)component;
    (void)p;
    (void)env;
    (void)err;
    (void)errlen;
    static int instance;
    return &instance;
}

static void deriv(void *self, double t, const double *x, const double *u, const mq_wrench *d,
                  double *dx)
{
    (void)self;
    (void)t;
    (void)x;
    (void)u;
    (void)d;
    memset(dx, 0, 16 * sizeof *dx);
}

static void vehicle(void *self, mq_vehicle *out)
{
    (void)self;
    const mq_vehicle ardrone2 = { 0.429, 9.80665, 0.1785, { 2.238e-3, 2.986e-3, 4.804e-3 },
                                  2.030e-5, 8.050e-6, 2.423e-7, 4.718e-3, 1, 1047 };
    *out = ardrone2;
}

static const mq_plant_ops ops = {
    .size = sizeof ops, .nx = 16, .nu = 4, .states = states, .inputs = inputs,
    .create = create, .deriv = deriv, .vehicle = vehicle,
};

static const mq_component plant510 = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_PLANT, "plant510", "1.0",
    "a still multirotor described as of ABI 5.10", { NULL, 0, NULL, 0 }, { .plant = &ops }, NULL,
};

MQ_PLUGIN(plant510)
{
    name_channels();
    return &plant510;
}
