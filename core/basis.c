/*
 * basis.c - orthonormal polynomial bases of the germs: the 1-D families by
 * their three-term recurrences, and the multi-indices of a total-degree or
 * hyperbolic truncation.
 *
 * Every family satisfies x p_n = b_{n+1} p_{n+1} + a_n p_n + b_n p_{n-1}
 * (p_0 = 1, p_{-1} = 0): a_n = 0 with b_n = sqrt(n) for Hermite (standard
 * normal measure) and b_n = n / sqrt(4 n^2 - 1) for Legendre (dx/2 on
 * [-1, 1]); a family of its own distribution has its a_n and b_n
 * (family.c).
 *
 * Within a total degree the terms are in descending lexicographic order of
 * their degree vectors, so that terms 1 .. d are x_1 .. x_d and (2,0) comes
 * before (1,1) and (0,2). The truncated index set is downward closed: every
 * term but the constant and the pure powers x_k^n is an earlier term (its
 * index without the last nonzero degree) times a pure power, so evaluating
 * the basis costs one recurrence per dimension and one product per term.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "family.h"
#include "mavuq/uq.h"

enum { MAX_ORDER = 30, MAX_TERMS = 200000 };
/* The most degrees (terms x dimensions) a basis may store. */
static const double MAX_DEGREES = 1e8;

struct mq_basis {
    int d, order, size;
    mq_germ *germs;
    int *alpha;      /* size x d: the degrees of term j at alpha + j d */
    int *power;      /* d x (order + 1): the term x_k^n at power[k (order + 1) + n], n >= 1 */
    int ncomposite;  /* terms with two or more nonzero degrees: */
    int *composite;  /* their indices, ascending, */
    int *parent;     /* and psi[composite[i]] = psi[parent[i]] psi[factor[i]] */
    int *factor;
    double *a, *rec, *inv_rec;  /* d x (order + 1): a_n, b_n and 1 / b_n of germ k's family
                                   at k (order + 1) + n */
};

/* The recurrence coefficients a_n (n >= 0) and b_n (n >= 1, within the
 * germ's degree) of germ g's orthonormal family. */
static double recurrence_a(mq_germ g, int n)
{
    const mq_family *f = mq_family_get(g);
    return f ? mq_family_a(f)[n] : 0;
}

static double recurrence(mq_germ g, int n)
{
    double m = n;
    const mq_family *f = mq_family_get(g);
    return f ? mq_family_b(f)[n] : g == MQ_GERM_UNIFORM ? m / sqrt(4 * m * m - 1) : sqrt(m);
}

double mq_poly(mq_germ g, int n, double x)
{
    if (!mq_germ_valid(g) || n < 0 || n > mq_germ_degree(g))
        return NAN;
    double prev = 0, cur = 1;
    for (int m = 0; m < n; m++) {
        double next = ((x - recurrence_a(g, m)) * cur - (m > 0 ? recurrence(g, m) * prev : 0)) /
                      recurrence(g, m + 1);
        prev = cur;
        cur = next;
    }
    return cur;
}

/* The number of vectors of `slots` degrees, each at most top, whose costs
 * (cost[a] = a^q) sum to at most budget, with at most `nonzero` of them
 * above 0: for each value from top down, choose which of the slots take
 * it. */
static double count_indices(const double *cost, int top, double slots, double budget,
                            int nonzero)
{
    if (top == 0)
        return 1;
    double total = 0, choose = 1; /* C(slots, c) */
    for (int c = 0; c <= slots && c <= nonzero && c * cost[top] <= budget; c++) {
        if (c > 0)
            choose *= (slots - c + 1) / c;
        total += choose * count_indices(cost, top - 1, slots - c, budget - c * cost[top],
                                        nonzero - c);
    }
    return total;
}

/* A walk over the degree vectors of one total degree. */
typedef struct {
    int d;
    const double *cost;  /* cost[a] = a^q */
    double limit;        /* the largest admissible sum of costs */
    int interaction;     /* the most nonzero degrees in one vector */
    int *current;        /* the d degrees being built */
    int *out;            /* where found vectors go, or NULL to count them */
    int count;
} index_walk;

/* Every admissible vector with `remaining` degrees left for dimensions
 * k .. d-1 (costing `used` so far, `nonzero` of the degrees before k above
 * 0), in descending lexicographic order. */
static void walk(index_walk *w, int k, int remaining, double used, int nonzero)
{
    if (remaining == 0 || k == w->d - 1) {
        w->current[k] = remaining;
        for (int m = k + 1; m < w->d; m++)
            w->current[m] = 0;
        if (used + w->cost[remaining] > w->limit || nonzero + (remaining > 0) > w->interaction)
            return;
        if (w->out)
            memcpy(w->out + (size_t)w->count * (size_t)w->d, w->current,
                   sizeof(int) * (size_t)w->d);
        w->count++;
        return;
    }
    for (int a = remaining; a >= 0; a--) {
        double with = used + w->cost[a];
        /* the cheapest way to place the rest is all in one dimension */
        if (with + w->cost[remaining - a] > w->limit)
            continue;
        if (nonzero + (a > 0) + (remaining - a > 0) > w->interaction)
            continue;
        w->current[k] = a;
        walk(w, k + 1, remaining - a, with, nonzero + (a > 0));
    }
}

/* Run w over every total degree 0 .. order; start[t] receives the first
 * term of degree t (start[order + 1] the count) when not NULL. */
static void walk_degrees(index_walk *w, int order, int *start)
{
    w->count = 0;
    for (int t = 0; t <= order; t++) {
        if (start)
            start[t] = w->count;
        walk(w, 0, t, 0, 0);
    }
    if (start)
        start[order + 1] = w->count;
}

/* Lexicographic comparison of two degree vectors of length d. */
static int compare_degrees(const int *a, const int *b, int d)
{
    for (int k = 0; k < d; k++)
        if (a[k] != b[k])
            return a[k] < b[k] ? -1 : 1;
    return 0;
}

/* The index of the term with degrees alpha (total degree t), by bisection
 * in its degree's block; -1 when absent. */
static int find_term(const mq_basis *b, const int *start, const int *alpha, int t)
{
    int lo = start[t], hi = start[t + 1] - 1;
    while (lo <= hi) {
        int mid = lo + (hi - lo) / 2;
        int c = compare_degrees(b->alpha + (size_t)mid * (size_t)b->d, alpha, b->d);
        if (c == 0)
            return mid;
        if (c > 0) /* descending order: alpha comes later */
            lo = mid + 1;
        else
            hi = mid - 1;
    }
    return -1;
}

/* Fill the pure-power table and each composite term's parent and factor;
 * scratch holds d ints. */
static void link_terms(mq_basis *b, const int *start, int *scratch)
{
    int d = b->d, stride = b->order + 1;
    b->ncomposite = 0;
    for (int j = 1; j < b->size; j++) {
        const int *alpha = b->alpha + (size_t)j * (size_t)d;
        int last = -1, nonzero = 0, t = 0;
        for (int k = 0; k < d; k++)
            if (alpha[k] > 0) {
                last = k;
                nonzero++;
                t += alpha[k];
            }
        if (nonzero == 1) {
            b->power[last * stride + alpha[last]] = j;
            continue;
        }
        memcpy(scratch, alpha, sizeof(int) * (size_t)d);
        scratch[last] = 0;
        int i = b->ncomposite++;
        b->composite[i] = j;
        b->parent[i] = find_term(b, start, scratch, t - alpha[last]);
        b->factor[i] = b->power[last * stride + alpha[last]]; /* lower degree: already seen */
    }
}

void mq_basis_free(mq_basis *b)
{
    if (!b)
        return;
    free(b->alpha);
    free(b->power);
    free(b->composite);
    free(b->parent);
    free(b->factor);
    free(b->a);
    free(b->rec);
    free(b->inv_rec);
    for (int k = 0; b->germs && k < b->d; k++)
        mq_family_release(b->germs[k]);
    free(b->germs);
    free(b);
}

/* Check the arguments of mq_basis_new. */
static mq_errcode check_arguments(const mq_germ *germs, int d, int order, double q, mq_error *err)
{
    if (d < 1)
        return mq_error_set(err, MQ_ERR_INVALID, "dimensions: expected at least 1, got %d", d);
    if (!germs)
        return mq_error_set(err, MQ_ERR_INVALID, "germs: expected %d germs, got NULL", d);
    for (int k = 0; k < d; k++)
        if (!mq_germ_valid(germs[k]))
            return mq_error_set(err, MQ_ERR_INVALID, "germs: expected normal (%d), uniform (%d) "
                                "or a distribution's family for germ %d, got %d",
                                MQ_GERM_NORMAL, MQ_GERM_UNIFORM, k + 1, (int)germs[k]);
    if (order < 0 || order > MAX_ORDER)
        return mq_error_set(err, MQ_ERR_INVALID,
                            "order: expected a whole number in [0, %d], got %d", MAX_ORDER, order);
    for (int k = 0; k < d; k++)
        if (order > mq_germ_degree(germs[k]))
            return mq_error_set(err, MQ_ERR_INVALID, "order: expected at most %d, the highest "
                                "degree of germ %d's polynomials (its distribution has %d "
                                "distinct values), got %d", mq_germ_degree(germs[k]), k + 1,
                                mq_germ_degree(germs[k]) + 1, order);
    if (!(q > 0 && q <= 1))
        return mq_error_set(err, MQ_ERR_INVALID, "truncation: expected q in (0, 1], got %g", q);
    return MQ_OK;
}

mq_basis *mq_basis_new(const mq_germ *germs, int d, int order, double q, mq_error *err)
{
    return mq_basis_new_limited(germs, d, order, q, 0, err);
}

mq_basis *mq_basis_new_limited(const mq_germ *germs, int d, int order, double q,
                               int interaction, mq_error *err)
{
    if (check_arguments(germs, d, order, q, err) != MQ_OK)
        return NULL;
    if (interaction < 0) {
        mq_error_set(err, MQ_ERR_INVALID, "interaction: expected at least 0 (0: no limit), got "
                     "%d", interaction);
        return NULL;
    }
    if (interaction == 0 || interaction > d)
        interaction = d;
    double cost[MAX_ORDER + 1];
    for (int a = 0; a <= order; a++)
        cost[a] = pow(a, q);
    double limit = pow(order + 1e-12, q);
    double terms = count_indices(cost, order, d, limit, interaction);
    if (terms > MAX_TERMS) {
        mq_error_set(err, MQ_ERR_INVALID,
                     "order: a basis of order %d in %d dimensions (q = %g) would have %.*g terms, "
                     "more than the %d allowed",
                     order, d, q, terms < 1e15 ? 15 : 3, terms, MAX_TERMS);
        return NULL;
    }
    if (terms * d > MAX_DEGREES) {
        mq_error_set(err, MQ_ERR_NOMEM,
                     "dimensions: a basis of %.6g terms in %d dimensions is too large to store",
                     terms, d);
        return NULL;
    }

    mq_basis *b = calloc(1, sizeof *b);
    int *scratch = malloc(sizeof(int) * (size_t)d), start[MAX_ORDER + 2];
    index_walk w = { d, cost, limit, interaction, scratch, NULL, 0 };
    if (b && scratch) {
        walk_degrees(&w, order, NULL);
        b->d = d;
        b->order = order;
        b->size = w.count;
        b->germs = malloc(sizeof(mq_germ) * (size_t)d);
        b->alpha = malloc(sizeof(int) * (size_t)w.count * (size_t)d);
        b->power = calloc((size_t)d * (size_t)(order + 1), sizeof(int));
        b->composite = malloc(sizeof(int) * (size_t)w.count);
        b->parent = malloc(sizeof(int) * (size_t)w.count);
        b->factor = malloc(sizeof(int) * (size_t)w.count);
        b->a = malloc(sizeof(double) * (size_t)d * (size_t)(order + 1));
        b->rec = malloc(sizeof(double) * (size_t)d * (size_t)(order + 1));
        b->inv_rec = malloc(sizeof(double) * (size_t)d * (size_t)(order + 1));
    }
    if (!b || !scratch || !b->germs || !b->alpha || !b->power || !b->composite ||
        !b->parent || !b->factor || !b->a || !b->rec || !b->inv_rec) {
        if (b && b->germs)
            for (int k = 0; k < d; k++)
                b->germs[k] = MQ_GERM_NORMAL; /* no references taken yet */
        mq_basis_free(b);
        free(scratch);
        mq_error_set(err, MQ_ERR_NOMEM, "basis: out of memory for %.6g terms in %d dimensions",
                     terms, d);
        return NULL;
    }
    memcpy(b->germs, germs, sizeof(mq_germ) * (size_t)d);
    w.out = b->alpha;
    walk_degrees(&w, order, start);
    link_terms(b, start, scratch);
    for (int k = 0; k < d; k++) {
        mq_family_retain(germs[k]); /* the basis keeps its families alive */
        size_t at = (size_t)k * (size_t)(order + 1);
        for (int n = 0; n <= order; n++) {
            b->a[at + n] = recurrence_a(germs[k], n);
            b->rec[at + n] = n > 0 ? recurrence(germs[k], n) : 1;
            b->inv_rec[at + n] = 1 / b->rec[at + n];
        }
    }
    free(scratch);
    return b;
}

int mq_basis_size(const mq_basis *b)
{
    return b->size;
}

int mq_basis_dim(const mq_basis *b)
{
    return b->d;
}

const int *mq_basis_term(const mq_basis *b, int j)
{
    return b->alpha + (size_t)j * (size_t)b->d;
}

void mq_basis_eval(const mq_basis *b, const double *xi, double *psi)
{
    int stride = b->order + 1;
    psi[0] = 1;
    if (b->order > 0)
        for (int k = 0; k < b->d; k++) {
            size_t row = (size_t)k * (size_t)stride;
            const double *a = b->a + row, *rec = b->rec + row, *inv = b->inv_rec + row;
            const int *at = b->power + row;
            double x = xi[k], prev = 1, cur = (x - a[0]) * inv[1];
            psi[at[1]] = cur;
            for (int n = 1; n < b->order; n++) {
                double next = ((x - a[n]) * cur - rec[n] * prev) * inv[n + 1];
                prev = cur;
                cur = next;
                psi[at[n + 1]] = cur;
            }
        }
    for (int i = 0; i < b->ncomposite; i++)
        psi[b->composite[i]] = psi[b->parent[i]] * psi[b->factor[i]];
}
