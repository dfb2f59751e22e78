/* Status codes, error messages and version. */
#include <stdarg.h>
#include <stdio.h>

#include "internal.h"

static const char *const status_names[] = {
    "success",
    "invalid argument",
    "out of memory",
    "step size below minimum",
    "maximum number of steps reached",
    "non-finite value",
    "callback failed",
    "input/output error",
    "malformed input",
    "budget exceeded",
    "invalid call in this state",
    "not implemented in this build",
};

const char *viv_strerror(int code)
{
    int n = (int)(sizeof status_names / sizeof status_names[0]);
    if (code > 0 || code <= -n) /* not -code >= n: -INT_MIN overflows */
        return "unknown error";
    return status_names[-code];
}

#define VIV_STR2(x) #x
#define VIV_STR(x) VIV_STR2(x)

const char *viv_version_string(void)
{
    return VIV_STR(VIV_VERSION_MAJOR) "." VIV_STR(VIV_VERSION_MINOR) "." VIV_STR(
        VIV_VERSION_PATCH);
}

int viv_version_number(void) { return VIV_VERSION_NUMBER; }

int vivp_fail(char *buf, int code, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, VIV_ERRMSG_SIZE, fmt, ap);
    va_end(ap);
    return code;
}

int vivp_all_finite(const double *x, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!vivp_finite(x[i]))
            return 0;
    return 1;
}
