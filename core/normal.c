/*
 * normal.c - the standard normal distribution: its CDF through erfc, its
 * quantile function after Wichura (AS 241, Appl. Statist. 37, 1988), and
 * the Mills ratio of its upper tail.
 */
#include <math.h>

#include "normal.h"

#define SQRT_2PI 2.50662827463100050242
#define SQRT1_2 0.70710678118654752440

/* The degree-7 polynomial c[0] + c[1] x + ... + c[7] x^7 (Horner). */
static double poly7(const double c[8], double x)
{
    double s = c[7];
    for (int k = 6; k >= 0; k--)
        s = s * x + c[k];
    return s;
}

/* Phi^-1(p) for p in (0, 1), about 1e-16 relative (AS 241, PPND16): a
 * rational function of (p - 1/2)^2 in the centre, and of sqrt(-log(tail
 * probability)) in two ranges of the tails. */
static double ppnd16(double p)
{
    static const double centre_num[8] = {
        3.3871328727963666080e0, 1.3314166789178437745e2, 1.9715909503065514427e3,
        1.3731693765509461125e4, 4.5921953931549871457e4, 6.7265770927008700853e4,
        3.3430575583588128105e4, 2.5090809287301226727e3 };
    static const double centre_den[8] = {
        1.0, 4.2313330701600911252e1, 6.8718700749205790830e2, 5.3941960214247511077e3,
        2.1213794301586595867e4, 3.9307895800092710610e4, 2.8729085735721942674e4,
        5.2264952788528545610e3 };
    static const double near_num[8] = {
        1.42343711074968357734e0, 4.63033784615654529590e0, 5.76949722146069140550e0,
        3.64784832476320460504e0, 1.27045825245236838258e0, 2.41780725177450611770e-1,
        2.27238449892691845833e-2, 7.74545014278341407640e-4 };
    static const double near_den[8] = {
        1.0, 2.05319162663775882187e0, 1.67638483018380384940e0, 6.89767334985100004550e-1,
        1.48103976427480074590e-1, 1.51986665636164571966e-2, 5.47593808499534494600e-4,
        1.05075007164441684324e-9 };
    static const double far_num[8] = {
        6.65790464350110377720e0, 5.46378491116411436990e0, 1.78482653991729133580e0,
        2.96560571828504891230e-1, 2.65321895265761230930e-2, 1.24266094738807843860e-3,
        2.71155556874348757815e-5, 2.01033439929228813265e-7 };
    static const double far_den[8] = {
        1.0, 5.99832206555887937690e-1, 1.36929880922735805310e-1, 1.48753612908506148525e-2,
        7.86869131145613259100e-4, 1.84631831751005468180e-5, 1.42151175831644588870e-7,
        2.04426310338993978564e-15 };

    double q = p - 0.5;
    if (fabs(q) <= 0.425) {
        double r = 0.180625 - q * q;
        return q * poly7(centre_num, r) / poly7(centre_den, r);
    }
    double r = sqrt(-log(q < 0 ? p : 1 - p)), x;
    if (r <= 5) {
        r -= 1.6;
        x = poly7(near_num, r) / poly7(near_den, r);
    } else {
        r -= 5;
        x = poly7(far_num, r) / poly7(far_den, r);
    }
    return q < 0 ? -x : x;
}

double mq_normal_quantile(double p)
{
    if (!(p > 0 && p < 1))
        return p == 0 ? -INFINITY : p == 1 ? INFINITY : NAN;
    return ppnd16(p);
}

double mq_normal_cdf(double z)
{
    return 0.5 * erfc(-z / sqrt(2.0));
}

/* Below 3 from erfc, with exp(x^2 / 2) of x^2 split exactly in two (its
 * rounding would cost x^2 ulps); from 3 on by the continued fraction
 * 1 / (x + 1 / (x + 2 / (x + 3 / (x + ...)))) (modified Lentz), of 52
 * terms at 3 and fewer beyond. */
double mq_normal_mills(double x)
{
    if (x < 3) {
        double h = x * x, l = fma(x, x, -h);
        return 0.5 * erfc(x * SQRT1_2) * exp(0.5 * h) * exp(0.5 * l) * SQRT_2PI;
    }
    if (isinf(x))
        return 0;
    const double tiny = 1e-300;
    double f = x, c = x, dd = 0;
    for (int n = 1; n < 200; n++) {
        dd = x + n * dd;
        dd = 1 / (fabs(dd) < tiny ? tiny : dd);
        c = x + n / c;
        c = fabs(c) < tiny ? tiny : c;
        double del = c * dd;
        f *= del;
        if (fabs(del - 1) < 1e-16)
            break;
    }
    return 1 / f;
}
