/*
 * result.c - the statistics of a study: moments (with their standard
 * errors for Monte Carlo), samples and quantiles, read from the done
 * samples or from a surrogate fitted to them, and their CSV exports.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "blas_threads.h"
#include "csv.h"
#include "mavuq/engine.h"
#include "mavuq/uq.h"

struct mq_result {
    mq_study *study;
    mq_surrogate *surrogate;  /* NULL for Monte Carlo */
    double *work;             /* a column of the study, or surrogate draws */
    double *points;           /* the surrogate's draws for sample() */
};

mq_result *mq_result_new(mq_study *study, mq_surrogate *surrogate, mq_error *err)
{
    mq_result *r = calloc(1, sizeof *r);
    int room = surrogate                         ? MQ_SURROGATE_DRAWS
               : mq_study_keeps_samples(study) ? mq_study_samples(study)
                                               : 1;
    if (r && !(r->work = malloc(sizeof(double) * (size_t)(room > 0 ? room : 1)))) {
        free(r);
        r = NULL;
    }
    if (!r) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
        return NULL;
    }
    r->study = mq_study_retain(study);
    r->surrogate = surrogate;
    return r;
}

void mq_result_free(mq_result *r)
{
    if (!r)
        return;
    mq_surrogate_free(r->surrogate);
    mq_study_free(r->study);
    free(r->work);
    free(r->points);
    free(r);
}

mq_study *mq_result_study(const mq_result *r)
{
    return r->study;
}

mq_surrogate *mq_result_surrogate(const mq_result *r)
{
    return r->surrogate;
}

mq_errcode mq_result_stats(mq_result *r, int o, mq_sample_stats *out, mq_error *err)
{
    if (!r->surrogate) {
        mq_moments m;
        mq_study_moments(r->study, o, &m);
        mq_moments_stats(&m, out);
        return MQ_OK;
    }
    out->se_mean = out->se_var = out->se_std = NAN;
    mq_errcode rc = mq_surrogate_moments(r->surrogate, o, &out->mean, &out->var, err);
    out->std = sqrt(out->var);
    return rc;
}

mq_errcode mq_result_mean(mq_result *r, int o, double *value, double *se, mq_error *err)
{
    mq_sample_stats st;
    mq_errcode rc = mq_result_stats(r, o, &st, err);
    *value = st.mean;
    if (se)
        *se = st.se_mean;
    return rc;
}

mq_errcode mq_result_var(mq_result *r, int o, double *value, double *se, mq_error *err)
{
    mq_sample_stats st;
    mq_errcode rc = mq_result_stats(r, o, &st, err);
    *value = st.var;
    if (se)
        *se = st.se_var;
    return rc;
}

mq_errcode mq_result_std(mq_result *r, int o, double *value, double *se, mq_error *err)
{
    mq_sample_stats st;
    mq_errcode rc = mq_result_stats(r, o, &st, err);
    *value = st.std;
    if (se)
        *se = st.se_std;
    return rc;
}

void mq_result_summary(mq_result *r, int first, int count, mq_fit_summary *out)
{
    memset(out, 0, sizeof *out);
    out->worst = first;
    mq_surrogate *s = r->surrogate;
    if (!s)
        return;
    int d = mq_study_dim(r->study);
    out->terms_min = -1;
    out->terms_max = out->degree = -1;
    out->validation = NAN;
    for (int k = first; k < first + count; k++) {
        const int *alpha;
        const double *c;
        int P = mq_surrogate_expansion(s, k, &alpha, &c);
        if (P >= 0) {
            out->terms_min = out->terms_min < 0 || P < out->terms_min ? P : out->terms_min;
            out->terms_max = P > out->terms_max ? P : out->terms_max;
        }
        for (int j = 0; j < P; j++) {
            int t = 0;
            for (int m = 0; m < d; m++)
                t += alpha[(size_t)j * (size_t)d + m];
            out->degree = t > out->degree ? t : out->degree;
        }
        int modes = mq_surrogate_modes(s, k);
        out->modes = modes > out->modes ? modes : out->modes;
        double v = mq_surrogate_validation_is_own(s) ? mq_surrogate_validation(s, k) : NAN;
        if (!isnan(v) && (isnan(out->validation) || v > out->validation)) {
            out->validation = v;
            out->worst = k;
        }
    }
}

int mq_result_sample_room(const mq_result *r)
{
    return r->surrogate ? MQ_SURROGATE_DRAWS : mq_study_samples(r->study);
}

/* The default draws of the surrogate's germs (made once), or NULL when out
 * of memory. */
static const double *default_draws(mq_result *r)
{
    if (!r->points) {
        const mq_space *sp = mq_study_space(r->study);
        mq_germ *germs = mq_space_germs(sp, 1);
        mq_design des;
        if (germs && mq_design_sample(MQ_DESIGN_MC, germs, mq_space_dim(sp), MQ_SURROGATE_DRAWS,
                                      MQ_SURROGATE_SEED, &des, NULL) == MQ_OK) {
            r->points = mq_design_take_points(&des);
        }
        free(germs);
    }
    return r->points;
}

int mq_result_sample(mq_result *r, int o, double *y, mq_error *err)
{
    if (!r->surrogate)
        return mq_study_column(r->study, o, y);
    if (!default_draws(r)) {
        mq_error_set(err, MQ_ERR_NOMEM, "out of memory for %d draws", MQ_SURROGATE_DRAWS);
        return -1;
    }
    if (mq_surrogate_eval(r->surrogate, MQ_SURROGATE_DRAWS, r->points, o, 1, y, err) != MQ_OK)
        return -1;
    return MQ_SURROGATE_DRAWS;
}

uint64_t mq_result_draw_seed(const mq_result *r)
{
    const mq_study *study = mq_result_study(r);
    const mq_provenance *p = mq_study_provenance(study);
    if (p->made)
        return p->design_seed;
    if (p->runs)
        return p->seed;
    uint64_t h = MQ_DIGEST_START;
    int d = mq_study_dim(study);
    for (int i = 0; i < mq_study_samples(study); i++) {
        const double *xi = mq_study_point(study, i);
        if (xi && mq_study_state(study, i) == 1)
            h = mq_digest(h, xi, sizeof(double) * (size_t)d);
    }
    return h;
}

int mq_result_default_draws(int nq, const double *q)
{
    double tail = 0.5;
    for (int m = 0; m < nq; m++)
        tail = fmin(tail, fmin(q[m], 1 - q[m]));
    /* at least 100 draws beyond the most extreme quantile asked */
    double want = tail > 0 ? 100 / tail : MQ_MAX_DRAWS;
    return want <= MQ_SURROGATE_DRAWS ? MQ_SURROGATE_DRAWS
           : want >= MQ_MAX_DRAWS     ? MQ_MAX_DRAWS
                                      : (int)ceil(want);
}

/* Draws a surrogate's outputs are evaluated at for a block of this many
 * outputs: about 32 MB of values. */
static int block_of_outputs(int draws, int count)
{
    int b = (int)(4000000 / (draws > 0 ? draws : 1));
    return b < 1 ? 1 : b > count ? count : b;
}

mq_errcode mq_result_quantiles(mq_result *r, int first, int count, int nq, const double *q,
                               int draws, double *out, mq_error *err)
{
    for (int m = 0; m < nq; m++)
        if (!(q[m] >= 0 && q[m] <= 1))
            return mq_error_set(err, MQ_ERR_INVALID, "q: expected a number in [0, 1], got %g",
                                q[m]);
    if (!r->surrogate) {
        if (mq_study_need_samples(r->study, "quantiles", err) != MQ_OK)
            return MQ_ERR_INVALID;
        for (int k = 0; k < count; k++) {
            int done = mq_study_column(r->study, first + k, r->work);
            if (done < 1)
                return mq_error_set(err, MQ_ERR_INVALID, "samples: none done, no quantile to "
                                    "take");
            mq_sample_quantiles(r->work, done, nq, q, out + (size_t)k * (size_t)nq);
        }
        return MQ_OK;
    }
    if (draws <= 0)
        draws = mq_result_default_draws(nq, q);
    if (draws > MQ_MAX_DRAWS)
        return mq_error_set(err, MQ_ERR_INVALID, "draws: expected at most %d, got %d",
                            MQ_MAX_DRAWS, draws);
    const mq_space *sp = mq_study_space(r->study);
    mq_germ *germs = mq_space_germs(sp, 1);
    int block = block_of_outputs(draws, count);
    double *y = malloc(sizeof(double) * (size_t)draws * (size_t)block);
    mq_design des = { 0 };
    const double *points = NULL; /* the default draws are kept, others made here */
    mq_errcode rc = !germs || !y ? mq_error_set(err, MQ_ERR_NOMEM, "out of memory") : MQ_OK;
    if (rc == MQ_OK && draws == MQ_SURROGATE_DRAWS && !(points = default_draws(r)))
        rc = mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    if (rc == MQ_OK && !points &&
        (rc = mq_design_sample(MQ_DESIGN_MC, germs, mq_space_dim(sp), draws, MQ_SURROGATE_SEED,
                               &des, err)) == MQ_OK)
        points = des.xi;
    /* the products are many and thin: the BLAS's threads would spend more
     * time waiting for one another than multiplying */
    int blas = mq_blas_threads_set(1);
    for (int k0 = 0; rc == MQ_OK && k0 < count; k0 += block) {
        int nk = count - k0 < block ? count - k0 : block;
        if ((rc = mq_surrogate_eval(r->surrogate, draws, points, first + k0, nk, y, err)) != MQ_OK)
            break;
        for (int k = 0; k < nk; k++)
            mq_sample_quantiles(y + (size_t)k * (size_t)draws, draws, nq, q,
                                out + (size_t)(k0 + k) * (size_t)nq);
    }
    if (blas > 0)
        mq_blas_threads_set(blas);
    mq_design_free(&des);
    free(y);
    free(germs);
    return rc;
}

mq_errcode mq_result_quantile(mq_result *r, int o, double q, double *out, mq_error *err)
{
    return mq_result_quantiles(r, o, 1, 1, &q, MQ_SURROGATE_DRAWS, out, err);
}

/* Write a header column <name>_<what>, with " [unit]" when units. */
static void put_column(FILE *f, const char *name, const char *what, const char *unit)
{
    int with = unit && unit[0];
    mq_csv_column(f, name, "_", what, with ? " [" : "", with ? unit : "", with ? "]" : "",
                  (const char *)NULL);
}

mq_errcode mq_result_write_moments(mq_result *r, const char *path, const int *series, int n,
                                   unsigned flags, mq_error *err)
{
    const mq_study *s = r->study;
    int nt = mq_study_times(s), ns = series ? n : mq_study_series(s);
    int units = (flags & MQ_CSV_UNITS) != 0;
    const char *validation = !r->surrogate ? NULL
                             : mq_surrogate_validation_is_own(r->surrogate) ? "loo"
                                                                             : "cv";
    mq_atomic_file out;
    if (mq_atomic_open(&out, path, err) != MQ_OK)
        return MQ_ERR_INVALID;
    FILE *f = out.f;
    fputs(units ? "t [s]" : "t", f);
    for (int j = 0; j < ns; j++) {
        const char *nm = mq_study_series_name(s, series ? series[j] : j);
        const char *u = units ? mq_study_unit(s, nm) : NULL;
        put_column(f, nm, "mean", u);
        put_column(f, nm, "std", u);
        if (validation) {
            put_column(f, nm, validation, NULL);
        } else {
            put_column(f, nm, "mean_se", u);
            put_column(f, nm, "std_se", u);
        }
    }
    fputc('\n', f);
    for (int k = 0; k < nt; k++) {
        fprintf(f, "%.10g", mq_study_time(s, k));
        for (int j = 0; j < ns; j++) {
            int o = (series ? series[j] : j) * nt + k;
            mq_sample_stats st;
            if (mq_result_stats(r, o, &st, err) != MQ_OK) {
                mq_atomic_abort(&out);
                return MQ_ERR_MODEL;
            }
            if (validation)
                fprintf(f, ",%.12g,%.12g,%.6g", st.mean, st.std,
                        mq_surrogate_validation(r->surrogate, o));
            else
                fprintf(f, ",%.12g,%.12g,%.6g,%.6g", st.mean, st.std, st.se_mean, st.se_std);
        }
        fputc('\n', f);
    }
    return mq_atomic_commit(&out, err);
}

mq_errcode mq_result_write_samples(const mq_result *r, const char *path, mq_error *err)
{
    const mq_study *s = r->study;
    const mq_space *sp = mq_study_space(s);
    int d = mq_study_dim(s), ns = mq_study_series(s), nt = mq_study_times(s);
    int nm = mq_study_scalars(s), n = mq_study_samples(s);
    if (mq_study_need_samples(s, "samples CSV", err) != MQ_OK)
        return MQ_ERR_INVALID;
    double *x = malloc(sizeof(double) * (size_t)(d + 1));
    mq_atomic_file out;
    if (!x)
        return mq_error_set(err, MQ_ERR_NOMEM, "out of memory");
    if (mq_atomic_open(&out, path, err) != MQ_OK) {
        free(x);
        return MQ_ERR_INVALID;
    }
    FILE *f = out.f;
    fputs("sample,state", f);
    for (int k = 0; k < d; k++)
        mq_csv_column(f, "xi:", mq_space_name(sp, k), (const char *)NULL);
    for (int k = 0; k < d; k++)
        mq_csv_column(f, mq_space_name(sp, k), (const char *)NULL);
    for (int m = 0; m < nm; m++)
        mq_csv_column(f, mq_study_scalar_name(s, m), (const char *)NULL);
    for (int j = 0; j < ns; j++)
        for (int k = 0; k < nt; k++) {
            char at[40];
            snprintf(at, sizeof at, "@%.10g", mq_study_time(s, k));
            mq_csv_column(f, mq_study_series_name(s, j), at, (const char *)NULL);
        }
    fputc('\n', f);
    for (int i = 0; i < n; i++) {
        int st = mq_study_state(s, i);
        const double *xi = mq_study_point(s, i);
        fprintf(f, "%d,%s", i + 1, st == 1 ? "done" : st < 0 ? "failed" : "pending");
        for (int k = 0; k < d; k++)
            fprintf(f, ",%.17g", xi[k]);
        mq_space_values(sp, xi, x);
        for (int k = 0; k < d; k++)
            fprintf(f, ",%.17g", x[k]);
        for (int o = ns * nt; o < ns * nt + nm; o++)
            fprintf(f, ",%.15g", st == 1 ? mq_study_value(s, i, o) : NAN);
        for (int o = 0; o < ns * nt; o++)
            fprintf(f, ",%.15g", st == 1 ? mq_study_value(s, i, o) : NAN);
        fputc('\n', f);
    }
    free(x);
    return mq_atomic_commit(&out, err);
}
