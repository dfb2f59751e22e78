/* Memory: every allocation of libviv_mpi goes through vivp_mpi_malloc, so
 * that a test can make the n-th one fail on one rank; and the growable
 * buffers that messages are built in. */
#include <stdlib.h>
#include <string.h>

#include "mpi_impl.h"

/* One process is one rank, and libviv_mpi allocates only in the thread
 * that called it, so a plain counter is enough. */
static long fail_at, counted;

void vivp_mpi_alloc_fail_at(long n)
{
    fail_at = n;
    counted = 0;
}

void *vivp_mpi_malloc(size_t size)
{
    if (fail_at > 0 && ++counted >= fail_at)
        return NULL;
    return malloc(size ? size : 1);
}

int vivp_mpi_buf_resize(vivp_mpi_buf *b, size_t n)
{
    if (n > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < n)
            cap = cap > SIZE_MAX / 2 ? n : 2 * cap;
        unsigned char *p = vivp_mpi_malloc(cap);
        if (!p)
            return VIV_ENOMEM;
        if (b->size)
            memcpy(p, b->data, b->size);
        free(b->data);
        b->data = p;
        b->cap = cap;
    }
    b->size = n;
    return VIV_OK;
}

void vivp_mpi_buf_free(vivp_mpi_buf *b)
{
    free(b->data);
    *b = (vivp_mpi_buf){0};
}
