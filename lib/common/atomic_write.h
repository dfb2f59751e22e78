/* Replace a file atomically: write a temporary file beside it, then rename
 * it over the target, so that readers see the old file or the complete new
 * one, and a failed write leaves the old one untouched.  What is at the
 * path is never destroyed: a symbolic link is followed (its target is
 * replaced, beside the target; a dangling link's target is created), a
 * character device, FIFO or other special file is written in place (there
 * is nothing to replace: /dev/full then fails with ENOSPC, /dev/null stays
 * a device), and a directory is refused with EISDIR.
 *
 * Self-contained: the viv tool compiles atomic_write.c into itself (it
 * cannot call the library's hidden symbols), so it depends on no other
 * internal file.  Errors are -1 with errno set; the caller words the
 * message.  Thread-safe: no global state, the umask is never read or
 * changed. */
#ifndef VIV_ATOMIC_WRITE_H
#define VIV_ATOMIC_WRITE_H

#include <stdio.h>

/* One replacement in progress. */
typedef struct {
    FILE *fp;   /* write the new contents here */
    char *tmp;  /* the temporary file, beside the target; NULL when written in place */
    char *path; /* the target, symbolic links followed */
} vivp_atomic_file;

/* Create the temporary file for `path` and open `a->fp` on it.  A new
 * file gets the mode fopen would give (0666 under the umask); the
 * temporary of an existing regular file gets that file's permission bits.
 * A device or FIFO is opened in place (opening a FIFO waits for its reader,
 * as the shell's `>` does).  0, or -1 with errno (EISDIR for a directory,
 * ELOOP for a loop of links; nothing is left behind). */
int vivp_atomic_open(vivp_atomic_file *a, const char *path);

/* Flush and close the temporary file, then rename it over the target (a
 * file written in place is only flushed and closed).  0, or -1 with errno:
 * the temporary is then removed and the target untouched.  `a` is released
 * either way. */
int vivp_atomic_commit(vivp_atomic_file *a);

/* Give up: close and remove the temporary; the target is untouched.
 * Keeps errno.  Safe on an `a` that is not open. */
void vivp_atomic_abort(vivp_atomic_file *a);

/* The whole cycle: open, `writer(fp, ctx)` (nonzero is a failure), commit.
 * 0, or -1 with errno (EIO when the writer failed without setting it). */
int vivp_atomic_write(const char *path, int (*writer)(FILE *fp, const void *ctx),
                      const void *ctx);

#endif
