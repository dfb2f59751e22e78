/* Whole files the library writes: the one atomic writer (atomic_write.c),
 * with its errno worded into a status and a message. */
#include <errno.h>
#include <string.h>

#include "atomic_write.h"
#include "internal.h"

int vivp_write_file(char *err, const char *path, int (*writer)(FILE *, const void *),
                    const void *ctx)
{
    if (vivp_atomic_write(path, writer, ctx) != 0)
        return vivp_fail(err, errno == ENOMEM ? VIV_ENOMEM : VIV_EIO, "cannot write %s: %s", path,
                         strerror(errno));
    return VIV_OK;
}
