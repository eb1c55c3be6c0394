/* check.h - the few assertions the C tests share. A failed check prints
 * where and why, and the test exits non-zero at the end. */
#ifndef MQ_CHECK_H
#define MQ_CHECK_H

#include <math.h>
#include <stdio.h>
#include <string.h>

static int check_failures;

#define CHECK(cond, ...)                                                  \
    do {                                                                  \
        if (!(cond)) {                                                    \
            check_failures++;                                             \
            fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                 \
            fputc('\n', stderr);                                          \
        }                                                                 \
    } while (0)

/* |got - want| <= tol */
#define CHECK_NEAR(got, want, tol)                                        \
    CHECK(fabs((double)(got) - (double)(want)) <= (tol),                  \
          "got %.17g, want %.17g (diff %.3g, tol %.3g)", (double)(got),   \
          (double)(want), fabs((double)(got) - (double)(want)), (double)(tol))

/* haystack contains needle */
#define CHECK_CONTAINS(haystack, needle)                                  \
    CHECK(strstr((haystack), (needle)) != NULL, "'%s' does not contain '%s'", \
          (haystack), (needle))

static inline int check_report(const char *name)
{
    if (check_failures)
        fprintf(stderr, "%s: %d check(s) failed\n", name, check_failures);
    else
        printf("%s: all checks passed\n", name);
    return check_failures != 0;
}

#endif
