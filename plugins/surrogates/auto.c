/*
 * auto.c - the surrogate method that chooses: a sparse polynomial chaos
 * expansion whose germ polynomials, q-norm, selector, degree and number of
 * terms come from K-fold cross-validation, per output (per mode of a
 * series), with nothing for the user to tune. This file holds its options,
 * plan, fit and refit; the candidate sets are in auto_sets.c, the
 * cross-validation that scores a choice and the error reported in
 * auto_cv.c, the choice of a group (a series' polynomials chosen once) in
 * auto_group.c, the saved bytes in auto_save.c, what they share in auto.h.
 * The fit keeps one surrogate of sparse_pce.c per candidate set chosen by
 * some output; an output is evaluated and queried through its own
 * (auto_surrogate.c).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "auto.h"

enum { AUTO_MAX_ORDER, AUTO_SERIES, AUTO_COMPRESSION, AUTO_FOLDS, AUTO_OPTIONS };

/* The q-norms tried. */
static const double QS[NQ] = { 0.5, 0.75, 1 };
/* The most candidates of a set: max(CAP_LEAST, CAP_PER_SAMPLE N). */
enum { CAP_LEAST = 200, CAP_PER_SAMPLE = 5 };

static const mq_param auto_options[AUTO_OPTIONS] = {
    { "max_order", MQ_INTEGER, 1, 10, NULL, 0, 1, 30, 0, "", NULL,
      "highest degree tried (for each q-norm, up to the degree whose candidates stay within "
      "max(200, 5 N))" },
    { "series", MQ_CHOICE, 1, 0, NULL, 0, 0, 1, 0, "", "modes|times",
      "a channel over time: fitted by the SVD modes of its samples (modes) or time by time" },
    { "compression", MQ_NUMBER, 1, 1e-8, NULL, 0, 0, 1, MQ_MAX_OPEN, "", NULL,
      "share of a channel's variance the modes left out may hold (0: keep every mode)" },
    { "folds", MQ_INTEGER, 1, 5, NULL, 0, 2, 20, 0, "", NULL,
      "folds of the cross-validation that chooses (samples i mod folds)" },
};

/* ---- plan and fit ------------------------------------------------------------------------ */

static int auto_plan(const mq_component *component, const mq_value *options,
                     const mq_fit_data *data, mq_fit_plan *out, char *err, size_t errlen)
{
    (void)component;
    (void)err;
    (void)errlen;
    int folds = (int)options[AUTO_FOLDS].v[0], least = 2 * (data->d + 1);
    least = least > 2 * folds ? least : 2 * folds;
    out->min_samples = least > 10 ? least : 10;
    snprintf(out->what, sizeof out->what, "a sparse choice in %d inputs cross-validated in %d "
             "folds", data->d, folds);
    return 0;
}

static void *auto_fit(const mq_component *component, const mq_value *options,
                      const mq_fit_data *data, mq_fit_report *report, char *err, size_t errlen)
{
    (void)component;
    (void)report;
    const mq_host *host = data->host;
    int n = data->n, d = data->d, folds = (int)options[AUTO_FOLDS].v[0];
    int series = MQ_HAS(mq_fit_data, data, ntimes) ? data->nseries : 0;
    int T = series > 0 ? data->ntimes : 0;
    int by_modes = options[AUTO_SERIES].v[0] == 0 && series > 0;
    if (!MQ_HAS(mq_host, host, sparse_select_path)) {
        host->error(err, errlen, "auto: this host has no sparse_select_path (ABI 5.7)");
        return NULL;
    }
    if (n < 2 * folds) {
        host->error(err, errlen, "samples: expected at least %d for %d folds, got %d",
                    2 * folds, folds, n);
        return NULL;
    }
    chosen *out = calloc(1, sizeof *out);
    cset sets[MAX_SETS];
    memset(sets, 0, sizeof sets);
    int nsets = 0, cap = CAP_PER_SAMPLE * n > CAP_LEAST ? CAP_PER_SAMPLE * n : CAP_LEAST;
    int ngroups = count_groups(data, by_modes);
    int *choice = calloc((size_t)ngroups, sizeof(int));
    if (out)
        out->picks = calloc((size_t)(data->nout > 0 ? data->nout : 1), sizeof(pick));
    if (!out || !choice || !out->picks) {
        host->error(err, errlen, "out of memory");
        goto fail;
    }
    out->host = host;
    out->nout = data->nout;
    for (int transform = 0; transform <= 1; transform++)
        for (int qi = 0; qi < NQ; qi++) {
            fitter how = { .host = host, .min_order = 1, .err = err, .errlen = errlen };
            how.max_order = capped_degree(host, data->germs, d, QS[qi],
                                          (int)options[AUTO_MAX_ORDER].v[0], cap);
            if (cset_init(&sets[nsets], data, &how, transform, QS[qi], by_modes, folds) != 0) {
                cset_free(&sets[nsets]);
                goto fail;
            }
            int differs = 0;
            for (int k = 0; k < d; k++)
                differs |= sets[nsets].s->germs[d + k] != sets[nsets].s->germs[k];
            if (transform && !differs) { /* the same polynomials as the own germs' */
                cset_free(&sets[nsets]);
                break;
            }
            nsets++;
        }
    int widest = 0;
    for (int j = 0; j < nsets; j++)
        widest = sets[j].f.P > widest ? sets[j].f.P : widest;
    work w = { data, sets, nsets, by_modes ? series : 0, T, folds, widest,
               options[AUTO_COMPRESSION].v[0], choice, out->picks };
    if (host->parallel_for(ngroups, do_group, &w, err, errlen) != 0)
        goto fail;
    out->owner = malloc(sizeof(int) * (size_t)data->nout);
    if (!out->owner) {
        host->error(err, errlen, "out of memory");
        goto fail;
    }
    for (int j = 0; j < nsets; j++) {
        int used = 0;
        for (int g = 0; g < ngroups; g++)
            used |= choice[g] == j;
        if (used) {
            out->sub[out->nsets] = sets[j].s;
            sets[j].s = NULL;
            for (int k = 0; k < data->nout; k++)
                if (out->sub[out->nsets]->group_of[k] >= 0)
                    out->owner[k] = out->nsets;
            out->nsets++;
        }
        cset_free(&sets[j]);
    }
    free(choice);
    return out;
fail:
    for (int j = 0; j < MAX_SETS; j++)
        if (sets[j].s || sets[j].train)
            cset_free(&sets[j]);
    free(choice);
    if (out)
        auto_destroy(out);
    return NULL;
}

/* Output k of self refitted to data (one output) within its fit's
 * choice: the same polynomials, q-norm and selector, the degree and the
 * number of terms chosen anew by the same cross-validation, so that a
 * refit costs a twelfth of a fit or less. */
static void *auto_refit(void *self, int k, const mq_fit_data *data, mq_fit_report *report,
                        char *err, size_t errlen)
{
    (void)report;
    const chosen *c = self;
    const pick *pk = &c->picks[k];
    const mq_host *host = data->host;
    int n = data->n, F = pk->folds;
    fitter how = { .host = host, .min_order = 1, .max_order = pk->max_order, .err = err,
                   .errlen = errlen };
    cset set;
    trial t = { 0 };
    int rc = cset_init(&set, data, &how, pk->transform, pk->q, 0, F);
    chosen *out = rc == 0 ? calloc(1, sizeof *out) : NULL;
    int *pos = rc == 0 ? malloc(sizeof(int) * (size_t)set.s->P) : NULL;
    if (rc == 0 && (!out || !pos || trial_init(&t, n, set.f.P) != 0 ||
                    !(out->owner = calloc(1, sizeof(int))) ||
                    !(out->picks = malloc(sizeof(pick)))))
        rc = host->error(err, errlen, "out of memory for a refit");
    if (rc == 0)
        rc = choose_on(&set, 0, pk->how, data->y, &t, err, errlen);
    if (rc == 0 && (rc = keep_scalar(set.s, 0, 0, &t.t, pos)) != 0)
        host->error(err, errlen, "out of memory for a refit");
    if (rc == 0) {
        out->host = host;
        out->nout = 1;
        *out->picks = *pk;
        out->sub[0] = set.s;
        out->nsets = 1;
        set.s = NULL;
    }
    trial_free(&t);
    free(pos);
    cset_free(&set);
    if (rc != 0 && out) {
        auto_destroy(out);
        out = NULL;
    }
    return out;
}

static const mq_surrogate_ops auto_ops = {
    .size = sizeof auto_ops,
    .family = "pce",
    .plan = auto_plan,
    .fit = auto_fit,
    .destroy = auto_destroy,
    .eval = auto_eval,
    .validation = auto_validation,
    .expansion = auto_expansion,
    .modes = auto_modes,
    .refit = auto_refit,
    .save = auto_save,
    .load = auto_load,
};

static const mq_component auto_method = {
    MQ_ABI_MAJOR, MQ_ABI_MINOR, MQ_KIND_SURROGATE, "auto", "1.0",
    "sparse polynomial chaos expansion with nothing to tune: germ polynomials, q-norm, "
    "selector, degree and terms chosen per output by K-fold cross-validation",
    { auto_options, AUTO_OPTIONS, NULL, 0 },
    { .surrogate = &auto_ops }, NULL,
};

MQ_PLUGIN(auto)
{
    return &auto_method;
}
