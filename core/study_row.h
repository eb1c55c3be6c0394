/* study_row.h - a sample's outputs written in place (core-private): an
 * ensemble has each run record straight into the sample's row of the study
 * (defined in study.c). */
#ifndef MQ_STUDY_ROW_H
#define MQ_STUDY_ROW_H

#include "mavuq/uq.h"

/* The outputs of sample i, for writing: mq_study_outputs(s) values, the
 * rows of the samples one after the other (i = mq_study_samples(s) is
 * their end). They count once mq_study_row_done marks the sample done. */
double *mq_study_row(mq_study *s, int i);
/* The outputs of every sample, row after row, for reading. */
const double *mq_study_rows(const mq_study *s);
/* Mark sample i done with the outputs written in its row. */
void mq_study_row_done(mq_study *s, int i);
/* MQ_OK when n samples of shape's outputs take at most max_bytes; else an
 * error giving the estimate. */
mq_errcode mq_study_check_size(int n, const mq_study_shape *shape, double max_bytes,
                               mq_error *err);

#endif
