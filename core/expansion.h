/*
 * expansion.h - what the coefficients of an output's expansion on an
 * orthonormal polynomial basis say of it (private to core/): its mean and
 * variance, and the shares of the variance that are its Sobol indices.
 * Every expansion of the host goes through here: the PCE engine's, and
 * the defaults of a surrogate method that gives an expansion without
 * moments or Sobol ops of its own.
 */
#ifndef MQ_EXPANSION_H
#define MQ_EXPANSION_H

/* An output's expansion: P distinct terms in d germs, the degrees of term
 * j at degrees + j d and its coefficient at coefficients[j]; and, when the
 * expansion's owner keeps them (NULL otherwise: found in the degrees at
 * each call), the germs of nonzero degree of term j at uses[uses_start[j]
 * .. uses_start[j + 1]), in increasing order, which make the sums below
 * cost what the terms' germs do rather than P d. */
typedef struct {
    int P, d;
    const int *degrees;
    const double *coefficients;
    const int *uses, *uses_start;
} mq_expansion;

/* The lists uses and uses_start of the P terms in d germs (degrees as
 * above) in new arrays for free(); -1 when out of memory. */
int mq_expansion_term_germs(int P, int d, const int *degrees, int **uses, int **uses_start);

/* The mean, the coefficient of the constant term (0 without one), and the
 * variance, the sum of the squares of the other terms' coefficients in
 * their order. */
void mq_expansion_moments(const mq_expansion *e, double *mean, double *var);

/* The Sobol indices to compute (NULL: not asked). Each is a sum, in the
 * order of the terms, of their shares c_j^2 / var. */
typedef struct {
    double *first;               /* d: the terms in germ i alone */
    double *total;               /* d: the terms in germ i, with others or not */
    double *second;              /* d x d: at i d + j (i != j), the terms in germs i and j
                                    alone; the diagonal 0 */
    const unsigned char *member; /* d flags: a group of germs, for the two below */
    double *closed;              /* the terms in the group's germs alone */
    double *touching;            /* the terms in any of the group's germs */
} mq_sobol_shares;

/* The indices asked of e into out, each 0 when e's variance is not above
 * 0 (an output that does not vary). */
void mq_expansion_sobol(const mq_expansion *e, const mq_sobol_shares *out);

#endif
