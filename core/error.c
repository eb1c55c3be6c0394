/* error.c - filling an mq_error; messages write NaN as "nan", numbers and
 * times in digits that tell them apart. */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "message.h"
#include "mavuq/mavuq.h"

void mq_message_vformat(char *buf, size_t len, const char *fmt, va_list ap)
{
    if (len == 0)
        return;
    vsnprintf(buf, len, fmt, ap);
    /* printf shows a NaN with its sign bit as "-nan" (0/0 has it): a NaN
     * has no sign worth telling */
    for (char *p = strstr(buf, "-nan"); p; p = strstr(p + 1, "-nan"))
        if (!isalnum((unsigned char)p[4]) && (p == buf || !isalnum((unsigned char)p[-1])))
            memmove(p, p + 1, strlen(p + 1) + 1);
}

mq_errcode mq_error_set(mq_error *err, mq_errcode code, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        err->code = code;
        mq_message_vformat(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return code;
}

void mq_format_number(double x, char *buf, size_t len)
{
    if (isnan(x)) {
        snprintf(buf, len, "nan");
        return;
    }
    for (int digits = 6; digits <= 17; digits++) {
        snprintf(buf, len, "%.*g", digits, x);
        if (strtod(buf, NULL) == x)
            return;
    }
}

void mq_format_time(double t, double resolution, char *buf, size_t len)
{
    if (!(resolution > 0) || !isfinite(t)) {
        mq_format_number(t, buf, len);
        return;
    }
    /* from the digits of its whole part on: 100000 s, not 1e+05 s */
    int whole = fabs(t) >= 1 ? (int)floor(log10(fabs(t))) + 1 : 1;
    for (int digits = whole < 17 ? whole : 17; digits <= 17; digits++) {
        snprintf(buf, len, "%.*g", digits, t);
        if (fabs(strtod(buf, NULL) - t) < resolution / 2)
            return;
    }
}

void mq_format_apart(double a, double b, char *abuf, char *bbuf, size_t len)
{
    for (int digits = 6; digits <= 17; digits++) {
        snprintf(abuf, len, "%.*g", digits, a);
        snprintf(bbuf, len, "%.*g", digits, b);
        if (strcmp(abuf, bbuf) != 0 || a == b)
            return;
    }
}
