/*
 * host.c - the table of host services handed to every instance in
 * env->host: what a plugin would otherwise link from libmavuq.
 */
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include <cblas.h>

#include "message.h"
#include "parallel.h"
#include "mavuq/eigen.h"
#include "mavuq/mission.h"
#include "mavuq/multirotor.h"
#include "mavuq/qp.h"
#include "mavuq/uq.h"

/* Format the message into err and return -1. */
static int host_error(char *err, size_t errlen, const char *fmt, ...)
{
    if (err && errlen > 0) {
        va_list ap;
        va_start(ap, fmt);
        mq_message_vformat(err, errlen, fmt, ap);
        va_end(ap);
    }
    return -1;
}

/* c = a b, column-major (the host service matmul). */
static void matmul(int m, int n, int k, const double *a, const double *b, double *c)
{
    if (m <= 0 || n <= 0)
        return;
    if (k <= 0) {
        memset(c, 0, sizeof(double) * (size_t)m * (size_t)n);
        return;
    }
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, m, n, k, 1.0, a, m, b, k, 0.0, c, m);
}

/* The PCE engine with its errors as messages. */
static mq_basis *basis_new(const mq_germ *germs, int d, int order, double q, char *err,
                           size_t errlen)
{
    mq_error e;
    mq_basis *b = mq_basis_new(germs, d, order, q, &e);
    if (!b)
        host_error(err, errlen, "%s", e.msg);
    return b;
}

static mq_pce *pce_regression(const mq_basis *b, int n, const double *xi, int nout,
                              const double *Y, double *cond, char *err, size_t errlen)
{
    mq_error e;
    mq_pce *p = mq_pce_regression(b, n, xi, nout, Y, cond, &e);
    if (!p)
        host_error(err, errlen, "%s", e.msg);
    return p;
}

static mq_pce *pce_projection(const mq_basis *b, int n, const double *xi, const double *w,
                              int nout, const double *Y, char *err, size_t errlen)
{
    mq_error e;
    mq_design q = { n, b ? mq_basis_dim(b) : 0, (double *)xi, (double *)w, NULL };
    mq_pce *p = mq_pce_projection(b, &q, nout, Y, &e);
    if (!p)
        host_error(err, errlen, "%s", e.msg);
    return p;
}

static mq_pce *pce_from_coefficients(const mq_basis *b, int nout, const double *coef,
                                     const double *loo, char *err, size_t errlen)
{
    mq_error e;
    mq_pce *p = mq_pce_from_coefficients(b, nout, coef, loo, &e);
    if (!p)
        host_error(err, errlen, "%s", e.msg);
    return p;
}

static mq_basis *basis_new_limited(const mq_germ *germs, int d, int order, double q,
                                   int interaction, char *err, size_t errlen)
{
    mq_error e;
    mq_basis *b = mq_basis_new_limited(germs, d, order, q, interaction, &e);
    if (!b)
        host_error(err, errlen, "%s", e.msg);
    return b;
}

/* Sparse regression with its errors as messages. */
static mq_sparse *sparse_new(int n, int P, const double *A, char *err, size_t errlen)
{
    mq_error e;
    mq_sparse *s = mq_sparse_new(n, P, A, &e);
    if (!s)
        host_error(err, errlen, "%s", e.msg);
    return s;
}

static int sparse_select_path(const mq_sparse *s, mq_selector how, int ncand, const int *cand,
                              const double *y, const mq_path_request *req, int *terms,
                              double *coef, double *residuals, double *loo, char *err,
                              size_t errlen)
{
    mq_error e;
    mq_selection sel = { 0, terms, coef, residuals, 0, 0 };
    if (mq_sparse_select_path(s, how, ncand, cand, y, req, &sel, &e) != MQ_OK)
        return host_error(err, errlen, "%s", e.msg);
    *loo = sel.loo;
    return sel.nterms;
}

static int sparse_select(const mq_sparse *s, mq_selector how, int ncand, const int *cand,
                         const double *y, int *terms, double *coef, double *residuals,
                         double *loo, char *err, size_t errlen)
{
    return sparse_select_path(s, how, ncand, cand, y, NULL, terms, coef, residuals, loo, err,
                              errlen);
}

static const mq_host host = {
    .size = sizeof host,
    .abi_major = MQ_ABI_MAJOR,
    .abi_minor = MQ_ABI_MINOR,
    .error = host_error,
    .random_units = mq_random_units,
    .mission_reference = mq_mission_reference,
    .mission_points = mq_mission_points,
    .mission_point = mq_mission_point,
    .mission_speed = mq_mission_speed,
    .mission_length = mq_mission_length,
    .qp_settings_default = mq_qp_settings_default,
    .qp_new = mq_qp_new,
    .qp_free = mq_qp_free,
    .qp_solve = mq_qp_solve,
    .qp_reset = mq_qp_reset,
    .qp_iterations = mq_qp_iterations,
    .qp_active_count = mq_qp_active_count,
    .eigen_largest = mq_eigen_largest,
    .mixer_forward = mq_mixer_forward,
    .mixer_inverse = mq_mixer_inverse,
    .thrust_to_attitude = mq_thrust_to_attitude,
    .attitude_control = mq_attitude_control,
    .thrust_clip = mq_thrust_clip,
    .space_germ = mq_space_germ,
    .space_value = mq_space_value,
    .space_name = mq_space_name,
    .poly = mq_poly,
    .basis_new = basis_new,
    .basis_free = mq_basis_free,
    .basis_size = mq_basis_size,
    .basis_term = mq_basis_term,
    .basis_eval = mq_basis_eval,
    .pce_regression = pce_regression,
    .pce_projection = pce_projection,
    .pce_from_coefficients = pce_from_coefficients,
    .pce_free = mq_pce_free,
    .pce_coefficients = mq_pce_coefficients,
    .pce_mean = mq_pce_mean,
    .pce_variance = mq_pce_variance,
    .pce_sobol = mq_pce_sobol,
    .pce_loo = mq_pce_loo,
    .pce_eval = mq_pce_eval,
    .basis_new_limited = basis_new_limited,
    .sparse_new = sparse_new,
    .sparse_free = mq_sparse_free,
    .sparse_select = sparse_select,
    .svd = mq_svd,
    .matmul = matmul,
    .germ_quantile = mq_germ_quantile,
    .germ_cdf = mq_germ_cdf,
    .space_values = mq_space_values,
    .parallel_for = mq_parallel_for,
    .germ_continuous = mq_germ_continuous,
    .sparse_select_path = sparse_select_path,
    .cholesky = mq_cholesky,
    .cholesky_solve = mq_cholesky_solve,
    .cholesky_inverse = mq_cholesky_inverse,
    .rotor_wrench = mq_rotor_wrench,
    .allocation_new = mq_allocation_new,
    .allocation_free = mq_allocation_free,
    .allocate = mq_allocate,
    .attitude_control_rotors = mq_attitude_control_rotors,
    .mission_heading = mq_mission_heading,
    .qp_batch_new = mq_qp_batch_new,
    .qp_batch_free = mq_qp_batch_free,
    .qp_batch_solve = mq_qp_batch_solve,
};

const mq_host *mq_host_services(void)
{
    return &host;
}
