/*
 * auto_group.c - the choice and fit of one group by the auto method
 * (auto.h): a scalar output, or a series by its modes, each a task of the
 * fit.
 *
 * A series chooses its set and selector once, by the variance-weighted
 * score of its leading modes (those holding LEADING_SHARE of the
 * variance, at most LEADING_MODES): the modes of one channel share their
 * polynomials, so that each time's expansion is one expansion. Every mode
 * then has its own degree and number of terms by its own cross-validation,
 * and its terms are fitted on every sample by the path kept at K terms.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "auto.h"

/* The leading modes of a series that choose its set and selector. */
enum { LEADING_MODES = 3 };
static const double LEADING_SHARE = 0.9;

/* The targets of a group: a series' modes, or one output's values. */
typedef struct {
    int count, leading;
    double *z;      /* count x n */
    double *weight; /* leading: shares of the leading modes' variance */
} targets;

/* The choice for the targets tg: every set and selector scored on the
 * leading targets, the best kept for all. The fits into t (count of
 * them), the set into *set. 0, or -1 with err. */
static int choose(const work *w, const targets *tg, trial *t, int *set, char *err,
                  size_t errlen)
{
    int n = w->data->n, rc = 0, best_set = 0, best_how = 0, P = w->P;
    trial *now = calloc((size_t)(tg->leading > 0 ? tg->leading : 1), sizeof(trial));
    if (!now)
        return w->data->host->error(err, errlen, "out of memory for a choice");
    for (int i = 0; i < tg->leading && rc == 0; i++)
        if (trial_init(&now[i], n, P) != 0 || trial_init(&t[i], n, P) != 0)
            rc = w->data->host->error(err, errlen, "out of memory for a choice");
    double best_score = INFINITY;
    for (int j = 0; j < w->nsets && rc == 0; j++)
        for (int h = 0; h < NSELECTORS && rc == 0; h++) {
            double score = 0;
            for (int i = 0; i < tg->leading && rc == 0; i++) {
                rc = choose_on(&w->sets[j], j, h, tg->z + (size_t)i * (size_t)n, &now[i], err,
                               errlen);
                score += tg->weight[i] * fmax(now[i].cv, now[i].gap);
            }
            if (rc == 0 && score < best_score) {
                best_score = score;
                best_set = j;
                best_how = h;
                for (int i = 0; i < tg->leading; i++) {
                    trial swap = t[i];
                    t[i] = now[i];
                    now[i] = swap;
                }
            }
        }
    for (int i = tg->leading; i < tg->count && rc == 0; i++) {
        if (trial_init(&t[i], n, P) != 0)
            rc = w->data->host->error(err, errlen, "out of memory for a choice");
        else
            rc = choose_on(&w->sets[best_set], best_set, best_how, tg->z + (size_t)i * (size_t)n,
                           &t[i], err, errlen);
    }
    for (int i = 0; i < tg->count && rc == 0; i++)
        rc = report_error(&w->sets[best_set], tg->z + (size_t)i * (size_t)n, &t[i], err, errlen);
    for (int i = 0; i < tg->leading; i++)
        trial_free(&now[i]);
    free(now);
    *set = best_set;
    return rc;
}

/* The leading targets of a series' modes and their weights. */
static void lead(const modes *md, targets *tg)
{
    double total = 0, held = 0;
    for (int i = 0; i < md->m; i++)
        total += md->sv[i] * md->sv[i];
    tg->leading = 0;
    while (tg->leading < md->m && tg->leading < LEADING_MODES &&
           (tg->leading == 0 || held < LEADING_SHARE * total)) {
        held += md->sv[tg->leading] * md->sv[tg->leading];
        tg->leading++;
    }
    for (int i = 0; i < tg->leading; i++)
        tg->weight[i] = md->sv[i] * md->sv[i] / held;
}

/* Output `first` of s, group g, the scalar fitted as fit: its terms and
 * coefficients, its error fit's; 0, or -1 when out of memory. */
int keep_scalar(sparse *s, int g, int first, const target *fit, int *pos)
{
    group *gr = &s->groups[g];
    if (group_terms(s, gr, fit, 1, 1, pos) != 0)
        return -1;
    gr->first = first;
    for (int u = 0; u < fit->nterms; u++)
        gr->coef[pos[fit->terms[u]]] = fit->coef[u];
    s->group_of[first] = g;
    s->loo[first] = fit->loo;
    return 0;
}

/* Task g: group g's choice and fit into its set's surrogate. */
int do_group(void *ctx, int g, char *err, size_t errlen)
{
    const work *w = ctx;
    const mq_fit_data *data = w->data;
    int n = data->n, rc = -1, set = 0;
    fitter f = w->sets[0].f;
    f.err = err;
    f.errlen = errlen;
    modes md = { 0 };
    targets tg = { 0 };
    trial *t = NULL;
    int *pos = NULL;
    const double *Y = NULL;
    int first;
    if (g < w->series) {
        first = g * w->T;
        Y = data->y + (size_t)first * (size_t)n;
        if (modes_of(&f, Y, w->T, w->compression, &md) != 0)
            return -1;
        tg.count = md.m;
    } else {
        first = w->series * w->T + (g - w->series);
        tg.count = 1;
    }
    tg.z = malloc(sizeof(double) * (size_t)n * (size_t)(tg.count > 0 ? tg.count : 1));
    tg.weight = malloc(sizeof(double) * LEADING_MODES);
    t = calloc((size_t)(tg.count > 0 ? tg.count : 1), sizeof(trial));
    pos = malloc(sizeof(int) * (size_t)w->P);
    if (!tg.z || !tg.weight || !t || !pos) {
        data->host->error(err, errlen, "out of memory for output %d", first + 1);
        goto done;
    }
    if (Y) {
        for (int i = 0; i < md.m; i++)
            mode_values(&md, n, i, tg.z + (size_t)i * (size_t)n);
        lead(&md, &tg);
    } else {
        memcpy(tg.z, data->y + (size_t)first * (size_t)n, sizeof(double) * (size_t)n);
        tg.leading = 1;
        tg.weight[0] = 1;
    }
    if (tg.count > 0 && choose(w, &tg, t, &set, err, errlen) != 0)
        goto done;
    cset *c = &w->sets[set];
    fitter fs = c->f;
    fs.err = err;
    fs.errlen = errlen;
    target *fits = malloc(sizeof(target) * (size_t)(tg.count > 0 ? tg.count : 1));
    if (!fits) {
        data->host->error(err, errlen, "out of memory for output %d", first + 1);
        goto done;
    }
    for (int i = 0; i < tg.count; i++)
        fits[i] = t[i].t;
    group *gr = &c->s->groups[g];
    if (Y)
        rc = modes_group(&fs, c->s, Y, first, &md, fits, gr, pos);
    else if ((rc = keep_scalar(c->s, g, first, &fits[0], pos)) != 0)
        data->host->error(err, errlen, "out of memory for output %d", first + 1);
    free(fits);
    w->choice[g] = set;
    /* a series' times keep its group's terms: their union over the modes */
    for (int k = first; rc == 0 && k < first + (Y ? w->T : 1); k++)
        w->picks[k] = (pick){ c->transform, t[0].how, c->f.max_order, w->folds, c->q };
done:
    for (int i = 0; t && i < tg.count; i++)
        trial_free(&t[i]);
    free(t);
    free(tg.z);
    free(tg.weight);
    free(pos);
    modes_free(&md);
    return rc;
}
