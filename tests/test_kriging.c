/*
 * test_kriging.c - one Gaussian process of the kriging surrogate
 * (plugins/surrogates/kriging_gp.c) on the host's services, against
 * independent facts: the closed-form leave-one-out residuals equal N
 * refits without each sample (fixed hyperparameters) to 1e-10 of the
 * outputs' spread, for every kernel, a trend and a nugget; the analytic
 * gradient of the concentrated likelihood equals central differences;
 * the search ends at a stationary point no lower than its starts.
 *
 *   test_kriging                 the checks
 *   test_kriging export DIR      Ishigami from 100 runs, borehole from 200 (10^4
 *                                new points each) and the seed scenario's RMSE(r_x)
 *                                that tests/lua/kriging_closed_loop_export.lua wrote
 *                                into DIR, with this code's predictions and
 *                                likelihoods, as CSV for tests/kriging_openturns.py
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "mavuq/mavuq.h"
#include "kriging.h"

/* A check whose message is the condition itself. */
#define REQUIRE(cond) CHECK(cond, "%s", "as stated")

static const mq_host *host;

/* Ishigami at germs u in [-1, 1]^3 (x = pi u). */
static double ishigami(const double *u)
{
    double x1 = MQ_PI * u[0], x2 = MQ_PI * u[1], x3 = MQ_PI * u[2];
    return sin(x1) + 7 * sin(x2) * sin(x2) + 0.1 * pow(x3, 4) * sin(x1);
}

/* n points in [-1, 1]^3 of stream `stream`, and Ishigami there. */
static void draw(int n, uint64_t stream, double *x, double *y)
{
    for (int i = 0; i < n; i++) {
        double u[2];
        for (int j = 0; j < 3; j++) {
            host->random_units(7, stream, (uint64_t)j, (uint64_t)i, u);
            x[i * 3 + j] = 2 * u[0] - 1;
        }
        y[i] = ishigami(x + i * 3);
    }
}

/* The linear trend of d inputs at n points: 1 and sqrt3 u_j (Legendre's
 * degree 1; for a normal germ the same span as Hermite's u_j). */
static void linear_trend(int n, int d, const double *x, double *F)
{
    for (int i = 0; i < n; i++) {
        F[i] = 1;
        for (int j = 0; j < d; j++)
            F[(size_t)(j + 1) * n + i] = sqrt(3.0) * x[(size_t)i * d + j];
    }
}

/* The closed-form leave-one-out residuals against N refits. */
static void check_loo(int kernel, int p, double eta)
{
    enum { N = 40 };
    double x[N * 3], y[N], F[N * 4], res[N], theta[3] = { 0.35, 0.3, 0.5 };
    draw(N, 1, x, y);
    linear_trend(N, 3, x, F);
    kr_data data = { host, N, 3, p, kernel, x, F, y };
    kr_process all;
    char err[MQ_ERRMSG_SIZE];
    REQUIRE(kr_process_make(&data, theta, eta, &all, err, sizeof err) == 0);
    REQUIRE(all.jitter == 0);
    REQUIRE(kr_loo(host, &all, res) == 0);
    double mean = 0, sd = 0, worst = 0;
    for (int i = 0; i < N; i++)
        mean += y[i] / N;
    for (int i = 0; i < N; i++)
        sd += (y[i] - mean) * (y[i] - mean) / N;
    sd = sqrt(sd);
    for (int i = 0; i < N; i++) {
        double xo[(N - 1) * 3], yo[N - 1], Fo[(N - 1) * 4], f[4], pred;
        for (int l = 0, at = 0; l < N; l++) {
            if (l == i)
                continue;
            memcpy(xo + at * 3, x + l * 3, sizeof(double) * 3);
            yo[at] = y[l];
            at++;
        }
        linear_trend(N - 1, 3, xo, Fo);
        linear_trend(1, 3, x + i * 3, f);
        kr_data less = { host, N - 1, 3, p, kernel, xo, Fo, yo };
        kr_process one;
        REQUIRE(kr_process_make(&less, theta, eta, &one, err, sizeof err) == 0);
        kr_predict(host, &one, 1, x + i * 3, f, &pred, NULL);
        worst = fmax(worst, fabs((y[i] - pred) - res[i]) / sd);
        kr_process_free(&one);
    }
    printf("kernel %d, %d trend terms, nugget %g: closed-form LOO vs %d refits: %.2e of the "
           "spread\n", kernel, p, eta, N, worst);
    REQUIRE(worst <= 1e-10);
    kr_process_free(&all);
}

/* The analytic gradient against central differences. */
static void check_gradient(int kernel, int fit_nugget)
{
    enum { N = 30 };
    double x[N * 3], y[N], F[N * 4], u[4] = { log(0.4), log(0.3), log(0.7), log(1e-3) };
    double g[4], up[4], dn[4], gp[4];
    draw(N, 2, x, y);
    linear_trend(N, 3, x, F);
    kr_data data = { host, N, 3, 4, kernel, x, F, y };
    kr_loglik(&data, u, fit_nugget, 1e-6, g);
    double worst = 0;
    for (int j = 0; j < 3 + fit_nugget; j++) {
        double h = 1e-5;
        memcpy(up, u, sizeof up);
        memcpy(dn, u, sizeof dn);
        up[j] += h;
        dn[j] -= h;
        double fd = (kr_loglik(&data, up, fit_nugget, 1e-6, gp) -
                     kr_loglik(&data, dn, fit_nugget, 1e-6, gp)) / (2 * h);
        worst = fmax(worst, fabs(fd - g[j]) / (1 + fabs(fd)));
    }
    printf("kernel %d, nugget %s: gradient vs central differences: %.2e\n", kernel,
           fit_nugget ? "fitted" : "fixed", worst);
    REQUIRE(worst <= 1e-6);
}

/* The search: its end at least as likely as its every start, with a
 * gradient of zero on the free coordinates. */
static void check_search(void)
{
    enum { N = 60 };
    double x[N * 3], y[N], F[N];
    draw(N, 3, x, y);
    for (int i = 0; i < N; i++)
        F[i] = 1;
    kr_data data = { host, N, 3, 1, KR_SQUARED_EXPONENTIAL, x, F, y };
    kr_search search = { 0.01, 10, 5, 5, 100, 0, 0 };
    kr_process p;
    char err[MQ_ERRMSG_SIZE];
    REQUIRE(kr_process_search(&data, &search, &p, err, sizeof err) == 0);
    double u[3], g[3], centre[3];
    for (int j = 0; j < 3; j++) {
        u[j] = log(p.theta[j]);
        centre[j] = log(sqrt(0.01 * 10) * 2);
    }
    double l = kr_loglik(&data, u, 0, 0, g), l0 = kr_loglik(&data, centre, 0, 0, NULL);
    printf("search: log-likelihood %.6f (%.6f at the box's centre), theta %.4f %.4f %.4f, "
           "gradient %.1e %.1e %.1e, %d evaluations\n", l, l0, p.theta[0], p.theta[1],
           p.theta[2], g[0], g[1], g[2], p.evaluations);
    REQUIRE(fabs(l - p.loglik) <= 1e-9 * fabs(l));
    REQUIRE(l >= l0);
    for (int j = 0; j < 3; j++)
        REQUIRE(fabs(g[j]) <= 1e-3 * (1 + fabs(l)) || u[j] <= log(0.02) + 1e-9 ||
              u[j] >= log(20) - 1e-9);
    kr_process_free(&p);
}

/* A singular case: two samples at one point with different outputs and
 * no nugget are refused, naming the nugget. */
static void check_singular(void)
{
    double x[6] = { 0.1, 0.2, 0.3, 0.1, 0.2, 0.3 }, y[2] = { 1, 2 }, F[2] = { 1, 1 };
    double theta[3] = { 1, 1, 1 };
    kr_data data = { host, 2, 3, 1, KR_SQUARED_EXPONENTIAL, x, F, y };
    kr_process p;
    char err[MQ_ERRMSG_SIZE] = "";
    int rc = kr_process_make(&data, theta, 0, &p, err, sizeof err);
    printf("singular: %s\n", err);
    REQUIRE(rc != 0);
    CHECK_CONTAINS(err, "nugget: samples 1 and 2 are at one point");
    /* with equal outputs (a bootstrap's duplicates) the jitter factors it */
    y[1] = 1;
    REQUIRE(kr_process_make(&data, theta, 0, &p, err, sizeof err) == 0);
    REQUIRE(p.jitter > 0);
    kr_process_free(&p);
}

/* One data set of the comparison with OpenTURNS: n samples (x, n x d
 * germ points, row-major; y) to fit, m new points (xn, yn) to validate,
 * and the length-scales theta (d <= 16) of the fits with fixed
 * hyperparameters. Written and read as NAME_*.csv. */
typedef struct {
    const char *name;
    int n, d, m;
    double *x, *y, *xn, *yn;
    const double *theta;
} data_set;

/* The path DIR/NAME_FILE. */
static void case_path(const char *dir, const data_set *c, const char *file, char *path,
                      size_t size)
{
    snprintf(path, size, "%s/%s_%s", dir, c->name, file);
}

/* Rows of a column-major (row_major 0) or row-major block (n x k) as CSV
 * DIR/NAME_FILE. */
static void write_csv(const char *dir, const data_set *c, const char *file, const char *header,
                      int n, int k, const double *v, int row_major)
{
    char path[4096];
    case_path(dir, c, file, path, sizeof path);
    FILE *f = fopen(path, "w");
    REQUIRE(f != NULL);
    fprintf(f, "%s\n", header);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < k; j++)
            fprintf(f, "%.17g%c", row_major ? v[(size_t)i * k + j] : v[(size_t)j * n + i],
                    j + 1 < k ? ',' : '\n');
    REQUIRE(fclose(f) == 0);
}

/* The CSV header "PREFIX1,...,PREFIXd" (then ",y" with `value`) into
 * header. */
static void numbered_header(char *header, size_t size, const char *prefix, int d, int value)
{
    header[0] = 0;
    for (int j = 0; j < d; j++)
        snprintf(header + strlen(header), size - strlen(header), "%s%s%d", j ? "," : "", prefix,
                 j + 1);
    if (value)
        snprintf(header + strlen(header), size - strlen(header), ",y");
}

/* Points with their value, one row each (u1..ud, y), as CSV DIR/NAME_FILE. */
static void write_points(const char *dir, const data_set *c, const char *file, int n,
                         const double *x, const double *y)
{
    char header[256];
    numbered_header(header, sizeof header, "u", c->d, 1);
    double *rows = malloc(sizeof(double) * (size_t)n * (c->d + 1));
    REQUIRE(rows != NULL);
    for (int i = 0; i < n; i++) {
        memcpy(rows + (size_t)i * (c->d + 1), x + (size_t)i * c->d, sizeof(double) * c->d);
        rows[(size_t)i * (c->d + 1) + c->d] = y[i];
    }
    write_csv(dir, c, file, header, n, c->d + 1, rows, 1);
    free(rows);
}

/* The rows of DIR/NAME_FILE as write_points writes them, d germs each
 * (at most `most` rows), into x and y; their count. */
static int read_points(const char *dir, const data_set *c, const char *file, int most,
                       double *x, double *y)
{
    char path[4096], header[1024];
    case_path(dir, c, file, path, sizeof path);
    FILE *f = fopen(path, "r");
    CHECK(f != NULL, "%s cannot be read", path);
    if (f == NULL)
        return 0;
    REQUIRE(fgets(header, sizeof header, f) != NULL);
    int n = 0, ok = 1;
    while (ok && n < most) {
        for (int j = 0; j <= c->d && ok; j++)
            ok = fscanf(f, j ? ",%lf" : "%lf", j < c->d ? x + (size_t)n * c->d + j : y + n) == 1;
        n += ok;
    }
    REQUIRE(feof(f) || n == most);
    fclose(f);
    return n;
}

/* The squared exponential on a constant trend (F, fn: the data's and the
 * new points' trend rows; the first column is the constant) optimised as
 * `search` says: its predictions at the new points as NAME_WHAT_pred.csv,
 * its likelihood and length-scales as NAME_WHAT.csv. out holds m values. */
static void export_search(const char *dir, const data_set *c, const kr_search *search,
                          const double *F, const double *fn, double *out, const char *what)
{
    kr_data data = { host, c->n, c->d, 1, KR_SQUARED_EXPONENTIAL, c->x, F, c->y };
    kr_process gp;
    char err[MQ_ERRMSG_SIZE], file[64], header[256];
    REQUIRE(kr_process_search(&data, search, &gp, err, sizeof err) == 0);
    kr_predict(host, &gp, c->m, c->xn, fn, out, NULL);
    snprintf(file, sizeof file, "%s_pred.csv", what);
    write_csv(dir, c, file, "y", c->m, 1, out, 0);
    double summary[1 + 16] = { gp.loglik };
    memcpy(summary + 1, gp.theta, sizeof(double) * c->d);
    strcpy(header, "loglik,");
    numbered_header(header + strlen(header), sizeof header - strlen(header), "theta", c->d, 0);
    snprintf(file, sizeof file, "%s.csv", what);
    write_csv(dir, c, file, header, 1, c->d + 1, summary, 1);
    kr_process_free(&gp);
}

/* A data set's fits written for tests/kriging_openturns.py: theta; with
 * theta fixed, for every kernel and the constant and linear trends, the
 * predictions and their variances at the first 1000 new points (at most
 * m), the log-likelihood and the process variance; optimised (the squared
 * exponential, a constant trend) by the method's defaults and within
 * OpenTURNS' box, as export_search writes them. */
static void export_fits(const char *dir, const data_set *c)
{
    int n = c->n, d = c->d, m = c->m, shown = m < 1000 ? m : 1000;
    double *F = malloc(sizeof(double) * (size_t)n * (d + 1));
    double *fn = malloc(sizeof(double) * (size_t)m * (d + 1));
    double *fshown = malloc(sizeof(double) * (size_t)shown * (d + 1));
    double *out = malloc(sizeof(double) * (size_t)(m > 12 * shown ? m : 12 * shown));
    REQUIRE(F && fn && fshown && out);
    linear_trend(n, d, c->x, F);
    linear_trend(m, d, c->xn, fn);
    linear_trend(shown, d, c->xn, fshown);
    char header[256];
    numbered_header(header, sizeof header, "theta", d, 0);
    write_csv(dir, c, "theta.csv", header, 1, d, c->theta, 1);
    double lik[12];
    char err[MQ_ERRMSG_SIZE];
    int k = 0;
    for (int kernel = 0; kernel < KR_KERNELS; kernel++)
        for (int p = 1; p <= d + 1; p += d, k++) {
            kr_data data = { host, n, d, p, kernel, c->x, F, c->y };
            kr_process gp;
            REQUIRE(kr_process_make(&data, c->theta, 0, &gp, err, sizeof err) == 0);
            CHECK(gp.jitter == 0, "%s: kernel %d, %d trend terms: jitter %g", c->name, kernel,
                  p, gp.jitter);
            kr_predict(host, &gp, shown, c->xn, fshown, out + (size_t)k * 2 * shown,
                       out + (size_t)k * 2 * shown + shown);
            lik[k] = gp.loglik;
            lik[6 + k] = gp.sigma2;
            kr_process_free(&gp);
        }
    write_csv(dir, c, "fixed_pred.csv", "se_c,se_c_var,se_l,se_l_var,m32_c,m32_c_var,m32_l,"
              "m32_l_var,m52_c,m52_c_var,m52_l,m52_l_var", shown, 12, out, 0);
    write_csv(dir, c, "fixed_loglik.csv", "se_c,se_l,m32_c,m32_l,m52_c,m52_l (log-likelihoods, "
              "then process variances)", 2, 6, lik, 1);
    /* the method's defaults, and within OpenTURNS' box (length-scales up
     * to 2 times each input's range) */
    kr_search defaults = { 0.01, 10, 10, 2, 60, 0, 0 }, in_box = defaults;
    in_box.hi = 2;
    export_search(dir, c, &defaults, F, fn, out, "optimised");
    export_search(dir, c, &in_box, F, fn, out, "optimised_box");
    free(F);
    free(fn);
    free(fshown);
    free(out);
}

/* Ishigami from 100 random runs in [-1, 1]^3, 10^4 new points. */
static void export_ishigami(const char *dir)
{
    enum { N = 100, M = 10000 };
    static double x[N * 3], y[N], xn[M * 3], yn[M];
    static const double theta[3] = { 0.45, 0.3, 0.8 };
    draw(N, 11, x, y);
    draw(M, 12, xn, yn);
    data_set c = { "ishigami", N, 3, M, x, y, xn, yn, theta };
    write_points(dir, &c, "samples.csv", N, x, y);
    write_points(dir, &c, "new.csv", M, xn, yn);
    export_fits(dir, &c);
}

/* The borehole function (Harper and Gupta 1983) of its usual laws, at
 * germ point u: rw ~ N(0.10, 0.0161812) and r ~ LogN(7.71, 1.0056) of
 * standard normal germs u1, u2; Tu, Hu, Tl, Hl, L, Kw uniform on their
 * ranges of germs u3..u8 in [-1, 1] (tests/lua/borehole.lua). */
static double borehole(const double *u)
{
    static const double lo[8] = { 0, 0, 63070, 990, 63.1, 700, 1120, 9855 };
    static const double hi[8] = { 0, 0, 115600, 1110, 116, 820, 1680, 12045 };
    double v[8];
    for (int j = 2; j < 8; j++)
        v[j] = lo[j] + (hi[j] - lo[j]) * (u[j] + 1) / 2;
    double rw = 0.10 + 0.0161812 * u[0], r = exp(7.71 + 1.0056 * u[1]);
    double Tu = v[2], Hu = v[3], Tl = v[4], Hl = v[5], L = v[6], Kw = v[7];
    double lg = log(r / rw);
    return 2 * MQ_PI * Tu * (Hu - Hl) / (lg * (1 + 2 * L * Tu / (lg * rw * rw * Kw) + Tu / Tl));
}

/* Borehole from 200 random runs in germ space, 10^4 new points. */
static void export_borehole(const char *dir)
{
    enum { N = 200, M = 10000, D = 8 };
    static double x[N * D], y[N], xn[M * D], yn[M];
    static const double theta[D] = { 1, 1, 1, 1, 1, 1, 1, 1 };
    for (int set = 0; set < 2; set++) {
        int n = set ? M : N;
        double *px = set ? xn : x, *py = set ? yn : y;
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < D; j++) {
                double u[2];
                host->random_units(8, (uint64_t)(21 + set), (uint64_t)j, (uint64_t)i, u);
                px[i * D + j] = j < 2 ? host->germ_quantile(MQ_GERM_NORMAL, u[0])
                                      : 2 * u[0] - 1;
            }
            py[i] = borehole(px + i * D);
        }
    }
    data_set c = { "borehole", N, D, M, x, y, xn, yn, theta };
    write_points(dir, &c, "samples.csv", N, x, y);
    write_points(dir, &c, "new.csv", M, xn, yn);
    export_fits(dir, &c);
}

/* The seed scenario's RMSE(r_x) as tests/lua/kriging_closed_loop_export.lua
 * wrote it into DIR: 120 runs in its six normal germs, and the new ones
 * (1000, fewer under the sanitizers), at least 100. */
static void export_closed_loop(const char *dir)
{
    enum { N = 120, M = 1000, D = 6 };
    static double x[N * D], y[N], xn[M * D], yn[M];
    static const double theta[D] = { 2, 2, 2, 2, 2, 2 };
    data_set c = { "closed_loop", N, D, M, x, y, xn, yn, theta };
    REQUIRE(read_points(dir, &c, "samples.csv", N, x, y) == N);
    c.m = read_points(dir, &c, "new.csv", M, xn, yn);
    REQUIRE(c.m >= 100);
    export_fits(dir, &c);
}

int main(int argc, char **argv)
{
    host = mq_host_services();
    if (argc == 3 && strcmp(argv[1], "export") == 0) {
        export_ishigami(argv[2]);
        export_borehole(argv[2]);
        export_closed_loop(argv[2]);
        return check_report("test_kriging export");
    }
    for (int kernel = 0; kernel < KR_KERNELS; kernel++) {
        check_loo(kernel, 1, 0);
        check_loo(kernel, 4, 0);
        check_gradient(kernel, 0);
        check_gradient(kernel, 1);
    }
    check_loo(KR_MATERN52, 4, 0.01);
    check_search();
    check_singular();
    return check_report("test_kriging");
}
