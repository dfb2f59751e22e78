/* The task farm: rank 0 hands out independent tasks one at a time, works
 * on tasks itself while every other rank is busy, and takes the results
 * in as they come.  While many tasks are left each rank also holds a
 * second one, queued, so that it never waits for rank 0 to finish a task
 * of its own; near the end each holds one, so that the last tasks go to
 * whichever rank is free first.  In that last round, from 32 ranks on,
 * rank 0 works only if its tasks poll for results (the MCMC ones do) or
 * on the very last task, so that no rank waits for it with nothing queued.
 *
 * Messages are byte strings: a header (task, status, message length) then
 * the message and the task's input or result. */
#include <stdlib.h>
#include <string.h>

#include "mpi_impl.h"

enum { TAG_TASK = 1, TAG_RESULT = 2, TAG_STOP = 3 };

typedef struct {
    uint64_t task;
    int32_t status;
    uint32_t msglen;
} header;

/* A send in flight and the buffer it reads. */
typedef struct {
    MPI_Request req;
    vivp_mpi_buf buf;
} pending_send;

struct vivp_mpi_farm {
    MPI_Comm comm;
    int size;
    const vivp_mpi_tasks *tasks;
    size_t ntasks, next, done;
    int *held;           /* tasks out on each rank */
    pending_send *sends; /* one slot per task a rank may hold: 2 per rank */
    vivp_mpi_buf in, recv;
    int rc; /* what stopped the farm: no task is handed out after it */
    char *msg;
};

/* Header, message and payload into b. */
static int pack(vivp_mpi_buf *b, uint64_t task, int status, const char *msg, const void *data,
                size_t size)
{
    size_t ml = msg ? strlen(msg) : 0;
    if (vivp_mpi_buf_resize(b, sizeof(header) + ml + size) != VIV_OK)
        return VIV_ENOMEM;
    header h = {task, status, (uint32_t)ml};
    memcpy(b->data, &h, sizeof h);
    if (ml)
        memcpy(b->data + sizeof h, msg, ml);
    if (size)
        memcpy(b->data + sizeof h + ml, data, size);
    return VIV_OK;
}

/* Split a received message; VIV_EFORMAT when it is too short for its header. */
static int unpack(const vivp_mpi_buf *b, header *h, char *msg, const unsigned char **data,
                  size_t *size)
{
    if (b->size < sizeof *h)
        return VIV_EFORMAT;
    memcpy(h, b->data, sizeof *h);
    if (h->msglen > b->size - sizeof *h)
        return VIV_EFORMAT;
    size_t ml = h->msglen < VIVP_MPI_MSG - 1 ? h->msglen : VIVP_MPI_MSG - 1;
    if (msg) {
        memcpy(msg, b->data + sizeof *h, ml);
        msg[ml] = '\0';
    }
    *data = b->data + sizeof *h + h->msglen;
    *size = b->size - sizeof *h - h->msglen;
    return VIV_OK;
}

/* Receive the message st announced into b; when there is no room for it
 * the message is still taken off the wire (into a scratch byte) and
 * VIV_ENOMEM returned. */
static int receive(MPI_Comm comm, MPI_Status *st, vivp_mpi_buf *b)
{
    int count;
    MPI_Get_count(st, MPI_BYTE, &count);
    if (vivp_mpi_buf_resize(b, (size_t)count) != VIV_OK) {
        unsigned char scratch;
        MPI_Recv(&scratch, 1, MPI_BYTE, st->MPI_SOURCE, st->MPI_TAG, comm, MPI_STATUS_IGNORE);
        b->size = 0;
        return VIV_ENOMEM;
    }
    if (MPI_Recv(b->data, count, MPI_BYTE, st->MPI_SOURCE, st->MPI_TAG, comm,
                 MPI_STATUS_IGNORE) != MPI_SUCCESS)
        return VIV_EIO;
    return VIV_OK;
}

static void stop(vivp_mpi_farm *f, int rc, const char *msg)
{
    if (f->rc == VIV_OK) {
        f->rc = rc;
        snprintf(f->msg, VIVP_MPI_MSG, "%s", msg);
    }
}

/* A free send slot.  A rank holds at most two tasks and there are two
 * slots per rank, so one is always free or about to be: the send of a
 * task whose result came back is complete, MPI_Test only has to say so. */
static pending_send *send_slot(vivp_mpi_farm *f)
{
    for (;;)
        for (size_t i = 0; i < 2 * (size_t)f->size; i++) {
            int flag = 1;
            if (f->sends[i].req != MPI_REQUEST_NULL)
                MPI_Test(&f->sends[i].req, &flag, MPI_STATUS_IGNORE);
            if (flag)
                return &f->sends[i];
        }
}

/* Hand the next task to worker rank r. */
static void assign(vivp_mpi_farm *f, int r)
{
    char msg[VIVP_MPI_MSG] = "";
    size_t t = f->next;
    f->in.size = 0;
    int rc = f->tasks->input ? f->tasks->input(t, &f->in, msg, f->tasks->user) : VIV_OK;
    if (rc != VIV_OK) {
        stop(f, rc, msg);
        return;
    }
    pending_send *s = send_slot(f);
    if (pack(&s->buf, t, 0, NULL, f->in.data, f->in.size) != VIV_OK) {
        stop(f, VIV_ENOMEM, "out of memory for a task message on rank 0");
        return;
    }
    if (MPI_Isend(s->buf.data, (int)s->buf.size, MPI_BYTE, r, TAG_TASK, f->comm, &s->req) !=
        MPI_SUCCESS) {
        stop(f, VIV_EIO, "MPI_Isend of a task failed on rank 0");
        return;
    }
    f->next++;
    f->held[r]++;
}

/* How many tasks a rank should hold: two while more are left than ranks. */
static int wanted(const vivp_mpi_farm *f)
{
    return f->ntasks - f->next > (size_t)f->size ? 2 : 1;
}

static void top_up(vivp_mpi_farm *f)
{
    for (int r = 1; r < f->size; r++)
        while (f->rc == VIV_OK && f->next < f->ntasks && f->held[r] < wanted(f))
            assign(f, r);
}

/* One result from a worker: delivered, and the worker topped up. */
static void take_result(vivp_mpi_farm *f, MPI_Status *st)
{
    int r = st->MPI_SOURCE;
    header h;
    char msg[VIVP_MPI_MSG];
    const unsigned char *data;
    size_t size;
    int rc = receive(f->comm, st, &f->recv);
    f->held[r]--;
    f->done++;
    if (rc == VIV_ENOMEM) {
        stop(f, VIV_ENOMEM, "out of memory on rank 0 for a result");
        return;
    }
    if (rc != VIV_OK || unpack(&f->recv, &h, msg, &data, &size) != VIV_OK || h.task >= f->next) {
        stop(f, VIV_EIO, "a malformed result message reached rank 0");
        return;
    }
    rc = f->tasks->deliver((size_t)h.task, r, h.status, msg, data, size, f->tasks->user);
    if (rc != VIV_OK) {
        vivp_mpi_last_error(msg);
        stop(f, rc, msg);
    }
    top_up(f);
}

void vivp_mpi_farm_poll(vivp_mpi_farm *f)
{
    if (!f)
        return;
    for (;;) {
        int flag;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_RESULT, f->comm, &flag, &st);
        if (!flag)
            return;
        take_result(f, &st);
    }
}

/* Rank 0: run task t here. */
static void run_here(vivp_mpi_farm *f, vivp_mpi_buf *out)
{
    char msg[VIVP_MPI_MSG] = "";
    size_t t = f->next++;
    f->in.size = 0;
    int rc = f->tasks->input ? f->tasks->input(t, &f->in, msg, f->tasks->user) : VIV_OK;
    if (rc != VIV_OK) {
        f->done++;
        stop(f, rc, msg);
        return;
    }
    out->size = 0;
    int status = f->tasks->run(t, f->in.data, f->in.size, out, msg, f, f->tasks->user);
    f->done++;
    rc = f->tasks->deliver(t, 0, status, msg, out->data, out->size, f->tasks->user);
    if (rc != VIV_OK) {
        vivp_mpi_last_error(msg);
        stop(f, rc, msg);
    }
}

/* From this many ranks on, rank 0 serves the last round of tasks that do
 * not poll instead of working on one: its share of the work is small
 * there, and a rank that waits for it is one of many.  Below, its share
 * matters more (docs/scaling.md has the simulations either way). */
enum { SERVE_FROM_RANKS = 32 };

/* Whether rank 0 takes the next task itself: always when its tasks poll
 * or below SERVE_FROM_RANKS; else while more are left than ranks, for the
 * very last one (no rank can then wait for it to hand out another), or
 * when nothing is out. */
static int work_here(const vivp_mpi_farm *f)
{
    if (f->rc != VIV_OK || f->next >= f->ntasks)
        return 0;
    size_t left = f->ntasks - f->next;
    return f->tasks->polls || f->size < SERVE_FROM_RANKS || left > (size_t)f->size ||
           left == 1 || f->done == f->next;
}

static int master(vivp_mpi_farm *f)
{
    vivp_mpi_buf out = {0};
    top_up(f);
    while (f->done < f->next || (f->rc == VIV_OK && f->next < f->ntasks)) {
        vivp_mpi_farm_poll(f);
        if (work_here(f)) {
            run_here(f, &out);
        } else if (f->done < f->next) {
            MPI_Status st;
            MPI_Probe(MPI_ANY_SOURCE, TAG_RESULT, f->comm, &st);
            take_result(f, &st);
        }
    }
    vivp_mpi_buf_free(&out);
    /* Every task is back: finish the sends, then release the workers. */
    for (size_t i = 0; i < 2 * (size_t)f->size; i++) {
        MPI_Wait(&f->sends[i].req, MPI_STATUS_IGNORE);
        vivp_mpi_buf_free(&f->sends[i].buf);
    }
    for (int r = 1; r < f->size; r++)
        MPI_Send(NULL, 0, MPI_BYTE, r, TAG_STOP, f->comm);
    return f->rc;
}

/* A worker: run the tasks that come until told to stop.  A task that
 * cannot be received or run still gets a result (its status), so rank 0
 * always hears back. */
static int worker(MPI_Comm comm, const vivp_mpi_tasks *tasks)
{
    int rank;
    MPI_Comm_rank(comm, &rank);
    vivp_mpi_buf in = {0}, out = {0}, res[2] = {{0}, {0}};
    MPI_Request req[2] = {MPI_REQUEST_NULL, MPI_REQUEST_NULL};
    int slot = 0, rc = VIV_OK;
    for (;;) {
        MPI_Status st;
        if (MPI_Probe(0, MPI_ANY_TAG, comm, &st) != MPI_SUCCESS) {
            rc = VIV_EIO;
            break;
        }
        if (st.MPI_TAG == TAG_STOP) {
            MPI_Recv(NULL, 0, MPI_BYTE, 0, TAG_STOP, comm, MPI_STATUS_IGNORE);
            break;
        }
        char msg[VIVP_MPI_MSG] = "";
        header h = {0, 0, 0};
        const unsigned char *data = NULL;
        size_t size = 0;
        int status = receive(comm, &st, &in);
        if (status == VIV_OK && unpack(&in, &h, NULL, &data, &size) != VIV_OK)
            status = VIV_EFORMAT;
        if (status == VIV_ENOMEM)
            snprintf(msg, sizeof msg, "out of memory on rank %d for a task's input", rank);
        else if (status != VIV_OK)
            snprintf(msg, sizeof msg, "rank %d could not receive a task", rank);
        out.size = 0;
        if (status == VIV_OK)
            status = tasks->run((size_t)h.task, data, size, &out, msg, NULL, tasks->user);
        /* The result goes out while the next task runs; its buffer is
         * reused only once the send before the last is complete. */
        MPI_Wait(&req[slot], MPI_STATUS_IGNORE);
        if (pack(&res[slot], h.task, status, msg, out.data, out.size) != VIV_OK) {
            snprintf(msg, sizeof msg, "out of memory on rank %d for a task's result", rank);
            if (pack(&res[slot], h.task, VIV_ENOMEM, msg, NULL, 0) != VIV_OK) {
                /* Not even a header: send the bare one from the stack. */
                header bare = {h.task, VIV_ENOMEM, 0};
                MPI_Send(&bare, (int)sizeof bare, MPI_BYTE, 0, TAG_RESULT, comm);
                continue;
            }
        }
        MPI_Isend(res[slot].data, (int)res[slot].size, MPI_BYTE, 0, TAG_RESULT, comm, &req[slot]);
        slot = 1 - slot;
    }
    MPI_Waitall(2, req, MPI_STATUSES_IGNORE);
    vivp_mpi_buf_free(&in);
    vivp_mpi_buf_free(&out);
    vivp_mpi_buf_free(&res[0]);
    vivp_mpi_buf_free(&res[1]);
    return rc;
}

int vivp_mpi_farm_run(MPI_Comm comm, size_t ntasks, const vivp_mpi_tasks *tasks, char *msg)
{
    int rank, size;
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
    if (rank != 0)
        return worker(comm, tasks);
    vivp_mpi_farm f = {comm, size, tasks, ntasks, 0, 0, NULL, NULL, {0}, {0}, VIV_OK, msg};
    msg[0] = '\0';
    f.held = vivp_mpi_malloc(sizeof *f.held * (size_t)size);
    f.sends = vivp_mpi_malloc(sizeof *f.sends * 2 * (size_t)size);
    if (!f.held || !f.sends) {
        /* Nothing handed out yet: the workers are only released. */
        stop(&f, VIV_ENOMEM, "out of memory on rank 0 for the task farm");
        f.ntasks = 0;
        free(f.held);
        free(f.sends);
        for (int r = 1; r < size; r++)
            MPI_Send(NULL, 0, MPI_BYTE, r, TAG_STOP, comm);
        return f.rc;
    }
    for (int r = 0; r < size; r++)
        f.held[r] = 0;
    for (int i = 0; i < 2 * size; i++)
        f.sends[i] = (pending_send){MPI_REQUEST_NULL, {0}};
    int rc = master(&f);
    vivp_mpi_buf_free(&f.in);
    vivp_mpi_buf_free(&f.recv);
    free(f.held);
    free(f.sends);
    return rc;
}
