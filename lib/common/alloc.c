/* The library's allocator: every allocation in lib/ goes through here, so
 * that the allocation-failure tests can make the N-th one fail and check
 * that each public call then returns VIV_ENOMEM, leaks nothing and leaves
 * its handle unchanged. */
#include <stdlib.h>

#include "internal.h"

/* The injection state: off (0) in every host; only the tests set it, by
 * linking libviv.a and calling vivp_alloc_fail_at().  Atomic, because
 * OpenMP workers allocate too. */
static long fail_at;
static long count;

static int injected_failure(void)
{
    if (__atomic_load_n(&fail_at, __ATOMIC_RELAXED) == 0)
        return 0;
    long k = __atomic_add_fetch(&count, 1, __ATOMIC_RELAXED);
    return k >= __atomic_load_n(&fail_at, __ATOMIC_RELAXED);
}

void *vivp_malloc(size_t size) { return injected_failure() ? NULL : malloc(size); }

void *vivp_calloc(size_t n, size_t size) { return injected_failure() ? NULL : calloc(n, size); }

void *vivp_realloc(void *p, size_t size) { return injected_failure() ? NULL : realloc(p, size); }

long vivp_alloc_fail_at(long n)
{
    long before = __atomic_exchange_n(&count, 0, __ATOMIC_RELAXED);
    __atomic_store_n(&fail_at, n > 0 ? n : 0, __ATOMIC_RELAXED);
    return before;
}
