/*
 * test_study_corpus.c - crafted study files, each refused naming the
 * object at fault, or loaded with the numbers of the file it was made
 * from. Base files of every kind (Monte Carlo with failed samples, a study
 * of moments, PCE by regression, lars, omp, projection on a tensor grid,
 * correlated inputs, empirical and tabulated inputs, a shard with a fit)
 * are saved through the C API, then rewritten through HDF5 itself as a
 * hostile writer would: attributes of another shape, class or charset,
 * datasets of another class, rank or size, layouts, links and userblocks,
 * and nonsense that keeps its digest valid (the digest and the metadata
 * digest of format minor 1 recomputed here, by the algorithm mavuq(7)
 * gives). A line per case on stdout; with MAVUQ_CORPUS_FORK=1 each case
 * is loaded in a child process, so that a crash is one case's failure and
 * the others still run.
 */
#include <errno.h>
#include <hdf5.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "fixture.h"
#include "mavuq/uq.h"
#include "mavuq/engine.h"
#include "study_fixture.h"

static const double PI = MQ_PI;

/* ---- the base files ------------------------------------------------------- */

enum { MC, SHARD, MOMENTS, REGRESSION, LARS, OMP, PROJECTION, COPULA, TABLES, NBASES };
static const char *const base_name[NBASES] = { "mc", "shard", "moments", "regression", "lars",
                                               "omp", "projection", "copula", "tables" };

static mq_registry *reg;
static char dir[] = "/tmp/mavuq_corpus_XXXXXX";
static char base_path[NBASES][128];
static char *base_dump[NBASES]; /* every query of the loaded base, as text */

static const mq_component *method(const char *name)
{
    return component(reg, MQ_KIND_SURROGATE, name);
}

/* The germs of the space of inputs (d of them, correlation R or NULL):
 * those a design over them must be drawn in. */
static void germs_of(const mq_dist *in, int d, const double *R, mq_germ *g)
{
    double xi[8] = { 0 };
    mq_design one = { 1, d, xi, NULL, NULL };
    const char *names[1] = { "f" };
    mq_study_shape shape = { 0, NULL, 0, NULL, NULL, 1, names, NULL, in, NULL, R };
    mq_error err;
    mq_study *s = mq_study_new(&one, &shape, 1e9, &err);
    CHECK(s != NULL, "%s", err.msg);
    for (int k = 0; s && k < d; k++)
        g[k] = mq_space_germ(mq_study_space(s), k);
    mq_study_free(s);
}

/* A study of the scalars f and g of the inputs' physical values at every
 * point of design, sample `failed` (or none: -1) failed. */
static mq_study *scalar_study(const mq_design *design, const mq_dist *in, const double *R,
                              const char *design_name, int failed)
{
    const char *names[2] = { "f", "g" }, *units[2] = { "m", "" };
    mq_study_shape shape = { 0, NULL, 0, NULL, NULL, 2, names, units, in, NULL, R };
    mq_error err;
    mq_study *s = mq_study_new(design, &shape, 1e9, &err);
    CHECK(s != NULL, "%s", err.msg);
    int d = design->d;
    for (int i = 0; i < design->n; i++) {
        double x[8];
        mq_space_values(mq_study_space(s), mq_study_point(s, i), x);
        double y[2] = { sin(x[0]) + 7 * sin(x[1 % d]) * sin(x[1 % d]) + x[d - 1] * x[0],
                        x[0] * x[d - 1] + 1 };
        if (i == failed)
            mq_study_fail(s, i, "a reason");
        else
            mq_study_set(s, i, y);
    }
    mq_study_set_design_name(s, design_name);
    return s;
}

static mq_result *fitted(mq_study *s, const char *name, const char *option, double value)
{
    const mq_component *m = method(name);
    mq_params *opt = mq_params_new(&m->schema);
    mq_error err;
    CHECK(mq_params_set(opt, mq_params_index(opt, option, NULL), &value, 1, &err) == MQ_OK,
          "%s", err.msg);
    mq_surrogate *sur = mq_surrogate_fit(m, opt, s, &err);
    CHECK(sur != NULL, "%s: %s", name, err.msg);
    mq_params_free(opt);
    mq_result *r = mq_result_new(s, sur, &err);
    mq_study_free(s);
    return r;
}

/* A study of moments of 20 samples of one normal input that keeps no
 * points, with the scalars f and g; sample 3 failed. */
static mq_result *moments_result(void)
{
    enum { N = 20 };
    mq_dist in = { MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL };
    mq_germ g = MQ_GERM_NORMAL;
    const char *names[2] = { "f", "g" };
    mq_study_shape shape = { 0, NULL, 0, NULL, NULL, 2, names, NULL, &in, NULL, NULL };
    mq_design none = { N, 1, NULL, NULL, NULL }, part;
    mq_error err;
    mq_study *s = mq_study_new_moments(&none, &shape, &err);
    CHECK(s != NULL, "%s", err.msg);
    CHECK(mq_design_sample(MQ_DESIGN_MC, &g, 1, N, 5, &part, &err) == MQ_OK, "%s", err.msg);
    mq_study_set_design_name(s, "mc");
    mq_study *piece = mq_study_like(s, &part, 1, &err);
    CHECK(piece != NULL, "%s", err.msg);
    for (int i = 0; i < N; i++) {
        double x = part.xi[i], y[2] = { x * x + 1, 3 * x - 2 };
        if (i == 3)
            mq_study_fail(piece, i, "too far");
        else
            mq_study_set(piece, i, y);
    }
    CHECK(mq_study_fold(s, 0, piece, &err) == MQ_OK, "%s", err.msg);
    mq_study_free(piece);
    mq_design_free(&part);
    mq_result *r = mq_result_new(s, NULL, &err);
    mq_study_free(s);
    return r;
}

static mq_result *make_base(int b, mq_study_info *info)
{
    mq_error err;
    mq_design d;
    mq_study *s;
    mq_dist uni = { MQ_DIST_UNIFORM, -PI, PI, 0, 0, MQ_GERM_NORMAL };
    mq_dist in[3] = { uni, uni, uni };
    mq_germ g[3] = { MQ_GERM_UNIFORM, MQ_GERM_UNIFORM, MQ_GERM_UNIFORM };
    mq_result *r = NULL;
    switch (b) {
    case MC:
    case SHARD:
        r = fixture_montecarlo(&s);
        mq_study_free(s);
        if (b == SHARD) { /* shard 1 of 2 of an ensemble to be fitted */
            info->fit = method("pce_regression");
            info->fit_options = mq_params_new(&info->fit->schema);
            info->shard = 1;
            info->shards = 2;
        }
        return r;
    case MOMENTS:
        return moments_result();
    case REGRESSION:
        in[1] = (mq_dist){ MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL };
        g[1] = MQ_GERM_NORMAL;
        CHECK(mq_design_sample(MQ_DESIGN_LHS, g, 2, 30, 7, &d, &err) == MQ_OK, "%s", err.msg);
        s = scalar_study(&d, in, NULL, "lhs", 4);
        mq_design_free(&d);
        return fitted(s, "pce_regression", "order", 2);
    case LARS:
    case OMP:
        CHECK(mq_design_sample(MQ_DESIGN_SOBOL, g, 3, 64, 3, &d, &err) == MQ_OK, "%s", err.msg);
        s = scalar_study(&d, in, NULL, "sobol", -1);
        mq_design_free(&d);
        mq_study_set_provenance(s, &(mq_provenance){ 1, 9, 1, 3, 0 }); /* as an ensemble's */
        return fitted(s, b == LARS ? "lars" : "omp", "max_order", 3);
    case PROJECTION:
        CHECK(mq_design_quadrature(MQ_DESIGN_TENSOR, g, 2, 3, &d, &err) == MQ_OK, "%s", err.msg);
        s = scalar_study(&d, in, NULL, "tensor", -1);
        mq_design_free(&d);
        return fitted(s, "pce_projection", "order", 2);
    case COPULA: {
        mq_dist cin[2] = { { MQ_DIST_NORMAL, 1, 2, 0, 0, MQ_GERM_NORMAL },
                           { MQ_DIST_BETA, 2, 3, 0, 1, MQ_GERM_NORMAL } };
        double R[4] = { 1, 0.4, 0.4, 1 };
        CHECK(mq_dist_prepare(&cin[1], &err) == MQ_OK, "%s", err.msg);
        germs_of(cin, 2, R, g);
        CHECK(mq_design_sample(MQ_DESIGN_LHS, g, 2, 12, 9, &d, &err) == MQ_OK, "%s", err.msg);
        s = scalar_study(&d, cin, R, "lhs", 5);
        mq_design_free(&d);
        mq_dist_release(&cin[1]);
        break;
    }
    case TABLES: {
        mq_dist tin[3] = { uni };
        double e[6] = { 1, 2, 2, 3, 5, 8 }, q[5] = { 0.01, 0.09, 0.25, 0.49, 0.81 };
        CHECK(mq_dist_empirical(&tin[1], e, 6, &err) == MQ_OK, "%s", err.msg);
        CHECK(mq_dist_tabulated(&tin[2], q, 5, &err) == MQ_OK, "%s", err.msg);
        germs_of(tin, 3, NULL, g);
        CHECK(mq_design_sample(MQ_DESIGN_HALTON, g, 3, 16, 4, &d, &err) == MQ_OK, "%s", err.msg);
        s = scalar_study(&d, tin, NULL, "halton", 2);
        mq_design_free(&d);
        mq_dist_release(&tin[1]);
        mq_dist_release(&tin[2]);
        break;
    }
    }
    r = mq_result_new(s, NULL, &err);
    mq_study_free(s);
    return r;
}

/* ---- every query of a loaded result, as text ------------------------------ */

static void dump_doubles(FILE *out, const char *what, const double *v, int n)
{
    fprintf(out, "%s", what);
    for (int i = 0; v && i < n; i++)
        fprintf(out, " %a", v[i]);
    fputc('\n', out);
}

/* What r answers: its study's shape, names, inputs, points, states,
 * reasons, values and moments, its statistics, and its surrogate's
 * evaluations, moments, Sobol indices and validation errors. */
static char *dump(mq_result *r)
{
    char *text = NULL;
    size_t len = 0;
    FILE *out = open_memstream(&text, &len);
    mq_study *s = mq_result_study(r);
    const mq_space *sp = mq_study_space(s);
    int n = mq_study_samples(s), d = mq_study_dim(s), nout = mq_study_outputs(s);
    fprintf(out, "n %d d %d outputs %d design '%s' keeps %d\n", n, d, nout,
            mq_study_design_name(s), mq_study_keeps_samples(s));
    for (int k = 0; k < mq_study_times(s); k++)
        fprintf(out, "time %a\n", mq_study_time(s, k));
    for (int j = 0; j < mq_study_series(s); j++)
        fprintf(out, "series '%s' '%s'\n", mq_study_series_name(s, j),
                mq_study_unit(s, mq_study_series_name(s, j)));
    for (int j = 0; j < mq_study_scalars(s); j++)
        fprintf(out, "scalar '%s' '%s'\n", mq_study_scalar_name(s, j),
                mq_study_unit(s, mq_study_scalar_name(s, j)));
    for (int k = 0; k < d; k++) {
        const mq_dist *x = mq_space_dist(sp, k);
        const double *table;
        int m = mq_dist_table(x, &table);
        fprintf(out, "input '%s' %s %a %a %a %a\n", mq_space_name(sp, k),
                mq_dist_kind_name(x->kind), x->p1, x->p2, x->p3, x->p4);
        dump_doubles(out, "table", table, m);
    }
    dump_doubles(out, "correlation", mq_space_correlation(sp), d * d);
    dump_doubles(out, "weights", mq_study_weights(s), n);
    for (int i = 0; i < n; i++) {
        fprintf(out, "sample %d state %d reason '%s'\n", i, mq_study_state(s, i),
                mq_study_state(s, i) < 0 ? mq_study_reason(s, i) : "");
        dump_doubles(out, "point", mq_study_point(s, i), d);
        for (int o = 0; mq_study_keeps_samples(s) && mq_study_state(s, i) == 1 && o < nout; o++)
            fprintf(out, " %a", mq_study_value(s, i, o));
        fputc('\n', out);
    }
    mq_surrogate *sur = mq_result_surrogate(r);
    for (int o = 0; o < nout; o++) {
        mq_moments m;
        mq_study_moments(s, o, &m);
        double mean = NAN, se_mean = NAN, var = NAN, se_var = NAN;
        mq_error err;
        int rc = mq_result_mean(r, o, &mean, &se_mean, &err) == MQ_OK;
        rc += 2 * (mq_result_var(r, o, &var, &se_var, &err) == MQ_OK);
        fprintf(out, "output %d moments %a %a %a %a %a %a %a stats %d %a %a %a %a\n", o, m.n,
                m.mean, m.m2, m.m3, m.m4, m.min, m.max, rc, mean, se_mean, var, se_var);
        if (sur) {
            double sm = NAN, sv = NAN, first[8] = { 0 }, total[8] = { 0 }, xi[3 * 8], y[3] = { 0 };
            for (int i = 0; i < 3 * d; i++)
                xi[i] = 0.1 * (i + 1) - 0.45;
            rc = mq_surrogate_moments(sur, o, &sm, &sv, &err) == MQ_OK;
            rc += 2 * (mq_surrogate_sobol(sur, o, first, total, &err) == MQ_OK);
            rc += 4 * (mq_surrogate_eval(sur, 3, xi, o, 1, y, &err) == MQ_OK);
            fprintf(out, "surrogate %d %a %a validation %a\n", rc, sm, sv,
                    mq_surrogate_validation(sur, o));
            dump_doubles(out, "first", first, d);
            dump_doubles(out, "total", total, d);
            dump_doubles(out, "eval", y, 3);
        }
    }
    fclose(out);
    return text;
}

/* ---- rewriting a file through HDF5 ---------------------------------------- */

static void must(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "test_study_corpus: could not craft the file: %s\n", what);
        exit(2);
    }
}

/* A fixed-length string type of len bytes, of charset cset and padding pad. */
static hid_t str_type(size_t len, H5T_cset_t cset, H5T_str_t pad)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, len > 0 ? len : 1);
    H5Tset_strpad(t, pad);
    H5Tset_cset(t, cset);
    return t;
}

/* Replace (or add) attribute name of object obj: type, space and data. */
static void put_attr(hid_t f, const char *obj, const char *name, hid_t type, hid_t space,
                     const void *data)
{
    hid_t o = H5Oopen(f, obj, H5P_DEFAULT);
    must(o >= 0, obj);
    if (H5Aexists(o, name) > 0)
        H5Adelete(o, name);
    hid_t a = H5Acreate2(o, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    must(a >= 0 && (!data || H5Awrite(a, type, data) >= 0), name);
    H5Aclose(a);
    H5Oclose(o);
}

static void put_attr_number(hid_t f, const char *obj, const char *name, hid_t type, double x)
{
    unsigned char buf[16];
    hid_t space = H5Screate(H5S_SCALAR);
    must(H5Tconvert(H5T_NATIVE_DOUBLE, type, 1, memcpy(buf, &x, sizeof x), NULL, H5P_DEFAULT)
             >= 0, name);
    put_attr(f, obj, name, type, space, buf);
    H5Sclose(space);
}

static void put_attr_string(hid_t f, const char *obj, const char *name, const char *v,
                            H5T_cset_t cset)
{
    hid_t t = str_type(strlen(v) + 1, cset, H5T_STR_NULLTERM), space = H5Screate(H5S_SCALAR);
    put_attr(f, obj, name, t, space, v);
    H5Sclose(space);
    H5Tclose(t);
}

static void drop_attr(hid_t f, const char *obj, const char *name)
{
    hid_t o = H5Oopen(f, obj, H5P_DEFAULT);
    must(o >= 0 && H5Adelete(o, name) >= 0, name);
    H5Oclose(o);
}

/* The class of an attribute (string or number), and a string attribute's
 * text into buf (len bytes). */
static int attr_is_string(hid_t f, const char *obj, const char *name, char *buf, size_t len)
{
    hid_t a = H5Aopen_by_name(f, obj, name, H5P_DEFAULT, H5P_DEFAULT);
    must(a >= 0, name);
    hid_t t = H5Aget_type(a);
    int is = H5Tget_class(t) == H5T_STRING;
    if (is && buf) {
        size_t size = H5Tget_size(t);
        char *raw = calloc(size + 1, 1);
        must(H5Aread(a, t, raw) >= 0, name);
        snprintf(buf, len, "%s", raw);
        free(raw);
    }
    H5Tclose(t);
    H5Aclose(a);
    return is;
}

/* Layouts of a dataset written here: chunked with a checksum (as mavuq
 * writes), chunked without one, contiguous, compact, chunked with a
 * checksum and unlimited maxdims, and shuffled and deflated (h5py's
 * compression = "gzip") with a checksum. */
enum { CHUNKED_SUM, CHUNKED, CONTIGUOUS, COMPACT, UNLIMITED, DEFLATED };

/* Replace (or add) dataset path: type, rank, dims (maxdims may be NULL),
 * layout and data (NULL: none written). */
static void put_data_as(hid_t f, const char *path, hid_t type, int rank, const hsize_t *dims,
                        const hsize_t *maxdims, int layout, const void *data)
{
    if (H5Lexists(f, path, H5P_DEFAULT) > 0)
        must(H5Ldelete(f, path, H5P_DEFAULT) >= 0, path);
    hid_t space = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, maxdims);
    hsize_t elements = 1, chunk[4];
    for (int k = 0; k < rank; k++) {
        elements *= dims[k];
        chunk[k] = dims[k] > 0 && dims[k] < 256 ? dims[k] : 16;
    }
    hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    hsize_t max[4] = { H5S_UNLIMITED, H5S_UNLIMITED, H5S_UNLIMITED, H5S_UNLIMITED };
    if (layout == UNLIMITED) {
        H5Sclose(space);
        space = H5Screate_simple(rank, dims, max);
    }
    if (rank > 0 && layout != CONTIGUOUS && layout != COMPACT && (elements > 0 || maxdims)) {
        H5Pset_chunk(plist, rank, chunk);
        if (layout == DEFLATED) {
            H5Pset_shuffle(plist);
            H5Pset_deflate(plist, 6);
        }
        if (layout != CHUNKED)
            H5Pset_fletcher32(plist);
    } else if (layout == COMPACT) {
        H5Pset_layout(plist, H5D_COMPACT);
    }
    hid_t set = H5Dcreate2(f, path, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    must(set >= 0, path);
    if (data && elements > 0)
        must(H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0, path);
    H5Dclose(set);
    H5Pclose(plist);
    H5Sclose(space);
}

static void put_data(hid_t f, const char *path, hid_t type, int rank, const hsize_t *dims,
                     const void *data)
{
    put_data_as(f, path, type, rank, dims, NULL, CHUNKED_SUM, data);
}

/* The dims of dataset path (its rank returned). */
static int data_dims(hid_t f, const char *path, hsize_t dims[4])
{
    hid_t set = H5Dopen2(f, path, H5P_DEFAULT);
    must(set >= 0, path);
    hid_t space = H5Dget_space(set);
    dims[0] = dims[1] = 1;
    int rank = H5Sget_simple_extent_dims(space, dims, NULL);
    H5Sclose(space);
    H5Dclose(set);
    return rank;
}

/* A dataset of numbers read as doubles (malloc'd; its dims into dims, its rank
 * into *rank_out unless NULL). */
static double *get_doubles(hid_t f, const char *path, hsize_t dims[4], int *rank_out)
{
    int rank = data_dims(f, path, dims);
    if (rank_out)
        *rank_out = rank;
    size_t n = (size_t)dims[0] * (rank > 1 ? (size_t)dims[1] : 1);
    double *v = calloc(n + 1, sizeof(double));
    hid_t set = H5Dopen2(f, path, H5P_DEFAULT);
    must(n == 0 || H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0, path);
    H5Dclose(set);
    if (rank < 2)
        dims[1] = 1;
    return v;
}

/* Write v, rows x cols doubles (cols 0: a vector of rows), as mavuq does. */
static void put_doubles(hid_t f, const char *path, hsize_t rows, hsize_t cols, const double *v)
{
    hsize_t dims[4] = { rows, cols };
    put_data(f, path, H5T_NATIVE_DOUBLE, cols ? 2 : 1, dims, v);
}

/* Set element at of dataset path (of numbers) to x, keeping its shape. */
static void set_double(hid_t f, const char *path, size_t at, double x)
{
    hsize_t dims[4];
    int rank;
    double *v = get_doubles(f, path, dims, &rank);
    v[at] = x;
    put_doubles(f, path, dims[0], rank > 1 ? dims[1] : 0, v);
    free(v);
}

/* The strings of dataset path (n into *n), malloc'd, and written back as
 * fixed-length strings of charset cset and padding pad. */
static char **get_strings(hid_t f, const char *path, int *n)
{
    hsize_t dims[4];
    data_dims(f, path, dims);
    hid_t set = H5Dopen2(f, path, H5P_DEFAULT), t = H5Dget_type(set);
    size_t len = H5Tget_size(t);
    char *raw = calloc((size_t)dims[0] * len + 1, 1);
    must(dims[0] == 0 || H5Dread(set, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw) >= 0, path);
    char **list = calloc((size_t)dims[0] + 1, sizeof(char *));
    for (size_t i = 0; i < dims[0]; i++) {
        list[i] = calloc(len + 1, 1);
        memcpy(list[i], raw + i * len, len);
    }
    free(raw);
    H5Tclose(t);
    H5Dclose(set);
    *n = (int)dims[0];
    return list;
}

static void free_strings(char **list, int n)
{
    for (int i = 0; i < n; i++)
        free(list[i]);
    free(list);
}

static void put_strings_as(hid_t f, const char *path, int n, char *const *v, H5T_cset_t cset,
                           H5T_str_t pad)
{
    size_t len = 1;
    for (int i = 0; i < n; i++)
        if (strlen(v[i]) + 1 > len)
            len = strlen(v[i]) + 1;
    char *raw = calloc((size_t)(n > 0 ? n : 1), len);
    for (int i = 0; i < n; i++)
        memcpy(raw + (size_t)i * len, v[i], strlen(v[i]));
    hid_t t = str_type(len, cset, pad);
    hsize_t dims[1] = { (hsize_t)n };
    put_data(f, path, t, 1, dims, raw);
    H5Tclose(t);
    free(raw);
}

/* Set string at of dataset path to v. */
static void set_string(hid_t f, const char *path, int at, const char *v)
{
    int n;
    char **list = get_strings(f, path, &n);
    free(list[at]);
    list[at] = strdup(v);
    put_strings_as(f, path, n, list, H5T_CSET_UTF8, H5T_STR_NULLTERM);
    free_strings(list, n);
}

/* ---- the layout of format minor 1 ------------------------------------------ */

/* The index of choice name among choices ('|'-separated), or -1. */
static int choice_index(const char *choices, const char *name)
{
    size_t len = strlen(name);
    int i = 0;
    for (const char *c = choices; c; c = strchr(c, '|') ? strchr(c, '|') + 1 : NULL, i++)
        if (strncmp(c, name, len) == 0 && (c[len] == '|' || c[len] == '\0'))
            return i;
    return -1;
}

/* The choices of the options group path (of the method its parent's
 * attribute method names) as their indices, float64 (format minor 1). */
static void options_as_numbers(hid_t f, const char *group, const char *path)
{
    if (H5Lexists(f, group, H5P_DEFAULT) <= 0)
        return;
    char name[64];
    must(attr_is_string(f, group, "method", name, sizeof name), group);
    const mq_component *c = method(name);
    hid_t g = H5Gopen2(f, path, H5P_DEFAULT);
    H5G_info_t info;
    must(g >= 0 && H5Gget_info(g, &info) >= 0, path);
    for (hsize_t i = 0; i < info.nlinks; i++) {
        char option[64], at[160];
        H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, i, option, sizeof option,
                           H5P_DEFAULT);
        snprintf(at, sizeof at, "%s/%s", path, option);
        hid_t set = H5Dopen2(f, at, H5P_DEFAULT), t = H5Dget_type(set);
        int text = H5Tget_class(t) == H5T_STRING;
        H5Tclose(t);
        H5Dclose(set);
        for (int k = 0; text && k < c->schema.nparams; k++)
            if (strcmp(c->schema.params[k].name, option) == 0) {
                int n;
                char **v = get_strings(f, at, &n);
                double x = choice_index(c->schema.params[k].choices, v[0]);
                must(x >= 0, at);
                put_doubles(f, at, 1, 0, &x);
                free_strings(v, n);
            }
    }
    H5Gclose(g);
}

/* The states by name (format minor 3) as int8: 1 done, -1 failed, 0
 * pending (a mutation: arg unused). */
static void states_as_int8(hid_t f, const void *arg)
{
    (void)arg;
    hid_t set = H5Dopen2(f, "/outputs/state", H5P_DEFAULT), t = H5Dget_type(set);
    int text = H5Tget_class(t) == H5T_STRING;
    H5Tclose(t);
    H5Dclose(set);
    if (text) {
        int n;
        char **v = get_strings(f, "/outputs/state", &n);
        signed char *state = calloc((size_t)n + 1, 1);
        for (int i = 0; i < n; i++)
            state[i] = strcmp(v[i], "done") == 0 ? 1 : strcmp(v[i], "failed") == 0 ? -1 : 0;
        hsize_t dims[1] = { (hsize_t)n };
        put_data(f, "/outputs/state", H5T_NATIVE_SCHAR, 1, dims, state);
        free(state);
        free_strings(v, n);
    }
}

/* The file as format minor 1 lays it out (what this file's cases were
 * written for): the states as int8, the options' choices as their
 * indices, no attribute store. */
static void as_minor_1_layout(hid_t f)
{
    if (H5Aexists(f, "store") > 0)
        drop_attr(f, "/", "store");
    states_as_int8(f, NULL);
    options_as_numbers(f, "/surrogate", "/surrogate/options");
    options_as_numbers(f, "/fit", "/fit/options");
}

/* ---- the digests of format minor 1 ---------------------------------------- */

static uint64_t fnv(uint64_t h, const void *bytes, size_t len)
{
    for (size_t i = 0; i < len; i++)
        h = (h ^ ((const unsigned char *)bytes)[i]) * 1099511628211ULL;
    return h;
}

#define FNV_BASIS 14695981039346656037ULL

/* The digest of dataset group/name, its values in the loader's memory type
 * (numbers as float64, int8 or uint8 by mtype; strings at their size). */
static uint64_t dataset_hash(hid_t f, const char *group, const char *name, hid_t mtype)
{
    char path[256];
    snprintf(path, sizeof path, "%s/%s", group, name);
    hid_t set = H5Dopen2(f, path, H5P_DEFAULT), ftype = H5Dget_type(set);
    must(set >= 0, path);
    hid_t space = H5Dget_space(set);
    hssize_t n = H5Sget_simple_extent_npoints(space);
    hid_t t = H5Tget_class(ftype) == H5T_STRING ? H5Tcopy(ftype) : H5Tcopy(mtype);
    size_t size = H5Tget_size(t);
    uint64_t h = 0;
    if (n > 0) {
        unsigned char *v = calloc((size_t)n, size);
        must(H5Dread(set, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0, path);
        h = fnv(fnv(fnv(FNV_BASIS, group, strlen(group)), "/", 1), name, strlen(name));
        h = fnv(h, v, (size_t)n * size);
        free(v);
    }
    H5Tclose(t);
    H5Sclose(space);
    H5Tclose(ftype);
    H5Dclose(set);
    return h;
}

static uint64_t optional_hash(hid_t f, const char *group, const char *name, hid_t mtype)
{
    char path[256];
    snprintf(path, sizeof path, "%s/%s", group, name);
    return H5Lexists(f, group, H5P_DEFAULT) > 0 && H5Lexists(f, path, H5P_DEFAULT) > 0
               ? dataset_hash(f, group, name, mtype) : 0;
}

static herr_t attr_hash(hid_t loc, const char *name, const H5A_info_t *info, void *data)
{
    (void)info;
    uint64_t *h = data;
    if (strcmp(name, "digest") == 0 || strcmp(name, "digest_metadata") == 0)
        return 0;
    char path[256];
    H5Iget_name(loc, path, sizeof path);
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = H5Aget_type(a);
    uint64_t k = fnv(fnv(fnv(fnv(FNV_BASIS, path, strlen(path)), "@", 1), name, strlen(name)),
                     "=", 1);
    if (H5Tget_class(t) == H5T_STRING) {
        size_t size = H5Tget_size(t);
        char *text = calloc(size + 1, 1);
        must(H5Aread(a, t, text) >= 0, name);
        k = fnv(k, text, strlen(text));
        free(text);
    } else {
        double x;
        must(H5Aread(a, H5T_NATIVE_DOUBLE, &x) >= 0, name);
        k = fnv(k, &x, sizeof x);
    }
    *h ^= k;
    H5Tclose(t);
    H5Aclose(a);
    return 0;
}

typedef struct {
    hid_t file;
    const char *group;
    uint64_t h;
} option_walk;

static herr_t option_hash(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)g, (void)info;
    option_walk *w = data;
    w->h ^= dataset_hash(w->file, w->group, name, H5T_NATIVE_DOUBLE);
    return 0;
}

/* Give the file the digests of what it holds now. */
static void digests(hid_t f)
{
    uint64_t h = 0;
    const char *const numbers[][2] = { { "/design", "points" }, { "/inputs", "parameters" },
                                       { "/outputs", "times" }, { "/outputs", "values" },
                                       { "/outputs", "moments" }, { "/design", "weights" },
                                       { "/inputs", "correlation" } };
    for (size_t i = 0; i < sizeof numbers / sizeof *numbers; i++)
        h ^= optional_hash(f, numbers[i][0], numbers[i][1], H5T_NATIVE_DOUBLE);
    const char *const strings[][2] = { { "/inputs", "names" }, { "/inputs", "kinds" },
                                       { "/outputs", "series" }, { "/outputs", "series_units" },
                                       { "/outputs", "scalars" }, { "/outputs", "scalar_units" },
                                       { "/outputs", "reasons" } };
    for (size_t i = 0; i < sizeof strings / sizeof *strings; i++)
        h ^= optional_hash(f, strings[i][0], strings[i][1], H5T_NATIVE_DOUBLE);
    for (int k = 1; k <= 64; k++) {
        char name[24]; /* room for any int, as the compiler counts it */
        snprintf(name, sizeof name, "table%d", k);
        h ^= optional_hash(f, "/inputs", name, H5T_NATIVE_DOUBLE);
    }
    h ^= optional_hash(f, "/outputs", "state", H5T_NATIVE_SCHAR);
    h ^= optional_hash(f, "/surrogate", "state", H5T_NATIVE_UCHAR);
    char hex[24];
    snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
    put_attr_string(f, "/", "digest", hex, H5T_CSET_UTF8);

    uint64_t m = 0;
    const char *const objects[] = { "/", "/design", "/inputs", "/outputs", "/surrogate", "/fit" };
    for (size_t i = 0; i < sizeof objects / sizeof *objects; i++) {
        if (i > 0 && H5Lexists(f, objects[i], H5P_DEFAULT) <= 0)
            continue;
        hid_t o = H5Oopen(f, objects[i], H5P_DEFAULT);
        H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, attr_hash, &m);
        H5Oclose(o);
    }
    const char *const options[] = { "/surrogate/options", "/fit/options" };
    for (size_t i = 0; i < 2; i++) {
        if (H5Lexists(f, options[i], H5P_DEFAULT) <= 0) /* negative without the parent */
            continue;
        option_walk w = { f, options[i], 0 };
        hid_t g = H5Gopen2(f, options[i], H5P_DEFAULT);
        H5Literate(g, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, option_hash, &w);
        H5Gclose(g);
        m ^= w.h;
    }
    snprintf(hex, sizeof hex, "%016llx", (unsigned long long)m);
    put_attr_string(f, "/", "digest_metadata", hex, H5T_CSET_UTF8);
}

/* Give the file format minor 1 and the digests of what it holds now. */
static void rehash(hid_t f)
{
    put_attr_number(f, "/", "format_minor", H5T_NATIVE_INT, 1);
    digests(f);
}

/* ---- the cases ------------------------------------------------------------- */

/* What a case must give: a refusal whose message (after "<file>: ") names
 * one of the objects in expect ("a|b": either), or with SAME a result
 * answering every query as its base does, or with LOADS a result. */
#define SAME NULL
#define LOADS ""

/* How a file is made from its base: as is (its digests those of the
 * base), REHASHED: format minor 1 with both digests recomputed (laid out
 * as minor 1 first, as_minor_1_layout), or REDIGESTED: its digests
 * recomputed, of the minor and layout the base was written in. */
enum { AS_IS, REHASHED, REDIGESTED };

typedef void (*mutation)(hid_t f, const void *arg);

static int cases, refused_named, loaded_ok;
static char case_path[256];

/* Copy file from to file to, byte for byte. */
static void copy_file(const char *from, const char *to)
{
    FILE *in = fopen(from, "rb"), *out = fopen(to, "wb");
    must(in && out, to);
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        must(fwrite(buf, 1, n, out) == n, to);
    fclose(in);
    must(fclose(out) == 0, to);
}

/* Whether message msg names one of the objects of expect ("a|b"). */
static int names_object(const char *msg, const char *expect)
{
    char list[256];
    snprintf(list, sizeof list, "%s", expect);
    size_t plen = strlen(case_path);
    const char *why = strncmp(msg, case_path, plen) == 0 && strncmp(msg + plen, ": ", 2) == 0
                          ? msg + plen + 2 : msg;
    for (char *save, *one = strtok_r(list, "|", &save); one; one = strtok_r(NULL, "|", &save))
        if (strstr(why, one))
            return 1;
    return 0;
}

/* Whether each case is loaded in a child process of its own
 * (MAVUQ_CORPUS_FORK=1): a crash is then that case's failure and the
 * others still run, to list every crash; by default they are loaded here,
 * a crash ending the test (forks cost half a minute under ASan). */
static int isolate;

/* Load the file at path: 'R' and the message, or 'L' and the dump of the
 * result, as a malloc'd string. */
static char *load_answer(const char *path)
{
    mq_error err;
    mq_study_info info;
    mq_result *r = mq_result_load(path, reg, &info, &err);
    char *text = r ? dump(r) : NULL;
    size_t len = strlen(r ? text : err.msg) + 2;
    char *answer = malloc(len);
    snprintf(answer, len, "%c%s", r ? 'L' : 'R', r ? text : err.msg);
    if (r) {
        mq_study_info_free(&info);
        mq_result_free(r);
    }
    free(text);
    return answer;
}

/* load_answer, in a child process when isolate is set; *status gets how
 * the child ended (0 without one). */
static char *load_in_child(const char *path, int *status)
{
    *status = 0;
    if (!isolate)
        return load_answer(path);
    int fd[2];
    must(pipe(fd) == 0, "pipe");
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    must(pid >= 0, "fork");
    if (pid == 0) {
        close(fd[0]);
        char *answer = load_answer(path);
        FILE *out = fdopen(fd[1], "w");
        fputs(answer, out);
        fclose(out);
        free(answer);
        mq_registry_free(reg);
        for (int b = 0; b < NBASES; b++)
            free(base_dump[b]);
        exit(0);
    }
    close(fd[1]);
    size_t len = 0, room = 4096;
    char *text = malloc(room);
    ssize_t got;
    while ((got = read(fd[0], text + len, room - len - 1)) > 0 || (got < 0 && errno == EINTR)) {
        len += got > 0 ? (size_t)got : 0;
        if (room - len < 2)
            text = realloc(text, room *= 2);
    }
    text[len] = '\0';
    close(fd[0]);
    while (waitpid(pid, status, 0) < 0 && errno == EINTR)
        ;
    return text;
}

/* The first line of text that differs from want's (for the report). */
static void first_difference(const char *got, const char *want, char *out, size_t len)
{
    int line = 1;
    while (*got && *got == *want) {
        line += *got == '\n';
        got++, want++;
    }
    snprintf(out, len, "line %d: %.60s", line, got);
    for (char *c = out; *c; c++)
        if (*c == '\n')
            *c = ' ';
}

/* Make case `name` from base b by fn(arg) (and a rehash) and check what
 * loading it gives against expect. */
static void run(const char *name, int b, const char *expect, int how, mutation fn,
                const void *arg)
{
    snprintf(case_path, sizeof case_path, "%s/%s.h5", dir, name);
    copy_file(base_path[b], case_path);
    hid_t f = H5Fopen(case_path, H5F_ACC_RDWR, H5P_DEFAULT);
    must(f >= 0, case_path);
    if (how == REHASHED)
        as_minor_1_layout(f);
    if (fn)
        fn(f, arg);
    if (how == REHASHED)
        rehash(f);
    if (how == REDIGESTED)
        digests(f);
    must(H5Fclose(f) >= 0, case_path);
    int status;
    char *answer = load_in_child(case_path, &status);
    cases++;
    char what[MQ_ERRMSG_SIZE + 64];
    int ok;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        snprintf(what, sizeof what, "CRASHED (%s %d)", WIFSIGNALED(status) ? "signal" : "exit",
                 WIFSIGNALED(status) ? WTERMSIG(status) : WEXITSTATUS(status));
        ok = 0;
    } else if (answer[0] == 'R') {
        ok = expect && *expect && names_object(answer + 1, expect);
        snprintf(what, sizeof what, "refused: %s", answer + 1);
        refused_named += ok;
    } else if (answer[0] == 'L') {
        char diff[128] = "";
        ok = expect == SAME ? strcmp(answer + 1, base_dump[b]) == 0 : expect && !*expect;
        if (expect == SAME && !ok)
            first_difference(answer + 1, base_dump[b], diff, sizeof diff);
        snprintf(what, sizeof what, "loaded%s%s", *diff ? ", other numbers at " : "", diff);
        loaded_ok += ok;
    } else {
        snprintf(what, sizeof what, "no answer from the child");
        ok = 0;
    }
    printf("%-4s %-32s %-10s %s\n", ok ? "ok" : "FAIL", name, base_name[b], what);
    CHECK(ok, "%s: expected %s, got %s", name,
          expect == SAME ? "a load with the same numbers" : !*expect ? "a load" : expect, what);
    free(answer);
    remove(case_path);
}

/* ---- mutations ------------------------------------------------------------- */

/* An attribute (obj, name) and what to put there. */
typedef struct {
    const char *obj, *name;
    double x;
    const char *s;
} attr_arg;

/* 4096 int32s in place of the attribute. */
static void attr_array(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    static int ones[4096];
    for (int i = 0; i < 4096; i++)
        ones[i] = 1;
    hsize_t n = 4096;
    hid_t space = H5Screate_simple(1, &n, NULL);
    put_attr(f, a->obj, a->name, H5T_NATIVE_INT, space, ones);
    H5Sclose(space);
}

/* 16 copies of the attribute's own value in place of the scalar. */
static void attr_repeated(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    char text[256];
    hsize_t n = 16;
    hid_t space = H5Screate_simple(1, &n, NULL);
    if (attr_is_string(f, a->obj, a->name, text, sizeof text)) {
        size_t len = strlen(text) + 1;
        char *raw = calloc(16, len);
        for (int i = 0; i < 16; i++)
            memcpy(raw + (size_t)i * len, text, len - 1);
        hid_t t = str_type(len, H5T_CSET_UTF8, H5T_STR_NULLTERM);
        put_attr(f, a->obj, a->name, t, space, raw);
        H5Tclose(t);
        free(raw);
    } else {
        double x, v[16];
        hid_t at = H5Aopen_by_name(f, a->obj, a->name, H5P_DEFAULT, H5P_DEFAULT);
        H5Aread(at, H5T_NATIVE_DOUBLE, &x);
        H5Aclose(at);
        for (int i = 0; i < 16; i++)
            v[i] = x;
        put_attr(f, a->obj, a->name, H5T_NATIVE_DOUBLE, space, v);
    }
    H5Sclose(space);
}

/* The attribute's own value in a dataspace of one element (rank 1, or
 * rank 2 with a->x). */
static void attr_one_element(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    char text[256];
    hsize_t n[2] = { 1, 1 };
    hid_t space = H5Screate_simple(a->x ? 2 : 1, n, NULL);
    if (attr_is_string(f, a->obj, a->name, text, sizeof text)) {
        hid_t t = str_type(strlen(text) + 1, H5T_CSET_UTF8, H5T_STR_NULLTERM);
        put_attr(f, a->obj, a->name, t, space, text);
        H5Tclose(t);
    } else {
        double x;
        hid_t at = H5Aopen_by_name(f, a->obj, a->name, H5P_DEFAULT, H5P_DEFAULT);
        H5Aread(at, H5T_NATIVE_DOUBLE, &x);
        H5Aclose(at);
        put_attr(f, a->obj, a->name, H5T_NATIVE_INT, space, (int[]){ (int)x });
    }
    H5Sclose(space);
}

/* An attribute of no element (a null dataspace). */
static void attr_null(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    hid_t space = H5Screate(H5S_NULL);
    put_attr(f, a->obj, a->name, H5T_NATIVE_INT, space, NULL);
    H5Sclose(space);
}

/* The number type named name: float64 (NULL or "double"), its big-endian
 * form ("be"), float32 ("float"), int32 ("int"), int64 ("int64"), uint8. */
static hid_t number_type(const char *name)
{
    return !name || strcmp(name, "double") == 0 ? H5T_NATIVE_DOUBLE
           : strcmp(name, "be") == 0             ? H5T_IEEE_F64BE
           : strcmp(name, "float") == 0          ? H5T_NATIVE_FLOAT
           : strcmp(name, "int") == 0            ? H5T_NATIVE_INT
           : strcmp(name, "int64") == 0          ? H5T_NATIVE_INT64
           : strcmp(name, "uint64") == 0         ? H5T_NATIVE_UINT64
                                                 : H5T_NATIVE_UCHAR;
}

/* The attribute as the number a->x of the type named a->s. */
static void attr_number(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    put_attr_number(f, a->obj, a->name, number_type(a->s), a->x);
}

static void attr_string(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    put_attr_string(f, a->obj, a->name, a->s, H5T_CSET_UTF8);
}

/* /design's seed and scrambling, as an ensemble that made its points
 * writes them. */
static void attr_seeded(hid_t f, const void *arg)
{
    (void)arg;
    put_attr_number(f, "/design", "seed", H5T_NATIVE_UINT64, 4);
    put_attr_number(f, "/design", "scramble", H5T_NATIVE_INT, 0);
}

/* The attribute's own text, in the ASCII charset. */
static void attr_ascii(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    char text[256];
    must(attr_is_string(f, a->obj, a->name, text, sizeof text), a->name);
    put_attr_string(f, a->obj, a->name, text, H5T_CSET_ASCII);
}

/* The attribute's own text as a variable-length string. */
static void attr_vlen(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    char text[256];
    must(attr_is_string(f, a->obj, a->name, text, sizeof text), a->name);
    hid_t t = H5Tcopy(H5T_C_S1), space = H5Screate(H5S_SCALAR);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    const char *p = text;
    put_attr(f, a->obj, a->name, t, space, &p);
    H5Tclose(t);
    H5Sclose(space);
}

/* A compound of two ints (the attribute's value and 0). */
static void attr_compound(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    struct {
        int a, b;
    } v = { 1, 0 };
    hid_t t = H5Tcreate(H5T_COMPOUND, sizeof v), space = H5Screate(H5S_SCALAR);
    H5Tinsert(t, "a", 0, H5T_NATIVE_INT);
    H5Tinsert(t, "b", sizeof(int), H5T_NATIVE_INT);
    put_attr(f, a->obj, a->name, t, space, &v);
    H5Tclose(t);
    H5Sclose(space);
}

static void attr_drop(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    drop_attr(f, a->obj, a->name);
}

/* The file as a build before format minor 1 wrote it: without the minor
 * and the metadata digest, which such a build never checks. */
static void as_minor_0(hid_t f, const void *arg)
{
    (void)arg;
    as_minor_1_layout(f);
    rehash(f);
    drop_attr(f, "/", "format_minor");
    drop_attr(f, "/", "digest_metadata");
}

/* Format minor 1 without the metadata digest it needs. */
static void minor_without_metadata(hid_t f, const void *arg)
{
    (void)arg;
    as_minor_1_layout(f);
    rehash(f);
    if (H5Aexists(f, "digest_metadata") > 0)
        drop_attr(f, "/", "digest_metadata");
}

/* shard and shards as x and the number in s. */
static void shard_of(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    put_attr_number(f, "/", "shard", H5T_NATIVE_INT, a->x);
    put_attr_number(f, "/", "shards", H5T_NATIVE_INT, atof(a->s));
}

/* A dataset (path) and what to put there. */
typedef struct {
    const char *path;
    int rank;
    hsize_t dims[3];
    double x;
    size_t at;
    const char *s;
} data_arg;

/* The dataset as strings ("1" each) of its rank and dims. */
static void data_strings(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hsize_t dims[4];
    int rank = data_dims(f, a->path, dims);
    size_t n = (size_t)dims[0] * (rank > 1 ? (size_t)dims[1] : 1);
    char *raw = calloc(n + 1, 2);
    for (size_t i = 0; i < n; i++)
        raw[2 * i] = '1';
    hid_t t = str_type(2, H5T_CSET_UTF8, H5T_STR_NULLTERM);
    put_data(f, a->path, t, rank, dims, raw);
    H5Tclose(t);
    free(raw);
}

/* The dataset's values in the number type named a->s (number_type),
 * shape kept. */
static void data_retyped(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hsize_t dims[4];
    int rank;
    double *v = get_doubles(f, a->path, dims, &rank);
    hid_t t = number_type(a->s);
    hsize_t n = dims[0] * (rank > 1 ? dims[1] : 1);
    void *buf = calloc(n + 1, 8);
    must(H5Tconvert(H5T_NATIVE_DOUBLE, t, n, memcpy(buf, v, n * 8), NULL, H5P_DEFAULT) >= 0,
         a->path);
    put_data(f, a->path, t, rank, dims, buf);
    free(buf);
    free(v);
}

/* The type mavuq writes dataset path in: strings (of len bytes) for the
 * names, kinds, units and reasons, int8 or uint8 for the states, float64
 * for the others (a copy, to be closed). */
static hid_t natural_type(const char *path, size_t len)
{
    static const char *const strings[] = { "/names", "/kinds", "/series", "units", "/scalars",
                                           "/reasons" };
    for (size_t i = 0; i < sizeof strings / sizeof *strings; i++)
        if (strstr(path, strings[i]))
            return str_type(len, H5T_CSET_UTF8, H5T_STR_NULLTERM);
    if (strstr(path, "state"))
        return H5Tcopy(strstr(path, "surrogate") ? H5T_NATIVE_UCHAR : H5T_NATIVE_SCHAR);
    return H5Tcopy(H5T_NATIVE_DOUBLE);
}

/* A dataset of zeros of a->rank and a->dims, of its natural type (of
 * float64 with a->s "double"), data written. */
static void data_shape(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hsize_t n = 1;
    for (int k = 0; k < a->rank; k++)
        n *= a->dims[k];
    hid_t t = a->s && strcmp(a->s, "double") == 0 ? H5Tcopy(H5T_NATIVE_DOUBLE)
                                                  : natural_type(a->path, 4);
    void *v = calloc(n + 1, 8);
    put_data(f, a->path, t, a->rank, a->dims, v);
    H5Tclose(t);
    free(v);
}

/* A chunked dataset of a->rank and a->dims claimed, no chunk written (a
 * file of a few KiB claiming them); with a->x, unlimited maxdims. */
static void data_claimed(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hsize_t max[3] = { H5S_UNLIMITED, H5S_UNLIMITED, H5S_UNLIMITED };
    hid_t t = natural_type(a->path, a->at ? a->at : 16);
    put_data_as(f, a->path, t, a->rank, a->dims, a->x ? max : NULL, CHUNKED, NULL);
    H5Tclose(t);
}

/* The dataset's values (as doubles) with rows cut or added (a->x rows
 * more, or fewer when negative; a->at: 1 for columns instead). */
static void data_resized(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hsize_t dims[4];
    int rank;
    double *v = get_doubles(f, a->path, dims, &rank);
    hsize_t rows = dims[0], cols = rank > 1 ? dims[1] : 1;
    hsize_t nrows = a->at ? rows : (hsize_t)((double)rows + a->x);
    hsize_t ncols = a->at ? (hsize_t)((double)cols + a->x) : cols;
    double *w = calloc(nrows * ncols + 1, sizeof(double));
    for (hsize_t i = 0; i < nrows && i < rows; i++)
        for (hsize_t j = 0; j < ncols && j < cols; j++)
            w[i * ncols + j] = v[i * cols + j];
    for (hsize_t i = rows; i < nrows; i++) /* rows added repeat the first */
        for (hsize_t j = 0; j < ncols; j++)
            w[i * ncols + j] = v[j < cols ? j : 0];
    put_doubles(f, a->path, nrows, rank > 1 ? ncols : 0, w);
    free(w);
    free(v);
}

/* Whether /outputs/state holds the states by name (format minor 3). */
static int states_named(hid_t f)
{
    hid_t set = H5Dopen2(f, "/outputs/state", H5P_DEFAULT), t = H5Dget_type(set);
    must(set >= 0, "/outputs/state");
    int named = H5Tget_class(t) == H5T_STRING;
    H5Tclose(t);
    H5Dclose(set);
    return named;
}

/* The states of /outputs/state, by name or int8 (malloc'd, room for
 * `more` after them; their count into *n). */
static signed char *get_state(hid_t f, hsize_t *n, size_t more)
{
    if (states_named(f)) {
        int count;
        char **v = get_strings(f, "/outputs/state", &count);
        signed char *s = calloc((size_t)count + more + 1, 1);
        for (int i = 0; i < count; i++)
            s[i] = strcmp(v[i], "done") == 0 ? 1 : strcmp(v[i], "failed") == 0 ? -1 : 0;
        free_strings(v, count);
        *n = (hsize_t)count;
        return s;
    }
    hsize_t dims[4];
    double *v = get_doubles(f, "/outputs/state", dims, NULL);
    signed char *s = calloc(dims[0] + more + 1, 1);
    for (hsize_t i = 0; i < dims[0]; i++)
        s[i] = (signed char)v[i];
    free(v);
    *n = dims[0];
    return s;
}

/* The n states s written as the file holds them, by name or int8. */
static void put_state(hid_t f, hsize_t n, const signed char *s)
{
    if (!states_named(f)) {
        put_data(f, "/outputs/state", H5T_NATIVE_SCHAR, 1, &n, s);
        return;
    }
    char **v = calloc(n + 1, sizeof(char *));
    for (hsize_t i = 0; i < n; i++)
        v[i] = s[i] == 1 ? "done" : s[i] == -1 ? "failed" : "pending";
    put_strings_as(f, "/outputs/state", (int)n, v, H5T_CSET_UTF8, H5T_STR_NULLTERM);
    free(v);
}

/* The state with a->x samples more (done) or fewer. */
static void state_resized(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hsize_t n;
    signed char *s = get_state(f, &n, 1);
    s[n] = 1;
    put_state(f, (hsize_t)((double)n + a->x), s);
    free(s);
}

/* Sample a->at in state a->x. */
static void set_state(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hsize_t n;
    signed char *s = get_state(f, &n, 0);
    s[a->at] = (signed char)a->x;
    put_state(f, n, s);
    free(s);
}

/* The string list with one cut (a->x < 0) or one added (a copy of the
 * first). */
static void strings_resized(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    int n;
    char **list = get_strings(f, a->path, &n);
    int m = n + (int)a->x;
    char **other = calloc((size_t)m + 1, sizeof(char *));
    for (int i = 0; i < m; i++)
        other[i] = i < n ? list[i] : list[0];
    put_strings_as(f, a->path, m, other, H5T_CSET_UTF8, H5T_STR_NULLTERM);
    free(other);
    free_strings(list, n);
}

/* The strings as they are, in the ASCII charset (a->x: NUL padded). */
static void strings_ascii(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    int n;
    char **list = get_strings(f, a->path, &n);
    put_strings_as(f, a->path, n, list, a->x ? H5T_CSET_UTF8 : H5T_CSET_ASCII,
                   a->x ? H5T_STR_NULLPAD : H5T_STR_NULLTERM);
    free_strings(list, n);
}

/* The strings as variable-length strings. */
static void strings_vlen(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    int n;
    char **list = get_strings(f, a->path, &n);
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    hsize_t dims[1] = { (hsize_t)n };
    put_data_as(f, a->path, t, 1, dims, NULL, CONTIGUOUS, list);
    H5Tclose(t);
    free_strings(list, n);
}

static void string_set(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    set_string(f, a->path, (int)a->at, a->s);
}

/* String at of the dataset: n copies of one character. */
static void string_long(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    char *s = malloc((size_t)a->x + 1);
    memset(s, 'a', (size_t)a->x);
    s[(size_t)a->x] = '\0';
    set_string(f, a->path, (int)a->at, s);
    free(s);
}

static void number_set(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    set_double(f, a->path, a->at, a->x);
}

/* Every value of the dataset times a->x. */
static void numbers_scaled(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hsize_t dims[4];
    int rank;
    double *v = get_doubles(f, a->path, dims, &rank);
    for (hsize_t i = 0; i < dims[0] * dims[1]; i++)
        v[i] *= a->x;
    put_doubles(f, a->path, dims[0], rank > 1 ? dims[1] : 0, v);
    free(v);
}

/* The dataset rewritten as it is in another layout (a->at). */
static void data_layout(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hsize_t dims[4];
    int rank = data_dims(f, a->path, dims);
    hid_t set = H5Dopen2(f, a->path, H5P_DEFAULT), t = H5Dget_type(set);
    size_t n = (size_t)dims[0] * (rank > 1 ? (size_t)dims[1] : 1);
    void *buf = calloc(n + 1, H5Tget_size(t));
    must(H5Dread(set, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0, a->path);
    H5Dclose(set);
    if (a->x) /* and one value changed: the digest no longer matches */
        ((unsigned char *)buf)[0] ^= 1;
    put_data_as(f, a->path, t, rank, dims, NULL, (int)a->at, buf);
    H5Tclose(t);
    free(buf);
}

/* The dataset moved to path.real and a soft link to it in its place. */
static void soft_link(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    char real[128];
    snprintf(real, sizeof real, "%s_real", a->path);
    must(H5Lmove(f, a->path, f, real, H5P_DEFAULT, H5P_DEFAULT) >= 0, a->path);
    must(H5Lcreate_soft(real, f, a->path, H5P_DEFAULT, H5P_DEFAULT) >= 0, a->path);
}

/* The object (dataset or group) copied to another file and an external
 * link to it there in its place. */
static void external_link(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    char other[300];
    snprintf(other, sizeof other, "%s.other", case_path);
    hid_t o = H5Fcreate(other, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    must(o >= 0 && H5Ocopy(f, a->path, o, "/target", H5P_DEFAULT, H5P_DEFAULT) >= 0, other);
    H5Fclose(o);
    must(H5Ldelete(f, a->path, H5P_DEFAULT) >= 0, a->path);
    must(H5Lcreate_external(other, "/target", f, a->path, H5P_DEFAULT, H5P_DEFAULT) >= 0,
         a->path);
}

/* A group (with a->s: a hard link to the group a->s) in place of the
 * dataset a->path. */
static void group_for_data(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    must(H5Ldelete(f, a->path, H5P_DEFAULT) >= 0, a->path);
    if (a->s) {
        must(H5Lcreate_hard(f, a->s, f, a->path, H5P_DEFAULT, H5P_DEFAULT) >= 0, a->path);
    } else {
        hid_t g = H5Gcreate2(f, a->path, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        must(g >= 0, a->path);
        H5Gclose(g);
    }
}

/* The dataset a->path removed. */
static void data_drop(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    must(H5Ldelete(f, a->path, H5P_DEFAULT) >= 0, a->path);
}

/* A dataset in place of the group a->path (its contents dropped). */
static void data_for_group(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    double v[4] = { 1, 2, 3, 4 };
    hsize_t n = 4;
    must(H5Ldelete(f, a->path, H5P_DEFAULT) >= 0, a->path);
    put_data(f, a->path, H5T_NATIVE_DOUBLE, 1, &n, v);
}

/* A hard link a->s to the object a->path (a loop when it is an ancestor). */
static void hard_link(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    must(H5Lcreate_hard(f, a->path, f, a->s, H5P_DEFAULT, H5P_DEFAULT) >= 0, a->s);
}

/* Groups and datasets the loader does not read, and an attribute. */
static void extras(hid_t f, const void *arg)
{
    (void)arg;
    hid_t g = H5Gcreate2(f, "/extra", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
    g = H5Gcreate2(f, "/extra/deeper", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
    double v[3] = { 1, 2, 3 };
    hsize_t n = 3;
    put_data(f, "/extra/deeper/numbers", H5T_NATIVE_DOUBLE, 1, &n, v);
    put_data(f, "/design/notes", H5T_NATIVE_DOUBLE, 1, &n, v);
    g = H5Gcreate2(f, "/outputs/more", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Gclose(g);
}

/* A study file of its own: the base's objects copied into a file made
 * with a userblock of 512 bytes. */
static void with_userblock(const char *from, const char *to)
{
    hid_t fcpl = H5Pcreate(H5P_FILE_CREATE), fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_userblock(fcpl, 512);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    hid_t out = H5Fcreate(to, H5F_ACC_TRUNC, fcpl, fapl), in = H5Fopen(from, H5F_ACC_RDONLY,
                                                                        H5P_DEFAULT);
    must(out >= 0 && in >= 0, to);
    const char *const groups[] = { "/design", "/inputs", "/outputs", "/surrogate", "/fit" };
    for (size_t i = 0; i < sizeof groups / sizeof *groups; i++)
        if (H5Lexists(in, groups[i], H5P_DEFAULT) > 0)
            must(H5Ocopy(in, groups[i], out, groups[i], H5P_DEFAULT, H5P_DEFAULT) >= 0,
                 groups[i]);
    H5O_info_t info;
    H5Oget_info2(in, &info, H5O_INFO_NUM_ATTRS);
    for (hsize_t k = 0; k < info.num_attrs; k++) {
        hid_t a = H5Aopen_by_idx(in, "/", H5_INDEX_NAME, H5_ITER_INC, k, H5P_DEFAULT,
                                 H5P_DEFAULT);
        char name[64];
        H5Aget_name(a, sizeof name, name);
        hid_t t = H5Aget_type(a), space = H5Aget_space(a);
        unsigned char buf[512];
        must(H5Tget_size(t) < sizeof buf && H5Aread(a, t, buf) >= 0, name);
        put_attr(out, "/", name, t, space, buf);
        H5Tclose(t);
        H5Sclose(space);
        H5Aclose(a);
    }
    H5Fclose(in);
    H5Fclose(out);
    H5Pclose(fcpl);
    H5Pclose(fapl);
}

/* The strings as they are, NUL padded in exactly their longest length
 * (no room for a terminator: numpy's "S" arrays as h5py writes them). */
static void strings_exact(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    int n;
    char **list = get_strings(f, a->path, &n);
    size_t len = 1;
    for (int i = 0; i < n; i++)
        len = strlen(list[i]) > len ? strlen(list[i]) : len;
    char *raw = calloc((size_t)n + 1, len);
    for (int i = 0; i < n; i++)
        memcpy(raw + (size_t)i * len, list[i], strlen(list[i]));
    hid_t t = str_type(len, H5T_CSET_ASCII, H5T_STR_NULLPAD);
    hsize_t dims[4] = { (hsize_t)n };
    put_data(f, a->path, t, 1, dims, raw);
    H5Tclose(t);
    free(raw);
    free_strings(list, n);
}

/* The attribute's text, NUL padded in exactly its length (h5py's
 * np.bytes_). */
static void attr_exact(hid_t f, const void *arg)
{
    const attr_arg *a = arg;
    char text[256];
    must(attr_is_string(f, a->obj, a->name, text, sizeof text), a->name);
    hid_t t = str_type(strlen(text), H5T_CSET_ASCII, H5T_STR_NULLPAD);
    hid_t space = H5Screate(H5S_SCALAR);
    put_attr(f, a->obj, a->name, t, space, text);
    H5Sclose(space);
    H5Tclose(t);
}

/* The points as n elements of an array type of d doubles. */
static void points_array_type(hid_t f, const void *arg)
{
    (void)arg;
    hsize_t dims[4];
    double *v = get_doubles(f, "/design/points", dims, NULL);
    hsize_t d = dims[1];
    hid_t t = H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, &d);
    put_data(f, "/design/points", t, 1, dims, v);
    H5Tclose(t);
    free(v);
}

/* The state as an enum of int8 (h5py's bools are enums). */
static void state_enum(hid_t f, const void *arg)
{
    (void)arg;
    hsize_t n;
    signed char *s = get_state(f, &n, 0);
    hid_t t = H5Tenum_create(H5T_NATIVE_SCHAR);
    const signed char values[3] = { -1, 0, 1 };
    H5Tenum_insert(t, "failed", &values[0]);
    H5Tenum_insert(t, "pending", &values[1]);
    H5Tenum_insert(t, "done", &values[2]);
    put_data(f, "/outputs/state", t, 1, &n, s);
    H5Tclose(t);
    free(s);
}

/* The surrogate's state as opaque bytes (numpy's np.void). */
static void state_opaque(hid_t f, const void *arg)
{
    (void)arg;
    hsize_t dims[4];
    data_dims(f, "/surrogate/state", dims);
    unsigned char *b = calloc(dims[0] + 1, 1);
    hid_t set = H5Dopen2(f, "/surrogate/state", H5P_DEFAULT);
    must(H5Dread(set, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, b) >= 0, "state");
    H5Dclose(set);
    hid_t t = H5Tcreate(H5T_OPAQUE, 1);
    H5Tset_tag(t, "bytes");
    put_data(f, "/surrogate/state", t, 1, dims, b);
    H5Tclose(t);
    free(b);
}

/* The dataset's values kept in another file: as a virtual dataset
 * mapping one of that file (a->at 0), or as its external storage (1). */
static void data_elsewhere(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    char other[300];
    snprintf(other, sizeof other, "%s.other", case_path);
    hsize_t dims[4];
    int rank;
    double *v = get_doubles(f, a->path, dims, &rank);
    hid_t space = H5Screate_simple(rank, dims, NULL), plist = H5Pcreate(H5P_DATASET_CREATE);
    if (a->at == 0) {
        hid_t o = H5Fcreate(other, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
        hid_t set = H5Dcreate2(o, "/v", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT,
                               H5P_DEFAULT);
        must(set >= 0 && H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0,
             other);
        H5Dclose(set);
        H5Fclose(o);
        must(H5Pset_virtual(plist, space, other, "/v", space) >= 0, "a virtual dataset");
    } else {
        must(H5Pset_external(plist, other, 0, H5S_UNLIMITED) >= 0, "external storage");
    }
    must(H5Ldelete(f, a->path, H5P_DEFAULT) >= 0, a->path);
    hid_t set = H5Dcreate2(f, a->path, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    must(set >= 0, a->path);
    if (a->at == 1)
        must(H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0, a->path);
    H5Dclose(set);
    H5Pclose(plist);
    H5Sclose(space);
    free(v);
}

/* 40 more attributes on the root (kept in its dense storage). */
static void many_attributes(hid_t f, const void *arg)
{
    (void)arg;
    for (int i = 0; i < 40; i++) {
        char name[32];
        snprintf(name, sizeof name, "note%02d", i);
        put_attr_string(f, "/", name, "a note", H5T_CSET_UTF8);
    }
}

/* A soft link to nothing at a->path. */
static void dangling_link(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    if (H5Lexists(f, a->path, H5P_DEFAULT) > 0)
        must(H5Ldelete(f, a->path, H5P_DEFAULT) >= 0, a->path);
    must(H5Lcreate_soft("/nowhere", f, a->path, H5P_DEFAULT, H5P_DEFAULT) >= 0, a->path);
}

/* Several changes in one case. */
typedef struct {
    mutation fn[4];
    const void *arg[4];
} several_arg;

static void several(hid_t f, const void *arg)
{
    const several_arg *a = arg;
    for (int i = 0; i < 4 && a->fn[i]; i++)
        a->fn[i](f, a->arg[i]);
}

/* ---- the corpus ------------------------------------------------------------ */

#define ATTR(o, n) (&(attr_arg){ o, n, 0, NULL })
#define ATTR_X(o, n, v) (&(attr_arg){ o, n, v, NULL })
#define ATTR_T(o, n, v, t) (&(attr_arg){ o, n, v, t })
#define ATTR_S(o, n, v) (&(attr_arg){ o, n, 0, v })
#define DATA(p) (&(data_arg){ .path = p })
#define DATA_X(p, v) (&(data_arg){ .path = p, .x = v })
#define DATA_AT(p, i, v) (&(data_arg){ .path = p, .at = i, .x = v })
#define DATA_S(p, i, v) (&(data_arg){ .path = p, .at = i, .s = v })
#define SHAPE(p, r, a, b, c) (&(data_arg){ .path = p, .rank = r, .dims = { a, b, c } })
#define CLAIM(p, r, a, b, unlimited) \
    (&(data_arg){ .path = p, .rank = r, .dims = { a, b, 0 }, .x = unlimited })

/* An attribute of a base and the object a refusal about it names. */
typedef struct {
    int base;
    const char *obj, *name, *expect;
} attr_case;

/* Case "<prefix>_<object><name>" of attribute c by fn, expecting expect
 * (SAME: a load as the base). */
static void run_attr(const char *prefix, const attr_case *c, const char *expect, mutation fn)
{
    char name[64];
    attr_arg a = { c->obj, c->name, 0, NULL };
    snprintf(name, sizeof name, "%s_%s%s", prefix, c->obj + 1, c->name);
    run(name, c->base, expect, AS_IS, fn, &a);
}

/* Attributes of the wrong shape, class, type or charset, and numbers
 * that are no integer. */
static void attribute_cases(void)
{
    /* each attribute the loader reads, as 4096 int32s where it reads one */
    static const attr_case read[] = {
        { MC, "/", "format", "/: attribute format" },
        { MC, "/", "format_version", "/: attribute format_version" },
        { MC, "/", "format_minor", "/: attribute format_minor" },
        { MC, "/", "description", "/: attribute description" },
        { MC, "/", "digest", "/: attribute digest" },
        { MC, "/", "digest_metadata", "/: attribute digest_metadata" },
        { MC, "/", "kind", "/: attribute kind" },
        { SHARD, "/", "shard", "/: attribute shard" },
        { SHARD, "/", "shards", "/: attribute shards" },
        { SHARD, "/fit", "method", "/fit: attribute method" },
        { MC, "/design", "name", "/design: attribute name" },
        { MOMENTS, "/design", "samples", "/design: attribute samples" },
        { REGRESSION, "/surrogate", "condition", "/surrogate: attribute condition" },
        { REGRESSION, "/surrogate", "warning", "/surrogate: attribute warning" },
        { LARS, "/surrogate", "method", "/surrogate: attribute method" },
        { LARS, "/design", "stream_seed", "/design: attribute stream_seed" },
        { LARS, "/design", "seed", "/design: attribute seed" },
        { LARS, "/design", "scramble", "/design: attribute scramble" },
    };
    for (size_t i = 0; i < sizeof read / sizeof *read; i++) {
        run_attr("array", &read[i], read[i].expect, attr_array);
        /* the attribute's own value 16 times: still not one */
        if (strcmp(read[i].name, "format_minor") != 0 && strcmp(read[i].name, "digest_metadata"))
            run_attr("repeated", &read[i], read[i].expect, attr_repeated);
    }
    /* one element in a simple dataspace reads as a scalar */
    run("one_element_format_version", MC, SAME, AS_IS, attr_one_element,
        ATTR("/", "format_version"));
    run("one_element_kind", REGRESSION, SAME, AS_IS, attr_one_element, ATTR("/", "kind"));
    run("one_element_2d_format_version", MOMENTS, SAME, AS_IS, attr_one_element,
        ATTR_X("/", "format_version", 1));
    run("one_element_2d_samples", MOMENTS, SAME, AS_IS, attr_one_element,
        ATTR_X("/design", "samples", 1));
    /* fixed-length text without a terminator (NUL padded), as h5py
     * writes numpy's bytes: the same text (the metadata digest hashes the
     * text, not its padding) */
    run("exact_format", MC, SAME, AS_IS, attr_exact, ATTR("/", "format"));
    run("exact_kind", LARS, SAME, AS_IS, attr_exact, ATTR("/", "kind"));
    run("exact_design_name", PROJECTION, SAME, AS_IS, attr_exact, ATTR("/design", "name"));
    run("exact_method", OMP, SAME, AS_IS, attr_exact, ATTR("/surrogate", "method"));
    run("null_space_format_version", MC, "/: attribute format_version", AS_IS, attr_null,
        ATTR("/", "format_version"));
    run("null_space_description", MC, "/: attribute description", AS_IS, attr_null,
        ATTR("/", "description"));

    /* a number where a string is */
    run("number_format", MC, "/: attribute format", AS_IS, attr_number, ATTR_X("/", "format", 1));
    run("number_kind", REGRESSION, "/: attribute kind", AS_IS, attr_number,
        ATTR_X("/", "kind", 2));
    run("number_description", MC, "/: attribute description", AS_IS, attr_number,
        ATTR_X("/", "description", 3));
    run("number_digest", MC, "/: attribute digest", AS_IS, attr_number, ATTR_X("/", "digest", 1));
    run("number_design_name", MC, "/design: attribute name", AS_IS, attr_number,
        ATTR_X("/design", "name", 1));
    run("number_method", OMP, "/surrogate: attribute method", AS_IS, attr_number,
        ATTR_X("/surrogate", "method", 1));
    run("number_warning", REGRESSION, "/surrogate: attribute warning", AS_IS, attr_number,
        ATTR_X("/surrogate", "warning", 0));
    /* a string where a number is */
    run("string_format_version", MC, "/: attribute format_version", AS_IS, attr_string,
        ATTR_S("/", "format_version", "1"));
    run("string_format_minor", MC, "/: attribute format_minor", AS_IS, attr_string,
        ATTR_S("/", "format_minor", "1"));
    run("string_condition", REGRESSION, "/surrogate: attribute condition", AS_IS, attr_string,
        ATTR_S("/surrogate", "condition", "12"));
    run("string_samples", MOMENTS, "/design: attribute samples", AS_IS, attr_string,
        ATTR_S("/design", "samples", "20"));
    run("string_shard", SHARD, "/: attribute shard", AS_IS, attr_string,
        ATTR_S("/", "shard", "1"));
    run("string_shards", SHARD, "/: attribute shards", AS_IS, attr_string,
        ATTR_S("/", "shards", "2"));
    /* compounds */
    run("compound_format_version", MC, "/: attribute format_version", AS_IS, attr_compound,
        ATTR("/", "format_version"));
    run("compound_format", MC, "/: attribute format", AS_IS, attr_compound, ATTR("/", "format"));
    run("compound_samples", MOMENTS, "/design: attribute samples", AS_IS, attr_compound,
        ATTR("/design", "samples"));
    /* variable-length strings (what h5py writes by default): refused */
    static const attr_case strings[] = {
        { MC, "/", "format", "/: attribute format" },
        { MC, "/", "kind", "/: attribute kind" },
        { MC, "/", "description", "/: attribute description" },
        { MC, "/", "digest", "/: attribute digest" },
        { MC, "/design", "name", "/design: attribute name" },
        { PROJECTION, "/surrogate", "method", "/surrogate: attribute method" },
        { SHARD, "/fit", "method", "/fit: attribute method" },
    };
    for (size_t i = 0; i < sizeof strings / sizeof *strings; i++) {
        run_attr("vlen", &strings[i], strings[i].expect, attr_vlen);
        /* and in the ASCII charset: the same text, accepted */
        run_attr("ascii", &strings[i], SAME, attr_ascii);
    }
    run("ascii_warning", REGRESSION, SAME, AS_IS, attr_ascii, ATTR("/surrogate", "warning"));
    run("ascii_created", LARS, SAME, AS_IS, attr_ascii, ATTR("/", "created"));

    /* format_version: numbers that are no version */
    const double versions[] = { NAN, 1.9, -1, 0, 3, 2147483648.0, 1e300, INFINITY };
    const char *const vnames[] = { "nan", "1.9", "-1", "0", "3", "2^31", "1e300", "inf" };
    for (int i = 0; i < 8; i++) {
        char name[64];
        snprintf(name, sizeof name, "format_version_%s", vnames[i]);
        run(name, MC, "/: attribute format_version", AS_IS, attr_number,
            ATTR_X("/", "format_version", versions[i]));
    }
    run("format_version_2^40_int64", MC, "/: attribute format_version", AS_IS, attr_number,
        ATTR_T("/", "format_version", 1099511627776.0, "int64"));
    /* an integral version in another number type reads as that version */
    run("format_version_double_1", MC, SAME, AS_IS, attr_number,
        ATTR_X("/", "format_version", 1));
    run("format_version_int64_1", MC, SAME, AS_IS, attr_number, ATTR_T("/", "format_version", 1, "int64"));
    run("format_version_uint8_2", MOMENTS, SAME, AS_IS, attr_number,
        ATTR_T("/", "format_version", 2, "uint8"));
    /* a study of moments is version 2: version 1 readers know no moments */
    run("moments_format_version_1", MOMENTS, "/: attribute format_version", REHASHED, attr_number,
        ATTR_T("/", "format_version", 1, "int"));
    run("format_missing", MC, "/: attribute format", AS_IS, attr_drop, ATTR("/", "format"));
    run("format_other", MC, "/: attribute format", AS_IS, attr_string,
        ATTR_S("/", "format", "mavuq studies"));
    run("format_version_missing", MC, "/: attribute format_version", AS_IS, attr_drop,
        ATTR("/", "format_version"));
    /* the samples of a study of moments that keeps no points */
    const double samples[] = { 2.5, NAN, -1, 0, 1e12, 19, 21 };
    const char *const snames[] = { "2.5", "nan", "-1", "0", "1e12", "19", "21" };
    for (int i = 0; i < 7; i++) {
        char name[64];
        snprintf(name, sizeof name, "samples_%s", snames[i]);
        run(name, MOMENTS, "/design: attribute samples|/outputs/state", i < 5 ? AS_IS : REHASHED,
            attr_number, ATTR_X("/design", "samples", samples[i]));
    }
    run("samples_missing", MOMENTS, "/design", AS_IS, attr_drop, ATTR("/design", "samples"));
    /* the design's provenance: seeds are unsigned 64-bit integers, a
     * scrambling 0 or 1, and only a sampling design has a seed */
    run("signed_stream_seed", LARS, "/design: attribute stream_seed", AS_IS, attr_number,
        &(attr_arg){ "/design", "stream_seed", 9, "int64" });
    run("float_seed", LARS, "/design: attribute seed", AS_IS, attr_number,
        &(attr_arg){ "/design", "seed", 3, "float" });
    run("scramble_2", LARS, "/design: attribute scramble", AS_IS, attr_number,
        &(attr_arg){ "/design", "scramble", 2, "int" });
    run("seed_without_scramble", MC, "/design: attribute scramble", REHASHED, attr_number,
        &(attr_arg){ "/design", "seed", 4, "uint64" });
    run("seed_of_tensor", PROJECTION, "/design: attribute seed", REHASHED, attr_seeded, NULL);
    run("stream_seed_alone", MC, "", REHASHED, attr_number,
        &(attr_arg){ "/design", "stream_seed", 4, "uint64" });
    /* format_minor: an integer from 0 */
    run("format_minor_1.5", MC, "/: attribute format_minor", AS_IS, attr_number,
        ATTR_X("/", "format_minor", 1.5));
    run("format_minor_-1", MC, "/: attribute format_minor", AS_IS, attr_number,
        ATTR_X("/", "format_minor", -1));
    /* minor 1 needs the metadata digest */
    run("format_minor_1_no_metadata_digest", MC, "/: attribute digest_metadata", AS_IS,
        minor_without_metadata, NULL);
    /* files of format minor 0 still load, as they were written */
    run("format_minor_0_mc", MC, SAME, AS_IS, as_minor_0, NULL);
    run("format_minor_0_moments", MOMENTS, SAME, AS_IS, as_minor_0, NULL);
    run("format_minor_0_lars", LARS, SAME, AS_IS, as_minor_0, NULL);
    run("digest_short", MC, "/: attribute digest", AS_IS, attr_string,
        ATTR_S("/", "digest", "0123456789abcde"));
    run("digest_not_hex", MC, "/: attribute digest", AS_IS, attr_string,
        ATTR_S("/", "digest", "0123456789abcdeg"));
    /* the versions that wrote the file are provenance the loader does not
     * interpret: a malformed one loads (with its metadata digest right) */
    run("abi_5.-1", MC, SAME, REHASHED, attr_string, ATTR_S("/", "abi", "5.-1"));
}

/* Datasets of the wrong class, rank, size or layout. */
static void dataset_cases(void)
{
    /* strings where numbers are, numbers where strings are, floats where
     * int8 or uint8 state is, integer germ points */
    static const struct {
        int base;
        const char *path;
        mutation fn;
        const char *type;
    } classes[] = {
        { MC, "/design/points", data_strings, NULL },
        { MC, "/outputs/values", data_strings, NULL },
        { MC, "/outputs/times", data_strings, NULL },
        { MC, "/inputs/parameters", data_strings, NULL },
        { MC, "/outputs/state", data_strings, NULL },
        { MOMENTS, "/outputs/moments", data_strings, NULL },
        { PROJECTION, "/design/weights", data_strings, NULL },
        { COPULA, "/inputs/correlation", data_strings, NULL },
        { TABLES, "/inputs/table2", data_strings, NULL },
        { REGRESSION, "/surrogate/state", data_strings, NULL },
        { REGRESSION, "/surrogate/options/order", data_strings, NULL },
        { MC, "/outputs/state", data_retyped, "double" },
        { REGRESSION, "/surrogate/state", data_retyped, "double" },
        { MC, "/design/points", data_retyped, "int" },
        { MC, "/outputs/values", data_retyped, "int64" },
        { MC, "/inputs/names", data_shape, "double" },
        { MC, "/inputs/kinds", data_shape, "double" },
        { MC, "/outputs/reasons", data_shape, "double" },
        { MC, "/outputs/series", data_shape, "double" },
    };
    for (size_t i = 0; i < sizeof classes / sizeof *classes; i++) {
        char name[80];
        snprintf(name, sizeof name, "class_%s%s%s", strrchr(classes[i].path, '/') + 1,
                 classes[i].type ? "_" : "", classes[i].type ? classes[i].type : "");
        if (strstr(classes[i].path, "surrogate"))
            snprintf(name, sizeof name, "class_surrogate_%s%s%s",
                     strrchr(classes[i].path, '/') + 1, classes[i].type ? "_" : "",
                     classes[i].type ? classes[i].type : "");
        data_arg a = { .path = classes[i].path, .rank = 1, .dims = { 3 }, .s = classes[i].type };
        /* an option and the states: names from minor 3, numbers before */
        int numbers = strstr(classes[i].path, "/options/") ||
                      strcmp(classes[i].path, "/outputs/state") == 0;
        run(name, classes[i].base, classes[i].path, numbers ? REHASHED : AS_IS, classes[i].fn,
            &a);
    }
    /* the single-precision float of a float64's value: another class */
    run("class_points_float32", MC, "/design/points", AS_IS, data_retyped,
        DATA_S("/design/points", 0, "float"));

    /* ranks 0 and 3 */
    const char *const ranked[] = { "/design/points", "/outputs/values", "/outputs/state",
                                   "/outputs/times", "/inputs/parameters" };
    for (int i = 0; i < 5; i++) {
        char name[80];
        snprintf(name, sizeof name, "rank0_%s", strrchr(ranked[i], '/') + 1);
        run(name, MC, ranked[i], AS_IS, data_shape, SHAPE(ranked[i], 0, 0, 0, 0));
        snprintf(name, sizeof name, "rank3_%s", strrchr(ranked[i], '/') + 1);
        run(name, MC, ranked[i], AS_IS, data_shape, SHAPE(ranked[i], 3, 7, 2, 2));
    }
    run("rank0_names", MC, "/inputs/names", AS_IS, data_shape, SHAPE("/inputs/names", 0, 0, 0, 0));
    run("rank2_names", MC, "/inputs/names", AS_IS, data_shape, SHAPE("/inputs/names", 2, 2, 1, 0));

    /* huge claims of a small file: 2^40 rows, 2^31 rows, 2^31 columns,
     * 2^32 - 1 (-1 as an int), 2^62 (beyond any size_t product), unlimited */
    const hsize_t T40 = (hsize_t)1 << 40, T31 = (hsize_t)1 << 31, T62 = (hsize_t)1 << 62,
                  M32 = 0xffffffffu;
    run("huge_points_rows", MC, "/design/points", AS_IS, data_claimed,
        CLAIM("/design/points", 2, T40, 2, 0));
    run("huge_points_rows_2^31", MC, "/design/points", AS_IS, data_claimed,
        CLAIM("/design/points", 2, T31, 2, 0));
    run("huge_points_cols", MC, "/design/points", AS_IS, data_claimed,
        CLAIM("/design/points", 2, 7, T31, 0));
    run("huge_points_2^62", MC, "/design/points", AS_IS, data_claimed,
        CLAIM("/design/points", 2, T62, 2, 0));
    run("huge_points_-1", MC, "/design/points", AS_IS, data_claimed,
        CLAIM("/design/points", 2, M32, 2, 0));
    run("huge_state_-1", MOMENTS, "/outputs/state", AS_IS, data_claimed,
        CLAIM("/outputs/state", 1, M32, 0, 0));
    run("huge_points_unlimited", MC, "/design/points", AS_IS, data_claimed,
        CLAIM("/design/points", 2, T40, 2, 1));
    run("huge_moments_points", MOMENTS, "/design/points", AS_IS, data_claimed,
        CLAIM("/design/points", 2, T40, 1, 0));
    run("huge_values", MC, "/outputs/values", AS_IS, data_claimed,
        CLAIM("/outputs/values", 2, T40, 4, 0));
    run("huge_values_cols", MC, "/outputs/values", AS_IS, data_claimed,
        CLAIM("/outputs/values", 2, 7, T40, 0));
    run("huge_times", MC, "/outputs/times", AS_IS, data_claimed,
        CLAIM("/outputs/times", 1, T40, 0, 0));
    run("huge_times_2^62", MC, "/outputs/times", AS_IS, data_claimed,
        CLAIM("/outputs/times", 1, T62, 0, 0));
    run("huge_series_-1", MC, "/outputs/series", AS_IS, data_claimed,
        CLAIM("/outputs/series", 1, M32, 0, 0));
    run("huge_state", MC, "/outputs/state", AS_IS, data_claimed,
        CLAIM("/outputs/state", 1, T40, 0, 0));
    run("huge_reasons", MC, "/outputs/reasons", AS_IS, data_claimed,
        CLAIM("/outputs/reasons", 1, T40, 0, 0));
    run("huge_names", MC, "/inputs/names", AS_IS, data_claimed,
        CLAIM("/inputs/names", 1, T40, 0, 0));
    run("huge_series", MC, "/outputs/series", AS_IS, data_claimed,
        CLAIM("/outputs/series", 1, T31, 0, 0));
    run("huge_scalars", MC, "/outputs/scalars", AS_IS, data_claimed,
        CLAIM("/outputs/scalars", 1, T40, 0, 1));
    run("huge_moments", MOMENTS, "/outputs/moments", AS_IS, data_claimed,
        CLAIM("/outputs/moments", 2, T40, 7, 0));
    run("huge_table", TABLES, "/inputs/table2", AS_IS, data_claimed,
        CLAIM("/inputs/table2", 1, T40, 0, 0));
    run("huge_surrogate_state", REGRESSION, "/surrogate/state", AS_IS, data_claimed,
        CLAIM("/surrogate/state", 1, T40, 0, 0));
    run("huge_option", REGRESSION, "/surrogate/options/order", AS_IS, data_claimed,
        CLAIM("/surrogate/options/order", 1, T40, 0, 0));
    run("huge_weights", PROJECTION, "/design/weights", AS_IS, data_claimed,
        CLAIM("/design/weights", 1, T40, 0, 0));

    /* sizes inconsistent with each other */
    run("points_row_more", MC, "/design/points|/outputs/state|/outputs/values", AS_IS,
        data_resized, DATA_X("/design/points", 1));
    run("points_column_more", MC, "/design/points|/inputs", AS_IS, data_resized,
        DATA_AT("/design/points", 1, 1));
    run("values_row_fewer", MC, "/outputs/values", AS_IS, data_resized,
        DATA_X("/outputs/values", -1));
    run("values_column_more", MC, "/outputs/values", AS_IS, data_resized,
        DATA_AT("/outputs/values", 1, 1));
    run("state_fewer", MC, "/outputs/state", AS_IS, state_resized, DATA_X("/outputs/state", -1));
    run("state_more", MOMENTS, "/outputs/state|/design: attribute samples", AS_IS, state_resized,
        DATA_X("/outputs/state", 1));
    run("parameters_3_columns", MC, "/inputs/parameters", AS_IS, data_resized,
        DATA_AT("/inputs/parameters", 1, -1));
    run("parameters_row_more", MC, "/inputs/parameters", AS_IS, data_resized,
        DATA_X("/inputs/parameters", 1));
    run("moments_6_columns", MOMENTS, "/outputs/moments", AS_IS, data_resized,
        DATA_AT("/outputs/moments", 1, -1));
    run("moments_row_more", MOMENTS, "/outputs/moments", AS_IS, data_resized,
        DATA_X("/outputs/moments", 1));
    run("times_more", MC, "/outputs/times|/outputs/values", AS_IS, data_resized,
        DATA_X("/outputs/times", 1));
    run("weights_fewer", PROJECTION, "/design/weights", AS_IS, data_resized,
        DATA_X("/design/weights", -1));
    run("correlation_column_more", COPULA, "/inputs/correlation", AS_IS, data_resized,
        DATA_AT("/inputs/correlation", 1, 1));
    run("correlation_row_more", COPULA, "/inputs/correlation", AS_IS, data_resized,
        DATA_X("/inputs/correlation", 1));
    run("names_more", MC, "/inputs/names", AS_IS, strings_resized, DATA_X("/inputs/names", 1));
    run("kinds_fewer", MC, "/inputs/kinds", AS_IS, strings_resized, DATA_X("/inputs/kinds", -1));
    run("reasons_fewer", MC, "/outputs/reasons", AS_IS, strings_resized,
        DATA_X("/outputs/reasons", -1));
    run("series_units_more", MC, "/outputs/series_units", AS_IS, strings_resized,
        DATA_X("/outputs/series_units", 1));
    run("scalar_units_fewer", REGRESSION, "/outputs/scalar_units", AS_IS, strings_resized,
        DATA_X("/outputs/scalar_units", -1));
    /* empty datasets */
    run("empty_values", MC, "/outputs/values", AS_IS, data_shape,
        SHAPE("/outputs/values", 2, 0, 4, 0));
    run("empty_points", MC, "/design/points|/outputs/values|/outputs/state", AS_IS, data_shape,
        SHAPE("/design/points", 2, 0, 2, 0));
    run("empty_state", MC, "/outputs/state", AS_IS, data_shape, SHAPE("/outputs/state", 1, 0, 0, 0));
    run("empty_table", TABLES, "/inputs/table2", REHASHED, data_shape,
        SHAPE("/inputs/table2", 1, 0, 0, 0));
    run("empty_surrogate_state", LARS, "/surrogate", REHASHED, data_shape,
        SHAPE("/surrogate/state", 1, 0, 0, 0));
    run("empty_weights", PROJECTION, "/design/weights", AS_IS, data_shape,
        SHAPE("/design/weights", 1, 0, 0, 0));
    run("missing_state", MC, "/outputs/state", AS_IS, data_drop, DATA("/outputs/state"));

    /* strings: ASCII (h5py's default) and NUL padded are the same text */
    const char *const texts[] = { "/inputs/names", "/inputs/kinds", "/outputs/series",
                                  "/outputs/reasons", "/outputs/scalar_units" };
    for (int i = 0; i < 5; i++) {
        char name[80];
        snprintf(name, sizeof name, "ascii_%s", strrchr(texts[i], '/') + 1);
        run(name, i == 1 ? TABLES : MC, SAME, AS_IS, strings_ascii, DATA(texts[i]));
    }
    run("nullpad_names", COPULA, SAME, AS_IS, strings_ascii, DATA_X("/inputs/names", 1));
    /* the same without a terminator: the digest hashes strings at their
     * size in the file, so a writer changing the size rehashes */
    run("exact_names", MC, SAME, REHASHED, strings_exact, DATA("/inputs/names"));
    run("exact_kinds", TABLES, SAME, REHASHED, strings_exact, DATA("/inputs/kinds"));
    run("exact_reasons", MC, SAME, REHASHED, strings_exact, DATA("/outputs/reasons"));
    run("exact_scalars", MOMENTS, SAME, REHASHED, strings_exact, DATA("/outputs/scalars"));
    /* strings of 1 GiB each claimed by a small file */
    run("huge_string_size", MC, "/inputs/names", AS_IS, data_claimed,
        (&(data_arg){ .path = "/inputs/names", .rank = 1, .dims = { 2 }, .at = 1u << 30 }));
    /* other classes of types */
    run("class_points_array", MC, "/design/points", AS_IS, points_array_type, NULL);
    run("class_state_enum", MC, "/outputs/state", AS_IS, state_enum, NULL);
    run("class_surrogate_state_opaque", REGRESSION, "/surrogate/state", AS_IS, state_opaque,
        NULL);
    /* big-endian float64 (another machine's native type): the same numbers */
    run("big_endian_values", MC, SAME, AS_IS, data_retyped, DATA_S("/outputs/values", 0, "be"));
    run("big_endian_points", REGRESSION, SAME, AS_IS, data_retyped,
        DATA_S("/design/points", 0, "be"));
    run("big_endian_moments", MOMENTS, SAME, AS_IS, data_retyped,
        DATA_S("/outputs/moments", 0, "be"));
    /* a dataset of the right extent whose chunks were never written */
    run("unwritten_values", MC, "/outputs/values", AS_IS, data_claimed,
        CLAIM("/outputs/values", 2, 7, 4, 0));
    run("unwritten_weights", PROJECTION, "/design/weights", AS_IS, data_claimed,
        CLAIM("/design/weights", 1, 9, 0, 0));
    /* values kept in another file: a virtual dataset, external storage */
    run("virtual_values", MC, "/outputs/values", AS_IS, data_elsewhere,
        DATA_AT("/outputs/values", 0, 0));
    run("external_storage_points", REGRESSION, "/design/points", AS_IS, data_elsewhere,
        DATA_AT("/design/points", 1, 0));
    run("vlen_names", MC, "/inputs/names", AS_IS, strings_vlen, DATA("/inputs/names"));
    run("vlen_reasons", MC, "/outputs/reasons", AS_IS, strings_vlen, DATA("/outputs/reasons"));

    /* the layouts a writer chooses: the same values load as they are;
     * changed, the digest tells */
    run("contiguous_values", MC, SAME, AS_IS, data_layout,
        DATA_AT("/outputs/values", CONTIGUOUS, 0));
    run("compact_points", REGRESSION, SAME, AS_IS, data_layout,
        DATA_AT("/design/points", COMPACT, 0));
    run("chunked_no_checksum_state", MC, SAME, AS_IS, data_layout,
        DATA_AT("/outputs/state", CHUNKED, 0));
    run("unlimited_values", MC, SAME, AS_IS, data_layout, DATA_AT("/outputs/values", UNLIMITED, 0));
    run("unlimited_state", LARS, SAME, AS_IS, data_layout, DATA_AT("/surrogate/state", UNLIMITED, 0));
    if (H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
        run("deflated_values", MC, SAME, AS_IS, data_layout,
            DATA_AT("/outputs/values", DEFLATED, 0));
        run("deflated_names", COPULA, SAME, AS_IS, data_layout,
            DATA_AT("/inputs/names", DEFLATED, 0));
    }
    run("contiguous_changed_values", MC, "/: attribute digest", AS_IS, data_layout,
        DATA_AT("/outputs/values", CONTIGUOUS, 1));
    run("compact_changed_moments", MOMENTS, "/: attribute digest", AS_IS, data_layout,
        DATA_AT("/outputs/moments", COMPACT, 1));
}

/* Links, userblocks and objects of the wrong kind. */
static void link_cases(void)
{
    run("external_values", MC, "/outputs/values", AS_IS, external_link, DATA("/outputs/values"));
    run("external_design", MC, "/design", AS_IS, external_link, DATA("/design"));
    run("external_surrogate_state", OMP, "/surrogate/state", AS_IS, external_link,
        DATA("/surrogate/state"));
    run("external_option", REGRESSION, "/surrogate/options/order", AS_IS, external_link,
        DATA("/surrogate/options/order"));
    run("soft_values", MC, "/outputs/values", AS_IS, soft_link, DATA("/outputs/values"));
    run("soft_inputs", MC, "/inputs", AS_IS, soft_link, DATA("/inputs"));
    run("soft_state", MOMENTS, "/outputs/state", AS_IS, soft_link, DATA("/outputs/state"));
    run("soft_options", LARS, "/surrogate/options", AS_IS, soft_link,
        DATA("/surrogate/options"));
    run("group_for_points", MC, "/design/points", AS_IS, group_for_data, DATA("/design/points"));
    run("group_for_values", MC, "/outputs/values", AS_IS, group_for_data,
        DATA("/outputs/values"));
    run("group_for_option", REGRESSION, "/surrogate/options/order", AS_IS, group_for_data,
        DATA("/surrogate/options/order"));
    run("data_for_design", MC, "/design", AS_IS, data_for_group, DATA("/design"));
    run("data_for_outputs", MC, "/outputs", AS_IS, data_for_group, DATA("/outputs"));
    run("data_for_surrogate", REGRESSION, "/surrogate", AS_IS, data_for_group,
        DATA("/surrogate"));
    run("data_for_options", REGRESSION, "/surrogate/options", AS_IS, data_for_group,
        DATA("/surrogate/options"));
    run("data_for_fit", SHARD, "/fit", AS_IS, data_for_group, DATA("/fit"));
    /* a hard link to a group where a dataset is: a loop back to /outputs */
    run("loop_for_values", MC, "/outputs/values", AS_IS, group_for_data,
        DATA_S("/outputs/values", 0, "/outputs"));
    run("loop_for_option", LARS, "/surrogate/options/max_order", AS_IS, group_for_data,
        DATA_S("/surrogate/options/max_order", 0, "/surrogate"));
    /* hard links the loader does not follow: loops are harmless */
    run("loop_in_design", MC, SAME, AS_IS, hard_link, DATA_S("/design", 0, "/design/again"));
    run("loop_to_root", PROJECTION, SAME, AS_IS, hard_link, DATA_S("/", 0, "/outputs/root"));
    run("extra_objects", REGRESSION, SAME, AS_IS, extras, NULL);
    run("extra_objects_mc", MOMENTS, SAME, AS_IS, extras, NULL);
    run("extra_attribute", MC, SAME, REHASHED, attr_string, ATTR_S("/outputs", "note", "hi"));
    run("dense_attributes", REGRESSION, SAME, REHASHED, many_attributes, NULL);
    run("dangling_weights", MC, "/design/weights", AS_IS, dangling_link, DATA("/design/weights"));
    run("dangling_correlation", COPULA, "/inputs/correlation", AS_IS, dangling_link,
        DATA("/inputs/correlation"));

    /* a userblock before the file: the base's objects in a file made with one */
    static const int bases[] = { MC, REGRESSION };
    for (int i = 0; i < 2; i++) {
        snprintf(case_path, sizeof case_path, "%s/userblock_%s.h5", dir, base_name[bases[i]]);
        with_userblock(base_path[bases[i]], case_path);
        int status;
        char *answer = load_in_child(case_path, &status);
        int ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && answer[0] == 'R' &&
                 names_object(answer + 1, "userblock");
        cases++;
        refused_named += ok;
        printf("%-4s %-32s %-10s %s: %s\n", ok ? "ok" : "FAIL", strrchr(case_path, '/') + 1,
               base_name[bases[i]], answer[0] == 'R' ? "refused" : answer[0] == 'L' ? "loaded"
                                                                                   : "CRASHED",
               answer[0] == 'R' ? answer + 1 : "");
        CHECK(ok, "userblock: expected a refusal naming the userblock");
        free(answer);
        remove(case_path);
    }
}

/* Weights of 1/n on the design. */
static void put_weights(hid_t f, const void *arg)
{
    (void)arg;
    hsize_t dims[4];
    data_dims(f, "/outputs/state", dims);
    double *v = calloc(dims[0] + 1, sizeof(double));
    for (hsize_t i = 0; i < dims[0]; i++)
        v[i] = 1.0 / (double)dims[0];
    put_doubles(f, "/design/weights", dims[0], 0, v);
    free(v);
}

/* Nonsense written with its digests right. */
static void semantic_cases(void)
{
    /* designs against methods */
    run("regression_design_tensor", REGRESSION, "/design", REHASHED, attr_string,
        ATTR_S("/design", "name", "tensor"));
    run("regression_design_smolyak", LARS, "/design", REHASHED, attr_string,
        ATTR_S("/design", "name", "smolyak"));
    run("design_unknown", MC, "/design: attribute name", REHASHED, attr_string,
        ATTR_S("/design", "name", "best"));
    run("design_empty_name", MC, "/design: attribute name", REHASHED, attr_string,
        ATTR_S("/design", "name", ""));
    run("projection_design_lhs", PROJECTION, "/design|/surrogate", REHASHED, attr_string,
        ATTR_S("/design", "name", "lhs"));
    run("projection_no_weights", PROJECTION, "/design", REHASHED, data_drop,
        DATA("/design/weights"));
    /* methods relabelled: across state formats refused by the method's
     * load; within one (lars and omp keep a sparse PCE, regression and
     * projection a PCE) the file is a consistent one of the method it
     * names, whose answers are its base's (a writer that recomputes the
     * digests can write any file) */
    run("lars_as_omp", LARS, SAME, REHASHED, attr_string, ATTR_S("/surrogate", "method", "omp"));
    run("omp_as_lars", OMP, SAME, REHASHED, attr_string, ATTR_S("/surrogate", "method", "lars"));
    run("lars_as_projection", LARS, "/surrogate|/design", REHASHED, attr_string,
        ATTR_S("/surrogate", "method", "pce_projection"));
    run("lars_as_regression", LARS, "/surrogate", REHASHED, attr_string,
        ATTR_S("/surrogate", "method", "pce_regression"));
    run("regression_as_lars", REGRESSION, "/surrogate", REHASHED, attr_string,
        ATTR_S("/surrogate", "method", "lars"));
    run("projection_as_regression", PROJECTION, SAME, REHASHED, attr_string,
        ATTR_S("/surrogate", "method", "pce_regression"));
    run("method_unknown", REGRESSION, "/surrogate: attribute method", REHASHED, attr_string,
        ATTR_S("/surrogate", "method", "krigeage"));
    run("fit_method_unknown", SHARD, "/fit: attribute method", REHASHED, attr_string,
        ATTR_S("/fit", "method", "krigeage"));
    /* options out of their schema */
    run("option_order_2.5", REGRESSION, "/surrogate/options/order", REHASHED, number_set,
        DATA_AT("/surrogate/options/order", 0, 2.5));
    run("option_order_31", PROJECTION, "/surrogate/options/order", REHASHED, number_set,
        DATA_AT("/surrogate/options/order", 0, 31));
    run("option_order_nan", REGRESSION, "/surrogate/options/order", REHASHED, number_set,
        DATA_AT("/surrogate/options/order", 0, NAN));
    run("option_max_order_-1", LARS, "/surrogate/options/max_order", REHASHED, number_set,
        DATA_AT("/surrogate/options/max_order", 0, -1));
    run("option_two_values", OMP, "/surrogate/options/max_order", REHASHED, data_resized,
        DATA_X("/surrogate/options/max_order", 1));
    run("fit_option_order_1e9", SHARD, "/fit/options/order", REHASHED, number_set,
        DATA_AT("/fit/options/order", 0, 1e9));
    /* an option another than the state's: the state is refused */
    run("option_order_changed", REGRESSION, "/surrogate", REHASHED, number_set,
        DATA_AT("/surrogate/options/order", 0, 3));
    /* germ points outside their germ's support (uniform: [-1, 1]); a
     * normal germ is unbounded */
    run("germ_outside_uniform_mc", MC, "/design/points", REHASHED, number_set,
        DATA_AT("/design/points", 1, 1.5));
    run("germ_outside_uniform_regression", REGRESSION, "/design/points", REHASHED, number_set,
        DATA_AT("/design/points", 0, -1.25));
    run("germ_outside_uniform_lars", LARS, "/design/points", REHASHED, number_set,
        DATA_AT("/design/points", 5, 3));
    run("germ_outside_uniform_projection", PROJECTION, "/design/points", REHASHED, number_set,
        DATA_AT("/design/points", 2, 2));
    run("germ_nan", OMP, "/design/points", REHASHED, number_set,
        DATA_AT("/design/points", 0, NAN));
    run("germ_normal_far", MC, LOADS, REHASHED, number_set, DATA_AT("/design/points", 0, 40));
    /* a normal input relabelled uniform: its germ points leave [-1, 1] */
    run("kind_normal_as_uniform", MC, "/design/points|/inputs/kinds", REHASHED, string_set,
        DATA_S("/inputs/kinds", 0, "uniform"));
    /* quadrature weights: finite, >= 0, summing to 1; none on a sampling design */
    run("weights_nan", PROJECTION, "/design/weights", REHASHED, number_set,
        DATA_AT("/design/weights", 0, NAN));
    run("weights_inf", PROJECTION, "/design/weights", REHASHED, number_set,
        DATA_AT("/design/weights", 3, INFINITY));
    run("weights_negative", PROJECTION, "/design/weights", REHASHED, number_set,
        DATA_AT("/design/weights", 1, -0.1));
    run("weights_sum_2", PROJECTION, "/design/weights", REHASHED, numbers_scaled,
        DATA_X("/design/weights", 2));
    run("weights_sum_1.001", PROJECTION, "/design/weights", REHASHED, numbers_scaled,
        DATA_X("/design/weights", 1.001));
    run("weights_on_lhs", MC, "/design", REHASHED, put_weights, NULL);
    /* moments that cannot be those of the done samples (19 of 20) */
    static const struct {
        const char *name;
        size_t at;
        double x;
    } moments[] = { { "moments_mean_above_max", 1, 1e9 }, { "moments_mean_below_min", 8, -1e9 },
                    { "moments_m2_negative", 2, -1 },      { "moments_m4_negative", 4, -1 },
                    { "moments_min_above_max", 5, 1e9 },   { "moments_count_18", 0, 18 },
                    { "moments_count_20", 7, 20 },         { "moments_mean_nan", 1, NAN },
                    { "moments_m3_inf", 3, INFINITY },     { "moments_max_nan", 13, NAN } };
    for (size_t i = 0; i < sizeof moments / sizeof *moments; i++)
        run(moments[i].name, MOMENTS, "/outputs/moments", REHASHED, number_set,
            DATA_AT("/outputs/moments", moments[i].at, moments[i].x));
    /* names by mq_name_check: 1 to 63 bytes of UTF-8 without control
     * characters, no two alike; a quote is a character like any other */
    run("name_100000", REGRESSION, "/inputs/names", REHASHED, string_long,
        DATA_AT("/inputs/names", 0, 100000));
    run("name_64", REGRESSION, "/inputs/names", REHASHED, string_long,
        DATA_AT("/inputs/names", 1, 64));
    run("name_63", REGRESSION, LOADS, REHASHED, string_long, DATA_AT("/inputs/names", 1, 63));
    run("name_tab", MC, "/inputs/names", REHASHED, string_set, DATA_S("/inputs/names", 0, "a\tb"));
    run("name_escape", COPULA, "/inputs/names", REHASHED, string_set,
        DATA_S("/inputs/names", 1, "x\033[2J"));
    run("name_invalid_utf8", MC, "/inputs/names", REHASHED, string_set,
        DATA_S("/inputs/names", 1, "x\xff\xfe"));
    run("name_overlong_utf8", LARS, "/inputs/names", REHASHED, string_set,
        DATA_S("/inputs/names", 2, "\xc0\xaf"));
    run("name_empty", MC, "/inputs/names", REHASHED, string_set, DATA_S("/inputs/names", 0, ""));
    run("names_duplicate", MC, "/inputs/names", REHASHED, string_set,
        DATA_S("/inputs/names", 0, "x2"));
    run("series_named_like_scalar", MC, "/outputs/series|/outputs/scalars", REHASHED, string_set,
        DATA_S("/outputs/series", 0, "m"));
    run("scalars_duplicate", REGRESSION, "/outputs/scalars", REHASHED, string_set,
        DATA_S("/outputs/scalars", 1, "f"));
    run("scalar_newline", REGRESSION, "/outputs/scalars", REHASHED, string_set,
        DATA_S("/outputs/scalars", 0, "f\nx"));
    run("series_newline", MC, "/outputs/series", REHASHED, string_set,
        DATA_S("/outputs/series", 0, "y\r\n"));
    run("series_quote", MC, LOADS, REHASHED, string_set, DATA_S("/outputs/series", 0, "y\"z"));
    run("scalar_empty", MOMENTS, "/outputs/scalars", REHASHED, string_set,
        DATA_S("/outputs/scalars", 1, ""));
    /* reasons: a failed sample has one, a done one none; text by
     * mq_text_check (UTF-8, tabs and newlines allowed) */
    run("failed_without_reason", MC, "/outputs/reasons", REHASHED, string_set,
        DATA_S("/outputs/reasons", 2, ""));
    run("moments_failed_without_reason", MOMENTS, "/outputs/reasons", REHASHED, string_set,
        DATA_S("/outputs/reasons", 3, ""));
    run("done_with_reason", MC, "/outputs/reasons", REHASHED, string_set,
        DATA_S("/outputs/reasons", 0, "nothing"));
    run("reason_invalid_utf8", TABLES, "/outputs/reasons", REHASHED, string_set,
        DATA_S("/outputs/reasons", 2, "bad \xe2\x28\xa1"));
    run("description_control", MC, "/: attribute description", REHASHED, attr_string,
        ATTR_S("/", "description", "a\001b"));
    run("description_lines", MC, SAME, REHASHED, attr_string,
        ATTR_S("/", "description", "two\nlines\tand a tab"));
    /* states and values */
    run("done_with_nan", MC, "/outputs/values", REHASHED, number_set,
        DATA_AT("/outputs/values", 0, NAN));
    run("done_with_inf", REGRESSION, "/outputs/values", REHASHED, number_set,
        DATA_AT("/outputs/values", 3, -INFINITY));
    run("state_2", MC, "/outputs/state", REHASHED, set_state, DATA_AT("/outputs/state", 1, 2));
    run("state_-128", MOMENTS, "/outputs/state", REHASHED, set_state,
        DATA_AT("/outputs/state", 0, -128));
    run("projection_point_failed", PROJECTION, "/outputs/state|/surrogate", REHASHED, several,
        (&(several_arg){ { set_state, string_set },
                         { DATA_AT("/outputs/state", 1, -1), DATA_S("/outputs/reasons", 1, "x") } }));
    run("times_decreasing", MC, "/outputs/times", REHASHED, number_set,
        DATA_AT("/outputs/times", 1, 2));
    run("times_nan", MC, "/outputs/times", REHASHED, number_set,
        DATA_AT("/outputs/times", 0, NAN));
    run("condition_negative", REGRESSION, "/surrogate: attribute condition", REHASHED,
        attr_number, ATTR_X("/surrogate", "condition", -1));
    /* kind against the presence of /surrogate */
    run("kind_montecarlo_with_surrogate", REGRESSION, "/: attribute kind", REHASHED, attr_string,
        ATTR_S("/", "kind", "montecarlo"));
    run("kind_surrogate_without", MC, "/: attribute kind", REHASHED, attr_string,
        ATTR_S("/", "kind", "surrogate"));
    run("kind_other", MOMENTS, "/: attribute kind", REHASHED, attr_string,
        ATTR_S("/", "kind", "kriging"));
    /* shard i of n, 1 <= i <= n; a shard without shards is half of one */
    run("shard_3_of_2", SHARD, "/: attribute shard", REHASHED, shard_of,
        (&(attr_arg){ "/", "shard", 3, "2" }));
    run("shard_0_of_2", SHARD, "/: attribute shard", REHASHED, shard_of,
        (&(attr_arg){ "/", "shard", 0, "2" }));
    run("shard_1_of_0", SHARD, "/: attribute shard", REHASHED, shard_of,
        (&(attr_arg){ "/", "shard", 1, "0" }));
    run("shard_2_of_-1", MC, "/: attribute shard", REHASHED, shard_of,
        (&(attr_arg){ "/", "shard", 2, "-1" }));
    run("shard_1.5_of_2", SHARD, "/: attribute shard", REHASHED, attr_number,
        ATTR_X("/", "shard", 1.5));
    run("shard_without_shards", SHARD, "/: attribute shard", REHASHED, attr_drop,
        ATTR("/", "shards"));
    /* distribution kinds and the parameters their constructors refuse */
    run("kind_unknown", MC, "/inputs/kinds", REHASHED, string_set,
        DATA_S("/inputs/kinds", 0, "cauchy"));
    run("kind_empty", COPULA, "/inputs/kinds", REHASHED, string_set,
        DATA_S("/inputs/kinds", 1, ""));
    run("kind_capital", MC, "/inputs/kinds", REHASHED, string_set,
        DATA_S("/inputs/kinds", 1, "Uniform"));
    run("kind_empirical_without_table", MC, "/inputs/table1|/inputs: input 1", REHASHED,
        string_set, DATA_S("/inputs/kinds", 0, "empirical"));
#define PARAMS "/inputs/parameters|/inputs: input "
    run("normal_sigma_negative", MC, PARAMS "1", REHASHED, number_set,
        DATA_AT("/inputs/parameters", 1, -1));
    run("normal_mu_nan", MC, PARAMS "1", REHASHED, number_set,
        DATA_AT("/inputs/parameters", 0, NAN));
    run("uniform_a_above_b", MC, PARAMS "2", REHASHED, number_set,
        DATA_AT("/inputs/parameters", 4, 5));
    run("beta_alpha_0", COPULA, PARAMS "2", REHASHED, number_set,
        DATA_AT("/inputs/parameters", 4, 0));
    run("beta_b_below_a", COPULA, PARAMS "2", REHASHED, number_set,
        DATA_AT("/inputs/parameters", 7, -1));
    run("empirical_count_other", TABLES, PARAMS "2|/inputs/table2", REHASHED, number_set,
        DATA_AT("/inputs/parameters", 4, 7));
    run("empirical_unsorted", TABLES, "/inputs/table2|/inputs: input 2", REHASHED, number_set,
        DATA_AT("/inputs/table2", 0, 100));
    run("empirical_nan", TABLES, "/inputs/table2|/inputs: input 2", REHASHED, number_set,
        DATA_AT("/inputs/table2", 3, NAN));
    run("empirical_one_value", TABLES, "/inputs/table2|/inputs: input 2", REHASHED, data_resized,
        DATA_X("/inputs/table2", -5));
    run("tabulated_decreasing", TABLES, "/inputs/table3|/inputs: input 3", REHASHED, number_set,
        DATA_AT("/inputs/table3", 4, 0));
#undef PARAMS
    run("correlation_asymmetric", COPULA, "/inputs/correlation", REHASHED, number_set,
        DATA_AT("/inputs/correlation", 1, 0.5));
    run("correlation_diagonal", COPULA, "/inputs/correlation", REHASHED, number_set,
        DATA_AT("/inputs/correlation", 0, 0.9));
    run("correlation_above_1", COPULA, "/inputs/correlation", REHASHED, several,
        (&(several_arg){ { number_set, number_set },
                         { DATA_AT("/inputs/correlation", 1, 1.5),
                           DATA_AT("/inputs/correlation", 2, 1.5) } }));
    run("correlation_nan", COPULA, "/inputs/correlation", REHASHED, number_set,
        DATA_AT("/inputs/correlation", 2, NAN));
    /* the validation errors (LOO) are no dataset of the layout: they live
     * in /surrogate/state, which the method's own load checks */
}

/* Dataset a->path as one string, a->s. */
static void one_string(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    char *v[1] = { (char *)a->s };
    put_strings_as(f, a->path, 1, v, H5T_CSET_UTF8, H5T_STR_NULLTERM);
}

/* Dataset a->path as one number, a->x. */
static void one_number(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    put_doubles(f, a->path, 1, 0, &a->x);
}

/* The first chunk of dataset a->path as stored, changed: a->at 0 one byte
 * flipped in its middle (its Fletcher-32 checksum no longer matches), 1 cut
 * to half with the checksum's filter marked skipped (its deflate stream
 * ends early), 2 its stream's bytes reversed, the checksum skipped. */
static void chunk_damaged(hid_t f, const void *arg)
{
    const data_arg *a = arg;
    hid_t set = H5Dopen2(f, a->path, H5P_DEFAULT);
    hsize_t offset[2] = { 0, 0 }, size;
    uint32_t mask;
    must(set >= 0 && H5Dget_chunk_storage_size(set, offset, &size) >= 0 && size > 8, a->path);
    unsigned char *raw = malloc(size);
    must(H5Dread_chunk(set, H5P_DEFAULT, offset, &mask, raw) >= 0, a->path);
    if (a->at == 0) {
        raw[size / 2] ^= 0x10;
    } else if (a->at == 1) {
        size /= 2;
        mask |= 1u << 2; /* shuffle, deflate, fletcher32: the third filter skipped */
    } else {
        for (hsize_t i = 0; i < (size - 4) / 2; i++) {
            unsigned char c = raw[i];
            raw[i] = raw[size - 5 - i];
            raw[size - 5 - i] = c;
        }
        mask |= 1u << 2;
    }
    must(H5Dwrite_chunk(set, H5P_DEFAULT, mask, offset, size, raw) >= 0, a->path);
    free(raw);
    H5Dclose(set);
}

/* Files of format minor 3 (their digests recomputed): choices by name,
 * states by name, the store; and deflated chunks damaged, refused as
 * damaged rather than read as other numbers. */
static void minor_3_cases(void)
{
    run("choice_unknown", OMP, "/surrogate/options/transform", REDIGESTED, one_string,
        DATA_S("/surrogate/options/transform", 0, "sideways"));
    run("choice_empty", OMP, "/surrogate/options/transform", REDIGESTED, one_string,
        DATA_S("/surrogate/options/transform", 0, ""));
    run("choice_as_number", OMP, "/surrogate/options/transform", REDIGESTED, one_number,
        DATA_X("/surrogate/options/transform", 1));
    run("choice_of_a_number", REGRESSION, "/surrogate/options/order", REDIGESTED, one_string,
        DATA_S("/surrogate/options/order", 0, "two"));
    run("choice_of_the_fit", SHARD, "/fit/options/", REDIGESTED, one_string,
        DATA_S("/fit/options/order", 0, "none"));
    run("state_unknown", MC, "/outputs/state", REDIGESTED, string_set,
        DATA_S("/outputs/state", 1, "finished"));
    run("state_int8", MC, "/outputs/state", REDIGESTED, states_as_int8, NULL);
    run("store_other", MC, "/: attribute store", REDIGESTED, attr_string,
        ATTR_S("/", "store", "moments"));
    run("store_of_moments", MOMENTS, "/: attribute store", REDIGESTED, attr_string,
        ATTR_S("/", "store", "samples"));
    run("store_missing", MC, "/: attribute store", REDIGESTED, attr_drop, ATTR("/", "store"));
    run("store_number", MC, "/: attribute store", REDIGESTED, attr_number,
        ATTR_X("/", "store", 1));
    const char *const chunked[] = { "/outputs/values", "/design/points", "/outputs/state" };
    const char *const damage[] = { "flipped", "cut", "reversed" };
    for (size_t i = 0; i < sizeof chunked / sizeof *chunked; i++)
        for (size_t k = 0; k < 3; k++) {
            char name[64];
            snprintf(name, sizeof name, "chunk_%s_%s", damage[k], strrchr(chunked[i], '/') + 1);
            run(name, MC, chunked[i], AS_IS, chunk_damaged, DATA_AT(chunked[i], k, 0));
        }
}

/* Rehash (format minor 1), then the changes of arg: the digests no
 * longer match. */
static void after_rehash(hid_t f, const void *arg)
{
    as_minor_1_layout(f);
    rehash(f);
    several(f, arg);
}

/* Attributes, options and datasets changed after their digests: damage. */
static void digest_cases(void)
{
    const struct {
        const char *name;
        int base;
        mutation fn;
        const void *arg;
        const char *expect;
    } after[] = {
        { "stale_metadata_description", MC, attr_string, ATTR_S("/", "description", "other"),
          "/: attribute digest_metadata" },
        { "stale_metadata_design_name", REGRESSION, attr_string,
          ATTR_S("/design", "name", "sobol"), "/: attribute digest_metadata" },
        { "stale_metadata_condition", LARS, attr_number, ATTR_X("/surrogate", "condition", 3),
          "/: attribute digest_metadata" },
        { "stale_metadata_option", REGRESSION, number_set,
          DATA_AT("/surrogate/options/truncation", 0, 0.5),
          "/: attribute digest_metadata|/surrogate" },
        { "stale_metadata_fit_option", SHARD, number_set, DATA_AT("/fit/options/order", 0, 3),
          "/: attribute digest_metadata" },
        { "stale_metadata_samples", MOMENTS, attr_number, ATTR_X("/design", "samples", 21),
          "/: attribute digest_metadata|/design: attribute samples|/outputs/state" },
        { "stale_metadata_minor_dropped", MC, attr_drop, ATTR("/", "format_minor"),
          "/: attribute digest_metadata" },
        { "stale_metadata_added", PROJECTION, attr_string, ATTR_S("/inputs", "note", "x"),
          "/: attribute digest_metadata" },
        { "stale_digest_points", MC, number_set, DATA_AT("/design/points", 3, 0.25),
          "/: attribute digest" },
        { "stale_digest_weights", PROJECTION, number_set, DATA_AT("/design/weights", 0, 0.2),
          "/: attribute digest|/design/weights" },
        { "stale_digest_table", TABLES, number_set, DATA_AT("/inputs/table2", 5, 9),
          "/: attribute digest" },
        { "stale_digest_surrogate_state", OMP, data_layout,
          DATA_AT("/surrogate/state", CHUNKED_SUM, 1), "/: attribute digest|/surrogate" },
    };
    for (size_t i = 0; i < sizeof after / sizeof *after; i++) {
        several_arg a = { { after[i].fn }, { after[i].arg } };
        run(after[i].name, after[i].base, after[i].expect, AS_IS, after_rehash, &a);
    }
}

int main(void)
{
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    setvbuf(stdout, NULL, _IOLBF, 0); /* each line out before a crash */
    isolate = getenv("MAVUQ_CORPUS_FORK") && strcmp(getenv("MAVUQ_CORPUS_FORK"), "1") == 0;
    CHECK(mkdtemp(dir) != NULL, "a temporary directory");
    reg = mq_registry_new(NULL);
    for (int b = 0; b < NBASES; b++) {
        mq_study_info info = { "a corpus base", NULL, NULL, 0, 0, NULL, MQ_STUDY_COMPRESSION, 0 };
        mq_result *r = make_base(b, &info);
        mq_error err;
        snprintf(base_path[b], sizeof base_path[b], "%s/base_%s.h5", dir, base_name[b]);
        CHECK(r && mq_result_save(r, base_path[b], &info, &err) == MQ_OK, "save %s: %s",
              base_name[b], r ? err.msg : "no result");
        mq_params_free((mq_params *)info.fit_options);
        /* the base as the loader gives it back: what SAME cases compare to */
        mq_result *back = mq_result_load(base_path[b], reg, NULL, &err);
        CHECK(back != NULL, "base %s does not load: %s", base_name[b], back ? "" : err.msg);
        if (back) {
            char *want = dump(r), *got = dump(back);
            CHECK(strcmp(want, got) == 0, "base %s loads as other numbers", base_name[b]);
            free(want);
            base_dump[b] = got;
        } else {
            base_dump[b] = strdup("(the base did not load)");
        }
        mq_result_free(back);
        mq_result_free(r);
    }
    /* each base with format minor 1 and its digests computed here: loads */
    for (int b = 0; b < NBASES; b++) {
        char name[64];
        snprintf(name, sizeof name, "rehashed_%s", base_name[b]);
        run(name, b, SAME, REHASHED, NULL, NULL);
    }
    attribute_cases();
    dataset_cases();
    link_cases();
    semantic_cases();
    digest_cases();
    minor_3_cases();
    printf("%d cases: %d refused naming the object, %d loaded as expected\n", cases,
           refused_named, loaded_ok);
    for (int b = 0; b < NBASES; b++) {
        remove(base_path[b]);
        free(base_dump[b]);
    }
    char other[300];
    snprintf(other, sizeof other, "rm -rf '%s'", dir);
    CHECK(system(other) == 0, "remove %s", dir);
    mq_registry_free(reg);
    return check_report("test_study_corpus");
}
