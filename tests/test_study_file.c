/*
 * test_study_file.c - study files read by HDF5 itself, as another program
 * reads them: /outputs/values and /design/points hold the study's numbers
 * (NaN for a sample not done), /outputs/state its states; and what the
 * loader refuses: a file written by a newer format version (the attribute
 * rewritten here through HDF5) and an HDF5 file that is no study; and a
 * save into a missing directory or over a directory.
 */
#include <hdf5.h>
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
    mq_study_info info = { "a test", NULL, NULL, 0, 0, NULL };
    CHECK(mq_result_save(r, path, &info, &err) == MQ_OK, "%s", err.msg);

    /* another program's view */
    double values[N * (T + 1)], points[N * D], state[N];
    fixture_read_doubles(path, "/outputs/values", values);
    fixture_read_doubles(path, "/design/points", points);
    fixture_read_doubles(path, "/outputs/state", state);
    for (int i = 0; i < N; i++) {
        CHECK(state[i] == mq_study_state(s, i), "state %d: %g", i, state[i]);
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

    mq_result_free(r);
    mq_study_free(s);
    remove(path);
    remove(plain);
    remove(dir);
    return check_report("test_study_file");
}
