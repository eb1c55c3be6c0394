/* checkpoint.h - an ensemble's samples saved to a study file and resumed
 * from it (core-private, for the engine). */
#ifndef MQ_CHECKPOINT_H
#define MQ_CHECKPOINT_H

#include "mavuq/uq.h"

/* Take into study (every sample pending) the samples the checkpoint at
 * path holds, when there is one: *resumed says how many. Refused, naming
 * the difference: a file that is not a regular file or not a study, one
 * made by another ensemble (its fingerprint differs), and one of another
 * design (other points, inputs or outputs). */
mq_errcode checkpoint_resume(const char *path, mq_study *study, const char *fingerprint,
                             int *resumed, mq_error *err);
/* Save study, whole or not at all, to the checkpoint at path with the
 * fingerprint of what made its samples. */
mq_errcode checkpoint_save(const char *path, mq_study *study, const char *fingerprint,
                           mq_error *err);

#endif
