/*
 * sparse_pce.h - what the sparse polynomial chaos surrogates share
 * (private to plugins/surrogates/): their options and their ops. lars,
 * omp and ols differ only in how terms are chosen from the candidate basis
 * (mq_selector), which each method's descriptor carries as its data.
 */
#ifndef SPARSE_PCE_H
#define SPARSE_PCE_H

#include "mavuq/plugin.h"

enum { SP_MIN_ORDER, SP_MAX_ORDER, SP_Q, SP_INTERACTION, SP_SERIES, SP_COMPRESSION,
       SP_TRANSFORM, SP_OPTIONS };

/* The options of the three methods. */
extern const mq_param sparse_options[SP_OPTIONS];
/* Their ops. */
extern const mq_surrogate_ops sparse_ops;

#endif
