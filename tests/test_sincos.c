/*
 * test_sincos.c - the multirotors' sin and cos of an attitude angle
 * (rc_sincos, plugins/plants/rotorcraft.c), which the batched derivative
 * computes lane by lane, against libm: within 2 ulp of libm's values (an
 * absolute 2^-52 where they are small) over the whole range of the
 * reduction, |a| <= 2^20, near every multiple of pi/4 there, and
 * libm's own values beyond and for what is not a number; sin^2 + cos^2 = 1
 * to rounding; sin 0 and cos 0 exact.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "rotorcraft.h"

static uint64_t state = 0x9e3779b97f4a7c15u;

/* A uniform number in [0, 1) (xorshift64*). */
static double uniform(void)
{
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return (double)((state * 2685821657736338717u) >> 11) * 0x1p-53;
}

/* The error of got against want in ulps of want where |want| > 1/2, in
 * units of 2^-53 (an ulp of 1/2) where it is smaller. */
static double error_ulps(double got, double want)
{
    double unit = fabs(want) > 0x1p-1 ? nextafter(fabs(want), INFINITY) - fabs(want) : 0x1p-53;
    return fabs(got - want) / unit;
}

static double worst = 0;

static void compare(double a)
{
    double s, c;
    rc_sincos(a, &s, &c);
    double es = error_ulps(s, sin(a)), ec = error_ulps(c, cos(a));
    worst = fmax(worst, fmax(es, ec));
    if (es > 2 || ec > 2)
        CHECK(0, "rc_sincos(%.17g) = (%.17g, %.17g), libm (%.17g, %.17g): %.2f and %.2f ulp", a, s,
              c, sin(a), cos(a), es, ec);
    CHECK(fabs(s * s + c * c - 1) <= 4 * 0x1p-52, "sin^2 + cos^2 = 1 at %.17g", a);
}

int main(void)
{
    /* log-uniform magnitudes from 2^-30 to 2^20, both signs */
    for (int i = 0; i < 200000; i++) {
        double a = exp2(-30 + 50 * uniform()) * (uniform() < 0.5 ? -1 : 1);
        compare(a);
    }
    /* near every multiple of pi/4 up to 2^12 turns, where the reduction
     * cancels most */
    for (int k = -(1 << 14); k <= 1 << 14; k++) {
        double m = k * (MQ_PI / 4);
        compare(m);
        compare(nextafter(m, INFINITY));
        compare(nextafter(m, -INFINITY));
    }
    CHECK(worst <= 2, "the largest error against libm: %.3f ulp", worst);
    printf("largest error against libm: %.3f ulp\n", worst);

    /* beyond the reduction and not numbers: libm's own values */
    const double beyond[] = { 0x1p20 * 1.5, -1e7, 1e300, INFINITY, -INFINITY, NAN };
    for (size_t i = 0; i < sizeof beyond / sizeof *beyond; i++) {
        double s, c, ls = sin(beyond[i]), lc = cos(beyond[i]);
        rc_sincos(beyond[i], &s, &c);
        CHECK(memcmp(&s, &ls, sizeof s) == 0 && memcmp(&c, &lc, sizeof c) == 0,
              "rc_sincos(%g) is libm's", beyond[i]);
    }
    /* zero: sin 0 and cos 0 exactly (sin -0 is +0 here: -0 + (-0) z P_s(0)) */
    for (int sign = -1; sign <= 1; sign += 2) {
        double s, c;
        rc_sincos(sign * 0.0, &s, &c);
        CHECK(s == 0 && c == 1, "sin(%g0) = %g, cos = %g", (double)sign, s, c);
    }
    return check_report("test_sincos");
}
