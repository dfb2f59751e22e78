/* Collective statuses: every libviv_mpi call ends on every rank with the
 * same status, so that no rank goes on (or waits) alone. */
#include <limits.h>
#include <stdlib.h>
#include <string.h>

#include "mpi_impl.h"

int vivp_mpi_open(MPI_Comm comm, MPI_Comm *own, int *rank, int *size, const char *fn)
{
    *own = MPI_COMM_NULL;
    *rank = 0;
    *size = 1;
    int up = 0, down = 0;
    MPI_Initialized(&up);
    MPI_Finalized(&down);
    if (!up || down)
        return viv_set_errmsg(VIV_ESTATE, "%s: MPI is not initialised (or already finalised)",
                              fn);
    if (comm == MPI_COMM_NULL)
        return viv_set_errmsg(VIV_EINVAL, "%s: comm is MPI_COMM_NULL", fn);
    if (MPI_Comm_dup(comm, own) != MPI_SUCCESS)
        return viv_set_errmsg(VIV_EINVAL, "%s: cannot duplicate the communicator", fn);
    MPI_Comm_set_errhandler(*own, MPI_ERRORS_RETURN);
    MPI_Comm_rank(*own, rank);
    MPI_Comm_size(*own, size);
    return VIV_OK;
}

void vivp_mpi_close(MPI_Comm *own)
{
    if (*own != MPI_COMM_NULL)
        MPI_Comm_free(own);
}

void vivp_mpi_last_error(char msg[VIVP_MPI_MSG])
{
    snprintf(msg, VIVP_MPI_MSG, "%s", viv_last_errmsg());
}

/* Every rank's status, and the message of the lowest failing rank, to
 * every rank. */
int vivp_mpi_agree(MPI_Comm comm, int status, const char *msg)
{
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    /* The lowest failing rank: MINLOC over (failed ? rank : size). */
    int key[2] = {status ? rank : size, rank}, low[2];
    MPI_Allreduce(key, low, 1, MPI_2INT, MPI_MINLOC, comm);
    if (low[0] == size)
        return VIV_OK;
    struct {
        int status;
        char msg[VIVP_MPI_MSG];
    } what = {status, ""};
    if (rank == low[0])
        snprintf(what.msg, sizeof what.msg, "%s", msg ? msg : "");
    MPI_Bcast(&what, (int)sizeof what, MPI_BYTE, low[0], comm);
    return viv_set_errmsg(what.status, "%s", what.msg);
}

int vivp_mpi_decide(MPI_Comm comm, int status, const char *msg)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    struct {
        int status;
        char msg[VIVP_MPI_MSG];
    } what = {status, ""};
    if (rank == 0 && status)
        snprintf(what.msg, sizeof what.msg, "%s", msg ? msg : "");
    MPI_Bcast(&what, (int)sizeof what, MPI_BYTE, 0, comm);
    if (what.status < 0)
        viv_set_errmsg(what.status, "%s", what.msg);
    return what.status;
}

int vivp_mpi_bcast_doubles(MPI_Comm comm, double *v, size_t n)
{
    const size_t chunk = INT_MAX / 2;
    for (size_t i = 0; i < n; i += chunk) {
        size_t k = n - i < chunk ? n - i : chunk;
        if (MPI_Bcast(v + i, (int)k, MPI_DOUBLE, 0, comm) != MPI_SUCCESS)
            return VIV_EIO;
    }
    return VIV_OK;
}

int vivp_mpi_bcast_buf(MPI_Comm comm, vivp_mpi_buf *b)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    /* The size first, then (once every rank has room) the bytes: a rank
     * without the memory says so before anything large moves. */
    uint64_t n = b->size;
    if (MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm) != MPI_SUCCESS)
        return VIV_EIO;
    int rc = VIV_OK;
    if (rank != 0 && (n > SIZE_MAX || vivp_mpi_buf_resize(b, (size_t)n) != VIV_OK))
        rc = viv_set_errmsg(VIV_ENOMEM, "out of memory for %llu bytes on rank %d",
                            (unsigned long long)n, rank);
    char msg[VIVP_MPI_MSG];
    vivp_mpi_last_error(msg);
    if ((rc = vivp_mpi_agree(comm, rc, msg)) != VIV_OK)
        return rc;
    const size_t chunk = INT_MAX / 2;
    for (size_t i = 0; i < (size_t)n; i += chunk) {
        size_t k = (size_t)n - i < chunk ? (size_t)n - i : chunk;
        if (MPI_Bcast(b->data + i, (int)k, MPI_BYTE, 0, comm) != MPI_SUCCESS)
            return VIV_EIO;
    }
    return VIV_OK;
}
