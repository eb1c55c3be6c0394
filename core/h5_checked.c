/*
 * h5_checked.c - HDF5 read and written through checks (h5_checked.h).
 *
 * Reading, nothing is taken on trust: an object is opened only through a
 * hard link inside the file (HDF5 would follow a soft or external link
 * wherever it points), and is checked to be what is expected (a group, a
 * dataset) before use; a dataset's class and charset, its dataspace, its
 * extent against the caps and that all of its values are stored (a
 * dataset whose chunks are missing would read as fill values) are
 * checked before a buffer is made for it; an attribute must hold one
 * value. Strings are fixed-length, ASCII or UTF-8, read in the file's own
 * type and checked as text: a variable-length one would be read from
 * HDF5's global heap, which has no checksum, and HDF5 1.10 reads past its
 * buffers on a damaged one.
 *
 * Written, every dataset is chunked with a Fletcher-32 checksum and, at a
 * compression level, HDF5's shuffle and deflate filters, its chunks
 * filtered on every core (h5_chunks.c).
 *
 * The digests are FNV-1a (64 bits) of each object's path, name and bytes,
 * combined by exclusive or, so that the order objects are read in does
 * not matter.
 */
#include "h5_checked.h"
#include "h5_chunks.h"
#include "mavuq/uq.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>



void h5c_fail(h5c *f, const char *object, const char *fmt, ...)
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

void *h5c_block(h5c *f, size_t n, size_t size)
{
    void *p = f->failed ? NULL : malloc((n > 0 ? n : 1) * size);
    if (!f->failed && !p)
        h5c_fail(f, NULL, "out of memory");
    return p;
}

void h5c_path(hid_t loc, const char *name, char *buf, size_t len)
{
    char at[256] = "";
    if (loc >= 0 && H5Iget_name(loc, at, sizeof at) < 0)
        at[0] = '\0';
    if (!name)
        snprintf(buf, len, "%s", at[0] ? at : "/");
    else if (name[0] == '/')
        snprintf(buf, len, "%s", name);
    else
        snprintf(buf, len, "%s/%s", strcmp(at, "/") == 0 ? "" : at, name);
}

/* The digest of dataset name of loc before its values: of its group's
 * path, "/" and its name. */
static uint64_t digest_of_name(hid_t loc, const char *name)
{
    char at[256] = "";
    H5Iget_name(loc, at, sizeof at);
    uint64_t h = mq_digest(MQ_DIGEST_START, at, strlen(at));
    h = mq_digest(h, "/", 1);
    return mq_digest(h, name, strlen(name));
}

/* Fold dataset name of loc (len bytes of values) into *f->fold. */
static void fold_dataset(h5c *f, hid_t loc, const char *name, const void *bytes, size_t len)
{
    if (f->fold)
        *f->fold ^= mq_digest(digest_of_name(loc, name), bytes, len);
}

/* ---- writing ------------------------------------------------------------- */

hid_t h5c_string_type(size_t len)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, len > 0 ? len : 1);
    H5Tset_strpad(t, H5T_STR_NULLTERM);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

void h5c_write_data(h5c *f, hid_t loc, const char *name, int rank, const hsize_t *dims,
                    hid_t type, const void *data)
{
    if (f->failed)
        return;
    int empty = dims[0] == 0 || (rank > 1 && dims[1] == 0);
    size_t size = H5Tget_size(type);
    hsize_t chunk[2];
    if (!empty)
        h5_chunk_shape(rank, dims, size, chunk);
    hid_t space = H5Screate_simple(rank, dims, NULL);
    hid_t plist = H5Pcreate(H5P_DATASET_CREATE);
    int deflated = !empty && f->compression > 0;
    if (!empty) { /* an empty one has no chunk to checksum */
        H5Pset_chunk(plist, rank, chunk);
        if (deflated && size > 1)
            H5Pset_shuffle(plist);
        if (deflated)
            H5Pset_deflate(plist, (unsigned)f->compression);
        H5Pset_fletcher32(plist);
    }
    hid_t set = H5Dcreate2(loc, name, type, space, H5P_DEFAULT, plist, H5P_DEFAULT);
    char why[MQ_ERRMSG_SIZE] = "could not be written (out of memory?)";
    uint64_t digest = digest_of_name(loc, name);
    if (set < 0 ||
        (deflated && h5_write_deflated(set, rank, dims, chunk, size, f->compression, data,
                                    f->fold ? &digest : NULL, why, sizeof why) != 0) ||
        (!empty && !deflated && H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0))
        h5c_fail(f, name, "%s", why);
    else if (deflated && f->fold)
        *f->fold ^= digest;
    else if (!empty)
        fold_dataset(f, loc, name, data, size * (size_t)dims[0] *
                                         (size_t)(rank > 1 ? dims[1] : 1));
    if (set >= 0)
        H5Dclose(set);
    H5Pclose(plist);
    H5Sclose(space);
}

void h5c_write_strings(h5c *f, hid_t loc, const char *name, int n,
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
        h5c_fail(f, name, "out of memory");
        return;
    }
    for (int i = 0; i < n; i++)
        memcpy(buf + (size_t)i * len, at(ctx, i), strlen(at(ctx, i)));
    hid_t type = h5c_string_type(len);
    hsize_t dims[1] = { (hsize_t)n };
    h5c_write_data(f, loc, name, 1, dims, type, buf);
    H5Tclose(type);
    free(buf);
}

void h5c_write_attr(h5c *f, hid_t loc, const char *name, hid_t type, const void *v)
{
    if (f->failed)
        return;
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(loc, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0 || H5Awrite(a, type, v) < 0)
        h5c_fail(f, name, "the attribute could not be written");
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(space);
}

void h5c_write_attr_string(h5c *f, hid_t loc, const char *name, const char *v)
{
    hid_t type = h5c_string_type(strlen(v) + 1);
    h5c_write_attr(f, loc, name, type, v);
    H5Tclose(type);
}

hid_t h5c_make_group(h5c *f, hid_t loc, const char *name)
{
    if (f->failed)
        return -1;
    hid_t g = H5Gcreate2(loc, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0)
        h5c_fail(f, name, "the group could not be made");
    return g;
}

void h5c_close_group(hid_t g)
{
    if (g >= 0)
        H5Gclose(g);
}

/* ---- reading -------------------------------------------------------------- */

/* What an HDF5 type class is, as a refusal says it. */
static const char *class_name(H5T_class_t c)
{
    switch (c) {
    case H5T_INTEGER: return "integers";
    case H5T_FLOAT: return "floating-point numbers";
    case H5T_STRING: return "strings";
    case H5T_COMPOUND: return "a compound type";
    case H5T_ENUM: return "an enumeration";
    case H5T_ARRAY: return "an array type";
    case H5T_VLEN: return "variable-length sequences";
    case H5T_REFERENCE: return "references";
    case H5T_OPAQUE: return "opaque bytes";
    case H5T_BITFIELD: return "a bitfield";
    case H5T_TIME: return "times";
    default: return "an unknown type";
    }
}

/* Whether the string type t is one this reads: fixed-length, ASCII or
 * UTF-8, at most H5C_MAX_TEXT bytes; else the error on object. */
static int string_type_ok(h5c *f, const char *object, hid_t t)
{
    H5T_class_t c = H5Tget_class(t);
    if (c != H5T_STRING) {
        h5c_fail(f, object, "expected strings, got %s", class_name(c));
        return 0;
    }
    if (H5Tis_variable_str(t) != 0) {
        h5c_fail(f, object, "expected fixed-length strings, got variable-length ones");
        return 0;
    }
    H5T_cset_t cset = H5Tget_cset(t);
    if (cset != H5T_CSET_ASCII && cset != H5T_CSET_UTF8) {
        h5c_fail(f, object, "expected strings in ASCII or UTF-8, got charset %d", (int)cset);
        return 0;
    }
    if (H5Tget_size(t) > H5C_MAX_TEXT) {
        h5c_fail(f, object, "expected strings of at most %u bytes, got %zu", H5C_MAX_TEXT,
                 H5Tget_size(t));
        return 0;
    }
    return 1;
}

int h5c_exists(h5c *f, hid_t loc, const char *name, int optional, const char *expected)
{
    if (f->failed)
        return -1;
    char object[512];
    h5c_path(loc, name, object, sizeof object);
    htri_t there = H5Lexists(loc, name, H5P_DEFAULT);
    if (there == 0) {
        if (!optional)
            h5c_fail(f, object, "missing: expected %s", expected);
        return 0;
    }
    H5L_info_t link;
    if (there < 0 || H5Lget_info(loc, name, &link, H5P_DEFAULT) < 0) {
        h5c_fail(f, object, "could not be read: the file is damaged");
        return -1;
    }
    if (link.type != H5L_TYPE_HARD) {
        h5c_fail(f, object, "expected %s inside the file, got %s link", expected,
                 link.type == H5L_TYPE_SOFT       ? "a soft"
                 : link.type == H5L_TYPE_EXTERNAL ? "an external"
                                                  : "a user-defined");
        return -1;
    }
    return 1;
}

/* The object name of loc (a hard link, see h5c_exists), which must be of
 * type want (what expected says); -1 with the error set otherwise. */
static hid_t open_object(h5c *f, hid_t loc, const char *name, H5I_type_t want,
                         const char *expected)
{
    char object[512];
    h5c_path(loc, name, object, sizeof object);
    hid_t o = H5Oopen(loc, name, H5P_DEFAULT);
    if (o < 0) {
        h5c_fail(f, object, "could not be opened: the file is damaged");
        return -1;
    }
    H5I_type_t got = H5Iget_type(o);
    if (got != want) {
        h5c_fail(f, object, "expected %s, got %s", expected,
                 got == H5I_GROUP ? "a group" : got == H5I_DATASET ? "a dataset"
                                                                   : "a named datatype");
        H5Oclose(o);
        return -1;
    }
    return o;
}

hid_t h5c_open_group(h5c *f, hid_t loc, const char *name, int optional)
{
    if (h5c_exists(f, loc, name, optional, "a group") <= 0)
        return -1;
    return open_object(f, loc, name, H5I_GROUP, "a group");
}

/* The number of chunks of set that are stored. */
static herr_t num_chunks(hid_t set, hsize_t *n)
{
    hid_t space = H5Dget_space(set);
    herr_t rc = H5Dget_num_chunks(set, space, n);
    H5Sclose(space);
    return rc;
}

/* Refuse a dataset (open as set, of rank and dims, bytes of values) whose
 * values are not all stored inside the file: in an external file, a
 * virtual dataset's sources, or chunks never written (they would read as
 * fill values, and a small file could claim a huge extent). */
static void check_storage(h5c *f, hid_t set, const char *object, int rank,
                          const hsize_t dims[2], double bytes)
{
    hid_t dcpl = H5Dget_create_plist(set);
    H5D_layout_t layout = dcpl >= 0 ? H5Pget_layout(dcpl) : H5D_LAYOUT_ERROR;
    double stored = 0, expected = 1;
    hsize_t chunk[2] = { 0, 0 }, chunks = 0;
    if (dcpl < 0 || layout == H5D_LAYOUT_ERROR)
        h5c_fail(f, object, "could not be read: the file is damaged");
    else if (H5Pget_external_count(dcpl) != 0 || layout == H5D_VIRTUAL)
        h5c_fail(f, object, "expected its values inside the file, got them in %s",
                 layout == H5D_VIRTUAL ? "other datasets (a virtual dataset)"
                                       : "an external file");
    else if (layout == H5D_CONTIGUOUS && (stored = (double)H5Dget_storage_size(set)) < bytes)
        h5c_fail(f, object, "expected its %.0f bytes of values stored, got %.0f", bytes, stored);
    else if (layout == H5D_CHUNKED) {
        if (H5Pget_chunk(dcpl, 2, chunk) != rank || chunk[0] == 0 || (rank > 1 && chunk[1] == 0))
            h5c_fail(f, object, "could not be read: the file is damaged");
        for (int i = 0; !f->failed && i < rank; i++)
            expected *= (double)((dims[i] + chunk[i] - 1) / chunk[i]);
        if (!f->failed && (num_chunks(set, &chunks) < 0 ||
                           (double)chunks != expected))
            h5c_fail(f, object, "expected its %.0f chunks of values stored, got %.0f", expected,
                     (double)chunks);
    }
    if (dcpl >= 0)
        H5Pclose(dcpl);
}

/* The rank of the open dataset set (object its path) after checking it
 * holds cls, is an array of rank 1 or 2 within the caps, and has all of
 * its values stored; its dims into dims; -1 when refused. */
static int check_dataset(h5c *f, hid_t set, const char *object, h5c_class cls, hsize_t dims[2])
{
    hid_t t = H5Dget_type(set);
    H5T_class_t c = H5Tget_class(t);
    size_t size = H5Tget_size(t);
    int ok = 1;
    if (cls == H5C_NUMBERS && !(c == H5T_FLOAT && size == 8))
        h5c_fail(f, object, "expected float64 numbers, got %s of %zu bytes", class_name(c),
                 size);
    else if (cls == H5C_BYTES && !(c == H5T_INTEGER && size == 1))
        h5c_fail(f, object, "expected 1-byte integers, got %s of %zu bytes", class_name(c),
                 size);
    else if (cls == H5C_STRINGS)
        ok = string_type_ok(f, object, t);
    H5Tclose(t);
    if (f->failed || !ok)
        return -1;
    hid_t space = H5Dget_space(set);
    H5S_class_t shape = H5Sget_simple_extent_type(space);
    int rank = shape == H5S_SIMPLE ? H5Sget_simple_extent_ndims(space) : 0;
    if (rank >= 1 && rank <= 2)
        H5Sget_simple_extent_dims(space, dims, NULL);
    H5Sclose(space);
    if (rank < 1 || rank > 2) {
        h5c_fail(f, object, "expected an array of rank 1 or 2, got %s",
                 shape == H5S_SCALAR ? "a single value" : shape == H5S_NULL ? "no dataspace"
                 : "a higher rank");
        return -1;
    }
    double count = (double)dims[0] * (rank > 1 ? (double)dims[1] : 1);
    if (count * (double)size > MQ_STUDY_MAX_BYTES) {
        h5c_fail(f, object, "expected at most 8 GiB of values, got %.0f of %zu bytes", count,
                 size);
        return -1;
    }
    if (count > 0)
        check_storage(f, set, object, rank, dims, count * (double)size);
    return f->failed ? -1 : rank;
}

int h5c_dims(h5c *f, hid_t loc, const char *name, int optional, h5c_class cls, hsize_t dims[2])
{
    dims[0] = dims[1] = 0;
    if (h5c_exists(f, loc, name, optional, "a dataset") <= 0)
        return -1;
    hid_t set = open_object(f, loc, name, H5I_DATASET, "a dataset");
    if (set < 0)
        return -1;
    char object[512];
    h5c_path(loc, name, object, sizeof object);
    int rank = check_dataset(f, set, object, cls, dims);
    H5Dclose(set);
    return rank;
}

int h5c_holds_strings(h5c *f, hid_t loc, const char *name)
{
    if (h5c_exists(f, loc, name, 0, "a dataset") <= 0)
        return -1;
    hid_t set = open_object(f, loc, name, H5I_DATASET, "a dataset");
    if (set < 0)
        return -1;
    hid_t t = H5Dget_type(set);
    int strings = t >= 0 && H5Tget_class(t) == H5T_STRING;
    if (t >= 0)
        H5Tclose(t);
    H5Dclose(set);
    return strings;
}

/* Open dataset name of loc after checking it holds rows x cols (cols
 * H5C_VECTOR: a vector of rows) of cls; -1 when refused, or when it
 * holds no value (then *empty is set). */
static hid_t open_data(h5c *f, hid_t loc, const char *name, hsize_t rows, hsize_t cols,
                       h5c_class cls, int *empty)
{
    hsize_t dims[2];
    int rank = h5c_dims(f, loc, name, 0, cls, dims), want = cols == H5C_VECTOR ? 1 : 2;
    *empty = 0;
    if (rank < 0)
        return -1;
    char object[512];
    h5c_path(loc, name, object, sizeof object);
    if (rank != want || dims[0] != rows || (want == 2 && dims[1] != cols)) {
        char expected[64], got[64];
        snprintf(expected, sizeof expected, want == 2 ? "%llu x %llu values" : "%llu values",
                 (unsigned long long)rows, (unsigned long long)cols);
        snprintf(got, sizeof got, rank == 2 ? "%llu x %llu" : "%llu",
                 (unsigned long long)dims[0], (unsigned long long)dims[1]);
        h5c_fail(f, object, "expected %s, got %s", expected, got);
        return -1;
    }
    if (rows == 0 || (want == 2 && cols == 0)) {
        *empty = 1;
        return -1;
    }
    hid_t set = H5Dopen2(loc, name, H5P_DEFAULT);
    if (set < 0)
        h5c_fail(f, object, "could not be opened: the file is damaged");
    return set;
}

void h5c_read(h5c *f, hid_t loc, const char *name, hsize_t rows, hsize_t cols, h5c_class cls,
              hid_t mtype, void *out)
{
    int empty;
    hid_t set = open_data(f, loc, name, rows, cols, cls, &empty);
    if (set < 0)
        return;
    char object[512];
    h5c_path(loc, name, object, sizeof object);
    size_t bytes = H5Tget_size(mtype) * (size_t)rows * (size_t)(cols == H5C_VECTOR ? 1 : cols);
    if (H5Dread(set, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0)
        h5c_fail(f, object, "could not be read: a chunk's checksum does not match or its "
                 "values do not inflate (the file is damaged)");
    else
        fold_dataset(f, loc, name, out, bytes);
    H5Dclose(set);
}

char **h5c_read_strings(h5c *f, hid_t loc, const char *name, int n)
{
    int empty;
    hid_t set = open_data(f, loc, name, (hsize_t)n, H5C_VECTOR, H5C_STRINGS, &empty);
    if (set < 0 && !empty)
        return NULL;
    char object[512];
    h5c_path(loc, name, object, sizeof object);
    hid_t ftype = set >= 0 ? H5Dget_type(set) : -1;
    size_t len = ftype >= 0 ? H5Tget_size(ftype) : 0;
    if ((double)n * (double)(len + 1) > (double)H5C_MAX_STRINGS) {
        h5c_fail(f, object, "expected at most 1 GiB of strings, got %d of %zu bytes", n, len);
        H5Tclose(ftype);
        H5Dclose(set);
        return NULL;
    }
    char **list = malloc(sizeof(char *) * (size_t)(n + 1) + (size_t)n * (len + 1) + 1);
    char *raw = malloc((size_t)(n > 0 ? n : 1) * (len > 0 ? len : 1));
    if (!list || !raw)
        h5c_fail(f, object, "out of memory");
    else if (n > 0 && H5Dread(set, ftype, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw) < 0)
        h5c_fail(f, object, "could not be read: a chunk's checksum does not match or its "
                 "values do not inflate (the file is damaged)");
    else if (n > 0)
        fold_dataset(f, loc, name, raw, (size_t)n * len);
    char *text = list ? (char *)(list + n + 1) : NULL;
    for (int i = 0; !f->failed && i < n; i++) {
        list[i] = text + (size_t)i * (len + 1);
        memcpy(list[i], raw + (size_t)i * len, len);
        list[i][len] = '\0';
        char what[600];
        mq_error inner;
        snprintf(what, sizeof what, "%s: string %d", object, i + 1);
        if (mq_text_check(what, list[i], H5C_MAX_TEXT, &inner) != MQ_OK)
            h5c_fail(f, NULL, "%s", inner.msg);
    }
    free(raw);
    if (ftype >= 0)
        H5Tclose(ftype);
    if (set >= 0)
        H5Dclose(set);
    if (f->failed) {
        free(list);
        return NULL;
    }
    return list;
}

/* The attribute name of loc holding one value, what naming it ("/design:
 * attribute name"); -1 when missing (*present 0: an error unless
 * optional) or refused. */
static hid_t open_attr(h5c *f, hid_t loc, const char *name, int optional, const char *what,
                       int *present)
{
    *present = 0;
    if (f->failed)
        return -1;
    htri_t there = H5Aexists(loc, name);
    if (there <= 0) {
        if (there < 0)
            h5c_fail(f, what, "could not be read: the file is damaged");
        else if (!optional)
            h5c_fail(f, what, "missing: expected an attribute");
        return -1;
    }
    *present = 1;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0) {
        h5c_fail(f, what, "could not be opened: the file is damaged");
        return -1;
    }
    hid_t space = H5Aget_space(a);
    H5S_class_t shape = H5Sget_simple_extent_type(space);
    hssize_t points = shape == H5S_SIMPLE ? H5Sget_simple_extent_npoints(space) : 0;
    H5Sclose(space);
    if (shape == H5S_SCALAR || (shape == H5S_SIMPLE && points == 1))
        return a;
    if (shape == H5S_SIMPLE)
        h5c_fail(f, what, "expected one value, got an array of %lld", (long long)points);
    else
        h5c_fail(f, what, "expected one value, got none");
    H5Aclose(a);
    return -1;
}

char *h5c_attr_text(h5c *f, hid_t loc, const char *object, const char *name, int optional)
{
    char what[512];
    snprintf(what, sizeof what, "%s: attribute %s", object, name);
    int present;
    hid_t a = open_attr(f, loc, name, optional, what, &present);
    if (a < 0)
        return NULL;
    hid_t t = H5Aget_type(a);
    char *v = NULL;
    if (string_type_ok(f, what, t)) {
        size_t len = H5Tget_size(t);
        v = calloc(len + 1, 1);
        mq_error inner;
        if (!v)
            h5c_fail(f, what, "out of memory");
        else if (H5Aread(a, t, v) < 0)
            h5c_fail(f, what, "could not be read: the file is damaged");
        else if (mq_text_check(what, v, H5C_MAX_TEXT, &inner) != MQ_OK)
            h5c_fail(f, NULL, "%s", inner.msg);
    }
    H5Tclose(t);
    H5Aclose(a);
    if (f->failed) {
        free(v);
        return NULL;
    }
    return v;
}

/* Attribute name of loc (object its path) read as mem_type into v: a
 * number (or, with unsigned_only, an unsigned integer); 1 read, 0
 * missing (an error unless optional), -1 refused. */
static int read_number_attr(h5c *f, hid_t loc, const char *object, const char *name,
                            int optional, int unsigned_only, hid_t mem_type, void *v)
{
    char what[512];
    snprintf(what, sizeof what, "%s: attribute %s", object, name);
    int present;
    hid_t a = open_attr(f, loc, name, optional, what, &present);
    if (a < 0)
        return present ? -1 : 0;
    hid_t t = H5Aget_type(a);
    H5T_class_t c = H5Tget_class(t);
    if (!unsigned_only && c != H5T_INTEGER && c != H5T_FLOAT)
        h5c_fail(f, what, "expected a number, got %s", class_name(c));
    else if (unsigned_only && (c != H5T_INTEGER || H5Tget_sign(t) != H5T_SGN_NONE))
        h5c_fail(f, what, "expected an unsigned integer, got %s",
                 c == H5T_INTEGER ? "a signed integer" : class_name(c));
    else if (H5Aread(a, mem_type, v) < 0)
        h5c_fail(f, what, "could not be read: the file is damaged");
    H5Tclose(t);
    H5Aclose(a);
    return f->failed ? -1 : 1;
}

int h5c_attr_number(h5c *f, hid_t loc, const char *object, const char *name, int optional,
                    double *v)
{
    return read_number_attr(f, loc, object, name, optional, 0, H5T_NATIVE_DOUBLE, v);
}

int h5c_attr_int(h5c *f, hid_t loc, const char *object, const char *name, int optional,
                 double lo, double hi, int *v)
{
    double x;
    int rc = h5c_attr_number(f, loc, object, name, optional, &x);
    if (rc <= 0)
        return rc;
    if (!(x >= lo && x <= hi && x == floor(x))) {
        char got[32], low[32], high[32];
        mq_format_number(x, got, sizeof got);
        mq_format_number(lo, low, sizeof low);
        mq_format_number(hi, high, sizeof high);
        h5c_fail(f, NULL, "%s: attribute %s: expected an integer from %s to %s, got %s", object,
                 name, low, high, got);
        return -1;
    }
    *v = (int)x;
    return 1;
}

int h5c_attr_u64(h5c *f, hid_t loc, const char *object, const char *name, int optional,
                 uint64_t *v)
{
    return read_number_attr(f, loc, object, name, optional, 1, H5T_NATIVE_UINT64, v);
}

/* ---- digests -------------------------------------------------------------- */

/* Where digest_attribute is: the file, the object's path, attributes seen. */
typedef struct {
    h5c *f;
    const char *object;
    int count;
} attribute_walk;

/* Fold attribute name of loc into the metadata digest (an H5Aiterate2 op). */
static herr_t digest_attribute(hid_t loc, const char *name, const H5A_info_t *info, void *data)
{
    (void)info;
    attribute_walk *w = data;
    h5c *f = w->f;
    if (++w->count > H5C_MAX_ATTRIBUTES) {
        h5c_fail(f, w->object, "expected at most %d attributes, got more", H5C_MAX_ATTRIBUTES);
        return 1;
    }
    if (strcmp(name, "digest") == 0 || strcmp(name, "digest_metadata") == 0)
        return 0;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT), t = a >= 0 ? H5Aget_type(a) : -1;
    int text = t >= 0 && H5Tget_class(t) == H5T_STRING;
    if (t >= 0)
        H5Tclose(t);
    if (a >= 0)
        H5Aclose(a);
    uint64_t h = mq_digest(MQ_DIGEST_START, w->object, strlen(w->object));
    h = mq_digest(mq_digest(mq_digest(h, "@", 1), name, strlen(name)), "=", 1);
    if (text) {
        char *v = h5c_attr_text(f, loc, w->object, name, 0);
        if (v)
            h = mq_digest(h, v, strlen(v));
        free(v);
    } else {
        double v;
        if (h5c_attr_number(f, loc, w->object, name, 0, &v) > 0) {
            uint64_t bits;
            unsigned char le[8];
            memcpy(&bits, &v, sizeof bits);
            for (int i = 0; i < 8; i++)
                le[i] = (unsigned char)(bits >> (8 * i));
            h = mq_digest(h, le, sizeof le);
        }
    }
    f->meta ^= h;
    return f->failed ? 1 : 0;
}

void h5c_digest_metadata(h5c *f)
{
    static const char *const objects[] = { "/", "/design", "/inputs", "/outputs", "/surrogate",
                                           "/fit" };
    for (size_t i = 0; !f->failed && i < sizeof objects / sizeof *objects; i++) {
        hid_t g = i == 0 ? f->file : h5c_open_group(f, f->file, objects[i], 1);
        if (g < 0)
            continue;
        attribute_walk w = { f, objects[i], 0 };
        if (H5Aiterate2(g, H5_INDEX_NAME, H5_ITER_NATIVE, NULL, digest_attribute, &w) < 0)
            h5c_fail(f, objects[i], "its attributes could not be read: the file is damaged");
        if (i > 0)
            h5c_close_group(g);
    }
}

/* ---- file images ---------------------------------------------------------- */

static uint32_t rotate(uint32_t x, int k)
{
    return (x << k) | (x >> (32 - k));
}

static uint32_t word_le(const unsigned char *k)
{
    return k[0] | (uint32_t)k[1] << 8 | (uint32_t)k[2] << 16 | (uint32_t)k[3] << 24;
}

/* Bob Jenkins' lookup3 hash (hashlittle, initial value 0) of len bytes:
 * the checksum of HDF5's metadata. */
static uint32_t lookup3(const unsigned char *k, size_t len)
{
    uint32_t a, b, c;
    a = b = c = 0xdeadbeef + (uint32_t)len;
    for (; len > 12; len -= 12, k += 12) {
        a += word_le(k);
        b += word_le(k + 4);
        c += word_le(k + 8);
        a -= c, a ^= rotate(c, 4), c += b;
        b -= a, b ^= rotate(a, 6), a += c;
        c -= b, c ^= rotate(b, 8), b += a;
        a -= c, a ^= rotate(c, 16), c += b;
        b -= a, b ^= rotate(a, 19), a += c;
        c -= b, c ^= rotate(b, 4), b += a;
    }
    if (len == 0)
        return c;
    unsigned char tail[12] = { 0 }; /* the last bytes, the missing ones adding nothing */
    memcpy(tail, k, len);
    a += word_le(tail);
    b += word_le(tail + 4);
    c += word_le(tail + 8);
    c ^= b, c -= rotate(b, 14);
    a ^= c, a -= rotate(c, 11);
    b ^= a, b -= rotate(a, 25);
    c ^= b, c -= rotate(b, 16);
    a ^= c, a -= rotate(c, 4);
    b ^= a, b -= rotate(a, 14);
    c ^= b, c -= rotate(b, 24);
    return c;
}

void h5c_seal_image(unsigned char *image, size_t size)
{
    static const unsigned char signature[8] = { 0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n' };
    if (size < 12 || memcmp(image, signature, 8) != 0 || (image[8] != 2 && image[8] != 3))
        return;
    size_t end = 12 + 4 * (size_t)image[9]; /* flags, then four addresses */
    if (size < end + 4)
        return;
    image[11] = 0; /* no writer has it open */
    uint32_t sum = lookup3(image, end);
    for (int i = 0; i < 4; i++)
        image[end + (size_t)i] = (unsigned char)(sum >> (8 * i));
}

void h5c_digest_text(uint64_t digest, char buf[24])
{
    snprintf(buf, 24, "%016llx", (unsigned long long)digest);
}
