/* Shared by the cmocka tests: includes in cmocka's order and the test tier. */
#ifndef VIV_TESTUTIL_H
#define VIV_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

/* The test tiers (docs/conventions.md, "Test tiers"), from VIV_TEST_TIER:
 *   fast   (sanitizer and valgrind runs) skips the heavy, model-in-the-loop cases;
 *   unset  (make check) runs them;
 *   slow   (make check-slow) runs them and the slow-only cases, such as full-size
 *          versions of a heavy case whose make check version is cut down. */
static inline int viv_test_tier_is(const char *name)
{
    const char *tier = getenv("VIV_TEST_TIER");
    return tier && strcmp(tier, name) == 0;
}

static inline int viv_test_fast(void)
{
    return viv_test_tier_is("fast");
}

static inline int viv_test_slow(void)
{
    return viv_test_tier_is("slow");
}

/* Put at the top of a heavy test. */
#define VIV_SKIP_IN_FAST_TIER()                                                                    \
    do {                                                                                           \
        if (viv_test_fast())                                                                       \
            skip();                                                                                \
    } while (0)

/* Put at the top of a test that only make check-slow runs. */
#define VIV_ONLY_IN_SLOW_TIER()                                                                    \
    do {                                                                                           \
        if (!viv_test_slow())                                                                      \
            skip();                                                                                \
    } while (0)

/* |a - b| <= rel * |b| (b the reference). */
#define assert_rel(a, b, rel)                                                                      \
    do {                                                                                           \
        double a_ = (a), b_ = (b);                                                                 \
        if (!(fabs(a_ - b_) <= (rel) * fabs(b_)))                                                  \
            fail_msg("%s = %.17g, expected %.17g within %g relative", #a, a_, b_, (double)(rel));  \
    } while (0)

/* A log callback (viv_log_fn) that records what it receives. */
typedef struct {
    int calls;
    int level;      /* of the last message */
    char last[512]; /* the last message */
    char all[4096]; /* every message, one per line (cut when full) */
} viv_test_log;

static inline void viv_test_log_fn(int level, const char *message, void *user)
{
    viv_test_log *r = user;
    size_t len = strlen(r->all);
    r->calls++;
    r->level = level;
    snprintf(r->last, sizeof r->last, "%s", message);
    snprintf(r->all + len, sizeof r->all - len, "%s\n", message);
}

#endif
