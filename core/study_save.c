/*
 * study_save.c - a result written into a study file (study_file.h), every
 * query of it loaded back then giving the same numbers.
 *
 * A file is built in memory (HDF5's core driver) and its image written
 * whole through an atomic file (atomic_file.c), beside the target and
 * renamed over it: a full disk or a file-size limit is an error of that
 * one write, with the old file intact, and HDF5 never holds a file it
 * could not close.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "h5_checked.h"
#include "mavuq/engine.h"
#include "study_file.h"
#include "schema.h"
#include "study_row.h"

/* A rows x cols matrix, and a vector of n values. */
static void write_matrix(h5c *f, hid_t loc, const char *name, hsize_t rows, hsize_t cols,
                         const double *v)
{
    hsize_t dims[2] = { rows, cols };
    h5c_write_data(f, loc, name, 2, dims, H5T_NATIVE_DOUBLE, v);
}

static void write_vector(h5c *f, hid_t loc, const char *name, hsize_t n, const double *v)
{
    h5c_write_data(f, loc, name, 1, &n, H5T_NATIVE_DOUBLE, v);
}

/* The string accessors h5c_write_strings takes. */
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

static const char *state_name(const void *s, int i)
{
    return study_state_name(mq_study_state(s, i));
}

static const char *text(const void *v, int i)
{
    (void)i;
    return v;
}

static void write_design(h5c *f, const mq_study *s)
{
    int n = mq_study_samples(s), d = mq_study_dim(s);
    double *xi = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1) * (size_t)(d > 0 ? d : 1));
    if (!xi) {
        h5c_fail(f, "/design", "out of memory");
        return;
    }
    int kept = n == 0 || mq_study_point(s, 0); /* a study of moments may keep none */
    for (int i = 0; kept && i < n; i++)
        memcpy(xi + (size_t)i * (size_t)d, mq_study_point(s, i), sizeof(double) * (size_t)d);
    const char *name = mq_study_design_name(s);
    if (!name[0] && mq_study_weights(s))
        h5c_fail(f, "/design", "a weighted design needs its name to be saved (tensor or "
                 "smolyak: mq_study_set_design_name), got none");
    hid_t g = h5c_make_group(f, f->file, "/design");
    h5c_write_attr_string(f, g, "name", name[0] ? name : "data"); /* unnamed: the caller's points */
    write_matrix(f, g, "points", kept ? (hsize_t)n : 0, (hsize_t)d, xi);
    if (!kept)
        h5c_write_attr(f, g, "samples", H5T_NATIVE_INT, &n);
    if (mq_study_weights(s))
        write_vector(f, g, "weights", (hsize_t)n, mq_study_weights(s));
    const mq_provenance *p = mq_study_provenance(s);
    if (p->runs)
        h5c_write_attr(f, g, "stream_seed", H5T_NATIVE_UINT64, &p->seed);
    if (p->made) {
        h5c_write_attr(f, g, "seed", H5T_NATIVE_UINT64, &p->design_seed);
        h5c_write_attr(f, g, "scramble", H5T_NATIVE_INT, &p->scramble);
    }
    h5c_close_group(g);
    free(xi);
}

static void write_inputs(h5c *f, const mq_space *sp)
{
    int d = mq_space_dim(sp);
    double *params = malloc(sizeof(double) * 4 * (size_t)(d > 0 ? d : 1));
    if (!params) {
        h5c_fail(f, "/inputs", "out of memory");
        return;
    }
    hid_t g = h5c_make_group(f, f->file, "/inputs");
    h5c_write_strings(f, g, "names", d, input_name, sp);
    h5c_write_strings(f, g, "kinds", d, input_kind, sp);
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
    h5c_close_group(g);
    free(params);
}

/* v to the nearest number of `bits` bits of mantissa (1 to 51), ties away
 * from zero, by adding half the last kept bit's weight and clearing the
 * bits below it (a carry moves into the exponent); an infinity or NaN as
 * it is, and a value that would round to infinity cut instead. */
static double keep_bits(double v, int bits)
{
    const uint64_t exponent = UINT64_C(0x7ff0000000000000);
    uint64_t u, drop = (uint64_t)(52 - bits), low = (UINT64_C(1) << drop) - 1;
    memcpy(&u, &v, sizeof u);
    if ((u & exponent) == exponent)
        return v;
    uint64_t r = (u + (UINT64_C(1) << (drop - 1))) & ~low;
    if ((r & exponent) == exponent)
        r = u & ~low;
    memcpy(&v, &r, sizeof v);
    return v;
}

/* The values or moments of s (rows of them, nout each) as /outputs keeps
 * them: the study's own rows when every sample is done and they are kept
 * whole, else a copy in *copy (NaN where a sample is not done, each value
 * kept to `precision` bits when that is 1 to 51); NULL when out of
 * memory. */
static const double *output_rows(const mq_study *s, int rows, int precision, double **copy)
{
    int n = mq_study_samples(s), nout = mq_study_outputs(s);
    int whole = precision == 0 || precision == 52 || rows != n;
    *copy = NULL;
    if (rows == n && mq_study_done(s) == n && n > 0 && nout > 0 && whole)
        return mq_study_rows(s);
    double *Y = malloc(sizeof(double) * (size_t)(rows > 0 ? rows : 1) *
                       (size_t)(nout > 0 ? nout : 1));
    if (!Y)
        return NULL;
    for (int i = 0; rows == n && i < n; i++)
        for (int o = 0; o < nout; o++) {
            double y = mq_study_state(s, i) == 1 ? mq_study_value(s, i, o) : NAN;
            Y[(size_t)i * (size_t)nout + (size_t)o] = whole ? y : keep_bits(y, precision);
        }
    for (int o = 0; rows != n && o < nout; o++) {
        mq_moments m;
        mq_study_moments(s, o, &m);
        double row[MOMENT_COLUMNS] = { m.n, m.mean, m.m2, m.m3, m.m4, m.min, m.max };
        memcpy(Y + (size_t)o * MOMENT_COLUMNS, row, sizeof row);
    }
    *copy = Y;
    return Y;
}

static void write_outputs(h5c *f, const mq_study *s, int precision)
{
    int n = mq_study_samples(s), nout = mq_study_outputs(s), nt = mq_study_times(s);
    int rows = mq_study_keeps_samples(s) ? n : MOMENT_COLUMNS; /* of Y: values, or moments */
    double *copy;
    const double *Y = output_rows(s, rows, precision, &copy);
    double *times = malloc(sizeof(double) * (size_t)(nt > 0 ? nt : 1));
    if (!Y || !times) {
        h5c_fail(f, "/outputs", "out of memory");
    } else {
        for (int k = 0; k < nt; k++)
            times[k] = mq_study_time(s, k);
        hid_t g = h5c_make_group(f, f->file, "/outputs");
        write_vector(f, g, "times", (hsize_t)nt, times);
        h5c_write_strings(f, g, "series", mq_study_series(s), series_name, s);
        h5c_write_strings(f, g, "series_units", mq_study_series(s), series_unit, s);
        h5c_write_strings(f, g, "scalars", mq_study_scalars(s), scalar_name, s);
        h5c_write_strings(f, g, "scalar_units", mq_study_scalars(s), scalar_unit, s);
        if (rows == n)
            write_matrix(f, g, "values", (hsize_t)n, (hsize_t)nout, Y);
        else
            write_matrix(f, g, "moments", (hsize_t)nout, MOMENT_COLUMNS, Y);
        h5c_write_strings(f, g, "state", n, state_name, s);
        h5c_write_strings(f, g, "reasons", n, reason, s);
        h5c_close_group(g);
    }
    free(copy);
    free(times);
}

/* The terms and coefficients of every output's expansion, concatenated:
 * offsets[o] .. offsets[o + 1] - 1 are output o's. */
static void write_expansion(h5c *f, hid_t g, const mq_surrogate *sur, int nout, int d)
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
        h5c_fail(f, "/surrogate/expansion", "out of memory");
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
            h5c_fail(f, "/surrogate/expansion", "the group could not be made");
        write_vector(f, e, "offsets", (hsize_t)nout + 1, offsets);
        write_matrix(f, e, "degrees", (hsize_t)total, (hsize_t)d, degrees);
        write_vector(f, e, "coefficients", (hsize_t)total, coef);
        h5c_close_group(e);
    }
    free(offsets);
    free(degrees);
    free(coef);
}

/* Make the group name holding a method: its name (attribute method) and
 * its options' values (datasets options/<option>: a choice its name, a
 * string; others their numbers); returns the group. */
static hid_t write_method(h5c *f, const char *name, const mq_component *method,
                          const mq_params *opts)
{
    const mq_schema *schema = mq_params_schema(opts);
    hid_t g = h5c_make_group(f, f->file, name);
    h5c_write_attr_string(f, g, "method", method->name);
    hid_t o = f->failed ? -1 : H5Gcreate2(g, "options", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (!f->failed && o < 0)
        h5c_fail(f, name, "its options' group could not be made");
    uint64_t *fold = f->fold;
    f->fold = &f->meta; /* options are in the metadata's digest */
    for (int i = 0; i < schema->nparams; i++) {
        const mq_param *param = &schema->params[i];
        mq_value v = mq_params_get(opts, i);
        char choice[64];
        if (param->type == MQ_CHOICE) {
            mq_choice_name(param->choices, (int)v.v[0], choice, sizeof choice);
            h5c_write_strings(f, o, param->name, 1, text, choice);
        } else {
            write_vector(f, o, param->name, (hsize_t)v.n, v.v);
        }
    }
    f->fold = fold;
    h5c_close_group(o);
    return g;
}

static void write_surrogate(h5c *f, const mq_surrogate *sur, const mq_study *s)
{
    hid_t g = write_method(f, "/surrogate", mq_surrogate_method(sur), mq_surrogate_options(sur));
    h5c_write_attr(f, g, "condition", H5T_NATIVE_DOUBLE, &mq_surrogate_report(sur)->condition);
    h5c_write_attr_string(f, g, "warning", mq_surrogate_report(sur)->warning);
    size_t len = 0;
    mq_error inner;
    if (!f->failed && mq_surrogate_save(sur, NULL, 0, &len, &inner) == MQ_OK) {
        unsigned char *bytes = malloc(len > 0 ? len : 1);
        if (!bytes || mq_surrogate_save(sur, bytes, len, &len, &inner) != MQ_OK)
            h5c_fail(f, "/surrogate/state", "%s", bytes ? inner.msg : "out of memory");
        hsize_t dims[1] = { (hsize_t)len };
        h5c_write_data(f, g, "state", 1, dims, H5T_NATIVE_UCHAR, bytes);
        free(bytes);
    }
    const int *deg;
    const double *c;
    if (mq_study_outputs(s) > 0 && mq_surrogate_expansion(sur, 0, &deg, &c) >= 0) {
        f->fold = NULL; /* for other programs: the loader does not read it */
        write_expansion(f, g, sur, mq_study_outputs(s), mq_study_dim(s));
        f->fold = &f->digest;
    }
    h5c_close_group(g);
}

/* The file of f, made in memory, written through the atomic file out:
 * the image whole, then renamed over the target. */
static mq_errcode write_image(h5c *f, mq_atomic_file *out, mq_error *err)
{
    void *image = NULL;
    ssize_t size = -1;
    if (!f->failed && H5Fflush(f->file, H5F_SCOPE_GLOBAL) >= 0)
        size = H5Fget_file_image(f->file, NULL, 0);
    if (!f->failed && size < 0)
        h5c_fail(f, NULL, "could not be made (out of memory?)");
    if (!f->failed && !(image = malloc((size_t)size > 0 ? (size_t)size : 1)))
        h5c_fail(f, NULL, "out of memory for an image of %zd bytes", size);
    if (!f->failed && H5Fget_file_image(f->file, image, (size_t)size) != size)
        h5c_fail(f, NULL, "could not be made (out of memory?)");
    if (f->file >= 0)
        H5Fclose(f->file); /* in memory: nothing to flush, it cannot fail to close */
    f->file = -1;
    if (!f->failed) {
        h5c_seal_image(image, (size_t)size);
        fwrite(image, 1, (size_t)size, out->f);
    }
    free(image);
    if (f->failed) {
        mq_atomic_abort(out);
        return err->code;
    }
    return mq_atomic_commit(out, err);
}

/* The step by which the file of s grows in memory: an eighth of its
 * values' bytes (at least 1 MiB), so that the memory HDF5 zeroes ahead of
 * the file is an eighth at most, and it grows a few times (by realloc,
 * which moves large blocks without copying them). */
static size_t memory_step(const mq_study *s)
{
    double n = mq_study_samples(s), rows = mq_study_keeps_samples(s) ? n : MOMENT_COLUMNS;
    double bytes = 8 * (n * mq_study_dim(s) + rows * mq_study_outputs(s)) + 2 * n;
    return (size_t)fmin(fmax(bytes / 8, 1 << 20), 1 << 30);
}

mq_errcode mq_result_save(const mq_result *r, const char *path, const mq_study_info *info,
                          mq_error *err)
{
    const char *description = info && info->description ? info->description : "";
    int compression = info ? info->compression : MQ_STUDY_COMPRESSION;
    int precision = info ? info->precision : 0;
    if (compression < 0 || compression > 9)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: compression: expected a deflate level "
                            "from 0 (none) to 9, got %d", path, compression);
    if (precision < 0 || precision > 52)
        return mq_error_set(err, MQ_ERR_INVALID, "%s: precision: expected the mantissa bits "
                            "each sample's value keeps, 1 to 52 (0 or 52: every one), got %d",
                            path, precision);
    int rounded = precision > 0 && precision < 52 && mq_study_keeps_samples(mq_result_study(r));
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
    const mq_study *s = mq_result_study(r);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* errors come back as messages, not on stderr */
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST); /* checksummed metadata */
    H5Pset_fapl_core(fapl, memory_step(s), 0); /* in memory, no backing file */
    h5c f = { H5Fcreate(out.temp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl), path, err, 0, 0, 0, NULL,
              compression };
    f.fold = &f.digest;
    H5Pclose(fapl);
    if (f.file < 0)
        h5c_fail(&f, NULL, "could not be created");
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
    h5c_write_attr_string(&f, root, "format", FORMAT_NAME);
    int version = mq_study_keeps_samples(s) ? 1 : 2; /* 2: moments in place of values */
    int format_minor = FORMAT_MINOR;
    h5c_write_attr(&f, root, "format_version", H5T_NATIVE_INT, &version);
    h5c_write_attr(&f, root, "format_minor", H5T_NATIVE_INT, &format_minor);
    h5c_write_attr_string(&f, root, "store", version == 1 ? "samples" : "moments");
    h5c_write_attr_string(&f, root, "mavuq_version", MQ_VERSION_STRING);
    h5c_write_attr_string(&f, root, "abi", abi);
    h5c_write_attr_string(&f, root, "hdf5_version", hdf5);
    h5c_write_attr_string(&f, root, "created", created);
    h5c_write_attr_string(&f, root, "kind", sur ? "surrogate" : "montecarlo");
    h5c_write_attr_string(&f, root, "description", description);
    const char *fingerprint = info && info->fingerprint ? info->fingerprint
                                                        : mq_study_fingerprint(s);
    if (fingerprint)
        h5c_write_attr_string(&f, root, "fingerprint", fingerprint);
    if (info && info->shards > 0) {
        h5c_write_attr(&f, root, "shard", H5T_NATIVE_INT, &info->shard);
        h5c_write_attr(&f, root, "shards", H5T_NATIVE_INT, &info->shards);
    }
    if (rounded) /* written only when it says something: the bits the values keep */
        h5c_write_attr(&f, root, "precision", H5T_NATIVE_INT, &precision);
    write_design(&f, s);
    write_inputs(&f, mq_study_space(s));
    write_outputs(&f, s, rounded ? precision : 0);
    if (sur)
        write_surrogate(&f, sur, s);
    if (info && info->fit)
        h5c_close_group(write_method(&f, "/fit", info->fit, info->fit_options));
    h5c_digest_metadata(&f); /* read back from the file in memory, as the loader reads it */
    char digest[24], meta[24];
    h5c_digest_text(f.digest, digest);
    h5c_digest_text(f.meta, meta);
    h5c_write_attr_string(&f, root, "digest", digest);
    h5c_write_attr_string(&f, root, "digest_metadata", meta);
    return write_image(&f, &out, err);
}
