/* schema.h - checking a component's parameter schema (core-private). */
#ifndef MQ_SCHEMA_H
#define MQ_SCHEMA_H

#include "mavuq/mavuq.h"

/* MQ_OK when every parameter spec is well-formed (identifier names, unique,
 * a known type, sizes, ranges, defaults and presets within range);
 * otherwise an error naming the first fault. */
mq_errcode mq_schema_validate(const mq_schema *schema, mq_error *err);

/* True when s is a Lua identifier (letters, digits, '_', not starting with a
 * digit). */
int mq_is_identifier(const char *s);

/* The name of choice i of choices (names separated by '|') into buf (len
 * bytes, the name cut to fit). */
void mq_choice_name(const char *choices, int i, char *buf, size_t len);

#endif
