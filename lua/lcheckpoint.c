/*
 * lcheckpoint.c - ensembles that survive their process: with `checkpoint
 * = "run.h5"` an ensemble saves its done samples to a study file every few
 * seconds (checkpoint_every), when Ctrl-C stops it and when it ends; the
 * same call, made again after the process was killed, loads them and runs
 * only the others, and ends bit for bit where an uninterrupted run ends
 * (each sample runs with its own random stream, at its index).
 *
 * A checkpoint is a regular file: a pipe or a device is refused before
 * anything opens it (the open of a pipe would wait for a writer). It is
 * refused, naming the difference, when it holds another design (other
 * points: another seed, sample count or design kind), other inputs or
 * outputs, or was made by other models: the file keeps the text of the
 * ensemble's models, parameters, bindings, settings and channels (its
 * fingerprint), or for a Lua function a digest of its bytecode (its
 * upvalues are not in it).
 */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include <lauxlib.h>

#include "lcheckpoint.h"
#include "lcomponents.h"
#include "lresult.h"
#include "lutil.h"

/* Add "label: name = values" lines for every parameter of p to b. */
static void add_params(luaL_Buffer *b, const char *label, const mq_params *p)
{
    if (!p)
        return;
    const mq_schema *schema = mq_params_schema(p);
    for (int i = 0; i < schema->nparams; i++) {
        mq_value v = mq_params_get(p, i);
        char line[96];
        snprintf(line, sizeof line, "%s: %s =", label, schema->params[i].name);
        luaL_addstring(b, line);
        for (int k = 0; k < v.n; k++) {
            snprintf(line, sizeof line, " %.17g", v.v[k]);
            luaL_addstring(b, line);
        }
        luaL_addchar(b, '\n');
    }
}

void lbind_push_spec_fingerprint(lua_State *L, const mq_ensemble_spec *spec)
{
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    char label[96];
    snprintf(label, sizeof label, "plant %s", spec->loop.plant->name);
    add_params(&b, label, spec->loop.plant_params);
    snprintf(label, sizeof label, "controller %s", spec->loop.controller->name);
    add_params(&b, label, spec->loop.controller_params);
    for (int j = 0; j < spec->loop.ndisturbances; j++) {
        snprintf(label, sizeof label, "disturbance %d %s", j + 1, spec->loop.disturbance[j]->name);
        add_params(&b, label, spec->loop.disturbance_params[j]);
    }
    add_params(&b, "settings", spec->settings);
    for (int k = 0; k < spec->nbindings; k++) {
        const mq_binding *bd = &spec->bindings[k];
        char line[160];
        snprintf(line, sizeof line, "binding: part %d parameter %d [%d] = input %d * %.17g + "
                 "%.17g\n", bd->part, bd->param + 1, bd->element + 1, bd->input + 1, bd->scale,
                 bd->offset);
        luaL_addstring(&b, line);
    }
    luaL_addstring(&b, "channels:");
    for (int c = 0; spec->channels && c < spec->nchannels; c++) {
        luaL_addchar(&b, ' ');
        luaL_addstring(&b, spec->channels[c]);
    }
    luaL_addstring(&b, spec->channels ? "\n" : " all\n");
    char seed[48];
    snprintf(seed, sizeof seed, "streams: seed %llu\n", (unsigned long long)spec->seed);
    luaL_addstring(&b, seed);
    luaL_pushresult(&b);
}

/* string.dump as a lua_Writer: append to the buffer. */
static int add_chunk(lua_State *L, const void *p, size_t n, void *ud)
{
    (void)L;
    luaL_addlstring(ud, p, n);
    return 0;
}

void lbind_push_function_fingerprint(lua_State *L, int fidx)
{
    fidx = lua_absindex(L, fidx);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    lua_pushvalue(L, fidx);
    int dumped = !lua_iscfunction(L, -1) && lua_dump(L, add_chunk, &b, 1) == 0;
    lua_pop(L, 1);
    luaL_pushresult(&b);
    size_t len;
    const unsigned char *code = (const unsigned char *)lua_tolstring(L, -1, &len);
    unsigned long long h = 1469598103934665603ULL; /* FNV-1a */
    for (size_t i = 0; i < len; i++)
        h = (h ^ code[i]) * 1099511628211ULL;
    lua_pop(L, 1);
    char line[64];
    if (dumped)
        snprintf(line, sizeof line, "function: bytecode %016llx\n", h);
    else /* a C function: only this process knows it */
        snprintf(line, sizeof line, "function: %p\n", lua_topointer(L, fidx));
    lua_pushstring(L, line);
}

/* The first line where fingerprints a and b differ, into here and there. */
static void first_difference(const char *a, const char *b, char *here, char *there, size_t len)
{
    while (*a && *b) {
        size_t na = strcspn(a, "\n"), nb = strcspn(b, "\n");
        if (na != nb || strncmp(a, b, na) != 0)
            break;
        a += na + (a[na] == '\n');
        b += nb + (b[nb] == '\n');
    }
    snprintf(here, len, "%.*s", (int)strcspn(a, "\n"), *a ? a : "(nothing)");
    snprintf(there, len, "%.*s", (int)strcspn(b, "\n"), *b ? b : "(nothing)");
}

int lbind_checkpoint_load(lua_State *L, const char *path, const char *fingerprint,
                          const mq_design *d, const char *fn, result_box *out)
{
    struct stat st;
    if (stat(path, &st) != 0)
        return 0; /* nothing to resume */
    if (!S_ISREG(st.st_mode))
        return luaL_error(L, "%s: checkpoint: expected a regular file for a study, got '%s', "
                             "%s", fn, path, S_ISFIFO(st.st_mode)  ? "a pipe"
                                             : S_ISDIR(st.st_mode) ? "a directory"
                                                                   : "a device or a socket");
    mq_study_info info;
    mq_error err;
    mq_result *r = mq_result_load(path, lbind_registry(L), &info, &err);
    if (!r)
        return luaL_error(L, "%s: checkpoint: %s", fn, err.msg);
    mq_result_free(out->r);
    out->r = r; /* the box owns it from here, whatever is raised */
    char here[160], there[160];
    int differs = !info.fingerprint || strcmp(info.fingerprint, fingerprint) != 0;
    if (differs)
        first_difference(fingerprint, info.fingerprint ? info.fingerprint : "", here, there,
                         sizeof here);
    mq_study_info_free(&info);
    if (differs)
        return luaL_error(L, "%s: checkpoint '%s' was made by another ensemble: here '%s', "
                             "there '%s'", fn, path, here, there);
    const mq_study *s = mq_result_study(r);
    if (mq_study_samples(s) != d->n || mq_study_dim(s) != d->d)
        return luaL_error(L, "%s: checkpoint '%s' holds %d samples of %d inputs, this ensemble "
                             "%d of %d", fn, path, mq_study_samples(s), mq_study_dim(s), d->n,
                          d->d);
    for (int i = 0; i < d->n; i++)
        if (memcmp(mq_study_point(s, i), d->xi + (size_t)i * (size_t)d->d,
                   sizeof(double) * (size_t)d->d) != 0)
            return luaL_error(L, "%s: checkpoint '%s': the point of sample %d differs: another "
                                 "design or seed", fn, path, i + 1);
    return 1;
}

void lbind_checkpoint_save(lua_State *L, const char *path, const result_box *b,
                           const char *fingerprint, const char *fn)
{
    mq_study_info info = { "a checkpoint of an ensemble", NULL, NULL, 0, 0, fingerprint };
    mq_error err;
    if (mq_result_save(b->r, path, &info, &err) != MQ_OK)
        luaL_error(L, "%s: checkpoint: %s", fn, err.msg);
}

const char *lbind_read_checkpoint(lua_State *L, int idx, double *every, const char *fn)
{
    *every = 5;
    if (!lua_istable(L, idx))
        return NULL;
    if (lua_getfield(L, idx, "checkpoint_every") != LUA_TNIL) {
        *every = lbind_check_number(L, -1, fn, "checkpoint_every");
        if (!(*every >= 0 && *every <= 1e6))
            luaL_error(L, "%s: checkpoint_every: expected seconds in [0, 1e6], got %s", fn,
                       lua_tostring(L, -1));
    }
    lua_pop(L, 1);
    if (lua_getfield(L, idx, "checkpoint") == LUA_TNIL) {
        lua_pop(L, 1);
        return NULL;
    }
    const char *path = lbind_text(L, -1, fn, "checkpoint");
    lua_pop(L, 1); /* the options table keeps it */
    return path;
}
