/* The log callback helper every handle uses. */
#include <stdarg.h>
#include <stdio.h>

#include "internal.h"

/* Longest logged message; a longer one is cut. */
#define LOG_SIZE 512

void vivp_log(const vivp_logger *log, int level, const char *fmt, ...)
{
    if (!log || !log->fn) /* silent by default: not even formatted */
        return;
    char msg[LOG_SIZE];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    log->fn(level, msg, log->user);
}
