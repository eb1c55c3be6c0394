/*
 * lshard.c - ensembles split over processes without MPI, for job arrays:
 * `mavuq --shard i/n script.lua` runs shard i of every ensemble of the
 * script and saves it; uq.merge{ files } (or `mavuq --merge out.h5 files`)
 * makes the shards one result, bit for bit the result one process makes.
 *
 * Shard i of n of an ensemble of N samples runs samples floor(N (i - 1) /
 * n) + 1 .. floor(N i / n), each with the random stream it has in one
 * process (its number in the design). The k-th ensemble the script runs
 * (from 1) is saved, pending samples and all, to shard<i>of<n>.<k>.h5 in
 * the current directory, with the fit it asked for (method and options);
 * the script goes on with that partial result, Monte Carlo of the samples
 * it ran. Merging checks that the shards are of one design, loads each
 * sample from the shard that ran it, and makes the fit once every sample
 * is there. Estimators that need every run at once (s:sobol, uq.sobol) and
 * r:enrich are refused in a shard.
 *
 * Under mpirun the same split runs in memory: rank r runs share r + 1 of
 * the job's size, and the shares are gathered on every rank, which then
 * goes on with the whole result (core/cluster.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <lauxlib.h>

#include "lcomponents.h"
#include "lresult.h"
#include "lshard.h"
#include "lstudy.h"
#include "lutil.h"

#define SHARD_KEY "mavuq.shard" /* in the Lua registry: { shard =, shards =, saved = } */

int lbind_parse_shard(const char *text, int *shard, int *shards)
{
    char tail;
    return sscanf(text, "%d/%d%c", shard, shards, &tail) == 2 && *shards >= 1 &&
           *shards <= 1000000 && *shard >= 1 && *shard <= *shards;
}

void lbind_set_shard(lua_State *L, int shard, int shards)
{
    lua_createtable(L, 0, 3);
    lua_pushinteger(L, shard);
    lua_setfield(L, -2, "shard");
    lua_pushinteger(L, shards);
    lua_setfield(L, -2, "shards");
    lua_pushinteger(L, 0);
    lua_setfield(L, -2, "saved");
    lua_setfield(L, LUA_REGISTRYINDEX, SHARD_KEY);
}

int lbind_shard(lua_State *L, int *shard, int *shards)
{
    *shard = *shards = 0;
    if (lua_getfield(L, LUA_REGISTRYINDEX, SHARD_KEY) == LUA_TTABLE) {
        lua_getfield(L, -1, "shard");
        lua_getfield(L, -2, "shards");
        *shard = (int)lua_tointeger(L, -2);
        *shards = (int)lua_tointeger(L, -1);
        lua_pop(L, 2);
    }
    lua_pop(L, 1);
    return *shards > 0;
}

int lbind_shard_range(lua_State *L, int n, int *lo, int *hi)
{
    int shard, shards;
    lbind_shard(L, &shard, &shards);
    if (shards == 0) {
        *lo = 0;
        *hi = n;
        return 0;
    }
    mq_cluster_range(n, shard - 1, shards, lo, hi);
    return 1;
}

void lbind_shard_refuse(lua_State *L, const char *fn)
{
    int shard, shards;
    lbind_shard(L, &shard, &shards);
    if (shards > 0)
        luaL_error(L, "%s: not in a shard (this is shard %d/%d): it needs every run at once; "
                      "merge the shards, or run it without --shard", fn, shard, shards);
}

void lbind_shard_save(lua_State *L, int result, const model *fit, const char *fn)
{
    int shard, shards;
    lbind_shard(L, &shard, &shards);
    lua_getfield(L, LUA_REGISTRYINDEX, SHARD_KEY);
    lua_getfield(L, -1, "saved");
    int k = (int)lua_tointeger(L, -1) + 1;
    lua_pop(L, 1);
    lua_pushinteger(L, k);
    lua_setfield(L, -2, "saved");
    lua_pop(L, 1);
    char path[64];
    snprintf(path, sizeof path, "shard%dof%d.%d.h5", shard, shards, k);
    result_box *b = lua_touserdata(L, result);
    lbind_push_description(L, result);
    mq_study_info info = { lua_tostring(L, -1), fit ? fit->c : NULL, fit ? fit->p : NULL,
                           shard, shards, NULL, MQ_STUDY_COMPRESSION, 0 };
    mq_error err;
    if (mq_result_save(b->r, path, &info, &err) != MQ_OK)
        luaL_error(L, "%s: shard %d/%d: %s", fn, shard, shards, err.msg);
    lua_pop(L, 1);
    const mq_study *s = mq_result_study(b->r);
    int lo, hi;
    lbind_shard_range(L, mq_study_samples(s), &lo, &hi);
    fprintf(stderr, "%s: shard %d/%d: samples %d..%d of %d saved to %s\n", fn, shard, shards,
            lo + 1, hi, mq_study_samples(s), path);
}

/* Whether the fits two shards ask for are the same (both none, or one
 * method with the same options). */
static int same_fit(const mq_study_info *a, const mq_study_info *b)
{
    if (!a->fit || !b->fit)
        return !a->fit && !b->fit;
    if (a->fit != b->fit)
        return 0;
    const mq_schema *schema = mq_params_schema(a->fit_options);
    for (int i = 0; i < schema->nparams; i++) {
        mq_value u = mq_params_get(a->fit_options, i), v = mq_params_get(b->fit_options, i);
        if (u.n != v.n || memcmp(u.v, v.v, sizeof(double) * (size_t)u.n) != 0)
            return 0;
    }
    return 1;
}

/* The result of the shards at files (a Lua array of n paths), pushed.
 * Every path is checked before anything is loaded, and what is loaded is
 * freed before an error is raised. */
static void merge_files(lua_State *L, int files, int n, const char *fn)
{
    for (int k = 1; k <= n; k++) {
        char what[32];
        snprintf(what, sizeof what, "files[%d]", k);
        lua_rawgeti(L, files, k);
        lbind_path(L, -1, fn, what);
        lua_pop(L, 1);
    }
    result_box *b = lbind_push_result(L);
    mq_study_info first, other;
    mq_study *whole = NULL;
    mq_surrogate *sur = NULL;
    char why[MQ_ERRMSG_SIZE + 64] = "";
    mq_error err;
    for (int k = 1; k <= n && !why[0]; k++) {
        lua_rawgeti(L, files, k);
        const char *path = lua_tostring(L, -1);
        mq_result *r = mq_result_load(path, lbind_registry(L), k == 1 ? &first : &other, &err);
        if (!r) {
            snprintf(why, sizeof why, "%s", err.msg);
        } else if (k == 1) {
            whole = mq_study_retain(mq_result_study(r));
        } else {
            int fits = same_fit(&first, &other), counts = other.shards == first.shards;
            mq_study *merged = fits && counts ? mq_study_merge(whole, mq_result_study(r),
                                                               MQ_STUDY_MAX_BYTES, &err)
                                              : NULL;
            if (!merged)
                snprintf(why, sizeof why, "%s: %s", path,
                         !counts ? "a shard of another split (its shard count differs from "
                                   "files[1]'s)"
                         : !fits ? "a shard of another ensemble (it asks for another fit)"
                                 : err.msg);
            mq_study_free(whole);
            whole = merged;
            mq_study_info_free(&other);
        }
        mq_result_free(r);
        lua_pop(L, 1);
        if (!r && k == 1)
            memset(&first, 0, sizeof first);
    }
    int pending = whole ? mq_study_pending(whole) : 0;
    if (!why[0] && first.fit && pending == 0 &&
        !(sur = mq_surrogate_fit(first.fit, first.fit_options, whole, &err)))
        snprintf(why, sizeof why, "%s", err.msg);
    if (!why[0] && first.fit && pending > 0)
        fprintf(stderr, "%s: %d of %d samples are in none of the files: the result is Monte "
                        "Carlo of those done; the fit (%s) needs every shard\n", fn, pending,
                mq_study_samples(whole), first.fit->name);
    if (!why[0] && !(b->r = mq_result_new(whole, sur, &err))) {
        mq_surrogate_free(sur);
        snprintf(why, sizeof why, "%s", err.msg);
    }
    mq_study_free(whole); /* the result holds it */
    lua_createtable(L, 0, 1);
    lua_pushstring(L, first.description ? first.description : "");
    lua_setfield(L, -2, "description");
    mq_study_info_free(&first);
    if (why[0])
        luaL_error(L, "%s: %s", fn, why);
    lbind_set_origin(L, -2);
}

/* uq.merge{ files } -> result */
static int merge(lua_State *L)
{
    const char *fn = "uq.merge";
    lbind_check_args(L, 0, 1, fn, "({ files })");
    lbind_check_table(L, 1, fn, "files");
    int n = (int)luaL_len(L, 1);
    if (n < 1)
        return luaL_error(L, "%s: files: expected the shards' study files, got none", fn);
    merge_files(L, 1, n, fn);
    return 1;
}

/* Whether the paths a and b name one file (both exist: the same device
 * and inode), or are the same text. */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (stat(a, &sa) == 0 && stat(b, &sb) == 0)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    return strcmp(a, b) == 0;
}

int lbind_merge_command(lua_State *L, const char *out, char **files, int n)
{
    const char *fn = "mavuq --merge";
    for (int k = 0; k < n; k++)
        if (same_file(out, files[k]))
            return luaL_error(L, "%s: the output '%s' is the shard file %d ('%s'): the merge "
                                 "would write over one of its inputs; name another output", fn,
                              out, k + 1, files[k]);
    lua_createtable(L, n, 0);
    for (int k = 0; k < n; k++) {
        lua_pushstring(L, files[k]);
        lua_rawseti(L, -2, k + 1);
    }
    if (n < 1)
        return luaL_error(L, "%s: expected the shards' study files after %s, got none", fn, out);
    merge_files(L, lua_gettop(L), n, fn);
    lua_getfield(L, -1, "description");
    mq_study_info info = { lua_tostring(L, -1), NULL, NULL, 0, 0, NULL, MQ_STUDY_COMPRESSION, 0 };
    mq_error err;
    if (mq_result_save(lbind_check_result(L, -2), out, &info, &err) != MQ_OK)
        return luaL_error(L, "%s: %s", fn, err.msg);
    lua_pop(L, 1);
    printf("%s\n", luaL_tolstring(L, -1, NULL));
    lua_pop(L, 2);
    return 0;
}

/* uq.rank() -> rank, size: this process's rank in its MPI job (from 0)
 * and the job's number of processes (0, 1 without MPI). */
static int rank(lua_State *L)
{
    lbind_check_args(L, 0, 0, "uq.rank", "()");
    lua_pushinteger(L, mq_cluster_rank());
    lua_pushinteger(L, mq_cluster_size());
    return 2;
}

/* uq.shard() -> i, n: this process's shard (from 1) and the shard count
 * (mavuq --shard i/n), or nil outside a shard. */
static int shard_of_process(lua_State *L)
{
    lbind_check_args(L, 0, 0, "uq.shard", "()");
    int shard, shards;
    if (!lbind_shard(L, &shard, &shards)) {
        lua_pushnil(L);
        return 1;
    }
    lua_pushinteger(L, shard);
    lua_pushinteger(L, shards);
    return 2;
}

void lbind_shard_functions(lua_State *L)
{
    lua_pushcfunction(L, shard_of_process);
    lua_setfield(L, -2, "shard");
    lua_pushcfunction(L, merge);
    lua_setfield(L, -2, "merge");
    lua_pushcfunction(L, rank);
    lua_setfield(L, -2, "rank");
}
