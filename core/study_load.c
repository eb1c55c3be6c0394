/*
 * study_load.c - a result read back from a study file (study_file.h).
 *
 * A study file is untrusted input (shards from a cluster, a colleague's
 * results, a checkpoint from another run): the loader first reads every
 * object through h5_checked.c's checks of its form, then checks the
 * digests, so that a damaged file is refused as damaged, and only then
 * what the file means (study_meaning.c: design against method, weights,
 * names by the API's rule, states and reasons, moments that samples can
 * have; germs within their support here) before a study is made of it.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "h5_checked.h"
#include "study_contents.h"
#include "mavuq/engine.h"
#include "study_file.h"
#include "study_row.h"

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
        c->xi = h5c_block(f, (size_t)c->n * (size_t)c->d, sizeof(double));
        read_numbers(f, g, "points", (hsize_t)c->n, (hsize_t)c->d, c->xi);
    }
    if (h5c_exists(f, g, "weights", 1, "a dataset") > 0) {
        c->w = h5c_block(f, (size_t)c->n, sizeof(double));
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
    c->params = h5c_block(f, 4 * (size_t)d, sizeof(double));
    read_numbers(f, g, "parameters", (hsize_t)d, 4, c->params);
    if (h5c_exists(f, g, "correlation", 1, "a dataset") > 0) {
        c->R = h5c_block(f, (size_t)d * (size_t)d, sizeof(double));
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
        c->tables[k] = h5c_block(f, (size_t)dims[0], sizeof(double));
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
    c->times = h5c_block(f, (size_t)c->nt, sizeof(double));
    read_numbers(f, g, "times", (hsize_t)c->nt, H5C_VECTOR, c->times);
    c->series = h5c_read_strings(f, g, "series", c->ns);
    c->series_units = h5c_read_strings(f, g, "series_units", c->ns);
    c->scalars = h5c_read_strings(f, g, "scalars", c->nm);
    c->scalar_units = h5c_read_strings(f, g, "scalar_units", c->nm);
    c->Y = h5c_block(f, (size_t)rows * (size_t)c->nout, sizeof(double));
    if (c->moments)
        read_numbers(f, g, "moments", (hsize_t)c->nout, MOMENT_COLUMNS, c->Y);
    else
        read_numbers(f, g, "values", (hsize_t)c->n, (hsize_t)c->nout, c->Y);
    c->state = h5c_block(f, (size_t)c->n, 1);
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
    m->options = h5c_block(f, (size_t)info.nlinks, sizeof(option));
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
        c->saved = h5c_block(f, c->saved_len, 1);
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
    if (h5c_attr_int(f, f->file, "/", "precision", 1, 1, 51, &info->precision) <= 0)
        info->precision = 0; /* every bit */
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
    if (!f.failed)            /* then what it means */
        study_check_meaning(&f, &c);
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
