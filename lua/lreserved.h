/* lreserved.h - the names the binding reads itself, which no component
 * may take (private to lua/). */
#ifndef LRESERVED_H
#define LRESERVED_H

#include "mavuq/mavuq.h"

/* The ensemble's options of a fit, in this order; a method's own options
 * (order, ...) are in its schema. */
enum { LBIND_FIT_SAMPLES, LBIND_FIT_DESIGN, LBIND_FIT_LEVEL, LBIND_FIT_SEED, LBIND_FIT_THREADS };
extern const mq_schema lbind_fit_schema;
/* The keys of a fit's options table read beside the schemas: the method,
 * the outputs, the scrambling and the checkpoint (NULL-terminated). */
extern const char *const lbind_fit_keys[];

/* An mq_registry_check_fn: MQ_OK unless c takes a name the binding reads
 * itself, which is refused naming it: "define" as a component's name (the
 * tables uq.<kind> hold uq.<kind>.define), "preset" as a parameter (a
 * constructor's table reads it), and for a surrogate method an option
 * named as the ensemble's options or keys of a fit. */
mq_errcode lbind_check_names(void *ctx, const mq_component *c, mq_error *err);

#endif
