/*
 * checkpoint.c - ensembles that survive their process: an ensemble with a
 * checkpoint saves its done samples to a study file every few seconds,
 * when it is interrupted and when it ends; the same ensemble, started
 * again after the process was killed, takes them from the file and runs
 * only the others, and ends bit for bit where an uninterrupted run ends
 * (each sample runs with its own random stream, at its index).
 *
 * A checkpoint is a regular file: a pipe or a device is refused before
 * anything opens it (the open of a pipe would wait for a writer). It is
 * refused, naming the difference, when it holds another design (other
 * points: another seed, sample count or design kind), other inputs or
 * outputs, or was made by another ensemble: the file keeps the engine's
 * fingerprint of the models, parameters, settings, channels and seed, in
 * its checked metadata.
 */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "checkpoint.h"
#include "mavuq/engine.h"
#include "message.h"

/* MQ_OK when the checkpoint's study s (its fingerprint `theirs`) is of the
 * ensemble of study (fingerprint `ours`). */
static mq_errcode same_ensemble(const char *path, const mq_study *s, const char *theirs,
                                const mq_study *study, const char *ours, mq_error *err)
{
    if (!theirs || strcmp(theirs, ours) != 0) {
        char here[160], there[160];
        mq_text_first_difference(ours, theirs ? theirs : "", here, there, sizeof here);
        return mq_error_set(err, MQ_ERR_INVALID, "checkpoint '%s' was made by another "
                            "ensemble: here '%s', there '%s'", path, here, there);
    }
    int n = mq_study_samples(study), d = mq_study_dim(study);
    if (mq_study_samples(s) != n || mq_study_dim(s) != d)
        return mq_error_set(err, MQ_ERR_INVALID, "checkpoint '%s' holds %d samples of %d "
                            "inputs, this ensemble %d of %d", path, mq_study_samples(s),
                            mq_study_dim(s), n, d);
    for (int i = 0; i < n; i++)
        if (memcmp(mq_study_point(s, i), mq_study_point(study, i), sizeof(double) * (size_t)d))
            return mq_error_set(err, MQ_ERR_INVALID, "checkpoint '%s': the point of sample %d "
                                "differs: another design or seed", path, i + 1);
    return MQ_OK;
}

mq_errcode checkpoint_resume(const char *path, mq_study *study, const char *fingerprint,
                             int *resumed, mq_error *err)
{
    *resumed = 0;
    struct stat st;
    if (stat(path, &st) != 0)
        return MQ_OK; /* nothing to resume */
    if (!S_ISREG(st.st_mode))
        return mq_error_set(err, MQ_ERR_INVALID, "checkpoint: expected a regular file for a "
                            "study, got '%s', %s", path, S_ISFIFO(st.st_mode)  ? "a pipe"
                                                   : S_ISDIR(st.st_mode) ? "a directory"
                                                                         : "a device or a socket");
    mq_study_info info;
    mq_error inner;
    mq_result *r = mq_result_load(path, NULL, &info, &inner);
    if (!r)
        return mq_error_set(err, inner.code, "checkpoint: %s", inner.msg);
    const mq_study *s = mq_result_study(r);
    mq_errcode rc = same_ensemble(path, s, info.fingerprint, study, fingerprint, err);
    if (rc == MQ_OK && (rc = mq_study_copy_samples(study, 0, s, &inner)) != MQ_OK)
        mq_error_set(err, rc, "checkpoint '%s': %s", path, inner.msg);
    *resumed = rc == MQ_OK ? mq_study_samples(s) - mq_study_pending(s) : 0;
    mq_study_info_free(&info);
    mq_result_free(r);
    return rc;
}

mq_errcode checkpoint_save(const char *path, mq_study *study, const char *fingerprint,
                           mq_error *err)
{
    mq_study_info info = { "a checkpoint of an ensemble", NULL, NULL, 0, 0, fingerprint,
                           MQ_STUDY_COMPRESSION, 0 };
    mq_error inner;
    mq_result *r = mq_result_new(study, NULL, &inner);
    mq_errcode rc = r ? mq_result_save(r, path, &info, &inner) : inner.code;
    mq_result_free(r);
    if (rc != MQ_OK)
        return mq_error_set(err, rc, "checkpoint: %s", inner.msg);
    return MQ_OK;
}
