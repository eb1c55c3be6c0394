/*
 * quadratic.c - an example mavuq surrogate plugin: a quadratic response
 * surface in the germs xi, fitted by least squares,
 *   y(xi) = a + sum_i b_i xi_i + sum_i c_ii xi_i^2 + sum_{i<j} c_ij xi_i xi_j
 * (the cross terms only with cross = "on"), with its mean, variance and
 * Sobol indices in closed form. It leaves out the optional ops
 * `validation` and `save`/`load`: the host gives the default of the first
 * (10-fold cross-validation), and a study file saved of its fit keeps the
 * samples, which loading refits.
 *
 * The closed forms hold for independent germs with symmetric laws, whose
 * moments m2 = E xi^2 and m4 = E xi^4 are 1 and 3 (standard normal) or 1/3
 * and 1/5 (uniform on [-1, 1]); the groups of terms are then uncorrelated:
 *   mean = a + sum_i c_ii m2_i
 *   var  = sum_i (b_i^2 m2_i + c_ii^2 (m4_i - m2_i^2)) + sum_{i<j} c_ij^2 m2_i m2_j
 * and input i's first-order share is its own group, its total adds the
 * cross terms it is in.
 *
 * It needs <mavuq/plugin.h> alone and links nothing of mavuq. Build it
 * against an installed mavuq (see README):
 *   cc -shared -fPIC $(pkg-config --cflags mavuq-plugin) \
 *       quadratic.c -o quadratic.so -lm
 * and use it from Lua:
 *   uq.load_plugin("./quadratic.so")
 *   r = s:surrogate { method = "quadratic", samples = 100 }
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <mavuq/plugin.h>

enum { O_CROSS, O_COUNT };

/* The options: mavuq checks them against this schema. */
static const mq_param options[O_COUNT] = {
    { .name = "cross", .type = MQ_CHOICE, .size = 1, .def = 0, .min = 0, .max = 1,
      .unit = "", .choices = "on|off",
      .doc = "the cross terms xi_i xi_j (i < j): 'on' or 'off'" },
};

/* A fitted surface: its terms (term t is xi_u[t] xi_v[t], a factor -1
 * standing for 1) and, per output, its coefficients. */
typedef struct {
    int d, nout, nterms;
    int *u, *v;
    double m2[64], m4[64];  /* the germs' moments */
    double *coef;           /* nterms x nout, output after output */
} surface;

/* The number of terms in d germs: 1 + d + d (+ d (d - 1) / 2). */
static int term_count(int d, int cross)
{
    return 1 + 2 * d + (cross ? d * (d - 1) / 2 : 0);
}

static void destroy(void *self)
{
    surface *s = self;
    free(s->u);
    free(s->coef);
    free(s);
}

/* A surface for data's germs, without coefficients yet; NULL with err. */
static surface *surface_new(const mq_fit_data *data, int cross, char *err, size_t errlen)
{
    const mq_host *host = data->host;
    if (data->d > 64) {
        host->error(err, errlen, "inputs: expected at most 64, got %d", data->d);
        return NULL;
    }
    for (int i = 0; i < data->d; i++)
        if (data->germs[i] != MQ_GERM_NORMAL && data->germs[i] != MQ_GERM_UNIFORM) {
            host->error(err, errlen, "inputs: expected normal or uniform germs (the closed "
                        "forms need a symmetric law), got a family of its own for input %d",
                        i + 1);
            return NULL;
        }
    surface *s = calloc(1, sizeof *s);
    int P = term_count(data->d, cross);
    if (s) {
        s->u = malloc(sizeof(int) * 2 * (size_t)P);
        s->coef = malloc(sizeof(double) * (size_t)P * (size_t)data->nout);
    }
    if (!s || !s->u || !s->coef) {
        if (s)
            destroy(s);
        host->error(err, errlen, "out of memory");
        return NULL;
    }
    s->d = data->d;
    s->nout = data->nout;
    s->nterms = P;
    s->v = s->u + P;
    int t = 0;
    s->u[t] = s->v[t] = -1, t++;
    for (int i = 0; i < s->d; i++)
        s->u[t] = i, s->v[t] = -1, t++;
    for (int i = 0; i < s->d; i++)
        for (int j = i; j < s->d; j++)
            if (i == j || cross)
                s->u[t] = i, s->v[t] = j, t++;
    for (int i = 0; i < s->d; i++) {
        int normal = data->germs[i] == MQ_GERM_NORMAL;
        s->m2[i] = normal ? 1 : 1.0 / 3;
        s->m4[i] = normal ? 3 : 1.0 / 5;
    }
    return s;
}

/* Term t at the point x. */
static double term(const surface *s, int t, const double *x)
{
    return (s->u[t] < 0 ? 1 : x[s->u[t]]) * (s->v[t] < 0 ? 1 : x[s->v[t]]);
}

/* Solve the least squares min |A c - y| for every column of Y (n x m,
 * column-major), A n x P column-major, n >= P, by Householder QR: A and Y
 * are overwritten, the P coefficients of column k go to C + k P. 0, or -1
 * when A has no full rank. */
static int least_squares(int n, int P, double *A, int m, double *Y, double *C)
{
    double scale = 0;
    for (size_t i = 0; i < (size_t)n * (size_t)P; i++)
        scale = fmax(scale, fabs(A[i]));
    for (int j = 0; j < P; j++) {
        double *a = A + (size_t)j * n, norm = 0;
        for (int i = j; i < n; i++)
            norm += a[i] * a[i];
        norm = sqrt(norm);
        if (!(norm > 1e-12 * scale * n))
            return -1;
        double alpha = a[j] > 0 ? -norm : norm, v0 = a[j] - alpha;
        /* the reflector v = (v0, a[j+1..n)), applied to the columns after j and to Y */
        double vv = v0 * v0 + (norm * norm - a[j] * a[j]);
        for (int k = j + 1; k < P + m; k++) {
            double *b = k < P ? A + (size_t)k * n : Y + (size_t)(k - P) * n, dot = v0 * b[j];
            for (int i = j + 1; i < n; i++)
                dot += a[i] * b[i];
            double f = 2 * dot / vv;
            b[j] -= f * v0;
            for (int i = j + 1; i < n; i++)
                b[i] -= f * a[i];
        }
        a[j] = alpha; /* R's diagonal */
    }
    for (int k = 0; k < m; k++) /* back substitution R c = (Q'y)[0..P) */
        for (int j = P - 1; j >= 0; j--) {
            double r = Y[(size_t)k * n + j];
            for (int l = j + 1; l < P; l++)
                r -= A[(size_t)l * n + j] * C[(size_t)k * P + l];
            C[(size_t)k * P + j] = r / A[(size_t)j * n + j];
        }
    return 0;
}

/* The least number of samples: the number of terms. */
static int plan(const mq_component *component, const mq_value *opts, const mq_fit_data *data,
                mq_fit_plan *out, char *err, size_t errlen)
{
    (void)component, (void)err, (void)errlen;
    out->min_samples = term_count(data->d, opts[O_CROSS].v[0] == 0);
    snprintf(out->what, sizeof out->what, "%d terms of a quadratic in %d inputs",
             out->min_samples, data->d);
    return 0;
}

static void *fit(const mq_component *component, const mq_value *opts, const mq_fit_data *data,
                 mq_fit_report *report, char *err, size_t errlen)
{
    (void)component, (void)report;
    const mq_host *host = data->host;
    surface *s = surface_new(data, opts[O_CROSS].v[0] == 0, err, errlen);
    if (!s)
        return NULL;
    int n = data->n, P = s->nterms;
    if (n < P) {
        host->error(err, errlen, "samples: expected at least %d for the %d terms, got %d", P, P,
                    n);
        destroy(s);
        return NULL;
    }
    double *A = malloc(sizeof(double) * (size_t)n * (size_t)P);
    double *Y = malloc(sizeof(double) * (size_t)n * (size_t)s->nout);
    int rc = -2;
    if (A && Y) {
        for (int t = 0; t < P; t++)
            for (int i = 0; i < n; i++)
                A[(size_t)t * n + i] = term(s, t, data->xi + (size_t)i * (size_t)s->d);
        memcpy(Y, data->y, sizeof(double) * (size_t)n * (size_t)s->nout);
        rc = least_squares(n, P, A, s->nout, Y, s->coef);
    }
    free(A);
    free(Y);
    if (rc != 0) {
        host->error(err, errlen, rc == -2 ? "out of memory"
                                          : "samples: the %d samples do not determine the %d "
                                            "terms (are samples repeated?)", n, P);
        destroy(s);
        return NULL;
    }
    return s;
}

static void eval(void *self, int n, const double *xi, int k0, int nk, double *out)
{
    const surface *s = self;
    for (int k = 0; k < nk; k++) {
        const double *c = s->coef + (size_t)(k0 + k) * (size_t)s->nterms;
        for (int i = 0; i < n; i++) {
            double y = 0;
            for (int t = 0; t < s->nterms; t++)
                y += c[t] * term(s, t, xi + (size_t)i * (size_t)s->d);
            out[(size_t)k * n + i] = y;
        }
    }
}

/* Term t's share of the variance, and its mean (c m2 for a square). */
static double term_variance(const surface *s, int t, double c, double *mean)
{
    int u = s->u[t], v = s->v[t];
    *mean = u < 0 ? c : u == v ? c * s->m2[u] : 0;
    if (u < 0)
        return 0;
    if (v < 0)
        return c * c * s->m2[u];
    if (u == v)
        return c * c * (s->m4[u] - s->m2[u] * s->m2[u]);
    return c * c * s->m2[u] * s->m2[v];
}

static void moments(void *self, int k, double *mean, double *var)
{
    const surface *s = self;
    const double *c = s->coef + (size_t)k * (size_t)s->nterms;
    *mean = *var = 0;
    for (int t = 0; t < s->nterms; t++) {
        double m;
        *var += term_variance(s, t, c[t], &m);
        *mean += m;
    }
}

static void sobol(void *self, int k, double *first, double *total)
{
    const surface *s = self;
    const double *c = s->coef + (size_t)k * (size_t)s->nterms;
    double mean, var;
    moments(self, k, &mean, &var);
    for (int i = 0; i < s->d; i++)
        first[i] = total[i] = 0;
    if (!(var > 0))
        return;
    for (int t = 0; t < s->nterms; t++) {
        int u = s->u[t], v = s->v[t];
        double m, share = term_variance(s, t, c[t], &m) / var;
        if (u < 0)
            continue;
        if (v < 0 || u == v)
            first[u] += share;
        total[u] += share;
        if (v >= 0 && v != u)
            total[v] += share;
    }
}

/* The ops table starts with its size: the host reads no further, and
 * gives the defaults of what it lacks (here: validation, save, load). */
static const mq_surrogate_ops ops = {
    .size = sizeof ops,
    .family = "response surface",
    .plan = plan,
    .fit = fit,
    .destroy = destroy,
    .eval = eval,
    .moments = moments,
    .sobol = sobol,
};

static const mq_component quadratic = {
    .abi_major = MQ_ABI_MAJOR,
    .abi_minor = MQ_ABI_MINOR,
    .kind = MQ_KIND_SURROGATE,
    .name = "quadratic",
    .version = "1.0",
    .doc = "a quadratic response surface in the germs by least squares",
    .schema = { options, O_COUNT, NULL, 0 },
    .ops.surrogate = &ops,
};

/* The entry symbol, mavuq_plugin(): it returns the descriptor. */
MQ_PLUGIN(quadratic)
{
    return &quadratic;
}
