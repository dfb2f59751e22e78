/* Distributed MCMC.  viv_mpi_mcmc_run: rank 0 runs libviv's own driver
 * (starts, output, checkpoints, progress) with a runner that hands each
 * block out chain by chain, the chain's state travelling with the task
 * (viv_mcmc_export_chain / viv_mcmc_import_chain).  viv_mpi_mcmc_run_many:
 * whole chains of several samplers as one pool of tasks.  Either way every
 * chain is computed by the same code from the same state as in a serial
 * run, so the numbers are the same whatever rank runs it. */
#include <stdlib.h>
#include <string.h>

#include "mpi_impl.h"

/* What rank 0 tells the other ranks before each block. */
enum { CMD_BLOCK = 1, CMD_END = 2 };

/* Rank 0 polls for results every few iterations of its own chains. */
enum { POLL_ITERATIONS = 4 };

typedef struct {
    MPI_Comm comm;
    viv_mcmc *m;
    long from, to;  /* the block */
    int rank;
} block_job;

/* The chain's state (and samples from `from`) into b. */
static int export_chain(viv_mcmc *m, int k, long from, vivp_mpi_buf *b)
{
    size_t need = 0;
    int rc = viv_mcmc_export_chain(m, k, from, NULL, 0, &need);
    if (rc == VIV_OK && vivp_mpi_buf_resize(b, need) != VIV_OK)
        rc = viv_set_errmsg(VIV_ENOMEM, "out of memory for the state of chain %d", k);
    if (rc == VIV_OK)
        rc = viv_mcmc_export_chain(m, k, from, b->data, b->size, &need);
    return rc;
}

/* A chain to `to`, polling the farm between slices when on rank 0. */
static int advance(viv_mcmc *m, int k, long to, vivp_mpi_farm *farm)
{
    long first, count;
    int rc = viv_mcmc_get_chain_iterations(m, k, &first, &count);
    while (rc == VIV_OK && count < to) {
        count = farm && to - count > POLL_ITERATIONS ? count + POLL_ITERATIONS : to;
        rc = viv_mcmc_run_chain(m, k, count);
        vivp_mpi_farm_poll(farm);
    }
    /* A target that can never be evaluated stops the chain, not the task:
     * the chain's state says so, and the driver reports it in chain order. */
    return rc == VIV_EBUDGET ? VIV_OK : rc;
}

static int block_input(size_t t, vivp_mpi_buf *in, char *msg, void *user)
{
    block_job *j = user;
    int rc = export_chain(j->m, (int)t, j->from, in);
    if (rc)
        vivp_mpi_last_error(msg);
    return rc;
}

static int block_run(size_t t, const void *in, size_t in_size, vivp_mpi_buf *out, char *msg,
                     vivp_mpi_farm *farm, void *user)
{
    block_job *j = user;
    int k = (int)t, rc = VIV_OK;
    if (!farm) /* another rank: the chain's state comes with the task */
        rc = viv_mcmc_import_chain(j->m, k, in, in_size);
    if (rc == VIV_OK)
        rc = advance(j->m, k, j->to, farm);
    if (rc == VIV_OK && !farm)
        rc = export_chain(j->m, k, j->from, out);
    if (rc)
        snprintf(msg, VIVP_MPI_MSG, "chain %d on rank %d: %.200s", k, j->rank, viv_last_errmsg());
    return rc;
}

static int block_take(size_t t, int rank, int status, const char *msg, const void *data,
                      size_t size, void *user)
{
    block_job *j = user;
    if (status)
        return viv_set_errmsg(status, "%s", msg);
    if (rank == 0)
        return VIV_OK; /* advanced in place */
    int rc = viv_mcmc_import_chain(j->m, (int)t, data, size);
    return rc ? viv_set_errmsg(rc, "chain %zu from rank %d: %.200s", t, rank, viv_last_errmsg())
              : VIV_OK;
}

/* Rank 0's runner: one block over the ranks. */
static int run_block(viv_mcmc *m, long from, long to, void *user)
{
    block_job *j = user;
    long cmd[3] = {CMD_BLOCK, from, to};
    MPI_Bcast(cmd, 3, MPI_LONG, 0, j->comm);
    j->from = from;
    j->to = to;
    int chains;
    viv_mcmc_get_chains(m, &chains);
    vivp_mpi_tasks tasks = {block_input, block_run, block_take, j, 1};
    char msg[VIVP_MPI_MSG];
    int rc = vivp_mpi_farm_run(j->comm, (size_t)chains, &tasks, msg);
    return rc ? viv_set_errmsg(rc, "%s", msg) : VIV_OK;
}

/* The other ranks: the blocks rank 0 hands out, until it ends the run. */
static void serve_blocks(block_job *j)
{
    vivp_mpi_tasks tasks = {block_input, block_run, block_take, j, 1};
    char msg[VIVP_MPI_MSG];
    for (;;) {
        long cmd[3];
        MPI_Bcast(cmd, 3, MPI_LONG, 0, j->comm);
        if (cmd[0] != CMD_BLOCK)
            return;
        j->from = cmd[1];
        j->to = cmd[2];
        vivp_mpi_farm_run(j->comm, 0, &tasks, msg);
    }
}

/* Every chain of rank 0's sampler to the other ranks. */
static int replicate(MPI_Comm comm, viv_mcmc *m)
{
    int rank, chains, rc = VIV_OK;
    MPI_Comm_rank(comm, &rank);
    viv_mcmc_get_chains(m, &chains);
    vivp_mpi_buf b = {0};
    char msg[VIVP_MPI_MSG];
    for (int k = 0; k < chains && rc == VIV_OK; k++) {
        rc = rank == 0 ? export_chain(m, k, 0, &b) : VIV_OK;
        vivp_mpi_last_error(msg);
        if ((rc = vivp_mpi_agree(comm, rc, msg)) != VIV_OK)
            break;
        if ((rc = vivp_mpi_bcast_buf(comm, &b)) != VIV_OK)
            break;
        rc = rank == 0 ? VIV_OK : viv_mcmc_import_chain(m, k, b.data, b.size);
        vivp_mpi_last_error(msg);
        rc = vivp_mpi_agree(comm, rc, msg);
    }
    vivp_mpi_buf_free(&b);
    return rc;
}

/* Run, or resume from rank 0's checkpoint `path`, over the ranks. */
static int run_distributed(viv_mcmc *m, int resume, const char *path, MPI_Comm comm,
                           const char *fn)
{
    MPI_Comm c;
    int rank, size, rc = vivp_mpi_open(comm, &c, &rank, &size, fn);
    if (rc)
        return rc;
    char msg[VIVP_MPI_MSG] = "";
    if (!m)
        rc = viv_set_errmsg(VIV_EINVAL, "%s: m is NULL on rank %d", fn, rank);
    else if (resume && rank == 0 && !path)
        rc = viv_set_errmsg(VIV_EINVAL, "%s: path is NULL on rank 0", fn);
    vivp_mpi_last_error(msg);
    if ((rc = vivp_mpi_agree(c, rc, msg)) != VIV_OK || size == 1) {
        if (rc == VIV_OK)
            rc = resume ? viv_mcmc_resume(m, path) : viv_mcmc_run(m);
        vivp_mpi_close(&c);
        return rc;
    }
    block_job j = {c, m, 0, 0, rank};
    if (rank == 0) {
        viv_mcmc_set_runner(m, run_block, &j);
        rc = resume ? viv_mcmc_resume(m, path) : viv_mcmc_run(m);
        vivp_mpi_last_error(msg);
        viv_mcmc_set_runner(m, NULL, NULL);
        long cmd[3] = {CMD_END, 0, 0};
        MPI_Bcast(cmd, 3, MPI_LONG, 0, c);
    } else {
        /* Only rank 0 logs. */
        viv_log_fn log;
        void *log_user;
        viv_mcmc_get_log(m, &log, &log_user);
        viv_mcmc_set_log(m, NULL, NULL);
        serve_blocks(&j);
        viv_mcmc_set_log(m, log, log_user);
    }
    rc = vivp_mpi_decide(c, rc, msg);
    if (rc >= 0) {
        int rep = replicate(c, m);
        if (rep != VIV_OK)
            rc = rep;
    }
    vivp_mpi_close(&c);
    return rc;
}

int viv_mpi_mcmc_run(viv_mcmc *m, MPI_Comm comm)
{
    return run_distributed(m, 0, NULL, comm, __func__);
}

int viv_mpi_mcmc_resume(viv_mcmc *m, const char *path, MPI_Comm comm)
{
    return run_distributed(m, 1, path, comm, __func__);
}

/* ---------------------------------------------------------------- many */

typedef struct {
    viv_mcmc *const *m;
    int n;
    int *first_task; /* n + 1: sampler i's chains are tasks first_task[i] ... */
    int rank;
    /* rank 0: the first failure of each sampler (lowest chain) */
    int *status, *fail_chain;
    char (*why)[VIVP_MPI_MSG];
} many_job;

static void task_chain(const many_job *j, size_t t, int *i, int *k)
{
    int s = 0;
    while (s + 1 < j->n && (size_t)j->first_task[s + 1] <= t)
        s++;
    *i = s;
    *k = (int)t - j->first_task[s];
}

static int many_run(size_t t, const void *in, size_t in_size, vivp_mpi_buf *out, char *msg,
                    vivp_mpi_farm *farm, void *user)
{
    (void)in, (void)in_size;
    many_job *j = user;
    int i, k;
    task_chain(j, t, &i, &k);
    long samples;
    viv_mcmc_get_samples(j->m[i], &samples);
    int rc = advance(j->m[i], k, samples, farm);
    long first, count;
    /* A chain its target stopped (VIV_EBUDGET) is short: that is this
     * sampler's error, as in viv_mcmc_run, and run_chain repeats it. */
    if (rc == VIV_OK && viv_mcmc_get_chain_iterations(j->m[i], k, &first, &count) == VIV_OK &&
        count < samples)
        rc = viv_mcmc_run_chain(j->m[i], k, samples);
    if (rc == VIV_OK && !farm)
        rc = export_chain(j->m[i], k, 0, out);
    if (rc)
        snprintf(msg, VIVP_MPI_MSG, "rank %d: %.200s", j->rank, viv_last_errmsg());
    return rc;
}

static int many_take(size_t t, int rank, int status, const char *msg, const void *data,
                     size_t size, void *user)
{
    many_job *j = user;
    int i, k;
    task_chain(j, t, &i, &k);
    char why[VIVP_MPI_MSG];
    snprintf(why, sizeof why, "%s", msg);
    if (status == VIV_OK && rank != 0 &&
        (status = viv_mcmc_import_chain(j->m[i], k, data, size)) != VIV_OK)
        snprintf(why, sizeof why, "chain %d from rank %d: %.200s", k, rank, viv_last_errmsg());
    /* The sampler's error is that of its lowest failing chain, whatever the order of arrival. */
    if (status && (j->status[i] == VIV_OK || k < j->fail_chain[i])) {
        j->status[i] = status;
        j->fail_chain[i] = k;
        snprintf(j->why[i], VIVP_MPI_MSG, "%s", why);
    }
    return VIV_OK;
}

/* Every rank's samplers: present, as many as rank 0's, without files. */
static int check_many(MPI_Comm comm, viv_mcmc *const *m, int n, char *msg)
{
    int rank, rc = VIV_OK;
    MPI_Comm_rank(comm, &rank);
    const char *fn = "viv_mpi_mcmc_run_many";
    if (n < 0 || (n > 0 && !m))
        rc = viv_set_errmsg(VIV_EINVAL, "%s: %s on rank %d", fn, n < 0 ? "n < 0" : "m is NULL",
                            rank);
    for (int i = 0; rc == VIV_OK && i < n; i++) {
        const char *out = NULL, *ckpt = NULL;
        long every;
        if (!m[i])
            rc = viv_set_errmsg(VIV_EINVAL, "%s: m[%d] is NULL on rank %d", fn, i, rank);
        else if (viv_mcmc_get_output(m[i], &out) || viv_mcmc_get_checkpoint(m[i], &ckpt, &every))
            rc = VIV_EINVAL;
        else if (out || ckpt)
            rc = viv_set_errmsg(VIV_EINVAL, "%s: sampler %d has %s set: run it with "
                                "viv_mpi_mcmc_run", fn, i, out ? "an output file" : "a checkpoint");
    }
    vivp_mpi_last_error(msg);
    if ((rc = vivp_mpi_agree(comm, rc, msg)) != VIV_OK)
        return rc;
    int n0 = n;
    MPI_Bcast(&n0, 1, MPI_INT, 0, comm);
    if (n0 != n)
        rc = viv_set_errmsg(VIV_EINVAL, "%s: n = %d on rank %d, %d on rank 0", fn, n, rank, n0);
    vivp_mpi_last_error(msg);
    return vivp_mpi_agree(comm, rc, msg);
}

int viv_mpi_mcmc_run_many(viv_mcmc *const *m, int n, MPI_Comm comm)
{
    MPI_Comm c;
    int rank, size, rc = vivp_mpi_open(comm, &c, &rank, &size, __func__);
    if (rc)
        return rc;
    char msg[VIVP_MPI_MSG] = "";
    if ((rc = check_many(c, m, n, msg)) != VIV_OK || n == 0) {
        vivp_mpi_close(&c);
        return rc;
    }
    if (size == 1) {
        for (int i = 0; i < n && rc == VIV_OK; i++)
            if ((rc = viv_mcmc_run(m[i])) != VIV_OK)
                rc = viv_set_errmsg(rc, "sampler %d: %.200s", i, viv_mcmc_errmsg(m[i]));
        vivp_mpi_close(&c);
        return rc;
    }
    many_job j = {m, n, NULL, rank, NULL, NULL, NULL};
    j.first_task = vivp_mpi_malloc(sizeof *j.first_task * (size_t)(n + 1));
    viv_log_fn *log = vivp_mpi_malloc(sizeof *log * (size_t)n);
    void **log_user = vivp_mpi_malloc(sizeof *log_user * (size_t)n);
    if (rank == 0) {
        j.status = vivp_mpi_malloc(sizeof *j.status * (size_t)n);
        j.fail_chain = vivp_mpi_malloc(sizeof *j.fail_chain * (size_t)n);
        j.why = vivp_mpi_malloc(sizeof *j.why * (size_t)n);
    }
    if (!j.first_task || !log || !log_user || (rank == 0 && (!j.status || !j.fail_chain || !j.why)))
        rc = viv_set_errmsg(VIV_ENOMEM, "viv_mpi_mcmc_run_many: out of memory on rank %d", rank);
    for (int i = 0; rc == VIV_OK && i < n; i++) {
        int chains;
        viv_mcmc_get_chains(m[i], &chains);
        j.first_task[i + 1] = (i ? j.first_task[i] : 0) + chains;
        if (rank == 0)
            j.status[i] = VIV_OK, j.fail_chain[i] = 0, j.why[i][0] = '\0';
    }
    if (rc == VIV_OK)
        j.first_task[0] = 0;
    vivp_mpi_last_error(msg);
    if ((rc = vivp_mpi_agree(c, rc, msg)) == VIV_OK) {
        /* Only rank 0 logs. */
        for (int i = 0; rank != 0 && i < n; i++) {
            viv_mcmc_get_log(m[i], &log[i], &log_user[i]);
            viv_mcmc_set_log(m[i], NULL, NULL);
        }
        vivp_mpi_tasks tasks = {NULL, many_run, many_take, &j, 1};
        rc = vivp_mpi_farm_run(c, (size_t)j.first_task[n], &tasks, msg);
        for (int i = 0; rank != 0 && i < n; i++)
            viv_mcmc_set_log(m[i], log[i], log_user[i]);
        for (int i = 0; rank == 0 && rc == VIV_OK && i < n; i++)
            if (j.status[i]) {
                rc = j.status[i];
                snprintf(msg, sizeof msg, "sampler %d: %.200s", i, j.why[i]);
            }
        rc = vivp_mpi_decide(c, rc, msg);
        for (int i = 0; rc == VIV_OK && i < n; i++)
            rc = replicate(c, m[i]);
    }
    free(j.first_task);
    free(log);
    free(log_user);
    free(j.status);
    free(j.fail_chain);
    free(j.why);
    vivp_mpi_close(&c);
    return rc;
}
