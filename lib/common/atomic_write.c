/* Replace a file atomically through a temporary beside it (atomic_write.h).
 * Includes only the system and its own header: the viv tool compiles this
 * file too. */
#include "atomic_write.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* Names tried before giving up with EEXIST. */
#define ATTEMPTS 100

/* splitmix64's finaliser: spreads every input bit over the result. */
static uint64_t mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)) * UINT64_C(0x94d049bb133111eb);
    return z ^ (z >> 31);
}

/* A name that no other process, thread or attempt is likely to pick: from
 * the pid, the clock, the address of this call's state (distinct between
 * threads) and the attempt number, without any global state. */
static uint64_t name_bits(const void *self, unsigned attempt)
{
    struct timespec ts = {0, 0};
    clock_gettime(CLOCK_REALTIME, &ts);
    uint64_t z = mix((uint64_t)getpid() ^ ((uint64_t)attempt << 32));
    z = mix(z ^ (uint64_t)ts.tv_sec ^ ((uint64_t)ts.tv_nsec << 20));
    return mix(z ^ (uint64_t)(uintptr_t)self);
}

/* Create `a->tmp` (path + ".tmp-" + 16 hex digits) exclusively: the fd, or -1. */
static int create_tmp(vivp_atomic_file *a, size_t len)
{
    static const char hex[] = "0123456789abcdef";
    for (unsigned attempt = 0; attempt < ATTEMPTS; attempt++) {
        uint64_t bits = name_bits(a, attempt);
        char *p = a->tmp + len;
        memcpy(p, ".tmp-", 5);
        for (int i = 0; i < 16; i++, bits >>= 4)
            p[5 + i] = hex[bits & 15];
        p[21] = '\0';
        /* 0666 and O_CREAT: the kernel applies the umask, as for fopen. */
        int fd = open(a->tmp, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (fd >= 0 || errno != EEXIST)
            return fd;
    }
    errno = EEXIST;
    return -1;
}

static void release(vivp_atomic_file *a)
{
    free(a->tmp);
    free(a->path);
    a->fp = NULL;
    a->tmp = a->path = NULL;
}

int vivp_atomic_open(vivp_atomic_file *a, const char *path)
{
    memset(a, 0, sizeof *a);
    if (!path || !*path) {
        errno = EINVAL;
        return -1;
    }
    size_t len = strlen(path);
    a->path = malloc(len + 1);
    a->tmp = malloc(len + 22);
    if (!a->path || !a->tmp) {
        release(a);
        errno = ENOMEM;
        return -1;
    }
    memcpy(a->path, path, len + 1);
    memcpy(a->tmp, path, len);
    /* An existing regular file keeps its permission bits.  (Other kinds of
     * target, and symbolic links, are replaced by the rename as they are.) */
    struct stat st;
    int keep = stat(path, &st) == 0 && S_ISREG(st.st_mode);
    int fd = create_tmp(a, len);
    if (fd < 0) {
        int e = errno;
        release(a);
        errno = e;
        return -1;
    }
    if ((keep && fchmod(fd, st.st_mode & 07777) != 0) || !(a->fp = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        unlink(a->tmp);
        release(a);
        errno = e;
        return -1;
    }
    return 0;
}

int vivp_atomic_commit(vivp_atomic_file *a)
{
    int e = 0;
    if (fflush(a->fp) != 0)
        e = errno;
    else if (ferror(a->fp))
        e = EIO;
    if (fclose(a->fp) != 0 && !e)
        e = errno;
    if (!e && rename(a->tmp, a->path) != 0)
        e = errno;
    if (e)
        unlink(a->tmp);
    release(a);
    errno = e;
    return e ? -1 : 0;
}

void vivp_atomic_abort(vivp_atomic_file *a)
{
    int e = errno;
    if (a->fp) {
        fclose(a->fp);
        unlink(a->tmp);
    }
    release(a);
    errno = e;
}

int vivp_atomic_write(const char *path, int (*writer)(FILE *fp, const void *ctx),
                      const void *ctx)
{
    vivp_atomic_file a;
    if (vivp_atomic_open(&a, path) != 0)
        return -1;
    errno = 0;
    if (writer(a.fp, ctx) != 0) {
        if (!errno)
            errno = EIO;
        vivp_atomic_abort(&a);
        return -1;
    }
    return vivp_atomic_commit(&a);
}
