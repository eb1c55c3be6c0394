/*
 * message.h - formatting the messages of errors (private to core/).
 */
#ifndef MQ_MESSAGE_H
#define MQ_MESSAGE_H

#include <stdarg.h>
#include <stddef.h>

/* vsnprintf into buf (len bytes), a NaN written "nan" whatever its sign. */
void mq_message_vformat(char *buf, size_t len, const char *fmt, va_list ap);

#endif
