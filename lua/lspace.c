/*
 * lspace.c - the stochastic space of a scenario or of a Lua function, and
 * s:inputs(): the random inputs are handed to the core's builder
 * (mq_space_builder), which orders them, counts each once, names them
 * after their place and assembles their copulas' correlation.
 *
 * A scenario hands them over in this order: the plant's, the
 * controller's, the disturbances' (in the order listed), then the
 * mission's, each in the order of its parameters and their elements (the
 * mission: its speed, then its waypoints point after point, x, y, z); an
 * input is known by its base (0.2 + 0.1 * xi is xi's), and the copula of
 * a base is handed over before the base, so that a parameter of germs
 * refuses one in a copula where it meets it. A function's inputs are
 * those listed, each once, called x1, x2, ... unless named.
 */
#include <stdlib.h>

#include <lauxlib.h>

#include "lcopula.h"
#include "lmodel.h"
#include "lrandom.h"
#include "lscenario.h"
#include "lspace.h"
#include "lutil.h"

#define SPACE_T "mavuq.space"

/* A space being built (the builder), then built (the space, its
 * bindings and germs), freed by the collector. */
typedef struct {
    mq_space_builder *builder;
    mq_space *space;
    mq_binding *bindings;
    mq_germ *germs;
} space_box;

static int space_gc(lua_State *L)
{
    space_box *box = lua_touserdata(L, 1);
    mq_space_builder_free(box->builder);
    mq_space_free(box->space);
    free(box->bindings);
    free(box->germs);
    *box = (space_box){ NULL, NULL, NULL, NULL };
    return 0;
}

/* Push a box with the builder of the inputs of loop (NULL: of no place). */
static space_box *push_builder(lua_State *L, const mq_loop *loop, const char *fn)
{
    space_box *box = lbind_push_collected(L, sizeof(space_box), SPACE_T, space_gc);
    mq_error err;
    if (!(box->builder = mq_space_builder_new(loop, &err)))
        luaL_error(L, "%s: %s", fn, err.msg);
    return box;
}

/* Fill sp with the space of the box on top (its germs made); pushes the
 * list of its inputs' names. */
static void adopt(lua_State *L, lbind_space *sp, const char *fn)
{
    space_box *box = lua_touserdata(L, -1);
    if (!(box->germs = mq_space_germs(box->space, 1)))
        luaL_error(L, "%s: out of memory for the inputs' germs", fn);
    sp->space = box->space;
    sp->ninputs = mq_space_dim(box->space);
    sp->dists = mq_space_dists(box->space);
    sp->bindings = box->bindings;
    sp->germs = box->germs;
    sp->correlation = mq_space_correlation(box->space);
    sp->factor = mq_space_factor(box->space);
    lua_createtable(L, sp->ninputs, 0);
    for (int k = 0; k < sp->ninputs; k++) {
        lua_pushstring(L, mq_space_name(box->space, k));
        lua_rawseti(L, -2, k + 1);
    }
}

/* Make the space of the builder of the box on top into sp; pushes the
 * list of its inputs' names. */
static void finish(lua_State *L, lbind_space *sp, const char *fn)
{
    space_box *box = lua_touserdata(L, -1);
    mq_error err;
    box->space = mq_space_builder_finish(box->builder, &box->bindings, &sp->nbindings, &err);
    mq_space_builder_free(box->builder);
    box->builder = NULL;
    if (!box->space)
        luaL_error(L, "%s: %s", fn, err.msg);
    adopt(L, sp, fn);
}

/* Hand b the random inputs bound in part `part` of a scenario: its
 * parameters p, their random inputs in the table at `bound`
 * (bound[param][element] = input, as lmodel.c keeps them); `given` as for
 * lbind_copula_add. */
static void add_part(lua_State *L, mq_space_builder *b, int part, const mq_params *p, int bound,
                     int given)
{
    const mq_schema *schema = mq_params_schema(p);
    for (int i = 0; i < schema->nparams; i++) {
        if (lua_rawgeti(L, bound, i + 1) != LUA_TTABLE) {
            lua_pop(L, 1);
            continue;
        }
        for (int e = 1; e <= mq_params_get(p, i).n; e++) {
            if (lua_rawgeti(L, -1, e) == LUA_TNIL) {
                lua_pop(L, 1);
                continue;
            }
            const random_input *r = lbind_test_random(L, -1);
            lbind_push_random_base(L, -1);
            const random_input *base = lbind_test_random(L, -1);
            lbind_copula_add(L, -1, b, given, "scenario");
            mq_error err;
            if (mq_space_builder_bind(b, lua_topointer(L, -1), &base->dist, base->name, part, i,
                                      e - 1, r->scale, r->offset, &err) < 0)
                luaL_error(L, "scenario: %s", err.msg);
            lua_pop(L, 2);
        }
        lua_pop(L, 1);
    }
}

void lbind_scenario_space(lua_State *L, int sidx, lbind_space *sp)
{
    sidx = lua_absindex(L, sidx);
    mq_loop loop;
    lbind_scenario_loop(L, sidx, &loop);
    mq_space_builder *b = push_builder(L, &loop, "scenario")->builder;
    lua_newtable(L);
    int given = lua_gettop(L);
    for (int part = 0; part < MQ_PARTS; part++) {
        if (part == MQ_PART_MISSION) /* not a model: below */
            continue;
        model *m = lbind_scenario_part(L, sidx, part);
        if (m) {
            lbind_model_bindings(L, lua_gettop(L));
            add_part(L, b, part, m->p, lua_gettop(L), given);
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
    }
    const mq_params *mission = lbind_scenario_mission(L, sidx);
    if (mission)
        add_part(L, b, MQ_PART_MISSION, mission, lua_gettop(L), given);
    lua_pop(L, 2);
    finish(L, sp, "scenario");
}

/* s:inputs() -> { {name=, distribution=, germ= [, correlation = { other =
 * r, ... }]}, ... }: the correlations of an input's normal score with
 * those of the others it is correlated with. */
int lbind_scenario_inputs(lua_State *L)
{
    lbind_check_args(L, 1, 0, "scenario:inputs", "()");
    lbind_space sp;
    lbind_scenario_space(L, 1, &sp);
    int names = lua_gettop(L), d = sp.ninputs;
    lua_createtable(L, d, 0);
    for (int k = 0; k < d; k++) {
        lua_createtable(L, 0, 4);
        for (int j = 0; sp.correlation && j < d; j++) {
            double r = sp.correlation[k * d + j];
            if (j == k || r == 0)
                continue;
            if (lua_getfield(L, -1, "correlation") == LUA_TNIL) {
                lua_pop(L, 1);
                lua_newtable(L);
                lua_pushvalue(L, -1);
                lua_setfield(L, -3, "correlation");
            }
            lua_rawgeti(L, names, j + 1);
            lua_pushnumber(L, r);
            lua_rawset(L, -3);
            lua_pop(L, 1);
        }
        lua_rawgeti(L, names, k + 1);
        lua_setfield(L, -2, "name");
        random_input r = { sp.dists[k], "", 1, 0 }; /* a view: sp.dists holds no reference */
        lbind_push_random_string(L, &r);
        lua_setfield(L, -2, "distribution");
        lua_pushstring(L, lbind_germ_name(sp.germs[k]));
        lua_setfield(L, -2, "germ");
        lua_rawseti(L, -2, k + 1);
    }
    return 1;
}

void lbind_function_space(lua_State *L, int idx, lbind_space *sp, const char *fn)
{
    idx = lua_absindex(L, idx);
    lbind_check_table(L, idx, fn, "inputs");
    int n = (int)lbind_array_len(L, idx, fn, "inputs");
    mq_space_builder *b = push_builder(L, NULL, fn)->builder;
    lua_newtable(L);
    int given = lua_gettop(L);
    for (int k = 1; k <= n; k++) {
        lua_rawgeti(L, idx, k);
        if (!lbind_test_random(L, -1))
            luaL_error(L, "%s: inputs[%d]: expected a random input (uq.normal, uq.uniform, "
                          "uq.lognormal), got %s", fn, k, luaL_typename(L, -1));
        lbind_push_random_base(L, -1);
        const random_input *base = lbind_test_random(L, -1);
        lbind_copula_add(L, -1, b, given, fn);
        mq_error err;
        int index = mq_space_builder_input(b, lua_topointer(L, -1), &base->dist, base->name,
                                           &err);
        if (index < 0)
            luaL_error(L, "%s: inputs[%d]: %s", fn, k, err.msg);
        if (index < k - 1)
            luaL_error(L, "%s: inputs[%d]: the same random input is listed twice", fn, k);
        lua_pop(L, 2);
    }
    lua_pop(L, 1);
    finish(L, sp, fn);
}

void lbind_named_space(lua_State *L, int names_idx, int d, const mq_dist *dists,
                       lbind_space *sp, const char *fn)
{
    names_idx = lua_absindex(L, names_idx);
    const char **names = lua_newuserdatauv(L, sizeof(char *) * (size_t)(d + 1), 0);
    for (int k = 0; k < d; k++) {
        lua_rawgeti(L, names_idx, k + 1);
        names[k] = lua_tostring(L, -1); /* kept alive by the list */
        lua_pop(L, 1);
    }
    space_box *box = lbind_push_collected(L, sizeof(space_box), SPACE_T, space_gc);
    mq_error err;
    if (!(box->space = mq_space_new(d, dists, names, NULL, &err)))
        luaL_error(L, "%s: %s", fn, err.msg);
    adopt(L, sp, fn);
    sp->nbindings = 0;
}
