/* Shared by the benchmarks: a monotonic clock, the thread's CPU clock,
 * best-of-k timing, and plain-text tables. */
#ifndef VIV_BENCHUTIL_H
#define VIV_BENCHUTIL_H

#include <stdio.h>
#include <string.h>
#include <time.h>

/* Seconds on the monotonic clock (only differences mean anything). */
static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU seconds used by the calling thread.  On a machine shared with
 * other jobs this leaves out the time the thread waited for a core, which
 * the wall clock does not; for single-threaded work it is the work's
 * time. */
static inline double bench_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The fastest of k single-threaded runs of run(arg), in CPU seconds
 * (bench_cpu): the least disturbed by the rest of the machine. */
static inline double bench_best(int k, void (*run)(void *), void *arg)
{
    double best = 1e300;
    for (int i = 0; i < k; i++) {
        double t0 = bench_cpu();
        run(arg);
        double dt = bench_cpu() - t0;
        if (dt < best)
            best = dt;
    }
    return best;
}

/* A table column: its title and width (negative: left-aligned). */
typedef struct {
    const char *title;
    int width;
} bench_col;

static inline void bench_rule(const bench_col *cols, int n)
{
    for (int c = 0; c < n; c++) {
        int w = cols[c].width < 0 ? -cols[c].width : cols[c].width;
        for (int i = 0; i < w + (c ? 2 : 0); i++)
            putchar('-');
    }
    putchar('\n');
}

/* One row of cells, each in its column's width, two spaces apart. */
static inline void bench_row(const bench_col *cols, int n, const char *const *cells)
{
    for (int c = 0; c < n; c++)
        printf("%s%*s", c ? "  " : "", cols[c].width, cells[c]);
    putchar('\n');
}

/* A caption, the column titles and a rule. */
static inline void bench_header(const char *caption, const bench_col *cols, int n)
{
    const char *titles[32];
    for (int c = 0; c < n && c < 32; c++)
        titles[c] = cols[c].title;
    printf("\n%s\n", caption);
    bench_row(cols, n < 32 ? n : 32, titles);
    bench_rule(cols, n);
}

#endif
