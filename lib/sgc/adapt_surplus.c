/* Hierarchical surpluses of the local linear rule and the surplus-
 * adaptive refinement of Ma & Zabaras (J. Comput. Phys. 228, 2009,
 * section 4): a point whose surplus exceeds the tolerance gets its
 * children in every input.  Missing hierarchical ancestors of a new
 * point are added with it, so every point's ancestors are in the grid:
 * then a surplus, f(x_p) minus the interpolant of the points of lower
 * total level at x_p, never changes when later points arrive. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sgc_impl.h"

int viv_sgc_grid_adapt_surplus(viv_sgc *s, double tol, int max_level)
{
    if (!s)
        return vivp_fail_null(NULL, __func__, "s");
    if (!vivp_finite(tol) || !(tol > 0))
        return vivp_fail(s->err, VIV_EINVAL, "tol = %g is invalid: need finite > 0", tol);
    if (max_level < 1 || max_level > VIV_SGC_MAX_LEVEL_LOCAL)
        return vivp_fail(s->err, VIV_EINVAL, "max_level = %d is invalid: need 1 ... %d", max_level,
                        VIV_SGC_MAX_LEVEL_LOCAL);
    size_t n = 2 * (size_t)s->dim + 1;
    if (n > s->budget)
        return vivp_fail(s->err, VIV_EBUDGET,
                        "the level-1 start grid needs %zu points, over the budget of %zu", n,
                        s->budget);
    vivp_sgc_clear(s);
    s->rule = VIV_SGC_RULE_LOCAL_LINEAR;
    s->mode = SGC_ADAPT_SURPLUS;
    s->tol = tol;
    s->max_level = max_level;
    uint32_t idx[VIV_SGC_MAX_DIM] = {0};
    int rc = vivp_sgc_add_point(s, idx);
    for (int i = 0; rc == 0 && i < s->dim; i++)
        for (uint32_t j = 1; rc == 0 && j <= 2; j++) {
            idx[i] = j;
            rc = vivp_sgc_add_point(s, idx);
            idx[i] = 0;
        }
    if (rc) {
        vivp_sgc_clear(s);
        return rc;
    }
    s->status = VIV_SGC_NEEDS_VALUES;
    return VIV_OK;
}

/* ------------------------------------------------------------ surpluses */

typedef struct {
    viv_sgc *s;
    size_t p;
    double x[VIV_SGC_MAX_DIM];
} surplus_ctx;

static void subtract_ancestor(size_t q, void *ctx)
{
    surplus_ctx *c = ctx;
    viv_sgc *s = c->s;
    double phi = 1;
    for (int i = 0; i < s->dim && phi != 0; i++)
        phi *= vivp_sgc_ll_basis(s->pidx[q * s->dim + i], c->x[i]);
    for (int o = 0; phi != 0 && o < s->nout; o++)
        s->coef[c->p * s->nout + o] -= phi * s->coef[q * s->nout + o];
}

int vivp_sgc_local_surpluses(viv_sgc *s, size_t first)
{
    size_t *order;
    if (vivp_sgc_ll_level_order(s, first, &order))
        return vivp_fail(s->err, VIV_ENOMEM, "out of memory for the surpluses");
    surplus_ctx c = {s, 0, {0}};
    for (size_t k = 0; k < s->np - first; k++) {
        c.p = order[k];
        memcpy(s->coef + c.p * s->nout, s->val + c.p * s->nout, (size_t)s->nout * sizeof *s->coef);
        vivp_sgc_ll_point_x(s, c.p, c.x);
        vivp_sgc_ll_each_ancestor(s, c.p, subtract_ancestor, &c);
    }
    free(order);
    return VIV_OK;
}

/* ------------------------------------------------------------ refinement */

/* Largest surplus of point p relative to each output's scale. */
static double priority(const viv_sgc *s, size_t p)
{
    double g = 0;
    for (int o = 0; o < s->nout; o++)
        if (s->scale[o] > 0)
            g = fmax(g, fabs(s->coef[p * s->nout + o]) / s->scale[o]);
    return g;
}

typedef struct {
    size_t p;
    double g;
} candidate;

static int by_priority(const void *a, const void *b)
{
    const candidate *x = a, *y = b;
    if (x->g != y->g)
        return x->g < y->g ? 1 : -1;
    return x->p < y->p ? -1 : x->p > y->p;
}

/* New points to add for one child: the child and its missing ancestors,
 * collected into group (room for `cap` tuples). */
typedef struct {
    uint32_t *idx; /* n * dim */
    size_t n, cap;
} group;

static int in_group(const group *g, const uint32_t *t, int d)
{
    for (size_t k = 0; k < g->n; k++)
        if (memcmp(g->idx + k * d, t, (size_t)d * sizeof *t) == 0)
            return 1;
    return 0;
}

/* Add t (if new) and, recursively, its parent in each input. */
static int collect(const viv_sgc *s, group *g, const uint32_t *t)
{
    int d = s->dim;
    if (vivp_sgc_hash_find(&s->phash, s->pidx, d, t) != SGC_NONE || in_group(g, t, d))
        return VIV_OK;
    if (g->n == g->cap) {
        size_t cap = g->cap ? 2 * g->cap : 16;
        uint32_t *p = vivp_realloc(g->idx, cap * d * sizeof *p);
        if (!p)
            return VIV_ENOMEM;
        g->idx = p;
        g->cap = cap;
    }
    memcpy(g->idx + g->n++ * d, t, (size_t)d * sizeof *t);
    uint32_t up[VIV_SGC_MAX_DIM];
    for (int i = 0; i < d; i++) {
        if (t[i] == 0)
            continue;
        memcpy(up, t, (size_t)d * sizeof *t);
        up[i] = vivp_sgc_ll_parent(t[i]);
        int rc = collect(s, g, up);
        if (rc)
            return rc;
    }
    return VIV_OK;
}

/* Add the children of point p that fit under the maximum level and the
 * budget; the number of points added or a negative error. */
static int refine_point(viv_sgc *s, size_t p, group *g)
{
    int d = s->dim, added = 0;
    uint32_t t[VIV_SGC_MAX_DIM], child[2];
    for (int i = 0; i < d; i++) {
        int nc = vivp_sgc_ll_children(s->pidx[p * d + i], child);
        for (int c = 0; c < nc; c++) {
            if (vivp_sgc_level_of(child[c]) > s->max_level) {
                s->hit_max_level = 1;
                continue;
            }
            memcpy(t, s->pidx + p * d, (size_t)d * sizeof *t);
            t[i] = child[c];
            g->n = 0;
            if (collect(s, g, t))
                return vivp_fail(s->err, VIV_ENOMEM, "out of memory while refining");
            if (g->n > s->budget - s->np) {
                s->hit_budget = 1;
                continue;
            }
            /* ancestors before descendants: the group was built child first */
            for (size_t k = g->n; k-- > 0;) {
                int rc = vivp_sgc_add_point(s, g->idx + k * d);
                if (rc)
                    return rc;
                added++;
            }
        }
    }
    return added;
}

static int step(viv_sgc *s)
{
    if (s->hit_budget) { /* the last batch was cut by the budget */
        s->status = VIV_SGC_BUDGET;
        return VIV_OK;
    }
    size_t first = s->batch_first, n = s->np - first, nflag = 0;
    candidate *c = vivp_malloc((n ? n : 1) * sizeof *c);
    if (!c)
        return vivp_fail(s->err, VIV_ENOMEM, "out of memory while refining");
    for (size_t p = first; p < s->np; p++) {
        double g = priority(s, p);
        if (g > s->tol)
            c[nflag++] = (candidate){p, g};
    }
    qsort(c, nflag, sizeof *c, by_priority);
    group g = {NULL, 0, 0};
    int added = 0;
    for (size_t k = 0; k < nflag; k++) {
        int rc = refine_point(s, c[k].p, &g);
        if (rc < 0) {
            added = rc;
            break;
        }
        added += rc;
    }
    free(g.idx);
    free(c);
    if (added < 0)
        return added;
    if (added > 0)
        s->status = VIV_SGC_NEEDS_VALUES;
    else
        s->status = s->hit_budget      ? VIV_SGC_BUDGET
                    : s->hit_max_level ? VIV_SGC_MAX_LEVEL
                                       : VIV_SGC_CONVERGED;
    return VIV_OK;
}

int vivp_sgc_adapt_surplus_step(viv_sgc *s)
{
    int rc = step(s);
    if (rc == 0 && s->status != VIV_SGC_NEEDS_VALUES)
        vivp_sgc_log_stop(s);
    return rc;
}
