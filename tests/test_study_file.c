/*
 * test_study_file.c - study files read by HDF5 itself, as another program
 * reads them: /outputs/values and /design/points hold the study's numbers
 * (NaN for a sample not done), /outputs/state its states by name, the
 * datasets shuffled, deflated at the level asked and checksummed, a large
 * matrix in chunks of at most 1 MiB cut across both of its dimensions;
 * every compression level from 0 to 9 loads back bit for bit (a study
 * whose outputs are noise, zeros, held values and smooth ones), and a
 * file saved while an interrupt is raised is whole; values kept to fewer
 * bits of mantissa each within half their last kept bit of the value
 * saved, the bits let go zero, the file smaller as they go and the
 * precision said by the file, and every bit kept at 0 and 52; and what
 * the loader refuses: a file written by a newer format version (the
 * attribute rewritten here through HDF5) and an HDF5 file that is no
 * study; and a save into a missing directory or over a directory, or at
 * a compression level that is none, or a precision that is none.
 */
#include <hdf5.h>
#include <signal.h>
#include <stdint.h>
#include <stdlib.h>

#include "check.h"
#include "mavuq/uq.h"
#include "study_fixture.h"

enum { N = FIXTURE_N, D = FIXTURE_D, T = FIXTURE_T };

static void set_version(const char *path, int version)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    hid_t a = H5Aopen(f, "format_version", H5P_DEFAULT);
    CHECK(a >= 0 && H5Awrite(a, H5T_NATIVE_INT, &version) >= 0, "rewrite format_version");
    H5Aclose(a);
    H5Fclose(f);
}

/* The states of the file at path, /outputs/state, as the strings another
 * program reads: n names into names (16 bytes each). */
static void read_states(const char *path, int n, char names[][16])
{
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t set = H5Dopen2(f, "/outputs/state", H5P_DEFAULT), t = H5Dget_type(set);
    size_t len = H5Tget_size(t);
    CHECK(H5Tget_class(t) == H5T_STRING && H5Tget_cset(t) == H5T_CSET_UTF8 && len < 16,
          "/outputs/state: UTF-8 strings");
    char *raw = calloc((size_t)n, len);
    CHECK(H5Dread(set, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, raw) >= 0, "read /outputs/state");
    for (int i = 0; i < n; i++) {
        memcpy(names[i], raw + (size_t)i * len, len);
        names[i][len] = '\0';
    }
    free(raw);
    H5Tclose(t);
    H5Dclose(set);
    H5Fclose(f);
}

/* The filters of dataset name of the file at path (H5Z_FILTER_* ids, in
 * order, into ids; deflate's level into *level), their count returned;
 * its chunk shape into chunk. */
static int filters_of(const char *path, const char *name, H5Z_filter_t ids[8], unsigned *level,
                      hsize_t chunk[2])
{
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t set = H5Dopen2(f, name, H5P_DEFAULT), dcpl = H5Dget_create_plist(set);
    int n = H5Pget_nfilters(dcpl);
    for (int i = 0; i < n && i < 8; i++) {
        unsigned flags, values[8];
        size_t nvalues = 8;
        ids[i] = H5Pget_filter2(dcpl, (unsigned)i, &flags, &nvalues, values, 0, NULL, NULL);
        if (ids[i] == H5Z_FILTER_DEFLATE)
            *level = values[0];
    }
    chunk[0] = chunk[1] = 0;
    H5Pget_chunk(dcpl, 2, chunk);
    H5Pclose(dcpl);
    H5Dclose(set);
    H5Fclose(f);
    return n;
}

/* A study of 300 samples of a series of 2000 times, the kinds of values
 * recorded channels hold, by sample i and time k: noise in every bit (a
 * state's low mantissa bytes), zeros, a value held over 3 times (an MPC's
 * command) and a smooth one. */
static mq_result *wide_result(void)
{
    enum { SAMPLES = 300, TIMES = 2000 };
    mq_dist in[1] = { { MQ_DIST_NORMAL, 0, 1, 0, 0, MQ_GERM_NORMAL } };
    mq_germ g[1] = { MQ_GERM_NORMAL };
    mq_error err;
    mq_design d;
    CHECK(mq_design_sample(MQ_DESIGN_MC, g, 1, SAMPLES, 5, &d, &err) == MQ_OK, "%s", err.msg);
    static double times[TIMES];
    for (int k = 0; k < TIMES; k++)
        times[k] = 0.01 * k;
    const char *series[1] = { "x" };
    mq_study_shape shape = { TIMES, times, 1, series, NULL, 0, NULL, NULL, in, NULL, NULL };
    mq_study *s = mq_study_new(&d, &shape, 1e9, &err);
    CHECK(s != NULL, "%s", err.msg);
    static double y[TIMES];
    uint64_t state = 88172645463325252u;
    for (int i = 0; i < SAMPLES; i++) {
        for (int k = 0; k < TIMES; k++) {
            state ^= state << 13, state ^= state >> 7, state ^= state << 17; /* xorshift64 */
            double noise = (double)(state >> 11) / 9007199254740992.0;
            y[k] = k < 500 ? noise : k < 1000 ? 0 : k < 1500 ? (k / 3) * 0.7 + i
                                                             : sin(0.01 * k + i);
        }
        mq_study_set(s, i, y);
    }
    mq_design_free(&d);
    mq_result *r = mq_result_new(s, NULL, &err);
    mq_study_free(s);
    return r;
}

/* Save r at level, load it back and compare its values byte for byte. */
static void round_trip(mq_result *r, const char *path, int level)
{
    const mq_study *s = mq_result_study(r);
    int n = mq_study_samples(s), nout = mq_study_outputs(s);
    mq_error err;
    mq_study_info info = { "levels", NULL, NULL, 0, 0, NULL, level, 0 };
    CHECK(mq_result_save(r, path, &info, &err) == MQ_OK, "level %d: %s", level, err.msg);
    mq_result *back = mq_result_load(path, NULL, NULL, &err);
    CHECK(back != NULL, "level %d: %s", level, back ? "" : err.msg);
    if (!back)
        return;
    const mq_study *t = mq_result_study(back);
    int same = mq_study_samples(t) == n && mq_study_outputs(t) == nout;
    for (int i = 0; same && i < n; i++)
        for (int o = 0; same && o < nout; o++) {
            double a = mq_study_value(s, i, o), b = mq_study_value(t, i, o);
            same = memcmp(&a, &b, sizeof a) == 0;
        }
    CHECK(same, "level %d: the values loaded are not the values saved", level);
    mq_result_free(back);
}

/* Save r at every compression level, load it back and compare its values
 * byte for byte; the filters each level gives. */
static void every_level(mq_result *r, const char *path)
{
    const mq_study *s = mq_result_study(r);
    int n = mq_study_samples(s), nout = mq_study_outputs(s);
    for (int level = 0; level <= 9; level++) {
        round_trip(r, path, level);
        H5Z_filter_t ids[8];
        unsigned deflate = 0;
        hsize_t chunk[2];
        int k = filters_of(path, "/outputs/values", ids, &deflate, chunk);
        if (level == 0)
            CHECK(k == 1 && ids[0] == H5Z_FILTER_FLETCHER32, "level 0: a checksum alone");
        else
            CHECK(k == 3 && ids[0] == H5Z_FILTER_SHUFFLE && ids[1] == H5Z_FILTER_DEFLATE &&
                      ids[2] == H5Z_FILTER_FLETCHER32 && deflate == (unsigned)level,
                  "level %d: shuffle, deflate %u, checksum (%d filters)", level, deflate, k);
        /* 300 x 2000 float64, 4.6 MiB: chunks of at most 1 MiB across both dimensions */
        CHECK(chunk[0] < (hsize_t)n && chunk[1] < (hsize_t)nout &&
                  chunk[0] * chunk[1] * 8 <= (1 << 20) && chunk[0] * chunk[1] * 8 > (1 << 19),
              "level %d: chunks of %llu x %llu", level, (unsigned long long)chunk[0],
              (unsigned long long)chunk[1]);
    }
}

/* Save r keeping `bits` bits of each value's mantissa and load it back:
 * each value within 2^-(bits+1) of its magnitude of the one saved (a zero
 * stays one), the bits below the kept ones zero, the file's precision
 * `bits` (0 in the info: every bit, for 52). Returns the file's size. */
static long kept_bits(mq_result *r, const char *path, int bits)
{
    const mq_study *s = mq_result_study(r);
    int n = mq_study_samples(s), nout = mq_study_outputs(s);
    mq_error err;
    mq_study_info info = { "bits", NULL, NULL, 0, 0, NULL, MQ_STUDY_COMPRESSION, bits }, got;
    CHECK(mq_result_save(r, path, &info, &err) == MQ_OK, "%d bits: %s", bits, err.msg);
    mq_result *back = mq_result_load(path, NULL, &got, &err);
    CHECK(back != NULL, "%d bits: %s", bits, back ? "" : err.msg);
    if (!back)
        return 0;
    CHECK(got.precision == (bits == 52 ? 0 : bits), "%d bits: the file says %d", bits,
          got.precision);
    mq_study_info_free(&got);
    const mq_study *t = mq_result_study(back);
    uint64_t low = bits >= 52 ? 0 : (UINT64_C(1) << (52 - bits)) - 1;
    int far = 0, dirty = 0;
    for (int i = 0; i < n; i++)
        for (int o = 0; o < nout; o++) {
            double a = mq_study_value(s, i, o), b = mq_study_value(t, i, o);
            uint64_t u;
            memcpy(&u, &b, sizeof u);
            far += !(fabs(b - a) <= ldexp(fabs(a), -(bits + 1)));
            dirty += (u & low) != 0;
        }
    CHECK(far == 0 && dirty == 0, "%d bits: %d values beyond half the last kept bit, %d with "
          "bits below it", bits, far, dirty);
    mq_result_free(back);
    FILE *fp = fopen(path, "rb");
    long size = fp && fseek(fp, 0, SEEK_END) == 0 ? ftell(fp) : 0;
    if (fp)
        fclose(fp);
    return size;
}

/* Fewer bits kept, smaller files; 52 the values as they are. */
static void every_precision(mq_result *r, const char *path)
{
    static const int bits[] = { 52, 40, 24, 12, 1 };
    long last = 0;
    for (int k = 0; k < 5; k++) {
        long size = kept_bits(r, path, bits[k]);
        CHECK(k == 0 || size < last, "%d bits: %ld bytes, %d bits %ld", bits[k], size,
              bits[k - (k > 0)], last);
        last = size;
    }
    round_trip(r, path, MQ_STUDY_COMPRESSION); /* precision 0: every bit */
}

int main(void)
{
    char dir[] = "/tmp/mavuq_study_XXXXXX";
    CHECK(mkdtemp(dir) != NULL, "a temporary directory");
    char path[64], plain[64];
    snprintf(path, sizeof path, "%s/s.h5", dir);
    snprintf(plain, sizeof plain, "%s/plain.h5", dir);
    mq_study *s;
    mq_result *r = fixture_montecarlo(&s);
    mq_error err;
    mq_study_info info = { "a test", NULL, NULL, 0, 0, NULL, MQ_STUDY_COMPRESSION, 0 };
    CHECK(mq_result_save(r, path, &info, &err) == MQ_OK, "%s", err.msg);

    /* another program's view: sample 2 failed, 4 pending (fixture_montecarlo) */
    double values[N * (T + 1)], points[N * D];
    char state[N][16];
    fixture_read_doubles(path, "/outputs/values", values);
    fixture_read_doubles(path, "/design/points", points);
    read_states(path, N, state);
    for (int i = 0; i < N; i++) {
        const char *want = i == 2 ? "failed" : i == 4 ? "pending" : "done";
        CHECK(strcmp(state[i], want) == 0, "state %d: '%s', expected '%s'", i, state[i], want);
        for (int k = 0; k < D; k++)
            CHECK(points[i * D + k] == mq_study_point(s, i)[k], "point %d", i);
        for (int o = 0; o < T + 1; o++) {
            double want = mq_study_state(s, i) == 1 ? mq_study_value(s, i, o) : NAN;
            double got = values[i * (T + 1) + o];
            CHECK(got == want || (isnan(got) && isnan(want)), "value %d %d: %g", i, o, got);
        }
    }

    /* the loaded study: states, reasons, values */
    mq_study_info got;
    mq_result *back = mq_result_load(path, NULL, &got, &err);
    CHECK(back != NULL, "%s", err.msg);
    if (back) {
        mq_study *t = mq_result_study(back);
        CHECK(strcmp(got.description, "a test") == 0 && got.shards == 0 && !got.fit,
              "description '%s'", got.description);
        CHECK(mq_study_state(t, 2) == -1 && strcmp(mq_study_reason(t, 2), "a reason") == 0,
              "the failure and its reason");
        CHECK(mq_study_state(t, 4) == 0, "the pending sample");
        CHECK(strcmp(mq_study_unit(t, "y"), "m") == 0 && strcmp(mq_study_unit(t, "m"), "") == 0,
              "units");
        CHECK(strcmp(mq_study_design_name(t), mq_study_design_name(s)) == 0, "design name");
        mq_study_info_free(&got);
        mq_result_free(back);
    }

    /* a newer format version */
    set_version(path, MQ_STUDY_FORMAT + 1);
    CHECK(mq_result_load(path, NULL, NULL, &err) == NULL, "a newer version loaded");
    CHECK_CONTAINS(err.msg, "written by a newer one");
    char newer[32];
    snprintf(newer, sizeof newer, "format version %d", MQ_STUDY_FORMAT + 1);
    CHECK_CONTAINS(err.msg, newer);

    /* an HDF5 file that is no study */
    hid_t f = H5Fcreate(plain, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
    CHECK(mq_result_load(plain, NULL, NULL, &err) == NULL, "a plain HDF5 file loaded");
    CHECK_CONTAINS(err.msg, "expected a mavuq study file");

    /* saves refused */
    char missing[80];
    snprintf(missing, sizeof missing, "%s/no/such/dir.h5", dir);
    CHECK(mq_result_save(r, missing, NULL, &err) != MQ_OK, "saved into a missing directory");
    CHECK(mq_result_save(r, dir, NULL, &err) != MQ_OK, "saved over a directory");
    for (int level = -1; level <= 10; level += 11) {
        mq_study_info bad = { "a test", NULL, NULL, 0, 0, NULL, level, 0 };
        char given[32];
        snprintf(given, sizeof given, "got %d", level);
        CHECK(mq_result_save(r, path, &bad, &err) != MQ_OK, "saved at level %d", level);
        CHECK_CONTAINS(err.msg, "compression: expected a deflate level from 0 (none) to 9");
        CHECK_CONTAINS(err.msg, given);
    }
    for (int bits = -1; bits <= 53; bits += 54) {
        mq_study_info bad = { "a test", NULL, NULL, 0, 0, NULL, MQ_STUDY_COMPRESSION, bits };
        char given[32];
        snprintf(given, sizeof given, "got %d", bits);
        CHECK(mq_result_save(r, path, &bad, &err) != MQ_OK, "saved at precision %d", bits);
        CHECK_CONTAINS(err.msg, "precision: expected the mantissa bits each sample's value "
                       "keeps, 1 to 52");
        CHECK_CONTAINS(err.msg, given);
    }

    /* every level, bit for bit */
    mq_result *wide = wide_result();
    every_level(wide, path);
    every_precision(wide, path);
    /* saved whole while an interrupt is raised (an ensemble's checkpoint on
     * Ctrl-C): the parallel loops it stops are finished on one thread */
    static volatile sig_atomic_t raised = 1;
    mq_parallel_interrupt(&raised);
    round_trip(wide, path, MQ_STUDY_COMPRESSION);
    mq_parallel_interrupt(NULL);
    mq_result_free(wide);

    mq_result_free(r);
    mq_study_free(s);
    remove(path);
    remove(plain);
    remove(dir);
    return check_report("test_study_file");
}
