/* What the sources of libviv_mpi share: growable buffers, collective
 * statuses and the task farm.  libviv_mpi calls only libviv's exported API. */
#ifndef VIV_MPI_IMPL_H
#define VIV_MPI_IMPL_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "viv/mpi.h"

/* Room for one message, as libviv's handles keep. */
#define VIVP_MPI_MSG 256

/* alloc.c: every allocation of libviv_mpi, so that a test can make them fail. */
void *vivp_mpi_malloc(size_t size);
/* Test-only, reached by linking libviv_mpi.a: the n-th allocation from now
 * on and every later one fail (n = 0: off).  Per process, so a test can
 * make one rank fail. */
void vivp_mpi_alloc_fail_at(long n);

/* A growable byte buffer. */
typedef struct {
    unsigned char *data;
    size_t size, cap;
} vivp_mpi_buf;
/* Make room for n bytes (size becomes n); VIV_ENOMEM keeps the old contents. */
int vivp_mpi_buf_resize(vivp_mpi_buf *b, size_t n);
void vivp_mpi_buf_free(vivp_mpi_buf *b);

/* collective.c */
/* The call's private communicator: a duplicate of comm whose errors are
 * returned, not fatal, with this rank and the size.  VIV_EINVAL (message
 * set) when comm is not usable, VIV_ESTATE when MPI is not running. */
int vivp_mpi_open(MPI_Comm comm, MPI_Comm *own, int *rank, int *size, const char *fn);
void vivp_mpi_close(MPI_Comm *own);
/* Collective: every rank brings its own status and message; every rank
 * gets the status of the lowest failing rank (0 when none failed) and that
 * rank's message, which also becomes its last error (viv_last_errmsg). */
int vivp_mpi_agree(MPI_Comm comm, int status, const char *msg);
/* Collective: rank 0's status and message go to every rank (the last
 * error there too when it is an error). */
int vivp_mpi_decide(MPI_Comm comm, int status, const char *msg);
/* The calling thread's last error as a message to pass on. */
void vivp_mpi_last_error(char msg[VIVP_MPI_MSG]);
/* Broadcast n doubles from rank 0 (n may exceed INT_MAX). */
int vivp_mpi_bcast_doubles(MPI_Comm comm, double *v, size_t n);
/* Broadcast a byte buffer from rank 0, sized on the other ranks. */
int vivp_mpi_bcast_buf(MPI_Comm comm, vivp_mpi_buf *b);

/* farm.c: independent tasks handed out by rank 0, one at a time to each
 * rank that is free (a second one queued while many are left, so that no
 * rank waits for rank 0), rank 0 working too (see `polls`).  Results come back in any
 * order and are identified by task number, so what is computed never
 * depends on the number of ranks. */
typedef struct vivp_mpi_farm vivp_mpi_farm;
typedef struct {
    /* Rank 0: the input of task t into `in` (left empty when every rank
     * has what it needs).  Nonzero: the farm stops handing out tasks and
     * returns that status, its message in msg. */
    int (*input)(size_t t, vivp_mpi_buf *in, char *msg, void *user);
    /* Any rank: run task t on its input, the result into `out`; returns
     * the task's status, its message in msg.  Rank 0's own long tasks may
     * call vivp_mpi_farm_poll(farm) now and then (NULL on other ranks). */
    int (*run)(size_t t, const void *in, size_t in_size, vivp_mpi_buf *out, char *msg,
               vivp_mpi_farm *farm, void *user);
    /* Rank 0: the result of task t, run on `rank` with `status`.  Nonzero:
     * as for input. */
    int (*deliver)(size_t t, int rank, int status, const char *msg, const void *out,
                   size_t size, void *user);
    void *user;
    /* Whether rank 0's own tasks call vivp_mpi_farm_poll often (every few
     * model runs).  On many ranks, tasks that do not are run by rank 0
     * only while more are left than ranks, and the very last one: in the
     * last round it serves the others, which would otherwise wait for it
     * with nothing queued (farm.c, work_here). */
    int polls;
} vivp_mpi_tasks;
/* Run tasks 0 ... ntasks-1 (ntasks significant on rank 0).  Collective
 * over comm; returns, on rank 0, 0 or the status that stopped the farm
 * (msg set) after every task handed out came back and every rank was
 * released; on the other ranks 0, or VIV_EIO when MPI failed. */
int vivp_mpi_farm_run(MPI_Comm comm, size_t ntasks, const vivp_mpi_tasks *tasks, char *msg);
/* Rank 0, inside its own task: take in the results that arrived and hand
 * out further tasks. */
void vivp_mpi_farm_poll(vivp_mpi_farm *farm);

/* map.c: viv_mpi_map on the call's communicator, its arguments agreed:
 * every rank's out gets every row; status (rank 0, may be NULL) each
 * task's status.  Returns, on every rank, the first failed task's status
 * (msg: its message and rank) or the farm's. */
int vivp_mpi_map(MPI_Comm comm, size_t n, size_t nout, viv_mpi_task_fn fn, void *user,
                 double *out, int *status, char *msg);

#endif
