/* csv.c - a run's record as CSV: a header line (the channel names, with
 * their units on request), then one line per sample; written whole or not
 * at all (mq_atomic_file). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run.h"

mq_errcode mq_run_write_csv(const mq_run *run, const char *path, const char *const *columns,
                            int ncolumns, unsigned flags, mq_error *err)
{
    int all = columns == NULL;
    int n = all ? run->nch : ncolumns;
    int *idx = malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
    if (!idx)
        return mq_error_set(err, MQ_ERR_NOMEM, "write_csv: out of memory");
    for (int i = 0; i < n; i++) {
        mq_error inner;
        idx[i] = all ? i : mq_run_channel_index(run, columns[i], &inner);
        if (idx[i] < 0) {
            free(idx);
            return mq_error_set(err, MQ_ERR_NOTFOUND, "columns[%d]: %s", i + 1, inner.msg);
        }
    }
    mq_atomic_file out;
    if (mq_atomic_open(&out, path, err) != MQ_OK) {
        free(idx);
        return MQ_ERR_INVALID;
    }
    FILE *f = out.f;
    int units = (flags & MQ_CSV_UNITS) != 0;
    fputs(units ? "t [s]" : "t", f);
    for (int i = 0; i < n; i++) {
        const mq_channel *ch = &run->channels[idx[i]];
        if (units && ch->unit[0])
            fprintf(f, ",%s [%s]", ch->name, ch->unit);
        else
            fprintf(f, ",%s", ch->name);
    }
    fputc('\n', f);
    for (int k = 0; k < run->nsamples; k++) {
        fprintf(f, "%.10g", run->times[k]);
        for (int i = 0; i < n; i++)
            fprintf(f, ",%.15g", mq_run_value(run, k, idx[i]));
        fputc('\n', f);
    }
    free(idx);
    return mq_atomic_commit(&out, err);
}
