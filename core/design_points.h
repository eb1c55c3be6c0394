/* design_points.h - what the sampling designs (design.c) and the quadrature
 * designs (quadrature.c) share (core-private). */
#ifndef MQ_DESIGN_POINTS_H
#define MQ_DESIGN_POINTS_H

#include "mavuq/uq.h"

/* Whether kind is a sampling design (mc, lhs, halton, sobol). */
int design_is_sampling(mq_design_kind kind);
/* MQ_OK when germs holds d >= min_d valid germs. */
mq_errcode design_check_germs(const mq_germ *germs, int d, int min_d, mq_error *err);
/* Gives out room for n points in d dimensions, with weights when weighted
 * and the probabilities they were drawn at when drawn. */
mq_errcode design_alloc(mq_design *out, int n, int d, int weighted, int drawn, mq_error *err);

#endif
