/* blas_threads.h - the BLAS's thread count (core-private). */
#ifndef MQ_BLAS_THREADS_H
#define MQ_BLAS_THREADS_H

/* Set the BLAS's thread count to n >= 1; returns the former count, or 0
 * (nothing set) for a BLAS without thread control. */
int mq_blas_threads_set(int n);
/* Run the BLAS on one thread until the matching mq_blas_serial_end: the
 * policy of every surrogate fit (see mq_blas_threads). Scopes nest and may
 * overlap across threads: the first to begin sets one thread, the last to
 * end gives the former count back. */
void mq_blas_serial_begin(void);
void mq_blas_serial_end(void);

#endif
