/* viv_mpi_map: independent tasks of fixed-size rows over the ranks, the
 * rows gathered on rank 0 and then sent to every rank.  The sweep is one
 * of these (sweep.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mpi_impl.h"

typedef struct {
    viv_mpi_task_fn fn;
    void *user;
    size_t nout;
    double *out;  /* rank 0: n * nout */
    int *status;  /* rank 0: per task, or NULL */
    size_t first; /* rank 0: the first failed task (n when none) */
    int first_status, first_rank;
    char first_msg[VIVP_MPI_MSG];
} map_job;

static int run_task(size_t t, const void *in, size_t in_size, vivp_mpi_buf *out, char *msg,
                    vivp_mpi_farm *farm, void *user)
{
    (void)in, (void)in_size, (void)farm;
    map_job *j = user;
    if (vivp_mpi_buf_resize(out, sizeof(double) * j->nout) != VIV_OK)
        return VIV_ENOMEM;
    viv_set_errmsg(VIV_OK, "%s", ""); /* a task that sets no message leaves none */
    int st = j->fn(t, (double *)(void *)out->data, j->user);
    if (st)
        vivp_mpi_last_error(msg);
    return st;
}

static int take_task(size_t t, int rank, int status, const char *msg, const void *data,
                     size_t size, void *user)
{
    map_job *j = user;
    double *row = j->out + t * j->nout;
    if (status == VIV_OK && size != sizeof(double) * j->nout)
        status = VIV_EFORMAT;
    if (status == VIV_OK)
        memcpy(row, data, size);
    else
        for (size_t k = 0; k < j->nout; k++)
            row[k] = NAN;
    if (j->status)
        j->status[t] = status;
    if (status && t < j->first) {
        j->first = t;
        j->first_status = status;
        j->first_rank = rank;
        snprintf(j->first_msg, sizeof j->first_msg, "%s", msg);
    }
    return VIV_OK;
}

int vivp_mpi_map(MPI_Comm comm, size_t n, size_t nout, viv_mpi_task_fn fn, void *user,
                 double *out, int *status, char *msg)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    map_job j = {fn, user, nout, out, status, n, VIV_OK, 0, ""};
    for (size_t i = 0; rank == 0 && i < n * nout; i++)
        out[i] = NAN; /* a row no rank delivered */
    for (size_t i = 0; rank == 0 && status && i < n; i++)
        status[i] = VIV_ENOMEM;
    vivp_mpi_tasks tasks = {NULL, run_task, take_task, &j, 0};
    int rc = vivp_mpi_farm_run(comm, n, &tasks, msg);
    if (rank == 0 && rc == VIV_OK && j.first < n) {
        rc = j.first_status;
        snprintf(msg, VIVP_MPI_MSG, "%.200s (on rank %d)", j.first_msg, j.first_rank);
    }
    rc = vivp_mpi_decide(comm, rc, msg);
    vivp_mpi_bcast_doubles(comm, out, n * nout);
    return rc;
}

int viv_mpi_map(size_t n, size_t nout, viv_mpi_task_fn fn, void *user, double *out,
                MPI_Comm comm)
{
    MPI_Comm c;
    int rank, size, rc = vivp_mpi_open(comm, &c, &rank, &size, __func__);
    if (rc)
        return rc;
    char msg[VIVP_MPI_MSG];
    if (!fn || (n && nout && !out))
        rc = viv_set_errmsg(VIV_EINVAL, "viv_mpi_map: %s is NULL on rank %d", !fn ? "fn" : "out",
                            rank);
    else if (nout == 0 || (n && nout > SIZE_MAX / sizeof(double) / n))
        rc = viv_set_errmsg(VIV_EINVAL, "viv_mpi_map: nout = %zu is invalid for %zu tasks", nout, n);
    vivp_mpi_last_error(msg);
    if ((rc = vivp_mpi_agree(c, rc, msg)) == VIV_OK) {
        uint64_t shape[2] = {n, nout};
        MPI_Bcast(shape, 2, MPI_UINT64_T, 0, c);
        if (shape[0] != n || shape[1] != nout)
            rc = viv_set_errmsg(VIV_EINVAL, "viv_mpi_map: n = %zu, nout = %zu on rank %d; rank 0 "
                                "has %llu, %llu", n, nout, rank, (unsigned long long)shape[0],
                                (unsigned long long)shape[1]);
        vivp_mpi_last_error(msg);
        if ((rc = vivp_mpi_agree(c, rc, msg)) == VIV_OK && n)
            rc = vivp_mpi_map(c, n, nout, fn, user, out, NULL, msg);
    }
    vivp_mpi_close(&c);
    return rc;
}
