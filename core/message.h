/*
 * message.h - formatting the messages of errors (private to core/).
 */
#ifndef MQ_MESSAGE_H
#define MQ_MESSAGE_H

#include <stdarg.h>
#include <stddef.h>

/* vsnprintf into buf (len bytes), a NaN written "nan" whatever its sign. */
void mq_message_vformat(char *buf, size_t len, const char *fmt, va_list ap);

/* Two numbers that differ, a and b, into abuf and bbuf (len bytes each) in
 * the fewest digits, 6 at least, that tell them apart (-74734.31 < -74734.3
 * rather than -74734.3 < -74734.3). */
void mq_format_apart(double a, double b, char *abuf, char *bbuf, size_t len);

/* Make text (in place) pass mq_text_check: each byte of invalid UTF-8 and
 * each control character but a tab and a newline becomes '?'. For text
 * that comes from a model (a failure's reason), kept and saved as it is
 * shown. */
void mq_text_clean(char *text);

/* The first line where the texts a and b differ, into here and there (len
 * bytes each; "(nothing)" past a text's end). */
void mq_text_first_difference(const char *a, const char *b, char *here, char *there,
                              size_t len);

#endif
