/*
 * study_file.c - a result saved in an HDF5 file and loaded back, every
 * query then giving the same numbers.
 *
 * The layout (mavuq(7), STUDY FILES) is plain HDF5 that h5dump and h5py
 * read: attributes on the root say what the file is, its format version,
 * the versions that wrote it and what made the samples; groups /design,
 * /inputs, /outputs and, for a surrogate, /surrogate hold datasets of
 * float64, int8, uint8 and fixed-length strings. Every dataset is chunked
 * with a Fletcher-32 checksum, the metadata is written in the 1.8 format,
 * which checksums it too, and a digest of every dataset the loader reads
 * is an attribute of the root, so that a damaged file is refused rather
 * than read as other numbers. The file is written beside its target
 * and renamed over it once complete (atomic_file.c).
 *
 * A surrogate is kept as its method's name, its options and the bytes of
 * its save op, and loaded by its load op; with an expansion, its terms and
 * coefficients are stored too, for other programs. A method without save
 * and load is refitted to the samples on loading.
 */
#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "mavuq/uq.h"
#include "study_row.h"

/* What identifies a study file, and the layout this build writes and reads. */
#define FORMAT_NAME "mavuq study"

/* Rows of a chunk of a matrix: about 1 MiB of it. */
#define CHUNK_BYTES (1 << 20)

/* The column count read_data takes for a vector. */
#define VECTOR ((hsize_t)-1)

/* A file being written or read: once an error is set, every helper does
 * nothing, so that a sequence of them reads as the layout it writes. */
typedef struct {
    hid_t file;
    const char *path;
    mq_error *err;
    int failed;
    uint64_t digest;   /* of the datasets the loader reads (see add_digest) */
    int digesting;     /* whether the datasets written or read now are digested */
} h5;

/* Fold dataset name's bytes (len of them) into f's digest: FNV-1a of the
 * name and bytes, combined by exclusive or, so that the order in which
 * datasets are read does not matter. HDF5's checksums miss a damaged
 * chunk index (its version 1 B-tree has none); the digest, an attribute
 * of the checksummed root, does not. */
static void add_digest(h5 *f, hid_t loc, const char *name, const void *bytes, size_t len)
{
    if (!f->digesting)
        return;
    char path[256] = "";
    H5Iget_name(loc, path, sizeof path);
    uint64_t h = 14695981039346656037ULL;
    for (const char *c = path; *c; c++)
        h = (h ^ (unsigned char)*c) * 1099511628211ULL;
    h = (h ^ '/') * 1099511628211ULL;
    for (const char *c = name; *c; c++)
        h = (h ^ (unsigned char)*c) * 1099511628211ULL;
    for (size_t i = 0; i < len; i++)
        h = (h ^ ((const unsigned char *)bytes)[i]) * 1099511628211ULL;
    f->digest ^= h;
}

/* Set the error of f (once): path, the object and why. */
static void fail(h5 *f, const char *object, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void fail(h5 *f, const char *object, const char *fmt, ...)
{
    if (f->failed)
        return;
    char why[MQ_ERRMSG_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    f->failed = 1;
    mq_error_set(f->err, MQ_ERR_INVALID, "%s: %s%s%s", f->path, object ? object : "",
                 object ? ": " : "", why);
}

/* ---- writing ------------------------------------------------------------- */

/* A fixed-length string type of len bytes (at least 1). */
static hid_t string_type(size_t len)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, len > 0 ? len : 1);
    H5Tset_strpad(t, H5T_STR_NULLTERM);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

/* Write the dataset name (rank 1 or 2, dims) of type from data, chunked
 * by rows with a checksum. */
static void write_data(h5 *f, hid_t loc, const char *name, int rank, const hsize_t *dims,
                       hid_t type, const void *data)
{
    if (f->failed)
        return;
    int empty = dims[0] == 0 || (rank > 1 && dims[1] == 0);
    hsize_t chunk[2] = { dims[0], rank > 1 ? dims[1] : 1 };
    size_t row = H5Tget_size(type) * (size_t)chunk[1];
    if (!empty && chunk[0] * row > CHUNK_BYTES)
        chunk[0] = CHUNK_BYTES / row > 0 ? CHUNK_BYTES / row : 1;
    hid_t space = H5Screate_simple(rank, dims, NULL);
    hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    if (!empty) { /* an empty one has no chunk to checksum */
        H5Pset_chunk(plist, rank, chunk);
        H5Pset_fletcher32(plist);
    }
    hid_t set = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    if (set < 0 || (!empty && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
        fail(f, name, "could not be written (is the disk full?)");
    if (!empty)
        add_digest(f, loc, name, data, H5Tget_size(type) * (size_t)dims[0] *
                                      (size_t)(rank > 1 ? dims[1] : 1));
    if (set >= 0)
        H5Dclose(set);
    H5Pclose(plist);
    H5Sclose(space);
}

/* A rows x cols matrix, and a vector of n values. */
static void write_matrix(h5 *f, hid_t loc, const char *name, hsize_t rows, hsize_t cols,
                         const double *v)
{
    hsize_t dims[2] = { rows, cols };
    write_data(f, loc, name, 2, dims, H5T_NATIVE_DOUBLE, v);
}

static void write_vector(h5 *f, hid_t loc, const char *name, hsize_t n, const double *v)
{
    write_data(f, loc, name, 1, &n, H5T_NATIVE_DOUBLE, v);
}

/* Write n strings as a dataset of fixed-length strings. */
static void write_strings(h5 *f, hid_t loc, const char *name, int n,
                          const char *(*at)(const void *, int), const void *ctx)
{
    if (f->failed)
        return;
    size_t len = 1;
    for (int i = 0; i < n; i++)
        if (strlen(at(ctx, i)) + 1 > len)
            len = strlen(at(ctx, i)) + 1;
    char *buf = calloc((size_t)(n > 0 ? n : 1), len);
    if (!buf) {
        fail(f, name, "out of memory");
        return;
    }
    for (int i = 0; i < n; i++)
        memcpy(buf + (size_t)i * len, at(ctx, i), strlen(at(ctx, i)));
    hid_t type = string_type(len);
    hsize_t dims[1] = { (hsize_t)n };
    write_data(f, loc, name, 1, dims, type, buf);
    H5Tclose(type);
    free(buf);
}

/* Write the attribute name of loc: *v of type (a native number, or a
 * string type). */
static void write_attr(h5 *f, hid_t loc, const char *name, hid_t type, const void *v)
{
    if (f->failed)
        return;
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0 || H5Awrite(a, type, v) < 0)
        fail(f, name, "the attribute could not be written");
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(space);
}

static void write_attr_string(h5 *f, hid_t loc, const char *name, const char *v)
{
    hid_t type = string_type(strlen(v) + 1);
    write_attr(f, loc, name, type, v);
    H5Tclose(type);
}

static hid_t make_group(h5 *f, const char *name)
{
    if (f->failed)
        return -1;
    hid_t g = H5Gcreate2(f->file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0)
        fail(f, name, "the group could not be made");
    return g;
}

static void close_group(hid_t g)
{
    if (g >= 0)
        H5Gclose(g);
}

/* The string accessors write_strings takes. */
static const char *input_name(const void *sp, int k)
{
    return mq_space_name(sp, k);
}

static const char *input_kind(const void *sp, int k)
{
    return mq_dist_kind_name(mq_space_dist(sp, k)->kind);
}

static const char *series_name(const void *s, int j)
{
    return mq_study_series_name(s, j);
}

static const char *scalar_name(const void *s, int j)
{
    return mq_study_scalar_name(s, j);
}

static const char *series_unit(const void *s, int j)
{
    return mq_study_unit(s, mq_study_series_name(s, j));
}

static const char *scalar_unit(const void *s, int j)
{
    return mq_study_unit(s, mq_study_scalar_name(s, j));
}

static const char *reason(const void *s, int i)
{
    return mq_study_state(s, i) < 0 ? mq_study_reason(s, i) : "";
}

static void write_design(h5 *f, const mq_study *s)
{
    int n = mq_study_samples(s), d = mq_study_dim(s);
    double *xi = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1) * (size_t)(d > 0 ? d : 1));
    if (!xi) {
        fail(f, "/design", "out of memory");
        return;
    }
    int kept = n == 0 || mq_study_point(s, 0); /* a study of moments may keep none */
    for (int i = 0; kept && i < n; i++)
        memcpy(xi + (size_t)i * (size_t)d, mq_study_point(s, i), sizeof(double) * (size_t)d);
    hid_t g = make_group(f, "/design");
    write_attr_string(f, g, "name", mq_study_design_name(s));
    write_matrix(f, g, "points", kept ? (hsize_t)n : 0, (hsize_t)d, xi);
    if (!kept)
        write_attr(f, g, "samples", H5T_NATIVE_INT, &n);
    if (mq_study_weights(s))
        write_vector(f, g, "weights", (hsize_t)n, mq_study_weights(s));
    close_group(g);
    free(xi);
}

static void write_inputs(h5 *f, const mq_space *sp)
{
    int d = mq_space_dim(sp);
    double *params = malloc(sizeof(double) * 4 * (size_t)(d > 0 ? d : 1));
    if (!params) {
        fail(f, "/inputs", "out of memory");
        return;
    }
    hid_t g = make_group(f, "/inputs");
    write_strings(f, g, "names", d, input_name, sp);
    write_strings(f, g, "kinds", d, input_kind, sp);
    for (int k = 0; k < d; k++) {
        const mq_dist *dist = mq_space_dist(sp, k);
        double p[4] = { dist->p1, dist->p2, dist->p3, dist->p4 };
        memcpy(params + 4 * k, p, sizeof p);
        const double *table;
        int m = mq_dist_table(dist, &table);
        if (m > 0) {
            char name[32];
            snprintf(name, sizeof name, "table%d", k + 1);
            write_vector(f, g, name, (hsize_t)m, table);
        }
    }
    write_matrix(f, g, "parameters", (hsize_t)d, 4, params);
    if (mq_space_correlation(sp))
        write_matrix(f, g, "correlation", (hsize_t)d, (hsize_t)d, mq_space_correlation(sp));
    close_group(g);
    free(params);
}

/* The columns of /outputs/moments, one row per output. */
enum { MOMENT_COLUMNS = 7 };

static void write_outputs(h5 *f, const mq_study *s)
{
    int n = mq_study_samples(s), nout = mq_study_outputs(s), nt = mq_study_times(s);
    int rows = mq_study_keeps_samples(s) ? n : MOMENT_COLUMNS; /* of Y: values, or moments */
    double *Y = malloc(sizeof(double) * (size_t)(rows > 0 ? rows : 1) *
                       (size_t)(nout > 0 ? nout : 1));
    double *times = malloc(sizeof(double) * (size_t)(nt > 0 ? nt : 1));
    signed char *state = malloc((size_t)(n > 0 ? n : 1));
    if (!Y || !times || !state) {
        fail(f, "/outputs", "out of memory");
    } else {
        for (int i = 0; i < n; i++) {
            state[i] = (signed char)mq_study_state(s, i);
            for (int o = 0; rows == n && o < nout; o++)
                Y[(size_t)i * (size_t)nout + (size_t)o] = state[i] == 1 ? mq_study_value(s, i, o)
                                                                        : NAN;
        }
        for (int o = 0; rows != n && o < nout; o++) {
            mq_moments m;
            mq_study_moments(s, o, &m);
            double row[MOMENT_COLUMNS] = { m.n, m.mean, m.m2, m.m3, m.m4, m.min, m.max };
            memcpy(Y + (size_t)o * MOMENT_COLUMNS, row, sizeof row);
        }
        for (int k = 0; k < nt; k++)
            times[k] = mq_study_time(s, k);
        hid_t g = make_group(f, "/outputs");
        write_vector(f, g, "times", (hsize_t)nt, times);
        write_strings(f, g, "series", mq_study_series(s), series_name, s);
        write_strings(f, g, "series_units", mq_study_series(s), series_unit, s);
        write_strings(f, g, "scalars", mq_study_scalars(s), scalar_name, s);
        write_strings(f, g, "scalar_units", mq_study_scalars(s), scalar_unit, s);
        if (rows == n)
            write_matrix(f, g, "values", (hsize_t)n, (hsize_t)nout, Y);
        else
            write_matrix(f, g, "moments", (hsize_t)nout, MOMENT_COLUMNS, Y);
        hsize_t dims[1] = { (hsize_t)n };
        write_data(f, g, "state", 1, dims, H5T_NATIVE_SCHAR, state);
        write_strings(f, g, "reasons", n, reason, s);
        close_group(g);
    }
    free(Y);
    free(times);
    free(state);
}

/* The terms and coefficients of every output's expansion, concatenated:
 * offsets[o] .. offsets[o + 1] - 1 are output o's. */
static void write_expansion(h5 *f, hid_t g, const mq_surrogate *sur, int nout, int d)
{
    const int *deg;
    const double *c;
    long total = 0;
    for (int o = 0; o < nout; o++)
        total += mq_surrogate_expansion(sur, o, &deg, &c);
    double *offsets = malloc(sizeof(double) * (size_t)(nout + 1));
    double *degrees = malloc(sizeof(double) * (size_t)(total > 0 ? total : 1) *
                             (size_t)(d > 0 ? d : 1));
    double *coef = malloc(sizeof(double) * (size_t)(total > 0 ? total : 1));
    if (!offsets || !degrees || !coef) {
        fail(f, "/surrogate/expansion", "out of memory");
    } else {
        long at = 0;
        for (int o = 0; o < nout; o++) {
            offsets[o] = (double)at;
            int P = mq_surrogate_expansion(sur, o, &deg, &c);
            for (int j = 0; j < P; j++, at++) {
                coef[at] = c[j];
                for (int i = 0; i < d; i++)
                    degrees[at * d + i] = deg[(size_t)j * (size_t)d + (size_t)i];
            }
        }
        offsets[nout] = (double)at;
        hid_t e = H5Gcreate2(g, "expansion", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        if (e < 0)
            fail(f, "/surrogate/expansion", "the group could not be made");
        write_vector(f, e, "offsets", (hsize_t)nout + 1, offsets);
        write_matrix(f, e, "degrees", (hsize_t)total, (hsize_t)d, degrees);
        write_vector(f, e, "coefficients", (hsize_t)total, coef);
        close_group(e);
    }
    free(offsets);
    free(degrees);
    free(coef);
}

/* Make the group name holding a method: its name (attribute method) and
 * its options' values (datasets options/<option>); returns the group. */
static hid_t write_method(h5 *f, const char *name, const mq_component *method,
                          const mq_params *opts)
{
    const mq_schema *schema = mq_params_schema(opts);
    hid_t g = make_group(f, name);
    write_attr_string(f, g, "method", method->name);
    hid_t o = f->failed ? -1 : H5Gcreate2(g, "options", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (!f->failed && o < 0)
        fail(f, name, "its options' group could not be made");
    int digesting = f->digesting;
    f->digesting = 0; /* options are checked by their schema, which may grow */
    for (int i = 0; i < schema->nparams; i++) {
        mq_value v = mq_params_get(opts, i);
        write_vector(f, o, schema->params[i].name, (hsize_t)v.n, v.v);
    }
    f->digesting = digesting;
    close_group(o);
    return g;
}

static void write_surrogate(h5 *f, const mq_surrogate *sur, const mq_study *s)
{
    hid_t g = write_method(f, "/surrogate", mq_surrogate_method(sur), mq_surrogate_options(sur));
    write_attr(f, g, "condition", H5T_NATIVE_DOUBLE, &mq_surrogate_report(sur)->condition);
    write_attr_string(f, g, "warning", mq_surrogate_report(sur)->warning);
    size_t len = 0;
    mq_error inner;
    if (!f->failed && mq_surrogate_save(sur, NULL, 0, &len, &inner) == MQ_OK) {
        unsigned char *bytes = malloc(len > 0 ? len : 1);
        if (!bytes || mq_surrogate_save(sur, bytes, len, &len, &inner) != MQ_OK)
            fail(f, "/surrogate/state", "%s", bytes ? inner.msg : "out of memory");
        hsize_t dims[1] = { (hsize_t)len };
        write_data(f, g, "state", 1, dims, H5T_NATIVE_UCHAR, bytes);
        free(bytes);
    }
    const int *deg;
    const double *c;
    if (mq_study_outputs(s) > 0 && mq_surrogate_expansion(sur, 0, &deg, &c) >= 0) {
        f->digesting = 0; /* for other programs: the loader does not read it */
        write_expansion(f, g, sur, mq_study_outputs(s), mq_study_dim(s));
        f->digesting = 1;
    }
    close_group(g);
}

/* Sync the file at path to disk (HDF5 closes it without). */
static int sync_path(const char *path)
{
    int fd = open(path, O_RDONLY);
    int rc = fd >= 0 && fsync(fd) == 0 ? 0 : -1;
    if (fd >= 0)
        close(fd);
    return rc;
}

mq_errcode mq_result_save(const mq_result *r, const char *path, const mq_study_info *info,
                          mq_error *err)
{
    const char *description = info && info->description ? info->description : "";
    if (mq_cluster_rank() > 0) /* rank 0 of an MPI job writes the job's files */
        return MQ_OK;
    mq_atomic_file out;
    if (mq_atomic_open(&out, path, err) != MQ_OK)
        return err->code;
    if (!out.temp) {
        mq_atomic_abort(&out);
        return mq_error_set(err, MQ_ERR_INVALID, "%s: expected a regular file for a study, got "
                            "a device or a pipe", path);
    }
    if (mq_atomic_close(&out, err) != MQ_OK)
        return err->code;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* errors come back as messages, not on stderr */
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST); /* checksummed metadata */
    h5 f = { H5Fcreate(out.temp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl), path, err, 0, 0, 1 };
    H5Pclose(fapl);
    if (f.file < 0)
        fail(&f, NULL, "could not be created");
    const mq_study *s = mq_result_study(r);
    const mq_surrogate *sur = mq_result_surrogate(r);
    unsigned major, minor, release;
    H5get_libversion(&major, &minor, &release);
    char abi[32], hdf5[32], created[32];
    snprintf(abi, sizeof abi, "%d.%d", MQ_ABI_MAJOR, MQ_ABI_MINOR);
    snprintf(hdf5, sizeof hdf5, "%u.%u.%u", major, minor, release);
    time_t now = time(NULL);
    struct tm utc;
    strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", gmtime_r(&now, &utc));
    hid_t root = f.file;
    write_attr_string(&f, root, "format", FORMAT_NAME);
    int version = mq_study_keeps_samples(s) ? 1 : 2; /* 2: moments in place of values */
    write_attr(&f, root, "format_version", H5T_NATIVE_INT, &version);
    write_attr_string(&f, root, "mavuq_version", MQ_VERSION_STRING);
    write_attr_string(&f, root, "abi", abi);
    write_attr_string(&f, root, "hdf5_version", hdf5);
    write_attr_string(&f, root, "created", created);
    write_attr_string(&f, root, "kind", sur ? "surrogate" : "montecarlo");
    write_attr_string(&f, root, "description", description);
    if (info && info->fingerprint)
        write_attr_string(&f, root, "fingerprint", info->fingerprint);
    if (info && info->shards > 0) {
        write_attr(&f, root, "shard", H5T_NATIVE_INT, &info->shard);
        write_attr(&f, root, "shards", H5T_NATIVE_INT, &info->shards);
    }
    write_design(&f, s);
    write_inputs(&f, mq_study_space(s));
    write_outputs(&f, s);
    if (sur)
        write_surrogate(&f, sur, s);
    if (info && info->fit)
        close_group(write_method(&f, "/fit", info->fit, info->fit_options));
    char digest[24];
    snprintf(digest, sizeof digest, "%016llx", (unsigned long long)f.digest);
    write_attr_string(&f, root, "digest", digest);
    if (f.file >= 0 && H5Fclose(f.file) < 0)
        fail(&f, NULL, "could not be closed (is the disk full?)");
    if (!f.failed && sync_path(out.temp) != 0)
        fail(&f, NULL, "could not be synced to disk");
    if (f.failed) {
        mq_atomic_abort(&out);
        return err->code;
    }
    return mq_atomic_commit(&out, err);
}

/* ---- reading -------------------------------------------------------------- */

/* The dims of dataset name under loc (rank 1 or 2) into dims; -1 when
 * missing (an error unless optional). */
static int data_dims(h5 *f, hid_t loc, const char *name, int optional, hsize_t dims[2])
{
    dims[0] = dims[1] = 0;
    if (f->failed)
        return -1;
    if (H5Lexists(loc, name, H5P_DEFAULT) <= 0) {
        if (!optional)
            fail(f, name, "missing: expected a dataset");
        return -1;
    }
    hid_t set = H5Dopen2(loc, name, H5P_DEFAULT);
    hid_t space = set >= 0 ? H5Dget_space(set) : -1;
    int rank = space >= 0 ? H5Sget_simple_extent_ndims(space) : -1;
    if (rank >= 1 && rank <= 2)
        H5Sget_simple_extent_dims(space, dims, NULL);
    if (space >= 0)
        H5Sclose(space);
    if (set >= 0)
        H5Dclose(set);
    if (rank < 1 || rank > 2) {
        fail(f, name, "expected a dataset of rank 1 or 2");
        return -1;
    }
    return rank;
}

/* Read dataset name, a matrix of rows x cols or (cols VECTOR) a vector
 * of rows values, of type into out. */
static void read_data(h5 *f, hid_t loc, const char *name, hsize_t rows, hsize_t cols,
                      hid_t type, void *out)
{
    hsize_t dims[2];
    int rank = data_dims(f, loc, name, 0, dims), want = cols == VECTOR ? 1 : 2;
    if (rank < 0)
        return;
    if (rank != want || dims[0] != rows || (want == 2 && dims[1] != cols)) {
        char expected[64], got[64];
        snprintf(expected, sizeof expected, want == 2 ? "%llu x %llu values" : "%llu values",
                 (unsigned long long)rows, (unsigned long long)cols);
        snprintf(got, sizeof got, rank == 2 ? "%llu x %llu" : "%llu",
                 (unsigned long long)dims[0], (unsigned long long)dims[1]);
        fail(f, name, "expected %s, got %s", expected, got);
        return;
    }
    if (rows == 0 || (want == 2 && cols == 0))
        return;
    hid_t set = H5Dopen2(loc, name, H5P_DEFAULT);
    if (set < 0 || H5Dread(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
        fail(f, name, "could not be read: the file is damaged (a checksum does not match)");
    else
        add_digest(f, loc, name, out, H5Tget_size(type) * (size_t)rows * (size_t)(want == 2 ? cols : 1));
    if (set >= 0)
        H5Dclose(set);
}

/* n strings of dataset name, in one malloc'd block of n pointers followed
 * by their text; NULL on failure. */
static char **read_strings(h5 *f, hid_t loc, const char *name, int n)
{
    hsize_t dims[2];
    if (data_dims(f, loc, name, 0, dims) != 1 || dims[0] != (hsize_t)n) {
        fail(f, name, "expected %d strings, got %llu", n, (unsigned long long)dims[0]);
        return NULL;
    }
    hid_t set = H5Dopen2(loc, name, H5P_DEFAULT), ftype = H5Dget_type(set);
    size_t len = H5Tget_class(ftype) == H5T_STRING && !H5Tis_variable_str(ftype)
                     ? H5Tget_size(ftype) : 0;
    int huge = (double)n * (double)(len + 1) > (double)(1 << 30);
    char **list = len && !huge
                      ? malloc(sizeof(char *) * (size_t)(n + 1) + (size_t)n * (len + 1) + 1)
                      : NULL;
    if (!len)
        fail(f, name, "expected fixed-length strings");
    else if (huge)
        fail(f, name, "expected at most 1 GiB of strings, got %d of %zu bytes", n, len);
    else if (!list)
        fail(f, name, "out of memory");
    if (list) {
        char *text = (char *)(list + n + 1), *raw = malloc((size_t)(n > 0 ? n : 1) * len);
        hid_t mtype = string_type(len);
        if (!raw || (n > 0 && H5Dread(set, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw) < 0))
            fail(f, name, "could not be read: the file is damaged (a checksum does not match)");
        else if (n > 0)
            add_digest(f, loc, name, raw, (size_t)n * len);
        for (int i = 0; raw && !f->failed && i < n; i++) {
            list[i] = text + (size_t)i * (len + 1);
            memcpy(list[i], raw + (size_t)i * len, len);
            list[i][len] = '\0';
        }
        H5Tclose(mtype);
        free(raw);
    }
    H5Tclose(ftype);
    H5Dclose(set);
    if (f->failed) {
        free(list);
        return NULL;
    }
    return list;
}

/* The string attribute name of loc into a malloc'd string (NULL when
 * missing: an error unless optional). */
static char *read_attr_string(h5 *f, hid_t loc, const char *name, int optional)
{
    if (f->failed)
        return NULL;
    if (H5Aexists(loc, name) <= 0) {
        if (!optional)
            fail(f, name, "missing: expected an attribute");
        return NULL;
    }
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), ftype = H5Aget_type(a);
    size_t len = H5Tget_class(ftype) == H5T_STRING && !H5Tis_variable_str(ftype)
                     ? H5Tget_size(ftype) : 0;
    char *v = len ? calloc(len + 1, 1) : NULL;
    hid_t mtype = string_type(len);
    if (!v || H5Aread(a, mtype, v) < 0) {
        fail(f, name, "expected a string attribute");
        free(v);
        v = NULL;
    }
    H5Tclose(mtype);
    H5Tclose(ftype);
    H5Aclose(a);
    return v;
}

/* The number attribute name of loc, read as type into v. */
static void read_attr(h5 *f, hid_t loc, const char *name, hid_t type, void *v)
{
    if (f->failed)
        return;
    hid_t a = H5Aexists(loc, name) > 0 ? H5Aopen(loc, name, H5P_DEFAULT) : -1;
    if (a < 0 || H5Aread(a, type, v) < 0)
        fail(f, name, "expected a number attribute");
    if (a >= 0)
        H5Aclose(a);
}

static hid_t open_group(h5 *f, const char *name, int optional)
{
    if (f->failed)
        return -1;
    if (H5Lexists(f->file, name, H5P_DEFAULT) <= 0) {
        if (!optional)
            fail(f, name, "missing: expected a group");
        return -1;
    }
    hid_t g = H5Gopen2(f->file, name, H5P_DEFAULT);
    if (g < 0)
        fail(f, name, "expected a group");
    return g;
}

/* What a study file holds, read before the study is made of it. */
typedef struct {
    int n, d, nt, ns, nm, nout;
    char *design_name;
    double *xi, *w, *params, *R, *times, *Y; /* Y: the values, or the moments (moments) */
    int moments, pointless; /* pointless: a study of moments that keeps no points */
    signed char *state;
    char **names, **kinds, **series, **series_units, **scalars, **scalar_units, **reasons;
    mq_dist *dists;
} contents;

static void free_contents(contents *c)
{
    for (int k = 0; c->dists && k < c->d; k++)
        mq_dist_release(&c->dists[k]);
    void *blocks[] = { c->design_name, c->xi, c->w, c->params, c->R, c->times, c->Y, c->state,
                       c->names, c->kinds, c->series, c->series_units, c->scalars,
                       c->scalar_units, c->reasons, c->dists };
    for (size_t i = 0; i < sizeof blocks / sizeof *blocks; i++)
        free(blocks[i]);
}

/* A malloc'd block of n values of size bytes (room for one at least). */
static void *block(h5 *f, size_t n, size_t size)
{
    void *p = f->failed ? NULL : malloc((n > 0 ? n : 1) * size);
    if (!f->failed && !p)
        fail(f, NULL, "out of memory");
    return p;
}

static void read_design(h5 *f, contents *c)
{
    hid_t g = open_group(f, "/design", 0);
    hsize_t dims[2];
    if (data_dims(f, g, "points", 0, dims) == 2) {
        c->n = (int)dims[0];
        c->d = (int)dims[1];
    } else {
        fail(f, "/design/points", "expected samples x inputs values");
    }
    if (!f->failed && (dims[0] > 100000000 || dims[1] > 100000))
        fail(f, "/design/points", "expected at most 10^8 samples of 10^5 inputs, got %llu x %llu",
             (unsigned long long)dims[0], (unsigned long long)dims[1]);
    c->design_name = read_attr_string(f, g, "name", 0);
    if (!f->failed && c->n == 0 && H5Aexists(g, "samples") > 0) { /* moments without points */
        read_attr(f, g, "samples", H5T_NATIVE_INT, &c->n);
        if (!f->failed && !(c->n >= 1 && c->n <= 100000000))
            fail(f, "/design", "samples: expected 1 to 10^8, got %d", c->n);
        c->pointless = 1;
    }
    if (!c->pointless) {
        c->xi = block(f, (size_t)c->n * (size_t)c->d, sizeof(double));
        read_data(f, g, "points", (hsize_t)c->n, (hsize_t)c->d, H5T_NATIVE_DOUBLE, c->xi);
    }
    if (data_dims(f, g, "weights", 1, dims) >= 0) {
        c->w = block(f, (size_t)c->n, sizeof(double));
        read_data(f, g, "weights", (hsize_t)c->n, VECTOR, H5T_NATIVE_DOUBLE, c->w);
    }
    for (size_t i = 0; !f->failed && c->xi && i < (size_t)c->n * (size_t)c->d; i++)
        if (!isfinite(c->xi[i]))
            fail(f, "/design/points", "expected finite germ values, got one at sample %zu",
                 i / (size_t)c->d + 1);
    close_group(g);
}

static void read_inputs(h5 *f, contents *c)
{
    hid_t g = open_group(f, "/inputs", 0);
    int d = c->d;
    c->names = read_strings(f, g, "names", d);
    c->kinds = read_strings(f, g, "kinds", d);
    c->params = block(f, 4 * (size_t)d, sizeof(double));
    read_data(f, g, "parameters", (hsize_t)d, 4, H5T_NATIVE_DOUBLE, c->params);
    hsize_t dims[2];
    if (data_dims(f, g, "correlation", 1, dims) >= 0) {
        c->R = block(f, (size_t)d * (size_t)d, sizeof(double));
        read_data(f, g, "correlation", (hsize_t)d, (hsize_t)d, H5T_NATIVE_DOUBLE, c->R);
    }
    c->dists = f->failed ? NULL : calloc((size_t)(d > 0 ? d : 1), sizeof(mq_dist));
    if (!f->failed && !c->dists)
        fail(f, "/inputs", "out of memory");
    for (int k = 0; !f->failed && k < d; k++) {
        int kind = mq_dist_kind_lookup(c->kinds[k]);
        char where[64];
        snprintf(where, sizeof where, "/inputs: input %d ('%s')", k + 1, c->names[k]);
        if (kind < 0) {
            fail(f, where, "unknown distribution '%s'", c->kinds[k]);
            break;
        }
        const double *p = c->params + 4 * k;
        mq_dist dist = { (mq_dist_kind)kind, p[0], p[1], p[2], p[3], MQ_GERM_NORMAL };
        mq_error inner;
        mq_errcode rc;
        if (kind == MQ_DIST_EMPIRICAL || kind == MQ_DIST_TABULATED) {
            char name[32];
            snprintf(name, sizeof name, "table%d", k + 1);
            int m = data_dims(f, g, name, 0, dims) == 1 ? (int)dims[0] : 0;
            double *table = block(f, (size_t)m, sizeof(double));
            read_data(f, g, name, (hsize_t)m, VECTOR, H5T_NATIVE_DOUBLE, table);
            rc = f->failed ? MQ_ERR_INVALID
                 : kind == MQ_DIST_EMPIRICAL ? mq_dist_empirical(&dist, table, m, &inner)
                                             : mq_dist_tabulated(&dist, table, m, &inner);
            free(table);
        } else {
            rc = mq_dist_prepare(&dist, &inner);
        }
        if (f->failed)
            break;
        if (rc != MQ_OK) {
            fail(f, where, "%s", inner.msg);
            break;
        }
        c->dists[k] = dist;
    }
    close_group(g);
}

/* Refuse moments that cannot be those of the done samples: a count other
 * than theirs, values that are not finite, min above max, or sums of even
 * powers below 0. */
static void check_moments(h5 *f, const contents *c)
{
    int done = 0;
    for (int i = 0; i < c->n; i++)
        done += c->state[i] == 1;
    for (int o = 0; !f->failed && o < c->nout; o++) {
        const double *m = c->Y + (size_t)o * MOMENT_COLUMNS;
        int finite = 1;
        for (int j = 1; j < MOMENT_COLUMNS; j++)
            finite &= done == 0 || isfinite(m[j]);
        if (m[0] != done || !finite || (done > 0 && !(m[5] <= m[6])) || m[2] < 0 || m[4] < 0)
            fail(f, "/outputs/moments", "output %d: expected the moments of the %d done "
                 "samples (their count, finite values, min <= max, sums of even powers >= 0)",
                 o + 1, done);
    }
}

static void read_outputs(h5 *f, contents *c)
{
    hid_t g = open_group(f, "/outputs", 0);
    hsize_t dims[2];
    /* counts beyond 10^8 are refused below, before any product of them */
    c->nt = data_dims(f, g, "times", 0, dims) == 1 && dims[0] <= 100000000 ? (int)dims[0] : 0;
    c->ns = data_dims(f, g, "series", 0, dims) == 1 && dims[0] <= 100000000 ? (int)dims[0] : 0;
    c->nm = data_dims(f, g, "scalars", 0, dims) == 1 && dims[0] <= 100000000 ? (int)dims[0] : 0;
    double outputs = (double)c->ns * c->nt + c->nm;
    c->moments = !f->failed && H5Lexists(g, "moments", H5P_DEFAULT) > 0;
    int rows = c->moments ? MOMENT_COLUMNS : c->n;
    if (!f->failed && (outputs > 1e9 || (double)rows * outputs * sizeof(double) > 8.0 * (1 << 30)))
        fail(f, "/outputs", "expected at most 8 GiB of outputs, got %d samples of %d series x "
             "%d times and %d scalars", c->n, c->ns, c->nt, c->nm);
    c->nout = f->failed ? 0 : c->ns * c->nt + c->nm;
    c->times = block(f, (size_t)c->nt, sizeof(double));
    read_data(f, g, "times", (hsize_t)c->nt, VECTOR, H5T_NATIVE_DOUBLE, c->times);
    c->series = read_strings(f, g, "series", c->ns);
    c->series_units = read_strings(f, g, "series_units", c->ns);
    c->scalars = read_strings(f, g, "scalars", c->nm);
    c->scalar_units = read_strings(f, g, "scalar_units", c->nm);
    c->Y = block(f, (size_t)rows * (size_t)c->nout, sizeof(double));
    if (c->moments)
        read_data(f, g, "moments", (hsize_t)c->nout, MOMENT_COLUMNS, H5T_NATIVE_DOUBLE, c->Y);
    else
        read_data(f, g, "values", (hsize_t)c->n, (hsize_t)c->nout, H5T_NATIVE_DOUBLE, c->Y);
    c->state = block(f, (size_t)c->n, 1);
    read_data(f, g, "state", (hsize_t)c->n, VECTOR, H5T_NATIVE_SCHAR, c->state);
    c->reasons = read_strings(f, g, "reasons", c->n);
    for (int i = 0; !f->failed && i < c->n; i++) {
        if (c->state[i] < -1 || c->state[i] > 1)
            fail(f, "/outputs/state", "sample %d: expected -1 (failed), 0 (pending) or 1 "
                 "(done), got %d", i + 1, c->state[i]);
        for (int o = 0; !c->moments && c->state[i] == 1 && o < c->nout; o++)
            if (!isfinite(c->Y[(size_t)i * (size_t)c->nout + (size_t)o]))
                fail(f, "/outputs/values", "sample %d, output %d: expected a finite value of a "
                     "done sample", i + 1, o + 1);
    }
    if (c->moments)
        check_moments(f, c);
    else if (c->pointless)
        fail(f, "/design/points", "expected %d points (the samples of a study that keeps "
             "them), got none", c->n);
    for (int k = 0; !f->failed && k < c->nt; k++)
        if (!isfinite(c->times[k]) || (k > 0 && !(c->times[k] > c->times[k - 1])))
            fail(f, "/outputs/times", "expected increasing finite times, got %g at %d",
                 c->times[k], k + 1);
    close_group(g);
}

/* The study of what c holds. */
static mq_study *make_study(h5 *f, const contents *c)
{
    if (f->failed)
        return NULL;
    mq_design design = { c->n, c->d, c->xi, c->w };
    mq_study_shape shape = { c->nt, c->times, c->ns, (const char *const *)c->series,
                             (const char *const *)c->series_units, c->nm,
                             (const char *const *)c->scalars,
                             (const char *const *)c->scalar_units, c->dists,
                             (const char *const *)c->names, c->R };
    mq_error inner;
    mq_study *s = c->moments ? mq_study_new_moments(&design, &shape, &inner)
                             : mq_study_new(&design, &shape, 8.0 * (1 << 30), &inner);
    if (!s) {
        fail(f, NULL, "%s", inner.msg);
        return NULL;
    }
    if (c->moments) {
        mq_moments *m = malloc(sizeof(mq_moments) * (size_t)(c->nout > 0 ? c->nout : 1));
        if (!m) {
            mq_study_free(s);
            fail(f, NULL, "out of memory");
            return NULL;
        }
        for (int o = 0; o < c->nout; o++) {
            const double *v = c->Y + (size_t)o * MOMENT_COLUMNS;
            m[o] = (mq_moments){ v[0], v[1], v[2], v[3], v[4], v[5], v[6] };
        }
        mq_study_set_moments(s, c->n, m);
        free(m);
    }
    for (int i = 0; i < c->n; i++) {
        if (c->state[i] == 1 && c->moments)
            mq_study_row_done(s, i); /* a moments study: the state alone */
        else if (c->state[i] == 1)
            mq_study_set(s, i, c->Y + (size_t)i * (size_t)c->nout);
        else if (c->state[i] < 0)
            mq_study_fail(s, i, c->reasons[i]);
    }
    mq_study_set_design_name(s, c->design_name);
    return s;
}

/* The surrogate saved under /surrogate for study s, found in reg. */
/* The method of group g (named name), found in reg, and its options into
 * *opts (made); NULL on failure. */
static const mq_component *read_method(h5 *f, hid_t g, const char *name,
                                       const mq_registry *reg, mq_params **opts)
{
    *opts = NULL;
    char *method_name = read_attr_string(f, g, "method", 0);
    if (!method_name)
        return NULL;
    mq_error inner;
    const mq_component *method = reg ? mq_registry_find(reg, MQ_KIND_SURROGATE, method_name,
                                                        &inner) : NULL;
    if (!method)
        fail(f, name, "%s (load the plugin that brings it first)",
             reg ? inner.msg : "no registry of surrogate methods");
    free(method_name);
    *opts = f->failed ? NULL : mq_params_new(&method->schema);
    hid_t o = f->failed ? -1 : H5Gopen2(g, "options", H5P_DEFAULT);
    if (!f->failed && o < 0)
        fail(f, name, "missing: the group options");
    int digesting = f->digesting;
    f->digesting = 0; /* as written */
    for (int i = 0; *opts && !f->failed && i < method->schema.nparams; i++) {
        const mq_param *ps = &method->schema.params[i];
        hsize_t dims[2];
        if (data_dims(f, o, ps->name, 1, dims) != 1) /* an option added since: its default */
            continue;
        double v[64];
        if (dims[0] > 64) {
            fail(f, ps->name, "expected at most 64 values, got %llu", (unsigned long long)dims[0]);
            break;
        }
        read_data(f, o, ps->name, dims[0], VECTOR, H5T_NATIVE_DOUBLE, v);
        if (!f->failed && mq_params_set(*opts, i, v, (int)dims[0], &inner) != MQ_OK)
            fail(f, name, "options: %s", inner.msg);
    }
    f->digesting = digesting;
    close_group(o);
    if (f->failed) {
        mq_params_free(*opts);
        *opts = NULL;
        return NULL;
    }
    return method;
}

static mq_surrogate *read_surrogate(h5 *f, hid_t g, mq_study *s, const mq_registry *reg)
{
    mq_params *opts;
    const mq_component *method = read_method(f, g, "/surrogate", reg, &opts);
    if (!method)
        return NULL;
    mq_error inner;
    mq_fit_report report = { sizeof report, NAN, "" };
    read_attr(f, g, "condition", H5T_NATIVE_DOUBLE, &report.condition);
    char *warning = read_attr_string(f, g, "warning", 0);
    if (warning)
        snprintf(report.warning, sizeof report.warning, "%s", warning);
    free(warning);
    mq_surrogate *sur = NULL;
    hsize_t dims[2];
    if (!f->failed && data_dims(f, g, "state", 1, dims) == 1) {
        unsigned char *bytes = block(f, (size_t)dims[0], 1);
        read_data(f, g, "state", dims[0], VECTOR, H5T_NATIVE_UCHAR, bytes);
        sur = f->failed ? NULL
                        : mq_surrogate_load(method, opts, s, bytes, (size_t)dims[0], &report,
                                            &inner);
        free(bytes);
    } else if (!f->failed) {
        sur = mq_surrogate_fit(method, opts, s, &inner); /* no save op: refitted */
    }
    if (!f->failed && !sur)
        fail(f, "/surrogate", "%s", inner.msg);
    mq_params_free(opts);
    return sur;
}

/* What the file of f says besides its result into info. */
static void read_info(h5 *f, const mq_registry *reg, mq_study_info *info)
{
    info->description = read_attr_string(f, f->file, "description", 1);
    info->fingerprint = read_attr_string(f, f->file, "fingerprint", 1);
    if (!f->failed && H5Aexists(f->file, "shards") > 0) {
        read_attr(f, f->file, "shard", H5T_NATIVE_INT, &info->shard);
        read_attr(f, f->file, "shards", H5T_NATIVE_INT, &info->shards);
        if (!f->failed && !(info->shards >= 1 && info->shard >= 1 && info->shard <= info->shards))
            fail(f, "shard", "expected shard i of n, 1 <= i <= n, got %d of %d", info->shard,
                 info->shards);
    }
    hid_t g = open_group(f, "/fit", 1);
    mq_params *opts = NULL;
    if (g >= 0)
        info->fit = read_method(f, g, "/fit", reg, &opts);
    info->fit_options = opts;
    close_group(g);
}

void mq_study_info_free(mq_study_info *info)
{
    free((char *)info->description);
    free((char *)info->fingerprint);
    mq_params_free((mq_params *)info->fit_options);
    memset(info, 0, sizeof *info);
}

mq_result *mq_result_load(const char *path, const mq_registry *reg, mq_study_info *info,
                          mq_error *err)
{
    mq_study_info got;
    memset(&got, 0, sizeof got);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    h5 f = { -1, path, err, 0, 0, 1 };
    if (access(path, R_OK) != 0)
        fail(&f, NULL, "cannot be read: %s", strerror(errno));
    else if (H5Fis_hdf5(path) <= 0)
        fail(&f, NULL, "expected a study file (HDF5), got a file that is not one or is "
                       "damaged");
    else if ((f.file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT)) < 0)
        fail(&f, NULL, "could not be opened: the file is damaged");
    char *format = read_attr_string(&f, f.file, "format", 1);
    if (!f.failed && (!format || strcmp(format, FORMAT_NAME) != 0))
        fail(&f, NULL, "expected a mavuq study file, got an HDF5 file without the attribute "
                       "format = '" FORMAT_NAME "'");
    free(format);
    int version = 0;
    read_attr(&f, f.file, "format_version", H5T_NATIVE_INT, &version);
    if (!f.failed && (version < 1 || version > MQ_STUDY_FORMAT))
        fail(&f, NULL, "format version %d: this mavuq (%s) reads versions 1 to %d; %s", version,
             MQ_VERSION_STRING, MQ_STUDY_FORMAT,
             version > MQ_STUDY_FORMAT ? "the file was written by a newer one" : "not a version");
    contents c;
    memset(&c, 0, sizeof c);
    read_design(&f, &c);
    read_inputs(&f, &c);
    read_outputs(&f, &c);
    mq_study *s = make_study(&f, &c);
    free_contents(&c);
    hid_t g = open_group(&f, "/surrogate", 1);
    mq_surrogate *sur = g >= 0 ? read_surrogate(&f, g, s, reg) : NULL;
    close_group(g);
    mq_error inner;
    mq_result *r = f.failed ? NULL : mq_result_new(s, sur, &inner);
    if (!f.failed && !r)
        fail(&f, NULL, "%s", inner.msg);
    if (!r)
        mq_surrogate_free(sur);
    mq_study_free(s); /* the result holds it */
    read_info(&f, reg, &got);
    char *digest = read_attr_string(&f, f.file, "digest", 0), computed[24];
    snprintf(computed, sizeof computed, "%016llx", (unsigned long long)f.digest);
    if (digest && strcmp(digest, computed) != 0)
        fail(&f, NULL, "the file is damaged: its contents do not match their digest");
    free(digest);
    if (f.file >= 0)
        H5Fclose(f.file);
    if (f.failed || !info)
        mq_study_info_free(&got);
    if (f.failed) {
        mq_result_free(r);
        return NULL;
    }
    if (info)
        *info = got;
    return r;
}
