/* The tool's layer over MPI (dist.h): the serial libviv calls in viv, libviv_mpi's in
 * viv-mpi (-DVIV_CLI_MPI).  The only file of the tool that knows about MPI. */
#include <math.h>
#include <stdio.h>

#include "cli.h"

#ifdef VIV_CLI_MPI

#include <mpi.h>

#include <viv/mpi.h>

static int rank = 0, ranks = 1;

int viv_cli_dist_init(int *argc, char ***argv)
{
    int provided = MPI_THREAD_SINGLE;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        fprintf(stderr, "viv: MPI_Init_thread failed\n");
        return VIV_CLI_FAIL;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    /* OpenMP threads never call MPI (libviv_mpi calls it from the calling thread only),
     * but they do run beside the thread that does: FUNNELED at least. */
    if (provided < MPI_THREAD_FUNNELED) {
        if (rank == 0)
            fprintf(stderr, "viv: the MPI library gives thread support level %d, below "
                            "MPI_THREAD_FUNNELED\n",
                    provided);
        MPI_Finalize();
        return VIV_CLI_FAIL;
    }
    return VIV_CLI_OK;
}

int viv_cli_dist_agree(int status)
{
    int first = status, worst = status;
    MPI_Bcast(&first, 1, MPI_INT, 0, MPI_COMM_WORLD);
    MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return first ? first : worst;
}

int viv_cli_dist_finish(int status)
{
    status = viv_cli_dist_agree(status);
    MPI_Finalize();
    return status;
}

int viv_cli_dist_active(void) { return 1; }
int viv_cli_dist_ranks(void) { return ranks; }
int viv_cli_is_root(void) { return rank == 0; }

int viv_cli_dist_sweep(viv_response *r, const viv_model *model, const double *ur, size_t n,
                       double *out)
{
    return viv_mpi_response_sweep(r, model, ur, n, out, MPI_COMM_WORLD);
}

int viv_cli_dist_sgc_run(viv_sgc *s, viv_sgc_fn fn, void *user, int flags)
{
    return viv_mpi_sgc_run(s, fn, user, flags, MPI_COMM_WORLD);
}

int viv_cli_dist_mcmc_run(viv_mcmc *m)
{
    return viv_mpi_mcmc_run(m, MPI_COMM_WORLD);
}

int viv_cli_dist_mcmc_resume(viv_mcmc *m, const char *path)
{
    return viv_mpi_mcmc_resume(m, path, MPI_COMM_WORLD);
}

int viv_cli_dist_mcmc_run_many(viv_mcmc *const *m, int n)
{
    return viv_mpi_mcmc_run_many(m, n, MPI_COMM_WORLD);
}

int viv_cli_dist_map(size_t n, size_t nout, viv_cli_task_fn fn, void *user, double *out)
{
    return viv_mpi_map(n, nout, fn, user, out, MPI_COMM_WORLD);
}

const char *viv_cli_dist_errmsg(const char *handle_msg)
{
    const char *msg = viv_last_errmsg();
    return msg[0] || !handle_msg ? msg : handle_msg;
}

#else /* the plain viv: the serial calls */

int viv_cli_dist_init(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    return VIV_CLI_OK;
}

int viv_cli_dist_finish(int status) { return status; }
int viv_cli_dist_agree(int status) { return status; }
int viv_cli_dist_active(void) { return 0; }
int viv_cli_dist_ranks(void) { return 1; }
int viv_cli_is_root(void) { return 1; }

int viv_cli_dist_sweep(viv_response *r, const viv_model *model, const double *ur, size_t n,
                       double *out)
{
    return viv_response_sweep(r, model, ur, n, out);
}

int viv_cli_dist_sgc_run(viv_sgc *s, viv_sgc_fn fn, void *user, int flags)
{
    return viv_sgc_run(s, fn, user, flags);
}

int viv_cli_dist_mcmc_run(viv_mcmc *m) { return viv_mcmc_run(m); }

int viv_cli_dist_mcmc_resume(viv_mcmc *m, const char *path) { return viv_mcmc_resume(m, path); }

int viv_cli_dist_mcmc_run_many(viv_mcmc *const *m, int n)
{
    int first = VIV_OK;
    for (int i = 0; i < n; i++) {
        int st = viv_mcmc_run(m[i]);
        if (st != VIV_OK && first == VIV_OK)
            first = st;
    }
    return first;
}

int viv_cli_dist_map(size_t n, size_t nout, viv_cli_task_fn fn, void *user, double *out)
{
    int first = VIV_OK;
    char msg[512] = "";
    for (size_t i = 0; i < n; i++) {
        int st = fn(i, out + i * nout, user);
        if (st == VIV_OK)
            continue;
        for (size_t k = 0; k < nout; k++)
            out[i * nout + k] = NAN;
        if (first == VIV_OK) {
            first = st;
            snprintf(msg, sizeof msg, "%s", viv_last_errmsg());
        }
    }
    return first == VIV_OK ? VIV_OK : viv_set_errmsg(first, "%s", msg);
}

const char *viv_cli_dist_errmsg(const char *handle_msg)
{
    return handle_msg ? handle_msg : viv_last_errmsg();
}

#endif
