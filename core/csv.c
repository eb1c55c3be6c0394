/* csv.c - CSV files: fields quoted as RFC 4180 says where they need it,
 * and a run's record: a header line (the channel names, with their units
 * on request), then one line per sample; written whole or not at all
 * (mq_atomic_file). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "run.h"

void mq_csv_column(FILE *f, ...)
{
    fputc(',', f);
    va_list ap;
    va_start(ap, f);
    int quote = 0;
    for (const char *s; !quote && (s = va_arg(ap, const char *));)
        quote = s[strcspn(s, ",\"\r\n")] != '\0';
    va_end(ap);
    if (quote)
        fputc('"', f);
    va_start(ap, f);
    for (const char *s; (s = va_arg(ap, const char *));)
        for (; *s; s++) {
            if (quote && *s == '"')
                fputc('"', f);
            fputc(*s, f);
        }
    va_end(ap);
    if (quote)
        fputc('"', f);
}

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
        int unit = units && ch->unit[0];
        mq_csv_column(f, ch->name, unit ? " [" : "", unit ? ch->unit : "", unit ? "]" : "",
                      (const char *)NULL);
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
