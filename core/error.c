/* error.c - filling an mq_error. */
#include <stdarg.h>
#include <stdio.h>

#include "mavuq/mavuq.h"

mq_errcode mq_error_set(mq_error *err, mq_errcode code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}
