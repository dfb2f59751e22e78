/* CSV output to standard output or -o FILE, the progress bar, and the shared sweep runner (cli.h). */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

/* Forget the temporary file (and remove it when `remove_it`). */
static void drop_tmp(viv_cli_output *o, int remove_it)
{
    if (remove_it)
        unlink(o->tmp);
    free(o->tmp);
    free(o->dest);
    o->tmp = o->dest = NULL;
}

int viv_cli_output_open(const char *cmd, viv_cli_output *o)
{
    if (!o->path) {
        o->fp = stdout;
        return VIV_CLI_OK;
    }
    size_t len = strlen(o->path);
    o->dest = malloc(len + 1);
    o->tmp = malloc(len + 8);
    if (!o->tmp || !o->dest) {
        drop_tmp(o, 0);
        return viv_cli_fail(cmd, "out of memory");
    }
    memcpy(o->dest, o->path, len + 1);
    memcpy(o->tmp, o->path, len);
    memcpy(o->tmp + len, ".XXXXXX", 8);
    int fd = mkstemp(o->tmp);
    if (fd < 0) {
        int e = errno;
        drop_tmp(o, 0);
        return viv_cli_fail(cmd, "cannot create '%s': %s", o->path, strerror(e));
    }
    /* mkstemp makes the file private; give it the usual permissions. */
    mode_t mask = umask(0);
    umask(mask);
    if (fchmod(fd, 0666 & ~mask) != 0 || !(o->fp = fdopen(fd, "w"))) {
        int e = errno;
        close(fd);
        drop_tmp(o, 1);
        return viv_cli_fail(cmd, "cannot write '%s': %s", o->path, strerror(e));
    }
    return VIV_CLI_OK;
}

int viv_cli_output_close(const char *cmd, viv_cli_output *o, int status)
{
    if (!o->fp)
        return status;
    if (o->fp == stdout) {
        o->fp = NULL;
        if (fflush(stdout) != 0 && status == VIV_CLI_OK)
            return viv_cli_fail(cmd, "writing standard output: %s", strerror(errno));
        return status;
    }
    int bad = ferror(o->fp);
    bad |= fclose(o->fp) != 0;
    o->fp = NULL;
    if (status == VIV_CLI_OK && bad)
        status = viv_cli_fail(cmd, "writing '%s' failed", o->dest);
    if (status == VIV_CLI_OK && rename(o->tmp, o->dest) != 0)
        status = viv_cli_fail(cmd, "cannot rename to '%s': %s", o->dest, strerror(errno));
    drop_tmp(o, status != VIV_CLI_OK);
    return status;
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
    p->on = !o->quiet && (o->progress || isatty(STDERR_FILENO));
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

int viv_cli_sweep(const char *cmd, viv_response *r, const viv_model *model, const double *ur,
                  size_t n, double *out, viv_cli_progress *bar)
{
    size_t chunk = n / SWEEP_CHUNKS + 1;
    for (size_t i = 0; i < n; i += chunk) {
        size_t k = n - i < chunk ? n - i : chunk;
        if (viv_response_sweep(r, model, ur + i, k, out + i * VIV_NMEASURES))
            return viv_cli_fail(cmd, "sweep failed: %s", viv_response_errmsg(r));
        viv_cli_progress_add(bar, k);
    }
    return VIV_CLI_OK;
}
