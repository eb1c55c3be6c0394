/* old_abi.c - a test plugin as ABI 4 laid it out: one version number
 * first (4), then the kind, names, schema and ops. The loader reads the
 * version and refuses it before it touches anything else. */
#include <stddef.h>

typedef struct {
    int abi_version;
    int kind;
    const char *name, *version, *doc;
    const void *params;
    int nparams;
    const void *presets;
    int npresets;
    const void *ops, *data;
} abi4_component;

static const abi4_component old = { 4, 2, "old", "0.1", "test: a plugin of ABI 4", NULL, 0,
                                    NULL, 0, NULL, NULL };

__attribute__((visibility("default"))) const abi4_component *mavuq_plugin(void);
__attribute__((visibility("default"))) const abi4_component *mavuq_plugin(void)
{
    return &old;
}
