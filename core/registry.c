/*
 * registry.c - the known components. Built-in components and plugins loaded
 * with dlopen() go through the same gate: the ABI version, then a check of
 * the whole descriptor (names, required ops, schema), then registration.
 */
#include <dlfcn.h>
#include <stdlib.h>
#include <string.h>

#include "builtins.h"
#include "mavuq/mavuq.h"
#include "schema.h"
#include "suggest.h"

typedef struct {
    const mq_component *c;
    void *handle;  /* dlopen handle, NULL for a built-in */
    char *origin;  /* file path, NULL for a built-in */
} entry;

struct mq_registry {
    entry *entries;
    int count, cap;
};

static const char *const kind_names[MQ_KIND_COUNT] = { "plant", "controller", "disturbance" };

const char *mq_kind_name(mq_kind kind)
{
    return (unsigned)kind < MQ_KIND_COUNT ? kind_names[kind] : "unknown";
}

/* MQ_OK when the required ops of c's kind are present. */
static mq_errcode check_ops(const mq_component *c, mq_error *err)
{
    const char *missing = NULL;
    switch (c->kind) {
    case MQ_KIND_PLANT: {
        const mq_plant_ops *o = c->ops.plant;
        if (!o)
            missing = "ops.plant";
        else if (!o->create)
            missing = "create";
        else if (!o->deriv)
            missing = "deriv";
        else if (o->nx < 6 || o->nu < 0 || !o->state_names || (o->nu > 0 && !o->input_names))
            missing = "nx >= 6 (r and v first)/nu/state_names/input_names";
        break;
    }
    case MQ_KIND_CONTROLLER: {
        const mq_controller_ops *o = c->ops.controller;
        if (!o)
            missing = "ops.controller";
        else if (!o->create)
            missing = "create";
        else if (!o->update)
            missing = "update";
        else if (o->nsignals < 0 || (o->nsignals > 0 && !o->signal_names))
            missing = "nsignals/signal_names";
        break;
    }
    case MQ_KIND_DISTURBANCE: {
        const mq_disturbance_ops *o = c->ops.disturbance;
        if (!o)
            missing = "ops.disturbance";
        else if (!o->create)
            missing = "create";
        else if (!o->eval)
            missing = "eval";
        break;
    }
    default:
        return mq_error_set(err, MQ_ERR_PLUGIN, "unknown component kind %d", (int)c->kind);
    }
    if (missing)
        return mq_error_set(err, MQ_ERR_PLUGIN, "%s '%s' lacks a valid %s", mq_kind_name(c->kind),
                            c->name, missing);
    return MQ_OK;
}

/* The gate every component passes: ABI version, names, ops, schema. */
static mq_errcode check_component(const mq_component *c, mq_error *err)
{
    if (!c)
        return mq_error_set(err, MQ_ERR_PLUGIN, "the entry function returned no descriptor");
    if (c->abi_version != MQ_ABI_VERSION)
        return mq_error_set(err, MQ_ERR_PLUGIN,
                            "built for plugin ABI version %d, but this mavuq has ABI version %d; "
                            "rebuild the plugin against this mavuq's <mavuq/plugin.h>",
                            c->abi_version, MQ_ABI_VERSION);
    if (!mq_is_identifier(c->name))
        return mq_error_set(err, MQ_ERR_PLUGIN, "component name '%s' is not an identifier",
                            c->name ? c->name : "(null)");
    if (!c->doc || !c->version)
        return mq_error_set(err, MQ_ERR_PLUGIN, "component '%s' has no %s", c->name,
                            c->doc ? "version" : "doc line");
    mq_errcode rc = check_ops(c, err);
    if (rc != MQ_OK)
        return rc;
    mq_error inner;
    if (mq_schema_validate(&c->schema, &inner) != MQ_OK)
        return mq_error_set(err, MQ_ERR_PLUGIN, "component '%s': %s", c->name, inner.msg);
    return MQ_OK;
}

/* Check c and append it; handle and origin are owned by the registry on
 * success only. */
static mq_errcode add(mq_registry *reg, const mq_component *c, void *handle, const char *origin,
                      mq_error *err)
{
    mq_errcode rc = check_component(c, err);
    if (rc != MQ_OK)
        return rc;
    for (int i = 0; i < reg->count; i++)
        if (reg->entries[i].c->kind == c->kind && strcmp(reg->entries[i].c->name, c->name) == 0)
            return mq_error_set(err, MQ_ERR_PLUGIN, "a %s named '%s' is already registered (%s)",
                                mq_kind_name(c->kind), c->name,
                                reg->entries[i].origin ? reg->entries[i].origin : "built-in");
    if (reg->count == reg->cap) {
        int cap = reg->cap ? 2 * reg->cap : 16;
        entry *e = realloc(reg->entries, sizeof *e * (size_t)cap);
        if (!e)
            return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        reg->entries = e;
        reg->cap = cap;
    }
    char *copy = NULL;
    if (origin && !(copy = strdup(origin)))
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    reg->entries[reg->count++] = (entry){ c, handle, copy };
    return MQ_OK;
}

mq_registry *mq_registry_new(mq_error *err)
{
    mq_registry *reg = calloc(1, sizeof *reg);
    if (!reg) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        return NULL;
    }
    for (const mq_entry_fn *f = mq_builtins; *f; f++) {
        mq_error inner;
        if (add(reg, (*f)(), NULL, NULL, &inner) != MQ_OK) {
            mq_error_set(err, inner.code, "built-in component: %s", inner.msg);
            mq_registry_free(reg);
            return NULL;
        }
    }
    return reg;
}

void mq_registry_free(mq_registry *reg)
{
    if (!reg)
        return;
    for (int i = 0; i < reg->count; i++) {
        if (reg->entries[i].handle)
            dlclose(reg->entries[i].handle);
        free(reg->entries[i].origin);
    }
    free(reg->entries);
    free(reg);
}

const mq_component *mq_registry_load(mq_registry *reg, const char *path, mq_error *err)
{
    dlerror();
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *why = dlerror();
        mq_error_set(err, MQ_ERR_PLUGIN, "%s: not a loadable shared object: %s", path,
                     why ? why : "unknown reason");
        return NULL;
    }
    mq_entry_fn entry_fn;
    void *sym = dlsym(h, MQ_PLUGIN_ENTRY);
    if (!sym) {
        dlclose(h);
        mq_error_set(err, MQ_ERR_PLUGIN, "%s: not a mavuq plugin (no entry symbol '%s')", path,
                     MQ_PLUGIN_ENTRY);
        return NULL;
    }
    /* POSIX guarantees that a function pointer survives this round trip */
    memcpy(&entry_fn, &sym, sizeof entry_fn);
    const mq_component *c = entry_fn();
    mq_error inner;
    if (add(reg, c, h, path, &inner) != MQ_OK) {
        dlclose(h);
        mq_error_set(err, inner.code, "%s: %s", path, inner.msg);
        return NULL;
    }
    return c;
}

mq_errcode mq_registry_add(mq_registry *reg, const mq_component *c, const char *origin,
                           mq_error *err)
{
    mq_error inner;
    if (add(reg, c, NULL, origin, &inner) != MQ_OK)
        return mq_error_set(err, inner.code, "%s", inner.msg);
    return MQ_OK;
}

int mq_registry_count(const mq_registry *reg)
{
    return reg->count;
}

const mq_component *mq_registry_at(const mq_registry *reg, int i)
{
    return i >= 0 && i < reg->count ? reg->entries[i].c : NULL;
}

const char *mq_registry_origin(const mq_registry *reg, int i)
{
    return i >= 0 && i < reg->count ? reg->entries[i].origin : NULL;
}

/* The registry's names of one kind, as suggestion candidates. */
typedef struct {
    const mq_registry *reg;
    mq_kind kind;
} kind_list;

static const char *kind_at(const void *list, int i)
{
    const kind_list *kl = list;
    const mq_component *c = kl->reg->entries[i].c;
    return c->kind == kl->kind ? c->name : NULL;
}

const mq_component *mq_registry_find(const mq_registry *reg, mq_kind kind, const char *name,
                                     mq_error *err)
{
    for (int i = 0; i < reg->count; i++) {
        const mq_component *c = reg->entries[i].c;
        if (c->kind == kind && strcmp(c->name, name) == 0)
            return c;
    }
    kind_list kl = { reg, kind };
    char hint[96];
    mq_suggest_phrase(hint, sizeof hint, name, kind_at, &kl, reg->count);
    mq_error_set(err, MQ_ERR_NOTFOUND, "no %s named '%s'%s", mq_kind_name(kind), name, hint);
    return NULL;
}
