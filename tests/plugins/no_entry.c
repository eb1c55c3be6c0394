/* no_entry.c - a test shared object without the plugin entry symbol. */
#include "mavuq/plugin.h"

MQ_EXPORT int not_a_plugin(void);
MQ_EXPORT int not_a_plugin(void)
{
    return MQ_ABI_MAJOR;
}
