/*
 * truncnormal.c - the normal distribution restricted to [lo, hi], computed
 * anywhere: far in a tail ([8, 9], [30, 31] or [-9, -8] sigmas), across
 * the centre, on intervals of any width. Every probability is a band
 * integral of the standard density phi over [y, y + s], in units of phi(c)
 * at c, the point of the interval nearest mu, so that none underflows: a
 * band on one side of 0 from its end w nearest 0 is phi(w) times
 *
 *   K(x, h) = integral over [0, h] of exp(-x s - s^2 / 2) ds,   x >= 0,
 *
 * by a Gauss-Legendre sum where the exponent stays below 1 over the band
 * (a narrow band: no difference of nearly equal tails), and otherwise as
 * R(x) - exp(-x h - h^2 / 2) R(x + h) with the Mills ratio R = Q / phi
 * (normal.c), a difference that loses less than a factor 1.6. A band
 * across 0 is the sum of its two sides. So the CDF at x is the band from
 * lo to x over the whole, its complement the band from x to hi, each to
 * about 1e-15 relative; a quantile in the lower half of the probability
 * is the distance from lo where the band reaches u times the whole, in the
 * upper half the distance from hi (Newton's method inside a bracket), so
 * that values near a bound keep their digits. The mean and variance are
 * Gauss-Legendre sums of the density relative to phi(c).
 */
#include <math.h>
#include <pthread.h>

#include "gauss_rules.h"
#include "normal.h"
#include "root.h"
#include "truncnormal.h"

#define SQRT_2PI 2.50662827463100050242
#define INV_SQRT_2PI 0.39894228040143267794

/* The 32-point Gauss-Legendre rule on [-1, 1] (weights of sum 1), made
 * once. */
static double gl_x[32], gl_w[32];
static pthread_once_t gl_once = PTHREAD_ONCE_INIT;

static void make_rule(void)
{
    mq_gauss_legendre_rule(32, gl_x, gl_w, NULL);
}

/* K(x, h) for x >= 0, h >= 0 (h may be infinite). */
static double band_from(double x, double h)
{
    if (!(h > 0))
        return 0;
    double e = h * (x + 0.5 * h);
    if (e > 1)
        return mq_normal_mills(x) - (isinf(h) ? 0 : exp(-e) * mq_normal_mills(x + h));
    pthread_once(&gl_once, make_rule);
    double sum = 0;
    for (int j = 0; j < 32; j++) {
        double s = 0.5 * h * (1 + gl_x[j]);
        sum += gl_w[j] * exp(-s * (x + 0.5 * s));
    }
    return h * sum;
}

/* A truncated normal in standard units: bounds [a, b] = (lo - mu, hi -
 * mu) / sigma, reflected (z -> -z, flip -1) when b <= 0 or only a is
 * infinite, so that b > 0 and a is finite unless both are; c = max(a, 0)
 * the point nearest 0; mass the band of [a, b]. The bound a is physical lo
 * (flip 1) or hi (flip -1); width = (hi - lo) / sigma, exact where b - a
 * is not (a narrow interval far from mu). */
typedef struct {
    const mq_dist *d;
    double a, b, c, width, mass;
    int flip;
} tnorm;

/* The integral of phi over [y, y + s] within [a, b], over phi(c). */
static double band(const tnorm *t, double y, double s)
{
    double top = y + s, w = y >= 0 ? y : top <= 0 ? top : 0;
    double scale = exp(-0.5 * (w - t->c) * (w + t->c));
    if (y >= 0)
        return scale * band_from(y, s);
    if (top <= 0)
        return scale * band_from(-top, s);
    return scale * (band_from(0, -y) + band_from(0, top));
}

/* phi(y) / phi(c): the slope of a band at its moving end y. */
static double density(const tnorm *t, double y)
{
    return exp(-0.5 * (y - t->c) * (y + t->c));
}

static tnorm tnorm_of(const mq_dist *d)
{
    tnorm t = { d, (d->p3 - d->p1) / d->p2, (d->p4 - d->p1) / d->p2, 0, (d->p4 - d->p3) / d->p2,
                0, 1 };
    if (t.b <= 0 || (isinf(t.a) && isfinite(t.b))) {
        double a = t.a;
        t.a = -t.b;
        t.b = -a;
        t.flip = -1;
    }
    t.c = fmax(t.a, 0);
    t.mass = isinf(t.a) ? SQRT_2PI : band(&t, t.a, t.width);
    return t;
}

int mq_truncnormal_resolved(const mq_dist *d)
{
    tnorm t = tnorm_of(d);
    return t.mass > 0 && isfinite(t.mass);
}

/* The physical value at standard distance s from bound a (from_a) or b. */
static double physical(const tnorm *t, double s, int from_a)
{
    const mq_dist *d = t->d;
    int from_lo = from_a == (t->flip > 0);
    return from_lo ? fmin(d->p4, d->p3 + d->p2 * s) : fmax(d->p3, d->p4 - d->p2 * s);
}

double mq_truncnormal_cdf(const mq_dist *d, double x)
{
    if (isnan(x))
        return NAN;
    if (x <= d->p3)
        return 0;
    if (x >= d->p4)
        return 1;
    tnorm t = tnorm_of(d);
    if (isinf(t.a)) /* no bound: the normal itself */
        return mq_normal_cdf((x - d->p1) / d->p2);
    /* the distances from a and b, measured from the physical bounds */
    double from_lo = (x - d->p3) / d->p2, from_hi = (d->p4 - x) / d->p2;
    double sa = t.flip > 0 ? from_lo : from_hi, sb = t.flip > 0 ? from_hi : from_lo;
    double below = band(&t, t.a, sa) / t.mass; /* of the reflected variable */
    double above = isinf(sb) ? band(&t, t.a + sa, INFINITY) / t.mass
                             : band(&t, t.b - sb, sb) / t.mass;
    /* the smaller directly, the larger as 1 less the smaller */
    double mine = t.flip > 0 ? below : above, other = t.flip > 0 ? above : below;
    return fmin(1, fmax(0, mine <= other ? mine : 1 - other));
}

/* The equation of a quantile: the logarithm of a band of the reflected
 * variable less that of `target` (concave: the bands are log-concave),
 * as a function of the distance s from a (lower half) or from b (upper
 * half; from a, decreasing, when b is infinite). */
typedef struct {
    const tnorm *t;
    double target;
    int half; /* 0 lower, 1 upper from b, 2 upper from a */
} equation;

static double quantile_gap(void *ctx, double s, double *slope)
{
    const equation *e = ctx;
    const tnorm *t = e->t;
    double y = e->half == 1 ? t->b - s : t->a + s;
    double mass = e->half == 0 ? band(t, t->a, s) : e->half == 1 ? band(t, y, s)
                                                                 : band(t, y, INFINITY);
    *slope = density(t, y) / mass;
    return e->half == 2 ? log(e->target) - log(mass) : log(mass) - log(e->target);
}

double mq_truncnormal_quantile(const mq_dist *d, double u, double v)
{
    tnorm t = tnorm_of(d);
    if (t.flip < 0) { /* the reflected variable's quantile at v */
        double w = u;
        u = v;
        v = w;
    }
    if (!(u > 0))
        return physical(&t, 0, 1);
    if (!(v > 0))
        return physical(&t, 0, 0);
    if (isinf(t.a)) /* no bound: the normal itself */
        return d->p1 + d->p2 * (u <= v ? mq_normal_quantile(u) : -mq_normal_quantile(v));
    /* first guesses: in a tail the distance where the density at the bound
     * would hold the probability, across the centre Phi^-1 of it */
    equation e = { &t, u <= v ? u * t.mass : v * t.mass, 0 };
    double guess, s;
    if (u <= v) {
        guess = t.a < 0 ? mq_normal_quantile(mq_normal_cdf(t.a) + e.target * INV_SQRT_2PI) - t.a
                        : e.target / density(&t, t.a);
        s = mq_root_increasing(quantile_gap, &e, guess, 0, t.width, MQ_ROOT_LINEAR);
        return physical(&t, s, 1);
    }
    if (isinf(t.b)) {
        e.half = 2;
        guess = t.a < 0 ? -mq_normal_quantile(e.target * INV_SQRT_2PI) - t.a : 0;
        s = mq_root_increasing(quantile_gap, &e, guess, 0, INFINITY, MQ_ROOT_LINEAR);
        return physical(&t, s, 1);
    }
    e.half = 1;
    guess = t.a < 0 ? t.b + mq_normal_quantile(mq_normal_cdf(-t.b) + e.target * INV_SQRT_2PI)
                    : e.target / density(&t, t.b);
    s = mq_root_increasing(quantile_gap, &e, guess, 0, t.width, MQ_ROOT_LINEAR);
    return physical(&t, s, 0);
}

/* The mean of t in standard units less c (times flip: the mean's offset
 * from the bound that is its own), and its variance. The density
 * relative to phi(c) at z = c + s is exp(-c s - s^2 / 2), summed by
 * Gauss-Legendre panels over the s where it exceeds e^-60 (panels of at
 * most e^-2.5 of decay), the variance about the mean in a second pass: no
 * sum cancels, however far the tail. */
static void tnorm_moments(const tnorm *t, double *mean, double *var)
{
    pthread_once(&gl_once, make_rule);
    double c = t->c;
    double reach = 120 / (c + hypot(c, sqrt(120.0))); /* c s + s^2 / 2 = 60 */
    double lo = fmax(t->a - c, t->a >= 0 ? 0 : -reach), hi = fmin(t->b - c, reach);
    int panels = (int)fmin(256, fmax(1, ceil((hi - lo) / (reach / 24))));
    double h = (hi - lo) / panels, s0 = 0, s1 = 0, s2 = 0;
    for (int pass = 0; pass < 2; pass++)
        for (int p = 0; p < panels; p++)
            for (int j = 0; j < 32; j++) {
                double s = lo + (p + 0.5) * h + 0.5 * h * gl_x[j];
                double w = h * gl_w[j] * exp(-c * s - 0.5 * s * s);
                if (pass == 0) {
                    s0 += w;
                    s1 += w * s;
                } else {
                    s2 += w * (s - s1 / s0) * (s - s1 / s0);
                }
            }
    *mean = t->flip * (s1 / s0);
    *var = s2 / s0;
}

void mq_truncnormal_moments(const mq_dist *d, double *mean, double *var)
{
    tnorm t = tnorm_of(d);
    double m, v;
    tnorm_moments(&t, &m, &v); /* from the near bound, which is exact */
    *mean = (t.a < 0 ? d->p1 : t.flip > 0 ? d->p3 : d->p4) + d->p2 * m;
    *var = d->p2 * d->p2 * v;
}
