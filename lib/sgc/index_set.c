/* Level sets of Smolyak grids (sum a_i l_i <= L), their point counts, and
 * the hash sets that find a point or a block from its tuple. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sgc_impl.h"

/* ------------------------------------------------------------ tuples */

int vivp_sgc_next_tuple(int dim, uint32_t *c, const uint32_t *radix)
{
    for (int i = dim - 1; i >= 0; i--) {
        if (++c[i] < radix[i])
            return 1;
        c[i] = 0;
    }
    return 0;
}

static size_t mul_sat(size_t a, size_t b)
{
    return (a != 0 && b > SIZE_MAX / a) ? SIZE_MAX : a * b;
}

static size_t add_sat(size_t a, size_t b) { return a > SIZE_MAX - b ? SIZE_MAX : a + b; }

size_t vivp_sgc_block_size(int dim, const uint32_t *lev)
{
    size_t n = 1;
    for (int i = 0; i < dim; i++)
        n = mul_sat(n, vivp_sgc_level_new((int)lev[i]));
    return n;
}

/* ------------------------------------------------------------ level sets */

/* Weighted levels are compared with a small slack so that, e.g., weights
 * 1.1 and level 3.3 behave as the decimal numbers say. */
static double weight(const double *a, int i) { return a ? a[i] : 1.0; }
#define SLACK 1e-9

/* Points of the levels of inputs i ... dim-1 with weighted sum <= left,
 * saturating at cap (a count >= cap is returned as cap). */
static size_t count_from(int dim, int i, double left, const double *a, size_t cap)
{
    if (i == dim)
        return 1;
    size_t n = 0;
    for (int l = 0; l * weight(a, i) <= left + SLACK && n < cap; l++)
        n = add_sat(n, mul_sat(vivp_sgc_level_new(l),
                               count_from(dim, i + 1, left - l * weight(a, i), a, cap)));
    return n < cap ? n : cap;
}

static int integral(int dim, const double *a)
{
    for (int i = 0; a && i < dim; i++)
        if (a[i] != floor(a[i]))
            return 0;
    return 1;
}

/* Integer weights: dynamic programming over (input, levels left), exact
 * and fast in any dimension (not capped).  Others: the capped recursion. */
size_t vivp_sgc_count_levels(int dim, int level, const double *weights, size_t cap)
{
    if (!integral(dim, weights))
        return count_from(dim, 0, level, weights, cap);
    size_t row[SGC_MAX_TOTAL_LEVEL + 1], next[SGC_MAX_TOTAL_LEVEL + 1];
    for (int r = 0; r <= level; r++)
        row[r] = 1; /* no inputs left: the empty tuple */
    for (int i = dim - 1; i >= 0; i--) {
        int a = (int)weight(weights, i);
        for (int r = 0; r <= level; r++) {
            size_t n = 0;
            for (int l = 0; l * a <= r; l++)
                n = add_sat(n, mul_sat(vivp_sgc_level_new(l), row[r - l * a]));
            next[r] = n;
        }
        memcpy(row, next, ((size_t)level + 1) * sizeof *row);
    }
    return row[level];
}

typedef struct {
    int dim;
    const double *a;
    uint32_t lev[VIV_SGC_MAX_DIM];
    int (*fn)(const uint32_t *, void *);
    void *ctx;
} walk;

static int walk_from(walk *w, int i, double left)
{
    if (i == w->dim)
        return w->fn(w->lev, w->ctx);
    for (int l = 0; l * weight(w->a, i) <= left + SLACK; l++) {
        w->lev[i] = (uint32_t)l;
        int rc = walk_from(w, i + 1, left - l * weight(w->a, i));
        if (rc)
            return rc;
    }
    return 0;
}

int vivp_sgc_each_level(int dim, int level, const double *weights,
                   int (*fn)(const uint32_t *lev, void *ctx), void *ctx)
{
    walk w = {dim, weights, {0}, fn, ctx};
    return walk_from(&w, 0, level);
}

/* ------------------------------------------------------------ hash sets */

static size_t hash_tuple(const uint32_t *key, int dim)
{
    uint64_t h = 1469598103934665603ull; /* FNV-1a over the words */
    for (int i = 0; i < dim; i++) {
        h ^= key[i];
        h *= 1099511628211ull;
    }
    return (size_t)(h ^ (h >> 29));
}

void vivp_sgc_hash_free(sgc_hash *h)
{
    free(h->slot);
    memset(h, 0, sizeof *h);
}

size_t vivp_sgc_hash_find(const sgc_hash *h, const uint32_t *keys, int dim, const uint32_t *key)
{
    if (h->cap == 0)
        return SGC_NONE;
    size_t mask = h->cap - 1;
    for (size_t k = hash_tuple(key, dim) & mask;; k = (k + 1) & mask) {
        size_t id = h->slot[k];
        if (id == 0)
            return SGC_NONE;
        if (memcmp(keys + (id - 1) * dim, key, (size_t)dim * sizeof *key) == 0)
            return id - 1;
    }
}

static void place(size_t *slot, size_t cap, const uint32_t *keys, int dim, size_t id)
{
    size_t k = hash_tuple(keys + id * dim, dim) & (cap - 1);
    while (slot[k])
        k = (k + 1) & (cap - 1);
    slot[k] = id + 1;
}

int vivp_sgc_hash_insert(sgc_hash *h, const uint32_t *keys, int dim, size_t id)
{
    if (2 * (h->len + 1) > h->cap) { /* keep the load at most 1/2 */
        size_t cap = h->cap ? 2 * h->cap : 64;
        size_t *slot = vivp_calloc(cap, sizeof *slot);
        if (!slot)
            return VIV_ENOMEM;
        for (size_t k = 0; k < h->cap; k++)
            if (h->slot[k])
                place(slot, cap, keys, dim, h->slot[k] - 1);
        free(h->slot);
        h->slot = slot;
        h->cap = cap;
    }
    place(h->slot, h->cap, keys, dim, id);
    h->len++;
    return VIV_OK;
}
