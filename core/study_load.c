/*
 * study_load.c - a result read back from a study file (study_file.h).
 *
 * A study file is untrusted input (shards from a cluster, a colleague's
 * results, a checkpoint from another run): the loader first reads every
 * object through h5_checked.c's checks of its form, then checks the
 * digests, so that a damaged file is refused as damaged, and only then
 * what the file means (design against method, weights, germs within
 * their support, names by the API's rule, states and reasons, moments
 * that samples can have) before a study is made of it.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "h5_checked.h"
#include "mavuq/engine.h"
#include "study_file.h"
#include "study_row.h"

/* An option of a method's group as the file holds it: numbers, or the
 * name of a choice (choice non-empty). */
typedef struct {
    char name[64];
    double v[64];
    int n;
    char choice[64];
} option;

/* A method's group as the file holds it (/surrogate, /fit): its name,
 * every dataset of its options and whether its choices must be names
 * (format minor 3). */
typedef struct {
    char *name;
    option *options;
    int count;
    int named_choices;
} method_file;

/* What a study file holds, read whole and checked for its form (and its
 * digests) before anything it says is taken to mean something. */
typedef struct {
    int version, minor;
    int n, d, nt, ns, nm, nout;
    char *kind, *store, *design_name; /* store: from format minor 3 */
    double *xi, *w, *params, *R, *times, *Y; /* Y: the values, or the moments (moments) */
    int moments, pointless; /* pointless: a study of moments that keeps no points */
    signed char *state;
    char **names, **kinds, **series, **series_units, **scalars, **scalar_units, **reasons;
    double **tables; /* input k's table (empirical, tabulated), else NULL */
    int *table_len;
    mq_dist *dists;
    int surrogate;   /* whether the file has /surrogate */
    method_file method, fit;
    double condition;
    char *warning;
    unsigned char *saved; /* /surrogate/state, NULL when the method has no save op */
    size_t saved_len;
    mq_study_info info;
    mq_provenance provenance; /* /design's stream_seed, seed and scramble, when there */
} contents;

static void free_method_file(method_file *m)
{
    free(m->name);
    free(m->options);
}

static void free_contents(contents *c)
{
    for (int k = 0; c->dists && k < c->d; k++)
        mq_dist_release(&c->dists[k]);
    for (int k = 0; c->tables && k < c->d; k++)
        free(c->tables[k]);
    void *blocks[] = { c->kind, c->store, c->design_name, c->xi, c->w, c->params, c->R,
                       c->times, c->Y, c->state, c->names, c->kinds, c->series,
                       c->series_units, c->scalars, c->scalar_units, c->reasons, c->tables,
                       c->table_len, c->dists, c->warning, c->saved };
    for (size_t i = 0; i < sizeof blocks / sizeof *blocks; i++)
        free(blocks[i]);
    free_method_file(&c->method);
    free_method_file(&c->fit);
}

/* A malloc'd block of n values of size bytes (room for one at least). */
static void *block(h5c *f, size_t n, size_t size)
{
    void *p = f->failed ? NULL : malloc((n > 0 ? n : 1) * size);
    if (!f->failed && !p)
        h5c_fail(f, NULL, "out of memory");
    return p;
}

/* A vector or matrix of float64 (cols H5C_VECTOR: a vector of rows). */
static void read_numbers(h5c *f, hid_t loc, const char *name, hsize_t rows, hsize_t cols,
                         double *out)
{
    h5c_read(f, loc, name, rows, cols, H5C_NUMBERS, H5T_NATIVE_DOUBLE, out);
}

/* Open the study file at path for f: a regular file (a FIFO or a device
 * is refused before anything could block on it), HDF5 without a userblock,
 * of this format and a version this build reads. */
static void open_study(h5c *f, const char *path, contents *c)
{
    struct stat st;
    if (stat(path, &st) != 0) {
        h5c_fail(f, NULL, "cannot be read: %s", strerror(errno));
        return;
    }
    if (!S_ISREG(st.st_mode)) {
        h5c_fail(f, NULL, "expected a study file (a regular file), got %s",
                 S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO"
                 : S_ISSOCK(st.st_mode) ? "a socket" : "a device");
        return;
    }
    if (H5Fis_hdf5(path) <= 0) {
        h5c_fail(f, NULL, "expected a study file (HDF5), got a file that is not one or is "
                 "damaged");
        return;
    }
    if ((f->file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT)) < 0) {
        h5c_fail(f, NULL, "could not be opened: the file is damaged");
        return;
    }
    hid_t fcpl = H5Fget_create_plist(f->file);
    hsize_t userblock = 0;
    if (fcpl < 0 || H5Pget_userblock(fcpl, &userblock) < 0)
        h5c_fail(f, NULL, "could not be read: the file is damaged");
    else if (userblock > 0)
        h5c_fail(f, NULL, "expected a study file, got an HDF5 file behind a userblock of %llu "
                 "bytes", (unsigned long long)userblock);
    if (fcpl >= 0)
        H5Pclose(fcpl);
    char *format = h5c_attr_text(f, f->file, "/", "format", 1);
    if (!f->failed && (!format || strcmp(format, FORMAT_NAME) != 0))
        h5c_fail(f, "/: attribute format", "expected a mavuq study file ('" FORMAT_NAME "'), "
                 "got an HDF5 file %s", format ? "of another format" : "without it");
    free(format);
    if (h5c_attr_int(f, f->file, "/", "format_version", 0, -1e9, 1e9, &c->version) > 0 &&
        (c->version < 1 || c->version > MQ_STUDY_FORMAT))
        h5c_fail(f, "/: attribute format_version", "format version %d: this mavuq (%s) reads "
                 "versions 1 to %d; %s", c->version, MQ_VERSION_STRING, MQ_STUDY_FORMAT,
                 c->version > MQ_STUDY_FORMAT ? "the file was written by a newer one"
                                              : "not a version");
    h5c_attr_int(f, f->file, "/", "format_minor", 1, 0, 1e9, &c->minor);
    c->kind = h5c_attr_text(f, f->file, "/", "kind", c->minor < 1);
    c->store = h5c_attr_text(f, f->file, "/", "store", c->minor < 3);
}

static void read_design(h5c *f, contents *c)
{
    hid_t g = h5c_open_group(f, f->file, "/design", 0);
    hsize_t dims[2];
    if (h5c_dims(f, g, "points", 0, H5C_NUMBERS, dims) == 2) {
        c->n = (int)(dims[0] <= H5C_MAX_ROWS ? dims[0] : 0);
        c->d = (int)(dims[1] <= H5C_MAX_COLUMNS ? dims[1] : 0);
    } else {
        h5c_fail(f, "/design/points", "expected samples x inputs values");
    }
    if (!f->failed && (dims[0] > H5C_MAX_ROWS || dims[1] > H5C_MAX_COLUMNS))
        h5c_fail(f, "/design/points", "expected at most 10^8 samples of 10^5 inputs, got "
                 "%llu x %llu", (unsigned long long)dims[0], (unsigned long long)dims[1]);
    c->design_name = h5c_attr_text(f, g, "/design", "name", 0);
    mq_provenance *p = &c->provenance;
    p->runs = h5c_attr_u64(f, g, "/design", "stream_seed", 1, &p->seed) > 0;
    p->made = h5c_attr_u64(f, g, "/design", "seed", 1, &p->design_seed) > 0;
    if (p->made)
        h5c_attr_int(f, g, "/design", "scramble", 0, 0, 1, &p->scramble);
    /* a study of moments may keep no points: its samples counted apart */
    if (!f->failed && c->n == 0 && (c->version == 2 || H5Aexists(g, "samples") > 0)) {
        h5c_attr_int(f, g, "/design", "samples", 0, 1, H5C_MAX_ROWS, &c->n);
        c->pointless = 1;
    }
    if (!c->pointless) {
        c->xi = block(f, (size_t)c->n * (size_t)c->d, sizeof(double));
        read_numbers(f, g, "points", (hsize_t)c->n, (hsize_t)c->d, c->xi);
    }
    if (h5c_exists(f, g, "weights", 1, "a dataset") > 0) {
        c->w = block(f, (size_t)c->n, sizeof(double));
        read_numbers(f, g, "weights", (hsize_t)c->n, H5C_VECTOR, c->w);
    }
    h5c_close_group(g);
}

static void read_inputs(h5c *f, contents *c)
{
    hid_t g = h5c_open_group(f, f->file, "/inputs", 0);
    int d = c->d;
    c->names = h5c_read_strings(f, g, "names", d);
    c->kinds = h5c_read_strings(f, g, "kinds", d);
    c->params = block(f, 4 * (size_t)d, sizeof(double));
    read_numbers(f, g, "parameters", (hsize_t)d, 4, c->params);
    if (h5c_exists(f, g, "correlation", 1, "a dataset") > 0) {
        c->R = block(f, (size_t)d * (size_t)d, sizeof(double));
        read_numbers(f, g, "correlation", (hsize_t)d, (hsize_t)d, c->R);
    }
    c->tables = f->failed ? NULL : calloc((size_t)(d > 0 ? d : 1), sizeof(double *));
    c->table_len = f->failed ? NULL : calloc((size_t)(d > 0 ? d : 1), sizeof(int));
    if (!f->failed && (!c->tables || !c->table_len))
        h5c_fail(f, "/inputs", "out of memory");
    for (int k = 0; !f->failed && k < d; k++) {
        int kind = mq_dist_kind_lookup(c->kinds[k]);
        if (kind != MQ_DIST_EMPIRICAL && kind != MQ_DIST_TABULATED)
            continue;
        char name[32];
        hsize_t dims[2];
        snprintf(name, sizeof name, "table%d", k + 1);
        if (h5c_dims(f, g, name, 0, H5C_NUMBERS, dims) != 1 || dims[0] > H5C_MAX_ROWS) {
            h5c_fail(f, "/inputs", "%s: expected a vector of at most 10^8 values", name);
            break;
        }
        c->table_len[k] = (int)dims[0];
        c->tables[k] = block(f, (size_t)dims[0], sizeof(double));
        read_numbers(f, g, name, dims[0], H5C_VECTOR, c->tables[k]);
    }
    h5c_close_group(g);
}

/* The n samples' states of /outputs/state (of g) by name (format minor 3)
 * into state. */
static void read_states(h5c *f, hid_t g, int n, signed char *state)
{
    char **names = h5c_read_strings(f, g, "state", n);
    for (int i = 0; names && !f->failed && i < n; i++) {
        int st = study_state_lookup(names[i]);
        if (st < -1)
            h5c_fail(f, "/outputs/state", "sample %d: expected 'done', 'failed' or 'pending', "
                     "got '%s'", i + 1, names[i]);
        state[i] = (signed char)st;
    }
    free(names);
}

static void read_outputs(h5c *f, contents *c)
{
    hid_t g = h5c_open_group(f, f->file, "/outputs", 0);
    hsize_t dims[2];
    /* counts beyond 10^8 are refused below, before any product of them */
    c->nt = h5c_dims(f, g, "times", 0, H5C_NUMBERS, dims) == 1 && dims[0] <= H5C_MAX_ROWS
                ? (int)dims[0] : 0;
    c->ns = h5c_dims(f, g, "series", 0, H5C_STRINGS, dims) == 1 && dims[0] <= H5C_MAX_ROWS
                ? (int)dims[0] : 0;
    c->nm = h5c_dims(f, g, "scalars", 0, H5C_STRINGS, dims) == 1 && dims[0] <= H5C_MAX_ROWS
                ? (int)dims[0] : 0;
    double outputs = (double)c->ns * c->nt + c->nm;
    c->moments = h5c_exists(f, g, "moments", 1, "a dataset") > 0;
    if (!f->failed && c->moments != (c->version == 2))
        h5c_fail(f, "/: attribute format_version", "format version %d keeps /outputs/%s, got "
                 "/outputs/%s", c->version, c->version == 2 ? "moments" : "values",
                 c->moments ? "moments" : "values");
    int rows = c->moments ? MOMENT_COLUMNS : c->n;
    if (!f->failed &&
        (outputs > 1e9 || (double)rows * outputs * sizeof(double) > MQ_STUDY_MAX_BYTES))
        h5c_fail(f, "/outputs", "expected at most 8 GiB of outputs, got %d samples of %d series "
                 "x %d times and %d scalars", c->n, c->ns, c->nt, c->nm);
    c->nout = f->failed ? 0 : c->ns * c->nt + c->nm;
    c->times = block(f, (size_t)c->nt, sizeof(double));
    read_numbers(f, g, "times", (hsize_t)c->nt, H5C_VECTOR, c->times);
    c->series = h5c_read_strings(f, g, "series", c->ns);
    c->series_units = h5c_read_strings(f, g, "series_units", c->ns);
    c->scalars = h5c_read_strings(f, g, "scalars", c->nm);
    c->scalar_units = h5c_read_strings(f, g, "scalar_units", c->nm);
    c->Y = block(f, (size_t)rows * (size_t)c->nout, sizeof(double));
    if (c->moments)
        read_numbers(f, g, "moments", (hsize_t)c->nout, MOMENT_COLUMNS, c->Y);
    else
        read_numbers(f, g, "values", (hsize_t)c->n, (hsize_t)c->nout, c->Y);
    c->state = block(f, (size_t)c->n, 1);
    if (c->minor >= 3)
        read_states(f, g, c->n, c->state);
    else
        h5c_read(f, g, "state", (hsize_t)c->n, H5C_VECTOR, H5C_BYTES, H5T_NATIVE_SCHAR,
                 c->state);
    c->reasons = h5c_read_strings(f, g, "reasons", c->n);
    h5c_close_group(g);
}

/* Option op of a method's options group o (object its path): a vector of
 * 1 to 64 numbers, or (named: format minor 3) a choice's name, a string. */
static void read_option(h5c *f, hid_t o, const char *object, int named, option *op)
{
    hsize_t dims[2];
    if (named && h5c_holds_strings(f, o, op->name) > 0) {
        char **text = h5c_read_strings(f, o, op->name, 1);
        if (text && strlen(text[0]) >= sizeof op->choice)
            h5c_fail(f, object, "expected the name of a choice of at most %zu bytes, got %zu",
                     sizeof op->choice - 1, strlen(text[0]));
        else if (text && !text[0][0])
            h5c_fail(f, object, "expected the name of a choice, got an empty string");
        else if (text)
            snprintf(op->choice, sizeof op->choice, "%s", text[0]);
        free(text);
        return;
    }
    if (h5c_dims(f, o, op->name, 0, H5C_NUMBERS, dims) != 1 || dims[0] > 64)
        h5c_fail(f, object, "expected a vector of 1 to 64 values");
    op->n = (int)dims[0];
    read_numbers(f, o, op->name, dims[0], H5C_VECTOR, op->v);
}

/* The method's group path (/surrogate, /fit) as m: its attribute method
 * and every dataset of its group options (their values folded into the
 * metadata's digest); a file of format minor 3 names its choices. */
static void read_method(h5c *f, hid_t g, const char *path, int minor, method_file *m)
{
    m->named_choices = minor >= 3;
    m->name = h5c_attr_text(f, g, path, "method", 0);
    hid_t o = h5c_open_group(f, g, "options", 0);
    H5G_info_t info = { 0 };
    if (o >= 0 && (H5Gget_info(o, &info) < 0 || info.nlinks > H5C_MAX_OPTIONS))
        h5c_fail(f, NULL, "%s/options: expected at most %d options", path, H5C_MAX_OPTIONS);
    m->options = block(f, (size_t)info.nlinks, sizeof(option));
    uint64_t *fold = f->fold;
    f->fold = &f->meta;
    for (hsize_t i = 0; !f->failed && i < info.nlinks; i++) {
        option *op = &m->options[m->count++];
        memset(op, 0, sizeof *op);
        ssize_t len = H5Lget_name_by_idx(o, ".", H5_INDEX_NAME, H5_ITER_INC, i, op->name,
                                         sizeof op->name, H5P_DEFAULT);
        char object[128];
        snprintf(object, sizeof object, "%s/options/%s", path, len > 0 ? op->name : "");
        if (len <= 0 || (size_t)len >= sizeof op->name)
            h5c_fail(f, NULL, "%s/options: expected option names of 1 to %zu bytes", path,
                     sizeof op->name - 1);
        else
            read_option(f, o, object, m->named_choices, op);
    }
    f->fold = fold;
    h5c_close_group(o);
}

static void read_surrogate(h5c *f, contents *c)
{
    hid_t g = h5c_open_group(f, f->file, "/surrogate", 1);
    c->surrogate = g >= 0;
    c->condition = NAN;
    if (g < 0)
        return;
    read_method(f, g, "/surrogate", c->minor, &c->method);
    h5c_attr_number(f, g, "/surrogate", "condition", 0, &c->condition);
    c->warning = h5c_attr_text(f, g, "/surrogate", "warning", 0);
    hsize_t dims[2];
    if (h5c_exists(f, g, "state", 1, "a dataset") > 0 &&
        h5c_dims(f, g, "state", 0, H5C_BYTES, dims) == 1) {
        c->saved_len = (size_t)dims[0];
        c->saved = block(f, c->saved_len, 1);
        h5c_read(f, g, "state", dims[0], H5C_VECTOR, H5C_BYTES, H5T_NATIVE_UCHAR, c->saved);
    }
    h5c_close_group(g);
}

/* What the file says besides its result: description, fingerprint, shard
 * and the method of the fit to make once shards are merged. */
static void read_info(h5c *f, contents *c)
{
    mq_study_info *info = &c->info;
    info->description = h5c_attr_text(f, f->file, "/", "description", 1);
    info->fingerprint = h5c_attr_text(f, f->file, "/", "fingerprint", 1);
    if (h5c_attr_int(f, f->file, "/", "shards", 1, 1, 1e6, &info->shards) > 0)
        h5c_attr_int(f, f->file, "/", "shard", 0, 1, info->shards, &info->shard);
    else if (!f->failed && H5Aexists(f->file, "shard") > 0)
        h5c_fail(f, "/: attribute shard", "expected it with the attribute shards, got it alone");
    hid_t g = h5c_open_group(f, f->file, "/fit", 1);
    if (g >= 0)
        read_method(f, g, "/fit", c->minor, &c->fit);
    h5c_close_group(g);
}

/* Refuse a file whose digests do not match what was read: the datasets',
 * and from format minor 1 (or wherever it is there) the metadata's. */
static void check_digests(h5c *f, const contents *c)
{
    char computed[24], *digest = h5c_attr_text(f, f->file, "/", "digest", 0);
    h5c_digest_text(f->digest, computed);
    if (digest && strcmp(digest, computed) != 0)
        h5c_fail(f, "/: attribute digest", "the file is damaged: its datasets do not match "
                 "their digest");
    free(digest);
    if (!f->failed && c->minor < 1 && H5Aexists(f->file, "digest_metadata") <= 0)
        return; /* written before the metadata had a digest */
    h5c_digest_metadata(f);
    char *meta = h5c_attr_text(f, f->file, "/", "digest_metadata", 0);
    h5c_digest_text(f->meta, computed);
    if (meta && strcmp(meta, computed) != 0)
        h5c_fail(f, "/: attribute digest_metadata", "the file is damaged: its attributes and "
                 "options do not match their digest");
    free(meta);
}

/* ---- what the file means ---- */

/* Whether the design named name is a quadrature (its samples weighted). */
static int is_quadrature(const char *name)
{
    return strcmp(name, mq_design_name(MQ_DESIGN_TENSOR)) == 0 ||
           strcmp(name, mq_design_name(MQ_DESIGN_SMOLYAK)) == 0;
}

/* Refuse a design that is none this build makes, weights on any but a
 * quadrature (and none on one), weights that cannot be a rule's (a tensor
 * grid's are positive, a Smolyak grid's may be negative; both sum to 1)
 * and germ values that are not finite. */
static void check_design(h5c *f, const contents *c)
{
    mq_design_kind kind;
    if (strcmp(c->design_name, "data") != 0 &&
        mq_design_lookup(c->design_name, &kind, NULL) != MQ_OK) {
        h5c_fail(f, "/design: attribute name", "expected a design (mc, lhs, halton, sobol, "
                 "tensor, smolyak, or data for uq.fit), got '%s'", c->design_name);
        return;
    }
    if (c->provenance.made && (strcmp(c->design_name, "data") == 0 ||
                               is_quadrature(c->design_name))) {
        h5c_fail(f, "/design: attribute seed", "a design made from a seed is a sampling "
                 "design (mc, lhs, halton or sobol), got '%s'", c->design_name);
        return;
    }
    if ((c->w != NULL) != is_quadrature(c->design_name)) {
        h5c_fail(f, "/design/weights", "a '%s' design %s", c->design_name,
                 c->w ? "has no weights (it is not a quadrature), got some"
                      : "is a quadrature: expected its weights, got none");
        return;
    }
    double sum = 0, size = 0;
    int positive = strcmp(c->design_name, mq_design_name(MQ_DESIGN_TENSOR)) == 0;
    for (int i = 0; !f->failed && c->w && i < c->n; i++) {
        if (!isfinite(c->w[i]) || (positive && !(c->w[i] > 0)))
            h5c_fail(f, "/design/weights", "expected %s weights, got %g at sample %d",
                     positive ? "positive finite" : "finite", c->w[i], i + 1);
        sum += c->w[i];
        size += fabs(c->w[i]);
    }
    if (!f->failed && c->w && !(fabs(sum - 1) <= 1e-9 * size))
        h5c_fail(f, "/design/weights", "expected weights summing to 1, got %.17g", sum);
    for (size_t i = 0; !f->failed && c->xi && i < (size_t)c->n * (size_t)c->d; i++)
        if (!isfinite(c->xi[i]))
            h5c_fail(f, "/design/points", "expected finite germ values, got one at sample %zu",
                     i / (size_t)c->d + 1);
}

/* Refuse a name that the API would not take (what names it), or that
 * names an earlier one of list (n of them). */
static void check_name(h5c *f, const char *what, const char *name, char **list, int n)
{
    mq_error inner;
    if (f->failed)
        return;
    if (mq_name_check(what, name, NAME_MAX_BYTES, &inner) != MQ_OK)
        h5c_fail(f, NULL, "%s", inner.msg);
    for (int j = 0; !f->failed && j < n; j++)
        if (strcmp(list[j], name) == 0)
            h5c_fail(f, NULL, "%s: expected a name of its own, got '%s', the name of %d too",
                     what, name, j + 1);
}

/* The inputs' distributions, made as their constructors make them: the
 * file's parameters must be what they make (a table's count and range
 * included), an empirical table sorted, a correlation a correlation. */
static void check_inputs(h5c *f, contents *c)
{
    int d = c->d;
    for (int k = 0; !f->failed && k < d; k++) {
        char what[64];
        snprintf(what, sizeof what, "/inputs/names: input %d", k + 1);
        check_name(f, what, c->names[k], c->names, k);
    }
    c->dists = f->failed ? NULL : calloc((size_t)(d > 0 ? d : 1), sizeof(mq_dist));
    if (!f->failed && !c->dists)
        h5c_fail(f, "/inputs", "out of memory");
    for (int k = 0; !f->failed && k < d; k++) {
        int kind = mq_dist_kind_lookup(c->kinds[k]);
        char where[128];
        snprintf(where, sizeof where, "/inputs/kinds: input %d ('%s')", k + 1, c->names[k]);
        if (kind < 0) {
            h5c_fail(f, where, "unknown distribution '%s'", c->kinds[k]);
            break;
        }
        const double *p = c->params + 4 * k;
        mq_dist dist = { (mq_dist_kind)kind, p[0], p[1], p[2], p[3], MQ_GERM_NORMAL };
        mq_error inner;
        mq_errcode rc;
        const double *table = c->tables[k];
        int m = c->table_len[k];
        if (table) /* where its values are: its table, or its parameters */
            snprintf(where, sizeof where, "/inputs/table%d: input %d ('%s')", k + 1, k + 1,
                     c->names[k]);
        else
            snprintf(where, sizeof where, "/inputs/parameters: input %d ('%s')", k + 1,
                     c->names[k]);
        for (int i = 1; kind == MQ_DIST_EMPIRICAL && i < m; i++)
            if (!(table[i] >= table[i - 1])) {
                h5c_fail(f, where, "expected sorted values, got %g after %g", table[i],
                         table[i - 1]);
                break;
            }
        if (f->failed)
            break;
        rc = kind == MQ_DIST_EMPIRICAL   ? mq_dist_empirical(&dist, table, m, &inner)
             : kind == MQ_DIST_TABULATED ? mq_dist_tabulated(&dist, table, m, &inner)
                                         : mq_dist_prepare(&dist, &inner);
        if (rc != MQ_OK) {
            h5c_fail(f, where, "%s", inner.msg);
            break;
        }
        c->dists[k] = dist;
        double made[4] = { dist.p1, dist.p2, dist.p3, dist.p4 };
        for (int j = 0; j < 4; j++)
            if (!(made[j] == p[j]) && !(isnan(made[j]) && isnan(p[j]))) {
                h5c_fail(f, "/inputs/parameters", "input %d ('%s'): expected parameter %d of "
                         "its %s to be %.17g, got %.17g", k + 1, c->names[k], j + 1,
                         c->kinds[k], made[j], p[j]);
                break;
            }
    }
    if (!f->failed && c->R) {
        double *L = block(f, (size_t)d * (size_t)d, sizeof(double));
        mq_error inner;
        if (L && mq_correlation_factor(c->R, d, L, &inner) != MQ_OK)
            h5c_fail(f, "/inputs/correlation", "%s", inner.msg);
        free(L);
    }
}

/* Refuse moments that cannot be those of the done samples: a count other
 * than theirs, values that are not finite, a mean outside [min, max], sums
 * of even powers below 0, or sums no samples have: M3^2 <= M2 M4
 * (Cauchy-Schwarz), M2^2 <= n M4 and M2 <= n (max - min)^2 / 4
 * (Popoviciu), each within rounding. */
static void check_moments(h5c *f, const contents *c)
{
    int done = 0;
    for (int i = 0; i < c->n; i++)
        done += c->state[i] == 1;
    const double slack = 1e-9;
    for (int o = 0; !f->failed && o < c->nout; o++) {
        const double *m = c->Y + (size_t)o * MOMENT_COLUMNS;
        double n = m[0], mean = m[1], m2 = m[2], m3 = m[3], m4 = m[4], lo = m[5], hi = m[6];
        int finite = 1;
        for (int j = 1; j < MOMENT_COLUMNS; j++)
            finite &= done == 0 || isfinite(m[j]);
        double span = hi - lo, scale = fmax(fabs(lo), fabs(hi));
        int sound = n == done && finite && m2 >= 0 && m4 >= 0;
        if (sound && done > 0)
            sound = lo <= hi && mean >= lo - slack * scale && mean <= hi + slack * scale &&
                    m3 * m3 <= m2 * m4 * (1 + slack) && m2 * m2 <= n * m4 * (1 + slack) &&
                    m2 <= n * span * span / 4 * (1 + slack) + slack * scale * scale;
        if (!sound)
            h5c_fail(f, "/outputs/moments", "output %d: expected the moments of the %d done "
                     "samples (their count, finite values, min <= mean <= max, sums of even "
                     "powers >= 0 that samples can have), got count %g, mean %g in [%g, %g], "
                     "sums %g, %g, %g", o + 1, done, n, mean, lo, hi, m2, m3, m4);
    }
}

/* Refuse output names the API would not give (every series and scalar a
 * name of its own, units names or empty), times that do not increase,
 * states and reasons that do not go together (a failed sample says why,
 * the others say nothing), a done sample's value that is not finite, and
 * moments no samples have. */
static void check_outputs(h5c *f, const contents *c)
{
    int total = c->ns + c->nm;
    char **all = malloc(sizeof(char *) * (size_t)(total > 0 ? total : 1));
    if (!all)
        h5c_fail(f, "/outputs", "out of memory");
    for (int j = 0; all && !f->failed && j < total; j++) {
        int series = j < c->ns, at = series ? j + 1 : j - c->ns + 1;
        char what[64];
        snprintf(what, sizeof what, "/outputs/%s: %d", series ? "series" : "scalars", at);
        all[j] = series ? c->series[j] : c->scalars[j - c->ns];
        check_name(f, what, all[j], all, j);
        const char *unit = series ? c->series_units[j] : c->scalar_units[j - c->ns];
        snprintf(what, sizeof what, "/outputs/%s_units: %d", series ? "series" : "scalar", at);
        mq_error inner;
        if (!f->failed && unit[0] && mq_name_check(what, unit, NAME_MAX_BYTES, &inner) != MQ_OK)
            h5c_fail(f, NULL, "%s", inner.msg);
    }
    free(all);
    for (int k = 0; !f->failed && k < c->nt; k++)
        if (!isfinite(c->times[k]) || (k > 0 && !(c->times[k] > c->times[k - 1]))) {
            char given[32];
            mq_format_number(c->times[k], given, sizeof given);
            h5c_fail(f, "/outputs/times", "expected increasing finite times, got %s at %d",
                     given, k + 1);
        }
    for (int i = 0; !f->failed && i < c->n; i++) {
        if (c->state[i] < -1 || c->state[i] > 1)
            h5c_fail(f, "/outputs/state", "sample %d: expected -1 (failed), 0 (pending) or 1 "
                     "(done), got %d", i + 1, c->state[i]);
        else if ((c->state[i] < 0) != (c->reasons[i][0] != '\0'))
            h5c_fail(f, "/outputs/reasons", "sample %d: expected %s, got %s", i + 1,
                     c->state[i] < 0 ? "why the failed sample failed"
                                     : "no reason for a sample that did not fail",
                     c->state[i] < 0 ? "none" : "one");
        for (int o = 0; !f->failed && !c->moments && c->state[i] == 1 && o < c->nout; o++)
            if (!isfinite(c->Y[(size_t)i * (size_t)c->nout + (size_t)o]))
                h5c_fail(f, "/outputs/values", "sample %d, output %d: expected a finite value "
                         "of a done sample", i + 1, o + 1);
    }
    if (!f->failed && c->moments)
        check_moments(f, c);
    else if (!f->failed && c->pointless)
        h5c_fail(f, "/design/points", "expected %d points (the samples of a study that keeps "
                 "them), got none", c->n);
}

/* Refuse germ points outside their germ's support (a uniform germ's
 * [-1, 1], a bounded family's standardized range; a normal one has none). */
static void check_germs(h5c *f, const contents *c, const mq_space *sp)
{
    for (int k = 0; !f->failed && c->xi && k < c->d; k++) {
        mq_germ g = mq_space_germ(sp, k);
        double lo = mq_germ_quantile(g, 0), hi = mq_germ_quantile(g, 1);
        double slack = 1e-12 * (1 + fmax(isfinite(lo) ? fabs(lo) : 0, isfinite(hi) ? fabs(hi) : 0));
        for (int i = 0; !f->failed && i < c->n; i++) {
            double x = c->xi[(size_t)i * (size_t)c->d + (size_t)k];
            if (x < lo - slack || x > hi + slack)
                h5c_fail(f, "/design/points", "sample %d, input %d ('%s'): expected a germ "
                         "value in [%g, %g], got %g", i + 1, k + 1, c->names[k], lo, hi, x);
        }
    }
}

/* The study of what c holds. */
static mq_study *make_study(h5c *f, const contents *c)
{
    if (f->failed)
        return NULL;
    mq_design design = { c->n, c->d, c->xi, c->w, NULL };
    mq_study_shape shape = { c->nt, c->times, c->ns, (const char *const *)c->series,
                             (const char *const *)c->series_units, c->nm,
                             (const char *const *)c->scalars,
                             (const char *const *)c->scalar_units, c->dists,
                             (const char *const *)c->names, c->R };
    mq_error inner;
    mq_study *s = c->moments ? mq_study_new_moments(&design, &shape, &inner)
                             : mq_study_new(&design, &shape, MQ_STUDY_MAX_BYTES, &inner);
    if (!s) {
        h5c_fail(f, NULL, "%s", inner.msg);
        return NULL;
    }
    check_germs(f, c, mq_study_space(s));
    if (f->failed) {
        mq_study_free(s);
        return NULL;
    }
    if (c->moments) {
        mq_moments *m = malloc(sizeof(mq_moments) * (size_t)(c->nout > 0 ? c->nout : 1));
        if (!m) {
            mq_study_free(s);
            h5c_fail(f, NULL, "out of memory");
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
    mq_study_set_provenance(s, &c->provenance);
    return s;
}

/* The method m names (path its group), found in reg, and its options
 * into *opts (made, each checked by the method's schema; one the schema
 * has since gained keeps its default); NULL on failure. */
static const mq_component *find_method(h5c *f, const method_file *m, const char *path,
                                       const mq_registry *reg, mq_params **opts)
{
    *opts = NULL;
    if (f->failed)
        return NULL;
    mq_error inner;
    char what[64];
    snprintf(what, sizeof what, "%s: attribute method", path);
    const mq_component *method = NULL;
    if (mq_name_check(what, m->name, NAME_MAX_BYTES, &inner) != MQ_OK)
        h5c_fail(f, NULL, "%s", inner.msg);
    else if (!reg || !(method = mq_registry_find(reg, MQ_KIND_SURROGATE, m->name, &inner)))
        h5c_fail(f, what, "%s (load the plugin that brings it first)",
                 reg ? inner.msg : "no registry of surrogate methods");
    else if (!(*opts = mq_params_new(&method->schema)))
        h5c_fail(f, path, "out of memory");
    for (int i = 0; *opts && !f->failed && i < m->count; i++) {
        const option *op = &m->options[i];
        int at = mq_params_index(*opts, op->name, NULL);
        char object[128];
        snprintf(object, sizeof object, "%s/options/%s", path, op->name);
        if (at < 0) /* an option of a newer build's method: its files still load */
            continue;
        const mq_param *param = &method->schema.params[at];
        if (op->choice[0] && mq_params_set_choice(*opts, at, op->choice, &inner) != MQ_OK)
            h5c_fail(f, object, "%s", inner.msg);
        else if (!op->choice[0] && m->named_choices && param->type == MQ_CHOICE)
            h5c_fail(f, object, "expected the name of a choice (%s), got numbers",
                     param->choices);
        else if (!op->choice[0] && mq_params_set(*opts, at, op->v, op->n, &inner) != MQ_OK)
            h5c_fail(f, object, "%s", inner.msg);
    }
    if (f->failed) {
        mq_params_free(*opts);
        *opts = NULL;
        return NULL;
    }
    return method;
}

/* The surrogate the file holds for study s: its method (a quadrature's
 * needs every point of its grid done), report and saved bytes given to
 * its load op, or a refit when the method saves nothing. */
static mq_surrogate *make_surrogate(h5c *f, const contents *c, mq_study *s,
                                    const mq_registry *reg)
{
    mq_params *opts;
    const mq_component *method = find_method(f, &c->method, "/surrogate", reg, &opts);
    if (!method)
        return NULL;
    mq_fit_report report = { sizeof report, c->condition, "" };
    if (!(isnan(c->condition) || c->condition >= 1))
        h5c_fail(f, "/surrogate: attribute condition", "expected a condition number >= 1 (or "
                 "nan: none), got %g", c->condition);
    else if (strlen(c->warning) >= sizeof report.warning)
        h5c_fail(f, "/surrogate: attribute warning", "expected at most %zu bytes, got %zu",
                 sizeof report.warning - 1, strlen(c->warning));
    else if ((method->ops.surrogate->flags & MQ_SURROGATE_QUADRATURE) &&
             (!c->w || mq_study_done(s) < c->n))
        h5c_fail(f, "/surrogate: attribute method", "'%s' fits by quadrature: expected a "
                 "quadrature design with every point done, got %s", method->name,
                 c->w ? "points that failed or did not run" : "no weights");
    snprintf(report.warning, sizeof report.warning, "%s", c->warning);
    mq_error inner;
    mq_surrogate *sur = NULL;
    if (!f->failed)
        sur = c->saved ? mq_surrogate_load(method, opts, s, c->saved, c->saved_len, &report,
                                           &inner)
                       : mq_surrogate_fit(method, opts, s, &inner); /* no save op: refitted */
    if (!f->failed && !sur)
        h5c_fail(f, "/surrogate", "%s", inner.msg);
    mq_params_free(opts);
    return sur;
}

/* Refuse a kind that does not say whether the file holds a surrogate. */
static void check_kind(h5c *f, const contents *c)
{
    if (c->kind && strcmp(c->kind, c->surrogate ? "surrogate" : "montecarlo") != 0)
        h5c_fail(f, "/: attribute kind", "expected '%s' (the file %s /surrogate), got '%s'",
                 c->surrogate ? "surrogate" : "montecarlo", c->surrogate ? "has" : "has no",
                 c->kind);
}

/* Refuse a store that does not say what /outputs keeps. */
static void check_store(h5c *f, const contents *c)
{
    const char *kept = c->moments ? "moments" : "samples";
    if (c->store && strcmp(c->store, kept) != 0)
        h5c_fail(f, "/: attribute store", "expected '%s' (the file keeps /outputs/%s), got '%s'",
                 kept, c->moments ? "moments" : "values", c->store);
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
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    h5c f = { -1, path, err, 0, 0, 0, NULL, 0 };
    f.fold = &f.digest;
    contents c;
    memset(&c, 0, sizeof c);
    open_study(&f, path, &c); /* the form: every object read and checked, */
    read_design(&f, &c);
    read_inputs(&f, &c);
    read_outputs(&f, &c);
    read_surrogate(&f, &c);
    read_info(&f, &c);
    check_digests(&f, &c);    /* the digests: a damaged file is refused as damaged, */
    if (!f.failed) {          /* then what it means */
        check_kind(&f, &c);
        check_store(&f, &c);
        check_design(&f, &c);
    }
    if (!f.failed)
        check_inputs(&f, &c);
    if (!f.failed)
        check_outputs(&f, &c);
    mq_study *s = make_study(&f, &c);
    mq_error inner;
    if (s && c.info.fingerprint && mq_study_set_fingerprint(s, c.info.fingerprint, &inner) != MQ_OK)
        h5c_fail(&f, NULL, "%s", inner.msg);
    mq_surrogate *sur = c.surrogate ? make_surrogate(&f, &c, s, reg) : NULL;
    mq_result *r = f.failed ? NULL : mq_result_new(s, sur, &inner);
    if (!f.failed && !r)
        h5c_fail(&f, NULL, "%s", inner.msg);
    if (!r)
        mq_surrogate_free(sur);
    mq_study_free(s); /* the result holds it */
    mq_params *fit_options = NULL;
    if (c.fit.name)
        c.info.fit = find_method(&f, &c.fit, "/fit", reg, &fit_options);
    c.info.fit_options = fit_options;
    if (f.file >= 0)
        H5Fclose(f.file);
    if (f.failed || !info)
        mq_study_info_free(&c.info);
    else
        *info = c.info;
    memset(&c.info, 0, sizeof c.info);
    free_contents(&c);
    if (f.failed) {
        mq_result_free(r);
        return NULL;
    }
    return r;
}
