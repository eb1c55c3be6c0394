/* study_contents.h - what study_load.c reads of a study file before it
 * means anything, and the checks of what it means (study_meaning.c);
 * core-private. */
#ifndef MQ_STUDY_CONTENTS_H
#define MQ_STUDY_CONTENTS_H

#include "h5_checked.h"
#include "mavuq/engine.h"

/* An option of a method's group as the file holds it: numbers, or the
 * name of a choice (choice non-empty). */
typedef struct {
    char name[64];
    double v[64];
    int n;
    char choice[64];
} option;

/* A method's group as the file holds it (/surrogate, /fit): its name,
 * every dataset of its options and whether its choices must be names
 * (format minor 3). */
typedef struct {
    char *name;
    option *options;
    int count;
    int named_choices;
} method_file;

/* What a study file holds, read whole and checked for its form (and its
 * digests) before anything it says is taken to mean something. */
typedef struct {
    int version, minor;
    int n, d, nt, ns, nm, nout;
    char *kind, *store, *design_name; /* store: from format minor 3 */
    double *xi, *w, *params, *R, *times, *Y; /* Y: the values, or the moments (moments) */
    int moments, pointless; /* pointless: a study of moments that keeps no points */
    signed char *state;
    char **names, **kinds, **series, **series_units, **scalars, **scalar_units, **reasons;
    double **tables; /* input k's table (empirical, tabulated), else NULL */
    int *table_len;
    mq_dist *dists;
    int surrogate;   /* whether the file has /surrogate */
    method_file method, fit;
    double condition;
    char *warning;
    unsigned char *saved; /* /surrogate/state, NULL when the method has no save op */
    size_t saved_len;
    mq_study_info info;
    mq_provenance provenance; /* /design's stream_seed, seed and scramble, when there */
} contents;

/* Refuse what c's form allowed but it cannot mean (f failed, naming the
 * object): a kind or store that belies the file, the design against its
 * method and weights, the inputs (names, distributions, a correlation),
 * the outputs (names, units, states and reasons, moments samples can
 * have). */
void study_check_meaning(h5c *f, contents *c);

#endif
