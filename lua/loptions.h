/*
 * loptions.h - the options table of a function of the binding, read by a
 * schema (private to lua/): each option's name, kind, range, default and
 * doc, which the reader checks and help prints, so that neither drifts from
 * what the function takes. Messages have one shape:
 *   fn: no option 'pionts' (did you mean 'points'?) (options: points, at)
 *   fn: option 'points': expected an integer in [2, 100000], got 1
 */
#ifndef LOPTIONS_H
#define LOPTIONS_H

#include <lua.h>

/* What an option takes: one kind or several (bits). */
enum {
    OPT_NUMBER = 1u << 0,   /* a finite number, in [min, max] when min < max */
    OPT_INTEGER = 1u << 1,  /* an integer (or a float of an integer's value), in [min, max]
                               when min < max */
    OPT_BOOLEAN = 1u << 2,
    OPT_STRING = 1u << 3,   /* a string without NUL bytes, of at most `most` bytes when
                               most > 0 */
    OPT_CHOICE = 1u << 4,   /* one of the strings `choices` */
    OPT_NUMBERS = 1u << 5,  /* an array of 1 to `most` numbers, each in [min, max] when
                               min < max */
    OPT_TABLE = 1u << 6,    /* a table, whose contents the function reads (an array of
                               tables of the options `entries` when they are given) */
    OPT_FUNCTION = 1u << 7,
    OPT_OBJECT = 1u << 8    /* a userdata of metatable `type` (RESULT_T: "a result") */
};

/* flags of an option */
#define OPT_MIN_OPEN 1u /* the range excludes min */
#define OPT_MAX_OPEN 2u /* the range excludes max */
#define OPT_REQUIRED 4u /* no default: the caller must give it */

struct lbind_options;

/* One option of a function. */
typedef struct {
    const char *name;
    unsigned kind;              /* OPT_* bits */
    const char *def;            /* the default as Lua writes it, without quotes ("200",
                                   "lm", "true", "{1, 3}"); NULL: none */
    double min, max;            /* the range of a number (see kind) */
    unsigned flags;             /* OPT_MIN_OPEN, OPT_MAX_OPEN, OPT_REQUIRED */
    int most;                   /* NUMBERS: the longest array; STRING: the longest string */
    const char *const *choices; /* CHOICE: the names, NULL-terminated */
    const char *type;           /* OBJECT: the metatable */
    const struct lbind_options *entries; /* TABLE: the options of each element, read by
                                            the function, shown by help */
    const char *doc;            /* one line */
} lbind_option;

/* The options of one function, and how help shows it. */
typedef struct lbind_options {
    const char *fn;             /* the function in messages: "uq.calibrate", "pdf" */
    const char *usage;          /* how it is called, "{...}" standing for the options:
                                   "r:pdf(name [, t] [, {...}])" */
    const char *doc;            /* what it does, one line */
    const lbind_option *options;
    int n;
} lbind_options;

/* The number of elements of a static array (a schema's options). */
#define LBIND_COUNT(a) ((int)(sizeof(a) / sizeof *(a)))

/* Check the options table at idx (0, none or nil: no options; anything else
 * but a table is refused) against s and push the value of each option, in
 * s's order: the one given, else the default, else nil (an INTEGER as an
 * integer, a CHOICE as the index of its name, NUMBERS as an array);
 * returns the stack index of the first. Raises "fn: no option 'x' (did you
 * mean 'y'?) (options: a, b)", "fn: option 'x': expected <what>, got
 * <given>" for a value of another kind, out of range or missing when
 * required. */
int lbind_options_read(lua_State *L, int idx, const lbind_options *s);

/* Push s's usage with "{...}" written out as its options, "{ a=, b=200 }". */
void lbind_options_push_usage(lua_State *L, const lbind_options *s);

/* Print help on s to standard output: its usage, doc, and each option's
 * name, kind, doc, what it must be and its default. */
void lbind_options_print(lua_State *L, const lbind_options *s);

#endif
