/*
 * result.h - results: the statistics of a study. Part of <mavuq/uq.h>.
 */
#ifndef MAVUQ_RESULT_H
#define MAVUQ_RESULT_H

#include "mavuq/mavuq.h"
#include "mavuq/statistics.h"
#include "mavuq/study.h"
#include "mavuq/surrogate.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A study read as Monte Carlo samples, or through a surrogate fitted to
 * it: the estimators users ask for. */
typedef struct mq_result mq_result;

/* A result of study (kept referenced) and surrogate (owned; NULL for Monte
 * Carlo); NULL when out of memory. */
MQ_API mq_result *mq_result_new(mq_study *study, mq_surrogate *surrogate, mq_error *err);
MQ_API void mq_result_free(mq_result *r);
MQ_API mq_study *mq_result_study(const mq_result *r);
MQ_API mq_surrogate *mq_result_surrogate(const mq_result *r);
/* The moments of output o: the surrogate's (standard errors NAN), or those
 * of the done samples with their standard errors. An error when the
 * surrogate's moments are refused (see mq_surrogate_moments). */
MQ_API mq_errcode mq_result_stats(mq_result *r, int o, mq_sample_stats *out, mq_error *err);
/* One of them: the mean, variance or standard deviation of output o into
 * *value, its standard error into *se (may be NULL); errors as above. */
MQ_API mq_errcode mq_result_mean(mq_result *r, int o, double *value, double *se, mq_error *err);
MQ_API mq_errcode mq_result_var(mq_result *r, int o, double *value, double *se, mq_error *err);
MQ_API mq_errcode mq_result_std(mq_result *r, int o, double *value, double *se, mq_error *err);
/* What the fits of outputs first .. first + count - 1 are: the fewest and
 * most terms of their expansions and the highest total degree among the
 * terms (-1 when the method gives no expansion), the most compressed modes
 * they come from, and the largest of the method's own validation errors
 * with its output (the first, and NAN, when it has none: the default
 * cross-validation is not run for a summary). Zeros for Monte Carlo. */
typedef struct {
    int terms_min, terms_max, degree, modes;
    double validation;
    int worst;
} mq_fit_summary;
MQ_API void mq_result_summary(mq_result *r, int first, int count, mq_fit_summary *out);
/* How many values mq_result_sample gives: MQ_SURROGATE_DRAWS for a
 * surrogate, the number of samples for Monte Carlo. */
MQ_API int mq_result_sample_room(const mq_result *r);
/* The values of output o: the surrogate at MQ_SURROGATE_DRAWS points
 * drawn from the germs (MQ_SURROGATE_SEED), or the done samples, into y
 * (room for mq_result_sample_room); returns how many, or -1 with err
 * (out of memory, or a value of the surrogate refused: not finite). */
MQ_API int mq_result_sample(mq_result *r, int o, double *y, mq_error *err);
/* The q-quantile (q in [0, 1]) of those values (type 7); an error without
 * a done sample. */
MQ_API mq_errcode mq_result_quantile(mq_result *r, int o, double q, double *out, mq_error *err);
/* The most draws of a surrogate for its quantiles and probabilities. */
#define MQ_MAX_DRAWS 10000000
/* The draws of a surrogate's probability by default. */
#define MQ_PROBABILITY_DEFAULT_DRAWS 100000
/* The draws a surrogate's quantiles q (nq of them) default to: 100 beyond
 * the most extreme, at least MQ_SURROGATE_DRAWS, at most MQ_MAX_DRAWS. */
MQ_API int mq_result_default_draws(int nq, const double *q);
/* The nq quantiles q of outputs first .. first + count - 1 into out
 * (count x nq, output after output): of the done samples, or of the
 * surrogate at `draws` random draws of the germs (MQ_SURROGATE_SEED; 0:
 * mq_result_default_draws), evaluated a block of outputs at a time; an
 * error when a value of the surrogate is refused (not finite). */
MQ_API mq_errcode mq_result_quantiles(mq_result *r, int first, int count, int nq, const double *q,
                                      int draws, double *out, mq_error *err);
/* How a probability was estimated. */
typedef enum {
    MQ_PROBABILITY_SAMPLES = 0,  /* the done samples (Monte Carlo): Wilson's interval */
    MQ_PROBABILITY_DRAWS,        /* draws of the surrogate: Wilson's interval of the draws */
    MQ_PROBABILITY_IMPORTANCE    /* importance sampling of the surrogate around its design
                                    point: the normal interval of the weighted mean */
} mq_probability_method;

/* The germ values of a design point kept in an mq_probability. */
#define MQ_MAX_DESIGN_POINT 64

/* How a surrogate's probability is drawn: the interval's level (in (0,
 * 1)), the draws (0: 10^5), the refits of the bootstrap whose spread
 * joins the interval (0: none, the draws' noise alone), and the seed of
 * the draws and of the resamplings (mq_result_draw_seed: the run's). */
typedef struct {
    double level;
    long draws;
    int bootstrap;
    uint64_t seed;
} mq_draw_options;

/* The seed of a surrogate's draws by default: the run's (its design's
 * seed when the engine made the points, else its runs' seed), or for
 * samples from elsewhere the digest of their points, so that the draws
 * change with the samples and are the same for the same ones. */
MQ_API uint64_t mq_result_draw_seed(const mq_result *r);

/* A probability, its interval at the level asked, how it was found and
 * from how many evaluations. A surrogate's interval joins the noise of
 * its draws (draws_lo, draws_hi), the spread of its bootstrap's refits and
 * its local error, side by side: p - lo = sqrt((p - draws_lo)^2 +
 * (p - q_lo)^2 + (p - s_lo)^2), hi likewise, q_lo and q_hi the refits'
 * quantiles at the level, s_lo and s_hi the probabilities beyond the
 * threshold moved by z local_error either way (z the normal quantile of
 * the level), each estimated from the same draws as p. A method that
 * gives its prediction variance (mq_surrogate_has_variance) joins its own
 * error instead of the refits' and the local error's: s_lo counts none
 * of the uncertain draws (U = |y - threshold| / std below 2) beyond the
 * threshold, s_hi every one of them. */
typedef struct {
    double p, lo, hi;
    mq_probability_method method;
    long draws;
    double beta;        /* the design point's distance from the origin in standard normal
                           space (importance sampling), else NAN */
    double validation;  /* the surrogate's validation error of the output, NAN for MC */
    double design_point[MQ_MAX_DESIGN_POINT]; /* its germ values (importance sampling) */
    double draws_lo, draws_hi; /* the interval of the draws' noise alone */
    int bootstrap;      /* the refits in the interval (0: none) */
    double local_error; /* the surrogate's error near the threshold: the root mean square
                           of the held-out residuals of the MQ_LOCAL_SAMPLES (20) samples
                           whose values lie nearest it, in 10 folds; NAN for none (MC, a
                           quadrature, no bootstrap, fewer than 20 samples) */
    double uncertain;   /* a method with prediction variance (Kriging): the share of the
                           draws whose side of the threshold it leaves uncertain, U below
                           MQ_REFINE_CERTAIN_U, in place of the refits and the local
                           error; NAN otherwise */
} mq_probability;

/* The probability that output o lies above (above = 1) or below the
 * threshold, with its interval at opt's level: the share of the done
 * samples (Monte Carlo; opt's other fields unused), or of opt's draws of
 * the surrogate; when fewer than 100 of those fail, by importance
 * sampling with as many draws around the design point, found on the
 * surrogate in standard normal space (a germ is its quantile at Phi(u) of
 * a normal u: 2 Phi(u) - 1 for a uniform one). With opt's bootstrap, the
 * surrogate refitted to that many resamplings of its samples, each refit
 * evaluated at the same draws (with the same weights): their spread
 * joins the interval (see mq_probability); a quadrature, which cannot be
 * resampled, keeps the draws' interval (bootstrap 0). An error when a
 * value of the surrogate or of a refit, at a draw or on the way to the
 * design point, is refused (not finite), or when a refit fails. */
MQ_API mq_errcode mq_result_probability(mq_result *r, int o, int above, double threshold,
                                        const mq_draw_options *opt, mq_probability *out,
                                        mq_error *err);
/* The nq quantiles q of surrogate result r's output o into v, as
 * mq_result_quantiles gives them at opt's draws (0: the default; the same
 * draws, of MQ_SURROGATE_SEED), with their intervals at opt's level into
 * lo and hi: the draws' order-statistic interval
 * (mq_sample_quantile_interval: their noise; NAN where too few draws lie
 * beyond), joined as a probability's is (mq_probability) with the spread
 * of opt's bootstrap refits (0: none; a quadrature has none), each
 * evaluated at the first 20000 draws and moved onto v by its difference
 * from the fit's quantiles there; opt's seed is the resamplings'. An
 * error for Monte Carlo (its interval is its samples'), when a value is
 * refused, or when the method refuses more than half of the refits. */
MQ_API mq_errcode mq_result_quantile_interval(mq_result *r, int o, int nq, const double *q,
                                              const mq_draw_options *opt, double *v,
                                              double *lo, double *hi, mq_error *err);
/* Write the moments of the series listed (n indices; NULL for all) over
 * time as CSV: t, <name>_mean, <name>_std, then <name>_loo (a surrogate's
 * own validation error) or <name>_cv (the default cross-validation), or
 * <name>_mean_se, <name>_std_se (Monte Carlo). flags: MQ_CSV_UNITS. */
MQ_API mq_errcode mq_result_write_moments(mq_result *r, const char *path, const int *series,
                                          int n, unsigned flags, mq_error *err);
/* Write every sample as CSV: its number, state, germ values, physical
 * input values, metrics, then every series value as <name>@<t>. */
MQ_API mq_errcode mq_result_write_samples(const mq_result *r, const char *path, mq_error *err);

#ifdef __cplusplus
}
#endif

#endif
