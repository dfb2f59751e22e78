/* Dimension-adaptive Smolyak (Gerstner & Griebel, Computing 71, 2003):
 * the level set is split into old indices and active ones (the frontier);
 * the active index with the largest hierarchical contribution becomes old
 * and its admissible forward neighbours (all of whose backward neighbours
 * are old) become active, until the sum of the active contributions, the
 * error estimate, meets the tolerance. */
#include <math.h>
#include <string.h>

#include "sgc_impl.h"

int viv_sgc_grid_adapt_dimension(viv_sgc *s, double tol, int max_level)
{
    if (!s)
        return vivp_fail_null(NULL, __func__, "s");
    if (!vivp_finite(tol) || !(tol > 0))
        return vivp_fail(s->err, VIV_EINVAL, "tol = %g is invalid: need finite > 0", tol);
    if (max_level < 1 || max_level > VIV_SGC_MAX_LEVEL_CC)
        return vivp_fail(s->err, VIV_EINVAL, "max_level = %d is invalid: need 1 ... %d", max_level,
                        VIV_SGC_MAX_LEVEL_CC);
    vivp_sgc_clear(s);
    s->rule = VIV_SGC_RULE_CLENSHAW_CURTIS;
    s->mode = SGC_ADAPT_DIMENSION;
    s->tol = tol;
    s->max_level = max_level;
    uint32_t zero[VIV_SGC_MAX_DIM] = {0};
    int rc = vivp_sgc_add_block(s, zero, 1);
    if (rc) {
        vivp_sgc_clear(s);
        return rc;
    }
    s->status = VIV_SGC_NEEDS_VALUES;
    return VIV_OK;
}

/* Contribution of block b relative to each output's scale, the largest. */
static double priority(const viv_sgc *s, size_t b)
{
    double g = 0;
    for (int o = 0; o < s->nout; o++)
        if (s->scale[o] > 0)
            g = fmax(g, s->bind[b * s->nout + o] / s->scale[o]);
    return g;
}

static int converged(const viv_sgc *s)
{
    for (int o = 0; o < s->nout; o++) {
        double eta = 0;
        for (size_t b = 0; b < s->nb; b++)
            if (s->bactive[b])
                eta += s->bind[b * s->nout + o];
        if (eta > s->tol * s->scale[o])
            return 0;
    }
    return 1;
}

/* Forward neighbour lev + e_k is admissible when each of its backward
 * neighbours exists and is old. */
static int admissible(const viv_sgc *s, uint32_t *lev)
{
    for (int i = 0; i < s->dim; i++) {
        if (lev[i] == 0)
            continue;
        lev[i]--;
        size_t b = vivp_sgc_find_block(s, lev);
        lev[i]++;
        if (b == SGC_NONE || s->bactive[b])
            return 0;
    }
    return 1;
}

/* Make block b old and activate its admissible forward neighbours; the
 * number of blocks added, or a negative error. */
static int expand(viv_sgc *s, size_t b)
{
    int d = s->dim, added = 0;
    uint32_t lev[VIV_SGC_MAX_DIM];
    s->bactive[b] = 0;
    for (int k = 0; k < d; k++) {
        memcpy(lev, s->blev + b * d, (size_t)d * sizeof *lev);
        if ((int)++lev[k] > s->max_level) {
            s->hit_max_level = 1;
            continue;
        }
        if (vivp_sgc_find_block(s, lev) != SGC_NONE || !admissible(s, lev))
            continue;
        size_t n = vivp_sgc_block_size(d, lev);
        if (n > s->budget - s->np) {
            s->hit_budget = 1;
            continue;
        }
        int rc = vivp_sgc_add_block(s, lev, 1);
        if (rc)
            return rc;
        added++;
    }
    return added;
}

static int step(viv_sgc *s)
{
    for (;;) {
        /* The budget first: an index whose refinement it refused has left
         * the active set without being resolved, so the active set's error
         * (which may then even be empty) says nothing of the tolerance. */
        if (s->hit_budget) {
            s->status = VIV_SGC_BUDGET;
            return VIV_OK;
        }
        /* not before the root has been expanded: f(0) alone says nothing */
        if (s->nb > 1 && converged(s)) {
            s->status = VIV_SGC_CONVERGED;
            return VIV_OK;
        }
        size_t best = SGC_NONE;
        double gbest = -1;
        for (size_t b = 0; b < s->nb; b++)
            if (s->bactive[b] && priority(s, b) > gbest) {
                gbest = priority(s, b);
                best = b;
            }
        if (best == SGC_NONE) { /* nothing left to refine below the maximum level */
            s->status = s->hit_max_level ? VIV_SGC_MAX_LEVEL : VIV_SGC_CONVERGED;
            return VIV_OK;
        }
        int added = expand(s, best);
        if (added < 0)
            return added;
        if (added > 0) {
            s->status = VIV_SGC_NEEDS_VALUES;
            return VIV_OK;
        }
    }
}

int vivp_sgc_adapt_dimension_step(viv_sgc *s)
{
    int rc = step(s);
    if (rc == 0 && s->status != VIV_SGC_NEEDS_VALUES)
        vivp_sgc_log_stop(s);
    return rc;
}
