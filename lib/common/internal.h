/* Internal helpers shared by every module (never installed). */
#ifndef VIV_INTERNAL_H
#define VIV_INTERNAL_H

#include <math.h>
#include <stddef.h>

#include "viv/common.h"

#define VIV_PI 3.14159265358979323846

/* Room for one error message per handle. */
#define VIV_ERRMSG_SIZE 256

/* Format a message into buf (size VIV_ERRMSG_SIZE) and return code, so
 * that `return vivp_fail(h->err, VIV_EINVAL, "rtol = %g ...", rtol);` reads
 * as one statement. */
int vivp_fail(char *buf, int code, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* 1 when x is neither NaN nor infinite. */
static inline int vivp_finite(double x) { return isfinite(x); }

/* 1 when all n values are finite. */
int vivp_all_finite(const double *x, size_t n);

#endif
