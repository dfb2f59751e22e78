/* viv_mpi_response_sweep: one task per U_r, each a one-row
 * viv_response_sweep, which is the very run the serial sweep makes for
 * that row (each row is independent of the others). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mpi_impl.h"

typedef struct {
    viv_response *r;
    const viv_model *model;
    const double *ur;
} sweep_job;

/* Row t: the serial sweep's run for that row, its message if it fails. */
static int run_row(size_t t, double *row, void *user)
{
    sweep_job *j = user;
    int st = viv_response_sweep(j->r, j->model, j->ur + t, 1, row);
    return st ? viv_set_errmsg(st, "%s", viv_response_errmsg(j->r)) : VIV_OK;
}

/* This rank's arguments, and whether they are rank 0's. */
static int check_args(MPI_Comm comm, const viv_response *r, const viv_model *model,
                      const double *ur, size_t n, const double *out, char *msg)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    const char *fn = "viv_mpi_response_sweep";
    int rc = VIV_OK;
    if (!r || !model || (n && (!ur || !out)))
        rc = viv_set_errmsg(VIV_EINVAL, "%s: %s is NULL on rank %d", fn,
                            !r ? "r" : !model ? "model" : !ur ? "ur" : "out", rank);
    for (size_t i = 0; rc == VIV_OK && i < n; i++)
        if (!isfinite(ur[i]) || ur[i] < 0)
            rc = viv_set_errmsg(VIV_EINVAL, "%s: ur[%zu] = %g is invalid: must be finite and >= 0",
                                fn, i, ur[i]);
    vivp_mpi_last_error(msg);
    if ((rc = vivp_mpi_agree(comm, rc, msg)) != VIV_OK)
        return rc;
    /* Every rank sweeps rank 0's points: the same n and the same values. */
    uint64_t n0 = n;
    MPI_Bcast(&n0, 1, MPI_UINT64_T, 0, comm);
    double *ur0 = n0 == n ? vivp_mpi_malloc(sizeof *ur0 * (n ? n : 1)) : NULL;
    if (n0 != n)
        rc = viv_set_errmsg(VIV_EINVAL, "%s: n = %zu on rank %d, %llu on rank 0", fn, n, rank,
                            (unsigned long long)n0);
    else if (!ur0)
        rc = viv_set_errmsg(VIV_ENOMEM, "%s: out of memory on rank %d", fn, rank);
    vivp_mpi_last_error(msg);
    if ((rc = vivp_mpi_agree(comm, rc, msg)) != VIV_OK) {
        free(ur0);
        return rc;
    }
    if (n)
        memcpy(ur0, ur, sizeof *ur0 * n);
    vivp_mpi_bcast_doubles(comm, ur0, n);
    if (n && memcmp(ur0, ur, sizeof *ur0 * n) != 0)
        rc = viv_set_errmsg(VIV_EINVAL, "%s: ur on rank %d differs from rank 0's", fn, rank);
    free(ur0);
    vivp_mpi_last_error(msg);
    return vivp_mpi_agree(comm, rc, msg);
}

int viv_mpi_response_sweep(viv_response *r, const viv_model *model, const double *ur, size_t n,
                           double *out, MPI_Comm comm)
{
    MPI_Comm c;
    int rank, size, rc = vivp_mpi_open(comm, &c, &rank, &size, __func__);
    if (rc)
        return rc;
    char msg[VIVP_MPI_MSG];
    if ((rc = check_args(c, r, model, ur, n, out, msg)) != VIV_OK || n == 0) {
        vivp_mpi_close(&c);
        return rc;
    }
    if (size == 1) {
        vivp_mpi_close(&c);
        return viv_response_sweep(r, model, ur, n, out);
    }
    int *status = rank == 0 ? vivp_mpi_malloc(sizeof *status * n) : NULL;
    if (rank == 0 && !status)
        rc = viv_set_errmsg(VIV_ENOMEM, "%s: out of memory for %zu rows on rank 0", __func__, n);
    vivp_mpi_last_error(msg);
    if ((rc = vivp_mpi_agree(c, rc, msg)) != VIV_OK) {
        vivp_mpi_close(&c);
        return rc;
    }
    /* The runs log nothing (rank 0 logs the failed rows below, as the
     * serial sweep does); each rank's callback is restored after. */
    viv_log_fn log;
    void *log_user;
    viv_response_get_log(r, &log, &log_user);
    viv_response_set_log(r, NULL, NULL);
    sweep_job j = {r, model, ur};
    rc = vivp_mpi_map(c, n, VIV_NMEASURES, run_row, &j, out, status, msg);
    viv_response_set_log(r, log, log_user);
    for (size_t i = 0; rank == 0 && log && i < n; i++)
        if (status[i]) {
            char line[VIVP_MPI_MSG];
            snprintf(line, sizeof line,
                     "sweep: the run at U_r = %g (row %zu) failed (%s); its row is NaN", ur[i], i,
                     viv_strerror(status[i]));
            log(VIV_LOG_WARNING, line, log_user);
        }
    free(status);
    vivp_mpi_close(&c);
    return rc;
}
