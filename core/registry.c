/*
 * registry.c - the known components. Built-in components and plugins loaded
 * with dlopen() go through the same gate: the ABI version (major equal to
 * the host's, minor not above it), then a check of the whole descriptor
 * (identifiers, ops tables and their sizes, channels, schema), then the
 * program's own check (mq_registry_set_check: names a program reads
 * itself are its business, not the registry's), then registration. A thrust-vector controller is registered as the controller
 * the thrust adapter makes of it.
 */
#define _GNU_SOURCE /* dladdr1, to check that the entry symbol is a function */
#include <dlfcn.h>
#include <link.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "builtins.h"
#include "mavuq/mavuq.h"
#include "schema.h"
#include "suggest.h"
#include "thrust_adapter.h"

typedef struct {
    const mq_component *c; /* what the registry gives out */
    mq_component *owned;   /* c when the registry made it (an adapted controller) */
    void *handle;          /* dlopen handle, NULL for a built-in */
    char *origin;          /* file path, NULL for a built-in */
} entry;

struct mq_registry {
    entry *entries;
    int count, cap;
    mq_registry_check_fn check; /* the program's own check, or NULL */
    void *check_ctx;
};

static const char *const kind_names[MQ_KIND_COUNT] = { "plant", "controller", "disturbance",
                                                       "thrust_controller", "surrogate",
                                                       "sensor" };

const char *mq_kind_name(mq_kind kind)
{
    return (unsigned)kind < MQ_KIND_COUNT ? kind_names[kind] : "unknown";
}


/* MQ_OK when a size-prefixed ops table of `size` bytes holds at least the
 * `required` bytes of its required part and no more than the host's
 * `host_size`; else an error naming the table. */
static mq_errcode check_size(const mq_component *c, const char *table, size_t size,
                             size_t required, size_t host_size, mq_error *err)
{
    if (size >= required && size <= host_size)
        return MQ_OK;
    return mq_error_set(err, MQ_ERR_PLUGIN, "%s '%s': %s.size: expected %zu to %zu bytes "
                        "(sizeof the table in <mavuq/plugin.h>), got %zu",
                        mq_kind_name(c->kind), c->name, table, required, host_size, size);
}

/* The end of member m of type t: the size a table needs to hold it. */
#define END_OF(t, m) (offsetof(t, m) + sizeof(((t *)0)->m))

/* MQ_OK when the n channels are named by identifiers and have units and
 * known roles. */
static mq_errcode check_channels(const mq_component *c, const char *what,
                                 const mq_channel *ch, int n, mq_error *err)
{
    if (n > 0 && !ch)
        return mq_error_set(err, MQ_ERR_PLUGIN, "%s '%s' lacks its %s channels",
                            mq_kind_name(c->kind), c->name, what);
    for (int i = 0; i < n; i++) {
        if (!mq_is_identifier(ch[i].name) || !ch[i].unit ||
            (unsigned)ch[i].role > MQ_ROLE_WIND)
            return mq_error_set(err, MQ_ERR_PLUGIN, "%s '%s': %s[%d]: expected a channel with "
                                "an identifier for a name, a unit (\"\" for none) and a known "
                                "role, got name '%s'", mq_kind_name(c->kind), c->name, what,
                                i + 1, ch[i].name ? ch[i].name : "(null)");
    }
    return MQ_OK;
}

/* MQ_OK when none of the n channels ch (c's `what`) takes the name of a
 * metric: an ensemble's outputs name channels and metrics alike, so the
 * metric could not be named; else an error naming both. */
static mq_errcode check_metric_names(const mq_component *c, const char *what,
                                     const mq_channel *ch, int n, mq_error *err)
{
    for (int i = 0; i < n; i++)
        for (int m = 0; mq_metric_name(m); m++)
            if (strcmp(ch[i].name, mq_metric_name(m)) == 0)
                return mq_error_set(err, MQ_ERR_PLUGIN, "%s '%s': %s[%d] ('%s'): expected a "
                                    "channel name that is no metric's, got the name of the "
                                    "metric '%s' (channels and metrics share the outputs' "
                                    "names)", mq_kind_name(c->kind), c->name, what, i + 1,
                                    ch[i].name, mq_metric_name(m));
    return MQ_OK;
}

/* check_metric_names for every channel c records (adapted, for a
 * thrust-vector controller): a plant's states and inputs, a controller's
 * signals. */
static mq_errcode check_channel_names(const mq_component *c, mq_error *err)
{
    if (c->kind == MQ_KIND_PLANT) {
        const mq_plant_ops *o = c->ops.plant;
        mq_errcode rc = check_metric_names(c, "states", o->states, o->nx, err);
        return rc != MQ_OK ? rc : check_metric_names(c, "inputs", o->inputs, o->nu, err);
    }
    if (c->kind == MQ_KIND_CONTROLLER)
        return check_metric_names(c, "signals", c->ops.controller->signals,
                                  c->ops.controller->nsignals, err);
    if (c->kind == MQ_KIND_SENSOR)
        return check_metric_names(c, "signals", c->ops.sensor->signals,
                                  c->ops.sensor->nsignals, err);
    return MQ_OK;
}

/* A plant's first six states must be r and v, in their roles. */
static mq_errcode check_layout(const mq_component *c, const mq_channel *states, mq_error *err)
{
    for (int i = 0; i < 6; i++) {
        mq_role want = i < 3 ? MQ_ROLE_POSITION : MQ_ROLE_VELOCITY;
        if (states[i].role != want || states[i].axis != i % 3)
            return mq_error_set(err, MQ_ERR_PLUGIN, "plant '%s': states[%d] ('%s'): expected "
                                "the %s along %c first (roles MQ_ROLE_POSITION then "
                                "MQ_ROLE_VELOCITY, axes 0, 1, 2)", c->name, i + 1,
                                states[i].name, i < 3 ? "position" : "velocity", "xyz"[i % 3]);
    }
    return MQ_OK;
}

/* MQ_OK when the ops of c's kind are present, big enough and sane. */
static mq_errcode check_ops(const mq_component *c, mq_error *err)
{
    const char *missing = NULL;
    mq_errcode rc = MQ_OK;
    switch (c->kind) {
    case MQ_KIND_PLANT: {
        const mq_plant_ops *o = c->ops.plant;
        if (!o)
            missing = "ops.plant";
        else if ((rc = check_size(c, "ops.plant", o->size, END_OF(mq_plant_ops, deriv),
                                  sizeof *o, err)) != MQ_OK)
            return rc;
        else if (!o->create)
            missing = "create";
        else if (!o->deriv)
            missing = "deriv";
        else if (o->nx < 6 || o->nu < 0 || !o->states)
            missing = "nx >= 6 (r and v first)/nu/states";
        else if ((rc = check_channels(c, "states", o->states, o->nx, err)) != MQ_OK ||
                 (rc = check_channels(c, "inputs", o->inputs, o->nu, err)) != MQ_OK)
            return rc;
        else
            return check_layout(c, o->states, err);
        break;
    }
    case MQ_KIND_CONTROLLER: {
        const mq_controller_ops *o = c->ops.controller;
        if (!o)
            missing = "ops.controller";
        else if ((rc = check_size(c, "ops.controller", o->size,
                                  END_OF(mq_controller_ops, update), sizeof *o, err)) != MQ_OK)
            return rc;
        else if (!o->create)
            missing = "create";
        else if (!o->update)
            missing = "update";
        else if (o->nsignals < 0)
            missing = "nsignals";
        else
            return check_channels(c, "signals", o->signals, o->nsignals, err);
        break;
    }
    case MQ_KIND_THRUST_CONTROLLER: {
        const mq_thrust_ops *o = c->ops.thrust;
        if (!o)
            missing = "ops.thrust";
        else if ((rc = check_size(c, "ops.thrust", o->size, END_OF(mq_thrust_ops, update),
                                  sizeof *o, err)) != MQ_OK)
            return rc;
        else if (!o->create)
            missing = "create";
        else if (!o->update)
            missing = "update";
        else if (!(o->default_period > 0 && o->default_period <= 10))
            missing = "default_period in (0, 10] s";
        break;
    }
    case MQ_KIND_DISTURBANCE: {
        const mq_disturbance_ops *o = c->ops.disturbance;
        if (!o)
            missing = "ops.disturbance";
        else if ((rc = check_size(c, "ops.disturbance", o->size,
                                  END_OF(mq_disturbance_ops, eval), sizeof *o, err)) != MQ_OK)
            return rc;
        else if (!o->create)
            missing = "create";
        else if (!o->eval)
            missing = "eval";
        break;
    }
    case MQ_KIND_SENSOR: {
        const mq_sensor_ops *o = c->ops.sensor;
        if (c->abi_minor < 11)
            return mq_error_set(err, MQ_ERR_PLUGIN, "%s: kind: expected a kind of ABI 5.%d, "
                                "got the sensor kind, new in 5.11", c->name, c->abi_minor);
        if (!o)
            missing = "ops.sensor";
        else if ((rc = check_size(c, "ops.sensor", o->size, END_OF(mq_sensor_ops, measure),
                                  sizeof *o, err)) != MQ_OK)
            return rc;
        else if (!o->create)
            missing = "create";
        else if (!o->measure)
            missing = "measure";
        else if (o->nsignals < 0)
            missing = "nsignals";
        else
            return check_channels(c, "signals", o->signals, o->nsignals, err);
        break;
    }
    case MQ_KIND_SURROGATE: {
        const mq_surrogate_ops *o = c->ops.surrogate;
        if (!o)
            missing = "ops.surrogate";
        else if ((rc = check_size(c, "ops.surrogate", o->size, END_OF(mq_surrogate_ops, eval),
                                  sizeof *o, err)) != MQ_OK)
            return rc;
        else if (!o->family || !o->family[0])
            missing = "family";
        else if (!o->fit)
            missing = "fit";
        else if (!o->eval)
            missing = "eval";
        else if (!MQ_OPTIONAL(mq_surrogate_ops, o, save) != !MQ_OPTIONAL(mq_surrogate_ops, o, load))
            missing = "pair of save and load (both or neither)";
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

/* The ABI gate: the host's major, a minor not above the host's. */
static mq_errcode check_version(const mq_component *c, mq_error *err)
{
    if (c->abi_major == MQ_ABI_MAJOR && c->abi_minor >= 0 && c->abi_minor <= MQ_ABI_MINOR)
        return MQ_OK;
    if (c->abi_major == MQ_ABI_MAJOR && c->abi_minor < 0)
        return mq_error_set(err, MQ_ERR_PLUGIN, "abi_minor: expected a minor version 0 to %d "
                            "(MQ_ABI_MINOR of the <mavuq/plugin.h> it was built with), got %d; "
                            "rebuild the plugin against this mavuq's <mavuq/plugin.h>",
                            MQ_ABI_MINOR, c->abi_minor);
    char built[32];
    if (c->abi_major < 5) /* before 5 there was one number */
        snprintf(built, sizeof built, "%d", c->abi_major);
    else
        snprintf(built, sizeof built, "%d.%d", c->abi_major, c->abi_minor);
    if (c->abi_major != MQ_ABI_MAJOR)
        return mq_error_set(err, MQ_ERR_PLUGIN,
                            "built for plugin ABI version %s, but this mavuq has ABI version "
                            "%d.%d, and a plugin loads only with the same major version (%d); "
                            "rebuild the plugin against this mavuq's <mavuq/plugin.h>",
                            built, MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_ABI_MAJOR);
    return mq_error_set(err, MQ_ERR_PLUGIN,
                        "built for plugin ABI version %s, newer than this mavuq's ABI version "
                        "%d.%d (a plugin loads with a minor version up to the host's); update "
                        "mavuq, or rebuild the plugin against this mavuq's <mavuq/plugin.h>",
                        built, MQ_ABI_MAJOR, MQ_ABI_MINOR);
}

/* MQ_OK when every pointer of c's presets that the host follows is given
 * and every count is at least 0: each preset's name (an identifier) and
 * doc line, its values, each value's parameter name and, for a count
 * above 0, its numbers. Checked before the schema check applies them
 * (the parameters' own pointers are the schema check's); else an error
 * naming the component, the preset and the field. */
static mq_errcode check_presets(const mq_component *c, mq_error *err)
{
    const mq_schema *sc = &c->schema;
    if (sc->npresets < 0 || (sc->npresets > 0 && !sc->presets))
        return mq_error_set(err, MQ_ERR_PLUGIN, "%s '%s': schema.presets: expected an array "
                            "of npresets presets, got %s with npresets = %d",
                            mq_kind_name(c->kind), c->name, sc->presets ? "one" : "NULL",
                            sc->npresets);
    for (int k = 0; k < sc->npresets; k++) {
        const mq_preset *pr = &sc->presets[k];
        char field[64] = "", got[80] = "NULL";
        const char *expected = NULL;
        if (!mq_is_identifier(pr->name)) {
            snprintf(field, sizeof field, "name");
            expected = "an identifier";
            if (pr->name)
                snprintf(got, sizeof got, "'%.60s'", pr->name);
        } else if (!pr->doc) {
            snprintf(field, sizeof field, "doc");
            expected = "a doc line";
        } else if (pr->nvalues < 0 || (pr->nvalues > 0 && !pr->values)) {
            snprintf(field, sizeof field, "values");
            expected = "an array of nvalues values";
            snprintf(got, sizeof got, "%s with nvalues = %d", pr->values ? "one" : "NULL",
                     pr->nvalues);
        }
        for (int j = 0; !expected && j < pr->nvalues; j++) {
            const mq_preset_value *v = &pr->values[j];
            if (!mq_is_identifier(v->param)) {
                snprintf(field, sizeof field, "values[%d].param", j + 1);
                expected = "a parameter name";
                if (v->param)
                    snprintf(got, sizeof got, "'%.60s'", v->param);
            } else if (v->n < 0 || (v->n > 0 && !v->v)) {
                snprintf(field, sizeof field, "values[%d].v ('%.32s')", j + 1, v->param);
                expected = "an array of n numbers";
                snprintf(got, sizeof got, "%s with n = %d", v->v ? "one" : "NULL", v->n);
            }
        }
        if (expected)
            return mq_error_set(err, MQ_ERR_PLUGIN, "%s '%s': preset %d ('%.60s'): %s: expected "
                                "%s, got %s", mq_kind_name(c->kind), c->name, k + 1,
                                pr->name ? pr->name : "(null)", field, expected, got);
    }
    return MQ_OK;
}

/* The gate every component passes: ABI version, names, ops, schema. */
static mq_errcode check_component(const mq_component *c, mq_error *err)
{
    if (!c)
        return mq_error_set(err, MQ_ERR_PLUGIN, "the entry function returned no descriptor");
    mq_errcode rc = check_version(c, err);
    if (rc != MQ_OK)
        return rc;
    if (!mq_is_identifier(c->name))
        return mq_error_set(err, MQ_ERR_PLUGIN, "component name '%s' is not an identifier",
                            c->name ? c->name : "(null)");
    if (!c->doc || !c->version)
        return mq_error_set(err, MQ_ERR_PLUGIN, "component '%s' has no %s", c->name,
                            c->doc ? "version" : "doc line");
    if ((rc = check_ops(c, err)) != MQ_OK || (rc = check_presets(c, err)) != MQ_OK)
        return rc;
    /* a thrust-vector controller's presets may set the shared parameters:
     * they are checked on the adapted schema (add) */
    mq_schema schema = c->schema;
    if (c->kind == MQ_KIND_THRUST_CONTROLLER) {
        schema.presets = NULL;
        schema.npresets = 0;
    }
    mq_error inner;
    if (mq_schema_validate(&schema, &inner) != MQ_OK)
        return mq_error_set(err, MQ_ERR_PLUGIN, "component '%s': %s", c->name, inner.msg);
    return MQ_OK;
}

/* Check c and append it (adapted, for a thrust-vector controller); handle
 * and origin are owned by the registry on success only. Returns the
 * registered component, or NULL with err. */
static const mq_component *add(mq_registry *reg, const mq_component *c, void *handle,
                               const char *origin, mq_error *err)
{
    if (check_component(c, err) != MQ_OK || (reg->check && reg->check(reg->check_ctx, c, err)))
        return NULL;
    mq_component *owned = NULL;
    if (c->kind == MQ_KIND_THRUST_CONTROLLER) {
        mq_error inner;
        if (!(owned = mq_thrust_adapter_new(c, err)))
            return NULL;
        if (mq_schema_validate(&owned->schema, &inner) != MQ_OK) {
            mq_error_set(err, MQ_ERR_PLUGIN, "component '%s': %s", c->name, inner.msg);
            mq_thrust_adapter_free(owned);
            return NULL;
        }
        c = owned;
    }
    if (check_channel_names(c, err) != MQ_OK) {
        mq_thrust_adapter_free(owned);
        return NULL;
    }
    for (int i = 0; i < reg->count; i++)
        if (reg->entries[i].c->kind == c->kind && strcmp(reg->entries[i].c->name, c->name) == 0) {
            mq_error_set(err, MQ_ERR_PLUGIN, "a %s named '%s' is already registered (%s)",
                         mq_kind_name(c->kind), c->name,
                         reg->entries[i].origin ? reg->entries[i].origin : "built-in");
            mq_thrust_adapter_free(owned);
            return NULL;
        }
    char *copy = NULL;
    if (reg->count == reg->cap) {
        int cap = reg->cap ? 2 * reg->cap : 16;
        entry *e = realloc(reg->entries, sizeof *e * (size_t)cap);
        if (e) {
            reg->entries = e;
            reg->cap = cap;
        }
    }
    if (reg->count == reg->cap || (origin && !(copy = strdup(origin)))) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        mq_thrust_adapter_free(owned);
        return NULL;
    }
    reg->entries[reg->count++] = (entry){ c, owned, handle, copy };
    return c;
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
        if (!add(reg, (*f)(), NULL, NULL, &inner)) {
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
        mq_thrust_adapter_free(reg->entries[i].owned);
        if (reg->entries[i].handle)
            dlclose(reg->entries[i].handle);
        free(reg->entries[i].origin);
    }
    free(reg->entries);
    free(reg);
}

/* True when sym, found in the shared object, is a function (an entry
 * symbol that is data would be called and crash). */
static int is_function(void *sym)
{
    Dl_info info;
    const ElfW(Sym) *s = NULL;
    if (!dladdr1(sym, &info, (void **)&s, RTLD_DL_SYMENT) || !s)
        return 0;
    int type = ELF64_ST_TYPE(s->st_info); /* the same bits as ELF32_ST_TYPE */
    return type == STT_FUNC || type == STT_GNU_IFUNC;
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
    if (!is_function(sym)) {
        dlclose(h);
        mq_error_set(err, MQ_ERR_PLUGIN, "%s: not a mavuq plugin (its symbol '%s' is not a "
                     "function; define it with MQ_PLUGIN(id) { return &descriptor; })", path,
                     MQ_PLUGIN_ENTRY);
        return NULL;
    }
    /* POSIX guarantees that a function pointer survives this round trip */
    memcpy(&entry_fn, &sym, sizeof entry_fn);
    mq_error inner;
    const mq_component *c = add(reg, entry_fn(), h, path, &inner);
    if (!c) {
        dlclose(h);
        mq_error_set(err, inner.code, "%s: %s", path, inner.msg);
    }
    return c;
}

mq_errcode mq_registry_add(mq_registry *reg, const mq_component *c, const char *origin,
                           mq_error *err)
{
    mq_error inner;
    if (!add(reg, c, NULL, origin, &inner))
        return mq_error_set(err, inner.code, "%s", inner.msg);
    return MQ_OK;
}

void mq_registry_set_check(mq_registry *reg, mq_registry_check_fn check, void *ctx)
{
    reg->check = check;
    reg->check_ctx = ctx;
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
