/*
 * The tool's one layer over MPI (docs/cli.md, "Running under MPI").  The
 * same sources build two programs: `viv`, where every call below is the
 * serial libviv call (one process, no MPI), and `viv-mpi` (compiled with
 * -DVIV_CLI_MPI, linked with libviv_mpi), where they are libviv_mpi's calls
 * over MPI_COMM_WORLD.
 *
 * viv-mpi is SPMD: every rank parses the same arguments, builds the same
 * handles and makes the same calls in the same order; libviv_mpi leaves the
 * same results on every rank, so every rank follows the same control flow.
 * Only rank 0 writes: the messages (options.c), the CSV output and the
 * progress bar (output.c) and the study's files and plots (study.c) are
 * gated here, in those helpers, not at their call sites.  Where rank 0 alone
 * does something that can fail (open, write, rename, mkdir, gnuplot), its
 * status is shared with viv_cli_dist_agree(), so that every rank goes on (or
 * stops) alike.
 *
 * Every call here that is collective in viv-mpi (marked so) must be made by
 * every rank, in the same order, from the thread that started the program
 * and outside OpenMP parallel regions.
 */
#ifndef VIV_CLI_DIST_H
#define VIV_CLI_DIST_H

#include <stddef.h>

#include <viv.h>

/** Start: MPI_Init_thread (MPI_THREAD_FUNNELED) in viv-mpi; nothing in viv.  0 or VIV_CLI_FAIL. */
int viv_cli_dist_init(int *argc, char ***argv);
/**
 * The end (collective): the exit status, the same on every rank (rank 0's
 * when it is nonzero, else the largest of the ranks'), then MPI_Finalize.
 */
int viv_cli_dist_finish(int status);

/** 1 in viv-mpi (however many ranks), 0 in viv. */
int viv_cli_dist_active(void);
/** The number of ranks: 1 in viv. */
int viv_cli_dist_ranks(void);
/** 1 on the rank that writes: rank 0 in viv-mpi, always in viv. */
int viv_cli_is_root(void);

/**
 * (Collective.)  A status that rank 0 alone may have seen fail, the same on
 * every rank: rank 0's when it is nonzero, else the largest of the ranks'.
 * In viv, `status`.
 */
int viv_cli_dist_agree(int status);

/* The distributed calls (collective): as the libviv call they name, every
 * rank with identically configured handles; the results on every rank. */
int viv_cli_dist_sweep(viv_response *r, const viv_model *model, const double *ur, size_t n,
                       double *out);
int viv_cli_dist_sgc_run(viv_sgc *s, viv_sgc_fn fn, void *user, int flags);
int viv_cli_dist_mcmc_run(viv_mcmc *m);
int viv_cli_dist_mcmc_resume(viv_mcmc *m, const char *path);
/**
 * Several samplers with no output file or checkpoint (the study's
 * calibration points): every chain of every sampler one task, handed out in
 * the order given (costliest first), no progress callback.  In viv, one
 * viv_mcmc_run() after the other.  Returns 0 or the first failing sampler's
 * status.
 */
int viv_cli_dist_mcmc_run_many(viv_mcmc *const *m, int n);

/** A task of viv_cli_dist_map(): row `i` (`nout` values) into `out`; 0 or an error status. */
typedef int (*viv_cli_task_fn)(size_t i, double *out, void *user);
/**
 * `fn(i, out + i * nout, user)` for `i = 0 ... n-1`, every row on every rank
 * (viv_mpi_map: each task on whichever rank is free); in viv a plain loop in
 * the calling thread (the study runs its own OpenMP loops there instead).  A
 * failed task's row is NaN; returns 0 or the first failed task's status.
 */
int viv_cli_dist_map(size_t n, size_t nout, viv_cli_task_fn fn, void *user, double *out);

/**
 * The message of a failed distributed call: in viv the handle's message
 * `handle_msg` (what the serial call left there); in viv-mpi the thread's
 * last error, which libviv_mpi sets (naming the rank), or `handle_msg` when
 * that is empty.
 */
const char *viv_cli_dist_errmsg(const char *handle_msg);

#endif /* VIV_CLI_DIST_H */
