/* CSV output to standard output or -o FILE, the progress bar, the shared sweep runner and
 * the clock (cli.h). */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/* ----------------------------------------------------------------- output */

void viv_cli_output_init(viv_cli_output *o, const char *path)
{
    memset(o, 0, sizeof *o);
    o->path = path;
    const viv_cli_option table[4] = {
        {"-o", VIV_CLI_STRING, &o->path, "FILE", "write to FILE instead of standard output", NULL,
         NULL},
        {"--quiet", VIV_CLI_FLAG, &o->quiet, NULL, "no progress bar", NULL, NULL},
        {"--progress", VIV_CLI_FLAG, &o->progress, NULL,
         "progress bar on standard error even when it is not a terminal", NULL, NULL},
        {NULL, 0, NULL, NULL, NULL, NULL, NULL},
    };
    memcpy(o->options, table, sizeof table);
}

/* What the other ranks of viv-mpi write to: nothing (only the root writes; the others run
 * the same writers, into this). */
static FILE *sink_open(void)
{
    return fopen("/dev/null", "w");
}

static int output_open(const char *cmd, viv_cli_output *o)
{
    if (!viv_cli_is_root()) {
        o->fp = sink_open();
        return o->fp ? VIV_CLI_OK : VIV_CLI_FAIL;
    }
    if (!o->path) {
        o->fp = stdout;
        return VIV_CLI_OK;
    }
    if (vivp_atomic_open(&o->file, o->path) != 0)
        return viv_cli_fail(cmd, "cannot create '%s': %s", o->path, strerror(errno));
    o->fp = o->file.fp;
    return VIV_CLI_OK;
}

/* Under viv-mpi every rank opens (the root for real) and agrees on the root's status, so
 * that either every rank has an open output or none has. */
int viv_cli_output_open(const char *cmd, viv_cli_output *o)
{
    int rc = viv_cli_dist_agree(output_open(cmd, o));
    if (rc != VIV_CLI_OK && o->fp) { /* open here, failed elsewhere */
        if (!viv_cli_is_root())
            fclose(o->fp);
        else if (o->fp != stdout)
            vivp_atomic_abort(&o->file);
        o->fp = NULL;
    }
    return rc;
}

static int output_close(const char *cmd, viv_cli_output *o, int status)
{
    if (!viv_cli_is_root()) {
        fclose(o->fp);
        o->fp = NULL;
        return status;
    }
    if (o->fp == stdout) {
        o->fp = NULL;
        if (fflush(stdout) != 0 && status == VIV_CLI_OK)
            return viv_cli_fail(cmd, "writing standard output: %s", strerror(errno));
        return status;
    }
    o->fp = NULL;
    if (status != VIV_CLI_OK) {
        vivp_atomic_abort(&o->file);
        return status;
    }
    char *dest = strdup(o->file.path); /* for the message: the commit releases file.path */
    if (vivp_atomic_commit(&o->file) != 0)
        status = viv_cli_fail(cmd, "cannot write '%s': %s", dest ? dest : "the output",
                              strerror(errno));
    free(dest);
    return status;
}

/* Every rank closes (an output open on one rank is open on all: viv_cli_output_open) and
 * ends with the root's status. */
int viv_cli_output_close(const char *cmd, viv_cli_output *o, int status)
{
    if (!o->fp)
        return status;
    return viv_cli_dist_agree(output_close(cmd, o, status));
}

void viv_cli_csv_number(FILE *fp, double v, int first)
{
    if (!first)
        fputc(',', fp);
    if (isnan(v))
        fputs("nan", fp);
    else
        fprintf(fp, "%.17g", v);
}

void viv_cli_csv_row(FILE *fp, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        viv_cli_csv_number(fp, v[i], i == 0);
    fputc('\n', fp);
}

/* --------------------------------------------------------------- progress */

#define BAR_WIDTH 40

static void progress_draw(const viv_cli_progress *p)
{
    int fill = p->total ? (int)(BAR_WIDTH * p->done / p->total) : BAR_WIDTH;
    fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu", p->label, fill,
            "########################################", BAR_WIDTH - fill, "", p->done, p->total);
    fflush(stderr);
}

void viv_cli_progress_start(viv_cli_progress *p, const viv_cli_output *o, const char *label,
                            size_t total)
{
    p->on = viv_cli_is_root() && !o->quiet && (o->progress || isatty(STDERR_FILENO));
    p->total = total;
    p->done = 0;
    p->label = label;
    if (p->on)
        progress_draw(p);
}

void viv_cli_progress_add(viv_cli_progress *p, size_t done)
{
    p->done += done;
    if (p->done > p->total)
        p->done = p->total;
    if (p->on)
        progress_draw(p);
}

void viv_cli_progress_end(viv_cli_progress *p)
{
    if (p->on)
        fputc('\n', stderr);
    p->on = 0;
}

/* ------------------------------------------------------------------ sweep */

/* Enough chunks for a bar that moves, few enough to keep the threads busy. */
#define SWEEP_CHUNKS 40

/* Under viv-mpi a chunk is at least SWEEP_PER_RANK runs per rank, so that every chunk keeps
 * the ranks busy. */
#define SWEEP_PER_RANK 8

int viv_cli_sweep(const char *cmd, viv_response *r, const viv_model *model, const double *ur,
                  size_t n, double *out, viv_cli_progress *bar)
{
    size_t chunk = n / SWEEP_CHUNKS + 1, least = SWEEP_PER_RANK * (size_t)viv_cli_dist_ranks();
    if (viv_cli_dist_active() && chunk < least)
        chunk = least;
    for (size_t i = 0; i < n; i += chunk) {
        size_t k = n - i < chunk ? n - i : chunk;
        if (viv_cli_dist_sweep(r, model, ur + i, k, out + i * VIV_NMEASURES))
            return viv_cli_fail(cmd, "sweep failed: %s",
                                viv_cli_dist_errmsg(viv_response_errmsg(r)));
        viv_cli_progress_add(bar, k);
    }
    return VIV_CLI_OK;
}

/* ------------------------------------------------------------------ clock */

double viv_cli_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int viv_cli_max_threads(void)
{
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}
