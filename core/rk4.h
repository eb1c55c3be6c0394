/* rk4.h - the classic fixed-step fourth-order Runge-Kutta step (core-private). */
#ifndef MQ_RK4_H
#define MQ_RK4_H

/* dx = f(t, x) for a system of n states; ctx is passed through. */
typedef void (*mq_deriv_fn)(void *ctx, double t, const double *x, double *dx);

/* Advance x (n states) from t to t_end in place, h = t_end - t; the last
 * stage is evaluated at t_end itself, so that a caller stepping through
 * times t_k never has f see a time after one it sees next. work holds 5n
 * doubles. */
void mq_rk4_step(mq_deriv_fn f, void *ctx, double t, double t_end, int n, double *x,
                 double *work);

#endif
