/*
 * study_meaning.c - what a study file means, checked once its form and
 * its digests have been (study_load.c): a file whose every object is
 * well formed can still say what no study can be, and is refused naming
 * the object.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study_contents.h"
#include "study_file.h"

/* Whether the design named name is a quadrature (its samples weighted). */
static int is_quadrature(const char *name)
{
    return strcmp(name, mq_design_name(MQ_DESIGN_TENSOR)) == 0 ||
           strcmp(name, mq_design_name(MQ_DESIGN_SMOLYAK)) == 0;
}

/* Refuse a design that is none this build makes, weights on any but a
 * quadrature (and none on one), weights that cannot be a rule's (a tensor
 * grid's are positive, a Smolyak grid's may be negative; both sum to 1)
 * and germ values that are not finite. */
static void check_design(h5c *f, const contents *c)
{
    mq_design_kind kind;
    if (strcmp(c->design_name, "data") != 0 &&
        mq_design_lookup(c->design_name, &kind, NULL) != MQ_OK) {
        h5c_fail(f, "/design: attribute name", "expected a design (mc, lhs, halton, sobol, "
                 "tensor, smolyak, or data for uq.fit), got '%s'", c->design_name);
        return;
    }
    if (c->provenance.made && (strcmp(c->design_name, "data") == 0 ||
                               is_quadrature(c->design_name))) {
        h5c_fail(f, "/design: attribute seed", "a design made from a seed is a sampling "
                 "design (mc, lhs, halton or sobol), got '%s'", c->design_name);
        return;
    }
    if ((c->w != NULL) != is_quadrature(c->design_name)) {
        h5c_fail(f, "/design/weights", "a '%s' design %s", c->design_name,
                 c->w ? "has no weights (it is not a quadrature), got some"
                      : "is a quadrature: expected its weights, got none");
        return;
    }
    double sum = 0, size = 0;
    int positive = strcmp(c->design_name, mq_design_name(MQ_DESIGN_TENSOR)) == 0;
    for (int i = 0; !f->failed && c->w && i < c->n; i++) {
        if (!isfinite(c->w[i]) || (positive && !(c->w[i] > 0)))
            h5c_fail(f, "/design/weights", "expected %s weights, got %g at sample %d",
                     positive ? "positive finite" : "finite", c->w[i], i + 1);
        sum += c->w[i];
        size += fabs(c->w[i]);
    }
    if (!f->failed && c->w && !(fabs(sum - 1) <= 1e-9 * size))
        h5c_fail(f, "/design/weights", "expected weights summing to 1, got %.17g", sum);
    for (size_t i = 0; !f->failed && c->xi && i < (size_t)c->n * (size_t)c->d; i++)
        if (!isfinite(c->xi[i]))
            h5c_fail(f, "/design/points", "expected finite germ values, got one at sample %zu",
                     i / (size_t)c->d + 1);
}

/* Refuse a name that the API would not take (what names it), or that
 * names an earlier one of list (n of them). */
static void check_name(h5c *f, const char *what, const char *name, char **list, int n)
{
    mq_error inner;
    if (f->failed)
        return;
    if (mq_name_check(what, name, NAME_MAX_BYTES, &inner) != MQ_OK)
        h5c_fail(f, NULL, "%s", inner.msg);
    for (int j = 0; !f->failed && j < n; j++)
        if (strcmp(list[j], name) == 0)
            h5c_fail(f, NULL, "%s: expected a name of its own, got '%s', the name of %d too",
                     what, name, j + 1);
}

/* The inputs' distributions, made as their constructors make them: the
 * file's parameters must be what they make (a table's count and range
 * included), an empirical table sorted, a correlation a correlation. */
static void check_inputs(h5c *f, contents *c)
{
    int d = c->d;
    for (int k = 0; !f->failed && k < d; k++) {
        char what[64];
        snprintf(what, sizeof what, "/inputs/names: input %d", k + 1);
        check_name(f, what, c->names[k], c->names, k);
    }
    c->dists = f->failed ? NULL : calloc((size_t)(d > 0 ? d : 1), sizeof(mq_dist));
    if (!f->failed && !c->dists)
        h5c_fail(f, "/inputs", "out of memory");
    for (int k = 0; !f->failed && k < d; k++) {
        int kind = mq_dist_kind_lookup(c->kinds[k]);
        char where[128];
        snprintf(where, sizeof where, "/inputs/kinds: input %d ('%s')", k + 1, c->names[k]);
        if (kind < 0) {
            h5c_fail(f, where, "unknown distribution '%s'", c->kinds[k]);
            break;
        }
        const double *p = c->params + 4 * k;
        mq_dist dist = { (mq_dist_kind)kind, p[0], p[1], p[2], p[3], MQ_GERM_NORMAL };
        mq_error inner;
        mq_errcode rc;
        const double *table = c->tables[k];
        int m = c->table_len[k];
        if (table) /* where its values are: its table, or its parameters */
            snprintf(where, sizeof where, "/inputs/table%d: input %d ('%s')", k + 1, k + 1,
                     c->names[k]);
        else
            snprintf(where, sizeof where, "/inputs/parameters: input %d ('%s')", k + 1,
                     c->names[k]);
        for (int i = 1; kind == MQ_DIST_EMPIRICAL && i < m; i++)
            if (!(table[i] >= table[i - 1])) {
                h5c_fail(f, where, "expected sorted values, got %g after %g", table[i],
                         table[i - 1]);
                break;
            }
        if (f->failed)
            break;
        rc = kind == MQ_DIST_EMPIRICAL   ? mq_dist_empirical(&dist, table, m, &inner)
             : kind == MQ_DIST_TABULATED ? mq_dist_tabulated(&dist, table, m, &inner)
                                         : mq_dist_prepare(&dist, &inner);
        if (rc != MQ_OK) {
            h5c_fail(f, where, "%s", inner.msg);
            break;
        }
        c->dists[k] = dist;
        double made[4] = { dist.p1, dist.p2, dist.p3, dist.p4 };
        for (int j = 0; j < 4; j++)
            if (!(made[j] == p[j]) && !(isnan(made[j]) && isnan(p[j]))) {
                h5c_fail(f, "/inputs/parameters", "input %d ('%s'): expected parameter %d of "
                         "its %s to be %.17g, got %.17g", k + 1, c->names[k], j + 1,
                         c->kinds[k], made[j], p[j]);
                break;
            }
    }
    if (!f->failed && c->R) {
        double *L = h5c_block(f, (size_t)d * (size_t)d, sizeof(double));
        mq_error inner;
        if (L && mq_correlation_factor(c->R, d, L, &inner) != MQ_OK)
            h5c_fail(f, "/inputs/correlation", "%s", inner.msg);
        free(L);
    }
}

/* Refuse moments that cannot be those of the done samples: a count other
 * than theirs, values that are not finite, a mean outside [min, max], sums
 * of even powers below 0, or sums no samples have: M3^2 <= M2 M4
 * (Cauchy-Schwarz), M2^2 <= n M4 and M2 <= n (max - min)^2 / 4
 * (Popoviciu), each within rounding. */
static void check_moments(h5c *f, const contents *c)
{
    int done = 0;
    for (int i = 0; i < c->n; i++)
        done += c->state[i] == 1;
    const double slack = 1e-9;
    for (int o = 0; !f->failed && o < c->nout; o++) {
        const double *m = c->Y + (size_t)o * MOMENT_COLUMNS;
        double n = m[0], mean = m[1], m2 = m[2], m3 = m[3], m4 = m[4], lo = m[5], hi = m[6];
        int finite = 1;
        for (int j = 1; j < MOMENT_COLUMNS; j++)
            finite &= done == 0 || isfinite(m[j]);
        double span = hi - lo, scale = fmax(fabs(lo), fabs(hi));
        int sound = n == done && finite && m2 >= 0 && m4 >= 0;
        if (sound && done > 0)
            sound = lo <= hi && mean >= lo - slack * scale && mean <= hi + slack * scale &&
                    m3 * m3 <= m2 * m4 * (1 + slack) && m2 * m2 <= n * m4 * (1 + slack) &&
                    m2 <= n * span * span / 4 * (1 + slack) + slack * scale * scale;
        if (!sound)
            h5c_fail(f, "/outputs/moments", "output %d: expected the moments of the %d done "
                     "samples (their count, finite values, min <= mean <= max, sums of even "
                     "powers >= 0 that samples can have), got count %g, mean %g in [%g, %g], "
                     "sums %g, %g, %g", o + 1, done, n, mean, lo, hi, m2, m3, m4);
    }
}

/* Refuse output names the API would not give (every series and scalar a
 * name of its own, units names or empty), times that do not increase,
 * states and reasons that do not go together (a failed sample says why,
 * the others say nothing), a done sample's value that is not finite, and
 * moments no samples have. */
static void check_outputs(h5c *f, const contents *c)
{
    int total = c->ns + c->nm;
    char **all = malloc(sizeof(char *) * (size_t)(total > 0 ? total : 1));
    if (!all)
        h5c_fail(f, "/outputs", "out of memory");
    for (int j = 0; all && !f->failed && j < total; j++) {
        int series = j < c->ns, at = series ? j + 1 : j - c->ns + 1;
        char what[64];
        snprintf(what, sizeof what, "/outputs/%s: %d", series ? "series" : "scalars", at);
        all[j] = series ? c->series[j] : c->scalars[j - c->ns];
        check_name(f, what, all[j], all, j);
        const char *unit = series ? c->series_units[j] : c->scalar_units[j - c->ns];
        snprintf(what, sizeof what, "/outputs/%s_units: %d", series ? "series" : "scalar", at);
        mq_error inner;
        if (!f->failed && unit[0] && mq_name_check(what, unit, NAME_MAX_BYTES, &inner) != MQ_OK)
            h5c_fail(f, NULL, "%s", inner.msg);
    }
    free(all);
    for (int k = 0; !f->failed && k < c->nt; k++)
        if (!isfinite(c->times[k]) || (k > 0 && !(c->times[k] > c->times[k - 1]))) {
            char given[32];
            mq_format_number(c->times[k], given, sizeof given);
            h5c_fail(f, "/outputs/times", "expected increasing finite times, got %s at %d",
                     given, k + 1);
        }
    for (int i = 0; !f->failed && i < c->n; i++) {
        if (c->state[i] < -1 || c->state[i] > 1)
            h5c_fail(f, "/outputs/state", "sample %d: expected -1 (failed), 0 (pending) or 1 "
                     "(done), got %d", i + 1, c->state[i]);
        else if ((c->state[i] < 0) != (c->reasons[i][0] != '\0'))
            h5c_fail(f, "/outputs/reasons", "sample %d: expected %s, got %s", i + 1,
                     c->state[i] < 0 ? "why the failed sample failed"
                                     : "no reason for a sample that did not fail",
                     c->state[i] < 0 ? "none" : "one");
        for (int o = 0; !f->failed && !c->moments && c->state[i] == 1 && o < c->nout; o++)
            if (!isfinite(c->Y[(size_t)i * (size_t)c->nout + (size_t)o]))
                h5c_fail(f, "/outputs/values", "sample %d, output %d: expected a finite value "
                         "of a done sample", i + 1, o + 1);
    }
    if (!f->failed && c->moments)
        check_moments(f, c);
    else if (!f->failed && c->pointless)
        h5c_fail(f, "/design/points", "expected %d points (the samples of a study that keeps "
                 "them), got none", c->n);
}

/* Refuse a kind that does not say whether the file holds a surrogate. */
static void check_kind(h5c *f, const contents *c)
{
    if (c->kind && strcmp(c->kind, c->surrogate ? "surrogate" : "montecarlo") != 0)
        h5c_fail(f, "/: attribute kind", "expected '%s' (the file %s /surrogate), got '%s'",
                 c->surrogate ? "surrogate" : "montecarlo", c->surrogate ? "has" : "has no",
                 c->kind);
}

/* Refuse a store that does not say what /outputs keeps. */
static void check_store(h5c *f, const contents *c)
{
    const char *kept = c->moments ? "moments" : "samples";
    if (c->store && strcmp(c->store, kept) != 0)
        h5c_fail(f, "/: attribute store", "expected '%s' (the file keeps /outputs/%s), got '%s'",
                 kept, c->moments ? "moments" : "values", c->store);
}

void study_check_meaning(h5c *f, contents *c)
{
    check_kind(f, c);
    check_store(f, c);
    check_design(f, c);
    if (!f->failed)
        check_inputs(f, c);
    if (!f->failed)
        check_outputs(f, c);
}
