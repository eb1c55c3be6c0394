/*
 * space_builder.h - building the stochastic space of a study from the
 * places its random inputs are bound to. Part of <mavuq/uq.h>.
 *
 * The inputs are listed in the order they are first given; an input is
 * known by an identity its caller chooses (a key: any non-NULL pointer),
 * so that one used twice (itself, or through an affine map, 0.2 + 0.1 X)
 * counts once, where it is first met. An input without a name of its own
 * is called after that place: "<component>.<parameter>" (a number),
 * "<component>.<parameter>[k]" (element k of a vector),
 * "<component>.<parameter>[i][k]" (column k of row i of a table), the
 * component being the part's component name or "mission" (its speed and
 * waypoints); "disturbance[j].<component>..." when the loop sums another
 * disturbance of the same component (entry j from 1); "x<k>" for input k
 * of no place. Inputs in a Gaussian copula (mq_space_builder_correlate)
 * take normal germs when correlated with another input of the space; a
 * parameter of germs (MQ_GERMS) takes independent standard normals only.
 */
#ifndef MAVUQ_SPACE_BUILDER_H
#define MAVUQ_SPACE_BUILDER_H

#include "mavuq/dist.h"
#include "mavuq/ensemble.h"
#include "mavuq/mavuq.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct mq_space_builder mq_space_builder;

/* A builder of the space of the inputs bound into loop's numbers (copied;
 * its components and parameter sets must outlive the builder), or, for
 * loop NULL, of inputs of no place (a function's). NULL with err when out
 * of memory. */
MQ_API mq_space_builder *mq_space_builder_new(const mq_loop *loop, mq_error *err);
/* Free a builder (NULL is allowed); the spaces it made are the caller's. */
MQ_API void mq_space_builder_free(mq_space_builder *b);

/* The index (from 0) of the input of identity key: added after the others,
 * of distribution dist (retained while the builder lives) and called name
 * (NULL or "": x<k>), the first time key is given; dist and name are read
 * that time alone. -1 with err for a NULL key, an invalid distribution or
 * out of memory. */
MQ_API int mq_space_builder_input(mq_space_builder *b, const void *key, const mq_dist *dist,
                                  const char *name, mq_error *err);
/* Bind element `element` (from 0) of parameter `param` of part `part`
 * (MQ_PART_*) of the loop to offset + scale X (scale 0 taken as 1), X the
 * input of key, added as by mq_space_builder_input the first time and then
 * called after this place unless name is given. The input's index, or -1
 * with err: a builder of no loop, a part the loop lacks, a parameter or
 * element beyond the part's, a parameter of germs (MQ_GERMS) given other
 * than a standard normal X itself or one in a copula, or out of memory. */
MQ_API int mq_space_builder_bind(mq_space_builder *b, const void *key, const mq_dist *dist,
                                 const char *name, int part, int param, int element,
                                 double scale, double offset, mq_error *err);
/* Put the inputs of the m keys in a Gaussian copula whose normal scores
 * have the correlation R (m x m, row-major; copied), copula g (from 1) in
 * the order given. A key need not be an input yet: the space takes the
 * submatrix of R of the keys that are inputs when it is made (the marginal
 * of a Gaussian copula), independent inputs when none is correlated with
 * another. Refused, naming the copula: R no correlation matrix
 * (mq_correlation_factor), a NULL or repeated key, a key in another copula
 * (an input is in one copula at most), an input bound to a parameter of
 * germs. */
MQ_API mq_errcode mq_space_builder_correlate(mq_space_builder *b, int m, const void *const *keys,
                                             const double *R, mq_error *err);

/* The space of the inputs given so far (mq_space_free): their
 * distributions, names, and the correlation of their copulas assembled
 * into a d x d matrix with its factor; and, when bindings is not NULL, the
 * bindings in the order given (an array for free(), *nbindings of them)
 * for an mq_ensemble_spec. The builder is left as it was. NULL with err
 * when out of memory. */
MQ_API mq_space *mq_space_builder_finish(const mq_space_builder *b, mq_binding **bindings,
                                         int *nbindings, mq_error *err);

#ifdef __cplusplus
}
#endif

#endif
