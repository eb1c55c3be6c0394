/*
 * quadrature.c - quadrature designs in germ space: the Gauss rules of the
 * germ measures (computed by gauss_rules.c), their tensor grids and Smolyak
 * sparse grids (combination technique, coinciding points merged).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "design_points.h"
#include "family.h"
#include "gauss_rules.h"
#include "mavuq/uq.h"

enum { MAX_GAUSS_POINTS = 100 }; /* largest Gauss rule, hence largest level */
static const double MAX_QUADRATURE_POINTS = 1e7;
static const double SAME_NODE = 1e-12; /* nodes this close are one point */

/* ---- Gauss rules ------------------------------------------------------------ */

mq_errcode mq_gauss_rule(mq_germ g, int n, double *x, double *w, mq_error *err)
{
    if (n < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "points: expected at least 1, got %d", n);
    if (n > MAX_GAUSS_POINTS)
        return mq_error_set(err, MQ_ERR_INVALID, "points: expected at most %d, got %d",
                            MAX_GAUSS_POINTS, n);
    if (!mq_germ_valid(g))
        return mq_error_set(err, MQ_ERR_INVALID, "germ: expected normal (%d), uniform (%d) or "
                            "a distribution's family, got %d", MQ_GERM_NORMAL, MQ_GERM_UNIFORM,
                            (int)g);
    const mq_family *f = mq_family_get(g);
    if (f && n > mq_family_degree(f) + 1)
        return mq_error_set(err, MQ_ERR_INVALID, "points: expected at most %d for a germ of "
                            "its own polynomials (%s), got %d", mq_family_degree(f) + 1,
                            mq_family_method(f), n);
    if (f)
        return mq_gauss_recurrence_rule(n, mq_family_a(f), mq_family_b(f), x, w, err);
    if (g == MQ_GERM_NORMAL)
        return mq_gauss_hermite_rule(n, x, w, err);
    return mq_gauss_legendre_rule(n, x, w, err);
}

/* ---- quadrature grids ----------------------------------------------------- */

/* The Gauss rules of levels 1..L of one germ (level l has l points, stored
 * from offset l(l-1)/2), their nodes identified across levels: node j of
 * level l is nodes[id[offset + j]]. */
typedef struct {
    double *x, *w;
    int *id;
    double *nodes; /* distinct nodes, ascending */
} rule_table;

/* Where the rule of a level starts in a rule_table's arrays. */
static int rule_offset(int level)
{
    return level * (level - 1) / 2;
}

/* A node and where it is stored, for numbering nodes in ascending order. */
typedef struct {
    double x;
    int at;
} indexed_node;

/* qsort order of indexed nodes: ascending x. */
static int compare_nodes(const void *pa, const void *pb)
{
    const indexed_node *a = pa, *b = pb;
    return (a->x > b->x) - (a->x < b->x);
}

/* Frees t's arrays (NULL ones allowed). */
static void free_rules(rule_table *t)
{
    free(t->x);
    free(t->w);
    free(t->id);
    free(t->nodes);
}

/* Fills t with the rules of germ g up to level L and numbers their
 * distinct nodes in ascending order. */
static mq_errcode build_rules(mq_germ g, int L, rule_table *t, mq_error *err)
{
    int total = rule_offset(L + 1);
    t->x = malloc(sizeof(double) * (size_t)total);
    t->w = malloc(sizeof(double) * (size_t)total);
    t->id = malloc(sizeof(int) * (size_t)total);
    t->nodes = malloc(sizeof(double) * (size_t)total);
    indexed_node *order = malloc(sizeof *order * (size_t)total);
    if (!t->x || !t->w || !t->id || !t->nodes || !order) {
        free(order);
        return mq_error_set(err, MQ_ERR_NOMEM, "level: out of memory for the Gauss rules");
    }
    for (int l = 1; l <= L; l++)
        if (mq_gauss_rule(g, l, t->x + rule_offset(l), t->w + rule_offset(l), err) != MQ_OK) {
            free(order);
            return err ? err->code : MQ_ERR_INVALID;
        }
    for (int i = 0; i < total; i++)
        order[i] = (indexed_node){ t->x[i], i };
    qsort(order, (size_t)total, sizeof *order, compare_nodes);
    int distinct = 0;
    for (int i = 0; i < total; i++) {
        if (distinct == 0 || order[i].x - t->nodes[distinct - 1] > SAME_NODE)
            t->nodes[distinct++] = order[i].x;
        t->id[order[i].at] = distinct - 1;
    }
    free(order);
    return MQ_OK;
}

/* Points under construction: node ids (d per point) and weights. */
typedef struct {
    int d, count;
    uint16_t *ids;
    double *w;
} point_list;

/* Appends to pts the tensor product of the rules of levels level[0..d-1]
 * (dimension k from rules[k]), the last dimension varying fastest, weights
 * times coef. at is scratch for d ints. */
static void append_tensor(const rule_table *const *rules, const int *level, double coef,
                          int *at, point_list *pts)
{
    int d = pts->d;
    for (int k = 0; k < d; k++)
        at[k] = 0;
    for (;;) {
        uint16_t *row = pts->ids + (size_t)pts->count * d;
        double w = coef;
        for (int k = 0; k < d; k++) {
            int j = rule_offset(level[k]) + at[k];
            row[k] = (uint16_t)rules[k]->id[j];
            w *= rules[k]->w[j];
        }
        pts->w[pts->count++] = w;
        int k = d - 1;
        while (k >= 0 && ++at[k] == level[k])
            at[k--] = 0;
        if (k < 0)
            return;
    }
}

/* A point of a list for sorting: its ids and weight. */
typedef struct {
    const uint16_t *ids;
    int d;
    double w;
} point_ref;

/* qsort order of points: lexicographic by node ids. */
static int compare_points(const void *pa, const void *pb)
{
    const point_ref *a = pa, *b = pb;
    for (int k = 0; k < a->d; k++)
        if (a->ids[k] != b->ids[k])
            return a->ids[k] < b->ids[k] ? -1 : 1;
    return 0;
}

/* Sorts pts (lexicographically by node ids, i.e. by coordinates) and
 * replaces each group of equal points by one carrying their summed weight. */
static mq_errcode merge_points(point_list *pts, mq_error *err)
{
    int d = pts->d, n = pts->count;
    point_ref *refs = malloc(sizeof *refs * (size_t)n);
    uint16_t *ids = malloc(sizeof(uint16_t) * (size_t)n * (size_t)d);
    if (!refs || !ids) {
        free(refs);
        free(ids);
        return mq_error_set(err, MQ_ERR_NOMEM, "level: out of memory merging %d points", n);
    }
    for (int i = 0; i < n; i++)
        refs[i] = (point_ref){ pts->ids + (size_t)i * d, d, pts->w[i] };
    qsort(refs, (size_t)n, sizeof *refs, compare_points);
    int merged = 0;
    for (int i = 0; i < n; i++) {
        if (merged > 0 && compare_points(&refs[i], &refs[i - 1]) == 0) {
            pts->w[merged - 1] += refs[i].w;
            continue;
        }
        memcpy(ids + (size_t)merged * d, refs[i].ids, sizeof(uint16_t) * (size_t)d);
        pts->w[merged++] = refs[i].w;
    }
    free(refs);
    free(pts->ids);
    pts->ids = ids;
    pts->count = merged;
    return MQ_OK;
}

/* Binomial coefficient C(n, k) as a double (exact while it fits). */
static double binomial(int n, int k)
{
    double c = 1;
    for (int i = 1; i <= k; i++)
        c = c * (n - k + i) / i;
    return c;
}

/* Number of points (before merging) of the Smolyak combination of level L
 * in d dimensions: the sum over its multi-indices l of prod_k l_k, counted
 * by the excess t = |l| - d, one dimension at a time. Stops once the count
 * of excess L - 1 (which only grows with more dimensions) is above limit.
 * ways: scratch for L doubles. */
static double smolyak_raw_points(int L, int d, double limit, double *ways)
{
    for (int t = 0; t < L; t++)
        ways[t] = t == 0;
    for (int k = 0; k < d && ways[L - 1] <= limit; k++)
        for (int t = L - 1; t >= 0; t--) {
            double sum = 0;
            for (int e = 0; e <= t; e++)
                sum += (e + 1) * ways[t - e];
            ways[t] = sum;
        }
    double total = 0;
    for (int t = L > d ? L - d : 0; t < L; t++)
        total += ways[t];
    return total;
}

/* The Smolyak combination technique of level L (q = L + d - 1):
 *   A = sum over l >= 1, max(d, L) <= |l| <= q, of
 *       (-1)^(q - |l|) C(d - 1, q - |l|) (rule_{l_1} x ... x rule_{l_d}),
 * rule_l the l-point Gauss rule. It integrates exactly every polynomial of
 * total degree <= 2L - 1: such a monomial x^a lies in the exact space of a
 * term with l_k >= (a_k + 1) / 2 and |l| = q. Appends every term's points;
 * level is scratch for d ints, at for d more. */
static void append_smolyak(const rule_table *const *rules, int L, int *level, int *at,
                           point_list *pts)
{
    int d = pts->d, q = L + d - 1, lo = d > L ? d : L, sum = d;
    for (int k = 0; k < d; k++)
        level[k] = 1;
    for (;;) {
        if (sum >= lo) {
            double coef = binomial(d - 1, q - sum);
            append_tensor(rules, level, (q - sum) % 2 ? -coef : coef, at, pts);
        }
        int k = d - 1;
        for (; k >= 0; k--) {
            if (sum < q) {
                level[k]++;
                sum++;
                break;
            }
            sum -= level[k] - 1;
            level[k] = 1;
        }
        if (k < 0)
            return;
    }
}

/* Builds the tensor or Smolyak grid of level L into out; raw is its point
 * count before merging. */
static mq_errcode build_grid(mq_design_kind kind, const mq_germ *germs, int d, int L,
                             int raw, mq_design *out, mq_error *err)
{
    rule_table *tables = calloc((size_t)d, sizeof *tables); /* one per distinct germ */
    const rule_table **rules = malloc(sizeof *rules * (size_t)d);
    int *scratch = malloc(sizeof(int) * 2 * (size_t)d);
    point_list pts = { d, 0, malloc(sizeof(uint16_t) * (size_t)raw * (size_t)d),
                       malloc(sizeof(double) * (size_t)raw) };
    mq_errcode rc = MQ_OK;
    if (!tables || !rules || !scratch || !pts.ids || !pts.w)
        rc = mq_error_set(err, MQ_ERR_NOMEM, "level: out of memory for %d points", raw);
    for (int k = 0; k < d && rc == MQ_OK; k++) {
        int same = 0;
        while (same < k && germs[same] != germs[k])
            same++;
        rules[k] = &tables[same];
        if (same == k)
            rc = build_rules(germs[k], L, &tables[k], err);
    }
    if (rc == MQ_OK) {
        if (kind == MQ_DESIGN_TENSOR) {
            for (int k = 0; k < d; k++)
                scratch[k] = L;
            append_tensor(rules, scratch, 1, scratch + d, &pts);
        } else {
            append_smolyak(rules, L, scratch, scratch + d, &pts);
            rc = merge_points(&pts, err);
        }
    }
    if (rc == MQ_OK)
        rc = design_alloc(out, pts.count, d, 1, 0, err);
    if (rc == MQ_OK) {
        for (int i = 0; i < pts.count; i++) {
            for (int k = 0; k < d; k++)
                out->xi[(size_t)i * d + k] = rules[k]->nodes[pts.ids[(size_t)i * d + k]];
            out->w[i] = pts.w[i];
        }
    }
    for (int k = 0; tables && k < d; k++)
        free_rules(&tables[k]);
    free(tables);
    free(rules);
    free(scratch);
    free(pts.ids);
    free(pts.w);
    return rc;
}

mq_errcode mq_design_quadrature(mq_design_kind kind, const mq_germ *germs, int d, int level,
                                mq_design *out, mq_error *err)
{
    if (!out)
        return mq_error_set(err, MQ_ERR_INVALID, "design: expected a design to fill, got none");
    memset(out, 0, sizeof *out);
    if (design_is_sampling(kind))
        return mq_error_set(err, MQ_ERR_INVALID,
                            "design: '%s' is a sampling design; give samples, not a level",
                            mq_design_name(kind));
    if (!mq_design_is_quadrature(kind))
        return mq_error_set(err, MQ_ERR_INVALID,
                            "design: expected 'tensor' or 'smolyak', got kind %d", (int)kind);
    if (design_check_germs(germs, d, 1, err) != MQ_OK)
        return MQ_ERR_INVALID;
    if (level < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "level: expected at least 1, got %d", level);
    if (level > MAX_GAUSS_POINTS)
        return mq_error_set(err, MQ_ERR_INVALID, "level: expected at most %d, got %d",
                            MAX_GAUSS_POINTS, level);
    double raw;
    if (kind == MQ_DESIGN_TENSOR) {
        raw = pow(level, d);
    } else {
        double *ways = malloc(sizeof(double) * (size_t)level);
        if (!ways)
            return mq_error_set(err, MQ_ERR_NOMEM, "level: out of memory for level %d", level);
        raw = smolyak_raw_points(level, d, MAX_QUADRATURE_POINTS, ways);
        free(ways);
    }
    if (raw > MAX_QUADRATURE_POINTS) {
        char count[32];
        snprintf(count, sizeof count, raw < 1e15 ? "%.0f" : "%.3g", raw);
        return mq_error_set(err, MQ_ERR_INVALID,
                            "level: a %s grid of level %d in %d dimensions has %s points%s, "
                            "more than 10^7",
                            mq_design_name(kind), level, d, count,
                            kind == MQ_DESIGN_SMOLYAK ? " (before merging)" : "");
    }
    return build_grid(kind, germs, d, level, (int)raw, out, err);
}
