/* study_fixture.h - what the study file tests share: a Monte Carlo result
 * with a failed and a pending sample, and a dataset of a file read by
 * HDF5 itself, as another program reads it. */
#ifndef MQ_STUDY_FIXTURE_H
#define MQ_STUDY_FIXTURE_H

#include <hdf5.h>

#include "check.h"
#include "mavuq/uq.h"

/* Samples, inputs and times of fixture_montecarlo. */
enum { FIXTURE_N = 7, FIXTURE_D = 2, FIXTURE_T = 3 };

/* A result of FIXTURE_N LHS samples of a normal and a uniform input, with
 * the series y (unit m) of FIXTURE_T times and the scalar m: sample 2
 * failed ("a reason"), 4 pending, the others done; its study into *out
 * (a reference of the caller's). */
static inline mq_result *fixture_montecarlo(mq_study **out)
{
    mq_dist in[FIXTURE_D] = { { MQ_DIST_NORMAL, 1, 2, 0, 0, MQ_GERM_NORMAL },
                              { MQ_DIST_UNIFORM, 0, 1, 0, 0, MQ_GERM_NORMAL } };
    mq_germ g[FIXTURE_D] = { MQ_GERM_NORMAL, MQ_GERM_UNIFORM };
    mq_error err;
    mq_design d;
    CHECK(mq_design_sample(MQ_DESIGN_LHS, g, FIXTURE_D, FIXTURE_N, 3, &d, &err) == MQ_OK, "%s",
          err.msg);
    const char *series[1] = { "y" }, *scalars[1] = { "m" }, *units[1] = { "m" };
    double times[FIXTURE_T] = { 0, 0.5, 1 };
    mq_study_shape shape = { FIXTURE_T, times, 1, series, units, 1, scalars, NULL, in, NULL, NULL };
    mq_study *s = mq_study_new(&d, &shape, 1e9, &err);
    CHECK(s != NULL, "%s", err.msg);
    for (int i = 0; i < FIXTURE_N; i++) {
        const double *xi = mq_study_point(s, i);
        double y[FIXTURE_T + 1] = { xi[0], xi[0] + xi[1], xi[0] * xi[1], 10 * i };
        if (i == 2)
            mq_study_fail(s, i, "a reason");
        else if (i != 4) /* 4 stays pending */
            mq_study_set(s, i, y);
    }
    mq_study_set_design_name(s, "lhs");
    mq_design_free(&d);
    *out = s;
    return mq_result_new(s, NULL, &err);
}

/* Read dataset name of the file at path as doubles (all of them) into v. */
static inline void fixture_read_doubles(const char *path, const char *name, double *v)
{
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t set = H5Dopen2(f, name, H5P_DEFAULT);
    CHECK(set >= 0 && H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v) >= 0,
          "read %s", name);
    H5Dclose(set);
    H5Fclose(f);
}

#endif
