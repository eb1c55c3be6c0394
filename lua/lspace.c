/*
 * lspace.c - the stochastic space of a scenario or of a Lua function: its
 * random inputs in a stable order, where each is bound, their germs and
 * the correlation of the copulas they are in; and s:inputs().
 *
 * A scenario lists its random inputs in this order: the plant's, the
 * controller's, the disturbances' (in the order listed), then the
 * mission's, each in the order of its parameters and their elements (the
 * mission: its speed, then its waypoints point after point, x, y, z); an
 * input used twice, itself or through an affine function of it (0.2 + 0.1
 * * xi), counts once, where it is first met. An unnamed input is called
 * after that place, "<component>.<parameter>" or
 * "<component>.<parameter>[k]", and for the mission "mission.speed" or
 * "mission.waypoints[i][k]" (coordinate k of point i). A parameter of
 * germs (MQ_GERMS) takes independent standard normals only.
 */
#include <stdio.h>
#include <string.h>

#include <lauxlib.h>

#include "lcopula.h"
#include "lmodel.h"
#include "lrandom.h"
#include "lscenario.h"
#include "lspace.h"
#include "lutil.h"

/* The most random bindings of a scenario (and so its most inputs). */
enum { MAX_BINDINGS = 512 };

/* The correlation of the inputs of sp (seen: base -> index) and its
 * factor, kept on the stack below the names at `names`; inputs in a
 * copula take normal germs. */
static void gather_copulas(lua_State *L, lbind_space *sp, int seen, int names)
{
    int d = sp->ninputs;
    sp->correlation = lbind_push_correlation(L, seen, d);
    sp->factor = sp->correlation ? lua_newuserdatauv(L, sizeof(double) * (size_t)d * (size_t)d, 0)
                                 : NULL;
    if (!sp->factor)
        lua_pushnil(L);
    lua_rotate(L, names, 2); /* both below the names */
    mq_error err;
    if (sp->correlation && mq_correlation_factor(sp->correlation, d, sp->factor, &err) != MQ_OK)
        luaL_error(L, "inputs: correlation: %s", err.msg);
    for (int k = 0; k < d; k++)
        sp->germs[k] = mq_inputs_germ(sp->dists, sp->factor, d, k);
}

/* Add the base of input r (at stack idx) to the space, or find it there;
 * names and seen are stack indices of the name list and the base input ->
 * index map. Returns its index. */
static int add_input(lua_State *L, lbind_space *sp, int idx, const char *place, int names, int seen)
{
    lbind_push_random_base(L, idx);
    int base = lua_gettop(L);
    lua_pushvalue(L, base);
    if (lua_rawget(L, seen) == LUA_TNUMBER) {
        int k = (int)lua_tointeger(L, -1);
        lua_pop(L, 2);
        return k;
    }
    lua_pop(L, 1);
    random_input *r = lbind_test_random(L, base);
    int k = sp->ninputs++;
    sp->dists[k] = r->dist;
    sp->germs[k] = mq_dist_germ(&r->dist);
    lua_pushstring(L, r->name[0] ? r->name : place);
    lua_rawseti(L, names, k + 1);
    lua_pushinteger(L, k);
    lua_rawset(L, seen); /* pops the base and k */
    return k;
}

/* True when the scenario at sidx lists, besides m (its part `part`), another
 * disturbance model of the same component: their inputs' places then say
 * which entry they belong to. */
static int another_of_the_same(lua_State *L, int sidx, int part, const model *m)
{
    int found = 0;
    for (int j = MQ_PART_DISTURBANCE; j < MQ_PART_MISSION && !found; j++) {
        model *other = lbind_scenario_part(L, sidx, j);
        found = j != part && other && other != m && other->c == m->c;
        lua_pop(L, 1);
    }
    return found;
}

/* Add the random inputs bound in part `part` of a scenario to sp: its
 * parameters p, their random inputs in the table at `bound`
 * (bound[param][element] = input, as lmodel.c keeps them), named after
 * who; names and seen as for add_input. */
static void add_part(lua_State *L, lbind_space *sp, int part, const mq_params *p, int bound,
                     const char *who, int names, int seen)
{
    const mq_schema *schema = mq_params_schema(p);
    for (int i = 0; i < schema->nparams; i++) {
        if (lua_rawgeti(L, bound, i + 1) != LUA_TTABLE) {
            lua_pop(L, 1);
            continue;
        }
        const mq_param *ps = &schema->params[i];
        for (int e = 1; e <= mq_params_get(p, i).n; e++) {
            if (lua_rawgeti(L, -1, e) == LUA_TNIL) {
                lua_pop(L, 1);
                continue;
            }
            if (sp->nbindings >= MAX_BINDINGS)
                luaL_error(L, "scenario: expected at most %d random bindings", MAX_BINDINGS);
            char place[128];
            if (ps->type == MQ_TABLE)
                snprintf(place, sizeof place, "%s.%s[%d][%d]", who, ps->name,
                         (e - 1) / ps->size + 1, (e - 1) % ps->size + 1);
            else if (ps->type == MQ_VECTOR)
                snprintf(place, sizeof place, "%s.%s[%d]", who, ps->name, e);
            else
                snprintf(place, sizeof place, "%s.%s", who, ps->name);
            const random_input *r = lbind_test_random(L, -1);
            if ((ps->flags & MQ_GERMS) && !lbind_random_is_standard(r)) {
                lbind_push_random_string(L, r);
                luaL_error(L, "scenario: %s: expected a standard-normal germ, uq.normal(0, "
                           "1), got %s", place, lua_tostring(L, -1));
            }
            if ((ps->flags & MQ_GERMS) && lbind_random_correlated(L, -1))
                luaL_error(L, "scenario: %s: expected independent standard-normal germs, "
                           "got one in a copula (uq.correlate)", place);
            int k = add_input(L, sp, lua_gettop(L), place, names, seen);
            sp->bindings[sp->nbindings++] = (mq_binding){ part, i, e - 1, k, r->scale,
                                                          r->offset };
            lua_pop(L, 1);
        }
        lua_pop(L, 1);
    }
}

/* The stochastic space of the scenario at sidx: pushes the list of input
 * names and fills sp (its buffers kept on the stack below the names). */
void lbind_scenario_space(lua_State *L, int sidx, lbind_space *sp)
{
    memset(sp, 0, sizeof *sp);
    sp->dists = lua_newuserdatauv(L, sizeof(mq_dist) * MAX_BINDINGS, 0);
    sp->bindings = lua_newuserdatauv(L, sizeof(mq_binding) * MAX_BINDINGS, 0);
    sp->germs = lua_newuserdatauv(L, sizeof(mq_germ) * MAX_BINDINGS, 0);
    lua_newtable(L);
    int seen = lua_gettop(L);
    lua_newtable(L);
    int names = lua_gettop(L);
    for (int part = 0; part < MQ_PART_MISSION; part++) {
        model *m = lbind_scenario_part(L, sidx, part);
        if (!m) {
            lua_pop(L, 1);
            continue;
        }
        int midx = lua_gettop(L);
        char who[96];
        snprintf(who, sizeof who, "%s", m->label);
        if (part >= MQ_PART_DISTURBANCE && another_of_the_same(L, sidx, part, m))
            snprintf(who, sizeof who, "disturbance[%d].%s", part - MQ_PART_DISTURBANCE + 1,
                     m->label);
        lbind_model_bindings(L, midx);
        add_part(L, sp, part, m->p, lua_gettop(L), who, names, seen);
        lua_pop(L, 2);
    }
    const mq_params *mission = lbind_scenario_mission(L, sidx);
    if (mission)
        add_part(L, sp, MQ_PART_MISSION, mission, lua_gettop(L), "mission", names, seen);
    lua_pop(L, 1);
    gather_copulas(L, sp, seen, names);
    lua_remove(L, seen);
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

/* The input names of the list at names_idx (n of them) as a Lua-owned
 * array (left on the stack). */
const char **lbind_space_names(lua_State *L, int names_idx, int n)
{
    const char **names = lua_newuserdatauv(L, sizeof(char *) * (size_t)(n + 1), 0);
    for (int k = 0; k < n; k++) {
        lua_rawgeti(L, names_idx, k + 1);
        names[k] = lua_tostring(L, -1); /* kept alive by the list */
        lua_pop(L, 1);
    }
    return names;
}

/* The space of the inputs listed at idx (distinct random inputs); pushes
 * the list of their names. */
void lbind_function_space(lua_State *L, int idx, lbind_space *sp, const char *fn)
{
    lbind_check_table(L, idx, fn, "inputs");
    int n = (int)lbind_array_len(L, idx, fn, "inputs");
    memset(sp, 0, sizeof *sp);
    sp->dists = lua_newuserdatauv(L, sizeof(mq_dist) * (size_t)(n + 1), 0);
    sp->germs = lua_newuserdatauv(L, sizeof(mq_germ) * (size_t)(n + 1), 0);
    lua_newtable(L);
    int seen = lua_gettop(L);
    lua_newtable(L);
    int names = lua_gettop(L);
    for (int k = 1; k <= n; k++) {
        lua_rawgeti(L, idx, k);
        if (!lbind_test_random(L, -1))
            luaL_error(L, "%s: inputs[%d]: expected a random input (uq.normal, uq.uniform, "
                          "uq.lognormal), got %s", fn, k, luaL_typename(L, -1));
        char place[32];
        snprintf(place, sizeof place, "x%d", k);
        int before = sp->ninputs;
        add_input(L, sp, lua_gettop(L), place, names, seen);
        if (sp->ninputs == before)
            luaL_error(L, "%s: inputs[%d]: the same random input is listed twice", fn, k);
        lua_pop(L, 1);
    }
    gather_copulas(L, sp, seen, names);
    lua_remove(L, seen);
}

