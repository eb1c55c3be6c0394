/* wrong_abi.c - a test plugin built for another major ABI version. */
#include "mavuq/plugin.h"

static const mq_component wrong = {
    MQ_ABI_MAJOR + 41, 0, MQ_KIND_DISTURBANCE, "wrong", "0.1", "test: wrong ABI version",
    { NULL, 0, NULL, 0 }, { .disturbance = NULL }, NULL,
};

MQ_PLUGIN(wrong)
{
    return &wrong;
}
