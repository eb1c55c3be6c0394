/* rk4.c - the classic fourth-order Runge-Kutta step. */
#include "mavuq/mavuq.h"

void mq_rk4_step(mq_deriv_fn f, void *ctx, double t, double t_end, int n, double *x,
                 double *work)
{
    double *k1 = work, *k2 = work + n, *k3 = work + 2 * n, *k4 = work + 3 * n;
    double *xs = work + 4 * n;
    double h = t_end - t, h2 = 0.5 * h;

    f(ctx, t, x, k1);
    for (int i = 0; i < n; i++)
        xs[i] = x[i] + h2 * k1[i];
    f(ctx, t + h2, xs, k2);
    for (int i = 0; i < n; i++)
        xs[i] = x[i] + h2 * k2[i];
    f(ctx, t + h2, xs, k3);
    for (int i = 0; i < n; i++)
        xs[i] = x[i] + h * k3[i];
    f(ctx, t_end, xs, k4);
    for (int i = 0; i < n; i++)
        x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
}
