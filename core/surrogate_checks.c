/*
 * surrogate_checks.c - the checks of a method's answers before they are
 * passed on: its values finite wherever they are drawn, its moments and
 * Sobol indices within the values they can take (clipped into them from
 * within rounding), its expansion within the caps below; what it gave
 * refused otherwise, naming the method, the output and what was expected.
 */
#include <math.h>
#include <stdio.h>

#include "parallel.h"
#include "surrogate_struct.h"

/* The most terms of an expansion, and the highest degree of a germ in a
 * term: what the host's own bases may hold (uq.pce's cap), and a degree
 * far beyond where orthonormal recurrences stay accurate. A term's
 * degrees and an output's terms are read by every query of the expansion,
 * which cannot see how much the method allocated: a count above the cap
 * is refused before any is read. */
enum { MAX_TERMS = 200000, MAX_DEGREE = 1000 };
/* The most degrees (terms x germs) of an expansion, as of a host's basis. */
static const double MAX_DEGREES = 1e8;

/* MQ_ERR_MODEL with err: s's method gave `gave` for output o where
 * `expected` was expected. */
mq_errcode mq_surrogate_refuse(const mq_surrogate *s, int o, const char *gave, const char *expected,
                               mq_error *err)
{
    char name[96];
    mq_surrogate_output_name(s->study, o, name, sizeof name);
    if (mq_parallel_interrupted()) /* the method's loops stopped: not its answer */
        return mq_error_set(err, MQ_ERR_MODEL, "%s: interrupted while computing output %s",
                            s->method->name, name);
    return mq_error_set(err, MQ_ERR_MODEL, "%s: gave %s for output %s; expected %s",
                        s->method->name, gave, name, expected);
}

/* MQ_OK when the values out (n x nk, column-major) of outputs k0 .. k0 +
 * nk - 1 at the n points xi are finite; else an error naming the first
 * that is not, with its point (its first germs). */
mq_errcode mq_surrogate_check_values(const mq_surrogate *s, int n, const double *xi, int k0, int nk,
                                     const double *out, mq_error *err)
{
    size_t all = (size_t)n * (size_t)nk, j = 0;
    while (j < all && isfinite(out[j]))
        j++;
    if (j == all)
        return MQ_OK;
    int i = (int)(j % (size_t)n), shown = s->d < 4 ? s->d : 4;
    char gave[192], v[32];
    mq_format_number(out[j], v, sizeof v);
    int at = snprintf(gave, sizeof gave, "the value %s at germ point %d of %d, xi = (", v, i + 1,
                      n);
    for (int m = 0; m < shown; m++) {
        mq_format_number(xi[(size_t)i * (size_t)s->d + (size_t)m], v, sizeof v);
        at += snprintf(gave + at, sizeof gave - (size_t)at, "%s%s", m ? ", " : "", v);
    }
    snprintf(gave + at, sizeof gave - (size_t)at, "%s)", shown < s->d ? ", ..." : "");
    return mq_surrogate_refuse(s, k0 + (int)(j / (size_t)n), gave, "a finite number", err);
}

/* MQ_OK when mean and var, the moments of output k, are finite and var
 * at least 0 within rounding (clipped to 0); else an error. */
mq_errcode mq_surrogate_check_moments(const mq_surrogate *s, int k, double *mean, double *var,
                                      mq_error *err)
{
    if (isfinite(*mean) && isfinite(*var) &&
        *var >= -MQ_SURROGATE_ROUNDING * (1 + *mean * *mean)) {
        *var = fmax(*var, 0);
        return MQ_OK;
    }
    char gave[96], m[32], v[32];
    mq_format_number(*mean, m, sizeof m);
    mq_format_number(*var, v, sizeof v);
    snprintf(gave, sizeof gave, "the mean %s and variance %s", m, v);
    return mq_surrogate_refuse(s, k, gave, "a finite mean and a variance of at least 0", err);
}

/* MQ_OK when first and total (d each), the Sobol indices of output k, lie
 * in [0, 1] and first[i] <= total[i], within rounding (clipped into
 * place); else an error naming the first index that does not. */
mq_errcode mq_surrogate_check_indices(const mq_surrogate *s, int k, double *first, double *total,
                                      mq_error *err)
{
    for (int i = 0; i < s->d; i++) {
        int inside = first[i] >= -MQ_SURROGATE_ROUNDING &&
                     first[i] <= 1 + MQ_SURROGATE_ROUNDING &&
                     total[i] >= -MQ_SURROGATE_ROUNDING && total[i] <= 1 + MQ_SURROGATE_ROUNDING;
        if (inside && first[i] <= total[i] + MQ_SURROGATE_ROUNDING) {
            total[i] = fmin(fmax(total[i], 0), 1);
            first[i] = fmin(fmax(first[i], 0), total[i]);
            continue;
        }
        char gave[160], f[32], t[32];
        mq_format_number(first[i], f, sizeof f);
        mq_format_number(total[i], t, sizeof t);
        snprintf(gave, sizeof gave, "the Sobol indices first %s and total %s of input %s", f, t,
                 mq_space_name(mq_study_space(s->study), i));
        return mq_surrogate_refuse(s, k, gave, inside ? "a first-order index at most the total"
                                         : "indices in [0, 1]", err);
    }
    return MQ_OK;
}

/* MQ_OK when output k's expansion, P terms of degrees deg and
 * coefficients c as the method gave them, is one the host can read: at
 * most MAX_TERMS terms and MAX_DEGREES degrees, arrays given for its
 * terms, degrees 0 to MAX_DEGREE, finite coefficients whose squares sum
 * to a finite number. */
mq_errcode mq_surrogate_check_expansion(const mq_surrogate *s, int k, int P, const int *deg,
                                        const double *c, mq_error *err)
{
    char gave[128], expected[96];
    if (P < 0 || P > MAX_TERMS || (double)P * s->d > MAX_DEGREES) {
        snprintf(gave, sizeof gave, "an expansion of %d terms in %d germs", P, s->d);
        snprintf(expected, sizeof expected, "at most %d terms and %.3g degrees", MAX_TERMS,
                 MAX_DEGREES);
        return mq_surrogate_refuse(s, k, gave,
                                   P < 0 ? "a count of terms, or -1 for none" : expected, err);
    }
    if (P > 0 && (!deg || !c)) {
        snprintf(gave, sizeof gave, "an expansion of %d terms without its %s", P,
                 !deg ? "degrees" : "coefficients");
        return mq_surrogate_refuse(s, k, gave, "both arrays", err);
    }
    double squares = 0; /* the expansion's variance and its shares are sums of them */
    for (int j = 0; j < P; j++) {
        for (int i = 0; i < s->d; i++) {
            int a = deg[(size_t)j * (size_t)s->d + (size_t)i];
            if (a >= 0 && a <= MAX_DEGREE)
                continue;
            snprintf(gave, sizeof gave, "degree %d of germ %d in term %d", a, i + 1, j + 1);
            snprintf(expected, sizeof expected, "degrees 0 to %d", MAX_DEGREE);
            return mq_surrogate_refuse(s, k, gave, expected, err);
        }
        squares += c[j] * c[j];
        if (!isfinite(squares)) {
            char v[32];
            mq_format_number(c[j], v, sizeof v);
            snprintf(gave, sizeof gave, "the coefficient %s of term %d", v, j + 1);
            return mq_surrogate_refuse(s, k, gave, "finite coefficients whose squares sum to a "
                                       "finite number", err);
        }
    }
    return MQ_OK;
}
