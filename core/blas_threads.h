/* blas_threads.h - the BLAS's thread count (core-private). */
#ifndef MQ_BLAS_THREADS_H
#define MQ_BLAS_THREADS_H

/* Set the BLAS's thread count to n >= 1; returns the former count, or 0
 * (nothing set) for a BLAS without thread control. */
int mq_blas_threads_set(int n);

#endif
