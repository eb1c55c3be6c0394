/*
 * lrandom.c - random inputs: uq.normal(mu, sigma [, name]),
 * uq.uniform(a, b [, name]), uq.lognormal(mu_log, sigma_log [, name]).
 * A random input stands wherever a model takes a real number (a number
 * parameter or one element of a vector parameter); the same input used in
 * two places is one random variable. Arithmetic with numbers makes an
 * affine function of an input, `0.2 + 0.1 * xi`, still that one random
 * variable: so one input drives several terms with their own coefficients
 * (the seed's Eq. 27 as printed, where xi_3 drives an amplitude and a
 * frequency). A sum or product of two inputs is refused: it is no single
 * input.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "lrandom.h"
#include "lutil.h"

static const char *const kind_names[] = { "normal", "uniform", "lognormal" };
static const char *const param_names[][2] = { { "mu", "sigma" }, { "a", "b" },
                                              { "mu_log", "sigma_log" } };

random_input *lbind_test_random(lua_State *L, int idx)
{
    return luaL_testudata(L, idx, RANDOM_T);
}

/* uq.normal / uq.uniform / uq.lognormal: the kind is upvalue 1. */
static int random_new(lua_State *L)
{
    mq_dist_kind kind = (mq_dist_kind)lua_tointeger(L, lua_upvalueindex(1));
    const char *fn = kind_names[kind];
    char where[32];
    snprintf(where, sizeof where, "uq.%s", fn);
    lbind_check_args(L, 0, 3, where, "(two parameters [, name])");
    for (int a = 1; a <= 2; a++)
        if (lua_type(L, a) != LUA_TNUMBER)
            return luaL_error(L, "uq.%s: %s: expected a number, got %s", fn,
                              param_names[kind][a - 1], luaL_typename(L, a));
    const char *name = lua_isnoneornil(L, 3) ? "" : lbind_text(L, 3, where, "name");
    if (strlen(name) >= sizeof(((random_input *)0)->name))
        return luaL_error(L, "uq.%s: name: expected at most %d characters, got %d", fn,
                          (int)sizeof(((random_input *)0)->name) - 1, (int)strlen(name));
    mq_dist d = { kind, lua_tonumber(L, 1), lua_tonumber(L, 2) };
    mq_error err;
    if (mq_dist_check(&d, &err) != MQ_OK)
        return luaL_error(L, "uq.%s: %s", fn, err.msg);
    random_input *r = lua_newuserdatauv(L, sizeof *r, 1);
    r->dist = d;
    strcpy(r->name, name);
    r->scale = 1;
    r->offset = 0;
    luaL_setmetatable(L, RANDOM_T);
    return 1;
}

void lbind_push_random_base(lua_State *L, int idx)
{
    idx = lua_absindex(L, idx);
    if (lua_getiuservalue(L, idx, 1) == LUA_TNIL) {
        lua_pop(L, 1);
        lua_pushvalue(L, idx);
    }
}

double lbind_random_nominal(const random_input *r)
{
    return r->offset + r->scale * mq_dist_value(&r->dist, 0);
}

int lbind_random_is_standard(const random_input *r)
{
    return r->dist.kind == MQ_DIST_NORMAL && r->dist.p1 == 0 && r->dist.p2 == 1 &&
           r->scale == 1 && r->offset == 0;
}

/* Push "normal(0.2, 0.1)", with " 'name'" when named, and "0.2 + 0.1 * "
 * before it for a derived input. */
void lbind_push_random_string(lua_State *L, const random_input *r)
{
    char buf[256], affine[80] = "";
    if (r->offset != 0 && r->scale != 1)
        snprintf(affine, sizeof affine, "%.6g + %.6g * ", r->offset, r->scale);
    else if (r->offset != 0)
        snprintf(affine, sizeof affine, "%.6g + ", r->offset);
    else if (r->scale != 1)
        snprintf(affine, sizeof affine, "%.6g * ", r->scale);
    snprintf(buf, sizeof buf, "%s%s(%.6g, %.6g)%s%s%s", affine, kind_names[r->dist.kind],
             r->dist.p1, r->dist.p2, r->name[0] ? " '" : "", r->name, r->name[0] ? "'" : "");
    lua_pushstring(L, buf);
}

/* Push offset + scale * (the input at idx): a derived input of its base. */
static void push_affine(lua_State *L, int idx, double scale, double offset, const char *op)
{
    const random_input *x = lbind_test_random(L, idx);
    double s = x->scale * scale, o = x->offset * scale + offset;
    if (!isfinite(s) || !isfinite(o) || s == 0)
        luaL_error(L, "random input %s a number: expected a finite number%s, got one that "
                   "makes the scale %g and the offset %g", op, s == 0 ? " other than 0" : "", s,
                   o);
    random_input *r = lua_newuserdatauv(L, sizeof *r, 1);
    *r = *x;
    r->scale = s;
    r->offset = o;
    luaL_setmetatable(L, RANDOM_T);
    lbind_push_random_base(L, idx);
    lua_setiuservalue(L, -2, 1);
}

/* The number operand of an arithmetic with a random input (the other
 * operand), or an error: two random inputs do not make one. */
static double operand(lua_State *L, int idx, const char *op)
{
    int isnum;
    double x = lua_tonumberx(L, idx, &isnum);
    if (!isnum)
        luaL_error(L, "random input %s %s: expected a number; %s of two random inputs is not "
                   "one input (bind each to its own parameter)", op,
                   lbind_test_random(L, idx) ? "a random input" : luaL_typename(L, idx),
                   op[0] == '+' || op[0] == '-' ? "a sum" : "a product");
    return x;
}

static int random_add(lua_State *L)
{
    int r = lbind_test_random(L, 1) ? 1 : 2;
    push_affine(L, r, 1, operand(L, 3 - r, "+"), "+");
    return 1;
}

static int random_sub(lua_State *L)
{
    if (lbind_test_random(L, 1))
        push_affine(L, 1, 1, -operand(L, 2, "-"), "-");
    else
        push_affine(L, 2, -1, operand(L, 1, "-"), "-");
    return 1;
}

static int random_mul(lua_State *L)
{
    int r = lbind_test_random(L, 1) ? 1 : 2;
    push_affine(L, r, operand(L, 3 - r, "*"), 0, "*");
    return 1;
}

static int random_div(lua_State *L)
{
    if (!lbind_test_random(L, 1))
        return luaL_error(L, "random input /: expected a random input divided by a number, got "
                             "a number divided by one (1 / X is no affine function of X)");
    double x = operand(L, 2, "/");
    push_affine(L, 1, 1 / x, 0, "/");
    return 1;
}

static int random_unm(lua_State *L)
{
    push_affine(L, 1, -1, 0, "-");
    return 1;
}

static int random_tostring(lua_State *L)
{
    lbind_push_random_string(L, lbind_check_self(L, 1, RANDOM_T, "random input"));
    return 1;
}

/* r.kind, r.name, r.germ, the two parameters by name, r.scale, r.offset. */
static int random_index(lua_State *L)
{
    random_input *r = lbind_check_self(L, 1, RANDOM_T, "random input");
    const char *key = lbind_text(L, 2, "random input", "field");
    if (strcmp(key, "scale") == 0)
        lua_pushnumber(L, r->scale);
    else if (strcmp(key, "offset") == 0)
        lua_pushnumber(L, r->offset);
    else if (strcmp(key, "kind") == 0)
        lua_pushstring(L, kind_names[r->dist.kind]);
    else if (strcmp(key, "name") == 0)
        lua_pushstring(L, r->name);
    else if (strcmp(key, "germ") == 0)
        lua_pushstring(L, mq_dist_germ(&r->dist) == MQ_GERM_NORMAL ? "normal" : "uniform");
    else if (strcmp(key, param_names[r->dist.kind][0]) == 0)
        lua_pushnumber(L, r->dist.p1);
    else if (strcmp(key, param_names[r->dist.kind][1]) == 0)
        lua_pushnumber(L, r->dist.p2);
    else
        return luaL_error(L, "%s: no field '%s' (fields: kind, name, germ, %s, %s, scale, "
                             "offset)",
                          kind_names[r->dist.kind], key, param_names[r->dist.kind][0],
                          param_names[r->dist.kind][1]);
    return 1;
}

/* __complete: the fields, for TAB completion. */
static int random_complete(lua_State *L)
{
    random_input *r = lbind_check_self(L, 1, RANDOM_T, "random input");
    const char *const fields[] = { "kind", "name", "germ", param_names[r->dist.kind][0],
                                   param_names[r->dist.kind][1], "scale", "offset", NULL };
    lbind_push_names(L, fields, NULL, 0);
    return 1;
}

void lbind_random_metatable(lua_State *L)
{
    static const luaL_Reg meta[] = {
        { "__tostring", random_tostring }, { "__index", random_index },
        { "__complete", random_complete }, { "__add", random_add }, { "__sub", random_sub },
        { "__mul", random_mul }, { "__div", random_div }, { "__unm", random_unm },
        { NULL, NULL },
    };
    luaL_newmetatable(L, RANDOM_T);
    luaL_setfuncs(L, meta, 0);
    lbind_read_only(L, "random input", "make another, such as 2 * x or uq.normal(...)");
    lua_pop(L, 1);
}

void lbind_random_functions(lua_State *L)
{
    for (int k = 0; k < 3; k++) {
        lua_pushinteger(L, k);
        lua_pushcclosure(L, random_new, 1);
        lua_setfield(L, -2, kind_names[k]);
    }
}
