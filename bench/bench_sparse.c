/*
 * bench_sparse.c - the cost of sparse polynomial chaos: LARS and OMP on
 * 1000 samples of 8 uniform inputs over the 495 candidate terms of degree
 * 4 (the design matrix prepared once, then one selection), and the lars
 * surrogate of a whole five-channel trajectory of the seed's mission (r_x,
 * r_y, r_z, phi_cmd, thrust_cmd at every output time, plus the metrics)
 * from 300 Latin-hypercube runs, compression included. Medians of repeated
 * runs in one process.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "bench_util.h"
#include "mavuq/uq.h"

enum { REPEATS = 7, N = 1000, D = 8, ORDER = 4, RUNS = 300 };

static uint64_t state = 0x9e3779b97f4a7c15u;

/* A uniform number in (0, 1) (xorshift64*). */
static double unit(void)
{
    state ^= state >> 12;
    state ^= state << 25;
    state ^= state >> 27;
    return ((double)((state * 0x2545f4914f6cdd1du) >> 11) + 0.5) / 9007199254740992.0;
}

/* The median seconds of selecting terms by how on the 1000 x 495 problem,
 * and of preparing its design matrix into *prepare. */
static double select_terms(mq_selector how, double *prepare, int *kept)
{
    mq_germ germs[D];
    for (int k = 0; k < D; k++)
        germs[k] = MQ_GERM_UNIFORM;
    mq_error err;
    mq_basis *b = mq_basis_new(germs, D, ORDER, 1, &err);
    int P = mq_basis_size(b);
    double *A = malloc(sizeof(double) * N * (size_t)P), *psi = malloc(sizeof(double) * P);
    double y[N], xi[D];
    for (int i = 0; i < N; i++) {
        double prod = 1;
        for (int k = 0; k < D; k++) {
            xi[k] = 2 * unit() - 1;
            prod *= (fabs(4 * xi[k]) + k) / (1.0 + k); /* the Sobol g-function */
        }
        y[i] = prod;
        mq_basis_eval(b, xi, psi);
        for (int j = 0; j < P; j++)
            A[(size_t)j * N + i] = psi[j];
    }
    int *terms = malloc(sizeof(int) * P);
    double *coef = malloc(sizeof(double) * P), t_prep[REPEATS], t_sel[REPEATS];
    for (int r = 0; r < REPEATS; r++) {
        double t0 = bench_now();
        mq_sparse *s = mq_sparse_new(N, P, A, &err);
        double t1 = bench_now();
        mq_selection sel = { 0, terms, coef, NULL, 0, 0 };
        if (!s || mq_sparse_select(s, how, P - 1, NULL, y, &sel, &err) != MQ_OK) {
            fprintf(stderr, "bench: %s\n", err.msg);
            exit(1);
        }
        t_sel[r] = bench_now() - t1;
        t_prep[r] = t1 - t0;
        *kept = sel.nterms;
        mq_sparse_free(s);
    }
    *prepare = bench_median(t_prep, REPEATS);
    free(A);
    free(psi);
    free(terms);
    free(coef);
    mq_basis_free(b);
    return bench_median(t_sel, REPEATS);
}

/* The study of the seed's mission (v = 1, phi_max = 30 deg, Eq. 27's gust)
 * at RUNS Latin-hypercube points, five channels recorded. */
static mq_study *mission_study(mq_registry *reg)
{
    static const char *const channels[] = { "rx", "ry", "rz", "phi_cmd", "thrust_cmd" };
    mq_error err;
    bench_seed seed;
    bench_seed_init(&seed, reg);
    seed.spec.loop.pure = 1;
    seed.spec.nchannels = 5;
    seed.spec.channels = channels;
    mq_design d;
    mq_study *study = NULL;
    mq_ensemble_status st;
    if (mq_design_sample(MQ_DESIGN_LHS, seed.germs, 6, RUNS, 1, &d, &err) != MQ_OK ||
        mq_ensemble_run(&seed.spec, &d, 0, NULL, NULL, NULL, &st, &study, &err) != MQ_OK) {
        fprintf(stderr, "bench: %s\n", err.msg);
        exit(1);
    }
    mq_design_free(&d);
    bench_seed_free(&seed);
    return study;
}

int main(void)
{
    double prep_lars, prep_omp;
    int kept_lars, kept_omp;
    double lars = select_terms(MQ_SELECT_LARS, &prep_lars, &kept_lars);
    double omp = select_terms(MQ_SELECT_OMP, &prep_omp, &kept_omp);
    printf("sparse selection, %d samples x 495 candidates (8 inputs, degree %d), one output:\n",
           N, ORDER);
    printf("  LARS %8.4f s (%d terms kept)   target <= 0.1 s\n", lars, kept_lars);
    printf("  OMP  %8.4f s (%d terms kept)\n", omp, kept_omp);
    printf("  preparing the design matrix (centred columns): %.4f s\n", prep_lars);

    mq_error err;
    mq_registry *reg = mq_registry_new(&err);
    mq_study *study = mission_study(reg);
    printf("fit of a whole trajectory of the seed's mission from %d runs, compression "
           "included: %d channels x %d times + %d metrics = %d outputs\n", RUNS,
           mq_study_series(study), mq_study_times(study), mq_study_scalars(study),
           mq_study_outputs(study));
    /* the defaults, and the settings of the accuracy benchmark (sparse_accuracy.lua) */
    const char *methods[] = { "lars", "omp" };
    for (int m = 0; m < 4; m++) {
        const mq_component *c = bench_find(reg, MQ_KIND_SURROGATE, methods[m % 2]);
        mq_params *opts = mq_params_new(&c->schema);
        if (m >= 2) {
            double ten = 10, q = 0.6, uniform = 1;
            mq_params_set(opts, mq_params_index(opts, "max_order", NULL), &ten, 1, NULL);
            mq_params_set(opts, mq_params_index(opts, "q", NULL), &q, 1, NULL);
            mq_params_set(opts, mq_params_index(opts, "transform", NULL), &uniform, 1, NULL);
        }
        double t[3];
        for (int r = 0; r < 3; r++) {
            double t0 = bench_now();
            mq_surrogate *s = mq_surrogate_fit(c, opts, study, &err);
            t[r] = bench_now() - t0;
            if (!s) {
                fprintf(stderr, "bench: %s\n", err.msg);
                return 1;
            }
            mq_surrogate_free(s);
        }
        printf("  %-4s %-47s %.3f s   target <= 1 s\n", methods[m % 2],
               m < 2 ? "(defaults)" : "(max_order = 10, q = 0.6, transform = uniform)",
               bench_median(t, 3));
        mq_params_free(opts);
    }
    mq_study_free(study);
    mq_registry_free(reg);
    return 0;
}
