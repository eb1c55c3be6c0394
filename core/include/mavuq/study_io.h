/*
 * study_io.h - study files: results saved in HDF5. Part of <mavuq/uq.h>.
 */
#ifndef MAVUQ_STUDY_IO_H
#define MAVUQ_STUDY_IO_H

#include "mavuq/mavuq.h"
#include "mavuq/result.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The newest layout version of the study files this build writes (1: a
 * study of samples; 2: one of moments only, /outputs/moments in place of
 * /outputs/values); it reads versions 1 to this one. */
#define MQ_STUDY_FORMAT 2

/* The deflate level of study files when the caller gives none
 * (mq_result_save with info NULL, r:save without compression): the level
 * whose files are within a few percent of level 9's at a fraction of its
 * time (mavuq(7), STUDY FILES). */
#define MQ_STUDY_COMPRESSION 1

/* What a study file says besides its result: what made the samples
 * (description), and for a shard of an ensemble, which one it is (shard
 * of shards, from 1; shards 0 for a whole ensemble) and the fit to make
 * once the shards are merged (fit NULL: none, Monte Carlo); for a
 * checkpoint, the text of the models and settings its samples ran with
 * (fingerprint, NULL: none), which a resumed ensemble must match. On
 * saving, compression is the deflate level of the datasets: 0 (none: the
 * values stored as they are) to 9 (the smallest files),
 * MQ_STUDY_COMPRESSION the default; loading sets it to 0. precision is
 * how many bits of its mantissa each sample's value keeps: 0 or 52, every
 * one (the values as they are, the default); 1 to 51 rounds each to the
 * nearest number of that many bits (ties away from zero), within 2^-(p+1)
 * of itself, so that deflate shrinks the bits let go: a smaller file whose
 * samples are no longer the study's own. The design, the inputs, the
 * moments and a surrogate are kept whole. Loading sets it to the file's. */
typedef struct {
    const char *description;
    const mq_component *fit;
    const mq_params *fit_options;
    int shard, shards;
    const char *fingerprint;
    int compression;
    int precision;
} mq_study_info;

/* Save r in the HDF5 file at path, whole or not at all (written beside it,
 * then renamed over it): its design, inputs, outputs and failures, its
 * surrogate (method, options, state, expansion), what info says (may be
 * NULL: MQ_STUDY_COMPRESSION and nothing else) and the versions. Refuses
 * a compression outside 0 to 9. mavuq(7), STUDY FILES, gives the layout. */
MQ_API mq_errcode mq_result_save(const mq_result *r, const char *path, const mq_study_info *info,
                                 mq_error *err);
/* The result saved at path, its surrogate's method found in reg (a method
 * without save and load ops refitted to the samples); into *info (may be
 * NULL) what the file says, the caller's to give back with
 * mq_study_info_free. Refuses, saying what: a file that is not a study,
 * one of a newer format version, and a damaged one (checksums of every
 * dataset and of the metadata). */
MQ_API mq_result *mq_result_load(const char *path, const mq_registry *reg, mq_study_info *info,
                                 mq_error *err);
/* Free what mq_result_load put in info (its description and fit options). */
MQ_API void mq_study_info_free(mq_study_info *info);

#ifdef __cplusplus
}
#endif

#endif
