/*
 * study.h - studies: outputs at every point of a design. Part of
 * <mavuq/uq.h>.
 */
#ifndef MAVUQ_STUDY_H
#define MAVUQ_STUDY_H

#include "mavuq/design.h"
#include "mavuq/dist.h"
#include "mavuq/mavuq.h"
#include "mavuq/statistics.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The outputs of n samples in d germ dimensions: nseries series of ntimes
 * values (channels over time) and nscalars scalars (metrics); output index
 * s ntimes + k for series s at time k, nseries ntimes + m for scalar m. A
 * sample is pending, done, or failed with a reason. A study knows its
 * stochastic space, and is shared by the results made from it: it is
 * freed with its last reference. */
typedef struct mq_study mq_study;

/* The shape of a study: its outputs, their units (NULL for none) and its
 * inputs (d distributions and names, NULL names: x1, x2, ...; the
 * correlation of their Gaussian copula, NULL for independent inputs). */
typedef struct {
    int ntimes;
    const double *times;
    int nseries;
    const char *const *series_names;
    const char *const *series_units;
    int nscalars;
    const char *const *scalar_names;
    const char *const *scalar_units;
    const mq_dist *inputs;
    const char *const *input_names;
    const double *correlation;
} mq_study_shape;

/* The most bytes of outputs a study may hold (8 GiB): the limit every
 * ensemble, merge, join and load of libmavuq applies. */
#define MQ_STUDY_MAX_BYTES (8.0 * (1 << 30))

/* A study of the design's points with every sample pending; what shape
 * points to is copied. NULL with err when two inputs have the same name
 * (naming both), when out of memory, or when the outputs would take more
 * than max_bytes (the error gives the estimate). */
MQ_API mq_study *mq_study_new(const mq_design *design, const mq_study_shape *shape,
                              double max_bytes, mq_error *err);
/* A new study of a's samples followed by b's (done, failed or pending as
 * they are), of the same shape, inputs and sampling design kind: an
 * enriched design. NULL with err naming what differs, or when the outputs
 * would take more than max_bytes. */
MQ_API mq_study *mq_study_join(const mq_study *a, const mq_study *b, double max_bytes,
                               mq_error *err);
/* Copy the n samples of part (done or failed; pending ones stay as they
 * are) into samples lo .. lo + n - 1 of to, a study of the same outputs
 * and inputs whose points there are part's; err names what differs. */
MQ_API mq_errcode mq_study_copy_samples(mq_study *to, int lo, const mq_study *part,
                                        mq_error *err);
/* A study of design whose samples lo .. lo + n - 1 are those of part (a
 * study of those n points of it: a shard), the others pending. NULL with
 * err when part's points are not the design's there. */
MQ_API mq_study *mq_study_place(const mq_study *part, const mq_design *design, int lo,
                                double max_bytes, mq_error *err);
/* A study of the design of a and b (the same points, outputs and inputs)
 * holding each sample either has, done or failed: shards made whole. NULL
 * with err naming what differs, or a sample done in both with other
 * outputs. */
MQ_API mq_study *mq_study_merge(const mq_study *a, const mq_study *b, double max_bytes,
                                mq_error *err);
/* Another reference to s (returned). References are taken and dropped by
 * one thread at a time. */
MQ_API mq_study *mq_study_retain(mq_study *s);
/* Drop a reference; the last frees the study. NULL is allowed. */
MQ_API void mq_study_free(mq_study *s);
/* Store sample i's nout outputs (thread-safe for distinct i). */
MQ_API void mq_study_set(mq_study *s, int i, const double *outputs);
/* Mark sample i failed with a reason (copied; thread-safe for distinct i). */
MQ_API void mq_study_fail(mq_study *s, int i, const char *reason);
MQ_API int mq_study_samples(const mq_study *s);
MQ_API int mq_study_dim(const mq_study *s);
MQ_API const mq_space *mq_study_space(const mq_study *s);
/* The germ point of sample i (NULL for a study of moments that keeps no
 * points). */
MQ_API const double *mq_study_point(const mq_study *s, int i);
MQ_API int mq_study_times(const mq_study *s);
MQ_API double mq_study_time(const mq_study *s, int k);
/* Output time t as messages give it, into buf: mq_format_time at the
 * smallest spacing of the output times, so that two of them never print
 * alike. */
MQ_API void mq_study_format_time(const mq_study *s, double t, char *buf, size_t len);
MQ_API int mq_study_series(const mq_study *s);
MQ_API const char *mq_study_series_name(const mq_study *s, int j);
MQ_API int mq_study_scalars(const mq_study *s);
MQ_API const char *mq_study_scalar_name(const mq_study *s, int j);
/* The unit of series or scalar output name ("" when it has none). */
MQ_API const char *mq_study_unit(const mq_study *s, const char *name);
MQ_API int mq_study_outputs(const mq_study *s);
/* Find the series or scalar named name: *series is 1 for a series, 0 for a
 * scalar, *index its number. MQ_ERR_NOTFOUND with a suggestion otherwise. */
MQ_API mq_errcode mq_study_find(const mq_study *s, const char *name, int *series, int *index,
                                mq_error *err);
/* The output time nearest t (index), or an error naming t when t lies
 * outside the recorded times by more than one output period. */
MQ_API mq_errcode mq_study_time_index(const mq_study *s, double t, int *k, mq_error *err);
/* The design's name ("lhs", ...) as given to mq_study_set_design_name
 * ("" before: mq_result_save then calls the points "data", the caller's;
 * a weighted design must be named), and its weights (NULL for sampling
 * designs). */
MQ_API void mq_study_set_design_name(mq_study *s, const char *name);
MQ_API const char *mq_study_design_name(const mq_study *s);
MQ_API const double *mq_study_weights(const mq_study *s);
/* 0 pending, 1 done, -1 failed; the reason of a failed sample. */
MQ_API int mq_study_state(const mq_study *s, int i);
MQ_API const char *mq_study_reason(const mq_study *s, int i);
/* How many samples are done, and how many are pending (not run: an
 * interrupted ensemble). */
MQ_API int mq_study_done(const mq_study *s);
MQ_API int mq_study_pending(const mq_study *s);
/* Output o of the done samples, in sample order, into y (room for n);
 * returns how many. */
MQ_API int mq_study_column(const mq_study *s, int o, double *y);
/* Output o of sample i (meaningful when the sample is done). */
MQ_API double mq_study_value(const mq_study *s, int i, int o);
/* 1 when no done sample's output o lies beyond the threshold (above it
 * for above = 1, else below): a surrogate's answer there is its
 * extrapolation; else 0. */
MQ_API int mq_study_none_beyond(const mq_study *s, int o, int above, double threshold);

/* A study that keeps, instead of each sample's outputs, their moments
 * (mq_moments, one per output): its samples are run in pieces of whole
 * blocks of MQ_MOMENTS_BLOCK, and each piece, a study of those points,
 * folded into it in sample order. Its memory for outputs does not grow
 * with the samples; a state byte per sample is kept, the design's points
 * too unless design->xi is NULL (then mq_study_point gives NULL, and a
 * piece's points are taken as they come), and failures' reasons. mq_study_column gives no value
 * of it, and mq_study_value NAN. */
MQ_API mq_study *mq_study_new_moments(const mq_design *design, const mq_study_shape *shape,
                                      mq_error *err);
/* A study of design (pending) with the outputs, inputs and design name of
 * s, keeping its samples (samples non-zero) or their moments. NULL with
 * err when the points have another dimension, or out of memory. */
MQ_API mq_study *mq_study_like(const mq_study *s, const mq_design *design, int samples,
                               mq_error *err);
/* Whether s keeps its samples' outputs (not moments only). */
MQ_API int mq_study_keeps_samples(const mq_study *s);
/* MQ_OK when s keeps its samples; otherwise an error saying that `what`
 * (a query) needs them. */
MQ_API mq_errcode mq_study_need_samples(const mq_study *s, const char *what, mq_error *err);
/* Fold piece, a study that keeps its samples, of the points lo .. lo + n -
 * 1 of the moments study s, into s: its done samples' moments, block by
 * block, and every sample's state. lo must be where the last fold ended (0
 * first), and n a multiple of MQ_MOMENTS_BLOCK unless the piece ends the
 * design; err names what differs. */
MQ_API mq_errcode mq_study_fold(mq_study *s, int lo, const mq_study *piece, mq_error *err);
/* The samples folded into s so far (all of them for a study that keeps
 * its samples). */
MQ_API int mq_study_folded(const mq_study *s);
/* The moments of output o over the done samples: for a study that keeps
 * its samples, their blocks of sample indices 0 .. MQ_MOMENTS_BLOCK - 1,
 * ... merged in order, each over its done samples; for a moments study,
 * those folded. Both give the same bits for the same done samples. */
MQ_API void mq_study_moments(const mq_study *s, int o, mq_moments *out);
/* Give the moments study s the moments m (its nout outputs') of its
 * first `folded` samples: a study read back from a file. */
MQ_API void mq_study_set_moments(mq_study *s, int folded, const mq_moments *m);

#ifdef __cplusplus
}
#endif

#endif
