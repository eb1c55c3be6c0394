/*
 * loptions.c - options tables read by a schema: every key known (else the
 * nearest name offered, by the core's mq_suggest_name), every value of its
 * option's kind and range, defaults filled in, and the same schema printed
 * by help.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <lauxlib.h>

#include "loptions.h"
#include "lutil.h"

/* The kinds, in the order of their bits, as help names them (an object by
 * its type). */
static const char *const kind_names[] = { "number", "integer", "boolean",  "string", "choice",
                                          "numbers", "table", "function", "object" };
enum { KINDS = sizeof kind_names / sizeof *kind_names };

/* The name of an OBJECT's type: its metatable's past the last '.'. */
static const char *object_name(const lbind_option *o)
{
    const char *dot = strrchr(o->type, '.');
    return dot ? dot + 1 : o->type;
}

/* Append printf-style text to the string buf of size len. */
static void append(char *buf, size_t len, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void append(char *buf, size_t len, const char *fmt, ...)
{
    size_t used = strlen(buf);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf + used, len - used, fmt, ap);
    va_end(ap);
}

/* Append the range of o's numbers: " in [a, b]", " > a", or nothing. */
static void append_range(char *buf, size_t len, const lbind_option *o)
{
    if (!(o->min < o->max))
        return;
    int lo = isfinite(o->min), hi = isfinite(o->max);
    char min[32], max[32]; /* exact: a limit of 2^53 reads 9007199254740992 */
    mq_format_number(o->min, min, sizeof min);
    mq_format_number(o->max, max, sizeof max);
    if (lo && hi)
        append(buf, len, " in %c%s, %s%c", o->flags & OPT_MIN_OPEN ? '(' : '[', min, max,
               o->flags & OPT_MAX_OPEN ? ')' : ']');
    else if (lo)
        append(buf, len, " %s %s", o->flags & OPT_MIN_OPEN ? ">" : ">=", min);
    else
        append(buf, len, " %s %s", o->flags & OPT_MAX_OPEN ? "<" : "<=", max);
}

/* What a value of o must be, "an integer in [2, 100000]", "a function or a
 * scenario", into buf. */
static void expectation(const lbind_option *o, char *buf, size_t len)
{
    buf[0] = '\0';
    for (int k = 0; k < KINDS; k++) {
        unsigned bit = 1u << k;
        if (!(o->kind & bit))
            continue;
        append(buf, len, "%s", buf[0] ? " or " : "");
        if (bit == OPT_NUMBER || bit == OPT_INTEGER) {
            append(buf, len, bit == OPT_NUMBER ? "a number" : "an integer");
            append_range(buf, len, o);
        } else if (bit == OPT_CHOICE) {
            append(buf, len, "one of ");
            for (int j = 0; o->choices[j]; j++)
                append(buf, len, "%s'%s'", j ? ", " : "", o->choices[j]);
        } else if (bit == OPT_NUMBERS) {
            append(buf, len, "an array of 1 to %d numbers", o->most);
            append_range(buf, len, o);
        } else if (bit == OPT_OBJECT) {
            append(buf, len, "a %s", object_name(o));
        } else if (bit == OPT_STRING && o->most > 0) {
            append(buf, len, "a string of at most %d bytes", o->most);
        } else {
            append(buf, len, "a %s", kind_names[k]);
        }
    }
}

/* Raise "fn: option 'name': expected <o's expectation>, got <given>". */
static int refuse(lua_State *L, const lbind_options *s, const char *name, const lbind_option *o,
                  const char *given)
{
    char want[256];
    expectation(o, want, sizeof want);
    return luaL_error(L, "%s: option '%s': expected %s, got %s", s->fn, name, want, given);
}

/* Check the number at idx against o's range (an integer's too); name is
 * the option's, or an element's ("sigmas[2]"). */
static void check_number(lua_State *L, int idx, const lbind_options *s, const char *name,
                         const lbind_option *o, int integer)
{
    double x = lua_tonumber(L, idx);
    int exact = 1;
    if (integer)
        lua_tointegerx(L, idx, &exact);
    int ok = isfinite(x) && exact;
    if (ok && o->min < o->max)
        ok = (o->flags & OPT_MIN_OPEN ? x > o->min : x >= o->min) &&
             (o->flags & OPT_MAX_OPEN ? x < o->max : x <= o->max);
    if (!ok) {
        char given[32];
        mq_format_number(x, given, sizeof given);
        lbind_option element = *o; /* what a number of o must be, not o's other kinds */
        element.kind = integer ? OPT_INTEGER : OPT_NUMBER;
        refuse(L, s, name, &element, given);
    }
}

/* The names of s's options, for a suggestion; pushed as a userdata. */
static const char **push_names(lua_State *L, const lbind_options *s)
{
    const char **names = lua_newuserdatauv(L, sizeof(char *) * (size_t)(s->n + 1), 0);
    for (int i = 0; i < s->n; i++)
        names[i] = s->options[i].name;
    return names;
}

/* The index of the option called key, or -1. */
static int option_index(const lbind_options *s, const char *key)
{
    for (int i = 0; i < s->n; i++)
        if (strcmp(s->options[i].name, key) == 0)
            return i;
    return -1;
}

/* Refuse the key at idx: "fn: no option 'x' (did you mean 'y'?) (options: ...)". */
static int refuse_key(lua_State *L, const lbind_options *s, int idx)
{
    const char *key = luaL_tolstring(L, idx, NULL);
    int near = mq_suggest_name(key, push_names(L, s), s->n);
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    for (int i = 0; i < s->n; i++) {
        luaL_addstring(&b, i ? ", " : "");
        luaL_addstring(&b, s->options[i].name);
    }
    luaL_pushresult(&b);
    return luaL_error(L, "%s: no option '%s'%s%s%s (options: %s)", s->fn, key,
                      near >= 0 ? " (did you mean '" : "", near >= 0 ? s->options[near].name : "",
                      near >= 0 ? "'?)" : "", lua_tostring(L, -1));
}

/* Check the array of numbers on the top (option o). */
static void check_numbers(lua_State *L, const lbind_options *s, const lbind_option *o)
{
    char what[96], given[32];
    snprintf(what, sizeof what, "option '%s'", o->name);
    lua_Integer n = lbind_array_len(L, -1, s->fn, what);
    if (n < 1 || n > o->most) {
        snprintf(given, sizeof given, n ? "%lld values" : "an empty table", (long long)n);
        refuse(L, s, o->name, o, given);
    }
    for (lua_Integer k = 1; k <= n; k++) {
        snprintf(what, sizeof what, "%s[%lld]", o->name, (long long)k);
        if (lua_geti(L, -1, k) != LUA_TNUMBER) {
            lbind_option element = *o;
            element.kind = OPT_NUMBER;
            refuse(L, s, what, &element, luaL_typename(L, -1));
        }
        check_number(L, -1, s, what, o, 0);
        lua_pop(L, 1);
    }
}

/* The index of the choice `given` of option o, or a raised error offering
 * the nearest. */
static int choice_index(lua_State *L, const lbind_options *s, const lbind_option *o,
                        const char *given)
{
    int n = 0;
    while (o->choices[n] && strcmp(o->choices[n], given) != 0)
        n++;
    if (!o->choices[n]) {
        int near = mq_suggest_name(given, o->choices, n);
        lua_pushfstring(L, "'%s'%s%s%s", given, near >= 0 ? " (did you mean '" : "",
                        near >= 0 ? o->choices[near] : "", near >= 0 ? "'?)" : "");
        refuse(L, s, o->name, o, lua_tostring(L, -1));
    }
    return n;
}

/* Check the value on the top, given for option o, and leave it as the
 * function reads it (an integer, a choice's index). */
static void check_value(lua_State *L, const lbind_options *s, const lbind_option *o)
{
    int t = lua_type(L, -1);
    unsigned k = o->kind;
    unsigned bit = t == LUA_TNUMBER     ? k & (OPT_NUMBER | OPT_INTEGER)
                   : t == LUA_TBOOLEAN  ? k & OPT_BOOLEAN
                   : t == LUA_TSTRING   ? k & (OPT_STRING | OPT_CHOICE)
                   : t == LUA_TTABLE    ? k & (OPT_NUMBERS | OPT_TABLE)
                   : t == LUA_TFUNCTION ? k & OPT_FUNCTION
                   : (k & OPT_OBJECT) && luaL_testudata(L, -1, o->type) ? OPT_OBJECT
                                                                         : 0;
    if (!bit)
        refuse(L, s, o->name, o, luaL_typename(L, -1));
    if (bit & (OPT_NUMBER | OPT_INTEGER)) {
        int integer = !(bit & OPT_NUMBER);
        check_number(L, -1, s, o->name, o, integer);
        if (integer) {
            lua_pushinteger(L, lua_tointeger(L, -1));
            lua_replace(L, -2);
        }
    } else if (bit & (OPT_STRING | OPT_CHOICE)) {
        char what[96];
        snprintf(what, sizeof what, "option '%s'", o->name);
        const char *given = lbind_text(L, -1, s->fn, what);
        if ((bit & OPT_STRING) && o->most > 0 && lua_rawlen(L, -1) > (size_t)o->most)
            refuse(L, s, o->name, o,
                   lua_pushfstring(L, "%d bytes", (int)lua_rawlen(L, -1)));
        if (bit & OPT_CHOICE) {
            lua_pushinteger(L, choice_index(L, s, o, given));
            lua_replace(L, -2);
        }
    } else if (bit == OPT_NUMBERS) {
        check_numbers(L, s, o);
    }
}

/* Push the default of option o (nil for none; an error when it is required). */
static void push_default(lua_State *L, const lbind_options *s, const lbind_option *o)
{
    if (o->flags & OPT_REQUIRED)
        refuse(L, s, o->name, o, "nil");
    if (!o->def) {
        lua_pushnil(L);
    } else if (o->kind & OPT_BOOLEAN) {
        lua_pushboolean(L, strcmp(o->def, "true") == 0);
    } else if (o->kind & OPT_CHOICE) {
        lua_pushinteger(L, choice_index(L, s, o, o->def));
    } else if (o->kind & OPT_NUMBERS) { /* "{1, 3}" */
        lua_newtable(L);
        char *end;
        const char *p = o->def + 1;
        for (double x = strtod(p, &end); end != p; x = strtod(p, &end)) {
            lua_pushnumber(L, x);
            lua_rawseti(L, -2, (lua_Integer)lua_rawlen(L, -2) + 1);
            p = end + strspn(end, ", ");
        }
    } else if (o->kind & (OPT_NUMBER | OPT_INTEGER)) {
        if (!lua_stringtonumber(L, o->def))
            luaL_error(L, "%s: option '%s': its default '%s' is no number", s->fn, o->name,
                       o->def);
    } else {
        lua_pushstring(L, o->def);
    }
}

int lbind_options_read(lua_State *L, int idx, const lbind_options *s)
{
    idx = idx ? lua_absindex(L, idx) : 0;
    int given = idx && !lua_isnoneornil(L, idx);
    if (given && !lua_istable(L, idx))
        luaL_error(L, "%s: options: expected a table, got %s", s->fn, luaL_typename(L, idx));
    if (given)
        for (lua_pushnil(L); lua_next(L, idx); lua_pop(L, 1))
            if (lua_type(L, -2) != LUA_TSTRING || option_index(s, lua_tostring(L, -2)) < 0)
                refuse_key(L, s, -2);
    luaL_checkstack(L, s->n + 8, "options");
    int base = lua_gettop(L) + 1;
    for (int i = 0; i < s->n; i++) {
        const lbind_option *o = &s->options[i];
        if (!given || lua_getfield(L, idx, o->name) == LUA_TNIL) {
            if (given)
                lua_pop(L, 1);
            push_default(L, s, o);
        } else {
            check_value(L, s, o);
        }
    }
    return base;
}

/* Add option o's default as Lua writes it ("lm" quoted). */
static void add_default(luaL_Buffer *b, const lbind_option *o)
{
    int quoted = (o->kind & (OPT_STRING | OPT_CHOICE)) != 0;
    luaL_addstring(b, quoted ? "\"" : "");
    luaL_addstring(b, o->def);
    luaL_addstring(b, quoted ? "\"" : "");
}

void lbind_options_push_usage(lua_State *L, const lbind_options *s)
{
    const char *at = strstr(s->usage, "{...}");
    if (!at) {
        lua_pushstring(L, s->usage);
        return;
    }
    luaL_Buffer b;
    luaL_buffinit(L, &b);
    luaL_addlstring(&b, s->usage, (size_t)(at - s->usage));
    luaL_addstring(&b, "{ ");
    for (int i = 0; i < s->n; i++) {
        luaL_addstring(&b, i ? ", " : "");
        luaL_addstring(&b, s->options[i].name);
        luaL_addchar(&b, '=');
        if (s->options[i].def)
            add_default(&b, &s->options[i]);
    }
    luaL_addstring(&b, " }");
    luaL_addstring(&b, at + 5);
    luaL_pushresult(&b);
}

/* Whether what o takes says more than its kind's name: a range, the
 * choices, an array's length, or several kinds. */
static int says_more(const lbind_option *o)
{
    int ranged = (o->kind & (OPT_NUMBER | OPT_INTEGER)) && o->min < o->max;
    return ranged || (o->kind & (OPT_CHOICE | OPT_NUMBERS)) || (o->kind & (o->kind - 1)) ||
           ((o->kind & OPT_STRING) && o->most > 0);
}

/* Print the options of s, each indented by `indent` spaces, the options of
 * an array's entries under it. */
static void print_options(lua_State *L, const lbind_options *s, int indent)
{
    for (int i = 0; i < s->n; i++) {
        const lbind_option *o = &s->options[i];
        char kind[64] = "", more[384] = "";
        for (int k = 0; k < KINDS; k++)
            if (o->kind & (1u << k))
                append(kind, sizeof kind, "%s%s", kind[0] ? " or " : "",
                       1u << k == OPT_OBJECT ? object_name(o) : kind_names[k]);
        if (says_more(o))
            expectation(o, more, sizeof more);
        if (o->def) {
            luaL_Buffer b;
            luaL_buffinit(L, &b);
            add_default(&b, o);
            luaL_pushresult(&b);
            append(more, sizeof more, "%sdefault %s", more[0] ? "; " : "", lua_tostring(L, -1));
            lua_pop(L, 1);
        }
        if (o->flags & OPT_REQUIRED)
            append(more, sizeof more, "%srequired", more[0] ? "; " : "");
        printf("%*s%-*s %-12s %s\n", indent, "", 18 - indent, o->name, kind, o->doc);
        if (more[0])
            printf("%*s%-12s %s\n", 19, "", "", more);
        if (o->entries) {
            printf("%*seach entry of %s:\n", indent + 2, "", o->name);
            print_options(L, o->entries, indent + 4);
        }
    }
}

void lbind_options_print(lua_State *L, const lbind_options *s)
{
    lbind_options_push_usage(L, s);
    printf("%s\n  %s\noptions:\n", lua_tostring(L, -1), s->doc);
    lua_pop(L, 1);
    print_options(L, s, 2);
}
