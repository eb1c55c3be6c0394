/* entry_data.c - a test shared object whose entry symbol is data, not a
 * function: calling it would crash, so the loader refuses it. */
#include "mavuq/plugin.h"

MQ_EXPORT const int mavuq_plugin[4] = { MQ_ABI_MAJOR, MQ_ABI_MINOR, 0, 0 };
