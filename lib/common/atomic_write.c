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

/* Links followed before giving up with ELOOP (the kernel's own limit). */
#define MAX_LINKS 40

/* `path` with every symbolic link at its end followed (a dangling link gives
 * the path it points to), in a new string; NULL with errno.  Only the last
 * component is followed: the directories on the way stay as named, which is
 * where the kernel looks for them anyway. */
static char *follow_links(const char *path)
{
    size_t len = strlen(path);
    char *cur = malloc(len + 1);
    if (!cur) {
        errno = ENOMEM;
        return NULL;
    }
    memcpy(cur, path, len + 1);
    for (int hops = 0;; hops++) {
        struct stat st;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
            return cur; /* not there (a new file) or not a link: the target */
        if (hops == MAX_LINKS) {
            free(cur);
            errno = ELOOP;
            return NULL;
        }
        /* The size lstat gives may be 0 (procfs) or stale: grow until it fits. */
        size_t size = st.st_size > 0 ? (size_t)st.st_size + 1 : 256;
        char *link = NULL;
        ssize_t n;
        for (;;) {
            char *grown = realloc(link, size);
            if (!grown) {
                free(link);
                free(cur);
                errno = ENOMEM;
                return NULL;
            }
            link = grown;
            n = readlink(cur, link, size);
            if (n < 0 || (size_t)n < size)
                break;
            size *= 2;
        }
        if (n < 0) {
            int e = errno;
            free(link);
            free(cur);
            errno = e;
            return NULL;
        }
        link[n] = '\0';
        /* A relative link is relative to the directory holding the link. */
        const char *slash = strrchr(cur, '/');
        size_t dir = link[0] != '/' && slash ? (size_t)(slash - cur) + 1 : 0;
        char *next = malloc(dir + (size_t)n + 1);
        if (!next) {
            free(link);
            free(cur);
            errno = ENOMEM;
            return NULL;
        }
        memcpy(next, cur, dir);
        memcpy(next + dir, link, (size_t)n + 1);
        free(link);
        free(cur);
        cur = next;
    }
}

/* Open a device or FIFO to write in place: there is nothing to replace. */
static int open_in_place(vivp_atomic_file *a)
{
    int fd = open(a->path, O_WRONLY | O_CLOEXEC);
    if (fd < 0 || !(a->fp = fdopen(fd, "w"))) {
        int e = errno;
        if (fd >= 0)
            close(fd);
        release(a);
        errno = e;
        return -1;
    }
    return 0;
}

int vivp_atomic_open(vivp_atomic_file *a, const char *path)
{
    memset(a, 0, sizeof *a);
    if (!path || !*path) {
        errno = EINVAL;
        return -1;
    }
    /* A symbolic link stays a link: its target is what gets replaced. */
    a->path = follow_links(path);
    if (!a->path)
        return -1;
    struct stat st;
    int exists = stat(a->path, &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) {
        release(a);
        errno = EISDIR;
        return -1;
    }
    /* A character device (/dev/null, /dev/full, a terminal), a FIFO or any
     * other special file is written in place, as the shell's `>` does: a
     * rename would replace the node with a regular file. */
    if (exists && !S_ISREG(st.st_mode))
        return open_in_place(a);
    size_t len = strlen(a->path);
    a->tmp = malloc(len + 22);
    if (!a->tmp) {
        release(a);
        errno = ENOMEM;
        return -1;
    }
    memcpy(a->tmp, a->path, len);
    /* An existing regular file keeps its permission bits. */
    int keep = exists;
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
    /* On disk before the rename, so that a crash leaves the old file or the
     * whole new one, never an empty one (a checkpoint above all).  A device
     * or FIFO written in place (no temporary) may not support it. */
    else if (a->tmp && fsync(fileno(a->fp)) != 0)
        e = errno;
    if (fclose(a->fp) != 0 && !e)
        e = errno;
    if (!e && a->tmp && rename(a->tmp, a->path) != 0)
        e = errno;
    if (e && a->tmp)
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
        if (a->tmp) /* written in place: nothing to take back */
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
