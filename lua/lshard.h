/*
 * lshard.h - ensembles split over processes (private to lua/): shards for
 * job arrays (mavuq --shard i/n, uq.merge, mavuq --merge) and the ranks
 * of an MPI job.
 */
#ifndef LSHARD_H
#define LSHARD_H

#include <lua.h>

#include "lmodel.h"

/* Read "i/n" (1 <= i <= n) into *shard and *shards; 0 when it is not one. */
int lbind_parse_shard(const char *text, int *shard, int *shards);
/* Make this process shard `shard` of `shards` of every ensemble. */
void lbind_set_shard(lua_State *L, int shard, int shards);
/* The samples lo .. hi - 1 of an ensemble of n this process runs; 1 when
 * it is a shard, 0 (all of them) otherwise. */
int lbind_shard_range(lua_State *L, int n, int *lo, int *hi);
/* This process's shard and shard count: 1 when it is a shard, 0 (0 of 0)
 * when it runs whole. */
int lbind_shard(lua_State *L, int *shard, int *shards);
/* Refuse fn in a shard: it needs every run at once. */
void lbind_shard_refuse(lua_State *L, const char *fn);
/* Save the shard result at stack index result (its origin set) with the
 * fit it asks for (NULL: Monte Carlo) to shard<i>of<n>.<k>.h5, k counting
 * the ensembles saved; say so on stderr. */
void lbind_shard_save(lua_State *L, int result, const model *fit, const char *fn);
/* mavuq --merge out files...: merge the n shard files, save the result to
 * out and print it (raises errors). */
int lbind_merge_command(lua_State *L, const char *out, char **files, int n);
/* Set uq.merge and uq.rank in the module table on top. */
void lbind_shard_functions(lua_State *L);

#endif
