/*
 * calibrate.c - parameters fitted to observations by bounded nonlinear
 * least squares: minimise cost = |r(x)|^2 / 2 over the box lo <= x <= hi.
 *
 * Levenberg-Marquardt (Marquardt 1963, with his scaling by diag(J'J)) on a
 * forward-difference Jacobian: each Jacobian is one batch of d points
 * (stepping inward at a bound), which a caller runs as one ensemble, in
 * parallel; a step is clamped into the box, accepted when it lowers the
 * cost (the damping then falls tenfold), else the damping rises tenfold.
 * Nelder-Mead (Nelder and Mead 1965, the standard coefficients, vertices
 * clamped into the box) for residuals that are not smooth; its covariance
 * comes from a Jacobian at the end.
 *
 * The covariance of the fit is s^2 (J'J)^-1 at the solution, s^2 = 2 cost /
 * (m - d) the residuals' variance (for m > d): the Gauss-Newton
 * approximation, exact for a model linear in x. A caution goes with a fit
 * whose s^2 is far above 1 or whose parameters are not identifiable apart.
 *
 * Every point evaluated is clamped into the box first, so that a step
 * that lands past a bound by rounding is evaluated on it.
 */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lapacke.h>

#include "mavuq/uq.h"

/* What a fit carries between its steps. */
typedef struct {
    int d, m;
    const double *lo, *hi;
    const char *const *names; /* NULL: x1, x2, ... */
    mq_residual_fn f;
    void *ctx;
    int evaluations, max_evaluations;
    mq_error *err;
} problem;

/* The name of parameter j (buf holds a made-up one). */
static const char *name_of(const problem *p, int j, char buf[16])
{
    if (p->names && p->names[j])
        return p->names[j];
    snprintf(buf, 16, "x%d", j + 1);
    return buf;
}

/* The point x as "a = 1, b = 2" into buf (cut short with "..."). */
static const char *describe(const problem *p, const double *x, char *buf, size_t len)
{
    size_t at = 0;
    buf[0] = '\0';
    for (int j = 0; j < p->d && at < len; j++) {
        char own[16];
        at += (size_t)snprintf(buf + at, len - at, "%s%s = %.12g", j ? ", " : "",
                               name_of(p, j, own), x[j]);
    }
    if (at >= len && len > 4)
        memcpy(buf + len - 4, "...", 4);
    return buf;
}

static void clamp(const problem *p, double *x)
{
    for (int j = 0; j < p->d; j++)
        x[j] = fmin(p->hi[j], fmax(p->lo[j], x[j]));
}

/* Residuals at n points, each clamped into the box first; MQ_OK, or the
 * callback's error (interrupt: 1), or -1 for a residual not finite. */
static int evaluate(problem *p, int n, double *x, double *r)
{
    for (int k = 0; k < n; k++)
        clamp(p, x + (size_t)k * (size_t)p->d);
    int rc = p->f(p->ctx, n, x, r, p->err);
    if (rc != 0) /* stopped or failed: the batch does not count */
        return rc;
    p->evaluations += n;
    for (size_t i = 0; i < (size_t)n * (size_t)p->m; i++)
        if (!isfinite(r[i])) {
            char at[256];
            mq_error_set(p->err, MQ_ERR_MODEL, "residual %zu at %s: expected a finite number, "
                         "got %g", i % (size_t)p->m + 1,
                         describe(p, x + i / (size_t)p->m * (size_t)p->d, at, sizeof at), r[i]);
            return -1;
        }
    return 0;
}

static double half_square(const double *r, int m)
{
    double s = 0;
    for (int i = 0; i < m; i++)
        s += r[i] * r[i];
    return s / 2;
}

/* The forward-difference Jacobian J (m x d, column-major) at x with
 * residuals r: one batch of d points, each stepping inward at a bound (a
 * step at most half the box's width); -1 with an error naming the
 * parameter whose derivatives are not finite (their squares overflow). */
static int jacobian(problem *p, const double *x, const double *r, double *J, double *pts,
                    double *rs)
{
    int d = p->d, m = p->m;
    for (int j = 0; j < d; j++) {
        double width = p->hi[j] - p->lo[j];
        double step = fmin(sqrt(DBL_EPSILON) * fmax(fabs(x[j]), 1e-3 * width), width / 2);
        memcpy(pts + (size_t)j * (size_t)d, x, sizeof(double) * (size_t)d);
        pts[(size_t)j * (size_t)d + (size_t)j] += x[j] + step <= p->hi[j] ? step : -step;
    }
    int rc = evaluate(p, d, pts, rs);
    if (rc != 0)
        return rc;
    for (int j = 0; j < d; j++) {
        double hj = pts[(size_t)j * (size_t)d + (size_t)j] - x[j], square = 0; /* the step as taken */
        for (int i = 0; i < m; i++) {
            double e = (rs[(size_t)j * (size_t)m + (size_t)i] - r[i]) / hj;
            J[(size_t)j * (size_t)m + (size_t)i] = e;
            square += e * e;
        }
        if (!isfinite(square)) {
            char own[16], at[256];
            mq_error_set(p->err, MQ_ERR_MODEL, "the derivatives of the residuals by %s at %s: "
                         "expected finite numbers, got a sum of squares of %g: scale the "
                         "residuals down (weights)", name_of(p, j, own),
                         describe(p, x, at, sizeof at), square);
            return -1;
        }
    }
    return 0;
}

/* A = J'J (d x d) and, unless g is NULL, g = J'r. */
static void normal_equations(int m, int d, const double *J, const double *r, double *A, double *g)
{
    for (int a = 0; a < d; a++) {
        double s = 0;
        for (int i = 0; g && i < m; i++)
            s += J[(size_t)a * (size_t)m + (size_t)i] * r[i];
        if (g)
            g[a] = s;
        for (int b = 0; b <= a; b++) {
            double t = 0;
            for (int i = 0; i < m; i++)
                t += J[(size_t)a * (size_t)m + (size_t)i] * J[(size_t)b * (size_t)m + (size_t)i];
            A[(size_t)a * (size_t)d + (size_t)b] = A[(size_t)b * (size_t)d + (size_t)a] = t;
        }
    }
}

/* inverse = (J'J)^-1; NAN entries when J'J is singular or m <= d. */
static void inverse_normal(int m, int d, const double *J, double *inverse)
{
    normal_equations(m, d, J, NULL, inverse, NULL);
    int ok = m > d && LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', d, inverse, d) == 0 &&
             LAPACKE_dpotri(LAPACK_COL_MAJOR, 'L', d, inverse, d) == 0;
    for (int a = 0; a < d; a++)
        for (int b = 0; b <= a; b++) {
            double v = ok ? inverse[(size_t)b * (size_t)d + (size_t)a] : NAN;
            inverse[(size_t)a * (size_t)d + (size_t)b] = inverse[(size_t)b * (size_t)d + (size_t)a] = v;
        }
}

/* Levenberg-Marquardt from x (fitted in place; residuals r, Jacobian J). */
static int levenberg_marquardt(problem *p, double tol, double *x, double *r, double *J,
                               int *iterations, mq_calibrate_status *status)
{
    int d = p->d, m = p->m;
    size_t dd = (size_t)d * (size_t)d;
    double *A = malloc(sizeof(double) * dd), *M = malloc(sizeof(double) * dd);
    double *g = malloc(sizeof(double) * (size_t)d), *step = malloc(sizeof(double) * (size_t)d);
    double *trial = malloc(sizeof(double) * (size_t)d), *rt = malloc(sizeof(double) * (size_t)m);
    double *pts = malloc(sizeof(double) * dd), *rs = malloc(sizeof(double) * (size_t)d * (size_t)m);
    int rc = A && M && g && step && trial && rt && pts && rs ? 0 : -1;
    if (rc)
        mq_error_set(p->err, MQ_ERR_NOMEM, "out of memory");
    double cost = half_square(r, m), lambda = 1e-3;
    *status = MQ_CALIBRATE_MAX_EVALUATIONS;
    while (rc == 0 && p->evaluations + d + 1 <= p->max_evaluations) {
        if ((rc = jacobian(p, x, r, J, pts, rs)) != 0)
            break;
        normal_equations(m, d, J, r, A, g);
        ++*iterations;
        int accepted = 0;
        double moved = 0, scale = 0;
        while (!accepted && lambda < 1e12 && p->evaluations < p->max_evaluations) {
            double top = 0;
            for (int a = 0; a < d; a++)
                top = fmax(top, A[(size_t)a * (size_t)d + (size_t)a]);
            memcpy(M, A, sizeof(double) * dd);
            for (int a = 0; a < d; a++) {
                double diag = fmax(A[(size_t)a * (size_t)d + (size_t)a], 1e-12 * top + DBL_MIN);
                M[(size_t)a * (size_t)d + (size_t)a] += lambda * diag;
                step[a] = -g[a];
            }
            if (LAPACKE_dposv(LAPACK_COL_MAJOR, 'L', d, 1, M, d, step, d) != 0) {
                lambda *= 10;
                continue;
            }
            for (int a = 0; a < d; a++)
                trial[a] = x[a] + step[a];
            if ((rc = evaluate(p, 1, trial, rt)) != 0)
                break;
            double c = half_square(rt, m);
            if (c < cost) {
                moved = scale = 0;
                for (int a = 0; a < d; a++) {
                    moved = fmax(moved, fabs(trial[a] - x[a]));
                    scale = fmax(scale, fabs(x[a]));
                }
                double drop = (cost - c) / fmax(cost, DBL_MIN);
                memcpy(x, trial, sizeof(double) * (size_t)d);
                memcpy(r, rt, sizeof(double) * (size_t)m);
                cost = c;
                lambda = fmax(lambda / 10, 1e-12);
                accepted = 1;
                if (drop < tol || moved <= tol * (scale + tol))
                    *status = MQ_CALIBRATE_CONVERGED;
            } else {
                lambda *= 10;
            }
        }
        if (rc != 0 || *status == MQ_CALIBRATE_CONVERGED)
            break;
        if (!accepted) { /* no step lowers the cost: a minimum to the finite differences */
            *status = lambda >= 1e12 ? MQ_CALIBRATE_CONVERGED : MQ_CALIBRATE_MAX_EVALUATIONS;
            break;
        }
    }
    if (rc == 0) /* the Jacobian at the fit, for its covariance */
        rc = jacobian(p, x, r, J, pts, rs);
    free(A);
    free(M);
    free(g);
    free(step);
    free(trial);
    free(rt);
    free(pts);
    free(rs);
    return rc;
}

/* Nelder-Mead from x in the box (fitted in place, residuals r). */
static int nelder_mead(problem *p, double tol, double *x, double *r, int *iterations,
                       mq_calibrate_status *status)
{
    int d = p->d, m = p->m, n = d + 1;
    double *v = malloc(sizeof(double) * (size_t)n * (size_t)d);
    double *fv = malloc(sizeof(double) * (size_t)n), *rv = malloc(sizeof(double) * (size_t)n * (size_t)m);
    double *c = malloc(sizeof(double) * (size_t)d), *t1 = malloc(sizeof(double) * (size_t)d);
    double *t2 = malloc(sizeof(double) * (size_t)d), *r1 = malloc(sizeof(double) * (size_t)m);
    double *r2 = malloc(sizeof(double) * (size_t)m);
    int rc = v && fv && rv && c && t1 && t2 && r1 && r2 ? 0 : -1;
    if (rc)
        mq_error_set(p->err, MQ_ERR_NOMEM, "out of memory");
    /* the first simplex: x and a tenth of each range away from it, inward */
    for (int k = 0; rc == 0 && k < n; k++) {
        double *vk = v + (size_t)k * (size_t)d;
        memcpy(vk, x, sizeof(double) * (size_t)d);
        if (k > 0) {
            int j = k - 1;
            double s = 0.1 * (p->hi[j] - p->lo[j]);
            vk[j] = x[j] + s <= p->hi[j] ? x[j] + s : x[j] - s;
        }
    }
    if (rc == 0)
        rc = evaluate(p, n, v, rv);
    for (int k = 0; rc == 0 && k < n; k++)
        fv[k] = half_square(rv + (size_t)k * (size_t)m, m);
    *status = MQ_CALIBRATE_MAX_EVALUATIONS;
    while (rc == 0 && p->evaluations + 2 <= p->max_evaluations) {
        /* order: best first */
        for (int a = 1; a < n; a++)
            for (int b = a; b > 0 && fv[b] < fv[b - 1]; b--) {
                double t = fv[b];
                fv[b] = fv[b - 1];
                fv[b - 1] = t;
                for (int j = 0; j < d; j++) {
                    t = v[(size_t)b * (size_t)d + (size_t)j];
                    v[(size_t)b * (size_t)d + (size_t)j] = v[(size_t)(b - 1) * (size_t)d + (size_t)j];
                    v[(size_t)(b - 1) * (size_t)d + (size_t)j] = t;
                }
                for (int i = 0; i < m; i++) {
                    t = rv[(size_t)b * (size_t)m + (size_t)i];
                    rv[(size_t)b * (size_t)m + (size_t)i] = rv[(size_t)(b - 1) * (size_t)m + (size_t)i];
                    rv[(size_t)(b - 1) * (size_t)m + (size_t)i] = t;
                }
            }
        double size = 0, scale = 0;
        for (int k = 1; k < n; k++)
            for (int j = 0; j < d; j++) {
                size = fmax(size, fabs(v[(size_t)k * (size_t)d + (size_t)j] - v[(size_t)j]));
                scale = fmax(scale, fabs(v[(size_t)j]));
            }
        if (fv[n - 1] - fv[0] <= tol * (fabs(fv[0]) + DBL_MIN) && size <= sqrt(tol) * (scale + tol)) {
            *status = MQ_CALIBRATE_CONVERGED;
            break;
        }
        ++*iterations;
        double *worst = v + (size_t)(n - 1) * (size_t)d;
        for (int j = 0; j < d; j++) {
            c[j] = 0;
            for (int k = 0; k < n - 1; k++)
                c[j] += v[(size_t)k * (size_t)d + (size_t)j] / (n - 1);
            t1[j] = c[j] + (c[j] - worst[j]); /* reflection */
        }
        if ((rc = evaluate(p, 1, t1, r1)) != 0)
            break;
        double f1 = half_square(r1, m), fnew = f1;
        const double *take = t1, *rtake = r1;
        if (f1 < fv[0]) { /* expansion */
            for (int j = 0; j < d; j++)
                t2[j] = c[j] + 2 * (c[j] - worst[j]);
            if ((rc = evaluate(p, 1, t2, r2)) != 0)
                break;
            double f2 = half_square(r2, m);
            if (f2 < f1) {
                take = t2, rtake = r2, fnew = f2;
            }
        } else if (f1 >= fv[n - 2]) { /* contraction, towards the better of worst and t1 */
            const double *from = f1 < fv[n - 1] ? t1 : worst;
            for (int j = 0; j < d; j++)
                t2[j] = c[j] + 0.5 * (from[j] - c[j]);
            if ((rc = evaluate(p, 1, t2, r2)) != 0)
                break;
            double f2 = half_square(r2, m);
            if (f2 < fmin(f1, fv[n - 1])) {
                take = t2, rtake = r2, fnew = f2;
            } else { /* shrink towards the best */
                for (int k = 1; k < n; k++)
                    for (int j = 0; j < d; j++) {
                        double *vk = v + (size_t)k * (size_t)d;
                        vk[j] = v[j] + 0.5 * (vk[j] - v[j]);
                    }
                if ((rc = evaluate(p, n - 1, v + d, rv + m)) != 0)
                    break;
                for (int k = 1; k < n; k++)
                    fv[k] = half_square(rv + (size_t)k * (size_t)m, m);
                continue;
            }
        }
        memcpy(worst, take, sizeof(double) * (size_t)d);
        memcpy(rv + (size_t)(n - 1) * (size_t)m, rtake, sizeof(double) * (size_t)m);
        fv[n - 1] = fnew;
    }
    int best = 0;
    for (int k = 1; rc == 0 && k < n; k++)
        if (fv[k] < fv[best])
            best = k;
    if (rc == 0) {
        memcpy(x, v + (size_t)best * (size_t)d, sizeof(double) * (size_t)d);
        memcpy(r, rv + (size_t)best * (size_t)m, sizeof(double) * (size_t)m);
    }
    free(v);
    free(fv);
    free(rv);
    free(c);
    free(t1);
    free(t2);
    free(r1);
    free(r2);
    return rc;
}

void mq_calibrate_defaults(mq_calibrate_settings *s)
{
    *s = (mq_calibrate_settings){ MQ_CALIBRATE_LM, 0, 1e-10, NULL };
}

/* Each parameter's place in the box (-1 on its lower bound, 1 on its
 * upper, 0 inside); a converged fit with one on a bound is at_bound. */
static void find_bounds(const problem *p, mq_calibration *out)
{
    int any = 0;
    for (int j = 0; j < p->d; j++) {
        out->bound[j] = out->x[j] <= p->lo[j] ? -1 : out->x[j] >= p->hi[j] ? 1 : 0;
        any |= out->bound[j] != 0;
    }
    if (any && out->status == MQ_CALIBRATE_CONVERGED)
        out->status = MQ_CALIBRATE_AT_BOUND;
}

/* Append a sentence of the caution ("; " between them), cut short. */
static void add_caution(mq_calibration *out, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
static void add_caution(mq_calibration *out, const char *fmt, ...)
{
    size_t at = strlen(out->caution), room = sizeof out->caution;
    if (at + 4 >= room)
        return;
    if (at > 0)
        at += (size_t)snprintf(out->caution + at, room - at, "; ");
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(out->caution + at, room - at, fmt, ap);
    va_end(ap);
    if (n > 0 && at + (size_t)n >= room)
        memcpy(out->caution + room - 4, "...", 4);
}

/* The caution of a singular J'J (of Jacobian J): it names the parameters
 * the residuals do not depend on, and each pair whose derivatives are
 * parallel within 1e-3. */
static void singular_caution(const problem *p, const double *J, mq_calibration *out)
{
    int d = p->d;
    char a[16], b[16];
    add_caution(out, "J'J is singular: the parameters are not identifiable from these residuals");
    double *A = malloc(sizeof(double) * (size_t)d * (size_t)d);
    if (!A)
        return;
    normal_equations(p->m, d, J, NULL, A, NULL);
    for (int j = 0; j < d; j++) {
        double ajj = A[(size_t)j * (size_t)d + (size_t)j];
        if (ajj == 0)
            add_caution(out, "the residuals do not depend on %s", name_of(p, j, a));
        for (int k = j + 1; k < d && ajj > 0; k++) {
            double akk = A[(size_t)k * (size_t)d + (size_t)k];
            double cosine = A[(size_t)j * (size_t)d + (size_t)k] / sqrt(ajj * akk);
            if (akk > 0 && fabs(cosine) > 1 - 1e-3)
                add_caution(out, "%s and %s are not identifiable apart (the cosine of their "
                            "derivatives %.12g)", name_of(p, j, a), name_of(p, k, b), cosine);
        }
    }
    free(A);
}

/* The caution of a fit (out->caution; "" for none) of Jacobian J and
 * (J'J)^-1 `inverse`: no covariance for m <= d; a singular J'J
 * (singular_caution); s2 far above 1 (above 4 and the 0.999 quantile of
 * chi^2(m - d) / (m - d), by Wilson and Hilferty's cube); a standard
 * error above the width of the parameter's bounds; and each pair of
 * parameters whose correlation is within 1e-3 of +-1. */
static void caution(const problem *p, const double *J, const double *inverse,
                    mq_calibration *out)
{
    int d = p->d, m = p->m;
    char a[16], b[16];
    if (m <= d) {
        add_caution(out, "no standard errors: %d residual%s for %d parameter%s (s^2 needs "
                    "more residuals than parameters)", m, m == 1 ? "" : "s", d, d == 1 ? "" : "s");
        return;
    }
    if (isnan(inverse[0])) {
        singular_caution(p, J, out);
        return;
    }
    double nu = m - d, z = 3.090232306167813; /* the normal's 0.999 quantile */
    double cube = 1 - 2 / (9 * nu) + z * sqrt(2 / (9 * nu));
    if (out->s2 > fmax(4, cube * cube * cube))
        add_caution(out, "s^2 = %.3g: the residuals are %.2g times the noise the weights assume "
                    "(1/weight): the model misfits the targets, or the weights are too large",
                    out->s2, sqrt(out->s2));
    for (int j = 0; j < d; j++) {
        double se = sqrt(out->s2 * inverse[(size_t)j * (size_t)d + (size_t)j]);
        if (se > p->hi[j] - p->lo[j])
            add_caution(out, "%s: its standard error, %.2g, exceeds the width of its bounds, "
                        "%.2g: the targets hardly determine it", name_of(p, j, a), se,
                        p->hi[j] - p->lo[j]);
    }
    for (int j = 0; j < d; j++)
        for (int k = j + 1; k < d; k++) {
            double rho = inverse[(size_t)j * (size_t)d + (size_t)k] /
                         sqrt(inverse[(size_t)j * (size_t)d + (size_t)j] *
                              inverse[(size_t)k * (size_t)d + (size_t)k]);
            if (fabs(rho) > 1 - 1e-3)
                add_caution(out, "%s and %s are not identifiable apart (correlation %.12g): "
                            "the residuals fix a combination of them", name_of(p, j, a),
                            name_of(p, k, b), rho);
        }
}

mq_errcode mq_calibrate(int d, int m, const double *lo, const double *hi, const double *x0,
                        mq_residual_fn f, void *ctx, const mq_calibrate_settings *set,
                        mq_calibration *out, mq_error *err)
{
    memset(out, 0, sizeof *out);
    if (d < 1 || d > 64)
        return mq_error_set(err, MQ_ERR_INVALID, "parameters: expected 1 to 64, got %d", d);
    if (m < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "targets: expected at least one, got none");
    problem p = { d, m, lo, hi, set->names, f, ctx, 0,
                  set->max_evaluations > 0 ? set->max_evaluations : 100 * (d + 1), err };
    for (int j = 0; j < d; j++)
        if (!(lo[j] < hi[j]) || !isfinite(lo[j]) || !isfinite(hi[j]) ||
            !(x0[j] >= lo[j] && x0[j] <= hi[j])) {
            char own[16];
            return mq_error_set(err, MQ_ERR_INVALID, "%s: expected finite bounds lo < hi with "
                                "the start between them, got [%g, %g] and %g",
                                name_of(&p, j, own), lo[j], hi[j], x0[j]);
        }
    if (set->max_evaluations < 0 || !(set->tolerance > 0 && set->tolerance < 1))
        return mq_error_set(err, MQ_ERR_INVALID, "settings: expected max_evaluations >= 0 and a "
                            "tolerance in (0, 1), got %d and %g", set->max_evaluations,
                            set->tolerance);
    out->x = malloc(sizeof(double) * (size_t)d);
    out->r = malloc(sizeof(double) * (size_t)m);
    out->cov = malloc(sizeof(double) * (size_t)d * (size_t)d);
    out->bound = malloc(sizeof(int) * (size_t)d);
    double *J = malloc(sizeof(double) * (size_t)m * (size_t)d);
    if (!out->x || !out->r || !out->cov || !out->bound || !J) {
        free(J);
        mq_calibration_free(out);
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %d residuals", m);
    }
    memcpy(out->x, x0, sizeof(double) * (size_t)d);
    int rc = evaluate(&p, 1, out->x, out->r);
    if (rc == 0 && !isfinite(half_square(out->r, m))) {
        int big = 0;
        for (int i = 1; i < m; i++)
            if (fabs(out->r[i]) > fabs(out->r[big]))
                big = i;
        char at[256];
        mq_error_set(err, MQ_ERR_MODEL, "the cost at the start (%s): expected a finite number, "
                     "got %g: the squares of residuals as large as %g (residual %d) overflow; "
                     "scale them down (weights)", describe(&p, out->x, at, sizeof at),
                     half_square(out->r, m), out->r[big], big + 1);
        rc = -1;
    }
    if (rc == 0 && set->method == MQ_CALIBRATE_NELDER_MEAD) {
        rc = nelder_mead(&p, set->tolerance, out->x, out->r, &out->iterations, &out->status);
        double *pts = malloc(sizeof(double) * (size_t)d * (size_t)d);
        double *rs = malloc(sizeof(double) * (size_t)d * (size_t)m);
        if (rc == 0 && pts && rs)
            rc = jacobian(&p, out->x, out->r, J, pts, rs); /* for the covariance */
        free(pts);
        free(rs);
    } else if (rc == 0) {
        rc = levenberg_marquardt(&p, set->tolerance, out->x, out->r, J, &out->iterations,
                                 &out->status);
    }
    out->evaluations = p.evaluations;
    if (rc > 0) {
        out->status = MQ_CALIBRATE_INTERRUPTED;
        rc = 0;
    }
    if (rc != 0) {
        free(J);
        mq_calibration_free(out);
        return err->code ? err->code : MQ_ERR_MODEL;
    }
    out->cost = half_square(out->r, m);
    out->s2 = m > d ? 2 * out->cost / (m - d) : NAN;
    find_bounds(&p, out);
    if (out->status == MQ_CALIBRATE_INTERRUPTED) {
        for (size_t i = 0; i < (size_t)d * (size_t)d; i++)
            out->cov[i] = NAN;
    } else {
        inverse_normal(m, d, J, out->cov);
        caution(&p, J, out->cov, out);
        for (size_t i = 0; i < (size_t)d * (size_t)d; i++)
            out->cov[i] *= out->s2; /* s2 (J'J)^-1 */
    }
    free(J);
    return MQ_OK;
}

void mq_calibration_free(mq_calibration *c)
{
    free(c->x);
    free(c->r);
    free(c->cov);
    free(c->bound);
    c->x = c->r = c->cov = NULL;
    c->bound = NULL;
}
