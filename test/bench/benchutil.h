/* Shared by the benchmarks: a monotonic clock.  (Minimal version; the
 * bench branch's fuller one replaces it on merge.) */
#ifndef VIV_BENCHUTIL_H
#define VIV_BENCHUTIL_H

#include <time.h>

/* Seconds on a monotonic clock. */
static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
