/*
 * basis.h - orthonormal polynomial bases in the germs. Part of <mavuq/uq.h>.
 */
#ifndef MAVUQ_BASIS_H
#define MAVUQ_BASIS_H

#include "mavuq/mavuq.h"

#ifdef __cplusplus
extern "C" {
#endif

/* mq_basis is declared in <mavuq/plugin.h>. */

/* The basis of products of orthonormal polynomials in the d germs whose
 * degree vectors alpha satisfy (sum_k alpha_k^q)^(1/q) <= order: q = 1 is
 * total degree ((order + d)! / (order! d!) terms), q in (0, 1) the
 * hyperbolic truncation. Term 0 is the constant; terms are ordered by total
 * degree, then lexicographically descending (terms 1..d are x_1..x_d).
 * NULL with err on bad arguments or a basis of more than 200000 terms. */
MQ_API mq_basis *mq_basis_new(const mq_germ *germs, int d, int order, double q, mq_error *err);
/* The same with at most `interaction` germs of nonzero degree in a term
 * (0: no limit): the interaction cap of sparse candidate bases. */
MQ_API mq_basis *mq_basis_new_limited(const mq_germ *germs, int d, int order, double q,
                                      int interaction, mq_error *err);
MQ_API void mq_basis_free(mq_basis *b);
MQ_API int mq_basis_size(const mq_basis *b);
MQ_API int mq_basis_dim(const mq_basis *b);
/* The d degrees of term j. */
MQ_API const int *mq_basis_term(const mq_basis *b, int j);
/* Every term at germ point xi (d values) into psi (mq_basis_size values). */
MQ_API void mq_basis_eval(const mq_basis *b, const double *xi, double *psi);
/* The orthonormal polynomial of degree n of germ g at x. */
MQ_API double mq_poly(mq_germ g, int n, double x);

#ifdef __cplusplus
}
#endif

#endif
