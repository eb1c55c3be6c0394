/* instance.h - making and destroying component instances (core-private). */
#ifndef MQ_INSTANCE_H
#define MQ_INSTANCE_H

#include "mavuq/mavuq.h"

struct mq_instance {
    const mq_component *c;
    void *self;
};

/* An instance of c from the values p for env (size and host filled in
 * here), by the create op of c's kind; NULL with err set by the op. */
void *mq_component_create(const mq_component *c, const mq_value *p, const mq_env *env,
                          char *err, size_t errlen);
/* Free self, an instance of c, by its destroy op when it has one. */
void mq_component_destroy(const mq_component *c, void *self);

#endif
